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
        self.cell.par_iter_mut().zip(self.xi.par_iter().zip(self.eta.par_iter())).for_each(|(c, (&xi, &eta))| *c = cell_at(mesh, xi, eta));
    }

    /// Stable counting sort by cell, using `scratch` as the buffers; fills `index`.
    ///
    /// The histogram and the destinations are computed in parallel over fixed chunks of
    /// particles: each chunk counts its particles per cell over the range of cells it touches,
    /// a pass over the cells in order turns the counts into each chunk's first destinations
    /// (chunk by chunk, so earlier particles of a cell come first), and the chunks then place
    /// their particles. The stable sort's permutation is unique, so neither the chunks nor the
    /// number of threads can change it. Particles already in cell order are left in place.
    pub fn sort_by_cell(&mut self, ncells: usize, index: &mut CellIndex, scratch: &mut SortScratch) {
        use rayon::prelude::*;
        let n = self.len();
        assert!(u32::try_from(n).is_ok(), "at most 2^32 particles");
        let chunks = &mut scratch.chunks;
        chunks.resize_with(n.div_ceil(SORT_CHUNK), ChunkCells::default);
        chunks.par_iter_mut().zip(self.cell.par_chunks(SORT_CHUNK)).for_each(|(ch, cells)| ch.count(cells));
        index.start.clear();
        index.start.resize(ncells + 1, 0);
        for ch in chunks.iter() {
            for (i, &m) in ch.slots.iter().enumerate() {
                index.start[ch.lo + i + 1] += m;
            }
        }
        for c in 0..ncells {
            index.start[c + 1] += index.start[c];
        }
        let seams = (1..chunks.len()).all(|k| self.cell[k * SORT_CHUNK - 1] <= self.cell[k * SORT_CHUNK]);
        if seams && chunks.iter().all(|ch| ch.sorted) {
            return;
        }
        // First destination of each chunk's particles in each of its cells.
        let next = &mut scratch.next;
        next.clear();
        next.extend_from_slice(&index.start[..ncells]);
        for ch in chunks.iter_mut() {
            for (i, s) in ch.slots.iter_mut().enumerate() {
                let first = next[ch.lo + i];
                next[ch.lo + i] += *s;
                *s = first;
            }
        }
        let order = &mut scratch.order;
        order.resize(n, 0);
        let shared = Slots(order.as_mut_ptr());
        chunks.par_iter_mut().zip(self.cell.par_chunks(SORT_CHUNK)).enumerate().for_each(|(k, (ch, cells))| {
            for (i, &c) in cells.iter().enumerate() {
                let slot = &mut ch.slots[c as usize - ch.lo];
                // SAFETY: the destinations of all chunks together are 0..n, each given once
                // (the counting sort's prefix sums), so no two writes meet and all are in bounds.
                unsafe { shared.set(*slot, (k * SORT_CHUNK + i) as u32) };
                *slot += 1;
            }
        });
        // The permutation of each array is a parallel gather (data movement only).
        let order = &scratch.order;
        let buf = &mut scratch.values;
        buf.resize(n, 0.0);
        let mut permute = |v: &mut Vec<f64>| {
            buf.par_iter_mut().zip(order.par_iter()).for_each(|(dst, &src)| *dst = v[src as usize]);
            std::mem::swap(v, buf);
        };
        for_each_array!(self, permute);
        let ids = &mut scratch.ids;
        ids.resize(n, 0);
        for v in [&mut self.id, &mut self.label, &mut self.cell] {
            ids.par_iter_mut().zip(order.par_iter()).for_each(|(dst, &src)| *dst = v[src as usize]);
            std::mem::swap(v, ids);
        }
    }
}

/// The cell holding natural coordinates (xi, eta).
#[inline]
pub fn cell_at(mesh: &Mesh, xi: f64, eta: f64) -> u32 {
    let (i, j, _, _) = mesh.natural_cell(xi, eta);
    mesh.topo.cell(i, j) as u32
}

/// Particles per chunk of the sort's parallel passes.
const SORT_CHUNK: usize = 16384;

/// The cells a chunk of particles lies in, `lo..lo + slots.len()`: per cell the chunk's
/// particle count, then the destination of its next particle there.
#[derive(Clone, Debug, Default)]
struct ChunkCells {
    lo: usize,
    slots: Vec<usize>,
    /// Whether the chunk's particles are in cell order.
    sorted: bool,
}

impl ChunkCells {
    fn count(&mut self, cells: &[u32]) {
        let (lo, hi) = cells.iter().fold((u32::MAX, 0), |(lo, hi), &c| (lo.min(c), hi.max(c)));
        self.lo = lo as usize;
        self.slots.clear();
        self.slots.resize((hi - lo) as usize + 1, 0);
        for &c in cells {
            self.slots[(c - lo) as usize] += 1;
        }
        self.sorted = cells.windows(2).all(|w| w[0] <= w[1]);
    }
}

/// The sort's destination array, written by the chunks at disjoint places.
struct Slots(*mut u32);
// SAFETY: the chunks write disjoint elements (see `sort_by_cell`).
unsafe impl Send for Slots {}
unsafe impl Sync for Slots {}

impl Slots {
    /// # Safety
    /// `at` is in bounds and no other thread writes or reads element `at` meanwhile.
    #[inline(always)]
    unsafe fn set(&self, at: usize, value: u32) {
        // SAFETY: the caller's contract.
        unsafe { *self.0.add(at) = value };
    }
}

/// Buffers reused by [`Particles::sort_by_cell`] so that sorting allocates nothing once warm.
#[derive(Clone, Debug, Default)]
pub struct SortScratch {
    chunks: Vec<ChunkCells>,
    next: Vec<usize>,
    order: Vec<u32>,
    values: Vec<f64>,
    ids: Vec<u32>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Particles with the given cells and distinct values in every array.
    fn particles(cells: &[u32]) -> Particles {
        let n = cells.len();
        let mut p = Particles::default();
        let fill = |v: &mut Vec<f64>| v.extend((0..n).map(|k| k as f64 + 0.5));
        for_each_array!(p, fill);
        p.id = (0..n as u32).collect();
        p.label = (0..n as u32).map(|k| 3 * k).collect();
        p.cell = cells.to_vec();
        p
    }

    #[test]
    fn sort_by_cell_is_the_stable_counting_sort() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let ncells = 5000;
        let n = 3 * SORT_CHUNK + 123;
        // Sorted; sorted with a few neighbours swapped (a step of convection); random.
        let sorted: Vec<u32> = (0..n).map(|k| (k * ncells / n) as u32).collect();
        let mut nearly = sorted.clone();
        for k in (0..n).step_by(7) {
            nearly[k] = (nearly[k] as i64 + rng.random_range(-2..=2)).clamp(0, ncells as i64 - 1) as u32;
        }
        let random: Vec<u32> = (0..n).map(|_| rng.random_range(0..ncells as u32)).collect();
        let mut scratch = SortScratch::default();
        for cells in [sorted, nearly, random, vec![7; 10], vec![]] {
            let mut p = particles(&cells);
            let mut expected: Vec<usize> = (0..cells.len()).collect();
            expected.sort_by_key(|&k| cells[k]);
            let mut index = CellIndex::default();
            p.sort_by_cell(ncells, &mut index, &mut scratch);
            assert!(p.id.iter().zip(&expected).all(|(&a, &b)| a as usize == b), "stable order");
            for (j, &k) in expected.iter().enumerate() {
                assert_eq!((p.cell[j], p.label[j], p.xi[j], p.volume[j]), (cells[k], 3 * k as u32, k as f64 + 0.5, k as f64 + 0.5));
            }
            for c in 0..ncells {
                assert!(p.cell[index.start[c]..index.start[c + 1]].iter().all(|&q| q as usize == c), "index of cell {c}");
            }
            assert_eq!(index.start[ncells], cells.len());
        }
    }
}
