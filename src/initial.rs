//! Setting up the initial state: the discrete hydrostatic balance of the grid.

use crate::error::InputError;
use crate::lagrangean::stress::{corner_force, tension};
use crate::mesh::{Geometry, Mesh};
use crate::physics::Physics;
use crate::solvers::{conjugate_gradient, CgScratch};
use crate::state::GridState;

/// The discrete hydrostatic start: the gas pressure of each cell that balances gravity and the
/// Maxwell tension on the projected grid at t = 0 ([`hydrostatic_pressure`], with the volume
/// mean of the grid's own total pressure), or bad input if the density admits no balance.
pub fn hydrostatic_start(mesh: &Mesh, geom: &Geometry, physics: &Physics, grid: &GridState) -> Result<Vec<f64>, InputError> {
    let nc = mesh.ncells();
    let b2 = |c: usize| {
        let b = grid.b.get(c);
        b[0] * b[0] + b[1] * b[1] + b[2] * b[2]
    };
    let reference: Vec<f64> = (0..nc).map(|c| physics.pressure(grid.cmass[c] / geom.volume[c], grid.eint[c]) + 0.5 * b2(c)).collect();
    let mut ptot = vec![0.0; nc];
    let residual = hydrostatic_pressure(mesh, geom, physics, grid, &reference, &mut ptot);
    if residual > 1e-8 {
        return Err(InputError::new(format!(
            "scene: the initial density admits no discrete hydrostatic balance (remaining force {residual:.2e} of gravity)"
        )));
    }
    Ok((0..nc).map(|c| ptot[c] - 0.5 * b2(c)).collect())
}

/// Cell total pressures (gas + magnetic) in discrete hydrostatic balance with gravity and
/// the Maxwell tension at every free vertex component: the least-squares solution of
/// sum_c p_c a_cv + f_v = 0 weighted by 1/m_v, by conjugate gradients; its volume mean is
/// that of `reference`. Returns the largest remaining vertex force relative to the largest
/// gravity force (zero for an exactly balanced layout).
pub fn hydrostatic_pressure(mesh: &Mesh, geom: &Geometry, physics: &Physics, grid: &GridState, reference: &[f64], out: &mut [f64]) -> f64 {
    let topo = &mesh.topo;
    let nc = topo.ncells();
    let nv = topo.nvertices();
    let g = physics.gravity.unwrap_or([0.0; 2]);
    // Explicit vertex force f_v: gravity and tension.
    let mut force = vec![[0.0; 2]; nv];
    for v in 0..nv {
        let m = grid.vmass[v];
        let mut f = [m * g[0], m * g[1]];
        if physics.field.in_plane() {
            for (c, k) in topo.vertex_cells[v].iter() {
                let t = corner_force(&tension(grid.b.get(c)), geom.corner[c][k]);
                f[0] += t[0];
                f[1] += t[1];
            }
        }
        force[v] = f;
    }
    // Apply D M^-1 D^T (free components only).
    let free = |v: usize, d: usize| !topo.constraint[v].fix[d];
    let mut vertex = vec![[0.0; 2]; nv];
    let mut apply = |p: &[f64], y: &mut [f64]| {
        for v in 0..nv {
            let mut s = [0.0; 2];
            for (c, k) in topo.vertex_cells[v].iter() {
                let a = geom.corner[c][k];
                s[0] += p[c] * a[0];
                s[1] += p[c] * a[1];
            }
            for d in 0..2 {
                vertex[v][d] = if free(v, d) { s[d] / grid.vmass[v] } else { 0.0 };
            }
        }
        for c in 0..nc {
            let a = &geom.corner[c];
            let vs = &topo.cell_vertices[c];
            y[c] = (0..4).map(|k| a[k][0] * vertex[vs[k]][0] + a[k][1] * vertex[vs[k]][1]).sum();
        }
    };
    let mut rhs = vec![0.0; nc];
    for c in 0..nc {
        let a = &geom.corner[c];
        let vs = &topo.cell_vertices[c];
        rhs[c] = -(0..4)
            .map(|k| {
                let v = vs[k];
                (0..2).filter(|&d| free(v, d)).map(|d| a[k][d] * force[v][d] / grid.vmass[v]).sum::<f64>()
            })
            .sum::<f64>();
    }
    let mut diag = vec![0.0; nc];
    for c in 0..nc {
        let a = &geom.corner[c];
        let vs = &topo.cell_vertices[c];
        diag[c] = (0..4).map(|k| (0..2).filter(|&d| free(vs[k], d)).map(|d| a[k][d] * a[k][d] / grid.vmass[vs[k]]).sum::<f64>()).sum();
    }
    out.fill(0.0);
    conjugate_gradient(&mut apply, &diag, &rhs, out, 1e-15, 20 * nc + 100, &mut CgScratch::default());
    let vol: f64 = geom.volume.iter().sum();
    let mean = |p: &[f64]| (0..nc).map(|c| p[c] * geom.volume[c]).sum::<f64>() / vol;
    let shift = mean(reference) - mean(out);
    out.iter_mut().for_each(|p| *p += shift);
    // Remaining imbalance.
    let fmax = force.iter().map(|f| f[0].abs().max(f[1].abs())).fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for v in 0..nv {
        let mut s = force[v];
        for (c, k) in topo.vertex_cells[v].iter() {
            let a = geom.corner[c][k];
            s[0] += out[c] * a[0];
            s[1] += out[c] * a[1];
        }
        for d in 0..2 {
            if free(v, d) {
                worst = worst.max(s[d].abs());
            }
        }
    }
    if fmax > 0.0 {
        worst / fmax
    } else {
        worst
    }
}
