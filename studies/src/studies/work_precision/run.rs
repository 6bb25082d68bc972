//! One work-precision case in memory, reduced to its error measures and step counts.

use super::plan::{
    loop_energy, Case, Problem, CONTACT_B0, CONTACT_LY, CONTACT_T_END, CONTACT_U, LOOP_AMPLITUDE, LOOP_BOX, LOOP_RADIUS, LOOP_T_END,
    LOOP_VELOCITY, RT_FIT, RT_LINEAR_LIMIT,
};
use crate::study::{fit, run_case, Run, Snapshot, StudyError};
use flipmhd::mesh::Geometry;
use flipmhd::operators::dual_volume;
use serde::{Deserialize, Serialize};

/// Non-finite numbers are stored as JSON null and read back as NaN (serde_json writes NaN as
/// null and refuses to read null as a number).
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        if x.is_finite() {
            s.serialize_f64(*x)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// What a problem's run measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "problem", rename_all = "snake_case", deny_unknown_fields)]
pub enum Measured {
    Alfven {
        /// L1 error of u_z after one period, relative (run metric `l1_rel`).
        #[serde(with = "nan_as_null")]
        l1_rel: f64,
        #[serde(with = "nan_as_null")]
        phase_speed_rel_err: f64,
        #[serde(with = "nan_as_null")]
        amplitude_ratio: f64,
    },
    /// An oblique wave's error norms (the scene's metrics).
    Wave(WaveErrors),
    FieldLoop(LoopErrors),
    Contact(ContactErrors),
    Rt {
        /// Half the log-slope of the enstrophy on [fit_t0, fit_t1], and its standard error.
        #[serde(with = "nan_as_null")]
        growth_rate: f64,
        #[serde(with = "nan_as_null")]
        growth_rate_se: f64,
        #[serde(with = "nan_as_null")]
        fit_t0: f64,
        #[serde(with = "nan_as_null")]
        fit_t1: f64,
    },
}

/// An oblique wave's error norm after one period, its variants and the main variable's L1 error.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveErrors {
    /// The regression tests' norm, momenta at cell centres (metric `wave_error_rms`).
    #[serde(with = "nan_as_null")]
    pub rms: f64,
    /// The same with the momenta at the vertices, where the velocity lives.
    #[serde(with = "nan_as_null")]
    pub rms_staggered: f64,
    /// The norm of the start against the exact state at t = 0.
    #[serde(with = "nan_as_null")]
    pub rms_t0: f64,
    /// The norm at one period against the run's own start.
    #[serde(with = "nan_as_null")]
    pub rms_vs_start: f64,
    /// L1 error of the main variable at the vertices, relative (metric `l1_rel`).
    #[serde(with = "nan_as_null")]
    pub l1_rel: f64,
}

/// The field loop's energy and A_z, at the samples of its window and at the (commensurate) end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopErrors {
    /// E_mag(t_end) / E_mag(0), the run's own start (run metric `e_mag_fraction_kept`).
    #[serde(with = "nan_as_null")]
    pub e_mag_fraction_kept: f64,
    /// L1 error of A_z at t_end, relative (run metric `az_l1_rel`).
    #[serde(with = "nan_as_null")]
    pub az_l1_rel: f64,
    /// E_mag at t = 0 and at t_end over the analytic loop energy.
    #[serde(with = "nan_as_null")]
    pub energy_start: f64,
    #[serde(with = "nan_as_null")]
    pub energy_end: f64,
    /// Over the window (the last cell crossing before the measurement time, which is the last).
    pub samples: Vec<LoopSample>,
}

/// The loop at one time of its window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopSample {
    pub t: f64,
    /// E_mag over the analytic loop energy.
    #[serde(with = "nan_as_null")]
    pub energy: f64,
    /// L1 error of the vertex A_z against the translated loop (means removed), relative.
    #[serde(with = "nan_as_null")]
    pub az_l1_rel: f64,
}

/// A transport error at one time of its window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    pub t: f64,
    #[serde(with = "nan_as_null")]
    pub value: f64,
}

/// L1 differences of B_z over the cells, relative to b0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactErrors {
    /// At t_end against the exact +-b0 profile.
    #[serde(with = "nan_as_null")]
    pub exact: f64,
    /// At t_end against the run's own t = 0 grid profile.
    #[serde(with = "nan_as_null")]
    pub transport: f64,
    /// At t = 0 against the exact profile.
    #[serde(with = "nan_as_null")]
    pub exact_at_t0: f64,
    /// Largest |B_z - exact| at t_end over b0.
    #[serde(with = "nan_as_null")]
    pub max_error_exact: f64,
    /// Second-transit mean of Delta_B per unit area, and second over first transit mean.
    #[serde(with = "nan_as_null")]
    pub delta_b_mean_second_transit_per_area: f64,
    #[serde(with = "nan_as_null")]
    pub delta_b_mean_ratio: f64,
    /// Over the window (the last cell crossing before the measurement time, which is the
    /// last): the L1 error against the exact cell averages of the translated profile.
    pub samples: Vec<Sample>,
}

/// What a work-precision case gave (no wall times: they are the case's cost).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseResult {
    pub nx: usize,
    pub ny: usize,
    pub steps: usize,
    #[serde(with = "nan_as_null")]
    pub dt_min: f64,
    #[serde(with = "nan_as_null")]
    pub dt_max: f64,
    /// None when the run stopped on numerical trouble (then `stopped` says why).
    pub measured: Option<Measured>,
    pub stopped: Option<String>,
}

/// Run a case; a run stopped by numerical trouble is a result (marked as stopped), so the
/// other rungs still count.
pub fn run(case: &Case, progress: bool) -> Result<CaseResult, StudyError> {
    let run = run_case(&case.spec(), progress)?;
    let number = |k: &str| run.number(k).unwrap_or(f64::NAN);
    let measured = if run.stopped.is_some() { None } else { Some(measure(case.problem, case.n, &run)) };
    Ok(CaseResult {
        nx: run.settings.nx,
        ny: run.settings.ny,
        steps: number("steps") as usize,
        dt_min: number("dt_min"),
        dt_max: number("dt_max"),
        measured,
        stopped: run.stopped.clone(),
    })
}

fn measure(problem: Problem, n: usize, run: &Run) -> Measured {
    let metric = |k: &str| run.metric(k).unwrap_or(f64::NAN);
    match problem {
        Problem::Alfven => Measured::Alfven {
            l1_rel: metric("l1_rel"),
            phase_speed_rel_err: metric("phase_speed_rel_err"),
            amplitude_ratio: metric("amplitude_ratio"),
        },
        Problem::AlfvenOblique | Problem::FastOblique => Measured::Wave(WaveErrors {
            rms: metric("wave_error_rms"),
            rms_staggered: metric("wave_error_rms_staggered"),
            rms_t0: metric("wave_error_rms_t0"),
            rms_vs_start: metric("wave_error_rms_vs_start"),
            l1_rel: metric("l1_rel"),
        }),
        Problem::FieldLoop => Measured::FieldLoop(loop_errors(run, n)),
        Problem::Contact => Measured::Contact(contact_errors(run, n)),
        Problem::Rt => {
            let (growth_rate, growth_rate_se, fit_t0, fit_t1) = rt_growth(run);
            Measured::Rt { growth_rate, growth_rate_se, fit_t0, fit_t1 }
        }
    }
}

/// The snapshots at the planned sample times of rung n (each lands on its time exactly).
fn samples(run: &Run, problem: Problem, n: usize) -> Vec<&Snapshot> {
    problem.sample_times(n).iter().filter_map(|&t| run.snapshot_at(t).filter(|s| (s.t - t).abs() <= 1e-9 * t.max(1.0))).collect()
}

/// The loop's energies against the analytic one and its A_z errors.
fn loop_errors(run: &Run, n: usize) -> LoopErrors {
    let energy = |t: f64| run.snapshot_at(t).filter(|s| (s.t - t).abs() <= 1e-9).map_or(f64::NAN, |s| magnetic_energy(s) / loop_energy());
    LoopErrors {
        e_mag_fraction_kept: run.metric("e_mag_fraction_kept").unwrap_or(f64::NAN),
        az_l1_rel: run.metric("az_l1_rel").unwrap_or(f64::NAN),
        energy_start: energy(0.0),
        energy_end: energy(LOOP_T_END),
        samples: samples(run, Problem::FieldLoop, n)
            .into_iter()
            .map(|s| LoopSample { t: s.t, energy: magnetic_energy(s) / loop_energy(), az_l1_rel: potential_error(s) })
            .collect(),
    }
}

/// The magnetic energy of the grid field, sum of B^2 V / 2 over the cells.
fn magnetic_energy(s: &Snapshot) -> f64 {
    let geom = Geometry::new(&s.mesh);
    (0..s.mesh.ncells()).map(|c| 0.5 * (s.b[0][c].powi(2) + s.b[1][c].powi(2) + s.b[2][c].powi(2)) * geom.volume[c]).sum()
}

/// The exact A_z of the loop at x and t: the initial loop translated by u t (periodic).
fn loop_potential(x: [f64; 2], t: f64) -> f64 {
    let offset = |d: usize| {
        let (lo, hi) = (LOOP_BOX[d][0], LOOP_BOX[d][1]);
        let r = x[d] - 0.5 * (lo + hi) - LOOP_VELOCITY[d] * t;
        r - (hi - lo) * (r / (hi - lo)).round()
    };
    LOOP_AMPLITUDE * (LOOP_RADIUS - offset(0).hypot(offset(1))).max(0.0)
}

/// L1 error of the vertex A_z against the exact one, both with their dual-volume mean removed,
/// relative to the L1 norm of the exact one (the scene's metric `az_l1_rel`, at any time).
fn potential_error(s: &Snapshot) -> f64 {
    let (mesh, geom) = (&s.mesh, Geometry::new(&s.mesh));
    let mut dual = vec![0.0; mesh.nvertices()];
    dual_volume(&mesh.topo, &geom, &mut dual);
    let exact: Vec<f64> = (0..mesh.nvertices()).map(|v| loop_potential([mesh.x[v], mesh.y[v]], s.t)).collect();
    let total: f64 = dual.iter().sum();
    let mean = |a: &[f64]| a.iter().zip(&dual).map(|(a, v)| a * v).sum::<f64>() / total;
    let (m_num, m_exact) = (mean(&s.az), mean(&exact));
    let error: f64 = (0..exact.len()).map(|v| ((s.az[v] - m_num) - (exact[v] - m_exact)).abs() * dual[v]).sum();
    let norm: f64 = (0..exact.len()).map(|v| (exact[v] - m_exact).abs() * dual[v]).sum();
    error / norm
}

/// L1 error of B_z over the cells against the exact cell averages of the sharp +-b0 profile
/// carried to time t (jumps at y = u t and Ly/2 + u t, periodic in y), relative to b0.
fn contact_error(s: &Snapshot) -> f64 {
    let m = &s.mesh;
    // An antiderivative of the exact B_z, continuous and periodic: b0 r on the first half period
    // (r = y - u t modulo Ly), falling back to zero on the second.
    let integral = |y: f64| {
        let r = (y - CONTACT_U * s.t).rem_euclid(CONTACT_LY);
        CONTACT_B0 * if r < 0.5 * CONTACT_LY { r } else { CONTACT_LY - r }
    };
    let (mut vol, mut error) = (0.0, 0.0);
    for c in 0..m.ncells() {
        let p = m.corners(c);
        let (y0, y1) = (p.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min), p.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max));
        let area = polygon_area(&p);
        // The profile varies in y only and the cells are rectangles: their average is over [y0, y1].
        let exact = (integral(y1) - integral(y0)) / (y1 - y0);
        vol += area;
        error += (s.b[2][c] - exact).abs() * area;
    }
    error / (vol * CONTACT_B0)
}

fn polygon_area(p: &[[f64; 2]; 4]) -> f64 {
    0.5 * ((p[0][0] * p[1][1] - p[1][0] * p[0][1])
        + (p[1][0] * p[2][1] - p[2][0] * p[1][1])
        + (p[2][0] * p[3][1] - p[3][0] * p[2][1])
        + (p[3][0] * p[0][1] - p[0][0] * p[3][1]))
        .abs()
}

/// The contact's B_z errors at t = 0 and t_end, and its Delta_B readings.
fn contact_errors(run: &Run, n: usize) -> ContactErrors {
    let nan = f64::NAN;
    let extent = run.settings.extent;
    let area = (extent[0][1] - extent[0][0]) * (extent[1][1] - extent[1][0]);
    let mut e = ContactErrors {
        exact: nan,
        transport: nan,
        exact_at_t0: nan,
        max_error_exact: nan,
        delta_b_mean_second_transit_per_area: run.metric("delta_b_mean_second_transit").unwrap_or(nan) / area,
        delta_b_mean_ratio: run.metric("delta_b_mean_ratio").unwrap_or(nan),
        samples: samples(run, Problem::Contact, n).into_iter().map(|s| Sample { t: s.t, value: contact_error(s) }).collect(),
    };
    let (Some(s0), Some(s1)) = (run.snapshot_at(0.0), run.snapshot_at(CONTACT_T_END)) else { return e };
    if (s1.t - CONTACT_T_END).abs() > 1e-9 || s0.t.abs() > 1e-12 {
        return e;
    }
    let m = &s1.mesh;
    let (lo, len) = m.domain();
    let y_mid = lo[1] + 0.5 * len[1];
    let (mut vol, mut e_exact, mut e_initial, mut e_exact0, mut max_exact) = (0.0, 0.0, 0.0, 0.0, 0.0f64);
    for c in 0..m.ncells() {
        let p = m.corners(c);
        let area = polygon_area(&p);
        let yc = 0.25 * (p[0][1] + p[1][1] + p[2][1] + p[3][1]);
        let exact = if yc < y_mid { CONTACT_B0 } else { -CONTACT_B0 };
        let b = s1.b[2][c];
        vol += area;
        e_exact += (b - exact).abs() * area;
        e_initial += (b - s0.b[2][c]).abs() * area;
        e_exact0 += (s0.b[2][c] - exact).abs() * area;
        max_exact = max_exact.max((b - exact).abs());
    }
    let scale = vol * CONTACT_B0;
    e.exact = e_exact / scale;
    e.transport = e_initial / scale;
    e.exact_at_t0 = e_exact0 / scale;
    e.max_error_exact = max_exact / CONTACT_B0;
    e
}

/// Growth rate of the RT run (half the log-slope of the enstrophy), its standard error and its
/// fit window.
fn rt_growth(run: &Run) -> (f64, f64, f64, f64) {
    let (t, e) = (run.column("t"), run.column("enstrophy"));
    let (t0, mut t1) = RT_FIT;
    if let Some((&tt, _)) = t.iter().zip(&e).find(|(&tt, &ee)| tt > t0 && ee.sqrt() > RT_LINEAR_LIMIT) {
        t1 = t1.min(tt);
    }
    let pts: Vec<(f64, f64)> = t.iter().copied().zip(e.iter().copied()).collect();
    let line = fit::log_line(&pts, t0, t1);
    (line.map_or(f64::NAN, |l| 0.5 * l.slope), line.map_or(f64::NAN, |l| 0.5 * l.slope_se), t0, t1)
}
