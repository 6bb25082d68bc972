//! The `rt` study (Sec. IV.B, Table I, Figs. 5-8), quick variant (30 x 15 and 60 x 30).
//!
//! Tolerances come from the discrete theory (`flipmhd_studies::theory`, computed here again
//! from the scene's defaults, independently of the study), the paper and conservation:
//! rows 1-2 of FLIP and PPM within 1% of their discrete theory on both meshes (the issue's
//! bound), the discrete theory itself 11% below the continuum at 30 x 15 and converging at
//! first order; FLIP's rows 3-4 at its discrete theory's rate, PPM's neither growing in
//! theory nor in the runs (a bound, not a rate); energy conserved to 1% of the
//! magnetic-energy change; the same 9 particles in every Lagrangean cell.

use flipmhd_studies::study::{execute, Context};
use flipmhd_studies::theory::{rt_discrete_rate, Equilibrium, RtConfig, Variant};
use serde_json::Value;

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The headline rate of a fit and whether it is at least twice its standard error.
fn rate(fit: &Value) -> (f64, bool) {
    let (v, se) = (num(&fit["enstrophy"]["value"]), num(&fit["enstrophy"]["se"]));
    (v, v.abs() >= 2.0 * se)
}

#[test]
fn rt_quick_table1_against_the_discrete_theory_and_energy() {
    let out = std::env::temp_dir().join(format!("flipmhd-paper-rt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let study = flipmhd_studies::studies::find("rt").expect("rt study registered");
    assert!(study.paper());
    let report = execute(study, &Context { quick: true, out: out.clone(), progress: false }).expect("rt study runs");
    let s = &report.summary["findings"];
    let table = s["table1"].as_array().expect("table1");
    let fields = [0.0, 0.1675, 0.6, 0.62];
    // The study's discrete theory is the model's, for each method on the run's own mesh (PPM
    // from the exact cell averages of the sharp interface, as it starts).
    for (r, &field) in fields.iter().enumerate() {
        for (m, v) in [("flip", Variant::Flip), ("ppm", Variant::Ppm)] {
            let cfg = RtConfig { ppm_start: Equilibrium::Exact, ..RtConfig::paper(30, 15, field) };
            let here = rt_discrete_rate(&cfg, v);
            let study = num(&table[r][m]["discrete"]);
            assert!((study - here).abs() < 1e-9, "row {r} {m}: study's discrete theory {study}, model {here}");
        }
    }
    // Rows 1-2 on 30 x 15 and 60 x 30: the perturbed mode's rate measured, and within 1% of
    // its discrete theory.
    for e in s["resolution"].as_array().expect("resolution") {
        let (g, ok) = rate(&e["fit"]);
        let d = num(&e["fit"]["discrete"]);
        assert!(ok, "{e}: not a measurement");
        assert!((g / d - 1.0).abs() < 0.01, "{} {} nx {}: run {g}, discrete theory {d}", e["method"], e["field"], e["nx"]);
    }
    // The discrete theory of row 1 at 30 x 15 is the 0.686 (FLIP) of issue 11, 11% below the
    // continuum 0.775; the runs' error against the continuum (k') halves with the mesh.
    let flip_d = num(&table[0]["flip"]["discrete"]);
    assert!((flip_d - 0.686).abs() < 1e-3 && (1.0 - flip_d / num(&table[0]["theory_k"]) - 0.114).abs() < 0.01, "FLIP row 1: {flip_d}");
    for r in 0..2 {
        let ratio = num(&s["error_ratio_30_to_60"][format!("flip_row{}", r + 1)]);
        assert!(ratio < 0.65, "row {r}: error ratio {ratio}");
    }
    // Rows 3-4: FLIP grows at its discrete theory's rate (the lumped inverse); PPM's discrete
    // theory is neutral, so its fit is reported as a bound, and the run reads on its window
    // what a perfect run of the neutral discretisation reads there (the beat of the
    // oscillations the start excites, not a growth).
    for r in 2..4 {
        let (g, ok) = rate(&table[r]["flip"]);
        let d = num(&table[r]["flip"]["discrete"]);
        assert!(ok && (g / d - 1.0).abs() < 0.01, "FLIP row {r}: run {g}, discrete theory {d}");
        assert!(num(&table[r]["ppm"]["discrete"]).abs() < 1e-4, "PPM row {r}: discrete theory grows");
        let ppm = &table[r]["ppm"];
        assert_eq!(ppm["not_growing"], Value::Bool(true), "PPM row {r}");
        let (g, perfect) = (rate(ppm).0, num(&ppm["perfect"]));
        // (PPM's linearised remap is that of a mollified jump; from the sharp start the model
        // follows the run to about 10% in rows 3-4.)
        assert!(g.abs() < 0.04 && (g - perfect).abs() < 0.005, "PPM row {r}: run {g}, perfect run {perfect}");
    }
    // The lumped inverse's spurious growth does not depend on dt (SPEC 4): FLIP's discrete
    // theory of row 3 changes by less than 1% over dt = 0.1 .. 0.0125 (Eq. 28's diffusivity
    // dx^2 / (16 dt) would change eightfold).
    let by_dt: Vec<f64> = s["resistivity"]["lumped_rate_by_dt"].as_array().expect("by dt").iter().map(|p| num(&p[1])).collect();
    let (lo, hi) = by_dt.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &g| (a.min(g), b.max(g)));
    assert!(by_dt.len() == 4 && hi / lo - 1.0 < 0.01, "FLIP row 3 against dt: {by_dt:?}");
    let factor = num(&s["row2_over_row4_flip"]);
    assert!(factor > 2.5, "row 2 / row 4 = {factor}");
    // table1.csv has the columns.
    let csv = std::fs::read_to_string(out.join("table1.csv")).expect("table1.csv");
    assert_eq!(csv.lines().next(), Some("field,theory,discrete_theory_flip,discrete_theory_ppm,flip,ppm,paper"));
    assert_eq!(csv.lines().count(), 5);
    // Energy: |E_tot - E_tot(0)| below 1% of the magnetic-energy change for 1 <= t <= 5
    // (earlier the magnetic-energy change is too small to divide by).
    let e = num(&s["energy"]["max_t1_5"][0]);
    assert!(e < 0.01, "FLIP energy error {e}");
    // Fig. 8: the same 9 particles in every cell of the Lagrangean mesh.
    assert_eq!(s["figures"]["lagrangean_ppc"], serde_json::json!([9, 9]));
    for f in [
        "table1_fits.csv",
        "table1_convergence.png",
        "table1_enstrophy.png",
        "fig05_particles_t0.png",
        "fig05_particles_t0.svg",
        "fig06_particles_kat4.67.png",
        "fig07_eulerian_mesh_kat2.8.png",
        "fig08_lagrangean_mesh_kat2.8.png",
        "energy_error.png",
        "energy_error.csv",
        "numerical_resistivity.png",
        "REPORT.md",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}
