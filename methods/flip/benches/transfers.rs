//! FLIP's particle phases apart, at 64^2, 256^2 and 1024^2 cells with 9 particles per cell,
//! on 1 and 2 threads: the particle -> grid gathers of step 1 (vertex mass and momentum,
//! Eq. 30c; cell mass and magnetization, Eqs. 7a, 9), the grid -> particle interpolation of
//! step 3 (the eight cell fields and three vertex fields of Eqs. 24 and 36), and the
//! bookkeeping of step 4 (cell assignment, counting sort, the weights of the next step), with
//! the particles in place (`sort`, the sort finds them in order) and moved (`sort_moved`).
//!
//! `cargo bench -p flipmhd-flip --bench transfers`; `-- '/256$'` runs one size.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput};
use flipmhd::mesh::{Boundaries, Geometry, Mesh, Side};
use flipmhd::state::GridState;
use flipmhd_flip::particles::{CellIndex, Particles, Seeding, SortScratch};
use flipmhd_flip::transfer::{cell_mass_magnetization, interleave, interpolate_vertices, vertex_moments, TransferScratch, Weights};
use rayon::prelude::*;
use std::time::Duration;

const ORDER: usize = 2;

/// A periodic n x n mesh with jittered particles carrying a smooth state.
struct Fixture {
    mesh: Mesh,
    geom: Geometry,
    p: Particles,
    index: CellIndex,
    weights: Weights,
    grid: GridState,
}

fn fixture(n: usize) -> Fixture {
    let periodic = Boundaries { x: [Side::Periodic, Side::Periodic], y: [Side::Periodic, Side::Periodic] };
    let mesh = Mesh::uniform(n, n, [[0.0, 1.0], [0.0, 1.0]], periodic);
    let geom = Geometry::new(&mesh);
    let mut p = Particles::seed(&mesh, &geom.volume, Seeding { per_cell: [3, 3], jitter: 0.3, seed: 3 });
    for k in 0..p.len() {
        let (x, y) = (p.x[k], p.y[k]);
        p.mass[k] = p.volume[k] * (1.0 + 0.1 * (6.0 * x).sin());
        (p.ux[k], p.uy[k], p.uz[k]) = (0.7, 0.3, 0.1 * (4.0 * y).cos());
        (p.mux[k], p.muy[k], p.muz[k]) = (0.05 * p.volume[k], 0.02 * p.volume[k], 0.0);
        p.eint[k] = 1.5;
    }
    let mut index = CellIndex::default();
    p.assign_cells(&mesh);
    p.sort_by_cell(mesh.ncells(), &mut index, &mut SortScratch::default());
    let weights = Weights::new(&mesh, ORDER, &p);
    let mut grid = GridState::new(mesh.ncells(), mesh.nvertices());
    vertex_moments(&mesh, &p, &index, &mut grid.vmass, &mut grid.u, &mut TransferScratch::default());
    cell_mass_magnetization(&mesh, &geom, &weights, &p, &index, &mut grid, &mut TransferScratch::default());
    Fixture { mesh, geom, p, index, weights, grid }
}

fn transfers(c: &mut Criterion) {
    let mut group = c.benchmark_group("flip");
    group.sample_size(10).warm_up_time(Duration::from_millis(500));
    for n in [64usize, 256, 1024] {
        group.measurement_time(Duration::from_secs(if n >= 1024 { 10 } else { 3 }));
        group.sampling_mode(if n >= 1024 { SamplingMode::Flat } else { SamplingMode::Auto });
        group.throughput(Throughput::Elements((9 * n * n) as u64));
        let mut f = fixture(n);
        let mut scratch = TransferScratch::default();
        let mut sort = SortScratch::default();
        let mut out = vec![0.0; f.p.len()];
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
            group.bench_function(BenchmarkId::new(format!("to_grid/{threads}t"), n), |b| {
                pool.install(|| {
                    b.iter(|| {
                        vertex_moments(&f.mesh, &f.p, &f.index, &mut f.grid.vmass, &mut f.grid.u, &mut scratch);
                        cell_mass_magnetization(&f.mesh, &f.geom, &f.weights, &f.p, &f.index, &mut f.grid, &mut scratch);
                    })
                })
            });
            group.bench_function(BenchmarkId::new(format!("to_particles/{threads}t"), n), |b| {
                let (g, w, mesh, p) = (&f.grid, &f.weights, &f.mesh, &f.p);
                let (mut cells, mut vertices) = (Vec::new(), Vec::new());
                pool.install(|| {
                    b.iter(|| {
                        // The fields side by side per grid point, as FLIP's grid changes are.
                        interleave([&g.eint[..], &g.m.x, &g.m.y, &g.m.z, &g.cmass, &g.b.x, &g.b.y, &g.b.z], &mut cells);
                        interleave([&g.u.x[..], &g.u.y, &g.u.z], &mut vertices);
                        let (cells, vertices) = (&cells, &vertices);
                        out.par_iter_mut().enumerate().for_each(|(k, o)| {
                            let c = w.interpolate(k, cells);
                            let v = interpolate_vertices(mesh, p.xi[k], p.eta[k], vertices);
                            *o = c.iter().sum::<f64>() + v.iter().sum::<f64>();
                        })
                    })
                })
            });
            // The particles moved by a fraction of a cell (back and forth, as convection does
            // in a step): most of them keep their cell, some cross to a neighbour.
            group.bench_function(BenchmarkId::new(format!("sort_moved/{threads}t"), n), |b| {
                let mut shift = [0.23, 0.11];
                pool.install(|| {
                    b.iter(|| {
                        let [nx, ny] = [n as f64; 2];
                        f.p.xi.par_iter_mut().for_each(|x| *x = (*x + shift[0]).rem_euclid(nx));
                        f.p.eta.par_iter_mut().for_each(|y| *y = (*y + shift[1]).rem_euclid(ny));
                        shift = shift.map(|s| -s);
                        f.p.assign_cells(&f.mesh);
                        f.p.sort_by_cell(f.mesh.ncells(), &mut f.index, &mut sort);
                        f.weights.update(&f.mesh, ORDER, &f.p);
                    })
                })
            });
            group.bench_function(BenchmarkId::new(format!("sort/{threads}t"), n), |b| {
                pool.install(|| {
                    b.iter(|| {
                        f.p.assign_cells(&f.mesh);
                        f.p.sort_by_cell(f.mesh.ncells(), &mut f.index, &mut sort);
                        f.weights.update(&f.mesh, ORDER, &f.p);
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, transfers);
criterion_main!(benches);
