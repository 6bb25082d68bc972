//! The confined eddy (Sec. IV.C, Figs. 9-19; Sec. V) on the quick variant of the `eddy` study:
//! the paper's 50 x 50 mesh and full revolution for the four runs of the figures, shorter
//! ladders. Run in release mode: `cargo test --release -p flipmhd-studies --test paper_eddy`.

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

#[test]
fn ppm_needs_more_than_twice_the_grid_points() {
    let (_, s) = study();
    let n = num(s, &["mesh"]);
    for frame in ["stationary", "moving"] {
        let r = &s["resolution"][frame];
        // Matched on a finer mesh than sqrt(2) n, or not at all on the ladder.
        if let Some(m) = r["match_integral"].as_f64() {
            assert!((m / n).powi(2) > 2.0, "{frame}: PPM matches FLIP's heat and field energy already on {m} x {m}");
        }
        let ppm = r["ppm"].as_array().expect("ladder");
        assert!(ppm.len() >= 3, "{frame}: ladder of {} meshes", ppm.len());
        // On FLIP's own mesh PPM deposits clearly less heat.
        let q = ppm[0]["ohmic_total_over_flip"].as_f64().unwrap();
        assert!(q < 0.9, "{frame}: PPM's total heat on FLIP's mesh is {q:.2} of FLIP's");
        // The total heat grows with the mesh.
        let qs: Vec<f64> = ppm.iter().map(|p| p["ohmic_total_over_flip"].as_f64().unwrap()).collect();
        assert!(qs.windows(2).all(|w| w[1] > w[0]), "{frame}: total heat along the ladder {qs:?}");
    }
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
        "resolution_heating_stationary",
        "resolution_heating_moving",
    ];
    for f in figures {
        for ext in ["png", "svg", "csv"] {
            let p = dir.join(format!("{f}.{ext}"));
            assert!(p.is_file() && std::fs::metadata(&p).unwrap().len() > 100, "missing or empty {}", p.display());
        }
    }
    for table in ["mesh_sensitivity", "frame_difference", "symmetry_error", "resolution_ladder"] {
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
