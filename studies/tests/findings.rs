//! No quoted number below twice its standard error anywhere in `reports/` (issue 11 item 6).
//!
//! Walks every committed finding: each study folder's `summary.json`, its CSV tables and its
//! `REPORT.md` (the run records under `cases/` are inputs of the analysis, not findings, and
//! are skipped). A value that carries a standard error is a measurement only if |value| is at
//! least twice its error; otherwise it must be written as a bound. How each format carries a
//! value with its error, and what counts as a bound there (as the study framework writes them:
//! `study::format::measured` for text, `study::format::mark_bounds` for summary.json, the table
//! builder for CSV):
//! - text (REPORT.md, every JSON string, every CSV cell): "0.683 ± 0.004", "(6.0 ± 1.2)e-8",
//!   "0.683 (se 0.004)"; a bound is written "< 3e-6" or "> 1800" and carries no error.
//! - JSON: an object's `value` with its `se`, or a key `X` with its sibling `X_se`; the pair is a
//!   bound when the object also holds a non-null `bound` (for `value`) or `X_bound`. A bare `se`
//!   without a `value` is refused: nothing says which number it belongs to.
//! - CSV: a column `X` with a column `X_se`; the cell of `X` is a bound when it is not a number
//!   ("< 3e-6", "> 1.9e3", empty).

use serde_json::{Map, Value};
use std::path::{Path, PathBuf};

/// One quoted value below twice its standard error: where, which field, the value and error.
#[derive(Debug, Clone, PartialEq)]
struct Violation {
    file: String,
    field: String,
    value: f64,
    se: f64,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {} = {:e} with se {:e} (|value| < 2 se: write it as a bound)", self.file, self.field, self.value, self.se)
    }
}

/// Is |value| below twice its error (both finite, the error positive)?
fn below_twice(value: f64, se: f64) -> bool {
    value.is_finite() && se.is_finite() && se > 0.0 && value.abs() < 2.0 * se
}

// ---- text ----------------------------------------------------------------------------------

/// A number token: digits with an optional sign, decimal point and exponent ("-1.05e-3").
fn parse_number(token: &str) -> Option<f64> {
    let t = token.trim_end_matches('%');
    if t.is_empty() || !t.chars().any(|c| c.is_ascii_digit()) {
        return None;
    }
    t.parse::<f64>().ok()
}

/// The number token that ends at byte `end` of `s` (spaces before `end` skipped), and its start.
fn number_before(s: &str, end: usize) -> Option<(f64, usize)> {
    let head = s[..end].trim_end();
    let start = head.char_indices().rev().take_while(|&(_, c)| c.is_ascii_digit() || ".eE+-%".contains(c)).last().map(|(i, _)| i)?;
    // A token may begin with an exponent letter or a stray sign taken from the text before it.
    let token = head[start..].trim_start_matches(['e', 'E', '+']);
    let first = head.len() - token.len();
    parse_number(token).map(|v| (v, first))
}

/// The number token that starts at byte `start` of `s` (spaces skipped), and where it ends.
fn number_after(s: &str, start: usize) -> Option<(f64, usize)> {
    let tail = &s[start..];
    let skip = tail.len() - tail.trim_start().len();
    let tail = &tail[skip..];
    let len = tail.char_indices().take_while(|&(_, c)| c.is_ascii_digit() || ".eE+-%".contains(c)).last().map(|(i, c)| i + c.len_utf8())?;
    // Trailing exponent letters, signs or a full stop belong to the text after the number.
    let token = tail[..len].trim_end_matches(['e', 'E', '+', '-', '.']);
    parse_number(token).map(|v| (v, start + skip + token.len()))
}

/// An exponent "eN" at byte `at` of `s` (after the closing parenthesis of "(a ± b)eN").
fn exponent_at(s: &str, at: usize) -> Option<i32> {
    let rest = s[at..].strip_prefix(')')?.strip_prefix('e')?;
    let digits: String =
        rest.chars().enumerate().take_while(|&(i, c)| c.is_ascii_digit() || (i == 0 && (c == '-' || c == '+'))).map(|p| p.1).collect();
    digits.parse().ok()
}

/// Every "value ± se", "(value ± se)eN" and "value (se se)" in `text`, with its line number.
fn text_pairs(text: &str) -> Vec<(usize, String, f64, f64)> {
    let mut pairs = Vec::new();
    for (n, line) in text.lines().enumerate() {
        for (sep, _) in line.match_indices('±').chain(line.match_indices("+-")).chain(line.match_indices(" (se ")) {
            let width = if line[sep..].starts_with(" (se ") {
                " (se ".len()
            } else if line[sep..].starts_with('±') {
                '±'.len_utf8()
            } else {
                2
            };
            let (Some((value, first)), Some((se, end))) = (number_before(line, sep), number_after(line, sep + width)) else { continue };
            let scale = match line[..first].ends_with('(') {
                true => exponent_at(line, end).map_or(1.0, |e| 10f64.powi(e)),
                false => 1.0,
            };
            // Both ends sit on the ASCII of a number token, so the slice is on char boundaries.
            let quote = line.get(first..end).unwrap_or_default().trim().to_string();
            pairs.push((n + 1, quote, value * scale, se * scale));
        }
    }
    pairs
}

/// The violations among the "value ± se" quotes of `text`; `place` names the field.
fn check_text(file: &str, place: &str, text: &str, out: &mut Vec<Violation>) {
    for (line, quote, value, se) in text_pairs(text) {
        if below_twice(value, se) {
            let field = if place.is_empty() { format!("line {line}: \"{quote}\"") } else { format!("{place}: \"{quote}\"") };
            out.push(Violation { file: file.into(), field, value, se });
        }
    }
}

// ---- JSON ----------------------------------------------------------------------------------

/// Is this JSON value a bound marker (present, not null, not false)?
fn marks_bound(v: Option<&Value>) -> bool {
    !matches!(v, None | Some(Value::Null) | Some(Value::Bool(false)))
}

/// The violations of one JSON object's own pairs (not of its children).
fn check_object(file: &str, path: &str, o: &Map<String, Value>, out: &mut Vec<Violation>) {
    for (key, se) in o {
        let Some(se) = se.as_f64() else { continue };
        let (name, bound) = if key == "se" {
            if !o.contains_key("value") {
                // Nothing says which of the object's numbers this error belongs to.
                out.push(Violation { file: file.into(), field: format!("{path}.se (no `value` beside it)"), value: f64::NAN, se });
                continue;
            }
            ("value".to_string(), "bound".to_string())
        } else if let Some(name) = key.strip_suffix("_se") {
            (name.to_string(), format!("{name}_bound"))
        } else {
            continue;
        };
        let Some(value) = o.get(&name).and_then(Value::as_f64) else { continue };
        if below_twice(value, se) && !marks_bound(o.get(&bound)) {
            out.push(Violation { file: file.into(), field: format!("{path}.{name}"), value, se });
        }
    }
}

/// Every violation in a JSON document: value/se pairs and the text of every string.
fn check_json(file: &str, path: &str, v: &Value, out: &mut Vec<Violation>) {
    match v {
        Value::Object(o) => {
            check_object(file, path, o, out);
            for (k, child) in o {
                check_json(file, &format!("{path}.{k}"), child, out);
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                check_json(file, &format!("{path}[{i}]"), child, out);
            }
        }
        Value::String(s) => check_text(file, path, s, out),
        _ => {}
    }
}

// ---- CSV -----------------------------------------------------------------------------------

/// Every violation in a CSV table: columns `X` with `X_se`, and the text of every cell.
fn check_csv(file: &str, text: &str, out: &mut Vec<Violation>) {
    let mut reader = csv::ReaderBuilder::new().flexible(true).from_reader(text.as_bytes());
    let header: Vec<String> = match reader.headers() {
        Ok(h) => h.iter().map(String::from).collect(),
        Err(e) => panic!("{file}: unreadable CSV header: {e}"),
    };
    let pairs: Vec<(usize, usize)> = header
        .iter()
        .enumerate()
        .filter_map(|(j, h)| h.strip_suffix("_se").and_then(|name| header.iter().position(|c| c == name)).map(|i| (i, j)))
        .collect();
    for (row, record) in reader.records().enumerate() {
        let record = record.unwrap_or_else(|e| panic!("{file}: unreadable CSV row {}: {e}", row + 2));
        for (i, j) in &pairs {
            let cell = |k: usize| record.get(k).and_then(|c| c.trim().parse::<f64>().ok());
            if let (Some(value), Some(se)) = (cell(*i), cell(*j)) {
                if below_twice(value, se) {
                    out.push(Violation { file: file.into(), field: format!("row {} column {}", row + 2, header[*i]), value, se });
                }
            }
        }
        for (k, c) in record.iter().enumerate() {
            check_text(file, &format!("row {} column {}", row + 2, header.get(k).map_or("?", String::as_str)), c, out);
        }
    }
}

// ---- the walk ------------------------------------------------------------------------------

/// Every findings file under `dir` (summary.json, *.csv, *.md), skipping `cases/` folders.
fn findings_files(dir: &Path, files: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> =
        std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())).map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        if p.is_dir() {
            if name != "cases" {
                findings_files(&p, files);
            }
        } else if name == "summary.json" || name.ends_with(".csv") || name.ends_with(".md") {
            files.push(p);
        }
    }
}

/// The violations of one findings file; `name` is how it is named in messages.
fn check_file(name: &str, text: &str, out: &mut Vec<Violation>) {
    if name.ends_with(".json") {
        let v: Value = serde_json::from_str(text).unwrap_or_else(|e| panic!("{name}: not JSON: {e}"));
        check_json(name, "", &v, out);
    } else if name.ends_with(".csv") {
        check_csv(name, text, out);
    } else {
        check_text(name, "", text, out);
    }
}

/// Every violation in the findings under `root`, files named relative to it.
fn walk(root: &Path) -> (usize, Vec<Violation>) {
    let mut files = Vec::new();
    findings_files(root, &mut files);
    let mut out = Vec::new();
    for f in &files {
        let name = f.strip_prefix(root).unwrap_or(f).display().to_string();
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_file(&name, &text, &mut out);
    }
    (files.len(), out)
}

#[test]
fn no_committed_finding_quotes_a_value_below_twice_its_error() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().join("reports");
    let (files, violations) = walk(&root);
    assert!(files >= 20, "reports/ holds {files} findings files: the walk found too few to check");
    let list: Vec<String> = violations.iter().map(ToString::to_string).collect();
    assert!(list.is_empty(), "{} quoted values below twice their standard error:\n{}", list.len(), list.join("\n"));
}

// ---- the walker can fail -------------------------------------------------------------------

fn violations(name: &str, text: &str) -> Vec<Violation> {
    let mut out = Vec::new();
    check_file(name, text, &mut out);
    out
}

#[test]
fn text_quotes_below_twice_their_error_are_found_and_bounds_pass() {
    let report = "# R\n\
        | PPM | 6.0e-8 ± 1.2e-6 | < 3e-6 |\n\
        FLIP's eta_num is (2.58 ± 0.12)e-5 and PPM's (0.6 ± 1.2)e-7; slope -1.050 ± 0.025.\n\
        A rate 0.015 (se 0.02), a fraction 12% ± 5%, another 0.683 (se 0.004); grid Rm > 1800.\n\
        An order in dt 0.742 ± 0.045. A slope 0.01 ± 0.03.\n";
    let v = violations("x/REPORT.md", report);
    let got: Vec<(f64, f64)> = v.iter().map(|v| (v.value, v.se)).collect();
    assert_eq!(got.len(), 4, "{v:?}");
    assert_eq!(got[0], (6.0e-8, 1.2e-6));
    assert!((got[1].0 - 0.6e-7).abs() < 1e-20 && (got[1].1 - 1.2e-7).abs() < 1e-20, "{got:?}");
    assert_eq!((got[2], got[3]), ((0.015, 0.02), (0.01, 0.03)), "a full stop after the error is not part of it");
    assert!(v[0].field.starts_with("line 2") && v[0].to_string().starts_with("x/REPORT.md: line 2"), "{}", v[0]);
    // Measurements and bounds pass.
    assert!(violations("a.md", "0.2312 ± 6.5e-6, (1.357 ± 0.037)e-4, 1704 ± 142, -1.0 ± 0.4, < 0.04, > 950").is_empty());
}

#[test]
fn json_pairs_below_twice_their_error_are_found_unless_marked_as_bounds() {
    let summary = r#"{"findings": {
        "sweep": [{"value": -4.5e-8, "se": 1.1e-6}, {"value": 2.6e-5, "se": 1.2e-6}],
        "ppm": {"gamma": 6.6e-6, "gamma_se": 1.3e-3, "grid_rm": 3.8e5, "grid_rm_se": 7.4e7, "grid_rm_bound": 1870.0},
        "fit": {"value": 0.0116, "se": 0.0064, "bound": "< 0.03"},
        "lumped": {"gamma": 1.4e-3, "gamma_se": 1.2e-4, "eta_num": 1e-9, "eta_num_se": 1e-8, "eta_num_bound": null},
        "point": {"C": 0.1, "c_b": 0.0094, "se": 0.04}
    }, "claims": [{"flip": "grid Rm 385 ± 12", "ppm": "eta_num 6.0e-8 ± 1.2e-6"}]}"#;
    let v = violations("d/summary.json", summary);
    let mut fields: Vec<&str> = v.iter().map(|v| v.field.as_str()).collect();
    fields.sort_unstable();
    assert_eq!(
        fields,
        [
            ".claims[0].ppm: \"6.0e-8 ± 1.2e-6\"",
            ".findings.lumped.eta_num",
            ".findings.point.se (no `value` beside it)",
            ".findings.ppm.gamma",
            ".findings.sweep[0].value",
        ],
        "{v:?}"
    );
    let gamma = v.iter().find(|v| v.field == ".findings.ppm.gamma").unwrap();
    assert_eq!((gamma.value, gamma.se), (6.6e-6, 1.3e-3));
}

#[test]
fn csv_columns_below_twice_their_error_are_found_unless_written_as_bounds() {
    let table = "method,gamma,gamma_se,c_B,c_B_se,note\n\
        ppm,6.6e-6,1.3e-3,< 0.09,4e-2,\n\
        flip,1.4e-3,1.2e-4,2.5e-1,5.8e-3,c_B 0.0094 ± 0.04\n\
        lag,NaN,NaN,,1e-2,\n";
    let v = violations("d/wave_runs.csv", table);
    let fields: Vec<&str> = v.iter().map(|v| v.field.as_str()).collect();
    assert_eq!(fields, ["row 2 column gamma", "row 3 column note: \"0.0094 ± 0.04\""], "{v:?}");
}

#[test]
fn the_walk_covers_summaries_tables_and_reports_and_skips_run_records() {
    let dir = std::env::temp_dir().join(format!("flipmhd-findings-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("s/cases")).unwrap();
    std::fs::write(dir.join("s/summary.json"), r#"{"a": {"value": 1e-9, "se": 1e-6}}"#).unwrap();
    std::fs::write(dir.join("s/t.csv"), "x,x_se\n1e-9,1e-6\n").unwrap();
    std::fs::write(dir.join("s/REPORT.md"), "rate 1e-9 ± 1e-6\n").unwrap();
    std::fs::write(dir.join("s/fig.png"), "rate 1e-9 ± 1e-6\n").unwrap();
    std::fs::write(dir.join("s/cases/run.json"), r#"{"a": {"value": 1e-9, "se": 1e-6}}"#).unwrap();
    let (files, v) = walk(&dir);
    let names: Vec<&str> = v.iter().map(|v| v.file.as_str()).collect();
    assert_eq!((files, names), (3, vec!["s/REPORT.md", "s/summary.json", "s/t.csv"]));
    std::fs::remove_dir_all(&dir).unwrap();
}
