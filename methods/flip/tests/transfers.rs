//! Foundation contract (issue 2), FLIP's part: the B-spline shapes and the particle <-> grid
//! transfers on any quadrilateral mesh.

use flipmhd::mesh::{Axis, Boundaries, Geometry, Mesh, Side};
use flipmhd::state::GridState;
use flipmhd_flip::particles::{CellIndex, Particles, Seeding, SortScratch};
use flipmhd_flip::shapes::CellStencil;
use flipmhd_flip::transfer::{cell_mass, interpolate_vertices, vertex_moments, TransferScratch, Weights};
use rand::{RngExt, SeedableRng};

fn walls_periodic() -> Boundaries {
    Boundaries { x: [Side::Wall, Side::Wall], y: [Side::Periodic, Side::Periodic] }
}

#[test]
fn partition_of_unity_everywhere() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for order in 0..=2 {
        for periodic in [[false, true], [true, true], [false, false]] {
            let axes = [Axis { cells: 7, periodic: periodic[0] }, Axis { cells: 5, periodic: periodic[1] }];
            let mut points: Vec<[f64; 2]> = (0..2000).map(|_| [rng.random_range(0.0..7.0), rng.random_range(0.0..5.0)]).collect();
            // Walls, seams and the neighbourhood of both.
            for &xi in &[0.0, 1e-13, 0.5, 0.999999, 6.0, 6.5, 7.0 - 1e-13, 7.0] {
                for &eta in &[0.0, 1e-13, 2.5, 5.0 - 1e-13, 5.0] {
                    points.push([xi, eta]);
                }
            }
            for p in points {
                let st = CellStencil::new(order, axes, p[0], p[1]);
                let mut sum = 0.0;
                st.for_each(7, |c, w| {
                    assert!(c < 35 && w >= 0.0);
                    sum += w;
                });
                assert!((sum - 1.0).abs() < 1e-14, "order {order} periodic {periodic:?} at {p:?}: sum {sum}");
            }
        }
    }
}

#[test]
fn particle_grid_transfers_conserve_mass_and_momentum() {
    let mesh = Mesh::uniform(9, 7, [[0.0, 2.0], [0.0, 1.5]], walls_periodic()).perturbed(0.2, 3);
    let geom = Geometry::new(&mesh);
    let mut p = Particles::seed(&mesh, &geom.volume, Seeding { per_cell: [3, 3], jitter: 0.45, seed: 11 });
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for k in 0..p.len() {
        p.mass[k] = rng.random_range(0.5..2.0);
        p.ux[k] = rng.random_range(-1.0..1.0);
        p.uy[k] = rng.random_range(-1.0..1.0);
        p.uz[k] = rng.random_range(-1.0..1.0);
    }
    let mut index = CellIndex::default();
    p.assign_cells(&mesh);
    p.sort_by_cell(mesh.ncells(), &mut index, &mut SortScratch::default());
    let mut grid = GridState::new(mesh.ncells(), mesh.nvertices());
    let mut scratch = TransferScratch::default();
    vertex_moments(&mesh, &p, &index, &mut grid.vmass, &mut grid.u, &mut scratch);
    for order in 0..=2 {
        cell_mass(&mesh, &Weights::new(&mesh, order, &p), &p, &index, &mut grid, &mut scratch);
        let rel = (grid.cmass.iter().sum::<f64>() - p.mass.iter().sum::<f64>()).abs() / p.mass.iter().sum::<f64>();
        assert!(rel < 1e-12, "cell mass, order {order}: {rel:e}");
    }
    let mp: f64 = p.mass.iter().sum();
    let mv: f64 = grid.vmass.iter().sum();
    assert!((mv - mp).abs() / mp < 1e-12);
    for (pu, gu) in [(&p.ux, &grid.u.x), (&p.uy, &grid.u.y), (&p.uz, &grid.u.z)] {
        let particles: f64 = (0..p.len()).map(|k| p.mass[k] * pu[k]).sum();
        let grid_momentum: f64 = (0..grid.vmass.len()).map(|v| grid.vmass[v] * gu[v]).sum();
        let scale: f64 = (0..p.len()).map(|k| (p.mass[k] * pu[k]).abs()).sum();
        assert!((particles - grid_momentum).abs() / scale < 1e-12);
    }
    // Grid -> particles: the momentum of interpolated increments equals the grid's.
    let du: Vec<f64> = (0..mesh.nvertices()).map(|_| rng.random_range(-1.0..1.0)).collect();
    let particles: f64 = (0..p.len()).map(|k| p.mass[k] * interpolate_vertices(&mesh, p.xi[k], p.eta[k], du.as_chunks::<1>().0)[0]).sum();
    let grid_momentum: f64 = (0..mesh.nvertices()).map(|v| grid.vmass[v] * du[v]).sum();
    let scale: f64 = (0..mesh.nvertices()).map(|v| (grid.vmass[v] * du[v]).abs()).sum();
    assert!((particles - grid_momentum).abs() / scale < 1e-12);
}
