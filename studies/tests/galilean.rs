//! The `galilean` study, quick variant: the frame-velocity sweeps of the eddy and the field
//! loop, the particles-per-cell and mesh ladders of the frame difference.

use flipmhd_studies::study::{execute, Context};
use serde_json::Value;

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn rows(v: &Value) -> &Vec<Value> {
    v.as_array().unwrap_or_else(|| panic!("not an array: {v}"))
}

/// The field loop at the non-commensurate time, against the analytic loop energy.
fn field_loop(f: &Value) {
    let (flip, ppm) = (rows(&f["loop_flip"]), rows(&f["loop_ppm"]));
    for r in flip.iter().chain(ppm) {
        // The measurement time is at least a fifth of a cell from a whole number of cells.
        assert!(num(&r["ratio"]) == 0.0 || num(&r["off_cells"]) >= 0.2 - 1e-9, "commensurate {r}");
    }
    for r in flip {
        let (start, measure) = (num(&r["start"]), num(&r["measure"]));
        // The start's smoothing of the loop: at 32 x 16 the interpolated start keeps 0.819 of
        // the analytic energy (issue 11), the exact one more; a grid cannot hold more.
        assert!(start > 0.81 && start < 1.0 + 1e-3, "FLIP start {r}");
        // The particles carry the loop: at t_m, and over the last crossing, within 1% of the
        // start at every speed (a particle method's energy does not depend on the speed).
        assert!((measure / start - 1.0).abs() < 0.01, "FLIP at t_m {r}");
        for k in ["min", "max"] {
            assert!((num(&r["window"][k]) / start - 1.0).abs() < 0.01, "FLIP band {r}");
        }
    }
    // PPM at rest keeps its start; moving, the remap's diffusion takes energy (more at speed).
    assert!((num(&ppm[0]["measure"]) / num(&ppm[0]["start"]) - 1.0).abs() < 1e-4, "PPM at rest {}", ppm[0]);
    let last = &ppm[ppm.len() - 1];
    assert!(num(&last["measure"]) < 0.9 * num(&last["start"]), "PPM at the largest speed {last}");
    assert!(num(&last["measure"]) < num(&ppm[1]["measure"]));
}

/// The frame difference against particles per cell and the mesh.
fn ladders(f: &Value) {
    let l = &f["ladders"];
    // More particles, less frame difference: the exponent is negative by more than 2 se.
    let s = &l["ppc_slope"][0];
    assert!(num(&s["value"]) + 2.0 * num(&s["se"]) < 0.0, "ppc exponent {s}");
    // FLIP's frame difference is below PPM's on every mesh of the quick ladder.
    for (a, b) in rows(&l["mesh_flip"]).iter().zip(rows(&l["mesh_ppm"])) {
        assert_eq!(a["n"], b["n"]);
        assert!(num(&a["fd"][1]) < num(&b["fd"][1]), "FLIP {a} PPM {b}");
    }
}

/// The frame difference's history, its band, and the twins (two stationary runs, one perturbed).
fn diagnosis(f: &Value, claims: &[Value]) {
    let l = &f["ladders"];
    let t_end = num(&l["t_end"]);
    for r in rows(&l["ppc"]).iter().chain(rows(&l["mesh_ppm"])) {
        let h = rows(&r["fd_history"]);
        assert_eq!(h.len(), 4, "quick ladders sample four times: {r}");
        let t: Vec<f64> = h.iter().map(|p| num(&p[0])).collect();
        assert!(t.windows(2).all(|w| w[1] > w[0]) && (t[3] - t_end).abs() < 1e-9, "sample times {t:?}");
        // The history's last sample is the frame difference at t_end.
        assert_eq!(num(&h[3][2]), num(&r["fd"][1]));
        let b = &r["late_b"];
        assert!(num(&b["min"]) <= num(&b["mean"]) && num(&b["mean"]) <= num(&b["max"]), "band {b}");
    }
    let twins = rows(&l["twins"]);
    assert_eq!(twins.len(), 3, "FLIP jitter, FLIP step, PPM step");
    let flip9 = rows(&l["ppc"]).iter().find(|r| num(&r["ppc"]) == 9.0).expect("the 9 ppc rung");
    for t in twins {
        // No frame motion: a perturbation of 1e-6 spacings or a step 1e-3 longer leaves the
        // runs far closer than the frame change does at a quarter revolution.
        let d = num(&t["fd"][1]);
        assert!(d > 0.0 && d < 1e-3 && d < 0.1 * num(&flip9["fd"][1]), "twin {t}");
        // It grows (the eddy amplifies it).
        let g = &t["growth"];
        assert!(num(&g["value"]) - 2.0 * num(&g["se"]) > 0.0, "twin growth {g}");
    }
    // The particles-per-cell claim's verdict, recomputed from the exponents.
    let (s_end, s_first) = (&l["ppc_slope"][0], &l["ppc_slope_history"][0]["slope"]);
    let below = |s: &Value| num(&s["value"]) + 2.0 * num(&s["se"]) < 0.0;
    let expect = if below(s_end) {
        "yes"
    } else if below(s_first) {
        "partly"
    } else {
        "no"
    };
    let c = claims.iter().find(|c| c["statement"].as_str().unwrap().contains("particles per cell")).expect("ppc claim");
    assert_eq!(c["agree"].as_str().unwrap(), expect, "{c}");
}

#[test]
fn galilean_quick_sweep() {
    let out = std::env::temp_dir().join(format!("flipmhd-galilean-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let study = flipmhd_studies::studies::find("galilean").expect("galilean study registered");
    assert!(!study.paper());
    let s = execute(study, &Context { quick: true, out: out.clone(), progress: false }).expect("galilean study runs").summary;
    let f = &s["findings"];
    field_loop(f);
    ladders(f);
    diagnosis(f, rows(&s["claims"]));
    // The eddy: both stationary runs keep the pi symmetry to round-off; FLIP's peak heating
    // moves less with the frame than PPM's.
    let (fl, pp) = (&f["fixed"]["flip"], &f["fixed"]["ppm"]);
    assert!(num(&fl[0]["sym_end"][0]) < 1e-8);
    assert!(num(&pp[0]["sym_end"][0]) < 1e-8);
    assert!(num(&f["max_over_u"][0]["ohmic_peak_rel_diff"]) < num(&f["max_over_u"][1]["ohmic_peak_rel_diff"]));
    for file in [
        "eddy_sweep.png",
        "field_loop_sweep.png",
        "frame_difference_ppc.png",
        "frame_difference_mesh.png",
        "frame_difference_history.png",
        "field_loop_runs.csv",
        "ladders.csv",
    ] {
        assert!(out.join(file).is_file(), "missing {file}");
    }
    let _ = std::fs::remove_dir_all(&out);
}
