//! The diffusion figures: grid Rm against C per mesh, c_B against C, eta_num against U, the
//! resistive ladder, the RT doubling grid Rm and the RT growth rates against C. Fitted values
//! carry error bars of one standard error. A value below twice its standard error is not drawn
//! as a point: its two-sigma bound is, as an arrow of its own legend entry (up for a lower
//! bound, down for an upper one; an open head for the second series of bounds in a colour);
//! runs that stopped are marked in the strip above the plot.

use super::analysis::Findings;
use super::plan::{Method, ATWOOD, K, LADDER_U, METHODS, PAPER_ROW4, ROW3, ROW4};
use crate::study::{Figure, Measured};
use flipmhd::output::figures::{Axis, Dash, LinePlot, Marker, Series};
use flipmhd::scene::generators::rt_growth_rate;

/// The C range of the C-sweep figures.
const C_RANGE: (f64, f64) = (0.08, 1.2);

/// Series with their CSV column names.
type Columns = Vec<(String, Series)>;

fn figure(stem: impl Into<String>, plot: LinePlot, series: Columns) -> Figure {
    Figure::line(stem, plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// Every figure of the diffusion report.
pub fn figures(f: &Findings) -> Vec<Figure> {
    let mut v: Vec<Figure> = f.wave.grid_rm.iter().map(|g| grid_rm(f, g.n)).collect();
    v.extend([double_interpolation(f), eta_num_vs_flow(f), resistive_ladder(f), rt_grid_rm(f), rt_growth(f)]);
    v
}

/// Grid Rm = U dx / eta_num against C on one mesh, with Eq. 29 and Eq. 29 with the measured c_B.
fn grid_rm(f: &Findings, n: usize) -> Figure {
    let g = f.wave.grid_rm.iter().find(|g| g.n == n).expect("mesh");
    let mut series = Columns::new();
    for m in METHODS {
        for (ui, &u) in f.plan.flows.iter().enumerate() {
            let mine = || g.points.iter().filter(|p| p.method == m && p.u == u);
            let sig = |p: &&super::analysis::GridRmPoint| p.gamma > 2.0 * p.gamma_se;
            let pts: Vec<(f64, f64)> = mine().map(|p| (p.c, if sig(&p) { p.grid_rm } else { f64::NAN })).collect();
            // The grid Rm's relative error is the damping's.
            let errors = mine().map(|p| if sig(&p) { (p.grid_rm * p.gamma_se / p.gamma).abs() } else { f64::NAN }).collect();
            let bounds: Vec<(f64, f64)> =
                mine().filter(|p| p.gamma <= 2.0 * p.gamma_se).map(|p| (p.c, p.grid_rm_two_sigma_bound)).collect();
            // Series and exact lie on the lumped curve: markers only, so the lumped line shows.
            let style = match (m, ui) {
                (Method::Series | Method::Exact, _) => Dash::None,
                (_, 0) => Dash::Solid,
                _ => Dash::Dashed,
            };
            let label = match m {
                Method::Series => format!("FLIP series, 2 terms, U = {u}"),
                _ => format!("{} U = {u}", m.name()),
            };
            if !bounds.is_empty() {
                let marker = if ui == 0 { Marker::LowerBound } else { Marker::OpenLowerBound };
                series.push((
                    format!("{}_u{u}_lower_bound", m.key()),
                    Series::lower_bounds(format!("{label}: lower bound (damping < 2 se)"), bounds).marker(marker).color(m.color()),
                ));
            }
            series.push((format!("{}_u{u}", m.key()), Series::new(label, pts).errors(errors).dash(style).color(m.color())));
        }
    }
    let (lo, hi) = C_RANGE;
    series.push(("eq29".into(), Series::reference("Eq. 29: 16 C", vec![(lo, 16.0 * lo), (hi, 16.0 * hi)])));
    let cb = g.c_b_first_flow;
    series.push((
        "eq29_measured_c_b".into(),
        Series::reference(format!("Eq. 29 with measured c_B = {cb:.3}: C / c_B"), vec![(lo, lo / cb), (hi, hi / cb)])
            .dash(Dash::Dashed)
            .color(4),
    ));
    let plot = LinePlot::new(
        format!("Alfven wave, {n} cells/wavelength: grid Rm = U dx / eta_num"),
        Axis::log("C = U dt / dx (dimensionless)").range(lo, hi),
        Axis::log("grid Rm = U dx / eta_num (dimensionless)"),
    );
    figure(format!("grid_rm_vs_c_n{n}"), plot, series)
}

/// c_B against C for the lumped and the series inverse.
fn double_interpolation(f: &Findings) -> Figure {
    let mut series = Columns::new();
    for (k, c) in f.wave.double_interpolation.curves.iter().enumerate() {
        let style = if c.method == Method::Lumped { Dash::Solid } else { Dash::Dashed };
        let name = format!("{} n{} U{}", if c.method == Method::Lumped { "FLIP lumped" } else { "FLIP series" }, c.n, c.u);
        let m = Measured::new(c.points.iter().map(|p| (p.c, p.c_b, p.se)));
        let column = format!("{}_n{}_u{}", c.method.key(), c.n, c.u);
        if !m.upper_bounds.is_empty() {
            let bounds = Series::upper_bounds(format!("{name}: upper bound (< 2 se)"), m.upper_bounds.clone()).color(k);
            series.push((format!("{column}_upper_bound"), bounds));
        }
        if m.any_measured() {
            series.push((column, Series::new(name, m.points).errors(m.errors).dash(style).color(k)));
        }
    }
    series.push(("paper".into(), Series::reference("paper, Eq. 28: 1/16", vec![(C_RANGE.0, 1.0 / 16.0), (C_RANGE.1, 1.0 / 16.0)])));
    let plot = LinePlot::new(
        "Smoothing of each step's change of M: 1 - W_B = c_B (k dx)^2",
        Axis::log("C = U dt / dx (dimensionless)").range(C_RANGE.0, C_RANGE.1),
        Axis::log("c_B = (1 - (c_inverse / c_exact)^2) / (k dx)^2 (dimensionless)"),
    );
    figure("double_interpolation", plot, series)
}

/// eta_num against U at the fixed step dt = dx / 8.
fn eta_num_vs_flow(f: &Findings) -> Figure {
    let mut series = Columns::new();
    for sw in &f.wave.sweep {
        let style = if sw.n == f.plan.meshes[0] { Dash::Dashed } else { Dash::Solid };
        // Upper bounds: a filled arrowhead on the coarsest mesh, an open one on the others.
        let bound_marker = if sw.n == f.plan.meshes[0] { Marker::UpperBound } else { Marker::OpenUpperBound };
        let label = format!("{} {} cells", sw.method.name(), sw.n);
        let m = Measured::new(sw.runs.iter().map(|r| (r.wave.u, r.eta_num, r.eta_num_se)));
        if !m.upper_bounds.is_empty() {
            series.push((
                format!("{}_n{}_upper_bound", sw.method.key(), sw.n),
                Series::upper_bounds(format!("{label}: upper bound (< 2 se)"), m.upper_bounds)
                    .marker(bound_marker)
                    .color(sw.method.color()),
            ));
        }
        let data = Series::new(label, m.points).errors(m.errors).dash(style).color(sw.method.color());
        series.push((format!("{}_n{}", sw.method.key(), sw.n), data));
    }
    let plot = LinePlot::new(
        "Alfven wave at fixed dt = dx/8: eta_num = 2 gamma / k^2 against U",
        Axis::linear("U (units of the Alfven speed A = 1; C = U / 8)"),
        Axis::log("eta_num (code units)"),
    );
    figure("eta_num_vs_flow", plot, series)
}

/// The finest ladder mesh: total damping against the physical Rm, and the eta = 0 damping as
/// a level (where it meets the theory line is Rm*).
fn resistive_ladder(f: &Findings) -> Figure {
    let n = *f.plan.ladder_meshes.last().expect("ladder meshes");
    let mut series = Columns::new();
    for l in f.wave.ladder.iter().filter(|l| l.n == n) {
        // The total damping of each rung (gamma_added + gamma(0) = gamma), with its fit's error.
        let total = Measured::new(l.rungs.iter().map(|r| (LADDER_U / r.eta, r.gamma, r.gamma_se)));
        let first = l.c_index == 0;
        let column = format!("{}_c{:.2}", l.method.key(), l.c);
        let label = format!("{} C = {:.2}", l.method.name(), l.c);
        if !total.upper_bounds.is_empty() {
            let head = if first { Marker::UpperBound } else { Marker::OpenUpperBound };
            let bounds = Series::upper_bounds(format!("{label}: upper bound (< 2 se)"), total.upper_bounds.clone());
            series.push((format!("{column}_upper_bound"), bounds.marker(head).color(l.method.color())));
        }
        series.push((
            column.clone(),
            Series::new(label, total.points)
                .errors(total.errors)
                .dash(if first { Dash::Solid } else { Dash::None })
                .color(l.method.color()),
        ));
        // The eta = 0 level, or its upper bound where the damping is below twice its error.
        let significant = l.rm_equivalent_bound.is_none();
        let level = if significant { l.gamma_eta0 } else { l.gamma_eta0.abs() + 2.0 * l.gamma_eta0_se };
        let what = if significant { "eta = 0".to_string() } else { "eta = 0: upper bound (< 2 se)".to_string() };
        series.push((
            format!("{column}_eta0"),
            Series::reference(format!("{} C = {:.2}, {what}", l.method.name(), l.c), vec![(10.0, level), (1e8, level)])
                .dash(if first && significant { Dash::Solid } else { Dash::Dashed })
                .color(l.method.color()),
        ));
    }
    let theory_at = |rm: f64| 0.5 * (LADDER_U / rm) * K * K;
    series.push(("theory".into(), Series::reference("theory eta k^2 / 2", vec![(10.0, theory_at(10.0)), (1e8, theory_at(1e8))])));
    let kdx = K / n as f64;
    let discrete = ((kdx / 2.0).sin() / (kdx / 2.0)).powi(2);
    series.push((
        "discrete_theory".into(),
        Series::reference(
            format!("discrete theory eta k'^2 / 2 (k'^2 / k^2 = {discrete:.4})"),
            vec![(10.0, discrete * theory_at(10.0)), (1e8, discrete * theory_at(1e8))],
        )
        .dash(Dash::Dashed),
    ));
    let plot = LinePlot::new(
        format!("Resistive ladder, U = {LADDER_U}, {n} cells: damping against Rm"),
        Axis::log("physical Rm = U lambda / eta (dimensionless; levels: the eta = 0 runs)").range(10.0, 1e8),
        Axis::log("damping rate gamma (1 / code time unit)"),
    );
    figure("resistive_ladder", plot, series)
}

/// RT row 3: the doubling grid Rm of each method and the exact-inverse equivalent against C.
fn rt_grid_rm(f: &Findings) -> Figure {
    let mut series = Columns::new();
    for (mi, nx) in f.plan.rt_meshes().into_iter().enumerate() {
        let rows: Vec<_> = f.rt.grid_rm.iter().filter(|r| r.nx == nx).collect();
        let style = if mi == 0 { Dash::Solid } else { Dash::Dashed };
        let mesh = format!("{nx} x {}", nx / 2);
        let pts = |v: &dyn Fn(&super::analysis::RtRm) -> f64| -> Vec<(f64, f64)> {
            rows.iter().map(|r| (r.c, v(r))).filter(|p| p.1.is_finite()).collect()
        };
        let double: Vec<(f64, f64)> = rows.iter().map(|r| (r.c, r.grid_rm_double)).collect();
        series.push((
            format!("lumped_double_n{nx}"),
            Series::new(format!("FLIP lumped: eta doubling the rate, {mesh}"), double).dash(style).color(0),
        ));
        let equiv = pts(&|r| r.grid_rm_equivalent_exact);
        if !equiv.is_empty() {
            series.push((
                format!("lumped_exact_equivalent_n{nx}"),
                Series::new(format!("FLIP lumped: exact-inverse equivalent eta, {mesh}"), equiv).dash(style).color(2),
            ));
        }
        let ppm = pts(&|r| r.ppm_grid_rm_double);
        if !ppm.is_empty() {
            series
                .push((format!("ppm_double_n{nx}"), Series::new(format!("PPM: eta doubling its rate, {mesh}"), ppm).dash(style).color(1)));
        }
        let exact = pts(&|r| r.exact_grid_rm_double);
        if !exact.is_empty() {
            let any_bound = rows.iter().any(|r| r.exact_grid_rm_double.is_finite() && r.exact_grid_rm_double_is_lower_bound);
            let bound = if any_bound { " (lower bound)" } else { "" };
            series.push((
                format!("exact_double_n{nx}"),
                Series::new(format!("FLIP exact: eta doubling its rate{bound}, {mesh}"), exact).dash(style).color(3),
            ));
        }
    }
    series.push(("eq29".into(), Series::reference("Eq. 29: 16 C", vec![(0.08, 1.28), (1.2, 19.2)])));
    series.push((
        "paper".into(),
        Series::reference("paper (Sec. IV.B): grid Rm 17", vec![(0.08, 17.0), (1.2, 17.0)]).dash(Dash::Dashed).color(5),
    ));
    let plot = LinePlot::new(
        "RT (kA)^2/kg = 0.60: grid Rm = A dy / eta",
        Axis::log("C = A dt / dy (A^2 = B^2 / rho_mean; dimensionless)").range(C_RANGE.0, C_RANGE.1),
        Axis::log("grid Rm = A dy / eta (dimensionless)"),
    );
    figure("rt_grid_rm_vs_c", plot, series)
}

/// The (C, growth rate) points of one method and field row at 30 x 15, eta = 0.
pub fn growth_points(f: &Findings, m: Method, field: f64) -> Vec<(f64, f64, &super::analysis::RtRun)> {
    let mut runs: Vec<&super::analysis::RtRun> =
        f.rt.runs.iter().filter(|r| r.rt.method == m && r.rt.field == field && r.rt.nx == 30 && r.rt.eta == 0.0).collect();
    runs.sort_by(|a, b| a.rt.c.total_cmp(&b.rt.c));
    runs.dedup_by(|a, b| a.rt.c == b.rt.c);
    runs.into_iter().map(|r| (r.c_actual, r.gamma, r)).collect()
}

/// RT 30 x 15: growth rate of rows 3 and 4 against C.
fn rt_growth(f: &Findings) -> Figure {
    let mut series = Columns::new();
    for (field, style) in [(ROW3, Dash::Solid), (ROW4, Dash::Dashed)] {
        for m in METHODS {
            let all = growth_points(f, m, field);
            let fits = Measured::new(all.iter().filter(|p| p.1 < ATWOOD.sqrt()).map(|p| (p.0, p.1, p.2.gamma_se)));
            let unstable: Vec<f64> = all.iter().filter(|p| p.2.unstable()).map(|p| p.2.rt.c).collect();
            if !unstable.is_empty() {
                series.push((
                    format!("{}_f{field}_unstable", m.key()),
                    Series::stopped(format!("{} (kA)^2/kg = {field}: stopped or grid-scale growth", m.name()), unstable).color(m.color()),
                ));
            }
            let label = format!("{} (kA)^2/kg = {field}", m.name());
            if !fits.upper_bounds.is_empty() {
                let marker = if field == ROW3 { Marker::UpperBound } else { Marker::OpenUpperBound };
                let bounds = Series::upper_bounds(format!("{label}: upper bound (< 2 se)"), fits.upper_bounds.clone());
                series.push((format!("{}_f{field}_upper_bound", m.key()), bounds.marker(marker).color(m.color())));
            }
            if fits.any_measured() {
                series.push((
                    format!("{}_f{field}", m.key()),
                    Series::new(label, fits.points).errors(fits.errors).dash(style).color(m.color()),
                ));
            }
        }
    }
    let theory = rt_growth_rate(ATWOOD, ROW3, Some(15));
    series.push(("theory".into(), Series::reference("theory (k'), 0.60: 0.093", vec![(0.08, theory), (1.2, theory)])));
    series.push((
        "paper".into(),
        Series::reference("paper's FLIP, 0.62: 0.072", vec![(0.08, PAPER_ROW4), (1.2, PAPER_ROW4)]).dash(Dash::Dashed).color(5),
    ));
    let plot = LinePlot::new(
        "RT 30 x 15: growth rate of rows 3 (solid) and 4 (dashed)",
        Axis::log("C = A dt / dy (dimensionless)").range(C_RANGE.0, C_RANGE.1),
        Axis::linear("growth rate gamma / sqrt(kg) (dimensionless)").range(0.0, 0.5),
    );
    figure("rt_growth_vs_c", plot, series)
}
