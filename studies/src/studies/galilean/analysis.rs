//! Findings of the frame sweeps: each eddy row with its heating against U = 0, the ranges over
//! the sweep, and the loop rows (no I/O).

use super::plan::{
    distance_from_whole_cells, loop_energy, Case, EddySweep, LoopRun, Method, Purpose, Twin, COURANT, LOOP_SPEED, OMEGA_R, REVOLUTION,
};
use super::run::{CaseResult, EddyRow, LoopResult};
use crate::study::{fit, sampled, Done};
use serde::Serialize;

/// An eddy row with its comparison against the sweep's U = 0 run.
#[derive(Clone, Debug, Serialize)]
pub struct EddyFinding {
    #[serde(flatten)]
    pub row: EddyRow,
    /// U / (omega R).
    pub ratio: f64,
    /// Peak heating and total heat against U = 0, minus 1.
    pub peak_rel: f64,
    pub total_rel: f64,
}

/// One eddy sweep of each method.
#[derive(Clone, Debug, Serialize)]
pub struct Sweep {
    pub flip: Vec<EddyFinding>,
    pub ppm: Vec<EddyFinding>,
    /// Wall time of each run, per method (this machine; the cost figure only).
    #[serde(skip)]
    pub wall_s: [Vec<f64>; 2],
}

impl Sweep {
    pub fn of(&self, m: Method) -> &[EddyFinding] {
        match m {
            Method::Flip => &self.flip,
            Method::Ppm => &self.ppm,
        }
    }
}

/// A loop run's findings. Energies are fractions of the analytic loop energy
/// amplitude^2 pi R^2 / 2 (SPEC 4) unless named `kept` (against the grid's own t = 0).
#[derive(Clone, Debug, Serialize)]
pub struct LoopFinding {
    pub speed: f64,
    pub ratio: f64,
    /// E_mag(t_end) / E_mag(0), the grid against itself at the commensurate t_end (the
    /// legacy measure).
    pub kept: f64,
    /// A_z L1 error at the commensurate t_end and at the measurement time.
    pub az_l1: f64,
    pub az_l1_measure: f64,
    /// E_mag / analytic at t = 0, at the measurement time, over the last cell crossing before
    /// it (mean and band) and at the commensurate t_end.
    pub start: f64,
    pub measure: f64,
    pub window: Band,
    pub end: f64,
    /// Cells from a whole number of cells at the measurement time (the smaller of x and y).
    pub off_cells: f64,
    pub steps: f64,
    #[serde(skip)]
    pub wall_s: f64,
}

/// A time mean and band (min, max) over [t0, t1].
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Band {
    pub t0: f64,
    pub t1: f64,
    pub mean: f64,
    pub min: f64,
    pub max: f64,
}

/// A fitted power-law exponent d ln y / d ln x with its standard error.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Slope {
    pub value: f64,
    pub se: f64,
    pub points: usize,
}

/// One stationary/moving pair of a ladder: the moving run's frame difference against the
/// stationary one at t_end and t_end / 2 (vorticity, B, delta A_z), its symmetry error
/// (vorticity, B) and peak heating against U = 0.
#[derive(Clone, Debug, Serialize)]
pub struct Rung {
    pub method: Method,
    pub n: usize,
    pub ppc: usize,
    /// The step over the ladders' own (1, or [`super::plan::HALF_STEP`] for the step rung).
    pub step_factor: f64,
    pub ratio: f64,
    pub fd: [f64; 3],
    pub fd_half: [f64; 3],
    pub sym: [f64; 2],
    pub peak_rel: f64,
    /// (t, vorticity, B, delta A_z) of the frame difference at each sample time.
    pub fd_history: Vec<[f64; 4]>,
    /// The frame difference of B over the samples of the last quarter of the run: its mean
    /// and band (the spread of the measure over the time it is taken at).
    pub late_b: Band,
    /// The history's exponential growth rate (d ln fd_B / dt, per code time unit) over the
    /// samples below [`SATURATED`], and the first sample time at or above it.
    pub growth: Option<Slope>,
    pub t_saturated: Option<f64>,
}

/// A difference of B this large (relative L2) is no longer small: the history has left its
/// exponential growth.
pub const SATURATED: f64 = 0.1;

/// Growth rate and saturation time of a difference history (t, vorticity, B, delta A_z).
fn growth(history: &[[f64; 4]]) -> (Option<Slope>, Option<f64>) {
    let small: Vec<(f64, f64)> =
        history.iter().take_while(|h| h[2] < SATURATED).filter(|h| h[2] > 0.0).map(|h| (h[0], h[2].ln())).collect();
    let rate = (small.len() >= 3).then(|| fit::line(&small)).flatten().map(|l| Slope { value: l.slope, se: l.slope_se, points: l.n });
    (rate, history.iter().find(|h| h[2] >= SATURATED).map(|h| h[0]))
}

/// A twin: two stationary runs, the second perturbed; its "frame difference" is the
/// difference the eddy's own dynamics make of the perturbation.
#[derive(Clone, Debug, Serialize)]
pub struct TwinFinding {
    pub method: Method,
    /// "step" (dt times 1 + size) or "jitter" (particles displaced by up to size spacings).
    pub kind: String,
    pub size: f64,
    pub fd: [f64; 3],
    pub fd_history: Vec<[f64; 4]>,
    pub late_b: Band,
    pub growth: Option<Slope>,
    pub t_saturated: Option<f64>,
}

/// The exponent of the frame difference of B against ppc at one sample time.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SlopeAt {
    pub t: f64,
    pub slope: Option<Slope>,
}

/// The converged-yardstick ladders of the frame difference (issue 11 item 5).
#[derive(Clone, Debug, Serialize)]
pub struct Ladders {
    pub t_end: f64,
    /// FLIP on the sweep's mesh at each particles-per-cell count, PPM on the same mesh.
    pub ppc: Vec<Rung>,
    pub ppm_same_mesh: Option<Rung>,
    /// Each method on each mesh (FLIP with the default 9 particles per cell).
    pub mesh_flip: Vec<Rung>,
    pub mesh_ppm: Vec<Rung>,
    /// Exponents of the frame difference of B and of the vorticity: against ppc (FLIP), against
    /// the cells per side (FLIP, PPM).
    pub ppc_slope: [Option<Slope>; 2],
    pub mesh_slope_flip: [Option<Slope>; 2],
    pub mesh_slope_ppm: [Option<Slope>; 2],
    /// The exponent against ppc of the frame difference of B at each sample time, and of its
    /// mean over the last quarter.
    pub ppc_slope_history: Vec<SlopeAt>,
    pub ppc_slope_late: Option<Slope>,
    /// The exponent against the cells per side of the frame difference of B at each rung's
    /// first sample (about T/16, before the difference grows), FLIP and PPM.
    pub mesh_slope_first: [Option<Slope>; 2],
    pub twins: Vec<TwinFinding>,
    /// FLIP's default rung on the sweep's mesh with half the step.
    pub half_step: Option<Rung>,
}

/// Largest |measure| over the moving runs (U > 0) of each method.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Extremes {
    pub frame_difference_b: f64,
    pub frame_difference_vorticity: f64,
    pub frame_difference_delta_az: f64,
    pub symmetry_vorticity: f64,
    pub symmetry_b: f64,
    pub ohmic_peak_rel_diff: f64,
}

/// The findings of the study.
#[derive(Clone, Debug, Serialize)]
pub struct Findings {
    pub n: usize,
    pub t_end: f64,
    pub revolutions: f64,
    pub omega_r: f64,
    /// The sweep's common step and its Courant numbers at the largest U and at U = 0.
    pub dt: f64,
    pub courant_at_max_u: f64,
    pub courant_at_u0: f64,
    pub courant: f64,
    pub frames: Vec<f64>,
    pub fixed: Sweep,
    pub own: Sweep,
    pub max_over_u: [Extremes; 2],
    pub loop_mesh: [usize; 2],
    pub loop_t: f64,
    pub loop_dt: f64,
    pub loop_speeds: Vec<f64>,
    pub loop_t_measure: f64,
    /// The analytic loop energy, the yardstick of every loop energy.
    pub loop_energy: f64,
    pub loop_flip: Vec<LoopFinding>,
    pub loop_ppm: Vec<LoopFinding>,
    pub ladders: Ladders,
}

impl Findings {
    pub fn loops(&self, m: Method) -> &[LoopFinding] {
        match m {
            Method::Flip => &self.loop_flip,
            Method::Ppm => &self.loop_ppm,
        }
    }
}

/// Largest |g| over the moving runs.
pub fn max_over(v: &[EddyFinding], g: fn(&EddyFinding) -> f64) -> f64 {
    v.iter().skip(1).map(|r| g(r).abs()).fold(0.0, f64::max)
}

/// Smallest |g| over the moving runs.
pub fn min_over(v: &[EddyFinding], g: fn(&EddyFinding) -> f64) -> f64 {
    v.iter().skip(1).map(|r| g(r).abs()).fold(f64::INFINITY, f64::min)
}

fn extremes(v: &[EddyFinding]) -> Extremes {
    Extremes {
        frame_difference_b: max_over(v, |r| r.row.fd_end[1]),
        frame_difference_vorticity: max_over(v, |r| r.row.fd_end[0]),
        frame_difference_delta_az: max_over(v, |r| r.row.fd_end[2]),
        symmetry_vorticity: max_over(v, |r| r.row.sym_end[0]),
        symmetry_b: max_over(v, |r| r.row.sym_end[1]),
        ohmic_peak_rel_diff: max_over(v, |r| r.peak_rel),
    }
}

fn eddy_findings(rows: &[EddyRow]) -> Vec<EddyFinding> {
    let (peak0, total0) = rows.first().map_or((f64::NAN, f64::NAN), |r| (r.peak, r.total));
    rows.iter()
        .map(|r| EddyFinding { row: r.clone(), ratio: r.u / OMEGA_R, peak_rel: r.peak / peak0 - 1.0, total_rel: r.total / total0 - 1.0 })
        .collect()
}

/// The sweep of each method with a fixed step (`fixed`) or each run's own step.
fn sweep(done: &[Done<Case, CaseResult>], fixed: bool) -> (Sweep, Option<&EddySweep>) {
    let mut out = Sweep { flip: Vec::new(), ppm: Vec::new(), wall_s: [Vec::new(), Vec::new()] };
    let mut case = None;
    for d in done {
        if let (Case::Eddy(e), CaseResult::Eddy(r)) = (&d.case, &d.result) {
            if e.purpose == Purpose::Sweep && e.dt.is_some() == fixed {
                let k = e.method as usize;
                out.wall_s[k] = r.wall_s.clone();
                match e.method {
                    Method::Flip => out.flip = eddy_findings(&r.rows),
                    Method::Ppm => out.ppm = eddy_findings(&r.rows),
                }
                case = Some(e);
            }
        }
    }
    (out, case)
}

fn loops(done: &[Done<Case, CaseResult>], m: Method) -> (Vec<LoopFinding>, Option<&LoopRun>) {
    let mut case = None;
    let rows = done
        .iter()
        .filter_map(|d| match (&d.case, &d.result) {
            (Case::Loop(l), CaseResult::Loop(r)) if l.method == m => {
                case = Some(l);
                Some(loop_finding(l, r))
            }
            _ => None,
        })
        .collect();
    (rows, case)
}

fn loop_finding(l: &LoopRun, r: &LoopResult) -> LoopFinding {
    let e = loop_energy();
    let w = sampled::window(&r.e_mag_window, l.t_measure - l.window, l.t_measure);
    let window = w.map_or(Band { mean: f64::NAN, min: f64::NAN, max: f64::NAN, ..Band::default() }, |w| Band {
        t0: w.t0,
        t1: w.t1,
        mean: w.mean / e,
        min: w.min / e,
        max: w.max / e,
    });
    LoopFinding {
        speed: l.speed_ratio * LOOP_SPEED,
        ratio: l.speed_ratio,
        kept: r.kept,
        az_l1: r.az_l1,
        az_l1_measure: r.az_l1_measure,
        start: r.e_mag_start / e,
        measure: r.e_mag_measure / e,
        window,
        end: r.e_mag_end / e,
        off_cells: distance_from_whole_cells(l.cells_moved(l.t_measure)),
        steps: r.steps,
        wall_s: r.wall_s,
    }
}

/// Mean and band of the frame difference of B over the samples in the last quarter of the run.
fn late_band(history: &[[f64; 4]], t_end: f64) -> Band {
    let v: Vec<(f64, f64)> = history.iter().filter(|h| h[0] >= 0.75 * t_end - 1e-9 && h[2].is_finite()).map(|h| (h[0], h[2])).collect();
    if v.is_empty() {
        return Band { mean: f64::NAN, min: f64::NAN, max: f64::NAN, ..Band::default() };
    }
    let b = v.iter().map(|p| p.1);
    Band {
        t0: v[0].0,
        t1: v[v.len() - 1].0,
        mean: b.clone().sum::<f64>() / v.len() as f64,
        min: b.clone().fold(f64::INFINITY, f64::min),
        max: b.fold(f64::NEG_INFINITY, f64::max),
    }
}

/// The ladder rungs: each a stationary and a moving run.
fn rungs(done: &[Done<Case, CaseResult>]) -> Vec<Rung> {
    done.iter()
        .filter_map(|d| match (&d.case, &d.result) {
            (Case::Eddy(e), CaseResult::Eddy(r)) if e.purpose == Purpose::Ladder => {
                let f = eddy_findings(&r.rows);
                let mv = f.last()?;
                Some(Rung {
                    method: e.method,
                    n: e.n,
                    ppc: e.particles_per_cell(),
                    step_factor: e.step_factor(),
                    ratio: mv.ratio,
                    fd: mv.row.fd_end,
                    fd_half: mv.row.fd_half,
                    sym: mv.row.sym_end,
                    peak_rel: mv.peak_rel,
                    late_b: late_band(&mv.row.fd_history, e.t_end),
                    growth: growth(&mv.row.fd_history).0,
                    t_saturated: growth(&mv.row.fd_history).1,
                    fd_history: mv.row.fd_history.clone(),
                })
            }
            _ => None,
        })
        .collect()
}

fn twins(done: &[Done<Case, CaseResult>]) -> Vec<TwinFinding> {
    done.iter()
        .filter_map(|d| match (&d.case, &d.result) {
            (Case::Eddy(e), CaseResult::Eddy(r)) if e.purpose == Purpose::Twin => {
                let second = r.rows.last()?;
                let (kind, size) = match e.twin? {
                    Twin::Step(f) => ("step", f),
                    Twin::Jitter(j) => ("jitter", j),
                };
                Some(TwinFinding {
                    method: e.method,
                    kind: kind.into(),
                    size,
                    fd: second.fd_end,
                    late_b: late_band(&second.fd_history, e.t_end),
                    growth: growth(&second.fd_history).0,
                    t_saturated: growth(&second.fd_history).1,
                    fd_history: second.fd_history.clone(),
                })
            }
            _ => None,
        })
        .collect()
}

/// The exponent of the frame difference of B against ppc at each sample time the rungs share.
fn slope_history(ppc: &[Rung]) -> Vec<SlopeAt> {
    let Some(first) = ppc.first() else { return Vec::new() };
    (0..first.fd_history.len())
        .map(|i| {
            let t = first.fd_history[i][0];
            let pts: Vec<(f64, f64)> = ppc
                .iter()
                .filter_map(|r| {
                    r.fd_history.get(i).filter(|h| (h[0] - t).abs() < 1e-9 && h[2] > 0.0).map(|h| ((r.ppc as f64).ln(), h[2].ln()))
                })
                .collect();
            let slope = (pts.len() >= 3).then(|| fit::line(&pts)).flatten().map(|l| Slope { value: l.slope, se: l.slope_se, points: l.n });
            SlopeAt { t, slope }
        })
        .collect()
}

/// The exponent against the mesh of the frame difference of B at each rung's first sample.
fn first_sample_mesh_slope(rungs: &[Rung]) -> Option<Slope> {
    let pts: Vec<(f64, f64)> =
        rungs.iter().filter_map(|r| r.fd_history.first().filter(|h| h[2] > 0.0).map(|h| ((r.n as f64).ln(), h[2].ln()))).collect();
    (pts.len() >= 3).then(|| fit::line(&pts)).flatten().map(|l| Slope { value: l.slope, se: l.slope_se, points: l.n })
}

fn late_slope(ppc: &[Rung]) -> Option<Slope> {
    let pts: Vec<(f64, f64)> = ppc.iter().filter(|r| r.late_b.mean > 0.0).map(|r| ((r.ppc as f64).ln(), r.late_b.mean.ln())).collect();
    (pts.len() >= 3).then(|| fit::line(&pts)).flatten().map(|l| Slope { value: l.slope, se: l.slope_se, points: l.n })
}

/// The exponent of component k of the frame difference against x(rung), by least squares in
/// log-log; `None` with fewer than three rungs (no standard error).
fn slope(rungs: &[Rung], x: fn(&Rung) -> f64, k: usize) -> Option<Slope> {
    let pts: Vec<(f64, f64)> = rungs.iter().filter(|r| r.fd[k] > 0.0).map(|r| (x(r).ln(), r.fd[k].ln())).collect();
    (pts.len() >= 3).then(|| fit::line(&pts)).flatten().map(|l| Slope { value: l.slope, se: l.slope_se, points: l.n })
}

fn ladders(done: &[Done<Case, CaseResult>], n: usize, t_end: f64) -> Ladders {
    let (all, half): (Vec<Rung>, Vec<Rung>) = rungs(done).into_iter().partition(|r| r.step_factor == 1.0);
    let mut ppc: Vec<Rung> = all.iter().filter(|r| r.method == Method::Flip && r.n == n).cloned().collect();
    ppc.sort_by_key(|r| r.ppc);
    let mesh = |m: Method| {
        let mut v: Vec<Rung> = all.iter().filter(|r| r.method == m && (m == Method::Ppm || r.ppc == 9)).cloned().collect();
        v.sort_by_key(|r| r.n);
        v
    };
    let (mesh_flip, mesh_ppm) = (mesh(Method::Flip), mesh(Method::Ppm));
    let cells = |r: &Rung| r.n as f64;
    let particles = |r: &Rung| r.ppc as f64;
    Ladders {
        t_end,
        ppc_slope_history: slope_history(&ppc),
        ppc_slope_late: late_slope(&ppc),
        mesh_slope_first: [first_sample_mesh_slope(&mesh_flip), first_sample_mesh_slope(&mesh_ppm)],
        twins: twins(done),
        half_step: half.into_iter().next(),
        ppc_slope: [slope(&ppc, particles, 1), slope(&ppc, particles, 0)],
        mesh_slope_flip: [slope(&mesh_flip, cells, 1), slope(&mesh_flip, cells, 0)],
        mesh_slope_ppm: [slope(&mesh_ppm, cells, 1), slope(&mesh_ppm, cells, 0)],
        ppm_same_mesh: mesh_ppm.iter().find(|r| r.n == n).cloned(),
        ppc,
        mesh_flip,
        mesh_ppm,
    }
}

/// The findings of every planned case.
pub fn analyse(done: &[Done<Case, CaseResult>]) -> Findings {
    let (fixed, fixed_case) = sweep(done, true);
    let (own, _) = sweep(done, false);
    let e = fixed_case.expect("the plan has a fixed-step eddy sweep");
    let (loop_flip, loop_case) = loops(done, Method::Flip);
    let (loop_ppm, _) = loops(done, Method::Ppm);
    let l = loop_case.expect("the plan has loop runs");
    let dt = e.dt.unwrap_or(f64::NAN);
    let u_max = e.frames.last().copied().unwrap_or(0.0);
    Findings {
        n: e.n,
        t_end: e.t_end,
        revolutions: e.t_end / REVOLUTION,
        omega_r: OMEGA_R,
        dt,
        courant_at_max_u: (u_max + OMEGA_R) * dt / e.dy(),
        courant_at_u0: OMEGA_R * dt / e.dy(),
        courant: COURANT,
        frames: e.frames.clone(),
        max_over_u: [extremes(&fixed.flip), extremes(&fixed.ppm)],
        fixed,
        own,
        loop_mesh: [l.nx, l.ny],
        loop_t: l.t_end,
        loop_t_measure: l.t_measure,
        loop_energy: loop_energy(),
        loop_dt: l.dt,
        ladders: ladders(done, e.n, e.t_end),
        loop_speeds: loop_flip.iter().map(|r| r.ratio).collect(),
        loop_flip,
        loop_ppm,
    }
}
