//! Checkpoints and resume (issue 13): a run killed with SIGKILL at a random step and resumed
//! (any number of times, on 1 or 2 threads) gives history.csv, the physics of summary.json
//! and every snapshot bit for bit equal to a run that was never stopped; SIGTERM stops a run
//! after its step with a checkpoint and exit status 143.

use flipmhd::checkpoint::Checkpoint;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn flipmhd(threads: usize) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flipmhd"));
    c.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap());
    c.env("RAYON_NUM_THREADS", threads.to_string()).stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flipmhd-resume-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The magnetic Rayleigh-Taylor scene on 12 x 6 cells (walls in x, in-plane field, gravity,
/// hydrostatic start), about 300 steps, three snapshots, no figures.
fn rt_small(method: &str) -> Vec<String> {
    [
        "studies/scenes/rt.toml",
        "--set",
        &format!("method.kind=\"{method}\""),
        "--set",
        "mesh.nx=12",
        "--set",
        "mesh.ny=6",
        "--set",
        "scene.t_end=1.5",
        "--set",
        "method.dt_max=0.005",
        "--set",
        "output.snapshots=[0.0, 0.7, 1.5]",
        "--set",
        "output.figures=false",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// A small pseudo-random number from the clock (the step at which the run is killed); printed
/// by the test so that a failure can be replayed.
fn random_below(n: u64) -> u64 {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().subsec_nanos() as u64;
    (nanos / 1000).wrapping_mul(6364136223846793005) % n
}

/// Step of the run directory's checkpoint, if it has one that reads.
fn checkpoint_step(dir: &Path) -> Option<u64> {
    Checkpoint::read(&dir.join("checkpoint.bin")).ok().map(|c| c.provenance.step)
}

/// Wait until the child has a checkpoint at `step` or later, then SIGKILL it (somewhere in
/// the steps after that checkpoint). Returns false if the run ended first.
fn kill_after_checkpoint(child: &mut Child, dir: &Path, step: u64) -> bool {
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        if checkpoint_step(dir).is_some_and(|s| s >= step) {
            std::thread::sleep(Duration::from_micros(random_below(3000)));
            child.kill().unwrap();
            child.wait().unwrap();
            return true;
        }
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint at step {step}");
        std::thread::sleep(Duration::from_micros(200));
    }
}

/// Every file of a run directory, relative path and bytes, sorted.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push((p.strip_prefix(dir).unwrap().display().to_string(), std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// summary.json without what depends on the machine (wall time, threads).
fn physics(summary: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(summary).unwrap();
    for k in ["wall_s", "time_per_step_s", "threads"] {
        v.as_object_mut().unwrap().remove(k);
    }
    v
}

/// scene.toml without the thread count and the checkpoint interval.
fn scene_physics(text: &[u8]) -> toml::Table {
    let mut t: toml::Table = toml::from_str(&String::from_utf8_lossy(text)).unwrap();
    t["run"].as_table_mut().unwrap().remove("threads");
    t["output"].as_table_mut().unwrap().remove("checkpoint_every");
    t
}

/// Both runs hold the same files with the same bytes (scene.toml but for its thread count and
/// checkpoint interval, summary.json but for its wall time and thread count).
fn assert_same_run(reference: &Path, resumed: &Path, what: &str) {
    let (a, b) = (files(reference), files(resumed));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b), "{what}: other files");
    assert!(a.iter().any(|(n, _)| n.ends_with("rho.npy")) && a.iter().any(|(n, _)| n == "history.csv"));
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        match name.as_str() {
            "summary.json" => assert_eq!(physics(x), physics(y), "{what}: summary.json"),
            "scene.toml" => assert_eq!(scene_physics(x), scene_physics(y), "{what}: scene.toml"),
            _ => assert!(x == y, "{what}: {name} differs"),
        }
    }
}

fn run_to_end(cmd: &mut Command, what: &str) {
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{what}: {:?} {}", o.status, String::from_utf8_lossy(&o.stderr));
}

/// Kill the run twice at random steps (2 threads, then 1), resume it to its end, compare with
/// the uninterrupted run on 1 thread.
fn killed_and_resumed_equals_uninterrupted(method: &str) {
    let dir = scratch(method);
    let (reference, killed) = (dir.join("reference"), dir.join("killed"));
    run_to_end(flipmhd(1).arg("run").args(rt_small(method)).arg("--out").arg(&reference), "reference");
    let steps: u64 = physics(&std::fs::read(reference.join("summary.json")).unwrap())["steps"].as_u64().unwrap();
    assert!(steps > 200, "{steps} steps");
    let every = 7;
    let mut kills = Vec::new();
    let mut first = true;
    for threads in [2, 1] {
        let mut cmd = flipmhd(threads);
        if first {
            cmd.arg("run").args(rt_small(method)).args(["--set", &format!("output.checkpoint_every={{ steps = {every} }}")]);
            cmd.arg("--out").arg(&killed);
        } else {
            cmd.arg("run").arg("--resume").arg(&killed);
        }
        let after = checkpoint_step(&killed).unwrap_or(0);
        let target = after + every * (1 + random_below(8));
        let mut child = cmd.spawn().unwrap();
        if kill_after_checkpoint(&mut child, &killed, target) {
            kills.push(checkpoint_step(&killed).unwrap());
            first = false;
        } else {
            assert!(child.wait().unwrap().success());
        }
    }
    assert!(!kills.is_empty(), "{method}: every run ended before it could be killed");
    eprintln!("{method}: killed after the checkpoints at steps {kills:?} of {steps}");
    run_to_end(flipmhd(2).arg("run").arg("--resume").arg(&killed), "resume");
    assert!(!killed.join("checkpoint.bin").exists(), "the finished run keeps its checkpoint");
    assert_same_run(&reference, &killed, method);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn flip_killed_at_random_steps_and_resumed_gives_the_bits_of_an_uninterrupted_run() {
    killed_and_resumed_equals_uninterrupted("flip");
}

#[test]
fn ppm_killed_at_random_steps_and_resumed_gives_the_bits_of_an_uninterrupted_run() {
    killed_and_resumed_equals_uninterrupted("ppm");
}

#[test]
fn sigterm_stops_after_the_step_with_a_checkpoint_and_exit_status_143() {
    let dir = scratch("sigterm");
    let (reference, stopped) = (dir.join("reference"), dir.join("stopped"));
    run_to_end(flipmhd(2).arg("run").args(rt_small("flip")).arg("--out").arg(&reference), "reference");
    // No checkpoint interval: the signal alone makes the checkpoint.
    let child = flipmhd(1).arg("run").args(rt_small("flip")).arg("--out").arg(&stopped).spawn().unwrap();
    let first = stopped.join("snapshots").join("00_t0.0000").join("vmass.npy");
    let start = Instant::now();
    while !first.exists() {
        assert!(start.elapsed() < Duration::from_secs(60), "the run did not start");
        std::thread::sleep(Duration::from_micros(200));
    }
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(143), "{stderr}");
    assert!(stderr.contains("SIGTERM") && stderr.contains("--resume"), "{stderr}");
    let step = checkpoint_step(&stopped).expect("a checkpoint");
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(stopped.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    assert_eq!(summary["steps"].as_u64(), Some(step));
    // One history row per step and the start's.
    let rows = std::fs::read_to_string(stopped.join("history.csv")).unwrap().lines().count() as u64;
    assert_eq!(rows, 1 + step + 1, "header, the start and one row per step");
    run_to_end(flipmhd(2).arg("run").arg("--resume").arg(&stopped), "resume");
    assert_same_run(&reference, &stopped, "sigterm");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every file of a directory with its bytes (to check that a refusal changed nothing).
fn snapshot_of(dir: &Path) -> Vec<(String, Vec<u8>)> {
    if dir.is_file() {
        vec![(String::new(), std::fs::read(dir).unwrap())]
    } else if dir.exists() {
        files(dir)
    } else {
        Vec::new()
    }
}

/// A refused command: status 2, one line naming `needle`, the directory unchanged.
fn assert_refused(cmd: &mut Command, dir: &Path, needle: &str, what: &str) {
    let before = snapshot_of(dir);
    let o = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{what}: {:?} {stderr}", o.status);
    assert_eq!(stderr.trim_end().lines().count(), 1, "{what}: not one line: {stderr}");
    assert!(stderr.contains(needle), "{what}: `{needle}` not in {stderr}");
    assert!(snapshot_of(dir) == before, "{what}: the directory changed");
}

/// The Rayleigh-Taylor scene on a Lagrangean mesh (Fig. 8), which tangles at step 142: the
/// run stops with numerical trouble and keeps its last checkpoint (step 140).
fn tangled(out: &Path) -> Command {
    let mut c = flipmhd(2);
    c.arg("run").args(rt_small("flip")[..7].iter()).args([
        "--set",
        "mesh.motion=\"lagrangean\"",
        "--set",
        "scene.params.amplitude=0.1",
        "--set",
        "scene.t_end=10",
        "--set",
        "output.figures=false",
        "--set",
        "output.checkpoint_every={ steps = 20 }",
    ]);
    c.arg("--out").arg(out);
    c
}

#[test]
fn trouble_keeps_the_last_good_checkpoint_and_a_resumed_lagrangean_run_stops_the_same() {
    let dir = scratch("trouble");
    let (first, copy) = (dir.join("first"), dir.join("copy"));
    let o = tangled(&first).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("step 142") && stderr.contains("convexity") && stderr.contains("cell ("), "{stderr}");
    assert_eq!(checkpoint_step(&first), Some(140), "the last good checkpoint");
    // Resumed from it, the moved mesh continues and tangles at the same step, bit for bit.
    std::fs::create_dir_all(&copy).unwrap();
    for (name, bytes) in files(&first) {
        let p = copy.join(&name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, bytes).unwrap();
    }
    let again = flipmhd(1).arg("run").arg("--resume").arg(&copy).output().unwrap();
    assert_eq!(again.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&again.stderr).replace(&*copy.display().to_string(), "DIR"),
        stderr.replace(&*first.display().to_string(), "DIR")
    );
    assert_same_run(&first, &copy, "lagrangean");

    // Refusals: each exit 2 with one line, nothing changed in the run directory.
    let resume = |extra: &[&str]| {
        let mut c = flipmhd(1);
        c.arg("run").arg("--resume").arg(&copy).args(extra);
        c
    };
    assert_refused(&mut resume(&["--set", "mesh.nx=14"]), &copy, "another scene", "another mesh");
    assert_refused(&mut resume(&["studies/scenes/rt.toml"]), &copy, "another scene", "another scene file");
    let ck = copy.join("checkpoint.bin");
    let good = std::fs::read(&ck).unwrap();
    let mut bad = good.clone();
    bad[good.len() / 2] ^= 1;
    std::fs::write(&ck, &bad).unwrap();
    assert_refused(&mut resume(&[]), &copy, "CRC-32", "flipped bit");
    std::fs::write(&ck, &good[..good.len() - 9]).unwrap();
    assert_refused(&mut resume(&[]), &copy, "truncated", "truncated");
    let mut other = good.clone();
    other[8] = 9;
    std::fs::write(&ck, &other).unwrap();
    assert_refused(&mut resume(&[]), &copy, "format version 9", "another format");
    std::fs::remove_file(&ck).unwrap();
    assert_refused(&mut resume(&[]), &copy, "no checkpoint.bin", "no checkpoint");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_output_directory_that_cannot_be_written_is_bad_input_before_any_step() {
    let dir = scratch("readonly");
    let mut targets = vec![(PathBuf::from("/proc/flipmhd-no-such/run"), "cannot be created")];
    // A read-only directory (root writes there anyway: then the case above stands for it).
    let ro = dir.join("read-only");
    std::fs::create_dir_all(&ro).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    }
    if std::fs::write(ro.join("probe"), b"").is_err() {
        targets.push((ro.clone(), "not writable"));
    } else {
        eprintln!("running as root: a mode-0555 directory is writable, checked {} only", targets[0].0.display());
        std::fs::remove_file(ro.join("probe")).unwrap();
    }
    let file = dir.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    targets.push((file.clone(), "not a directory"));
    let foreign = dir.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), b"mine").unwrap();
    targets.push((foreign.clone(), "not a run directory"));
    for (target, needle) in targets {
        let what = target.display().to_string();
        assert_refused(flipmhd(1).arg("run").args(rt_small("flip")).arg("--out").arg(&target), &target, needle, &what);
    }
    assert_eq!(std::fs::read(foreign.join("notes.txt")).unwrap(), b"mine");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let _ = std::fs::remove_dir_all(&dir);
}
