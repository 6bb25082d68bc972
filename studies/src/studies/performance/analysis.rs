//! Finished performance cases -> findings: per-step costs with their standard errors, the
//! phase tables, the cost exponent, the 2-thread speed-up, throughput against the bandwidth
//! bound, FLIP over PPM on the eddy, time to accuracy, the 1-/2-thread bit check and the
//! targets. No I/O.

use super::plan::{Case, Family, Method};
use super::reference as r;
use super::run::CaseResult;
use crate::studies::work_precision::{time_at, Reach};
use crate::study::{fit, Done};
use serde::Serialize;

/// A value and its standard error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Est {
    pub value: f64,
    pub se: f64,
}

impl Est {
    /// The mean of samples and its standard error (NaN with one sample).
    pub fn mean(xs: &[f64]) -> Est {
        let n = xs.len() as f64;
        let m = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
        Est { value: m, se: if xs.len() > 1 { (var / n).sqrt() } else { f64::NAN } }
    }

    /// a / b with the errors combined in quadrature (relative).
    pub fn ratio(a: Est, b: Est) -> Est {
        let v = a.value / b.value;
        Est { value: v, se: v.abs() * ((a.se / a.value).powi(2) + (b.se / b.value).powi(2)).sqrt() }
    }

    /// k / self.
    pub fn inverse_times(self, k: f64) -> Est {
        let v = k / self.value;
        Est { value: v, se: v * self.se / self.value }
    }
}

/// One case, reduced.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub id: String,
    pub family: Family,
    pub method: Method,
    pub n: usize,
    pub threads: usize,
    /// The round of a repeated case (0 for the others).
    pub round: usize,
    pub cells: usize,
    pub particles: usize,
    pub steps: usize,
    /// Wall time per timed step.
    pub step_s: Est,
    /// Process CPU over wall time of the timed steps (how many cores were busy).
    pub cpu_over_wall: f64,
    pub start_wall_s: f64,
    pub start_cpu_s: f64,
    /// Start plus every step (the whole run for a run to its end).
    pub total_wall_s: f64,
    pub total_cpu_s: f64,
    /// Sum of the phase times over the timed steps' wall time.
    pub phases_over_wall: f64,
    pub load_start: f64,
    pub load_end: f64,
    pub commit: String,
    pub fingerprint: String,
    pub accuracy: Option<f64>,
    /// The implicit pressure's solves, factorisations and iterations over the run, and its
    /// wall time per timed step.
    pub pressure: Option<flipmhd::lagrangean::pressure::SolveCounts>,
    pub pressure_step_s: f64,
    /// Particle-steps/s (FLIP) or cell-steps/s (PPM), and the same per thread.
    pub throughput: Est,
    pub throughput_per_thread: f64,
}

/// One phase of a scaling case: wall time per step.
#[derive(Clone, Debug, Serialize)]
pub struct PhaseCost {
    pub key: String,
    pub per_step_s: f64,
    pub share: f64,
}

/// A scaling case's phases.
#[derive(Clone, Debug, Serialize)]
pub struct PhaseTable {
    pub method: Method,
    pub n: usize,
    pub threads: usize,
    pub phases: Vec<PhaseCost>,
    /// Step wall time not inside any phase (the loop, the observers).
    pub outside_s: f64,
    pub step_s: f64,
}

/// The cost exponent p of time per step ~ cells^p.
#[derive(Clone, Debug, Serialize)]
pub struct Exponent {
    pub method: Method,
    pub threads: usize,
    pub fit: Option<fit::Line>,
    pub cells: (usize, usize),
}

/// Time per step on 1 thread over 2 threads.
#[derive(Clone, Debug, Serialize)]
pub struct Speedup {
    pub family: Family,
    pub method: Method,
    pub n: usize,
    pub speedup: Est,
    pub bits_equal: bool,
}

/// FLIP over PPM on the eddy with each method at its faster thread count: on a 50 x 50 mesh a
/// second thread can cost a method more than it gives in a window, and a ratio at one thread
/// count would count that against one of them.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct EddyBest {
    pub flip_step_s: Est,
    pub flip_threads: usize,
    pub ppm_step_s: Est,
    pub ppm_threads: usize,
    pub ratio: Est,
}

/// What the machine's second thread gives a probe: the time of its fixed work on 1 thread over
/// that on 2, the mean over the rounds (with one round, the pair's ratio with the repetitions'
/// errors).
#[derive(Clone, Debug, Serialize)]
pub struct Ceiling {
    pub family: Family,
    pub rounds: usize,
    pub speedup: Est,
    /// Each thread count's time per repetition, the mean over the rounds.
    pub one_s: Est,
    pub two_s: Est,
}

/// FLIP over PPM time per step on the eddy, over the rounds in which both ran.
#[derive(Clone, Debug, Serialize)]
pub struct EddyRatio {
    pub family: Family,
    pub threads: usize,
    pub rounds: usize,
    /// The mean of the rounds' ratios with its standard error between rounds (with one round,
    /// the ratio of the one pair with the steps' errors).
    pub ratio: Est,
    /// Each method's time per step, the mean over the rounds (the same errors).
    pub flip_step_s: Est,
    pub ppm_step_s: Est,
}

/// Wall (and CPU) time a method's ladder needs to reach an error level.
#[derive(Clone, Debug, Serialize)]
pub struct ReachAt {
    pub family: Family,
    pub method: Method,
    /// The error level (field loop: 1 - energy kept).
    pub level: f64,
    /// Where the level comes from (an Athena++ run, a rung of the PPM ladder).
    pub source: String,
    pub wall_s: Option<f64>,
    pub cpu_s: Option<f64>,
    /// The coarsest rung is already at the level: the time is an upper bound.
    pub at_coarsest: bool,
}

/// The machine while the study ran.
#[derive(Clone, Debug, Serialize)]
pub struct Machine {
    pub commits: Vec<String>,
    pub load_min: f64,
    pub load_max: f64,
    /// Cases whose load average at start or end exceeded 1.5 (a busy machine).
    pub busy_cases: Vec<String>,
    /// Mean process CPU over wall time of the 2-thread cases' timed steps (near 2 when both
    /// cores were theirs).
    pub cpu_over_wall_2t: f64,
}

/// A target of the issue, with this code's number.
#[derive(Clone, Debug, Serialize)]
pub struct Target {
    pub what: String,
    pub target: String,
    pub before: String,
    pub reference: String,
    pub measured: String,
    /// None where the plan has no case for it.
    pub met: Option<bool>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Findings {
    pub quick: bool,
    pub machine: Machine,
    pub rows: Vec<Row>,
    pub phase_tables: Vec<PhaseTable>,
    pub exponents: Vec<Exponent>,
    pub speedups: Vec<Speedup>,
    pub eddy: Vec<EddyRatio>,
    pub ceilings: Vec<Ceiling>,
    pub reach: Vec<ReachAt>,
    pub targets: Vec<Target>,
}

impl Findings {
    /// The eddy's FLIP over PPM with each method at its faster thread count.
    pub fn eddy_best(&self, family: Family) -> Option<EddyBest> {
        let of = |pick: fn(&EddyRatio) -> Est| {
            self.eddy.iter().filter(|e| e.family == family).map(|e| (pick(e), e.threads)).min_by(|a, b| a.0.value.total_cmp(&b.0.value))
        };
        let ((flip, flip_threads), (ppm, ppm_threads)) = (of(|e| e.flip_step_s)?, of(|e| e.ppm_step_s)?);
        Some(EddyBest { flip_step_s: flip, flip_threads, ppm_step_s: ppm, ppm_threads, ratio: Est::ratio(flip, ppm) })
    }

    /// The case's row of the first round.
    pub fn row(&self, family: Family, method: Method, n: usize, threads: usize) -> Option<&Row> {
        self.rounds(family, method, n, threads).into_iter().next()
    }

    /// The case's rows of every round it ran in, in the order of the rounds.
    pub fn rounds(&self, family: Family, method: Method, n: usize, threads: usize) -> Vec<&Row> {
        let mut v: Vec<&Row> =
            self.rows.iter().filter(|r| r.family == family && r.method == method && r.n == n && r.threads == threads).collect();
        v.sort_by_key(|r| r.round);
        v
    }

    /// A run's whole wall time (start and steps): the mean over its rounds with the error of
    /// their spread, or the one run's (error NaN).
    pub fn total_wall(&self, family: Family, method: Method, n: usize, threads: usize) -> Option<(Est, usize)> {
        let walls: Vec<f64> = self.rounds(family, method, n, threads).iter().map(|r| r.total_wall_s).collect();
        (!walls.is_empty()).then(|| (Est::mean(&walls), walls.len()))
    }

    /// Rows of a family and method on `threads` of the first round, in order of n.
    pub fn ladder(&self, family: Family, method: Method, threads: usize) -> Vec<&Row> {
        let mut v: Vec<&Row> =
            self.rows.iter().filter(|r| r.family == family && r.method == method && r.threads == threads && r.round == 0).collect();
        v.sort_by_key(|r| r.n);
        v
    }

    pub fn speedup(&self, family: Family, method: Method, n: usize) -> Option<&Speedup> {
        self.speedups.iter().find(|s| s.family == family && s.method == method && s.n == n)
    }
}

/// The findings from every planned case.
pub fn analyse(done: &[Done<Case, CaseResult>]) -> Findings {
    let rows: Vec<Row> = done.iter().map(row).collect();
    let mut f = Findings {
        quick: done.first().is_some_and(|d| d.case.quick),
        machine: machine(&rows),
        phase_tables: done.iter().filter(|d| d.case.family == Family::Scaling).map(phase_table).collect(),
        exponents: Vec::new(),
        speedups: speedups(&rows),
        eddy: Vec::new(),
        ceilings: Vec::new(),
        reach: Vec::new(),
        targets: Vec::new(),
        rows,
    };
    f.exponents =
        [Method::Flip, Method::Ppm].iter().flat_map(|&m| [1, 2].map(|t| exponent(&f.ladder(Family::Scaling, m, t), m, t))).collect();
    f.eddy = eddy_ratios(&f);
    f.ceilings = ceilings(&f);
    f.reach = reach(&f);
    f.targets = super::targets::targets(&f);
    f
}

fn row(d: &Done<Case, CaseResult>) -> Row {
    let (c, x) = (&d.case, &d.result);
    let step_s = Est::mean(&x.step_wall_s);
    let work = if c.method == Method::Flip { x.particles } else { x.cells } as f64;
    let throughput = step_s.inverse_times(work);
    Row {
        id: d.id.clone(),
        family: c.family,
        method: c.method,
        n: c.n,
        threads: x.threads,
        round: c.round,
        cells: x.cells,
        particles: x.particles,
        steps: x.steps,
        step_s,
        cpu_over_wall: x.cpu_s / x.wall_s,
        start_wall_s: x.start_wall_s,
        start_cpu_s: x.start_cpu_s,
        total_wall_s: x.start_wall_s + x.wall_s,
        total_cpu_s: x.start_cpu_s + x.cpu_s,
        phases_over_wall: x.phases_s() / x.wall_s,
        load_start: x.load_start,
        load_end: x.load_end,
        commit: x.commit.clone(),
        fingerprint: x.fingerprint.clone(),
        accuracy: x.accuracy,
        pressure: x.pressure,
        pressure_step_s: x.phase(flipmhd::simulation::Phase::Pressure.key()) / x.steps.max(1) as f64,
        throughput,
        throughput_per_thread: throughput.value / x.threads as f64,
    }
}

/// The load limit above which a case is flagged as run on a busy machine.
pub const QUIET_LOAD: f64 = 1.5;

fn machine(rows: &[Row]) -> Machine {
    let mut commits: Vec<String> = rows.iter().map(|r| r.commit.clone()).collect();
    commits.sort();
    commits.dedup();
    let loads = rows.iter().flat_map(|r| [r.load_start, r.load_end]).filter(|l| l.is_finite());
    let (lo, hi) = loads.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), l| (a.min(l), b.max(l)));
    Machine {
        commits,
        load_min: lo,
        load_max: hi,
        busy_cases: rows.iter().filter(|r| r.load_start > QUIET_LOAD || r.load_end > QUIET_LOAD).map(|r| r.id.clone()).collect(),
        cpu_over_wall_2t: {
            let two: Vec<f64> = rows.iter().filter(|r| r.threads == 2).map(|r| r.cpu_over_wall).collect();
            two.iter().sum::<f64>() / two.len() as f64
        },
    }
}

/// The phases in the order of the step, from the stored phase keys.
pub const PHASE_ROWS: [(&str, &str); 10] = [
    ("time_step", "time step (Courant and explicit limits)"),
    ("to_grid", "particles -> grid (with e_p and the cell internal energy after the projection)"),
    ("projection", "projection solve (Eqs. 11-12)"),
    ("pressure", "pressure solve (assembly, numeric factorisation, solve)"),
    ("lagrangean_rest", "rest of the Lagrangean phase"),
    ("to_particles", "grid -> particles (Eq. 24 / Eq. 36)"),
    ("convection", "move + locate (FLIP) / PPM remap"),
    ("sort", "sort by cell + weights (FLIP)"),
    ("diagnostics", "diagnostics (history row)"),
    ("outside", "outside the phases (loop, observers)"),
];

fn phase_table(d: &Done<Case, CaseResult>) -> PhaseTable {
    let x = &d.result;
    let k = x.steps as f64;
    let phases: Vec<PhaseCost> = PHASE_ROWS[..9]
        .iter()
        .map(|(key, _)| PhaseCost { key: key.to_string(), per_step_s: x.phase(key) / k, share: x.phase(key) / x.wall_s })
        .collect();
    PhaseTable {
        method: d.case.method,
        n: d.case.n,
        threads: x.threads,
        phases,
        outside_s: (x.wall_s - x.phases_s()) / k,
        step_s: x.wall_s / k,
    }
}

/// The fit of ln(time per step) against ln(cells) over a ladder.
pub fn exponent_fit(points: &[(usize, f64)]) -> Option<fit::Line> {
    let pts: Vec<(f64, f64)> = points.iter().filter(|p| p.1 > 0.0).map(|&(c, t)| ((c as f64).ln(), t.ln())).collect();
    fit::line(&pts)
}

fn exponent(ladder: &[&Row], method: Method, threads: usize) -> Exponent {
    let pts: Vec<(usize, f64)> = ladder.iter().map(|r| (r.cells, r.step_s.value)).collect();
    Exponent { method, threads, fit: exponent_fit(&pts), cells: (pts.first().map_or(0, |p| p.0), pts.last().map_or(0, |p| p.0)) }
}

/// The whole step's speed-ups (the machine probes' are [`Ceiling`]s).
fn speedups(rows: &[Row]) -> Vec<Speedup> {
    rows.iter()
        .filter(|r| r.threads == 1 && !r.family.probe())
        .filter_map(|one| {
            let two = rows
                .iter()
                .find(|r| r.threads == 2 && r.family == one.family && r.method == one.method && r.n == one.n && r.round == one.round)?;
            Some(Speedup {
                family: one.family,
                method: one.method,
                n: one.n,
                speedup: Est::ratio(one.step_s, two.step_s),
                bits_equal: one.fingerprint == two.fingerprint,
            })
        })
        .collect()
}

/// Each row of `a` with the row of `b` from the same round (rounds `b` lacks are left out).
fn by_round<'a>(a: impl Iterator<Item = &'a Row>, b: impl Iterator<Item = &'a Row> + Clone) -> Vec<(&'a Row, &'a Row)> {
    a.filter_map(|x| Some((x, b.clone().find(|y| y.round == x.round)?))).collect()
}

/// One estimate from the pairs of the rounds: one pair's own (its steps' errors), or the mean
/// over the rounds with the error of their spread.
fn over_rounds(pairs: &[(&Row, &Row)], each: fn(&Row, &Row) -> Est) -> Option<Est> {
    match pairs {
        [] => None,
        [(a, b)] => Some(each(a, b)),
        _ => Some(Est::mean(&pairs.iter().map(|(a, b)| each(a, b).value).collect::<Vec<_>>())),
    }
}

fn ceilings(f: &Findings) -> Vec<Ceiling> {
    [Family::ComputeProbe, Family::StreamProbe]
        .into_iter()
        .filter_map(|family| {
            let of = |t: usize| f.rows.iter().filter(move |r| r.family == family && r.threads == t);
            let pairs = by_round(of(1), of(2));
            Some(Ceiling {
                family,
                rounds: pairs.len(),
                speedup: over_rounds(&pairs, |a, b| Est::ratio(a.step_s, b.step_s))?,
                one_s: over_rounds(&pairs, |a, _| a.step_s)?,
                two_s: over_rounds(&pairs, |_, b| b.step_s)?,
            })
        })
        .collect()
}

fn eddy_ratios(f: &Findings) -> Vec<EddyRatio> {
    let mut out = Vec::new();
    for family in [Family::Eddy, Family::EddyMoving] {
        for threads in [1, 2] {
            let of = |m: Method| f.rows.iter().filter(move |r| r.family == family && r.method == m && r.threads == threads);
            let pairs = by_round(of(Method::Flip), of(Method::Ppm));
            let (Some(ratio), Some(flip_step_s), Some(ppm_step_s)) = (
                over_rounds(&pairs, |a, b| Est::ratio(a.step_s, b.step_s)),
                over_rounds(&pairs, |a, _| a.step_s),
                over_rounds(&pairs, |_, b| b.step_s),
            ) else {
                continue;
            };
            out.push(EddyRatio { family, threads, rounds: pairs.len(), ratio, flip_step_s, ppm_step_s });
        }
    }
    out
}

/// The error of a time-to-accuracy row: 1 - energy kept (field loop), the norm (wave).
pub fn error_of(r: &Row) -> Option<f64> {
    let a = r.accuracy?;
    Some(if matches!(r.family, Family::FieldLoop | Family::FieldLoopDirect) { 1.0 - a } else { a })
}

fn reach_of(f: &Findings, family: Family, method: Method, level: f64, source: String) -> ReachAt {
    let ladder = f.ladder(family, method, 2);
    let at = |t: fn(&Row) -> f64| {
        let pts: Vec<(f64, f64)> = ladder.iter().filter_map(|r| Some((t(r), error_of(r)?))).collect();
        time_at(&pts, level)
    };
    let (wall, cpu) = (at(|r| r.total_wall_s), at(|r| r.total_cpu_s));
    ReachAt { family, method, level, source, wall_s: wall.time(), cpu_s: cpu.time(), at_coarsest: matches!(wall, Reach::AtCoarsest(_)) }
}

/// Time to accuracy: the field loop at the energy kept by each Athena++ run, the oblique wave
/// at each error of PPM's ladder.
fn reach(f: &Findings) -> Vec<ReachAt> {
    let mut out = Vec::new();
    for a in r::ATHENA_LOOP {
        let source = format!("Athena++ {} {} x {} ({} s, one core)", a.reconstruction, a.nx, a.ny, a.wall_s);
        for m in [Method::Flip, Method::Ppm] {
            out.push(reach_of(f, Family::FieldLoop, m, 1.0 - a.kept, source.clone()));
        }
    }
    for rung in f.ladder(Family::AlfvenOblique, Method::Ppm, 2) {
        let Some(level) = error_of(rung) else { continue };
        let source = format!("PPM {} x {}", rung.n, rung.n / 2);
        for m in [Method::Flip, Method::Ppm] {
            out.push(reach_of(f, Family::AlfvenOblique, m, level, source.clone()));
        }
    }
    out
}
