//! The work-precision cases: one run per problem, method and rung of its resolution ladder.

use crate::study::{CaseSpec, Options, StudyCase};
use serde::{Deserialize, Serialize};

/// Rayleigh-Taylor: the field row (kA)^2/kg of Table I used here, Atwood number, initial
/// amplitude, fit window (as in the `rt` study: [4, 8], ended where sqrt(enstrophy) first
/// exceeds 0.05), end time, and the time step at 30 x 15 (scaled with the cell size).
pub const RT_FIELD: f64 = 0.1675;
pub const RT_ATWOOD: f64 = 0.6;
pub const RT_AMPLITUDE: f64 = 1e-4;
pub const RT_FIT: (f64, f64) = (4.0, 8.0);
pub const RT_LINEAR_LIMIT: f64 = 0.05;
pub const RT_T_END: f64 = 9.0;
pub const RT_DT_30: f64 = 0.05;

/// Contact: domain length along the flow, cells across it (a thin box: the problem does not
/// vary in x), field strength, and the time of two transits.
pub const CONTACT_LY: f64 = 50.0;
pub const CONTACT_NX: usize = 4;
pub const CONTACT_B0: f64 = 0.25;
/// The flow speed along y (the scene file `contact.toml`).
pub const CONTACT_U: f64 = 8.0;
pub const CONTACT_T_END: f64 = 12.5;

/// Contact: the measurement time, ny/60 cells short of two transits (u t / dy = 2 ny - ny/60):
/// a third or two thirds of a cell away from a whole number of cells on every rung of the
/// ladders (20 ... 320), so FLIP's particles are not at their starting offsets (issue 11).
pub const CONTACT_T_MEASURE: f64 = CONTACT_T_END - 5.0 / 48.0;

/// Alfven wave: cells across the thin direction.
pub const ALFVEN_NY: usize = 4;

/// The oblique waves' box (the scene files `linear_alfven_oblique.toml`,
/// `linear_fast_oblique.toml`): sqrt 5 x sqrt 5 / 2, one wavelength along each side.
pub const OBLIQUE_BOX: [f64; 2] = [2.23606797749979, 1.118033988749895];

/// Field loop: the end (two crossings in x and y: every mesh has moved a whole number of
/// cells) and the measurement time (SPEC 4: 1.9 n cells in x and 0.95 n in y, 0.2 to 0.8 of a
/// cell off a whole number on every rung of the ladders, 32 ... 256).
pub const LOOP_T_END: f64 = 2.0;
pub const LOOP_T_MEASURE: f64 = 1.9;
/// The loop: A_z = amplitude max(radius - r, 0) about the box centre, carried at (2, 1) through
/// the periodic box [-1, 1] x [-0.5, 0.5] (the scene file `field_loop.toml`).
pub const LOOP_AMPLITUDE: f64 = 1e-3;
pub const LOOP_RADIUS: f64 = 0.3;
pub const LOOP_VELOCITY: [f64; 2] = [2.0, 1.0];
pub const LOOP_BOX: [[f64; 2]; 2] = [[-1.0, 1.0], [-0.5, 0.5]];
/// Samples of a transport measure over its window (the last cell crossing), ends included.
pub const WINDOW_INTERVALS: usize = 8;

/// The analytic magnetic energy of the loop, amplitude^2 pi R^2 / 2 (|B| = amplitude inside r < R).
pub fn loop_energy() -> f64 {
    0.5 * LOOP_AMPLITUDE * LOOP_AMPLITUDE * std::f64::consts::PI * LOOP_RADIUS * LOOP_RADIUS
}

/// A problem with an exact or a theoretical answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Problem {
    Alfven,
    /// The oblique 2-D Alfven wave of the Eulerian regression tests (Gardiner & Stone 2008).
    AlfvenOblique,
    /// The oblique 2-D fast magnetosonic wave of the same set-up.
    FastOblique,
    FieldLoop,
    Contact,
    Rt,
}

pub const PROBLEMS: [Problem; 6] =
    [Problem::Alfven, Problem::AlfvenOblique, Problem::FastOblique, Problem::FieldLoop, Problem::Contact, Problem::Rt];

impl Problem {
    pub fn key(self) -> &'static str {
        match self {
            Problem::Alfven => "alfven",
            Problem::AlfvenOblique => "alfven_oblique",
            Problem::FastOblique => "fast_oblique",
            Problem::FieldLoop => "field_loop",
            Problem::Contact => "contact",
            Problem::Rt => "rt",
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Problem::Alfven => "Linear Alfven wave",
            Problem::AlfvenOblique => "Oblique linear Alfven wave (2-D)",
            Problem::FastOblique => "Oblique linear fast wave (2-D)",
            Problem::FieldLoop => "Field-loop advection",
            Problem::Contact => "Magnetic contact discontinuity",
            Problem::Rt => "Magnetic Rayleigh-Taylor growth rate",
        }
    }

    /// What the resolution n of a rung counts.
    pub fn resolution(self) -> &'static str {
        match self {
            Problem::Alfven => "nx = cells per wavelength (box nx x 4, square cells)",
            Problem::AlfvenOblique | Problem::FastOblique => "nx (mesh nx x nx/2 on sqrt 5 x sqrt 5 / 2)",
            Problem::FieldLoop => "nx (mesh nx x nx/2 on [-1, 1] x [-0.5, 0.5])",
            Problem::Contact => "ny = cells along the flow (box 4 x ny, square cells)",
            Problem::Rt => "nx (mesh nx x nx/2; ny = nx/2 cells per wavelength)",
        }
    }

    /// The mesh (nx, ny) of rung n.
    pub fn mesh(self, n: usize) -> (usize, usize) {
        match self {
            Problem::Alfven => (n, ALFVEN_NY),
            Problem::FieldLoop | Problem::Rt | Problem::AlfvenOblique | Problem::FastOblique => (n, n / 2),
            Problem::Contact => (CONTACT_NX, n),
        }
    }

    /// Cells the flow crosses per unit time along x and y on rung n (zero where it does not
    /// move); None for a problem without transport.
    pub fn cells_per_time(self, n: usize) -> Option<[f64; 2]> {
        let (nx, ny) = self.mesh(n);
        match self {
            Problem::FieldLoop => {
                let dx = [(LOOP_BOX[0][1] - LOOP_BOX[0][0]) / nx as f64, (LOOP_BOX[1][1] - LOOP_BOX[1][0]) / ny as f64];
                Some([LOOP_VELOCITY[0] / dx[0], LOOP_VELOCITY[1] / dx[1]])
            }
            Problem::Contact => Some([0.0, CONTACT_U / (CONTACT_LY / ny as f64)]),
            Problem::Alfven | Problem::AlfvenOblique | Problem::FastOblique | Problem::Rt => None,
        }
    }

    /// A transport measure's window on rung n: the last cell crossing before the measurement
    /// time (the time over which every offset of the flow within a cell comes round once).
    pub fn window(self, n: usize) -> Option<(f64, f64)> {
        let rates = self.cells_per_time(n)?;
        let slowest = rates.iter().copied().filter(|r| *r > 0.0).fold(f64::INFINITY, f64::min);
        let t1 = if self == Problem::FieldLoop { LOOP_T_MEASURE } else { CONTACT_T_MEASURE };
        Some((t1 - 1.0 / slowest, t1))
    }

    /// The times a transport measure is sampled at on rung n: over its window, ends included.
    pub fn sample_times(self, n: usize) -> Vec<f64> {
        self.window(n)
            .map_or_else(Vec::new, |(t0, t1)| (0..=WINDOW_INTERVALS).map(|j| t0 + (t1 - t0) * j as f64 / WINDOW_INTERVALS as f64).collect())
    }

    /// The scene file and overrides of rung n, without the method; the oblique waves' time step
    /// divided by `refine` (1 on a ladder's rung).
    fn spec(self, label: String, n: usize, refine: u32) -> CaseSpec {
        debug_assert!(
            refine == 1 || matches!(self, Problem::AlfvenOblique | Problem::FastOblique),
            "only the oblique waves take a refined time step"
        );
        let (nx, ny) = self.mesh(n);
        let h = 1.0 / n as f64;
        let mut sets = vec![format!("mesh.nx={nx}"), format!("mesh.ny={ny}")];
        let scene = match self {
            Problem::Alfven => {
                // Square cells: the thin direction is 4 cells of dx; dt_max = 0.5 dx / A (A = 1),
                // the explicit Alfven limit of the same Courant number.
                sets.push(format!("mesh.extent=[[0.0, 1.0], [0.0, {:?}]]", ALFVEN_NY as f64 * h));
                sets.push(format!("method.dt_max={:?}", 0.5 * h));
                sets.push("output.snapshots=[]".into());
                "linear_alfven.toml"
            }
            Problem::AlfvenOblique | Problem::FastOblique => {
                // The scene's box; dt_max = 0.5 h / c (c the wave's speed, 1 or 2), the scene's
                // own cap scaled with the cell: the same Courant number on every rung.
                let (c, file) =
                    if self == Problem::AlfvenOblique { (1.0, "linear_alfven_oblique.toml") } else { (2.0, "linear_fast_oblique.toml") };
                let dt = 0.5 * (OBLIQUE_BOX[0] / nx as f64).min(OBLIQUE_BOX[1] / ny as f64) / c;
                sets.push(format!("method.dt_max={:?}", dt / f64::from(refine)));
                sets.push("output.snapshots=[]".into());
                file
            }
            Problem::FieldLoop => {
                sets.push(format!("output.snapshots=[{}]", times(self.sample_times(n), LOOP_T_END)));
                sets.push(format!("scene.t_end={LOOP_T_END:?}"));
                "field_loop.toml"
            }
            Problem::Contact => {
                let dy = CONTACT_LY / n as f64;
                sets.push(format!("mesh.extent=[[0.0, {:?}], [0.0, {CONTACT_LY:?}]]", CONTACT_NX as f64 * dy));
                sets.push(format!("output.snapshots=[{}]", times(self.sample_times(n), CONTACT_T_END)));
                sets.push(format!("scene.t_end={CONTACT_T_END:?}"));
                "contact.toml"
            }
            Problem::Rt => {
                sets.push(format!("scene.params.field={RT_FIELD:?}"));
                sets.push(format!("scene.params.amplitude={RT_AMPLITUDE:?}"));
                sets.push(format!("scene.t_end={RT_T_END:?}"));
                sets.push(format!("method.dt_max={:?}", RT_DT_30 * 30.0 / n as f64));
                sets.push("output.snapshots=[]".into());
                "rt.toml"
            }
        };
        let refs: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
        CaseSpec::new(label, scene, &refs)
    }
}

/// Snapshot times as TOML: t = 0, the samples, and the (commensurate) end.
fn times(samples: Vec<f64>, t_end: f64) -> String {
    let all: Vec<String> = std::iter::once(0.0).chain(samples).chain(std::iter::once(t_end)).map(|t| format!("{t:?}")).collect();
    all.join(", ")
}

/// A method or FLIP variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// FLIP with the lumped inverse of Eq. 24 (the default).
    Flip,
    /// FLIP with the 4-term series inverse.
    FlipSeries,
    /// FLIP with the exact inverse.
    FlipExact,
    Ppm,
}

impl Method {
    pub fn key(self) -> &'static str {
        match self {
            Method::Flip => "flip",
            Method::FlipSeries => "flip_series",
            Method::FlipExact => "flip_exact",
            Method::Ppm => "ppm",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Method::Flip => "FLIP, lumped inverse",
            Method::FlipSeries => "FLIP, series inverse (4 terms)",
            Method::FlipExact => "FLIP, exact inverse",
            Method::Ppm => "PPM",
        }
    }

    /// The `[method]` overrides.
    fn sets(self) -> &'static [&'static str] {
        match self {
            Method::Flip => &["method.kind=\"flip\"", "method.inverse=\"lumped\""],
            Method::FlipSeries => &["method.kind=\"flip\"", "method.inverse=\"series\"", "method.series_terms=4"],
            Method::FlipExact => &["method.kind=\"flip\"", "method.inverse=\"exact\""],
            Method::Ppm => &["method.kind=\"ppm\""],
        }
    }
}

/// A time-step variant of a rung: the time step divided by `refine`, the pressure's
/// implicitness `theta` (SPEC 2, step 3; 1 is the scenes' default).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStep {
    pub refine: u32,
    pub theta: f64,
}

/// A ladder's rung as a time-step variant: its own time step, the default theta.
pub const RUNG_TIME_STEP: TimeStep = TimeStep { refine: 1, theta: 1.0 };

/// The fast wave's time-step check (its resolution ladder converges at first order for both
/// methods alike): on rung n, each (method, theta) at the time step divided by each
/// refinement. The ladder's own rung is the (theta 1, refinement 1) point.
pub fn time_step_check(quick: bool) -> (usize, Vec<(Method, f64)>, [u32; 3]) {
    (if quick { 32 } else { 64 }, vec![(Method::Flip, 1.0), (Method::Ppm, 1.0), (Method::Ppm, 0.5)], [1, 2, 4])
}

/// One run: a problem on rung n of a method's ladder, or a time-step variant of a rung.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub problem: Problem,
    pub method: Method,
    pub n: usize,
    /// The plan the case belongs to (the quick plan's records never pass for the full one's).
    pub quick: bool,
    /// A time-step variant (absent on a ladder's rung).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_step: Option<TimeStep>,
}

impl StudyCase for Case {
    /// "alfven_flip_n16", "contact_ppm_n320", "quick_rt_flip_n30", "fast_oblique_ppm_n64_dt4_theta0.5".
    fn id(&self) -> String {
        let variant = self.time_step.map_or(String::new(), |t| format!("_dt{}_theta{}", t.refine, t.theta));
        format!("{}{}_{}_n{}{variant}", if self.quick { "quick_" } else { "" }, self.problem.key(), self.method.key(), self.n)
    }
}

impl Case {
    /// The scene file and overrides of this case.
    pub fn spec(&self) -> CaseSpec {
        let label = format!("{} {} n={}", self.problem.key(), self.method.key(), self.n);
        let t = self.time_step();
        let spec = self.method.sets().iter().fold(self.problem.spec(label, self.n, t.refine), |spec, s| spec.with(*s));
        if self.time_step.is_some() {
            spec.with(format!("method.theta={:?}", t.theta))
        } else {
            spec
        }
    }

    /// The case's time step: its variant's, or a rung's own.
    pub fn time_step(&self) -> TimeStep {
        self.time_step.unwrap_or(RUNG_TIME_STEP)
    }
}

/// The rungs of each method's ladder for a problem, in order of refinement.
pub fn ladder(problem: Problem, quick: bool) -> Vec<(Method, Vec<usize>)> {
    use Method::{Flip, FlipExact, FlipSeries, Ppm};
    let v = |a: &[usize]| a.to_vec();
    match (problem, quick) {
        (Problem::Alfven, true) => {
            vec![(Flip, v(&[16, 32, 64])), (FlipSeries, v(&[16, 32, 64])), (FlipExact, v(&[16, 32])), (Ppm, v(&[16, 32, 64]))]
        }
        (Problem::Alfven, false) => vec![
            (Flip, v(&[16, 32, 64, 128, 256])),
            (FlipSeries, v(&[16, 32, 64, 128, 256])),
            (FlipExact, v(&[16, 32, 64, 128])),
            (Ppm, v(&[16, 32, 64, 128, 256])),
        ],
        (Problem::AlfvenOblique | Problem::FastOblique, true) => vec![(Flip, v(&[32, 64])), (Ppm, v(&[32, 64]))],
        (Problem::AlfvenOblique | Problem::FastOblique, false) => {
            vec![(Flip, v(&[32, 64, 128, 256])), (FlipExact, v(&[32, 64])), (Ppm, v(&[32, 64, 128, 256]))]
        }
        (Problem::FieldLoop, true) => vec![(Flip, v(&[32, 64, 128])), (FlipSeries, v(&[32])), (Ppm, v(&[32, 64]))],
        (Problem::FieldLoop, false) => {
            vec![(Flip, v(&[32, 64, 128, 256])), (FlipSeries, v(&[32, 64, 128])), (FlipExact, v(&[32, 64])), (Ppm, v(&[32, 64, 128, 256]))]
        }
        (Problem::Contact, true) => {
            vec![(Flip, v(&[20, 40, 80])), (FlipSeries, v(&[20, 40, 80])), (FlipExact, v(&[20, 40, 80])), (Ppm, v(&[20, 40, 80]))]
        }
        (Problem::Contact, false) => vec![
            (Flip, v(&[20, 40, 80, 160, 320])),
            (FlipSeries, v(&[20, 40, 80, 160])),
            (FlipExact, v(&[20, 40, 80, 160])),
            (Ppm, v(&[20, 40, 80, 160, 320])),
        ],
        (Problem::Rt, true) => vec![(Flip, v(&[30, 60])), (Ppm, v(&[30, 60]))],
        (Problem::Rt, false) => {
            vec![(Flip, v(&[30, 60, 120])), (FlipSeries, v(&[30, 60])), (FlipExact, v(&[30])), (Ppm, v(&[30, 60, 120]))]
        }
    }
}

/// Every rung of every ladder, problem by problem, method by method, coarse to fine (the
/// order the legacy study ran them in), then the fast wave's time-step variants.
pub fn plan(options: &Options) -> Vec<Case> {
    let quick = options.quick;
    let rungs = PROBLEMS.iter().flat_map(|&problem| {
        ladder(problem, quick)
            .into_iter()
            .flat_map(move |(method, ns)| ns.into_iter().map(move |n| Case { problem, method, n, quick, time_step: None }))
    });
    let (n, variants, refinements) = time_step_check(quick);
    let checks = variants.into_iter().flat_map(move |(method, theta)| {
        refinements.into_iter().map(move |refine| TimeStep { refine, theta }).filter(|t| *t != RUNG_TIME_STEP).map(move |t| Case {
            problem: Problem::FastOblique,
            method,
            n,
            quick,
            time_step: Some(t),
        })
    });
    rungs.chain(checks).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance of x from the nearest whole number.
    fn off_whole(x: f64) -> f64 {
        (x - x.round()).abs()
    }

    #[test]
    fn measurement_times_are_off_a_whole_number_of_cells_on_every_rung_and_the_ends_are_on_it() {
        for quick in [true, false] {
            for problem in [Problem::FieldLoop, Problem::Contact] {
                let (t_measure, t_end) = match problem {
                    Problem::FieldLoop => (LOOP_T_MEASURE, LOOP_T_END),
                    _ => (CONTACT_T_MEASURE, CONTACT_T_END),
                };
                for (_, ns) in ladder(problem, quick) {
                    for n in ns {
                        let rates = problem.cells_per_time(n).unwrap();
                        for rate in rates.iter().filter(|r| **r > 0.0) {
                            assert!(
                                off_whole(rate * t_measure) >= 0.19,
                                "{problem:?} n = {n}: {} cells at t = {t_measure}",
                                rate * t_measure
                            );
                            assert!(off_whole(rate * t_end) < 1e-9, "{problem:?} n = {n}: the end is commensurate");
                        }
                        // The window is one crossing of the slowest direction: every offset comes round once.
                        let (t0, t1) = problem.window(n).unwrap();
                        let slowest = rates.iter().copied().filter(|r| *r > 0.0).fold(f64::INFINITY, f64::min);
                        assert!((slowest * (t1 - t0) - 1.0).abs() < 1e-12 && t1 == t_measure);
                        assert!(rates.iter().all(|r| off_whole(r * (t1 - t0)) < 1e-9), "{problem:?} n = {n}: whole crossings in x and y");
                        let times = problem.sample_times(n);
                        assert_eq!((times.len(), times[0], times[WINDOW_INTERVALS]), (WINDOW_INTERVALS + 1, t0, t1));
                    }
                }
            }
        }
    }
}
