//! The modes of `flipmhd study NAME` for a five-part study ([`Typed`]) and rendering: findings
//! to figures, REPORT.md and summary.json.

use super::run_dir;
use super::store::{self, Cost, Done};
use super::{
    claims_table, provenance, CasesComputed, Computed, Context, Entry, Options, Report, Study, StudyCase, StudyError, Table, Timing,
};
use flipmhd::error::InputError;
use flipmhd::output::atomic::write_atomic;
use serde_json::{json, Map, Value};
use std::path::PathBuf;
use std::str::FromStr;

/// What `flipmhd study NAME` does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Run every case, store it, render (the plain command).
    All,
    /// Run this shard's cases that are not stored yet; render nothing.
    Shard(Shard),
    /// Render from the stored cases (`--collect`, `--report-only`); missing cases: exit 2.
    Collect,
}

/// Shard `index` of `count` (0-based): the cases k with k % count == index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub fn takes(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = InputError;

    /// "I/N" with 0 <= I < N.
    fn from_str(s: &str) -> Result<Shard, InputError> {
        let bad = || InputError::new(format!("--shard {s}: expected I/N with 0 <= I < N (I is 0-based), e.g. 0/3"));
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// A five-part study in the registry.
pub struct Typed<S>(pub S);

impl<S: Study> Entry for Typed<S> {
    fn name(&self) -> &'static str {
        self.0.name()
    }

    fn title(&self) -> &'static str {
        self.0.title()
    }

    fn paper(&self) -> bool {
        self.0.paper()
    }

    fn plan(&self, options: &Options) -> Result<Vec<(String, Value)>, StudyError> {
        let cases = self.0.plan(options);
        Ok(cases.iter().map(|c| (c.id(), serde_json::to_value(c).expect("a case serialises"))).collect())
    }

    fn execute(&self, ctx: &Context, mode: Mode) -> Result<Option<Report>, StudyError> {
        let study = &self.0;
        let plan = study.plan(&Options { quick: ctx.quick });
        match mode {
            Mode::All => {
                run_and_store(study, ctx, plan.iter().collect())?;
                render(study, ctx, &plan).map(Some)
            }
            Mode::Shard(shard) => {
                let todo = plan
                    .iter()
                    .enumerate()
                    .filter(|(k, c)| shard.takes(*k) && store::load::<S::Case, S::Result>(&ctx.out, &c.id(), c).is_none())
                    .map(|(_, c)| c)
                    .collect();
                run_and_store(study, ctx, todo)?;
                Ok(None)
            }
            Mode::Collect => render(study, ctx, &plan).map(Some),
        }
    }
}

/// Run cases and store each as it finishes, so that an interrupted sweep keeps what it
/// finished: in parallel (each run also uses the thread pool inside), or one at a time for a
/// study that measures run time ([`Timing::Alone`]).
/// A case's runs checkpoint into its run directory ([`run_dir`]), which goes once its record is
/// written; the folder is checked writable before any case runs (bad input if not). Each
/// record names the commit checked out at the start and the date the case finished.
fn run_and_store<S: Study>(study: &S, ctx: &Context, cases: Vec<&S::Case>) -> Result<(), StudyError> {
    use rayon::prelude::*;
    let cases_dir = ctx.out.join("cases");
    std::fs::create_dir_all(&cases_dir)
        .map_err(|e| InputError::new(format!("output directory {}: cannot be created: {e}", cases_dir.display())))?;
    flipmhd::output::space::writable(&cases_dir)?;
    let commit = crate::run::commit();
    let store = |case: &S::Case, (result, cost): (S::Result, Cost)| -> Result<(), StudyError> {
        store::save(&ctx.out, &case.id(), Computed::now(&commit), case, &result, cost)?;
        run_dir::case_done(&ctx.out, &case.id())?;
        Ok(())
    };
    let ran = match study.timing() {
        Timing::Shared => cases.par_iter().try_for_each(|case| {
            let start = std::time::Instant::now();
            let result = run_dir::in_case(run_dir::case_dir(&ctx.out, &case.id()), || study.run(case, ctx.progress))?;
            store(case, (result, Cost { wall_s: start.elapsed().as_secs_f64(), threads: rayon::current_num_threads(), ..Cost::default() }))
        }),
        Timing::Alone { repeat_until_s, max_repeats } => cases.iter().try_for_each(|case| {
            let dir = run_dir::case_dir(&ctx.out, &case.id());
            store(case, timed(study, case, ctx.progress, repeat_until_s, max_repeats, Some(dir))?)
        }),
    };
    // What a run of another case left in a case's directory while it finished.
    if ran.is_ok() {
        cases.iter().try_for_each(|case| run_dir::case_done(&ctx.out, &case.id()))?;
    }
    ran
}

/// Run a case alone; while the runs so far took less than `repeat_until_s` in all, run it
/// again (at most `max_repeats` times) and keep the fastest run's wall time, with its CPU
/// time and the load average after it (the minimum is the estimate least disturbed by other
/// work on the machine: that only ever adds time). The result is the first run's; only the
/// first checkpoints (into `dir`), so that a repeat never starts from a checkpoint.
fn timed<S: Study>(
    study: &S,
    case: &S::Case,
    progress: bool,
    repeat_until_s: f64,
    max_repeats: usize,
    dir: Option<PathBuf>,
) -> Result<(S::Result, Cost), StudyError> {
    let cpu = || cpu_time::ProcessTime::try_now().map(|t| t.as_duration().as_secs_f64()).ok();
    let once = || -> Result<(S::Result, Cost), StudyError> {
        let (start, cpu0) = (std::time::Instant::now(), cpu());
        let result = study.run(case, progress)?;
        let wall_s = start.elapsed().as_secs_f64();
        let cpu_s = cpu().zip(cpu0).map(|(b, a)| b - a);
        Ok((result, Cost { wall_s, threads: rayon::current_num_threads(), cpu_s, load: load_average(), repeats: 1 }))
    };
    let (result, mut best) = match dir {
        Some(dir) => run_dir::in_case(dir, once)?,
        None => once()?,
    };
    let (mut repeats, mut total) = (1, best.wall_s);
    while repeats < max_repeats && total < repeat_until_s {
        let (_, cost) = once()?;
        repeats += 1;
        total += cost.wall_s;
        if cost.wall_s < best.wall_s {
            best = cost;
        }
    }
    best.repeats = repeats;
    Ok((result, best))
}

/// The 1-minute load average of the machine (None where the platform does not tell).
fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg").ok().and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
}

/// Render a study from its stored cases: figures, data tables, REPORT.md, summary.json.
fn render<S: Study>(study: &S, ctx: &Context, plan: &[S::Case]) -> Result<Report, StudyError> {
    let mut done: Vec<Done<S::Case, S::Result>> = Vec::with_capacity(plan.len());
    let mut missing = Vec::new();
    for case in plan {
        match store::load(&ctx.out, &case.id(), case) {
            Some(d) => done.push(d),
            None => missing.push(case.id()),
        }
    }
    if !missing.is_empty() {
        return Err(StudyError::Missing { dir: ctx.out.join("cases"), planned: plan.len(), missing });
    }
    let findings = study.analyse(&done);
    std::fs::create_dir_all(&ctx.out)?;
    for figure in study.figures(&findings) {
        figure.write(&ctx.out)?;
    }
    let section = study.report(&findings);
    for (name, table) in &section.tables {
        write_atomic(&ctx.out.join(format!("{name}.csv")), table.csv()?.as_bytes())?;
    }
    let (commit, date) = provenance();
    let computed = CasesComputed::of(done.iter().map(|d| d.computed.as_ref()));
    let wall: f64 = done.iter().map(|d| d.cost.wall_s).sum();
    let cost: Map<String, Value> = done.iter().map(|d| (d.id.clone(), json!(d.cost))).collect();
    let mut findings = serde_json::to_value(&findings).expect("findings serialise");
    super::format::mark_bounds(&mut findings);
    let summary = json!({
        "study": study.name(),
        "quick": ctx.quick,
        "commit": commit,
        "date": date,
        "findings": findings,
        "claims": serde_json::to_value(&section.claims).expect("claims serialise"),
        "cost": cost,
        "cases_computed": computed,
    });
    let header = format!(
        "# {}\n\n_Generated by `flipmhd study {}{}` at commit `{commit}` on {date}; the cases took {wall:.1} s of wall time._\n\n{}\n\n",
        study.title(),
        study.name(),
        if ctx.quick { " --quick" } else { "" },
        computed.line()
    );
    let costs = done.iter().fold(Table::new(["case", "wall time (s)", "threads"]), |t, d| {
        t.row([d.id.clone(), format!("{:.2}", d.cost.wall_s), d.cost.threads.to_string()])
    });
    let text = format!(
        "{header}{}\n{}\nCost of each case (wall time of the process that ran it; a measurement of this machine, not a finding):\n\n{}",
        section.markdown,
        claims_table(&section.claims),
        costs.markdown()
    );
    write_atomic(&ctx.out.join("REPORT.md"), text.as_bytes())?;
    write_atomic(&ctx.out.join("summary.json"), serde_json::to_string_pretty(&summary).expect("json").as_bytes())?;
    Ok(Report { markdown: section.markdown, summary, claims: section.claims, computed })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{Done, Figure, Section};
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A study of one case that counts its runs and takes longer on its first.
    struct Counting(AtomicUsize);

    impl Study for Counting {
        type Case = String;
        type Result = usize;
        type Findings = ();
        fn name(&self) -> &'static str {
            "counting"
        }
        fn title(&self) -> &'static str {
            "counting"
        }
        fn paper(&self) -> bool {
            false
        }
        fn plan(&self, _: &Options) -> Vec<String> {
            vec!["a".into()]
        }
        fn run(&self, _: &String, _: bool) -> Result<usize, StudyError> {
            let k = self.0.fetch_add(1, Ordering::SeqCst);
            std::thread::sleep(std::time::Duration::from_millis(if k == 0 { 30 } else { 1 }));
            Ok(k)
        }
        fn analyse(&self, _: &[Done<String, usize>]) {}
        fn figures(&self, _: &()) -> Vec<Figure> {
            Vec::new()
        }
        fn report(&self, _: &()) -> Section {
            Section::default()
        }
    }

    impl StudyCase for String {
        fn id(&self) -> String {
            self.clone()
        }
    }

    #[test]
    fn a_case_alone_is_repeated_and_keeps_the_first_result_and_the_fastest_time() {
        let study = Counting(AtomicUsize::new(0));
        let (result, cost) = timed(&study, &"a".to_string(), false, 10.0, 3, None).unwrap();
        assert_eq!((result, cost.repeats, study.0.load(Ordering::SeqCst)), (0, 3, 3));
        assert!(cost.wall_s < 0.025, "the fastest of the runs: {}", cost.wall_s);
        assert!(cost.cpu_s.is_some_and(|c| c >= 0.0));
        // Runs that took long enough are not repeated.
        let study = Counting(AtomicUsize::new(0));
        assert_eq!(timed(&study, &"a".to_string(), false, 0.01, 3, None).unwrap().1.repeats, 1);
    }

    #[test]
    fn shards_parse_0_based_and_cover_every_case_once() {
        let s: Shard = "1/3".parse().unwrap();
        assert_eq!(s, Shard { index: 1, count: 3 });
        for bad in ["3/3", "1", "a/3", "0/0", "-1/2", "1/3/4"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let shards: Vec<Shard> = (0..3).map(|i| Shard { index: i, count: 3 }).collect();
        assert!((0..10).all(|k| shards.iter().filter(|s| s.takes(k)).count() == 1));
    }
}
