//! The commit a record names: "+dirty" where tracked code differs from it, not where only the
//! reports (which a study writes as it runs) or untracked files do.

use flipmhd_studies::run::commit_in;
use std::path::Path;
use std::process::Command;

fn git(dir: &Path, args: &[&str]) {
    let out = Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(["-c", "user.name=test", "-c", "user.email=test@example.org", "-c", "commit.gpgsign=false"])
        .args(args)
        .output()
        .expect("git runs");
    assert!(out.status.success(), "git {args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_tracked_change_outside_the_reports_marks_the_commit_dirty() {
    let dir = std::env::temp_dir().join(format!("flipmhd-provenance-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("reports")).unwrap();
    assert_eq!(commit_in(&dir), "unknown", "not a checkout yet");
    std::fs::write(dir.join("code.rs"), "fn main() {}\n").unwrap();
    std::fs::write(dir.join("reports/REPORT.md"), "# a report\n").unwrap();
    git(&dir, &["init", "-q"]);
    git(&dir, &["add", "."]);
    git(&dir, &["commit", "-q", "-m", "first"]);
    let head = commit_in(&dir);
    assert!(head.len() == 12 && head.chars().all(|c| c.is_ascii_hexdigit()), "{head}");
    // A study writing its report, and a file git does not track: still that commit's code.
    std::fs::write(dir.join("reports/REPORT.md"), "# the report, rewritten\n").unwrap();
    std::fs::write(dir.join("scratch.txt"), "untracked\n").unwrap();
    assert_eq!(commit_in(&dir), head);
    // Changed code: not that commit's.
    std::fs::write(dir.join("code.rs"), "fn main() { println!(); }\n").unwrap();
    assert_eq!(commit_in(&dir), format!("{head}+dirty"));
    std::fs::remove_dir_all(&dir).unwrap();
}
