//! Overrides that fit how people work (issue 13 item 4): a shorter `scene.t_end` drops the
//! later snapshots with one warning; defaults tied to a generator's mesh are stated as fixed
//! in the resolved scene.toml; a fixed `method.dt` above the explicit tension limit is the
//! user's choice, flagged in summary.json.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(scene: &str, sets: &[&str], out: &Path) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flipmhd"));
    c.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap());
    c.args(["run", scene, "--out"]).arg(out).args(["--set", "output.figures=false"]);
    for s in sets {
        c.args(["--set", s]);
    }
    c.output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flipmhd-overrides-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_shorter_t_end_drops_the_later_snapshots_with_one_warning() {
    let dir = scratch("t_end");
    let out = dir.join("eddy");
    let o = run("studies/scenes/eddy.toml", &["scene.t_end=3", "mesh.nx=12", "mesh.ny=12"], &out);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let warnings: Vec<&str> = stderr.lines().filter(|l| l.starts_with("warning")).collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    assert!(warnings[0].contains("6.25, 7.5, 12.5") && warnings[0].contains("dropped"), "{stderr}");
    let mut snaps: Vec<String> =
        std::fs::read_dir(out.join("snapshots")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    snaps.sort();
    assert_eq!(snaps, ["00_t0.0000", "01_t3.0000"]);
    assert_eq!(summary(&out)["t_end"].as_f64(), Some(3.0));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_default_tied_to_the_generators_mesh_is_stated_fixed_in_the_resolved_scene() {
    let dir = scratch("fixed");
    let out = dir.join("rt");
    let o = run("studies/scenes/rt.toml", &["mesh.nx=60", "scene.t_end=0.1"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let scene = std::fs::read_to_string(out.join("scene.toml")).unwrap();
    // rt.toml sets dt_max itself: nothing is stated. Without it the generator's default is.
    assert!(!scene.starts_with('#'), "{scene}");
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rt.toml")).unwrap();
    let bare = dir.join("rt_default_dt_max.toml");
    std::fs::write(&bare, text.replace("dt_max = 0.05\n", "")).unwrap();
    let out2 = dir.join("rt2");
    let o = run(bare.to_str().unwrap(), &["mesh.nx=60", "scene.t_end=0.1"], &out2);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let scene = std::fs::read_to_string(out2.join("scene.toml")).unwrap();
    let first = scene.lines().next().unwrap();
    assert!(first.starts_with("# method.dt_max = 0.05") && first.contains("30 x 15") && first.contains("60 x 15"), "{first}");
    // The resolved scene still runs as it stands.
    let o = run(out2.join("scene.toml").to_str().unwrap(), &[], &dir.join("again"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_fixed_step_above_the_tension_limit_is_flagged_with_the_limit() {
    let dir = scratch("tension");
    // rt's field 0.262 = (kA)^2/kg with k = g = 1 and A^2 = B^2 / mean density: B =
    // sqrt(0.262 * 2.5), uniform at the start; the explicit limit alfven_courant h / A is
    // smallest in the light fluid (density 1), on cells with h = 4 pi / 30.
    let over = dir.join("over");
    let o = run("studies/scenes/rt.toml", &["method.dt=2", "scene.t_end=2"], &over);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let s = summary(&over);
    let limit = s["tension_dt_limit"].as_f64().unwrap();
    let expected = 0.5 * (4.0 * std::f64::consts::PI / 30.0) / (0.262f64 * 2.5).sqrt();
    assert!((limit / expected - 1.0).abs() < 1e-3, "limit {limit}, expected {expected}");
    assert_eq!(s["dt_over_tension_limit"], true);
    assert!(stderr.contains("tension limit") && stderr.lines().count() == 1, "{stderr}");
    let under = dir.join("under");
    assert!(run("studies/scenes/rt.toml", &["method.dt=0.1", "scene.t_end=0.2"], &under).status.success());
    assert_eq!(summary(&under)["dt_over_tension_limit"], false);
    let _ = std::fs::remove_dir_all(&dir);
}
