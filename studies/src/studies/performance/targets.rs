//! The targets against this code's measured numbers: each MET or MISSED with the
//! number, or not measured where the plan (e.g. the quick one) has no case for it.

use super::analysis::{Est, Findings, Target};
use super::plan::{Family, Method};
use super::reference as r;
use crate::study::format::{fixed, measured};

fn target(what: &str, target: String, before: &str, reference: &str, measured: Option<(String, bool)>) -> Target {
    let (measured, met) = measured.map_or(("not in this plan".to_string(), None), |(m, ok)| (m, Some(ok)));
    Target { what: what.into(), target, before: before.into(), reference: reference.into(), measured, met }
}

/// The targets of issue 12.
pub fn targets(f: &Findings) -> Vec<Target> {
    let mut t = vec![whole_step(f)];
    t.extend(field_loop(f));
    t.extend(eddy(f));
    t.extend(exponents(f));
    t.extend(speedups(f));
    t.push(bits(f));
    t
}

fn whole_step(f: &Findings) -> Target {
    let measured = f.row(Family::Scaling, Method::Flip, 256, 2).map(|row| {
        let p = row.throughput;
        (
            format!(
                "{} ± {} M particle-steps/s ({} ms a step)",
                fixed(p.value / 1e6, 2),
                fixed(p.se / 1e6, 2),
                fixed(row.step_s.value * 1e3, 1)
            ),
            p.value >= r::TARGET_PARTICLE_STEPS_256,
        )
    });
    let bound = format!(
        "bandwidth bound {} M/s a core; {}-{} M/s with the quadratic weights",
        r::BANDWIDTH_BOUND_PER_CORE / 1e6,
        r::QUADRATIC_BOUND_PER_CORE.0 / 1e6,
        r::QUADRATIC_BOUND_PER_CORE.1 / 1e6
    );
    target(
        "whole FLIP step, 256^2, 9 particles per cell, 2 threads",
        format!(">= {} M particle-steps/s", r::TARGET_PARTICLE_STEPS_256 / 1e6),
        r::BEFORE_STEP_256,
        &bound,
        measured,
    )
}

/// A wall time over rounds: "6.98 ± 0.12 s (3 rounds)", or one run's "6.98 s".
pub(super) fn wall_text(wall: Est, rounds: usize) -> String {
    if rounds > 1 {
        format!("{} ± {} s ({rounds} rounds)", fixed(wall.value, 2), fixed(wall.se, 2))
    } else {
        format!("{} s", fixed(wall.value, 2))
    }
}

fn field_loop(f: &Findings) -> Vec<Target> {
    let athena = format!("Athena++ 128 x 64, one core: PLM {} s, PPM {} s", r::ATHENA_LOOP[0].wall_s, r::ATHENA_LOOP[1].wall_s);
    let one = |what: &str, method: Method, n: usize, limit: f64, before: &str| {
        let rounds = f.rounds(Family::FieldLoop, method, n, 2);
        let measured = f.total_wall(Family::FieldLoop, method, n, 2).zip(rounds.first()).map(|((wall, k), row)| {
            let each: Vec<String> = rounds.iter().map(|r| fixed(r.total_wall_s, 2)).collect();
            (
                format!(
                    "{} (each: {} s); the first: start {} s, {} steps, CPU {} s, energy kept {}",
                    wall_text(wall, k),
                    each.join(", "),
                    fixed(row.start_wall_s, 2),
                    row.steps,
                    fixed(row.total_cpu_s, 2),
                    row.accuracy.map_or("n/a".into(), |a| fixed(a, 3))
                ),
                wall.value <= limit,
            )
        });
        target(what, format!("<= {limit} s wall"), before, &athena, measured)
    };
    vec![
        one("field loop to t = 1.9, FLIP 128 x 64, 2 threads", Method::Flip, 128, r::TARGET_LOOP_FLIP_128_S, r::BEFORE_LOOP_FLIP_128),
        one("field loop to t = 1.9, FLIP 64 x 32, 2 threads", Method::Flip, 64, r::TARGET_LOOP_FLIP_64_S, r::BEFORE_LOOP_FLIP_64),
        one("field loop to t = 1.9, PPM 128 x 64, 2 threads", Method::Ppm, 128, r::TARGET_LOOP_PPM_128_S, r::BEFORE_LOOP_PPM_128),
    ]
}

fn eddy(f: &Findings) -> Vec<Target> {
    [(Family::Eddy, "stationary", r::BEFORE_EDDY_RATIO[0]), (Family::EddyMoving, "moving", r::BEFORE_EDDY_RATIO[1])]
        .iter()
        .map(|&(family, frame, before)| {
            // The quick plan's eddy is not the 50 x 50 one of the target. Each method at its
            // faster thread count, so that neither is charged a slow window of the other count.
            let two = f.eddy.iter().find(|e| e.family == family && e.threads == 2);
            let measured = f.eddy_best(family).filter(|_| !f.quick).map(|b| {
                let both = two.map_or(String::new(), |e| format!("; both on 2 threads: {}", measured(e.ratio.value, e.ratio.se)));
                let on = super::report::threads;
                let text =
                    format!("{} (FLIP on {}, PPM on {}){both}", measured(b.ratio.value, b.ratio.se), on(b.flip_threads), on(b.ppm_threads));
                (text, b.ratio.value <= r::TARGET_EDDY_RATIO)
            });
            let what = format!("FLIP over PPM time per step, eddy {frame} frame, each method at its faster thread count");
            target(&what, format!("<= {}", r::TARGET_EDDY_RATIO), before, &format!("the paper: {}", r::PAPER_EDDY_RATIO), measured)
        })
        .collect()
}

fn exponents(f: &Findings) -> Vec<Target> {
    f.exponents
        .iter()
        .filter(|e| e.threads == 2)
        .map(|e| {
            let what = format!("cost exponent (time per step ~ cells^p), {}, 2 threads", e.method.key().to_uppercase());
            let measured = e.fit.filter(|l| l.n > 2).map(|l| {
                (
                    format!("{} ± {} ({} to {} cells, {} sizes)", fixed(l.slope, 3), fixed(l.slope_se, 3), e.cells.0, e.cells.1, l.n),
                    l.slope <= r::TARGET_EXPONENT,
                )
            });
            let m = if f.quick { None } else { measured };
            target(&what, format!("<= {} from 64^2 to 1024^2", r::TARGET_EXPONENT), "not measured", "", m)
        })
        .collect()
}

fn speedups(f: &Findings) -> Vec<Target> {
    [(Method::Flip, 256), (Method::Flip, 1024), (Method::Ppm, 256), (Method::Ppm, 1024)]
        .iter()
        .map(|&(method, n)| {
            let measured = f
                .speedup(Family::Scaling, method, n)
                .map(|s| (format!("{} ± {}", fixed(s.speedup.value, 3), fixed(s.speedup.se, 3)), s.speedup.value >= r::TARGET_SPEEDUP));
            let what = format!("2-thread speed-up of the whole step, {} {n}^2", method.key().to_uppercase());
            let before = if method == Method::Flip { r::BEFORE_SPEEDUP } else { "not measured" };
            target(&what, format!(">= {}", r::TARGET_SPEEDUP), before, &ceiling_text(f), measured)
        })
        .collect()
}

/// The machine probes' speed-ups, "this machine's second thread: compute-bound probe
/// 1.12 ± 0.01, memory-bound 1.45 ± 0.02".
pub(super) fn ceiling_text(f: &Findings) -> String {
    let each: Vec<String> =
        f.ceilings.iter().map(|c| format!("{} probe {}", c.family.probe_kind(), measured(c.speedup.value, c.speedup.se))).collect();
    if each.is_empty() {
        String::new()
    } else {
        format!("this machine's second thread: {}", each.join(", "))
    }
}

fn bits(f: &Findings) -> Target {
    let pairs = &f.speedups;
    let equal = pairs.iter().filter(|s| s.bits_equal).count();
    let measured = (!pairs.is_empty()).then(|| (format!("{equal} of {} case pairs identical", pairs.len()), equal == pairs.len()));
    target("the same bits on 1 and 2 threads", "every pair identical".into(), "identical (a test)", "", measured)
}
