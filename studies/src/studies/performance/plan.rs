//! The performance cases: each a scene, a back end, a mesh and a thread count, run for a fixed
//! number of steps (the cost per step) or to the scene's end (time to accuracy).

use crate::studies::work_precision;
use crate::study::{CaseSpec, Options, StudyCase};
use serde::{Deserialize, Serialize};

/// The field loop's measurement time (the "to t = 1.9": 1.9 n cells moved in x, not a
/// whole number on the ladder, so FLIP's particles are not back at their starting offsets).
pub const LOOP_T: f64 = 1.9;

/// The whole-step scene of the benchmarks (`studies/benches/step.rs`): a uniform flow at
/// (0.7, 0.3) with the oblique in-plane field (0.05, 0.02) in a periodic unit box, so that
/// every transfer, the projection and the implicit pressure solve do their full work.
///
/// The uniform flow solves its implicit pressure directly (a numeric factorisation every step):
/// there the default iteration would start at its answer (p* = p^n) and do no work, which
/// would flatter the phase table; the moving flows (field loop, eddy, wave) iterate.
const UNIFORM_SETS: [&str; 5] = [
    "scene.params.velocity=[0.7, 0.3, 0.0]",
    "scene.params.field=[0.05, 0.02, 0.0]",
    "scene.t_end=1e9",
    "output.snapshots=[]",
    "method.pressure_solve=\"direct\"",
];

/// What a case measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// The benchmarks' uniform flow on an n x n mesh, a fixed number of steps: the phase
    /// table, the cost exponent, the speed-up and the throughput.
    Scaling,
    /// The field loop on n x n/2 to t = 1.9: its wall time and the magnetic energy kept.
    FieldLoop,
    /// The same with the implicit pressure solved directly every step (the solve before
    /// session 5), run right after it: the before and after of the iteration.
    FieldLoopDirect,
    /// The oblique linear Alfven wave on n x n/2 for one period (work-precision's set-up): its
    /// wall time and error norm.
    AlfvenOblique,
    /// The confined eddy on 50 x 50, stationary frame, a fixed number of steps.
    Eddy,
    /// The same in the moving frame.
    EddyMoving,
    /// A machine probe, no scene: a compute-bound loop (a recurrence on an array that stays in
    /// cache) over a fixed amount of work, on 1 or 2 threads: the speed-up the machine's second
    /// thread can give arithmetic.
    ComputeProbe,
    /// A machine probe: a memory-bound loop (the triad a = b + s c over arrays far larger than
    /// the caches), the speed-up a second thread can give streaming.
    StreamProbe,
}

impl Family {
    pub fn key(self) -> &'static str {
        match self {
            Family::Scaling => "scaling",
            Family::FieldLoop => "field_loop",
            Family::FieldLoopDirect => "field_loop_direct",
            Family::AlfvenOblique => "alfven_oblique",
            Family::Eddy => "eddy",
            Family::EddyMoving => "eddy_moving",
            Family::ComputeProbe => "compute_probe",
            Family::StreamProbe => "stream_probe",
        }
    }

    /// A machine probe (no scene, no method).
    pub fn probe(self) -> bool {
        matches!(self, Family::ComputeProbe | Family::StreamProbe)
    }

    /// What a machine probe's loop is bound by, for the report ("" for the scenes).
    pub fn probe_kind(self) -> &'static str {
        match self {
            Family::ComputeProbe => "compute-bound",
            Family::StreamProbe => "memory-bound",
            _ => "",
        }
    }

    /// The mesh (nx, ny) of resolution n.
    pub fn mesh(self, n: usize) -> (usize, usize) {
        match self {
            Family::Scaling | Family::Eddy | Family::EddyMoving => (n, n),
            Family::ComputeProbe | Family::StreamProbe => (n, 1),
            Family::FieldLoop | Family::FieldLoopDirect | Family::AlfvenOblique => (n, n / 2),
        }
    }
}

/// A convection back end.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    Flip,
    Ppm,
}

impl Method {
    pub fn key(self) -> &'static str {
        match self {
            Method::Flip => "flip",
            Method::Ppm => "ppm",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Method::Flip => "FLIP (9 particles per cell)",
            Method::Ppm => "PPM",
        }
    }
}

/// One timed run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub family: Family,
    /// The back end (for a machine probe, none: Flip, not shown in its id).
    pub method: Method,
    /// Cells along x (the mesh is [`Family::mesh`]); a probe's array length.
    pub n: usize,
    /// Threads of the pool the case runs on.
    pub threads: usize,
    /// Steps timed after one untimed warm-up step; None: the whole run to the scene's end,
    /// every step timed.
    pub steps: Option<usize>,
    /// The plan the case belongs to (the quick plan's records never pass for the full one's).
    pub quick: bool,
    /// The round of a repeated case (the eddy's FLIP and PPM runs alternate in [`EDDY_ROUNDS`]
    /// rounds, the field loop's target rungs in [`LOOP_ROUNDS`]); 0 for the others.
    #[serde(default)]
    pub round: usize,
}

/// Rounds of the eddy cases: FLIP and PPM run one after the other in each, so that their ratio
/// is taken between runs in the same window and its error is the spread between rounds (the
/// host's speed wanders by up to ~25% between runs, far more than the steps of one run vary).
pub const EDDY_ROUNDS: usize = 5;

/// Rounds of the field-loop rungs that the targets name (64 x 32 and 128 x 64): one run of a
/// rung gave PPM 128 x 64 in 5.66 s and, on the same code, 3.68 s in the next study, so a
/// target's wall time is the mean over rounds with the error of their spread.
pub const LOOP_ROUNDS: usize = 3;

/// The field-loop rungs run in [`LOOP_ROUNDS`] rounds (in the quick plan its top rung, in 2).
fn loop_target_rungs(quick: bool) -> (&'static [usize], usize) {
    if quick {
        (&[32], 2)
    } else {
        (&[64, 128], LOOP_ROUNDS)
    }
}

impl StudyCase for Case {
    /// "scaling_flip_n256_2t", "quick_field_loop_ppm_n32_2t", "eddy_ppm_n50_1t_r3",
    /// "compute_probe_n16384_2t_r1".
    fn id(&self) -> String {
        let q = if self.quick { "quick_" } else { "" };
        let r = if self.round > 0 { format!("_r{}", self.round) } else { String::new() };
        let method = if self.family.probe() { String::new() } else { format!("_{}", self.method.key()) };
        format!("{q}{}{method}_n{}_{}t{r}", self.family.key(), self.n, self.threads)
    }
}

impl Case {
    /// The scene file and overrides of this case (none for a machine probe).
    pub fn spec(&self) -> Option<CaseSpec> {
        (!self.family.probe()).then(|| self.scene())
    }

    fn scene(&self) -> CaseSpec {
        let label = self.id();
        let (nx, ny) = self.family.mesh(self.n);
        let kind = format!("method.kind=\"{}\"", self.method.key());
        let mesh = [format!("mesh.nx={nx}"), format!("mesh.ny={ny}")];
        let spec = match self.family {
            Family::AlfvenOblique => {
                // Work-precision's rung n (dt_max scaled with the cell), so both studies time one set-up.
                let method = if self.method == Method::Flip { work_precision::Method::Flip } else { work_precision::Method::Ppm };
                let rung = work_precision::Case {
                    problem: work_precision::Problem::AlfvenOblique,
                    method,
                    n: self.n,
                    quick: false,
                    time_step: None,
                };
                let mut s = rung.spec();
                s.label = label;
                return s;
            }
            Family::Scaling => CaseSpec::new(label, "uniform.toml", &UNIFORM_SETS),
            Family::FieldLoop => {
                CaseSpec::new(label, "field_loop.toml", &[format!("scene.t_end={LOOP_T:?}").as_str(), "output.snapshots=[]"])
            }
            Family::FieldLoopDirect => CaseSpec::new(
                label,
                "field_loop.toml",
                &[format!("scene.t_end={LOOP_T:?}").as_str(), "output.snapshots=[]", "method.pressure_solve=\"direct\""],
            ),
            // A fixed number of steps, past the scene's one revolution if need be.
            Family::Eddy => CaseSpec::new(label, "eddy.toml", &["output.snapshots=[]", "scene.t_end=1e3"]),
            Family::EddyMoving => CaseSpec::new(label, "eddy_moving.toml", &["output.snapshots=[]", "scene.t_end=1e3"]),
            Family::ComputeProbe | Family::StreamProbe => unreachable!("a machine probe has no scene (Case::spec)"),
        };
        mesh.into_iter().chain([kind]).fold(spec, |s, set| s.with(set))
    }
}

/// Steps timed per scaling case: about the same work at every size (fewer at the largest,
/// where one FLIP step moves 9.4 M particles), never fewer than two.
fn scaling_steps(n: usize) -> usize {
    match n {
        0..=32 => 4,
        33..=64 => 100,
        65..=128 => 40,
        129..=256 => 10,
        257..=512 => 4,
        _ => 2,
    }
}

/// Rounds of the machine probes, each on 1 then 2 threads.
pub const PROBE_ROUNDS: usize = 3;

/// The probes' array lengths and repetitions: the compute-bound one's array stays in the L2
/// cache (512 KiB); the streaming one's three arrays (3 x 64 MiB) are far beyond the caches.
/// Each takes about a second on one thread (1.5 ms and 14.5 ms a repetition here).
pub fn probe_size(family: Family, quick: bool) -> (usize, usize) {
    match (family, quick) {
        (Family::ComputeProbe, false) => (1 << 16, 600),
        (Family::ComputeProbe, true) => (1 << 12, 8),
        (_, false) => (1 << 23, 40),
        (_, true) => (1 << 16, 4),
    }
}

/// The machine probes: each on 1 and on 2 threads, in rounds.
fn probes(quick: bool) -> Vec<Case> {
    let rounds = if quick { 1 } else { PROBE_ROUNDS };
    let mut cases = Vec::new();
    for round in 0..rounds {
        for family in [Family::ComputeProbe, Family::StreamProbe] {
            let (n, reps) = probe_size(family, quick);
            for threads in [1, 2] {
                cases.push(Case { family, method: Method::Flip, n, threads, steps: Some(reps), quick, round });
            }
        }
    }
    cases
}

/// Every case: the machine probes, the scaling ladder on 1 and 2 threads, the eddy pair on 1
/// and 2 threads, and the time-to-accuracy ladders on 2 threads (the machine's cores).
pub fn plan(options: &Options) -> Vec<Case> {
    let quick = options.quick;
    let methods = [Method::Flip, Method::Ppm];
    let sizes: &[usize] = if quick { &[16, 32] } else { &[64, 128, 256, 512, 1024] };
    let mut cases = probes(quick);
    for &method in &methods {
        for &n in sizes {
            for threads in [1, 2] {
                cases.push(Case { family: Family::Scaling, method, n, threads, steps: Some(scaling_steps(n)), quick, round: 0 });
            }
        }
    }
    let (eddy_steps, rounds) = if quick { (3, 2) } else { (200, EDDY_ROUNDS) };
    for round in 0..rounds {
        for family in [Family::Eddy, Family::EddyMoving] {
            for threads in [1, 2] {
                for &method in &methods {
                    let n = if quick { 16 } else { 50 };
                    cases.push(Case { family, method, n, threads, steps: Some(eddy_steps), quick, round });
                }
            }
        }
    }
    let ladder: &[usize] = if quick { &[16, 32] } else { &[32, 64, 128, 256] };
    for family in [Family::FieldLoop, Family::AlfvenOblique] {
        for &method in &methods {
            for &n in ladder {
                cases.push(Case { family, method, n, threads: 2, steps: None, quick, round: 0 });
                if family == Family::FieldLoop {
                    cases.push(Case { family: Family::FieldLoopDirect, method, n, threads: 2, steps: None, quick, round: 0 });
                }
            }
        }
    }
    let (rungs, rounds) = loop_target_rungs(quick);
    for round in 1..rounds {
        for &n in rungs {
            for &method in &methods {
                cases.push(Case { family: Family::FieldLoop, method, n, threads: 2, steps: None, quick, round });
            }
        }
    }
    cases
}
