//! Room for a run's output (issue 13): what a run will write, estimated before its first step
//! from the sizes of its arrays, against the free space of the output's file system, so that a
//! full disk is bad input (exit status 2) found before computing rather than a write failing
//! hours in. The estimate is a lower bound (figures and the history are left out): a refusal
//! means the run cannot fit.

use crate::error::InputError;
use std::path::Path;

/// The bytes a run will write, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Need {
    pub snapshots: usize,
    /// Bytes of one snapshot.
    pub snapshot_bytes: u64,
    /// Bytes of one checkpoint, and how many are on disk at once at most (an atomic
    /// replacement holds the old one beside the new).
    pub checkpoint_bytes: u64,
    pub checkpoints: u64,
}

impl Need {
    pub fn total(&self) -> u64 {
        self.snapshots as u64 * self.snapshot_bytes + self.checkpoints * self.checkpoint_bytes
    }

    /// The need against `available` bytes (`None`: the file system does not tell, no check);
    /// a refusal is one line naming the directory, the need and the space.
    pub fn check(&self, dir: &Path, available: Option<u64>) -> Result<(), InputError> {
        match available {
            Some(free) if free < self.total() => Err(InputError::new(format!(
                "output directory {}: the run needs at least {} ({} snapshots of {}, {} checkpoints of {}) and its file system has {} free",
                dir.display(),
                human(self.total()),
                self.snapshots,
                human(self.snapshot_bytes),
                self.checkpoints,
                human(self.checkpoint_bytes),
                human(free)
            ))),
            _ => Ok(()),
        }
    }
}

/// Bytes of `n` f64 values in a .npy file (its header is 128 bytes).
pub fn npy_size(n: usize) -> u64 {
    128 + 8 * n as u64
}

/// Bytes free to an unprivileged writer on the file system of `dir` (`statvfs`: available
/// blocks times the fragment size); `None` where the platform or the file system does not say.
pub fn available(dir: &Path) -> Option<u64> {
    #[cfg(unix)]
    {
        let s = rustix::fs::statvfs(dir).ok()?;
        Some(s.f_bavail.saturating_mul(s.f_frsize))
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        None
    }
}

/// A file created in `dir` and removed again: a read-only or unwritable directory is found
/// here, before anything is computed (bad input naming the directory).
pub fn writable(dir: &Path) -> Result<(), InputError> {
    tempfile::Builder::new()
        .prefix(".flipmhd-write-check-")
        .tempfile_in(dir)
        .map(drop)
        .map_err(|e| InputError::new(format!("output directory {}: not writable: {e}", dir.display())))
}

/// A size in B, kB, MB or GB (powers of 1000), three significant digits.
pub fn human(bytes: u64) -> String {
    let b = bytes as f64;
    match bytes {
        0..1_000 => format!("{bytes} B"),
        1_000..1_000_000 => format!("{:.3} kB", b / 1e3),
        1_000_000..1_000_000_000 => format!("{:.3} MB", b / 1e6),
        _ => format!("{:.3} GB", b / 1e9),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_need_above_the_stated_space_is_refused_in_one_line_naming_both() {
        let need = Need { snapshots: 3, snapshot_bytes: 2_000_000, checkpoint_bytes: 500_000, checkpoints: 2 };
        assert_eq!(need.total(), 7_000_000);
        let dir = Path::new("/data/run");
        assert!(need.check(dir, Some(7_000_000)).is_ok());
        assert!(need.check(dir, None).is_ok());
        let err = need.check(dir, Some(6_999_999)).unwrap_err().0;
        assert_eq!(
            err,
            "output directory /data/run: the run needs at least 7.000 MB (3 snapshots of 2.000 MB, 2 checkpoints of 500.000 kB) and its file system has 7.000 MB free"
        );
        assert!(!err.contains('\n'));
        assert_eq!([human(999), human(1_500), human(2_340_000_000)], ["999 B", "1.500 kB", "2.340 GB"]);
    }

    #[test]
    fn the_free_space_of_an_existing_directory_is_known() {
        let dir = std::env::temp_dir();
        let free = available(&dir);
        assert!(cfg!(not(unix)) || free.is_some_and(|f| f > 0), "{free:?}");
        assert_eq!(available(Path::new("/no/such/directory/flipmhd")), None);
    }
}
