//! Implicit total pressure (gas + magnetic + bulk viscous) of the theta scheme.
//!
//! With the corner vectors D_cv = a_cv, vertex masses M (walls remove the constrained
//! components) and the explicit vertex forces f:
//!   u^{n+1} = u^n + dt M^-1 (D^T p* + f),
//!   p*      = p^n - K' D u^{n+1},   K'_c = (theta dt rho c^2 + lambda rho) / V_c,
//! where c^2 = gamma p / rho + B^2 / rho is the fast-magnetosonic stiffness. Eliminating
//! u^{n+1} gives the symmetric positive-definite cell system
//!   (K'^-1 + dt D M^-1 D^T) p* = K'^-1 p^n - D (u^n + dt M^-1 f),
//! so that the step is not limited by the sound or fast speed.

use crate::mesh::{Geometry, Topology};
use crate::solvers::{grid_dissection, FactorSize, NotPositiveDefinite, Pattern, SparseCholesky};
use crate::state::Vec3Field;
use std::sync::Arc;

pub struct PressureSystem {
    topo: Arc<Topology>,
    /// For each vertex, the value positions of the (incident cell, incident cell) pairs.
    element: Vec<[[usize; 4]; 4]>,
    diagonal: Vec<usize>,
    solver: SparseCholesky,
    rhs: Vec<f64>,
}

const NONE: usize = usize::MAX;

impl PressureSystem {
    /// The system eliminated in the nested-dissection order of the cell grid: its factorisation
    /// is 18-25% faster than in faer's minimum-degree order at 256^2 and 1024^2 (notes/pressure.md).
    pub fn new(topo: Arc<Topology>) -> PressureSystem {
        let axes = &topo.axes;
        let order = grid_dissection([axes[0].cells, axes[1].cells], [axes[0].periodic, axes[1].periodic]);
        PressureSystem::with_order(topo, Some(&order))
    }

    /// The system with a given elimination order of the cells (faer's minimum degree for `None`).
    pub fn with_order(topo: Arc<Topology>, order: Option<&[usize]>) -> PressureSystem {
        let nc = topo.ncells();
        let mut entries = Vec::new();
        for inc in &topo.vertex_cells {
            for (a, _) in inc.iter() {
                for (b, _) in inc.iter() {
                    entries.push((a, b));
                }
            }
        }
        let pattern = Pattern::from_entries(nc, entries);
        let element = topo
            .vertex_cells
            .iter()
            .map(|inc| {
                let mut e = [[NONE; 4]; 4];
                for k in 0..inc.len {
                    for l in 0..inc.len {
                        if inc.cell[k] >= inc.cell[l] {
                            e[k][l] = pattern.position(inc.cell[k], inc.cell[l]);
                        }
                    }
                }
                e
            })
            .collect();
        let diagonal = (0..nc).map(|c| pattern.position(c, c)).collect();
        PressureSystem { solver: SparseCholesky::with_order(pattern, order), element, diagonal, rhs: vec![0.0; nc], topo }
    }

    /// Size of the factor of the system.
    pub fn factor_size(&self) -> FactorSize {
        self.solver.factor_size()
    }

    /// Solve for p* given p^n (total), K', vertex masses, the constrained predictor
    /// w = u^n + dt M^-1 f (in-plane components) and the step. Returns p* in `pstar`.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        geom: &Geometry,
        dt: f64,
        stiffness: &[f64],
        p_old: &[f64],
        vmass: &[f64],
        predictor: &Vec3Field,
        pstar: &mut [f64],
    ) -> Result<(), NotPositiveDefinite> {
        self.assemble(geom, dt, stiffness, vmass);
        self.factorize()?;
        self.substitute(geom, stiffness, p_old, predictor, pstar);
        Ok(())
    }

    /// Numeric factorisation of the assembled matrix.
    pub fn factorize(&mut self) -> Result<(), NotPositiveDefinite> {
        self.solver.factorize()
    }

    /// p* from the factorised matrix: the right-hand side and the triangular solves.
    pub fn substitute(&mut self, geom: &Geometry, stiffness: &[f64], p_old: &[f64], predictor: &Vec3Field, pstar: &mut [f64]) {
        let topo = &self.topo;
        for c in 0..topo.ncells() {
            let a = &geom.corner[c];
            let vs = &topo.cell_vertices[c];
            let mut div = 0.0;
            for k in 0..4 {
                div += a[k][0] * predictor.x[vs[k]] + a[k][1] * predictor.y[vs[k]];
            }
            self.rhs[c] = p_old[c] / stiffness[c] - div;
        }
        self.solver.solve_in_place(&mut self.rhs);
        pstar.copy_from_slice(&self.rhs);
    }

    /// The matrix K'^-1 + dt D M^-1 D^T of the current geometry and stiffness.
    pub fn assemble(&mut self, geom: &Geometry, dt: f64, stiffness: &[f64], vmass: &[f64]) {
        let topo = &self.topo;
        let values = &mut self.solver.values;
        values.fill(0.0);
        for c in 0..topo.ncells() {
            values[self.diagonal[c]] = 1.0 / stiffness[c];
        }
        for (v, inc) in topo.vertex_cells.iter().enumerate() {
            let fix = topo.constraint[v].fix;
            let e = &self.element[v];
            let w = dt / vmass[v];
            for k in 0..inc.len {
                let ak = geom.corner[inc.cell[k]][inc.corner[k]];
                for l in 0..inc.len {
                    if e[k][l] == NONE {
                        continue;
                    }
                    let al = geom.corner[inc.cell[l]][inc.corner[l]];
                    let mut s = 0.0;
                    for d in 0..2 {
                        if !fix[d] {
                            s += ak[d] * al[d];
                        }
                    }
                    values[e[k][l]] += w * s;
                }
            }
        }
    }
}
