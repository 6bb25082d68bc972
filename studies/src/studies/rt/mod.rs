//! `rt`: the magnetic Rayleigh-Taylor instability of Sec. IV.B (Table I, Figs. 5-8), FLIP
//! beside PPM.
//!
//! Units with sqrt(kg) = 1 (k = 1, g = 1: the domain is 4 pi x 2 pi, one wavelength across y).
//! Table I: growth rates fitted from the enstrophy (Eq. 38: the growth rate of sqrt(enstrophy))
//! in the linear phase for (kA)^2/kg = 0, 0.1675, 0.60, 0.62, against Chandrasekhar's
//! gamma^2/kg = A_t - (kA)^2/kg with k and with the discrete k' = sin(k dy/2)/(dy/2) in the
//! magnetic term; the same from the kinetic energy; FLIP, PPM, the Lagrangean mesh without any
//! remap, and (full plan) FLIP with the exact inverse; a resolution study of rows 1-2.
//! Figs. 5-8: heavy-fluid particles over field lines (contours of A_z) at kAt = 0, 4.67, and on
//! the Eulerian and the Lagrangean mesh at kAt = 2.8, for (kA)^2/kg = 0.262 (kA = 0.512).
//! Energy error: (E_tot - E_tot(0)) / (E_mag - E_mag(0)). Numerical resistivity: the physical
//! eta that doubles the growth rate of the 0.60 case, as magnetic Reynolds numbers.

mod analysis;
mod figures;
mod plan;
mod report;
mod run;

pub use analysis::{Findings, Fit, Resolution, TableRow};
pub use plan::{Case, Purpose, Variant};
pub use run::{CaseResult, Frame};

/// The rt study.
pub struct Rt;

crate::five_part_study!(
    Rt,
    name: "rt",
    title: "Magnetic Rayleigh-Taylor instability (Sec. IV.B, Table I, Figs. 5-8)",
    paper: true,
);
