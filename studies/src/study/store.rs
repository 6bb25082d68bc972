//! Case results on disk: `<out>/cases/<id>.json` holds the case beside its result and its
//! cost, so a stored result is used only for the very case the plan asks for (a `--quick`
//! plan and a full plan never mix), and where and when it was computed ([`Computed`]).

use super::provenance::Computed;
use flipmhd::output::atomic::write_atomic;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What a case cost. Kept apart from the result: wall times differ from run to run, so
/// findings (compared bit for bit across shards) must not depend on them.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Cost {
    /// Wall time of the case (of its fastest run when it was repeated).
    pub wall_s: f64,
    /// Threads of the process that ran the case.
    pub threads: usize,
    /// For a case that ran alone ([`super::Timing::Alone`]): the process CPU time of the
    /// kept run (all threads, user + system), the machine's 1-minute load average after it,
    /// and how often the case ran.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load: Option<f64>,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub repeats: usize,
}

fn one() -> usize {
    1
}

fn is_one(n: &usize) -> bool {
    *n == 1
}

/// A finished case: what was planned, what it gave, what it cost, and at which commit and
/// when it was computed (`None` in a record written before that was kept).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Done<C, R> {
    pub id: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub computed: Option<Computed>,
    pub case: C,
    pub result: R,
    pub cost: Cost,
}

/// The record file of case `id`.
pub fn record_path(out: &Path, id: &str) -> PathBuf {
    out.join("cases").join(format!("{id}.json"))
}

/// Write a finished case, computed at `computed` (atomically: a killed process leaves no half
/// record). The record has the fields of [`Done`]; a non-finite number is the string "NaN", "Infinity" or
/// "-Infinity" ([`super::record_json`]: serde_json would write `null` and not read it back).
pub fn save<C: Serialize, R: Serialize>(out: &Path, id: &str, computed: Computed, case: &C, result: &R, cost: Cost) -> std::io::Result<()> {
    std::fs::create_dir_all(out.join("cases"))?;
    let done = Done { id: id.to_string(), computed: Some(computed), case, result, cost };
    let text = super::record_json::to_string(&done).map_err(std::io::Error::other)?;
    write_atomic(&record_path(out, id), text.as_bytes())
}

/// The stored record of `planned`, if there is one for this very case: `None` when the file
/// is absent, does not parse, or holds another case (a stale or quick/full result). Non-finite
/// numbers read back ([`super::record_json`]).
pub fn load<C, R>(out: &Path, id: &str, planned: &C) -> Option<Done<C, R>>
where
    C: DeserializeOwned + PartialEq,
    R: DeserializeOwned,
{
    let text = std::fs::read_to_string(record_path(out, id)).ok()?;
    let done: Done<C, R> = super::record_json::from_str(&text).ok()?;
    (done.id == id && done.case == *planned).then_some(done)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_keeps_its_commit_and_a_record_without_one_still_loads() {
        let out = std::env::temp_dir().join(format!("flipmhd-store-{}", std::process::id()));
        let computed = Computed { commit: "0f7fc79ef2f0".into(), date: "2026-12-15 12:29 UTC".into() };
        let cost = Cost { wall_s: 1.5, threads: 2, ..Cost::default() };
        save(&out, "a", computed.clone(), &"case a".to_string(), &[1.0, f64::NAN], cost).unwrap();
        let done: Done<String, [f64; 2]> = load(&out, "a", &"case a".to_string()).unwrap();
        assert_eq!((done.computed, done.result[0], done.result[1].is_nan(), done.cost.threads), (Some(computed), 1.0, true, 2));
        // A record written before the commit was kept: it loads, with no provenance.
        let old = r#"{"id":"b","case":"case b","result":[2.0,"Infinity"],"cost":{"wall_s":0.5,"threads":1}}"#;
        std::fs::write(record_path(&out, "b"), old).unwrap();
        let done: Done<String, [f64; 2]> = load(&out, "b", &"case b".to_string()).unwrap();
        assert_eq!((done.computed, done.result), (None, [2.0, f64::INFINITY]));
        let _ = std::fs::remove_dir_all(&out);
    }
}
