//! `performance`: where a step's time goes and what the two back ends cost (issue 12).
//!
//! - The phase table: the wall time of each phase of the step (particles -> grid, projection,
//!   pressure solve, the rest of the Lagrangean phase, grid -> particles, move + locate or
//!   the PPM remap, FLIP's sort, diagnostics), read from `Simulation`'s phase clock.
//! - Cost against cells from 64^2 to 1024^2 on the step benchmark's uniform flow (FLIP with 9
//!   particles per cell, PPM): the fitted exponent with its standard error, the throughput
//!   (particle-steps/s, cell-steps/s) beside the bandwidth bound, and the 2-thread
//!   speed-up, with the bits of the 1- and 2-thread runs compared.
//! - FLIP over PPM per step on the 50 x 50 eddy, stationary and moving frames.
//! - Time to accuracy on the field loop (energy at t = 1.9 against the analytic loop energy)
//!   and the oblique Alfven wave, beside the Athena++ figures; the targets,
//!   each MET or MISSED with its number.
//!
//! The cases run one after the other ([`Timing::Alone`]), each on its own pool of the case's
//! threads. Unlike the other studies, the timings are this study's results (stored with each
//! case: wall and process CPU time, the load average at start and end, threads, commit), so
//! the findings are a function of the stored records like any study's: `--report-only`
//! renders the same report from them.

mod analysis;
mod figures;
mod plan;
mod reference;
mod report;
mod run;
mod targets;

pub use analysis::{analyse, exponent_fit, Ceiling, Est, Findings, Row, Target};
pub use plan::{Case, Family, Method};
pub use run::{check, run as run_case, CaseResult, PhaseTime};

use crate::study::Timing;

/// The performance study.
pub struct Performance;

crate::five_part_study!(
    Performance,
    name: "performance",
    title: "Performance: the phases of a step, cost against cells and threads, time to accuracy (issue 12)",
    paper: false,
    // One case at a time, once: each case times its own steps.
    timing: Timing::Alone { repeat_until_s: 0.0, max_repeats: 1 },
);
