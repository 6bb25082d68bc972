//! Particle <-> grid interpolation kernels (Eqs. 7a, 9, 30c and their transposes).
//!
//! Particle -> grid sums are scattered: each particle's weights are computed once and added
//! to the cells (or vertices) of its stencil. Cells are processed in colour classes whose
//! members are far enough apart that their stencils never touch the same grid point, so each
//! class runs in parallel without races (one row of cells per task, see [`Schedule`]), and
//! every grid point receives its contributions in a fixed order (class by class, particle by
//! particle): the sums do not depend on the number of threads. Particles must be sorted by cell ([`crate::particles::Particles::sort_by_cell`]).

use crate::particles::{CellIndex, Particles};
use crate::shapes::{reach, vertex_weights, CellStencil};
use flipmhd::mesh::{Axis, Geometry, Mesh, Topology};
use flipmhd::parallel;
use flipmhd::solvers::{conjugate_gradient, CgReport, CgScratch};
use flipmhd::state::{GridState, Vec3Field};
use rayon::prelude::*;

/// Classes of indices along one axis whose members are at least `spacing` apart (cyclically
/// for a periodic axis).
fn axis_classes(axis: Axis, spacing: usize) -> Vec<Vec<usize>> {
    let n = axis.cells;
    let full = if axis.periodic { (n / spacing) * spacing } else { n };
    let mut classes: Vec<Vec<usize>> = (0..spacing.min(full)).map(|r| (r..full).step_by(spacing).collect()).collect();
    classes.extend((full..n).map(|i| vec![i]));
    classes
}

/// The order in which a scatter visits the cells. The colour classes of cells are the
/// products of the axis classes (y-class major, x-class minor): no two cells of a class lie
/// within `spacing - 1` cells of each other along either axis, so their targets are disjoint,
/// and each target receives its contributions class by class. The schedule runs the y-classes
/// one after the other, each row of a y-class as one parallel task, and inside a row the
/// x-classes in order: a target still receives its sums in the order of the classes (only one
/// row of a y-class reaches it), while a worker stays on one row's particles, contiguous in
/// memory, across the x-passes instead of jumping between cells `spacing` apart.
#[derive(Clone, Debug)]
struct Schedule {
    /// Rows of each y-class.
    rows: Vec<Vec<usize>>,
    /// The x-classes of a row, concatenated.
    columns: Vec<usize>,
}

impl Schedule {
    fn new(topo: &Topology, spacing: usize) -> Schedule {
        let columns = axis_classes(topo.axes[0], spacing).concat();
        Schedule { rows: axis_classes(topo.axes[1], spacing), columns }
    }
}

/// Schedules by the (cell count, spacing) they were built for.
type ScheduleCache = Vec<((usize, usize), Schedule)>;

/// Reusable buffers of the scatter kernels: the accumulator and the schedules.
#[derive(Clone, Debug, Default)]
pub struct TransferScratch {
    buf: Vec<f64>,
    schedules: ScheduleCache,
}

impl TransferScratch {
    fn schedule(&mut self, topo: &Topology, spacing: usize) -> &Schedule {
        let key = (topo.ncells(), spacing);
        if let Some(k) = self.schedules.iter().position(|(k2, _)| *k2 == key) {
            return &self.schedules[k].1;
        }
        self.schedules.push((key, Schedule::new(topo, spacing)));
        &self.schedules.last().expect("just pushed").1
    }
}

/// The B-spline cell weights of one particle (Eqs. 7a, 8), as [`CellStencil`] gives them:
/// `w[..3]` and `i[..3]` along x, `w[3..]` and `i[3..]` along y (the first `order + 1` used).
#[derive(Clone, Copy, Debug, Default)]
struct Packed {
    w: [f64; 6],
    i: [u32; 6],
}

/// Every particle's cell weights, computed once after the particles are located and sorted
/// and reused by every transfer of the step (AMReX's habit): the stencil with its `floor`s
/// and wall folding is evaluated once per particle per step instead of once per transfer.
#[derive(Clone, Debug, Default)]
pub struct Weights {
    order: usize,
    nx: usize,
    ncells: usize,
    stencils: Vec<Packed>,
}

impl Weights {
    /// The weights of `p` (in its current order) for B-spline order `order`.
    pub fn new(mesh: &Mesh, order: usize, p: &Particles) -> Weights {
        let mut w = Weights::default();
        w.update(mesh, order, p);
        w
    }

    /// Recompute the weights after the particles moved or were re-sorted.
    pub fn update(&mut self, mesh: &Mesh, order: usize, p: &Particles) {
        let axes = mesh.topo.axes;
        self.order = order;
        self.nx = mesh.topo.nx();
        self.ncells = mesh.ncells();
        self.stencils.resize(p.len(), Packed::default());
        match order {
            0 => pack_stencils::<0>(axes, p, &mut self.stencils),
            1 => pack_stencils::<1>(axes, p, &mut self.stencils),
            _ => pack_stencils::<2>(axes, p, &mut self.stencils),
        }
    }

    /// B-spline order of the weights.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.stencils.len()
    }

    pub fn is_empty(&self) -> bool {
        self.stencils.is_empty()
    }

    /// Value at particle `k` of N cell fields: `sum_c S_pc f_c`, summed in the order of
    /// [`CellStencil::for_each`]. The fields come side by side, `f[c][n]` being field n at cell
    /// c ([`interleave`]): a stencil point's N values are one or two cache lines, not N.
    #[inline]
    pub fn interpolate<const N: usize>(&self, k: usize, f: &[[f64; N]]) -> [f64; N] {
        match self.order {
            2 => self.interpolate_len::<3, N>(k, f),
            1 => self.interpolate_len::<2, N>(k, f),
            _ => self.interpolate_len::<1, N>(k, f),
        }
    }

    #[inline(always)]
    fn interpolate_len<const L: usize, const N: usize>(&self, k: usize, f: &[[f64; N]]) -> [f64; N] {
        let s = &self.stencils[k];
        // One check per call instead of one per stencil point (those cost 6% of a run).
        assert!(f.len() >= self.ncells, "cell field shorter than the mesh");
        let mut out = [0.0; N];
        for b in 0..L {
            let row = self.nx * s.i[3 + b] as usize;
            for a in 0..L {
                let (c, w) = (s.i[a] as usize + row, s.w[a] * s.w[3 + b]);
                // SAFETY: c < ncells (folded into the domain by `CellStencil`) <= f.len().
                let fc = unsafe { f.get_unchecked(c) };
                for (o, v) in out.iter_mut().zip(fc) {
                    *o += w * v;
                }
            }
        }
        out
    }

    /// Add particle `k`'s weighted `values` to the cells of its stencil.
    #[inline(always)]
    fn scatter_len<const L: usize, const N: usize>(&self, k: usize, values: [f64; N], acc: &Accumulator<'_, N>) {
        let s = &self.stencils[k];
        for b in 0..L {
            let row = self.nx * s.i[3 + b] as usize;
            for a in 0..L {
                let w = s.w[a] * s.w[3 + b];
                // SAFETY: the stencil's cells are folded into the domain (`CellStencil`), and
                // the scatter's concurrent rows have disjoint targets (`Schedule`).
                unsafe { acc.add(s.i[a] as usize + row, values.map(|v| w * v)) };
            }
        }
    }
}

/// Every particle's stencil of a fixed order, packed (the order chosen once, outside the loop).
fn pack_stencils<const ORDER: usize>(axes: [Axis; 2], p: &Particles, stencils: &mut [Packed]) {
    stencils.par_iter_mut().zip(p.xi.par_iter().zip(p.eta.par_iter())).for_each(|(s, (&xi, &eta))| {
        let st = CellStencil::of_order::<ORDER>(axes, xi, eta);
        for a in 0..=ORDER {
            s.w[a] = st.wx[a];
            s.w[3 + a] = st.wy[a];
            s.i[a] = st.ix[a] as u32;
            s.i[3 + a] = st.iy[a] as u32;
        }
    });
}

/// The accumulator shared by the workers of one y-class of rows: N interleaved sums per target.
struct Accumulator<'a, const N: usize> {
    ptr: *mut f64,
    len: usize,
    _buf: std::marker::PhantomData<&'a mut [f64]>,
}
// SAFETY: the rows of one y-class, the only ones processed concurrently, add to disjoint grid
// points (see `Schedule`), so no two threads touch the same element.
unsafe impl<const N: usize> Send for Accumulator<'_, N> {}
unsafe impl<const N: usize> Sync for Accumulator<'_, N> {}

impl<const N: usize> Accumulator<'_, N> {
    /// Add `values` to the N sums of `target`.
    ///
    /// # Safety
    /// `target` is below the scatter's target count (cell weights are folded into the domain
    /// by [`CellStencil`], vertices come from the topology), and only the workers of one y-class
    /// of rows call it concurrently, on disjoint targets. The bounds check of this inner loop
    /// cost 3.6% of a field-loop run (callgrind), so it is a debug assertion.
    #[inline(always)]
    unsafe fn add(&self, target: usize, values: [f64; N]) {
        let first = N * target;
        debug_assert!(first + N <= self.len, "scatter target {target} out of range");
        for (k, v) in values.into_iter().enumerate() {
            // SAFETY: in bounds (the caller's contract), and no other worker touches it.
            unsafe { *self.ptr.add(first + k) += v };
        }
    }
}

/// Targets from which a scatter's sums are copied out in parallel: below, a copy (tens of
/// microseconds) costs less than waking the other thread.
const PARALLEL_COPY: usize = 1 << 16;

/// Scatter particle contributions: for each source cell, `visit(cell, acc)` adds to `acc`
/// for every grid point its particles touch; `spacing` separates the cells of a colour
/// class so that their targets are disjoint. `row(j)` runs before the cells of row j.
fn scatter<const N: usize>(
    topo: &Topology,
    spacing: usize,
    targets: usize,
    out: [&mut [f64]; N],
    scratch: &mut TransferScratch,
    row: impl Fn(usize) + Sync,
    visit: impl Fn(usize, &Accumulator<'_, N>) + Sync,
) {
    let mut buf = std::mem::take(&mut scratch.buf);
    buf.clear();
    buf.resize(N * targets, 0.0);
    {
        let acc = Accumulator::<N> { ptr: buf.as_mut_ptr(), len: buf.len(), _buf: std::marker::PhantomData };
        let schedule = scratch.schedule(topo, spacing);
        let nx = topo.nx();
        for rows in &schedule.rows {
            rows.par_iter().for_each(|&j| {
                row(j);
                schedule.columns.iter().for_each(|&i| visit(i + nx * j, &acc));
            });
        }
    }
    for (k, o) in out.into_iter().enumerate() {
        let copy = |(c, v): (usize, &mut f64)| *v = buf[N * c + k];
        parallel::for_each_indexed(o, PARALLEL_COPY, copy);
    }
    scratch.buf = buf;
}

/// Ask the cache for `items` (a hint: no effect on any value).
#[inline]
fn prefetch<T>(items: &[T]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T1};
        let (ptr, bytes) = (items.as_ptr().cast::<i8>(), std::mem::size_of_val(items));
        for offset in (0..bytes).step_by(64) {
            // SAFETY: the address lies inside `items`; a prefetch never faults nor writes.
            unsafe { _mm_prefetch::<_MM_HINT_T1>(ptr.add(offset)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = items;
}

/// Per-cell sums `out_k[c] = sum_p S_pc q_k(p)` for N particle quantities at once (Eqs. 7a, 9).
pub fn gather_cells<const N: usize>(
    mesh: &Mesh,
    w: &Weights,
    index: &CellIndex,
    q: impl Fn(usize) -> [f64; N] + Sync,
    out: [&mut [f64]; N],
    scratch: &mut TransferScratch,
) {
    let topo = &mesh.topo;
    let (order, nx) = (w.order, topo.nx());
    // The first x-pass over a row visits every `spacing`-th cell: the row's weights are asked
    // for in one sweep ahead of it (the load of a particle's stencil starts the chain of
    // dependent loads of its scatter).
    let row = |j: usize| prefetch(&w.stencils[index.start[nx * j]..index.start[nx * (j + 1)]]);
    scatter(topo, 2 * reach(order) + 1, topo.ncells(), out, scratch, row, |cell, acc| {
        let particles = index.start[cell]..index.start[cell + 1];
        match order {
            2 => particles.for_each(|k| w.scatter_len::<3, N>(k, q(k), acc)),
            1 => particles.for_each(|k| w.scatter_len::<2, N>(k, q(k), acc)),
            _ => particles.for_each(|k| w.scatter_len::<1, N>(k, q(k), acc)),
        }
    });
}

/// [`gather_cells`] whose quantities `q(k, &mut value_k)` may also update a per-particle value
/// (`values[k]`): each particle is visited exactly once, so a pass over the particles that
/// changes a value and the scatter that sums it become one.
pub fn gather_cells_updating<const N: usize>(
    mesh: &Mesh,
    w: &Weights,
    index: &CellIndex,
    values: &mut [f64],
    q: impl Fn(usize, &mut f64) -> [f64; N] + Sync,
    out: [&mut [f64]; N],
    scratch: &mut TransferScratch,
) {
    assert!(values.len() >= w.len() && index.start.last().is_none_or(|&n| n <= values.len()), "one value per particle");
    let shared = SharedValues { ptr: values.as_mut_ptr() };
    gather_cells(
        mesh,
        w,
        index,
        |k| {
            // SAFETY: k < values.len() (checked above), and every particle belongs to exactly
            // one cell, which the scatter visits once: no two calls share a k.
            q(k, unsafe { shared.get(k) })
        },
        out,
        scratch,
    );
}

/// The particle values [`gather_cells_updating`] hands out one at a time.
struct SharedValues {
    ptr: *mut f64,
}
// SAFETY: each element is reached by exactly one worker (see `gather_cells_updating`).
unsafe impl Send for SharedValues {}
unsafe impl Sync for SharedValues {}

impl SharedValues {
    /// # Safety
    /// `k` is in bounds and no other reference to element `k` is live.
    #[inline(always)]
    #[allow(clippy::mut_from_ref)]
    unsafe fn get(&self, k: usize) -> &mut f64 {
        // SAFETY: the caller's contract.
        unsafe { &mut *self.ptr.add(k) }
    }
}

/// Per-vertex sums `out_k[v] = sum_p N_v(x_p) q_k(p)` with the bilinear weights of Eq. 6.
pub fn gather_vertices<const N: usize>(
    mesh: &Mesh,
    p: &Particles,
    index: &CellIndex,
    q: impl Fn(usize) -> [f64; N] + Sync,
    out: [&mut [f64]; N],
    scratch: &mut TransferScratch,
) {
    let topo = &mesh.topo;
    scatter(
        topo,
        2,
        topo.nvertices(),
        out,
        scratch,
        |_| {},
        |cell, acc| {
            let vs = &topo.cell_vertices[cell];
            let (ci, cj) = topo.cell_ij(cell);
            for k in index.start[cell]..index.start[cell + 1] {
                let values = q(k);
                let w = vertex_weights(p.xi[k] - ci as f64, p.eta[k] - cj as f64);
                for corner in 0..4 {
                    // SAFETY: a cell's vertices exist, and rows of one y-class of spacing 2 share none.
                    unsafe { acc.add(vs[corner], values.map(|v| w[corner] * v)) };
                }
            }
        },
    );
}

/// Value at a point of N cell fields: `sum_c S_pc f_c` (the weights evaluated here; the
/// particles' own are in [`Weights`]).
#[inline]
pub fn interpolate_cells<const N: usize>(mesh: &Mesh, order: usize, xi: f64, eta: f64, f: [&[f64]; N]) -> [f64; N] {
    let st = CellStencil::new(order, mesh.topo.axes, xi, eta);
    let mut out = [0.0; N];
    st.for_each(mesh.topo.nx(), |c, w| {
        for (o, fk) in out.iter_mut().zip(f.iter()) {
            *o += w * fk[c];
        }
    });
    out
}

/// Value at a particle of N vertex fields with the bilinear weights of Eq. 6; `f[v][n]` is
/// field n at vertex v ([`interleave`]).
#[inline]
pub fn interpolate_vertices<const N: usize>(mesh: &Mesh, xi: f64, eta: f64, f: &[[f64; N]]) -> [f64; N] {
    let (i, j, s, t) = mesh.natural_cell(xi, eta);
    let vs = &mesh.topo.cell_vertices[mesh.topo.cell(i, j)];
    let w = vertex_weights(s, t);
    let mut out = [0.0; N];
    for k in 0..4 {
        for (o, v) in out.iter_mut().zip(&f[vs[k]]) {
            *o += w[k] * v;
        }
    }
    out
}

/// N grid fields side by side, `out[c][n] = fields[n][c]`, for [`Weights::interpolate`] and
/// [`interpolate_vertices`].
pub fn interleave<const N: usize>(fields: [&[f64]; N], out: &mut Vec<[f64; N]>) {
    let len = fields.iter().map(|f| f.len()).min().unwrap_or(0);
    out.resize(len, [0.0; N]);
    out.par_iter_mut().enumerate().for_each(|(c, o)| *o = fields.map(|f| f[c]));
}

/// Vertex mass and velocity from the particles (Eq. 30c).
pub fn vertex_moments(mesh: &Mesh, p: &Particles, index: &CellIndex, vmass: &mut [f64], u: &mut Vec3Field, scratch: &mut TransferScratch) {
    gather_vertices(
        mesh,
        p,
        index,
        |k| {
            let m = p.mass[k];
            [m, m * p.ux[k], m * p.uy[k], m * p.uz[k]]
        },
        [&mut *vmass, &mut u.x, &mut u.y, &mut u.z],
        scratch,
    );
    for v in 0..vmass.len() {
        let m = vmass[v];
        let inv = if m > 0.0 { 1.0 / m } else { 0.0 };
        u.x[v] *= inv;
        u.y[v] *= inv;
        u.z[v] *= inv;
    }
}

/// Cell mass and magnetization M_c V_c = sum_p mu_p S_pc (Eqs. 7a, 9).
pub fn cell_mass_magnetization(
    mesh: &Mesh,
    geom: &Geometry,
    w: &Weights,
    p: &Particles,
    index: &CellIndex,
    grid: &mut GridState,
    scratch: &mut TransferScratch,
) {
    let m = &mut grid.m;
    gather_cells(mesh, w, index, |k| [p.mass[k], p.mux[k], p.muy[k], p.muz[k]], [&mut grid.cmass, &mut m.x, &mut m.y, &mut m.z], scratch);
    for c in 0..grid.cmass.len() {
        let iv = 1.0 / geom.volume[c];
        m.x[c] *= iv;
        m.y[c] *= iv;
        m.z[c] *= iv;
    }
}

/// Cell mass only (scenes without field).
pub fn cell_mass(mesh: &Mesh, w: &Weights, p: &Particles, index: &CellIndex, grid: &mut GridState, scratch: &mut TransferScratch) {
    gather_cells(mesh, w, index, |k| [p.mass[k]], [&mut grid.cmass], scratch);
}

/// Cell specific internal energy, mass-weighted: I_c = sum_p m_p i_p S_pc / m_c.
pub fn cell_internal_energy(
    mesh: &Mesh,
    w: &Weights,
    p: &Particles,
    index: &CellIndex,
    grid: &mut GridState,
    scratch: &mut TransferScratch,
) {
    gather_cells(mesh, w, index, |k| [p.mass[k] * p.eint[k]], [&mut grid.eint], scratch);
    for c in 0..grid.cmass.len() {
        grid.eint[c] /= grid.cmass[c];
    }
}

/// Least-norm solution of the interpolation equation (Eq. 21 solved exactly): particle values
/// d_p with sum_p w_p S_pc d_p = r_c that minimise sum_p w_p d_p^2, i.e. d_p = sum_c S_pc l_c
/// with (S W S^T) l = r, by matrix-free conjugate gradients.
#[derive(Default)]
pub struct LeastNorm {
    diagonal: Vec<f64>,
    lambda: Vec<f64>,
    residual: Vec<f64>,
    cg: CgScratch,
    transfer: TransferScratch,
}

/// y = S W S^T l: cell values to particles and back, weighted by w, in one pass over the
/// particles (each particle's value is interpolated where the scatter visits it).
fn round_trip(
    mesh: &Mesh,
    w: &Weights,
    index: &CellIndex,
    weight: &(dyn Fn(usize) -> f64 + Sync),
    transfer: &mut TransferScratch,
    l: &[f64],
    y: &mut [f64],
) {
    let l = l.as_chunks::<1>().0;
    gather_cells(mesh, w, index, |k| [weight(k) * w.interpolate(k, l)[0]], [y], transfer);
}

impl LeastNorm {
    fn prepare(&mut self, mesh: &Mesh, w: &Weights, index: &CellIndex, weight: &(dyn Fn(usize) -> f64 + Sync)) {
        let nc = mesh.ncells();
        self.lambda.resize(nc, 0.0);
        self.residual.resize(nc, 0.0);
        self.diagonal.resize(nc, 0.0);
        // Row sums sum_p w_p S_pc (N_c of Eq. 24 for unit weights).
        let diag = &mut self.diagonal;
        gather_cells(mesh, w, index, |k| [weight(k)], [diag], &mut self.transfer);
    }

    fn particle_values(&self, w: &Weights, out: &mut [f64]) {
        let l = &self.lambda;
        out.par_iter_mut().enumerate().for_each(|(k, o)| *o = w.interpolate(k, l.as_chunks::<1>().0)[0]);
    }

    /// Solve sum_p w_p S_pc d_p = r_c in the least-norm sense; writes d into `out` (per
    /// particle) and returns the CG report. `weight(k)` is w_k.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        mesh: &Mesh,
        w: &Weights,
        index: &CellIndex,
        weight: &(dyn Fn(usize) -> f64 + Sync),
        r: &[f64],
        tol: f64,
        out: &mut [f64],
    ) -> CgReport {
        self.prepare(mesh, w, index, weight);
        let nc = mesh.ncells();
        let LeastNorm { diagonal, lambda, cg, transfer, .. } = self;
        let mut apply = |l: &[f64], y: &mut [f64]| round_trip(mesh, w, index, weight, transfer, l, y);
        lambda.fill(0.0);
        let report = conjugate_gradient(&mut apply, diagonal, r, lambda, tol, 20 * nc + 200, cg);
        self.particle_values(w, out);
        report
    }

    /// The same problem by a truncated Neumann series preconditioned with the row sums D:
    /// l_1 = r / D, l_{k+1} = l_k + (r - S W S^T l_k) / D. One term is the approximate
    /// (lumped) inverse of Eq. 24; the series tends to the least-norm solution. Returns the
    /// relative residual of the round trip.
    #[allow(clippy::too_many_arguments)]
    pub fn series(
        &mut self,
        mesh: &Mesh,
        w: &Weights,
        index: &CellIndex,
        weight: &(dyn Fn(usize) -> f64 + Sync),
        r: &[f64],
        terms: usize,
        out: &mut [f64],
    ) -> f64 {
        self.prepare(mesh, w, index, weight);
        let LeastNorm { diagonal, lambda, residual, transfer, .. } = self;
        residual.copy_from_slice(r);
        lambda.fill(0.0);
        let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut rel = 1.0;
        for _ in 0..terms.max(1) {
            for c in 0..lambda.len() {
                // A cell no particle reaches (zero row sum) has a zero round-trip row: nothing to solve.
                if diagonal[c] > 0.0 {
                    lambda[c] += residual[c] / diagonal[c];
                }
            }
            round_trip(mesh, w, index, weight, transfer, lambda, residual);
            for c in 0..residual.len() {
                residual[c] = r[c] - residual[c];
            }
            rel = if norm > 0.0 { residual.iter().map(|v| v * v).sum::<f64>().sqrt() / norm } else { 0.0 };
        }
        self.particle_values(w, out);
        rel
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flipmhd::mesh::{Boundaries, Side};

    /// The targets a source cell reaches: its folded 3 x 3 cell neighbourhood (spacing 3) or
    /// its four vertices (spacing 2).
    fn targets(topo: &Topology, spacing: usize, i: usize, j: usize) -> Vec<usize> {
        if spacing == 2 {
            return topo.cell_vertices[topo.cell(i, j)].to_vec();
        }
        let fold = |axis: Axis, c: isize| {
            let n = axis.cells as isize;
            (if axis.periodic { c.rem_euclid(n) } else { c.clamp(0, n - 1) }) as usize
        };
        let mut out = Vec::new();
        for dj in -1..=1 {
            for di in -1..=1 {
                out.push(topo.cell(fold(topo.axes[0], i as isize + di), fold(topo.axes[1], j as isize + dj)));
            }
        }
        out
    }

    /// The rows of a y-class reach disjoint targets, and every target hears from its source
    /// cells in the order of the colour classes (y-class major, x-class minor, as the scatter
    /// ran them before rows became its parallel unit): the sums keep their bits.
    #[test]
    fn schedule_keeps_the_order_of_the_colour_classes() {
        for (nx, ny) in [(3, 3), (4, 5), (7, 8), (10, 11), (6, 13)] {
            for (px, py) in [(true, true), (false, true), (true, false), (false, false)] {
                let side = |p: bool| if p { [Side::Periodic, Side::Periodic] } else { [Side::Wall, Side::Wall] };
                let mesh = Mesh::uniform(nx, ny, [[0.0, 1.0], [0.0, 1.0]], Boundaries { x: side(px), y: side(py) });
                let topo = &mesh.topo;
                for (spacing, count) in [(3, topo.ncells()), (2, topo.nvertices())] {
                    let mut by_classes = vec![Vec::new(); count];
                    for ys in axis_classes(topo.axes[1], spacing) {
                        for xs in axis_classes(topo.axes[0], spacing) {
                            for &j in &ys {
                                for &i in &xs {
                                    targets(topo, spacing, i, j).into_iter().for_each(|t| by_classes[t].push(topo.cell(i, j)));
                                }
                            }
                        }
                    }
                    let schedule = Schedule::new(topo, spacing);
                    let mut by_rows = vec![Vec::new(); count];
                    for rows in &schedule.rows {
                        let mut owner = vec![usize::MAX; count];
                        for &j in rows {
                            for &i in &schedule.columns {
                                for t in targets(topo, spacing, i, j) {
                                    assert!(owner[t] == usize::MAX || owner[t] == j, "{nx}x{ny} rows {} and {j} share {t}", owner[t]);
                                    owner[t] = j;
                                    by_rows[t].push(topo.cell(i, j));
                                }
                            }
                        }
                    }
                    assert_eq!(by_rows, by_classes, "{nx}x{ny} periodic ({px}, {py}) spacing {spacing}");
                }
            }
        }
    }
}
