//! Findings of the eddy study (no I/O): the main runs' numbers, the frame comparison, the
//! symmetry errors, the mesh sensitivity and the accuracy per grid point. Wall times are the
//! runs' cost and stay out of the serialised findings.

use super::maps::Maps;
use super::plan::{Case, Method, Plan, Role, FRAMES, SNAPSHOTS, TIME_GRID};
use super::run::{CaseResult, FlipSetup, RunNumbers, RunStats};
use super::yardstick::{self, Estimate, Reference};
use crate::study::Done;
use serde::Serialize;

/// The four main runs' numbers.
#[derive(Clone, Debug, Serialize)]
pub struct MainRuns {
    pub flip_stationary: RunNumbers,
    pub flip_moving: RunNumbers,
    pub ppm_stationary: RunNumbers,
    pub ppm_moving: RunNumbers,
}

/// One method's frame comparison on the paper's mesh.
#[derive(Clone, Debug, Serialize)]
pub struct FrameFindings {
    pub ohmic_peak_moving_over_stationary: f64,
    pub ohmic_peak_relative_difference: f64,
    pub ohmic_total_relative_difference: f64,
    pub ohmic_history_l2: f64,
    pub frame_difference_vorticity: f64,
    pub frame_difference_b: f64,
    pub frame_difference_delta_az: f64,
    pub frame_difference_delta_az_half: f64,
    pub frame_difference_vorticity_half: f64,
    pub frame_difference_b_half: f64,
}

/// The frame comparison of one mesh: both methods, both frames.
#[derive(Clone, Debug, Serialize)]
pub struct FrameStats {
    pub n: usize,
    /// Relative difference moving vs stationary of the peak heating, FLIP and PPM.
    pub peak_diff: [f64; 2],
    /// Frame differences at t = T (vorticity, B, delta A_z), FLIP and PPM.
    pub fd: [[f64; 3]; 2],
    /// Symmetry errors of the moving runs at t = T (vorticity, B), FLIP and PPM.
    pub sym: [[f64; 2]; 2],
}

impl FrameStats {
    /// From a case's runs FLIP stationary, FLIP moving, PPM stationary, PPM moving.
    fn of(r: &CaseResult) -> FrameStats {
        let st = &r.runs;
        let at_end = |k: usize| r.pairs[k].frame_difference.last().copied().unwrap_or([f64::NAN; 3]);
        let moving = |k: usize| [st[k].numbers.symmetry_error_vorticity, st[k].numbers.symmetry_error_b];
        FrameStats {
            n: st[0].numbers.n,
            peak_diff: [
                st[1].numbers.ohmic_peak / st[0].numbers.ohmic_peak - 1.0,
                st[3].numbers.ohmic_peak / st[2].numbers.ohmic_peak - 1.0,
            ],
            fd: [at_end(0), at_end(1)],
            sym: [moving(1), moving(3)],
        }
    }
}

/// The quantities measured on every rung of the resolution ladders: key (as in
/// [`RunNumbers`]) and name. Each has its own reference.
pub const QUANTITIES: [(&str, &str); 4] = [
    ("ohmic_total", "total heat Q = ∫H dt"),
    ("e_mag_gain_mean", "time-mean field-energy gain"),
    ("ohmic_peak", "peak heating H"),
    ("ohmic_peak_time", "time of peak heating"),
];
/// The quantities that define accuracy in the grid-points comparison (Sec. V): the total heat
/// and the field-energy gain, both lowered by numerical diffusion.
pub const ACCURACY: [usize; 2] = [0, 1];

/// Quantity `k` of [`QUANTITIES`] of a run.
pub fn quantity(n: &RunNumbers, k: usize) -> f64 {
    match k {
        0 => n.ohmic_total,
        1 => n.e_mag_gain_mean,
        2 => n.ohmic_peak,
        _ => n.ohmic_peak_time,
    }
}

/// A rung of a resolution ladder.
#[derive(Clone, Debug, Serialize)]
pub struct LadderRung {
    #[serde(flatten)]
    pub numbers: RunNumbers,
    /// Relative L2 difference of H(t) and e_mag(t) against the finest rung of the same ladder
    /// (whether the histories converge pointwise).
    pub ohmic_history_l2_vs_finest: f64,
    pub e_mag_history_l2_vs_finest: f64,
    /// Wall time (s; cost).
    #[serde(skip)]
    pub wall_s: f64,
}

fn rungs(stats: &[&RunStats]) -> Vec<LadderRung> {
    let finest = stats.last().expect("a ladder has rungs");
    stats
        .iter()
        .map(|s| LadderRung {
            numbers: s.numbers.clone(),
            ohmic_history_l2_vs_finest: history_difference(&s.ohmic_on_grid, &finest.ohmic_on_grid),
            e_mag_history_l2_vs_finest: history_difference(&s.e_mag_on_grid, &finest.e_mag_on_grid),
            wall_s: s.wall_s,
        })
        .collect()
}

/// One accuracy quantity of one frame against its reference: FLIP's distance on the paper's
/// mesh, PPM's on each rung, and the mesh on which PPM's distance falls to FLIP's.
#[derive(Clone, Debug, Serialize)]
pub struct Accuracy {
    pub quantity: String,
    pub reference: f64,
    pub reference_converged: bool,
    pub flip_distance: f64,
    /// FLIP's distance over the reference value.
    pub flip_distance_relative: f64,
    /// Whether FLIP's distance exceeds the reference's uncertainty (else the yardstick cannot
    /// tell FLIP's error apart from its own).
    pub flip_distance_resolved: bool,
    pub ppm_distance: Vec<f64>,
    /// Cells across on which PPM reaches FLIP's distance (log-log between rungs; the coarsest
    /// rung if PPM is already there); `None`: beyond the ladder.
    pub needed_mesh: Option<f64>,
    pub needed_grid_point_ratio: Option<f64>,
    /// The needed mesh with the reference moved down and up by its uncertainty (`None`
    /// inside: beyond the ladder).
    pub needed_mesh_range: [Option<f64>; 2],
}

impl Accuracy {
    /// Whether this quantity can count grid points: its reference converged and FLIP's
    /// distance from it exceeds the reference's uncertainty.
    pub fn counts(&self) -> bool {
        self.reference_converged && self.flip_distance_resolved
    }
}

fn accuracy(r: &Reference, flip: &RunNumbers, ppm: &[LadderRung], k: usize, base: f64) -> Accuracy {
    let d = (quantity(flip, k) - r.value).abs();
    let ns: Vec<usize> = ppm.iter().map(|p| p.numbers.n).collect();
    let values: Vec<f64> = ppm.iter().map(|p| quantity(&p.numbers, k)).collect();
    let needed = yardstick::needed_mesh(&ns, &values, r.value, d);
    let moved = |sign: f64| {
        let v = r.value + sign * r.uncertainty;
        yardstick::needed_mesh(&ns, &values, v, (quantity(flip, k) - v).abs())
    };
    Accuracy {
        needed_mesh_range: [moved(-1.0), moved(1.0)],
        quantity: QUANTITIES[k].0.to_string(),
        reference: r.value,
        reference_converged: r.converged,
        flip_distance: d,
        flip_distance_relative: d / r.value.abs(),
        flip_distance_resolved: d > r.uncertainty,
        ppm_distance: values.iter().map(|q| (q - r.value).abs()).collect(),
        needed_mesh: needed,
        needed_grid_point_ratio: needed.map(|n| (n / base).powi(2)),
    }
}

/// One frame of the resolution ladders.
#[derive(Clone, Debug, Serialize)]
pub struct Ladder {
    /// FLIP's and PPM's rungs, the paper's mesh first.
    pub flip: Vec<LadderRung>,
    pub ppm: Vec<LadderRung>,
    /// Per accuracy quantity ([`ACCURACY`]).
    pub accuracy: Vec<Accuracy>,
    /// The mesh PPM needs for FLIP's accuracy in every accuracy quantity that counts
    /// ([`Accuracy::counts`]; the largest of them) and its grid points over the paper's mesh;
    /// `None`: beyond the ladder, or no quantity counts.
    pub needed_mesh: Option<f64>,
    pub needed_grid_point_ratio: Option<f64>,
    /// The quantities that count.
    pub needed_from: Vec<String>,
    /// The rungs' heating histories (figures only).
    #[serde(skip)]
    pub flip_stats: Vec<RunStats>,
    #[serde(skip)]
    pub ppm_stats: Vec<RunStats>,
}

impl Ladder {
    fn build(flip: &[&RunStats], ppm: &[&RunStats], references: &[Reference]) -> Ladder {
        let (flip_rungs, ppm_rungs) = (rungs(flip), rungs(ppm));
        let base = flip[0].numbers.n as f64;
        let accuracy: Vec<Accuracy> = ACCURACY.iter().map(|&k| accuracy(&references[k], &flip[0].numbers, &ppm_rungs, k, base)).collect();
        let counting: Vec<&Accuracy> = accuracy.iter().filter(|a| a.counts()).collect();
        let needed = if counting.is_empty() { None } else { counting.iter().try_fold(0.0_f64, |m, a| a.needed_mesh.map(|n| m.max(n))) };
        let needed_from = counting.iter().map(|a| a.quantity.clone()).collect();
        Ladder {
            needed_from,
            flip: flip_rungs,
            ppm: ppm_rungs,
            accuracy,
            needed_mesh: needed,
            needed_grid_point_ratio: needed.map(|n| (n / base).powi(2)),
            flip_stats: flip.iter().map(|s| (*s).clone()).collect(),
            ppm_stats: ppm.iter().map(|s| (*s).clone()).collect(),
        }
    }

    /// The meshes of a method's rungs.
    pub fn meshes(&self, method: Method) -> Vec<usize> {
        let r = if method == Method::Flip { &self.flip } else { &self.ppm };
        r.iter().map(|r| r.numbers.n).collect()
    }
}

/// The references of every quantity from the four ladders (`stats[method][frame]`, rungs
/// increasing).
fn references(stats: &[[Vec<&RunStats>; 2]; 2]) -> Vec<Reference> {
    (0..QUANTITIES.len())
        .map(|k| {
            let estimates = [(Method::Flip, 0), (Method::Flip, 1), (Method::Ppm, 0), (Method::Ppm, 1)]
                .into_iter()
                .map(|(m, frame)| {
                    let rungs = &stats[m as usize][frame];
                    let ns: Vec<usize> = rungs.iter().map(|s| s.numbers.n).collect();
                    let values: Vec<f64> = rungs.iter().map(|s| quantity(&s.numbers, k)).collect();
                    let name = format!("{} {}", if m == Method::Flip { "FLIP" } else { "PPM" }, FRAMES[frame].0);
                    Estimate { ladder: name, richardson: yardstick::richardson(&ns, &values), ns, values }
                })
                .collect();
            yardstick::reference(QUANTITIES[k].0, estimates)
        })
        .collect()
}

/// Relative L2 difference of a history against a reference, both on the common time grid.
pub fn history_difference(a: &[f64], r: &[f64]) -> f64 {
    let (mut d, mut n) = (0.0, 0.0);
    for k in 0..TIME_GRID {
        let (p, q) = (a[k], r[k]);
        d += (p - q).powi(2);
        n += q * q;
    }
    (d / n).sqrt()
}

/// The frame difference and symmetry series of the main runs.
#[derive(Clone, Debug, Serialize)]
pub struct Series {
    pub frame_difference_columns: [&'static str; 7],
    /// t, then FLIP's and PPM's frame differences (vorticity, B, delta A_z).
    pub frame_difference: Vec<[f64; 7]>,
    pub symmetry_error_columns: [&'static str; 9],
    /// t, then each main run's symmetry error (vorticity, B).
    pub symmetry_error: Vec<[f64; 9]>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Resolution {
    pub ladder: Vec<usize>,
    pub flip_ladder: Vec<usize>,
    /// Per quantity of [`QUANTITIES`]: the reference, with every ladder's estimate.
    pub references: Vec<Reference>,
    pub stationary: Ladder,
    pub moving: Ladder,
}

#[derive(Clone, Debug, Serialize)]
pub struct PpmOverFlip {
    pub stationary: f64,
    pub moving: f64,
}

/// Wall times of the main runs (cost; not serialised).
#[derive(Clone, Copy, Debug, Default)]
pub struct MainCost {
    /// FLIP stationary, FLIP moving, PPM stationary, PPM moving.
    pub wall_s: [f64; 4],
    pub per_step: [f64; 4],
}

/// What the study found.
#[derive(Clone, Debug, Serialize)]
pub struct Findings {
    pub quick: bool,
    pub mesh: usize,
    pub revolution: f64,
    pub frame_velocity: f64,
    pub snapshot_times: Vec<f64>,
    pub particles_inside_eddy: usize,
    pub runs: MainRuns,
    pub frames: PerMethod<FrameFindings>,
    pub ppm_over_flip_peak: PpmOverFlip,
    pub mesh_sensitivity: Vec<FrameStats>,
    pub series: Series,
    pub resolution: Resolution,
    pub flip_setup: Option<FlipSetup>,
    /// Runs that stopped early: label and message.
    pub stopped: Vec<(String, String)>,
    #[serde(skip)]
    pub plan: Option<Plan>,
    #[serde(skip)]
    pub cost: MainCost,
    /// The main runs with their heating histories (figures only).
    #[serde(skip)]
    pub main: Vec<RunStats>,
    #[serde(skip)]
    pub maps: Option<Maps>,
}

#[derive(Clone, Debug, Serialize)]
pub struct PerMethod<T> {
    pub flip: T,
    pub ppm: T,
}

impl Findings {
    /// The snapshot nearest half a revolution (exactly T/2 for an even mesh).
    pub fn half(&self) -> f64 {
        self.snapshot_times[SNAPSHOTS / 2]
    }

    pub fn main_run(&self, method: Method, frame: usize) -> &RunNumbers {
        let r = &self.runs;
        match (method, frame) {
            (Method::Flip, 0) => &r.flip_stationary,
            (Method::Flip, _) => &r.flip_moving,
            (Method::Ppm, 0) => &r.ppm_stationary,
            (Method::Ppm, _) => &r.ppm_moving,
        }
    }

    pub fn plan(&self) -> Plan {
        self.plan.clone().unwrap_or_else(|| Plan::new(self.quick))
    }
}

fn frame_findings(r: &CaseResult, k: usize, times: &[f64]) -> FrameFindings {
    let (s, m) = (&r.runs[2 * k], &r.runs[2 * k + 1]);
    let fd = &r.pairs[k].frame_difference;
    let at = |t: f64, q: usize| times.iter().position(|x| (x - t).abs() < 1e-9).map_or(f64::NAN, |i| fd[i][q]);
    // The revolution T (the runs' t_end, the last snapshot time) and the snapshot nearest T/2.
    let (t_end, half) = (times[times.len() - 1], times[SNAPSHOTS / 2]);
    FrameFindings {
        ohmic_peak_moving_over_stationary: m.numbers.ohmic_peak / s.numbers.ohmic_peak,
        ohmic_peak_relative_difference: m.numbers.ohmic_peak / s.numbers.ohmic_peak - 1.0,
        ohmic_total_relative_difference: m.numbers.ohmic_total / s.numbers.ohmic_total - 1.0,
        ohmic_history_l2: history_difference(&m.ohmic_on_grid, &s.ohmic_on_grid),
        frame_difference_vorticity: at(t_end, 0),
        frame_difference_b: at(t_end, 1),
        frame_difference_delta_az: at(t_end, 2),
        frame_difference_delta_az_half: at(half, 2),
        frame_difference_vorticity_half: at(half, 0),
        frame_difference_b_half: at(half, 1),
    }
}

/// The time series of the frame differences and symmetry errors of the main runs.
fn series(r: &CaseResult) -> Series {
    let frame_difference = r
        .times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let (f, p) = (r.pairs[0].frame_difference[i], r.pairs[1].frame_difference[i]);
            [t, f[0], f[1], f[2], p[0], p[1], p[2]]
        })
        .collect();
    let symmetry_error = r
        .times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let s = |k: usize, frame: usize| r.pairs[k].symmetry(frame)[i];
            let (a, b, c, d) = (s(0, 0), s(0, 1), s(1, 0), s(1, 1));
            [t, a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]]
        })
        .collect();
    Series {
        frame_difference_columns: ["t", "flip_vorticity", "flip_b", "flip_delta_az", "ppm_vorticity", "ppm_b", "ppm_delta_az"],
        frame_difference,
        symmetry_error_columns: [
            "t",
            "flip_stationary_vorticity",
            "flip_stationary_b",
            "flip_moving_vorticity",
            "flip_moving_b",
            "ppm_stationary_vorticity",
            "ppm_stationary_b",
            "ppm_moving_vorticity",
            "ppm_moving_b",
        ],
        symmetry_error,
    }
}

/// The findings of every planned case.
pub fn analyse(done: &[Done<Case, CaseResult>]) -> Findings {
    let quick = done.first().is_some_and(|d| d.case.quick);
    let plan = Plan::new(quick);
    let of = |role: Role| done.iter().filter(move |d| d.case.role == role).map(|d| &d.result);
    let main = of(Role::Main).next().expect("the main case is planned");
    let times = main.times.clone();
    let st = &main.runs;
    // stats[method][frame]: the ladder's runs, the paper's mesh first, then by mesh.
    let ladder_runs = |method: Method, role: Role, frame: usize| {
        let mut v: Vec<&RunStats> = std::iter::once(&st[2 * method as usize + frame]).chain(of(role).map(|r| &r.runs[frame])).collect();
        v.sort_by_key(|s| s.numbers.n);
        v
    };
    let stats = [Method::Flip, Method::Ppm].map(|m| {
        let role = if m == Method::Flip { Role::Fine } else { Role::Ladder };
        [0, 1].map(|frame| ladder_runs(m, role, frame))
    });
    let refs = references(&stats);
    let ladder = |frame: usize| Ladder::build(&stats[0][frame], &stats[1][frame], &refs);
    let mut sens: Vec<FrameStats> = std::iter::once(main).chain(of(Role::Sensitivity)).map(FrameStats::of).collect();
    sens.sort_by_key(|f| f.n);
    let stopped = done
        .iter()
        .flat_map(|d| d.result.runs.iter())
        .filter_map(|r| r.numbers.stopped.as_ref().map(|m| (r.numbers.label.clone(), m.clone())))
        .collect();
    Findings {
        quick,
        mesh: plan.n,
        revolution: st[0].numbers.t_end,
        frame_velocity: main.u,
        particles_inside_eddy: main.maps.as_ref().map_or(0, |m| m.particles_inside),
        runs: MainRuns {
            flip_stationary: st[0].numbers.clone(),
            flip_moving: st[1].numbers.clone(),
            ppm_stationary: st[2].numbers.clone(),
            ppm_moving: st[3].numbers.clone(),
        },
        frames: PerMethod { flip: frame_findings(main, 0, &times), ppm: frame_findings(main, 1, &times) },
        ppm_over_flip_peak: PpmOverFlip {
            stationary: st[2].numbers.ohmic_peak / st[0].numbers.ohmic_peak,
            moving: st[3].numbers.ohmic_peak / st[1].numbers.ohmic_peak,
        },
        mesh_sensitivity: sens,
        series: series(main),
        resolution: Resolution {
            ladder: plan.ladder.clone(),
            flip_ladder: plan.flip_ladder.clone(),
            stationary: ladder(0),
            moving: ladder(1),
            references: refs,
        },
        flip_setup: main.flip_setup.clone(),
        stopped,
        cost: MainCost { wall_s: [0, 1, 2, 3].map(|k| st[k].wall_s), per_step: [0, 1, 2, 3].map(|k| st[k].time_per_step_s) },
        main: st.clone(),
        maps: main.maps.clone(),
        plan: Some(plan),
        snapshot_times: times,
    }
}
