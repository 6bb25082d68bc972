//! Command line (SPEC 6). Bad input ends with a one-line message and exit status 2; a run
//! stopped by numerical trouble writes its outputs and exits with status 1.

use crate::run::{resume_run, run_scene, signal_name, Outcome, RunError, RunOptions};
use crate::study::{Context, Mode, Options, Shard, StudyError};
use clap::{Parser, Subcommand};
use flipmhd::error::InputError;
use flipmhd::scene;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize};
use std::sync::Arc;

#[derive(Parser, Debug)]
#[command(name = "flipmhd", version, about = "FLIP-MHD and PPM remap side by side (Brackbill 1991)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one scene file, or continue a stopped run from its checkpoint (--resume).
    Run {
        /// The scene file (with --resume: optional, and it must be the checkpoint's scene).
        scene: Option<PathBuf>,
        /// Continue the run directory DIR from its checkpoint, appending to its history.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "method"])]
        resume: Option<PathBuf>,
        /// Back end (overrides method.kind).
        #[arg(long)]
        method: Option<String>,
        /// Run directory (default runs/<scene>-<method>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a scene key with a TOML value, e.g. --set mesh.nx=100.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Run a named study (several runs, a comparison, figures, a report).
    Study(StudyArgs),
    /// Run every study of the paper into reports/paper and write reports/paper/REPORT.md.
    Reproduce {
        #[arg(long)]
        quick: bool,
        /// Rebuild every paper study's report and reports/paper/REPORT.md from the stored
        /// cases, without running (a missing case: exit 2).
        #[arg(long)]
        report_only: bool,
    },
}

/// `flipmhd study NAME`: every case and the report, or one step of a sweep.
#[derive(clap::Args, Debug)]
struct StudyArgs {
    name: String,
    /// Reduced version (coarser or shorter).
    #[arg(long)]
    quick: bool,
    /// Report directory (default reports/paper/<name> or reports/<name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the planned cases, one JSON line each ({"id": .., "case": ..}).
    #[arg(long, group = "mode")]
    plan: bool,
    /// Run shard I of N (I 0-based: 0 <= I < N): the cases k with k % N == I not stored yet.
    #[arg(long, value_name = "I/N", group = "mode")]
    shard: Option<String>,
    /// Check that every planned case is stored (naming the missing ones, exit 2), then write
    /// the figures and the report.
    #[arg(long, group = "mode")]
    collect: bool,
    /// Rebuild the figures and REPORT.md from the stored case results without running.
    #[arg(long, group = "mode")]
    report_only: bool,
    /// Wall time between checkpoints of a case's runs (under <out>/runs/<case>; 0: none): the
    /// same command run again continues them.
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0)]
    checkpoint_every: f64,
    /// Keep the run directories (checkpoints, snapshots) of finished cases.
    #[arg(long)]
    keep_runs: bool,
}

/// Exit status of bad input.
pub const BAD_INPUT: i32 = 2;

/// Run the command line; returns the exit status.
pub fn main(args: Vec<OsString>) -> i32 {
    if let Err(msg) = configure_threads() {
        eprintln!("error: {msg}");
        return BAD_INPUT;
    }
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            if matches!(e.kind(), clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion) {
                print!("{e}");
                return 0;
            }
            let text = e.to_string();
            eprintln!("{}", text.lines().next().unwrap_or("bad command line"));
            return BAD_INPUT;
        }
    };
    match cli.command {
        Command::Run { scene, resume: Some(dir), set, .. } => resume_command(&dir, scene.as_deref(), &set),
        Command::Run { scene: Some(scene), method, out, set, resume: None } => run_command(scene, method, out, set),
        Command::Run { scene: None, resume: None, .. } => {
            eprintln!("error: flipmhd run: give a scene file, or --resume DIR");
            BAD_INPUT
        }
        Command::Study(args) => study_command(&args),
        Command::Reproduce { quick, report_only } => match crate::reproduce::reproduce(quick, report_only, true) {
            Ok(path) => {
                println!("{}", path.display());
                0
            }
            Err(e) => study_error(&e),
        },
    }
}

fn run_command(scene_path: PathBuf, method: Option<String>, out: Option<PathBuf>, mut set: Vec<String>) -> i32 {
    if let Some(m) = &method {
        if crate::methods::METHODS.find(m).is_err() {
            eprintln!("error: --method {m}: expected one of {}", crate::methods::METHODS.names().join(", "));
            return BAD_INPUT;
        }
        set.push(format!("method.kind=\"{m}\""));
    }
    let mut resolved = match scene::load(&scene_path, &set) {
        Ok(r) => r,
        Err(e) => return input_error(&e),
    };
    for w in &resolved.settings.warnings {
        eprintln!("warning: {w}");
    }
    // Resolve the back end's keys now, so that bad ones are reported before anything runs.
    let backend = match crate::methods::backend(&mut resolved.settings) {
        Ok(b) => b,
        Err(e) => return input_error(&e),
    };
    let stem = scene_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into());
    let out = out.unwrap_or_else(|| PathBuf::from("runs").join(format!("{stem}-{}", backend.name())));
    let signal = stop_signal();
    let options = RunOptions { progress: true, signal: signal.as_deref() };
    run_status(run_scene(resolved, backend, &out, options))
}

fn resume_command(dir: &Path, scene: Option<&Path>, set: &[String]) -> i32 {
    let signal = stop_signal();
    let options = RunOptions { progress: true, signal: signal.as_deref() };
    run_status(resume_run(dir, scene, set, options))
}

/// Exit status of a run: 0 at t_end; 1 for numerical trouble or a failed write; 2 for bad
/// input; 128 + the signal (130 SIGINT, 143 SIGTERM) when a signal stopped it.
fn run_status(result: Result<Outcome, RunError>) -> i32 {
    match result {
        Ok(outcome) => match (outcome.stopped, outcome.interrupted) {
            (Some(msg), _) => {
                eprintln!("stopped: {msg} (outputs in {})", outcome.dir.display());
                1
            }
            (None, Some(signal)) => {
                eprintln!(
                    "interrupted by {}: checkpoint and outputs so far in {} (continue with flipmhd run --resume {})",
                    signal_name(signal),
                    outcome.dir.display(),
                    outcome.dir.display()
                );
                128 + signal
            }
            (None, None) => {
                if outcome.summary["dt_over_tension_limit"] == true {
                    let limit = &outcome.summary["tension_dt_limit"];
                    eprintln!("warning: method.dt is above the explicit tension limit {limit} (flagged in summary.json)");
                }
                println!("{}", outcome.dir.display());
                0
            }
        },
        Err(RunError::Input(e)) => input_error(&e),
        Err(e) => {
            eprintln!("error: {e}");
            1
        }
    }
}

/// SIGINT and SIGTERM set the returned number (the run stops after its step, writing a
/// checkpoint); the same signal a second time ends the process at once (status 128 + signal).
fn stop_signal() -> Option<Arc<AtomicUsize>> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let number = Arc::new(AtomicUsize::new(0));
    let twice = Arc::new(AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        let installed = signal_hook::flag::register_conditional_shutdown(signal, 128 + signal, Arc::clone(&twice))
            .and_then(|_| signal_hook::flag::register(signal, Arc::clone(&twice)))
            .and_then(|_| signal_hook::flag::register_usize(signal, Arc::clone(&number), signal as usize));
        if installed.is_err() {
            return None;
        }
    }
    Some(number)
}

fn study_command(args: &StudyArgs) -> i32 {
    let Some(study) = crate::studies::find(&args.name) else {
        let names: Vec<&str> = crate::studies::all().iter().map(|s| s.name()).collect();
        eprintln!("error: no study named `{}` (studies: {})", args.name, names.join(", "));
        return BAD_INPUT;
    };
    if args.plan {
        return match study.plan(&Options { quick: args.quick }) {
            Ok(cases) => {
                for (id, case) in cases {
                    println!("{}", serde_json::json!({ "id": id, "case": case }));
                }
                0
            }
            Err(e) => study_error(&e),
        };
    }
    let mode = match &args.shard {
        Some(s) => match s.parse::<Shard>() {
            Ok(shard) => Mode::Shard(shard),
            Err(e) => return input_error(&e),
        },
        None if args.collect || args.report_only => Mode::Collect,
        None => Mode::All,
    };
    if !(args.checkpoint_every.is_finite() && args.checkpoint_every >= 0.0) {
        eprintln!("error: --checkpoint-every {}: expected seconds >= 0", args.checkpoint_every);
        return BAD_INPUT;
    }
    let every = (args.checkpoint_every > 0.0).then(|| std::time::Duration::from_secs_f64(args.checkpoint_every));
    crate::study::run_dir::configure(every, args.keep_runs);
    if let Some(signal) = stop_signal() {
        crate::study::run_dir::set_stop_signal(signal);
    }
    let out = args.out.clone().unwrap_or_else(|| crate::reproduce::default_dir(study));
    let ctx = Context { quick: args.quick, out, progress: true };
    match study.execute(&ctx, mode) {
        Ok(Some(_)) => {
            println!("{}", ctx.out.join("REPORT.md").display());
            0
        }
        Ok(None) => {
            println!("{}", ctx.out.join("cases").display());
            0
        }
        Err(e) => study_error(&e),
    }
}

fn study_error(e: &StudyError) -> i32 {
    eprintln!("error: {e}");
    e.exit_status()
}

/// Build rayon's global pool from the threads this process is given: `RAYON_NUM_THREADS`,
/// else `SLURM_CPUS_PER_TASK` (a Slurm task's allocation), else every core.
fn configure_threads() -> Result<(), String> {
    let given = |var: &'static str| std::env::var(var).ok().map(|v| (var, v));
    let Some((var, value)) = given("RAYON_NUM_THREADS").or_else(|| given("SLURM_CPUS_PER_TASK")) else {
        return Ok(());
    };
    let n: usize = value.trim().parse().map_err(|_| format!("{var}={value}: expected a number of threads"))?;
    // 0 is rayon's own "one per core"; a pool built already (in-process callers) is kept.
    let _ = rayon::ThreadPoolBuilder::new().num_threads(n).build_global();
    Ok(())
}

fn input_error(e: &InputError) -> i32 {
    eprintln!("error: {e}");
    BAD_INPUT
}
