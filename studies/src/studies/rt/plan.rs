//! The rt cases: Table I at 30 x 15 (FLIP, PPM, the Lagrangean mesh without remap and, in the
//! full plan, FLIP with the exact inverse), rows 1-2 on finer meshes, the resistivity scan of
//! the 0.60 row, and the runs of Figs. 5-8.

use crate::study::{CaseSpec, Options, StudyCase};
use serde::{Deserialize, Serialize};

/// Atwood number of rho 1 : 4.
pub const ATWOOD: f64 = 0.6;
/// Table I rows: (kA)^2 / kg, and the paper's computed growth rates.
pub const ROWS: [f64; 4] = [0.0, 0.1675, 0.60, 0.62];
pub const PAPER: [f64; 4] = [0.76, 0.61, 0.098, 0.072];
pub const PAPER_THEORY: [&str; 4] = ["0.774", "0.656", "0.0852 (k')", "0.0"];
/// Figs. 5-8: kA / sqrt(kg) = 0.512, i.e. (kA)^2/kg = 0.262.
pub const KA: f64 = 0.512;
pub const FIG_FIELD: f64 = 0.262;
/// Initial interface velocity (units of sqrt(g/k)) of the figure runs: large enough that the
/// spike forms by kAt = 4.67 and the Lagrangean mesh is strongly distorted, but still convex,
/// at kAt = 2.8.
/// (From the exact start, 0.06 lets PPM's Lagrangean mesh lose convexity at t = 5.25, kAt = 2.69.)
pub const FIG_AMPLITUDE: f64 = 0.05;
/// The time step of every rt run here (dt_max of rt.toml; the material Courant limit is larger).
pub const FIG_DT: f64 = 0.05;
/// How the growth runs start and end, and the fixed window the study used to fit them.
/// Table I's rows 1-2 start from an interface velocity 1e-6 sqrt(g/k) and run to t = 16,
/// rows 3-4 from 1e-8 to t = 40: long enough that the window the analysis fits (from where a
/// perfect run of the discretisation has settled on its fastest mode to the end of the linear
/// phase, see `analysis`) is not cut short by the start-up transient. The fixed windows
/// [4, 8] and [12, 24] of the former study are kept as named readings beside it. The
/// resistivity scan keeps its start 1e-6, end 24 and fixed window [12, 24] (no discrete
/// theory covers a physical resistivity), its eta = 0 point included.
pub const FAST: Growth = Growth { amplitude: 1e-6, t_end: 16.0, fixed: [4.0, 8.0], sample: 0.25 };
pub const SLOW: Growth = Growth { amplitude: 1e-8, t_end: 40.0, fixed: [12.0, 24.0], sample: 0.5 };
pub const SCAN: Growth = Growth { amplitude: 1e-6, t_end: 24.0, fixed: [12.0, 24.0], sample: 0.5 };
/// The end of the linear phase: where sqrt(enstrophy) first exceeds this (at 30 x 15).
pub const LINEAR_LIMIT: f64 = 0.05;
/// The base mesh of Table I.
pub const NX: usize = 30;

/// A start amplitude, the end time, and the fixed fit window [t0, t1] of a class of growth runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Growth {
    pub amplitude: f64,
    pub t_end: f64,
    pub fixed: [f64; 2],
    /// Snapshot interval of a Table I run (for the enstrophy of the mode across y).
    pub sample: f64,
}

/// The whole step (of dt = 0.05) nearest t.
pub fn whole_step(t: f64) -> f64 {
    (t / FIG_DT).round() * FIG_DT
}

/// Fig. 7-8 time: the whole step nearest kAt = 2.8.
pub fn t_fig7() -> f64 {
    whole_step(2.8 / KA)
}

/// Fig. 6 time: the whole step nearest kAt = 4.67 (a short step landing on an output time
/// costs FLIP a visible energy error, measured by the `short_step` case).
pub fn t_fig6() -> f64 {
    whole_step(4.67 / KA)
}

/// How a run moves the fluid through the mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Variant {
    /// FLIP with the lumped inverse (Eq. 24).
    Flip,
    /// PPM remap.
    Ppm,
    /// A Lagrangean mesh, no remap (the PPM back end without its remap).
    Lag,
    /// FLIP with the exact inverse (least-norm solution of Eq. 21).
    Exact,
}

impl Variant {
    pub fn name(self) -> &'static str {
        match self {
            Variant::Flip => "flip",
            Variant::Ppm => "ppm",
            Variant::Lag => "lag",
            Variant::Exact => "exact",
        }
    }

    /// The back end it runs on.
    pub fn kind(self) -> &'static str {
        match self {
            Variant::Flip | Variant::Exact => "flip",
            Variant::Ppm | Variant::Lag => "ppm",
        }
    }
}

/// What a case is for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Purpose {
    /// Table I row `row` (0-based) on an nx x nx/2 mesh.
    Table { row: usize },
    /// The 0.60 row with a physical resistivity.
    Eta { eta: f64 },
    /// The runs of Figs. 5-8 (snapshots kept).
    Figure,
    /// The Fig. 6 run ended at kAt = 4.67 exactly, with a short last step.
    ShortStep,
    /// The Lagrangean FLIP run continued until its mesh fails.
    LagFailure,
}

/// One run of the rt scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub purpose: Purpose,
    pub variant: Variant,
    /// Lagrangean mesh (no convection); the `lag` variant and the Fig. 8 runs.
    pub lagrangean: bool,
    /// (kA)^2 / kg.
    pub field: f64,
    /// Initial interface velocity in units of sqrt(g/k).
    pub amplitude: f64,
    pub t_end: f64,
    pub nx: usize,
    pub ny: usize,
    /// Snapshot times kept (the figure runs).
    pub snapshots: Vec<f64>,
}

impl StudyCase for Case {
    /// "table_flip_0_30", "eta_ppm_0.1", "eta_exact_0.01", "fig_flip_lag" (figure runs by back
    /// end: "fig_ppm_lag" is the Lagrangean mesh without remap), "short_step".
    fn id(&self) -> String {
        let v = self.variant.name();
        match self.purpose {
            Purpose::Table { row } => format!("table_{v}_{row}_{}", self.nx),
            Purpose::Eta { eta } => format!("eta_{v}_{eta}"),
            Purpose::Figure => format!("fig_{}{}", self.variant.kind(), if self.lagrangean { "_lag" } else { "" }),
            Purpose::ShortStep => "short_step".into(),
            Purpose::LagFailure => "lag_failure".into(),
        }
    }
}

impl Case {
    /// The scene file and overrides of this case.
    pub fn spec(&self) -> CaseSpec {
        let snapshots: Vec<String> = self.snapshots.iter().map(|t| format!("{t:?}")).collect();
        let mut s = CaseSpec::new(self.id(), "rt.toml", &[])
            .with(format!("method.kind=\"{}\"", self.variant.kind()))
            .with(format!("scene.params.field={:?}", self.field))
            .with(format!("scene.params.amplitude={:?}", self.amplitude))
            .with(format!("scene.t_end={:?}", self.t_end))
            .with(format!("mesh.nx={}", self.nx))
            .with(format!("mesh.ny={}", self.ny))
            .with(format!("output.snapshots=[{}]", snapshots.join(", ")));
        if self.lagrangean {
            s = s.with("mesh.motion=\"lagrangean\"");
        }
        if self.variant == Variant::Exact {
            s = s.with("method.inverse=\"exact\"");
        }
        if let Purpose::Eta { eta } = self.purpose {
            s = s.with(format!("physics.eta={eta:?}"));
        }
        s
    }

    /// The class of a growth run: [`FAST`] for rows 1-2, [`SLOW`] for rows 3-4, [`SCAN`] for
    /// the resistivity scan.
    pub fn growth(&self) -> Growth {
        match self.purpose {
            Purpose::Table { row } if row < 2 => FAST,
            Purpose::Table { .. } => SLOW,
            _ => SCAN,
        }
    }
}

/// A Table I or resistivity run: its class sets amplitude and end time; a Table I run keeps
/// a snapshot every [`Growth::sample`] for the enstrophy of its mode.
/// The mesh without remap (fitted on the fixed window only) ends with the fixed window: past
/// it the spurious growth of rows 3-4 tangles the Lagrangean mesh and the step collapses.
fn growth(purpose: Purpose, variant: Variant, field: f64, class: Growth, nx: usize) -> Case {
    let t_end = if variant == Variant::Lag { class.fixed[1] } else { class.t_end };
    let samples = if matches!(purpose, Purpose::Table { .. }) { (t_end / class.sample).round() as usize } else { 0 };
    let snapshots = if samples > 0 { (0..=samples).map(|k| k as f64 * class.sample).collect() } else { Vec::new() };
    Case { purpose, variant, lagrangean: variant == Variant::Lag, field, amplitude: class.amplitude, t_end, nx, ny: nx / 2, snapshots }
}

/// A run of Figs. 5-8: kA = 0.512 from the larger amplitude, to Fig. 6's time (Eulerian) or
/// Fig. 7's (Lagrangean), with the snapshots the figures draw.
fn figure(purpose: Purpose, variant: Variant, lagrangean: bool) -> Case {
    let (t7, t6) = (t_fig7(), t_fig6());
    Case {
        purpose,
        variant,
        lagrangean,
        field: FIG_FIELD,
        amplitude: FIG_AMPLITUDE,
        t_end: if lagrangean { t7 } else { t6 },
        nx: NX,
        ny: NX / 2,
        snapshots: if lagrangean { vec![0.0, t7] } else { vec![0.0, t7, t6] },
    }
}

/// The resolutions of rows 1-2.
pub fn resolutions(options: &Options) -> Vec<usize> {
    if options.quick {
        vec![30, 60]
    } else {
        vec![30, 60, 120]
    }
}

/// Every case, in the legacy study's order.
pub fn plan(options: &Options) -> Vec<Case> {
    let quick = options.quick;
    let variants: &[Variant] =
        if quick { &[Variant::Flip, Variant::Ppm, Variant::Lag] } else { &[Variant::Flip, Variant::Ppm, Variant::Lag, Variant::Exact] };
    let mut cases = Vec::new();
    for (r, &f) in ROWS.iter().enumerate() {
        for &v in variants {
            cases.push(growth(Purpose::Table { row: r }, v, f, if r < 2 { FAST } else { SLOW }, NX));
        }
    }
    for n in resolutions(options).into_iter().filter(|&n| n != NX) {
        for (r, &f) in ROWS.iter().enumerate().take(2) {
            for v in [Variant::Flip, Variant::Ppm] {
                cases.push(growth(Purpose::Table { row: r }, v, f, FAST, n));
            }
        }
    }
    for &eta in etas(options, Variant::Flip) {
        for v in [Variant::Flip, Variant::Ppm] {
            cases.push(growth(Purpose::Eta { eta }, v, ROWS[2], SCAN, NX));
        }
    }
    for &eta in etas(options, Variant::Exact) {
        cases.push(growth(Purpose::Eta { eta }, Variant::Exact, ROWS[2], SCAN, NX));
    }
    cases.push(figure(Purpose::Figure, Variant::Flip, false));
    cases.push(figure(Purpose::Figure, Variant::Ppm, false));
    cases.push(figure(Purpose::Figure, Variant::Flip, true));
    cases.push(figure(Purpose::Figure, Variant::Lag, true));
    let short = figure(Purpose::ShortStep, Variant::Flip, false);
    cases.push(Case { t_end: 4.67 / KA, snapshots: Vec::new(), ..short });
    let fail = figure(Purpose::LagFailure, Variant::Flip, true);
    cases.push(Case { t_end: 12.0, snapshots: Vec::new(), ..fail });
    cases
}

/// The resistivities of the scan, eta = 0 first: FLIP and PPM share one list; the exact
/// inverse its own (full plan only).
pub fn etas(options: &Options, variant: Variant) -> &'static [f64] {
    match (variant, options.quick) {
        (Variant::Exact, true) => &[],
        (Variant::Exact, false) => &[0.0, 0.003, 0.01, 0.03],
        (_, true) => &[0.0, 0.03, 0.1, 0.2, 0.4],
        (_, false) => &[0.0, 0.01, 0.03, 0.1, 0.2, 0.4],
    }
}
