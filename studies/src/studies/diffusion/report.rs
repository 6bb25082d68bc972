//! The diffusion study's REPORT.md section, claims and data tables.

use super::analysis::{AtC, Est, Findings, RtRm, WaveRun};
use super::figures::growth_points;
use super::plan::{
    Method, ALFVEN, AMPLITUDE, ATWOOD, K, LADDER_U, LINEAR_LIMIT, METHODS, PAPER_ROW3, PAPER_ROW4, RESISTIVE_LIMIT, ROW3, ROW4,
    RT_AMPLITUDE, RT_T0, RT_T1,
};
use crate::study::format::{fixed, measured};
use crate::study::{Agreement, Claim, Section, Table};
use flipmhd::scene::generators::rt_growth_rate;

/// Three significant figures, or scientific notation outside [1e-2, 1e4).
pub fn g3(x: f64) -> String {
    if !x.is_finite() {
        "n/a".into()
    } else if x.abs() >= 1e4 || (x != 0.0 && x.abs() < 1e-2) {
        format!("{x:.2e}")
    } else if x.abs() >= 100.0 {
        format!("{x:.0}")
    } else if x.abs() >= 10.0 {
        format!("{x:.1}")
    } else if x.abs() >= 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    }
}

/// x > 0 rounded down to two significant digits: the text of a lower bound.
fn down2(x: f64) -> String {
    if !(x > 0.0) || !x.is_finite() {
        return "n/a".into();
    }
    let e = x.log10().floor() as i32 - 1;
    let v = (x / 10f64.powi(e) * (1.0 + 1e-12)).floor() * 10f64.powi(e);
    g3(v)
}

/// A value with its standard error, or the bound "< ..." where it is below twice its error.
fn est(e: Est) -> String {
    measured(e.value, e.se)
}

/// A grid Rm with its error, or its two-sigma lower bound where the damping is not
/// significant.
fn rm_at(a: &AtC) -> String {
    match a.bound {
        Some(b) => format!("> {}", down2(b)),
        None => measured(a.grid_rm, a.grid_rm_se),
    }
}

/// The grid Rm = A dy / eta of a crossing eta, with the grid Rm of the scan runs bracketing it.
fn bracketed(grid_rm_eta: f64, eta: f64, bracket: [f64; 2]) -> String {
    if !eta.is_finite() {
        return "n/a".into();
    }
    let scale = grid_rm_eta * eta;
    let lo = if bracket[1] > 0.0 { g3(scale / bracket[1]) } else { "inf".into() };
    let hi = if bracket[0] > 0.0 { g3(scale / bracket[0]) } else { "inf".into() };
    format!("{} [{lo}, {hi}]", g3(grid_rm_eta))
}

/// The k' theory of row 3 on 30 x 15.
fn theory_row3() -> f64 {
    rt_growth_rate(ATWOOD, ROW3, Some(15))
}

/// The report of the findings.
pub fn report(f: &Findings) -> Section {
    let markdown = [wave_intro(f), wave_grid_rm(f), wave_rest(f), rt_section(f), row4_section(f), disagreement(f)].concat();
    Section { markdown, claims: claims(f), tables: tables(f) }
}

/// A grid Rm with its error, or its two-sigma lower bound where the damping is not significant.
fn rm_cell(r: &WaveRun) -> String {
    if r.significant() {
        est(r.grid_rm_est())
    } else {
        format!("> {}", down2(r.grid_rm_bound_per_cell()))
    }
}

fn grid_rm_table(f: &Findings) -> String {
    let mut t = Table::new(["cells / wavelength", "U", "C", "lumped", "series", "exact", "PPM", "exact / lumped", "cost exact / lumped"]);
    for r in &f.wave.table {
        t = t.row([
            r.n.to_string(),
            r.u.to_string(),
            format!("{:.3}", r.c),
            rm_cell(&r.lumped),
            rm_cell(&r.series),
            rm_cell(&r.exact),
            rm_cell(&r.ppm),
            if r.exact.significant() && r.lumped.significant() { format!("{:.2}", r.exact_over_lumped()) } else { "-".into() },
            format!("{:.1}", r.cost_over_lumped(&r.exact)),
        ]);
    }
    t.markdown()
}

fn wave_intro(f: &Findings) -> String {
    let p = &f.plan;
    format!(
        "Two procedures measure how much magnetic diffusion each method adds, against the Courant number and the mesh. Every \
         run has a fixed time step. {runs} runs; summed run time {wall:.0} s (every run's time per step is in `wave_runs.csv` \
         and `rt_runs.csv`).\n\n\
         ### (b) Alfven wave carried by a uniform flow\n\n\
         A shear Alfven wave (rho = 1, B0 = 1 along x, so A = 1; sound speed 1; perturbation u_z = {AMPLITUDE:e} cos(kx), \
         B_z = -u_z, travelling at +A; one wavelength in [0, 1] x [0, 4/N] with N = {meshes:?} cells per wavelength and 4 across; \
         periodic; no viscosity; the `expr` scene) in a uniform flow U along k, run for about t = {t_end} ({t_end} Alfven periods) \
         with {snaps} snapshots. The coupled u_z, B_z of the wave decay at eta k^2 / 2; gamma is the damping rate of \
         sqrt(|u_z mode|^2 + |B_z mode|^2) fitted over all snapshots, eta_num = 2 gamma / k^2 and grid Rm = U dx / eta_num with \
         C = U dt / dx (dt = C dx / U exactly). **Changed on purpose (issue 11):** the snapshots are a whole number of steps \
         apart, chosen so that below C = 1 neither their spacing nor the end of the run is a whole number of cells moved (every \
         run's `cells_moved` at its end is in `wave_runs.csv`); before, at the integer flow speeds every snapshot fell on a whole \
         number of cells, where FLIP's particles sit at their starting offsets. At C = 1 every step moves one cell, for both \
         methods, and PPM's remap is an exact shift: its values there are named as such. Where the damping is within \
         two standard errors of zero the tables give the two-sigma bound (a grid Rm \"> ...\", an eta_num \"< ...\") and the \
         figures draw that bound as an arrow of its own legend entry instead of a point; fitted values in the figures carry \
         error bars of one standard error.\n\n",
        runs = f.runs,
        wall = f.wall_s,
        meshes = p.meshes,
        t_end = p.t_end,
        snaps = p.intervals + 1,
    )
}

fn wave_grid_rm(f: &Findings) -> String {
    let h = &f.wave.headline;
    let (n_hi, u0, u1) = (h.n_fine, h.u, f.plan.flows[1]);
    let cross = if h.ppm_exceeds_lumped_from_c.is_finite() {
        format!("C = {:.2}", h.ppm_exceeds_lumped_from_c)
    } else {
        "no C of the sweep".to_string()
    };
    format!(
        "{figures}{table}\n\
         FLIP's damping is the same with the lumped, series and exact inverses (exact/lumped grid Rm {el_lo:.2} to \
         {el_hi:.2}): the factor of ten asked of the exact inverse is not there. The damping grows with dt and does \
         not depend on U: grid Rm falls with C (log-log slope {slope_l} at {n_hi} cells, U = {u0}; Eq. 29 has +1) and at the \
         same C is (U2/U1)^2 larger for the faster flow ({rm_l_u4} at U = {u1} against {rm_l} at U = {u0}, C = {c_s:.2}). It is \
         absent from PPM at U = 0 (same Lagrangean phase, no remap), so it comes from FLIP's particle-grid round trip, and \
         since it does not depend on the magnetic inverse, from the velocity transfer: it is consistent with the particles \
         receiving a smoothed velocity change while the grid's Faraday step used the unsmoothed one, which damps at a rate of \
         order (1 - W_u) (kA)^2 dt. PPM's grid Rm depends on C and the mesh, and at a given C on U only weakly (U = {u1} over \
         U = {u0}: {ppm_u_lo:.2} to {ppm_u_hi:.2} below C = 1), since its remap error per step depends on C and k dx; at C = 1 the \
         remap shifts by exactly one cell and the damping vanishes (a bound, not a measurement). At C = {c_s:.2} ({n_hi} cells, U = {u0}) PPM's grid Rm is \
         {pl} against FLIP's {rm_l}; at C = {c_b:.2}, {pb} against {lb}; PPM's exceeds FLIP's from {cross} up.\n\n",
        figures = f.wave.grid_rm.iter().map(|g| format!("![grid Rm, {0} cells](grid_rm_vs_c_n{0}.png)\n\n", g.n)).collect::<String>(),
        table = grid_rm_table(f),
        el_lo = h.exact_over_lumped_range.0,
        el_hi = h.exact_over_lumped_range.1,
        slope_l = est(h.slope_lumped_fine),
        rm_l_u4 = rm_at(&h.lumped_u2_c_small),
        rm_l = rm_at(&h.lumped_c_small),
        c_s = h.lumped_c_small.c,
        ppm_u_lo = h.ppm_u_ratio_range.0,
        ppm_u_hi = h.ppm_u_ratio_range.1,
        pl = rm_at(&h.ppm_c_small),
        c_b = h.lumped_c_big.c,
        pb = rm_at(&h.ppm_c_big),
        lb = rm_at(&h.lumped_c_big),
    )
}

fn ladder_table(f: &Findings) -> String {
    let header = ["method", "cells / wavelength", "C", "slope / theory", "slope / discrete theory", "gamma(0)", "Rm*", "grid Rm*"];
    let mut t = Table::new(header);
    for l in &f.wave.ladder {
        let (rm, grid) = match l.rm_equivalent_bound {
            Some(b) => (format!("> {}", down2(b)), format!("> {}", down2(b / l.n as f64))),
            None => (measured(l.rm_equivalent, l.rm_equivalent_se), measured(l.grid_rm_equivalent, l.rm_equivalent_se / l.n as f64)),
        };
        t = t.row([
            l.method.name().to_string(),
            l.n.to_string(),
            format!("{:.2}", l.c),
            measured(l.slope_over_theory, l.slope_se),
            measured(l.slope_over_theory / l.discrete_k2_over_k2, l.slope_se / l.discrete_k2_over_k2),
            measured(l.gamma_eta0, l.gamma_eta0_se),
            rm,
            grid,
        ]);
    }
    t.markdown()
}

fn c_b_series_text(f: &Findings) -> String {
    f.wave.double_interpolation.series_by_mesh.iter().map(|(n, v)| format!("{} ({n} cells)", est(*v))).collect::<Vec<_>>().join(", ")
}

fn wave_rest(f: &Findings) -> String {
    let h = &f.wave.headline;
    let d = &f.wave.double_interpolation;
    let sweep_last = *f.plan.sweep.last().expect("sweep");
    let skipped = if f.wave.ladder_skipped.is_empty() {
        "none".to_string()
    } else {
        f.wave.ladder_skipped.iter().map(|s| format!("Rm {:?} at {} cells, C = {:?}", s.rm, s.n, s.c)).collect::<Vec<_>>().join("; ")
    };
    format!(
        "![eta_num against U](eta_num_vs_flow.png)\n\n\
         At the fixed step dt = dx / 8, FLIP's eta_num is {sw_l0} at U = 0, {sw_l2} at U = 2 and {sw_l8} at U = {sweep_last} \
         ({n_hi} cells): independent of U. PPM's is {sw_p0} at U = 0 (no remap), {sw_p2} at U = 2 and {sw_p8} at U = \
         {sweep_last} (C = 1: exact shift).\n\n\
         ![resistive ladder](resistive_ladder.png)\n\n\
         The resistive ladder (U = {LADDER_U}, physical Rm = U lambda / eta = {ladder_rm:?}; skipped where the explicit resistive \
         number eta dt / dx^2 would exceed {RESISTIVE_LIMIT}: {skipped}): the damping added by a physical eta follows eta k^2 \
         / 2 (slope / theory below, and against the discrete theory eta k'^2 / 2 of the resistive step, k'^2 = (2/dx)^2 \
         sin^2(k dx / 2) for a mode uniform in y), and adds to the \
         numerical damping. Rm* is the physical Rm whose resistive damping equals the eta = 0 run's, eta* = gamma(0) / (slope k^2 \
         / 2), in the figure where a method's eta = 0 level meets the theory line:\n\n{ladder}\n\
         ![double interpolation](double_interpolation.png)\n\n\
         What the lumped inverse does, it does to the wave speed. At equal U and dt the lumped-inverse wave is slower than the \
         exact-inverse one by the square root of the smoothing symbol of the change of M, W_B = 1 - c_B (k dx)^2: c_B = \
         {cb} ({cb_lo:.3} to {cb_hi:.3} over every C, U and mesh; each run's error at most {cb_se:.3}), against the paper's 1/16 (Eq. 28); the \
         series inverse with 2 terms leaves c_B = {cb_series} (its residual falls faster than (k dx)^2). Read as the paper reads it, a diffusivity \
         c_B dx^2 / dt, Eq. 29 would give grid Rm = C / c_B = {cb_inv:.1} C (the dashed line in the grid-Rm figures). But the \
         smoothing acts on each step's change, so over a time T it adds up to a fixed relative change of the rate, independent \
         of dt, not to a diffusion: for the wave a phase error, for the RT mode a weakened tension and a growth where theory has \
         none.\n\n\
         Cost per step of these small wave runs (128 cells or fewer, so noisy): exact / lumped {ce_lo:.1} to \
         {ce_hi:.1}, series / lumped {cs_lo:.1} to {cs_hi:.1}.\n\n",
        sw_l0 = est(h.sweep_lumped[0]),
        sw_l2 = est(h.sweep_lumped[1]),
        sw_l8 = est(h.sweep_lumped[2]),
        sw_p0 = est(h.sweep_ppm[0]),
        sw_p2 = est(h.sweep_ppm[1]),
        sw_p8 = est(h.sweep_ppm[2]),
        n_hi = h.n_fine,
        ladder_rm = f.plan.ladder_rm,
        ladder = ladder_table(f),
        cb = measured(d.lumped_mean, d.lumped_mean_se),
        cb_se = d.lumped_largest_se,
        cb_lo = d.lumped_range.0,
        cb_hi = d.lumped_range.1,
        cb_series = c_b_series_text(f),
        cb_inv = 1.0 / d.lumped_mean,
        ce_lo = h.cost_exact_range.0,
        ce_hi = h.cost_exact_range.1,
        cs_lo = h.cost_series_range.0,
        cs_hi = h.cost_series_range.1,
    )
}

fn rt_table(f: &Findings) -> String {
    let header = [
        "mesh",
        "C = A dt/dy",
        "lumped rate, eta = 0",
        "eta doubling it",
        "Rm",
        "grid Rm",
        "exact rate, eta = 0",
        "exact-equivalent eta",
        "Rm",
        "grid Rm",
        "PPM rate, eta = 0",
        "eta doubling it",
        "grid Rm",
        "exact: eta doubling its rate",
        "grid Rm",
        "16 C",
    ];
    f.rt.grid_rm
        .iter()
        .fold(Table::new(header), |t, j| {
            let b = j.exact_grid_rm_double_is_lower_bound;
            t.row([
                format!("{} x {}", j.nx, j.ny),
                format!("{}", j.c),
                measured(j.lumped_gamma_eta0, j.lumped_gamma_eta0_se),
                g3(j.eta_double),
                g3(j.rm_double),
                bracketed(j.grid_rm_double, j.eta_double, j.eta_double_bracket),
                measured(j.exact_gamma_eta0, j.exact_gamma_eta0_se),
                g3(j.eta_equivalent_exact),
                g3(j.rm_equivalent_exact),
                bracketed(j.grid_rm_equivalent_exact, j.eta_equivalent_exact, j.eta_equivalent_bracket),
                measured(j.ppm_gamma_eta0, j.ppm_gamma_eta0_se),
                g3(j.ppm_eta_double),
                bracketed(j.ppm_grid_rm_double, j.ppm_eta_double, j.ppm_eta_double_bracket),
                format!("{}{}", if b { "<= " } else { "" }, g3(j.exact_eta_double)),
                if b {
                    format!(">= {}", g3(j.exact_grid_rm_double))
                } else {
                    bracketed(j.exact_grid_rm_double, j.exact_eta_double, j.exact_eta_double_bracket)
                },
                format!("{:.1}", j.eq29_16c),
            ])
        })
        .markdown()
}

/// The doubling procedure on the exact inverse's own rate, as text.
fn exact_doubling_text(j: &RtRm) -> String {
    let (c, g, rm, ratio) = (j.c, j.exact_gamma_eta0, j.exact_grid_rm_double, j.exact_over_lumped_grid_rm_double);
    if j.exact_grid_rm_double_is_lower_bound {
        format!(">= {rm:.0} at C = {c} (its rate at eta = 0: {g:.3}; >= {ratio:.0}x the lumped inverse's doubling grid Rm)")
    } else {
        let [lo, hi] = j.exact_grid_rm_bracket();
        format!(
            "{rm:.0} at C = {c} (its rate at eta = 0: {g:.3}; the bracketing runs give grid Rm {lo:.0} to {hi:.0}; {ratio:.0}x the lumped inverse's doubling grid Rm)"
        )
    }
}

fn exact_doubling(f: &Findings) -> String {
    f.rt.grid_rm.iter().filter(|j| j.exact_grid_rm_double.is_finite()).map(exact_doubling_text).collect::<Vec<_>>().join(", ")
}

/// The exact-inverse equivalent grid Rm at each C, "n/a" without one.
fn equivalent_text(f: &Findings) -> String {
    let t =
        f.rt.grid_rm
            .iter()
            .filter(|j| j.grid_rm_equivalent_exact.is_finite())
            .map(|j| format!("{} at C = {}", bracketed(j.grid_rm_equivalent_exact, j.eta_equivalent_exact, j.eta_equivalent_bracket), j.c))
            .collect::<Vec<_>>()
            .join(", ");
    if t.is_empty() {
        "n/a".into()
    } else {
        t
    }
}

/// Runs that went unstable, and the probes that did not.
fn stability_text(f: &Findings) -> String {
    let unstable: Vec<String> = f
        .rt
        .runs
        .iter()
        .filter(|r| r.unstable())
        .map(|r| {
            let how =
                if r.stopped.is_some() { " (stopped: a cell lost its volume)".to_string() } else { format!(" (grows at {:.2})", r.gamma) };
            format!("{} at (kA)^2/kg = {}, C = {}{how}", r.rt.method.name(), r.rt.field, r.rt.c)
        })
        .collect();
    let unstable_text = if unstable.is_empty() {
        "No RT run went unstable.".to_string()
    } else {
        format!(
            "Unstable (grid-scale growth of the explicit tension; the light fluid's Alfven Courant number is 1.58 C): {}. The lumped \
             inverse's smoothing of the change of M also damps that grid-scale growth: of the runs at C = 1 here only the lumped ones \
             stay stable. The exact-inverse and PPM ladders were run at C <= {}.",
            unstable.join("; "),
            f.plan.rt_exact.iter().copied().fold(0.0, f64::max)
        )
    };
    let stable: Vec<String> = f
        .plan
        .rt_probe
        .iter()
        .filter_map(|&(m, c)| f.rt.runs.iter().find(|r| r.rt.is(m, ROW3, 30, c, 0.0)))
        .filter(|r| r.stopped.is_none() && r.gamma < ATWOOD.sqrt())
        .map(|r| format!("{} at C = {} ({})", r.rt.method.name(), r.rt.c, fixed(r.gamma, 3)))
        .collect();
    let stable_text = if stable.is_empty() { String::new() } else { format!(" Stable at eta = 0: {}.", stable.join(", ")) };
    format!("{unstable_text}{stable_text}")
}

fn rt_section(f: &Findings) -> String {
    let r = &f.rt;
    let meshes = f.plan.rt_meshes();
    let mesh_text = meshes.iter().map(|n| format!("{n} x {}", n / 2)).collect::<Vec<_>>().join(" and ");
    let exact_double = exact_doubling(f);
    let exact_double_md = if exact_double.is_empty() {
        String::new()
    } else {
        format!(
            " The same doubling procedure applied to the exact inverse's own rate gives grid Rm {exact_double}. That rate is \
             near what the fit resolves (the stable PPM runs fit 0.015), so these are orders of magnitude: the exact inverse \
             behaves like grid Rm in the hundreds to a thousand where the lumped one behaves like grid Rm 2."
        )
    };
    let fine: Vec<&RtRm> = r.grid_rm.iter().filter(|j| j.nx == 60).collect();
    let fine_text = if fine.is_empty() {
        String::new()
    } else {
        format!(
            " On 60 x 30 the lumped rate at eta = 0 is {} and the doubling grid Rm {} (C = {}).",
            fine.iter().map(|j| fixed(j.lumped_gamma_eta0, 3)).collect::<Vec<_>>().join(", "),
            fine.iter().map(|j| g3(j.grid_rm_double)).collect::<Vec<_>>().join(", "),
            fine.iter().map(|j| format!("{}", j.c)).collect::<Vec<_>>().join(", ")
        )
    };
    let fine_rt =
        if meshes.len() > 1 { " The exact inverse was not run on 60 x 30 (its cost per step is about 20x the lumped one's)." } else { "" };
    format!(
        "### (a) The paper's procedure: resistivity that doubles the RT growth\n\n\
         The `rt` scene ((kA)^2/kg = 0.60, the paper's row 3; {mesh_text}; amplitude {RT_AMPLITUDE:e}; growth rate of \
         sqrt(enstrophy) on t in [{RT_T0}, {RT_T1}], ended where sqrt(enstrophy) first exceeds {LINEAR_LIMIT}). The flow of a \
         linear mode is set by its arbitrary amplitude, so the speed here is the Alfven speed A = sqrt(0.6) sqrt(g/k) (A^2 = B^2 / \
         rho_mean): C = A dt / dy, Rm = A lambda / eta with lambda = Ly (one wavelength), grid Rm = A dy / eta = Rm / 15 on 30 x \
         15 (the paper's 250 / 17 = 15 fits this pair). The light fluid's Alfven Courant number is sqrt(2.5) = 1.58 C. dt = min(C \
         dy / A, 0.2 dy^2 / eta): where the resistive limit is shorter, the run's actual C is in `rt_runs.csv` (the lumped rate \
         does not depend on it).\n\n\
         ![RT grid Rm](rt_grid_rm_vs_c.png)\n\n{table}\n\
         Rates carry the standard error of their fit; each grid Rm from a crossing is followed by the grid Rm of the two scan \
         runs that bracket it, [low, high]: the crossing is interpolated between them, so the bracket, not the fit error, is its \
         uncertainty.\n\n\
         The lumped rate at eta = 0 is {g_lo:.3} to {g_hi:.3} over C on 30 x 15 ({lot:.1}x the k' theory {th3:.3}, \
         {lop:.1}x the paper's 0.098), and the doubling grid Rm is {gd_lo:.2} to {gd_hi:.2}: neither follows 16 C, which grows \
         tenfold over this range. The more direct measure of the lumped inverse's resistivity, the eta at which FLIP with the \
         exact inverse grows as fast as the lumped FLIP at eta = 0, gives grid Rm {eq_text} (Rm = 15 x that; paper: grid Rm 17, \
         Rm 250).{exact_double_md}{fine_text}{fine_rt} {stability}\n\n\
         ![RT growth against C](rt_growth_vs_c.png)\n\n",
        table = rt_table(f),
        g_lo = r.lumped_gamma0_range.0,
        g_hi = r.lumped_gamma0_range.1,
        lot = r.lumped_gamma0_range.0 / theory_row3(),
        th3 = theory_row3(),
        lop = r.lumped_gamma0_range.0 / PAPER_ROW3,
        gd_lo = r.grid_rm_double_range.0,
        gd_hi = r.grid_rm_double_range.1,
        eq_text = equivalent_text(f),
        stability = stability_text(f),
    )
}

fn row4_table(f: &Findings) -> String {
    let p = &f.plan;
    let mut cs: Vec<f64> = p.row4_lumped.iter().chain(&p.row4_series).chain(&p.row4_exact).copied().collect();
    cs.sort_by(f64::total_cmp);
    cs.dedup();
    let show = |m: Method, c: f64| match f.rt.runs.iter().find(|r| r.rt.is(m, ROW4, 30, c, 0.0)) {
        None => "-".to_string(),
        Some(r) if r.stopped.is_some() => "stopped (unstable)".to_string(),
        Some(r) if r.gamma > ATWOOD.sqrt() => format!("unstable ({:.2})", r.gamma),
        Some(r) => measured(r.gamma, r.gamma_se),
    };
    cs.into_iter()
        .fold(Table::new(["C = A dt/dy", "lumped", "series (2 terms)", "exact"]), |t, c| {
            t.row([format!("{c}"), show(Method::Lumped, c), show(Method::Series, c), show(Method::Exact, c)])
        })
        .markdown()
}

fn row4_section(f: &Findings) -> String {
    let r = &f.rt;
    format!(
        "**Table I row 4** ((kA)^2/kg = 0.62, theory 0, paper's FLIP 0.072), growth rate gamma / sqrt(kg), 30 x 15:\n\n{table}\n\
         At C = {c4}: lumped {r4l}, series {r4s}, exact {r4e} (issue target for the exact inverse: below 0.02). The lumped \
         rate stays {r4_lo:.3} to {r4_hi:.3} over C = {cs:?}, {r4p:.1}x the paper's. Cost per step at C = {c4} (30 x 15, \
         4050 particles): series / lumped {cost_s:.1}, exact / lumped {cost_e:.1}.\n\n",
        table = row4_table(f),
        c4 = r.row4.c,
        r4l = measured(r.row4.lumped, r.row4.lumped_se),
        r4s = measured(r.row4.series, r.row4.series_se),
        r4e = measured(r.row4.exact, r.row4.exact_se),
        r4_lo = r.row4_lumped_range.0,
        r4_hi = r.row4_lumped_range.1,
        cs = f.plan.row4_lumped,
        r4p = r.row4_lumped_range.0 / PAPER_ROW4,
        cost_s = r.row4_cost_series,
        cost_e = r.row4_cost_exact,
    )
}

fn disagreement(f: &Findings) -> String {
    let r = &f.rt;
    format!(
        "### Where this disagrees with the paper, and why\n\n\
         Eqs. 28-29 treat the smoothing of each step's change of M as a diffusion of M with diffusivity dx^2/(16 dt). The \
         measurements say the smoothing is real (coefficient {cb:.2}, not 1/16, with quadratic splines and 3 x 3 particles \
         per cell) but that it acts as a weaker magnetic restoring force whose effect does not depend on dt: it slows waves and \
         makes the marginal RT mode grow; it does not damp them. FLIP's measured damping comes from the velocity transfer, grows \
         with dt (grid Rm falls with C), is shared by every inverse and does not depend on the flow speed. The doubling \
         procedure gives grid Rm {gd_lo:.1} to {gd_hi:.1}, not 17, because the lumped rate at eta = 0 is {lop:.1}x the paper's; \
         the exact-inverse-equivalent resistivity gives {eq_text}, near the paper's 17: the lumped inverse acts on the marginal \
         mode like a physical resistivity of that size, but not a dt-dependent one.\n\n\
         Data: `wave_runs.csv` (every wave run), `grid_rm_n*.csv`, `grid_rm_table.csv`, `eta_num_sweep.csv`, `ladder.csv`, \
         `c_b.csv`, `rt_runs.csv`, `rt_grid_rm.csv`, `rt_growth.csv`; each figure's data beside it.\n",
        cb = f.wave.double_interpolation.lumped_mean,
        gd_lo = r.grid_rm_double_range.0,
        gd_hi = r.grid_rm_double_range.1,
        lop = r.lumped_gamma0_range.0 / PAPER_ROW3,
        eq_text = equivalent_text(f),
    )
}

fn claims(f: &Findings) -> Vec<Claim> {
    let h = &f.wave.headline;
    let d = &f.wave.double_interpolation;
    let r = &f.rt;
    let (n_hi, u0) = (h.n_fine, h.u);
    let sweep_last = *f.plan.sweep.last().expect("sweep");
    let cb_series = c_b_series_text(f);
    let exact_double = exact_doubling(f);
    let ppm_double = r
        .grid_rm
        .iter()
        .filter(|j| j.ppm_grid_rm_double.is_finite())
        .map(|j| format!("{:.1} at C = {} (its rate at eta = 0: {:.3})", j.ppm_grid_rm_double, j.c, j.ppm_gamma_eta0))
        .collect::<Vec<_>>()
        .join(", ");
    let (sl, se, sp) = (h.sweep_lumped, h.sweep_exact, h.sweep_ppm);
    vec![
        Claim {
            statement: "Eq. 29: with the lumped inverse the achievable grid magnetic Reynolds number is 16 C".into(),
            paper: "16 C".into(),
            flip: format!(
                "wave damping, {n_hi} cells, U = {u0}: grid Rm {} at C = {:.2}, {} at C = {:.2} (log-log slope {}); same for the exact inverse. Eq. 29 with the measured double-interpolation coefficient: C / {:.3} = {:.1} C",
                rm_at(&h.lumped_c_small),
                h.lumped_c_small.c,
                rm_at(&h.lumped_c_big),
                h.lumped_c_big.c,
                est(h.slope_lumped_fine),
                d.lumped_mean,
                1.0 / d.lumped_mean
            ),
            ppm: format!("grid Rm {} at C = {:.2}, {} at C = {:.2} (exact shift)", rm_at(&h.ppm_c_small), h.ppm_c_small.c, rm_at(&h.ppm_c_big), h.ppm_c_big.c),
            agree: Agreement::No,
            note: "The double interpolation smooths each step's change of M (1 - W_B = c_B (k dx)^2, c_B about 4x the paper's 1/16), but a smoothed change is a slower wave, not a damped one: FLIP's measured damping is the same with every inverse, falls as dt falls (grid Rm grows as 1/C, not as C) and comes from the velocity transfer.".into(),
        },
        Claim {
            statement: "Eq. 28: the double interpolation diffuses the change of magnetization with coefficient dx^2/16 (per step)".into(),
            paper: "c_B = 1/16 = 0.0625".into(),
            flip: format!(
                "lumped c_B = {} ({:.3} to {:.3} over C, U and mesh); series (2 terms) {cb_series}",
                measured(d.lumped_mean, d.lumped_mean_se),
                d.lumped_range.0,
                d.lumped_range.1
            ),
            ppm: "no inverse".into(),
            agree: Agreement::No,
            note: "Measured from the wave-speed deficit against the exact inverse at equal U and dt; it does not depend on C or U. Quadratic splines with 3 x 3 particles per cell give about 1/4; the paper's 1/16 is not reproduced.".into(),
        },
        Claim {
            statement: "Sec. IV.B: the resistivity that doubles the growth of the nearly stable RT mode corresponds to Rm ~ 250, grid Rm ~ 17".into(),
            paper: "Rm 250, grid Rm 17".into(),
            flip: format!(
                "doubling: grid Rm {:.1} to {:.1} over C = {} to {} (30 x 15; Rm = 15 grid Rm); exact-inverse equivalent of the lumped rate: grid Rm {}",
                r.grid_rm_double_range.0,
                r.grid_rm_double_range.1,
                f.plan.rt_lumped[0].1,
                f.plan.rt_lumped.iter().rfind(|p| p.0 == 30).map_or(f64::NAN, |p| p.1),
                equivalent_text(f)
            ),
            ppm: format!("doubling its own rate: grid Rm {ppm_double}"),
            agree: Agreement::Partly,
            note: format!(
                "Rm = A lambda / eta, grid Rm = A dy / eta, C = A dt / dy. The lumped rate at eta = 0 is already {:.1}x the k' theory, so doubling it needs a large eta; the exact-inverse equivalent, the more direct measure of the lumped inverse's resistivity, is the one near the paper's 17. Neither follows 16 C: the lumped growth does not depend on dt.",
                r.lumped_gamma0_range.0 / theory_row3()
            ),
        },
        Claim {
            statement: "Sec. V: the approximate inverse limits the magnetic Reynolds number; an exact inverse would do better".into(),
            paper: "better evaluation of Eq. 21 needed".into(),
            flip: format!(
                "row 4 growth at C = {}: lumped {}, series {}, exact {} (cost per step x{:.1} series, x{:.1} exact); wave damping grid Rm exact/lumped {:.2} to {:.2}; RT doubling grid Rm of the exact inverse {}",
                r.row4.c,
                measured(r.row4.lumped, r.row4.lumped_se),
                measured(r.row4.series, r.row4.series_se),
                measured(r.row4.exact, r.row4.exact_se),
                r.row4_cost_series,
                r.row4_cost_exact,
                h.exact_over_lumped_range.0,
                h.exact_over_lumped_range.1,
                if exact_double.is_empty() { "n/a".to_string() } else { exact_double }
            ),
            ppm: "n/a".into(),
            agree: Agreement::Partly,
            note: "By the paper's own procedure (the eta that doubles the marginal RT mode) the exact inverse's grid Rm is far above the lumped one's: it removes the lumped inverse's weakened tension. By the damping of an Alfven wave it is not: that damping comes from the velocity transfer, which every inverse shares, so the factor of ten in damping-based grid Rm is not there.".into(),
        },
        Claim {
            statement: "Sec. IV.A: FLIP's diffusivity does not depend on the flow velocity (Galilean invariance)".into(),
            paper: "independent of u".into(),
            flip: format!(
                "eta_num at dt = dx/8, {n_hi} cells: U = 0: {}, U = 2: {}, U = {sweep_last}: {} (exact inverse {} and {})",
                est(sl[0]),
                est(sl[1]),
                est(sl[2]),
                est(se[0]),
                est(se[2])
            ),
            ppm: format!("U = 0: {}, U = 2: {}, U = {sweep_last} (C = 1, exact shift): {}", est(sp[0]), est(sp[1]), est(sp[2])),
            // Independent of U: the largest flow's eta_num within 20% or within two combined
            // standard errors of the one at rest.
            agree: if (sl[2].value - sl[0].value).abs() < (0.2 * sl[0].value).max(2.0 * sl[0].se.hypot(sl[2].se)) { Agreement::Yes } else { Agreement::Partly },
            note: "At U = 8 the Courant number is 1 and PPM's remap is an exact shift by one cell, so its diffusion vanishes there; between, it grows with U.".into(),
        },
    ]
}

/// Full-precision CSV cells ("1.2345e1").
fn cells(v: &[f64]) -> Vec<String> {
    v.iter().map(|x| format!("{x:e}")).collect()
}

/// A grid Rm as a CSV cell: the value, or its two-sigma lower bound "> ..." where the damping
/// is below twice its error (the table builder bounds a value beside its `_se` column from
/// above; an inverse quantity is bounded from below).
fn rm_csv(rm: f64, lower_bound: Option<f64>) -> String {
    lower_bound.map_or(format!("{rm:e}"), |b| format!("> {b:e}"))
}

/// A wave run's grid Rm per cell as a CSV cell.
fn run_rm_csv(r: &WaveRun) -> String {
    rm_csv(r.grid_rm_per_cell(), (!r.significant()).then(|| r.grid_rm_bound_per_cell()))
}

/// The data tables written beside the report.
fn tables(f: &Findings) -> Vec<(String, Table)> {
    let mut v = vec![("wave_runs".to_string(), wave_runs(f))];
    for g in &f.wave.grid_rm {
        let t = g.points.iter().fold(
            Table::new(["method_0lumped_1series_2exact_3ppm", "U", "C", "gamma", "gamma_se", "grid_rm", "grid_rm_two_sigma_bound"]),
            |t, p| {
                let mut row = cells(&[p.method.code(), p.u, p.c, p.gamma, p.gamma_se]);
                row.push(rm_csv(p.grid_rm, (p.gamma <= 2.0 * p.gamma_se).then_some(p.grid_rm_two_sigma_bound)));
                row.extend(cells(&[p.grid_rm_two_sigma_bound]));
                t.row(row)
            },
        );
        v.push((format!("grid_rm_n{}", g.n), t));
    }
    let cb = f.wave.double_interpolation.curves.iter().fold(
        Table::new(["inverse_0lumped_1series", "cells_per_wavelength", "U", "C", "c_B", "c_B_se"]),
        |t, c| {
            let code = if c.method == Method::Lumped { 0.0 } else { 1.0 };
            c.points.iter().fold(t, |t, p| t.numbers(&[code, c.n as f64, c.u, p.c, p.c_b, p.se]))
        },
    );
    v.push(("c_b".into(), cb));
    v.extend([
        ("eta_num_sweep".into(), sweep_table(f)),
        ("ladder".into(), ladder_csv(f)),
        ("grid_rm_table".into(), grid_rm_csv(f)),
        ("rt_runs".into(), rt_runs(f)),
        ("rt_grid_rm".into(), rt_grid_rm_csv(f)),
        ("rt_growth".into(), rt_growth_csv(f)),
    ]);
    v
}

fn wave_runs(f: &Findings) -> Table {
    let header = [
        "method_0lumped_1series_2exact_3ppm",
        "cells_per_wavelength",
        "U",
        "dt",
        "C",
        "alfven_courant",
        "eta",
        "gamma",
        "gamma_se",
        "eta_num",
        "eta_num_se",
        "grid_rm",
        "grid_rm_se",
        "speed_rel_err",
        "speed_rel_err_se",
        "steps",
        "t_end",
        "cells_moved",
        "wall_s",
        "time_per_step_s",
    ];
    f.wave.runs.iter().fold(Table::new(header), |t, r| {
        let w = &r.wave;
        let mut row = cells(&[
            w.method.code(),
            w.n as f64,
            w.u,
            w.dt,
            r.c,
            ALFVEN * w.dt / w.dx(),
            w.eta,
            r.gamma,
            r.gamma_se,
            r.eta_num,
            r.eta_num_se,
        ]);
        row.push(rm_csv(r.grid_rm, r.grid_rm_bound));
        row.extend(cells(&[r.grid_rm_se, r.speed_err, r.speed_err_se, r.steps, w.t_end(), w.cells_moved(), r.wall_s, r.time_per_step]));
        t.row(row)
    })
}

fn sweep_table(f: &Findings) -> Table {
    let header = [
        "method_0lumped_1series_2exact_3ppm",
        "cells_per_wavelength",
        "U",
        "dt",
        "eta_num",
        "eta_num_se",
        "gamma",
        "gamma_se",
        "speed_rel_err",
        "speed_rel_err_se",
    ];
    f.wave.sweep.iter().fold(Table::new(header), |t, s| {
        s.runs.iter().fold(t, |t, r| {
            t.numbers(&[
                s.method.code(),
                s.n as f64,
                r.wave.u,
                s.dt,
                r.eta_num,
                r.eta_num_se,
                r.gamma,
                r.gamma_se,
                r.speed_err,
                r.speed_err_se,
            ])
        })
    })
}

fn ladder_csv(f: &Findings) -> Table {
    let header = [
        "method_0lumped_2exact_3ppm",
        "cells_per_wavelength",
        "C",
        "rm_physical",
        "eta",
        "gamma",
        "gamma_se",
        "gamma_eta0",
        "gamma_eta0_se",
        "gamma_added",
        "theory_eta_k2_over_2",
    ];
    f.wave.ladder.iter().fold(Table::new(header), |t, l| {
        l.rungs.iter().fold(t, |t, r| {
            t.numbers(&[
                l.method.code(),
                l.n as f64,
                l.c,
                r.rm,
                r.eta,
                r.gamma,
                r.gamma_se,
                l.gamma_eta0,
                l.gamma_eta0_se,
                r.gamma_added,
                0.5 * r.eta * K * K,
            ])
        })
    })
}

fn grid_rm_csv(f: &Findings) -> Table {
    let header = [
        "cells_per_wavelength",
        "U",
        "C",
        "grid_rm_lumped",
        "grid_rm_series",
        "grid_rm_exact",
        "grid_rm_ppm",
        "exact_over_lumped",
        "time_per_step_exact_over_lumped",
        "time_per_step_series_over_lumped",
        "time_per_step_ppm_over_lumped",
    ];
    f.wave.table.iter().fold(Table::new(header), |t, r| {
        let mut row = cells(&[r.n as f64, r.u, r.c]);
        row.extend([&r.lumped, &r.series, &r.exact, &r.ppm].map(run_rm_csv));
        // The ratio only where both dampings are measurements.
        let ratio = if r.exact.significant() && r.lumped.significant() { r.exact_over_lumped() } else { f64::NAN };
        row.extend(cells(&[ratio, r.cost_over_lumped(&r.exact), r.cost_over_lumped(&r.series), r.cost_over_lumped(&r.ppm)]));
        t.row(row)
    })
}

fn rt_runs(f: &Findings) -> Table {
    let header = [
        "method_0lumped_1series_2exact_3ppm",
        "field_kA2_over_kg",
        "nx",
        "C_alfven",
        "C_alfven_actual",
        "eta",
        "gamma",
        "gamma_se",
        "fit_t1",
        "stopped",
        "wall_s",
        "time_per_step_s",
    ];
    f.rt.runs.iter().fold(Table::new(header), |t, r| {
        t.numbers(&[
            r.rt.method.code(),
            r.rt.field,
            r.rt.nx as f64,
            r.rt.c,
            r.c_actual,
            r.rt.eta,
            r.gamma,
            r.gamma_se,
            r.fit_t1,
            if r.stopped.is_some() { 1.0 } else { 0.0 },
            r.wall_s,
            r.time_per_step,
        ])
    })
}

fn rt_grid_rm_csv(f: &Findings) -> Table {
    let header = [
        "nx",
        "C_alfven",
        "lumped_gamma_eta0",
        "lumped_gamma_eta0_se",
        "eta_double",
        "rm_double",
        "grid_rm_double",
        "exact_gamma_eta0",
        "exact_gamma_eta0_se",
        "eta_equivalent_exact",
        "rm_equivalent_exact",
        "grid_rm_equivalent_exact",
        "ppm_gamma_eta0",
        "ppm_gamma_eta0_se",
        "ppm_eta_double",
        "ppm_grid_rm_double",
        "exact_eta_double",
        "exact_grid_rm_double",
        "eq29_16C",
    ];
    f.rt.grid_rm.iter().fold(Table::new(header), |t, j| {
        t.numbers(&[
            j.nx as f64,
            j.c,
            j.lumped_gamma_eta0,
            j.lumped_gamma_eta0_se,
            j.eta_double,
            j.rm_double,
            j.grid_rm_double,
            j.exact_gamma_eta0,
            j.exact_gamma_eta0_se,
            j.eta_equivalent_exact,
            j.rm_equivalent_exact,
            j.grid_rm_equivalent_exact,
            j.ppm_gamma_eta0,
            j.ppm_gamma_eta0_se,
            j.ppm_eta_double,
            j.ppm_grid_rm_double,
            j.exact_eta_double,
            j.exact_grid_rm_double,
            j.eq29_16c,
        ])
    })
}

fn rt_growth_csv(f: &Findings) -> Table {
    let header =
        ["method_0lumped_1series_2exact_3ppm", "field_kA2_over_kg", "C_alfven", "C_alfven_actual", "gamma", "gamma_se", "time_per_step_s"];
    let mut t = Table::new(header);
    for field in [ROW3, ROW4] {
        for m in METHODS {
            for (c_actual, gamma, r) in growth_points(f, m, field) {
                t = t.numbers(&[m.code(), field, r.rt.c, c_actual, gamma, r.gamma_se, r.time_per_step]);
            }
        }
    }
    t
}
