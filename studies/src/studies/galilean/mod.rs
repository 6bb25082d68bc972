//! `galilean`: the frame-velocity sweep (Sec. IV.A: "the solution is unaffected by the addition
//! of a constant velocity"; Sec. IV.C).
//!
//! The confined eddy (`eddy.toml`, Re = 25000, Rm = 125) runs with a frame velocity U along y
//! from 0 to 4 omega R, with FLIP and PPM, at one fixed time step for every U (the step of
//! material Courant number 0.5 at the largest U), so that the runs differ only by the frame,
//! and again with each run's own step. Each U is moved to the nearest value that carries the
//! eddy an even number of cells by the end of the run, so that shifting back by U t needs no
//! interpolation at the half and the end. Measures: the frame difference against the U = 0
//! run (relative L2 of the vorticity, of the in-plane B and of delta A_z = A_z - A_z(0), the
//! moving run shifted back by U t; `crate::frames`), the scene's pi-rotation symmetry error
//! about the moving centre, and the peak Ohmic heating against the U = 0 run. A sweep is one
//! case: its stationary run is the reference of its moving runs.
//! The field loop (`field_loop.toml`) is advected at 0 to a few times its default speed
//! (sqrt 5 at 26.57 degrees), again at one fixed step: the fraction of magnetic energy kept
//! and the L1 error of A_z against the translated initial loop at a fixed time.

mod analysis;
mod figures;
mod plan;
mod report;
mod run;

pub use analysis::{EddyFinding, Findings, LoopFinding, Sweep};
pub use plan::{Case, EddySweep, LoopRun, Method, Sizes};
pub use run::{CaseResult, EddyRow, LoopResult, SweepResult};

/// The Galilean-invariance study.
pub struct Galilean;

crate::five_part_study!(
    Galilean,
    name: "galilean",
    title: "Galilean invariance: frame-velocity sweep of the eddy and the field loop",
    paper: false,
);
