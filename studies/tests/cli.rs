//! The command line against SPEC 6: what a run writes, and bad input.

use std::path::{Path, PathBuf};
use std::process::Command;

fn flipmhd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flipmhd"));
    c.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap());
    c
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flipmhd-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn run_writes_every_output_of_the_contract() {
    let dir = scratch("rt");
    let out = dir.join("run");
    let status = flipmhd().args(["run", "studies/scenes/rt.toml", "--out"]).arg(&out).args(["--set", "scene.t_end=1.0"]).status().unwrap();
    assert!(status.success());
    for f in ["scene.toml", "history.csv", "summary.json", "density.png", "density.svg", "energy.png", "energy.svg"] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let header: Vec<&str> = history.lines().next().unwrap().split(',').collect();
    for col in ["t", "dt", "mass", "px", "py", "e_kin", "e_int", "e_mag", "e_tot", "enstrophy", "ohmic", "divb_max"] {
        assert!(header.contains(&col), "history.csv lacks {col}");
    }
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "scene",
        "method",
        "nx",
        "ny",
        "steps",
        "t_end",
        "wall_s",
        "threads",
        "mass_rel",
        "momentum_abs",
        "energy_rel",
        "flux_rel",
        "divb_max",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary["scene"], "rt");
    assert_eq!(summary["method"], "flip");
    assert!(summary["mass_rel"].as_f64().unwrap() < 1e-13);
    // The resolved scene runs again as it stands, every default written out.
    let scene = std::fs::read_to_string(out.join("scene.toml")).unwrap();
    for key in ["generator", "nx", "theta", "order", "inverse", "gamma", "commit", "threads"] {
        assert!(scene.contains(key), "scene.toml lacks {key}");
    }
    let again = dir.join("again");
    assert!(flipmhd().args(["run"]).arg(out.join("scene.toml")).arg("--out").arg(&again).status().unwrap().success());
    // Snapshots are numpy arrays with the mesh shape.
    let snaps: Vec<_> = std::fs::read_dir(out.join("snapshots")).unwrap().collect();
    assert!(snaps.len() >= 2);
    let first = out.join("snapshots").join("00_t0.0000");
    let rho = std::fs::read(first.join("rho.npy")).unwrap();
    assert_eq!(&rho[..6], b"\x93NUMPY");
    assert!(String::from_utf8_lossy(&rho[..128]).contains("(15, 30"));
    assert!(first.join("particle_x.npy").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    let dir = scratch("bad");
    let rt = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rt.toml")).unwrap();
    let cases: Vec<(&str, String, Vec<&str>, &str)> = vec![
        ("unknown_key", format!("{rt}\n[output]\nevery = 0.1\nbogus = 3\n"), vec![], "bogus"),
        ("wrong_type", rt.replace("nx = 30", "nx = \"thirty\""), vec![], "line"),
        ("nonpositive_density", rt.replace("rho_light = 1.0", "rho_light = 0.0"), vec![], "rho_light"),
        ("mesh_too_small", rt.replace("nx = 30", "nx = 2"), vec![], "mesh.nx"),
        ("unparsable", "[scene\ngenerator = \"rt\"\n".to_string(), vec![], "line 1"),
        ("unknown_generator", rt.replace("generator = \"rt\"", "generator = \"rayleigh\""), vec![], "rayleigh"),
        ("bad_override", rt.clone(), vec!["--set", "method.courant=-1"], "method.courant"),
        ("unknown_override", rt.clone(), vec!["--set", "physics.viscosity=1"], "viscosity"),
        ("bad_method", rt.clone(), vec!["--method", "upwind"], "upwind"),
    ];
    for (name, text, extra, needle) in cases {
        let scene = dir.join(format!("{name}.toml"));
        std::fs::write(&scene, text).unwrap();
        let out = dir.join(format!("out-{name}"));
        let o = flipmhd().arg("run").arg(&scene).arg("--out").arg(&out).args(&extra).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: status {:?}, stderr {stderr}", o.status);
        assert_eq!(stderr.trim_end().lines().count(), 1, "{name}: not one line: {stderr}");
        assert!(stderr.contains(needle), "{name}: message does not name `{needle}`: {stderr}");
        assert!(!out.exists(), "{name}: wrote an output directory");
    }
    let missing = flipmhd().args(["run", "no/such/scene.toml"]).output().unwrap();
    assert_eq!(missing.status.code(), Some(2));
    let leftovers: Vec<_> =
        std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()).filter(|e| e.file_name().to_string_lossy().starts_with('.')).collect();
    assert!(leftovers.is_empty(), "temporary directories left behind");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The files of a study folder that a render writes (figures, their data, the tables).
fn rendered(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv") || n.ends_with(".svg") || n.ends_with(".png"))
        .collect();
    names.sort();
    names
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// REPORT.md without its provenance lines (the render's commit, date and wall time; the
/// commit and the dates its cases were computed at) and its cost table.
fn report_text(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    let body: Vec<&str> = text.lines().filter(|l| !l.starts_with("_Generated by") && !l.starts_with("_Cases computed at")).collect();
    body.join("\n").split("Cost of each case").next().unwrap().to_string()
}

#[test]
fn three_shards_in_three_processes_collect_to_the_findings_of_one_process() {
    let dir = scratch("shards");
    let (one, sharded) = (dir.join("one"), dir.join("sharded"));
    // The plan: one JSON line per case with its id.
    let plan = flipmhd().args(["study", "contact", "--quick", "--plan"]).output().unwrap();
    assert!(plan.status.success());
    let ids: Vec<String> = String::from_utf8(plan.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["id"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(ids.len(), 6);
    // Collecting before any shard ran names the missing cases and exits 2.
    let early = flipmhd().args(["study", "contact", "--quick", "--collect", "--out"]).arg(&sharded).output().unwrap();
    assert_eq!(early.status.code(), Some(2));
    let message = String::from_utf8(early.stderr).unwrap();
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(ids.iter().all(|id| message.contains(id.as_str())), "{message}");
    // One process, then three shards as three processes at once (one thread each).
    assert!(flipmhd().args(["study", "contact", "--quick", "--out"]).arg(&one).status().unwrap().success());
    let shards: Vec<_> = (0..3)
        .map(|i| {
            flipmhd()
                .env("RAYON_NUM_THREADS", "1")
                .args(["study", "contact", "--quick", "--shard", &format!("{i}/3"), "--out"])
                .arg(&sharded)
                .spawn()
                .unwrap()
        })
        .collect();
    for mut s in shards {
        assert!(s.wait().unwrap().success());
    }
    assert!(flipmhd().args(["study", "contact", "--quick", "--collect", "--out"]).arg(&sharded).status().unwrap().success());
    // Physics bit for bit: the findings (serialised f64 round-trip exactly), the claims, the
    // report text and every figure and table file. Only the cost (wall time, threads) differs.
    let (a, b) = (json(&one.join("summary.json")), json(&sharded.join("summary.json")));
    assert_eq!(a["findings"], b["findings"]);
    assert_eq!(a["claims"], b["claims"]);
    assert_eq!(b["cost"]["flip"]["threads"], 1);
    assert_eq!(report_text(&one), report_text(&sharded));
    assert_eq!(rendered(&one), rendered(&sharded));
    for f in rendered(&one) {
        assert!(std::fs::read(one.join(&f)).unwrap() == std::fs::read(sharded.join(&f)).unwrap(), "{f} differs");
    }
    // A shard run again finds its cases done and runs nothing.
    let stamp = |d: &Path| std::fs::metadata(d.join("cases").join("flip.json")).unwrap().modified().unwrap();
    let before = stamp(&sharded);
    assert!(flipmhd().args(["study", "contact", "--quick", "--shard", "0/3", "--out"]).arg(&sharded).status().unwrap().success());
    assert_eq!(stamp(&sharded), before);
    // The full plan does not take the quick results: every case is stale.
    let full = flipmhd().args(["study", "contact", "--report-only", "--out"]).arg(&one).output().unwrap();
    assert_eq!(full.status.code(), Some(2));
    // Re-rendering from the stored results gives the same report and figures, byte for byte.
    let saved: Vec<(String, Vec<u8>)> = rendered(&one).into_iter().map(|f| (f.clone(), std::fs::read(one.join(&f)).unwrap())).collect();
    let text = report_text(&one);
    for f in &saved {
        std::fs::remove_file(one.join(&f.0)).unwrap();
    }
    assert!(flipmhd().args(["study", "contact", "--quick", "--report-only", "--out"]).arg(&one).status().unwrap().success());
    assert_eq!(report_text(&one), text);
    for (f, bytes) in saved {
        assert!(std::fs::read(one.join(&f)).unwrap() == bytes, "{f} differs after --report-only");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn study_bad_input_exits_2_with_one_line() {
    let dir = scratch("study-bad");
    // (arguments, an environment variable, a word the message must contain)
    type Case<'a> = (Vec<&'a str>, Option<(&'a str, &'a str)>, &'a str);
    let cases: Vec<Case> = vec![
        (vec!["study", "nosuch"], None, "nosuch"),
        (vec!["study", "contact", "--shard", "3/3"], None, "--shard"),
        (vec!["study", "contact", "--shard", "x"], None, "--shard"),
        (vec!["study", "contact", "--plan", "--collect"], None, "--collect"),
        (vec!["study", "contact", "--plan"], Some(("RAYON_NUM_THREADS", "many")), "RAYON_NUM_THREADS"),
        (vec!["study", "contact", "--plan"], Some(("SLURM_CPUS_PER_TASK", "-1")), "SLURM_CPUS_PER_TASK"),
    ];
    for (args, env, needle) in cases {
        let mut c = flipmhd();
        c.env_remove("RAYON_NUM_THREADS").args(&args).arg("--out").arg(dir.join("out"));
        if let Some((k, v)) = env {
            c.env(k, v);
        }
        let out = c.output().unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!dir.join("out").exists(), "{args:?} wrote its folder");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
