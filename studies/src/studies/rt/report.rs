//! The rt REPORT.md section, its claims and data tables.

use super::analysis::{theory, Findings};
use super::plan::{Variant, FAST, FIG_AMPLITUDE, KA, LINEAR_LIMIT, NX, PAPER, PAPER_THEORY, ROWS, SLOW};
use super::run::Frame;
use crate::study::format::fixed;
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
            ("table1_convergence".into(), convergence_csv(f)),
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

fn table1_md(f: &Findings) -> String {
    let ny0 = NX / 2;
    let mut md = String::from(
        "| (kA)^2/kg | theory (k) | theory (k') | paper | FLIP | PPM | Lagrangean mesh, no remap | FLIP, exact inverse |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (r, row) in f.table1.iter().enumerate() {
        let cell =
            |v: Variant| row.fit(v).map_or("(full run)".into(), |ft| format!("{} ({})", fixed(ft.enstrophy, 3), fixed(ft.kinetic, 3)));
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            row.field,
            fixed(theory(row.field, None), 3),
            fixed(theory(row.field, Some(ny0)), 3),
            PAPER[r],
            cell(FLIP),
            cell(PPM),
            cell(LAG),
            cell(EXACT)
        ));
    }
    md
}

fn convergence_md(f: &Findings) -> String {
    let mut md = String::from("| (kA)^2/kg | mesh | theory (k') | FLIP | PPM |\n|---|---|---|---|---|\n");
    for &field in ROWS.iter().take(2) {
        for &n in &f.resolutions {
            let rate = |m: Variant| {
                let (e, k) = f.resolved(field, m, n);
                format!("{} ({})", fixed(e, 3), fixed(k, 3))
            };
            md.push_str(&format!(
                "| {field} | {n} x {} | {} | {} | {} |\n",
                n / 2,
                fixed(theory(field, Some(n / 2)), 3),
                rate(FLIP),
                rate(PPM)
            ));
        }
    }
    md
}

fn table1(f: &Findings) -> String {
    let ny0 = NX / 2;
    let g = |v, r| f.g(v, r);
    let e = &f.error_ratio_30_to_60;
    format!(
        "30 x 15 cells over 4 pi x 2 pi (units sqrt(kg) = 1, k = 1), rho 1 below 4 (A_t = 0.6), g = (-1, 0), sound speed \
         ka/sqrt(kg) = 458, hydrostatic initial pressure, field B_y parallel to the interface, dt = 0.05 (dt_max; the material \
         Courant number is tiny in the linear phase). Heavy fluid is drawn on top (x up, y across).\n\n\
         ### Table I\n\n\
         Growth rates gamma/sqrt(kg) from sqrt(enstrophy) (Eq. 38), in parentheses from the kinetic energy. Rows 1-2 start from \
         an interface velocity {:.0e} sqrt(g/k) and are fitted on t in [{}, {}]; rows 3-4 start from {:.0e} and are fitted on \
         [{}, {}] (a linear phase long enough for the slow rates); every window also ends where sqrt(enstrophy) first exceeds \
         {LINEAR_LIMIT}. Theory: gamma^2/kg = A_t - (kA)^2/kg, and with k' = sin(k dy/2)/(dy/2) in the magnetic term (k'/k = {:.4} \
         at 15 cells per wavelength; with it the 0.60 row gives {:.4}, not the paper's 0.0852).\n\n{}\n\
         ![Enstrophy histories](table1_enstrophy.png)\n\n\
         Rows 1-2 are {:.1}% and {:.1}% below theory with FLIP ({:.1}%, {:.1}% with PPM). The error shrinks at first order with \
         the mesh (30x15 -> 60x30 error ratio FLIP {:.2} and {:.2}, PPM {:.2} and {:.2}; kinetic-energy fits in parentheses):\n\n{}\n\
         ![Convergence](table1_convergence.png)\n\n\
         The likely cause is the sharp density jump and its vortex sheet on a grid with continuous (vertex) velocity: a first-order \
         error. {}",
        FAST.amplitude,
        FAST.t0,
        FAST.t1,
        SLOW.amplitude,
        SLOW.t0,
        SLOW.t1,
        (PI / ny0 as f64).sin() / (PI / ny0 as f64),
        theory(ROWS[2], Some(ny0)),
        table1_md(f),
        100.0 * (1.0 - g(FLIP, 0) / theory(ROWS[0], None)),
        100.0 * (1.0 - g(FLIP, 1) / theory(ROWS[1], None)),
        100.0 * (1.0 - g(PPM, 0) / theory(ROWS[0], None)),
        100.0 * (1.0 - g(PPM, 1) / theory(ROWS[1], None)),
        e.flip_row1,
        e.flip_row2,
        e.ppm_row1,
        e.ppm_row2,
        convergence_md(f),
        if f.quick {
            ""
        } else {
            "At 120 x 60 the PPM enstrophy is contaminated after t ~ 6 by grid-scale Rayleigh-Taylor modes growing from round-off (the unmagnetised interface is unstable at every wavelength), so its enstrophy fit there overestimates the rate; the kinetic-energy fit is less affected. "
        },
    )
}

fn rows_3_4(f: &Findings) -> String {
    let g = |v, r| f.g(v, r);
    format!(
        "Rows 3-4 (theory {:.3} and 0) grow at {:.3} and {:.3} with FLIP, {:.1}x and {:.1}x the paper's 0.098 and 0.072 (row 2 \
         grows {:.1}x faster than row 4). PPM ({:.3}, {:.3}) and FLIP with the exact inverse ({}, {}) do not show it; on the \
         Lagrangean mesh without remap ({:.3}, {:.3}) the enstrophy only starts to grow after t ~ 15, so its fitted rate averages \
         a history that is not exponential. So the spurious growth is the lumped inverse (Eq. 24), whose smoothing of the field \
         increments weakens magnetic tension, as the paper suspected.\n\n",
        theory(ROWS[2], Some(NX / 2)),
        g(FLIP, 2),
        g(FLIP, 3),
        g(FLIP, 2) / PAPER[2],
        g(FLIP, 3) / PAPER[3],
        g(FLIP, 1) / g(FLIP, 3),
        g(PPM, 2),
        g(PPM, 3),
        fixed(g(EXACT, 2), 3),
        fixed(g(EXACT, 3), 3),
        g(LAG, 2),
        g(LAG, 3),
    )
}

fn resistivity(f: &Findings) -> String {
    let s = &f.resistivity;
    let g0 = f.g(FLIP, 2);
    let exact = s.eta_equivalent_flip_exact.is_finite();
    format!(
        "### Numerical resistivity\n\n\
         ![Resistivity scan](numerical_resistivity.png)\n\n\
         The paper's estimate: the physical eta that doubles the 0.60 row's growth rate. With FLIP's eta = 0 rate {:.3}, the rate \
         reaches {:.3} at eta = {} (interpolated in log eta between the bracketing runs), i.e. Rm = A lambda / eta = {:.0} and \
         grid Rm = A dy / eta = {:.1}, with the Alfven speed A = sqrt(0.6) sqrt(g/k) as the speed and lambda = Ly = 15 dy \
         (the paper's 250/17 = 15 fits this pair of definitions; the flow speed of a linear run is set by its arbitrary \
         amplitude, so it cannot enter). A more direct measure of the lumped inverse's resistivity: the eta at which FLIP with the \
         exact inverse grows as fast as the lumped FLIP at eta = 0: eta = {} (Rm {}, grid Rm {}). PPM needs eta = {} to reach the \
         lumped FLIP rate (its smeared density jump lowers its rates throughout). For comparison Eq. 29 with the Alfven Courant \
         number of these runs gives 16 C = {:.2}, and the diffusivity of Eq. 28, dx^2/(16 dt), is {:.3}.\n\n",
        g0,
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
    )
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
         {:.2}% for FLIP and {:.2}% for PPM for 1 <= t <= 5; at kAt = {:.2} {:.2}% and {:.2}%; at most {:.2}% and {:.2}% up to \
         kAt = {:.2}, where the spike is strongly nonlinear (paper: below 1%). Before t = 1 \
         the magnetic-energy change is too small for the ratio to mean anything (the first step's error is comparable to it). \
         PPM's error is the gravitational energy released by the remap's diffusion of the density jump (E_pot falls from the first \
         step on), which the remap's energy bookkeeping (`remap_energy = \"total\"`: kinetic and magnetic losses into internal \
         energy) does not return. A step much shorter than the one before it costs FLIP energy: the same run ended at kAt = 4.67 \
         exactly finishes with a step of {:.4} after 0.05, and that one step changes E_tot by {:.2}% of the magnetic-energy \
         change, against {:.3}% per step before it.\n\n\
         Data: `table1.csv`, `table1_convergence.csv`, `table1_enstrophy.csv`, `numerical_resistivity.csv`, `energy_error.csv`, \
         `fig0*_flip*.csv` (heavy-fluid particles), the CSV beside each map figure (cell centres and density), `cases/*.json` \
         (each case's histories and frames).\n",
        100.0 * e.max_t1_5[0],
        100.0 * e.max_t1_5[1],
        t7 * KA,
        100.0 * e.at_fig7[0],
        100.0 * e.at_fig7[1],
        100.0 * e.max_to_fig6[0],
        100.0 * e.max_to_fig6[1],
        t6 * KA,
        e.short_dt,
        100.0 * e.short_jump.abs(),
        100.0 * e.short_before.abs(),
    )
}

fn agree_rate(v: f64, th: f64) -> Agreement {
    let e = (v - th).abs() / th;
    if e < 0.05 {
        Agreement::Yes
    } else if e < 0.15 {
        Agreement::Partly
    } else {
        Agreement::No
    }
}

fn table_claims(f: &Findings) -> Vec<Claim> {
    let g = |v, r| f.g(v, r);
    let mut claims = Vec::new();
    for r in 0..2 {
        let th = theory(ROWS[r], None);
        let at = |v: Variant| {
            format!("{} ({:+.1}%); 60x30 {}", fixed(g(v, r), 3), 100.0 * (g(v, r) / th - 1.0), fixed(f.resolved(ROWS[r], v, 60).0, 3))
        };
        claims.push(Claim {
            statement: format!("RT Table I, (kA)^2/kg = {}: growth rate gamma/sqrt(kg) = {} (theory)", ROWS[r], PAPER_THEORY[r]),
            paper: format!("{}", PAPER[r]),
            flip: at(FLIP),
            ppm: at(PPM),
            agree: agree_rate(g(FLIP, r), th),
            note: "Low at 30 x 15, converging at first order with refinement (table1_convergence): the sharp interface and its vortex sheet on a grid with continuous velocity.".into(),
        });
    }
    let th3 = theory(ROWS[2], Some(NX / 2));
    claims.push(Claim {
        statement: "RT Table I, (kA)^2/kg = 0.60: growth rate 0.0852 (theory with k')".into(),
        paper: "0.098".into(),
        flip: format!("{} (k' theory here {})", fixed(g(FLIP, 2), 3), fixed(th3, 3)),
        ppm: fixed(g(PPM, 2), 3),
        agree: Agreement::No,
        note: format!(
            "FLIP grows {:.1}x faster than the k' theory; PPM and the exact-inverse FLIP ({}) hardly grow. The lumped inverse's smoothing of the field increments weakens the tension.",
            g(FLIP, 2) / th3,
            fixed(g(EXACT, 2), 3)
        ),
    });
    claims.push(Claim {
        statement: "RT Table I, (kA)^2/kg = 0.62: zero growth in theory, finite growth computed".into(),
        paper: "0.072".into(),
        flip: fixed(g(FLIP, 3), 3),
        ppm: fixed(g(PPM, 3), 3),
        agree: Agreement::Partly,
        note: format!(
            "FLIP shows the paper's spurious growth, {:.1}x larger; row 2/row 4 = {:.2}. PPM is stable; the exact inverse gives {}.",
            g(FLIP, 3) / PAPER[3],
            g(FLIP, 1) / g(FLIP, 3),
            fixed(g(EXACT, 3), 3)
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
            ppm: format!("{:.0}%; {:.0}%; {:.0}%", 100.0 * e.max_t1_5[1], 100.0 * e.at_fig7[1], 100.0 * e.max_to_fig6[1]),
            agree: if ef5 < 0.01 && ef_all < 0.01 {
                Agreement::Yes
            } else if ef5 < 0.01 {
                Agreement::Partly
            } else {
                Agreement::No
            },
            note: "E_tot: kinetic + internal + magnetic + gravitational; the kA = 0.512 run of Figs. 5-7. FLIP's error grows past 1% only in the nonlinear spike. PPM's is the gravitational energy its remap releases by diffusing the density jump.".into(),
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

/// Table I at 30 x 15 (`table1.csv`).
fn table1_csv(f: &Findings) -> Table {
    let header = [
        "field_kA2_over_kg",
        "theory_k",
        "theory_kprime",
        "paper_flip",
        "flip_enstrophy",
        "flip_kinetic",
        "ppm_enstrophy",
        "ppm_kinetic",
        "lagrangean_enstrophy",
        "lagrangean_kinetic",
        "flip_exact_enstrophy",
        "flip_exact_kinetic",
        "fit_t0",
        "fit_t1",
    ];
    f.table1.iter().fold(Table::new(header), |t, row| {
        let mut cells = vec![row.field, row.theory_k, row.theory_kprime, row.paper];
        for v in [FLIP, PPM, LAG, EXACT] {
            cells.extend(row.fit(v).map_or([f64::NAN; 2], |ft| [ft.enstrophy, ft.kinetic]));
        }
        cells.extend([row.flip.t0, row.flip.t1]);
        t.numbers(&cells)
    })
}

fn convergence_csv(f: &Findings) -> Table {
    let header = ["field", "nx", "ny", "theory_k", "theory_kprime", "enstrophy_rate", "kinetic_rate", "method"];
    f.resolution.iter().fold(Table::new(header), |t, e| {
        let num = |v: f64| format!("{v:e}");
        t.row([
            num(e.field),
            e.nx.to_string(),
            e.ny.to_string(),
            num(e.theory_k),
            num(e.theory_kprime),
            num(e.enstrophy),
            num(e.kinetic),
            e.method.name().to_string(),
        ])
    })
}

fn resistivity_csv(f: &Findings) -> Table {
    let s = &f.resistivity;
    let rows =
        s.flip.iter().map(|p| (p, "flip")).chain(s.ppm.iter().map(|p| (p, "ppm"))).chain(s.flip_exact.iter().map(|p| (p, "flip_exact")));
    rows.fold(Table::new(["eta", "method", "enstrophy_rate"]), |t, ((eta, g), m)| {
        t.row([format!("{eta:e}"), m.to_string(), format!("{g:e}")])
    })
}

/// Positions of the heavy-fluid particles of a frame.
fn particles_csv(frame: &Frame) -> Table {
    frame.heavy.iter().fold(Table::new(["x", "y"]), |t, p| t.numbers(p))
}
