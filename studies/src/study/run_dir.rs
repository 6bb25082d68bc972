//! Case run directories (issue 13): a study case long enough to matter checkpoints each of its
//! runs into `<out>/runs/<case id>/<run>/`, so that the same command run again (a requeued
//! Slurm shard, a sweep after `kill -9`, SIGTERM or a reboot) continues every run from its last
//! checkpoint, and the case's record equals an uninterrupted one's in every physics field.
//!
//! - A run writes its first checkpoint after [`every`] of wall time (60 s by default, `flipmhd
//!   study --checkpoint-every SECONDS`, 0 for never), and one every interval after, so a short
//!   case writes nothing. A checkpoint is the run's [`Checkpoint`] file (the same format as
//!   `flipmhd run`'s) and the snapshots taken so far, one file each (`snapshot-NN.bin`,
//!   postcard: every f64 exact), each written atomically, the snapshots before the checkpoint
//!   that counts them.
//! - SIGINT or SIGTERM ([`set_stop_signal`]): each running case finishes its step, writes a
//!   checkpoint and the study exits with 128 + the signal; a second signal ends it at once.
//! - A run starts from its checkpoint when the checkpoint is of the very scene (the resolved
//!   scene text), program version and commit; another one is removed with one warning line and
//!   the run starts afresh (a record's physics must come from one program).
//! - The finished case's record (`<out>/cases/<id>.json`) stays the sign that a case is done;
//!   once it is written, the case's run directory is removed (kept with `--keep-runs`).
//! - A run's directory is named by its label and a hash of its scene and overrides, so a
//!   checkpoint is found again wherever it was written: the driver sets the case a run belongs
//!   to on its thread ([`in_case`]); a run on a thread of no case (a case's runs in parallel)
//!   goes under the one case running, if only one is; a run on another case's thread (work
//!   stolen by a worker waiting inside that case) under that case; where several cases run and
//!   none is the thread's, the run does not checkpoint. A lock (`flock`) keeps two runs out of
//!   one directory, and the cleanup out of a directory in use.

use super::simulate::Snapshot;
use super::{CaseSpec, StudyError};
use flipmhd::backend::ParticleArrays;
use flipmhd::checkpoint::{self, decode, encode, Checkpoint, Provenance};
use flipmhd::error::InputError;
use flipmhd::mesh::{Cartesian, Mesh};
use flipmhd::output::atomic::write_atomic;
use flipmhd::output::space;
use flipmhd::simulation::{Simulation, State};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// Wall time between two checkpoints of a study run, in milliseconds (0: never).
static EVERY_MS: AtomicU64 = AtomicU64::new(60_000);
static KEEP: AtomicBool = AtomicBool::new(false);
static STOP: OnceLock<Arc<AtomicUsize>> = OnceLock::new();

/// The run directories of the cases running in this process.
static ACTIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

thread_local! {
    /// The run directory of the case running on this thread.
    static CASE: RefCell<Option<PathBuf>> = const { RefCell::new(None) };
}

/// Checkpoint study runs every `every` of wall time (`None`: never); keep the run directories
/// of finished cases when `keep`.
pub fn configure(every: Option<Duration>, keep: bool) {
    EVERY_MS.store(every.map_or(0, |d| d.as_millis().max(1) as u64), Ordering::SeqCst);
    KEEP.store(keep, Ordering::SeqCst);
}

/// The checkpoint interval of study runs (`None`: never).
pub fn every() -> Option<Duration> {
    Some(EVERY_MS.load(Ordering::SeqCst)).filter(|&ms| ms > 0).map(Duration::from_millis)
}

/// The number a signal handler sets (SIGINT 2, SIGTERM 15): running cases checkpoint and stop.
pub fn set_stop_signal(flag: Arc<AtomicUsize>) {
    let _ = STOP.set(flag);
}

/// The signal that asked the study to stop, if any.
pub fn stop_requested() -> Option<i32> {
    STOP.get().map(|s| s.load(Ordering::SeqCst)).filter(|&s| s != 0).map(|s| s as i32)
}

/// The run directory of case `id` in the study folder `out`.
pub fn case_dir(out: &Path, id: &str) -> PathBuf {
    out.join("runs").join(id)
}

/// Run `f` as case `dir`'s (its runs checkpoint there), on this thread.
pub fn in_case<T>(dir: PathBuf, f: impl FnOnce() -> T) -> T {
    struct Restore(Option<PathBuf>, PathBuf);
    impl Drop for Restore {
        fn drop(&mut self) {
            CASE.with(|c| *c.borrow_mut() = self.0.take());
            let mut active = ACTIVE.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(k) = active.iter().position(|d| *d == self.1) {
                active.swap_remove(k);
            }
        }
    }
    ACTIVE.lock().unwrap_or_else(|e| e.into_inner()).push(dir.clone());
    let _restore = Restore(CASE.with(|c| c.borrow_mut().replace(dir.clone())), dir);
    f()
}

/// The case a run on this thread belongs to: the thread's, else the only one running.
fn current_case() -> Option<PathBuf> {
    CASE.with(|c| c.borrow().clone()).or_else(|| {
        let active = ACTIVE.lock().unwrap_or_else(|e| e.into_inner());
        (active.len() == 1).then(|| active[0].clone())
    })
}

/// The case's record is written: its run directory goes (unless kept), but for a run still
/// going in it (a run of another case placed there), and `runs/` with it when it is empty
/// (another shard may still use it: then it stays).
pub fn case_done(out: &Path, id: &str) -> std::io::Result<()> {
    if KEEP.load(Ordering::SeqCst) {
        return Ok(());
    }
    let dir = case_dir(out, id);
    if let Ok(runs) = std::fs::read_dir(&dir) {
        for run in runs.flatten().map(|e| e.path()) {
            let free = std::fs::File::open(run.join(".lock")).map_or(true, |lock| locked(&lock));
            if free {
                std::fs::remove_dir_all(&run)?;
            }
        }
        let _ = std::fs::remove_dir(&dir);
    }
    let _ = std::fs::remove_dir(out.join("runs"));
    Ok(())
}

/// A snapshot as stored: its arrays and the moved mesh's coordinates (the topology is the
/// run's own).
#[derive(Serialize, Deserialize)]
struct Stored {
    t: f64,
    x: Vec<f64>,
    y: Vec<f64>,
    cartesian: Option<[f64; 4]>,
    rho: Vec<f64>,
    vorticity: Vec<f64>,
    b: [Vec<f64>; 3],
    u: [Vec<f64>; 3],
    az: Vec<f64>,
    particles: Option<ParticleArrays>,
    metrics: Vec<(String, f64)>,
}

impl Stored {
    fn of(s: &Snapshot) -> Stored {
        Stored {
            t: s.t,
            x: s.mesh.x.clone(),
            y: s.mesh.y.clone(),
            cartesian: s.mesh.cartesian.map(|c| [c.origin[0], c.origin[1], c.spacing[0], c.spacing[1]]),
            rho: s.rho.clone(),
            vorticity: s.vorticity.clone(),
            b: s.b.clone(),
            u: s.u.clone(),
            az: s.az.clone(),
            particles: s.particles.clone(),
            metrics: s.metrics.clone(),
        }
    }

    fn into_snapshot(self, like: &Mesh) -> Result<Snapshot, InputError> {
        if self.x.len() != like.nvertices() || self.y.len() != like.nvertices() || self.rho.len() != like.ncells() {
            return Err(InputError::new("a stored snapshot does not fit the mesh"));
        }
        let cartesian = self.cartesian.map(|[ox, oy, sx, sy]| Cartesian { origin: [ox, oy], spacing: [sx, sy] });
        let mesh = Mesh { topo: Arc::clone(&like.topo), x: self.x, y: self.y, cartesian };
        let (rho, vorticity, b, u, az, particles, metrics) =
            (self.rho, self.vorticity, self.b, self.u, self.az, self.particles, self.metrics);
        Ok(Snapshot { t: self.t, mesh, rho, vorticity, b, u, az, particles, metrics })
    }
}

/// The commit of the program, looked up once.
fn commit() -> &'static str {
    static COMMIT: OnceLock<String> = OnceLock::new();
    COMMIT.get_or_init(crate::run::commit)
}

/// The checkpoints of one run of a case: its directory, made at the first checkpoint (a
/// short run writes nothing) and held under a lock from then on.
pub struct CaseRun {
    label: String,
    dir: PathBuf,
    every: Duration,
    last: Instant,
    /// Snapshots on disk (the first `stored` of the run's).
    stored: usize,
    /// The directory's lock, once taken; `Off` where another run holds it.
    lock: Lock,
}

enum Lock {
    NotYet,
    /// The open lock file (the lock goes with it).
    Held {
        _file: std::fs::File,
    },
    Off,
}

/// Open and take the lock of run directory `dir` (created), without waiting: `Off` where
/// another run holds it.
fn take_lock(dir: &Path) -> Result<Lock, StudyError> {
    std::fs::create_dir_all(dir).map_err(|e| InputError::new(format!("run directory {}: cannot be created: {e}", dir.display())))?;
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(dir.join(".lock"))
        .map_err(|e| InputError::new(format!("run directory {}: not writable: {e}", dir.display())))?;
    Ok(if locked(&file) { Lock::Held { _file: file } } else { Lock::Off })
}

impl CaseRun {
    /// The run directory of `spec` in the case running on this thread (locked if it holds a
    /// checkpoint); `None` outside a case, with checkpoints off, or where another run holds it.
    pub fn open(spec: &CaseSpec) -> Result<Option<CaseRun>, StudyError> {
        let (Some(case), Some(every)) = (current_case(), every()) else {
            return Ok(None);
        };
        let name = run_name(spec);
        // Where a checkpoint of this run is already (under any case), else the case's own.
        let runs = case.parent().map(Path::to_path_buf).unwrap_or_default();
        let earlier = std::fs::read_dir(&runs)
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path().join(&name))
            .find(|d| d.join(checkpoint::FILE_NAME).is_file());
        let lock = match &earlier {
            Some(dir) => take_lock(dir)?,
            None => Lock::NotYet,
        };
        if matches!(lock, Lock::Off) {
            return Ok(None);
        }
        let dir = earlier.unwrap_or_else(|| case.join(name));
        Ok(Some(CaseRun { label: spec.label.clone(), dir, every, last: Instant::now(), stored: 0, lock }))
    }

    /// The run continued from its checkpoint, with the snapshots it had taken, if the
    /// checkpoint is of this very scene and program; otherwise the directory is cleared (one
    /// warning line when it held a checkpoint) and `None` returned.
    pub fn resume(
        &mut self,
        scene: &str,
        start: impl FnOnce(&Checkpoint) -> Result<Simulation, StudyError>,
    ) -> Option<(Simulation, Vec<Snapshot>)> {
        let path = self.dir.join(checkpoint::FILE_NAME);
        if !path.exists() {
            return None;
        }
        match self.try_resume(&path, scene, start) {
            Ok(resumed) => Some(resumed),
            Err(why) => {
                eprintln!("warning: {}: {why}; the run starts afresh", path.display());
                self.clear();
                None
            }
        }
    }

    fn try_resume(
        &mut self,
        path: &Path,
        scene: &str,
        start: impl FnOnce(&Checkpoint) -> Result<Simulation, StudyError>,
    ) -> Result<(Simulation, Vec<Snapshot>), String> {
        let ck = Checkpoint::read(path).map_err(|e| e.to_string())?;
        let p = &ck.provenance;
        if p.scene != scene {
            return Err("a checkpoint of another scene".into());
        }
        if p.version != env!("CARGO_PKG_VERSION") || p.commit != commit() {
            return Err(format!(
                "written by version {} commit {}, this is {} commit {}",
                p.version,
                p.commit,
                env!("CARGO_PKG_VERSION"),
                commit()
            ));
        }
        let sim = start(&ck).map_err(|e| e.to_string())?;
        let taken = sim.state().snapshot;
        let mut snapshots = Vec::with_capacity(taken);
        for k in 0..taken {
            let file = self.snapshot_path(k);
            let bytes = std::fs::read(&file).map_err(|e| format!("{}: {e}", file.display()))?;
            let stored: Stored = decode(&bytes, "snapshot").map_err(|e| format!("{}: {e}", file.display()))?;
            snapshots.push(stored.into_snapshot(sim.state().mesh).map_err(|e| e.to_string())?);
        }
        self.stored = taken;
        let state = sim.state();
        eprintln!("{}: continuing from its checkpoint at step {} (t = {})", self.label, state.step, state.t);
        Ok((sim, snapshots))
    }

    /// Remove what an earlier run left (the lock stays).
    fn clear(&self) {
        if let Ok(entries) = std::fs::read_dir(&self.dir) {
            for e in entries.flatten().filter(|e| e.file_name() != ".lock") {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }

    /// A fresh run: the room for its checkpoints and snapshots is checked before its first
    /// step (bad input when its file system has less free).
    pub fn check_room(&self, sim: &Simulation) -> Result<(), StudyError> {
        let state = sim.state();
        let (core, backend) = sim.checkpoint();
        let need = space::Need {
            snapshots: state.settings.output.snapshots.len(),
            snapshot_bytes: snapshot_bytes(&state),
            checkpoint_bytes: (core.len() + backend.len()) as u64,
            checkpoints: 2,
        };
        let existing = self.dir.ancestors().find(|d| d.is_dir()).unwrap_or(Path::new("."));
        need.check(&self.dir, space::available(existing)).map_err(StudyError::Input)
    }

    /// Whether a checkpoint is due.
    pub fn due(&self) -> bool {
        !matches!(self.lock, Lock::Off) && self.last.elapsed() >= self.every
    }

    /// Write the snapshots not yet on disk, then the checkpoint that counts them.
    pub fn save(&mut self, sim: &Simulation, snapshots: &[Snapshot], scene: &str) -> Result<(), StudyError> {
        if matches!(self.lock, Lock::NotYet) {
            self.lock = take_lock(&self.dir)?;
        }
        if matches!(self.lock, Lock::Off) {
            return Ok(());
        }
        // A case that finished while this run (placed under it) goes removed what it could.
        std::fs::create_dir_all(&self.dir)?;
        for (k, s) in snapshots.iter().enumerate().skip(self.stored) {
            write_atomic(&self.snapshot_path(k), &encode(&Stored::of(s)))?;
        }
        self.stored = snapshots.len();
        let state = sim.state();
        let (core, backend) = sim.checkpoint();
        let provenance = Provenance {
            version: env!("CARGO_PKG_VERSION").into(),
            commit: commit().into(),
            scene: scene.into(),
            step: state.step as u64,
            t: state.t,
        };
        Checkpoint { provenance, core, backend }.write(&self.dir.join(checkpoint::FILE_NAME))?;
        self.last = Instant::now();
        Ok(())
    }

    fn snapshot_path(&self, k: usize) -> PathBuf {
        self.dir.join(format!("snapshot-{k:03}.bin"))
    }
}

/// Bytes of one stored snapshot: its cell arrays (density, vorticity, B), vertex arrays
/// (coordinates, velocity, A_z) and particle arrays, 8 bytes a value.
fn snapshot_bytes(state: &State) -> u64 {
    let (nc, nv) = (state.mesh.ncells() as u64, state.mesh.nvertices() as u64);
    let particles = match state.backend.arrays() {
        flipmhd::backend::BackendArrays::Particles(p) => p.columns().iter().map(|(_, d)| d.len() as u64).sum(),
        flipmhd::backend::BackendArrays::Grid => 0,
    };
    8 * (5 * nc + 6 * nv + particles)
}

/// A run's directory name: its label as a file name and a hash of its scene and overrides
/// (two runs of one case may share a label).
fn run_name(spec: &CaseSpec) -> String {
    let label: String = spec
        .label
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c.to_ascii_lowercase() } else { '_' })
        .take(48)
        .collect();
    let key = format!("{}\n{}\n{}", spec.label, spec.scene, spec.sets.join("\n"));
    format!("{label}-{:08x}", crc32fast::hash(key.as_bytes()))
}

/// Take the lock of a run directory without waiting (`false`: another run holds it).
fn locked(file: &std::fs::File) -> bool {
    #[cfg(unix)]
    {
        rustix::fs::flock(file, rustix::fs::FlockOperation::NonBlockingLockExclusive).is_ok()
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_names_are_file_names_and_tell_runs_of_one_label_apart() {
        let a = CaseSpec::new("flip stationary 32x32", "eddy.toml", &["mesh.nx=32"]);
        let b = CaseSpec::new("flip stationary 32x32", "eddy.toml", &["mesh.nx=33"]);
        let name = run_name(&a);
        assert!(name.starts_with("flip_stationary_32x32-") && name.len() == "flip_stationary_32x32-".len() + 8, "{name}");
        assert_ne!(name, run_name(&b));
        assert_eq!(name, run_name(&a.clone()));
    }

    #[test]
    fn a_directory_is_held_by_one_run_at_a_time_and_the_case_scope_is_restored() {
        let out = std::env::temp_dir().join(format!("flipmhd-run-dir-{}", std::process::id()));
        let spec = CaseSpec::new("r", "rt.toml", &[]);
        assert!(CaseRun::open(&spec).unwrap().is_none(), "outside a case nothing is written");
        in_case(case_dir(&out, "c"), || {
            let mut first = CaseRun::open(&spec).unwrap().expect("a run in a case");
            assert!(!first.dir.exists(), "nothing is written before the first checkpoint");
            first.lock = take_lock(&first.dir).unwrap();
            assert!(matches!(first.lock, Lock::Held { .. }));
            assert!(matches!(take_lock(&first.dir).unwrap(), Lock::Off), "a second run of the same scene does not get it");
            drop(first);
            assert!(matches!(take_lock(&case_dir(&out, "c").join(run_name(&spec))).unwrap(), Lock::Held { .. }));
            in_case(case_dir(&out, "d"), || {
                let run = CaseRun::open(&spec).unwrap().unwrap();
                assert!(run.dir.starts_with(out.join("runs/d")));
                take_lock(&run.dir).unwrap();
            });
            assert!(CaseRun::open(&spec).unwrap().unwrap().dir.starts_with(out.join("runs/c")));
        });
        assert!(CASE.with(|c| c.borrow().is_none()));
        case_done(&out, "c").unwrap();
        assert!(!case_dir(&out, "c").exists() && case_dir(&out, "d").exists());
        case_done(&out, "d").unwrap();
        assert!(!out.join("runs").exists());
        let _ = std::fs::remove_dir_all(&out);
    }
}
