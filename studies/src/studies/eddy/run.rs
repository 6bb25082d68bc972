//! One eddy case in memory, reduced to what analysis and figures need: each run's numbers and
//! its heating and field-energy histories on the common time grid, the frame differences and
//! symmetry errors at the snapshot times, and for the main case the maps' data.

use super::maps::{maps, Maps};
use super::plan::{Case, Method, REVOLUTION, TIME_GRID};
use crate::frames::{frame_difference, symmetry_error};
use crate::study::{run_case, trapezoid, Run, Snapshot, StudyError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// What the report quotes of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunNumbers {
    pub label: String,
    pub n: usize,
    pub ohmic_peak: f64,
    pub ohmic_peak_time: f64,
    pub ohmic_end: f64,
    /// Total Ohmic heat over the run, Q = integral H dt.
    pub ohmic_total: f64,
    /// Time-mean gain of the magnetic energy, mean(e_mag - e_mag(0)).
    pub e_mag_gain_mean: f64,
    pub e_mag_final_over_initial: f64,
    pub symmetry_error_vorticity: f64,
    pub symmetry_error_b: f64,
    pub steps: f64,
    pub t_end: f64,
    pub stopped: Option<String>,
}

/// One run: its numbers, its cost and its histories.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    pub method: Method,
    /// 0 stationary, 1 moving.
    pub frame: usize,
    #[serde(flatten)]
    pub numbers: RunNumbers,
    /// Wall time of the run and per step (s; cost, never a finding).
    pub wall_s: f64,
    pub time_per_step_s: f64,
    /// H(t) and e_mag(t) interpolated on the common time grid (TIME_GRID points on [0, T]).
    pub ohmic_on_grid: Vec<f64>,
    pub e_mag_on_grid: Vec<f64>,
    /// (t, H) of every step, for the heating figures (empty where no figure draws it).
    pub ohmic: Vec<(f64, f64)>,
}

/// Rows of numbers that may be NaN (a frame difference at t = 0, a time a run has no snapshot
/// at), stored with NaN as null: serde_json writes NaN as null and refuses to read it back.
mod nan_rows {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer, const N: usize>(rows: &[[f64; N]], s: S) -> Result<S::Ok, S::Error> {
        let v: Vec<Vec<Option<f64>>> = rows.iter().map(|r| r.iter().map(|x| x.is_finite().then_some(*x)).collect()).collect();
        v.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Vec<[f64; N]>, D::Error> {
        let v = Vec::<Vec<Option<f64>>>::deserialize(d)?;
        v.into_iter()
            .map(|r| {
                let r: Vec<f64> = r.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect();
                r.try_into().map_err(|_| serde::de::Error::custom(format!("a row of {N} numbers expected")))
            })
            .collect()
    }
}

/// A method's pair of frames at the snapshot times.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FramePair {
    pub method: Method,
    /// Frame difference (vorticity, B, delta A_z) at each snapshot time.
    #[serde(with = "nan_rows")]
    pub frame_difference: Vec<[f64; 3]>,
    /// Symmetry error (vorticity, B) of the stationary and the moving run at each time.
    #[serde(with = "nan_rows")]
    pub symmetry_stationary: Vec<[f64; 2]>,
    #[serde(with = "nan_rows")]
    pub symmetry_moving: Vec<[f64; 2]>,
}

impl FramePair {
    /// The symmetry errors of frame 0 (stationary) or 1 (moving).
    pub fn symmetry(&self, frame: usize) -> &[[f64; 2]] {
        if frame == 0 {
            &self.symmetry_stationary
        } else {
            &self.symmetry_moving
        }
    }
}

/// What a case gave.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseResult {
    /// The frame velocity U of the moving runs.
    pub u: f64,
    pub times: Vec<f64>,
    /// Per method, stationary then moving.
    pub runs: Vec<RunStats>,
    pub pairs: Vec<FramePair>,
    /// FLIP's set-up (ppc, jitter, order, inverse, Courant number) for the report's intro.
    pub flip_setup: Option<FlipSetup>,
    /// The main case's maps.
    pub maps: Option<Maps>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlipSetup {
    pub ppc: [i64; 2],
    pub jitter: f64,
    pub order: i64,
    pub inverse: String,
    pub courant: f64,
}

/// Run the case's runs one after another (their wall times compare); a stopped run is a result.
pub fn run(case: &Case, progress: bool) -> Result<CaseResult, StudyError> {
    let mut runs = Vec::new();
    for (method, frame, spec) in case.specs() {
        runs.push((method, frame, run_case(&spec, progress)?));
    }
    let times = case.snapshot_times();
    let u = runs.iter().find(|r| r.1 == 1).map_or(0.0, |r| frame_velocity(&r.2));
    let stats = runs.iter().map(|(m, frame, r)| stats(*m, *frame, r, case.keeps_history())).collect();
    let pairs = runs.chunks(2).map(|p| pair(p[0].0, &p[0].2, &p[1].2, &times, u)).collect();
    let flip_setup = runs.iter().find(|r| r.0 == Method::Flip).map(|r| flip_setup(&r.2));
    let main = (case.role == super::plan::Role::Main).then(|| {
        let get = |m: Method, frame: usize| runs.iter().find(|r| r.0 == m && r.1 == frame).map(|r| &r.2);
        maps([get(Method::Flip, 0), get(Method::Flip, 1), get(Method::Ppm, 0), get(Method::Ppm, 1)], &times, u)
    });
    Ok(CaseResult { u, times, runs: stats, pairs, flip_setup, maps: main.transpose()? })
}

/// The frame velocity U of a run (the scene's `frame_velocity`).
fn frame_velocity(run: &Run) -> f64 {
    let s = &run.settings;
    let ly = s.extent[1][1] - s.extent[1][0];
    let omega = s.params.get("omega").and_then(|v| v.as_float()).unwrap_or(2.0 * PI / REVOLUTION);
    match s.params.get("frame_velocity") {
        Some(toml::Value::String(_)) => omega * ly / (2.0 * PI),
        Some(v) => v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).unwrap_or(0.0),
        None => 0.0,
    }
}

/// The snapshot of a run at time t (none if the run stopped before).
pub fn snap(run: &Run, t: f64) -> Option<&Snapshot> {
    run.snapshot_at(t).filter(|s| (s.t - t).abs() < 1e-6 * REVOLUTION)
}

/// Linear interpolation of (t, y) at x (t increasing; clamped at the ends).
fn interp(t: &[f64], y: &[f64], x: f64) -> f64 {
    if t.is_empty() {
        return f64::NAN;
    }
    let k = t.partition_point(|&s| s < x);
    if k == 0 {
        return y[0];
    }
    if k >= t.len() {
        return y[t.len() - 1];
    }
    let f = (x - t[k - 1]) / (t[k] - t[k - 1]);
    y[k - 1] + f * (y[k] - y[k - 1])
}

/// A history column on the common time grid of [0, t_end].
fn on_grid(run: &Run, name: &str, t_end: f64) -> Vec<f64> {
    let (t, y) = (run.column("t"), run.column(name));
    (0..TIME_GRID).map(|k| interp(&t, &y, t_end * k as f64 / (TIME_GRID - 1) as f64)).collect()
}

fn stats(method: Method, frame: usize, run: &Run, keep_history: bool) -> RunStats {
    let t = run.column("t");
    let h = run.column("ohmic");
    let e = run.column("e_mag");
    let span = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
    let e0 = e.first().copied().unwrap_or(0.0);
    let gain = if span > 0.0 { trapezoid(&t, &e.iter().map(|v| v - e0).collect::<Vec<_>>()) / span } else { f64::NAN };
    let metric = |k: &str| run.metric(k).unwrap_or(f64::NAN);
    let number = |k: &str| run.number(k).unwrap_or(f64::NAN);
    // The grid spans the revolution (every run of the study has t_end = T).
    let t_end = run.settings.t_end;
    RunStats {
        method,
        frame,
        numbers: RunNumbers {
            label: run.label.clone(),
            n: run.settings.nx,
            ohmic_peak: metric("ohmic_peak"),
            ohmic_peak_time: metric("ohmic_peak_time"),
            ohmic_end: h.last().copied().unwrap_or(f64::NAN),
            ohmic_total: trapezoid(&t, &h),
            e_mag_gain_mean: gain,
            e_mag_final_over_initial: metric("e_mag_final_over_initial"),
            symmetry_error_vorticity: metric("symmetry_error_vorticity"),
            symmetry_error_b: metric("symmetry_error_b"),
            steps: number("steps"),
            t_end: number("t_end"),
            stopped: run.stopped.clone(),
        },
        wall_s: number("wall_s"),
        time_per_step_s: number("time_per_step_s"),
        ohmic_on_grid: on_grid(run, "ohmic", t_end),
        e_mag_on_grid: on_grid(run, "e_mag", t_end),
        ohmic: if keep_history { t.iter().copied().zip(h.iter().copied()).collect() } else { Vec::new() },
    }
}

/// Frame differences and symmetry errors of a method's stationary and moving runs.
fn pair(method: Method, stationary: &Run, moving: &Run, times: &[f64], u: f64) -> FramePair {
    let frame_difference = times
        .iter()
        .map(|&t| match (snap(stationary, t), snap(moving, t), snap(stationary, 0.0), snap(moving, 0.0)) {
            (Some(x), Some(y), Some(x0), Some(y0)) => frame_difference(x, y, x0, y0, u, 0.0),
            _ => [f64::NAN; 3],
        })
        .collect();
    let sym = |run: &Run, uk: f64| -> Vec<[f64; 2]> {
        times
            .iter()
            .map(|&t| match snap(run, t) {
                Some(s) => [symmetry_error(s, uk, &[&s.vorticity]), symmetry_error(s, uk, &[&s.b[0], &s.b[1]])],
                None => [f64::NAN; 2],
            })
            .collect()
    };
    FramePair {
        method,
        frame_difference,
        symmetry_stationary: sym(stationary, frame_velocity(stationary)),
        symmetry_moving: sym(moving, frame_velocity(moving)),
    }
}

fn flip_setup(run: &Run) -> FlipSetup {
    let key = |k: &str| run.settings.method.keys.get(k);
    let ppc = |d: usize| key("ppc").and_then(|v| v.as_array()?[d].as_integer()).unwrap_or_default();
    FlipSetup {
        ppc: [ppc(0), ppc(1)],
        jitter: key("jitter").and_then(toml::Value::as_float).unwrap_or_default(),
        order: key("order").and_then(toml::Value::as_integer).unwrap_or_default(),
        inverse: key("inverse").and_then(toml::Value::as_str).unwrap_or_default().to_string(),
        courant: run.settings.method.courant,
    }
}
