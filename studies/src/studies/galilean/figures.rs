//! The galilean figures: both eddy sweeps against U, the loop against its speed, and error
//! against run time.

use super::analysis::{EddyFinding, Findings, LoopFinding, Sweep};
use super::plan::Method;
use crate::study::Figure;
use flipmhd::output::figures::{Axis, Dash, LinePlot, Marker, Series};

/// Every figure of the report.
pub fn figures(f: &Findings) -> Vec<Figure> {
    vec![
        eddy_sweep(f, "eddy_sweep", &format!("Eddy {0} x {0}, t = {1}, one dt: errors against U", f.n, f.t_end), &f.fixed),
        eddy_sweep(
            f,
            "eddy_sweep_courant",
            &format!("Eddy {0} x {0}, t = {1}, Courant 0.5 per run: errors against U", f.n, f.t_end),
            &f.own,
        ),
        ladder_ppc(f),
        ladder_history(f),
        ladder_mesh(f),
        loop_sweep(f),
        cost(f),
    ]
}

/// Which runs a measure is drawn for: a difference against a run vanishes at that run.
#[derive(Clone, Copy)]
enum Drawn {
    All,
    Moving,
    NotLargest,
}

/// A plotted eddy measure: label, colour, value, which runs are drawn.
type Measure = (&'static str, &'static str, usize, fn(&EddyFinding) -> f64, Drawn);

const MEASURES: [Measure; 5] = [
    ("frame difference B vs U = 0", "fd_b", 0, |r| r.row.fd_end[1], Drawn::Moving),
    ("frame difference vorticity vs U = 0", "fd_vorticity", 2, |r| r.row.fd_end[0], Drawn::Moving),
    ("frame difference B vs largest U", "fd_b_top", 5, |r| r.row.fd_top[1], Drawn::NotLargest),
    ("symmetry error vorticity", "symmetry", 3, |r| r.row.sym_end[0], Drawn::All),
    ("|peak heating - U=0| / U=0", "peak", 4, |r| r.peak_rel.abs(), Drawn::Moving),
];

fn eddy_sweep(f: &Findings, stem: &str, title: &str, sweep: &Sweep) -> Figure {
    let u_top = f.frames.last().copied().unwrap_or(f64::NAN);
    let mut series = Vec::new();
    for (k, m) in Method::ALL.into_iter().enumerate() {
        for (label, column, color, g, drawn) in MEASURES {
            let pts: Vec<(f64, f64)> = sweep
                .of(m)
                .iter()
                .filter(|r| match drawn {
                    Drawn::Moving => r.row.u > 0.0,
                    Drawn::NotLargest => r.row.u != u_top,
                    Drawn::All => true,
                })
                .map(|r| (r.ratio, g(r)))
                .collect();
            let dash = if k == 0 { Dash::Solid } else { Dash::Dashed };
            series.push((format!("{}_{column}", m.name()), Series::new(format!("{}: {label}", m.title()), pts).dash(dash).color(color)));
        }
    }
    let x_hi = f.frames.last().map_or(4.0, |u| (u / f.omega_r).round()) * 1.05 + 0.05;
    let axes = LinePlot::new(
        title,
        Axis::linear("U / (omega R) (dimensionless)").range(-0.05, x_hi),
        Axis::linear(format!("relative difference at t = {} (dimensionless)", f.t_end)),
    );
    Figure::line(stem, axes, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// The loop's energy against the analytic one at the non-commensurate t_m (with the band over
/// the last crossing) and at the commensurate t_end, against the speed.
fn loop_sweep(f: &Findings) -> Figure {
    let mut series = Vec::new();
    for (k, m) in Method::ALL.into_iter().enumerate() {
        let rows = f.loops(m);
        let pts = |g: fn(&LoopFinding) -> f64| rows.iter().map(|r| (r.ratio, g(r))).collect::<Vec<_>>();
        let (name, title) = (m.name(), m.title());
        series.push((
            format!("{name}_measure"),
            Series::new(format!("{title}: at t_m = {} (not commensurate)", f.loop_t_measure), pts(|r| r.measure)).color(k),
        ));
        series.push((
            format!("{name}_min"),
            Series::new(format!("{title}: min over the last crossing"), pts(|r| r.window.min)).dash(Dash::None).color(k + 2),
        ));
        series.push((
            format!("{name}_max"),
            Series::new(format!("{title}: max over the last crossing"), pts(|r| r.window.max)).dash(Dash::None).color(k + 4),
        ));
        series.push((
            format!("{name}_end"),
            Series::new(format!("{title}: at t_end = {} (commensurate)", f.loop_t), pts(|r| r.end)).dash(Dash::Dashed).color(k + 6),
        ));
    }
    let lx_hi = f.loop_speeds.last().copied().unwrap_or(3.0) * 1.05 + 0.05;
    let axes = LinePlot::new(
        format!("Field loop {} x {}: magnetic energy against the advection speed", f.loop_mesh[0], f.loop_mesh[1]),
        Axis::linear("speed / default speed (sqrt 5 code units)").range(-0.05, lx_hi),
        Axis::linear("E_mag / analytic loop energy amplitude^2 pi R^2 / 2 (dimensionless)"),
    );
    Figure::line("field_loop_sweep", axes, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// Vertical bars from min to max at each x (a series broken by NaN between the bars).
fn bars(points: impl Iterator<Item = (f64, f64, f64)>) -> Vec<(f64, f64)> {
    points.flat_map(|(x, lo, hi)| [(x, lo), (x, hi), (f64::NAN, f64::NAN)]).collect()
}

/// FLIP's frame difference of B against particles per cell at t_end with its band over the
/// last quarter, PPM's on the same mesh beside it, and a -1/2 power through FLIP's first rung
/// (the twins are in the history figure).
fn ladder_ppc(f: &Findings) -> Figure {
    let l = &f.ladders;
    let flip: Vec<(f64, f64)> = l.ppc.iter().map(|r| (r.ppc as f64, r.fd[1])).collect();
    let (lo, hi) = (flip.first().map_or(1.0, |p| p.0), flip.last().map_or(100.0, |p| p.0));
    let mut series = vec![
        ("flip".to_string(), Series::new(format!("FLIP: frame difference B at t = {}", l.t_end), flip.clone()).color(0)),
        (
            "flip_late_mean".to_string(),
            Series::new("FLIP: mean over the last quarter", l.ppc.iter().map(|r| (r.ppc as f64, r.late_b.mean)).collect())
                .dash(Dash::Dotted)
                .color(0),
        ),
        (
            "flip_late_band".to_string(),
            Series::new("FLIP: min to max over the last quarter", bars(l.ppc.iter().map(|r| (r.ppc as f64, r.late_b.min, r.late_b.max))))
                .marker(Marker::None)
                .color(7),
        ),
    ];
    if let Some(p) = &l.ppm_same_mesh {
        series.push(("ppm".into(), Series::new("PPM on the same mesh", vec![(lo, p.fd[1]), (hi, p.fd[1])]).dash(Dash::Dashed).color(1)));
    }
    if let Some(&(x0, y0)) = flip.first() {
        series.push(("noise".into(), Series::reference("ppc^(-1/2) (particle noise)", vec![(x0, y0), (hi, y0 * (hi / x0).powf(-0.5))])));
    }
    let axes = LinePlot::new(
        format!("Eddy {0} x {0}, U near omega R, t = {1}: frame difference against particles per cell", f.n, l.t_end),
        Axis::log("particles per cell (count)").range(lo * 0.8, hi * 1.25),
        Axis::log("frame difference of B (relative L2, dimensionless)"),
    );
    Figure::line("frame_difference_ppc", axes, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// The history of the frame difference of B: FLIP at each ppc, PPM on the same mesh, and the
/// twins (two stationary runs, one perturbed: the eddy's own amplification of a difference).
fn ladder_history(f: &Findings) -> Figure {
    let l = &f.ladders;
    let hist = |h: &[[f64; 4]]| h.iter().map(|p| (p[0], p[2])).collect::<Vec<_>>();
    let mut series: Vec<(String, Series)> = l
        .ppc
        .iter()
        .enumerate()
        .map(|(k, r)| (format!("flip_ppc{}", r.ppc), Series::new(format!("FLIP {} ppc", r.ppc), hist(&r.fd_history)).color(k)))
        .collect();
    if let Some(h) = &l.half_step {
        series.push(("flip_half_step".into(), Series::new("FLIP 9 ppc, half the step", hist(&h.fd_history)).dash(Dash::Dotted).color(9)));
    }
    if let Some(p) = &l.ppm_same_mesh {
        series.push(("ppm".into(), Series::new("PPM", hist(&p.fd_history)).dash(Dash::Dashed).color(7)));
    }
    for (k, t) in l.twins.iter().enumerate() {
        let label = format!("{} twin, {} {:.0e} (no frame motion)", t.method.title(), t.kind, t.size);
        series.push((
            format!("twin_{}_{}", t.method.name(), t.kind),
            Series::new(label, hist(&t.fd_history)).dash(Dash::LongDash).color(5 + k),
        ));
    }
    let axes = LinePlot::new(
        format!("Eddy {0} x {0}, U near omega R: frame difference of B against time (twins: difference of two stationary runs)", f.n),
        Axis::linear("t (code units)").range(0.0, l.t_end),
        Axis::log("difference of B (relative L2, dimensionless)"),
    );
    Figure::line("frame_difference_history", axes, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// Both methods' frame difference of B against the mesh.
fn ladder_mesh(f: &Findings) -> Figure {
    let l = &f.ladders;
    let pts = |v: &[super::analysis::Rung]| v.iter().map(|r| (r.n as f64, r.fd[1])).collect::<Vec<_>>();
    let ns: Vec<f64> = l.mesh_flip.iter().chain(&l.mesh_ppm).map(|r| r.n as f64).collect();
    let (lo, hi) = (ns.iter().copied().fold(f64::INFINITY, f64::min), ns.iter().copied().fold(0.0, f64::max));
    // Each method's bars a little to its side of the mesh, so that overlapping bands stay visible.
    let band = |v: &[super::analysis::Rung], side: f64| bars(v.iter().map(|r| (r.n as f64 * side, r.late_b.min, r.late_b.max)));
    let series = vec![
        ("flip", Series::new("FLIP (9 particles per cell)", pts(&l.mesh_flip)).color(0)),
        ("ppm", Series::new("PPM", pts(&l.mesh_ppm)).dash(Dash::Dashed).color(1)),
        ("flip_late_band", Series::new("FLIP: min to max over the last quarter", band(&l.mesh_flip, 0.98)).marker(Marker::None).color(9)),
        ("ppm_late_band", Series::new("PPM: min to max over the last quarter", band(&l.mesh_ppm, 1.02)).marker(Marker::None).color(7)),
    ];
    let axes = LinePlot::new(
        format!("Eddy, U near omega R, t = {}: frame difference against the mesh", l.t_end),
        Axis::log("cells per side (mesh n x n)").range(lo * 0.8, hi * 1.25),
        Axis::log("frame difference of B (relative L2, dimensionless)"),
    );
    Figure::line("frame_difference_mesh", axes, series)
}

/// Error against the wall time of each run (a measurement of this machine).
fn cost(f: &Findings) -> Figure {
    let mut series = Vec::new();
    for (k, m) in Method::ALL.into_iter().enumerate() {
        let wall = &f.fixed.wall_s[k];
        let e: Vec<(f64, f64)> = f.fixed.of(m).iter().zip(wall).skip(1).map(|(r, &w)| (w, r.row.fd_end[1])).collect();
        let l: Vec<(f64, f64)> = f.loops(m).iter().skip(1).map(|r| (r.wall_s, r.az_l1)).collect();
        series.push((format!("{}_eddy", m.name()), Series::points(format!("{}: eddy frame difference B (U > 0)", m.title()), e).color(k)));
        series.push((
            format!("{}_loop", m.name()),
            Series::points(format!("{}: field loop A_z L1 error (speed > 0)", m.title()), l).color(k + 2),
        ));
    }
    let axes = LinePlot::new(
        "Error against run time (each point one run of the sweeps)",
        Axis::log("wall time of the run (s)"),
        Axis::log("relative error (dimensionless)"),
    );
    Figure::line("error_vs_wall_time", axes, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}
