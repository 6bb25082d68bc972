//! Linear solvers: sparse symmetric positive-definite systems with a fixed pattern (faer's
//! pattern builder and sparse Cholesky; the symbolic factorisation is computed once and every
//! buffer is allocated up front), and faer's Jacobi-preconditioned conjugate gradients for
//! matrix-free operators.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::matrix_free::conjugate_gradient::{conjugate_gradient_scratch, CgError, CgParams};
use faer::matrix_free::{InitialGuessStatus, LinOp, Precond};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{Pair, SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, MatRef, Par, Side};
use std::sync::Mutex;

/// Lower triangle of a symmetric sparsity pattern in compressed-column form, built by faer.
#[derive(Clone, Debug)]
pub struct Pattern {
    symbolic: SymbolicSparseColMat<usize>,
}

impl Pattern {
    /// Pattern from a list of `(row, col)` entries; each pair is stored in the lower triangle,
    /// duplicates are merged, and every diagonal entry is present.
    pub fn from_entries(n: usize, entries: impl IntoIterator<Item = (usize, usize)>) -> Pattern {
        let mut pairs: Vec<Pair<usize, usize>> = (0..n).map(|d| Pair::new(d, d)).collect();
        pairs.extend(entries.into_iter().map(|(r, c)| if r >= c { Pair::new(r, c) } else { Pair::new(c, r) }));
        let (symbolic, _) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs).expect("pattern indices in range");
        Pattern { symbolic }
    }

    /// Position of entry `(row, col)` (either triangle) in the value array.
    pub fn position(&self, row: usize, col: usize) -> usize {
        let (r, c) = if row >= col { (row, col) } else { (col, row) };
        let range = self.symbolic.col_range(c);
        let rows = &self.symbolic.row_idx()[range.clone()];
        range.start + rows.binary_search(&r).expect("entry in pattern")
    }

    pub fn dim(&self) -> usize {
        self.symbolic.ncols()
    }

    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }

    /// y = A x for the symmetric matrix whose lower triangle holds `values`.
    pub fn apply(&self, values: &[f64], x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        let (col_ptr, row_idx) = (self.symbolic.col_ptr(), self.symbolic.row_idx());
        for c in 0..self.dim() {
            let mut yc = 0.0;
            for k in col_ptr[c]..col_ptr[c + 1] {
                let (r, a) = (row_idx[k], values[k]);
                if r != c {
                    y[r] += a * x[c];
                    yc += a * x[r];
                } else {
                    yc += a * x[c];
                }
            }
            y[c] += yc;
        }
    }
}

/// Failure of a direct factorisation: the matrix was not numerically positive definite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotPositiveDefinite;

/// Sparse SPD system `A x = b` with fixed pattern, refactorised when its values change.
pub struct SparseCholesky {
    pattern: Pattern,
    symbolic: SymbolicCholesky<usize>,
    /// Values of A (lower triangle, in pattern order).
    pub values: Vec<f64>,
    factor: Vec<f64>,
    factor_stack: MemBuffer,
    solve_stack: MemBuffer,
    factored: bool,
}

impl SparseCholesky {
    pub fn new(pattern: Pattern) -> SparseCholesky {
        // faer's supernodal factorisation at every size: its heuristic picks the simplicial one
        // below ~100^2 cells, where the supernodal one is faster (pressure system at 64 x 32,
        // callgrind: 21.4 M -> 9.5 M instructions per numeric factorisation; at 64^2 on a busy
        // machine 12 ms -> 2.4 ms per assembly + factorisation + solve). From 128^2 up faer
        // already chooses it.
        let params =
            CholeskySymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL, ..Default::default() };
        let symbolic =
            factorize_symbolic_cholesky(pattern.symbolic.as_ref(), Side::Lower, Default::default(), params).expect("symbolic Cholesky");
        let factor = vec![0.0; symbolic.len_val()];
        let factor_stack = MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()));
        let solve_stack = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let values = vec![0.0; pattern.nnz()];
        SparseCholesky { pattern, symbolic, values, factor, factor_stack, solve_stack, factored: false }
    }

    pub fn pattern(&self) -> &Pattern {
        &self.pattern
    }

    pub fn dim(&self) -> usize {
        self.pattern.dim()
    }

    /// Numeric factorisation of the current values (sequential, so that results do not depend
    /// on the number of threads).
    pub fn factorize(&mut self) -> Result<(), NotPositiveDefinite> {
        let a = SparseColMatRef::new(self.pattern.symbolic.as_ref(), &self.values);
        let stack = MemStack::new(&mut self.factor_stack);
        let r = self.symbolic.factorize_numeric_llt::<f64>(
            &mut self.factor,
            a,
            Side::Lower,
            LltRegularization::default(),
            Par::Seq,
            stack,
            Default::default(),
        );
        self.factored = r.is_ok();
        r.map(|_| ()).map_err(|_| NotPositiveDefinite)
    }

    /// Solve in place with the current factorisation.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        assert!(self.factored, "solve before factorisation");
        let n = rhs.len();
        let mat = MatMut::from_column_major_slice_mut(rhs, n, 1);
        let llt = LltRef::new(&self.symbolic, &self.factor);
        llt.solve_in_place_with_conj(Conj::No, mat, Par::Seq, MemStack::new(&mut self.solve_stack));
    }

    /// y = A x with the stored values (both triangles).
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        self.pattern.apply(&self.values, x, y);
    }
}

/// Result of a conjugate-gradient solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CgReport {
    pub iterations: usize,
    pub relative_residual: f64,
    pub converged: bool,
}

/// Buffers for [`conjugate_gradient`].
#[derive(Default)]
pub struct CgScratch {
    inverse_diagonal: Vec<f64>,
    residual: Vec<f64>,
    stack: Option<(usize, MemBuffer)>,
}

impl std::fmt::Debug for CgScratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CgScratch").field("n", &self.inverse_diagonal.len()).finish()
    }
}

/// The one column of a faer vector as a slice.
fn column(m: MatRef<'_, f64>) -> &[f64] {
    m.col(0).try_as_col_major().expect("contiguous column").as_slice()
}

fn column_mut(m: MatMut<'_, f64>) -> &mut [f64] {
    m.col_mut(0).try_as_col_major_mut().expect("contiguous column").as_slice_mut()
}

/// y = A x of a matrix-free operator.
pub type Apply<'a> = dyn FnMut(&[f64], &mut [f64]) + Send + 'a;

/// A matrix-free operator `apply(x, y)`: y = A x, for faer's conjugate gradients (which need
/// a shared reference; the lock is taken once per product).
struct FnOperator<'a> {
    n: usize,
    apply: Mutex<&'a mut Apply<'a>>,
}

impl std::fmt::Debug for FnOperator<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FnOperator").field("n", &self.n).finish()
    }
}

impl LinOp<f64> for FnOperator<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        let mut apply = self.apply.lock().expect("operator lock");
        (*apply)(column(rhs), column_mut(out));
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack);
    }
}

/// Diagonal (Jacobi) preconditioner z = D^-1 r.
#[derive(Debug)]
struct Jacobi<'a> {
    inverse: &'a [f64],
}

impl LinOp<f64> for Jacobi<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.inverse.len()
    }
    fn ncols(&self) -> usize {
        self.inverse.len()
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        for ((z, r), d) in column_mut(out).iter_mut().zip(column(rhs)).zip(self.inverse) {
            *z = r * d;
        }
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack);
    }
}

impl Precond<f64> for Jacobi<'_> {}

/// Jacobi-preconditioned conjugate gradients (faer's) for a symmetric positive (semi-)definite
/// operator `apply(x, y)`: y = A x. `x` holds the initial guess and receives the solution.
/// Consistent singular systems converge to a solution in the range of A when x starts there.
/// Entries of `diagonal` that are not positive (rows no particle reaches) are not scaled.
pub fn conjugate_gradient(
    apply: &mut Apply<'_>,
    diagonal: &[f64],
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    max_iter: usize,
    s: &mut CgScratch,
) -> CgReport {
    let n = b.len();
    s.inverse_diagonal.clear();
    s.inverse_diagonal.extend(diagonal.iter().map(|&d| if d > 0.0 { 1.0 / d } else { 1.0 }));
    let op = FnOperator { n, apply: Mutex::new(apply) };
    let precond = Jacobi { inverse: &s.inverse_diagonal };
    if s.stack.as_ref().is_none_or(|(m, _)| *m != n) {
        s.stack = Some((n, MemBuffer::new(conjugate_gradient_scratch(&precond, &op, 1, Par::Seq))));
    }
    let stack = &mut s.stack.as_mut().expect("CG stack").1;
    let params = CgParams {
        initial_guess: InitialGuessStatus::MaybeNonZero,
        abs_tolerance: 0.0,
        rel_tolerance: tol,
        max_iters: max_iter,
        ..Default::default()
    };
    let mut iterations = 0;
    let out = MatMut::from_column_major_slice_mut(x, n, 1);
    let rhs = MatRef::from_column_major_slice(b, n, 1);
    let result = faer::matrix_free::conjugate_gradient::conjugate_gradient(
        out,
        &precond,
        &op,
        rhs,
        params,
        |_| iterations += 1,
        Par::Seq,
        MemStack::new(stack),
    );
    match result {
        Ok(info) => CgReport { iterations: info.iter_count, relative_residual: info.rel_residual, converged: true },
        Err(CgError::NoConvergence { rel_residual, .. }) => CgReport { iterations, relative_residual: rel_residual, converged: false },
        // A search direction of zero curvature: the iteration stops where it is (a consistent
        // singular system that has converged, or an operator that is not definite).
        Err(_) => {
            s.residual.resize(n, 0.0);
            let apply = op.apply.into_inner().expect("operator lock");
            apply(x, &mut s.residual);
            let bnorm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
            let rnorm = s.residual.iter().zip(b).map(|(ax, b)| (b - ax) * (b - ax)).sum::<f64>().sqrt();
            let relative_residual = if bnorm > 0.0 { rnorm / bnorm } else { 0.0 };
            CgReport { iterations, relative_residual, converged: relative_residual <= tol }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laplacian(n: usize, shift: f64) -> SparseCholesky {
        let entries: Vec<(usize, usize)> = (1..n).map(|i| (i, i - 1)).collect();
        let mut s = SparseCholesky::new(Pattern::from_entries(n, entries));
        for i in 0..n {
            let d = s.pattern().position(i, i);
            s.values[d] = 2.0 + shift;
            if i > 0 {
                let o = s.pattern().position(i, i - 1);
                s.values[o] = -1.0;
            }
        }
        s
    }

    #[test]
    fn cholesky_solves_laplacian() {
        let n = 50;
        let mut s = laplacian(n, 0.5);
        s.factorize().unwrap();
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
        let mut b = vec![0.0; n];
        s.apply(&x, &mut b);
        s.solve_in_place(&mut b);
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-13);
        }
    }

    #[test]
    fn pattern_merges_duplicates_and_keeps_the_diagonal() {
        let p = Pattern::from_entries(4, [(0, 2), (2, 0), (3, 1), (1, 3), (3, 1)]);
        assert_eq!(p.nnz(), 4 + 2);
        assert_eq!(p.position(0, 2), p.position(2, 0));
        assert_ne!(p.position(3, 1), p.position(3, 3));
    }

    #[test]
    fn conjugate_gradient_solves_a_matrix_free_laplacian() {
        let n = 200;
        let s = laplacian(n, 1e-3);
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.05).cos()).collect();
        let mut b = vec![0.0; n];
        s.apply(&x, &mut b);
        let diag = vec![2.0 + 1e-3; n];
        let mut y = vec![0.0; n];
        let mut apply = |u: &[f64], v: &mut [f64]| s.apply(u, v);
        let report = conjugate_gradient(&mut apply, &diag, &b, &mut y, 1e-12, 10 * n, &mut CgScratch::default());
        assert!(report.converged && report.relative_residual <= 1e-12, "{report:?}");
        // Exact arithmetic needs n iterations at most for n distinct eigenvalues.
        assert!(report.iterations <= n, "{report:?}");
        let err = x.iter().zip(&y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-6, "error {err:e}");
    }
}
