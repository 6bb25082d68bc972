//! Solenoidal projection of the magnetization (Eqs. 11-12, 15): B = M - G phi with phi at
//! vertices and `div G phi = div M` in the weak vertex form, so that afterwards the discrete
//! vertex divergence of B vanishes to round-off. Free potential values on conducting walls
//! give the natural condition n.B = 0 (Eq. 15); `dirichlet` directions fix phi = 0 on their
//! sides. In the all-Neumann / periodic case the operator is singular with the constants (and,
//! where the mesh admits it, the vertex checkerboard, which has zero cell gradient) as null
//! space; one vertex of each null mode is pinned, which fixes the mean without perturbing B.
//! The operator depends only on the geometry: it is factorised once on an Eulerian mesh.

use crate::mesh::{FixedGeometry, Geometry, Mesh, Topology};
use crate::operators::{cell_gradient, vertex_flux};
use crate::solvers::{colour_dissection, NotPositiveDefinite, Pattern, SparseCholesky};
use crate::state::Vec3Field;
use rayon::prelude::*;
use std::sync::Arc;

const NONE: usize = usize::MAX;

pub struct Projection {
    topo: Arc<Topology>,
    /// Unknown index of each vertex (`NONE` for Dirichlet or pinned vertices).
    unknown: Vec<usize>,
    /// Position in the value array of each (corner, corner) pair of each cell.
    element: Vec<[[usize; 4]; 4]>,
    solver: SparseCholesky,
    rhs: Vec<f64>,
    /// Potential at vertices from the last solve.
    pub phi: Vec<f64>,
    flux: Vec<f64>,
    gx: Vec<f64>,
    gy: Vec<f64>,
    /// Number of projections so far.
    pub solves: usize,
    /// Null modes of the operator that the solution is cleared of: the constant, and the
    /// vertex checkerboard.
    null_constant: bool,
    null_checkerboard: bool,
}

impl Projection {
    /// The operator of `mesh`; where the mesh stays put (`fixed_mesh`), the couplings that its
    /// geometry makes zero are left out (on square cells the red and the black vertices, i + j
    /// even or odd, do not couple: two independent blocks), and it is eliminated in the
    /// nested-dissection order of the vertex grid, colour by colour.
    pub fn new(mesh: &Mesh, geom: &Geometry, dirichlet: [bool; 2], fixed_mesh: bool) -> Result<Projection, NotPositiveDefinite> {
        let topo = mesh.topo.clone();
        let nv = topo.nvertices();
        let mut fixed = vec![false; nv];
        let mut any_dirichlet = false;
        for v in 0..nv {
            let (i, j) = topo.vertex_ij(v);
            for (d, idx) in [(0usize, i), (1usize, j)] {
                let ax = topo.axes[d];
                if dirichlet[d] && !ax.periodic && (idx == 0 || idx == ax.cells) {
                    fixed[v] = true;
                    any_dirichlet = true;
                }
            }
        }
        // The checkerboard has zero cell gradient wherever the parity is consistent.
        let checkerboard = !any_dirichlet && topo.axes.iter().all(|a| !a.periodic || a.cells % 2 == 0);
        if !any_dirichlet {
            // Constants are in the null space: pin one vertex (and one of the other parity).
            fixed[topo.vertex(0, 0)] = true;
            if checkerboard {
                fixed[topo.vertex(1, 0)] = true;
            }
        }
        let mut unknown = vec![NONE; nv];
        let mut n = 0;
        for v in 0..nv {
            if !fixed[v] {
                unknown[v] = n;
                n += 1;
            }
        }
        let fixed = fixed_mesh.then(|| FixedGeometry::of(mesh, geom));
        let coupled = |c: usize, k: usize, l: usize| k == l || !fixed.is_some_and(|f| f.orthogonal((c, k), (c, l), [true, true]));
        let mut couplings = Vec::new();
        for (c, vs) in topo.cell_vertices.iter().enumerate() {
            for k in 0..4 {
                for l in 0..4 {
                    if coupled(c, k, l) && unknown[vs[k]] != NONE && unknown[vs[l]] != NONE {
                        couplings.push((vs[k], vs[l]));
                    }
                }
            }
        }
        let pattern = Pattern::from_entries(n, couplings.iter().map(|&(a, b)| (unknown[a], unknown[b])));
        let extent = topo.axes.map(|a| a.vertices());
        let order: Vec<usize> = colour_dissection(extent, topo.axes.map(|a| a.periodic), couplings.iter().copied())
            .into_iter()
            .filter_map(|v| (unknown[v] != NONE).then_some(unknown[v]))
            .collect();
        let element = topo
            .cell_vertices
            .iter()
            .enumerate()
            .map(|(c, vs)| {
                let mut e = [[NONE; 4]; 4];
                for k in 0..4 {
                    for l in 0..4 {
                        let (a, b) = (unknown[vs[k]], unknown[vs[l]]);
                        if a != NONE && b != NONE && a >= b && coupled(c, k, l) {
                            e[k][l] = pattern.position(a, b);
                        }
                    }
                }
                e
            })
            .collect();
        let nc = topo.ncells();
        let mut p = Projection {
            solver: SparseCholesky::with_order(pattern, Some(&order)),
            unknown,
            element,
            rhs: vec![0.0; n],
            phi: vec![0.0; nv],
            flux: vec![0.0; nv],
            gx: vec![0.0; nc],
            gy: vec![0.0; nc],
            solves: 0,
            null_constant: !any_dirichlet,
            null_checkerboard: checkerboard,
            topo,
        };
        p.update_geometry(geom)?;
        Ok(p)
    }

    /// Reassemble and refactorise the operator for a new geometry (Lagrangean mesh motion).
    pub fn update_geometry(&mut self, geom: &Geometry) -> Result<(), NotPositiveDefinite> {
        let values = &mut self.solver.values;
        values.fill(0.0);
        for (c, e) in self.element.iter().enumerate() {
            let a = &geom.corner[c];
            let iv = 1.0 / geom.volume[c];
            for k in 0..4 {
                for l in 0..4 {
                    if e[k][l] != NONE {
                        values[e[k][l]] += (a[k][0] * a[l][0] + a[k][1] * a[l][1]) * iv;
                    }
                }
            }
        }
        self.solver.factorize()
    }

    /// B = M - G phi (Eq. 11) with div B = 0 (Eq. 12); B_z = M_z.
    pub fn project(&mut self, geom: &Geometry, m: &Vec3Field, b: &mut Vec3Field) {
        self.potential_of(geom, &m.x, &m.y);
        self.solves += 1;
        cell_gradient(&self.topo, geom, &self.phi, &mut self.gx, &mut self.gy);
        for c in 0..m.len() {
            b.x[c] = m.x[c] - self.gx[c];
            b.y[c] = m.y[c] - self.gy[c];
        }
        b.z.copy_from_slice(&m.z);
    }

    /// phi minimising || (fx, fy) - G phi || in the volume-weighted norm.
    fn potential_of(&mut self, geom: &Geometry, fx: &[f64], fy: &[f64]) {
        vertex_flux(&self.topo, geom, fx, fy, &mut self.flux);
        for (v, &u) in self.unknown.iter().enumerate() {
            if u != NONE {
                // A phi = G^T V f = -flux.
                self.rhs[u] = -self.flux[v];
            }
        }
        self.solver.solve_in_place(&mut self.rhs);
        for (v, &u) in self.unknown.iter().enumerate() {
            self.phi[v] = if u != NONE { self.rhs[u] } else { 0.0 };
        }
        // The pinned vertices fix the null modes arbitrarily; clear them (zero mean, no
        // checkerboard), which leaves the cell gradient as it is.
        let n = self.phi.len() as f64;
        if self.null_checkerboard {
            let parity = |v: usize| {
                let (i, j) = self.topo.vertex_ij(v);
                if (i + j) % 2 == 0 {
                    1.0
                } else {
                    -1.0
                }
            };
            let c = (0..self.phi.len()).map(|v| parity(v) * self.phi[v]).sum::<f64>() / n;
            for v in 0..self.phi.len() {
                self.phi[v] -= c * parity(v);
            }
        }
        if self.null_constant {
            let mean = self.phi.iter().sum::<f64>() / n;
            self.phi.iter_mut().for_each(|p| *p -= mean);
        }
    }

    /// Vertex potential A_z of an in-plane field, B ~ curl(A_z z), in the least-squares sense;
    /// a mean field across a periodic direction becomes the linear part of A_z.
    pub fn vector_potential(&mut self, mesh: &Mesh, geom: &Geometry, b: &Vec3Field, out: &mut [f64]) {
        let nc = b.len();
        // curl(A z) = (dA/dy, -dA/dx), so grad A = (-B_y, B_x).
        let mut gx: Vec<f64> = b.y.iter().map(|v| -v).collect();
        let mut gy: Vec<f64> = b.x.clone();
        let vol: f64 = geom.volume.iter().sum();
        let mut mean = [0.0; 2];
        for (d, g) in [(0usize, &mut gx), (1usize, &mut gy)] {
            if self.topo.axes[d].periodic {
                mean[d] = (0..nc).map(|c| g[c] * geom.volume[c]).sum::<f64>() / vol;
                for v in g.iter_mut() {
                    *v -= mean[d];
                }
            }
        }
        self.potential_of(geom, &gx, &gy);
        let (lo, _) = mesh.domain();
        for v in 0..out.len() {
            out[v] = self.phi[v] + mean[0] * (mesh.x[v] - lo[0]) + mean[1] * (mesh.y[v] - lo[1]);
        }
    }
}

/// Largest vertex divergence of an in-plane cell field relative to max|B|/h, over the vertices
/// where the projection makes it vanish: all but those on `dirichlet` sides, where phi = 0
/// leaves the flux through the boundary free.
pub fn divergence_max(topo: &Topology, geom: &Geometry, dirichlet: [bool; 2], b: &Vec3Field, scratch: &mut [f64]) -> f64 {
    vertex_flux(topo, geom, &b.x, &b.y, scratch);
    // Maxima do not depend on the order of evaluation: parallel, the same bits.
    let bmax = (0..b.len()).into_par_iter().map(|c| (b.x[c] * b.x[c] + b.y[c] * b.y[c]).sqrt()).reduce(|| 0.0, f64::max);
    if bmax == 0.0 {
        return 0.0;
    }
    let flux = &*scratch;
    topo.vertex_cells
        .par_iter()
        .enumerate()
        .map(|(v, inc)| {
            let (i, j) = topo.vertex_ij(v);
            let on_dirichlet =
                [i, j].iter().enumerate().any(|(d, &k)| dirichlet[d] && !topo.axes[d].periodic && (k == 0 || k == topo.axes[d].cells));
            if on_dirichlet {
                return 0.0;
            }
            let dual: f64 = inc.iter().map(|(c, _)| 0.25 * geom.volume[c]).sum();
            let h = dual.sqrt();
            flux[v].abs() / dual * h / bmax
        })
        .reduce(|| 0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Boundaries, Side};

    /// On square cells the operator's couplings of the red and the black vertices are
    /// round-off of zero: left out, the two colours are two blocks (walls or not: phi is free
    /// there), and the projected field is that of the whole operator to round-off, with no
    /// vertex divergence left.
    #[test]
    fn square_cells_project_in_two_blocks_with_the_same_field() {
        for x in [Side::Periodic, Side::Wall] {
            let mesh = Mesh::uniform(50, 50, [[0.0, 4.0], [0.0, 4.0]], Boundaries { x: [x, x], y: [Side::Periodic, Side::Periodic] });
            let geom = Geometry::new(&mesh);
            let nc = mesh.ncells();
            let mut m = Vec3Field::zeros(nc);
            for c in 0..nc {
                let (i, j) = mesh.topo.cell_ij(c);
                m.set(c, [(0.3 * i as f64).sin() + 0.2 * (0.7 * j as f64).cos(), (0.5 * (i + 2 * j) as f64).cos(), 0.0]);
            }
            let project = |fixed_mesh: bool| {
                let mut p = Projection::new(&mesh, &geom, [false, false], fixed_mesh).expect("positive definite");
                let mut b = Vec3Field::zeros(nc);
                p.project(&geom, &m, &mut b);
                (b, p.solver.blocks())
            };
            let ((whole, one), (split, two)) = (project(false), project(true));
            assert_eq!((one, two), (1, 2), "x {x:?}");
            let err = (0..nc).fold(0.0f64, |a, c| a.max((whole.x[c] - split.x[c]).abs()).max((whole.y[c] - split.y[c]).abs()));
            assert!(err < 1e-13, "x {x:?}: {err:e}");
            let mut scratch = vec![0.0; mesh.nvertices()];
            let div = divergence_max(&mesh.topo, &geom, [false, false], &split, &mut scratch);
            assert!(div < 1e-12, "x {x:?}: divergence {div:e}");
        }
    }
}
