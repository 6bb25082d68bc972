//! Running one scene into a run directory (SPEC 6), with checkpoints (issue 13): a run writes
//! its checkpoint every `[output] checkpoint_every` and when SIGINT or SIGTERM asks it to
//! stop (after the step in progress), and `flipmhd run --resume DIR` continues it with the
//! same bits as a run that never stopped.

use flipmhd::backend::{Backend, BackendArrays};
use flipmhd::checkpoint::{self, Checkpoint, Provenance};
use flipmhd::error::{InputError, Trouble};
use flipmhd::output::atomic::write_atomic;
use flipmhd::output::run::{history_csv, need, run_figures, scene_toml, summary, write_snapshot, RunDir, Status};
use flipmhd::output::space;
use flipmhd::output::vtk::write_series;
use flipmhd::scene::file::{self, CheckpointEvery, RunTable, SceneFile};
use flipmhd::scene::{resolve, Resolved, Settings};
use flipmhd::simulation::{Ended, Event, Simulation, State};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Why a run did not produce its directory.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Bad input: nothing was written (exit status 2).
    #[error(transparent)]
    Input(#[from] InputError),
    /// Numerical trouble in the initial state, before the first step: nothing was written
    /// (exit status 1). Trouble during the run stops it with its outputs written instead.
    #[error(transparent)]
    Trouble(#[from] Trouble),
    /// The output could not be written (exit status 1); the files written before are whole.
    #[error("writing the run: {0}")]
    Io(#[from] std::io::Error),
}

impl From<flipmhd::error::Error> for RunError {
    fn from(e: flipmhd::error::Error) -> Self {
        match e {
            flipmhd::error::Error::Input(e) => RunError::Input(e),
            flipmhd::error::Error::Trouble(e) => RunError::Trouble(e),
        }
    }
}

/// A run that ended: where it is, and what stopped it before t_end, if anything.
pub struct Outcome {
    pub dir: PathBuf,
    /// The numerical trouble that stopped it (exit status 1).
    pub stopped: Option<String>,
    /// The signal that stopped it after a step, with a checkpoint written (exit 128 + signal).
    pub interrupted: Option<i32>,
    pub summary: serde_json::Value,
}

/// Commit of the working tree, if it is a git checkout (else "unknown"), marked "+dirty"
/// where tracked files outside `reports/` differ from it: the code that runs is then not that
/// commit's. (A study writes into `reports/` as it goes, which does not count.)
pub fn commit() -> String {
    commit_in(Path::new("."))
}

/// [`commit`] of the checkout holding `dir`.
pub fn commit_in(dir: &Path) -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(dir)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let Some(head) = git(&["rev-parse", "--short=12", "HEAD"]) else { return "unknown".into() };
    let changed = git(&["status", "--porcelain", "--untracked-files=no", "--", ":(top,exclude)reports"]);
    if changed.is_some_and(|c| !c.is_empty()) {
        format!("{head}+dirty")
    } else {
        head
    }
}

/// Options of a run.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunOptions<'a> {
    /// Show a progress bar on a terminal.
    pub progress: bool,
    /// Set to a signal's number by its handler: the run stops after the step in progress,
    /// with a checkpoint ([`crate::cli`] installs the handlers).
    pub signal: Option<&'a AtomicUsize>,
}

/// The resolved scene as a checkpoint records it: scene.toml without the `[run]` table.
pub fn scene_text(settings: &Settings) -> String {
    toml::to_string_pretty(&settings.to_file()).expect("scene serialises")
}

/// A scene file with what may change between a checkpoint and its resumption taken out
/// (the checkpoint interval, the provenance).
fn physics_of(mut f: SceneFile) -> SceneFile {
    f.output.checkpoint_every = None;
    f.run = None;
    f
}

/// Set up, run and write one scene with its back end (built by [`crate::methods::backend`]).
/// Bad input, including an output directory that cannot be written, returns before anything
/// is computed or written.
pub fn run_scene(resolved: Resolved, backend: Box<dyn Backend>, out: &Path, options: RunOptions) -> Result<Outcome, RunError> {
    let dir = RunDir::prepare(out)?;
    let sim = match Simulation::new(resolved, backend).map_err(RunError::from).and_then(|sim| Ok(check_room(&sim, out).map(|_| sim)?)) {
        Ok(sim) => sim,
        Err(e) => {
            dir.abandon();
            return Err(e);
        }
    };
    dir.begin()?;
    drive(sim, &dir, options)
}

/// Continue the run in `dir` from its checkpoint. The scene is the checkpoint's, with
/// `overrides`, or the file `scene` with them; either must be the checkpoint's own scene
/// (only `output.checkpoint_every` may change). A missing, corrupted or foreign checkpoint is
/// bad input.
pub fn resume_run(dir: &Path, scene: Option<&Path>, overrides: &[String], options: RunOptions) -> Result<Outcome, RunError> {
    let run_dir = RunDir::existing(dir)?;
    let path = dir.join(checkpoint::FILE_NAME);
    if !path.is_file() {
        return Err(InputError::new(format!("run directory {}: no {} to resume from", dir.display(), checkpoint::FILE_NAME)).into());
    }
    let ck = Checkpoint::read(&path)?;
    let stored = file::parse(&path.display().to_string(), &ck.provenance.scene, &[])
        .map_err(|e| InputError::new(format!("checkpoint {}: corrupted scene: {e}", path.display())))?;
    let requested = match scene {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| InputError::new(format!("{}: {e}", p.display())))?;
            file::parse(&p.display().to_string(), &text, overrides)?
        }
        None => file::parse(&path.display().to_string(), &ck.provenance.scene, overrides)?,
    };
    let mut resolved = resolve(&requested)?;
    let backend = crate::methods::backend(&mut resolved.settings)?;
    let (now, stored) = (physics_of(resolved.settings.to_file()), physics_of(stored));
    if now != stored {
        let text = |f: &SceneFile| toml::to_string_pretty(f).unwrap_or_default();
        let (a, b) = (text(&now), text(&stored));
        let line = a.lines().zip(b.lines()).find(|(x, y)| x != y).map(|(x, _)| x.to_string()).unwrap_or_default();
        return Err(InputError::new(format!("checkpoint {} is of another scene (first difference: `{line}`)", path.display())).into());
    }
    let sim = Simulation::resume(resolved, backend, &ck.core, &ck.backend)
        .map_err(|e| RunError::from(e).with_context(&format!("checkpoint {}", path.display())))?;
    check_room(&sim, dir)?;
    // Bits are the same only with the same code: said once the checkpoint is taken.
    let here = commit();
    if ck.provenance.commit != here {
        eprintln!("warning: checkpoint written by commit {}, resuming with commit {here}", ck.provenance.commit);
    }
    run_dir.resume()?;
    drive(sim, &run_dir, options)
}

/// The room the run needs from now on against the free space of `dir`'s file system, before
/// its first step: its snapshots, and its checkpoint (two at once where they are periodic: an
/// atomic replacement holds the old one beside the new; one for a signal's). Bad input if short.
fn check_room(sim: &Simulation, dir: &Path) -> Result<(), InputError> {
    let (core, backend) = sim.checkpoint();
    let state = sim.state();
    let checkpoints = if state.settings.output.checkpoint_every.is_some() { 2 } else { 1 };
    need(&state, (core.len() + backend.len()) as u64, checkpoints).check(dir, space::available(dir))
}

impl RunError {
    fn with_context(self, what: &str) -> RunError {
        match self {
            RunError::Input(e) => RunError::Input(InputError::new(format!("{what}: {e}"))),
            other => other,
        }
    }
}

/// When the next checkpoint is due: after the step that crosses a multiple of the interval.
struct Schedule {
    every: Option<CheckpointEvery>,
    t_end: f64,
    last_t: f64,
}

impl Schedule {
    fn due(&self, s: &State) -> bool {
        if s.t >= self.t_end * (1.0 - 1e-12) {
            return false;
        }
        match self.every {
            Some(CheckpointEvery::Steps { steps }) => s.step.is_multiple_of(steps),
            Some(CheckpointEvery::Time(e)) => (s.t / e).floor() > (self.last_t / e).floor(),
            None => false,
        }
    }
}

/// The run's loop: steps until t_end, numerical trouble or a signal, with checkpoints; then
/// every output.
fn drive(mut sim: Simulation, dir: &RunDir, options: RunOptions) -> Result<Outcome, RunError> {
    let (t_end, every) = (sim.state().settings.t_end, sim.state().settings.output.checkpoint_every);
    let mut schedule = Schedule { every, t_end, last_t: sim.state().t };
    let bar = (options.progress && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% {elapsed_precise} eta {eta}").expect("template"));
        let state = sim.state();
        b.set_message(format!("{} {}", state.settings.generator, state.backend.name()));
        b
    });
    let signalled = || options.signal.map(|s| s.load(Ordering::SeqCst)).filter(|&s| s != 0);
    let snap_root = dir.path();
    let mut io_error: Option<std::io::Error> = None;
    let (result, interrupted) = loop {
        let mut observe = |event, s: &State| match event {
            Event::Snapshot(t) => {
                let sub = snap_root.join(snapshot_dir(s.snapshot, t)).to_path_buf();
                if let Err(e) = write_snapshot(&sub, s) {
                    io_error.get_or_insert(e);
                }
            }
            Event::Progress(t) => {
                if let Some(b) = &bar {
                    b.set_position((1000.0 * t / t_end) as u64);
                }
            }
        };
        let ended = sim.run_until(&mut observe, &mut |s| signalled().is_some() || schedule.due(s));
        if let Some(e) = io_error.take() {
            return Err(e.into());
        }
        match ended {
            Ok(Ended::Paused) => {
                write_checkpoint(&sim, dir.path())?;
                schedule.last_t = sim.state().t;
                if let Some(signal) = signalled() {
                    break (Ok(()), Some(signal as i32));
                }
            }
            Ok(Ended::Finished) => break (Ok(()), None),
            Err(trouble) => break (Err(trouble), None),
        }
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    finish(&sim, dir.path(), result.err(), interrupted)
}

/// The checkpoint, and history.csv up to it (both atomically: a kill at any moment leaves
/// the previous or the new pair).
fn write_checkpoint(sim: &Simulation, dir: &Path) -> Result<(), RunError> {
    let state = sim.state();
    let (core, backend) = sim.checkpoint();
    let provenance = Provenance {
        version: env!("CARGO_PKG_VERSION").into(),
        commit: commit(),
        scene: scene_text(state.settings),
        step: state.step as u64,
        t: state.t,
    };
    Checkpoint { provenance, core, backend }.write(&dir.join(checkpoint::FILE_NAME))?;
    write_atomic(&dir.join("history.csv"), &history_csv(state.history)?)?;
    Ok(())
}

/// Every output of the run as it stands; the checkpoint is kept where the run can go on
/// from it (interrupted, or stopped by trouble: the last good state) and removed at the end.
fn finish(sim: &Simulation, path: &Path, trouble: Option<Trouble>, interrupted: Option<i32>) -> Result<Outcome, RunError> {
    let sim = sim.state();
    let stopped = trouble.map(|e| e.to_string());
    let note = interrupted.map(|s| {
        format!(
            "interrupted by {} after step {} (t = {:.6}): resume with flipmhd run --resume {}",
            signal_name(s),
            sim.step,
            sim.t,
            path.display()
        )
    });
    let status = match (&stopped, &note) {
        (Some(msg), _) => Status::Stopped(msg),
        (None, Some(msg)) => Status::Interrupted(msg),
        (None, None) => Status::Completed,
    };
    let summary = summary(&sim, &status);
    write_atomic(&path.join("history.csv"), &history_csv(sim.history)?)?;
    write_atomic(&path.join("summary.json"), serde_json::to_string_pretty(&summary).expect("json").as_bytes())?;
    let run = RunTable {
        method: sim.backend.name().into(),
        threads: rayon::current_num_threads(),
        version: env!("CARGO_PKG_VERSION").into(),
        commit: commit(),
    };
    write_atomic(&path.join("scene.toml"), scene_toml(sim.settings, run).as_bytes())?;
    if sim.settings.output.figures {
        run_figures(path, &sim, &status)?;
    }
    let series: Vec<(f64, String)> =
        sim.settings.output.snapshots[..sim.snapshot].iter().enumerate().map(|(k, &t)| (t, snapshot_dir(k, t))).collect();
    write_series(path, &series, matches!(sim.backend.arrays(), BackendArrays::Particles(_)))?;
    let ck = path.join(checkpoint::FILE_NAME);
    if stopped.is_none() && interrupted.is_none() && ck.exists() {
        std::fs::remove_file(ck)?;
    }
    Ok(Outcome { dir: path.to_path_buf(), stopped, interrupted, summary })
}

/// The directory of snapshot `index` at time `t`, relative to the run directory.
fn snapshot_dir(index: usize, t: f64) -> String {
    format!("snapshots/{index:02}_t{t:.4}")
}

/// SIGINT or SIGTERM by name.
pub fn signal_name(signal: i32) -> &'static str {
    match signal {
        2 => "SIGINT",
        15 => "SIGTERM",
        _ => "a signal",
    }
}
