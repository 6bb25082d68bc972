//! flipmhd: the shared core of a harness that sets Brackbill's FLIP-MHD particle-in-cell
//! method beside a PPM-style Eulerian remap, both driven by one Lagrangean MHD phase
//! (J. U. Brackbill, "FLIP MHD: a particle-in-cell method for magnetohydrodynamics",
//! J. Comput. Phys. 96, 163, 1991). Equation numbers in comments are the paper's.
//!
//! One step follows the paper's four (Sec. III.A): particles -> grid and the projection,
//! the Lagrangean phase, grid -> particles, convection; a back end in `methods/` (a
//! [`backend::Backend`]) does steps 1, 3 and 4 its own way, the core the rest.

pub mod backend;
pub mod checkpoint;
pub mod diagnostics;
pub mod error;
pub mod initial;
pub mod lagrangean;
pub mod mesh;
pub mod operators;
pub mod output;
pub mod parallel;
pub mod physics;
pub mod projection;
pub mod quadrature;
pub mod scene;
pub mod simulation;
pub mod solvers;
pub mod state;
