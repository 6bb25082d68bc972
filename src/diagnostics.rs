//! Diagnostics of the grid solution: conserved totals, enstrophy (Eq. 38), Ohmic heating
//! (Eq. 42), the vertex divergence of B, and the vector potential for field lines.

use crate::lagrangean::magnetic::Resistive;
use crate::mesh::{Geometry, Mesh};
use crate::operators::velocity_gradient;
use crate::physics::Physics;
use crate::state::{GridState, Vec3Field};
use rayon::prelude::*;

/// Conserved totals of a solution.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Totals {
    pub mass: f64,
    pub momentum: [f64; 3],
    pub e_kin: f64,
    pub e_int: f64,
    pub e_mag: f64,
    /// Potential energy -sum m g.x.
    pub e_pot: f64,
    /// Total magnetic moment (FLIP) or volume-integrated B (grid).
    pub flux: [f64; 3],
}

impl Totals {
    pub fn e_tot(&self) -> f64 {
        self.e_kin + self.e_int + self.e_mag + self.e_pot
    }
}

/// Compensated (Kahan-Babuska) sum: totals of large energies with small changes (a nearly
/// incompressible fluid holds most of its energy as internal energy) keep their last digits.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sum {
    sum: f64,
    carry: f64,
}

/// Add `v` to the compensated sum (`sum`, `carry`).
#[inline(always)]
fn compensated_add(sum: &mut f64, carry: &mut f64, v: f64) {
    let t = *sum + v;
    // The larger and the smaller term chosen by a select rather than a branch (the same
    // operations; a sum that changes sign made the branch unpredictable).
    let (big, small) = if sum.abs() >= v.abs() { (*sum, v) } else { (v, *sum) };
    *carry += (big - t) + small;
    *sum = t;
}

impl Sum {
    #[inline]
    pub fn add(&mut self, v: f64) {
        compensated_add(&mut self.sum, &mut self.carry, v);
    }

    pub fn value(&self) -> f64 {
        self.sum + self.carry
    }
}

impl std::iter::FromIterator<f64> for Sum {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        let mut s = Sum::default();
        for v in iter {
            s.add(v);
        }
        s
    }
}

/// Items per chunk of an ordered parallel sum: the chunks, and so the bits of the result, do
/// not depend on the number of threads.
const CHUNK: usize = 2048;

/// K compensated sums side by side, lane j a [`Sum`]: the same operations as K separate
/// ones, laid out so that the compiler adds the lanes in vector registers.
#[derive(Clone, Copy)]
struct Lanes<const K: usize> {
    sum: [f64; K],
    carry: [f64; K],
}

impl<const K: usize> Lanes<K> {
    #[inline(always)]
    fn add(&mut self, v: [f64; K]) {
        for j in 0..K {
            compensated_add(&mut self.sum[j], &mut self.carry[j], v[j]);
        }
    }
}

/// `K` compensated sums over `0..n` of the terms `terms(i)`, in parallel chunks combined in
/// order.
pub fn ordered_sums<const K: usize>(n: usize, terms: impl Fn(usize) -> [f64; K] + Sync) -> [f64; K] {
    let partials: Vec<Lanes<K>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|k| {
            let mut s = Lanes { sum: [0.0; K], carry: [0.0; K] };
            for i in k * CHUNK..((k + 1) * CHUNK).min(n) {
                s.add(terms(i));
            }
            s
        })
        .collect();
    let mut total = [Sum::default(); K];
    for p in &partials {
        for (j, t) in total.iter_mut().enumerate() {
            t.add(p.sum[j]);
            t.add(p.carry[j]);
        }
    }
    total.map(|s| s.value())
}

/// Totals of the grid state: vertex momentum and kinetic energy, cell internal and magnetic
/// energy, potential energy of the vertex masses, volume-integrated B (ordered parallel sums).
pub fn grid_totals(mesh: &Mesh, geom: &Geometry, grid: &GridState, physics: &Physics) -> Totals {
    // Without gravity the potential energy's terms are +0.0, which leave its sum at +0.0.
    let [px, py, pz, e_kin, e_pot] = ordered_sums(grid.vmass.len(), |v| {
        let m = grid.vmass[v];
        let u = grid.u.get(v);
        let e_pot = physics.gravity.map_or(0.0, |g| -m * (g[0] * mesh.x[v] + g[1] * mesh.y[v]));
        [m * u[0], m * u[1], m * u[2], 0.5 * m * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]), e_pot]
    });
    let [mass, e_int, e_mag, fx, fy, fz] = ordered_sums(grid.cmass.len(), |c| {
        let vol = geom.volume[c];
        let b = grid.b.get(c);
        let e_mag = 0.5 * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) * vol;
        [grid.cmass[c], grid.cmass[c] * grid.eint[c], e_mag, b[0] * vol, b[1] * vol, b[2] * vol]
    });
    Totals { mass, momentum: [px, py, pz], e_kin, e_int, e_mag, e_pot, flux: [fx, fy, fz] }
}

/// Enstrophy, the integral of the squared vorticity (Eq. 38), from cell-average gradients.
pub fn enstrophy(mesh: &Mesh, geom: &Geometry, u: &Vec3Field) -> f64 {
    let [w2] = ordered_sums(mesh.ncells(), |c| {
        let g = velocity_gradient(&mesh.topo, geom, c, u);
        let w = g[1][0] - g[0][1];
        [w * w * geom.volume[c]]
    });
    w2
}

/// Cell vorticity dv/dx - du/dy.
pub fn vorticity(mesh: &Mesh, geom: &Geometry, u: &Vec3Field, out: &mut [f64]) {
    for (c, o) in out.iter_mut().enumerate() {
        let g = velocity_gradient(&mesh.topo, geom, c, u);
        *o = g[1][0] - g[0][1];
    }
}

/// Diagnostics that need buffers of their own.
pub struct Diagnostics {
    resistive: Resistive,
    scratch: Vec<f64>,
    phi_dirichlet: [bool; 2],
}

impl Diagnostics {
    pub fn new(mesh: &Mesh, phi_dirichlet: [bool; 2]) -> Diagnostics {
        Diagnostics { resistive: Resistive::new(mesh.ncells(), mesh.nvertices()), scratch: vec![0.0; mesh.nvertices()], phi_dirichlet }
    }

    /// Ohmic heating rate H = integral eta J^2 dV (Eq. 42), with the resistive operator's J.
    pub fn ohmic(&mut self, mesh: &Mesh, geom: &Geometry, physics: &Physics, b: &Vec3Field) -> f64 {
        match physics.eta {
            Some(eta) => self.resistive.electric_field(mesh, geom, eta, b),
            None => 0.0,
        }
    }

    /// Largest vertex divergence of B relative to max|B|/h (0 without in-plane field).
    pub fn divb(&mut self, mesh: &Mesh, geom: &Geometry, physics: &Physics, b: &Vec3Field) -> f64 {
        if physics.field.in_plane() {
            crate::projection::divergence_max(&mesh.topo, geom, self.phi_dirichlet, b, &mut self.scratch)
        } else {
            0.0
        }
    }
}
