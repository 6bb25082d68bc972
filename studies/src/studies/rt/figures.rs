//! The rt figures: the Table I histories and convergence, the resistivity scan, the energy
//! error and Figs. 5-8 (heavy fluid and field lines, FLIP beside PPM).

use super::analysis::{Findings, Rate};
use super::plan::{Variant, KA, ROWS};
use super::run::Frame;
use crate::study::{Figure, Measured};
use flipmhd::output::figures::{contour_lines, levels, Axis, ColorScale, Colormap, Dash, LinePlot, MapFigure, MapPanel, Marker, Series};

/// Every figure of the rt report.
pub fn figures(f: &Findings) -> Vec<Figure> {
    let mut out = vec![convergence(f), enstrophy(f), resistivity(f)];
    out.extend(maps(f));
    out.push(energy(f));
    out
}

fn convergence(f: &Findings) -> Figure {
    let mut series = Vec::new();
    for (r, &field) in ROWS.iter().enumerate().take(2) {
        for (m, marker) in [(Variant::Flip, Marker::Circle), (Variant::Ppm, Marker::OpenSquare)] {
            let entries: Vec<_> = f.resolution.iter().filter(|e| e.field == field && e.method == m).collect();
            let error = |rate: f64, e: &&super::analysis::Resolution| (e.ny as f64, (rate - e.theory_kprime).abs() / e.theory_kprime);
            // The error's standard error is the rate's, relative to the theory.
            let runs = Measured::new(entries.iter().filter(|e| e.fit.enstrophy.measured()).map(|e| {
                let (ny, err) = error(e.fit.enstrophy.value, e);
                (ny, err, e.fit.enstrophy.se / e.theory_kprime)
            }));
            let discrete = entries.iter().map(|e| error(e.fit.discrete.unwrap_or(f64::NAN), e)).collect();
            let name = m.name().to_uppercase();
            let dash = if m == Variant::Flip { Dash::Solid } else { Dash::Dashed };
            if !runs.upper_bounds.is_empty() {
                let bounds =
                    Series::upper_bounds(format!("{name} run, (kA)^2/kg = {field}: upper bound (< 2 se)"), runs.upper_bounds.clone());
                let head = if m == Variant::Flip { Marker::UpperBound } else { Marker::OpenUpperBound };
                series.push((format!("{}_row{}_upper_bound", m.name(), r + 1), bounds.marker(head).color(r)));
            }
            series.push((
                format!("{}_row{}", m.name(), r + 1),
                Series::points(format!("{name} run, (kA)^2/kg = {field}"), runs.points).errors(runs.errors).marker(marker).color(r),
            ));
            series.push((
                format!("{}_discrete_row{}", m.name(), r + 1),
                Series::new(format!("{name} discrete theory, (kA)^2/kg = {field}"), discrete).dash(dash).marker(Marker::None).color(r),
            ));
        }
    }
    let ny_max = (f.resolutions[f.resolutions.len() - 1] / 2) as f64;
    series.push(("first_order".into(), Series::reference("first order", vec![(15.0, 0.12), (ny_max, 0.12 * 15.0 / ny_max)])));
    Figure::line(
        "table1_convergence",
        LinePlot::new(
            "Table I rows 1-2: runs and discrete theory against the continuum",
            Axis::log("cells across one wavelength (ny; nx = 2 ny)"),
            Axis::log("|gamma - gamma_continuum(k')| / gamma_continuum(k') (relative)"),
        ),
        series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect(),
    )
}

fn enstrophy(f: &Findings) -> Figure {
    let mut series = Vec::new();
    for (r, (field, flip, ppm)) in f.curves.enstrophy.iter().enumerate() {
        series.push((format!("flip_{field}"), Series::new(format!("FLIP, (kA)^2/kg = {field}"), flip.clone()).color(r)));
        series.push((format!("ppm_{field}"), Series::new(format!("PPM, (kA)^2/kg = {field}"), ppm.clone()).dash(Dash::Dashed).color(r)));
    }
    Figure::line(
        "table1_enstrophy",
        LinePlot::new(
            "sqrt(enstrophy / enstrophy(0+)), 30 x 15, by (kA)^2/kg",
            Axis::linear("t sqrt(kg) (dimensionless)"),
            Axis::log("sqrt(E / E0) (dimensionless)"),
        ),
        series.iter().map(|(c, s)| (c.as_str(), s.clone())).collect(),
    )
}

fn resistivity(f: &Findings) -> Figure {
    let s = &f.resistivity;
    let etas = s.flip.iter().chain(&s.flip_exact).map(|p| p.0).filter(|&e| e > 0.0);
    let e_lo = etas.clone().fold(f64::INFINITY, f64::min) * 0.7;
    let e_hi = s.flip.iter().map(|p| p.0).fold(0.0f64, f64::max) * 1.4;
    let g0 = s.flip.first().map_or(f64::NAN, |p| p.1.value);
    // eta > 0 on the log axis; a rate below twice its error is a bound (an arrow), not a point.
    let fits = |s: &[(f64, Rate)]| Measured::new(s.iter().filter(|p| p.0 > 0.0).map(|p| (p.0, p.1.value, p.1.se)));
    let (flip, flip_exact, ppm) = (fits(&s.flip), fits(&s.flip_exact), fits(&s.ppm));
    let hydro = super::analysis::theory(0.0, None);
    let mut series = vec![
        ("flip", Series::new("FLIP, lumped inverse", flip.points.clone()).errors(flip.errors.clone()).color(0)),
        ("flip_exact", Series::new("FLIP, exact inverse", flip_exact.points.clone()).errors(flip_exact.errors.clone()).color(2)),
        ("ppm", Series::new("PPM", ppm.points.clone()).errors(ppm.errors.clone()).color(1)),
    ];
    for (column, name, m, color) in [
        ("flip_upper_bound", "FLIP, lumped", &flip, 0),
        ("flip_exact_upper_bound", "FLIP, exact", &flip_exact, 2),
        ("ppm_upper_bound", "PPM", &ppm, 1),
    ] {
        if !m.upper_bounds.is_empty() {
            series.push((column, Series::upper_bounds(format!("{name}: upper bound (< 2 se)"), m.upper_bounds.clone()).color(color)));
        }
    }
    Figure::line(
        "numerical_resistivity",
        LinePlot::new(
            "(kA)^2/kg = 0.60: growth rate against a physical resistivity",
            Axis::log("eta (units of sqrt(g/k)/k)").range(e_lo, e_hi),
            Axis::linear("growth rate gamma / sqrt(kg) (enstrophy fit)").range(-0.02, 0.8),
        ),
        series
            .into_iter()
            .chain([
                ("flip_eta0", Series::reference("FLIP lumped at eta = 0", vec![(e_lo, g0), (e_hi, g0)]).dash(Dash::Dashed).color(0)),
                (
                    "flip_eta0_x2",
                    Series::reference("2 x FLIP lumped at eta = 0", vec![(e_lo, 2.0 * g0), (e_hi, 2.0 * g0)]).dash(Dash::Dashed).color(3),
                ),
                ("hydro", Series::reference("hydrodynamic (B = 0) theory", vec![(e_lo, hydro), (e_hi, hydro)])),
            ])
            .collect(),
    )
}

/// |y| in percent.
fn percent(s: &[(f64, f64)]) -> Vec<(f64, f64)> {
    s.iter().map(|p| (p.0, 100.0 * p.1.abs())).collect()
}

fn energy(f: &Findings) -> Figure {
    let t6 = f.figures.t_fig6;
    let [ef, ep, efl] = &f.curves.energy;
    Figure::line(
        "energy_error",
        LinePlot::new(
            "Total-energy error relative to the magnetic-energy change (kA = 0.512)",
            Axis::linear("t sqrt(kg) (dimensionless)").range(0.0, t6),
            Axis::log("|E_tot - E_tot(0)| / |E_mag - E_mag(0)| (%)"),
        ),
        vec![
            ("flip", Series::new("FLIP", percent(ef)).color(0)),
            ("ppm", Series::new("PPM", percent(ep)).dash(Dash::Dashed).color(1)),
            ("flip_lagrangean", Series::new("FLIP, Lagrangean mesh", percent(efl)).color(2)),
            ("bound", Series::reference("1% (paper's bound)", vec![(0.0, 1.0), (t6, 1.0)]).dash(Dash::Dashed)),
        ],
    )
}

/// A map panel of a frame's mesh in plot coordinates (y across, x up).
fn panel_base(s: &Frame, title: &str) -> MapPanel {
    let quads = (0..s.ny).flat_map(|j| (0..s.nx).map(move |i| (i, j))).map(|(i, j)| s.corners(i, j).map(|p| [p[1], p[0]])).collect();
    let (lo, len) = s.domain();
    MapPanel::new(title, [[lo[1], lo[0]], [lo[1] + len[1], lo[0] + len[0]]]).cells(quads)
}

/// Heavy-fluid particles in plot coordinates (y wrapped into the period).
fn heavy_particles(s: &Frame, color: usize) -> Vec<((f64, f64), usize)> {
    let (lo, len) = s.domain();
    s.heavy.iter().map(|p| ((lo[1] + (p[1] - lo[1]).rem_euclid(len[1]), p[0]), color)).collect()
}

/// Field lines: contours of the vertex vector potential A_z, in plot coordinates, over the
/// nodes with the periodic seam closed.
fn field_lines(s: &Frame, n: usize) -> Vec<Vec<(f64, f64)>> {
    let (ex, ey) = (s.nx + 1, s.ny + 1);
    // Node (a along y: plot horizontal, b along x: plot vertical) at b * ey + a.
    let values = &s.az;
    if values.iter().any(|v| !v.is_finite()) {
        return Vec::new();
    }
    let coords: Vec<(f64, f64)> = s.y.iter().copied().zip(s.x.iter().copied()).collect();
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return Vec::new();
    }
    let to_physical = |fa: f64, fb: f64| {
        let (a0, b0) = ((fa.floor() as usize).min(ey - 2), (fb.floor() as usize).min(ex - 2));
        let (sa, sb) = (fa - a0 as f64, fb - b0 as f64);
        let c = |a: usize, b: usize| coords[b * ey + a];
        let (p00, p10, p01, p11) = (c(a0, b0), c(a0 + 1, b0), c(a0, b0 + 1), c(a0 + 1, b0 + 1));
        let w = [(1.0 - sa) * (1.0 - sb), sa * (1.0 - sb), (1.0 - sa) * sb, sa * sb];
        (w[0] * p00.0 + w[1] * p10.0 + w[2] * p01.0 + w[3] * p11.0, w[0] * p00.1 + w[1] * p10.1 + w[2] * p01.1 + w[3] * p11.1)
    };
    contour_lines(ey, ex, values, &levels(lo, hi, n), to_physical)
}

/// A FLIP panel (heavy particles) beside a PPM panel (density), with field lines (Figs. 5-6)
/// or the mesh (Figs. 7-8).
fn pair(stem: &str, title: String, (a, b): (&Frame, &Frame), mesh: bool, (ta, tb): (&str, &str)) -> Figure {
    let rho_scale = ColorScale::new(Colormap::Sequential, "density (code units)", 1.0, 4.0);
    let lines = |s: &Frame| if mesh { Vec::new() } else { field_lines(s, 13) };
    let mesh_of = |p: MapPanel| if mesh { p.mesh() } else { p };
    let left = mesh_of(panel_base(a, ta).lines(lines(a), 3).particles(heavy_particles(a, 0)));
    let right = mesh_of(panel_base(b, tb).field(b.rho.clone(), &rho_scale).lines(lines(b), 3));
    let mut figure =
        MapFigure::new(title, "y (code units)", "x (code units)").panel(left).panel(right).key_particles("heavy-fluid particle", 0);
    if !mesh {
        figure = figure.key_line("field line (contour of A_z)", 3);
    }
    Figure::map(stem, figure)
}

fn maps(f: &Findings) -> Vec<Figure> {
    let c = &f.curves;
    let (t6, t7) = (f.figures.t_fig6, f.figures.t_fig7);
    let flip_ppm = ("FLIP: heavy particles, field lines", "PPM: density, field lines");
    vec![
        pair("fig05_particles_t0", "Fig. 5: t = 0, kA/sqrt(kg) = 0.512 (x up, y across)".into(), (&c.flip[0], &c.ppm[0]), false, flip_ppm),
        pair("fig06_particles_kat4.67", format!("Fig. 6: kAt = {:.2} (x up, y across)", t6 * KA), (&c.flip[1], &c.ppm[1]), false, flip_ppm),
        pair(
            "fig07_eulerian_mesh_kat2.8",
            format!("Fig. 7: Eulerian mesh, kAt = {:.2} (x up, y across)", t7 * KA),
            (&c.flip[2], &c.ppm[2]),
            true,
            ("FLIP: heavy particles", "PPM: density"),
        ),
        pair(
            "fig08_lagrangean_mesh_kat2.8",
            format!("Fig. 8: Lagrangean mesh, kAt = {:.2} (x up, y across)", t7 * KA),
            (&c.flip_lag, &c.ppm_lag),
            true,
            ("FLIP: heavy particles", "no remap (PPM back end): density"),
        ),
    ]
}
