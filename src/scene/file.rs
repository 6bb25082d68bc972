//! Scene files (SPEC 5): TOML, every table and key checked, `--set key=value` overrides.
//! Every key is optional here except `scene.generator`; the generator supplies the SPEC 4
//! defaults and [`super::resolve`] fills them in.

use crate::error::InputError;
use crate::mesh::Side;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub scene: SceneTable,
    #[serde(default)]
    pub mesh: MeshTable,
    #[serde(default)]
    pub method: MethodTable,
    #[serde(default)]
    pub physics: PhysicsTable,
    #[serde(default)]
    pub output: OutputTable,
    /// Written into a run's resolved scene.toml (informational; ignored when read back).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run: Option<RunTable>,
}

/// Provenance of a run, recorded in its resolved scene.toml.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RunTable {
    pub method: String,
    pub threads: usize,
    pub version: String,
    pub commit: String,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneTable {
    pub generator: String,
    pub t_end: Option<f64>,
    #[serde(default)]
    pub params: toml::Table,
}

/// One kind for both sides of a direction, or `[low, high]`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum SideSpec {
    Both(Side),
    Each([Side; 2]),
}

impl SideSpec {
    pub fn sides(self) -> [Side; 2] {
        match self {
            SideSpec::Both(s) => [s, s],
            SideSpec::Each(s) => s,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoundaryTable {
    pub x: Option<SideSpec>,
    pub y: Option<SideSpec>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Motion {
    /// The mesh returns to its place after every step (convection by the back end).
    #[default]
    Eulerian,
    /// The mesh keeps moving with the fluid: no convection (Fig. 8).
    Lagrangean,
}

/// How the implicit pressure system is solved each step (`method.pressure_solve`).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum PressureSolve {
    /// Conjugate gradients preconditioned with an earlier step's factor, refactorised when
    /// they need more than a few iterations.
    #[default]
    Reuse,
    /// A numeric factorisation every step.
    Direct,
}

/// Direction name used by `mesh.phi_dirichlet`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    X,
    Y,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeshTable {
    pub nx: Option<usize>,
    pub ny: Option<usize>,
    pub extent: Option<[[f64; 2]; 2]>,
    pub boundary: Option<BoundaryTable>,
    pub motion: Option<Motion>,
    /// Directions whose (non-periodic) sides hold phi = 0 in the projection instead of the
    /// conducting-wall condition n.B = 0 (Eq. 15).
    pub phi_dirichlet: Option<Vec<Direction>>,
    /// Random displacement of the interior vertices, as a fraction of the spacing (< 0.25
    /// keeps every cell convex): a non-Cartesian Eulerian mesh.
    pub perturb: Option<f64>,
    pub perturb_seed: Option<u64>,
}

/// The `[method]` table. The keys the Lagrangean phase reads are typed here; every other key
/// belongs to the back end that `kind` names, which parses and checks them itself (an unknown
/// key is an error there).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
pub struct MethodTable {
    /// The convection back end (absent: the program's default).
    pub kind: Option<String>,
    /// Material Courant number |u| dt / dx.
    pub courant: Option<f64>,
    pub dt_max: Option<f64>,
    /// Fixed time step (overrides the Courant limits).
    pub dt: Option<f64>,
    pub theta: Option<f64>,
    /// Courant number of the explicit Alfven (tension) limit.
    pub alfven_courant: Option<f64>,
    pub pressure_solve: Option<PressureSolve>,
    /// The back end's own keys.
    #[serde(flatten)]
    pub backend: toml::Table,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PhysicsTable {
    pub gamma: Option<f64>,
    pub gravity: Option<[f64; 2]>,
    pub mu: Option<f64>,
    pub lambda: Option<f64>,
    pub eta: Option<f64>,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputTable {
    /// History interval in time (absent: one row per step).
    pub every: Option<f64>,
    pub snapshots: Option<Vec<f64>>,
    /// Whether `run` draws its figures.
    pub figures: Option<bool>,
    /// Interval of `run`'s checkpoints: simulation time (`0.5`) or steps (`{ steps = 100 }`).
    pub checkpoint_every: Option<CheckpointEvery>,
}

/// How often a run writes its checkpoint.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum CheckpointEvery {
    /// After the step that crosses each multiple of this simulation time.
    Time(f64),
    /// After every this many steps.
    Steps { steps: usize },
}

/// Line (1-based) of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// One-line message for a TOML error, with the line where the text is known.
pub fn toml_error(origin: &str, text: Option<&str>, e: &toml::de::Error) -> InputError {
    let msg = e.message().replace('\n', " ");
    match (text, e.span()) {
        (Some(t), Some(span)) => InputError::new(format!("{origin}: line {}: {msg}", line_of(t, span.start))),
        _ => InputError::new(format!("{origin}: {msg}")),
    }
}

/// Parse a scene file's text and apply `key=value` overrides (TOML syntax for the value; a
/// value that is not TOML is taken as a string; `grid.` is accepted for `mesh.`).
pub fn parse(origin: &str, text: &str, overrides: &[String]) -> Result<SceneFile, InputError> {
    // Parse once from the text so that errors carry line numbers.
    let file: SceneFile = toml::from_str(text).map_err(|e| toml_error(origin, Some(text), &e))?;
    if overrides.is_empty() {
        return Ok(file);
    }
    let mut table: toml::Table = toml::from_str(text).map_err(|e| toml_error(origin, Some(text), &e))?;
    for o in overrides {
        apply_override(&mut table, o)?;
    }
    toml::Value::Table(table).try_into::<SceneFile>().map_err(|e| toml_error(&format!("{origin} with --set"), None, &e))
}

/// Set one `a.b.c=value` override in a TOML table.
pub fn apply_override(table: &mut toml::Table, spec: &str) -> Result<(), InputError> {
    let (key, value) = spec.split_once('=').ok_or_else(|| InputError::new(format!("--set {spec}: expected key=value")))?;
    let key = key.trim();
    let mut path: Vec<&str> = key.split('.').collect();
    if path.first() == Some(&"grid") {
        path[0] = "mesh";
    }
    if path.iter().any(|p| p.is_empty()) {
        return Err(InputError::new(format!("--set {spec}: empty key component")));
    }
    let value = value.trim();
    let parsed: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {value}")) {
        Ok(mut t) => t.remove("v").expect("parsed key"),
        Err(_) => toml::Value::String(value.trim_matches('"').to_string()),
    };
    let (last, parents) = path.split_last().expect("non-empty path");
    let mut cur = table;
    for p in parents {
        let entry = cur.entry(p.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(InputError::new(format!("--set {spec}: `{p}` is not a table"))),
        };
    }
    cur.insert(last.to_string(), parsed);
    Ok(())
}
