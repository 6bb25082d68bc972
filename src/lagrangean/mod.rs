//! The Lagrangean phase (Sec. III.A, step 2), shared by every convection back end: Eqs. 1-4 on
//! the quadrilateral mesh moving with the fluid, velocities at vertices, thermodynamic and
//! magnetic quantities at cell centres.
//!
//! One step from t^n to t^{n+1}:
//! 1. explicit vertex forces at t^n: gravity, Maxwell tension, shear viscosity;
//! 2. implicit total pressure p* = gas + magnetic + bulk viscous (theta scheme, [`pressure`]);
//! 3. u^{n+1} = u^n + dt M^-1 (D^T p* + f); vertices move x^{n+1} = x^n + dt u^{n+1}
//!    (symplectic in the explicit forces, L-stable in the stiff pressure for theta = 1);
//! 4. density from the new volume (Eq. 1), Faraday's law and Eq. 19 ([`magnetic`]),
//!    resistive diffusion;
//! 5. internal energy (Eq. 4) from the work of each cell's corner forces on the mean vertex
//!    velocity, less the change of the cell's magnetic energy, so that kinetic + internal +
//!    magnetic + potential energy is conserved to round-off (the compatible form of p dV
//!    work, viscous heating, Ohmic heating and the exchange with the field).
//!
//! Time accuracy: the pressure is theta-implicit but the mesh moves with u^{n+1}, so a sound
//! wave (a = c k dt) keeps |lambda|^2 = (1 + (1 - beta) a^2) / (1 + theta a^2) per step, beta =
//! (gamma + 1) / (2 gamma): its damping, pi a (theta + beta - 1) a period, is first order in dt
//! for theta = 1/2 as for theta = 1 (tests/foundation.rs checks the map on the acoustic wave).

pub mod magnetic;
pub mod pressure;
pub mod stress;

use crate::error::{Place, Trouble};
use crate::mesh::{FixedGeometry, Geometry, Mesh, Topology};
use crate::physics::Physics;
use crate::state::{GridState, Vec3Field};
use magnetic::{faraday_cell, Resistive};
use pressure::{PressureSolve, PressureSystem, SavedSystem, SolveCounts};
use rayon::prelude::*;
use std::sync::Arc;
use std::time::{Duration, Instant};
use stress::{corner_force, Stress};

/// Time step and implicitness of one phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepParams {
    pub dt: f64,
    /// Implicitness of the pressure: 0 explicit, 1 fully implicit.
    pub theta: f64,
}

pub struct LagrangeanPhase {
    topo: Arc<Topology>,
    pressure: Option<PressureSystem>,
    resistive: Option<Resistive>,
    ptot: Vec<f64>,
    stiffness: Vec<f64>,
    pstar: Vec<f64>,
    stress: Vec<Stress>,
    emag_old: Vec<f64>,
    predictor: Vec3Field,
    u_old: Vec3Field,
    gravity_work: Vec<f64>,
    /// Wall time of the last implicit pressure solve (for the phase clock; two clock reads a
    /// step).
    pressure_time: Duration,
}

impl LagrangeanPhase {
    pub fn new(topo: Arc<Topology>, physics: &Physics, theta: f64, solve: PressureSolve, fixed: Option<FixedGeometry>) -> LagrangeanPhase {
        let nc = topo.ncells();
        let nv = topo.nvertices();
        let implicit = theta > 0.0 || physics.lambda.is_some();
        LagrangeanPhase {
            pressure: implicit.then(|| PressureSystem::new(topo.clone(), solve, fixed)),
            resistive: physics.eta.map(|_| Resistive::new(nc, nv)),
            ptot: vec![0.0; nc],
            stiffness: vec![0.0; nc],
            pstar: vec![0.0; nc],
            stress: vec![[[0.0; 2]; 3]; nc],
            emag_old: vec![0.0; nc],
            predictor: Vec3Field::zeros(nv),
            u_old: Vec3Field::zeros(nv),
            gravity_work: vec![0.0; nv],
            pressure_time: Duration::ZERO,
            topo,
        }
    }

    /// Total pressure used in the last phase (gas + magnetic + bulk viscous), per cell.
    pub fn total_pressure(&self) -> &[f64] {
        &self.pstar
    }

    /// Wall time of the last phase's implicit pressure solve (zero without one).
    pub fn pressure_time(&self) -> Duration {
        self.pressure_time
    }

    /// How the implicit pressure has been solved so far (`None` when it is explicit).
    pub fn pressure_counts(&self) -> Option<SolveCounts> {
        self.pressure.as_ref().map(PressureSystem::counts)
    }

    /// What a checkpoint keeps of the implicit pressure system.
    pub fn save_pressure(&self) -> Option<SavedSystem> {
        self.pressure.as_ref().map(PressureSystem::save)
    }

    /// Continue from [`Self::save_pressure`].
    pub fn restore_pressure(&mut self, saved: Option<&SavedSystem>) -> Result<(), &'static str> {
        match (self.pressure.as_mut(), saved) {
            (Some(sys), Some(saved)) => sys.restore(saved),
            (None, None) => Ok(()),
            _ => Err("the implicit pressure"),
        }
    }

    /// Advance `start` on `mesh` by one step into `lag` on the moved mesh `lag_mesh`: the
    /// steps of the module's list in order.
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &mut self,
        physics: &Physics,
        params: StepParams,
        mesh: &Mesh,
        geom: &Geometry,
        start: &GridState,
        lag_mesh: &mut Mesh,
        lag_geom: &mut Geometry,
        lag: &mut GridState,
    ) -> Result<(), Trouble> {
        let dt = params.dt;
        // What the steps below do not overwrite: the masses (Lagrangean), and B and M without a field.
        lag.vmass.copy_from_slice(&start.vmass);
        lag.cmass.copy_from_slice(&start.cmass);
        if !physics.field.any() {
            lag.b.copy_from(&start.b);
            lag.m.copy_from(&start.m);
        }
        self.cell_state(physics, params, geom, start);
        self.explicit_forces(physics, dt, geom, start);
        self.implicit_pressure(geom, dt, start)?;
        self.move_vertices(physics, dt, mesh, geom, start, lag_mesh, lag);
        lag_geom.update(lag_mesh);
        if let Some(c) = (0..self.topo.ncells()).find(|&c| !(lag_geom.volume[c] > 0.0)) {
            let (i, j) = self.topo.cell_ij(c);
            return Err(Trouble::new(Place::Cell { i, j }, "volume", lag_geom.volume[c], "non-positive"));
        }
        if physics.field.any() {
            self.faraday(physics, dt, geom, start, lag_mesh, lag_geom, lag);
        }
        if let (Some(res), Some(eta)) = (self.resistive.as_mut(), physics.eta) {
            res.apply(lag_mesh, lag_geom, eta, dt, &mut lag.b, &mut lag.m);
        }
        self.internal_energy(dt, geom, start, lag_geom, lag);
        check_cells(&self.topo, &lag.eint, &lag.b)
    }

    /// The constrained velocity at t^n, and the cell state: total pressure, stiffness K' of the
    /// implicit pressure, explicit stress (tension, shear) and magnetic energy.
    fn cell_state(&mut self, physics: &Physics, params: StepParams, geom: &Geometry, start: &GridState) {
        let topo = &*self.topo;
        for v in 0..topo.nvertices() {
            let mut u = start.u.get(v);
            topo.constraint[v].apply(&mut u);
            self.u_old.set(v, u);
        }
        let (dt, theta, field) = (params.dt, params.theta, physics.field);
        let lambda = physics.lambda.unwrap_or(0.0);
        let u_old = &self.u_old;
        (&mut self.ptot, &mut self.stiffness, &mut self.stress, &mut self.emag_old).into_par_iter().enumerate().for_each(
            |(c, (ptot, stiff, s, emag))| {
                let vol = geom.volume[c];
                let rho = start.cmass[c] / vol;
                let p = physics.pressure(rho, start.eint[c]);
                let b = start.b.get(c);
                let b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
                *ptot = p + 0.5 * b2;
                let c2 = physics.gamma * p / rho + b2 / rho;
                *stiff = (theta * dt * rho * c2 + lambda * rho) / vol;
                *emag = 0.5 * b2 * vol;
                let mut st = if field.in_plane() { stress::tension(b) } else { [[0.0; 2]; 3] };
                if let Some(mu) = physics.mu {
                    st = stress::add(st, stress::shear(topo, geom, c, u_old, rho * mu));
                }
                *s = st;
            },
        );
    }

    /// Explicit vertex forces f (gravity, the stress, and the pressure when it is explicit)
    /// and the predictor w = u^n + dt M^-1 f.
    fn explicit_forces(&mut self, physics: &Physics, dt: f64, geom: &Geometry, start: &GridState) {
        let topo = &*self.topo;
        let implicit = self.pressure.is_some();
        let (stress, ptot, u_old) = (&self.stress, &self.ptot, &self.u_old);
        let pred = &mut self.predictor;
        (&mut pred.x, &mut pred.y, &mut pred.z).into_par_iter().enumerate().for_each(|(v, (wx, wy, wz))| {
            let m = start.vmass[v];
            let mut f = match physics.gravity {
                Some(g) => [m * g[0], m * g[1], 0.0],
                None => [0.0; 3],
            };
            for (c, k) in topo.vertex_cells[v].iter() {
                let a = geom.corner[c][k];
                let fc = corner_force(&stress[c], a);
                for d in 0..3 {
                    f[d] += fc[d];
                }
                if !implicit {
                    f[0] += ptot[c] * a[0];
                    f[1] += ptot[c] * a[1];
                }
            }
            let mut w = [0.0; 3];
            for d in 0..3 {
                w[d] = u_old.get(v)[d] + dt * f[d] / m;
            }
            topo.constraint[v].apply(&mut w);
            [*wx, *wy, *wz] = w;
        });
    }

    /// The implicit total pressure p* (or the explicit one).
    fn implicit_pressure(&mut self, geom: &Geometry, dt: f64, start: &GridState) -> Result<(), Trouble> {
        match self.pressure.as_mut() {
            Some(sys) => {
                let t0 = Instant::now();
                sys.solve(geom, dt, &self.stiffness, &self.ptot, &start.vmass, &self.predictor, &mut self.pstar)
                    .map_err(|_| Trouble::new(Place::Solver("pressure"), "pressure matrix", f64::NAN, "not positive definite"))?;
                self.pressure_time = t0.elapsed();
            }
            None => self.pstar.copy_from_slice(&self.ptot),
        }
        Ok(())
    }

    /// New velocities u^{n+1} = w + dt M^-1 D^T p*, the vertices moved with them, and the
    /// energy-balance term of gravity.
    #[allow(clippy::too_many_arguments)]
    fn move_vertices(
        &mut self,
        physics: &Physics,
        dt: f64,
        mesh: &Mesh,
        geom: &Geometry,
        start: &GridState,
        lag_mesh: &mut Mesh,
        lag: &mut GridState,
    ) {
        let topo = &*self.topo;
        let implicit = self.pressure.is_some();
        let (pstar, predictor, u_old, gravity) = (&self.pstar, &self.predictor, &self.u_old, physics.gravity);
        for v in 0..topo.nvertices() {
            let m = start.vmass[v];
            let mut u = predictor.get(v);
            if implicit {
                for (c, k) in topo.vertex_cells[v].iter() {
                    let a = geom.corner[c][k];
                    u[0] += dt * pstar[c] * a[0] / m;
                    u[1] += dt * pstar[c] * a[1] / m;
                }
                topo.constraint[v].apply(&mut u);
            }
            lag.u.set(v, u);
            lag_mesh.x[v] = mesh.x[v] + dt * u[0];
            lag_mesh.y[v] = mesh.y[v] + dt * u[1];
            // Positions move with u^{n+1}, the kinetic energy with the mean velocity: the
            // potential energy differs from the work of gravity by (dt/2) m g . du.
            let uo = u_old.get(v);
            self.gravity_work[v] = match gravity {
                Some(g) => 0.5 * dt * m * (g[0] * (u[0] - uo[0]) + g[1] * (u[1] - uo[1])),
                None => 0.0,
            };
        }
    }

    /// Faraday's law and Eq. 19 on the moved cells: B and M of the Lagrangean state.
    #[allow(clippy::too_many_arguments)]
    fn faraday(
        &self,
        physics: &Physics,
        dt: f64,
        geom: &Geometry,
        start: &GridState,
        lag_mesh: &Mesh,
        lag_geom: &Geometry,
        lag: &mut GridState,
    ) {
        let (topo, field) = (&*self.topo, physics.field);
        let (bx, by, bz) = (&mut lag.b.x, &mut lag.b.y, &mut lag.b.z);
        let (mx, my, mz) = (&mut lag.m.x, &mut lag.m.y, &mut lag.m.z);
        let u_new = &lag.u;
        (bx, by, bz, mx, my, mz).into_par_iter().enumerate().for_each(|(c, (bx, by, bz, mx, my, mz))| {
            let vs = &topo.cell_vertices[c];
            let mut dz = [0.0; 4];
            for k in 0..4 {
                dz[k] = dt * u_new.z[vs[k]];
            }
            let b = start.b.get(c);
            let gphi = [start.m.x[c] - b[0], start.m.y[c] - b[1]];
            let (bn, g) = faraday_cell(field, &geom.corner[c], geom.volume[c], lag_geom.volume[c], &lag_mesh.corners(c), &dz, b, gphi);
            [*bx, *by, *bz] = bn;
            [*mx, *my, *mz] = [bn[0] + g[0], bn[1] + g[1], bn[2]];
        });
    }

    /// Internal energy (Eq. 4) from the work of the corner forces on the mean vertex velocity,
    /// less the change of the cell's magnetic energy, plus its share of the work of gravity.
    fn internal_energy(&self, dt: f64, geom: &Geometry, start: &GridState, lag_geom: &Geometry, lag: &mut GridState) {
        let topo = &*self.topo;
        let (stress, emag_old, gw, pstar, u_old) = (&self.stress, &self.emag_old, &self.gravity_work, &self.pstar, &self.u_old);
        let (u_new, b_new) = (&lag.u, &lag.b);
        lag.eint.par_iter_mut().enumerate().for_each(|(c, e)| {
            let vs = &topo.cell_vertices[c];
            let a = &geom.corner[c];
            let mut work = 0.0;
            let mut grav = 0.0;
            for k in 0..4 {
                let v = vs[k];
                let mut f = corner_force(&stress[c], a[k]);
                f[0] += pstar[c] * a[k][0];
                f[1] += pstar[c] * a[k][1];
                let (uo, un) = (u_old.get(v), u_new.get(v));
                for d in 0..3 {
                    work += f[d] * 0.5 * (uo[d] + un[d]);
                }
                grav += gw[v] / topo.vertex_cells[v].len as f64;
            }
            let b = b_new.get(c);
            let emag_new = 0.5 * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) * lag_geom.volume[c];
            let de = -dt * work - (emag_new - emag_old[c]) + grav;
            *e = start.eint[c] + de / start.cmass[c];
        });
    }
}

/// Stop on a non-finite or negative internal energy, or a non-finite field.
pub fn check_cells(topo: &Topology, eint: &[f64], b: &Vec3Field) -> Result<(), Trouble> {
    for c in 0..eint.len() {
        let e = eint[c];
        if !e.is_finite() || e < 0.0 {
            let (i, j) = topo.cell_ij(c);
            let what = if e.is_finite() { "negative" } else { "non-finite" };
            return Err(Trouble::new(Place::Cell { i, j }, "internal energy", e, what));
        }
        let bb = b.get(c);
        if !(bb[0].is_finite() && bb[1].is_finite() && bb[2].is_finite()) {
            let (i, j) = topo.cell_ij(c);
            return Err(Trouble::new(Place::Cell { i, j }, "magnetic field", f64::NAN, "non-finite"));
        }
    }
    Ok(())
}
