//! Findings of the work-precision study: the errors of every rung, the observed orders of
//! convergence, the common error levels and what the inverse variants change (no I/O). The
//! wall-time readings (time to an error level, the fastest method, cost per step) are kept
//! apart, in fields that are not serialised: they come from the cases' [`Cost`], which
//! differs from run to run, and findings are compared bit for bit.

use super::measures::{Band, Measure, MEASURES};
use super::plan::{ladder, time_step_check, Case, Method, Problem, TimeStep, PROBLEMS, RT_ATWOOD, RT_FIELD, RUNG_TIME_STEP};
use super::run::CaseResult;
use crate::study::{fit, Cost, Done};
use flipmhd::scene::generators::rt_growth_rate;
use serde::Serialize;

/// One finished run.
#[derive(Clone, Debug, Serialize)]
pub struct Rung {
    pub problem: Problem,
    pub method: Method,
    pub n: usize,
    /// A time-step variant's step and theta (absent on a ladder's rung).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_step: Option<TimeStep>,
    #[serde(flatten)]
    pub result: CaseResult,
    /// Wall time and CPU time of the run (not serialised: cost, not a finding).
    #[serde(skip)]
    pub cost: Cost,
}

impl Rung {
    /// The rung's time step: its variant's, or a ladder rung's own.
    pub fn time_step(&self) -> TimeStep {
        self.time_step.unwrap_or(RUNG_TIME_STEP)
    }

    pub fn error(&self, m: Measure) -> f64 {
        m.value(self.result.measured.as_ref(), self.n).value
    }

    /// Wall time of one step (s).
    pub fn time_per_step(&self) -> f64 {
        self.cost.wall_s / self.result.steps as f64
    }
}

/// Convergence of one method on one measure.
#[derive(Clone, Debug, Serialize)]
pub struct Ladder {
    pub method: Method,
    pub n: Vec<f64>,
    pub error: Vec<f64>,
    /// For a measure over a window: its band on each rung (the error is the band's mean).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bands: Vec<Band>,
    /// For a fitted measure: the standard error of each rung's error (a rung whose error is
    /// not at least twice it is a bound, not a measurement).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub error_se: Vec<f64>,
    /// Least-squares slope of log error against log n, negated, with its standard error.
    pub order_fit: f64,
    pub order_fit_se: f64,
    /// Between the two finest rungs.
    pub order_finest_pair: f64,
    /// Wall time of each rung (s; not serialised: cost).
    #[serde(skip)]
    pub wall_s: Vec<f64>,
}

impl Ladder {
    fn new(method: Method, rungs: &[&Rung], m: Measure) -> Ladder {
        let n: Vec<f64> = rungs.iter().map(|r| r.n as f64).collect();
        let values: Vec<_> = rungs.iter().map(|r| m.value(r.result.measured.as_ref(), r.n)).collect();
        let error: Vec<f64> = values.iter().map(|v| v.value).collect();
        let bands: Vec<Band> = values.iter().filter_map(|v| v.band).collect();
        let error_se: Vec<f64> = values.iter().filter_map(|v| v.se).collect();
        let points: Vec<(f64, f64)> = n.iter().map(|n| n.ln()).zip(error.iter().copied()).collect();
        let fit = fit::log_line(&points, f64::NEG_INFINITY, f64::INFINITY);
        let k = n.len();
        let order_finest_pair = if k < 2 { f64::NAN } else { -(error[k - 1] / error[k - 2]).ln() / (n[k - 1] / n[k - 2]).ln() };
        Ladder {
            method,
            order_fit: fit.map_or(f64::NAN, |l| -l.slope),
            order_fit_se: fit.map_or(f64::NAN, |l| l.slope_se),
            order_finest_pair,
            wall_s: rungs.iter().map(|r| r.cost.wall_s).collect(),
            bands: if bands.len() == n.len() { bands } else { Vec::new() },
            error_se: if error_se.len() == n.len() { error_se } else { Vec::new() },
            n,
            error,
        }
    }

    /// (wall time, error) of each rung, in order of refinement; a rung whose error is a bound
    /// counts with its bound (a method reaches a level only where it is measured to).
    pub fn wall_error(&self) -> Vec<(f64, f64)> {
        self.wall_s.iter().copied().zip(self.reached()).collect()
    }

    /// Each rung's error, or its bound where it is one.
    fn reached(&self) -> Vec<f64> {
        (0..self.n.len()).map(|k| self.bound(k)).collect()
    }

    /// (n, error) of each rung.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.n.iter().copied().zip(self.error.iter().copied()).collect()
    }

    /// Whether rung k's error is a bound: not at least twice its standard error.
    pub fn is_bound(&self, k: usize) -> bool {
        self.error_se.get(k).is_some_and(|se| !(self.error[k].abs() >= 2.0 * se))
    }

    /// The bound on rung k's error, |error| + 2 se (the error itself where it is measured).
    pub fn bound(&self, k: usize) -> f64 {
        self.error[k].abs() + if self.is_bound(k) { 2.0 * self.error_se[k] } else { 0.0 }
    }

    /// Slope of log wall time against log n.
    pub fn wall_exponent(&self) -> f64 {
        let p: Vec<(f64, f64)> = self.n.iter().map(|n| n.ln()).zip(self.wall_s.iter().copied()).collect();
        fit::log_slope(&p, f64::NEG_INFINITY, f64::INFINITY)
    }

    fn min_error(&self) -> f64 {
        self.reached().into_iter().filter(|e| e.is_finite() && *e > 0.0).fold(f64::INFINITY, f64::min)
    }

    fn coarsest_error(&self) -> f64 {
        self.reached().into_iter().find(|e| e.is_finite() && *e > 0.0).unwrap_or(f64::NAN)
    }
}

/// How a method reaches an error level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reach {
    /// Between two rungs: wall time interpolated linearly in log error - log time.
    Interpolated(f64),
    /// Already at its coarsest rung: at most this time.
    AtCoarsest(f64),
    NotReached,
}

impl Reach {
    pub fn time(self) -> Option<f64> {
        match self {
            Reach::Interpolated(t) | Reach::AtCoarsest(t) => Some(t),
            Reach::NotReached => None,
        }
    }
}

/// The wall time at which a ladder (wall, error) in order of refinement first reaches `level`.
pub fn time_at(points: &[(f64, f64)], level: f64) -> Reach {
    let pts: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.0 > 0.0 && p.1.is_finite() && p.1 > 0.0).collect();
    let Some(first) = pts.first() else { return Reach::NotReached };
    if first.1 <= level {
        return Reach::AtCoarsest(first.0);
    }
    for w in pts.windows(2) {
        let ((t0, e0), (t1, e1)) = (w[0], w[1]);
        if e0 > level && e1 <= level {
            let f = (level.ln() - e0.ln()) / (e1.ln() - e0.ln());
            return Reach::Interpolated((t0.ln() + f * (t1.ln() - t0.ln())).exp());
        }
    }
    Reach::NotReached
}

/// The smallest of 1, 2, 5 x 10^k at or above x (`up`), or the largest at or below it.
pub fn nice(x: f64, up: bool) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return f64::NAN;
    }
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    let steps = [1.0, 2.0, 5.0, 10.0];
    if up {
        p * steps.iter().copied().find(|&s| s >= m * (1.0 - 1e-12)).unwrap_or(10.0)
    } else {
        p * steps.iter().rev().copied().find(|&s| s <= m * (1.0 + 1e-12)).unwrap_or(1.0)
    }
}

/// An error level at which the methods' wall times are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LevelKind {
    /// The smallest error both FLIP (lumped) and PPM reach, rounded up.
    Common,
    /// The smaller of the two coarsest errors, rounded down (where the ladders overlap widely).
    Loose,
}

/// A level reading: which method reaches an error level first (from wall times: cost).
#[derive(Clone, Debug)]
pub struct LevelReading {
    pub level: f64,
    pub kind: LevelKind,
    pub reach: Vec<(Method, Reach)>,
    pub winner: Option<Method>,
    /// Next-fastest time over the winner's.
    pub margin: f64,
}

fn reading(ladders: &[Ladder], level: f64, kind: LevelKind) -> LevelReading {
    let reach: Vec<(Method, Reach)> = ladders.iter().map(|l| (l.method, time_at(&l.wall_error(), level))).collect();
    let mut times: Vec<(Method, f64)> = reach.iter().filter_map(|(m, r)| r.time().map(|t| (*m, t))).collect();
    times.sort_by(|a, b| a.1.total_cmp(&b.1));
    let winner = times.first().map(|w| w.0);
    let margin = if times.len() >= 2 { times[1].1 / times[0].1 } else { f64::NAN };
    LevelReading { level, kind, reach, winner, margin }
}

/// One error measure across the methods.
#[derive(Clone, Debug, Serialize)]
pub struct MeasureFindings {
    pub measure: Measure,
    pub ladders: Vec<Ladder>,
    /// The levels the wall times are read at: (level, kind).
    pub levels: Vec<(f64, LevelKind)>,
    /// The wall times at each level (not serialised: cost).
    #[serde(skip)]
    pub readings: Vec<LevelReading>,
}

impl MeasureFindings {
    pub fn ladder(&self, m: Method) -> Option<&Ladder> {
        self.ladders.iter().find(|l| l.method == m)
    }
}

/// A FLIP inverse variant against the lumped inverse on the same rungs.
#[derive(Clone, Debug, Serialize)]
pub struct Variant {
    pub method: Method,
    /// Per measure, the range (min, max) of the variant's error over the lumped one's.
    pub error_ratio: Vec<(Measure, (f64, f64))>,
    /// Range of the variant's wall time over the lumped one's (not serialised: cost).
    #[serde(skip)]
    pub wall_ratio: (f64, f64),
}

/// One problem: its measures, runs and variants.
#[derive(Clone, Debug, Serialize)]
pub struct ProblemFindings {
    pub problem: Problem,
    pub measures: Vec<MeasureFindings>,
    pub rungs: Vec<Rung>,
    pub variants: Vec<Variant>,
}

impl ProblemFindings {
    pub fn rungs_of(&self, m: Method) -> Vec<&Rung> {
        self.rungs.iter().filter(|r| r.method == m).collect()
    }
}

/// The fast wave's error against the time step on one mesh, for one method and theta.
#[derive(Clone, Debug, Serialize)]
pub struct TimeStepLadder {
    pub method: Method,
    pub theta: f64,
    pub nx: usize,
    pub ny: usize,
    /// The largest time step of each run, coarse to fine.
    pub dt: Vec<f64>,
    pub error: Vec<f64>,
    /// Least-squares slope of log error against log dt, with its standard error.
    pub order_dt: f64,
    pub order_dt_se: f64,
    /// The error as a + b dt (least squares): a, the error left as dt -> 0 on this mesh (its
    /// spatial part), with its standard error ...
    pub spatial: f64,
    pub spatial_se: f64,
    /// ... and b dt over the error at the ladder's own step (the time part's share there).
    pub time_share: f64,
}

/// What the study found.
#[derive(Clone, Debug, Serialize)]
pub struct Findings {
    pub quick: bool,
    pub problems: Vec<ProblemFindings>,
    /// The fast wave's time-step check.
    pub time_step: Vec<TimeStepLadder>,
    /// Chandrasekhar's rate for the RT row used, continuum k.
    pub rt_theory_k: f64,
}

impl Findings {
    pub fn rungs(&self) -> impl Iterator<Item = &Rung> {
        self.problems.iter().flat_map(|p| p.rungs.iter())
    }
}

/// The findings of every planned case.
pub fn analyse(done: &[Done<Case, CaseResult>]) -> Findings {
    let quick = done.first().is_some_and(|d| d.case.quick);
    let all: Vec<Rung> = done
        .iter()
        .map(|d| Rung {
            problem: d.case.problem,
            method: d.case.method,
            n: d.case.n,
            time_step: d.case.time_step,
            result: d.result.clone(),
            cost: d.cost,
        })
        .collect();
    let rungs: Vec<Rung> = all.iter().filter(|r| r.time_step.is_none()).cloned().collect();
    let problems = PROBLEMS.iter().map(|&p| problem(p, quick, &rungs)).collect();
    Findings { quick, problems, time_step: time_step_ladders(quick, &all), rt_theory_k: rt_growth_rate(RT_ATWOOD, RT_FIELD, None) }
}

/// The fast wave's error against the time step: per (method, theta) of the check, its runs
/// on the check's mesh (a ladder's rung is the theta-1, unrefined point), coarse step first.
fn time_step_ladders(quick: bool, all: &[Rung]) -> Vec<TimeStepLadder> {
    let (n, variants, refinements) = time_step_check(quick);
    variants
        .into_iter()
        .filter_map(|(method, theta)| {
            let runs: Vec<&Rung> = refinements
                .iter()
                .filter_map(|&refine| {
                    let t = TimeStep { refine, theta };
                    all.iter().find(|r| r.problem == Problem::FastOblique && r.method == method && r.n == n && r.time_step() == t)
                })
                .collect();
            let first = runs.first()?;
            let dt: Vec<f64> = runs.iter().map(|r| r.result.dt_max).collect();
            let error: Vec<f64> = runs.iter().map(|r| r.error(Measure::FastObliqueRms)).collect();
            let points: Vec<(f64, f64)> = dt.iter().map(|d| d.ln()).zip(error.iter().copied()).collect();
            let line = fit::log_line(&points, f64::NEG_INFINITY, f64::INFINITY);
            let linear = fit::line(&dt.iter().copied().zip(error.iter().copied()).collect::<Vec<_>>());
            Some(TimeStepLadder {
                method,
                theta,
                nx: first.result.nx,
                ny: first.result.ny,
                order_dt: line.map_or(f64::NAN, |l| l.slope),
                order_dt_se: line.map_or(f64::NAN, |l| l.slope_se),
                spatial: linear.map_or(f64::NAN, |l| l.intercept),
                spatial_se: linear.map_or(f64::NAN, |l| l.intercept_se),
                time_share: linear.map_or(f64::NAN, |l| l.slope * dt[0] / error[0]),
                dt,
                error,
            })
        })
        .collect()
}

fn problem(problem: Problem, quick: bool, all: &[Rung]) -> ProblemFindings {
    let rungs: Vec<Rung> = all.iter().filter(|r| r.problem == problem).cloned().collect();
    let methods: Vec<Method> = ladder(problem, quick).into_iter().map(|(m, _)| m).collect();
    let of = |m: Method| -> Vec<&Rung> { rungs.iter().filter(|r| r.method == m).collect() };
    let measures: Vec<MeasureFindings> = MEASURES
        .iter()
        .filter(|m| m.problem() == problem)
        .map(|&measure| {
            let ladders: Vec<Ladder> = methods.iter().map(|&m| Ladder::new(m, &of(m), measure)).collect();
            let get = |m: Method| ladders.iter().find(|l| l.method == m).expect("FLIP and PPM ladders in every problem");
            let (lf, lp) = (get(Method::Flip), get(Method::Ppm));
            let common = nice(lf.min_error().max(lp.min_error()), true);
            let loose = nice(lf.coarsest_error().min(lp.coarsest_error()), false);
            let mut levels = vec![(common, LevelKind::Common)];
            if loose.is_finite() && loose > 3.0 * common {
                levels.push((loose, LevelKind::Loose));
            }
            // The wall times are read on the headline measures only.
            if !measure.headline() {
                levels.clear();
            }
            let readings = levels.iter().map(|&(level, kind)| reading(&ladders, level, kind)).collect();
            MeasureFindings { measure, ladders, levels, readings }
        })
        .collect();
    let variants =
        [Method::FlipSeries, Method::FlipExact].iter().filter_map(|&m| variant(m, &of(m), &of(Method::Flip), &measures)).collect();
    ProblemFindings { problem, measures, rungs, variants }
}

/// The variant's errors and wall times over the lumped inverse's on the rungs both ran.
fn variant(method: Method, runs: &[&Rung], base: &[&Rung], measures: &[MeasureFindings]) -> Option<Variant> {
    let range = |v: &[f64]| v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| (a.min(c), b.max(c)));
    let pairs: Vec<(&Rung, &Rung)> = runs.iter().filter_map(|r| base.iter().find(|b| b.n == r.n).map(|b| (*r, *b))).collect();
    if pairs.is_empty() {
        return None;
    }
    let error_ratio = measures
        .iter()
        .filter_map(|mf| {
            let m = mf.measure;
            let v: Vec<f64> = pairs
                .iter()
                .filter_map(|(r, b)| {
                    let (a, e) = (r.error(m), b.error(m));
                    (a.is_finite() && e.is_finite() && e != 0.0).then_some(a / e)
                })
                .collect();
            (!v.is_empty()).then(|| (m, range(&v)))
        })
        .collect();
    let walls: Vec<f64> = pairs.iter().map(|(r, b)| r.cost.wall_s / b.cost.wall_s).collect();
    Some(Variant { method, error_ratio, wall_ratio: range(&walls) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_reading_interpolates_in_log_log() {
        let pts = [(1.0, 1e-1), (10.0, 1e-3)];
        match time_at(&pts, 1e-2) {
            Reach::Interpolated(t) => assert!((t - 10f64.sqrt()).abs() < 1e-12),
            r => panic!("{r:?}"),
        }
        assert_eq!(time_at(&pts, 0.5), Reach::AtCoarsest(1.0));
        assert_eq!(time_at(&pts, 1e-4), Reach::NotReached);
        assert_eq!(nice(3.7e-3, true), 5e-3);
        assert_eq!(nice(3.7e-3, false), 2e-3);
        assert!((nice(1e-2, true) - 1e-2).abs() < 1e-18);
    }
}
