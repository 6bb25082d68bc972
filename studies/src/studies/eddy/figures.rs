//! The eddy figures: the paper's maps (Figs. 9-13, 16, 17), heating histories (Figs. 14, 15,
//! 18-19), the frame difference and symmetry error over time, and the resolution ladder.

use super::analysis::{quantity, Findings, Ladder};
use super::maps::{FieldPanel, LinePanel, Maps, ParticlePanel};
use super::plan::{FRAMES, PAPER_PEAK_TIME};
use super::run::RunStats;
use crate::frames::Layout;
use crate::study::Figure;
use flipmhd::output::figures::{self, Axis, ColorScale, Colormap, Dash, LinePlot, MapFigure, MapPanel, Series};

/// Axis labels of the eddy maps (the eddy radius R is 1 code unit).
const X_R: &str = "x / R";
const Y_R: &str = "y / R";

/// Every figure of the report.
pub fn figures(f: &Findings) -> Vec<Figure> {
    let mut v = Vec::new();
    let mesh = format!("{0} x {0}", f.mesh);
    if let Some(m) = &f.maps {
        v.extend(map_figures(m, &mesh));
    }
    v.extend(heating_figures(f, &mesh));
    v.push(frame_difference(f, &mesh));
    v.push(symmetry(f, &mesh));
    v.push(resolution_totals(f));
    v.push(resolution_error(f));
    v
}

fn map_figures(m: &Maps, mesh: &str) -> Vec<Figure> {
    let lines =
        |stem: &str, title: String, p: &[Option<LinePanel>; 2], computed: bool| Figure::map(stem, line_map(&m.layout, &title, p, computed));
    vec![
        lines(
            "fig09_field_lines_half",
            format!("Fig. 9: FLIP field lines (contours of A_z) after half a revolution, {mesh}"),
            &m.flip_field_lines_half,
            false,
        ),
        lines("fig10_field_lines", format!("Fig. 10: FLIP field lines after one revolution, {mesh}"), &m.flip_field_lines, false),
        Figure::map(
            "fig11_particles",
            particle_map(
                &m.layout,
                &format!("Fig. 11: FLIP particles that started inside the eddy, one revolution, {mesh}"),
                &m.flip_particles,
            ),
        ),
        Figure::map(
            "fig12_vorticity",
            vorticity_map(&m.layout, &format!("Fig. 12: FLIP vorticity after one revolution, {mesh}"), &m.flip_vorticity),
        ),
        lines(
            "fig13_streamlines",
            format!("Fig. 13: FLIP streamlines after one revolution (velocity as computed), {mesh}"),
            &m.flip_streamlines,
            true,
        ),
        lines("fig16_ppm_field_lines", format!("Fig. 16: PPM field lines after one revolution, {mesh}"), &m.ppm_field_lines, false),
        Figure::map(
            "fig17_ppm_vorticity",
            vorticity_map(&m.layout, &format!("Fig. 17: PPM vorticity after one revolution, {mesh}"), &m.ppm_vorticity),
        ),
    ]
}

fn panel_title(letter: char, frame: usize, computed: bool, t: f64) -> String {
    match (frame, computed) {
        (0, _) => format!("({letter}) stationary frame, t = {t:.2}"),
        (_, false) => format!("({letter}) moving frame (eddy frame), t = {t:.2}"),
        _ => format!("({letter}) moving frame (as computed), t = {t:.2}"),
    }
}

/// An empty panel for a run that did not reach its time.
fn missing_panel(l: &Layout, letter: char) -> MapPanel {
    MapPanel::stopped(format!("({letter})"), l.extent(), format!("run stopped before t = {:.2}", 0.0))
}

/// The cells of a uniform layout, row-major.
fn quads(l: &Layout) -> Vec<[[f64; 2]; 4]> {
    (0..l.nx * l.ny)
        .map(|c| {
            let (i, j) = (c % l.nx, c / l.nx);
            let (x, y) = (l.lo[0] + i as f64 * l.d[0], l.lo[1] + j as f64 * l.d[1]);
            [[x, y], [x + l.d[0], y], [x + l.d[0], y + l.d[1]], [x, y + l.d[1]]]
        })
        .collect()
}

fn letter(frame: usize) -> char {
    if frame == 0 {
        'a'
    } else {
        'b'
    }
}

/// Field lines (in the eddy's frame) or streamlines (as computed) over the mesh.
fn line_map(l: &Layout, title: &str, p: &[Option<LinePanel>; 2], computed: bool) -> MapFigure {
    let colour = if computed { 2 } else { 0 };
    let panels = p.iter().enumerate().map(|(frame, p)| match p {
        Some(p) => MapPanel::new(panel_title(letter(frame), frame, computed, p.t), p.layout.extent())
            .cells(quads(&p.layout))
            .lines(p.lines.clone(), colour),
        None => missing_panel(l, letter(frame)),
    });
    let key = if computed { "streamline (contour of psi)" } else { "field line (contour of A_z)" };
    MapFigure::new(title, X_R, Y_R).with_panels(panels).key_line(key, colour)
}

/// Contours of a cell field through the cell centres, with a row added on each side of the
/// periodic seam so that the lines cover the whole period.
fn cell_contours(l: &Layout, values: &[f64], levels: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let nx = l.nx;
    let mut v = values[nx * (l.ny - 1)..].to_vec();
    v.extend_from_slice(values);
    v.extend_from_slice(&values[..nx]);
    figures::contour_lines(nx, l.ny + 2, &v, levels, |i, j| (l.lo[0] + (i + 0.5) * l.d[0], l.lo[1] + (j - 0.5) * l.d[1]))
}

/// Vorticity (cells coloured on one shared symmetric scale, contour lines over them).
fn vorticity_map(l: &Layout, title: &str, p: &[Option<FieldPanel>; 2]) -> MapFigure {
    let m = p.iter().flatten().flat_map(|p| p.values.iter()).fold(0.0_f64, |a, v| a.max(v.abs()));
    // Ten contour levels, five of each sign, at multiples of max|w| / 6.
    let levels: Vec<f64> = (1..=5).rev().map(|k| -m * k as f64 / 6.0).chain((1..=5).map(|k| m * k as f64 / 6.0)).collect();
    let scale = ColorScale::new(Colormap::Diverging, "vorticity (code units)", -m, m);
    let panels = p.iter().enumerate().map(|(frame, p)| match p {
        Some(p) => MapPanel::new(panel_title(letter(frame), frame, false, p.t), p.layout.extent())
            .cells(quads(&p.layout))
            .field(p.values.clone(), &scale)
            .lines(cell_contours(&p.layout, &p.values, &levels), 7),
        None => missing_panel(l, letter(frame)),
    });
    MapFigure::new(title, X_R, Y_R).with_panels(panels).key_line("vorticity contours at ±k max|w| / 6, k = 1..5", 7)
}

/// Particles that started inside the eddy, in the eddy's frame.
fn particle_map(l: &Layout, title: &str, p: &[Option<ParticlePanel>; 2]) -> MapFigure {
    let panels = p.iter().enumerate().map(|(frame, p)| match p {
        Some(p) => {
            let t = panel_title(letter(frame), frame, false, p.t);
            let t = if p.stride > 1 { format!("{t} (1 in {} drawn)", p.stride) } else { t };
            MapPanel::new(t, p.layout.extent()).cells(quads(&p.layout)).particles(p.points.iter().map(|q| (*q, 0)).collect())
        }
        None => missing_panel(l, letter(frame)),
    });
    MapFigure::new(title, X_R, Y_R).with_panels(panels).key_particles("particles that started inside the eddy", 0)
}

/// A heating-history plot of the runs `curves` (label, run, dash, colour).
fn heating(stem: &str, title: &str, curves: &[(String, &RunStats, Dash, usize)], mark_paper_peak: bool) -> Figure {
    let mut series: Vec<(String, Series)> = curves
        .iter()
        .map(|(label, r, dash, color)| {
            let column = label.replace([' ', ','], "_").replace("__", "_").to_lowercase();
            (column, Series::new(label.clone(), r.ohmic.clone()).dash(*dash).color(*color))
        })
        .collect();
    let top = series.iter().flat_map(|s| s.1.data().iter().map(|p| p.1)).fold(0.0_f64, f64::max);
    let t_end = curves.iter().map(|c| c.1.numbers.t_end).fold(0.0_f64, f64::max);
    if mark_paper_peak {
        let s = Series::reference("t = 7.5 (paper's peak)", vec![(PAPER_PEAK_TIME, 0.0), (PAPER_PEAK_TIME, 1.3 * top)]).dash(Dash::Dashed);
        series.push(("paper_peak".into(), s));
    }
    let plot = LinePlot::new(
        title,
        Axis::linear("t (code units)").range(0.0, t_end),
        Axis::linear("Ohmic heating H = ∫ η J² dV (code units)").range(0.0, 1.05 * top),
    );
    Figure::line(stem, plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

fn heating_figures(f: &Findings, mesh: &str) -> Vec<Figure> {
    let m = &f.main;
    let c = |label: &str, k: usize, dash: Dash, color: usize| (label.to_string(), &m[k], dash, color);
    let mut v = vec![
        heating(
            "fig14_heating_stationary",
            &format!("Fig. 14: FLIP Ohmic heating, stationary frame, {mesh}"),
            &[c("FLIP stationary", 0, Dash::Solid, 0)],
            true,
        ),
        heating(
            "fig15_heating_moving",
            &format!("Fig. 15: FLIP Ohmic heating, moving frame, {mesh}"),
            &[c("FLIP moving", 1, Dash::Solid, 1), c("FLIP stationary (Fig. 14)", 0, Dash::Dashed, 0)],
            true,
        ),
        heating(
            "fig18_19_ppm_heating",
            &format!("Figs. 18-19: PPM Ohmic heating in both frames, {mesh}"),
            &[
                c("PPM stationary (Fig. 18)", 2, Dash::Solid, 2),
                c("PPM moving (Fig. 19)", 3, Dash::Solid, 3),
                c("FLIP stationary", 0, Dash::Dashed, 0),
            ],
            false,
        ),
    ];
    for (frame, lad) in [&f.resolution.stationary, &f.resolution.moving].into_iter().enumerate() {
        v.push(resolution_heating(frame, lad));
    }
    v
}

fn resolution_heating(frame: usize, lad: &Ladder) -> Figure {
    let name = FRAMES[frame].0;
    let mut curves = Vec::new();
    for (method, stats, dash) in [("FLIP", &lad.flip_stats, Dash::Solid), ("PPM", &lad.ppm_stats, Dash::Dashed)] {
        for (k, r) in stats.iter().enumerate() {
            curves.push((format!("{method} {0} x {0}", r.numbers.n), r, dash, k));
        }
    }
    heating(
        &format!("resolution_heating_{name}"),
        &format!("Ohmic heating on the resolution ladders, {name} frame (FLIP solid, PPM dashed)"),
        &curves,
        false,
    )
}

fn top(series: &[(String, Series)]) -> f64 {
    series.iter().flat_map(|s| s.1.data().iter().map(|p| p.1)).filter(|v| v.is_finite()).fold(0.0_f64, f64::max)
}

/// Frame difference of the main runs over time.
fn frame_difference(f: &Findings, mesh: &str) -> Figure {
    let names = ["FLIP vorticity", "FLIP B", "FLIP field lines (δA_z)", "PPM vorticity", "PPM B", "PPM field lines (δA_z)"];
    let columns = ["flip_vorticity", "flip_b", "flip_delta_az", "ppm_vorticity", "ppm_b", "ppm_delta_az"];
    let dashes = [Dash::Solid, Dash::Dashed, Dash::Dotted];
    let series: Vec<(String, Series)> = (0..6)
        .map(|k| {
            let pts = f.series.frame_difference.iter().map(|r| (r[0], r[1 + k])).collect();
            (columns[k].to_string(), Series::new(names[k], pts).dash(dashes[k % 3]).color(if k < 3 { 0 } else { 2 }))
        })
        .collect();
    let plot = LinePlot::new(
        format!("Frame difference: moving run shifted back by U t vs stationary, {mesh}"),
        Axis::linear("t (code units)").range(0.0, f.revolution),
        Axis::linear("relative L2 difference").range(0.0, 1.05 * top(&series)),
    );
    Figure::line("frame_difference", plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// Symmetry error of the moving runs over time (the stationary ones keep it to round-off).
fn symmetry(f: &Findings, mesh: &str) -> Figure {
    let rows = &f.series.symmetry_error;
    let series: Vec<(String, Series)> = [(1usize, "FLIP moving", "flip_moving"), (3, "PPM moving", "ppm_moving")]
        .iter()
        .flat_map(|&(run, name, key)| (0..2).map(move |field| (run, name, key, field)))
        .map(|(run, name, key, field)| {
            let q = if field == 0 { "vorticity" } else { "b" };
            let label = format!("{name}: {}", if field == 0 { "vorticity" } else { "B" });
            let pts = rows.iter().map(|r| (r[0], r[1 + 2 * run + field])).collect();
            let s = Series::new(label, pts).dash(if field == 0 { Dash::Solid } else { Dash::Dashed }).color(if run == 1 { 0 } else { 2 });
            (format!("{key}_{q}"), s)
        })
        .collect();
    let stationary_max = rows.iter().flat_map(|r| [r[1], r[2], r[5], r[6]]).fold(0.0_f64, f64::max);
    let plot = LinePlot::new(
        format!("Symmetry error, moving frame, {mesh} (stationary runs < {stationary_max:.0e})"),
        Axis::linear("t (code units)").range(0.0, f.revolution),
        Axis::linear("||f - R_pi f|| / ||f||").range(0.0, 1.05 * top(&series)),
    );
    Figure::line("symmetry_error", plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// Colour of a ladder (method, frame) in the resolution figures.
fn ladder_color(method: usize, frame: usize) -> usize {
    2 * method + frame
}

/// The total heat of every rung of the four ladders, with the reference and its uncertainty.
fn resolution_totals(f: &Findings) -> Figure {
    let r = &f.resolution;
    let q = &r.references[0];
    let mut series = Vec::new();
    for (frame, lad) in [&r.stationary, &r.moving].into_iter().enumerate() {
        for (m, (name, rungs)) in [("FLIP", &lad.flip), ("PPM", &lad.ppm)].into_iter().enumerate() {
            let pts = rungs.iter().map(|x| (x.numbers.n as f64, x.numbers.ohmic_total)).collect();
            let key = format!("{}_{}", name.to_lowercase(), FRAMES[frame].0);
            let s = Series::new(format!("{name} {}", FRAMES[frame].0), pts).color(ladder_color(m, frame));
            series.push((key, if frame == 1 { s.dash(Dash::Dashed) } else { s }));
        }
    }
    let (lo, hi) = x_range(f);
    let label = if q.converged {
        format!("reference Q = {:.3e} ({}, Richardson order {:.2})", q.value, q.source, q.order.unwrap_or(f64::NAN))
    } else {
        format!("reference Q ≈ {:.3e} (not converged: {} finest rung)", q.value, q.source)
    };
    series.push(("reference".into(), Series::reference(label, vec![(lo, q.value), (hi, q.value)])));
    let band = vec![
        (lo, q.value - q.uncertainty),
        (hi, q.value - q.uncertainty),
        (f64::NAN, f64::NAN),
        (lo, q.value + q.uncertainty),
        (hi, q.value + q.uncertainty),
    ];
    series.push(("reference_band".into(), Series::reference(format!("reference ± {:.1e}", q.uncertainty), band).dash(Dash::Dotted)));
    let plot = LinePlot::new(
        "Total Ohmic heat Q = ∫H dt over one revolution on the resolution ladders",
        Axis::linear("cells across N (N x N mesh)").range(lo, hi),
        Axis::linear("total heat Q (code units)").range(0.0, 1.05 * top(&series)),
    );
    Figure::line("resolution_totals", plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// Relative distance of each rung's total heat from its reference, with FLIP's on the paper's
/// mesh (both frames) as the level PPM must reach.
fn resolution_error(f: &Findings) -> Figure {
    let r = &f.resolution;
    let reference = r.references[0].value;
    let mut series = Vec::new();
    for (frame, lad) in [&r.stationary, &r.moving].into_iter().enumerate() {
        for (m, (name, rungs)) in [("FLIP", &lad.flip), ("PPM", &lad.ppm)].into_iter().enumerate() {
            let pts = rungs.iter().map(|x| (x.numbers.n as f64, ((quantity(&x.numbers, 0) - reference) / reference).abs())).collect();
            let key = format!("{}_{}", name.to_lowercase(), FRAMES[frame].0);
            let s = Series::new(format!("{name} {}", FRAMES[frame].0), pts).color(ladder_color(m, frame));
            series.push((key, if frame == 1 { s.dash(Dash::Dashed) } else { s }));
        }
    }
    let (lo, hi) = x_range(f);
    for (frame, lad) in [&r.stationary, &r.moving].into_iter().enumerate() {
        let d = lad.accuracy[0].flip_distance_relative;
        let label = format!("FLIP {0} x {0} {1}: the distance PPM must reach", f.mesh, FRAMES[frame].0);
        series.push((
            format!("flip_paper_mesh_{}", FRAMES[frame].0),
            Series::reference(label, vec![(lo, d), (hi, d)]).dash(if frame == 0 { Dash::Dotted } else { Dash::Dashed }),
        ));
    }
    let plot = LinePlot::new(
        "Distance of the total heat from its reference: |Q - Q_ref| / Q_ref",
        Axis::linear("cells across N (N x N mesh)").range(lo, hi),
        Axis::linear("relative distance from the reference (dimensionless)").range(0.0, 1.05 * top(&series)),
    );
    Figure::line("resolution_error", plot, series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect())
}

/// The x range of the resolution figures: every rung with a margin.
fn x_range(f: &Findings) -> (f64, f64) {
    let r = &f.resolution;
    let ns: Vec<f64> = r.ladder.iter().chain(&r.flip_ladder).map(|&n| n as f64).collect();
    let (lo, hi) = (ns.iter().copied().fold(f64::INFINITY, f64::min), ns.iter().copied().fold(0.0, f64::max));
    (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
}
