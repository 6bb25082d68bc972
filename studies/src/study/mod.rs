//! The study framework. A study is five parts in its own folder `studies/src/studies/NAME/`:
//!
//! | part | file | does | signature (a function of that file, named after the part) |
//! |---|---|---|---|
//! | plan | `plan.rs` | the typed cases of the options, each with a stable id | `plan(&Options) -> Vec<Case>` |
//! | run | `run.rs` | one case -> a typed, serialisable result (no files) | `run(&Case, progress) -> Result<Result, StudyError>` |
//! | analysis | `analysis.rs` | finished cases -> typed findings, no I/O | `analyse(&[Done<Case, Result>]) -> Findings` |
//! | figures | `figures.rs` | findings -> [`Figure`] values (PNG + SVG + CSV each) | `figures(&Findings) -> Vec<Figure>` |
//! | report | `report.rs` | findings -> Markdown, the claims table, data tables | `report(&Findings) -> Section` |
//!
//! The framework ([`Typed`]) does all I/O and every mode of `flipmhd study NAME`:
//! - each finished case is written to `<out>/cases/<id>.json` with the case beside its result
//!   and its [`Cost`] and the commit and date it was computed at ([`Computed`]; a record
//!   written before that was kept reads back without) (a non-finite number as the string
//!   "NaN", "Infinity" or "-Infinity", which serde_json would write as an unreadable `null`);
//!   a stored result is used only when its case equals the planned one;
//!   cases run in parallel, or one at a time (short ones repeated) for a study whose subject
//!   is run time ([`Study::timing`], [`Timing::Alone`]);
//! - `study NAME` runs every case (in parallel), stores it, then renders from the stored
//!   records; `--report-only` (or `--collect`) renders from the stored records without
//!   running, so its text and figures equal a full run's (the provenance line aside);
//! - `--plan` prints one JSON line per case (`{"id": .., "case": ..}`); `--shard I/N`
//!   (I 0-based, 0 <= I < N) runs the cases k with k % N == I that are not stored yet;
//!   `--collect` names the missing cases (exit 2) or renders.
//!
//! Rendering writes the figures, REPORT.md (the provenance line of the render, the line
//! naming the commits the cases were computed at ([`CasesComputed`]), the section, the claims
//! table, the cost table) and summary.json (`findings`: the serialised findings; `claims`;
//! `cost` per case; `cases_computed`: the cases by commit). Findings must not depend on [`Cost`]: wall times differ between processes,
//! and findings are compared bit for bit across shards. Curves that only figures draw may be
//! `#[serde(skip)]` in the findings (their data are the figures' CSV files).
//!
//! Shared pieces: [`Figure`] (wraps `flipmhd::output::figures`), [`Table`] (Markdown and CSV),
//! [`format`] (fixed, percentages, "value ± error", the bound "< 3e-6" for a value below twice
//! its error), [`fit`] (least squares with standard errors), [`sampled`] (time means, windows
//! with their band), [`Claim`] and [`claims_table`], [`run_case`] (the one place a case meets
//! `Simulation`), [`StudyError`] (input: exit 2; numerical trouble: exit 1).
//!
//! A new study: a folder with the five files, [`five_part_study!`] in its `mod.rs` (the name,
//! the title, whether `reproduce` runs it and, for a timed study, its [`Timing`]), and one line
//! `&Typed(name::X)` in `studies::STUDIES`. `contact` is the worked example.

mod claims;
mod driver;
mod error;
mod figure;
pub mod fit;
pub mod format;
mod method;
mod provenance;
mod record_json;
pub mod run_dir;
pub mod sampled;
mod simulate;
mod store;
mod table;

pub use claims::{claims_table, Agreement, Claim};
pub use driver::{Mode, Shard, Typed};
pub use error::StudyError;
pub use figure::{Figure, Measured};
pub use fit::log_slope;
pub use format::{fixed, signed_pct};
pub use method::Method;
pub use provenance::{provenance, CasesComputed, Computed};
pub use sampled::{log_crossing, trapezoid};
pub use simulate::{run_case, scenes_dir, simulation, CaseSpec, Run, Snapshot};
pub use store::{Cost, Done};
pub use table::Table;

/// `impl Study` for a study whose folder has the five parts as `plan::plan`, `run::run`,
/// `analysis::analyse`, `figures::figures` and `report::report`, with `Case`, `CaseResult` and
/// `Findings` in scope of the invoking `mod.rs`; `timing` is [`Timing::Shared`] unless given.
#[macro_export]
macro_rules! five_part_study {
    ($study:ident, name: $name:literal, title: $title:literal, paper: $paper:literal $(, timing: $timing:expr)? $(,)?) => {
        impl $crate::study::Study for $study {
            type Case = Case;
            type Result = CaseResult;
            type Findings = Findings;

            fn name(&self) -> &'static str {
                $name
            }

            fn title(&self) -> &'static str {
                $title
            }

            fn paper(&self) -> bool {
                $paper
            }

            fn plan(&self, options: &$crate::study::Options) -> Vec<Case> {
                plan::plan(options)
            }

            $(
                fn timing(&self) -> $crate::study::Timing {
                    $timing
                }
            )?

            fn run(&self, case: &Case, progress: bool) -> Result<CaseResult, $crate::study::StudyError> {
                run::run(case, progress)
            }

            fn analyse(&self, done: &[$crate::study::Done<Case, CaseResult>]) -> Findings {
                analysis::analyse(done)
            }

            fn figures(&self, findings: &Findings) -> Vec<$crate::study::Figure> {
                figures::figures(findings)
            }

            fn report(&self, findings: &Findings) -> $crate::study::Section {
                report::report(findings)
            }
        }
    };
}

use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;
use std::fmt::Debug;
use std::path::PathBuf;

/// The options a plan is made from.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// Reduced version (coarser or shorter) for CI and `reproduce --quick`.
    pub quick: bool,
}

/// Where and how a study runs.
#[derive(Clone, Debug)]
pub struct Context {
    /// Reduced version (coarser or shorter) for CI and `reproduce --quick`.
    pub quick: bool,
    /// The study's report directory.
    pub out: PathBuf,
    /// Show progress bars (on a terminal).
    pub progress: bool,
}

/// What a rendered study hands back (to `reproduce` and to tests).
pub struct Report {
    /// The study's REPORT.md section (Markdown; figures linked relative to the study folder).
    pub markdown: String,
    /// The contents of summary.json.
    pub summary: Value,
    pub claims: Vec<Claim>,
    /// The study's cases by the commit they were computed at.
    pub computed: CasesComputed,
}

/// What a study's `report` part writes: its REPORT.md section, its claims, and data tables
/// written beside it as `<name>.csv`.
#[derive(Debug, Default)]
pub struct Section {
    pub markdown: String,
    pub claims: Vec<Claim>,
    pub tables: Vec<(String, Table)>,
}

/// A planned case: serialisable (it is stored beside its result and printed by `--plan`)
/// and comparable (a stored result is reused only for an equal case).
pub trait StudyCase: Serialize + DeserializeOwned + PartialEq + Debug + Send + Sync {
    /// A stable id, unique in the plan, usable as a file name (`[a-z0-9_.-]`).
    fn id(&self) -> String;
}

/// How a study's cases are run, as far as their [`Cost`] is concerned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Timing {
    /// In parallel, each case on a machine shared with the others (the default).
    Shared,
    /// One case at a time on the whole thread pool, for a study whose subject is run time: a
    /// case is run again while its runs took less than `repeat_until_s` in all (at most
    /// `max_repeats` runs) and its fastest run's wall time kept, with its CPU time and the
    /// load average after it.
    Alone { repeat_until_s: f64, max_repeats: usize },
}

/// A study in five parts (see the module documentation).
pub trait Study: Sync {
    type Case: StudyCase;
    type Result: Serialize + DeserializeOwned + Send;
    /// What the report says, as data; serialised into summary.json.
    type Findings: Serialize;

    fn name(&self) -> &'static str;
    fn title(&self) -> &'static str;
    /// Whether `reproduce` runs it (the paper's studies) or only `study NAME` does.
    fn paper(&self) -> bool;
    fn plan(&self, options: &Options) -> Vec<Self::Case>;
    /// How the cases run ([`Timing::Shared`] unless the study measures run time).
    fn timing(&self) -> Timing {
        Timing::Shared
    }
    fn run(&self, case: &Self::Case, progress: bool) -> Result<Self::Result, StudyError>;
    /// The findings from every planned case, in plan order.
    fn analyse(&self, done: &[Done<Self::Case, Self::Result>]) -> Self::Findings;
    fn figures(&self, findings: &Self::Findings) -> Vec<Figure>;
    fn report(&self, findings: &Self::Findings) -> Section;
}

/// A study as the registry and the command line see it (object safe).
pub trait Entry: Sync {
    fn name(&self) -> &'static str;
    fn title(&self) -> &'static str;
    fn paper(&self) -> bool;
    /// The planned cases as (id, case as JSON).
    fn plan(&self, options: &Options) -> Result<Vec<(String, Value)>, StudyError>;
    /// Run in one mode; every mode but a shard renders and returns the report.
    fn execute(&self, ctx: &Context, mode: Mode) -> Result<Option<Report>, StudyError>;
}

/// Run every case of a study and render it (the plain `flipmhd study NAME`).
pub fn execute(study: &dyn Entry, ctx: &Context) -> Result<Report, StudyError> {
    let report = study.execute(ctx, Mode::All)?;
    Ok(report.expect("a full run renders its report"))
}
