//! The fuzzed corpus of bad input (issue 13 item 6): every malformed scene file under
//! tests/corpus/scenes/ and every malformed or truncated checkpoint under
//! tests/corpus/checkpoints/ (mutations of the shipped scenes and of a FLIP checkpoint, made
//! by tests/corpus/generate.py) gives exit status 2 with one line, no panic, and writes nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().join("tests/corpus").join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    files
}

fn flipmhd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flipmhd"));
    c.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap());
    c.env("RAYON_NUM_THREADS", "1");
    c
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flipmhd-corpus-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Status 2, one line, no panic.
fn assert_bad_input(o: &std::process::Output, what: &Path) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{}: {:?} {stderr}", what.display(), o.status);
    assert_eq!(stderr.trim_end().lines().count(), 1, "{}: not one line: {stderr}", what.display());
    assert!(!stderr.contains("panicked"), "{}: {stderr}", what.display());
}

#[test]
fn every_malformed_scene_is_exit_2_with_one_line_and_writes_nothing() {
    let files = corpus("scenes");
    assert!(files.len() >= 60, "{} scene files", files.len());
    let dir = scratch("scenes");
    for (k, scene) in files.iter().enumerate() {
        let out = dir.join(format!("out-{k}"));
        let o = flipmhd().arg("run").arg(scene).arg("--out").arg(&out).output().unwrap();
        assert_bad_input(&o, scene);
        assert!(!out.exists(), "{}: wrote {}", scene.display(), out.display());
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "something was written beside the runs");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_malformed_checkpoint_is_exit_2_with_one_line_and_changes_nothing() {
    let files = corpus("checkpoints");
    assert!(files.len() >= 20, "{} checkpoint files", files.len());
    let dir = scratch("checkpoints");
    for checkpoint in &files {
        let run = dir.join("run");
        std::fs::create_dir_all(&run).unwrap();
        let bytes = std::fs::read(checkpoint).unwrap();
        std::fs::write(run.join("checkpoint.bin"), &bytes).unwrap();
        let o = flipmhd().arg("run").arg("--resume").arg(&run).output().unwrap();
        assert_bad_input(&o, checkpoint);
        let left: Vec<String> = std::fs::read_dir(&run).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert_eq!(left, ["checkpoint.bin"], "{}: wrote into the run directory", checkpoint.display());
        assert!(std::fs::read(run.join("checkpoint.bin")).unwrap() == bytes, "{}: changed the checkpoint", checkpoint.display());
        std::fs::remove_dir_all(&run).unwrap();
    }
    let _ = std::fs::remove_dir_all(&dir);
}
