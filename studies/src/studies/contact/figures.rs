//! The contact's figures: Figs. 1-4 of the paper in SPEC 4's headline reading of Delta_B,
//! the other readings, and the profiles against the exact solution.

use super::analysis::{Curves, Findings};
use super::plan::{Method, DX, T_END, U0};
use crate::study::Figure;
use flipmhd::output::figures::{Axis, Dash, LinePlot, Marker, Series};

/// Samples (x, y) of one drawn curve.
type Curve = Vec<(f64, f64)>;

/// A variant of the one-crossing-means figures: CSV column, legend text, FLIP, PPM.
type Variant<'a> = (&'a str, &'a str, &'a Curve, &'a Curve);

const Y_LABEL_BZ: &str = "B_z at x = Lx/3 (code units; b0 = 0.25)";
const X_LABEL_Y: &str = "y (code units; dx = 1)";
const T_LABEL: &str = "t (code units; one cell crossing dx/u = 0.125)";
const DB_LABEL: &str = "Delta_B, headline: sum (|B| - b0)^2 dV / b0^2 (dx^2)";

/// Every figure of the contact report.
pub fn figures(f: &Findings) -> Vec<Figure> {
    let (flip, ppm) = (f.curves(Method::Flip), f.curves(Method::Ppm));
    vec![
        profiles_initial(flip, ppm),
        profiles_two_transits(flip, ppm),
        delta_b(
            "fig03_delta_b_ideal",
            "Fig. 3: Delta_B(t), ideal (u = 8, 10 x 50)",
            [(&flip.ideal, &flip.ideal_means), (&ppm.ideal, &ppm.ideal_means)],
        ),
        zoom(flip, ppm),
        delta_b(
            "fig04_delta_b_resistive",
            "Fig. 4: Delta_B(t), resistive (eta = 8/30, grid Rm = 30)",
            [(&flip.resistive, &flip.resistive_means), (&ppm.resistive, &ppm.resistive_means)],
        ),
        means(
            "delta_b_ideal_resistive",
            "Delta_B, mean over each cell crossing: ideal and resistive",
            DB_LABEL,
            [
                ("ideal", "ideal", &flip.ideal_means, &ppm.ideal_means),
                ("resistive", "eta = 8/30", &flip.resistive_means, &ppm.resistive_means),
            ],
        ),
        means(
            "delta_b_velocity",
            "Delta_B, mean over each cell crossing: u = 8 and u = 16",
            DB_LABEL,
            [("u8", "u = 8", &flip.ideal_means, &ppm.ideal_means), ("u16", "u = 16", &flip.fast_means, &ppm.fast_means)],
        ),
        means(
            "delta_b_grid0_mean",
            "Delta_B against the grid field at t = 0, domain-mean denominator",
            "Delta_B, sum (|B| - |B(0)|)^2 dV / mean |B(0)|^2 (dx^2)",
            [
                ("ideal", "ideal", &flip.grid0_mean_means[0], &ppm.grid0_mean_means[0]),
                ("resistive", "eta = 8/30", &flip.grid0_mean_means[1], &ppm.grid0_mean_means[1]),
            ],
        ),
        means(
            "delta_b_grid0_local",
            "Delta_B against the grid field at t = 0, local denominator",
            "Delta_B, sum (|B| - |B(0)|)^2 / |B(0)|^2 dV (dx^2)",
            [
                ("ideal", "ideal", &flip.grid0_local_means[0], &ppm.grid0_local_means[0]),
                ("resistive", "eta = 8/30", &flip.grid0_local_means[1], &ppm.grid0_local_means[1]),
            ],
        ),
        resistive_profile(f),
        profile_errors(flip, ppm),
    ]
}

/// A B_z profile across the contact.
fn profile_axes(title: &str) -> LinePlot {
    LinePlot::new(title, Axis::linear(X_LABEL_Y).range(0.0, 50.0), Axis::linear(Y_LABEL_BZ).range(-0.3, 0.3))
}

/// A history up to `t1`.
fn time_axes(title: &str, t1: f64, y_label: &str) -> LinePlot {
    LinePlot::new(title, Axis::linear(T_LABEL).range(0.0, t1), Axis::linear(y_label))
}

/// Fig. 1: the common start of both methods beside the sharp initial condition. The PPM
/// start equals FLIP's, so it is drawn as markers on FLIP's line.
fn profiles_initial(flip: &Curves, ppm: &Curves) -> Figure {
    let exact = vec![(0.0, 0.25), (25.0, 0.25), (25.0, -0.25), (50.0, -0.25)];
    Figure::line(
        "fig01_bz_initial",
        profile_axes("Fig. 1: initial B_z profile (t = 0)"),
        vec![
            ("exact", Series::reference("initial condition (sharp)", exact)),
            ("flip", Series::new("FLIP (particles -> grid, Eq. 9)", flip.profile_start.points()).color(0)),
            ("ppm", Series::points("PPM (markers)", ppm.profile_start.points()).color(1)),
        ],
    )
}

/// Fig. 2: after two transits; FLIP's profile lies on its start, so it is drawn as markers.
fn profiles_two_transits(flip: &Curves, ppm: &Curves) -> Figure {
    Figure::line(
        "fig02_bz_two_transits",
        profile_axes("Fig. 2: B_z after two transits (t = 12.5)"),
        vec![
            ("flip_t0", Series::reference("t = 0 (both methods)", flip.profile_start.points())),
            ("flip", Series::points("FLIP, t = 12.5 (markers)", flip.profile_end.points()).color(0)),
            ("ppm", Series::new("PPM, t = 12.5", ppm.profile_end.points()).dash(Dash::Dashed).color(1)),
        ],
    )
}

/// Headline Delta_B(t) of both methods, every step as a bare line (about a hundred samples a
/// cell crossing: markers would hide the means), with their one-crossing means.
fn delta_b(stem: &str, title: &str, [(fd, fm), (pd, pm)]: [(&Curve, &Curve); 2]) -> Figure {
    Figure::line(
        stem,
        time_axes(title, T_END, DB_LABEL),
        vec![
            ("flip", Series::new("FLIP, every step", fd.clone()).marker(Marker::None).color(0)),
            ("ppm", Series::new("PPM, every step", pd.clone()).marker(Marker::None).color(1)),
            ("flip_block_mean", Series::new("FLIP, mean over each cell crossing", fm.clone()).dash(Dash::Dashed).color(9)),
            ("ppm_block_mean", Series::new("PPM, mean over each cell crossing", pm.clone()).dash(Dash::Dashed).color(3)),
        ],
    )
}

/// Fig. 3 in detail: the first 12 cell crossings, every sample marked.
fn zoom(flip: &Curves, ppm: &Curves) -> Figure {
    let t1 = 12.0 * DX / U0;
    let first = |s: &[(f64, f64)]| s.iter().copied().filter(|p| p.0 <= t1 * (1.0 + 1e-9)).collect::<Vec<_>>();
    Figure::line(
        "fig03b_delta_b_ideal_zoom",
        time_axes("Fig. 3 (detail): first 12 cell crossings", t1, DB_LABEL),
        vec![("flip", Series::new("FLIP", first(&flip.ideal)).color(0)), ("ppm", Series::new("PPM", first(&ppm.ideal)).color(1))],
    )
}

/// One-crossing means of two variants for both methods (solid: first, dashed: second).
fn means(stem: &str, title: &str, y_label: &str, variants: [Variant; 2]) -> Figure {
    let mut series = Vec::new();
    for (k, (column, label, flip, ppm)) in variants.iter().enumerate() {
        let style = if k == 0 { Dash::Solid } else { Dash::Dashed };
        series.push((format!("flip_{column}"), Series::new(format!("FLIP, {label}"), (*flip).clone()).dash(style).color(0)));
        series.push((format!("ppm_{column}"), Series::new(format!("PPM, {label}"), (*ppm).clone()).dash(style).color(1)));
    }
    Figure::line(stem, time_axes(title, T_END, y_label), series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// The resistive profile at T_OFF against the exact advected diffusion of the sharp start.
fn resistive_profile(f: &Findings) -> Figure {
    let (flip, ppm) = (f.curves(Method::Flip), f.curves(Method::Ppm));
    let title = format!("Resistive B_z at t = {} ({} cells moved) against the exact solution", f.t_off, f.cells_moved_at_t_off);
    Figure::line(
        "bz_resistive_exact",
        profile_axes(&title),
        vec![
            ("exact", Series::reference("exact: advected diffusion of the sharp start", f.exact_resistive_curve.clone())),
            ("exact_cells", Series::points("exact cell averages (markers)", f.exact_resistive_cells.clone()).color(7)),
            ("flip", Series::new("FLIP", flip.resistive_off.points()).color(0)),
            ("ppm", Series::new("PPM", ppm.resistive_off.points()).dash(Dash::Dashed).color(1)),
        ],
    )
}

/// rms error of the profile against the exact cell averages over time.
fn profile_errors(flip: &Curves, ppm: &Curves) -> Figure {
    Figure::line(
        "bz_profile_error",
        time_axes("B_z profile error against the exact cell averages", T_END, "rms error of B_z / jump 2 b0 (dimensionless)"),
        vec![
            ("flip_ideal", Series::new("FLIP, ideal", flip.error_ideal.clone()).color(0)),
            ("ppm_ideal", Series::new("PPM, ideal", ppm.error_ideal.clone()).color(1)),
            ("flip_resistive", Series::new("FLIP, eta = 8/30", flip.error_resistive.clone()).dash(Dash::Dashed).color(0)),
            ("ppm_resistive", Series::new("PPM, eta = 8/30", ppm.error_resistive.clone()).dash(Dash::Dashed).color(1)),
        ],
    )
}
