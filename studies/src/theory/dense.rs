//! Dense eigenvalues of the mode operators, by faer (its blocked Hessenberg
//! QR is robust where the step map has many equal eigenvalues).

use super::column::{Mat, C64};

fn to_faer(m: &Mat) -> faer::Mat<C64> {
    faer::Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn from_faer(m: faer::MatRef<'_, C64>) -> Mat {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// faer's dense decompositions read its global parallelism, which its rayon feature (on for
/// the pressure factorisation, with an explicit `Par`) sets to the pool: run them on one thread,
/// so that the theory's bits do not depend on the pool.
fn sequential() {
    faer::set_global_parallelism(faer::Par::Seq);
}

/// Eigenvalues and eigenvectors (columns) of a square matrix.
pub fn eigen(m: &Mat) -> (Vec<C64>, Mat) {
    sequential();
    let e = to_faer(m).eigen().expect("eigendecomposition of the step map");
    let values = e.S().column_vector().iter().copied().collect();
    (values, from_faer(e.U()))
}

/// Eigenvalues of a square matrix.
pub fn eigenvalues(m: &Mat) -> Vec<C64> {
    sequential();
    to_faer(m).eigenvalues().expect("eigenvalues of the step map")
}
