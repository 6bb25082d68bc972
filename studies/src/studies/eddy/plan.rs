//! The eddy cases: the four runs of the figures (both methods, both frames, the paper's mesh),
//! PPM's and FLIP's finer meshes in both frames, and the mesh sensitivity of the frame
//! comparison. A case runs both frames of each of its methods one after another, so that the
//! frame comparison is made inside the case and the wall times of its runs compare.

use crate::study::{CaseSpec, Options, StudyCase};
use serde::{Deserialize, Serialize};

/// One revolution of the eddy in the shipped scenes (2 pi / omega, their t_end).
pub const REVOLUTION: f64 = 12.5;
/// Snapshots of the four main runs: every quarter of a revolution. Each interior snapshot time
/// forces one short step, and the recorded heating dips on short steps, so keep them few.
pub const SNAPSHOTS: usize = 4;
/// Field lines per map: contours of A_z evenly spaced in the initial flux.
pub const FIELD_LINES: usize = 24;
/// Points of the common time grid on which histories are compared.
pub const TIME_GRID: usize = 501;
/// Most particles drawn per panel (and written to the figure's CSV).
pub const MAX_PARTICLES: usize = 2500;
/// The paper's time of peak FLIP heating (Fig. 15 caption).
pub const PAPER_PEAK_TIME: f64 = 7.5;

/// The two frames: name and scene file.
pub const FRAMES: [(&str, &str); 2] = [("stationary", "eddy.toml"), ("moving", "eddy_moving.toml")];

/// Meshes of one variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// Cells across of the four main runs.
    pub n: usize,
    /// PPM meshes of the resolution ladder (n first), in both frames.
    pub ladder: Vec<usize>,
    /// FLIP meshes of the resolution ladder (n first), in both frames. The finest rungs of the
    /// two ladders give the converged reference (Richardson) the accuracy per grid point is
    /// measured against.
    pub flip_ladder: Vec<usize>,
    /// Other meshes on which both methods run in both frames, to show how the frame
    /// comparison depends on the mesh.
    pub sensitivity: Vec<usize>,
}

impl Plan {
    /// The quick variant keeps the paper's 50 x 50 mesh and full revolution for the figures and
    /// the frame comparison (on coarser meshes FLIP's frame independence degrades, see the mesh
    /// sensitivity table) and shortens the ladders to three rungs (the fewest a Richardson
    /// estimate needs). The full ladders step by sqrt 2 to 200 x 200; each rung is its own
    /// case, so `--shard` spreads the costly 141 and 200 rungs over jobs.
    pub fn new(quick: bool) -> Plan {
        if quick {
            Plan { n: 50, ladder: vec![50, 71, 100], flip_ladder: vec![50, 71, 100], sensitivity: vec![32, 40] }
        } else {
            let ladder = vec![50, 71, 100, 141, 200];
            Plan { n: 50, ladder: ladder.clone(), flip_ladder: ladder, sensitivity: vec![32, 40, 71] }
        }
    }
}

pub use crate::study::Method;

/// What a case is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// Both methods on the paper's mesh, snapshots every quarter revolution: the figures.
    Main,
    /// PPM on a finer mesh of the resolution ladder.
    Ladder,
    /// FLIP on a finer mesh of the resolution ladder.
    Fine,
    /// Both methods on another mesh: the mesh sensitivity of the frame comparison.
    Sensitivity,
}

/// One case: a role on an n x n mesh.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub role: Role,
    pub n: usize,
    /// The plan the case belongs to (the quick plan's records never pass for the full one's).
    pub quick: bool,
}

impl StudyCase for Case {
    /// "main_n50", "ladder_ppm_n71", "fine_flip_n100", "quick_sensitivity_n32".
    fn id(&self) -> String {
        let role = match self.role {
            Role::Main => "main",
            Role::Ladder => "ladder_ppm",
            Role::Fine => "fine_flip",
            Role::Sensitivity => "sensitivity",
        };
        format!("{}{role}_n{}", if self.quick { "quick_" } else { "" }, self.n)
    }
}

impl Case {
    pub fn methods(&self) -> &'static [Method] {
        match self.role {
            Role::Main | Role::Sensitivity => &[Method::Flip, Method::Ppm],
            Role::Ladder => &[Method::Ppm],
            Role::Fine => &[Method::Flip],
        }
    }

    /// Snapshot times of the case's runs.
    pub fn snapshot_times(&self) -> Vec<f64> {
        match self.role {
            Role::Main | Role::Sensitivity => snapshot_times(self.n),
            Role::Ladder | Role::Fine => vec![REVOLUTION],
        }
    }

    /// The runs of the case in order: per method, the stationary then the moving frame.
    pub fn specs(&self) -> Vec<(Method, usize, CaseSpec)> {
        let times = self.snapshot_times();
        self.methods()
            .iter()
            .flat_map(|&m| (0..2).map(move |frame| (m, frame)))
            .map(|(m, frame)| (m, frame, spec(m, frame, self.n, &times)))
            .collect()
    }

    /// Whether the case keeps the heating history of its runs (for the heating figures).
    pub fn keeps_history(&self) -> bool {
        self.role != Role::Sensitivity
    }
}

fn spec(method: Method, frame: usize, n: usize, snapshots: &[f64]) -> CaseSpec {
    let (name, scene) = FRAMES[frame];
    let method = method.name();
    let list = snapshots.iter().map(|t| format!("{t:?}")).collect::<Vec<_>>().join(", ");
    CaseSpec::new(format!("{method} {name} {n}x{n}"), scene, &[])
        .with(format!("method.kind=\"{method}\""))
        .with(format!("mesh.nx={n}"))
        .with(format!("mesh.ny={n}"))
        .with(format!("output.snapshots=[{list}]"))
}

/// Snapshot times of an n x n run: the quarters of a revolution moved to the nearest time at
/// which the moving frame has carried the eddy a whole number of cells (U t / dy = n t / T for
/// U = Ly / T), so that shifting the moving run back needs no interpolation.
pub fn snapshot_times(n: usize) -> Vec<f64> {
    (0..=SNAPSHOTS).map(|k| (k as f64 * n as f64 / SNAPSHOTS as f64).round() * REVOLUTION / n as f64).collect()
}

/// The main runs, the sensitivity meshes, then the ladders' finer meshes from the coarsest
/// (PPM then FLIP on each), so that an interrupted run keeps the cheap rungs.
pub fn plan(options: &Options) -> Vec<Case> {
    let quick = options.quick;
    let p = Plan::new(quick);
    let case = |role, n| Case { role, n, quick };
    let mut meshes: Vec<usize> = p.ladder.iter().chain(&p.flip_ladder).copied().filter(|&m| m != p.n).collect();
    meshes.sort_unstable();
    meshes.dedup();
    let rungs = meshes.into_iter().flat_map(|m| {
        let ppm = p.ladder.contains(&m).then(|| case(Role::Ladder, m));
        let flip = p.flip_ladder.contains(&m).then(|| case(Role::Fine, m));
        ppm.into_iter().chain(flip)
    });
    std::iter::once(case(Role::Main, p.n)).chain(p.sensitivity.iter().map(|&m| case(Role::Sensitivity, m))).chain(rungs).collect()
}
