//! Studies resume (issue 13 item 2): a study shard stopped by SIGTERM (exit 143, the running
//! case's runs checkpointed under `<out>/runs/`) or killed with SIGKILL at a random time, and
//! run again, gives the case record of an uninterrupted shard in every physics field (wall
//! times aside), on 2 then 1 threads; the run directory goes once the record is written.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn flipmhd(threads: usize, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flipmhd"));
    c.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap());
    c.env("RAYON_NUM_THREADS", threads.to_string()).args(args).stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flipmhd-resume-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The shard `I/N` that runs the first planned case whose id contains `pattern`, and its id.
fn shard_of(study: &str, pattern: &str) -> (String, String) {
    let out = flipmhd(1, &["study", study, "--quick", "--plan"]).stdout(Stdio::piped()).output().unwrap();
    let ids: Vec<String> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap()["id"].as_str().unwrap().to_string())
        .collect();
    let k = ids.iter().position(|id| id.contains(pattern)).unwrap_or_else(|| panic!("no {pattern} case in {ids:?}"));
    (format!("{k}/{}", ids.len()), ids[k].clone())
}

fn shard(study: &str, shard: &str, out: &Path, every: &str) -> Vec<String> {
    ["study", study, "--quick", "--shard", shard, "--out", out.to_str().unwrap(), "--checkpoint-every", every]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn run(threads: usize, args: &[String]) -> Output {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    flipmhd(threads, &args).output().unwrap()
}

fn spawn(threads: usize, args: &[String]) -> Child {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    flipmhd(threads, &args).spawn().unwrap()
}

/// Every checkpoint file under `dir`.
fn checkpoints(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p);
            } else if p.file_name().is_some_and(|n| n == "checkpoint.bin") {
                found.push(p);
            }
        }
    }
    found
}

/// Wait until the child has written a checkpoint under `runs`; false if it ended first.
fn wait_for_checkpoint(child: &mut Child, runs: &Path) -> bool {
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        if !checkpoints(runs).is_empty() {
            return true;
        }
        assert!(start.elapsed() < Duration::from_secs(300), "no checkpoint under {}", runs.display());
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// A pseudo-random number below n from the clock, printed so that a failure can be replayed.
fn random_below(n: u64) -> u64 {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().subsec_nanos() as u64;
    (nanos / 1000).wrapping_mul(6364136223846793005) % n
}

/// The record without what differs between processes: its cost, the date it was computed
/// at, and the runs' wall times.
fn physics(record: &Path) -> Value {
    fn strip(v: &mut Value) {
        match v {
            Value::Object(m) => {
                m.retain(|k, _| !matches!(k.as_str(), "cost" | "computed" | "wall_s" | "time_per_step_s"));
                m.values_mut().for_each(strip);
            }
            Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let text = std::fs::read_to_string(record).unwrap_or_else(|e| panic!("{}: {e}", record.display()));
    let mut v: Value = serde_json::from_str(&text).unwrap();
    strip(&mut v);
    v
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Reference shard, then the same shard stopped (SIGTERM or SIGKILL) after a checkpoint,
/// killed again at a random time while it continues, and run to its end.
fn stopped_and_rerun_equals_uninterrupted(study: &str, pattern: &str, every: &str, sigterm: bool) {
    let (shard_arg, id) = shard_of(study, pattern);
    let (reference, out) = (scratch(&format!("{study}-reference")), scratch(&format!("{study}-stopped")));
    let r = run(2, &shard(study, &shard_arg, &reference, "0"));
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(!reference.join("runs").exists(), "no checkpoints were asked for");
    let record = |dir: &Path| dir.join("cases").join(format!("{id}.json"));
    let args = shard(study, &shard_arg, &out, every);

    let mut child = spawn(2, &args);
    assert!(wait_for_checkpoint(&mut child, &out.join("runs")), "the case ended before its first checkpoint");
    if sigterm {
        Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
        let text = stderr(&o);
        assert!(text.contains("interrupted by SIGTERM") && text.trim().lines().count() == 1, "{text}");
    } else {
        child.kill().unwrap();
        child.wait().unwrap();
    }
    assert!(!checkpoints(&out.join("runs")).is_empty() && !record(&out).exists());

    // Continue on one thread, killed again at a random time (it may finish first).
    let mut child = spawn(1, &args);
    let wait = random_below(1500);
    eprintln!("{study}: second kill after {wait} ms");
    std::thread::sleep(Duration::from_millis(wait));
    let _ = child.kill();
    let second = stderr(&child.wait_with_output().unwrap());
    let last = run(1, &args);
    assert!(last.status.success(), "{}", stderr(&last));
    let continued = format!("{second}{}", stderr(&last));
    eprintln!("{continued}");
    assert!(continued.contains("continuing from its checkpoint"), "the runs started afresh: {continued}");
    assert_eq!(physics(&record(&out)), physics(&record(&reference)), "{study} {id}: the continued record differs");
    assert!(!out.join("runs").exists(), "the run directory goes with the record");
    for d in [reference, out] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn an_eddy_case_stopped_by_sigterm_and_killed_continues_to_the_uninterrupted_record() {
    // One case at a time (Timing::Alone), four runs one after another, snapshots in memory.
    stopped_and_rerun_equals_uninterrupted("eddy", "sensitivity", "0.05", true);
}

#[test]
fn a_galilean_case_killed_twice_continues_to_the_uninterrupted_record() {
    // Cases in parallel (Timing::Shared), a case's three frames run in parallel.
    stopped_and_rerun_equals_uninterrupted("galilean", "eddy_fixed_flip", "0.01", false);
}
