//! The `diffusion` study, quick variant: what its measurements established and the report
//! relies on.

use flipmhd_studies::study::{execute, Context};
use serde_json::Value;

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn diffusion_quick_measures_grid_rm_and_the_double_interpolation() {
    let out = std::env::temp_dir().join(format!("flipmhd-diffusion-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let study = flipmhd_studies::studies::find("diffusion").expect("diffusion study registered");
    assert!(!study.paper());
    let s = execute(study, &Context { quick: true, out: out.clone(), progress: false }).expect("diffusion study runs").summary;
    // The lumped inverse's smoothing of the change of M: c_B near 1/4 (not the paper's 1/16),
    // the 2-term series far smaller.
    let cb = num(&s["double_interpolation_c_B"]["lumped_mean"]);
    assert!(cb > 0.15 && cb < 0.4, "c_B = {cb}");
    assert!(num(&s["double_interpolation_c_B"]["series_mean"]) < 0.1 * cb);
    // The wave damping does not depend on the inverse ...
    let r = s["exact_over_lumped_grid_rm_range"].as_array().expect("range");
    assert!(num(&r[0]) > 0.8 && num(&r[1]) < 1.25, "exact/lumped {r:?}");
    // ... nor, at a fixed step, on the flow speed (FLIP), while PPM's does.
    let f = s["eta_num_vs_flow_fixed_dt"]["lumped_finest_U0_U2_Umax"].as_array().expect("sweep");
    assert!((num(&f[2]) / num(&f[0]) - 1.0).abs() < 0.2, "FLIP eta_num {f:?}");
    let p = s["eta_num_vs_flow_fixed_dt"]["ppm_finest_U0_U2_Umax"].as_array().expect("sweep");
    assert!(num(&p[1]) > 10.0 * num(&p[0]), "PPM eta_num {p:?}");
    // FLIP's damping-based grid Rm falls with C (Eq. 29 would have it rise).
    assert!(num(&s["loglog_slope_grid_rm_vs_C"]["lumped_fine_U2"]) < -0.5);
    // Table I row 4: the lumped inverse grows, the exact one hardly.
    let row4 = &s["rt_row4"];
    assert!(num(&row4["lumped"]) > 0.1, "lumped {}", row4["lumped"]);
    assert!(num(&row4["exact"]) < 0.025, "exact {}", row4["exact"]);
    assert!(num(&row4["series"]) < num(&row4["lumped"]));
    // The paper's doubling procedure on the exact inverse's own rate: at least ten times the
    // lumped inverse's grid Rm at the same C (the target), and a bracketed value.
    for d in s["exact_doubling_grid_rm"].as_array().expect("exact doubling") {
        assert_eq!(d["lower_bound"], serde_json::json!(false), "{d}");
        assert!(num(&d["over_lumped"]) >= 10.0, "exact / lumped doubling grid Rm {d}");
    }
    assert!(!s["exact_doubling_grid_rm"].as_array().expect("exact doubling").is_empty());
    assert!(out.join("grid_rm_vs_c_n32.png").exists() && out.join("rt_grid_rm_vs_c.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}
