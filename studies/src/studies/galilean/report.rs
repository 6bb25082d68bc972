//! The galilean REPORT.md section, its claims and its data tables.

use super::analysis::{max_over, min_over, Band, EddyFinding, Findings, Ladders, LoopFinding, Rung, Slope, Sweep, TwinFinding, SATURATED};

use super::plan::{Method, COURANT, OMEGA_R, TWIN_JITTER, TWIN_STEP};
use crate::study::format::measured;
use crate::study::{signed_pct, Agreement, Claim, Section, Table};

/// A difference as the report prints it: "0", "3.4e-10" below 1e-3, else three decimals.
fn e2(x: f64) -> String {
    if !x.is_finite() {
        "n/a".into()
    } else if x == 0.0 {
        "0".into()
    } else if x.abs() < 1e-3 {
        format!("{x:.1e}")
    } else {
        format!("{x:.3}")
    }
}

/// |x| in percent.
fn apct(x: f64) -> String {
    if x.is_finite() {
        format!("{:.1}%", 100.0 * x.abs())
    } else {
        "n/a".into()
    }
}

/// The report of the findings.
pub fn report(f: &Findings) -> Section {
    let markdown = [eddy_fixed(f), eddy_own(f), ladders(f), diagnosis(f), field_loop(f), data()].concat();
    Section {
        markdown,
        claims: claims(f),
        tables: vec![
            ("eddy_runs".into(), eddy_csv(&f.fixed)),
            ("eddy_runs_courant".into(), eddy_csv(&f.own)),
            ("field_loop_runs".into(), loop_csv(f)),
            ("ladders".into(), ladder_csv(&f.ladders)),
        ],
    }
}

fn eddy_table(sweep: &Sweep) -> String {
    let header = [
        "method",
        "U / (omega R)",
        "frame diff. B",
        "vorticity",
        "delta A_z",
        "at t/2: B",
        "B vs largest U",
        "symmetry vort.",
        "symmetry B",
        "symmetry vort. at t/2",
        "peak heating",
        "vs U = 0",
        "peak time",
        "steps",
    ];
    let mut t = Table::new(header);
    for m in Method::ALL {
        for r in sweep.of(m) {
            let w = &r.row;
            t = t.row([
                m.title().to_string(),
                format!("{:.3}", r.ratio),
                e2(w.fd_end[1]),
                e2(w.fd_end[0]),
                e2(w.fd_end[2]),
                e2(w.fd_half[1]),
                e2(w.fd_top[1]),
                e2(w.sym_end[0]),
                e2(w.sym_end[1]),
                e2(w.sym_half[0]),
                format!("{:.3e}", w.peak),
                signed_pct(r.peak_rel),
                format!("{:.2}", w.peak_time),
                w.steps.to_string(),
            ]);
        }
    }
    t.markdown()
}

/// Smallest and largest frame difference in B of the moving runs against the largest-U run
/// (the moving runs but the largest).
fn top_range(v: &[EddyFinding]) -> (f64, f64) {
    let mid = v.iter().skip(1).take(v.len().saturating_sub(2)).map(|r| r.row.fd_top[1]);
    (mid.clone().fold(f64::INFINITY, f64::min), mid.fold(0.0, f64::max))
}

fn eddy_fixed(f: &Findings) -> String {
    let (fl, pp) = (&f.fixed.flip, &f.fixed.ppm);
    let last = fl.len() - 1;
    let (top_f_lo, top_f_hi) = top_range(fl);
    let (top_p_lo, top_p_hi) = top_range(pp);
    let fd_b = |r: &EddyFinding| r.row.fd_end[1];
    let odd_one = if top_f_hi < 0.5 * min_over(fl, fd_b) {
        " So FLIP's moving runs agree with one another far better than with the stationary run: the stationary run is the odd one \
         (its particles outside the eddy never cross cells and it keeps the exact pi symmetry), and the moving runs approach \
         a common solution as U grows."
    } else {
        ""
    };
    format!(
        "**Eddy.** `eddy.toml` (Re = 25000, Rm = 125, A/a = 1e-3) on {n} x {n} cells to t = {t} ({rev} revolution), FLIP and \
         PPM, frame velocity U along y at U / (omega R) = {ratios} (omega R = {OMEGA_R:.4}; each U moved to carry the eddy an even \
         number of cells by t = {t}, so the frame comparison needs no interpolation). One fixed step dt = {dt:.5} for every U: \
         material Courant number {c_max:.2} at the largest U and {c0:.2} at U = 0, so that the runs differ only by the frame. \
         Frame difference: the relative L2 difference between the U = 0 run and the moving run shifted back by U t, of the \
         vorticity, the in-plane B and delta A_z = A_z - A_z(0); symmetry error: ||f - R_pi f|| / ||f|| about the moving centre \
         (the scene's metric, at t = {t}); peak heating: the largest Ohmic heating rate of the run (Eq. 42) against U = 0.\n\n\
         ![eddy sweep](eddy_sweep.png)\n\n{table}\n\
         FLIP's frame differences at the largest U are {} (B) and {} (vorticity) against PPM's {} and {}; FLIP's peak heating \
         changes by at most {} over the sweep, PPM's by {}. Against U = 0, FLIP's difference in B lies between {} and \
         {} for every U > 0 (PPM's: {} to {}); against the largest-U run, FLIP's other moving runs differ \
         by {} to {} (PPM's by {} to {}).{odd_one} FLIP's differences are not zero: its moving-frame runs carry grid-scale \
         vorticity noise from particles crossing cells (symmetry error {} at the largest U), which the eddy's shear layers amplify \
         (the `eddy` study's mesh table shows how it changes with the mesh).\n\n",
        e2(fl[last].row.fd_end[1]),
        e2(fl[last].row.fd_end[0]),
        e2(pp[last].row.fd_end[1]),
        e2(pp[last].row.fd_end[0]),
        apct(max_over(fl, |r| r.peak_rel)),
        apct(max_over(pp, |r| r.peak_rel)),
        e2(min_over(fl, fd_b)),
        e2(max_over(fl, fd_b)),
        e2(min_over(pp, fd_b)),
        e2(max_over(pp, fd_b)),
        e2(top_f_lo),
        e2(top_f_hi),
        e2(top_p_lo),
        e2(top_p_hi),
        e2(fl[last].row.sym_end[0]),
        n = f.n,
        t = f.t_end,
        rev = f.revolutions,
        ratios = f.frames.iter().map(|u| format!("{:.3}", u / OMEGA_R)).collect::<Vec<_>>().join(", "),
        dt = f.dt,
        c_max = f.courant_at_max_u,
        c0 = f.courant_at_u0,
        table = eddy_table(&f.fixed),
    )
}

fn eddy_own(f: &Findings) -> String {
    let (fl, pp, cf, cp) = (&f.fixed.flip, &f.fixed.ppm, &f.own.flip, &f.own.ppm);
    let fd_b = |r: &EddyFinding| r.row.fd_end[1];
    let sym = |r: &EddyFinding| r.row.sym_end[0];
    let peak = |r: &EddyFinding| r.peak_rel;
    let runs = 2 * (fl.len() + cf.len());
    let at_end = [fl, pp, cf, cp].iter().flat_map(|v| v.iter()).filter(|r| (r.row.peak_time - f.t_end).abs() < 1e-6).count();
    let peak_note = if at_end > 0 {
        format!(
            " In {at_end} of the {runs} eddy runs the heating is still rising at t = {}, so their peak heating is the final value.",
            f.t_end
        )
    } else {
        String::new()
    };
    format!(
        "**The same sweep with each run's own step** (material Courant number {COURANT} at its own largest speed, as a user \
         would run it; the largest-U run has nearly the step of the sweep above):\n\n\
         ![eddy sweep, own steps](eddy_sweep_courant.png)\n\n{}\n\
         With its own, longer steps FLIP's frame differences against U = 0 are {} to {} (B; fixed step: {} to \
         {}), its symmetry error {} to {} (fixed step: {} to {}) and its peak heating within \
         {} of U = 0 (fixed step: {}); PPM's: {} to {}, {} to {}, {}. The U = 0 runs of the \
         two sweeps differ by their step ({} against {} steps), and that alone changes FLIP's peak heating \
         by {} (PPM's by {}).{peak_note}\n\n",
        eddy_table(&f.own),
        e2(min_over(cf, fd_b)),
        e2(max_over(cf, fd_b)),
        e2(min_over(fl, fd_b)),
        e2(max_over(fl, fd_b)),
        e2(min_over(cf, sym)),
        e2(max_over(cf, sym)),
        e2(min_over(fl, sym)),
        e2(max_over(fl, sym)),
        apct(max_over(cf, peak)),
        apct(max_over(fl, peak)),
        e2(min_over(cp, fd_b)),
        e2(max_over(cp, fd_b)),
        e2(min_over(cp, sym)),
        e2(max_over(cp, sym)),
        apct(max_over(cp, peak)),
        cf[0].row.steps,
        fl[0].row.steps,
        signed_pct(cf[0].row.peak / fl[0].row.peak - 1.0),
        signed_pct(cp[0].row.peak / pp[0].row.peak - 1.0),
    )
}

fn loop_table(f: &Findings) -> String {
    let header = [
        "method",
        "speed / default",
        "E / E_an at t = 0",
        "at t_m",
        "mean over last crossing [min, max]",
        "at t_end (commensurate)",
        "E(t_end)/E(0) (grid vs own start, commensurate)",
        "A_z L1 at t_m",
        "A_z L1 at t_end (commensurate)",
        "steps",
    ];
    let mut t = Table::new(header);
    for m in Method::ALL {
        for r in f.loops(m) {
            t = t.row([
                m.title().to_string(),
                r.ratio.to_string(),
                format!("{:.4}", r.start),
                format!("{:.4}", r.measure),
                format!("{:.4} [{:.4}, {:.4}]", r.window.mean, r.window.min, r.window.max),
                format!("{:.4}", r.end),
                format!("{:.4}", r.kept),
                e2(r.az_l1_measure),
                e2(r.az_l1),
                r.steps.to_string(),
            ]);
        }
    }
    t.markdown()
}

fn field_loop(f: &Findings) -> String {
    let off = f.loop_flip.iter().filter(|r| r.ratio > 0.0).map(|r| r.off_cells).fold(f64::INFINITY, f64::min);
    format!(
        "**Field loop.** `field_loop.toml` on {lx} x {ly} cells, speed {speeds} times the default sqrt 5 (direction \
         26.57 degrees), one fixed step dt = {dt:.5} for every speed (Courant 0.5 at the largest), landing on t_m = {tm} and \
         t_end = {lt}. Changed on purpose (issue 11 item 2): the headline is measured at t_m = {tm}, when the loop has not moved \
         a whole number of cells at any swept speed (at least {off:.2} cell from it in x and in y; a test checks this for every \
         speed of both plans), and as the time mean and band over the last cell crossing before t_m (the time in which the \
         loop moves one cell in y and two in x, after which FLIP's particles are back at their offsets; at rest the slowest \
         speed's window); and every energy is a fraction of the analytic loop energy amplitude^2 pi R^2 / 2 = {e:.6e} \
         (SPEC 4), not of the run's own t = 0 grid energy. At t_end = {lt} the loop has moved a whole number of cells at every \
         speed: those values stand beside, named commensurate (the legacy measure E(t_end)/E(0) among them). At speed 0 \
         almost nothing moves (the loop's magnetic pressure is 1e-6 of the gas pressure): the numbers there are the initial \
         state's (its distance from 1 is the start's smoothing of the loop, the same for every speed).\n\n\
         ![field loop sweep](field_loop_sweep.png)\n\n{table}\n\
         ![error against run time](error_vs_wall_time.png)\n\n",
        lx = f.loop_mesh[0],
        ly = f.loop_mesh[1],
        lt = f.loop_t,
        tm = f.loop_t_measure,
        e = f.loop_energy,
        speeds = f.loop_speeds.iter().map(|s| format!("{s}")).collect::<Vec<_>>().join(", "),
        dt = f.loop_dt,
        table = loop_table(f),
    )
}

fn slope_text(s: &Option<Slope>) -> String {
    s.map_or("n/a (fewer than 3 rungs)".into(), |s| measured(s.value, s.se))
}

fn rung_table(rungs: &[&Rung]) -> String {
    let mut t = Table::new([
        "method",
        "cells",
        "ppc",
        "U / (omega R)",
        "frame diff. B",
        "vorticity",
        "delta A_z",
        "at t/2: B",
        "B over the last quarter: mean [min, max]",
        "symmetry vort.",
        "peak heating vs U = 0",
    ]);
    for r in rungs {
        t = t.row([
            r.method.title().to_string(),
            format!("{0} x {0}", r.n),
            if r.method == Method::Flip { r.ppc.to_string() } else { "-".into() },
            format!("{:.3}", r.ratio),
            e2(r.fd[1]),
            e2(r.fd[0]),
            e2(r.fd[2]),
            e2(r.fd_half[1]),
            band_text(&r.late_b),
            e2(r.sym[0]),
            signed_pct(r.peak_rel),
        ]);
    }
    t.markdown()
}

/// "below" / "not below" at t_end, and whether the bands over the last quarter separate.
fn versus(flip: &Rung, ppm: &Rung) -> String {
    let at_end = if flip.fd[1] < ppm.fd[1] { "below" } else { "not below" };
    let (a, b) = (&flip.late_b, &ppm.late_b);
    let bands = if !(a.max.is_finite() && b.min.is_finite()) {
        ""
    } else if a.max < b.min {
        ", bands apart: below over the whole last quarter"
    } else if a.min > b.max {
        ", bands apart: above over the whole last quarter"
    } else {
        ", last-quarter bands overlap"
    };
    format!("{at_end}{bands}")
}

/// Where FLIP's frame difference in B is below PPM's: on each mesh, and at each ppc against
/// PPM on the same mesh (at t_end, with the last-quarter bands).
fn below_ppm(l: &Ladders) -> (String, String) {
    let mesh: Vec<String> = l
        .mesh_flip
        .iter()
        .filter_map(|f| l.mesh_ppm.iter().find(|p| p.n == f.n).map(|p| (f, p)))
        .map(|(f, p)| format!("{0} x {0}: FLIP {1} vs PPM {2} ({3})", f.n, e2(f.fd[1]), e2(p.fd[1]), versus(f, p)))
        .collect();
    let ppc: Vec<String> = match &l.ppm_same_mesh {
        Some(p) => l.ppc.iter().map(|f| format!("{} ppc: {} ({})", f.ppc, e2(f.fd[1]), versus(f, p))).collect(),
        None => Vec::new(),
    };
    (mesh.join("; "), ppc.join("; "))
}

fn ladders(f: &Findings) -> String {
    let l = &f.ladders;
    let (mesh, ppc) = below_ppm(l);
    let ppm = l.ppm_same_mesh.as_ref().map_or("n/a".into(), |p| e2(p.fd[1]));
    let ppc_rungs: Vec<&Rung> = l.ppc.iter().chain(l.ppm_same_mesh.iter()).collect();
    let mesh_rungs: Vec<&Rung> = l.mesh_flip.iter().chain(l.mesh_ppm.iter()).collect();
    format!(
        "**Converged yardsticks (issue 11 item 5).** Is FLIP's frame difference particle noise that more particles remove, and \
         does it fall below PPM's? Each rung is a stationary and a moving run (U the even-cell frame nearest omega R) to t = {t} \
         with one step (Courant 0.5 at U + omega R); the frame difference is measured at t = {t}, t/2 and at the other sample \
         times of the history below, each where the frame has carried the eddy a whole number of cells (the band is its \
         spread over the samples of the last quarter): the shift back is then exact, with no interpolation to smooth either \
         method (outside the eddy the flow is uniform, so FLIP's particle offsets there change nothing; the eddy's own particles \
         rotate and do not return to their offsets). Exponents are least-squares slopes in log-log with their standard errors; \
         a slope not at least twice its error is a bound.\n\n\
         ![frame difference against ppc](frame_difference_ppc.png) ![frame difference against the mesh](frame_difference_mesh.png)\n\n\
         Particles per cell on {n} x {n} (PPM on the same mesh: {ppm}):\n\n{ppc_table}\n\
         FLIP's frame difference of B against ppc: exponent {s_b} (vorticity: {s_w}); the noise of a particle sum would give \
         -1/2. Against PPM on the same mesh: {ppc}.\n\n\
         Meshes (FLIP with 9 particles per cell):\n\n{mesh_table}\n\
         Exponent against the cells per side: FLIP {m_f} (vorticity {m_fw}), PPM {m_p} (vorticity {m_pw}). FLIP against PPM: \
         {mesh}.\n\n",
        t = l.t_end,
        n = f.n,
        ppc_table = rung_table(&ppc_rungs),
        mesh_table = rung_table(&mesh_rungs),
        s_b = slope_text(&l.ppc_slope[0]),
        s_w = slope_text(&l.ppc_slope[1]),
        m_f = slope_text(&l.mesh_slope_flip[0]),
        m_fw = slope_text(&l.mesh_slope_flip[1]),
        m_p = slope_text(&l.mesh_slope_ppm[0]),
        m_pw = slope_text(&l.mesh_slope_ppm[1]),
    )
}

/// FLIP's rung with the default 9 particles per cell on the sweep's mesh.
fn default_rung(l: &Ladders) -> Option<&Rung> {
    l.ppc.iter().find(|r| r.ppc == 9).or(l.ppc.first())
}

fn twin<'a>(l: &'a Ladders, m: Method, kind: &str) -> Option<&'a TwinFinding> {
    l.twins.iter().find(|t| t.method == m && t.kind == kind)
}

fn band_text(b: &Band) -> String {
    format!("{} [{}, {}]", e2(b.mean), e2(b.min), e2(b.max))
}

/// The history table: each sample time, FLIP's frame difference of B at each ppc with the
/// exponent against ppc, PPM's on the same mesh and the twins'.
fn history_table(l: &Ladders) -> String {
    let mut header: Vec<String> = vec!["t".into()];
    header.extend(l.ppc.iter().map(|r| format!("FLIP {} ppc", r.ppc)));
    header.push("exponent vs ppc".into());
    if l.half_step.is_some() {
        header.push("FLIP 9 ppc, half step".into());
    }
    header.push("PPM".into());
    header.extend(l.twins.iter().map(|t| format!("{} twin {} {:.0e}", t.method.title(), t.kind, t.size)));
    let mut t = Table::new(header);
    for (i, at) in l.ppc_slope_history.iter().enumerate() {
        let value = |h: &[[f64; 4]]| h.get(i).map_or("n/a".into(), |p| e2(p[2]));
        let mut row = vec![format!("{:.2}", at.t)];
        row.extend(l.ppc.iter().map(|r| value(&r.fd_history)));
        row.push(slope_text(&at.slope));
        if let Some(h) = &l.half_step {
            row.push(value(&h.fd_history));
        }
        row.push(l.ppm_same_mesh.as_ref().map_or("n/a".into(), |p| value(&p.fd_history)));
        // The twins sample their own times (no frame): the nearest one.
        row.extend(l.twins.iter().map(|tw| {
            tw.fd_history.iter().min_by(|a, b| (a[0] - at.t).abs().total_cmp(&(b[0] - at.t).abs())).map_or("n/a".into(), |p| e2(p[2]))
        }));
        t = t.row(row);
    }
    t.markdown()
}

/// Whether a difference that no frame motion made grows to the size of the frame difference:
/// the jitter twin's difference at t_end over the default rung's frame difference.
pub fn twin_ratio(l: &Ladders) -> f64 {
    match (twin(l, Method::Flip, "jitter"), default_rung(l)) {
        (Some(t), Some(r)) => t.fd[1] / r.fd[1],
        _ => f64::NAN,
    }
}

/// What seeds the frame difference: its first sample against ppc and against the mesh.
fn seed_text(l: &Ladders, r9: &Rung) -> String {
    let first = l.ppc_slope_history.first();
    let s_first = first.map_or("n/a".into(), |a| slope_text(&a.slope));
    let t_first = first.map_or(f64::NAN, |a| a.t);
    let falls_early = first.and_then(|a| a.slope).is_some_and(|s| s.value + 2.0 * s.se < 0.0);
    match first.and_then(|a| a.slope) {
        Some(s) if falls_early => {
            let (lo, hi) = (l.ppc.first().map_or(1.0, |r| r.ppc as f64), l.ppc.last().map_or(1.0, |r| r.ppc as f64));
            let factor = (hi / lo).powf(-s.value);
            let delay = r9.growth.map_or(f64::NAN, |g| factor.ln() / g.value);
            format!(
                "The seed does fall with ppc: at the first sample (t = {t_first:.2}) the exponent is {s_first}, so from {lo} to {hi} ppc \
                 the seed shrinks by a factor {factor:.1}, which at the growth rate above delays saturation by only {delay:.1} time \
                 units. More particles shrink the seed the paper means, but too little to keep the amplified difference small for a \
                 whole revolution."
            )
        }
        _ => {
            let firsts: Vec<String> =
                l.ppc.iter().map(|r| format!("{}: {}", r.ppc, r.fd_history.first().map_or("n/a".into(), |h| e2(h[2])))).collect();
            let mesh_firsts: Vec<String> = l
                .mesh_flip
                .iter()
                .map(|r| r.fd_history.first().map_or("n/a".into(), |h| format!("{0} x {0} (t = {1:.2}): {2}", r.n, h[0], e2(h[2]))))
                .collect();
            let [mf, mp] = &l.mesh_slope_first;
            let grid = if mf.is_some_and(|s| s.value + 2.0 * s.se < 0.0) {
                "it falls with the mesh instead, as a discretisation error of the grid does"
            } else if mf.is_some_and(|s| s.value - 2.0 * s.se > 0.0) {
                "it grows with the mesh, so it is set by the grid solution itself (consistent with finer meshes resolving the \
                 thinner, faster-growing shear and current layers that the eddy's crossing of the grid perturbs first), which more \
                 particles do not change"
            } else {
                "it does not fall with the mesh either"
            };
            format!(
                "Even at the first sample (t = {t_first:.2}) the difference does not fall with ppc ({}; exponent {s_first}): the seed \
                 is not particle noise but a part of FLIP's solution that ppc does not touch: the grid phase (the Lagrangean \
                 step, the projection and the particle-grid maps act on a grid the eddy crosses in the moving frame). At each mesh's first sample FLIP's difference is {} \
                 (exponent against the cells per side {}; PPM's {}): {grid}.",
                firsts.join(", "),
                mesh_firsts.join(", "),
                slope_text(mf),
                slope_text(mp),
            )
        }
    }
}

/// The twins: how the stationary eddy amplifies a difference no frame motion made.
fn twins_text(l: &Ladders, r9: &Rung) -> String {
    let ratio = twin_ratio(l);
    let t_first = l.ppc_slope_history.first().map_or(f64::NAN, |a| a.t);
    let seed = r9.fd_history.first().map_or(f64::NAN, |h| h[2]);
    if ratio > 0.5 {
        format!(
            "A displacement of FLIP's particles by {TWIN_JITTER:.0e} of their spacing, with no frame motion, grows to {ratio:.2} of the \
             frame difference by t = {t}: the eddy amplifies any difference to that size.",
            t = l.t_end
        )
    } else {
        format!(
            "The twins start from far smaller differences (the jitter twin ends at {ratio:.1e} of the frame difference at t = {t}), \
             so how fast they grow tells whether the eddy amplifies any difference: {same}.",
            t = l.t_end,
            same = match (twin(l, Method::Flip, "jitter").and_then(|t| t.growth), r9.growth) {
                (Some(a), Some(b)) if (a.value - b.value).abs() <= 0.3 * b.value.abs() => format!(
                    "the jitter twin's difference grows at {} per unit time, within 30% of the frame difference's {}: the \
                     amplification is the eddy's own, and the frame motion supplies the seed",
                    measured(a.value, a.se),
                    measured(b.value, b.se)
                ),
                (Some(a), Some(b)) => {
                    let h = twin(l, Method::Flip, "jitter").map_or(&[][..], |t| &t.fd_history[..]);
                    let (d0, d1) = (h.first().map_or(f64::NAN, |p| p[2]), h.last().map_or(f64::NAN, |p| p[2]));
                    format!(
                        "the jitter twin's difference grows at {} per unit time ({} at the first sample to {} at t = {t}, {:.0}-fold), \
                         the frame difference at {} while it is small: the stationary eddy amplifies any difference by orders of \
                         magnitude over a revolution, and a seed of {} at t = {t_first:.2} reaches the nonlinear phase within a \
                         quarter of it",
                        measured(a.value, a.se),
                        e2(d0),
                        e2(d1),
                        d1 / d0,
                        measured(b.value, b.se),
                        e2(seed),
                        t = l.t_end,
                    )
                }
                _ => "n/a".into(),
            }
        )
    }
}

/// Why FLIP's frame difference does not fall with particles per cell: its history, the
/// exponent against ppc at each time, and the twins.
fn diagnosis(f: &Findings) -> String {
    let l = &f.ladders;
    let Some(r9) = default_rung(l) else { return String::new() };
    let tw = |m: Method, kind: &str| {
        twin(l, m, kind).map_or("n/a".into(), |t| format!("{} (last quarter {})", e2(t.fd[1]), band_text(&t.late_b)))
    };
    let rate = |g: &Option<Slope>| g.map_or("n/a (fewer than 3 samples below 0.1)".into(), |s| measured(s.value, s.se));
    let twin_rates: Vec<String> = l.twins.iter().map(|t| format!("{} {} twin {}", t.method.title(), t.kind, rate(&t.growth))).collect();
    let ppm_rate = l.ppm_same_mesh.as_ref().map_or("n/a".into(), |p| rate(&p.growth));
    let t_sat_max = l.ppc.iter().map(|r| r.t_saturated.unwrap_or(f64::INFINITY)).fold(0.0, f64::max);
    let all_saturated = t_sat_max <= 0.75 * l.t_end;
    let growth_text = format!(
        "The difference grows exponentially at first: FLIP 9 ppc's frame difference at {} per unit time (least squares of ln \
         of the samples below {SATURATED}), reaching {SATURATED} at t = {}; PPM's frame difference at {ppm_rate}; {}.",
        rate(&r9.growth),
        r9.t_saturated.map_or("(never)".into(), |t| format!("{t:.2}")),
        twin_rates.join(", "),
    );
    let saturation = if all_saturated {
        format!(
            "Every ppc rung has reached {SATURATED} by t = {t_sat_max:.2} (at most three quarters of the run) and grows more \
             slowly from there (the nonlinear phase): the value at t = {t} and the band over the last quarter measure how the flow \
             (the secondary eddies and current sheets) has carried and rearranged the difference, no longer the size of its seed.",
            t = l.t_end
        )
    } else {
        format!("Not every rung reaches {SATURATED} before the last quarter (latest crossing: {t_sat_max:.2}).")
    };
    let seed = seed_text(l, r9);
    let twins_text = twins_text(l, r9);
    let step_text = match &l.half_step {
        Some(h) => {
            let (a, b) = (r9.fd_history.first().map_or(f64::NAN, |p| p[2]), h.fd_history.first().map_or(f64::NAN, |p| p[2]));
            format!(
                "With half the step (same frames, same samples) FLIP 9 ppc's difference at the first sample is {} against {} with \
                 the full step ({:.2}x), and {} against {} at t = {t}: {}.",
                e2(b),
                e2(a),
                b / a,
                e2(h.fd[1]),
                e2(r9.fd[1]),
                if b / a < 0.7 {
                    "the time discretisation makes a large part of the seed"
                } else {
                    "the seed is not the time discretisation's"
                },
                t = l.t_end,
            )
        }
        None => String::new(),
    };
    let verdict = format!("{growth_text} {saturation} {seed} {step_text} {twins_text}");
    format!(
        "**Why FLIP's frame difference does not fall with particles per cell.** Four candidates: the step (a frame change alters each run's own step), the sampling time, particle noise in the stationary run, and the grid part of the error. Both runs of every rung share one step and one step count, so no step difference enters the ladder; the step twin below shows what a step {step:.0e} longer does on its own. Each rung's frame difference is sampled at {k} times over the run (each where the frame has carried the eddy a whole number of cells), and twins are two stationary runs that differ only by a perturbation of the second: FLIP's particles displaced at random by {jit:.0e} of their spacing (`method.jitter`), or the step {step:.0e} longer (FLIP and PPM).\n\n\
         ![frame difference history](frame_difference_history.png)\n\n{table}\n\
         Exponent against ppc of the mean over the last quarter: {late}. Twins at t = {t}: FLIP jitter {tj}, FLIP step {tsf}, PPM \
         step {tsp} (PPM's frame difference on the same mesh: {ppm}). FLIP 9 ppc's frame difference: {fd9} at t = {t}, over the \
         last quarter {b9}.\n\n{verdict}\n\n",
        step = TWIN_STEP,
        jit = TWIN_JITTER,
        k = r9.fd_history.len(),
        table = history_table(l),
        late = slope_text(&l.ppc_slope_late),
        t = l.t_end,
        tj = tw(Method::Flip, "jitter"),
        tsf = tw(Method::Flip, "step"),
        tsp = tw(Method::Ppm, "step"),
        ppm = l.ppm_same_mesh.as_ref().map_or("n/a".into(), |p| format!("{} (last quarter {})", e2(p.fd[1]), band_text(&p.late_b))),
        fd9 = e2(r9.fd[1]),
        b9 = band_text(&r9.late_b),
    )
}

fn data() -> String {
    "Data: `eddy_runs.csv`, `eddy_runs_courant.csv`, `field_loop_runs.csv`, `ladders.csv`, and each figure's data beside it \
     (`eddy_sweep.csv`, `eddy_sweep_courant.csv`, `field_loop_sweep.csv`, `frame_difference_ppc.csv`, `frame_difference_mesh.csv`, \
     `error_vs_wall_time.csv`: the wall time of each run, a measurement of this machine, not a finding).\n"
        .into()
}

/// Every rung of the ladders (method 0 = FLIP, 1 = PPM).
fn ladder_csv(l: &Ladders) -> Table {
    let header = [
        "method_0flip_1ppm",
        "n",
        "ppc",
        "U_over_omegaR",
        "fd_vorticity",
        "fd_b",
        "fd_delta_az",
        "fd_half_b",
        "symmetry_vorticity",
        "symmetry_b",
        "peak_rel",
    ];
    let mut t = Table::new(header);
    for r in l.ppc.iter().chain(l.mesh_flip.iter().filter(|r| r.n != l.ppc.first().map_or(0, |p| p.n))).chain(&l.mesh_ppm) {
        t = t.numbers(&[
            r.method as usize as f64,
            r.n as f64,
            r.ppc as f64,
            r.ratio,
            r.fd[0],
            r.fd[1],
            r.fd[2],
            r.fd_half[1],
            r.sym[0],
            r.sym[1],
            r.peak_rel,
        ]);
    }
    t
}

/// Every eddy row of a sweep, FLIP then PPM (method 0 = FLIP, 1 = PPM).
fn eddy_csv(sweep: &Sweep) -> Table {
    let header = [
        "method_0flip_1ppm",
        "U",
        "U_over_omegaR",
        "frame_diff_half_vorticity",
        "frame_diff_half_b",
        "frame_diff_half_delta_az",
        "frame_diff_end_vorticity",
        "frame_diff_end_b",
        "frame_diff_end_delta_az",
        "frame_diff_vs_largest_U_vorticity",
        "frame_diff_vs_largest_U_b",
        "frame_diff_vs_largest_U_delta_az",
        "symmetry_half_vorticity",
        "symmetry_half_b",
        "symmetry_end_vorticity",
        "symmetry_end_b",
        "ohmic_peak",
        "ohmic_peak_time",
        "ohmic_peak_rel_diff",
        "ohmic_total",
        "ohmic_total_rel_diff",
        "e_mag_final_over_initial",
        "steps",
    ];
    let mut t = Table::new(header);
    for (k, m) in Method::ALL.into_iter().enumerate() {
        for r in sweep.of(m) {
            let w = &r.row;
            let mut v = vec![k as f64, w.u, r.ratio];
            v.extend(w.fd_half.iter().chain(&w.fd_end).chain(&w.fd_top).chain(&w.sym_half).chain(&w.sym_end));
            v.extend([w.peak, w.peak_time, r.peak_rel, w.total, r.total_rel, w.e_mag_ratio, w.steps]);
            t = t.numbers(&v);
        }
    }
    t
}

fn loop_csv(f: &Findings) -> Table {
    let header = [
        "method_0flip_1ppm",
        "speed",
        "speed_over_default",
        "e_start_over_analytic",
        "e_measure_over_analytic",
        "e_window_mean_over_analytic",
        "e_window_min_over_analytic",
        "e_window_max_over_analytic",
        "e_end_over_analytic_commensurate",
        "e_mag_fraction_kept_commensurate",
        "az_l1_rel_measure",
        "az_l1_rel_end_commensurate",
        "off_cells_measure",
        "steps",
    ];
    let mut t = Table::new(header);
    for (k, m) in Method::ALL.into_iter().enumerate() {
        for r in f.loops(m) {
            let w = &r.window;
            t = t.numbers(&[
                k as f64,
                r.speed,
                r.ratio,
                r.start,
                r.measure,
                w.mean,
                w.min,
                w.max,
                r.end,
                r.kept,
                r.az_l1_measure,
                r.az_l1,
                r.off_cells,
                r.steps,
            ]);
        }
    }
    t
}

/// The agreement of "FLIP is unaffected by the frame": yes when FLIP's frame difference in B
/// at the finest rung of both ladders is below 0.1; partly when it is below PPM's on every
/// mesh and at the largest U, with peak heating within 10%; no otherwise.
fn invariance_agreement(f: &Findings) -> Agreement {
    let l = &f.ladders;
    let (fl, pp) = (&f.fixed.flip, &f.fixed.ppm);
    let last = fl.len() - 1;
    let finest = [l.ppc.last(), l.mesh_flip.last()].iter().flatten().map(|r| r.fd[1]).fold(f64::INFINITY, f64::min);
    let below_every_mesh = l.mesh_flip.iter().all(|a| l.mesh_ppm.iter().find(|b| b.n == a.n).is_some_and(|b| a.fd[1] < b.fd[1]));
    if finest < 0.1 {
        Agreement::Yes
    } else if below_every_mesh && fl[last].row.fd_end[1] < pp[last].row.fd_end[1] && fl[last].peak_rel.abs() < 0.1 {
        Agreement::Partly
    } else {
        Agreement::No
    }
}

/// A falling exponent (slope + 2 se < 0) agrees, a rising one does not, a bound is partly.
fn falls(s: &Option<Slope>) -> Agreement {
    match s {
        Some(s) if s.value + 2.0 * s.se < 0.0 => Agreement::Yes,
        Some(s) if s.value - 2.0 * s.se > 0.0 => Agreement::No,
        _ => Agreement::Partly,
    }
}

fn loop_claim(f: &Findings) -> Claim {
    let (lf, lp) = (&f.loop_flip, &f.loop_ppm);
    let nl = lf.len() - 1;
    let default_idx = f.loop_speeds.iter().position(|&m| (m - 1.0).abs() < 1e-9).unwrap_or(0);
    let text = |v: &[LoopFinding]| {
        let (a, b, c) = (&v[0], &v[default_idx], &v[nl]);
        format!(
            "{:.4} / {:.4} / {:.4} (band over the last crossing at 3x [{:.4}, {:.4}]; commensurate t_end {:.4} / {:.4} / {:.4}); A_z L1 at t_m {} / {} / {}",
            a.measure, b.measure, c.measure, c.window.min, c.window.max, a.end, b.end, c.end, e2(a.az_l1_measure), e2(b.az_l1_measure), e2(c.az_l1_measure)
        )
    };
    let invariant = (lf[nl].measure - lf[0].measure).abs() < 0.02 && (lf[nl].window.min - lf[0].measure).abs() < 0.02;
    Claim {
        statement: "Galilean invariance of advection (field loop, not in the paper): FLIP keeps the loop at any speed".into(),
        paper: "(Sec. IV.A: Lagrangean particles remove the convective diffusion)".into(),
        flip: format!("E_mag / analytic at t_m = {} at speed 0 / default / {:.0}x: {}", f.loop_t_measure, f.loop_speeds[nl], text(lf)),
        ppm: text(lp),
        agree: if invariant {
            Agreement::Yes
        } else if lf[nl].measure > lp[nl].measure {
            Agreement::Partly
        } else {
            Agreement::No
        },
        note: format!(
            "{} x {} cells, one step dt = {:.5} for every speed; t_m not commensurate at any speed, energies against the analytic {:.4e}. \
             'yes' where FLIP's energy at the largest speed (and its band) is within 0.02 of its energy at rest.",
            f.loop_mesh[0], f.loop_mesh[1], f.loop_dt, f.loop_energy
        ),
    }
}

fn ppc_claim(f: &Findings) -> Claim {
    let l = &f.ladders;
    let values = |v: &[Rung]| {
        v.iter().map(|r| format!("{}: {} (last quarter {})", r.ppc, e2(r.fd[1]), band_text(&r.late_b))).collect::<Vec<_>>().join(", ")
    };
    let (mesh, _) = below_ppm(l);
    let first = l.ppc_slope_history.first().and_then(|a| a.slope);
    // 'yes': falls at t_end; 'partly': falls at the first sample only (the noise seeds the
    // difference but the eddy's amplification hides it later); 'no' otherwise.
    let agree = match (falls(&l.ppc_slope[0]), first.is_some_and(|s| s.value + 2.0 * s.se < 0.0)) {
        (Agreement::Yes, _) => Agreement::Yes,
        (_, true) => Agreement::Partly,
        _ => Agreement::No,
    };
    Claim {
        statement: "Eddy (Sec. IV.C): FLIP's frame difference is particle noise, falling with more particles per cell".into(),
        paper: "falls with more particles".into(),
        flip: format!(
            "frame difference B by ppc on {n} x {n} at t = {t}: {}; exponent {} (vorticity {}; last-quarter mean {}; at the first sample {})",
            values(&l.ppc),
            slope_text(&l.ppc_slope[0]),
            slope_text(&l.ppc_slope[1]),
            slope_text(&l.ppc_slope_late),
            l.ppc_slope_history.first().map_or("n/a".into(), |a| slope_text(&a.slope)),
            n = f.n,
            t = l.t_end,
        ),
        ppm: format!("{n} x {n}: {}; on each mesh: {mesh}", l.ppm_same_mesh.as_ref().map_or("n/a".into(), |p| e2(p.fd[1])), n = f.n),
        agree,
        note: format!(
            "Least-squares exponent of the frame difference of B against ppc in log-log, with its standard error; 'yes' when it is below zero by more than twice its error at t = {t}, 'partly' when only at the first sample. At the first sample (t = {t1:.2}) the exponent against ppc is {s1}, against the mesh {m1}; with half the step the difference there is {h:.2}x as large{why}; every ppc rung is in the nonlinear phase (>= 0.1) by t = {sat:.2}. A stationary twin with particles displaced by {jit:.0e} of their spacing ends at {ratio:.1e} of the 9-ppc frame difference.",
            t = l.t_end,
            t1 = l.ppc_slope_history.first().map_or(f64::NAN, |a| a.t),
            s1 = l.ppc_slope_history.first().map_or("n/a".into(), |a| slope_text(&a.slope)),
            m1 = slope_text(&l.mesh_slope_first[0]),
            h = match (&l.half_step, default_rung(l)) {
                (Some(h), Some(r)) => h.fd_history.first().map_or(f64::NAN, |p| p[2]) / r.fd_history.first().map_or(f64::NAN, |p| p[2]),
                _ => f64::NAN,
            },
            sat = l.ppc.iter().map(|r| r.t_saturated.unwrap_or(f64::INFINITY)).fold(0.0, f64::max),
            why = if first.is_some_and(|s| s.value + 2.0 * s.se < 0.0) {
                ""
            } else {
                ": the seed is not particle noise nor the step but the grid solution's, and the eddy amplifies it (see the diagnosis above the claims)"
            },
            jit = TWIN_JITTER,
            ratio = twin_ratio(l),
        ),
    }
}

fn claims(f: &Findings) -> Vec<Claim> {
    let (fl, pp, cf, cp) = (&f.fixed.flip, &f.fixed.ppm, &f.own.flip, &f.own.ppm);
    let last = fl.len() - 1;
    let paper_like = f.frames.iter().position(|&u| (u / OMEGA_R - 1.0).abs() < 0.3).unwrap_or(last.min(2));
    let (u1, ul) = (f.frames[paper_like] / OMEGA_R, f.frames[last] / OMEGA_R);
    let three = |r: &EddyFinding| format!("{}, {}, {}", e2(r.row.fd_end[1]), e2(r.row.fd_end[0]), signed_pct(r.peak_rel));
    let sym = |r: &EddyFinding| format!("{}, {}", e2(r.row.sym_end[0]), e2(r.row.sym_end[1]));
    vec![
        Claim {
            statement: "Sec. IV.A / V: FLIP is Galilean invariant: the solution is unaffected by the addition of a constant velocity (eddy)".into(),
            paper: "unaffected".into(),
            flip: format!(
                "U/(omega R) = {u1:.2}: frame difference B {}, vorticity {}, peak heating {}; U/(omega R) = {ul:.2}: {} (own Courant-0.5 steps at {u1:.2}: {})",
                e2(fl[paper_like].row.fd_end[1]),
                e2(fl[paper_like].row.fd_end[0]),
                signed_pct(fl[paper_like].peak_rel),
                three(&fl[last]),
                three(&cf[paper_like])
            ),
            ppm: format!("{}; {} ({})", three(&pp[paper_like]), three(&pp[last]), three(&cp[paper_like])),
            agree: invariance_agreement(f),
            note: format!(
                "At t = {t} on {n} x {n}, one step dt = {dt:.4} for every U. FLIP's differences are not zero: particles crossing cells in the moving frame carry grid-scale noise (see the symmetry error), which the eddy's shear amplifies. Ladders (frame difference of B near U = omega R): {ladder}. 'yes' when FLIP's difference on the finest rung is below 0.1; 'partly' when it is below PPM's on every mesh and at the largest U with peak heating within 10%.",
                ladder = below_ppm(&f.ladders).0,
                t = f.t_end,
                n = f.n,
                dt = f.dt
            ),
        },
        Claim {
            statement: "Sec. IV.C: the moving frame does not break the eddy's pi-rotation symmetry with FLIP; it does with the Eulerian code".into(),
            paper: "FLIP symmetric; PLUTO loses it".into(),
            flip: format!("symmetry error (vorticity, B) at U = 0: {}; at U/(omega R) = {u1:.2}: {}; {ul:.2}: {}", sym(&fl[0]), sym(&fl[paper_like]), sym(&fl[last])),
            ppm: format!("{}; {}; {}", sym(&pp[0]), sym(&pp[paper_like]), sym(&pp[last])),
            agree: if fl.iter().zip(pp.iter()).skip(1).all(|(a, b)| a.row.sym_end[0] < b.row.sym_end[0]) { Agreement::Partly } else { Agreement::No },
            note: "Scene metric ||f - R_pi f|| / ||f|| about the moving centre at the end of the run. FLIP's moving runs are not symmetric either; 'partly' where FLIP's error is below PPM's at every U > 0. ".into(),
        },
        ppc_claim(f),
        loop_claim(f),
    ]
}
