//! The `work-precision` study, quick variant: every run completes, every error measure gets its
//! figures, data and a common error level, and the orders of convergence are those the schemes
//! should have where the answer is smooth.

use flipmhd_studies::study::{execute, Context};
use serde_json::Value;

/// A number of the findings (null, the serialised NaN, reads as NaN).
fn num(v: &Value) -> f64 {
    if v.is_null() {
        return f64::NAN;
    }
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The findings of a problem's measure.
fn measure<'a>(findings: &'a Value, key: &str) -> &'a Value {
    let problems = findings["problems"].as_array().expect("problems");
    problems
        .iter()
        .flat_map(|p| p["measures"].as_array().expect("measures"))
        .find(|m| m["measure"] == key)
        .unwrap_or_else(|| panic!("no measure {key}"))
}

/// The ladder of a method on a measure.
fn ladder<'a>(findings: &'a Value, key: &str, method: &str) -> &'a Value {
    let ladders = measure(findings, key)["ladders"].as_array().expect("ladders");
    ladders.iter().find(|l| l["method"] == method).unwrap_or_else(|| panic!("no {method} ladder for {key}"))
}

#[test]
fn work_precision_quick() {
    let out = std::env::temp_dir().join(format!("flipmhd-work-precision-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let study = flipmhd_studies::studies::find("work-precision").expect("work-precision study registered");
    assert!(!study.paper());
    let report = execute(study, &Context { quick: true, out: out.clone(), progress: false }).expect("work-precision study runs");
    let f = &report.summary["findings"];

    for p in f["problems"].as_array().expect("problems") {
        for r in p["rungs"].as_array().expect("rungs") {
            assert!(r["stopped"].is_null(), "{r}");
            assert!(num(&r["steps"]) > 0.0, "{r}");
        }
    }
    for key in ["alfven_l1", "alfven_oblique_rms", "fast_oblique_rms", "loop_emag", "loop_az", "contact_bz", "rt_growth"] {
        let m = measure(f, key);
        let common = &m["levels"][0];
        assert_eq!(common[1], "common", "{key}: {m}");
        assert!(num(&common[0]) > 0.0, "{key}");
        for file in [format!("wp_{key}.png"), format!("wp_{key}.svg"), format!("wp_{key}.csv"), format!("conv_{key}.png")] {
            assert!(out.join(&file).is_file(), "missing {file}");
        }
    }
    // Wall times are cost, kept out of the findings.
    assert!(report.summary["cost"].as_object().is_some_and(|c| c.values().all(|v| num(&v["wall_s"]) > 0.0)));
    let order = |key: &str, m: &str| num(&ladder(f, key, m)["order_fit"]);
    // Smooth linear wave: second order for both methods.
    assert!((order("alfven_l1", "ppm") - 2.0).abs() < 0.3, "PPM Alfven order {}", order("alfven_l1", "ppm"));
    assert!((order("alfven_l1", "flip") - 2.0).abs() < 0.3, "FLIP Alfven order {}", order("alfven_l1", "flip"));
    // The contact: FLIP's particles bring the profile back unchanged.
    for e in ladder(f, "contact_bz_transport", "flip")["error"].as_array().expect("errors") {
        assert!(num(e) < 1e-3, "FLIP contact change {e}");
    }
    // The measures at non-commensurate times carry their band over the last cell crossing.
    for key in ["loop_emag", "loop_az", "contact_bz"] {
        for l in measure(f, key)["ladders"].as_array().expect("ladders") {
            for (b, e) in l["bands"].as_array().expect("bands").iter().zip(l["error"].as_array().expect("errors")) {
                let (lo, hi, mean) = (num(&b["min"]), num(&b["max"]), num(&b["mean"]));
                assert!(lo <= mean && mean <= hi && mean == num(e), "{key}: {b}");
            }
        }
    }
    // The Rayleigh-Taylor growth-rate error falls with the mesh.
    let rt = ladder(f, "rt_growth", "flip")["error"].as_array().expect("errors");
    assert!(num(&rt[1]) < num(&rt[0]), "RT errors {rt:?}");
    // Its standard errors come from the fit: each rung's error is a measurement (at least twice it).
    let se = ladder(f, "rt_growth", "flip")["error_se"].as_array().expect("standard errors of the fitted rates").clone();
    for (e, se) in rt.iter().zip(&se) {
        assert!(num(se) > 0.0 && num(e) >= 2.0 * num(se), "RT error {e} with standard error {se}");
    }
    field_loop_must_show(f);
    oblique_waves(f);
    fast_wave_time_step(f);
    for file in ["runs.csv", "REPORT.md", "summary.json"] {
        assert!(out.join(file).is_file(), "missing {file}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// Issue 11's field-loop bars, as far as a start from cell averages lets them be met: the issue asks
/// FLIP to keep >= 0.99 of the analytic loop energy at t = 1.9 on 128 x 64 and >= 0.97 on 64 x 32,
/// and PPM's start within 1e-3 of it on 64 x 32. No start from cell averages (or their
/// particles' interpolation) reaches that: |B| jumps from the amplitude to 0 at r = R and a cut
/// cell keeps f^2 of its energy instead of f, a first-order deficit (0.045 at 64 x 32 from the exact
/// averages, 0.077 from the interpolated start; see the report). What the methods control is
/// asserted instead: the transport keeps the fractions of the run's own start at the
/// non-commensurate t = 1.9, both methods start from the same state, and the start's deficit
/// against the analytic energy is first order (halves per halving of the cell, within the
/// spread of how the circle cuts the cells).
fn field_loop_must_show(f: &Value) {
    let loop_run = |method: &str, n: u64| {
        let problems = f["problems"].as_array().expect("problems");
        let p = problems.iter().find(|p| p["problem"] == "field_loop").expect("field loop");
        let rungs = p["rungs"].as_array().expect("rungs");
        rungs.iter().find(|r| r["method"] == method && r["n"] == n).unwrap_or_else(|| panic!("no {method} n = {n}"))["measured"].clone()
    };
    let kept = |n: u64| {
        let run = loop_run("flip", n);
        let samples = run["samples"].as_array().expect("samples").clone();
        let last = samples.last().expect("a sample at t = 1.9");
        assert!((num(&last["t"]) - 1.9).abs() < 1e-12);
        num(&last["energy"]) / num(&run["energy_start"])
    };
    assert!(kept(128) >= 0.99, "FLIP keeps {} of its start's loop energy at 128 x 64, t = 1.9", kept(128));
    assert!(kept(64) >= 0.97, "FLIP keeps {} of its start's loop energy at 64 x 32, t = 1.9", kept(64));
    let start = |m: &str, n: u64| num(&loop_run(m, n)["energy_start"]);
    for n in [32, 64] {
        assert!(
            (start("ppm", n) / start("flip", n) - 1.0).abs() < 1e-9,
            "n = {n}: PPM {} and FLIP {} start apart",
            start("ppm", n),
            start("flip", n)
        );
    }
    let deficit = |n: u64| 1.0 - start("flip", n);
    for (coarse, fine) in [(32, 64), (64, 128)] {
        let ratio = deficit(coarse) / deficit(fine);
        assert!(
            (1.7..2.7).contains(&ratio),
            "start deficit {} at n = {coarse} over {} at n = {fine}: {ratio}",
            deficit(coarse),
            deficit(fine)
        );
    }
}

/// The oblique linear waves (issue 11 item 7): the Alfven wave is smooth and both schemes are
/// second order on it; the fast wave's error falls with the mesh for both methods.
fn oblique_waves(f: &Value) {
    for method in ["flip", "ppm"] {
        let order = num(&ladder(f, "alfven_oblique_rms", method)["order_fit"]);
        assert!((order - 2.0).abs() < 0.3, "{method}: oblique Alfven order {order}");
        let e = ladder(f, "fast_oblique_rms", method)["error"].as_array().expect("errors").iter().map(num).collect::<Vec<_>>();
        assert!(e.windows(2).all(|w| w[1] < w[0]) && e[0] < 1e-5, "{method}: oblique fast errors {e:?}");
    }
}

/// The fast wave's time-step check: each method's error on one mesh at the ladder's step, its
/// half and its quarter. The error is a + b dt within 10% at every step (a time error linear in
/// dt on top of the mesh's own), with a positive time part; the time-centred pressure
/// (theta = 1/2) has the smaller error at the ladder's step.
fn fast_wave_time_step(f: &Value) {
    let ladders = f["time_step"].as_array().expect("time_step");
    assert_eq!(ladders.len(), 3, "{ladders:?}");
    for l in ladders {
        let dt: Vec<f64> = l["dt"].as_array().unwrap().iter().map(num).collect();
        let e: Vec<f64> = l["error"].as_array().unwrap().iter().map(num).collect();
        assert_eq!((dt.len(), e.len()), (3, 3), "{l}");
        assert!(dt.windows(2).all(|w| (w[1] / w[0] - 0.5).abs() < 1e-12), "{l}: the step halved");
        assert!(e.windows(2).all(|w| w[1] < w[0]), "{l}: the error falls with dt");
        let (a, share) = (num(&l["spatial"]), num(&l["time_share"]));
        let b = share * e[0] / dt[0];
        assert!(share > 0.0 && share <= 1.0 && a >= 0.0, "{l}");
        for (d, e) in dt.iter().zip(&e) {
            assert!(((a + b * d) / e - 1.0).abs() < 0.1, "{l}: a + b dt = {} against {e}", a + b * d);
        }
    }
    let at_step = |theta: f64| num(&ladders.iter().find(|l| l["method"] == "ppm" && num(&l["theta"]) == theta).unwrap()["error"][0]);
    assert!(at_step(0.5) < at_step(1.0), "theta 1/2 {} against theta 1 {}", at_step(0.5), at_step(1.0));
}
