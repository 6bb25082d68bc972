//! The confined eddy (Sec. IV.C, Figs. 9-19; Sec. V) on the quick variant of the `eddy` study:
//! the paper's 50 x 50 mesh and full revolution for the four runs of the figures, shorter
//! ladders. Run in release mode: `cargo test --release -p flipmhd-studies --test paper_eddy`.

use flipmhd_studies::studies::eddy::yardstick::{needed_mesh, reference, richardson, Estimate, Verdict, SAFETY};
use flipmhd_studies::study::{execute, Context};
use serde_json::Value;
use std::path::PathBuf;
use std::sync::OnceLock;

/// The quick study, run once for all tests: its directory and summary.json.
fn study() -> &'static (PathBuf, Value) {
    static RESULT: OnceLock<(PathBuf, Value)> = OnceLock::new();
    RESULT.get_or_init(|| {
        let study = flipmhd_studies::studies::find("eddy").expect("the eddy study is registered");
        assert!(study.paper(), "eddy is one of the paper's studies");
        let out = std::env::temp_dir().join(format!("flipmhd-paper-eddy-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let ctx = Context { quick: true, out: out.clone(), progress: false };
        execute(study, &ctx).expect("the eddy study runs");
        let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json written");
        let summary: Value = serde_json::from_str(&text).expect("summary.json parses");
        // The findings, with the claims and the cases' cost beside them.
        let mut findings = summary["findings"].clone();
        findings["claims"] = summary["claims"].clone();
        findings["cost"] = summary["cost"].clone();
        (out, findings)
    })
}

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut cur = v;
    for key in path {
        cur = &cur[*key];
    }
    cur.as_f64().unwrap_or_else(|| panic!("summary.json: {} is not a number: {cur}", path.join(".")))
}

#[test]
fn flip_peak_heating_is_frame_independent_and_ppms_is_not() {
    let (_, s) = study();
    let flip = num(s, &["frames", "flip", "ohmic_peak_relative_difference"]);
    let ppm = num(s, &["frames", "ppm", "ohmic_peak_relative_difference"]);
    // The paper: no significant difference with FLIP (Figs. 14-15); PLUTO's peak drops 40-50% (Figs. 18-19).
    assert!(flip.abs() < 0.10, "FLIP's peak heating moving vs stationary differs by {:.1}%", 100.0 * flip);
    assert!(flip.abs() < ppm.abs(), "FLIP's frame difference in peak heating {flip:.3} is not below PPM's {ppm:.3}");
    // PPM loses heating in the moving frame (less than the paper's 40-50%; see the report).
    assert!(ppm < -0.10, "PPM's peak heating moving vs stationary: {:.1}%", 100.0 * ppm);
    // And PPM heats less than FLIP (the paper: about 10% of FLIP's; here about half).
    for frame in ["stationary", "moving"] {
        let r = num(s, &["ppm_over_flip_peak", frame]);
        assert!(r < 0.8, "PPM / FLIP peak heating, {frame}: {r:.2}");
    }
}

#[test]
fn ppms_frame_difference_exceeds_flips() {
    let (_, s) = study();
    for field in ["vorticity", "b", "delta_az"] {
        let key = format!("frame_difference_{field}");
        let flip = num(s, &["frames", "flip", &key]);
        let ppm = num(s, &["frames", "ppm", &key]);
        assert!(flip.is_finite() && flip > 0.0, "FLIP {key} = {flip}");
        assert!(ppm > flip, "{key} at one revolution: PPM {ppm:.3} does not exceed FLIP {flip:.3}");
    }
    // The field lines at half a revolution too.
    let flip = num(s, &["frames", "flip", "frame_difference_delta_az_half"]);
    let ppm = num(s, &["frames", "ppm", "frame_difference_delta_az_half"]);
    assert!(ppm > flip, "field-line frame difference at T/2: PPM {ppm:.3}, FLIP {flip:.3}");
}

#[test]
fn ppm_loses_more_of_the_symmetry_in_the_moving_frame() {
    let (_, s) = study();
    for field in ["vorticity", "b"] {
        let key = format!("symmetry_error_{field}");
        // Both stationary runs keep the pi-rotation symmetry to round-off.
        for run in ["flip_stationary", "ppm_stationary"] {
            let e = num(s, &["runs", run, &key]);
            assert!(e < 1e-8, "{run} {key} = {e:e}");
        }
        let flip = num(s, &["runs", "flip_moving", &key]);
        let ppm = num(s, &["runs", "ppm_moving", &key]);
        assert!(ppm > flip, "moving frame {key}: PPM {ppm:.3} does not exceed FLIP {flip:.3}");
    }
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect()
}

#[test]
fn the_references_come_from_the_ladders_finest_rungs() {
    let (_, s) = study();
    let refs = s["resolution"]["references"].as_array().expect("references");
    assert_eq!(refs.len(), 4, "total heat, gain, peak, peak time");
    for r in refs {
        let estimates = r["estimates"].as_array().expect("estimates");
        assert_eq!(estimates.len(), 4, "two methods, two frames");
        for e in estimates {
            let (ns, values) = (f64s(&e["ns"]), f64s(&e["values"]));
            assert!(ns.len() >= 3 && ns.windows(2).all(|w| w[1] > w[0]), "rungs {ns:?}");
            // Each estimate is the Richardson estimate of its own rungs, recomputed here.
            let ns: Vec<usize> = ns.iter().map(|&n| n as usize).collect();
            let again = richardson(&ns, &values);
            let stored = &e["richardson"];
            assert_eq!(stored["verdict"].as_str().unwrap() == "converged", again.converged(), "{e}");
            assert!((stored["value"].as_f64().unwrap() - again.value).abs() <= 1e-12 * again.value.abs(), "{e}");
        }
        let value = r["value"].as_f64().expect("reference value");
        let source = estimates.iter().find(|e| e["ladder"] == r["source"]).expect("the source is one of the ladders");
        assert_eq!(source["richardson"]["value"].as_f64(), Some(value));
        if r["converged"].as_bool() == Some(true) {
            let p = r["order"].as_f64().unwrap();
            assert!((0.5..=4.0).contains(&p), "order {p}");
            let finest = source["richardson"]["finest"].as_f64().unwrap();
            assert!((r["uncertainty"].as_f64().unwrap() - SAFETY * (value - finest).abs()).abs() < 1e-12 * value.abs());
        }
    }
}

#[test]
fn grid_points_are_counted_against_the_reference_and_the_claim_follows() {
    let (_, s) = study();
    let n = num(s, &["mesh"]);
    let refs = s["resolution"]["references"].as_array().unwrap();
    let mut sound = true;
    let mut ratios = Vec::new();
    for frame in ["stationary", "moving"] {
        let lad = &s["resolution"][frame];
        let (flip, ppm) = (lad["flip"].as_array().unwrap(), lad["ppm"].as_array().unwrap());
        assert_eq!(num(&flip[0], &["n"]), n, "FLIP's ladder starts on the paper's mesh");
        // The count: the largest needed mesh over the quantities that count (reference
        // converged, FLIP's distance beyond its uncertainty); none counting: no count.
        let mut needed: f64 = 0.0;
        let mut counting = 0;
        for a in lad["accuracy"].as_array().unwrap() {
            let q = a["quantity"].as_str().unwrap();
            let r = refs.iter().find(|r| r["quantity"] == q).expect("a reference per quantity");
            let reference = num(r, &["value"]);
            // FLIP's distance is from the reference, not from itself (it would be 0).
            let d = (num(&flip[0], &[q]) - reference).abs();
            assert!((num(a, &["flip_distance"]) - d).abs() <= 1e-12 * d, "{frame} {q}");
            assert!(d > 0.0);
            let dp: Vec<f64> = ppm.iter().map(|p| (num(p, &[q]) - reference).abs()).collect();
            let ns: Vec<f64> = ppm.iter().map(|p| num(p, &["n"])).collect();
            match a["needed_mesh"].as_f64() {
                // The mesh lies between the last rung farther than FLIP and the first as close.
                Some(m) => {
                    let k = dp.iter().position(|&x| x <= d).expect("a rung as close as FLIP");
                    assert!(m <= ns[k] + 1e-9 && (k == 0 || m > ns[k - 1]), "{frame} {q}: {m} vs {ns:?} {dp:?} {d}");
                }
                None => assert!(dp.iter().all(|&x| x > d), "{frame} {q}: PPM reaches FLIP's distance {d} on the ladder {dp:?}"),
            }
            assert_eq!(a["flip_distance_resolved"].as_bool().unwrap(), d > num(r, &["uncertainty"]));
            if a["reference_converged"].as_bool().unwrap() && a["flip_distance_resolved"].as_bool().unwrap() {
                counting += 1;
                needed = needed.max(a["needed_mesh"].as_f64().unwrap_or(f64::INFINITY));
            }
        }
        sound &= counting > 0;
        let stored = lad["needed_grid_point_ratio"].as_f64().unwrap_or(f64::INFINITY);
        let ratio = if counting > 0 { (needed / n).powi(2) } else { f64::INFINITY };
        assert!((stored - ratio).abs() <= 1e-9 * ratio || stored == ratio, "{frame}: {stored} vs {ratio}");
        ratios.push(ratio);
    }
    // The claim's verdict, recomputed from the counts and the yardstick's soundness.
    let (lo, hi) = (ratios[0].min(ratios[1]), ratios[0].max(ratios[1]));
    let expect = match (sound, lo > 2.0, hi > 2.0) {
        (true, true, _) => "yes",
        (true, false, true) | (false, true, _) => "partly",
        _ => "no",
    };
    let claim = s["claims"].as_array().unwrap().iter().find(|c| c["statement"].as_str().unwrap().contains("grid points")).unwrap();
    assert_eq!(claim["agree"].as_str().unwrap().to_lowercase(), expect, "{claim}");
}

#[test]
fn figures_data_and_claims_are_written() {
    let (dir, s) = study();
    let figures = [
        "fig09_field_lines_half",
        "fig10_field_lines",
        "fig11_particles",
        "fig12_vorticity",
        "fig13_streamlines",
        "fig14_heating_stationary",
        "fig15_heating_moving",
        "fig16_ppm_field_lines",
        "fig17_ppm_vorticity",
        "fig18_19_ppm_heating",
        "frame_difference",
        "symmetry_error",
        "resolution_totals",
        "resolution_error",
        "resolution_heating_stationary",
        "resolution_heating_moving",
    ];
    for f in figures {
        for ext in ["png", "svg", "csv"] {
            let p = dir.join(format!("{f}.{ext}"));
            assert!(p.is_file() && std::fs::metadata(&p).unwrap().len() > 100, "missing or empty {}", p.display());
        }
    }
    for table in ["mesh_sensitivity", "frame_difference", "symmetry_error", "resolution_ladder", "references"] {
        assert!(dir.join(format!("{table}.csv")).is_file(), "missing {table}.csv");
    }
    let report = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    assert!(report.contains("fig10_field_lines.png") && report.contains("| Paper's statement |"));
    let claims = s["claims"].as_array().expect("claims");
    assert_eq!(claims.len(), 7);
    for c in claims {
        for k in ["statement", "paper", "flip", "ppm", "agree", "note"] {
            assert!(c[k].as_str().is_some_and(|v| !v.is_empty()), "claim without {k}: {c}");
        }
    }
    // Costs and run counts.
    assert!(s["cost"].as_object().is_some_and(|c| !c.is_empty() && c.values().all(|v| v["wall_s"].as_f64().is_some_and(|w| w > 0.0))));
    for run in ["flip_stationary", "flip_moving", "ppm_stationary", "ppm_moving"] {
        assert!(num(s, &["runs", run, "steps"]) > 50.0);
        assert!((num(s, &["runs", run, "t_end"]) - 12.5).abs() < 1e-9, "{run} did not finish the revolution");
    }
    assert!(num(s, &["particles_inside_eddy"]) > 1000.0);
}

// The yardstick on synthetic ladders (no runs).

const LADDER: [usize; 5] = [50, 71, 100, 141, 200];

fn synthetic(q: f64, c: f64, p: f64) -> Vec<f64> {
    LADDER.iter().map(|&n| q + c * (n as f64).powf(-p)).collect()
}

#[test]
fn richardson_recovers_a_known_order_and_limit_on_unequal_ratios() {
    for (p, c) in [(1.0, 2.0), (1.5, -3.0), (2.0, 40.0), (3.0, 1e3)] {
        let r = richardson(&LADDER, &synthetic(5e-4, c, p));
        assert_eq!(r.verdict, Verdict::Converged, "p = {p}");
        assert!((r.order.unwrap() - p).abs() < 1e-9, "p = {p}: {:?}", r.order);
        assert!((r.order_coarser.unwrap() - p).abs() < 1e-9);
        assert!((r.value - 5e-4).abs() < 1e-12 * (1.0 + c.abs()), "p = {p}: {}", r.value);
        // The uncertainty covers the distance of the finest rung from the limit.
        assert!(r.uncertainty >= (r.finest - 5e-4).abs());
    }
}

#[test]
fn ladders_that_do_not_converge_say_so() {
    // Oscillating: the last two changes have opposite signs.
    let r = richardson(&LADDER, &[1.0, 1.2, 1.1, 1.3, 1.2]);
    assert_eq!(r.verdict, Verdict::NotMonotone);
    assert_eq!((r.value, r.uncertainty), (1.2, (1.2_f64 - 1.3).abs()));
    // Growing changes (an order <= 0).
    assert_eq!(richardson(&LADDER, &[1.0, 1.1, 1.2, 1.4, 1.8]).verdict, Verdict::NotContracting);
    // Monotone and contracting, but far too fast to be an order of these schemes.
    let r = richardson(&LADDER, &synthetic(1.0, 1e6, 7.0));
    assert_eq!(r.verdict, Verdict::OrderOutOfRange);
    assert!((r.order.unwrap() - 7.0).abs() < 1e-3);
    assert_eq!(richardson(&LADDER[..2], &[1.0, 2.0]).verdict, Verdict::TooFewRungs);
    // A stopped rung (NaN) is left out: three finite rungs remain.
    let mut v = synthetic(2.0, 1.0, 2.0);
    v[4] = f64::NAN;
    let r = richardson(&LADDER, &v);
    assert!(r.converged() && (r.value - 2.0).abs() < 1e-12);
}

fn estimate(name: &str, values: Vec<f64>) -> Estimate {
    Estimate { ladder: name.into(), ns: LADDER.to_vec(), richardson: richardson(&LADDER, &values), values }
}

#[test]
fn the_reference_is_the_tightest_converged_estimate_or_flagged() {
    let slow = estimate("slow", synthetic(1.0, -30.0, 1.0));
    let fast = estimate("fast", synthetic(1.001, 200.0, 2.0));
    let wild = estimate("wild", vec![0.2, 0.9, 0.5, 1.4, 0.8]);
    let r = reference("q", vec![slow.clone(), wild.clone(), fast.clone()]);
    assert!(r.converged && r.source == "fast" && (r.value - 1.001).abs() < 1e-9, "{r:?}");
    assert!((r.spread.unwrap() - 0.001).abs() < 1e-9);
    // No converged ladder: the finest rung of the calmest one, not converged.
    let calm = estimate("calm", vec![0.5, 0.8, 0.7, 0.95, 0.9]);
    let r = reference("q", vec![wild, calm]);
    assert!(!r.converged && r.source == "calm" && r.value == 0.9 && (r.uncertainty - 0.05).abs() < 1e-12, "{r:?}");
}

#[test]
fn grid_points_needed_are_measured_against_the_reference() {
    // Distances from the reference 1: 20 / N (first order), 0.4 on 50 x 50, 0.2 on 100 x 100.
    let values: Vec<f64> = LADDER.iter().map(|&n| 1.0 - 20.0 / n as f64).collect();
    // A target met exactly on a rung, one between rungs, one on the coarsest, one beyond.
    assert!((needed_mesh(&LADDER, &values, 1.0, 0.2).unwrap() - 100.0).abs() < 1e-9);
    let n = needed_mesh(&LADDER, &values, 1.0, 0.15).unwrap();
    assert!((n - 20.0 / 0.15).abs() < 0.5, "{n}");
    assert_eq!(needed_mesh(&LADDER, &values, 1.0, 0.5), Some(50.0));
    assert_eq!(needed_mesh(&LADDER, &values, 1.0, 0.01), None);
    // Against a different yardstick the answer changes: measured against the 100 x 100 rung
    // (0.8) the coarsest rungs look closer than they are.
    assert!(needed_mesh(&LADDER, &values, 0.8, 0.15).unwrap() < 90.0);
}
