//! The discrete theory of Table I against runs of the code at 30 x 15 (the rt scene through
//! the command line, as a user runs it): the linear replay of the run's own start follows the
//! run's enstrophy step by step, and the fitted growth rates of rows 1-4 match the fastest
//! mode of the linearised step.

use flipmhd_studies::theory::measure::{fit_rate, linear_end, mode_enstrophy};
use flipmhd_studies::theory::upwind::UpwindReplay;
use flipmhd_studies::theory::{rt_discrete_rate, Equilibrium, RtConfig, RtModel, State, Variant};
use std::path::PathBuf;

/// A run of the rt scene: its resolved scene, the (t, enstrophy) history and the enstrophy of
/// mode 1 across y at each snapshot (t, E_1).
struct Run {
    scene: toml::Table,
    history: Vec<(f64, f64)>,
    mode1: Vec<(f64, f64)>,
}

/// Run the rt scene at 30 x 15 and return the resolved scene and the (t, enstrophy) history.
fn run(name: &str, method: &str, field: f64, amplitude: f64, t_end: f64) -> (toml::Table, Vec<(f64, f64)>) {
    let r = run_with(name, method, field, &[&format!("scene.params.amplitude={amplitude:e}")], t_end, &[]);
    (r.scene, r.history)
}

/// The same with any settings, and snapshots (for the mode-1 enstrophy) at `snapshots`.
fn run_with(name: &str, method: &str, field: f64, sets: &[&str], t_end: f64, snapshots: &[f64]) -> Run {
    let out = std::env::temp_dir().join(format!("flipmhd-theory-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/rt.toml");
    let times: Vec<String> = snapshots.iter().map(|t| format!("{t:?}")).collect();
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_flipmhd"))
        .arg("run")
        .arg(&scene)
        .args(["--method", method, "--out"])
        .arg(&out)
        .args(["--set", &format!("scene.params.field={field:?}")])
        .args(sets.iter().flat_map(|s| ["--set", s]))
        .args(["--set", &format!("scene.t_end={t_end:?}"), "--set", &format!("output.snapshots=[{}]", times.join(","))])
        .args(["--set", "output.figures=false"])
        .output()
        .expect("flipmhd runs");
    assert!(status.status.success(), "{name}: {}", String::from_utf8_lossy(&status.stderr));
    let resolved: toml::Table = std::fs::read_to_string(out.join("scene.toml")).expect("scene.toml").parse().expect("toml");
    let mut reader = csv::Reader::from_path(out.join("history.csv")).expect("history.csv");
    let header = reader.headers().expect("header").clone();
    let col = |n: &str| header.iter().position(|c| c == n).expect("column");
    let (it, ie) = (col("t"), col("enstrophy"));
    let history = reader
        .records()
        .map(|r| {
            let r = r.expect("row");
            (r[it].parse().expect("t"), r[ie].parse().expect("enstrophy"))
        })
        .collect();
    let mode1 = mode1_history(&out, &resolved);
    let _ = std::fs::remove_dir_all(&out);
    Run { scene: resolved, history, mode1 }
}

/// (t, mode-1 enstrophy) of each snapshot of a run directory (from `vorticity.npy`).
fn mode1_history(out: &std::path::Path, scene: &toml::Table) -> Vec<(f64, f64)> {
    let Ok(dirs) = std::fs::read_dir(out.join("snapshots")) else { return Vec::new() };
    let cfg = RtConfig::from_scene(scene, Equilibrium::Exact).expect("rt scene");
    let volume = (cfg.extent[0][1] - cfg.extent[0][0]) / cfg.nx as f64 * (cfg.extent[1][1] - cfg.extent[1][0]) / cfg.ny as f64;
    let mut names: Vec<String> = dirs.map(|e| e.expect("entry").file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
        .iter()
        .map(|n| {
            let t: f64 = n.split("_t").nth(1).expect("snapshot time").parse().expect("t");
            let bytes = std::fs::read(out.join("snapshots").join(n).join("vorticity.npy")).expect("vorticity.npy");
            let w: Vec<f64> = npyz::NpyFile::new(&bytes[..]).expect("npy").into_vec().expect("f64");
            (t, mode_enstrophy(&w, cfg.nx, cfg.ny, volume, 1))
        })
        .collect()
}

fn variant(method: &str) -> Variant {
    if method == "flip" {
        Variant::Flip
    } else {
        Variant::Ppm
    }
}

/// Largest relative difference of two histories sampled at the same steps, from `after` on.
fn worst_difference(a: &[(f64, f64)], b: &[(f64, f64)], after: f64) -> f64 {
    a.iter().zip(b).filter(|(p, _)| p.0 >= after).map(|(p, q)| (p.1 / q.1 - 1.0).abs()).fold(0.0, f64::max)
}

/// Modes across y of PPM's y-resolved replay (all of them on 15 rows).
const HARMONICS: usize = 7;

/// A perfect run of the discretisation from `start`: (t, total enstrophy, mode-1 enstrophy),
/// PPM's with the upwind interface fluxes resolved in y.
fn perfect_run(cfg: &RtConfig, method: &str, start: &State, steps: usize) -> Vec<(f64, f64, f64)> {
    match variant(method) {
        Variant::Ppm => UpwindReplay::new(cfg, HARMONICS).replay(start, steps),
        Variant::Flip => RtModel::new(cfg, Variant::Flip).replay(start, steps).iter().map(|p| (p.0, p.1, p.1)).collect(),
    }
}

#[test]
fn linear_runs_follow_the_model_step_by_step() {
    // The enstrophy of the run and of the linear model from the same start, step by step: the
    // start-up transient (the non-solenoidal start velocity and the pressure error it leaves)
    // included. PPM starts from the exact cell averages (the sharp interface on a face, the
    // dual-cell mean velocity); its interface fluxes are upwind where the limiter leaves the
    // jump, so it needs the y-resolved replay: the harmonics the jump seeds are a first-order,
    // amplitude-independent effect (at field 0 35% of the enstrophy by t = 10; the mode alone
    // is 35% off there). FLIP has no such term. PPM at field 0 stops at t = 10: to t = 12 the
    // run at amplitude 1e-6 leaves the replay by 2.6e-3, second order in the amplitude (at
    // 1e-8 it stays within 2e-4 to t = 14).
    for (method, field, t_end) in [("flip", 0.0, 2.0), ("flip", 0.6, 2.0), ("ppm", 0.6, 2.0), ("ppm", 0.0, 10.0)] {
        let (scene, h) = run(&format!("steps-{method}-{field}"), method, field, 1e-6, t_end);
        let cfg = RtConfig::from_scene(&scene, Equilibrium::Exact).expect("rt scene");
        let model = RtModel::new(&cfg, variant(method));
        let start = model.velocity_start(&cfg, 1e-6);
        let steps = h.len() - 1;
        let replay: Vec<(f64, f64)> = perfect_run(&cfg, method, &start, steps).iter().map(|p| (p.0, p.1)).collect();
        assert!((h[steps].0 - replay[steps].0).abs() < 1e-9, "{method}: the run took other steps than dt = {}", cfg.dt);
        let worst = worst_difference(&h, &replay, cfg.dt);
        assert!(worst < 2e-3, "{method} field {field}: enstrophy differs from the model by {worst:.2e}");
    }
}

#[test]
fn table1_rates_at_30x15_match_the_discrete_theory() {
    // Rows 1-2: fitted from t0 (where a perfect run's fit of the mode is within 0.1% of its
    // rate, by the replay) to the end of the linear phase (sqrt(E) = 0.05).
    // - FLIP: the total enstrophy within 0.5% of the discrete theory (the issue asks 1%).
    // - PPM: its total enstrophy within 0.5% of a perfect run's reading of the same window
    //   (the y-resolved replay), and its mode-1 enstrophy (snapshots' vorticity) within 0.5%
    //   of the discrete theory in row 2. In row 1 the harmonics the sharp interface seeds grow
    //   faster than the mode (0.82 against 0.68): the total reads 0.711 (+4.6%) and even the
    //   mode's share reads 0.6835, +0.51%, since the harmonics feed back into it through the
    //   upwind fluxes (the replay's mode-1 share: 0.6839); asserted within 1%, the issue's
    //   tolerance, with the replay's share within 0.5%.
    // The study's window [4, 8] reads the total low by the start-up transient (high in PPM's
    // row 1, by the harmonics), and the replay says by how much: run and replay agree on it
    // within 0.05%.
    let snapshots: Vec<f64> = (1..=56).map(|n| 0.25 * n as f64).collect();
    for method in ["flip", "ppm"] {
        for field in [0.0, 0.1675] {
            let shots = if method == "ppm" { &snapshots[..] } else { &[] };
            let r = run_with(&format!("rate-{method}-{field}"), method, field, &["scene.params.amplitude=1e-6"], 14.0, shots);
            let (scene, h) = (&r.scene, &r.history);
            let cfg = RtConfig::from_scene(scene, Equilibrium::Exact).expect("rt scene");
            let model = RtModel::new(&cfg, variant(method));
            let theory = rt_discrete_rate(&cfg, variant(method));
            let start = model.velocity_start(&cfg, 1e-6);
            let t1 = linear_end(h, 1.0, 0.05);
            let t0 = model.settled_start(&start, t1, 2.0, 1e-3).expect("a settled window");
            let perfect = perfect_run(&cfg, method, &start, h.len() - 1);
            let total: Vec<(f64, f64)> = perfect.iter().map(|p| (p.0, p.1)).collect();
            let mode1: Vec<(f64, f64)> = perfect.iter().map(|p| (p.0, p.2)).collect();
            let fit = fit_rate(h, t0, t1);
            let reading = fit_rate(&total, t0, t1).rate;
            assert!(
                (fit.rate / reading - 1.0).abs() < 5e-3,
                "{method} field {field}: run {} on [{t0}, {t1}], perfect run {reading}",
                fit.rate
            );
            match method {
                "flip" => {
                    assert!((fit.rate / theory - 1.0).abs() < 5e-3, "FLIP field {field}: run {} on [{t0}, {t1}], theory {theory}", fit.rate)
                }
                _ => {
                    let run1 = fit_rate(&r.mode1, t0, t1).rate;
                    let perfect1 = fit_rate(&mode1, t0, t1).rate;
                    let tol = if field == 0.0 { 1e-2 } else { 5e-3 };
                    assert!((run1 / theory - 1.0).abs() < tol, "PPM field {field}: mode 1 {run1} on [{t0}, {t1}], theory {theory}");
                    assert!((run1 / perfect1 - 1.0).abs() < 5e-3, "PPM field {field}: mode 1 {run1}, perfect run's {perfect1}");
                }
            }
            let (study, perfect) = (fit_rate(h, 4.0, 8.0).rate, fit_rate(&total, 4.0, 8.0).rate);
            assert!((study / perfect - 1.0).abs() < 5e-4, "{method} field {field}: [4, 8] reads {study}, a perfect run {perfect}");
            let bias = perfect / theory - 1.0;
            if method == "ppm" && field == 0.0 {
                assert!(bias > 1e-2, "PPM row 1: [4, 8] is biased high by the harmonics ({perfect} against {theory})");
            } else {
                assert!(bias < -2e-3, "{method} field {field}: [4, 8] is biased low ({perfect} against {theory})");
            }
        }
    }
}

#[test]
fn marginal_rows_at_30x15() {
    // Rows 3-4 ((kA)^2/kg = 0.60, 0.62): FLIP's lumped inverse leaves them unstable in the
    // discrete theory and the runs grow at its rate; PPM's discrete theory is stable and its
    // runs do not grow.
    for field in [0.6, 0.62] {
        let (scene, h) = run(&format!("marginal-flip-{field}"), "flip", field, 1e-8, 40.0);
        let cfg = RtConfig::from_scene(&scene, Equilibrium::Exact).expect("rt scene");
        let theory = rt_discrete_rate(&cfg, Variant::Flip);
        let fit = fit_rate(&h, 20.0, 40.0);
        assert!(theory > 0.2 && (fit.rate / theory - 1.0).abs() < 5e-3, "FLIP field {field}: run {}, theory {theory}", fit.rate);
        let (scene, h) = run(&format!("marginal-ppm-{field}"), "ppm", field, 1e-8, 40.0);
        let cfg = RtConfig::from_scene(&scene, Equilibrium::Exact).expect("rt scene");
        let lambda = RtModel::new(&cfg, Variant::Ppm).fastest().lambda.norm();
        // Neutral (the Alfven oscillations and a defective zero mode, |lambda| = 1 to the eigen
        // solver's sqrt(eps)).
        assert!(lambda < 1.0 + 1e-6, "PPM field {field}: |lambda| = {lambda}");
        let growth = (h.last().expect("rows").1 / h[1].1).sqrt();
        assert!(growth < 4.0, "PPM field {field}: sqrt(E) grew {growth}x over t = 40");
    }
}

#[test]
fn displacement_start_reads_high_when_fitted_early() {
    // The rt scene's displacement start (at rest, the interface displaced by 1e-6 / k; at 1e-4
    // PPM's run passes sqrt(E) = 0.05 before t = 9 and leaves the linear replay): the run
    // follows the model's replay from the same start (PPM's resolved in y), and a fit that
    // starts early reads the rate high, the velocity start's [4, 8] low (FLIP) or as its own
    // perfect run does (PPM, where the harmonics lift it): the measurement choice, not the
    // method, moves it.
    for method in ["flip", "ppm"] {
        let sets = ["scene.params.amplitude=0.0", "scene.params.displacement=1e-6"];
        let hd = run_with(&format!("displacement-{method}-d"), method, 0.0, &sets, 9.0, &[]).history;
        let (scene, hv) = run(&format!("displacement-{method}-v"), method, 0.0, 1e-6, 9.0);
        let cfg = RtConfig::from_scene(&scene, Equilibrium::Exact).expect("rt scene");
        let model = RtModel::new(&cfg, variant(method));
        let theory = model.fastest().rate;
        let (start, forcing) = model.scene_displacement_start(&cfg, 1e-6);
        let replay: Vec<(f64, f64)> = match variant(method) {
            Variant::Ppm => {
                UpwindReplay::new(&cfg, HARMONICS).replay_forced(&start, Some(&forcing), hd.len() - 1).iter().map(|p| (p.0, p.1)).collect()
            }
            Variant::Flip => model.replay_forced(&start, Some(&forcing), hd.len() - 1),
        };
        let worst = worst_difference(&hd, &replay, 0.1);
        assert!(worst < 2e-3, "{method} displacement start: run and model differ by {worst:.2e}");
        let early = fit_rate(&hd, 1.0, 3.0).rate;
        assert!(early > 1.15 * theory, "{method}: [1, 3] reads {early}, theory {theory}");
        let late = fit_rate(&hv, 4.0, 8.0).rate;
        let velocity_start = model.velocity_start(&cfg, 1e-6);
        let perfect =
            fit_rate(&perfect_run(&cfg, method, &velocity_start, hv.len() - 1).iter().map(|p| (p.0, p.1)).collect::<Vec<_>>(), 4.0, 8.0)
                .rate;
        assert!((late / perfect - 1.0).abs() < 5e-4, "{method}: velocity start [4, 8] reads {late}, a perfect run {perfect}");
        if method == "flip" {
            assert!(late < theory && late > 0.99 * theory, "velocity start [4, 8] reads {late}, theory {theory}");
        }
    }
}
