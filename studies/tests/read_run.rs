//! `studies/examples/read_run.py` (issue 13 item 5) loads a run with numpy and plots a snapshot
//! with matplotlib; where python3 with numpy and matplotlib is not installed the test says so
//! and passes without running it.

use std::path::Path;
use std::process::Command;

fn python_with(modules: &str) -> bool {
    Command::new("python3").args(["-c", &format!("import {modules}")]).output().is_ok_and(|o| o.status.success())
}

/// Values of a little-endian f64 .npy file.
fn npy(path: &Path) -> Vec<f64> {
    let bytes = std::fs::read(path).unwrap();
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    bytes[10 + len..].chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
}

#[test]
fn read_run_py_loads_a_run_and_plots_a_snapshot() {
    if !python_with("numpy, matplotlib") {
        eprintln!("skipped: python3 with numpy and matplotlib is not installed");
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let dir = std::env::temp_dir().join(format!("flipmhd-read-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let run = dir.join("rt");
    let o = Command::new(env!("CARGO_BIN_EXE_flipmhd"))
        .current_dir(root)
        .args(["run", "studies/scenes/rt.toml", "--out"])
        .arg(&run)
        .args(["--set", "mesh.nx=8", "--set", "mesh.ny=4", "--set", "scene.t_end=0.5", "--set", "output.figures=false"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let png = dir.join("rho.png");
    let o =
        Command::new("python3").current_dir(root).arg("studies/examples/read_run.py").arg(&run).arg("--out").arg(&png).output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout} {}", String::from_utf8_lossy(&o.stderr));
    let snapshots = std::fs::read_dir(run.join("snapshots")).unwrap().count();
    let rows = std::fs::read_to_string(run.join("history.csv")).unwrap().lines().count() - 1;
    assert!(stdout.contains(&format!("{rows} history rows, {snapshots} snapshots")), "{stdout}");
    let mut last: Vec<_> = std::fs::read_dir(run.join("snapshots")).unwrap().map(|e| e.unwrap().path()).collect();
    last.sort();
    let rho = npy(&last.last().unwrap().join("rho.npy"));
    let (lo, hi) = rho.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    // numpy prints the shortest repr that round-trips, as Rust's Display does.
    assert!(
        stdout.contains(&format!("shape (4, 8), min {lo}, max {hi}"))
            || stdout.contains(&format!("min np.float64({lo}), max np.float64({hi})")),
        "{stdout}"
    );
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let _ = std::fs::remove_dir_all(&dir);
}
