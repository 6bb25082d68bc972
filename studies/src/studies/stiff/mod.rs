//! `stiff`: a stability map. Each stiff or extreme case runs with both methods and is reported
//! as completed or stopped (with the detector's message), with its conservation errors,
//! divergence and time steps: low Mach numbers (implicit pressure), low plasma beta (explicit
//! tension), large density contrast across a Rayleigh-Taylor interface, a cold plasma whose
//! internal energy is 1e-6 of the magnetic energy (where the Eq. 36 correction can drive
//! particle internal energies negative: counted), FLIP and PPM at material Courant numbers 1
//! and 2, and the Sod and Brio-Wu shock tubes against their exact or reference solutions with
//! the bulk artificial viscosity.

mod analysis;
mod figures;
mod plan;
mod report;
mod run;

pub use analysis::{Findings, Row};
pub use plan::{Case, Family, Method};
pub use run::CaseResult;

/// The stiff-case study.
pub struct Stiff;

crate::five_part_study!(
    Stiff,
    name: "stiff",
    title: "Stiff and extreme cases: a stability map of FLIP and PPM",
    paper: false,
);
