//! One performance case: the simulation built and stepped on a pool of the case's threads,
//! with the phase clock on; wall and CPU time, the load average and the commit recorded beside
//! what the run computed. The timings are the subject of this study, so they are its result
//! (the framework's cost of the case is kept too, and agrees with them).

use super::plan::{Case, Family, LOOP_T};
use crate::studies::work_precision::loop_energy;
use crate::study::{simulation, StudyError};
use flipmhd::error::InputError;
use flipmhd::lagrangean::pressure::SolveCounts;
use flipmhd::simulation::{Event, Phase, PhaseClock, Simulation, State};
use serde::{Deserialize, Serialize};
use std::hash::{Hash, Hasher};
use std::time::{Duration, Instant};

/// Most threads a case may ask for.
pub const MAX_THREADS: usize = 64;

/// Wall time of one phase over the timed steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseTime {
    /// A core phase ([`Phase::key`]) or a back end's sub-phase ("sort").
    pub key: String,
    /// For a back end's sub-phase: the core phase it is timed inside (its time is taken out
    /// of that phase's).
    pub within: Option<String>,
    pub wall_s: f64,
}

/// What a case measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseResult {
    pub commit: String,
    pub threads: usize,
    pub cells: usize,
    /// FLIP's particles (0 for PPM).
    pub particles: usize,
    /// Wall and process CPU time (all threads, user + system) of the start
    /// (`Simulation::new`: seeding, exact moments, the first particles -> grid).
    pub start_wall_s: f64,
    pub start_cpu_s: f64,
    /// Steps timed, and the wall and process CPU time they took (the warm-up step of a
    /// fixed-step case is not among them).
    pub steps: usize,
    pub wall_s: f64,
    pub cpu_s: f64,
    /// Wall time of each timed step (history row included).
    pub step_wall_s: Vec<f64>,
    /// The timed steps by phase (sub-phases taken out of their phase).
    pub phases: Vec<PhaseTime>,
    /// The machine's 1-minute load average before the start and after the last step.
    pub load_start: f64,
    pub load_end: f64,
    /// A hash of every bit of the history rows and of the final grid (cell mass, vertex
    /// velocity, field, internal energy): equal on 1 and 2 threads when the bits are.
    pub fingerprint: String,
    /// Time of the end of the run.
    pub t: f64,
    /// Field loop: E_mag(t = 1.9) over the analytic loop energy. Oblique wave: the error norm
    /// after one period (metric `wave_error_rms`).
    pub accuracy: Option<f64>,
    /// The implicit pressure's solves, numeric factorisations and iterations over the whole
    /// run (start and warm-up step included).
    #[serde(default)]
    pub pressure: Option<SolveCounts>,
}

impl CaseResult {
    /// The sum of the phase times (a sub-phase's time was taken out of its phase, so both count).
    pub fn phases_s(&self) -> f64 {
        self.phases.iter().map(|p| p.wall_s).sum()
    }

    /// A phase's or sub-phase's time (0 where the run has none).
    pub fn phase(&self, key: &str) -> f64 {
        self.phases.iter().find(|p| p.key == key).map_or(0.0, |p| p.wall_s)
    }
}

/// The 1-minute load average (NaN where /proc/loadavg does not tell).
pub fn load_average() -> f64 {
    std::fs::read_to_string("/proc/loadavg").ok().and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok())).unwrap_or(f64::NAN)
}

/// Process CPU time, all threads (NaN where the platform does not tell).
fn cpu_now() -> f64 {
    cpu_time::ProcessTime::try_now().map_or(f64::NAN, |t| t.as_duration().as_secs_f64())
}

/// Refuse a case that cannot be timed: one clear line (exit 2).
pub fn check(case: &Case) -> Result<(), InputError> {
    if case.threads == 0 || case.threads > MAX_THREADS {
        return Err(InputError::new(format!(
            "performance case {}: threads = {} (expected 1 to {MAX_THREADS})",
            case.id_text(),
            case.threads
        )));
    }
    if case.steps == Some(0) {
        return Err(InputError::new(format!("performance case {}: steps = 0 (a fixed-step case times at least one step)", case.id_text())));
    }
    Ok(())
}

impl Case {
    fn id_text(&self) -> String {
        crate::study::StudyCase::id(self)
    }
}

/// Run a case on a pool of its threads.
pub fn run(case: &Case, _progress: bool) -> Result<CaseResult, StudyError> {
    check(case)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(case.threads)
        .build()
        .map_err(|e| InputError::new(format!("performance case {}: no pool of {} threads: {e}", case.id_text(), case.threads)))?;
    pool.install(|| match case.spec() {
        Some(spec) => timed(case, spec),
        None => Ok(probe(case)),
    })
}

/// One repetition of a machine probe over `a` (and, streaming, `b` and `c`), split between
/// the pool's threads in fixed chunks.
fn probe_once(family: Family, a: &mut [f64], b: &[f64], c: &[f64]) {
    use rayon::prelude::*;
    const CHUNK: usize = 1 << 11;
    if family == Family::ComputeProbe {
        // 64 steps of a contracting recurrence on each value, eight independent values at a
        // time (so that the arithmetic units, not the latency of one chain, set the pace), all
        // in registers and cache.
        a.par_chunks_mut(CHUNK).for_each(|ch| {
            for block in ch.chunks_exact_mut(8) {
                let mut y: [f64; 8] = block.try_into().expect("a block of 8");
                for _ in 0..64 {
                    for v in &mut y {
                        *v = *v * 0.999 + 2.5e-4 * *v * *v;
                    }
                }
                block.copy_from_slice(&y);
            }
        });
    } else {
        a.par_chunks_mut(CHUNK).zip(b.par_chunks(CHUNK).zip(c.par_chunks(CHUNK))).for_each(|(a, (b, c))| {
            for (x, (y, z)) in a.iter_mut().zip(b.iter().zip(c)) {
                *x = y + 0.5 * z;
            }
        });
    }
}

/// A machine probe: a fixed amount of work on the pool, each repetition timed.
fn probe(case: &Case) -> CaseResult {
    let load_start = load_average();
    let (w0, c0) = (Instant::now(), cpu_now());
    let n = case.n;
    let streaming = case.family == Family::StreamProbe;
    let other = |k: f64| if streaming { (0..n).map(|i| (i as f64 * k).sin()).collect() } else { Vec::new() };
    let mut a: Vec<f64> = (0..n).map(|i| 0.5 + 0.4 * (i as f64 * 0.1).sin()).collect();
    let (b, c): (Vec<f64>, Vec<f64>) = (other(0.3), other(0.7));
    let (start_wall_s, start_cpu_s) = (w0.elapsed().as_secs_f64(), cpu_now() - c0);
    probe_once(case.family, &mut a, &b, &c);
    let reps = case.steps.unwrap_or(1);
    let (w1, c1) = (Instant::now(), cpu_now());
    let step_wall_s: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            probe_once(case.family, &mut a, &b, &c);
            t.elapsed().as_secs_f64()
        })
        .collect();
    let (wall_s, cpu_s) = (w1.elapsed().as_secs_f64(), cpu_now() - c1);
    let mut h = std::hash::DefaultHasher::new();
    a.iter().for_each(|x| x.to_bits().hash(&mut h));
    CaseResult {
        commit: crate::run::commit(),
        threads: rayon::current_num_threads(),
        cells: n,
        particles: 0,
        start_wall_s,
        start_cpu_s,
        steps: reps,
        wall_s,
        cpu_s,
        step_wall_s,
        phases: Vec::new(),
        load_start,
        load_end: load_average(),
        fingerprint: format!("{:016x}", h.finish()),
        t: 0.0,
        accuracy: None,
        pressure: None,
    }
}

/// The observer of a timed run: nothing to do.
fn quiet(_: Event, _: &State) {}

/// Build, start and step the case, timing each part.
fn timed(case: &Case, spec: crate::study::CaseSpec) -> Result<CaseResult, StudyError> {
    let load_start = load_average();
    let (w0, c0) = (Instant::now(), cpu_now());
    let mut sim = simulation(&spec)?;
    let (start_wall_s, start_cpu_s) = (w0.elapsed().as_secs_f64(), cpu_now() - c0);
    sim.time_phases();
    let stopped = |e: flipmhd::error::Trouble| StudyError::Numerical { case: spec.label.clone(), trouble: e.to_string() };
    if case.steps.is_some() {
        // One warm-up step (first touch of every array), untimed.
        sim.run_until(&mut quiet, &mut |s| s.step >= 1).map_err(stopped)?;
    }
    let clock0 = *sim.state().phases;
    let subs0 = sim.state().backend.sub_phases();
    let target = case.steps.map(|k| k + 1);
    let mut ends = Vec::with_capacity(case.steps.unwrap_or(4096) + 1);
    let (w1, c1) = (Instant::now(), cpu_now());
    sim.run_until(&mut quiet, &mut |s| {
        ends.push(Instant::now());
        target.is_some_and(|k| s.step >= k)
    })
    .map_err(stopped)?;
    let (wall_s, cpu_s) = (w1.elapsed().as_secs_f64(), cpu_now() - c1);
    let load_end = load_average();
    let step_wall_s: Vec<f64> =
        std::iter::once(w1).chain(ends.iter().copied()).collect::<Vec<_>>().windows(2).map(|w| (w[1] - w[0]).as_secs_f64()).collect();
    let state = sim.state();
    let phases = phase_times(&clock0, state.phases, &subs0, &state.backend.sub_phases());
    let particles = state.backend.counters().iter().find(|(k, _)| *k == "particles").map_or(0, |(_, v)| *v as usize);
    Ok(CaseResult {
        commit: crate::run::commit(),
        threads: rayon::current_num_threads(),
        cells: state.mesh.ncells(),
        particles,
        start_wall_s,
        start_cpu_s,
        steps: ends.len(),
        wall_s,
        cpu_s,
        step_wall_s,
        phases,
        load_start,
        load_end,
        fingerprint: fingerprint(&sim),
        t: state.t,
        accuracy: accuracy(case.family, &state),
        pressure: state.pressure_solves,
    })
}

/// The phase times between two readings of the clock, with the back end's sub-phases taken
/// out of the phase they are timed in.
fn phase_times(
    before: &PhaseClock,
    after: &PhaseClock,
    subs_before: &[(&'static str, Phase, Duration)],
    subs_after: &[(&'static str, Phase, Duration)],
) -> Vec<PhaseTime> {
    let mut out: Vec<PhaseTime> = Phase::ALL
        .iter()
        .map(|&p| PhaseTime { key: p.key().into(), within: None, wall_s: after.spent(p).saturating_sub(before.spent(p)).as_secs_f64() })
        .collect();
    for (k, &(name, phase, d)) in subs_after.iter().enumerate() {
        let d0 = subs_before.get(k).map_or(Duration::ZERO, |s| s.2);
        let s = d.saturating_sub(d0).as_secs_f64();
        if let Some(p) = out.iter_mut().find(|p| p.key == phase.key()) {
            p.wall_s = (p.wall_s - s).max(0.0);
        }
        out.push(PhaseTime { key: name.into(), within: Some(phase.key().into()), wall_s: s });
    }
    out
}

/// A hash of the bits of the history and of the final grid.
fn fingerprint(sim: &Simulation) -> String {
    let s = sim.state();
    let mut h = std::hash::DefaultHasher::new();
    let g = s.grid;
    let arrays: [&[f64]; 8] = [&g.cmass, &g.u.x, &g.u.y, &g.u.z, &g.b.x, &g.b.y, &g.b.z, &g.eint];
    for a in s.history.rows.iter().map(|r| r.as_slice()).chain(arrays) {
        a.len().hash(&mut h);
        for x in a {
            x.to_bits().hash(&mut h);
        }
    }
    format!("{:016x}", h.finish())
}

/// The accuracy measure of a time-to-accuracy case at its end.
fn accuracy(family: Family, s: &State) -> Option<f64> {
    match family {
        Family::FieldLoop | Family::FieldLoopDirect if (s.t - LOOP_T).abs() < 1e-9 => {
            let b = &s.grid.b;
            let e: f64 = (0..b.len()).map(|c| 0.5 * (b.x[c].powi(2) + b.y[c].powi(2) + b.z[c].powi(2)) * s.geom.volume[c]).sum();
            Some(e / loop_energy())
        }
        Family::AlfvenOblique => s.scene.metrics(&s.probe()).into_iter().find(|(k, _)| k == "wave_error_rms").map(|(_, v)| v),
        _ => None,
    }
}
