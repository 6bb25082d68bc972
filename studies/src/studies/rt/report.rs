//! The rt REPORT.md section, its claims and data tables.

use super::analysis::{theory, Findings, Fit, Rate, WindowRule, LOCAL_SPAN, MIN_WINDOW, SETTLE_TOL, START_WINDOWS};
use super::plan::{Variant, FAST, FIG_AMPLITUDE, KA, LINEAR_LIMIT, NX, PAPER, PAPER_THEORY, ROWS, SCAN, SLOW};
use super::run::Frame;
use crate::study::format::{fixed, measured, sci, signed_pct};
use crate::study::{Agreement, Claim, Section, Table};
use std::f64::consts::PI;

const FLIP: Variant = Variant::Flip;
const PPM: Variant = Variant::Ppm;
const LAG: Variant = Variant::Lag;
const EXACT: Variant = Variant::Exact;

/// The report of the findings.
pub fn report(f: &Findings) -> Section {
    let markdown = [table1(f), rows_3_4(f), resistivity(f), figures(f), energy(f)].concat();
    let mut claims = table_claims(f);
    claims.extend(other_claims(f));
    Section {
        markdown,
        claims,
        tables: vec![
            ("table1".into(), table1_csv(f)),
            ("table1_fits".into(), fits_csv(f)),
            ("numerical_resistivity".into(), resistivity_csv(f)),
            ("fig05_particles_t0_flip".into(), particles_csv(&f.curves.flip[0])),
            ("fig06_particles_kat4.67_flip".into(), particles_csv(&f.curves.flip[1])),
            ("fig07_particles_kat2.8_flip".into(), particles_csv(&f.curves.flip[2])),
            ("fig08_particles_kat2.8_flip_lagrangean".into(), particles_csv(&f.curves.flip_lag)),
        ],
    }
}

fn eta_txt(e: f64) -> String {
    if e.is_finite() {
        format!("{e:.4}")
    } else {
        "n/a (not bracketed)".into()
    }
}

/// A rate as report text: "0.6831 ± 0.0004" (four decimals and the error in scientific
/// notation where the error is smaller: "0.6860 ± 9.4e-6"), or the bound "< 8e-4" below
/// twice its error.
fn rate(r: &Rate) -> String {
    if r.measured() && r.se < 5e-5 {
        format!("{:.4} ± {}", r.value, sci(r.se, 1))
    } else {
        measured(r.value, r.se)
    }
}

/// The headline of a fit: its rate, or for a discretisation that does not grow the bound
/// "< 0.02 (no growth)" on |rate| + 2 se (the fit then reads its window, not a growth).
fn headline(ft: &Fit) -> String {
    if ft.not_growing {
        format!("{} (no growth)", bound(&ft.enstrophy))
    } else {
        rate(&ft.enstrophy)
    }
}

/// The bound "< x" on |value| + 2 se.
fn bound(r: &Rate) -> String {
    measured(0.0, 0.5 * (r.value.abs() + 2.0 * r.se))
}

/// A run's error against a theory, as a signed percentage; "-" for a bound or a theory
/// that does not grow.
fn error_text(ft: &Fit, theory: f64) -> String {
    if ft.enstrophy.measured() && !ft.not_growing && theory > 0.0 {
        signed_pct(ft.enstrophy.value / theory - 1.0)
    } else {
        "-".into()
    }
}

/// A discrete theory's rate, "0 (neutral)" where it does not grow.
fn discrete_text(ft: &Fit) -> String {
    match ft.discrete {
        Some(_) if ft.not_growing => "0 (neutral)".into(),
        Some(d) => fixed(d, 4),
        None => "-".into(),
    }
}

/// Table I at 30 x 15: theories, runs, paper, and each run's error against both theories.
fn table1_md(f: &Findings) -> String {
    let ny0 = NX / 2;
    let mut t = Table::new([
        "(kA)^2/kg",
        "continuum (k)",
        "continuum (k')",
        "discrete FLIP",
        "discrete PPM",
        "FLIP",
        "PPM",
        "paper",
        "FLIP vs discrete",
        "PPM vs discrete",
        "FLIP vs continuum (k)",
        "PPM vs continuum (k)",
    ]);
    for (r, row) in f.table1.iter().enumerate() {
        let th = theory(row.field, None);
        t = t.row([
            format!("{}", row.field),
            fixed(th, 3),
            fixed(theory(row.field, Some(ny0)), 4),
            discrete_text(&row.flip),
            discrete_text(&row.ppm),
            headline(&row.flip),
            headline(&row.ppm),
            format!("{}", PAPER[r]),
            error_text(&row.flip, row.discrete(FLIP)),
            error_text(&row.ppm, row.discrete(PPM)),
            if th > 0.0 { error_text(&row.flip, th) } else { "-".into() },
            if th > 0.0 { error_text(&row.ppm, th) } else { "-".into() },
        ]);
    }
    t.markdown()
}

/// The windows and the other readings of Table I at 30 x 15.
fn windows_md(f: &Findings) -> String {
    let mut t = Table::new([
        "(kA)^2/kg",
        "method",
        "window (rule)",
        "rate",
        "perfect run, same window",
        "whole enstrophy, same window",
        "kinetic energy, same window",
        "fixed window",
        "rate, fixed window",
        "perfect run, fixed window",
        "rate to the end of the linear phase",
    ]);
    for row in &f.table1 {
        for v in [FLIP, PPM, LAG, EXACT] {
            let Some(ft) = row.fit(v) else { continue };
            let name = match v {
                Variant::Flip => "FLIP",
                Variant::Ppm => "PPM",
                Variant::Lag => "no remap",
                Variant::Exact => "FLIP, exact inverse",
            };
            let rule = match ft.rule {
                WindowRule::Settled => "settled",
                WindowRule::Fixed => "fixed",
            };
            let e = &ft.enstrophy;
            t = t.row([
                format!("{}", row.field),
                name.into(),
                format!("[{:.2}, {:.2}] ({rule})", e.t0, e.t1),
                headline(ft),
                ft.perfect.map_or("-".into(), |p| fixed(p, 4)),
                rate(&ft.total),
                rate(&ft.kinetic),
                format!("[{:.2}, {:.2}]", ft.fixed.t0, ft.fixed.t1),
                rate(&ft.fixed),
                ft.perfect_fixed.map_or("-".into(), |p| fixed(p, 4)),
                format!("{} to {:.2}", rate(&ft.to_linear_end), ft.to_linear_end.t1),
            ]);
        }
    }
    t.markdown()
}

/// Rows 1-2 on every mesh against the continuum and the discrete theory.
fn convergence_md(f: &Findings) -> String {
    let mut t = Table::new([
        "(kA)^2/kg",
        "mesh",
        "continuum (k')",
        "discrete FLIP",
        "FLIP",
        "FLIP vs discrete",
        "discrete PPM",
        "PPM",
        "PPM vs discrete",
        "window FLIP",
        "window PPM",
    ]);
    for &field in ROWS.iter().take(2) {
        for &n in &f.resolutions {
            let (Some(fl), Some(pp)) = (f.resolved(field, FLIP, n), f.resolved(field, PPM, n)) else { continue };
            let d = |ft: &Fit| ft.discrete.unwrap_or(f64::NAN);
            let w = |ft: &Fit| format!("[{:.2}, {:.2}]", ft.enstrophy.t0, ft.enstrophy.t1);
            t = t.row([
                format!("{field}"),
                format!("{n} x {}", n / 2),
                fixed(theory(field, Some(n / 2)), 4),
                fixed(d(fl), 4),
                rate(&fl.enstrophy),
                error_text(fl, d(fl)),
                fixed(d(pp), 4),
                rate(&pp.enstrophy),
                error_text(pp, d(pp)),
                w(fl),
                w(pp),
            ]);
        }
    }
    t.markdown()
}

/// What a start and a window do to a perfect run (rows 1-2 at 30 x 15).
fn starts_md(f: &Findings) -> String {
    let mut header = vec!["(kA)^2/kg".to_string(), "method".into(), "discrete".into()];
    for w in START_WINDOWS {
        header.push(format!("[{}, {}] velocity", w[0], w[1]));
        header.push(format!("[{}, {}] displacement", w[0], w[1]));
    }
    let mut t = Table::new(header);
    for s in &f.starts {
        let mut cells = vec![format!("{}", s.field), s.method.name().to_uppercase(), fixed(s.discrete, 4)];
        for &(_, _, v, x) in &s.windows {
            cells.push(fixed(v * s.discrete, 3));
            cells.push(fixed(x * s.discrete, 3));
        }
        t = t.row(cells);
    }
    t.markdown()
}

/// Largest |error| against the discrete theory of the measured rows 1-2 of a method on
/// every mesh.
pub fn worst_rows_1_2(f: &Findings, v: Variant) -> f64 {
    f.resolution.iter().filter(|e| e.method == v).map(|e| e.fit.against_discrete().abs()).fold(0.0, f64::max)
}

fn table1(f: &Findings) -> String {
    let ny0 = NX / 2;
    let g = |v, r| f.g(v, r);
    let e = &f.error_ratio_30_to_60;
    let d = |v: Variant, r: usize| f.table1[r].discrete(v);
    let row1 = |v: Variant| 100.0 * (1.0 - g(v, 0) / theory(ROWS[0], None));
    let row1_discrete = |v: Variant| 100.0 * (1.0 - d(v, 0) / theory(ROWS[0], None));
    format!(
        "30 x 15 cells over 4 pi x 2 pi (units sqrt(kg) = 1, k = 1), rho 1 below 4 (A_t = 0.6), g = (-1, 0), sound speed \
         ka/sqrt(kg) = 458, hydrostatic initial pressure, field B_y parallel to the interface, dt = 0.05 (dt_max; the material \
         Courant number is tiny in the linear phase). Heavy fluid is drawn on top (x up, y across).\n\n\
         ### Table I\n\n\
         Growth rates gamma/sqrt(kg) of the square root of the enstrophy (Eq. 38) of the perturbed mode (m = 1 across y: the \
         cell vorticity's Fourier amplitude in each cell row, from snapshots every {} (rows 1-2) and {} (rows 3-4)), with the \
         standard error of the least-squares fit of its logarithm; the whole enstrophy's rate is given beside it (PPM's upwind \
         interface fluxes seed harmonics m = 2, 3, ... that grow faster where the field does not hold them, row 1). A \
         rate that is not at least twice its error is given as a bound (\"< 8e-4\"), not as a number. Rows 1-2 start from an \
         interface velocity {:.0e} sqrt(g/k) and run to t = {}; rows 3-4 start from {:.0e} and run to t = {}. The fit window is \
         chosen by one rule for every method, from the discrete theory alone: the longest stretch of the linear phase (up to the \
         last sample before sqrt(E) exceeds {LINEAR_LIMIT}), at least {} long, on which a perfect run of the method's \
         discretisation (the discrete theory's replay of the same start, its mode m = 1; PPM's with the upwind part of its \
         interface fluxes) grows locally (fitted over {} about each sample) within {}% of its fastest mode. Where no such \
         stretch exists (a discretisation that does not grow, PPM in rows 3-4; a perfect run whose rate never settles), and for \
         the mesh without remap (no discrete theory), the fixed windows of the former study are used ([{}, {}] for rows 1-2, \
         [{}, {}] for rows 3-4, ended at the linear limit).\n\n\
         Continuum theory: gamma^2/kg = A_t - (kA)^2/kg, and with k' = sin(k dy/2)/(dy/2) in the magnetic term (k'/k = {:.4} \
         at 15 cells per wavelength; with it the 0.60 row gives {:.4}, not the paper's 0.0852). Discrete theory \
         (`studies/src/theory/`): the fastest normal mode of this code's own linearised step, FLIP's and PPM's, on the run's mesh \
         and time step: the rate a perfect run of that discretisation shows. Data: `table1.csv` (the columns the issue asks for), \
         `table1_fits.csv` (errors, windows and the other readings).\n\n{}\n\
         ![Enstrophy histories](table1_enstrophy.png)\n\n\
         Rows 1-2 are {:.1}% and {:.1}% below the continuum with FLIP ({:.1}%, {:.1}% with PPM), and the discrete theory says \
         why: a perfect run of FLIP's discretisation is {:.1}% below it in row 1, PPM's {:.1}%. Against their discrete \
         theories the runs are within {} (FLIP) and {} (PPM) on every mesh; the gap to the continuum is the discretisation, \
         first order in the cell size along gravity (30x15 -> 60x30 error ratio against the continuum (k') FLIP {:.2} and {:.2}, \
         PPM {:.2} and {:.2}):\n\n{}\n\
         ![Convergence](table1_convergence.png)\n\n\
         How the window and the start move a rate: the table gives each reading beside the headline. A perfect run read on \
         the former fixed window gives the start-up transient's bias; the same perfect runs from an interface displacement of \
         the continuum mode at rest (instead of the velocity start) read early windows far too high:\n\n{}\n\
         Windows of the Table I fits, and the other readings:\n\n{}\n{}\
         Changed on purpose (issue 11), against the former study: the rows start smaller and run longer (rows 1-2 from 1e-4 to \
         t = 9, rows 3-4 from 1e-6 to t = 24 before), fitted on the window the discrete theory's perfect run gives instead of the \
         fixed [4, 8] and [12, 24] (which read the start-up transient: FLIP row 1 0.683 there, its perfect run the same); the \
         headline measures the perturbed mode's enstrophy, not the whole enstrophy (which PPM's harmonics lift, and, at 120 x 60 \
         in row 1, grid-scale modes growing from round-off); every \
         rate carries its standard error, and PPM's rows 3-4 (0.015 before) are bounds: its discretisation does not grow. The \
         resistivity scan's eta = 0 point is its own run with the scan's start and window (it was Table I row 3).\n\n",
        FAST.sample,
        SLOW.sample,
        FAST.amplitude,
        FAST.t_end,
        SLOW.amplitude,
        SLOW.t_end,
        MIN_WINDOW,
        LOCAL_SPAN,
        100.0 * SETTLE_TOL,
        FAST.fixed[0],
        FAST.fixed[1],
        SLOW.fixed[0],
        SLOW.fixed[1],
        (PI / ny0 as f64).sin() / (PI / ny0 as f64),
        theory(ROWS[2], Some(ny0)),
        table1_md(f),
        row1(FLIP),
        100.0 * (1.0 - g(FLIP, 1) / theory(ROWS[1], None)),
        row1(PPM),
        100.0 * (1.0 - g(PPM, 1) / theory(ROWS[1], None)),
        row1_discrete(FLIP),
        row1_discrete(PPM),
        pct(worst_rows_1_2(f, FLIP)),
        pct(worst_rows_1_2(f, PPM)),
        e.flip_row1,
        e.flip_row2,
        e.ppm_row1,
        e.ppm_row2,
        convergence_md(f),
        starts_md(f),
        windows_md(f),
        if f.quick {
            ""
        } else {
            "At 120 x 60 PPM's unmagnetised interface (row 1) is unstable at every wavelength, and grid-scale modes grow from \
             round-off beside the resolved one; the window ends at the linear limit of the total enstrophy.\n\n"
        },
    )
}

/// |x| as a percentage with two decimals.
fn pct(x: f64) -> String {
    format!("{:.2}%", 100.0 * x)
}

fn rows_3_4(f: &Findings) -> String {
    let r = |v: Variant, row: usize| f.table1[row].fit(v).map_or("(full run)".into(), headline);
    let d = |v: Variant, row: usize| f.table1[row].fit(v).map_or("n/a".into(), discrete_text);
    let ppm = |row: usize| &f.table1[row].ppm;
    format!(
        "Rows 3-4 (continuum {:.3} with k', and 0) grow at {} and {} with FLIP, {:.1}x and {:.1}x the paper's 0.098 and 0.072 \
         (row 2 grows {:.1}x faster than row 4), at the rates of FLIP's discrete theory, {} and {}: the lumped inverse (Eq. 24), \
         whose smoothing of the field increments weakens magnetic tension (Eq. 26, c_B = 1/4 for quadratic splines), makes these \
         rows unstable in the discretisation itself, as the paper suspected. PPM's discretisation does not grow (its fastest \
         modes are neutral Alfven oscillations, |lambda| = 1 per step), and the exponential fitted to its runs on [{}, {}] ({} and {}) is what a \
         perfect run of that neutral discretisation reads on the same window ({} and {}): the beat of the oscillations the \
         start excites, not a growth; hence the bounds. FLIP with the exact inverse gives {} and {} (discrete theory {} and {}). \
         The Lagrangean mesh without remap (no discrete theory covers it) is not one exponential: {} and {} on the fixed \
         window, {} and {} to the end of the linear phase.\n\n",
        theory(ROWS[2], Some(NX / 2)),
        r(FLIP, 2),
        r(FLIP, 3),
        f.g(FLIP, 2) / PAPER[2],
        f.g(FLIP, 3) / PAPER[3],
        f.g(FLIP, 1) / f.g(FLIP, 3),
        d(FLIP, 2),
        d(FLIP, 3),
        ppm(2).enstrophy.t0,
        ppm(2).enstrophy.t1,
        measured(ppm(2).enstrophy.value, ppm(2).enstrophy.se),
        measured(ppm(3).enstrophy.value, ppm(3).enstrophy.se),
        ppm(2).perfect.map_or("n/a".into(), |p| fixed(p, 4)),
        ppm(3).perfect.map_or("n/a".into(), |p| fixed(p, 4)),
        r(EXACT, 2),
        r(EXACT, 3),
        d(EXACT, 2),
        d(EXACT, 3),
        r(LAG, 2),
        r(LAG, 3),
        rate(&f.table1[2].lag.to_linear_end),
        rate(&f.table1[3].lag.to_linear_end),
    )
}

fn resistivity(f: &Findings) -> String {
    let s = &f.resistivity;
    let g0 = s.flip.first().map_or(f64::NAN, |p| p.1.value);
    let exact = s.eta_equivalent_flip_exact.is_finite();
    format!(
        "### Numerical resistivity\n\n\
         ![Resistivity scan](numerical_resistivity.png)\n\n\
         (Error bars here and in the convergence figure: one standard error of the fit; a rate below twice its error would \
         be drawn as an upper-bound arrow, not a point.) The paper's estimate: the physical eta that doubles the 0.60 row's growth rate. The scan's runs start from {:.0e} \
         sqrt(g/k) and are fitted on the fixed window [{}, {}] ended at the linear limit (no discrete theory includes a physical \
         resistivity), eta = 0 among them:\n\n{}\n\
         With FLIP's eta = 0 rate {}, the rate \
         reaches {:.3} at eta = {} (interpolated in log eta between the bracketing runs), i.e. Rm = A lambda / eta = {:.0} and \
         grid Rm = A dy / eta = {:.1}, with the Alfven speed A = sqrt(0.6) sqrt(g/k) as the speed and lambda = Ly = 15 dy \
         (the paper's 250/17 = 15 fits this pair of definitions; the flow speed of a linear run is set by its arbitrary \
         amplitude, so it cannot enter). A more direct measure of the lumped inverse's resistivity: the eta at which FLIP with the \
         exact inverse grows as fast as the lumped FLIP at eta = 0: eta = {} (Rm {}, grid Rm {}). PPM needs eta = {} to reach the \
         lumped FLIP rate (its smeared density jump lowers its rates throughout). For comparison Eq. 29 with the Alfven Courant \
         number of these runs gives 16 C = {:.2}, and the diffusivity of Eq. 28, dx^2/(16 dt), is {:.3}; neither describes this \
         algorithm: the lumped inverse smooths the increment dt dM/dt with c_B = 1/4 (quadratic splines), a weakening of the \
         tension that does not depend on dt. FLIP's discrete theory of the 0.60 row at 30 x 15 against dt: {} (Eq. 28's \
         diffusivity would change eightfold over this range).\n\n",
        SCAN.amplitude,
        SCAN.fixed[0],
        SCAN.fixed[1],
        scan_md(f),
        s.flip.first().map_or("n/a".into(), |p| rate(&p.1)),
        2.0 * g0,
        eta_txt(s.eta_double_flip),
        s.rm_double,
        s.grid_rm_double,
        eta_txt(s.eta_equivalent_flip_exact),
        if exact { format!("{:.0}", s.rm_equivalent_exact) } else { "n/a".into() },
        if exact { format!("{:.1}", s.grid_rm_equivalent_exact) } else { "n/a".into() },
        eta_txt(s.eta_equivalent_ppm),
        s.eq29_16c_alfven,
        s.eq28_eta,
        s.lumped_rate_by_dt.iter().map(|(dt, g)| format!("{g:.4} at dt = {dt}")).collect::<Vec<_>>().join(", "),
    )
}

/// The resistivity scan's rates by eta.
fn scan_md(f: &Findings) -> String {
    let s = &f.resistivity;
    let mut etas: Vec<f64> = s.flip.iter().chain(&s.flip_exact).map(|p| p.0).collect();
    etas.sort_by(f64::total_cmp);
    etas.dedup();
    let at = |list: &[(f64, Rate)], eta: f64| list.iter().find(|p| p.0 == eta).map_or("-".into(), |p| rate(&p.1));
    etas.iter()
        .fold(Table::new(["eta", "FLIP, lumped inverse", "PPM", "FLIP, exact inverse"]), |t, &e| {
            t.row([format!("{e}"), at(&s.flip, e), at(&s.ppm, e), at(&s.flip_exact, e)])
        })
        .markdown()
}

fn ppc_text(p: (usize, usize)) -> String {
    if p.0 == p.1 {
        format!("exactly {}", p.0)
    } else {
        format!("{} to {}", p.0, p.1)
    }
}

fn failure_text(f: &Findings) -> String {
    f.figures.lag_failure_t.map_or("later than t = 12".into(), |t| format!("{:.2} (t = {t:.2})", t * KA))
}

fn figures(f: &Findings) -> String {
    let x = &f.figures;
    let (t6, t7) = (x.t_fig6, x.t_fig7);
    format!(
        "### Figures 5-8\n\n\
         kA/sqrt(kg) = 0.512 ((kA)^2/kg = 0.262) with an initial interface velocity {FIG_AMPLITUDE} sqrt(g/k); Fig. 5 at t = 0, Fig. \
         6 at kAt = {:.3} (t = {t6:.2}), Figs. 7-8 at kAt = {:.3} (t = {t7:.2}): the whole steps of dt = 0.05 nearest the \
         paper's kAt = 4.67 and 2.8 (a short step landing on an output time costs FLIP energy, see below). FLIP panels: heavy-fluid particles (label 1) \
         over field lines (contours of A_z); PPM panels: density.\n\n\
         ![Fig. 5](fig05_particles_t0.png)\n\n![Fig. 6](fig06_particles_kat4.67.png)\n\n\
         At kAt = {:.2} the heavy fluid has formed a spike reaching {:.2}/k below the initial interface and bent the field lines.\n\n\
         ![Fig. 7](fig07_eulerian_mesh_kat2.8.png)\n\n![Fig. 8](fig08_lagrangean_mesh_kat2.8.png)\n\n\
         On the Lagrangean mesh every cell holds {} particles (9 at t = 0; on the Eulerian mesh {} to {}); the mesh loses convexity at kAt = {}. Lagrangean against Eulerian FLIP at kAt = {:.2}: magnetic-energy \
         change {:+.1}%, enstrophy {:+.1}% (the vorticity of the sheared Lagrangean cells is larger).\n\n",
        t6 * KA,
        t7 * KA,
        t6 * KA,
        x.spike_fig6,
        ppc_text(x.lagrangean_ppc),
        x.eulerian_ppc.0,
        x.eulerian_ppc.1,
        failure_text(f),
        t7 * KA,
        100.0 * (x.delta_e_mag.flip_lagrangean / x.delta_e_mag.flip_eulerian - 1.0),
        100.0 * (x.enstrophy.flip_lagrangean / x.enstrophy.flip_eulerian - 1.0),
    )
}

fn energy(f: &Findings) -> String {
    let e = &f.energy;
    let (t6, t7) = (f.figures.t_fig6, f.figures.t_fig7);
    format!(
        "### Energy\n\n\
         ![Energy error](energy_error.png)\n\n\
         Total energy (kinetic + internal + magnetic + gravitational) change relative to the change of the magnetic energy: at most \
         {:.2}% for FLIP and {}% for PPM for 1 <= t <= 5; at kAt = {:.2} {:.2}% and {}%; at most {:.2}% and {}% up to \
         kAt = {:.2}, where the spike is strongly nonlinear (paper: below 1%). Before t = 1 \
         the magnetic-energy change is too small for the ratio to mean anything (the first step's error is comparable to it). \
         PPM's remap keeps the total (`remap_energy = \"total\"`: kinetic and magnetic losses go into internal energy). A step much shorter than the one before it costs FLIP energy: the same run ended at kAt = 4.67 \
         exactly finishes with a step of {:.4} after 0.05, and that one step changes E_tot by {:.2}% of the magnetic-energy \
         change, against {:.3}% per step before it.\n\n\
         Data: `table1.csv`, `table1_fits.csv`, `table1_convergence.csv`, `table1_enstrophy.csv`, `numerical_resistivity.csv`, `energy_error.csv`, \
         `fig0*_flip*.csv` (heavy-fluid particles), the CSV beside each map figure (cell centres and density), `cases/*.json` \
         (each case's histories and frames).\n",
        100.0 * e.max_t1_5[0],
        sci(100.0 * e.max_t1_5[1], 1),
        t7 * KA,
        100.0 * e.at_fig7[0],
        sci(100.0 * e.at_fig7[1], 1),
        100.0 * e.max_to_fig6[0],
        sci(100.0 * e.max_to_fig6[1], 1),
        t6 * KA,
        e.short_dt,
        100.0 * e.short_jump.abs(),
        100.0 * e.short_before.abs(),
    )
}

/// Rows 1-2: yes within 5% of the continuum; partly where the run is within 1% of its
/// discrete theory (the gap is the discretisation); no otherwise.
fn agree_rate(ft: &Fit, th: f64) -> Agreement {
    if (ft.enstrophy.value / th - 1.0).abs() < 0.05 {
        Agreement::Yes
    } else if ft.enstrophy.measured() && ft.against_discrete().abs() < 0.01 {
        Agreement::Partly
    } else {
        Agreement::No
    }
}

fn table_claims(f: &Findings) -> Vec<Claim> {
    let row = |r: usize| &f.table1[r];
    let mut claims = Vec::new();
    for r in 0..2 {
        let th = theory(ROWS[r], None);
        let at = |v: Variant| {
            let ft = row(r).fit(v).expect("FLIP and PPM run every row");
            let fine = f.resolved(ROWS[r], v, 60).map_or("n/a".into(), |x| rate(&x.enstrophy));
            format!(
                "{} (discrete {}: {}; continuum {}); 60x30 {fine}",
                rate(&ft.enstrophy),
                fixed(row(r).discrete(v), 4),
                error_text(ft, row(r).discrete(v)),
                error_text(ft, th)
            )
        };
        claims.push(Claim {
            statement: format!("RT Table I, (kA)^2/kg = {}: growth rate gamma/sqrt(kg) = {} (theory)", ROWS[r], PAPER_THEORY[r]),
            paper: format!("{}", PAPER[r]),
            flip: at(FLIP),
            ppm: at(PPM),
            agree: agree_rate(&row(r).flip, th),
            note: format!(
                "Below the continuum at 30 x 15 by the discretisation: the discrete theory of this code's operators is {:.1}% (FLIP) \
                 and {:.1}% (PPM) below it, and the runs are within {} and {} of it on every mesh, converging at first order (table1_convergence).",
                100.0 * (1.0 - row(r).discrete(FLIP) / th),
                100.0 * (1.0 - row(r).discrete(PPM) / th),
                pct(worst_rows_1_2(f, FLIP)),
                pct(worst_rows_1_2(f, PPM)),
            ),
        });
    }
    let th3 = theory(ROWS[2], Some(NX / 2));
    let with_discrete =
        |v: Variant, r: usize| row(r).fit(v).map_or("(full run)".into(), |ft| format!("{} (discrete {})", headline(ft), discrete_text(ft)));
    claims.push(Claim {
        statement: "RT Table I, (kA)^2/kg = 0.60: growth rate 0.0852 (theory with k')".into(),
        paper: "0.098".into(),
        flip: format!("{} (k' theory here {})", with_discrete(FLIP, 2), fixed(th3, 3)),
        ppm: with_discrete(PPM, 2),
        agree: Agreement::No,
        note: format!(
            "FLIP grows {:.1}x faster than the k' theory, at the rate of its own discretisation (the lumped inverse's smoothing of the field increments weakens the tension); PPM's discretisation and runs do not grow; the exact-inverse FLIP: {}.",
            f.g(FLIP, 2) / th3,
            with_discrete(EXACT, 2)
        ),
    });
    claims.push(Claim {
        statement: "RT Table I, (kA)^2/kg = 0.62: zero growth in theory, finite growth computed".into(),
        paper: "0.072".into(),
        flip: with_discrete(FLIP, 3),
        ppm: with_discrete(PPM, 3),
        agree: Agreement::Partly,
        note: format!(
            "FLIP shows the paper's spurious growth, {:.1}x larger, at its discrete theory's rate; row 2/row 4 = {:.2}. PPM is stable; the exact inverse gives {}.",
            f.g(FLIP, 3) / PAPER[3],
            f.g(FLIP, 1) / f.g(FLIP, 3),
            with_discrete(EXACT, 3)
        ),
    });
    claims
}

fn resistivity_claim(f: &Findings) -> Claim {
    let s = &f.resistivity;
    let (ex, ep) = (s.eta_equivalent_flip_exact, s.eta_equivalent_ppm);
    let or_na = |ok: bool, text: String| if ok { text } else { "n/a".into() };
    Claim {
        statement: "RT: the physical resistivity that doubles the 0.60 growth rate corresponds to Rm ~ 250 and grid Rm (Eq. 29) ~ 17".into(),
        paper: "Rm 250, grid Rm 17".into(),
        flip: format!(
            "doubling: eta {:.3}, Rm {:.0}, grid Rm {:.1}; exact-inverse equivalent: eta {}, Rm {}, grid Rm {}",
            s.eta_double_flip,
            s.rm_double,
            s.grid_rm_double,
            or_na(ex.is_finite(), format!("{ex:.4}")),
            or_na(ex.is_finite(), format!("{:.0}", s.rm_equivalent_exact)),
            or_na(ex.is_finite(), format!("{:.1}", s.grid_rm_equivalent_exact)),
        ),
        ppm: format!("no growth at eta = 0; reaches FLIP's eta = 0 rate at eta {}", or_na(ep.is_finite(), format!("{ep:.3}"))),
        agree: Agreement::Partly,
        note: "Rm = A lambda / eta, grid Rm = A dy / eta with the Alfven speed (the flow speed of a linear run is set by its amplitude). Doubling FLIP's already large spurious rate needs a large eta; the eta that makes the exact-inverse FLIP grow like the lumped one measures the lumped inverse's resistivity itself.".into(),
    }
}

fn other_claims(f: &Findings) -> Vec<Claim> {
    let e = &f.energy;
    let x = &f.figures;
    let (t6, t7) = (x.t_fig6, x.t_fig7);
    let (ef5, ef_all) = (e.max_t1_5[0], e.max_to_fig6[0]);
    let (dm, en) = (&x.delta_e_mag, &x.enstrophy);
    let (dm_l, en_l) = (dm.flip_lagrangean / dm.flip_eulerian - 1.0, en.flip_lagrangean / en.flip_eulerian - 1.0);
    let (ppc, ppc_e) = (x.lagrangean_ppc, x.eulerian_ppc);
    vec![
        resistivity_claim(f),
        Claim {
            statement: "RT: total-energy error below 1% of the magnetic-energy change".into(),
            paper: "< 1%".into(),
            flip: format!(
                "{:.2}% (max, 1 <= t <= 5); {:.2}% at kAt = {:.2}; max {:.2}% to kAt = {:.2}",
                100.0 * ef5,
                100.0 * e.at_fig7[0],
                t7 * KA,
                100.0 * ef_all,
                t6 * KA
            ),
            ppm: format!(
                "{}%; {}%; {}%",
                sci(100.0 * e.max_t1_5[1], 1),
                sci(100.0 * e.at_fig7[1], 1),
                sci(100.0 * e.max_to_fig6[1], 1)
            ),
            agree: if ef5 < 0.01 && ef_all < 0.01 {
                Agreement::Yes
            } else if ef5 < 0.01 {
                Agreement::Partly
            } else {
                Agreement::No
            },
            note: "E_tot: kinetic + internal + magnetic + gravitational; the kA = 0.512 run of Figs. 5-7. FLIP's error grows past 1% only in the nonlinear spike; PPM's remap keeps the total energy.".into(),
        },
        Claim {
            statement: "RT (Figs. 7-8): Eulerian and Lagrangean calculations have essentially equal magnetic-energy change and enstrophy at kAt = 2.8".into(),
            paper: "essentially equal".into(),
            flip: format!("dE_mag {:+.1}%, enstrophy {:+.1}% (Lagrangean vs Eulerian)", 100.0 * dm_l, 100.0 * en_l),
            ppm: format!(
                "no-remap mesh vs PPM: dE_mag {:+.1}%, enstrophy {:+.1}%",
                100.0 * (dm.lagrangean_no_remap / dm.ppm_eulerian - 1.0),
                100.0 * (en.lagrangean_no_remap / en.ppm_eulerian - 1.0)
            ),
            agree: if dm_l.abs() < 0.1 && en_l.abs() < 0.1 { Agreement::Yes } else { Agreement::Partly },
            note: format!("Initial interface velocity {FIG_AMPLITUDE} sqrt(g/k) (chosen so the Lagrangean mesh is still convex at kAt = 2.8)."),
        },
        Claim {
            statement: "RT (Fig. 8): on the Lagrangean mesh the same 9 particles stay in each cell".into(),
            paper: "9 per cell".into(),
            flip: format!(
                "{} per cell (Eulerian mesh: {}-{})",
                if ppc.0 == ppc.1 { ppc.0.to_string() } else { format!("{}-{}", ppc.0, ppc.1) },
                ppc_e.0,
                ppc_e.1
            ),
            ppm: "no particles".into(),
            agree: if ppc == (9, 9) { Agreement::Yes } else { Agreement::No },
            note: format!(
                "The Lagrangean mesh loses convexity at kAt = {} with this amplitude.",
                x.lag_failure_t.map_or("(not before t = 12)".into(), |t| format!("{:.2}", t * KA))
            ),
        },
    ]
}

/// A rate as a CSV cell: the number, or the bound "< 8e-4" below twice its error or where
/// the discretisation does not grow.
fn rate_cell(ft: &Fit) -> String {
    let r = &ft.enstrophy;
    if ft.not_growing {
        bound(r)
    } else if r.measured() {
        format!("{:e}", r.value)
    } else {
        measured(r.value, r.se)
    }
}

/// Table I at 30 x 15 (`table1.csv`), the columns issue 11 names.
fn table1_csv(f: &Findings) -> Table {
    let header = ["field", "theory", "discrete_theory_flip", "discrete_theory_ppm", "flip", "ppm", "paper"];
    f.table1.iter().fold(Table::new(header), |t, row| {
        let num = |v: f64| format!("{v:e}");
        t.row([
            num(row.field),
            num(row.theory_k),
            num(row.discrete(FLIP)),
            num(row.discrete(PPM)),
            rate_cell(&row.flip),
            rate_cell(&row.ppm),
            num(row.paper),
        ])
    })
}

const FIT_COLUMNS: [&str; 17] = [
    "field",
    "nx",
    "ny",
    "method",
    "theory_k",
    "theory_kprime",
    "discrete_theory",
    "rate",
    "rate_se",
    "t0",
    "t1",
    "window_rule",
    "perfect_run_rate",
    "kinetic_rate",
    "kinetic_rate_se",
    "fixed_window_rate",
    "fixed_window_rate_se",
];

/// One fit as a row of [`FIT_COLUMNS`].
fn fit_row(t: Table, field: f64, nx: usize, v: Variant, ft: &Fit) -> Table {
    let num = |v: f64| format!("{v:e}");
    let opt = |v: Option<f64>| v.map_or(String::new(), num);
    let rule = if ft.rule == WindowRule::Settled { "settled" } else { "fixed" };
    let e = &ft.enstrophy;
    t.row([
        num(field),
        nx.to_string(),
        (nx / 2).to_string(),
        v.name().to_string(),
        num(theory(field, None)),
        num(theory(field, Some(nx / 2))),
        opt(ft.discrete),
        num(e.value),
        num(e.se),
        num(e.t0),
        num(e.t1),
        rule.into(),
        opt(ft.perfect),
        num(ft.kinetic.value),
        num(ft.kinetic.se),
        num(ft.fixed.value),
        num(ft.fixed.se),
    ])
}

/// Every Table I fit with its error, window and the other readings (`table1_fits.csv`).
fn fits_csv(f: &Findings) -> Table {
    let mut t = Table::new(FIT_COLUMNS);
    for row in &f.table1 {
        for v in [FLIP, PPM, LAG, EXACT] {
            if let Some(ft) = row.fit(v) {
                t = fit_row(t, row.field, NX, v, ft);
            }
        }
    }
    f.resolution.iter().filter(|e| e.nx != NX).fold(t, |t, e| fit_row(t, e.field, e.nx, e.method, &e.fit))
}

fn resistivity_csv(f: &Findings) -> Table {
    let s = &f.resistivity;
    let rows =
        s.flip.iter().map(|p| (p, "flip")).chain(s.ppm.iter().map(|p| (p, "ppm"))).chain(s.flip_exact.iter().map(|p| (p, "flip_exact")));
    rows.fold(Table::new(["eta", "method", "enstrophy_rate", "enstrophy_rate_se"]), |t, ((eta, g), m)| {
        t.row([format!("{eta:e}"), m.to_string(), format!("{:e}", g.value), format!("{:e}", g.se)])
    })
}

/// Positions of the heavy-fluid particles of a frame.
fn particles_csv(frame: &Frame) -> Table {
    frame.heavy.iter().fold(Table::new(["x", "y"]), |t, p| t.numbers(p))
}
