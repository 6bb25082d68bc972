//! Scene model: generators with their SPEC 4 defaults, the resolved settings of a run, and
//! the initial condition a generator provides.

pub mod file;
pub mod generators;

use crate::error::InputError;
use crate::mesh::{Boundaries, Geometry, Mesh, Side};
use crate::physics::Physics;
use crate::state::{FieldKind, GridState};
use file::{Direction, Motion, SceneFile};
use serde::{de::DeserializeOwned, Serialize};

/// Initial state of a scene as functions of position.
pub trait InitialCondition: Sync {
    fn density(&self, x: [f64; 2]) -> f64;
    fn pressure(&self, x: [f64; 2]) -> f64;
    fn velocity(&self, x: [f64; 2]) -> [f64; 3];
    /// Magnetic field (zero where the scene has none).
    fn field(&self, _x: [f64; 2]) -> [f64; 3] {
        [0.0; 3]
    }
    /// The vector potential A_z of the in-plane field, B = curl(A_z z), where the scene has one
    /// (the exact cell averages of B then come from line integrals of A_z, Stokes).
    fn potential(&self, _x: [f64; 2]) -> Option<f64> {
        None
    }
    /// Whether the pressure is to be set in discrete hydrostatic balance with gravity.
    fn hydrostatic(&self) -> bool {
        false
    }
    /// A label carried by particles for plots (e.g. heavy fluid, inside the eddy).
    fn label(&self, _x: [f64; 2]) -> u32 {
        0
    }
}

/// The SPEC 4 defaults of a generator (for the given parameters).
#[derive(Clone, Debug, PartialEq)]
pub struct Defaults {
    pub t_end: f64,
    pub nx: usize,
    pub ny: usize,
    pub extent: [[f64; 2]; 2],
    pub boundaries: Boundaries,
    pub gamma: f64,
    pub gravity: Option<[f64; 2]>,
    pub mu: Option<f64>,
    pub lambda: Option<f64>,
    pub eta: Option<f64>,
    pub field: FieldKind,
    pub dt_max: Option<f64>,
    pub snapshots: Vec<f64>,
    pub every: Option<f64>,
    /// Directions whose sides hold phi = 0 in the projection (see `mesh.phi_dirichlet`).
    pub phi_dirichlet: [bool; 2],
}

impl Defaults {
    /// A unit periodic box with no optional physics.
    pub fn periodic_box(nx: usize, ny: usize, extent: [[f64; 2]; 2], t_end: f64) -> Defaults {
        Defaults {
            t_end,
            nx,
            ny,
            extent,
            boundaries: Boundaries { x: [Side::Periodic; 2], y: [Side::Periodic; 2] },
            gamma: 5.0 / 3.0,
            gravity: None,
            mu: None,
            lambda: None,
            eta: None,
            field: FieldKind::None,
            dt_max: None,
            snapshots: vec![0.0, t_end],
            every: None,
            phi_dirichlet: [false; 2],
        }
    }
}

/// What a diagnostic of a scene sees at one time.
pub struct Probe<'a> {
    pub t: f64,
    pub mesh: &'a Mesh,
    pub geom: &'a Geometry,
    pub grid: &'a GridState,
    /// The grid state at t = 0.
    pub initial: &'a GridState,
    pub physics: &'a Physics,
    /// Vector potential A_z at vertices (empty without in-plane field).
    pub az: &'a [f64],
}

/// A scene instance: initial condition plus its own diagnostics.
pub trait Scene: InitialCondition + Send {
    /// Resolved generator parameters (every default written out).
    fn params(&self) -> toml::Table;
    /// Extra columns of history.csv.
    fn history_columns(&self) -> &'static [&'static str] {
        &[]
    }
    fn history_values(&self, _probe: &Probe, _out: &mut Vec<f64>) {}
    /// Error metrics against an exact or reference answer, for summary.json.
    fn metrics(&self, _probe: &Probe) -> Vec<(String, f64)> {
        Vec::new()
    }
    /// Metrics from the whole history (e.g. a fitted growth rate), for summary.json.
    fn history_metrics(&self, _history: &crate::simulation::History) -> Vec<(String, f64)> {
        Vec::new()
    }
}

/// A built-in scene generator (SPEC 4).
pub trait Generator: Sync {
    fn name(&self) -> &'static str;
    fn defaults(&self, params: &toml::Table) -> Result<Defaults, InputError>;
    fn build(&self, params: &toml::Table, settings: &Settings) -> Result<Box<dyn Scene>, InputError>;
}

/// Parse a generator's parameter table into its typed parameters (unknown keys are errors).
pub fn parse_params<P: DeserializeOwned>(params: &toml::Table) -> Result<P, InputError> {
    parse_table("scene.params", params)
}

/// Parse the table of scene section `section` into typed keys (with `deny_unknown_fields`,
/// an unknown key is an error naming it).
pub fn parse_table<P: DeserializeOwned>(section: &str, table: &toml::Table) -> Result<P, InputError> {
    toml::Value::Table(table.clone()).try_into::<P>().map_err(|e| InputError::new(format!("{section}: {}", e.to_string().trim())))
}

/// Typed parameters back to a table (for the resolved scene.toml).
pub fn params_table<P: Serialize>(p: &P) -> toml::Table {
    toml::Table::try_from(p).expect("parameters serialise")
}

/// Require a positive finite parameter.
pub fn positive(key: &str, v: f64) -> Result<(), InputError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(InputError::new(format!("scene.params.{key} = {v} must be positive")))
    }
}

/// Numerical method settings, resolved: what the Lagrangean phase and the time step read, and
/// the back end's own keys.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodSettings {
    /// The back end by name (absent: the program's default, see
    /// [`crate::backend::Methods`]).
    pub kind: Option<String>,
    pub courant: f64,
    pub dt_max: Option<f64>,
    pub dt: Option<f64>,
    pub theta: f64,
    pub alfven_courant: f64,
    pub pressure_solve: file::PressureSolve,
    /// The back end's own `[method]` keys: as the scene gives them, and once the back end is
    /// built ([`crate::backend::Methods::backend`]) as it resolved them, every default
    /// written out.
    pub keys: toml::Table,
}

#[derive(Clone, Debug, PartialEq)]
pub struct OutputSettings {
    pub every: Option<f64>,
    pub snapshots: Vec<f64>,
    pub figures: bool,
    pub checkpoint_every: Option<file::CheckpointEvery>,
}

/// Everything a run needs, every default filled in.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub generator: String,
    pub params: toml::Table,
    pub t_end: f64,
    pub nx: usize,
    pub ny: usize,
    pub extent: [[f64; 2]; 2],
    pub boundaries: Boundaries,
    pub motion: Motion,
    pub phi_dirichlet: [bool; 2],
    /// Random interior vertex displacement (fraction of the spacing; 0 for a Cartesian mesh).
    pub perturb: f64,
    pub perturb_seed: u64,
    pub method: MethodSettings,
    pub physics: Physics,
    pub output: OutputSettings,
    /// What resolving changed in the scene as given, one line each, for the user (e.g.
    /// snapshot times past t_end dropped).
    pub warnings: Vec<String>,
    /// Generator defaults tied to the generator's own mesh that were kept although the mesh
    /// differs (written as comments into the resolved scene.toml).
    pub fixed_defaults: Vec<String>,
}

impl Settings {
    pub fn mesh(&self) -> Mesh {
        let mesh = Mesh::uniform(self.nx, self.ny, self.extent, self.boundaries);
        if self.perturb > 0.0 {
            mesh.perturbed(self.perturb, self.perturb_seed)
        } else {
            mesh
        }
    }

    /// The resolved scene as a scene file (re-readable, every default written out).
    pub fn to_file(&self) -> SceneFile {
        let m = &self.method;
        let p = &self.physics;
        let spec = |s: [Side; 2]| if s[0] == s[1] { file::SideSpec::Both(s[0]) } else { file::SideSpec::Each(s) };
        SceneFile {
            scene: file::SceneTable { generator: self.generator.clone(), t_end: Some(self.t_end), params: self.params.clone() },
            mesh: file::MeshTable {
                nx: Some(self.nx),
                ny: Some(self.ny),
                extent: Some(self.extent),
                boundary: Some(file::BoundaryTable { x: Some(spec(self.boundaries.x)), y: Some(spec(self.boundaries.y)) }),
                motion: Some(self.motion),
                phi_dirichlet: Some(
                    [(self.phi_dirichlet[0], Direction::X), (self.phi_dirichlet[1], Direction::Y)]
                        .iter()
                        .filter(|(on, _)| *on)
                        .map(|(_, d)| *d)
                        .collect(),
                ),
                perturb: Some(self.perturb),
                perturb_seed: Some(self.perturb_seed),
            },
            method: file::MethodTable {
                kind: m.kind.clone(),
                courant: Some(m.courant),
                dt_max: m.dt_max,
                dt: m.dt,
                theta: Some(m.theta),
                alfven_courant: Some(m.alfven_courant),
                pressure_solve: Some(m.pressure_solve),
                backend: m.keys.clone(),
            },
            physics: file::PhysicsTable {
                gamma: Some(p.gamma),
                gravity: Some(p.gravity.unwrap_or([0.0, 0.0])),
                mu: Some(p.mu.unwrap_or(0.0)),
                lambda: Some(p.lambda.unwrap_or(0.0)),
                eta: Some(p.eta.unwrap_or(0.0)),
            },
            output: file::OutputTable {
                every: self.output.every,
                snapshots: Some(self.output.snapshots.clone()),
                figures: Some(self.output.figures),
                checkpoint_every: self.output.checkpoint_every,
            },
            run: None,
        }
    }
}

/// Fewest cells along each direction that the Lagrangean phase and the projection work with.
pub const MIN_CELLS: usize = 2;

impl Settings {
    /// Refuse a mesh with fewer than `cells` cells along either direction, because `reason`
    /// (a back end's stencil, e.g. "B-spline order 2").
    pub fn require_cells(&self, cells: usize, reason: &str) -> Result<(), InputError> {
        for (key, n) in [("mesh.nx", self.nx), ("mesh.ny", self.ny)] {
            check(n >= cells, || format!("{key} = {n} is too small for {reason} (needs at least {cells} cells)"))?;
        }
        Ok(())
    }
}

/// A parsed, validated scene ready to run.
pub struct Resolved {
    pub settings: Settings,
    pub scene: Box<dyn Scene>,
}

fn check(ok: bool, msg: impl FnOnce() -> String) -> Result<(), InputError> {
    if ok {
        Ok(())
    } else {
        Err(InputError::new(msg()))
    }
}

/// A term set to zero is a term left out.
fn term(v: Option<f64>) -> Option<f64> {
    v.filter(|x| *x != 0.0)
}

/// Fill in the generator's defaults, validate every value, and build the scene.
pub fn resolve(file: &SceneFile) -> Result<Resolved, InputError> {
    let name = file.scene.generator.as_str();
    let generator = generators::find(name)
        .ok_or_else(|| InputError::new(format!("scene.generator = \"{name}\" is not one of {}", generators::names().join(", "))))?;
    let d = generator.defaults(&file.scene.params)?;
    let mt = &file.method;
    let method = MethodSettings {
        kind: mt.kind.clone(),
        courant: mt.courant.unwrap_or(0.5),
        dt_max: mt.dt_max.or(d.dt_max),
        dt: mt.dt,
        theta: mt.theta.unwrap_or(1.0),
        alfven_courant: mt.alfven_courant.unwrap_or(0.5),
        pressure_solve: mt.pressure_solve.unwrap_or_default(),
        keys: mt.backend.clone(),
    };
    check(method.courant > 0.0 && method.courant.is_finite(), || format!("method.courant = {} must be positive", method.courant))?;
    if let Some(v) = method.dt_max {
        check(v > 0.0, || format!("method.dt_max = {v} must be positive"))?;
    }
    if let Some(v) = method.dt {
        check(v > 0.0, || format!("method.dt = {v} must be positive"))?;
    }
    check((0.0..=1.0).contains(&method.theta), || format!("method.theta = {} must lie in [0, 1]", method.theta))?;
    check(method.alfven_courant > 0.0, || format!("method.alfven_courant = {} must be positive", method.alfven_courant))?;

    let mesh = &file.mesh;
    let nx = mesh.nx.unwrap_or(d.nx);
    let ny = mesh.ny.unwrap_or(d.ny);
    for (key, n) in [("mesh.nx", nx), ("mesh.ny", ny)] {
        check(n >= MIN_CELLS, || format!("{key} = {n} is too small (needs at least {MIN_CELLS} cells)"))?;
    }
    let extent = mesh.extent.unwrap_or(d.extent);
    for (dim, key) in [(0, "x"), (1, "y")] {
        check(extent[dim][1] > extent[dim][0] && extent[dim].iter().all(|v| v.is_finite()), || {
            format!("mesh.extent: the {key} range {:?} must be increasing", extent[dim])
        })?;
    }
    let bt = mesh.boundary.unwrap_or_default();
    let boundaries =
        Boundaries { x: bt.x.map(|s| s.sides()).unwrap_or(d.boundaries.x), y: bt.y.map(|s| s.sides()).unwrap_or(d.boundaries.y) };
    for (key, s) in [("x", boundaries.x), ("y", boundaries.y)] {
        check((s[0] == Side::Periodic) == (s[1] == Side::Periodic), || {
            format!("mesh.boundary.{key}: a periodic side needs a periodic opposite side")
        })?;
    }
    let perturb = mesh.perturb.unwrap_or(0.0);
    check((0.0..0.25).contains(&perturb), || format!("mesh.perturb = {perturb} must lie in [0, 0.25) to keep the cells convex"))?;
    let phi_dirichlet = match &mesh.phi_dirichlet {
        Some(dirs) => [dirs.contains(&Direction::X), dirs.contains(&Direction::Y)],
        None => d.phi_dirichlet,
    };

    let pt = &file.physics;
    let physics = Physics {
        gamma: pt.gamma.unwrap_or(d.gamma),
        gravity: pt.gravity.or(d.gravity).filter(|g| g[0] != 0.0 || g[1] != 0.0),
        mu: term(pt.mu.or(d.mu)),
        lambda: term(pt.lambda.or(d.lambda)),
        eta: term(pt.eta.or(d.eta)),
        field: d.field,
    };
    check(physics.gamma > 1.0, || format!("physics.gamma = {} must exceed 1", physics.gamma))?;
    for (key, v) in [("physics.mu", physics.mu), ("physics.lambda", physics.lambda), ("physics.eta", physics.eta)] {
        if let Some(v) = v {
            check(v > 0.0 && v.is_finite(), || format!("{key} = {v} must not be negative"))?;
        }
    }
    check(physics.eta.is_none() || physics.field.any(), || "physics.eta is set but the scene has no magnetic field".to_string())?;

    let t_end = file.scene.t_end.unwrap_or(d.t_end);
    check(t_end > 0.0 && t_end.is_finite(), || format!("scene.t_end = {t_end} must be positive"))?;
    let ot = &file.output;
    let output = OutputSettings {
        every: ot.every.or(d.every),
        // The generator's snapshot times are cut to a shorter run, which ends with one; the
        // user's past t_end are dropped below, with a warning.
        snapshots: ot.snapshots.clone().unwrap_or_else(|| {
            let mut s: Vec<f64> = d.snapshots.iter().copied().filter(|&s| s < t_end).collect();
            s.push(t_end);
            s
        }),
        figures: ot.figures.unwrap_or(true),
        checkpoint_every: ot.checkpoint_every,
    };
    match output.checkpoint_every {
        Some(file::CheckpointEvery::Time(e)) => {
            check(e > 0.0 && e.is_finite(), || format!("output.checkpoint_every = {e} must be positive"))?
        }
        Some(file::CheckpointEvery::Steps { steps }) => {
            check(steps > 0, || "output.checkpoint_every = { steps = 0 } must be at least one step".to_string())?
        }
        None => {}
    }
    if let Some(e) = output.every {
        check(e > 0.0, || format!("output.every = {e} must be positive"))?;
    }
    for &s in &output.snapshots {
        check(s >= 0.0 && s.is_finite(), || format!("output.snapshots: {s} must be a time from 0 on"))?;
    }
    let (snapshots, warnings) = past_end_dropped(output.snapshots, t_end);
    let output = OutputSettings { snapshots, ..output };
    let mut fixed_defaults = Vec::new();
    if (nx, ny) != (d.nx, d.ny) {
        let kept = |key: &str, v: Option<f64>| {
            v.map(|v| format!("{key} = {v} is the {name} generator's default for its {} x {} mesh, kept fixed on this {nx} x {ny} mesh (set it to change it)", d.nx, d.ny))
        };
        fixed_defaults.extend(kept("method.dt_max", d.dt_max.filter(|_| mt.dt_max.is_none())));
        fixed_defaults.extend(kept("physics.lambda", d.lambda.filter(|_| pt.lambda.is_none())));
    }
    let mut settings = Settings {
        generator: name.to_string(),
        params: file.scene.params.clone(),
        t_end,
        nx,
        ny,
        extent,
        boundaries,
        motion: mesh.motion.unwrap_or_default(),
        phi_dirichlet,
        perturb,
        perturb_seed: mesh.perturb_seed.unwrap_or(1),
        method,
        physics,
        output,
        warnings,
        fixed_defaults,
    };
    let scene = generator.build(&file.scene.params, &settings)?;
    settings.params = scene.params();
    Ok(Resolved { settings, scene })
}

/// Snapshot times past t_end (a scene's list with a shorter `--set scene.t_end`) are dropped,
/// with one warning line, and the run then ends with a snapshot at t_end.
fn past_end_dropped(snapshots: Vec<f64>, t_end: f64) -> (Vec<f64>, Vec<String>) {
    let (mut kept, dropped): (Vec<f64>, Vec<f64>) = snapshots.into_iter().partition(|&s| s <= t_end);
    if dropped.is_empty() {
        return (kept, Vec::new());
    }
    let list: Vec<String> = dropped.iter().map(|s| s.to_string()).collect();
    let mut warning = format!("output.snapshots: {} past scene.t_end = {t_end} dropped", list.join(", "));
    if kept.last() != Some(&t_end) {
        kept.push(t_end);
        warning.push_str(&format!("; a snapshot at t_end = {t_end} taken instead"));
    }
    (kept, vec![warning])
}

/// Read, parse and resolve a scene file with overrides.
pub fn load(path: &std::path::Path, overrides: &[String]) -> Result<Resolved, InputError> {
    let text = std::fs::read_to_string(path).map_err(|e| InputError::new(format!("{}: {e}", path.display())))?;
    let file = file::parse(&path.display().to_string(), &text, overrides)?;
    resolve(&file)
}
