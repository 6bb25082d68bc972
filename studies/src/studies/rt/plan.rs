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
/// Table I runs: amplitude and fit window [t0, t1]. The fast rows (1-2) start at 1e-4 and are
/// fitted on [4, 8]; the slow rows (3-4, and the resistivity scan) start at 1e-6 and are fitted
/// on [12, 24]. Every window also ends where sqrt(enstrophy) first exceeds [`LINEAR_LIMIT`]
/// (the end of the linear phase at 30 x 15; it only shortens the fastest resistive runs).
pub const FAST: Window = Window { amplitude: 1e-4, t0: 4.0, t1: 8.0 };
pub const SLOW: Window = Window { amplitude: 1e-6, t0: 12.0, t1: 24.0 };
pub const LINEAR_LIMIT: f64 = 0.05;
/// The base mesh of Table I.
pub const NX: usize = 30;

/// A start amplitude and the fit window that goes with it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Window {
    pub amplitude: f64,
    pub t0: f64,
    pub t1: f64,
}

impl Window {
    /// The window of a row class: fast for rows 1-2.
    pub fn of(fast: bool) -> Window {
        if fast {
            FAST
        } else {
            SLOW
        }
    }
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

    /// Whether the run is one of the fast rows (1-2), fitted on [`FAST`].
    pub fn fast(&self) -> bool {
        matches!(self.purpose, Purpose::Table { row } if row < 2)
    }
}

/// A Table I or resistivity run: the window of its row class sets amplitude and end time.
fn growth(purpose: Purpose, variant: Variant, field: f64, fast: bool, nx: usize) -> Case {
    let w = Window::of(fast);
    Case {
        purpose,
        variant,
        lagrangean: variant == Variant::Lag,
        field,
        amplitude: w.amplitude,
        t_end: w.t1 + if fast { 1.0 } else { 0.0 },
        nx,
        ny: nx / 2,
        snapshots: Vec::new(),
    }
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
            cases.push(growth(Purpose::Table { row: r }, v, f, r < 2, NX));
        }
    }
    for n in resolutions(options).into_iter().filter(|&n| n != NX) {
        for (r, &f) in ROWS.iter().enumerate().take(2) {
            for v in [Variant::Flip, Variant::Ppm] {
                cases.push(growth(Purpose::Table { row: r }, v, f, true, n));
            }
        }
    }
    for &eta in etas(options, Variant::Flip) {
        for v in [Variant::Flip, Variant::Ppm] {
            cases.push(growth(Purpose::Eta { eta }, v, ROWS[2], false, NX));
        }
    }
    for &eta in etas(options, Variant::Exact) {
        cases.push(growth(Purpose::Eta { eta }, Variant::Exact, ROWS[2], false, NX));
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

/// The resistivities of the scan: FLIP and PPM share one list; the exact inverse its own
/// (full plan only).
pub fn etas(options: &Options, variant: Variant) -> &'static [f64] {
    match (variant, options.quick) {
        (Variant::Exact, true) => &[],
        (Variant::Exact, false) => &[0.003, 0.01, 0.03],
        (_, true) => &[0.03, 0.1, 0.2, 0.4],
        (_, false) => &[0.01, 0.03, 0.1, 0.2, 0.4],
    }
}
