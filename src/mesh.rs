//! Logically rectangular mesh of convex quadrilaterals: topology (cells, vertices, boundary
//! sides, periodic seams), vertex coordinates, the bilinear map of Eq. 6 and its inverse.
//!
//! Vertices are stored once; across a periodic seam a cell refers to the stored vertex and
//! adds the period to its coordinates. Natural (logical) coordinates run over
//! `[0, nx] x [0, ny]`; cell `(i, j)` is the unit square `[i, i+1] x [j, j+1]` (Eq. 6).

use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Kind of one side of the domain (SPEC 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Wrap-around: the opposite side must be periodic too.
    Periodic,
    /// Free-slip, perfectly conducting wall: n.u = 0, n.B = 0.
    Wall,
    /// No-slip, perfectly conducting wall: u = 0, n.B = 0.
    Noslip,
}

/// Boundary kinds of the four sides, `[low, high]` per direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Boundaries {
    pub x: [Side; 2],
    pub y: [Side; 2],
}

impl Boundaries {
    pub fn side(&self, dim: usize) -> [Side; 2] {
        if dim == 0 {
            self.x
        } else {
            self.y
        }
    }

    pub fn periodic(&self, dim: usize) -> bool {
        self.side(dim)[0] == Side::Periodic
    }
}

/// Which velocity components the boundaries fix at a vertex.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Constraint {
    pub fix: [bool; 3],
}

impl Constraint {
    pub fn is_free(&self) -> bool {
        !(self.fix[0] || self.fix[1] || self.fix[2])
    }

    /// Remove the fixed components of a vector.
    #[inline]
    pub fn apply(&self, u: &mut [f64; 3]) {
        for d in 0..3 {
            if self.fix[d] {
                u[d] = 0.0;
            }
        }
    }
}

/// One direction of the logical mesh: cell count and whether it wraps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Axis {
    pub cells: usize,
    pub periodic: bool,
}

impl Axis {
    /// Number of stored vertices along this axis.
    pub fn vertices(&self) -> usize {
        if self.periodic {
            self.cells
        } else {
            self.cells + 1
        }
    }

    /// Stored index of logical vertex `i` (any integer for periodic axes), with the number of
    /// periods crossed; `None` outside a bounded axis.
    #[inline]
    pub fn wrap_vertex(&self, i: isize) -> Option<(usize, isize)> {
        let n = self.cells as isize;
        if self.periodic {
            let w = i.rem_euclid(n);
            Some((w as usize, (i - w) / n))
        } else if (0..=n).contains(&i) {
            Some((i as usize, 0))
        } else {
            None
        }
    }

    /// Stored index of logical cell `i`; `None` outside a bounded axis.
    #[inline]
    pub fn wrap_cell(&self, i: isize) -> Option<usize> {
        let n = self.cells as isize;
        if self.periodic {
            Some(i.rem_euclid(n) as usize)
        } else if (0..n).contains(&i) {
            Some(i as usize)
        } else {
            None
        }
    }
}

/// Connectivity of the logically rectangular mesh; shared by every copy of the mesh.
#[derive(Debug)]
pub struct Topology {
    pub axes: [Axis; 2],
    pub boundaries: Boundaries,
    /// Period lengths (the shift across a periodic seam); 0 for bounded directions.
    pub period: [f64; 2],
    /// Corners of each cell, counter-clockwise from `(i, j)`.
    pub cell_vertices: Vec<[usize; 4]>,
    /// Period offset added to each corner's stored coordinates.
    pub cell_shift: Vec<[[f64; 2]; 4]>,
    pub constraint: Vec<Constraint>,
    /// Cells around each vertex with the vertex's corner index in each.
    pub vertex_cells: Vec<Incidence>,
}

/// The (up to four) cells that share a vertex, and which corner of each the vertex is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Incidence {
    pub cell: [usize; 4],
    pub corner: [usize; 4],
    pub len: usize,
}

impl Incidence {
    pub fn iter(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.len).map(move |k| (self.cell[k], self.corner[k]))
    }
}

impl Topology {
    #[inline]
    pub fn nx(&self) -> usize {
        self.axes[0].cells
    }
    #[inline]
    pub fn ny(&self) -> usize {
        self.axes[1].cells
    }
    #[inline]
    pub fn ncells(&self) -> usize {
        self.nx() * self.ny()
    }
    #[inline]
    pub fn nvertices(&self) -> usize {
        self.axes[0].vertices() * self.axes[1].vertices()
    }
    #[inline]
    pub fn cell(&self, i: usize, j: usize) -> usize {
        i + self.nx() * j
    }
    #[inline]
    pub fn cell_ij(&self, c: usize) -> (usize, usize) {
        (c % self.nx(), c / self.nx())
    }
    #[inline]
    pub fn vertex(&self, i: usize, j: usize) -> usize {
        i + self.axes[0].vertices() * j
    }
    #[inline]
    pub fn vertex_ij(&self, v: usize) -> (usize, usize) {
        let nvx = self.axes[0].vertices();
        (v % nvx, v / nvx)
    }

    fn new(nx: usize, ny: usize, boundaries: Boundaries, period: [f64; 2]) -> Topology {
        let axes = [Axis { cells: nx, periodic: boundaries.periodic(0) }, Axis { cells: ny, periodic: boundaries.periodic(1) }];
        let nvx = axes[0].vertices();
        let nvy = axes[1].vertices();
        let mut cell_vertices = Vec::with_capacity(nx * ny);
        let mut cell_shift = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let corners = [(0, 0), (1, 0), (1, 1), (0, 1)];
                let mut vs = [0usize; 4];
                let mut sh = [[0.0; 2]; 4];
                for (k, (di, dj)) in corners.iter().enumerate() {
                    let (vi, pi) = axes[0].wrap_vertex((i + di) as isize).expect("vertex in range");
                    let (vj, pj) = axes[1].wrap_vertex((j + dj) as isize).expect("vertex in range");
                    vs[k] = vi + nvx * vj;
                    sh[k] = [pi as f64 * period[0], pj as f64 * period[1]];
                }
                cell_vertices.push(vs);
                cell_shift.push(sh);
            }
        }
        let mut constraint = vec![Constraint::default(); nvx * nvy];
        for j in 0..nvy {
            for i in 0..nvx {
                let c = &mut constraint[i + nvx * j];
                for (dim, idx, n) in [(0usize, i, nx), (1usize, j, ny)] {
                    let sides = boundaries.side(dim);
                    for (s, at) in [(0usize, 0usize), (1, n)] {
                        if sides[s] == Side::Periodic || idx != at {
                            continue;
                        }
                        c.fix[dim] = true;
                        if sides[s] == Side::Noslip {
                            c.fix = [true; 3];
                        }
                    }
                }
            }
        }
        let mut vertex_cells = vec![Incidence::default(); nvx * nvy];
        for (c, vs) in cell_vertices.iter().enumerate() {
            for (k, &v) in vs.iter().enumerate() {
                let inc = &mut vertex_cells[v];
                inc.cell[inc.len] = c;
                inc.corner[inc.len] = k;
                inc.len += 1;
            }
        }
        Topology { axes, boundaries, period, cell_vertices, cell_shift, constraint, vertex_cells }
    }
}

/// Uniform Cartesian layout, when the mesh has one (the fast path for locating points).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cartesian {
    pub origin: [f64; 2],
    pub spacing: [f64; 2],
}

/// Vertex coordinates on a shared topology.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub topo: Arc<Topology>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub cartesian: Option<Cartesian>,
}

/// Value of the bilinear map (Eq. 6) on a cell with corners `p` at local coordinates (s, t).
#[inline]
pub fn bilinear(p: &[[f64; 2]; 4], s: f64, t: f64) -> [f64; 2] {
    let w = [(1.0 - s) * (1.0 - t), s * (1.0 - t), s * t, (1.0 - s) * t];
    let mut out = [0.0; 2];
    for k in 0..4 {
        out[0] += w[k] * p[k][0];
        out[1] += w[k] * p[k][1];
    }
    out
}

/// Inverse of the bilinear map on one cell by Newton's method: local (s, t) with
/// `bilinear(p, s, t) = q`. Returns `None` if Newton does not converge.
pub fn inverse_bilinear(p: &[[f64; 2]; 4], q: [f64; 2]) -> Option<[f64; 2]> {
    let e1 = [p[1][0] - p[0][0], p[1][1] - p[0][1]];
    let e2 = [p[3][0] - p[0][0], p[3][1] - p[0][1]];
    let e3 = [p[0][0] - p[1][0] + p[2][0] - p[3][0], p[0][1] - p[1][1] + p[2][1] - p[3][1]];
    let scale = (e1[0].abs() + e1[1].abs() + e2[0].abs() + e2[1].abs()).max(f64::MIN_POSITIVE);
    let (mut s, mut t) = (0.5, 0.5);
    for _ in 0..50 {
        let f = [p[0][0] + s * e1[0] + t * e2[0] + s * t * e3[0] - q[0], p[0][1] + s * e1[1] + t * e2[1] + s * t * e3[1] - q[1]];
        let j = nalgebra::Matrix2::new(e1[0] + t * e3[0], e2[0] + s * e3[0], e1[1] + t * e3[1], e2[1] + s * e3[1]);
        let step = j.lu().solve(&nalgebra::Vector2::new(f[0], f[1]))?;
        s -= step[0];
        t -= step[1];
        if (f[0].abs() + f[1].abs()) <= 1e-15 * scale && step.amax() < 1e-15 {
            return Some([s, t]);
        }
        if step.amax() < 1e-14 {
            return Some([s, t]);
        }
    }
    None
}

impl Mesh {
    /// Uniform mesh of `nx x ny` cells over `extent = [[x0, x1], [y0, y1]]`.
    pub fn uniform(nx: usize, ny: usize, extent: [[f64; 2]; 2], boundaries: Boundaries) -> Mesh {
        let lx = extent[0][1] - extent[0][0];
        let ly = extent[1][1] - extent[1][0];
        let period = [if boundaries.periodic(0) { lx } else { 0.0 }, if boundaries.periodic(1) { ly } else { 0.0 }];
        let topo = Topology::new(nx, ny, boundaries, period);
        let (nvx, nvy) = (topo.axes[0].vertices(), topo.axes[1].vertices());
        let dx = lx / nx as f64;
        let dy = ly / ny as f64;
        let mut x = Vec::with_capacity(nvx * nvy);
        let mut y = Vec::with_capacity(nvx * nvy);
        for j in 0..nvy {
            for i in 0..nvx {
                x.push(extent[0][0] + i as f64 * dx);
                y.push(extent[1][0] + j as f64 * dy);
            }
        }
        Mesh { topo: Arc::new(topo), x, y, cartesian: Some(Cartesian { origin: [extent[0][0], extent[1][0]], spacing: [dx, dy] }) }
    }

    /// Move every vertex not on a boundary line or periodic seam by a random fraction
    /// (at most `amplitude` of the spacing) in each direction; the cells stay convex for
    /// `amplitude < 0.25`.
    pub fn perturbed(&self, amplitude: f64, seed: u64) -> Mesh {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let cart = self.cartesian.expect("perturb a uniform mesh");
        let mut m = self.clone();
        m.cartesian = None;
        let (nvx, nvy) = (self.topo.axes[0].vertices(), self.topo.axes[1].vertices());
        for j in 0..nvy {
            for i in 0..nvx {
                let v = self.topo.vertex(i, j);
                let dx: f64 = rng.random_range(-1.0..1.0);
                let dy: f64 = rng.random_range(-1.0..1.0);
                if i != 0 && i != self.topo.nx() {
                    m.x[v] += amplitude * dx * cart.spacing[0];
                }
                if j != 0 && j != self.topo.ny() {
                    m.y[v] += amplitude * dy * cart.spacing[1];
                }
            }
        }
        m
    }

    #[inline]
    pub fn ncells(&self) -> usize {
        self.topo.ncells()
    }

    #[inline]
    pub fn nvertices(&self) -> usize {
        self.topo.nvertices()
    }

    /// Corner coordinates of cell `c`, counter-clockwise, periodic offsets applied.
    #[inline]
    pub fn corners(&self, c: usize) -> [[f64; 2]; 4] {
        let vs = &self.topo.cell_vertices[c];
        let sh = &self.topo.cell_shift[c];
        let mut p = [[0.0; 2]; 4];
        for k in 0..4 {
            p[k] = [self.x[vs[k]] + sh[k][0], self.y[vs[k]] + sh[k][1]];
        }
        p
    }

    /// Cell containing natural coordinates (xi, eta) and the local coordinates within it.
    #[inline]
    pub fn natural_cell(&self, xi: f64, eta: f64) -> (usize, usize, f64, f64) {
        let nx = self.topo.nx();
        let ny = self.topo.ny();
        // `xi as usize` is `xi.floor().max(0.0) as usize` exactly (truncation is the floor at
        // or above zero, and negative or NaN values saturate to 0), without the libm call that
        // `floor` is on the x86-64 baseline.
        let i = (xi as usize).min(nx - 1);
        let j = (eta as usize).min(ny - 1);
        (i, j, xi - i as f64, eta - j as f64)
    }

    /// Physical position of natural coordinates (Eq. 6).
    #[inline]
    pub fn position(&self, xi: f64, eta: f64) -> [f64; 2] {
        let (i, j, s, t) = self.natural_cell(xi, eta);
        bilinear(&self.corners(self.topo.cell(i, j)), s, t)
    }

    /// Lower corner and lengths of the domain: valid for meshes whose boundary lines and seams
    /// are straight and axis-aligned (uniform meshes and their interior perturbations).
    pub fn domain(&self) -> ([f64; 2], [f64; 2]) {
        let t = &self.topo;
        let v0 = t.vertex(0, 0);
        let c_last = t.cell(t.nx() - 1, t.ny() - 1);
        let hi = self.corners(c_last)[2];
        let lo = [self.x[v0], self.y[v0]];
        (lo, [hi[0] - lo[0], hi[1] - lo[1]])
    }

    /// Natural coordinates of a physical point, searching from cell `hint`; the point is first
    /// wrapped into the domain across periodic seams. `None` if it lies outside a wall.
    #[inline]
    pub fn locate(&self, q: [f64; 2], hint: usize) -> Option<[f64; 2]> {
        let (lo, len) = self.domain();
        let mut q = q;
        for d in 0..2 {
            if self.topo.axes[d].periodic {
                q[d] = lo[d] + wrap_period(q[d] - lo[d], len[d]);
            }
        }
        if let Some(cart) = self.cartesian {
            let mut out = [0.0; 2];
            for d in 0..2 {
                let n = self.topo.axes[d].cells as f64;
                let s = (q[d] - cart.origin[d]) / cart.spacing[d];
                let s = if self.topo.axes[d].periodic { wrap_period(s, n) } else { s };
                if !(-1e-12..=n + 1e-12).contains(&s) {
                    return None;
                }
                out[d] = s.clamp(0.0, n);
            }
            return Some(out);
        }
        let (mut i, mut j) = self.topo.cell_ij(hint.min(self.ncells() - 1));
        let max_walk = 4 * (self.topo.nx() + self.topo.ny()) + 8;
        for _ in 0..max_walk {
            let c = self.topo.cell(i, j);
            let p = self.corners(c);
            let centre = centroid(&p);
            // The image of the point nearest to this cell across periodic seams.
            let mut qc = q;
            for d in 0..2 {
                if self.topo.axes[d].periodic {
                    qc[d] -= len[d] * ((qc[d] - centre[d]) / len[d]).round();
                }
            }
            let tol = 1e-12;
            let st = inverse_bilinear(&p, qc).filter(|st| st[0].abs() < 4.0 && st[1].abs() < 4.0);
            // How far outside the cell the point lies along each axis (in cells).
            let excess = match st {
                Some(st) => st.map(|v| {
                    if v < -tol {
                        v
                    } else if v > 1.0 + tol {
                        v - 1.0
                    } else {
                        0.0
                    }
                }),
                // Where Newton is not trusted (far from the cell), head for the point.
                None => {
                    let h = [p[1][0] - p[0][0], p[3][1] - p[0][1]];
                    [0, 1].map(|d| (qc[d] - centre[d]) / h[d].abs().max(f64::MIN_POSITIVE))
                }
            };
            // Step one cell along the axis of the larger excursion that stays in the domain.
            let mut axes = [0usize, 1];
            axes.sort_by(|&a, &b| excess[b].abs().total_cmp(&excess[a].abs()));
            let mut moved = false;
            for d in axes {
                if excess[d] == 0.0 {
                    continue;
                }
                let idx = if d == 0 { &mut i } else { &mut j };
                if let Some(n) = self.topo.axes[d].wrap_cell(*idx as isize + excess[d].signum() as isize) {
                    *idx = n;
                    moved = true;
                    break;
                }
            }
            if !moved {
                // Inside, or beyond a wall on every axis it lies outside: clamp.
                let st = st?;
                return Some([i as f64 + st[0].clamp(0.0, 1.0), j as f64 + st[1].clamp(0.0, 1.0)]);
            }
        }
        None
    }
}

/// `x.rem_euclid(len)` (len > 0), exactly, without the `fmod` call for the points within a
/// period of the domain (every located particle): there `fmod` is `x`, or `x - len` exactly
/// (Sterbenz), and `rem_euclid` adds `len` to a negative remainder.
#[inline]
fn wrap_period(x: f64, len: f64) -> f64 {
    if x >= 0.0 && x < len {
        x
    } else if x < 0.0 && x > -len {
        x + len
    } else if x >= len && x < 2.0 * len {
        x - len
    } else {
        x.rem_euclid(len)
    }
}

/// Smallest cross product of consecutive edges of a quadrilateral (counter-clockwise
/// corners): positive for a strictly convex cell.
#[inline]
pub fn convexity(p: &[[f64; 2]; 4]) -> f64 {
    let mut m = f64::INFINITY;
    for k in 0..4 {
        let a = p[k];
        let b = p[(k + 1) % 4];
        let c = p[(k + 2) % 4];
        let cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        m = m.min(cross);
    }
    m
}

/// Area of a quadrilateral (shoelace; counter-clockwise corners give a positive area).
#[inline]
pub fn area(p: &[[f64; 2]; 4]) -> f64 {
    0.5 * ((p[2][0] - p[0][0]) * (p[3][1] - p[1][1]) - (p[3][0] - p[1][0]) * (p[2][1] - p[0][1]))
}

/// Corner vectors a_k = dV/dx_k of a quadrilateral: the gradient of its area with respect to
/// each corner. They sum to zero and `sum_k x_k (x) a_k = V I`.
#[inline]
pub fn corner_vectors(p: &[[f64; 2]; 4]) -> [[f64; 2]; 4] {
    let mut a = [[0.0; 2]; 4];
    for k in 0..4 {
        let next = p[(k + 1) % 4];
        let prev = p[(k + 3) % 4];
        a[k] = [0.5 * (next[1] - prev[1]), 0.5 * (prev[0] - next[0])];
    }
    a
}

/// The geometry of a mesh that stays put, with the rounding of its corner vectors' components
/// (eps times the largest corner coordinate, periodic shifts included): what the implicit
/// systems leave their zero couplings out by, once, when they are built.
#[derive(Clone, Copy, Debug)]
pub struct FixedGeometry<'a> {
    pub geom: &'a Geometry,
    rounding: f64,
}

impl<'a> FixedGeometry<'a> {
    pub fn of(mesh: &Mesh, geom: &'a Geometry) -> FixedGeometry<'a> {
        let reach = |c: usize| mesh.corners(c).iter().flatten().fold(0.0f64, |r, x| r.max(x.abs()));
        FixedGeometry { geom, rounding: f64::EPSILON * crate::parallel::max_over(mesh.ncells(), 4096, reach) }
    }

    /// Whether the corner vectors of cell `a.0` at its corner `a.1` and of cell `b.0` at `b.1`
    /// are orthogonal but for the rounding of the vertex positions, in the components that
    /// `free` keeps: on a square-celled Cartesian mesh, those of the two cells on either side
    /// of an edge at its vertices, whose product vanishes for the exact positions.
    pub fn orthogonal(&self, a: (usize, usize), b: (usize, usize), free: [bool; 2]) -> bool {
        let (u, w) = (self.geom.corner[a.0][a.1], self.geom.corner[b.0][b.1]);
        let (mut dot, mut size) = (0.0f64, 0.0f64);
        for d in 0..2 {
            if free[d] {
                dot += u[d] * w[d];
                size += u[d].abs() + w[d].abs();
            }
        }
        dot.abs() <= 4.0 * self.rounding * size
    }
}

/// Cell geometry of a mesh: volumes (areas per unit depth) and corner vectors.
#[derive(Clone, Debug, Default)]
pub struct Geometry {
    pub volume: Vec<f64>,
    pub corner: Vec<[[f64; 2]; 4]>,
    /// Shortest edge of each cell (the length in the material Courant number).
    pub spacing: Vec<f64>,
}

impl Geometry {
    pub fn new(mesh: &Mesh) -> Geometry {
        let n = mesh.ncells();
        let mut g = Geometry { volume: vec![0.0; n], corner: vec![[[0.0; 2]; 4]; n], spacing: vec![0.0; n] };
        g.update(mesh);
        g
    }

    pub fn update(&mut self, mesh: &Mesh) {
        use rayon::prelude::*;
        self.volume.par_iter_mut().zip(self.corner.par_iter_mut()).zip(self.spacing.par_iter_mut()).enumerate().for_each(
            |(c, ((v, a), h))| {
                let p = mesh.corners(c);
                *v = area(&p);
                *a = corner_vectors(&p);
                let mut m = f64::INFINITY;
                for k in 0..4 {
                    let q = p[(k + 1) % 4];
                    m = m.min(((q[0] - p[k][0]).powi(2) + (q[1] - p[k][1]).powi(2)).sqrt());
                }
                *h = m;
            },
        );
    }
}

/// Centroid of a quadrilateral.
pub fn centroid(p: &[[f64; 2]; 4]) -> [f64; 2] {
    let a = area(p);
    if a.abs() < f64::MIN_POSITIVE {
        return [0.25 * (p[0][0] + p[1][0] + p[2][0] + p[3][0]), 0.25 * (p[0][1] + p[1][1] + p[2][1] + p[3][1])];
    }
    // Split into two triangles (0,1,2) and (0,2,3).
    let tri = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        let ar = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
        (ar, [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0])
    };
    let (a1, c1) = tri(p[0], p[1], p[2]);
    let (a2, c2) = tri(p[0], p[2], p[3]);
    [(a1 * c1[0] + a2 * c2[0]) / (a1 + a2), (a1 * c1[1] + a2 * c2[1]) / (a1 + a2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walls_periodic() -> Boundaries {
        Boundaries { x: [Side::Wall, Side::Wall], y: [Side::Periodic, Side::Periodic] }
    }

    #[test]
    fn wrap_period_is_rem_euclid() {
        for len in [1.0, 0.3, 7.0, 64.0, 1e-3, 1e300] {
            let mut xs = vec![0.0, -0.0, len, -len, 2.0 * len, -2.0 * len, 3.5 * len, -3.5 * len, f64::NAN, f64::INFINITY];
            xs.extend((0..4000).map(|k| (k as f64 - 2000.0) * 0.00137 * len));
            xs.extend([len * (1.0 - f64::EPSILON), -len * (1.0 - f64::EPSILON), 2.0 * len * (1.0 - f64::EPSILON), f64::MIN_POSITIVE]);
            for x in xs {
                assert_eq!(wrap_period(x, len).to_bits(), x.rem_euclid(len).to_bits(), "x = {x:e}, len = {len:e}");
            }
        }
    }

    #[test]
    fn corner_vectors_are_area_gradient() {
        let p = [[0.1, -0.2], [1.3, 0.1], [1.1, 1.2], [-0.1, 0.9]];
        let a = corner_vectors(&p);
        let h = 1e-6;
        for k in 0..4 {
            for d in 0..2 {
                let mut q = p;
                q[k][d] += h;
                let mut r = p;
                r[k][d] -= h;
                let fd = (area(&q) - area(&r)) / (2.0 * h);
                assert!((fd - a[k][d]).abs() < 1e-9);
            }
        }
        let s: f64 = a.iter().map(|v| v[0].abs() + v[1].abs()).sum();
        assert!(s > 0.0);
        assert!((a.iter().map(|v| v[0]).sum::<f64>()).abs() < 1e-15);
    }

    /// Square cells of a spacing the positions round (0.08): at every shared vertex the corner
    /// vectors of edge neighbours are orthogonal to round-off; rectangular cells' are not, nor
    /// are diagonal neighbours'; a wall's constraint leaves them coupled.
    #[test]
    fn edge_neighbours_of_square_cells_have_orthogonal_corner_vectors() {
        let periodic = Boundaries { x: [Side::Periodic, Side::Periodic], y: [Side::Periodic, Side::Periodic] };
        for (extent, square) in [(4.0, true), (3.0, false)] {
            let m = Mesh::uniform(50, 50, [[0.0, extent], [0.0, 4.0]], periodic);
            let g = Geometry::new(&m);
            let f = FixedGeometry::of(&m, &g);
            for j in 0..50 {
                for i in 0..50 {
                    let (c, e, d) = (m.topo.cell(i, j), m.topo.cell((i + 1) % 50, j), m.topo.cell((i + 1) % 50, (j + 1) % 50));
                    // Cell c's corners 1 and 2 are e's 0 and 3, and c's corner 2 is d's 0.
                    assert_eq!(f.orthogonal((c, 1), (e, 0), [true, true]), square, "({i}, {j})");
                    assert_eq!(f.orthogonal((c, 2), (e, 3), [true, true]), square, "({i}, {j})");
                    assert!(!f.orthogonal((c, 2), (d, 0), [true, true]), "({i}, {j})");
                    assert!(!f.orthogonal((c, 1), (e, 0), [true, false]), "({i}, {j})");
                }
            }
        }
    }

    #[test]
    fn periodic_seam_shifts_corners() {
        let m = Mesh::uniform(4, 3, [[0.0, 4.0], [0.0, 3.0]], walls_periodic());
        let c = m.topo.cell(2, 2);
        let p = m.corners(c);
        assert_eq!(p[2], [3.0, 3.0]);
        assert_eq!(p[3], [2.0, 3.0]);
        assert_eq!(m.topo.constraint[m.topo.vertex(0, 1)].fix, [true, false, false]);
        assert_eq!(m.topo.constraint[m.topo.vertex(2, 1)].fix, [false, false, false]);
    }
}
