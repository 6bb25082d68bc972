//! Why a study failed, and the exit status each reason gives (SPEC 6: bad input 2,
//! numerical trouble 1, a signal 128 + its number).

use flipmhd::error::InputError;
use std::path::PathBuf;

/// The error of the studies layer.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// Bad input: an override the scene refuses, an unknown study, a bad `--shard`. Exit 2.
    #[error("{0}")]
    Input(#[from] InputError),
    /// Planned cases without a stored result of the same case (`--collect`, `--report-only`).
    /// Exit 2: the user runs the missing shards and collects again.
    #[error("{}: {} of {planned} cases missing or stale: {}", dir.display(), missing.len(), missing.join(", "))]
    Missing { dir: PathBuf, planned: usize, missing: Vec<String> },
    /// Numerical trouble before a case's first step (in its initial state). Exit 1.
    #[error(transparent)]
    Trouble(#[from] flipmhd::error::Trouble),
    /// A case stopped on numerical trouble (step, place and quantity in `trouble`). Exit 1.
    #[error("case {case} stopped: {trouble}")]
    Numerical { case: String, trouble: String },
    /// The study's folder could not be written. Exit 1.
    #[error("writing the study: {0}")]
    Io(#[from] std::io::Error),
    /// SIGINT (2) or SIGTERM (15) stopped the running cases after a step, each with a
    /// checkpoint in its run directory. Exit 128 + the signal.
    #[error("interrupted by {}: the running cases wrote checkpoints under runs/; the same command continues them", crate::run::signal_name(*signal))]
    Interrupted { signal: i32 },
}

impl StudyError {
    /// The process exit status of this error.
    pub fn exit_status(&self) -> i32 {
        match self {
            StudyError::Input(_) | StudyError::Missing { .. } => 2,
            StudyError::Trouble(_) | StudyError::Numerical { .. } | StudyError::Io(_) => 1,
            StudyError::Interrupted { signal } => 128 + signal,
        }
    }
}

impl From<flipmhd::error::Error> for StudyError {
    fn from(e: flipmhd::error::Error) -> Self {
        match e {
            flipmhd::error::Error::Input(e) => StudyError::Input(e),
            flipmhd::error::Error::Trouble(e) => StudyError::Trouble(e),
        }
    }
}
