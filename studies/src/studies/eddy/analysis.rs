//! Findings of the eddy study (no I/O): the main runs' numbers, the frame comparison, the
//! symmetry errors, the mesh sensitivity and the accuracy per grid point. Wall times are the
//! runs' cost and stay out of the serialised findings.

use super::maps::Maps;
use super::plan::{Case, Method, Plan, Role, SNAPSHOTS, TIME_GRID, TOLERANCE};
use super::run::{CaseResult, FlipSetup, RunNumbers, RunStats};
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

/// A PPM rung of the accuracy-per-grid-point ladder against FLIP on the paper's mesh.
#[derive(Clone, Debug, Serialize)]
pub struct LadderRung {
    #[serde(flatten)]
    pub numbers: RunNumbers,
    pub ohmic_history_l2_vs_flip: f64,
    pub e_mag_history_l2_vs_flip: f64,
    pub ohmic_total_over_flip: f64,
    pub e_mag_gain_over_flip: f64,
    /// Wall time (s; cost).
    #[serde(skip)]
    pub wall_s: f64,
}

/// One frame of the accuracy-per-grid-point ladder.
#[derive(Clone, Debug, Serialize)]
pub struct Ladder {
    pub flip: RunNumbers,
    pub flip_fine: RunNumbers,
    pub ppm: Vec<LadderRung>,
    pub match_pointwise: Option<usize>,
    pub match_integral: Option<usize>,
    pub match_integral_grid_point_ratio: Option<f64>,
    pub equal_ohmic_total_mesh: Option<f64>,
    pub equal_ohmic_total_grid_point_ratio: Option<f64>,
    pub equal_e_mag_gain_mesh: Option<f64>,
    pub equal_e_mag_gain_grid_point_ratio: Option<f64>,
    /// The meshes (cells across), FLIP's mesh first.
    #[serde(skip)]
    pub ns: Vec<usize>,
    /// FLIP's runs (paper's mesh, fine mesh) and the rungs' heating histories (figures only).
    #[serde(skip)]
    pub flip_stats: [RunStats; 2],
    #[serde(skip)]
    pub ppm_stats: Vec<RunStats>,
}

impl Ladder {
    fn build(flip: &RunStats, fine: &RunStats, ppm: &[&RunStats]) -> Ladder {
        let ns: Vec<usize> = ppm.iter().map(|s| s.numbers.n).collect();
        let rungs: Vec<LadderRung> = ppm
            .iter()
            .map(|s| LadderRung {
                numbers: s.numbers.clone(),
                ohmic_history_l2_vs_flip: history_difference(&s.ohmic_on_grid, &flip.ohmic_on_grid),
                e_mag_history_l2_vs_flip: history_difference(&s.e_mag_on_grid, &flip.e_mag_on_grid),
                ohmic_total_over_flip: s.numbers.ohmic_total / flip.numbers.ohmic_total,
                e_mag_gain_over_flip: s.numbers.e_mag_gain_mean / flip.numbers.e_mag_gain_mean,
                wall_s: s.wall_s,
            })
            .collect();
        let q: Vec<f64> = rungs.iter().map(|r| r.ohmic_total_over_flip).collect();
        let g: Vec<f64> = rungs.iter().map(|r| r.e_mag_gain_over_flip).collect();
        let pointwise =
            rungs.iter().position(|r| r.ohmic_history_l2_vs_flip < TOLERANCE && r.e_mag_history_l2_vs_flip < TOLERANCE).map(|k| ns[k]);
        let integral = (0..ns.len()).find(|&k| q[k] >= 1.0 - TOLERANCE && g[k] >= 1.0 - TOLERANCE).map(|k| ns[k]);
        let base = flip.numbers.n as f64;
        let (equal_q, equal_gain) = (crossing(&ns, &q), crossing(&ns, &g));
        Ladder {
            flip: flip.numbers.clone(),
            flip_fine: fine.numbers.clone(),
            ppm: rungs,
            match_pointwise: pointwise,
            match_integral: integral,
            match_integral_grid_point_ratio: integral.map(|n| (n as f64 / base).powi(2)),
            equal_ohmic_total_mesh: equal_q,
            equal_ohmic_total_grid_point_ratio: equal_q.map(|n| (n / base).powi(2)),
            equal_e_mag_gain_mesh: equal_gain,
            equal_e_mag_gain_grid_point_ratio: equal_gain.map(|n| (n / base).powi(2)),
            ns,
            flip_stats: [flip.clone(), fine.clone()],
            ppm_stats: ppm.iter().map(|s| (*s).clone()).collect(),
        }
    }

    /// Grid points PPM needs relative to FLIP's mesh: the match, or at least the finest rung.
    pub fn points_ratio(&self) -> (f64, bool) {
        let base = self.flip.n as f64;
        match self.match_integral {
            Some(n) => ((n as f64 / base).powi(2), true),
            None => ((*self.ns.last().unwrap_or(&0) as f64 / base).powi(2), false),
        }
    }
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

/// The mesh (cells across, interpolated linearly in log N against log of the ratio) at which
/// an increasing ratio first reaches 1; `None` if it stays below on the ladder.
fn crossing(ns: &[usize], ratio: &[f64]) -> Option<f64> {
    if ratio.first().is_some_and(|&r| r >= 1.0) {
        return Some(ns[0] as f64);
    }
    for k in 1..ns.len() {
        let (r0, r1) = (ratio[k - 1], ratio[k]);
        if r0 < 1.0 && r1 >= 1.0 && r0 > 0.0 {
            let f = (1.0 / r0).ln() / (r1 / r0).ln();
            return Some(((ns[k - 1] as f64).ln() + f * ((ns[k] as f64) / ns[k - 1] as f64).ln()).exp());
        }
    }
    None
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
    pub tolerance: f64,
    pub ladder: Vec<usize>,
    pub flip_fine_mesh: usize,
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
    let fine = of(Role::Fine).next().expect("FLIP's fine case is planned");
    let times = main.times.clone();
    let st = &main.runs;
    let ladder = |frame: usize| {
        let rungs: Vec<&RunStats> = std::iter::once(&st[2 + frame]).chain(of(Role::Ladder).map(|r| &r.runs[frame])).collect();
        Ladder::build(&st[frame], &fine.runs[frame], &rungs)
    };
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
            tolerance: TOLERANCE,
            ladder: plan.ladder.clone(),
            flip_fine_mesh: plan.fine,
            stationary: ladder(0),
            moving: ladder(1),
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
