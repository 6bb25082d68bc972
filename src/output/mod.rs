//! Output: figures, atomic writes, the files of a run and their VTK versions, room for them.

pub mod atomic;
pub mod figures;
pub mod run;
pub mod space;
pub mod vtk;
