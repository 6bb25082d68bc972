//! `stiff`: a stability map. Each stiff or extreme case runs with both methods and is reported
//! as completed or stopped (with the detector's message), with its conservation errors,
//! divergence and time steps: low Mach numbers (implicit pressure), low plasma beta (explicit
//! tension), large density contrast across a Rayleigh-Taylor interface, a cold plasma whose
//! internal energy is 1e-6 of the magnetic energy (where the Eq. 36 correction can drive
//! particle internal energies negative: counted), FLIP and PPM at material Courant numbers 1
//! and 2, and the Sod and Brio-Wu shock tubes against their exact or reference solutions with
//! the bulk artificial viscosity.

mod analysis;
mod figures;
mod plan;
mod report;
mod run;

pub use analysis::{Findings, Row};
pub use plan::{Case, Family, Method};
pub use run::CaseResult;

use crate::study::{Done, Figure, Options, Section, Study, StudyError};

/// The stiff-case study.
pub struct Stiff;

impl Study for Stiff {
    type Case = Case;
    type Result = CaseResult;
    type Findings = Findings;

    fn name(&self) -> &'static str {
        "stiff"
    }

    fn title(&self) -> &'static str {
        "Stiff and extreme cases: a stability map of FLIP and PPM"
    }

    fn paper(&self) -> bool {
        false
    }

    fn plan(&self, options: &Options) -> Vec<Case> {
        plan::plan(options)
    }

    fn run(&self, case: &Case, progress: bool) -> Result<CaseResult, StudyError> {
        run::run(case, progress)
    }

    fn analyse(&self, done: &[Done<Case, CaseResult>]) -> Findings {
        analysis::analyse(done)
    }

    fn figures(&self, findings: &Findings) -> Vec<Figure> {
        figures::figures(findings)
    }

    fn report(&self, findings: &Findings) -> Section {
        report::report(findings)
    }
}
