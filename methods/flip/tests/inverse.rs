//! The inverses of the interpolation equation (Eq. 21; issue 6): the exact (least-norm)
//! inverse reproduces a grid change of magnetization after the grid -> particle -> grid round
//! trip, the approximate inverse of Eq. 24 smooths it, and both conserve the total moment.

use flipmhd::mesh::{Boundaries, Geometry, Mesh, Side};
use flipmhd_flip::particles::{CellIndex, Particles, Seeding, SortScratch};
use flipmhd_flip::transfer::{gather_cells, interpolate_cells, LeastNorm, TransferScratch, Weights};
use rand::{RngExt, SeedableRng};

struct Setup {
    mesh: Mesh,
    particles: Particles,
    index: CellIndex,
    change: Vec<f64>,
}

fn setup(boundaries: Boundaries) -> Setup {
    let mesh = Mesh::uniform(16, 12, [[0.0, 1.0], [0.0, 0.75]], boundaries);
    let geom = Geometry::new(&mesh);
    let mut particles = Particles::seed(&mesh, &geom.volume, Seeding { per_cell: [3, 3], jitter: 0.4, seed: 9 });
    let mut index = CellIndex::default();
    particles.assign_cells(&mesh);
    particles.sort_by_cell(mesh.ncells(), &mut index, &mut SortScratch::default());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    // A rough change with structure at the grid scale, where the lumped inverse smooths most.
    let change = (0..mesh.ncells()).map(|_| rng.random_range(-1.0..1.0)).collect();
    Setup { mesh, particles, index, change }
}

/// Particle increments back to the grid: sum_p S_pc d_p.
fn to_grid(s: &Setup, order: usize, d: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; s.mesh.ncells()];
    gather_cells(&s.mesh, &Weights::new(&s.mesh, order, &s.particles), &s.index, |k| [d[k]], [&mut out], &mut TransferScratch::default());
    out
}

fn relative(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

#[test]
fn exact_inverse_reproduces_the_grid_change_and_the_lumped_one_does_not() {
    for boundaries in
        [Boundaries { x: [Side::Periodic; 2], y: [Side::Periodic; 2] }, Boundaries { x: [Side::Wall; 2], y: [Side::Periodic; 2] }]
    {
        for order in [1, 2] {
            let s = setup(boundaries);
            let np = s.particles.len();
            let tol = 1e-10;
            let mut exact = vec![0.0; np];
            let report = LeastNorm::default().solve(
                &s.mesh,
                &Weights::new(&s.mesh, order, &s.particles),
                &s.index,
                &|_| 1.0,
                &s.change,
                tol,
                &mut exact,
            );
            assert!(report.converged, "{report:?}");
            let back = to_grid(&s, order, &exact);
            assert!(relative(&back, &s.change) <= 2.0 * tol, "exact round trip {:e}", relative(&back, &s.change));
            // Eq. 24: d_p = sum_c S_pc r_c / N_c.
            let ones = vec![1.0; np];
            let n = to_grid(&s, order, &ones);
            let q: Vec<f64> = s.change.iter().zip(&n).map(|(r, n)| r / n).collect();
            let lumped: Vec<f64> =
                (0..np).map(|k| interpolate_cells(&s.mesh, order, s.particles.xi[k], s.particles.eta[k], [&q])[0]).collect();
            let back_lumped = to_grid(&s, order, &lumped);
            assert!(relative(&back_lumped, &s.change) > 0.1, "lumped round trip {:e}", relative(&back_lumped, &s.change));
            // Both conserve the total moment (Eq. 25).
            let total: f64 = s.change.iter().sum();
            let scale: f64 = s.change.iter().map(|v| v.abs()).sum();
            for d in [&exact, &lumped] {
                let sum: f64 = d.iter().sum();
                assert!((sum - total).abs() / scale < 1e-9, "moment {sum} vs {total}");
            }
            // The series inverse lies between: one term is the lumped inverse, more terms
            // approach the exact one.
            let mut series = vec![0.0; np];
            let mut previous = f64::INFINITY;
            for terms in [1, 2, 4, 8] {
                let res = LeastNorm::default().series(
                    &s.mesh,
                    &Weights::new(&s.mesh, order, &s.particles),
                    &s.index,
                    &|_| 1.0,
                    &s.change,
                    terms,
                    &mut series,
                );
                if terms == 1 {
                    assert!(series.iter().zip(&lumped).all(|(a, b)| (a - b).abs() < 1e-12));
                }
                assert!(res < previous, "series residual {res} after {terms} terms");
                previous = res;
            }
        }
    }
}
