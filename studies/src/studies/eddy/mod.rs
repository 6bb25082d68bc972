//! `eddy`: the confined eddy (Sec. IV.C, Figs. 9-19) and the accuracy per grid point (Sec. V).
//!
//! FLIP and PPM (the paper's PLUTO) each run the eddy in a stationary frame (`eddy.toml`) and
//! in a frame moving with U = omega Ly / (2 pi) along y (`eddy_moving.toml`), one revolution on
//! the paper's 50 x 50 mesh. The study draws the paper's maps (field lines, particles that
//! started inside the eddy, vorticity, streamlines) and heating histories (Eq. 42), measures the
//! frame difference (the moving run shifted back by U t against the stationary run) and the loss
//! of the pi-rotation symmetry, times the runs, and runs both methods on finer meshes to find the mesh on
//! which PPM's distance from a converged reference (Richardson, from the finest rungs of both
//! methods' ladders to 200 x 200) falls to FLIP's at 50 x 50.
//!
//! Five parts: [`plan`] (a case is a role on a mesh: the four main runs, a PPM rung of the
//! ladder in both frames, a FLIP rung, a mesh of the sensitivity table), [`run`] (each
//! run reduced to its numbers and its histories on the common time grid; the frame comparison
//! inside the case; the main case's maps in [`maps`]), [`analysis`] (the references and
//! the grid points needed in [`yardstick`]), [`figures`], [`report`].
//! The cases run one at a time on the whole thread pool ([`Timing::Alone`]), so that the main
//! runs' wall times, made one after another inside their case, compare.

mod analysis;
mod figures;
mod maps;
mod plan;
mod report;
mod run;
pub mod yardstick;

pub use analysis::{Findings, FrameStats, Ladder, QUANTITIES};
pub use plan::{Case, Method, Role};
pub use run::CaseResult;

use crate::study::Timing;

pub struct Eddy;

crate::five_part_study!(
    Eddy,
    name: "eddy",
    title: "Confined eddy: Galilean invariance, Ohmic heating and accuracy per grid point (Sec. IV.C, V; Figs. 9-19)",
    paper: true,
    timing: Timing::Alone { repeat_until_s: 0.0, max_repeats: 1 },
);
