//! The performance figures: cost per step against cells, throughput beside the bounds, the
//! phases against cells, the 2-thread speed-up, and error against wall time.

use super::analysis::{error_of, Findings, Row, PHASE_ROWS};
use super::plan::{Family, Method};
use super::reference as r;
use crate::study::Figure;
use flipmhd::output::figures::{Axis, Dash, LinePlot, Series};

/// Every figure of the report.
pub fn figures(f: &Findings) -> Vec<Figure> {
    let mut v = vec![cost(f), throughput(f), speedup(f)];
    v.extend([Method::Flip, Method::Ppm].map(|m| phases(f, m)));
    v.extend([Family::FieldLoop, Family::AlfvenOblique].map(|family| accuracy(f, family)));
    v
}

fn color(m: Method) -> usize {
    match m {
        Method::Flip => 0,
        Method::Ppm => 1,
    }
}

fn dash(threads: usize) -> Dash {
    if threads == 1 {
        Dash::Dashed
    } else {
        Dash::Solid
    }
}

/// Series column name and legend of a method on `threads`.
fn names(m: Method, threads: usize) -> (String, String) {
    (format!("{}_{threads}t", m.key()), format!("{}, {threads} thread{}", m.label(), if threads == 1 { "" } else { "s" }))
}

/// The points (x, value, se) with their error bars, and those below twice their error (not a
/// measurement, a busy machine's) as the bound |value| + 2 se in a series of their own, as the
/// other studies draw theirs.
fn with_bounds(col: String, label: String, pts: &[(f64, f64, f64)], style: impl Fn(Series) -> Series) -> Vec<(String, Series)> {
    let (kept, bounded): (Vec<&(f64, f64, f64)>, Vec<_>) = pts.iter().partition(|p| !(p.1.abs() < 2.0 * p.2));
    let mut out = Vec::new();
    if !kept.is_empty() {
        let (xy, se) = (kept.iter().map(|p| (p.0, p.1)).collect(), kept.iter().map(|p| p.2).collect());
        out.push((col.clone(), style(Series::new(label.clone(), xy).errors(se))));
    }
    if !bounded.is_empty() {
        let bounds = bounded.iter().map(|p| (p.0, p.1.abs() + 2.0 * p.2)).collect();
        out.push((format!("{col}_bound"), style(Series::upper_bounds(format!("{label}: upper bound (< 2 se)"), bounds))));
    }
    out
}

fn cost(f: &Findings) -> Figure {
    let mut series = Vec::new();
    for m in [Method::Flip, Method::Ppm] {
        for t in [1, 2] {
            let pts: Vec<_> = f.ladder(Family::Scaling, m, t).iter().map(|r| (r.cells as f64, r.step_s.value, r.step_s.se)).collect();
            let (col, label) = names(m, t);
            series.extend(with_bounds(col, label, &pts, |s| s.dash(dash(t)).color(color(m))));
        }
    }
    // A guide of slope 1 through FLIP's smallest 2-thread point.
    let flip = f.ladder(Family::Scaling, Method::Flip, 2);
    if let (Some(a), Some(b)) = (flip.first(), flip.last()) {
        let k = a.step_s.value / a.cells as f64;
        series.push((
            "linear".into(),
            Series::reference(
                "time proportional to cells (exponent 1)",
                vec![(a.cells as f64, k * a.cells as f64), (b.cells as f64, k * b.cells as f64)],
            ),
        ));
    }
    let plot = LinePlot::new(
        "Whole step: wall time per step against cells (uniform flow, oblique field; bars: one standard error within a run)",
        Axis::log("cells"),
        Axis::log("wall time per step (s)"),
    );
    Figure::line("cost_per_step", plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

fn throughput(f: &Findings) -> Figure {
    let mut series = Vec::new();
    for m in [Method::Flip, Method::Ppm] {
        for t in [1, 2] {
            let pts: Vec<(f64, f64)> = f.ladder(Family::Scaling, m, t).iter().map(|r| (r.cells as f64, r.throughput_per_thread)).collect();
            let (col, label) = names(m, t);
            let what = if m == Method::Flip { "particle-steps/s" } else { "cell-steps/s" };
            series.push((col, Series::new(format!("{label}: {what} per thread"), pts).dash(dash(t)).color(color(m))));
        }
    }
    let cells: Vec<f64> = f.rows.iter().filter(|r| r.family == Family::Scaling).map(|r| r.cells as f64).collect();
    let (lo, hi) = (cells.iter().copied().fold(f64::INFINITY, f64::min), cells.iter().copied().fold(0.0, f64::max));
    if lo < hi {
        let level = |label: &str, y: f64, col: usize, d: Dash| Series::reference(label, vec![(lo, y), (hi, y)]).color(col).dash(d);
        series.extend([
            (
                "bandwidth_bound".to_string(),
                level("FLIP bandwidth bound, 50 M particle-steps/s a core (the issue)", r::BANDWIDTH_BOUND_PER_CORE, 7, Dash::Solid),
            ),
            (
                "quadratic_bound_lo".into(),
                level("FLIP bound with the quadratic weights, 20-40 M a core", r::QUADRATIC_BOUND_PER_CORE.0, 7, Dash::Dashed),
            ),
            (
                "quadratic_bound_hi".into(),
                level("FLIP bound with the quadratic weights, upper end", r::QUADRATIC_BOUND_PER_CORE.1, 7, Dash::Dotted),
            ),
            ("athena_plm".into(), level("Athena++ PLM, 2.8 M zone-cycles/s on one core", r::ATHENA_ZONE_CYCLES_PLM, 1, Dash::Dotted)),
            ("athena_ppm".into(), level("Athena++ PPM, 1.25 M zone-cycles/s on one core", r::ATHENA_ZONE_CYCLES_PPM, 1, Dash::LongDash)),
        ]);
    }
    let plot = LinePlot::new(
        "Throughput per thread beside the bandwidth bound and Athena++",
        Axis::log("cells"),
        Axis::log("steps x particles (FLIP) or x cells (PPM) per second per thread (1/s)"),
    );
    Figure::line("throughput", plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

fn speedup(f: &Findings) -> Figure {
    let mut series: Vec<(String, Series)> = Vec::new();
    for m in [Method::Flip, Method::Ppm] {
        let mut pts: Vec<(f64, f64, f64)> = f
            .speedups
            .iter()
            .filter(|s| s.family == Family::Scaling && s.method == m)
            .map(|s| ((s.n * s.n) as f64, s.speedup.value, s.speedup.se))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        series.extend(with_bounds(m.key().to_string(), m.label().to_string(), &pts, |s| s.color(color(m))));
    }
    let xs: Vec<f64> = series.iter().flat_map(|(_, s)| s.data().iter().map(|p| p.0)).collect();
    let (lo, hi) = (xs.iter().copied().fold(f64::INFINITY, f64::min), xs.iter().copied().fold(0.0, f64::max));
    if lo < hi {
        series.push((
            "target".into(),
            Series::reference("target 1.8 (issue 12)", vec![(lo, r::TARGET_SPEEDUP), (hi, r::TARGET_SPEEDUP)]).dash(Dash::Dashed),
        ));
        series.push(("ideal".into(), Series::reference("ideal 2", vec![(lo, 2.0), (hi, 2.0)])));
        // The probes as markers with their errors at both ends of the range, each in its own
        // colour (set apart sideways like the methods): as lines they would lie on the target's.
        // A probe below twice its error (a busy machine) is drawn as its bound, as above.
        for (k, c) in f.ceilings.iter().enumerate() {
            let label = format!("this machine's second thread, {} probe ({} rounds; no cells)", c.family.probe_kind(), c.rounds);
            let (value, se) = (c.speedup.value, c.speedup.se);
            let probe = if value.abs() < 2.0 * se {
                let bound = value.abs() + 2.0 * se;
                Series::upper_bounds(format!("{label}: upper bound (< 2 se)"), vec![(lo, bound), (hi, bound)])
            } else {
                Series::points(label, vec![(lo, value), (hi, value)]).errors(vec![se; 2])
            };
            series.push((c.family.key().into(), probe.color(2 + k)));
        }
    }
    let plot = LinePlot::new(
        "2-thread speed-up of the whole step (bars: one standard error, within a run; the probes': between rounds)",
        Axis::log("cells (methods set apart sideways)").dodged(),
        Axis::linear("time per step on 1 thread / on 2 threads").range(0.0, 2.2),
    );
    Figure::line("speedup", plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// Each phase's share of the step at each mesh: the meshes as categories, the phases side by
/// side within each (on a common time axis several phases run within a few per cent of each
/// other and their lines lay on top of one another).
fn phases(f: &Findings, m: Method) -> Figure {
    let tables: Vec<_> = {
        let mut v: Vec<_> = f.phase_tables.iter().filter(|p| p.method == m && p.threads == 2).collect();
        v.sort_by_key(|p| p.n);
        v
    };
    let series: Vec<(String, Series)> = PHASE_ROWS[..9]
        .iter()
        .enumerate()
        .filter_map(|(k, (key, label))| {
            let pts: Vec<(f64, f64)> = tables
                .iter()
                .enumerate()
                .filter_map(|(slot, t)| {
                    t.phases.iter().find(|p| p.key == *key).filter(|p| p.per_step_s > 0.0).map(|p| (slot as f64, p.share))
                })
                .collect();
            (!pts.is_empty()).then(|| (key.to_string(), Series::new(*label, pts).color(k)))
        })
        .collect();
    let meshes = tables.iter().map(|t| format!("{0} x {0}", t.n));
    let plot = LinePlot::new(
        format!("{}: share of the step's wall time by phase, 2 threads", m.label()),
        Axis::categories("mesh (cells; the phases set side by side)", meshes),
        Axis::log("share of the wall time per step (1)"),
    );
    Figure::line(format!("phases_{}", m.key()), plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

fn accuracy(f: &Findings, family: Family) -> Figure {
    let mut series: Vec<(String, Series)> = [Method::Flip, Method::Ppm]
        .iter()
        .map(|&m| {
            let pts: Vec<(f64, f64)> = f.ladder(family, m, 2).iter().filter_map(|r: &&Row| Some((r.total_wall_s, error_of(r)?))).collect();
            (m.key().to_string(), Series::new(format!("{}, 2 threads", m.label()), pts).color(color(m)))
        })
        .collect();
    let (title, y) = match family {
        Family::FieldLoop => {
            for (k, a) in r::ATHENA_LOOP.iter().enumerate() {
                let label = format!("Athena++ {} {} x {}, one core, t = 2 (the issue)", a.reconstruction, a.nx, a.ny);
                series.push((format!("athena_{k}"), Series::points(label, vec![(a.wall_s, 1.0 - a.kept)]).color(7 + k % 2)));
            }
            ("Field loop to t = 1.9: magnetic energy lost against wall time", "1 - E_mag(1.9) / analytic loop energy")
        }
        _ => ("Oblique Alfven wave, one period: error against wall time", "error norm after one period (wave_error_rms)"),
    };
    let plot = LinePlot::new(title, Axis::log("wall time, start and steps (s)"), Axis::log(y));
    Figure::line(format!("accuracy_{}", family.key()), plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}
