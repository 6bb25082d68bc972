//! `diffusion`: the effective magnetic Reynolds number of each method (Sec. IV.A, Eqs. 26-29;
//! Sec. IV.B; Sec. V), by two independent procedures, as a function of the Courant number and
//! the mesh.
//!
//! (a) The paper's: the physical eta that doubles the growth rate of the nearly stable
//!     Rayleigh-Taylor mode ((kA)^2/kg = 0.60, 30 x 15 and 60 x 30), and the eta at which FLIP
//!     with the exact inverse grows as fast as the lumped FLIP without resistivity. The flow of
//!     a linear mode is set by its arbitrary amplitude, so the speed is the Alfven speed:
//!     Rm = A lambda / eta, grid Rm = A dy / eta, C = A dt / dy (A^2 = B^2 / rho_mean).
//!     Table I row 4 ((kA)^2/kg = 0.62) with the lumped, series and exact inverses.
//! (b) A resistive ladder on a scene whose resistive damping is known: a shear Alfven wave
//!     (B0 = 1 along x, rho = 1, perturbation u_z, B_z, amplitude 1e-4, one wavelength in a
//!     periodic box of N x 4 cells, no viscosity) carried through the grid by a uniform flow U
//!     along k, so that C = U dt / dx. The coupled u_z and B_z decay at eta k^2 / 2; the damping
//!     of the eta = 0 run gives eta_num = 2 gamma / k^2 and grid Rm = U dx / eta_num, and runs at
//!     physical Rm = U lambda / eta = 30 ... 3000 check that the physical resistivity adds to it.
//!     The same runs measure the wave's phase speed: the lumped inverse's double interpolation
//!     (Eqs. 26-28) multiplies each step's change of M by a smoothing symbol W_B = 1 - c_B (k dx)^2,
//!     which slows the wave by sqrt(W_B) against the exact inverse; c_B is the coefficient of
//!     Eq. 28 (the paper's 1/16) and C / c_B the grid Rm of Eq. 29 that it implies.
//!
//! Every run has a fixed time step (`method.dt`), so that C is exactly the value plotted.

mod analysis;
mod figures;
mod plan;
mod report;
mod run;

pub use analysis::Findings;
pub use plan::{Case, Method};
pub use run::CaseResult;

/// The diffusion study.
pub struct Diffusion;

crate::five_part_study!(
    Diffusion,
    name: "diffusion",
    title: "Effective magnetic Reynolds number against the Courant number (Eqs. 26-29, Sec. IV.B, Sec. V)",
    paper: false,
);
