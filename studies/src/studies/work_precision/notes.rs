//! The report's prose per problem: its set-up, the inverse variants and what the numbers show.

use super::analysis::{Findings, ProblemFindings, TimeStepLadder};
use super::measures::Measure;
use super::plan::{Method, Problem, RT_AMPLITUDE, RT_ATWOOD, RT_FIELD, RT_T_END};
use super::report::sci2;
use super::run::{ContactErrors, LoopErrors, Measured};
use crate::study::format::measured;
use flipmhd::scene::generators::rt_growth_rate;

pub fn problem_intro(problem: Problem) -> String {
    match problem {
        Problem::Alfven => "Linear Alfven wave (amplitude 1e-6, B0 along k = 2 pi x), one period (t = 1) in a periodic box nx x 4 of \
             square cells (y extent 4/nx; the wave does not vary in y). Exact: the travelling wave.\n\n"
            .into(),
        Problem::AlfvenOblique | Problem::FastOblique => format!(
            "The 2-D linear-wave test of Eulerian MHD codes (the set-up of Athena's `linear_wave` problem, Gardiner & Stone \
             2008; Stone et al. 2008 for the eigenvectors and their normalisation), scene `{}`: periodic box sqrt 5 x sqrt 5 / \
             2, k along the box diagonal (63.43 degrees from x, wavelength 1), rho = 1, p = 1/gamma, B = (1, sqrt 2, 0.5) along \
             k, across it in the plane and out of it, amplitude 1e-6; one period (t = {}), meshes nx x nx/2 (square cells, \
             32 x 16 to 256 x 128). Exact: the travelling wave, back at the start after one period. The error is the norm those \
             codes report, so this harness's errors stand beside the published ones on the same problem; the 1-D strip above is \
             kept for its own sake.\n\n",
            if problem == Problem::AlfvenOblique { "linear_alfven_oblique.toml" } else { "linear_fast_oblique.toml" },
            if problem == Problem::AlfvenOblique { "1" } else { "0.5, c_f = 2" },
        ),
        Problem::FieldLoop => "Gardiner-Stone loop (A_z = 1e-3 max(0.3 - r, 0)) carried at u = (2, 1) through the periodic box \
             [-1, 1] x [-0.5, 0.5] for two crossings (t = 2), meshes nx x nx/2. Exact: the translated initial loop, with the \
             analytic loop energy amplitude^2 pi R^2 / 2. Measured over the last cell crossing before t = 1.9 (never a whole \
             number of cells on any mesh) and, named as commensurate, at t = 2.\n\n"
            .into(),
        Problem::Contact => "B_z = +-0.25 carried along y at u = 8 (a = 25) through a periodic 50-long column for two transits \
             (t = 12.5), walls in x. The problem does not vary in x, so the box is 4 cells across with square cells (x extent \
             4 dy = 200/ny) instead of the paper's 10 x 50; ny = 20 ... 320 puts both jumps (y = 0 and 25) on cell edges at t = 0 \
             and again at t = 12.5, so the headline is read over the last cell crossing before t = 12.396 instead. \
             Delta_B (Eq. 37) is not used as the error: it is a volume integral (it scales with the box) and measures the change \
             against the initial grid state, not against the exact profile; its second-transit mean per unit area is in \
             `runs.csv` for reference.\n\n"
            .into(),
        Problem::Rt => format!(
            "Rayleigh-Taylor, rho 1 : 4 (Atwood 0.6), (kA)^2/kg = {RT_FIELD} (Table I row 2), hydrostatic start with interface \
             velocity amplitude {RT_AMPLITUDE:e}, meshes nx x nx/2 (30 x 15 is the paper's), t_end = {RT_T_END}. Theory: gamma / \
             sqrt(kg) = sqrt(0.6 - {RT_FIELD}) = {:.4}; with the discrete k' in the magnetic term it is {:.4} at ny = 15, {:.4} \
             at ny = 60 (both errors are in `runs.csv`; the difference is below 0.3%).\n\n",
            rt_growth_rate(RT_ATWOOD, RT_FIELD, None),
            rt_growth_rate(RT_ATWOOD, RT_FIELD, Some(15)),
            rt_growth_rate(RT_ATWOOD, RT_FIELD, Some(60))
        ),
    }
}

/// Stopped runs, the inverse variants, and observations of one problem.
pub fn problem_notes(p: &ProblemFindings, f: &Findings) -> String {
    let mut s = String::new();
    let stopped: Vec<String> =
        p.rungs.iter().filter_map(|r| r.result.stopped.as_ref().map(|m| format!("{} n = {} ({m})", r.method.label(), r.n))).collect();
    if !stopped.is_empty() {
        s.push_str(&format!("Stopped runs: {}.\n\n", stopped.join("; ")));
    }
    let diffs: Vec<String> = p
        .variants
        .iter()
        .map(|v| {
            let errs: Vec<String> = v.error_ratio.iter().map(|(m, (a, b))| format!("{} {a:.4}-{b:.4}", m.key())).collect();
            format!(
                "{}: error over the lumped inverse's error on the same meshes {}; wall time {:.1}-{:.1}x the lumped run's",
                v.method.label(),
                errs.join(", "),
                v.wall_ratio.0,
                v.wall_ratio.1
            )
        })
        .collect();
    if !diffs.is_empty() {
        s.push_str(&format!("Inverse variants: {}.\n\n", diffs.join("; ")));
    }
    s.push_str(&observations(p, f));
    s
}

fn observations(p: &ProblemFindings, f: &Findings) -> String {
    let last = |m: Method| p.rungs_of(m).last().copied();
    match p.problem {
        Problem::Alfven => {
            let pe: Vec<String> = [Method::Flip, Method::Ppm]
                .iter()
                .filter_map(|&m| last(m).map(|r| (m, r)))
                .filter_map(|(m, r)| match &r.result.measured {
                    Some(Measured::Alfven { phase_speed_rel_err, amplitude_ratio, .. }) => Some(format!(
                        "{} at n = {}: phase-speed error {}, amplitude ratio {amplitude_ratio:.6}",
                        m.label(),
                        r.n,
                        sci2(*phase_speed_rel_err)
                    )),
                    _ => None,
                })
                .collect();
            format!("Finest rungs: {}.\n\n", pe.join("; "))
        }
        Problem::AlfvenOblique => wave_notes(p),
        Problem::FastOblique => wave_notes(p) + &time_step_notes(f),
        Problem::FieldLoop => loop_notes(p),
        Problem::Contact => contact_notes(p),
        Problem::Rt => {
            let rates = |m: Method| -> Vec<String> {
                p.rungs_of(m)
                    .iter()
                    .filter_map(|r| match &r.result.measured {
                        Some(Measured::Rt { growth_rate, growth_rate_se, fit_t0, fit_t1 }) => {
                            Some(format!("n = {}: gamma {}, window [{fit_t0}, {fit_t1:.2}]", r.n, measured(*growth_rate, *growth_rate_se)))
                        }
                        _ => None,
                    })
                    .collect()
            };
            format!(
                "Fitted rates (theory {:.4}): FLIP {}; PPM {}.\n\n",
                f.rt_theory_k,
                rates(Method::Flip).join("; "),
                rates(Method::Ppm).join("; ")
            )
        }
    }
}

/// The oblique wave's norm variants on the finest rungs.
fn wave_notes(p: &ProblemFindings) -> String {
    let rows: Vec<String> = [Method::Flip, Method::Ppm]
        .iter()
        .filter_map(|&m| p.rungs_of(m).last().map(|r| (m, *r)))
        .filter_map(|(m, r)| match &r.result.measured {
            Some(Measured::Wave(w)) => Some(format!(
                "{} at {} x {}: norm {} (momenta at the vertices: {}; against its own start: {}; of the start: {}), L1 error \
                 of the main variable {} (relative)",
                m.label(),
                r.result.nx,
                r.result.ny,
                sci2(w.rms),
                sci2(w.rms_staggered),
                sci2(w.rms_vs_start),
                sci2(w.rms_t0),
                sci2(w.l1_rel)
            )),
            _ => None,
        })
        .collect();
    format!("Finest rungs: {}.\n\n", rows.join("; "))
}

/// The fast wave's error against the time step on one mesh: where its first order in the
/// resolution ladder comes from.
fn time_step_notes(f: &Findings) -> String {
    let Some(first) = f.time_step.first() else { return String::new() };
    let rows: Vec<String> = f
        .time_step
        .iter()
        .map(|l| {
            let errors: Vec<String> = l.dt.iter().zip(&l.error).map(|(dt, e)| format!("{} at dt = {dt:.5}", sci2(*e))).collect();
            format!("{}, theta = {}: {}; order in dt {}", l.method.label(), l.theta, errors.join(", "), measured(l.order_dt, l.order_dt_se))
        })
        .collect();
    // The reading: the time part's share of a rung's error for theta = 1, and the error left
    // as dt -> 0 (the methods' spatial errors on this mesh).
    let implicit: Vec<&TimeStepLadder> = f.time_step.iter().filter(|l| l.theta == 1.0).collect();
    let shares: Vec<String> = implicit
        .iter()
        .map(|l| format!("{} {:.0}%, error left as dt -> 0 {}", l.method.label(), 100.0 * l.time_share, measured(l.spatial, l.spatial_se)))
        .collect();
    let mostly_time = !implicit.is_empty() && implicit.iter().all(|l| l.time_share > 0.5);
    let reading = if mostly_time {
        "more than half of each method's error at the ladder's step is time error, linear in dt: the resolution \
         ladder's first order is the time error of the shared Lagrangean phase (the ladder cuts the step with the cells, \
         dt ~ dx), not a property of either transport, and it hides the difference between the transports' spatial errors"
    } else {
        "the time error is not the larger part of every method's error at the ladder's step"
    };
    let half = f.time_step.iter().find(|l| l.theta == 0.5);
    let full = half.and_then(|h| implicit.iter().find(|l| l.method == h.method));
    let theta_text = match (half, full) {
        (Some(h), Some(i)) => format!(
            " With theta = 1/2 the error at the ladder's step is {:.2} of theta = 1's ({}). Why it stays first order in dt: \
             the force takes p* = p^n - theta dt rho c^2 div u^(n+1), but the mesh moves with u^(n+1) and the internal energy \
             takes the work on the mean vertex velocity, so a sound wave's factor per step is |lambda|^2 = (1 + (1 - beta) a^2) \
             / (1 + theta a^2) (a = c k dt, beta = (gamma + 1) / (2 gamma)) and it loses pi a (theta + beta - 1) of its amplitude \
             a period: first order in dt for theta = 1 and theta = 1/2 alike (for gamma = 5/3, theta = 1/2 damps 0.375 of \
             theta = 1's; tests/foundation.rs holds the acoustic wave to this map within 1.5e-3). A second-order step would \
             move the mesh with the time-centred velocity (not built).",
            h.error[0] / i.error[0],
            h.method.label()
        ),
        _ => String::new(),
    };
    format!(
        "Time step (the same {} x {} mesh, the ladder's step halved and quartered; theta is the implicitness of the pressure \
         in the shared Lagrangean phase, 1 in every scene): {}. Fitting error = a + b dt: the time part b dt at the \
         ladder's step is {}; {reading}.{theta_text}\n\n",
        first.nx,
        first.ny,
        rows.join("; "),
        shares.join("; ")
    )
}

/// A FLIP or PPM rung's loop energies.
fn loop_of(p: &ProblemFindings, m: Method, n: usize) -> Option<&LoopErrors> {
    p.rungs_of(m).into_iter().find(|r| r.n == n).and_then(|r| match &r.result.measured {
        Some(Measured::FieldLoop(e)) => Some(e),
        _ => None,
    })
}

/// The loop's start against the analytic energy, the must-show of issue 11, and FLIP at the
/// commensurate end against the window.
fn loop_notes(p: &ProblemFindings) -> String {
    let starts = |m: Method| -> String {
        let v: Vec<String> =
            p.rungs_of(m).iter().filter_map(|r| loop_of(p, m, r.n).map(|e| format!("{:.4} at n = {}", e.energy_start, r.n))).collect();
        format!("{} {}", m.label(), v.join(", "))
    };
    let kept = |m: Method, n: usize| {
        loop_of(p, m, n)
            .and_then(|e| e.samples.last().map(|s| (s, e.energy_start)))
            .map_or("n/a (not run)".to_string(), |(s, e0)| format!("{:.4}, {:.4} of its own start", s.energy, s.energy / e0))
    };
    let ppm_start = loop_of(p, Method::Ppm, 64)
        .map_or("n/a (not run)".to_string(), |e| format!("{:.5} (|1 - E/E_a| = {})", e.energy_start, sci2((1.0 - e.energy_start).abs())));
    let mut s = format!(
        "Start against the analytic loop energy, E_mag(0) / E_analytic: {}; {}.\n\n\
         Issue 11 asks, at t = 1.9 against the analytic energy: FLIP keeps >= 0.99 at 128 x 64 (here {}) and >= 0.97 at 64 x 32 \
         (here {}); PPM's start within 1e-3 of it at 64 x 32 (here {ppm_start}). Not met where the start falls short: no \
         start from cell averages can meet it, since |B| jumps from the amplitude to 0 at r = R and a cell the circle cuts \
         keeps the square of its covered fraction of the energy instead of the fraction, a first-order deficit (about 4 h / \
         (3 pi R) for straight cuts; the starts above halve per halving of the cell). Both methods start from the same state, \
         and what the transport loses is the fraction of its own start.\n\n",
        starts(Method::Flip),
        starts(Method::Ppm),
        kept(Method::Flip, 128),
        kept(Method::Flip, 64),
    );
    let flip = p.measures.iter().find(|m| m.measure == Measure::LoopEmag).and_then(|m| m.ladder(Method::Flip));
    if let (Some(l), Some(c)) =
        (flip, p.measures.iter().find(|m| m.measure == Measure::LoopEmagCommensurate).and_then(|m| m.ladder(Method::Flip)))
    {
        let rows: Vec<String> =
            l.n.iter()
                .zip(&l.bands)
                .zip(&c.error)
                .map(|((n, b), e)| {
                    format!(
                        "n = {n}: {} at t = 2, {} [{}, {}] over the last crossing before 1.9",
                        sci2(*e),
                        sci2(b.mean),
                        sci2(b.min),
                        sci2(b.max)
                    )
                })
                .collect();
        s.push_str(&format!("FLIP's energy lost at the commensurate t = 2 beside the window: {}.\n\n", rows.join("; ")));
    }
    s
}

/// The contact's start error and FLIP at the commensurate end against the window.
fn contact_notes(p: &ProblemFindings) -> String {
    let of = |m: Method| -> Vec<(usize, ContactErrors)> {
        p.rungs_of(m)
            .iter()
            .filter_map(|r| if let Some(Measured::Contact(e)) = &r.result.measured { Some((r.n, e.clone())) } else { None })
            .collect()
    };
    let starts = |m: Method| -> String {
        let v: Vec<String> = of(m).iter().map(|(n, e)| format!("{} at ny = {n}", sci2(e.exact_at_t0))).collect();
        format!("{} {}", m.label(), v.join(", "))
    };
    let mut s = format!(
        "Start: L1 error of B_z at t = 0 against the exact cell averages (+-b0, the jumps on cell edges): {}; {}.\n\n",
        starts(Method::Flip),
        starts(Method::Ppm)
    );
    let window = p.measures.iter().find(|m| m.measure == Measure::ContactBz).and_then(|m| m.ladder(Method::Flip));
    if let Some(l) = window {
        let rows: Vec<String> = of(Method::Flip)
            .iter()
            .zip(&l.bands)
            .map(|((n, e), b)| {
                format!(
                    "ny = {n}: change {} and error {} at t = 12.5, error {} [{}, {}] over the last crossing before 12.396",
                    sci2(e.transport),
                    sci2(e.exact),
                    sci2(b.mean),
                    sci2(b.min),
                    sci2(b.max)
                )
            })
            .collect();
        s.push_str(&format!(
            "FLIP at the commensurate t = 12.5 (particles back at their starting offsets) beside the window: {}.\n\n",
            rows.join("; ")
        ));
    }
    s
}
