//! One diffusion case in memory, reduced to what the analysis needs: for a wave run the
//! Fourier coefficients of u_z and B_z at each snapshot; for an RT run the enstrophy history
//! from the start of the fit window, the steps, and how the run ended.

use super::plan::{Case, Run, K, RT_T0};
use crate::study::{run_case, Snapshot, StudyCase, StudyError};
use flipmhd::mesh::centroid;
use serde::{Deserialize, Serialize};

/// The wave's Fourier coefficients of exp(i k x) at one snapshot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    pub t: f64,
    /// Of u_z (vertices): real and imaginary part.
    pub u: (f64, f64),
    /// Of B_z (cells).
    pub b: (f64, f64),
}

impl Mode {
    /// sqrt(|u_z mode|^2 + |B_z mode|^2).
    pub fn amplitude(&self) -> f64 {
        (self.u.0 * self.u.0 + self.u.1 * self.u.1 + self.b.0 * self.b.0 + self.b.1 * self.b.1).sqrt()
    }
}

/// What a wave run gave.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct WaveResult {
    pub modes: Vec<Mode>,
    pub steps: f64,
}

/// What an RT run gave.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RtResult {
    /// (t, enstrophy) of the steps with t >= RT_T0 (where the fit window starts).
    pub enstrophy: Vec<(f64, f64)>,
    pub steps: f64,
    /// Time reached.
    pub t_done: f64,
    /// The numerical trouble that stopped the run, if any (a finding, not an error).
    pub stopped: Option<String>,
}

/// What a case gave.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CaseResult {
    Wave(WaveResult),
    Rt(RtResult),
}

/// The Fourier coefficient of exp(i k x) of u_z (vertices) and B_z (cells) of a snapshot.
fn mode(s: &Snapshot) -> Mode {
    let m = &s.mesh;
    let mut cu = (0.0, 0.0);
    for v in 0..m.nvertices() {
        let (sin, cos) = (K * m.x[v]).sin_cos();
        cu.0 += s.u[2][v] * cos;
        cu.1 -= s.u[2][v] * sin;
    }
    let mut cb = (0.0, 0.0);
    for c in 0..m.ncells() {
        let x = centroid(&m.corners(c))[0];
        let (sin, cos) = (K * x).sin_cos();
        cb.0 += s.b[2][c] * cos;
        cb.1 -= s.b[2][c] * sin;
    }
    let (nv, nc) = (m.nvertices() as f64, m.ncells() as f64);
    Mode { t: s.t, u: (2.0 * cu.0 / nv, 2.0 * cu.1 / nv), b: (2.0 * cb.0 / nc, 2.0 * cb.1 / nc) }
}

/// Run a case. A wave run stopped by numerical trouble is the case's error (exit 1); an RT
/// run that stops is a result (the stability probes' point).
pub fn run(case: &Case, progress: bool) -> Result<CaseResult, StudyError> {
    let run = run_case(&case.spec(), progress)?;
    let steps = run.number("steps").unwrap_or(f64::NAN);
    match case.run {
        Run::Wave(_) => {
            let run = run.completed()?;
            Ok(CaseResult::Wave(WaveResult { modes: run.snapshots.iter().map(mode).collect(), steps }))
        }
        Run::Rt(_) => {
            let (t, e) = (run.column("t"), run.column("enstrophy"));
            if t.is_empty() || t.len() != e.len() {
                return Err(StudyError::Numerical { case: case.id(), trouble: "no enstrophy history".into() });
            }
            let t_done = t.last().copied().unwrap_or(0.0);
            let enstrophy = t.into_iter().zip(e).filter(|p| p.0 >= RT_T0).collect();
            Ok(CaseResult::Rt(RtResult { enstrophy, steps, t_done, stopped: run.stopped.clone() }))
        }
    }
}
