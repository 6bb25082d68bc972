//! The time loop: one computation step (Sec. III.A) is the paper's four steps (particles ->
//! grid with the projection, the Lagrangean phase, grid -> particles, convection), with the
//! time step from the material Courant number and the explicit terms' own limits, history
//! rows, snapshots, and detection of numerical trouble at the step it happens.

use crate::backend::{Backend, Ctx, Moved};
use crate::diagnostics::{enstrophy, Diagnostics, Totals};
use crate::error::{Error, InputError, Place, Trouble};
use crate::initial::hydrostatic_start;
use crate::lagrangean::{LagrangeanPhase, StepParams};
use crate::mesh::{convexity, FixedGeometry, Geometry, Mesh};
use crate::physics::Physics;
use crate::projection::Projection;
use crate::scene::file::Motion;
use crate::scene::{Probe, Resolved, Scene, Settings};
use crate::state::{FieldKind, GridState, Vec3Field};
use rayon::prelude::*;
use std::time::{Duration, Instant};

mod clock;
pub use clock::{Phase, PhaseClock};

/// Columns every history.csv has, in order.
pub const HISTORY_COLUMNS: &[&str] = &[
    "t",
    "dt",
    "mass",
    "px",
    "py",
    "pz",
    "e_kin",
    "e_int",
    "e_mag",
    "e_pot",
    "e_tot",
    "enstrophy",
    "ohmic",
    "divb_max",
    "flux_x",
    "flux_y",
    "flux_z",
];

/// History rows in memory.
#[derive(Clone, Debug, Default)]
pub struct History {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl History {
    /// Values of one column over time.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}

/// Which limit set the time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Limiter {
    Fixed,
    Cap,
    Material,
    Acoustic,
    Alfven,
    Resistive,
    Viscous,
    Output,
}

impl Limiter {
    pub const ALL: [Limiter; 8] = [
        Limiter::Fixed,
        Limiter::Cap,
        Limiter::Material,
        Limiter::Acoustic,
        Limiter::Alfven,
        Limiter::Resistive,
        Limiter::Viscous,
        Limiter::Output,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Limiter::Fixed => "fixed",
            Limiter::Cap => "dt_max",
            Limiter::Material => "material",
            Limiter::Acoustic => "acoustic",
            Limiter::Alfven => "alfven",
            Limiter::Resistive => "resistive",
            Limiter::Viscous => "viscous",
            Limiter::Output => "output",
        }
    }
}

/// Statistics of a run for summary.json.
#[derive(Clone, Debug, Default)]
pub struct RunStats {
    pub steps: usize,
    pub wall_s: f64,
    pub dt_min: f64,
    pub dt_max: f64,
    /// Largest Alfven Courant number A dt / h of the explicit tension over the run.
    pub alfven_courant_max: f64,
    /// Smallest explicit tension limit method.alfven_courant h / A over the run (infinite
    /// without an in-plane field); a fixed method.dt above it is the user's choice, flagged in
    /// summary.json.
    pub tension_dt_limit: f64,
    /// Largest acoustic Courant number c dt / h over the run.
    pub acoustic_courant_max: f64,
    pub divb_max: f64,
    pub limiters: std::collections::BTreeMap<&'static str, usize>,
}

/// How [`Simulation::run_until`] returned without trouble.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// The run reached t_end.
    Finished,
    /// The caller asked for a pause after a step (to write a checkpoint, or to stop).
    Paused,
}

/// The core's state between steps in a checkpoint ([`Simulation::checkpoint`]): what the next
/// step and the outputs read besides the back end. The geometry, the projection operator and
/// the Lagrangean phase's arrays are rebuilt from the mesh; of them only the implicit pressure
/// system carries something between steps (the matrix its preconditioner is the factor of).
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    step: usize,
    t: f64,
    rows: Vec<Vec<f64>>,
    steps: usize,
    wall_s: f64,
    dt_range: [f64; 2],
    courant_max: [f64; 2],
    tension_dt_limit: f64,
    divb_max: f64,
    limiters: Vec<(String, usize)>,
    totals0: Totals,
    totals: Totals,
    flux_scale: f64,
    az: Vec<f64>,
    next_every: f64,
    snapshot_index: usize,
    poisson_solves: usize,
    /// The implicit pressure system's preconditioning matrix and counts.
    pressure: Option<crate::lagrangean::pressure::SavedSystem>,
    /// The mesh's vertices where it moves with the fluid (Lagrangean motion).
    moved_mesh: Option<[Vec<f64>; 2]>,
    grid: GridState,
    initial: GridState,
}

/// What the observer of a run is told.
pub enum Event {
    /// The state at a snapshot time.
    Snapshot(f64),
    /// The run advanced (for progress bars).
    Progress(f64),
}

/// A run: the back end's representation, the grid solution at the current time, and what is
/// recorded. Drivers read it through [`Simulation::state`].
pub struct Simulation {
    settings: Settings,
    scene: Box<dyn Scene>,
    backend: Box<dyn Backend>,
    mesh: Mesh,
    geom: Geometry,
    /// The mesh moved by the Lagrangean phase, and the solution on it.
    lag_mesh: Mesh,
    lag_geom: Geometry,
    lag: GridState,
    /// Grid state at the current time (steps 1 of the next step: particles -> grid, projected).
    grid: GridState,
    initial: GridState,
    projection: Option<Projection>,
    phase: LagrangeanPhase,
    diagnostics: Diagnostics,
    step: usize,
    t: f64,
    history: History,
    stats: RunStats,
    totals0: Totals,
    totals: Totals,
    flux_scale: f64,
    az: Vec<f64>,
    next_every: f64,
    snapshot_index: usize,
    clock: PhaseClock,
}

/// A read-only view of a run between steps: what a driver reads.
pub struct State<'a> {
    pub t: f64,
    /// Steps taken.
    pub step: usize,
    pub settings: &'a Settings,
    pub scene: &'a dyn Scene,
    /// The back end: its name, counters and snapshot arrays.
    pub backend: &'a dyn Backend,
    /// The mesh of the current time (Eulerian, or the kept mesh under Lagrangean motion).
    pub mesh: &'a Mesh,
    pub geom: &'a Geometry,
    /// The grid solution at t, B projected (Eqs. 11-12).
    pub grid: &'a GridState,
    /// The grid solution at t = 0.
    pub initial: &'a GridState,
    pub history: &'a History,
    pub stats: &'a RunStats,
    /// Conserved totals at t = 0 and at the last history row.
    pub totals0: Totals,
    pub totals: Totals,
    /// Scale of the magnetic flux: sum_c |B_c| V_c at t = 0.
    pub flux_scale: f64,
    /// Vector potential A_z at vertices (field lines) as of the last snapshot or the end of the
    /// run; empty without in-plane field.
    pub az: &'a [f64],
    /// Solves of the projection so far.
    pub poisson_solves: usize,
    /// Solves, factorisations and iterations of the implicit pressure so far.
    pub pressure_solves: Option<crate::lagrangean::pressure::SolveCounts>,
    /// Snapshots taken so far (during [`Event::Snapshot`]: the index of this one).
    pub snapshot: usize,
    /// Wall time per phase of the step, where [`Simulation::time_phases`] turned it on.
    pub phases: &'a PhaseClock,
}

impl State<'_> {
    /// A probe of the state for scene diagnostics.
    pub fn probe(&self) -> Probe<'_> {
        Probe {
            t: self.t,
            mesh: self.mesh,
            geom: self.geom,
            grid: self.grid,
            initial: self.initial,
            physics: &self.settings.physics,
            az: self.az,
        }
    }
}

/// Step 1 ends with the projection (Eqs. 11-12): B = M - grad(phi) for an in-plane field, B = M
/// with only B_z, nothing without a field.
fn project(projection: Option<&mut Projection>, physics: &Physics, geom: &Geometry, m: &Vec3Field, b: &mut Vec3Field) {
    match (physics.field, projection) {
        (FieldKind::None, _) => {}
        (_, Some(p)) => p.project(geom, m, b),
        (_, None) => b.copy_from(m),
    }
}

impl Simulation {
    /// Set up the run: the back end's initial state and the grid at t = 0. Bad input is an
    /// [`Error::Input`]; numerical trouble in the initial state an [`Error::Trouble`] (step 0).
    pub fn new(resolved: Resolved, backend: Box<dyn Backend>) -> Result<Simulation, Error> {
        let Resolved { settings, scene } = resolved;
        let mesh = settings.mesh();
        let geom = Geometry::new(&mesh);
        let physics = &settings.physics;
        // The mesh stays put under Eulerian motion: its geometry prunes the implicit systems.
        let fixed = settings.motion == Motion::Eulerian;
        let projection = if physics.field.in_plane() {
            Some(
                Projection::new(&mesh, &geom, settings.phi_dirichlet, fixed)
                    .map_err(|_| InputError::new("mesh: the projection operator is singular for these boundaries"))?,
            )
        } else {
            None
        };
        let grid = GridState::new(mesh.ncells(), mesh.nvertices());
        let phase = LagrangeanPhase::new(
            mesh.topo.clone(),
            physics,
            settings.method.theta,
            settings.method.pressure_solve,
            fixed.then(|| FixedGeometry::of(&mesh, &geom)),
        );
        let mut columns: Vec<String> = HISTORY_COLUMNS.iter().map(|s| s.to_string()).collect();
        columns.extend(scene.history_columns().iter().map(|s| s.to_string()));
        let diagnostics = Diagnostics::new(&mesh, settings.phi_dirichlet);
        let mut sim = Simulation {
            lag_mesh: mesh.clone(),
            lag_geom: geom.clone(),
            lag: grid.clone(),
            initial: grid.clone(),
            diagnostics,
            settings,
            scene,
            backend,
            mesh,
            geom,
            grid,
            projection,
            phase,
            step: 0,
            t: 0.0,
            history: History { columns, rows: Vec::new() },
            stats: RunStats { dt_min: f64::INFINITY, tension_dt_limit: f64::INFINITY, ..RunStats::default() },
            totals0: Totals::default(),
            totals: Totals::default(),
            flux_scale: 0.0,
            az: Vec::new(),
            next_every: 0.0,
            snapshot_index: 0,
            clock: PhaseClock::default(),
        };
        sim.start()?;
        sim.initial.copy_from(&sim.grid);
        sim.totals = sim.current_totals();
        sim.totals0 = sim.totals;
        let b = &sim.grid.b;
        sim.flux_scale = (0..b.len()).map(|c| (b.x[c] * b.x[c] + b.y[c] * b.y[c] + b.z[c] * b.z[c]).sqrt() * sim.geom.volume[c]).sum();
        Ok(sim)
    }

    /// The start: the back end's representation of the initial condition and its grid, the
    /// projection, the discrete hydrostatic balance where the scene asks for it, then step 1
    /// at t = 0.
    fn start(&mut self) -> Result<(), Error> {
        let physics = &self.settings.physics;
        let ctx = Ctx { physics, mesh: &self.mesh, geom: &self.geom };
        self.backend.initialize(&ctx, self.scene.as_ref(), &mut self.grid)?;
        project(self.projection.as_mut(), physics, &self.geom, &self.grid.m, &mut self.grid.b);
        if self.scene.hydrostatic() && physics.gravity.is_some() {
            let p_gas = hydrostatic_start(&self.mesh, &self.geom, physics, &self.grid)?;
            self.backend.balance(&ctx, &mut self.grid, &p_gas)?;
        }
        self.backend.start(&ctx, &self.grid);
        self.particles_to_grid()?;
        Ok(())
    }

    /// The read-only state of the run.
    pub fn state(&self) -> State<'_> {
        State {
            t: self.t,
            step: self.step,
            settings: &self.settings,
            scene: self.scene.as_ref(),
            backend: self.backend.as_ref(),
            mesh: &self.mesh,
            geom: &self.geom,
            grid: &self.grid,
            initial: &self.initial,
            history: &self.history,
            stats: &self.stats,
            totals0: self.totals0,
            totals: self.totals,
            flux_scale: self.flux_scale,
            az: &self.az,
            poisson_solves: self.projection.as_ref().map_or(0, |p| p.solves),
            pressure_solves: self.phase.pressure_counts(),
            snapshot: self.snapshot_index,
            phases: &self.clock,
        }
    }

    /// Time the phases of every later step and history row ([`State::phases`]); the run's
    /// numbers are the same with the clock on or off.
    pub fn time_phases(&mut self) {
        self.clock.turn_on();
    }

    fn current_totals(&self) -> Totals {
        let ctx = Ctx { physics: &self.settings.physics, mesh: &self.mesh, geom: &self.geom };
        self.backend.totals(&ctx, &self.grid)
    }

    /// Recompute the vector potential of the current field (for field-line plots).
    fn update_vector_potential(&mut self) {
        if let Some(p) = self.projection.as_mut() {
            self.az.resize(self.mesh.nvertices(), 0.0);
            p.vector_potential(&self.mesh, &self.geom, &self.grid.b, &mut self.az);
        }
    }

    /// Run to t_end, telling `observer` about snapshots and progress.
    pub fn run(&mut self, observer: &mut dyn FnMut(Event, &State)) -> Result<(), Trouble> {
        self.run_until(observer, &mut |_| false).map(|_| ())
    }

    /// Run towards t_end, telling `observer` about snapshots and progress, and returning
    /// [`Ended::Paused`] after a step (its history row recorded) where `pause` says so; a
    /// later call continues with the same bits as a run that never paused.
    pub fn run_until(&mut self, observer: &mut dyn FnMut(Event, &State), pause: &mut dyn FnMut(&State) -> bool) -> Result<Ended, Trouble> {
        let start = Instant::now();
        let t_end = self.settings.t_end;
        if self.history.rows.is_empty() {
            self.record(0.0);
        }
        let result = self.steps(observer, pause, t_end, 1e-12 * t_end);
        // A paused run keeps A_z as of its last snapshot (the history reads it); the end of a
        // run has the final one.
        if result != Ok(Ended::Paused) {
            self.update_vector_potential();
        }
        self.stats.wall_s += start.elapsed().as_secs_f64();
        result
    }

    fn steps(
        &mut self,
        observer: &mut dyn FnMut(Event, &State),
        pause: &mut dyn FnMut(&State) -> bool,
        t_end: f64,
        eps: f64,
    ) -> Result<Ended, Trouble> {
        loop {
            while self.snapshot_index < self.settings.output.snapshots.len()
                && self.settings.output.snapshots[self.snapshot_index] <= self.t + eps
            {
                self.update_vector_potential();
                observer(Event::Snapshot(self.settings.output.snapshots[self.snapshot_index]), &self.state());
                self.snapshot_index += 1;
            }
            if self.t >= t_end - eps {
                break;
            }
            let dt = self.advance().map_err(|e| e.at(self.step + 1, self.t))?;
            observer(Event::Progress(self.t), &self.state());
            if self.t >= t_end - eps || self.history_due() {
                self.record(dt);
            }
            if pause(&self.state()) {
                return Ok(Ended::Paused);
            }
        }
        Ok(Ended::Finished)
    }

    /// The state between two steps for a checkpoint: the core's and the back end's, as bytes
    /// (see [`crate::checkpoint`]).
    pub fn checkpoint(&self) -> (Vec<u8>, Vec<u8>) {
        let st = &self.stats;
        let saved = Saved {
            step: self.step,
            t: self.t,
            rows: self.history.rows.clone(),
            steps: st.steps,
            wall_s: st.wall_s,
            dt_range: [st.dt_min, st.dt_max],
            courant_max: [st.alfven_courant_max, st.acoustic_courant_max],
            tension_dt_limit: st.tension_dt_limit,
            divb_max: st.divb_max,
            limiters: st.limiters.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
            totals0: self.totals0,
            totals: self.totals,
            flux_scale: self.flux_scale,
            az: self.az.clone(),
            next_every: self.next_every,
            snapshot_index: self.snapshot_index,
            poisson_solves: self.projection.as_ref().map_or(0, |p| p.solves),
            pressure: self.phase.save_pressure(),
            moved_mesh: (self.settings.motion == Motion::Lagrangean && self.step > 0).then(|| [self.mesh.x.clone(), self.mesh.y.clone()]),
            grid: self.grid.clone(),
            initial: self.initial.clone(),
        };
        (crate::checkpoint::encode(&saved), self.backend.save())
    }

    /// A run continued from [`Simulation::checkpoint`]'s bytes, for the same resolved scene:
    /// the start is built as for a new run, then its state replaced by the checkpoint's.
    /// Bytes that do not fit the scene are bad input.
    pub fn resume(resolved: Resolved, backend: Box<dyn Backend>, core: &[u8], saved_backend: &[u8]) -> Result<Simulation, Error> {
        let saved: Saved = crate::checkpoint::decode(core, "core state")?;
        let mut sim = Simulation::new(resolved, backend)?;
        sim.restore(saved, saved_backend)?;
        Ok(sim)
    }

    fn restore(&mut self, s: Saved, saved_backend: &[u8]) -> Result<(), InputError> {
        let (nc, nv) = (self.mesh.ncells(), self.mesh.nvertices());
        let ncols = self.history.columns.len();
        let misfit = |what: &str| InputError::new(format!("core state: {what} does not fit the scene"));
        if !s.grid.fits(nc, nv) || !s.initial.fits(nc, nv) {
            return Err(misfit("the grid"));
        }
        if s.rows.iter().any(|r| r.len() != ncols) || s.rows.is_empty() {
            return Err(misfit("the history"));
        }
        if !(s.az.is_empty() || s.az.len() == nv) || s.snapshot_index > self.settings.output.snapshots.len() {
            return Err(misfit("the snapshot state"));
        }
        let mut limiters = std::collections::BTreeMap::new();
        for (name, n) in s.limiters {
            let l = Limiter::ALL.iter().find(|l| l.name() == name).ok_or_else(|| misfit("a time-step limiter"))?;
            limiters.insert(l.name(), n);
        }
        if let Some([x, y]) = s.moved_mesh {
            if x.len() != nv || y.len() != nv {
                return Err(misfit("the moved mesh"));
            }
            // As convection leaves a kept Lagrangean mesh (Fig. 8).
            self.mesh.x = x;
            self.mesh.y = y;
            self.mesh.cartesian = None;
            self.geom.update(&self.mesh);
            if let Some(p) = self.projection.as_mut() {
                p.update_geometry(&self.geom).map_err(|_| misfit("the moved mesh"))?;
            }
        }
        if let Some(p) = self.projection.as_mut() {
            p.solves = s.poisson_solves;
        }
        self.phase.restore_pressure(s.pressure.as_ref()).map_err(misfit)?;
        self.step = s.step;
        self.t = s.t;
        self.history.rows = s.rows;
        let [dt_min, dt_max] = s.dt_range;
        let [alfven_courant_max, acoustic_courant_max] = s.courant_max;
        self.stats = RunStats {
            steps: s.steps,
            wall_s: s.wall_s,
            dt_min,
            dt_max,
            alfven_courant_max,
            acoustic_courant_max,
            tension_dt_limit: s.tension_dt_limit,
            divb_max: s.divb_max,
            limiters,
        };
        self.totals0 = s.totals0;
        self.totals = s.totals;
        self.flux_scale = s.flux_scale;
        self.az = s.az;
        self.next_every = s.next_every;
        self.snapshot_index = s.snapshot_index;
        self.grid = s.grid;
        self.initial = s.initial;
        let ctx = Ctx { physics: &self.settings.physics, mesh: &self.mesh, geom: &self.geom };
        self.backend.restore(&ctx, saved_backend)
    }

    fn history_due(&self) -> bool {
        match self.settings.output.every {
            None => true,
            Some(_) => self.t >= self.next_every - 1e-12 * self.settings.t_end,
        }
    }

    /// One computation step from t^n to t^{n+1} (Sec. III.A). Step 1 of t^n (particles ->
    /// grid, then the projection of Eqs. 11-12) ended the previous step or the start, so that
    /// between steps `grid` is the grid solution at the current time; the step returns having
    /// taken step 1 of t^{n+1}. Returns the time step taken.
    pub fn advance(&mut self) -> Result<f64, Trouble> {
        self.clock.begin();
        let dt = self.time_step()?;
        self.clock.lap(Phase::TimeStep);
        self.lagrangean_phase(dt)?;
        self.grid_to_particles()?;
        self.convection()?;
        self.step += 1;
        self.t += dt;
        self.particles_to_grid()?;
        self.stats.steps += 1;
        self.stats.dt_min = self.stats.dt_min.min(dt);
        self.stats.dt_max = self.stats.dt_max.max(dt);
        Ok(dt)
    }

    /// Step 1: particles -> grid (back end), the projection (Eqs. 11-12) with the back end's
    /// vertex sums beside it, then what depends on the projected B (back end); the result is
    /// checked.
    fn particles_to_grid(&mut self) -> Result<(), Trouble> {
        let ctx = Ctx { physics: &self.settings.physics, mesh: &self.mesh, geom: &self.geom };
        self.backend.to_grid(&ctx, &mut self.grid)?;
        self.clock.lap(Phase::ToGrid);
        let (backend, projection, timed) = (&mut self.backend, self.projection.as_mut(), self.clock.is_on());
        let GridState { vmass, u, m, b, .. } = &mut self.grid;
        let (vertices, projection_took) = rayon::join(
            || backend.vertices_to_grid(&ctx, vmass, u),
            || {
                let t0 = timed.then(Instant::now);
                project(projection, ctx.physics, ctx.geom, m, b);
                t0.map_or(Duration::ZERO, |t| t.elapsed())
            },
        );
        vertices?;
        self.clock.lap_beside(Phase::Projection, projection_took, Phase::ToGrid);
        self.backend.projected(&ctx, &mut self.grid)?;
        self.check_grid()?;
        self.clock.lap(Phase::ToGrid);
        Ok(())
    }

    /// Step 2: the Lagrangean phase (Eqs. 1-4 on the mesh moving with the fluid).
    fn lagrangean_phase(&mut self, dt: f64) -> Result<(), Trouble> {
        let params = StepParams { dt, theta: self.settings.method.theta };
        let (lag_mesh, lag_geom, lag) = (&mut self.lag_mesh, &mut self.lag_geom, &mut self.lag);
        self.phase.advance(&self.settings.physics, params, &self.mesh, &self.geom, &self.grid, lag_mesh, lag_geom, lag)?;
        self.clock.lap(Phase::Lagrangean);
        self.clock.split(Phase::Lagrangean, Phase::Pressure, self.phase.pressure_time());
        Ok(())
    }

    /// Step 3: grid -> particles (back end: Eq. 24 or its alternatives, Eq. 36).
    fn grid_to_particles(&mut self) -> Result<(), Trouble> {
        let ctx = Ctx { physics: &self.settings.physics, mesh: &self.mesh, geom: &self.geom };
        let moved = Moved { mesh: &self.lag_mesh, geom: &self.lag_geom, state: &self.lag };
        self.backend.to_particles(&ctx, &moved, &self.grid)?;
        self.clock.lap(Phase::ToParticles);
        Ok(())
    }

    /// Step 4: convection back to the Eulerian mesh (back end), or under Lagrangean motion
    /// (Fig. 8) the moved mesh kept as the mesh of the next step, as long as every cell of it
    /// is convex.
    fn convection(&mut self) -> Result<(), Trouble> {
        if self.settings.motion == Motion::Eulerian {
            let ctx = Ctx { physics: &self.settings.physics, mesh: &self.mesh, geom: &self.geom };
            let moved = Moved { mesh: &self.lag_mesh, geom: &self.lag_geom, state: &self.lag };
            self.backend.convect(&ctx, &moved)?;
            self.clock.lap(Phase::Convection);
            return Ok(());
        }
        for c in 0..self.lag_mesh.ncells() {
            let k = convexity(&self.lag_mesh.corners(c));
            if !(k > 0.0) {
                let (i, j) = self.lag_mesh.topo.cell_ij(c);
                return Err(Trouble::new(Place::Cell { i, j }, "convexity", k, "Lagrangean mesh lost convexity:"));
            }
        }
        self.mesh.x.copy_from_slice(&self.lag_mesh.x);
        self.mesh.y.copy_from_slice(&self.lag_mesh.y);
        self.mesh.cartesian = None;
        self.geom.update(&self.mesh);
        if let Some(p) = self.projection.as_mut() {
            p.update_geometry(&self.geom)
                .map_err(|_| Trouble::new(Place::Solver("projection"), "Laplacian", f64::NAN, "not positive definite"))?;
        }
        self.clock.lap(Phase::Convection);
        Ok(())
    }

    fn check_grid(&self) -> Result<(), Trouble> {
        let topo = &self.mesh.topo;
        for c in 0..self.grid.cmass.len() {
            let rho = self.grid.cmass[c] / self.geom.volume[c];
            if !(rho > 0.0) {
                let (i, j) = topo.cell_ij(c);
                return Err(Trouble::new(Place::Cell { i, j }, "density", rho, if rho.is_nan() { "non-finite" } else { "non-positive" }));
            }
        }
        crate::lagrangean::check_cells(topo, &self.grid.eint, &self.grid.b)?;
        for v in 0..self.grid.vmass.len() {
            let u = self.grid.u.get(v);
            if !u.iter().all(|x| x.is_finite()) {
                let (i, j) = topo.vertex_ij(v);
                return Err(Trouble::new(Place::Vertex { i, j }, "velocity", f64::NAN, "non-finite"));
            }
        }
        Ok(())
    }

    /// Time step from the material Courant number, the explicit terms' limits, the cap, and
    /// the next output time.
    fn time_step(&mut self) -> Result<f64, Trouble> {
        let m = &self.settings.method;
        let physics = &self.settings.physics;
        let topo = &self.mesh.topo;
        let mut dt = f64::INFINITY;
        let mut limiter = Limiter::Cap;
        let consider = |v: f64, l: Limiter, dt: &mut f64, lim: &mut Limiter| {
            if v < *dt {
                *dt = v;
                *lim = l;
            }
        };
        // The per-cell limits as a parallel reduction: maxima and minima are exact in any
        // order, so dt does not depend on the thread count.
        let (grid, geom) = (&self.grid, &self.geom);
        let in_plane = physics.field.in_plane();
        let [hmin, material_rate, acoustic_rate, alfven_rate] = (0..self.mesh.ncells())
            .into_par_iter()
            .with_min_len(1024)
            .map(|c| {
                let h = geom.spacing[c];
                let vs = &topo.cell_vertices[c];
                let umax = vs.iter().map(|&v| {
                    let u = grid.u.get(v);
                    (u[0] * u[0] + u[1] * u[1]).sqrt()
                });
                let rho = grid.cmass[c] / geom.volume[c];
                let b = grid.b.get(c);
                let b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
                let cs2 = physics.sound_speed2(rho, grid.eint[c]);
                let alfven = if in_plane { ((b[0] * b[0] + b[1] * b[1]) / rho).sqrt() / h } else { 0.0 };
                [h, umax.fold(0.0, f64::max) / h, ((cs2 + b2 / rho).max(0.0)).sqrt() / h, alfven]
            })
            .reduce(|| [f64::INFINITY, 0.0, 0.0, 0.0], |x, y| [x[0].min(y[0]), x[1].max(y[1]), x[2].max(y[2]), x[3].max(y[3])]);
        if alfven_rate > 0.0 {
            self.stats.tension_dt_limit = self.stats.tension_dt_limit.min(m.alfven_courant / alfven_rate);
        }
        if let Some(fixed) = m.dt {
            dt = fixed;
            limiter = Limiter::Fixed;
        } else {
            if let Some(cap) = m.dt_max {
                consider(cap, Limiter::Cap, &mut dt, &mut limiter);
            }
            if material_rate > 0.0 {
                consider(m.courant / material_rate, Limiter::Material, &mut dt, &mut limiter);
            }
            if m.theta == 0.0 && physics.lambda.is_none() {
                consider(m.courant / acoustic_rate, Limiter::Acoustic, &mut dt, &mut limiter);
            }
            if alfven_rate > 0.0 {
                consider(m.alfven_courant / alfven_rate, Limiter::Alfven, &mut dt, &mut limiter);
            }
            if let Some(eta) = physics.eta {
                consider(0.2 * hmin * hmin / eta, Limiter::Resistive, &mut dt, &mut limiter);
            }
            if let Some(mu) = physics.mu {
                consider(0.2 * hmin * hmin / mu, Limiter::Viscous, &mut dt, &mut limiter);
            }
        }
        if !dt.is_finite() {
            return Err(Trouble::new(Place::Solver("time step"), "dt", dt, "unbounded (set method.dt_max):"));
        }
        // Land on snapshot times and t_end.
        let t_end = self.settings.t_end;
        let mut next_out = t_end;
        if let Some(&s) = self.settings.output.snapshots.get(self.snapshot_index) {
            next_out = next_out.min(s);
        }
        // Land on the output time; when it is less than two steps away take two equal steps,
        // so that the step never drops abruptly (a sudden short step jolts the stiff modes that
        // the implicit pressure keeps slaved to the flow).
        let remaining = next_out - self.t;
        if remaining < dt * (1.0 + 1e-9) {
            dt = remaining;
            limiter = Limiter::Output;
        } else if remaining < 2.0 * dt {
            dt = 0.5 * remaining;
            limiter = Limiter::Output;
        }
        self.stats.alfven_courant_max = self.stats.alfven_courant_max.max(alfven_rate * dt);
        self.stats.acoustic_courant_max = self.stats.acoustic_courant_max.max(acoustic_rate * dt);
        *self.stats.limiters.entry(limiter.name()).or_insert(0) += 1;
        Ok(dt)
    }

    /// Append a history row for the current state.
    fn record(&mut self, dt: f64) {
        self.clock.begin();
        let tot = self.current_totals();
        self.totals = tot;
        let physics = &self.settings.physics;
        let divb = self.diagnostics.divb(&self.mesh, &self.geom, physics, &self.grid.b);
        self.stats.divb_max = self.stats.divb_max.max(divb);
        let ohmic = self.diagnostics.ohmic(&self.mesh, &self.geom, physics, &self.grid.b);
        let mut row = vec![
            self.t,
            dt,
            tot.mass,
            tot.momentum[0],
            tot.momentum[1],
            tot.momentum[2],
            tot.e_kin,
            tot.e_int,
            tot.e_mag,
            tot.e_pot,
            tot.e_tot(),
            enstrophy(&self.mesh, &self.geom, &self.grid.u),
            ohmic,
            divb,
            tot.flux[0],
            tot.flux[1],
            tot.flux[2],
        ];
        self.scene.history_values(&self.state().probe(), &mut row);
        self.history.rows.push(row);
        self.clock.lap(Phase::Diagnostics);
        if let Some(e) = self.settings.output.every {
            while self.next_every <= self.t + 1e-12 * self.settings.t_end {
                self.next_every += e;
            }
        }
    }
}
