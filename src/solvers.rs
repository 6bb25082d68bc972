//! Linear solvers: sparse symmetric positive-definite systems with a fixed pattern (faer's
//! pattern builder and sparse Cholesky; the symbolic factorisation is computed once and every
//! buffer is allocated up front), and faer's Jacobi-preconditioned conjugate gradients for
//! matrix-free operators.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::matrix_free::conjugate_gradient::{conjugate_gradient_scratch, CgError, CgParams};
use faer::matrix_free::{InitialGuessStatus, LinOp, Precond};
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{Pair, SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, MatRef, Par, Side};
use rayon::prelude::*;
use std::sync::Mutex;

pub mod gauss_seidel;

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

/// Elimination order of the points of an `extent[0] x extent[1]` grid (point `i + extent[0] j`)
/// whose points couple to their 8 neighbours, across `periodic` axes too: nested dissection
/// (George 1973) with lines of points as separators. A box is cut across its longer side by the
/// middle line, or by two lines if it wraps around a periodic axis; both halves are ordered
/// first, then the separator; boxes of at most `DISSECTION_LEAF` points are ordered row by row.
pub fn grid_dissection(extent: [usize; 2], periodic: [bool; 2]) -> Vec<usize> {
    let mut order = Vec::with_capacity(extent[0] * extent[1]);
    dissect(GridBox { lo: [0, 0], len: extent, wrap: periodic }, extent[0], &mut order);
    order
}

/// [`grid_dissection`] for a grid whose `couplings` join points of one colour (the parity of
/// i + j) and seldom two of different colours (the red and the black cells of a square-celled
/// mesh, coupled only along walls): the red points, the black ones, then every point coupled
/// across the colours, each in the dissection's order. The two colours' separators are half
/// as long, and without couplings across the colours they are two independent pieces. Where
/// most points couple across, the plain dissection.
pub fn colour_dissection(extent: [usize; 2], periodic: [bool; 2], couplings: impl IntoIterator<Item = (usize, usize)>) -> Vec<usize> {
    let n = extent[0] * extent[1];
    let colour = |p: usize| (p % extent[0] + p / extent[0]) % 2;
    let mut across = vec![false; n];
    for (a, b) in couplings {
        if colour(a) != colour(b) {
            across[a] = true;
            across[b] = true;
        }
    }
    let order = grid_dissection(extent, periodic);
    if 2 * across.iter().filter(|&&a| a).count() > n {
        return order;
    }
    let class = |p: usize| if across[p] { 2 } else { colour(p) };
    (0..3).flat_map(|k| order.iter().copied().filter(move |&p| class(p) == k)).collect()
}

/// Largest box that [`grid_dissection`] does not cut.
const DISSECTION_LEAF: usize = 16;

/// A box of grid points; `wrap[d]` when it spans a periodic axis `d` whole.
#[derive(Clone, Copy)]
struct GridBox {
    lo: [usize; 2],
    len: [usize; 2],
    wrap: [bool; 2],
}

impl GridBox {
    /// The sub-box of the lines `from..to` along axis `d` (no longer wrapping there).
    fn lines(self, d: usize, from: usize, to: usize) -> GridBox {
        let mut b = self;
        b.lo[d] += from;
        b.len[d] = to - from;
        b.wrap[d] = false;
        b
    }

    fn push_rows(self, nx: usize, order: &mut Vec<usize>) {
        for j in self.lo[1]..self.lo[1] + self.len[1] {
            order.extend((self.lo[0]..self.lo[0] + self.len[0]).map(|i| i + nx * j));
        }
    }
}

fn dissect(b: GridBox, nx: usize, order: &mut Vec<usize>) {
    // A line separates a box of at least 3 lines; a wrapping box needs two lines and 4.
    let cuttable = |d: usize| b.len[d] >= if b.wrap[d] { 4 } else { 3 };
    // Cut across the side that halves best: a wrapping side counts half (two lines).
    let reach = |d: usize| if cuttable(d) { b.len[d] / if b.wrap[d] { 2 } else { 1 } } else { 0 };
    let d = if reach(1) > reach(0) || (reach(1) == reach(0) && b.wrap[1]) { 1 } else { 0 };
    if b.len[0] * b.len[1] <= DISSECTION_LEAF || !cuttable(d) {
        b.push_rows(nx, order);
        return;
    }
    let (n, mid) = (b.len[d], b.len[d] / 2);
    if b.wrap[d] {
        dissect(b.lines(d, 1, mid), nx, order);
        dissect(b.lines(d, mid + 1, n), nx, order);
        b.lines(d, 0, 1).push_rows(nx, order);
    } else {
        dissect(b.lines(d, 0, mid), nx, order);
        dissect(b.lines(d, mid + 1, n), nx, order);
    }
    b.lines(d, mid, mid + 1).push_rows(nx, order);
}

/// Failure of a direct factorisation: the matrix was not numerically positive definite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotPositiveDefinite;

/// Sparse Cholesky factorisation of a symmetric positive-definite matrix with a fixed pattern.
/// Where the pattern's graph falls apart into independent pieces of at least [`SPLIT_MIN`]
/// unknowns (the red and the black cells of a square-celled Cartesian mesh), each piece is a
/// block with its own factor, and the blocks are factorised and solved on the rayon pool side
/// by side; the block structure depends only on the pattern, so the bits do not depend on the
/// thread count.
pub struct SparseCholesky {
    pattern: Pattern,
    /// Values of A (lower triangle, in pattern order).
    pub values: Vec<f64>,
    blocks: Vec<Block>,
    factored: bool,
    /// Values of A at the last numeric factorisation: the matrix the factor is of.
    factored_values: Vec<f64>,
    cg_stack: MemBuffer,
}

/// Independent pieces of the matrix smaller than this stay in one block: waking the pool for
/// tiny pieces costs more than it saves. The 50 x 50 eddy's projection (two pieces of about
/// 1250 vertices) takes 0.16-0.17 ms a step in two blocks on 2 threads against 0.22-0.24 ms in
/// one (PPM, three interleaved pairs), with the same bits.
pub const SPLIT_MIN: usize = 1024;

/// A diagonal block of the matrix, factorised on its own: local unknown k is `unknowns[k]`.
struct Block {
    unknowns: Vec<usize>,
    /// Position in the matrix's values of each of the block's values.
    positions: Vec<usize>,
    pattern: Pattern,
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    factor: Vec<f64>,
    factor_stack: MemBuffer,
    /// The block's right-hand side and triangular-solve scratch (the preconditioner is called
    /// through a shared reference).
    work: Mutex<Work>,
}

struct Work {
    rhs: Vec<f64>,
    stack: MemBuffer,
}

/// Size of a Cholesky factor: entries of L (diagonal included), the multiply-subtract
/// operations of its numeric factorisation (faer's count: sum over columns of c (c + 1) / 2 + c
/// for a column of c entries), and the number of supernodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactorSize {
    pub nnz: usize,
    pub flops: f64,
    pub supernodes: usize,
}

/// The connected components of a pattern's graph, each as its unknowns in ascending order,
/// ordered by their first unknown.
fn components(pattern: &Pattern) -> Vec<Vec<usize>> {
    let n = pattern.dim();
    let mut parent: Vec<usize> = (0..n).collect();
    let root = |parent: &mut Vec<usize>, mut v: usize| {
        while parent[v] != v {
            parent[v] = parent[parent[v]];
            v = parent[v];
        }
        v
    };
    let (col_ptr, row_idx) = (pattern.symbolic.col_ptr(), pattern.symbolic.row_idx());
    for c in 0..n {
        for &r in &row_idx[col_ptr[c]..col_ptr[c + 1]] {
            let (a, b) = (root(&mut parent, r), root(&mut parent, c));
            parent[a.max(b)] = a.min(b);
        }
    }
    let mut index = vec![usize::MAX; n];
    let mut pieces: Vec<Vec<usize>> = Vec::new();
    for v in 0..n {
        let r = root(&mut parent, v);
        if index[r] == usize::MAX {
            index[r] = pieces.len();
            pieces.push(Vec::new());
        }
        pieces[index[r]].push(v);
    }
    pieces
}

/// faer's supernodal symbolic factorisation in a given order, or its approximate minimum
/// degree for `None`.
fn symbolic_cholesky(pattern: &Pattern, order: Option<&[usize]>) -> SymbolicCholesky<usize> {
    // faer's supernodal factorisation at every size: its heuristic picks the simplicial one
    // below ~100^2 cells, where the supernodal one is faster (pressure system at 64 x 32,
    // callgrind: 21.4 M -> 9.5 M instructions per numeric factorisation; at 64^2 on a busy
    // machine 12 ms -> 2.4 ms per assembly + factorisation + solve). From 128^2 up faer
    // already chooses it.
    let params = CholeskySymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL, ..Default::default() };
    let inverse = order.map(|fwd| {
        let mut inv = vec![usize::MAX; fwd.len()];
        for (k, &i) in fwd.iter().enumerate() {
            inv[i] = k;
        }
        inv
    });
    let ordering = match (order, &inverse) {
        (Some(fwd), Some(inv)) => SymmetricOrdering::Custom(PermRef::new_checked(fwd, inv, pattern.dim())),
        _ => SymmetricOrdering::Amd,
    };
    factorize_symbolic_cholesky(pattern.symbolic.as_ref(), Side::Lower, ordering, params).expect("symbolic Cholesky")
}

impl Block {
    /// The block of the matrix `whole` on `unknowns` (ascending, closed under its couplings),
    /// eliminated in the order that `order` (of all the unknowns) gives them.
    fn new(whole: &Pattern, unknowns: Vec<usize>, order: Option<&[usize]>) -> Block {
        let mut local = vec![usize::MAX; whole.dim()];
        for (k, &u) in unknowns.iter().enumerate() {
            local[u] = k;
        }
        let (col_ptr, row_idx) = (whole.symbolic.col_ptr(), whole.symbolic.row_idx());
        let entries = || unknowns.iter().flat_map(|&c| (col_ptr[c]..col_ptr[c + 1]).map(move |k| (k, row_idx[k], c)));
        let pattern = Pattern::from_entries(unknowns.len(), entries().map(|(_, r, c)| (local[r], local[c])));
        let mut positions = vec![0; pattern.nnz()];
        for (k, r, c) in entries() {
            positions[pattern.position(local[r], local[c])] = k;
        }
        let order: Option<Vec<usize>> = order.map(|o| o.iter().filter(|&&u| local[u] != usize::MAX).map(|&u| local[u]).collect());
        let symbolic = symbolic_cholesky(&pattern, order.as_deref());
        let factor_stack = MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f64>(Par::rayon(0), Default::default()));
        let work = Work { rhs: vec![0.0; unknowns.len()], stack: MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq)) };
        Block {
            factor: vec![0.0; symbolic.len_val()],
            values: vec![0.0; pattern.nnz()],
            unknowns,
            positions,
            pattern,
            symbolic,
            factor_stack,
            work: Mutex::new(work),
        }
    }

    /// Numeric factorisation of the block of `values` (the whole matrix's), on the current pool.
    fn factorize(&mut self, values: &[f64]) -> Result<(), NotPositiveDefinite> {
        for (v, &k) in self.values.iter_mut().zip(&self.positions) {
            *v = values[k];
        }
        let par = Par::rayon(0);
        // The scratch was sized for the pool it was built on; a larger pool may need more.
        let need = self.symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default());
        if need.size_bytes() > self.factor_stack.len() {
            self.factor_stack = MemBuffer::new(need);
        }
        let a = SparseColMatRef::new(self.pattern.symbolic.as_ref(), &self.values);
        let stack = MemStack::new(&mut self.factor_stack);
        let r = self.symbolic.factorize_numeric_llt::<f64>(
            &mut self.factor,
            a,
            Side::Lower,
            LltRegularization::default(),
            par,
            stack,
            Default::default(),
        );
        r.map(|_| ()).map_err(|_| NotPositiveDefinite)
    }

    /// The block's part of A^-1 x into its own right-hand side (sequential: faer's parallel
    /// triangular solves change the bits with the thread count, notes/solvers.md).
    fn solve(&self, x: &[f64]) {
        let mut work = self.work.lock().expect("block lock");
        let Work { rhs, stack } = &mut *work;
        for (r, &u) in rhs.iter_mut().zip(&self.unknowns) {
            *r = x[u];
        }
        let n = rhs.len();
        let llt = LltRef::new(&self.symbolic, &self.factor);
        llt.solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(rhs, n, 1), Par::Seq, MemStack::new(stack));
    }

    /// The block's part of the last [`Self::solve`] into `x`.
    fn scatter(&self, x: &mut [f64]) {
        let work = self.work.lock().expect("block lock");
        for (r, &u) in work.rhs.iter().zip(&self.unknowns) {
            x[u] = *r;
        }
    }

    /// Entries of L in each column (diagonal included), and the number of supernodes.
    fn column_counts(&self) -> (Vec<usize>, usize) {
        let mut counts = vec![0usize; self.unknowns.len()];
        let supernodes = match self.symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(s) => {
                for k in 0..s.n_supernodes() {
                    let (begin, end) = (s.supernode_begin()[k], s.supernode_end()[k]);
                    let below = s.supernode(k).pattern().len();
                    for (t, c) in (begin..end).enumerate() {
                        counts[c] = end - begin - t + below;
                    }
                }
                s.n_supernodes()
            }
            SymbolicCholeskyRaw::Simplicial(s) => {
                let col_ptr = s.col_ptr();
                for (c, count) in counts.iter_mut().enumerate() {
                    *count = col_ptr[c + 1] - col_ptr[c];
                }
                0
            }
        };
        (counts, supernodes)
    }
}

impl SparseCholesky {
    /// Factorisation with a given elimination order (`order[k]` is the unknown eliminated k-th,
    /// a permutation of `0..n`), or faer's approximate minimum degree for `None`; each block
    /// keeps the order of its unknowns.
    pub fn with_order(pattern: Pattern, order: Option<&[usize]>) -> SparseCholesky {
        let mut pieces = components(&pattern);
        if pieces.len() == 1 || pieces.iter().any(|p| p.len() < SPLIT_MIN) {
            pieces = vec![(0..pattern.dim()).collect()];
        }
        let blocks: Vec<Block> = pieces.into_iter().map(|unknowns| Block::new(&pattern, unknowns, order)).collect();
        let values = vec![0.0; pattern.nnz()];
        let cg_stack = {
            let product: &mut Apply<'_> = &mut |x, y| pattern.apply(&values, x, y);
            let op = FnOperator { n: pattern.dim(), apply: Mutex::new(product) };
            let precond = FactorPreconditioner { blocks: &blocks, n: pattern.dim() };
            MemBuffer::new(conjugate_gradient_scratch(&precond, &op, 1, Par::Seq))
        };
        let factored_values = values.clone();
        SparseCholesky { pattern, values, blocks, factored: false, factored_values, cg_stack }
    }

    /// Entries, operations and supernodes of the factor (of every block).
    pub fn factor_size(&self) -> FactorSize {
        let mut size = FactorSize { nnz: 0, flops: 0.0, supernodes: 0 };
        for block in &self.blocks {
            let (counts, supernodes) = block.column_counts();
            size.nnz += counts.iter().sum::<usize>();
            size.flops += counts.iter().map(|&c| (c * (c + 1) / 2 + c) as f64).sum::<f64>();
            size.supernodes += supernodes;
        }
        size
    }

    /// The number of blocks factorised apart.
    pub fn blocks(&self) -> usize {
        self.blocks.len()
    }

    pub fn pattern(&self) -> &Pattern {
        &self.pattern
    }

    pub fn dim(&self) -> usize {
        self.pattern.dim()
    }

    /// Numeric factorisation of the current values, on the current rayon pool, the blocks side
    /// by side. faer splits the supernodes' dense updates by output block, so the bits do not
    /// depend on the thread count. Uniform flow, 2 threads, pressure phase per step: 256^2 and
    /// 512^2 unchanged, 1024^2 4.62-4.65 s sequential against 3.03-3.07 s (and 4.51 against
    /// 4.78 s on 1 thread).
    pub fn factorize(&mut self) -> Result<(), NotPositiveDefinite> {
        let values = &self.values;
        let r = if self.blocks.len() == 1 {
            self.blocks[0].factorize(values)
        } else {
            self.blocks.par_iter_mut().try_for_each(|b| b.factorize(values))
        };
        self.factored = r.is_ok();
        if self.factored {
            self.factored_values.copy_from_slice(&self.values);
        }
        r
    }

    /// The values of A that the current factor is of (`None` before a factorisation).
    pub fn factored_values(&self) -> Option<&[f64]> {
        self.factored.then_some(&self.factored_values[..])
    }

    /// Factorise the given values of A (as [`Self::factored_values`] returned them), which
    /// become the current values: the same factor, bit for bit, as when they were first factorised.
    pub fn factorize_values(&mut self, values: &[f64]) -> Result<(), NotPositiveDefinite> {
        self.values.copy_from_slice(values);
        self.factorize()
    }

    /// Solve A x = b for the current values of A by conjugate gradients (faer's) preconditioned
    /// with the last factorisation, of earlier values, from the guess in `x` until
    /// ||b - A x|| <= tol ||b|| or `max_iter` iterations. The iteration is sequential and the
    /// blocks' solves are each sequential, so the bits do not depend on the thread count.
    /// (Always a guess: faer 0.24.4's conjugate gradients leave their residual uninitialised
    /// for `InitialGuessStatus::Zero`.)
    pub fn solve_preconditioned(&mut self, b: &[f64], x: &mut [f64], tol: f64, max_iter: usize) -> CgReport {
        assert!(self.factored, "preconditioned solve before a factorisation");
        let n = b.len();
        let (pattern, values) = (&self.pattern, &self.values);
        let product: &mut Apply<'_> = &mut |x, y| pattern.apply(values, x, y);
        let op = FnOperator { n, apply: Mutex::new(product) };
        let precond = FactorPreconditioner { blocks: &self.blocks, n };
        faer_cg(&precond, &op, b, x, tol, max_iter, &mut self.cg_stack).unwrap_or_else(|iterations| CgReport {
            iterations,
            relative_residual: f64::NAN,
            converged: false,
        })
    }

    /// Solve in place with the current factorisation.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        assert!(self.factored, "solve before factorisation");
        solve_blocks(&self.blocks, rhs);
    }

    /// y = A x with the stored values (both triangles).
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        self.pattern.apply(&self.values, x, y);
    }
}

/// x <- A^-1 x with the blocks' factors, side by side on the pool.
fn solve_blocks(blocks: &[Block], x: &mut [f64]) {
    if blocks.len() == 1 {
        blocks[0].solve(x);
    } else {
        let x: &[f64] = x;
        blocks.par_iter().for_each(|b| b.solve(x));
    }
    for b in blocks {
        b.scatter(x);
    }
}

/// z = (L L^T)^-1 r with the blocks' Cholesky factors (of a nearby matrix), as faer's
/// preconditioner.
struct FactorPreconditioner<'a> {
    blocks: &'a [Block],
    n: usize,
}

impl std::fmt::Debug for FactorPreconditioner<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FactorPreconditioner").field("n", &self.n).field("blocks", &self.blocks.len()).finish()
    }
}

impl LinOp<f64> for FactorPreconditioner<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        out.copy_from(rhs);
        solve_blocks(self.blocks, column_mut(out));
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack);
    }
}

impl Precond<f64> for FactorPreconditioner<'_> {}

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

/// A matrix-free operator `apply(x, y)`: y = A x (or a preconditioner z = B r), for faer's
/// conjugate gradients (which need a shared reference; the lock is taken once per product).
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

impl Precond<f64> for FnOperator<'_> {}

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

/// faer's conjugate gradients from the guess in `x` to ||b - A x|| <= tol ||b|| or `max_iter`
/// iterations (sequential): the report, or the iterations done before a breakdown (a search
/// direction of zero curvature, or a preconditioner that is not definite).
fn faer_cg(
    precond: &impl Precond<f64>,
    op: &impl LinOp<f64>,
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    max_iter: usize,
    stack: &mut MemBuffer,
) -> Result<CgReport, usize> {
    let n = b.len();
    let params = CgParams {
        initial_guess: InitialGuessStatus::MaybeNonZero,
        abs_tolerance: 0.0,
        rel_tolerance: tol,
        max_iters: max_iter,
        ..Default::default()
    };
    let mut iterations = 0;
    let result = faer::matrix_free::conjugate_gradient::conjugate_gradient(
        MatMut::from_column_major_slice_mut(x, n, 1),
        precond,
        op,
        MatRef::from_column_major_slice(b, n, 1),
        params,
        |_| iterations += 1,
        Par::Seq,
        MemStack::new(stack),
    );
    match result {
        Ok(info) => Ok(CgReport { iterations: info.iter_count, relative_residual: info.rel_residual, converged: true }),
        Err(CgError::NoConvergence { rel_residual, .. }) => Ok(CgReport { iterations, relative_residual: rel_residual, converged: false }),
        Err(_) => Err(iterations),
    }
}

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
    match faer_cg(&precond, &op, b, x, tol, max_iter, stack) {
        Ok(report) => report,
        // A search direction of zero curvature: the iteration stops where it is (a consistent
        // singular system that has converged, or an operator that is not definite).
        Err(iterations) => {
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

    impl SparseCholesky {
        /// Every block's factor, block after block, as bits.
        fn factor_bits(&self) -> Vec<u64> {
            self.blocks.iter().flat_map(|b| b.factor.iter().map(|v| v.to_bits())).collect()
        }
    }

    fn laplacian(n: usize, shift: f64) -> SparseCholesky {
        let entries: Vec<(usize, usize)> = (1..n).map(|i| (i, i - 1)).collect();
        let mut s = SparseCholesky::with_order(Pattern::from_entries(n, entries), None);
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

    /// The pressure system's shape: a periodic 9-point cell stencil in the nested-dissection
    /// order, its values varied from cell to cell.
    fn nine_point(n: usize) -> SparseCholesky {
        let cell = |i: usize, j: usize| (j % n) * n + i % n;
        let mut entries = Vec::new();
        for j in 0..n {
            for i in 0..n {
                for (di, dj) in [(1, 0), (n - 1, 1), (0, 1), (1, 1)] {
                    entries.push((cell(i, j), cell(i + di, j + dj)));
                }
            }
        }
        let order = grid_dissection([n, n], [true, true]);
        let mut s = SparseCholesky::with_order(Pattern::from_entries(n * n, entries), Some(&order));
        for c in 0..n * n {
            for (di, dj) in [(1, 0), (n - 1, 1), (0, 1), (1, 1)] {
                let o = s.pattern().position(c, cell(c % n + di, c / n + dj));
                s.values[o] = -1.0 - 0.25 * ((c as f64) * 0.37).sin().abs();
            }
            let d = s.pattern().position(c, c);
            s.values[d] = 10.5 + 0.01 * ((c as f64) * 0.11).cos();
        }
        s
    }

    /// The numeric factorisation runs on the rayon pool: the factor is the same, bit for bit,
    /// on 1 and 2 threads, at a size where faer splits the separators' dense updates.
    #[test]
    fn the_factor_has_the_same_bits_on_one_and_two_threads() {
        let factor_on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            // Built on one thread (its scratch sized for that), factorised on `threads`.
            let mut s = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| nine_point(512));
            pool.install(|| {
                s.factorize().unwrap();
                let x: Vec<f64> = (0..s.dim()).map(|i| (i as f64 * 0.3).sin()).collect();
                let mut b = vec![0.0; s.dim()];
                s.apply(&x, &mut b);
                s.solve_in_place(&mut b);
                let err = b.iter().zip(&x).fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
                assert!(err < 1e-10, "{threads} threads: solve error {err:e}");
                s.factor_bits()
            })
        };
        assert_eq!(factor_on(1), factor_on(2));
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

    /// The 9-point coupling of an `nx x ny` grid (periodic in y) with positive-definite values.
    fn grid_system(nx: usize, ny: usize, order: Option<&[usize]>) -> SparseCholesky {
        let id = |i: usize, j: usize| i + nx * (j % ny);
        let mut entries = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                for (di, dj) in [(1, 0), (0, 1), (1, 1)] {
                    if i + di < nx {
                        entries.push((id(i + di, j + dj), id(i, j)));
                    }
                }
                if i >= 1 {
                    entries.push((id(i - 1, j + 1), id(i, j)));
                }
            }
        }
        let mut s = SparseCholesky::with_order(Pattern::from_entries(nx * ny, entries), order);
        for c in 0..nx * ny {
            let range = s.pattern.symbolic.col_range(c);
            for k in range {
                let r = s.pattern.symbolic.row_idx()[k];
                s.values[k] = if r == c { 9.0 + (c % 7) as f64 * 0.1 } else { -1.0 + (r % 5) as f64 * 0.01 };
            }
        }
        s
    }

    #[test]
    fn the_factor_of_a_nearby_matrix_preconditions_to_round_off_in_a_few_iterations() {
        let (nx, ny) = (40, 30);
        let order = grid_dissection([nx, ny], [false, true]);
        let mut s = grid_system(nx, ny, Some(&order));
        s.factorize().unwrap();
        let earlier = s.factored_values().unwrap().to_vec();
        // The matrix a step later: every value moved by up to 1% (as K', dt and M do).
        for (k, v) in s.values.iter_mut().enumerate() {
            *v *= 1.0 + 0.01 * ((k as f64) * 0.61).sin();
        }
        let x: Vec<f64> = (0..nx * ny).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; nx * ny];
        s.apply(&x, &mut b);
        let mut y = vec![0.0; nx * ny];
        let tol = 32.0 * f64::EPSILON;
        let report = s.solve_preconditioned(&b, &mut y, tol, 20);
        // The preconditioned matrix has its spectrum within 1% of 1: each iteration gains at
        // least a factor ~ 0.01 / 2, so round-off is reached in well under 10.
        assert!(report.converged && report.relative_residual <= tol && report.iterations <= 8, "{report:?}");
        let err = x.iter().zip(&y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-12, "error {err:e}");
        // The factor is still that of the earlier values; factorising them again gives it bit
        // for bit, and so the same iterates (what a resumed run relies on).
        assert_eq!(s.factored_values().unwrap(), &earlier[..]);
        let current = s.values.clone();
        s.factorize_values(&earlier).unwrap();
        s.values.copy_from_slice(&current);
        let mut resumed = vec![0.0; nx * ny];
        assert_eq!(s.solve_preconditioned(&b, &mut resumed, tol, 20), report);
        assert_eq!(resumed, y);
    }

    #[test]
    fn grid_dissection_orders_every_point_once() {
        for (extent, periodic) in
            [([1, 1], [false, false]), ([2, 5], [false, true]), ([3, 3], [true, true]), ([7, 4], [true, false]), ([33, 20], [false, true])]
        {
            let mut order = grid_dissection(extent, periodic);
            order.sort_unstable();
            assert_eq!(order, (0..extent[0] * extent[1]).collect::<Vec<_>>(), "{extent:?} {periodic:?}");
        }
    }

    #[test]
    fn dissection_solves_with_larger_supernodes_than_minimum_degree() {
        let (nx, ny) = (96, 96);
        let order = grid_dissection([nx, ny], [false, true]);
        let mut nd = grid_system(nx, ny, Some(&order));
        let amd = grid_system(nx, ny, None);
        let (fnd, famd) = (nd.factor_size(), amd.factor_size());
        // Fewer, larger supernodes (denser kernels) are why its factorisation is faster (notes/pressure.md).
        assert!(2 * fnd.supernodes < famd.supernodes, "dissection {fnd:?}, minimum degree {famd:?}");
        nd.factorize().unwrap();
        let x: Vec<f64> = (0..nx * ny).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; nx * ny];
        nd.apply(&x, &mut b);
        nd.solve_in_place(&mut b);
        let err = x.iter().zip(&b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-13, "error {err:e}");
    }
}
