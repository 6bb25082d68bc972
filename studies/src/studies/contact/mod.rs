//! `contact`: the magnetic contact discontinuity of Sec. IV.A (Figs. 1-4), FLIP beside PPM;
//! the worked example of the five-part study (see `crate::study`).
//!
//! A sharp B_z = +-b0 profile is carried along y at u = 8 through a 10 x 50 box (walls in x,
//! periodic y) for two transits. The runs: ideal and resistive (eta = 8/30, grid Rm = u dx /
//! eta = 30) for both methods, and the ideal problem at u = 16 (same sound speed) to test
//! Galilean invariance. Delta_B (Eq. 37, history column `delta_b`) measures the diffusion of
//! the contact: it oscillates with the cell-crossing period as the zero of B_z moves between
//! cell centre and cell edge, so means are taken over whole periods or whole transits.

mod analysis;
mod figures;
mod plan;
mod report;
mod run;

pub use analysis::{Findings, Measure, MethodFindings, Readings};
pub use plan::{Case, Method};
pub use run::CaseResult;

/// The contact study.
pub struct Contact;

crate::five_part_study!(
    Contact,
    name: "contact",
    title: "Magnetic contact discontinuity (Sec. IV.A, Figs. 1-4)",
    paper: true,
);
