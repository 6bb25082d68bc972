//! Room for the output (issue 13 item 3): the estimate of what a run writes is a lower bound
//! within a factor two of what it writes; a run or a study case whose output cannot fit its
//! file system is refused before its first step (exit 2, one line naming the need and the
//! space, nothing written); a write that fails midway (the file system full) ends the run
//! with exit 1 and leaves every file written before it whole. The file-system cases mount a
//! small tmpfs and are skipped where that is not allowed (not root, no CAP_SYS_ADMIN).

use flipmhd::output::run::need;
use flipmhd::output::space::Need;
use flipmhd::simulation::Simulation;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn flipmhd(args: &[String]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flipmhd"))
        .current_dir(root())
        .env("RAYON_NUM_THREADS", "2")
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flipmhd-space-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// FLIP on the magnetic Rayleigh-Taylor scene, 24 x 12 cells, `snapshots` snapshots.
fn rt_sets(snapshots: usize) -> Vec<String> {
    let times: Vec<String> = (0..snapshots).map(|k| format!("{}", 0.1 * k as f64)).collect();
    [
        "method.kind=\"flip\"".to_string(),
        "mesh.nx=24".into(),
        "mesh.ny=12".into(),
        format!("scene.t_end={}", 0.1 * (snapshots - 1) as f64),
        "method.dt_max=0.002".into(),
        format!("output.snapshots=[{}]", times.join(", ")),
        "output.figures=false".into(),
    ]
    .to_vec()
}

fn run_args(sets: &[String], out: &Path) -> Vec<String> {
    let mut a = vec!["run".to_string(), "studies/scenes/rt.toml".into(), "--out".into(), out.display().to_string()];
    for s in sets {
        a.extend(["--set".to_string(), s.clone()]);
    }
    a
}

/// The estimate for the scene, as the run makes it before its first step.
fn estimate(sets: &[String]) -> Need {
    let mut resolved = flipmhd::scene::load(&root().join("studies/scenes/rt.toml"), sets).unwrap();
    let backend = flipmhd_studies::methods::backend(&mut resolved.settings).unwrap();
    let sim = Simulation::new(resolved, backend).unwrap();
    let (core, backend) = sim.checkpoint();
    need(&sim.state(), (core.len() + backend.len()) as u64, 1)
}

/// Every file under `dir` with its path relative to it and its bytes.
fn files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut found = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p);
            } else {
                found.push((p.strip_prefix(dir).unwrap().to_path_buf(), std::fs::read(&p).unwrap()));
            }
        }
    }
    found.sort();
    found
}

#[test]
fn the_estimate_is_a_lower_bound_within_a_factor_two_of_the_snapshots_written() {
    let sets = rt_sets(4);
    let need = estimate(&sets);
    let out = scratch("estimate");
    let o = flipmhd(&run_args(&sets, &out.join("run")));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written: u64 = files(&out.join("run/snapshots")).iter().map(|(_, b)| b.len() as u64).sum();
    let estimated = need.snapshots as u64 * need.snapshot_bytes;
    assert_eq!(need.snapshots, 4);
    eprintln!("snapshots: estimated {estimated} B, written {written} B");
    assert!(estimated <= written && written <= 2 * estimated, "estimated {estimated} B, written {written} B");
    let _ = std::fs::remove_dir_all(out);
}

/// A tmpfs of `bytes` mounted for the test, unmounted when dropped.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(name: &str, bytes: u64) -> Option<Tmpfs> {
        let dir = scratch(name);
        let size = format!("size={bytes}");
        let ok = Command::new("mount").args(["-t", "tmpfs", "-o", &size, "tmpfs"]).arg(&dir).stderr(Stdio::null()).status();
        if ok.is_ok_and(|s| s.success()) {
            Some(Tmpfs(dir))
        } else {
            eprintln!("skipped: cannot mount a tmpfs here (needs root)");
            None
        }
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn a_run_and_a_study_case_that_cannot_fit_are_refused_before_their_first_step() {
    let Some(fs) = Tmpfs::mount("small", 256 * 1024) else { return };
    let sets = rt_sets(12);
    let need = estimate(&sets);
    assert!(need.total() > 256 * 1024, "{need:?}");
    let o = flipmhd(&run_args(&sets, &fs.0.join("run")));
    let text = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(text.trim().lines().count() == 1 && text.contains("needs at least") && text.contains("free"), "{text}");
    assert!(std::fs::read_dir(&fs.0).unwrap().next().is_none(), "nothing written");
    // A study case: its checkpoints and snapshots under runs/ cannot fit either.
    let study = ["study", "eddy", "--quick", "--shard", "0/1", "--checkpoint-every", "1", "--out"].map(String::from);
    let o = flipmhd(&[study.to_vec(), vec![fs.0.join("eddy").display().to_string()]].concat());
    let text = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(text.contains("needs at least") && text.contains("free"), "{text}");
    assert!(!fs.0.join("eddy/runs").exists() || files(&fs.0.join("eddy/runs")).iter().all(|(p, _)| p.ends_with(".lock")));
}

#[test]
fn a_write_failing_midway_leaves_every_file_before_it_whole() {
    let sets = rt_sets(12);
    let need = estimate(&sets);
    // Room for the estimate (a lower bound) passes the check; the run's files fill it before
    // its end (VTK's base64, the page of every small file, history.csv).
    let Some(fs) = Tmpfs::mount("full", need.total() + need.total() / 20) else { return };
    let o = flipmhd(&run_args(&sets, &fs.0.join("run")));
    let text = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("writing the run") && text.contains("No space left"), "{text}");
    let reference = scratch("reference");
    assert!(flipmhd(&run_args(&sets, &reference.join("run"))).status.success());
    let expected: std::collections::BTreeMap<PathBuf, Vec<u8>> = files(&reference.join("run")).into_iter().collect();
    let written = files(&fs.0.join("run"));
    assert!(written.iter().any(|(p, _)| p.starts_with("snapshots")), "the run wrote snapshots before the disk was full");
    for (path, bytes) in &written {
        let name = path.file_name().unwrap().to_string_lossy();
        assert!(!name.starts_with('.'), "a temporary left behind: {}", path.display());
        let whole = expected.get(path).unwrap_or_else(|| panic!("{} is not a file of the run", path.display()));
        assert!(whole == bytes, "{} differs from the uninterrupted run's", path.display());
    }
    let _ = std::fs::remove_dir_all(reference);
}
