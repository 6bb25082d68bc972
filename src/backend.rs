//! The back end: how a method represents the fluid between steps and carries it through the
//! grid (Sec. III.A; SPEC 2). [`crate::simulation::Simulation::advance`] calls it for the
//! paper's steps 1, 3 and 4, and the core does the rest: the projection that ends step 1
//! (Eqs. 11-12) and the Lagrangean phase (step 2).

use crate::diagnostics::Totals;
use crate::error::{InputError, Trouble};
use crate::mesh::{Geometry, Mesh};
use crate::physics::Physics;
use crate::scene::{InitialCondition, Settings};
use crate::state::{GridState, Vec3Field};

/// What a back end sees of the run.
#[derive(Clone, Copy)]
pub struct Ctx<'a> {
    pub physics: &'a Physics,
    /// The mesh of t^n: Eulerian, or the mesh kept under Lagrangean motion.
    pub mesh: &'a Mesh,
    pub geom: &'a Geometry,
}

/// The Lagrangean solution at t^{n+1} on the moved mesh.
pub struct Moved<'a> {
    pub mesh: &'a Mesh,
    pub geom: &'a Geometry,
    pub state: &'a GridState,
}

/// A back end's own arrays at one time, for snapshots.
#[derive(Clone, Debug, PartialEq)]
pub enum BackendArrays {
    /// The grid is the whole state (PPM).
    Grid,
    Particles(Box<ParticleArrays>),
}

/// Particle arrays of a snapshot (one entry per particle in each).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ParticleArrays {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub ux: Vec<f64>,
    pub uy: Vec<f64>,
    pub uz: Vec<f64>,
    pub mass: Vec<f64>,
    /// Specific internal energy (with the carried magnetic energy, Sec. IV.B).
    pub eint: Vec<f64>,
    pub mux: Vec<f64>,
    pub muy: Vec<f64>,
    pub muz: Vec<f64>,
    /// The scene's label (e.g. heavy fluid, inside the eddy).
    pub label: Vec<u32>,
    /// Index at seeding.
    pub id: Vec<u32>,
}

impl ParticleArrays {
    /// Every array under its snapshot file name (`particle_x`, ...), as f64.
    pub fn columns(&self) -> Vec<(&'static str, Vec<f64>)> {
        let ints = |v: &[u32]| v.iter().map(|&l| l as f64).collect();
        vec![
            ("particle_x", self.x.clone()),
            ("particle_y", self.y.clone()),
            ("particle_ux", self.ux.clone()),
            ("particle_uy", self.uy.clone()),
            ("particle_uz", self.uz.clone()),
            ("particle_mass", self.mass.clone()),
            ("particle_eint", self.eint.clone()),
            ("particle_mux", self.mux.clone()),
            ("particle_muy", self.muy.clone()),
            ("particle_muz", self.muz.clone()),
            ("particle_label", ints(&self.label)),
            ("particle_id", ints(&self.id)),
        ]
    }
}

pub trait Backend: Send {
    fn name(&self) -> &'static str;

    /// The back end's own `[method]` keys as it resolved them (every default written out), for
    /// the resolved scene.toml.
    fn options(&self) -> toml::Table;

    /// The start: build the representation of the initial condition on `ctx.mesh`, and its
    /// grid at t = 0 with the magnetization M in `grid.m` (the core projects it).
    fn initialize(&mut self, ctx: &Ctx, init: &dyn InitialCondition, grid: &mut GridState) -> Result<(), InputError>;

    /// The start, for a scene in discrete hydrostatic balance: take the balanced gas pressure
    /// of each cell (from [`crate::initial::hydrostatic_start`] on the projected `grid`) into
    /// the representation and into `grid.eint`.
    fn balance(&mut self, ctx: &Ctx, grid: &mut GridState, p_gas: &[f64]) -> Result<(), InputError>;

    /// The start ends: `grid` is the projected grid at t = 0.
    fn start(&mut self, ctx: &Ctx, grid: &GridState);

    /// Step 1: the grid at t^n from the representation: cell mass, the magnetization M in
    /// `grid.m` (the core then projects it into `grid.b`, Eqs. 11-12), and the vertex mass and
    /// velocity unless [`Backend::vertices_to_grid`] gives them.
    fn to_grid(&mut self, ctx: &Ctx, grid: &mut GridState) -> Result<(), Trouble>;

    /// Step 1's vertex mass and velocity, which the projection does not read: the core runs
    /// this beside the projection solve (whose triangular solves are sequential). By default
    /// nothing: [`Backend::to_grid`] gave them.
    fn vertices_to_grid(&mut self, _ctx: &Ctx, _vmass: &mut [f64], _u: &mut Vec3Field) -> Result<(), Trouble> {
        Ok(())
    }

    /// Step 1 ends, with B projected: what depends on B (the cell internal energy).
    fn projected(&mut self, ctx: &Ctx, grid: &mut GridState) -> Result<(), Trouble>;

    /// Step 3: the Lagrangean solution `moved` into the representation; `start` is the grid of
    /// t^n that the phase started from.
    fn to_particles(&mut self, ctx: &Ctx, moved: &Moved, start: &GridState) -> Result<(), Trouble>;

    /// Step 4: convection from the moved mesh back to the Eulerian mesh `ctx.mesh` (not called
    /// under Lagrangean motion, where the moved mesh is kept).
    fn convect(&mut self, ctx: &Ctx, moved: &Moved) -> Result<(), Trouble>;

    /// Conserved totals as the back end carries them (particles for FLIP, grid for PPM).
    fn totals(&self, ctx: &Ctx, grid: &GridState) -> Totals;

    /// Counters for summary.json (e.g. particles whose internal energy went negative).
    fn counters(&self) -> Vec<(&'static str, f64)>;

    /// The back end's own arrays, for snapshots.
    fn arrays(&self) -> BackendArrays;

    /// Wall time so far of the back end's own sub-phases, by name, each inside one phase of
    /// [`crate::simulation::Phase`] (e.g. FLIP's particle sort inside the convection), for the
    /// performance study; none by default.
    fn sub_phases(&self) -> Vec<(&'static str, crate::simulation::Phase, std::time::Duration)> {
        Vec::new()
    }

    /// A checkpoint between two steps: the back end's state that the next step reads and the
    /// grid of the current time does not hold, with its counters, as bytes
    /// ([`crate::checkpoint::encode`]).
    fn save(&self) -> Vec<u8>;

    /// Take back what [`Backend::save`] wrote, into a back end built and started from the same
    /// resolved scene on `ctx.mesh` (the mesh of the checkpoint's time); bytes that do not fit
    /// are bad input.
    fn restore(&mut self, ctx: &Ctx, bytes: &[u8]) -> Result<(), InputError>;
}

/// A back end by name: the factory a back-end crate provides and a driver registers
/// in its [`Methods`] (a new back end is one crate plus one registration line).
pub trait Method: Sync {
    fn name(&self) -> &'static str;

    /// Parse and check the back end's own `[method]` keys (`keys`: every key of the table that
    /// the core does not read; an unknown one is bad input naming it) against the resolved
    /// `settings` (e.g. a mesh large enough for its stencil), and build the back end.
    fn build(&self, keys: &toml::Table, settings: &Settings) -> Result<Box<dyn Backend>, InputError>;
}

/// The back ends a program knows, by name; the first is the default `method.kind`.
pub struct Methods(pub &'static [&'static dyn Method]);

impl Methods {
    pub fn names(&self) -> Vec<&'static str> {
        self.0.iter().map(|m| m.name()).collect()
    }

    /// The back end of a given name; bad input naming the choices if there is none.
    pub fn find(&self, name: &str) -> Result<&'static dyn Method, InputError> {
        self.0
            .iter()
            .copied()
            .find(|m| m.name() == name)
            .ok_or_else(|| InputError::new(format!("method.kind = \"{name}\" is not one of {}", self.names().join(", "))))
    }

    /// Build the back end that `settings.method.kind` names (absent: the default) from its own
    /// keys, and write its name and resolved keys back into `settings.method`.
    pub fn backend(&self, settings: &mut Settings) -> Result<Box<dyn Backend>, InputError> {
        let method = match settings.method.kind.as_deref() {
            Some(name) => self.find(name)?,
            None => *self.0.first().ok_or_else(|| InputError::new("method.kind: no back end is registered"))?,
        };
        let backend = method.build(&settings.method.keys, settings)?;
        settings.method.kind = Some(method.name().to_string());
        settings.method.keys = backend.options();
        Ok(backend)
    }
}
