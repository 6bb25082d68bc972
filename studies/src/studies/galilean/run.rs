//! One case in memory, reduced to numbers: an eddy sweep to its frame differences, symmetry
//! errors and heating per frame velocity; a loop run to its energy and potential errors.

use super::plan::{Case, EddySweep, LoopRun, Purpose, REVOLUTION};
use crate::frames::{frame_difference, symmetry_error};
use crate::study::{run_case, trapezoid, Run, Snapshot, StudyError};
use serde::{Deserialize, Serialize};

/// What one eddy run measured (differences against the sweep's U = 0 and largest-U runs).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EddyRow {
    pub u: f64,
    /// Frame difference against U = 0 at t_end / 2 and t_end: vorticity, B, delta A_z.
    pub fd_half: [f64; 3],
    pub fd_end: [f64; 3],
    /// The same against the largest-U run (both shifted into the eddy's frame), at t_end.
    pub fd_top: [f64; 3],
    /// Symmetry error about the moving centre at t_end / 2 (own) and t_end (scene metric):
    /// vorticity, B.
    pub sym_half: [f64; 2],
    pub sym_end: [f64; 2],
    /// Peak Ohmic heating rate, its time, the heat to t_end.
    pub peak: f64,
    pub peak_time: f64,
    pub total: f64,
    pub e_mag_ratio: f64,
    pub steps: f64,
    /// The frame difference against U = 0 (vorticity, B, delta A_z) at each of the case's
    /// sample times after t = 0 (`t` beside it): the history of the difference (ladders and
    /// twins only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fd_history: Vec<[f64; 4]>,
}

/// An eddy sweep: one row per frame velocity, and each run's wall time (a measurement of this
/// machine, kept for the cost figure only).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepResult {
    pub rows: Vec<EddyRow>,
    pub wall_s: Vec<f64>,
}

/// A loop run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LoopResult {
    /// E_mag(t_end) / E_mag(0) of the grid (t_end commensurate).
    pub kept: f64,
    /// L1 error of A_z against the translated initial loop at t_end (commensurate) and at the
    /// measurement time.
    pub az_l1: f64,
    pub az_l1_measure: f64,
    /// Grid magnetic energy at t = 0, at the measurement time and at t_end.
    pub e_mag_start: f64,
    pub e_mag_measure: f64,
    pub e_mag_end: f64,
    /// (t, E_mag) of every step in the window ending at the measurement time.
    pub e_mag_window: Vec<(f64, f64)>,
    pub steps: f64,
    /// Wall time of the run (this machine; cost figure only).
    pub wall_s: f64,
}

/// What a case gave.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum CaseResult {
    Eddy(SweepResult),
    Loop(LoopResult),
}

/// Run a case; numerical trouble in any of its runs is the case's error (exit 1).
pub fn run(case: &Case, progress: bool) -> Result<CaseResult, StudyError> {
    match case {
        Case::Eddy(e) => eddy(e, progress).map(CaseResult::Eddy),
        Case::Loop(l) => looped(l, progress).map(CaseResult::Loop),
    }
}

fn looped(l: &LoopRun, progress: bool) -> Result<LoopResult, StudyError> {
    let run = run_case(&l.spec(), progress)?.completed()?;
    let (t, e) = (run.column("t"), run.column("e_mag"));
    let samples: Vec<(f64, f64)> = t.iter().copied().zip(e.iter().copied()).collect();
    let tol = 1e-9 * l.t_end;
    let at = |time: f64| samples.iter().find(|p| (p.0 - time).abs() < tol).map_or(f64::NAN, |p| p.1);
    let e_mag_window = samples.iter().copied().filter(|p| p.0 >= l.t_measure - l.window - tol && p.0 <= l.t_measure + tol).collect();
    let az_measure = run.snapshot_at(l.t_measure).filter(|s| (s.t - l.t_measure).abs() < tol).and_then(|s| s.metric("az_l1_rel"));
    Ok(LoopResult {
        kept: run.metric("e_mag_fraction_kept").unwrap_or(f64::NAN),
        az_l1: run.metric("az_l1_rel").unwrap_or(f64::NAN),
        az_l1_measure: az_measure.unwrap_or(f64::NAN),
        e_mag_start: e.first().copied().unwrap_or(f64::NAN),
        e_mag_measure: at(l.t_measure),
        e_mag_end: e.last().copied().unwrap_or(f64::NAN),
        e_mag_window,
        steps: run.number("steps").unwrap_or(f64::NAN),
        wall_s: run.number("wall_s").unwrap_or(f64::NAN),
    })
}

fn eddy(e: &EddySweep, progress: bool) -> Result<SweepResult, StudyError> {
    use rayon::prelude::*;
    let runs: Vec<Run> =
        e.frames.par_iter().enumerate().map(|(k, &u)| run_case(&e.spec(u, k), progress)?.completed()).collect::<Result<_, _>>()?;
    let wall_s = runs.iter().map(|r| r.number("wall_s").unwrap_or(f64::NAN)).collect();
    Ok(SweepResult { rows: rows(e, &runs), wall_s })
}

/// The snapshot at time t, if one was kept there.
fn snap(run: &Run, t: f64) -> Option<&Snapshot> {
    run.snapshot_at(t).filter(|s| (s.t - t).abs() < 1e-6 * REVOLUTION)
}

/// Frame difference of `c` (frame velocity u) against `reference` (u_ref) at time t.
fn difference(reference: &Run, c: &Run, t: f64, u: f64, u_ref: f64) -> [f64; 3] {
    match (snap(reference, t), snap(c, t), snap(reference, 0.0), snap(c, 0.0)) {
        (Some(a), Some(b), Some(a0), Some(b0)) => frame_difference(a, b, a0, b0, u, u_ref),
        _ => [f64::NAN; 3],
    }
}

fn rows(e: &EddySweep, runs: &[Run]) -> Vec<EddyRow> {
    let (base, top) = (&runs[0], &runs[runs.len() - 1]);
    let u_top = e.frames[e.frames.len() - 1];
    let (t, th) = (e.t_end, 0.5 * e.t_end);
    // The sweeps keep their half and end only (their stored records hold no history).
    let samples = if e.purpose == Purpose::Sweep { Vec::new() } else { e.sample_times() };
    runs.iter()
        .zip(&e.frames)
        .map(|(c, &u)| {
            let sym_half =
                snap(c, th).map_or([f64::NAN; 2], |s| [symmetry_error(s, u, &[&s.vorticity]), symmetry_error(s, u, &[&s.b[0], &s.b[1]])]);
            let metric = |k: &str| c.metric(k).unwrap_or(f64::NAN);
            EddyRow {
                u,
                fd_half: difference(base, c, th, u, 0.0),
                fd_end: difference(base, c, t, u, 0.0),
                fd_top: difference(top, c, t, u, u_top),
                sym_half,
                sym_end: [metric("symmetry_error_vorticity"), metric("symmetry_error_b")],
                peak: metric("ohmic_peak"),
                peak_time: metric("ohmic_peak_time"),
                total: trapezoid(&c.column("t"), &c.column("ohmic")),
                e_mag_ratio: metric("e_mag_final_over_initial"),
                steps: c.number("steps").unwrap_or(f64::NAN),
                fd_history: samples
                    .iter()
                    .map(|&ts| {
                        let d = difference(base, c, ts, u, 0.0);
                        [ts, d[0], d[1], d[2]]
                    })
                    .collect(),
            }
        })
        .collect()
}
