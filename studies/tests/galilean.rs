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
        "field_loop_runs.csv",
        "ladders.csv",
    ] {
        assert!(out.join(file).is_file(), "missing {file}");
    }
    let _ = std::fs::remove_dir_all(&out);
}
