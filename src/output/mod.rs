//! Output: figures, atomic writes, the files of a run and their VTK versions.

pub mod atomic;
pub mod figures;
pub mod run;
pub mod vtk;
