//! `work-precision`: error against wall time for FLIP (with its three inverses of Eq. 24) and
//! PPM over a resolution ladder, on problems with an exact or a theoretical answer:
//!
//! - the linear Alfven wave (exact travelling wave; L1 error of u_z after one period),
//! - the advected field loop (magnetic energy lost after two crossings, and the L1 error of A_z
//!   against the translated initial loop),
//! - the magnetic contact discontinuity (L1 error of the B_z profile after two transits against
//!   the exact sharp profile, and against the run's own initial grid profile),
//! - the magnetic Rayleigh-Taylor growth rate against Chandrasekhar's gamma^2/(kg) = A_t - (kA)^2/(kg),
//! - the oblique 2-D Alfven and fast waves of the Eulerian regression tests, and on one mesh the
//!   fast wave at the ladder's time step, its half and its quarter (with theta = 1 and 1/2): the
//!   error split into a time part linear in dt and the part left as dt -> 0.
//!
//! Every run of a ladder has the same Courant number: the explicit Alfven limit (and
//! `method.dt_max = 0.5 dx / A`) for the wave, the material Courant number of the scene for the
//! loop and the contact, and `method.dt_max` proportional to the cell size for the
//! Rayleigh-Taylor runs, whose fluid starts at rest. The cases run one after the other (never
//! two at once, [`Timing::Alone`]), so that each wall time is that of one run on the machine's
//! thread pool; short cases are repeated and the fastest kept. Wall times are the cases'
//! [`crate::study::Cost`], never part of the serialised findings. For each error measure the
//! study reads off, at a common error level, the wall time each method needs (interpolated in
//! log-log between the rungs of its ladder) and names the fastest; it also fits the observed
//! order of convergence (the slope of log error against log cells).

mod analysis;
mod figures;
mod measures;
mod notes;
mod plan;
mod report;
mod run;
mod tables;

pub use analysis::{nice, time_at, Findings, Ladder, MeasureFindings, ProblemFindings, Reach, Rung};
pub use measures::{Band, Measure};
pub use plan::{loop_energy, Case, Method, Problem};
pub use run::{CaseResult, Measured};

use crate::study::Timing;

/// A case is run again while its runs took less than this in all (s) ...
pub const REPEAT_UNTIL_S: f64 = 2.0;
/// ... at most this often; the fastest run's wall time is kept.
pub const MAX_REPEATS: usize = 5;

/// The work-precision study.
pub struct WorkPrecision;

crate::five_part_study!(
    WorkPrecision,
    name: "work-precision",
    title: "Work-precision: error against wall time, FLIP (three inverses) and PPM",
    paper: false,
    timing: Timing::Alone { repeat_until_s: REPEAT_UNTIL_S, max_repeats: MAX_REPEATS },
);
