//! The work-precision REPORT.md section and its data tables.

use super::analysis::{Findings, LevelKind, LevelReading, MeasureFindings, Reach};
use super::notes::{problem_intro, problem_notes};
use super::plan::Method;
use super::tables::{cost_table, error_table, runs_table};
use super::{MAX_REPEATS, REPEAT_UNTIL_S};
use crate::study::{Section, Table};

/// The report of the findings.
pub fn report(f: &Findings) -> Section {
    let mut md = intro(f);
    let mut winners = Table::new(["Problem", "Error measure", "Level", "Fastest", "Times"]);
    for p in &f.problems {
        md.push_str(&format!("## {}\n\n{}", p.problem.title(), problem_intro(p.problem)));
        for mf in &p.measures {
            md.push_str(&measure(mf));
            if let Some(rd) = mf.readings.iter().find(|r| r.kind == LevelKind::Common) {
                let times: Vec<String> = rd.reach.iter().map(|(m, r)| format!("{}: {}", m.key(), reach_text(*r))).collect();
                winners = winners.row([
                    p.problem.title().to_string(),
                    mf.measure.name().to_string(),
                    format!("{:.0e}", rd.level),
                    rd.winner.map_or("-".to_string(), |w| w.label().to_string()),
                    times.join("; "),
                ]);
            }
        }
        md.push_str(&problem_notes(p, f));
    }
    md.push_str(&format!("## Winners at the common error level\n\n{}\n", winners.markdown()));
    md.push_str(&format!(
        "## Cost per step\n\nTime per step (ms) and steps of every run; per cell and step in microseconds in brackets.\n\n{}\n",
        cost_table(f).markdown()
    ));
    md.push_str(&general_notes(f));
    md.push_str("\nData: `runs.csv` (every run: mesh, steps, dt range, wall time, time per step, CPU time, load, every error).\n");
    Section { markdown: md, claims: Vec::new(), tables: vec![("runs".into(), runs_table(f))] }
}

fn intro(f: &Findings) -> String {
    let walls: f64 = f.rungs().map(|r| r.cost.wall_s * r.cost.repeats as f64).sum();
    let loads: Vec<f64> = f.rungs().filter_map(|r| r.cost.load).collect();
    let (lo, hi) = loads.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &l| (a.min(l), b.max(l)));
    let threads = f.rungs().map(|r| r.cost.threads).max().unwrap_or(0);
    format!(
        "Error against wall time for FLIP (lumped inverse of Eq. 24, the default; the 4-term series inverse; the exact \
         inverse) and PPM, over a resolution ladder per problem. {} The runs go one after another, never two at once, each on \
         the machine's {threads} rayon threads; a run is repeated while its runs took under {REPEAT_UNTIL_S} s in all (at most \
         {MAX_REPEATS} runs) and the fastest kept. The wall time is that of the whole case (scene set-up, the particles' or \
         cells' start, the time loop and the measurement), with the process CPU time of the kept run (all threads) and the \
         machine's 1-minute load average after it in `runs.csv`. The machine is shared (2 cores; the load average after the \
         runs ranged from {lo:.1} to {hi:.1}, where this study's own two threads make about 2), so single wall times carry \
         noise of tens of percent, up to a factor 2-3 for short runs during heavy load; the ladders span one to three decades. \
         Sum of the runs' wall times (repeats included): {}.\n\n\
         Time steps: every rung of a ladder has the same Courant number. Alfven wave: dt = 0.5 dx / A (the explicit Alfven \
         limit; `method.dt_max` set to the same, since the scene's default cap belongs to its 32-cell mesh); field loop and \
         contact: the scenes' material Courant number 0.5 (|u| dt / dx); Rayleigh-Taylor (fluid at rest): `method.dt_max = \
         0.05 x 30 / nx` (the `rt` study keeps dt = 0.05 on every mesh instead, so its 60x30 and 120x60 rates differ a \
         little from these).\n\n\
         For each error measure: a log-log plot of error against wall time (one line per method, the rungs in order of \
         refinement), the same errors against the resolution with the observed order of convergence (least-squares slope of \
         log error against log n over the whole ladder, and between the two finest rungs), and the wall time each method \
         needs to reach a common error level, interpolated linearly in log error - log time between the rungs that bracket \
         it. The common level is the smallest error that both FLIP (lumped) and PPM reach on their ladders, rounded up to 1, 2 \
         or 5 x 10^k; where the two ladders overlap widely a second, looser level (the smaller of the two coarsest errors, \
         rounded down) is read as well. '<= t (coarsest rung)' means the method is already below the level on its coarsest \
         rung, so it needs at most that time.\n\n",
        if f.quick { "Quick variant: short ladders (see the tables)." } else { "Full variant." },
        secs(walls),
    )
}

fn reach_text(r: Reach) -> String {
    match r {
        Reach::Interpolated(t) => secs(t),
        Reach::AtCoarsest(t) => format!("<= {} (coarsest rung)", secs(t)),
        Reach::NotReached => "not reached".into(),
    }
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| f.to_uppercase().collect::<String>() + c.as_str())
}

/// One measure: definition, figures, the table of errors, bends and level readings.
fn measure(mf: &MeasureFindings) -> String {
    let key = mf.measure.key();
    let figures = if mf.measure.headline() {
        format!("![{key} against wall time](wp_{key}.png) ![{key} against resolution](conv_{key}.png)\n\n")
    } else {
        String::new()
    };
    let mut md = format!("**{}.** {}.\n\n{figures}{}\n", capitalise(mf.measure.name()), mf.measure.definition(), error_table(&mf.ladders));
    let bends: Vec<String> = mf
        .ladders
        .iter()
        .filter(|l| l.n.len() >= 3 && (l.order_finest_pair - l.order_fit).abs() > 0.4)
        .map(|l| {
            format!(
                "{}: order {} between the two finest rungs against {} over the whole ladder",
                l.method.label(),
                fixed2(l.order_finest_pair),
                fixed2(l.order_fit)
            )
        })
        .collect();
    if !bends.is_empty() {
        md.push_str(&format!("- The convergence bends: {}.\n", bends.join("; ")));
    }
    for rd in &mf.readings {
        md.push_str(&level_line(rd));
    }
    if mf.measure.headline() {
        md.push_str(&format!("\nData: `wp_{key}.csv`.\n\n"));
    } else {
        md.push('\n');
    }
    md
}

/// The wall times at one level and the fastest method.
fn level_line(rd: &LevelReading) -> String {
    let parts: Vec<String> = rd.reach.iter().map(|(m, r)| format!("{} {}", m.label(), reach_text(*r))).collect();
    let verdict = match rd.winner {
        Some(w) => {
            let bound = rd.reach.iter().any(|(m, r)| *m == w && matches!(r, Reach::AtCoarsest(_)));
            let others: Vec<&str> =
                rd.reach.iter().filter(|(m, r)| *m != w && matches!(r, Reach::AtCoarsest(_))).map(|(m, _)| m.label()).collect();
            format!(
                "fastest: **{}**{}{}{}",
                w.label(),
                if rd.margin.is_finite() { format!(", {:.1}x ahead of the next", rd.margin) } else { String::new() },
                if bound { " (its time is an upper bound: it is below the level on its coarsest rung)" } else { "" },
                if others.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; caveat: the time of {} is only an upper bound (below the level on the coarsest rung), so a \
                         coarser mesh might reach the level sooner",
                        others.join(", ")
                    )
                }
            )
        }
        None => "no method reaches it".into(),
    };
    let what = match rd.kind {
        LevelKind::Common => "common",
        LevelKind::Loose => "loose",
    };
    format!("- Error {:.0e} ({what} level): {}; {verdict}.\n", rd.level, parts.join(", "))
}

/// FLIP over PPM cost per step on the finest common rung of each problem.
fn general_notes(f: &Findings) -> String {
    let parts: Vec<String> = f
        .problems
        .iter()
        .filter_map(|p| {
            let (fl, pp) = (p.rungs_of(Method::Flip), p.rungs_of(Method::Ppm));
            let rf = fl.iter().rev().find(|rf| pp.iter().any(|rp| rp.n == rf.n))?;
            let rp = pp.iter().find(|rp| rp.n == rf.n)?;
            Some(format!("{} {:.2}x (n = {})", p.problem.key(), rf.time_per_step() / rp.time_per_step(), rf.n))
        })
        .collect();
    format!("FLIP (lumped) time per step over PPM's on the finest common rung: {}.\n", parts.join(", "))
}

pub fn secs(t: f64) -> String {
    if t >= 100.0 {
        format!("{t:.0} s")
    } else if t >= 10.0 {
        format!("{t:.1} s")
    } else if t >= 0.1 {
        format!("{t:.2} s")
    } else {
        format!("{t:.3} s")
    }
}

pub fn sci2(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2e}")
    } else {
        "-".into()
    }
}

pub fn fixed2(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2}")
    } else {
        "-".into()
    }
}
