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
    let (wave, rt) = (&s["findings"]["wave"], &s["findings"]["rt"]);
    // The lumped inverse's smoothing of the change of M: c_B near 1/4 (not the paper's 1/16),
    // the 2-term series far smaller.
    let d = &wave["double_interpolation"];
    let cb = num(&d["lumped_mean"]);
    assert!(cb > 0.15 && cb < 0.4, "c_B = {cb}");
    assert!(num(&d["series_mean"]) < 0.1 * cb);
    // The wave damping does not depend on the inverse ...
    let h = &wave["headline"];
    let r = &h["exact_over_lumped_range"];
    assert!(num(&r[0]) > 0.8 && num(&r[1]) < 1.25, "exact/lumped {r}");
    // ... nor, at a fixed step, on the flow speed (FLIP), while PPM's does.
    let f = &h["sweep_lumped"];
    assert!((num(&f[2]["value"]) / num(&f[0]["value"]) - 1.0).abs() < 0.2, "FLIP eta_num {f}");
    // PPM's eta_num at U = 2 is a measurement (above twice its error) more than ten times the
    // bound at rest, where nothing is remapped.
    let p = &h["sweep_ppm"];
    assert!(num(&p[1]["value"]) > 2.0 * num(&p[1]["se"]), "PPM eta_num {p}");
    assert!(num(&p[1]["value"]) > 10.0 * (num(&p[0]["value"]).abs() + 2.0 * num(&p[0]["se"])), "PPM eta_num {p}");
    // FLIP's damping-based grid Rm falls with C (Eq. 29 would have it rise), by more than twice
    // the slope's standard error.
    let slope = &h["slope_lumped_fine"];
    assert!(num(&slope["value"]) < -0.5 && num(&slope["value"]) + 2.0 * num(&slope["se"]) < 0.0, "slope {slope}");
    // Table I row 4: the lumped inverse grows, the exact one hardly.
    let row4 = &rt["row4"];
    assert!(num(&row4["lumped"]) > 0.1, "lumped {}", row4["lumped"]);
    assert!(num(&row4["exact"]) + 2.0 * num(&row4["exact_se"]) < 0.025, "exact {}", row4["exact"]);
    assert!(num(&row4["series"]) < num(&row4["lumped"]));
    // The paper's doubling procedure on the exact inverse's own rate: at least ten times the
    // lumped inverse's grid Rm at the same C (the target), and a bracketed value.
    let exact: Vec<&Value> =
        rt["grid_rm"].as_array().expect("rt grid Rm").iter().filter(|j| j["exact_grid_rm_double"].is_number()).collect();
    assert!(!exact.is_empty());
    for j in exact {
        assert_eq!(j["exact_grid_rm_double_is_lower_bound"], serde_json::json!(false), "{j}");
        assert!(num(&j["exact_over_lumped_grid_rm_double"]) >= 10.0, "exact / lumped doubling grid Rm {j}");
    }
    assert!(out.join("grid_rm_vs_c_n16.png").exists() && out.join("rt_grid_rm_vs_c.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}
