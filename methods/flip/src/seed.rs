//! Seeding the particles with a scene's initial condition.

use crate::particles::{CellIndex, Particles, Seeding, SortScratch};
use crate::transfer::{gather_cells, LeastNorm, TransferScratch, Weights};
use flipmhd::error::InputError;
use flipmhd::mesh::{Geometry, Mesh};
use flipmhd::physics::Physics;
use flipmhd::scene::InitialCondition;

/// Particles on the seeding lattice, sorted by cell, with the initial condition's mass
/// (rho V_p), velocity, specific internal energy, magnetic moment (B V_p: M = B is a valid
/// magnetization, Eq. 10) and label. The particle volumes V_p are the cell volumes shared out
/// so that sum_p V_p S_pc = V_c exactly (least-norm correction of V_c / ppc on a mesh that is
/// not uniform), so that a uniform state interpolates to a uniform grid state on any mesh.
pub fn seed_particles(
    mesh: &Mesh,
    geom: &Geometry,
    order: usize,
    init: &dyn InitialCondition,
    physics: &Physics,
    seeding: Seeding,
) -> Result<Particles, InputError> {
    let mut p = Particles::seed(mesh, &geom.volume, seeding);
    let mut index = CellIndex::default();
    p.assign_cells(mesh);
    p.sort_by_cell(mesh.ncells(), &mut index, &mut SortScratch::default());
    share_volumes(mesh, geom, order, &mut p, &index)?;
    for k in 0..p.len() {
        let x = [p.x[k], p.y[k]];
        let rho = init.density(x);
        let pr = init.pressure(x);
        if !(rho > 0.0 && rho.is_finite()) {
            return Err(InputError::new(format!("scene: initial density {rho} is not positive at ({:.4}, {:.4})", x[0], x[1])));
        }
        if !(pr >= 0.0 && pr.is_finite()) {
            return Err(InputError::new(format!("scene: initial pressure {pr} is negative at ({:.4}, {:.4})", x[0], x[1])));
        }
        let u = init.velocity(x);
        if !u.iter().all(|v| v.is_finite()) {
            return Err(InputError::new(format!("scene: initial velocity is not finite at ({:.4}, {:.4})", x[0], x[1])));
        }
        p.mass[k] = rho * p.volume[k];
        p.ux[k] = u[0];
        p.uy[k] = u[1];
        p.uz[k] = u[2];
        p.eint[k] = physics.internal_energy(rho, pr);
        if physics.field.any() {
            let b = init.field(x);
            if !b.iter().all(|v| v.is_finite()) {
                return Err(InputError::new(format!("scene: initial field is not finite at ({:.4}, {:.4})", x[0], x[1])));
            }
            p.mux[k] = b[0] * p.volume[k];
            p.muy[k] = b[1] * p.volume[k];
            p.muz[k] = b[2] * p.volume[k];
        }
        p.label[k] = init.label(x);
    }
    Ok(p)
}

/// Correct the particle volumes so that they interpolate to the cell volumes exactly.
fn share_volumes(mesh: &Mesh, geom: &Geometry, order: usize, p: &mut Particles, index: &CellIndex) -> Result<(), InputError> {
    let nc = mesh.ncells();
    let mut sums = vec![0.0; nc];
    let mut scratch = TransferScratch::default();
    let w = Weights::new(mesh, order, p);
    gather_cells(mesh, &w, index, |k| [p.volume[k]], [&mut sums], &mut scratch);
    let residual: Vec<f64> = (0..nc).map(|c| geom.volume[c] - sums[c]).collect();
    let worst = (0..nc).map(|c| residual[c].abs() / geom.volume[c]).fold(0.0, f64::max);
    if worst < 1e-14 {
        return Ok(());
    }
    // The relative correction d_p of each volume, least-norm in the volume-weighted sense:
    // sum_p V_p S_pc d_p = r_c, V_p -> V_p (1 + d_p).
    let mut dv = vec![0.0; p.len()];
    let first = p.volume.clone();
    let report = LeastNorm::default().solve(mesh, &w, index, &|k| first[k], &residual, 1e-14, &mut dv);
    if report.relative_residual > 1e-10 {
        return Err(InputError::new(format!("mesh: particle volumes do not match the cells (residual {:.1e})", report.relative_residual)));
    }
    for (v, d) in p.volume.iter_mut().zip(dv) {
        *v *= 1.0 + d;
        if !(*v > 0.0) {
            return Err(InputError::new(
                "mesh: too rough for the B-spline order: the particle volumes cannot reproduce the cell volumes with positive values",
            ));
        }
    }
    Ok(())
}
