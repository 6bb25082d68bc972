//! Conjugate gradients preconditioned with a symmetric multicolour Gauss-Seidel sweep, for
//! symmetric positive-definite systems on a logically rectangular grid of cells whose unknowns
//! couple to their 8 neighbours (the implicit pressure).
//!
//! Where the matrix is diagonally dominant (the pressure system below an acoustic Courant
//! number of about 0.4, where it is nearly K'^-1), the sweep alone is a close inverse: the
//! iteration reaches round-off in a few sweeps, with no factorisation, and each colour's rows
//! are updated in parallel without changing a bit. Where it is not, a factor is the better
//! preconditioner; an aggregation multigrid cycle built on these sweeps was measured and
//! dropped there (at low Mach number 10-14 times slower than factorising, notes in the commit
//! log of branch wt/multigrid-experiment).

use super::{faer_cg, Apply, CgReport, FnOperator, Pattern};
use crate::parallel;
use faer::dyn_stack::MemBuffer;
use faer::matrix_free::conjugate_gradient::conjugate_gradient_scratch;
use faer::Par;
use std::sync::Mutex;

/// Loops over fewer rows than this run on one thread (the same arithmetic either way).
const PARALLEL_ROWS: usize = 4096;

/// Entries of a row away from the walls (a cell and its 8 neighbours).
const VALUES_A_ROW: usize = 9;

/// The grid of the unknowns: cell `i + extent[0] j`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub extent: [usize; 2],
    pub periodic: [bool; 2],
}

impl Grid {
    /// Colour of cell `ij` such that cells of one colour never couple: the parity along each
    /// axis, and a third class for the last cell of an odd periodic axis (it neighbours cell 0).
    fn colour(&self, ij: [usize; 2]) -> usize {
        let axis = |d: usize| {
            let n = self.extent[d];
            if self.periodic[d] && n % 2 == 1 && n > 1 && ij[d] == n - 1 {
                2
            } else {
                ij[d] % 2
            }
        };
        axis(0) + 3 * axis(1)
    }
}

/// The matrix in full row storage, each row's diagonal first, refilled from the lower triangle
/// before each solve.
pub struct GaussSeidel {
    row_ptr: Vec<usize>,
    col: Vec<u32>,
    /// Position of each entry in the lower-triangle values of the pattern.
    source: Vec<u32>,
    values: Vec<f64>,
    inverse_diagonal: Vec<f64>,
    /// Rows by colour.
    colours: Vec<Vec<u32>>,
    /// Scratch of faer's conjugate gradients (allocated by the first solve).
    cg_stack: Option<MemBuffer>,
}

impl GaussSeidel {
    /// The sweep of the symmetric matrix whose lower triangle `pattern` holds, on `grid`.
    pub fn new(pattern: &Pattern, grid: Grid) -> GaussSeidel {
        let n = pattern.dim();
        assert_eq!(n, grid.extent[0] * grid.extent[1], "grid and pattern disagree");
        let (col_ptr, row_idx) = (pattern.symbolic.col_ptr(), pattern.symbolic.row_idx());
        let mut rows = vec![Vec::new(); n];
        for c in 0..n {
            for k in col_ptr[c]..col_ptr[c + 1] {
                let r = row_idx[k];
                rows[r].push((c as u32, k as u32));
                if r != c {
                    rows[c].push((r as u32, k as u32));
                }
            }
        }
        let (mut row_ptr, mut col, mut source) = (vec![0], Vec::new(), Vec::new());
        for (r, mut entries) in rows.into_iter().enumerate() {
            entries.sort_unstable_by_key(|&(c, _)| (c as usize != r, c));
            col.extend(entries.iter().map(|e| e.0));
            source.extend(entries.iter().map(|e| e.1));
            row_ptr.push(col.len());
        }
        let mut colours = vec![Vec::new(); 9];
        for r in 0..n {
            colours[grid.colour([r % grid.extent[0], r / grid.extent[0]])].push(r as u32);
        }
        colours.retain(|c| !c.is_empty());
        let independent = (0..n).all(|r| {
            let colour = grid.colour([r % grid.extent[0], r / grid.extent[0]]);
            let neighbours = &col[row_ptr[r] + 1..row_ptr[r + 1]];
            neighbours.iter().all(|&c| grid.colour([c as usize % grid.extent[0], c as usize / grid.extent[0]]) != colour)
        });
        assert!(independent, "the pattern couples cells beyond their 8 neighbours");
        let values = vec![0.0; col.len()];
        GaussSeidel { row_ptr, col, source, values, inverse_diagonal: vec![0.0; n], colours, cg_stack: None }
    }

    /// The largest off-diagonal absolute row sum relative to the diagonal of the matrix with
    /// these lower-triangle values (in the pattern's order), read where they are.
    pub fn dominance(&self, lower: &[f64]) -> f64 {
        let (row_ptr, source) = (&self.row_ptr, &self.source);
        // A maximum does not depend on the order of evaluation: the same bits either way.
        parallel::max_over(row_ptr.len() - 1, PARALLEL_ROWS, |r| {
            let entries = &source[row_ptr[r]..row_ptr[r + 1]];
            let off: f64 = entries[1..].iter().map(|&e| lower[e as usize].abs()).sum();
            off / lower[entries[0] as usize]
        })
    }

    /// Take the matrix from its lower-triangle values (in the pattern's order).
    pub fn take(&mut self, lower: &[f64]) {
        parallel::for_each_indexed(&mut self.values, VALUES_A_ROW * PARALLEL_ROWS, |(k, v)| *v = lower[self.source[k] as usize]);
        let (row_ptr, values) = (&self.row_ptr, &self.values);
        parallel::for_each_indexed(&mut self.inverse_diagonal, PARALLEL_ROWS, |(r, inverse)| *inverse = 1.0 / values[row_ptr[r]]);
    }

    /// The sum over the off-diagonal entries of row r of a_rc x_c, x_c = `x(c)`.
    #[inline(always)]
    fn off_diagonal(&self, r: usize, x: impl Fn(usize) -> f64) -> f64 {
        let entries = self.row_ptr[r] + 1..self.row_ptr[r + 1];
        let mut s = 0.0;
        for (&c, &a) in self.col[entries.clone()].iter().zip(&self.values[entries]) {
            s += a * x(c as usize);
        }
        s
    }

    /// y = A x.
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let row = |(r, y): (usize, &mut f64)| *y = self.values[self.row_ptr[r]] * x[r] + self.off_diagonal(r, |c| x[c]);
        parallel::for_each_indexed(y, PARALLEL_ROWS, row);
    }

    /// One Gauss-Seidel sweep of A x = b over the colours in order (`forward`) or in reverse:
    /// the rows of a colour do not couple, so each colour is updated at once.
    fn sweep(&self, b: &[f64], x: &mut [f64], forward: bool) {
        let n = self.colours.len();
        let (inverse, x) = (&self.inverse_diagonal, SharedRow(x.as_mut_ptr()));
        for k in 0..n {
            let rows = &self.colours[if forward { k } else { n - 1 - k }];
            let relax = |&r: &u32| {
                let r = r as usize;
                // SAFETY: the columns are rows of the system (from its pattern), below x's
                // length; the other rows of this colour, written concurrently, are not among
                // the columns of row r (checked in `new`).
                let sum = self.off_diagonal(r, |c| unsafe { *x.ptr().add(c) });
                unsafe { *x.ptr().add(r) = (b[r] - sum) * inverse[r] };
            };
            parallel::for_each(rows, PARALLEL_ROWS, relax);
        }
    }

    /// z = B r: a forward and a backward sweep from zero (symmetric, so conjugate gradients
    /// may use it).
    fn precondition(&self, r: &[f64], z: &mut [f64]) {
        z.fill(0.0);
        self.sweep(r, z, true);
        self.sweep(r, z, false);
    }

    /// Solve A x = b for the matrix of the last [`Self::take`] by conjugate gradients
    /// preconditioned with the symmetric sweep, from the guess in `x` until
    /// ||b - A x|| <= tol ||b|| or `max_iter` iterations.
    pub fn solve(&mut self, b: &[f64], x: &mut [f64], tol: f64, max_iter: usize) -> CgReport {
        let n = b.len();
        let mut stack = self.cg_stack.take();
        let report = {
            let this = &*self;
            let (product, sweeps): (&mut Apply<'_>, &mut Apply<'_>) = (&mut |x, y| this.apply(x, y), &mut |r, z| this.precondition(r, z));
            let (op, precond) = (FnOperator { n, apply: Mutex::new(product) }, FnOperator { n, apply: Mutex::new(sweeps) });
            let stack = stack.get_or_insert_with(|| MemBuffer::new(conjugate_gradient_scratch(&precond, &op, 1, Par::Seq)));
            faer_cg(&precond, &op, b, x, tol, max_iter, stack)
        };
        self.cg_stack = stack;
        report.unwrap_or_else(|iterations| CgReport { iterations, relative_residual: f64::NAN, converged: false })
    }
}

/// The unknowns shared by the workers of one colour (see [`GaussSeidel::sweep`]).
#[derive(Clone, Copy)]
struct SharedRow(*mut f64);
// SAFETY: the workers of a colour write disjoint rows and read only rows of other colours.
unsafe impl Send for SharedRow {}
unsafe impl Sync for SharedRow {}

impl SharedRow {
    fn ptr(&self) -> *mut f64 {
        self.0
    }
}
