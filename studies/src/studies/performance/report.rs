//! The performance study's REPORT.md section, its claim and its data tables.

use super::analysis::{error_of, Est, Findings, Machine, PhaseTable, Row, Target, PHASE_ROWS, QUIET_LOAD};
use super::plan::{Family, Method, EDDY_ROUNDS};
use super::reference as r;
use crate::study::format::{fixed, measured, sci};
use crate::study::{Agreement, Claim, Section, Table};
use flipmhd::simulation::Phase;

/// The report of the findings.
pub fn report(f: &Findings) -> Section {
    let markdown = [
        intro(f),
        "## Targets (issue 12)\n\n".into(),
        targets_table(&f.targets).markdown(),
        "\n## Reference figures beside this code\n\n".into(),
        reference_table(f).markdown(),
        "\n## Where the time goes: the phase table\n\n".into(),
        phase_text(f),
        "\n## Cost against cells, speed-up, throughput\n\n".into(),
        scaling_text(f),
        scaling_table(f).markdown(),
        "\n## What a second thread can give on this machine: two probes\n\n".into(),
        probe_text(f),
        probe_table(f).markdown(),
        "\n## FLIP over PPM on the eddy (50 x 50; 16 x 16 in the quick plan)\n\n".into(),
        eddy_text(),
        eddy_table(f).markdown(),
        eddy_best_text(f),
        "\n## Time to accuracy\n\n".into(),
        accuracy_text(),
        ladder_table(f).markdown(),
        "\n".into(),
        reach_table(f).markdown(),
        "\n## The implicit pressure: factorisations and iterations\n\n".into(),
        pressure_text(),
        pressure_table(f).markdown(),
        "\nBefore and after: each field-loop case run again right after itself with the pressure solved directly every step \
         (`field_loop_direct`, the solve before session 5), 2 threads; the energies kept agree to round-off.\n\n"
            .into(),
        before_after_table(f).markdown(),
        "\nFigures: `cost_per_step`, `throughput`, `speedup`, `phases_flip`, `phases_ppm`, `accuracy_field_loop`, \
         `accuracy_alfven_oblique` (PNG, SVG and the CSV of each). Tables: `cases.csv` (every case with its wall and CPU time, \
         load average at start and end, threads and commit), `phases.csv`, `targets.csv`.\n"
            .into(),
    ]
    .concat();
    Section {
        markdown,
        claims: claims(f),
        tables: vec![("cases".into(), cases_csv(f)), ("phases".into(), phases_csv(f)), ("targets".into(), targets_table(&f.targets))],
    }
}

fn intro(f: &Findings) -> String {
    let m = &f.machine;
    let busy = if m.busy_cases.is_empty() {
        format!("every case started and ended with the 1-minute load average at or below {QUIET_LOAD}")
    } else {
        format!(
            "{} of {} cases saw a load average above {QUIET_LOAD} at their start or end ({}): their times are upper bounds",
            m.busy_cases.len(),
            f.rows.len(),
            m.busy_cases.join(", ")
        )
    };
    format!(
        "Each case ran alone (one after the other) on its own pool of 1 or 2 threads on this machine (2 cores), release build, \
         with the phase clock of `Simulation` on (it reads the monotonic clock once between consecutive phases and changes no \
         bit of the run). A fixed-step case takes one untimed warm-up step and then times each step; a run to its end times \
         the start (`Simulation::new`: seeding, FLIP's exact moments, the first particles -> grid) and every step. Every case \
         records its wall time, its process CPU time (all threads, user + system, from getrusage), the load average at its \
         start and end, its thread count and its commit (`cases.csv`). Commit{}: {}. **Load average over the cases: {} to {}**; {}. \
         The 2-thread cases' process CPU time over their wall time is {} on average ({}). \
         The load average includes this study's own 1 or 2 threads. Times per step are means over the timed steps with their standard errors. A value below twice its standard error is printed as its bound, < |value| + 2 se. (The framework's cost table at the end \
         lists the thread pool of the process that ran the cases; each case ran on its own pool, whose size is in the tables \
         here.)\n\n",
        if m.commits.len() == 1 { "" } else { "s" },
        m.commits.join(", "),
        fixed(m.load_min, 2),
        fixed(m.load_max, 2),
        busy,
        fixed(m.cpu_over_wall_2t, 2),
        parallelism(m)
    )
}

/// What the 2-thread cases' CPU over wall time says: their own parallelism when nothing else ran
/// (a load average of at most 2, this study's own threads included, on 2 cores), else that
/// other work shared the cores.
fn parallelism(m: &Machine) -> String {
    if m.load_max <= 2.0 {
        format!(
            "the cases' own parallelism: a load average of at most {} on 2 cores, this study's threads included, leaves no \
             room for other work, so a ratio below 2 is the share of the step that runs on one thread (each block of the \
             implicit systems is factorised and solved on one thread at these sizes: two blocks side by side on the uniform \
             flow's square cells, one for the pressure where walls couple the colours) and what the host gives a second \
             thread (the machine probes below)",
            fixed(m.load_max, 2)
        )
    } else {
        format!(
            "the load average reached {}: other work shared the 2 cores, so the 2-thread times and speed-ups do not measure \
             what two cores give; the 1-thread times are the reliable ones",
            fixed(m.load_max, 2)
        )
    }
}

fn status(t: &Target) -> &'static str {
    match t.met {
        Some(true) => "MET",
        Some(false) => "MISSED",
        None => "not measured",
    }
}

fn targets_table(targets: &[Target]) -> Table {
    targets.iter().fold(Table::new(["what", "target", "before (issue 12)", "reference", "measured", "status"]), |t, x| {
        t.row([x.what.as_str(), &x.target, &x.before, &x.reference, &x.measured, status(x)])
    })
}

fn probe_text(f: &Findings) -> String {
    let (c, m) = (super::plan::probe_size(Family::ComputeProbe, f.quick), super::plan::probe_size(Family::StreamProbe, f.quick));
    format!(
        "Two loops with no simulation in them, a fixed amount of work each, timed on 1 and on 2 threads in {} rounds (the \
         first cases of the plan) and split between the threads in fixed chunks: a compute-bound one (64 steps of a recurrence, \
         eight independent values at a time, on each of {} values, {} KiB that stay in the cache; {} repetitions) and a memory-bound one (the triad a = b + s c \
         over three arrays of {} values, {} MiB each; {} repetitions). Their speed-ups are what this machine's second thread \
         gives arithmetic and streaming: the ceilings beside which the whole step's speed-up above is to be read. What of a \
         step runs on one thread (within each block of the implicit systems, the factorisation but for its largest dense \
         updates, and the triangular solves) holds it below them.\n\n",
        f.ceilings.first().map_or(0, |x| x.rounds),
        c.0,
        c.0 * 8 / 1024,
        c.1,
        m.0,
        m.0 * 8 / (1024 * 1024),
        m.1
    )
}

fn probe_table(f: &Findings) -> Table {
    let mut t = Table::new(["probe", "rounds", "1 thread, ms a repetition", "2 threads, ms a repetition", "speed-up"]);
    for c in &f.ceilings {
        let ms = |e: Est| measured(1e3 * e.value, 1e3 * e.se);
        t = t.row([
            c.family.probe_kind().to_string(),
            c.rounds.to_string(),
            ms(c.one_s),
            ms(c.two_s),
            measured(c.speedup.value, c.speedup.se),
        ]);
    }
    t
}

fn ms(x: f64) -> String {
    fixed(1e3 * x, if x < 0.01 { 3 } else { 1 })
}

/// The Athena++ figures of the issue and the bandwidth bound beside this code's numbers.
fn reference_table(f: &Findings) -> Table {
    let mut t = Table::new(["quantity", "reference (issue 12, this machine kind)", "this code, FLIP", "this code, PPM"]);
    let looped = |m: Method, n: usize| {
        f.row(Family::FieldLoop, m, n, 2).zip(f.total_wall(Family::FieldLoop, m, n, 2)).map_or(
            "not in this plan".into(),
            |(r, (wall, k))| {
                format!(
                    "{} wall, {} s CPU, kept {} (t = 1.9, 2 threads)",
                    super::targets::wall_text(wall, k),
                    fixed(r.total_cpu_s, 2),
                    r.accuracy.map_or("n/a".into(), |a| fixed(a, 3))
                )
            },
        )
    };
    for a in r::ATHENA_LOOP {
        let reference = format!("Athena++ {}: {} s on one core, kept {} (t = 2)", a.reconstruction, a.wall_s, a.kept);
        t = t.row([format!("field loop {} x {}", a.nx, a.ny), reference, looped(Method::Flip, a.nx), looped(Method::Ppm, a.nx)]);
    }
    let per_thread = |m: Method, n: usize| {
        f.row(Family::Scaling, m, n, 1)
            .map_or("not in this plan".into(), |r| format!("{} M/s on 1 thread ({n}^2)", fixed(r.throughput.value / 1e6, 2)))
    };
    let n = if f.quick { 32 } else { 256 };
    t = t.row([
        "zone-cycles (cell-steps) per second, one core".to_string(),
        format!("Athena++ PLM {} M/s, PPM {} M/s", r::ATHENA_ZONE_CYCLES_PLM / 1e6, r::ATHENA_ZONE_CYCLES_PPM / 1e6),
        f.row(Family::Scaling, Method::Flip, n, 1)
            .map_or("n/a".into(), |r| format!("{} M cell-steps/s on 1 thread ({n}^2)", fixed(r.cells as f64 / r.step_s.value / 1e6, 3))),
        per_thread(Method::Ppm, n),
    ]);
    t = t.row([
        "particle-steps per second, one core".to_string(),
        format!(
            "bandwidth bound ~{} M/s; {}-{} M/s with the quadratic weights",
            r::BANDWIDTH_BOUND_PER_CORE / 1e6,
            r::QUADRATIC_BOUND_PER_CORE.0 / 1e6,
            r::QUADRATIC_BOUND_PER_CORE.1 / 1e6
        ),
        per_thread(Method::Flip, n),
        "-".into(),
    ]);
    t.row([
        "particle-steps per second of FLIP's own work (the step less the shared projection and Lagrangean phase)".to_string(),
        format!("bandwidth bound ~{} M/s a core", r::BANDWIDTH_BOUND_PER_CORE / 1e6),
        [1, 2].iter().filter_map(|&threads| own_work(f, n, threads)).collect::<Vec<_>>().join("; "),
        "-".into(),
    ])
}

/// FLIP's particle-steps per second over the phases of its own (the step less the projection,
/// the pressure and the rest of the Lagrangean phase, which PPM shares), on n^2 cells.
fn own_work(f: &Findings, n: usize, threads: usize) -> Option<String> {
    let p = f.phase_tables.iter().find(|p| p.method == Method::Flip && p.n == n && p.threads == threads)?;
    let shared_keys = [Phase::Projection, Phase::Pressure, Phase::Lagrangean].map(Phase::key);
    let shared: f64 = p.phases.iter().filter(|c| shared_keys.contains(&c.key.as_str())).map(|c| c.per_step_s).sum();
    let own = p.step_s - shared;
    let particles = f.row(Family::Scaling, Method::Flip, n, threads)?.particles as f64;
    Some(format!(
        "{} M/s on {threads} thread{} ({} ms of a {} ms step)",
        fixed(particles / own / 1e6, 2),
        if threads == 1 { "" } else { "s" },
        ms(own),
        ms(p.step_s)
    ))
}

/// The phase tables shown: for each method at 256^2 and 1024^2 (the largest sizes of a quick plan).
fn shown_tables(f: &Findings) -> Vec<&PhaseTable> {
    let mut v = Vec::new();
    for m in [Method::Flip, Method::Ppm] {
        let mut sizes: Vec<usize> = f.phase_tables.iter().filter(|p| p.method == m && p.threads == 2).map(|p| p.n).collect();
        sizes.sort_unstable();
        let pick: Vec<usize> = if sizes.contains(&256) {
            sizes.iter().copied().filter(|n| *n == 256 || *n == 1024).collect()
        } else {
            sizes.iter().rev().take(1).copied().collect()
        };
        v.extend(pick.iter().filter_map(|&n| f.phase_tables.iter().find(|p| p.method == m && p.threads == 2 && p.n == n)));
    }
    v
}

fn phase_text(f: &Findings) -> String {
    let shown = shown_tables(f);
    let header = std::iter::once("phase".to_string())
        .chain(shown.iter().map(|p| format!("{} {}^2, 2 threads: ms a step (share)", p.method.key().to_uppercase(), p.n)));
    let mut t = Table::new(header);
    for (k, (key, label)) in PHASE_ROWS.iter().enumerate() {
        let cells = shown.iter().map(|p| {
            let (s, share) = if k == 9 {
                (p.outside_s, p.outside_s / p.step_s)
            } else {
                p.phases.iter().find(|x| x.key == *key).map_or((0.0, 0.0), |x| (x.per_step_s, x.share))
            };
            if s > 0.0 {
                format!("{} ({}%)", ms(s), fixed(100.0 * share, 1))
            } else {
                "-".into()
            }
        });
        t = t.row(std::iter::once(label.to_string()).chain(cells));
    }
    t = t.row(std::iter::once("whole step".to_string()).chain(shown.iter().map(|p| ms(p.step_s))));
    let top: Vec<String> = shown
        .iter()
        .map(|p| {
            let big = p
                .phases
                .iter()
                .max_by(|a, b| a.share.total_cmp(&b.share))
                .map_or("n/a".into(), |x| format!("{} ({}%)", x.key, fixed(100.0 * x.share, 0)));
            format!("{} {}^2: {big}", p.method.key().to_uppercase(), p.n)
        })
        .collect();
    format!(
        "Wall time of each phase per step over the timed steps (the uniform flow of the step benchmark, 9 particles per cell for \
         FLIP). The sort is timed inside FLIP's convection and taken out of it; PPM has no sort, and its 'move + locate' row is \
         its remap. Largest phase: {}. Every scaling case is in `phases.csv`.\n\n{}",
        top.join("; "),
        t.markdown()
    )
}

fn scaling_text(f: &Findings) -> String {
    let fits: Vec<String> = f
        .exponents
        .iter()
        .map(|e| {
            let fit = e.fit.map_or("n/a".into(), |l| measured(l.slope, l.slope_se));
            format!("{} on {}: {fit}", e.method.key().to_uppercase(), threads(e.threads))
        })
        .collect();
    let starts: Vec<String> = f
        .ladder(Family::Scaling, Method::Flip, 2)
        .iter()
        .map(|r| format!("{}^2 {} s ({} particles)", r.n, fixed(r.start_wall_s, 2), r.particles))
        .collect();
    format!(
        "Cost exponent p of the time per step ~ cells^p (least squares of ln t on ln cells, with its standard error): {}. \
         The start of FLIP's scaling cases (seeding, exact moments by LeastNorm, the first gather), 2 threads: {}. The speed-up \
         is the time per step on 1 thread over that on 2; 'bits' says whether the two runs' history and final grid are \
         identical bit for bit. The standard errors are those of the steps within one run; between consecutive identical \
         runs the time per step of a small case varied by up to about 25% on this machine (session 5: six interleaved \
         1- and 2-thread process pairs a case gave speed-ups of 1.06-1.54 for the 64 x 32 FLIP field loop, 1.18-1.70 for \
         FLIP and 0.67-1.31 for PPM at 64^2), so a small case's speed-up is known to no better than that.\n\n",
        fits.join("; "),
        starts.join(", ")
    )
}

fn scaling_table(f: &Findings) -> Table {
    let header = [
        "method",
        "cells",
        "particles",
        "threads",
        "steps timed",
        "ms a step",
        "M steps x (particles or cells) / s",
        "CPU / wall",
        "speed-up (1 / 2 threads)",
        "bits 1t = 2t",
        "load start / end",
    ];
    let mut t = Table::new(header);
    for m in [Method::Flip, Method::Ppm] {
        for tr in [1, 2] {
            for r in f.ladder(Family::Scaling, m, tr) {
                let s = f.speedup(Family::Scaling, m, r.n).filter(|_| tr == 2);
                t = t.row([
                    m.key().to_uppercase(),
                    format!("{}^2", r.n),
                    r.particles.to_string(),
                    tr.to_string(),
                    r.steps.to_string(),
                    measured(1e3 * r.step_s.value, 1e3 * r.step_s.se),
                    measured(r.throughput.value / 1e6, r.throughput.se / 1e6),
                    fixed(r.cpu_over_wall, 2),
                    s.map_or("".into(), |s| measured(s.speedup.value, s.speedup.se)),
                    s.map_or("".into(), |s| if s.bits_equal { "yes".into() } else { "NO".into() }),
                    format!("{} / {}", fixed(r.load_start, 2), fixed(r.load_end, 2)),
                ]);
            }
        }
    }
    t
}

/// "1 thread", "2 threads".
/// "1 thread", "2 threads".
pub(super) fn threads(t: usize) -> String {
    format!("{t} thread{}", if t == 1 { "" } else { "s" })
}

fn eddy_text() -> String {
    format!(
        "FLIP and PPM run one after the other in each of {EDDY_ROUNDS} rounds (2 in the quick plan), 200 timed steps each after \
         a warm-up step (3 in the quick plan). A round's ratio is taken between runs seconds apart, and the table gives the mean \
         of the rounds' ratios and of their times per step, with standard errors from the spread between rounds. The host's \
         speed wanders by up to about 25% between runs, far more than the steps of one run vary, so the within-run errors of a \
         single pair understate the ratio's uncertainty: single pairs of the same code path gave 1.578 ± 0.018 (stationary) and \
         1.551 ± 0.018 (moving) in session 6, and 1.379 ± 0.054 and 1.849 ± 0.032 in the first run of session 7.\n\n"
    )
}

/// FLIP over PPM with each method at its faster thread count: on so small a mesh a second
/// thread can cost more than it gives, and a ratio at a fixed count would then credit one
/// method with the other's overhead.
fn eddy_best_text(f: &Findings) -> String {
    let mut parts = Vec::new();
    for (family, frame) in [(Family::Eddy, "stationary"), (Family::EddyMoving, "moving")] {
        let Some(b) = f.eddy_best(family) else { continue };
        parts.push(format!(
            "{frame}: FLIP {} ms on {}, PPM {} ms on {}, ratio {}",
            measured(1e3 * b.flip_step_s.value, 1e3 * b.flip_step_s.se),
            threads(b.flip_threads),
            measured(1e3 * b.ppm_step_s.value, 1e3 * b.ppm_step_s.se),
            threads(b.ppm_threads),
            measured(b.ratio.value, b.ratio.se)
        ));
    }
    if parts.is_empty() {
        return String::new();
    }
    format!(
        "\nEach method at its faster thread count (on a 50 x 50 mesh a second thread can cost a method more than it gives, \
         and a ratio at one thread count then counts that overhead against one of them; the targets use these): {}.\n",
        parts.join("; ")
    )
}

fn eddy_table(f: &Findings) -> Table {
    let header = [
        "frame",
        "threads",
        "rounds",
        "FLIP ms a step",
        "PPM ms a step",
        "FLIP / PPM",
        "target (read below the table)",
        "the paper",
        "before (issue 12)",
    ];
    let mut t = Table::new(header);
    for e in &f.eddy {
        let (frame, before) =
            if e.family == Family::Eddy { ("stationary", r::BEFORE_EDDY_RATIO[0]) } else { ("moving", r::BEFORE_EDDY_RATIO[1]) };
        let step = |s: Est| measured(1e3 * s.value, 1e3 * s.se);
        t = t.row([
            frame.to_string(),
            e.threads.to_string(),
            e.rounds.to_string(),
            step(e.flip_step_s),
            step(e.ppm_step_s),
            measured(e.ratio.value, e.ratio.se),
            format!("<= {}", r::TARGET_EDDY_RATIO),
            r::PAPER_EDDY_RATIO.to_string(),
            before.to_string(),
        ]);
    }
    t
}

fn accuracy_text() -> String {
    "The field loop (Gardiner & Stone) to t = 1.9, its error 1 - E_mag(1.9) / (the analytic loop energy a^2 pi R^2 / 2), and the \
     oblique Alfven wave for one period (work-precision's rungs: the same Courant number on every mesh), its error norm \
     `wave_error_rms`; 2 threads, the wall time of the whole run (start and steps). The time to reach an error level is \
     interpolated in log error - log time between the rungs that bracket it (work-precision's rule); the Athena++ levels are \
     its energies kept at t = 2 (one core), the wave's levels the errors of this code's PPM rungs. The table, the figures and \
     the interpolation use each rung's first run; the field-loop rungs that the targets name ran again in later rounds \
     (the last cases of the plan), and the targets give the mean wall time over the rounds with the error of their spread.\n\n"
        .into()
}

fn ladder_table(f: &Findings) -> Table {
    let mut t = Table::new(["problem", "method", "mesh", "steps", "start (s)", "wall (s)", "CPU (s)", "error", "load start / end"]);
    for family in [Family::FieldLoop, Family::AlfvenOblique] {
        for m in [Method::Flip, Method::Ppm] {
            for r in f.ladder(family, m, 2) {
                t = t.row([
                    family.key().to_string(),
                    m.key().to_uppercase(),
                    format!("{} x {}", r.n, r.n / 2),
                    r.steps.to_string(),
                    fixed(r.start_wall_s, 3),
                    fixed(r.total_wall_s, 3),
                    fixed(r.total_cpu_s, 3),
                    error_of(r).map_or("n/a".into(), |e| sci(e, 3)),
                    format!("{} / {}", fixed(r.load_start, 2), fixed(r.load_end, 2)),
                ]);
            }
        }
    }
    t
}

fn pressure_text() -> String {
    "The moving flows solve the implicit pressure by conjugate gradients from p^n to a relative residual of 32 eps \
     (`method.pressure_solve = \"reuse\"`): where the matrix is diagonally dominant (off-diagonal row sums at most half the \
     diagonal: an acoustic Courant number below about 0.4, as on the field loop and the oblique Alfven wave here) \
     preconditioned with a symmetric four-colour Gauss-Seidel sweep and no factor; elsewhere (the eddy) with the factor of \
     an earlier step's matrix, refactorising when a solve needs more than 4 iterations. The uniform flow of the scaling \
     cases solves it directly (a numeric factorisation every step), because there the iteration would start at its answer. \
     On square cells of a Cartesian mesh the corner vectors of edge neighbours are orthogonal, so that the red cells (i + j \
     even) couple only to red ones and the black to black, but along walls: those couplings are left out of the matrix, \
     the cells are dissected colour by colour, and where the colours are independent (periodic) their two blocks are \
     factorised and solved side by side (the projection's vertex operator splits the same way). \
     Counts over each whole run (start and warm-up included); the iterations are of either preconditioner. The eddy's \
     rounds solve alike, bit for bit, so only its first round is listed:\n\n"
        .into()
}

fn pressure_table(f: &Findings) -> Table {
    let mut t = Table::new(["case", "solves", "numeric factorisations", "iterations", "iterations a solve"]);
    // The rounds of a repeated case solve alike (the same bits): the first round stands for all.
    for r in f.rows.iter().filter(|r| r.family != Family::Scaling && r.round == 0) {
        if let Some(c) = r.pressure {
            let per = if c.solves > 0 { fixed(c.iterations as f64 / c.solves as f64, 2) } else { "-".into() };
            t = t.row([r.id.clone(), c.solves.to_string(), c.factorisations.to_string(), c.iterations.to_string(), per]);
        }
    }
    t
}

fn before_after_table(f: &Findings) -> Table {
    let mut t = Table::new([
        "method",
        "mesh",
        "wall, direct (s)",
        "wall, iteration (s)",
        "direct / iteration",
        "pressure ms a step, direct",
        "pressure ms a step, iteration",
        "energy kept, direct",
        "energy kept, iteration",
    ]);
    for m in [Method::Flip, Method::Ppm] {
        for r in f.ladder(Family::FieldLoop, m, 2) {
            let Some(d) = f.row(Family::FieldLoopDirect, m, r.n, 2) else { continue };
            let kept = |x: &Row| x.accuracy.map_or("n/a".into(), |a| fixed(a, 6));
            t = t.row([
                m.key().to_uppercase(),
                format!("{} x {}", r.n, r.n / 2),
                fixed(d.total_wall_s, 3),
                fixed(r.total_wall_s, 3),
                fixed(d.total_wall_s / r.total_wall_s, 2),
                ms(d.pressure_step_s),
                ms(r.pressure_step_s),
                kept(d),
                kept(r),
            ]);
        }
    }
    t
}

fn reach_table(f: &Findings) -> Table {
    let mut t = Table::new(["problem", "error level", "level from", "method", "wall to reach it (s)", "CPU to reach it (s)"]);
    for x in &f.reach {
        let time = |v: Option<f64>| {
            v.map_or("not reached on the ladder".into(), |s| format!("{}{}", if x.at_coarsest { "<= " } else { "" }, fixed(s, 2)))
        };
        t = t.row([
            x.family.key().to_string(),
            sci(x.level, 3),
            x.source.clone(),
            x.method.key().to_uppercase(),
            time(x.wall_s),
            time(x.cpu_s),
        ]);
    }
    t
}

fn claims(f: &Findings) -> Vec<Claim> {
    let e = |family| f.eddy.iter().find(|e| e.family == family && e.threads == 2);
    let (Some(st), Some(mv)) = (e(Family::Eddy), e(Family::EddyMoving)) else { return Vec::new() };
    let cheaper = st.ratio.value < r::PAPER_EDDY_RATIO && mv.ratio.value < r::PAPER_EDDY_RATIO;
    vec![Claim {
        statement: "FLIP's cost per step over PPM's (\"PLUTO\") on the 50 x 50 eddy".into(),
        paper: r::PAPER_EDDY_RATIO.to_string(),
        flip: format!("stationary {}, moving {} (2 threads)", measured(st.ratio.value, st.ratio.se), measured(mv.ratio.value, mv.ratio.se)),
        ppm: "1 (the unit)".into(),
        agree: if cheaper { Agreement::No } else { Agreement::Yes },
        note: if cheaper {
            "FLIP costs less over PPM here than in the paper's code".into()
        } else {
            "FLIP costs at least as much over PPM as in the paper".into()
        },
    }]
}

fn cases_csv(f: &Findings) -> Table {
    let header = [
        "id",
        "family",
        "method",
        "n",
        "cells",
        "particles",
        "threads",
        "steps",
        "step_s",
        "step_s_se",
        "start_wall_s",
        "start_cpu_s",
        "total_wall_s",
        "total_cpu_s",
        "cpu_over_wall",
        "phases_over_wall",
        "load_start",
        "load_end",
        "commit",
        "fingerprint",
        "accuracy",
    ];
    f.rows.iter().fold(Table::new(header), |t, r: &Row| {
        t.row([
            r.id.clone(),
            r.family.key().into(),
            r.method.key().into(),
            r.n.to_string(),
            r.cells.to_string(),
            r.particles.to_string(),
            r.threads.to_string(),
            r.steps.to_string(),
            format!("{:e}", r.step_s.value),
            format!("{:e}", r.step_s.se),
            format!("{:e}", r.start_wall_s),
            format!("{:e}", r.start_cpu_s),
            format!("{:e}", r.total_wall_s),
            format!("{:e}", r.total_cpu_s),
            format!("{:e}", r.cpu_over_wall),
            format!("{:e}", r.phases_over_wall),
            format!("{}", r.load_start),
            format!("{}", r.load_end),
            r.commit.clone(),
            r.fingerprint.clone(),
            r.accuracy.map_or("".into(), |a| format!("{a:e}")),
        ])
    })
}

fn phases_csv(f: &Findings) -> Table {
    let mut t = Table::new(["method", "n", "threads", "phase", "wall_s_per_step", "share_of_step"]);
    for p in &f.phase_tables {
        for x in &p.phases {
            t = t.row([
                p.method.key().to_string(),
                p.n.to_string(),
                p.threads.to_string(),
                x.key.clone(),
                format!("{:e}", x.per_step_s),
                format!("{:e}", x.share),
            ]);
        }
        t = t.row([
            p.method.key().to_string(),
            p.n.to_string(),
            p.threads.to_string(),
            "outside".into(),
            format!("{:e}", p.outside_s),
            format!("{:e}", p.outside_s / p.step_s),
        ]);
    }
    t
}
