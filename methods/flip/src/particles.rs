//! FLIP particles as structure-of-arrays: mass, velocity, specific internal energy, magnetic
//! moment, natural coordinates and physical position, kept sorted by cell.

use flipmhd::mesh::Mesh;

/// How particles are seeded in each cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seeding {
    /// Particles per cell along each natural direction (regular lattice).
    pub per_cell: [usize; 2],
    /// Random displacement of each lattice point, as a fraction of its lattice spacing (0..0.5).
    pub jitter: f64,
    pub seed: u64,
}

impl Default for Seeding {
    fn default() -> Self {
        Seeding { per_cell: [3, 3], jitter: 0.0, seed: 1 }
    }
}

/// Particle data, one entry per particle in every array (serde: for checkpoints).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Particles {
    pub xi: Vec<f64>,
    pub eta: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub mass: Vec<f64>,
    pub ux: Vec<f64>,
    pub uy: Vec<f64>,
    pub uz: Vec<f64>,
    /// Specific internal energy; between convection and the next particle -> grid step it also
    /// holds the particle's magnetic energy (Sec. IV.B).
    pub eint: Vec<f64>,
    pub mux: Vec<f64>,
    pub muy: Vec<f64>,
    pub muz: Vec<f64>,
    /// Initial volume of each particle (cell volume over particles per cell).
    pub volume: Vec<f64>,
    /// Index of the particle at seeding.
    pub id: Vec<u32>,
    /// Label given by the scene (e.g. heavy fluid, inside the eddy).
    pub label: Vec<u32>,
    /// Cell holding the particle.
    pub cell: Vec<u32>,
}

/// Offsets of each cell's particles after sorting: particles of cell c are
/// `start[c]..start[c+1]`.
#[derive(Clone, Debug, Default)]
pub struct CellIndex {
    pub start: Vec<usize>,
}

macro_rules! for_each_array {
    ($p:expr, $f:ident) => {
        $f(&mut $p.xi);
        $f(&mut $p.eta);
        $f(&mut $p.x);
        $f(&mut $p.y);
        $f(&mut $p.mass);
        $f(&mut $p.ux);
        $f(&mut $p.uy);
        $f(&mut $p.uz);
        $f(&mut $p.eint);
        $f(&mut $p.mux);
        $f(&mut $p.muy);
        $f(&mut $p.muz);
        $f(&mut $p.volume);
    };
}

impl Particles {
    pub fn len(&self) -> usize {
        self.mass.len()
    }

    pub fn is_empty(&self) -> bool {
        self.mass.is_empty()
    }

    /// Seed particles on a regular (optionally jittered) lattice in natural coordinates; every
    /// field except position, natural coordinates, volume and label is zero.
    pub fn seed(mesh: &Mesh, volume: &[f64], seeding: Seeding) -> Particles {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seeding.seed);
        let [px, py] = seeding.per_cell;
        let topo = &mesh.topo;
        let n = topo.ncells() * px * py;
        let mut p = Particles::default();
        let zero = |v: &mut Vec<f64>| v.resize(n, 0.0);
        for_each_array!(p, zero);
        p.id = (0..n as u32).collect();
        p.label = vec![0; n];
        p.cell = vec![0; n];
        let mut k = 0;
        for c in 0..topo.ncells() {
            let (i, j) = topo.cell_ij(c);
            for b in 0..py {
                for a in 0..px {
                    let mut s = (a as f64 + 0.5) / px as f64;
                    let mut t = (b as f64 + 0.5) / py as f64;
                    if seeding.jitter > 0.0 {
                        s += seeding.jitter * rng.random_range(-1.0..1.0) / px as f64;
                        t += seeding.jitter * rng.random_range(-1.0..1.0) / py as f64;
                    }
                    p.xi[k] = i as f64 + s;
                    p.eta[k] = j as f64 + t;
                    let q = mesh.position(p.xi[k], p.eta[k]);
                    p.x[k] = q[0];
                    p.y[k] = q[1];
                    p.volume[k] = volume[c] / (px * py) as f64;
                    p.cell[k] = c as u32;
                    k += 1;
                }
            }
        }
        p
    }

    /// Recompute each particle's cell from its natural coordinates.
    pub fn assign_cells(&mut self, mesh: &Mesh) {
        use rayon::prelude::*;
        let topo = &mesh.topo;
        self.cell.par_iter_mut().zip(self.xi.par_iter().zip(self.eta.par_iter())).for_each(|(c, (&xi, &eta))| {
            let (i, j, _, _) = mesh.natural_cell(xi, eta);
            *c = topo.cell(i, j) as u32;
        });
    }

    /// Stable counting sort by cell, using `scratch` (same length) as the buffer; fills `index`.
    /// Particles already in cell order (no particle changed cell, or none overtook another) are
    /// left in place: the stable sort's permutation is then the identity.
    pub fn sort_by_cell(&mut self, ncells: usize, index: &mut CellIndex, scratch: &mut SortScratch) {
        use rayon::prelude::*;
        let n = self.len();
        index.start.clear();
        index.start.resize(ncells + 1, 0);
        for &c in &self.cell {
            index.start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            index.start[c + 1] += index.start[c];
        }
        if self.cell.par_windows(2).all(|w| w[0] <= w[1]) {
            return;
        }
        scratch.order.resize(n, 0);
        scratch.cursor.clear();
        scratch.cursor.extend_from_slice(&index.start[..ncells]);
        for (k, &c) in self.cell.iter().enumerate() {
            let slot = &mut scratch.cursor[c as usize];
            scratch.order[*slot] = k;
            *slot += 1;
        }
        // The permutation of each array is a parallel gather (data movement only).
        let order = &scratch.order;
        let buf = &mut scratch.values;
        buf.resize(n, 0.0);
        let mut permute = |v: &mut Vec<f64>| {
            buf.par_iter_mut().zip(order.par_iter()).for_each(|(dst, &src)| *dst = v[src]);
            std::mem::swap(v, buf);
        };
        for_each_array!(self, permute);
        let ids = &mut scratch.ids;
        ids.resize(n, 0);
        for v in [&mut self.id, &mut self.label, &mut self.cell] {
            ids.par_iter_mut().zip(order.par_iter()).for_each(|(dst, &src)| *dst = v[src]);
            std::mem::swap(v, ids);
        }
    }
}

/// Buffers reused by [`Particles::sort_by_cell`] so that sorting allocates nothing once warm.
#[derive(Clone, Debug, Default)]
pub struct SortScratch {
    order: Vec<usize>,
    cursor: Vec<usize>,
    values: Vec<f64>,
    ids: Vec<u32>,
}
