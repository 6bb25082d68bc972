//! The work-precision figures: per error measure, error against wall time and error against
//! resolution, one series per method.

use super::analysis::{Findings, Ladder, MeasureFindings, ProblemFindings};
use super::plan::Method;
use crate::study::format::measured;
use crate::study::Figure;
use flipmhd::output::figures::{Axis, Dash, LinePlot, Marker, Series};

/// Every figure of the report.
pub fn figures(f: &Findings) -> Vec<Figure> {
    f.problems
        .iter()
        .flat_map(|p| p.measures.iter().filter(|m| m.measure.headline()).flat_map(move |m| [work_precision(p, m), convergence(p, m)]))
        .collect()
}

/// A ladder's rungs as series at x = `x(k)`: the measured errors, and the rungs whose error is
/// not at least twice its standard error as their bounds (|error| + 2 se), marked as bounds.
fn ladder_series(l: &Ladder, x: impl Fn(usize) -> f64, label: String, dash: Dash) -> Vec<(String, Series)> {
    let (mut measured, mut bounds) = (Vec::new(), Vec::new());
    for k in 0..l.n.len() {
        if l.is_bound(k) {
            bounds.push((x(k), l.bound(k)));
        } else {
            measured.push((x(k), l.error[k]));
        }
    }
    let mut series = vec![(l.method.key().to_string(), Series::new(label, measured).dash(dash).color(color(l.method)))];
    if !bounds.is_empty() {
        series.push((
            format!("{}_bound", l.method.key()),
            Series::points(format!("{}: upper bound, |error| + 2 se (error below twice its standard error)", l.method.label()), bounds)
                .marker(Marker::InvertedTriangle)
                .color(color(l.method)),
        ));
    }
    series
}

fn color(m: Method) -> usize {
    match m {
        Method::Flip => 0,
        Method::FlipSeries => 2,
        Method::FlipExact => 3,
        Method::Ppm => 1,
    }
}

/// Error against wall time, with the levels the times are read at.
fn work_precision(p: &ProblemFindings, mf: &MeasureFindings) -> Figure {
    let mut series: Vec<(String, Series)> = mf
        .ladders
        .iter()
        .flat_map(|l| {
            let style = if l.n.len() > 1 { Dash::Solid } else { Dash::None };
            ladder_series(l, |k| l.wall_s[k], l.method.label().to_string(), style)
        })
        .collect();
    let walls: Vec<f64> = mf.ladders.iter().flat_map(|l| l.wall_s.iter().copied()).filter(|t| *t > 0.0).collect();
    let (tmin, tmax) = walls.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &t| (a.min(t), b.max(t)));
    for (k, rd) in mf.readings.iter().enumerate() {
        if rd.level.is_finite() {
            let kind = if k == 0 { "common" } else { "loose" };
            series.push((
                format!("{kind}_level"),
                Series::reference(format!("{kind} level {:.0e}", rd.level), vec![(tmin, rd.level), (tmax, rd.level)])
                    .dash(Dash::Dashed)
                    .color(if k == 0 { 7 } else { 5 }),
            ));
        }
    }
    let axes = LinePlot::new(
        format!("{}: error against wall time", p.problem.title()),
        Axis::log("wall time of the run (s)"),
        Axis::log(mf.measure.name()),
    );
    Figure::line(format!("wp_{}", mf.measure.key()), axes, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// Error against resolution, with reference slopes of orders 1 and 2.
fn convergence(p: &ProblemFindings, mf: &MeasureFindings) -> Figure {
    let mut series: Vec<(String, Series)> = mf
        .ladders
        .iter()
        .flat_map(|l| {
            // The series inverse is dashed: its errors often coincide with the exact inverse's.
            let style = match (l.n.len() > 1, l.method == Method::FlipSeries) {
                (false, _) => Dash::None,
                (true, true) => Dash::Dashed,
                (true, false) => Dash::Solid,
            };
            let label = format!("{} (order {})", l.method.label(), measured(l.order_fit, l.order_fit_se));
            ladder_series(l, |k| l.n[k], label, style)
        })
        .collect();
    // Reference slopes from half the smallest error on the coarsest rung.
    let n0 = mf.ladders.iter().flat_map(|l| l.n.iter().copied()).fold(f64::INFINITY, f64::min);
    let e_low = mf
        .ladders
        .iter()
        .flat_map(|l| l.points().into_iter().filter(|q| q.0 == n0).map(|q| q.1))
        .filter(|e| e.is_finite() && *e > 0.0)
        .fold(f64::INFINITY, f64::min);
    let n_max = mf.ladders.iter().flat_map(|l| l.n.iter().copied()).fold(0.0, f64::max);
    if e_low.is_finite() && n_max > n0 {
        let e0 = 0.5 * e_low;
        for (order, style) in [(1.0, Dash::Solid), (2.0, Dash::Dashed)] {
            series.push((
                format!("order_{order:.0}"),
                Series::reference(format!("order {order:.0}"), vec![(n0, e0), (n_max, e0 * (n_max / n0).powf(-order))]).dash(style),
            ));
        }
    }
    let axes = LinePlot::new(
        format!("{}: error against resolution", p.problem.title()),
        Axis::log(p.problem.resolution()),
        Axis::log(mf.measure.name()),
    );
    Figure::line(format!("conv_{}", mf.measure.key()), axes, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}
