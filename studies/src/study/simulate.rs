//! Running one case in memory: the only place the studies touch `Simulation`, so that a
//! change of its API is one edit here (with the checkpoints of a long case in
//! [`super::run_dir`]).

use super::run_dir::{self, CaseRun};
use super::StudyError;
use crate::methods::backend;
use flipmhd::backend::{Backend, BackendArrays, ParticleArrays};
use flipmhd::error::InputError;
use flipmhd::mesh::Mesh;
use flipmhd::scene::{file, resolve, Resolved, Settings};
use flipmhd::simulation::{Ended, Event, History, Simulation, State};
use serde_json::Value;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// What to run: a scene file of `studies/scenes/` with overrides, under a label.
#[derive(Clone, Debug)]
pub struct CaseSpec {
    pub label: String,
    pub scene: String,
    pub sets: Vec<String>,
}

impl CaseSpec {
    pub fn new(label: impl Into<String>, scene: &str, sets: &[&str]) -> CaseSpec {
        CaseSpec { label: label.into(), scene: scene.to_string(), sets: sets.iter().map(|s| s.to_string()).collect() }
    }

    /// The same case with one more override.
    pub fn with(mut self, set: impl Into<String>) -> CaseSpec {
        self.sets.push(set.into());
        self
    }
}

/// A snapshot kept in memory: the grid, the mesh and the back end's arrays.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub t: f64,
    pub mesh: Mesh,
    /// Cell density, vorticity and field.
    pub rho: Vec<f64>,
    pub vorticity: Vec<f64>,
    pub b: [Vec<f64>; 3],
    /// Vertex velocity and vector potential (empty without in-plane field).
    pub u: [Vec<f64>; 3],
    pub az: Vec<f64>,
    /// The particles, for a particle back end.
    pub particles: Option<ParticleArrays>,
    /// The scene's error metrics at this time (e.g. the field loop's `az_l1_rel`).
    pub metrics: Vec<(String, f64)>,
}

impl Snapshot {
    fn of(sim: &State) -> Snapshot {
        let g = sim.grid;
        let nc = sim.mesh.ncells();
        let mut vorticity = vec![0.0; nc];
        flipmhd::diagnostics::vorticity(sim.mesh, sim.geom, &g.u, &mut vorticity);
        Snapshot {
            t: sim.t,
            mesh: sim.mesh.clone(),
            rho: (0..nc).map(|c| g.cmass[c] / sim.geom.volume[c]).collect(),
            vorticity,
            b: [g.b.x.clone(), g.b.y.clone(), g.b.z.clone()],
            u: [g.u.x.clone(), g.u.y.clone(), g.u.z.clone()],
            az: sim.az.to_vec(),
            particles: match sim.backend.arrays() {
                BackendArrays::Particles(p) => Some(*p),
                BackendArrays::Grid => None,
            },
            metrics: sim.scene.metrics(&sim.probe()),
        }
    }

    /// A scene metric at this time.
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics.iter().find(|(k, _)| k == name).map(|(_, v)| *v)
    }
}

/// A finished run in memory.
pub struct Run {
    pub label: String,
    pub settings: Settings,
    pub history: History,
    pub summary: Value,
    pub snapshots: Vec<Snapshot>,
    /// The numerical trouble that stopped the run, if any.
    pub stopped: Option<String>,
}

impl Run {
    /// A history column.
    pub fn column(&self, name: &str) -> Vec<f64> {
        self.history.column(name).unwrap_or_default()
    }

    /// The snapshot nearest to time t.
    pub fn snapshot_at(&self, t: f64) -> Option<&Snapshot> {
        self.snapshots.iter().min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
    }

    pub fn metric(&self, name: &str) -> Option<f64> {
        self.summary["metrics"][name].as_f64()
    }

    pub fn number(&self, name: &str) -> Option<f64> {
        self.summary[name].as_f64()
    }

    /// The run, or the numerical trouble that stopped it as the study error (exit 1).
    pub fn completed(self) -> Result<Run, StudyError> {
        match self.stopped {
            Some(trouble) => Err(StudyError::Numerical { case: self.label, trouble }),
            None => Ok(self),
        }
    }
}

/// Directory of the shipped scene files.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

/// The simulation of a case at its start (for a driver that steps it itself, such as the
/// performance study); bad input and trouble in the initial state are errors.
pub fn simulation(spec: &CaseSpec) -> Result<Simulation, StudyError> {
    let (resolved, backend) = prepare(spec)?;
    Ok(Simulation::new(resolved, backend)?)
}

/// The resolved scene of a case and its back end.
fn prepare(spec: &CaseSpec) -> Result<(Resolved, Box<dyn Backend>), StudyError> {
    let path = scenes_dir().join(&spec.scene);
    let text = std::fs::read_to_string(&path).map_err(|e| InputError::new(format!("{}: {e}", path.display())))?;
    let f = file::parse(&spec.scene, &text, &spec.sets)?;
    let mut resolved = resolve(&f)?;
    let backend = backend(&mut resolved.settings)?;
    Ok((resolved, backend))
}

/// Run one case to its end in memory, keeping its snapshots. Bad input is an error; a run
/// stopped by numerical trouble comes back with `stopped` set. Inside a study case a long run
/// checkpoints into the case's run directory and continues from it when run again
/// ([`super::run_dir`]); SIGINT or SIGTERM stop it after a step with a checkpoint.
pub fn run_case(spec: &CaseSpec, progress: bool) -> Result<Run, StudyError> {
    if let Some(signal) = run_dir::stop_requested() {
        return Err(StudyError::Interrupted { signal });
    }
    let (resolved, backend) = prepare(spec)?;
    let settings = resolved.settings.clone();
    let scene = crate::run::scene_text(&settings);
    let mut checkpoints = CaseRun::open(spec)?;
    let resumed = checkpoints.as_mut().and_then(|c| {
        c.resume(&scene, |ck| {
            let (resolved, backend) = prepare(spec)?;
            Ok(Simulation::resume(resolved, backend, &ck.core, &ck.backend)?)
        })
    });
    let (mut sim, mut snapshots) = match resumed {
        Some(resumed) => resumed,
        None => {
            let sim = Simulation::new(resolved, backend)?;
            if let Some(c) = &checkpoints {
                c.check_room(&sim)?;
            }
            (sim, Vec::new())
        }
    };
    let bar = (progress && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(indicatif::ProgressStyle::with_template("{msg:32} [{bar:30}] {percent}% eta {eta}").expect("template"));
        b.set_message(spec.label.clone());
        b
    });
    let t_end = settings.t_end;
    let result = loop {
        let mut observe = |event, s: &State| match event {
            Event::Snapshot(_) => snapshots.push(Snapshot::of(s)),
            Event::Progress(t) => {
                if let Some(b) = &bar {
                    b.set_position((1000.0 * t / t_end) as u64);
                }
            }
        };
        let mut due = |_: &State| run_dir::stop_requested().is_some() || checkpoints.as_ref().is_some_and(CaseRun::due);
        match sim.run_until(&mut observe, &mut due) {
            Ok(Ended::Paused) => {
                if let Some(c) = checkpoints.as_mut() {
                    c.save(&sim, &snapshots, &scene)?;
                }
                if let Some(signal) = run_dir::stop_requested() {
                    return Err(StudyError::Interrupted { signal });
                }
            }
            Ok(Ended::Finished) => break Ok(()),
            Err(trouble) => break Err(trouble),
        }
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let stopped = result.err().map(|e| e.to_string());
    let status = match &stopped {
        Some(m) => flipmhd::output::run::Status::Stopped(m),
        None => flipmhd::output::run::Status::Completed,
    };
    let state = sim.state();
    let summary = flipmhd::output::run::summary(&state, &status);
    Ok(Run { label: spec.label.clone(), settings, history: state.history.clone(), summary, snapshots, stopped })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numerical_trouble_is_a_numerical_error_with_exit_status_1() {
        // A Lagrangean mesh under the Rayleigh-Taylor flow loses convexity.
        let spec =
            CaseSpec::new("tangled", "rt.toml", &["mesh.motion=\"lagrangean\"", "scene.params.amplitude=0.1", "output.snapshots=[]"]);
        let err = run_case(&spec, false).unwrap().completed().err().expect("the run stops");
        assert!(matches!(&err, StudyError::Numerical { case, trouble } if case == "tangled" && trouble.contains("convexity")), "{err}");
        assert_eq!(err.exit_status(), 1);
        let bad = CaseSpec::new("bad", "rt.toml", &["mesh.nx=2"]);
        assert_eq!(run_case(&bad, false).err().expect("bad input").exit_status(), 2);
    }
}
