//! FLIP-MHD (Brackbill 1991, Secs. III-IV): particles carry mass, momentum,
//! internal energy and magnetic moment; the grid sees them through B-spline interpolation and
//! gives back increments only.
//!
//! Step 1 (particle -> grid): vertex mass and velocity with the bilinear weights of Eq. 6
//! (Eq. 30c), cell mass and magnetization M_c V_c = sum_p mu_p S_pc (Eq. 9); after the
//! projection the particle magnetic energy e_p (Eq. 31a) carried through the last convection
//! is taken out of the particle internal energy before the cell internal energy is formed.
//! Step 3 (grid -> particle): du_p and di_p interpolated from the grid changes, dmu_p by the
//! approximate inverse (Eq. 24) or the least-norm inverse, with the internal-energy
//! correction of Eq. 36 for the lumped inverse; then e_p is added to the internal energy so
//! that convection carries the magnetic energy (Sec. IV.B). Particles keep their natural
//! coordinates through the phase (dS/dt = 0, Eq. 23), so their new positions are the bilinear
//! image of the moved mesh.
//! Step 4 (convection): the mesh returns to its Eulerian place and each particle is located on
//! it again.

pub mod particles;
pub mod seed;
pub mod shapes;
pub mod transfer;

use crate::particles::{cell_at, CellIndex, Particles, Seeding, SortScratch};
use crate::seed::seed_particles;
use crate::shapes::MAX_ORDER;
use crate::transfer::{
    cell_internal_energy, cell_mass, cell_mass_magnetization, gather_cells_updating, interleave, interpolate_vertices, vertex_moments,
    LeastNorm, TransferScratch, Weights,
};
use flipmhd::backend::{Backend, BackendArrays, Ctx, Method, Moved, ParticleArrays};
use flipmhd::checkpoint::{decode, encode};
use flipmhd::diagnostics::{ordered_sums, Totals};
use flipmhd::error::{InputError, Place, Trouble};
use flipmhd::mesh::Mesh;
use flipmhd::quadrature::integrate_initial;
use flipmhd::scene::{params_table, parse_table, InitialCondition, Settings};
use flipmhd::simulation::Phase;
use flipmhd::state::{GridState, Vec3Field};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

/// How FLIP transfers the change of magnetization to the particles.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Inverse {
    /// The approximate (row-lumped) inverse of Eq. 24.
    #[default]
    Lumped,
    /// The least-norm solution of the interpolation equation (Eq. 21) by conjugate gradients.
    Exact,
    /// A truncated series between the two: `series_terms` preconditioned Richardson terms
    /// (one term is the lumped inverse).
    Series,
}

/// Relative tolerance of the least-norm solve of the exact initial moments.
pub const INIT_TOL: f64 = 1e-13;

/// How FLIP's initial particle moments are set.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum InitMoments {
    /// The least-norm solution of Eq. 21 whose grid magnetization is the exact cell average of
    /// the initial field (issue 11).
    #[default]
    Exact,
    /// mu_p = B(x_p) V_p, the field at the particle (the paper's start, Fig. 1).
    Interpolated,
}

/// FLIP's own `[method]` keys.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Options {
    /// Particles per cell along each natural direction (regular lattice).
    pub ppc: [usize; 2],
    /// Random displacement of the seeding lattice, as a fraction of its spacing.
    pub jitter: f64,
    pub seed: u64,
    /// B-spline order of the cell shapes (Eqs. 6-8).
    pub order: usize,
    pub inverse: Inverse,
    /// Relative tolerance of the conjugate-gradient solves of the exact inverse.
    pub cg_tol: f64,
    /// Number of terms of the series inverse.
    pub series_terms: usize,
    pub init_moments: InitMoments,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            ppc: [3, 3],
            jitter: 0.0,
            seed: 1,
            order: 2,
            inverse: Inverse::Lumped,
            cg_tol: 1e-10,
            series_terms: 2,
            init_moments: InitMoments::Exact,
        }
    }
}

impl Options {
    /// Parse and check the keys (unknown ones are bad input naming them) for a scene.
    pub fn parse(keys: &toml::Table, settings: &Settings) -> Result<Options, InputError> {
        let o: Options = parse_table("method", keys)?;
        let bad = |msg: String| Err(InputError::new(msg));
        if o.ppc[0] < 1 || o.ppc[1] < 1 {
            return bad(format!("method.ppc = {:?} needs at least one particle per direction", o.ppc));
        }
        if !(0.0..0.5).contains(&o.jitter) {
            return bad(format!("method.jitter = {} must lie in [0, 0.5)", o.jitter));
        }
        if o.order > MAX_ORDER {
            return bad(format!("method.order = {} must be 0, 1 or 2", o.order));
        }
        if !(o.cg_tol > 0.0 && o.cg_tol < 1.0) {
            return bad(format!("method.cg_tol = {} must lie in (0, 1)", o.cg_tol));
        }
        if o.series_terms < 1 {
            return bad("method.series_terms must be at least 1".to_string());
        }
        settings.require_cells(o.order + 1, &format!("B-spline order {}", o.order))?;
        Ok(o)
    }
}

/// The registry entry of the FLIP back end (`method.kind = "flip"`).
pub struct FlipMethod;

impl Method for FlipMethod {
    fn name(&self) -> &'static str {
        "flip"
    }

    fn build(&self, keys: &toml::Table, settings: &Settings) -> Result<Box<dyn Backend>, InputError> {
        Ok(Box::new(Flip::new(Options::parse(keys, settings)?)))
    }
}

/// The FLIP back end.
pub struct Flip {
    particles: Particles,
    index: CellIndex,
    sort: SortScratch,
    transfer: TransferScratch,
    /// Every particle's cell weights, updated at each sort and reused by every transfer.
    weights: Weights,
    least_norm: LeastNorm,
    options: Options,
    order: usize,
    /// Vertex velocity as interpolated from the particles, before the boundary conditions.
    raw_u: Vec3Field,
    /// N_c = sum_p S_pc (Eq. 24).
    weight_sum: Vec<f64>,
    /// Grid changes of the step: vertex velocity (side by side per vertex), cell specific
    /// internal energy, the change of M_c V_c.
    delta_u: Vec<[f64; 3]>,
    delta_e: Vec<f64>,
    delta_mv: Vec3Field,
    /// What the particles interpolate from the cells with a field, side by side per cell:
    /// dE_c, dMV_c / N_c (the lumped inverse), B_c . dMV_c / N_c (the first sum of Eq. 36) and
    /// the Lagrangean B_c.
    cell_changes: Vec<[f64; 8]>,
    /// B_c side by side per cell, for the particle magnetic energy.
    b_cells: Vec<[f64; 3]>,
    /// Moment increments per particle from the series or exact inverse.
    dmu: [Vec<f64>; 3],
    negative_now: usize,
    negative_max: usize,
    negative_events: usize,
    /// Solves of the series or exact inverse: count, iterations (terms), worst residual.
    cg_iterations: usize,
    cg_solves: usize,
    cg_worst_residual: f64,
    /// Wall time of the cell sort (with the weights update) inside the convections so far,
    /// for the phase clock (two clock reads a step).
    sort_time: std::time::Duration,
}

impl Flip {
    pub fn new(options: Options) -> Flip {
        Flip {
            particles: Particles::default(),
            index: CellIndex::default(),
            sort: SortScratch::default(),
            transfer: TransferScratch::default(),
            weights: Weights::default(),
            least_norm: LeastNorm::default(),
            order: options.order,
            options,
            raw_u: Vec3Field::default(),
            weight_sum: Vec::new(),
            delta_u: Vec::new(),
            delta_e: Vec::new(),
            delta_mv: Vec3Field::default(),
            cell_changes: Vec::new(),
            b_cells: Vec::new(),
            dmu: [Vec::new(), Vec::new(), Vec::new()],
            negative_now: 0,
            negative_max: 0,
            negative_events: 0,
            cg_iterations: 0,
            cg_solves: 0,
            cg_worst_residual: 0.0,
            sort_time: std::time::Duration::ZERO,
        }
    }

    /// The particles (read-only).
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    fn sort(&mut self, mesh: &Mesh) {
        self.particles.assign_cells(mesh);
        self.sort_located(mesh);
    }

    /// [`Flip::sort`] for particles whose cells are already assigned (by the convection).
    fn sort_located(&mut self, mesh: &Mesh) {
        self.particles.sort_by_cell(mesh.ncells(), &mut self.index, &mut self.sort);
        self.weights.update(mesh, self.order, &self.particles);
    }

    /// Particle -> vertices (Eq. 30c): vertex mass and velocity, which step 3 takes the change
    /// from.
    fn gather_vertices(&mut self, mesh: &Mesh, vmass: &mut [f64], u: &mut Vec3Field) {
        vertex_moments(mesh, &self.particles, &self.index, vmass, u, &mut self.transfer);
        self.raw_u.copy_from(u);
    }

    /// Particle -> cells (Eqs. 7a, 9): cell mass and magnetization M_c V_c = sum_p mu_p S_pc.
    fn gather_cells(&mut self, ctx: &Ctx, grid: &mut GridState) {
        let p = &self.particles;
        if ctx.physics.field.any() {
            cell_mass_magnetization(ctx.mesh, ctx.geom, &self.weights, p, &self.index, grid, &mut self.transfer);
        } else {
            cell_mass(ctx.mesh, &self.weights, p, &self.index, grid, &mut self.transfer);
        }
    }

    /// Add the particle magnetic energy e_p = mu_p . B_p / (2 m_p) (Eq. 31a), with B_p
    /// interpolated from the grid's B, to the particle internal energies.
    fn add_magnetic_energy(&mut self, grid: &GridState) {
        interleave([&grid.b.x, &grid.b.y, &grid.b.z], &mut self.b_cells);
        let (b, w) = (&self.b_cells, &self.weights);
        let p = &mut self.particles;
        (&mut p.eint, &p.mass, (&p.mux, &p.muy, &p.muz)).into_par_iter().enumerate().for_each(|(k, (e, &m, (mx, my, mz)))| {
            let bp = w.interpolate(k, b);
            *e += 0.5 * (mx * bp[0] + my * bp[1] + mz * bp[2]) / m;
        });
    }

    /// Initial moments whose grid magnetization is the exact cell average of the field: the
    /// least-norm solution of sum_p mu_p S_pc = int_c B dV (Eq. 21) weighted by the particle
    /// volumes, mu_p = V_p sum_c S_pc l_c.
    fn exact_moments(&mut self, ctx: &Ctx, init: &dyn InitialCondition) -> Result<(), InputError> {
        let exact = integrate_initial(ctx.mesh, init, ctx.physics)?;
        let p = &self.particles;
        let mut out = vec![0.0; p.len()];
        let mut moments = [Vec::new(), Vec::new(), Vec::new()];
        for (d, r) in [&exact.flux.x, &exact.flux.y, &exact.flux.z].into_iter().enumerate() {
            if r.iter().all(|v| *v == 0.0) {
                moments[d] = vec![0.0; p.len()];
                continue;
            }
            let report = self.least_norm.solve(ctx.mesh, &self.weights, &self.index, &|k| p.volume[k], r, INIT_TOL, &mut out);
            if !report.converged && report.relative_residual > 10.0 * INIT_TOL {
                return Err(InputError::new(format!(
                    "scene: the exact initial moments did not converge (relative residual {:.2e})",
                    report.relative_residual
                )));
            }
            moments[d] = out.iter().zip(&p.volume).map(|(l, v)| l * v).collect();
        }
        let [mx, my, mz] = moments;
        (self.particles.mux, self.particles.muy, self.particles.muz) = (mx, my, mz);
        Ok(())
    }

    /// Cell specific internal energy from the particles (Eq. 7a, mass-weighted).
    fn internal_energy(&mut self, ctx: &Ctx, grid: &mut GridState) {
        cell_internal_energy(ctx.mesh, &self.weights, &self.particles, &self.index, grid, &mut self.transfer);
    }

    /// Grid changes for the particles: du, di, d(MV)/N_c and B . d(MV)/N_c.
    fn grid_changes(&mut self, ctx: &Ctx, moved: &Moved, start: &GridState) {
        let lag = moved.state;
        let raw = &self.raw_u;
        for (v, du) in self.delta_u.iter_mut().enumerate() {
            *du = [lag.u.x[v] - raw.x[v], lag.u.y[v] - raw.y[v], lag.u.z[v] - raw.z[v]];
        }
        for c in 0..self.delta_e.len() {
            self.delta_e[c] = lag.eint[c] - start.eint[c];
        }
        if !ctx.physics.field.any() {
            return;
        }
        let (v_old, v_new) = (&ctx.geom.volume, &moved.geom.volume);
        for c in 0..self.delta_e.len() {
            let r = [
                lag.m.x[c] * v_new[c] - start.m.x[c] * v_old[c],
                lag.m.y[c] * v_new[c] - start.m.y[c] * v_old[c],
                lag.m.z[c] * v_new[c] - start.m.z[c] * v_old[c],
            ];
            let n = self.weight_sum[c];
            let q = [r[0] / n, r[1] / n, r[2] / n];
            self.delta_mv.set(c, r);
            let b = lag.b.get(c);
            let b_dot_q = b[0] * q[0] + b[1] * q[1] + b[2] * q[2];
            self.cell_changes[c] = [self.delta_e[c], q[0], q[1], q[2], b_dot_q, b[0], b[1], b[2]];
        }
    }

    /// Moment increments of the series or exact inverse: sum_p S_pc dmu_p = d(M_c V_c)
    /// for each component, solved to the CG tolerance or by `series_terms` terms.
    fn solved_increments(&mut self, mesh: &Mesh) -> Result<(), Trouble> {
        let p = &self.particles;
        for (d, r) in [&self.delta_mv.x, &self.delta_mv.y, &self.delta_mv.z].into_iter().enumerate() {
            self.dmu[d].resize(p.len(), 0.0);
            let (residual, iterations) = match self.options.inverse {
                Inverse::Exact => {
                    let tol = self.options.cg_tol;
                    let report = self.least_norm.solve(mesh, &self.weights, &self.index, &|_| 1.0, r, tol, &mut self.dmu[d]);
                    if !report.converged {
                        return Err(Trouble::new(
                            Place::Solver("exact inverse"),
                            "relative residual",
                            report.relative_residual,
                            "CG did not converge:",
                        ));
                    }
                    (report.relative_residual, report.iterations)
                }
                _ => {
                    let terms = self.options.series_terms;
                    (self.least_norm.series(mesh, &self.weights, &self.index, &|_| 1.0, r, terms, &mut self.dmu[d]), terms)
                }
            };
            self.cg_solves += 1;
            self.cg_iterations += iterations;
            self.cg_worst_residual = self.cg_worst_residual.max(residual);
        }
        Ok(())
    }
}

impl Backend for Flip {
    fn name(&self) -> &'static str {
        FlipMethod.name()
    }

    fn options(&self) -> toml::Table {
        params_table(&self.options)
    }

    /// Particles on the seeding lattice carrying the initial condition (`seed_particles`), and
    /// their grid.
    fn initialize(&mut self, ctx: &Ctx, init: &dyn InitialCondition, grid: &mut GridState) -> Result<(), InputError> {
        let m = &self.options;
        let seeding = Seeding { per_cell: m.ppc, jitter: m.jitter, seed: m.seed };
        self.particles = seed_particles(ctx.mesh, ctx.geom, self.order, init, ctx.physics, seeding)?;
        self.sort(ctx.mesh);
        let (nc, nv) = (ctx.mesh.ncells(), ctx.mesh.nvertices());
        self.raw_u = Vec3Field::zeros(nv);
        self.delta_u = vec![[0.0; 3]; nv];
        self.delta_e = vec![0.0; nc];
        self.weight_sum = vec![0.0; nc];
        self.delta_mv = Vec3Field::zeros(nc);
        self.cell_changes = vec![[0.0; 8]; nc];
        if ctx.physics.field.any() && self.options.init_moments == InitMoments::Exact {
            self.exact_moments(ctx, init)?;
        }
        self.gather_vertices(ctx.mesh, &mut grid.vmass, &mut grid.u);
        self.gather_cells(ctx, grid);
        self.internal_energy(ctx, grid);
        Ok(())
    }

    /// Shift particle internal energies so that the grid pressures hold the discrete
    /// hydrostatic balance: the least-norm change with sum_p m_p S_pc di_p = dE_c.
    fn balance(&mut self, ctx: &Ctx, grid: &mut GridState, p_gas: &[f64]) -> Result<(), InputError> {
        let (geom, gamma) = (ctx.geom, ctx.physics.gamma);
        let change: Vec<f64> =
            (0..grid.cmass.len()).map(|c| p_gas[c] * geom.volume[c] / (gamma - 1.0) - grid.cmass[c] * grid.eint[c]).collect();
        let mut di = vec![0.0; self.particles.len()];
        let p = &self.particles;
        let report = self.least_norm.solve(ctx.mesh, &self.weights, &self.index, &|k| p.mass[k], &change, 1e-14, &mut di);
        if !report.converged && report.relative_residual > 1e-10 {
            return Err(InputError::new(format!(
                "scene: hydrostatic initialisation did not converge (relative residual {:.2e})",
                report.relative_residual
            )));
        }
        for (e, d) in self.particles.eint.iter_mut().zip(di) {
            *e += d;
        }
        Ok(())
    }

    /// From the start on, the particles carry their magnetic energy e_p (Eq. 31a) in their
    /// internal energy, as after every grid -> particle step (Sec. IV.B).
    fn start(&mut self, ctx: &Ctx, grid: &GridState) {
        if ctx.physics.field.any() {
            self.add_magnetic_energy(grid);
        }
    }

    fn to_grid(&mut self, ctx: &Ctx, grid: &mut GridState) -> Result<(), Trouble> {
        self.gather_cells(ctx, grid);
        Ok(())
    }

    fn vertices_to_grid(&mut self, ctx: &Ctx, vmass: &mut [f64], u: &mut Vec3Field) -> Result<(), Trouble> {
        self.gather_vertices(ctx.mesh, vmass, u);
        Ok(())
    }

    /// The particle magnetic energy carried through convection is taken out of the particle
    /// internal energies with the new B (Sec. IV.B), before they give the cell internal energy.
    fn projected(&mut self, ctx: &Ctx, grid: &mut GridState) -> Result<(), Trouble> {
        let mesh = ctx.mesh;
        let negative = if ctx.physics.field.any() {
            // e_p taken out of each particle's internal energy (with B_p from the new B), then
            // the cell internal energy and N_c = sum_p S_pc (Eq. 24), in one scatter: each sum
            // keeps its own order, so the bits equal those of three passes. The particles left
            // with a negative internal energy are counted on the way (an integer: any order).
            interleave([&grid.b.x, &grid.b.y, &grid.b.z], &mut self.b_cells);
            let (w, b) = (&self.weights, &self.b_cells);
            let p = &mut self.particles;
            let (mass, mux, muy, muz) = (&p.mass, &p.mux, &p.muy, &p.muz);
            let negatives = AtomicUsize::new(0);
            let without_ep = |k: usize, e: &mut f64| {
                let (bp, m) = (w.interpolate(k, b), mass[k]);
                *e += -(0.5 * (mux[k] * bp[0] + muy[k] * bp[1] + muz[k] * bp[2]) / m);
                if *e < 0.0 {
                    negatives.fetch_add(1, Ordering::Relaxed);
                }
                [m * *e, 1.0]
            };
            let (eint, sums) = (&mut grid.eint, &mut self.weight_sum);
            gather_cells_updating(mesh, w, &self.index, &mut p.eint, without_ep, [eint, sums], &mut self.transfer);
            for c in 0..grid.cmass.len() {
                grid.eint[c] /= grid.cmass[c];
            }
            negatives.into_inner()
        } else {
            self.internal_energy(ctx, grid);
            self.particles.eint.par_iter().filter(|e| **e < 0.0).count()
        };
        self.negative_now = negative;
        self.negative_max = self.negative_max.max(negative);
        self.negative_events += negative;
        Ok(())
    }

    /// Increments only (FLIP): du_p and di_p interpolated, dmu_p by Eq. 24 (or the series or
    /// exact inverse) with the correction of Eq. 36; then e_p is added to the internal energy so
    /// that convection carries it (Sec. IV.B). Particles keep their natural coordinates
    /// (dS/dt = 0, Eq. 23): their positions become the bilinear image of the moved mesh.
    fn to_particles(&mut self, ctx: &Ctx, moved: &Moved, start: &GridState) -> Result<(), Trouble> {
        self.grid_changes(ctx, moved, start);
        let field = ctx.physics.field.any();
        let solved = field && self.options.inverse != Inverse::Lumped;
        if solved {
            self.solved_increments(ctx.mesh)?;
        }
        let (w, mesh, new_mesh) = (&self.weights, ctx.mesh, moved.mesh);
        let (du, de, changes) = (&self.delta_u, self.delta_e.as_chunks::<1>().0, &self.cell_changes);
        let dmu = &self.dmu;
        let p = &mut self.particles;
        let state = (&mut p.ux, &mut p.uy, &mut p.uz, &mut p.eint, &mut p.mux, &mut p.muy, &mut p.muz, &mut p.x, &mut p.y);
        (state, (&p.xi, &p.eta, &p.mass)).into_par_iter().enumerate().for_each(
            |(k, ((ux, uy, uz, e, mx, my, mz, x, y), (&xi, &eta, &m)))| {
                let dv = interpolate_vertices(mesh, xi, eta, du);
                *ux += dv[0];
                *uy += dv[1];
                *uz += dv[2];
                if !field {
                    *e += w.interpolate(k, de)[0];
                } else {
                    let [dep, qx, qy, qz, bqp, bx, by, bz] = w.interpolate(k, changes);
                    *e += dep;
                    // Eq. 24 (or the solved increments), and the internal-energy correction of
                    // Eq. 36, 1/2 (sum_c S_pc B_c . dMV_c / N_c - B_p . dmu_p), which makes the
                    // particles' magnetic energy after the transfer equal to the grid's.
                    let dm = if solved { [dmu[0][k], dmu[1][k], dmu[2][k]] } else { [qx, qy, qz] };
                    *mx += dm[0];
                    *my += dm[1];
                    *mz += dm[2];
                    *e += 0.5 * (bqp - (bx * dm[0] + by * dm[1] + bz * dm[2])) / m;
                    // Carry the particle magnetic energy (Eq. 31a) through convection.
                    *e += 0.5 * (*mx * bx + *my * by + *mz * bz) / m;
                }
                let q = new_mesh.position(xi, eta);
                *x = q[0];
                *y = q[1];
            },
        );
        Ok(())
    }

    /// The mesh goes back to its Eulerian place: each particle is located on it again
    /// (reflected at walls, wrapped across periodic seams) and the particles re-sorted by cell.
    fn convect(&mut self, ctx: &Ctx, _moved: &Moved) -> Result<(), Trouble> {
        let euler = ctx.mesh;
        let (topo, walls) = (&euler.topo, Walls::of(euler));
        let p = &mut self.particles;
        // Locate, position on the Eulerian mesh and cell, in one pass; the first particle that
        // cannot be located is reported (the same one on any number of threads).
        let fail = (&mut p.xi, &mut p.eta, &mut p.x, &mut p.y, &mut p.cell).into_par_iter().enumerate().find_map_first(
            |(k, (xi, eta, x, y, cell))| {
                let Some(n) = euler.locate(walls.reflect([*x, *y]), *cell as usize) else {
                    return Some(k);
                };
                (*xi, *eta) = (n[0], n[1]);
                [*x, *y] = euler.position(n[0], n[1]);
                *cell = cell_at(euler, n[0], n[1]);
                None
            },
        );
        if let Some(k) = fail {
            let (i, j) = topo.cell_ij(self.particles.cell[k] as usize);
            return Err(Trouble::new(
                Place::Particle { index: k, cell_i: i, cell_j: j },
                "position",
                self.particles.x[k],
                "cannot be located:",
            ));
        }
        let t0 = std::time::Instant::now();
        self.sort_located(euler);
        self.sort_time += t0.elapsed();
        Ok(())
    }

    /// Particle totals and the grid's magnetic energy, as ordered parallel compensated sums
    /// (fixed chunks combined in order: the bits do not depend on the number of threads).
    fn totals(&self, ctx: &Ctx, grid: &GridState) -> Totals {
        let p = &self.particles;
        let g = ctx.physics.gravity;
        // Without gravity the potential energy's terms are +0.0, which leave its sum at +0.0.
        let [mass, px, py, pz, e_kin, e_int, fx, fy, fz, e_pot] = ordered_sums(p.len(), |k| {
            let m = p.mass[k];
            let u = [p.ux[k], p.uy[k], p.uz[k]];
            let e_kin = 0.5 * m * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            let e_pot = g.map_or(0.0, |g| -m * (g[0] * p.x[k] + g[1] * p.y[k]));
            [m, m * u[0], m * u[1], m * u[2], e_kin, m * p.eint[k], p.mux[k], p.muy[k], p.muz[k], e_pot]
        });
        let volume = &ctx.geom.volume;
        let [e_mag] = ordered_sums(grid.cmass.len(), |c| {
            let b = grid.b.get(c);
            [0.5 * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) * volume[c]]
        });
        Totals { mass, momentum: [px, py, pz], e_kin, e_int, e_mag, e_pot, flux: [fx, fy, fz] }
    }

    fn counters(&self) -> Vec<(&'static str, f64)> {
        let mut c = vec![
            ("particles", self.particles.len() as f64),
            ("negative_energy_particles_max", self.negative_max as f64),
            ("negative_energy_particle_steps", self.negative_events as f64),
            ("negative_energy_particles_now", self.negative_now as f64),
        ];
        if self.cg_solves > 0 {
            c.push(("inverse_solves", self.cg_solves as f64));
            c.push(("inverse_iterations_mean", self.cg_iterations as f64 / self.cg_solves as f64));
            c.push(("inverse_residual_max", self.cg_worst_residual));
        }
        c
    }

    fn sub_phases(&self) -> Vec<(&'static str, Phase, std::time::Duration)> {
        vec![("sort", Phase::Convection, self.sort_time)]
    }

    fn arrays(&self) -> BackendArrays {
        let p = &self.particles;
        BackendArrays::Particles(Box::new(ParticleArrays {
            x: p.x.clone(),
            y: p.y.clone(),
            ux: p.ux.clone(),
            uy: p.uy.clone(),
            uz: p.uz.clone(),
            mass: p.mass.clone(),
            eint: p.eint.clone(),
            mux: p.mux.clone(),
            muy: p.muy.clone(),
            muz: p.muz.clone(),
            label: p.label.clone(),
            id: p.id.clone(),
        }))
    }

    /// The particles (sorted by cell), the vertex velocity they gave at t^n (step 3 takes the
    /// change from it), N_c and the counters.
    fn save(&self) -> Vec<u8> {
        let counters = [self.negative_now, self.negative_max, self.negative_events, self.cg_iterations, self.cg_solves];
        encode(&(&self.particles, &self.raw_u, &self.weight_sum, counters, self.cg_worst_residual))
    }

    fn restore(&mut self, ctx: &Ctx, bytes: &[u8]) -> Result<(), InputError> {
        type Saved = (Particles, Vec3Field, Vec<f64>, [usize; 5], f64);
        let (particles, raw_u, weight_sum, counters, worst): Saved = decode(bytes, "FLIP state")?;
        let (nc, nv, n) = (ctx.mesh.ncells(), ctx.mesh.nvertices(), particles.len());
        let p = &particles;
        let lengths = [p.xi.len(), p.eta.len(), p.x.len(), p.y.len(), p.ux.len(), p.uy.len(), p.uz.len(), p.eint.len()];
        let more = [p.mux.len(), p.muy.len(), p.muz.len(), p.volume.len(), p.id.len(), p.label.len(), p.cell.len()];
        let fits = lengths.iter().chain(&more).all(|&l| l == n)
            && p.cell.iter().all(|&c| (c as usize) < nc)
            && raw_u.len() == nv
            && weight_sum.len() == nc;
        if !fits {
            return Err(InputError::new("FLIP state: the particle arrays do not fit the mesh"));
        }
        self.particles = particles;
        self.raw_u = raw_u;
        self.weight_sum = weight_sum;
        [self.negative_now, self.negative_max, self.negative_events, self.cg_iterations, self.cg_solves] = counters;
        self.cg_worst_residual = worst;
        // The particles were saved sorted: the stable sort gives back the same order and index.
        self.sort(ctx.mesh);
        Ok(())
    }
}

/// The walls of the domain (straight lines): where a particle that crossed one is reflected.
struct Walls {
    /// Per axis, the lower and upper wall coordinates; `None` for a periodic axis.
    bounds: [Option<[f64; 2]>; 2],
}

impl Walls {
    fn of(mesh: &Mesh) -> Walls {
        let (lo, len) = mesh.domain();
        Walls { bounds: [0, 1].map(|d| (!mesh.topo.axes[d].periodic).then(|| [lo[d], lo[d] + len[d]])) }
    }

    /// Reflect a point that crossed a wall back into the domain.
    #[inline]
    fn reflect(&self, q: [f64; 2]) -> [f64; 2] {
        let mut q = q;
        for d in 0..2 {
            if let Some([lo, hi]) = self.bounds[d] {
                if q[d] < lo {
                    q[d] = 2.0 * lo - q[d];
                } else if q[d] > hi {
                    q[d] = 2.0 * hi - q[d];
                }
            }
        }
        q
    }
}
