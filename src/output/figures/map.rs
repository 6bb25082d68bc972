//! Map figures: a row of panels, each a region of the plane with equal aspect ratio showing
//! a cell field (coloured by a [`ColorScale`]), mesh edges, lines and particles.
//!
//! Cells, mesh edges and particles are drawn with plotters into one RGB raster per panel
//! (a `BitMapBackend` on a buffer), which both outputs place as a `BitMapElement`: the PNG
//! copies it, the SVG embeds it as one PNG image. As vector polygons, a 50 x 50 vorticity
//! map was 440 kB of SVG and a particle plot 385 kB.

use std::io;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::Span;
use super::clip::{clip_polygon, clip_polyline, Polyline, Rect};
use super::color::{ColorScale, Painter};
use super::legend::{self, Dash, Entry, Look, Marker};
use super::{centered_text, draw_error, draw_title, invalid_input, is_finite, palette, require_label, save, Draw, FONT};

/// One panel of a [`MapFigure`].
#[derive(Clone, Debug, PartialEq)]
pub struct MapPanel {
    title: String,
    extent: [[f64; 2]; 2],
    quads: Vec<[[f64; 2]; 4]>,
    field: Option<(Vec<f64>, ColorScale)>,
    mesh: bool,
    lines: Vec<(Polyline, usize)>,
    particles: Vec<((f64, f64), usize)>,
    stopped: Option<String>,
}

impl MapPanel {
    /// An empty panel showing `extent` = `[[x_min, y_min], [x_max, y_max]]` with equal aspect
    /// ratio; everything drawn is clipped to it.
    pub fn new(title: impl Into<String>, extent: [[f64; 2]; 2]) -> Self {
        Self {
            title: title.into(),
            extent,
            quads: Vec::new(),
            field: None,
            mesh: false,
            lines: Vec::new(),
            particles: Vec::new(),
            stopped: None,
        }
    }

    /// A panel for a run that stopped before this panel's time: axes and `why`, no data.
    pub fn stopped(title: impl Into<String>, extent: [[f64; 2]; 2], why: impl Into<String>) -> Self {
        Self { stopped: Some(why.into()), ..Self::new(title, extent) }
    }

    /// The cells, each as its four corners (x, y) in order around the cell.
    pub fn cells(mut self, quads: Vec<[[f64; 2]; 4]>) -> Self {
        self.quads = quads;
        self
    }

    /// Colours the cells with `values` (one per cell) on `scale`.
    pub fn field(mut self, values: Vec<f64>, scale: &ColorScale) -> Self {
        self.field = Some((values, scale.clone()));
        self
    }

    /// Draws the cell edges.
    pub fn mesh(mut self) -> Self {
        self.mesh = true;
        self
    }

    /// Adds `lines` (field lines, streamlines, contours) in palette colour `color`.
    pub fn lines(mut self, lines: Vec<Polyline>, color: usize) -> Self {
        self.lines.extend(lines.into_iter().map(|l| (l, color)));
        self
    }

    /// Adds particles, each a 2 x 2 pixel dot in its palette colour.
    pub fn particles(mut self, points: Vec<((f64, f64), usize)>) -> Self {
        self.particles.extend(points);
        self
    }

    pub fn title(&self) -> &str {
        &self.title
    }

    /// The cells, each as its four corners.
    pub fn quads(&self) -> &[[[f64; 2]; 4]] {
        &self.quads
    }

    /// The field's values and scale, if any.
    pub fn field_values(&self) -> Option<(&[f64], &ColorScale)> {
        self.field.as_ref().map(|(v, s)| (v.as_slice(), s))
    }

    fn validate(&self, figure: &str) -> io::Result<()> {
        let [[x0, y0], [x1, y1]] = self.extent;
        if !(x1 > x0 && y1 > y0 && [x0, x1, y0, y1].iter().all(|v| v.is_finite())) {
            return Err(invalid_input(format!("map panel '{}': empty or non-finite extent {:?}", self.title, self.extent)));
        }
        if let Some((values, scale)) = &self.field {
            require_label(figure, "colour bar", scale.label())?;
            if values.len() != self.quads.len() {
                return Err(invalid_input(format!("map panel '{}': {} values for {} cells", self.title, values.len(), self.quads.len())));
            }
        }
        Ok(())
    }

    fn extent_size(&self) -> (f64, f64) {
        let [[x0, y0], [x1, y1]] = self.extent;
        (x1 - x0, y1 - y0)
    }
}

/// What a [`MapFigure`] key entry explains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum KeyKind {
    Line,
    Particles,
}

/// A row of [`MapPanel`]s under a title, with axis labels shared by the panels and a key
/// explaining the colours of lines and particles.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFigure {
    title: String,
    x_label: String,
    y_label: String,
    panels: Vec<MapPanel>,
    keys: Vec<(String, KeyKind, usize)>,
}

impl MapFigure {
    /// An empty figure; `x_label` and `y_label` (quantity and unit) label every panel.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self { title: title.into(), x_label: x_label.into(), y_label: y_label.into(), panels: Vec::new(), keys: Vec::new() }
    }

    /// The figure with `panel` added on the right.
    pub fn panel(mut self, panel: MapPanel) -> Self {
        self.panels.push(panel);
        self
    }

    /// The figure with all of `panels` added, left to right.
    pub fn with_panels(mut self, panels: impl IntoIterator<Item = MapPanel>) -> Self {
        self.panels.extend(panels);
        self
    }

    /// Adds `panel` on the right.
    pub fn push(&mut self, panel: MapPanel) {
        self.panels.push(panel);
    }

    /// The figure with a key entry: lines in palette colour `color` show `label`.
    pub fn key_line(mut self, label: impl Into<String>, color: usize) -> Self {
        self.keys.push((label.into(), KeyKind::Line, color));
        self
    }

    /// The figure with a key entry: particles in palette colour `color` are `label`.
    pub fn key_particles(mut self, label: impl Into<String>, color: usize) -> Self {
        self.keys.push((label.into(), KeyKind::Particles, color));
        self
    }

    pub fn title(&self) -> &str {
        &self.title
    }

    pub fn panels(&self) -> &[MapPanel] {
        &self.panels
    }

    /// Writes the figure as `<stem>.png` and `<stem>.svg`.
    ///
    /// # Errors
    /// `InvalidInput` (and no file written) if there are no panels, an axis or colour-bar
    /// label is empty, an extent is empty or not finite, or a panel's values do not match
    /// its cells; otherwise any error of writing the files.
    pub fn write(&self, stem: &Path) -> io::Result<()> {
        save(stem, &self.prepare()?)
    }

    fn prepare(&self) -> io::Result<Prepared<'_>> {
        if self.panels.is_empty() {
            return Err(invalid_input(format!("map figure '{}' without panels", self.title)));
        }
        require_label(&self.title, "x axis", &self.x_label)?;
        require_label(&self.title, "y axis", &self.y_label)?;
        for panel in &self.panels {
            panel.validate(&self.title)?;
        }
        let scales: Vec<&ColorScale> = self.panels.iter().filter_map(|p| p.field.as_ref().map(|f| &f.1)).collect();
        let shared_bar = scales.len() >= 2 && scales.windows(2).all(|w| w[0] == w[1]);
        let entries: Vec<Entry> = self.keys.iter().map(|(label, kind, color)| key_entry(label, *kind, *color)).collect();
        let own_bar = |p: &MapPanel| !shared_bar && p.field.is_some();
        // Panels of a wide region may be wider (up to the figure's width for one panel).
        let widest = self.panels.iter().map(|p| p.extent_size().0 / p.extent_size().1).fold(1.0_f64, f64::max);
        let panel_max = (f64::from(PANEL_MAX_WIDTH) * widest.sqrt()).min(f64::from(MAP_MAX_WIDTH)) as u32;
        let panel_width = ((MAP_MAX_WIDTH - if shared_bar { COLORBAR_WIDTH } else { 0 }) / self.panels.len() as u32)
            .clamp(PANEL_MIN_WIDTH, panel_max.max(PANEL_MIN_WIDTH));
        let plot_height = self
            .panels
            .iter()
            .map(|p| {
                let avail = f64::from(panel_width - side_space(own_bar(p)));
                let (ex, ey) = p.extent_size();
                (avail * ey / ex).round() as u32
            })
            .max()
            .unwrap_or(PLOT_MIN_HEIGHT)
            .clamp(PLOT_MIN_HEIGHT, PLOT_MAX_HEIGHT);
        let width = panel_width * self.panels.len() as u32 + if shared_bar { COLORBAR_WIDTH } else { 0 };
        let legend = legend::layout(&entries, width.saturating_sub(2 * MAP_MARGIN));
        let mut boxes = Vec::new();
        let mut rasters = Vec::new();
        for panel in &self.panels {
            let b = plot_box(panel, panel_width, plot_height, own_bar(panel));
            rasters.push(raster(panel, (b.w, b.h))?);
            boxes.push(b);
        }
        Ok(Prepared { figure: self, panel_width, plot_height, shared_bar, boxes, rasters, entries, legend })
    }
}

/// The key entry of a line or particle colour.
fn key_entry(label: &str, kind: KeyKind, color: usize) -> Entry {
    let look = match kind {
        KeyKind::Line => Look { color: palette(color), dash: Dash::Solid, marker: Marker::None, width: 1 },
        KeyKind::Particles => Look { color: palette(color), dash: Dash::None, marker: Marker::Square, width: 1 },
    };
    Entry { label: label.to_string(), look }
}

/// Widest map figure in pixels, and the widest and narrowest single panel.
const MAP_MAX_WIDTH: u32 = 1200;
const PANEL_MAX_WIDTH: u32 = 480;
const PANEL_MIN_WIDTH: u32 = 260;
/// Tallest and shortest plot area of a panel.
const PLOT_MAX_HEIGHT: u32 = 520;
const PLOT_MIN_HEIGHT: u32 = 120;
/// Figure title, panel caption, label areas (ticks and description), colour-bar strip (bar,
/// tick labels and its label), margin (pixels).
const FIGURE_TITLE_HEIGHT: u32 = 32;
const PANEL_TITLE_HEIGHT: u32 = 40;
const X_LABEL_AREA: u32 = 46;
const Y_LABEL_AREA: u32 = 66;
const COLORBAR_WIDTH: u32 = 96;
const COLORBAR_BAR: u32 = 14;
const COLORBAR_GAP: u32 = 8;
const COLORBAR_TICKS: u32 = 52;
const MAP_MARGIN: u32 = 8;
/// Colour of mesh edges (opaque, so shared edges drawn twice look like boundary edges).
const MESH_COLOR: RGBColor = RGBColor(110, 110, 110);
/// Colour of secondary caption text, and of the region of a stopped run.
const CAPTION_GREY: RGBColor = RGBColor(90, 90, 90);
const STOPPED_FILL: RGBColor = RGBColor(236, 236, 236);

/// Horizontal pixels of a panel not available to its plot area.
fn side_space(own_bar: bool) -> u32 {
    Y_LABEL_AREA + 2 * MAP_MARGIN + if own_bar { COLORBAR_WIDTH } else { 0 }
}

/// Where a panel's plot area sits in its body (below the caption), in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PlotBox {
    left: u32,
    top: u32,
    w: u32,
    h: u32,
    own_bar: bool,
}

/// The plot area of `panel`: the largest box of the extent's aspect ratio in the space the
/// panel leaves, centred.
fn plot_box(panel: &MapPanel, panel_width: u32, plot_height: u32, own_bar: bool) -> PlotBox {
    let avail = (f64::from(panel_width - side_space(own_bar)), f64::from(plot_height));
    let (ex, ey) = panel.extent_size();
    let scale = (avail.0 / ex).min(avail.1 / ey).max(0.0);
    let (w, h) = (((ex * scale).floor() as u32).max(1), ((ey * scale).floor() as u32).max(1));
    let pad_x = (avail.0 as u32 - w.min(avail.0 as u32)) / 2;
    let pad_y = (avail.1 as u32 - h.min(avail.1 as u32)) / 2;
    PlotBox { left: MAP_MARGIN + pad_x + Y_LABEL_AREA, top: MAP_MARGIN + pad_y, w, h, own_bar }
}

/// The panel's cells, mesh and particles drawn into an RGB buffer of `size` pixels covering
/// the extent (none if the panel has none of them).
fn raster(panel: &MapPanel, size: (u32, u32)) -> io::Result<Option<Vec<u8>>> {
    let has_cells = panel.field.is_some() || panel.mesh;
    if panel.stopped.is_some() || (!has_cells && panel.particles.is_empty()) {
        return Ok(None);
    }
    let [[x0, y0], [x1, y1]] = panel.extent;
    let rect = Rect { x0, x1, y0, y1 };
    let mut buf = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        let mut chart = ChartBuilder::on(&root).build_cartesian_2d(x0..x1, y0..y1).map_err(draw_error)?;
        // The visible part of each cell with finite corners, with the cell's index.
        let cells = || {
            panel.quads.iter().enumerate().filter_map(|(k, quad)| {
                let corners: Vec<(f64, f64)> = quad.iter().map(|c| (c[0], c[1])).collect();
                if !corners.iter().all(|&c| is_finite(c)) {
                    return None;
                }
                let visible = clip_polygon(&corners, &rect);
                (visible.len() >= 3).then_some((k, visible))
            })
        };
        if let Some((values, scale)) = &panel.field {
            let painter = scale.painter();
            chart.draw_series(cells().map(|(k, c)| Polygon::new(c, painter.color(values[k]).filled()))).map_err(draw_error)?;
        }
        if panel.mesh {
            let edge = ShapeStyle::from(MESH_COLOR).stroke_width(1);
            chart
                .draw_series(cells().map(|(_, mut c)| {
                    c.push(c[0]);
                    PathElement::new(c, edge)
                }))
                .map_err(draw_error)?;
        }
        let inside = panel.particles.iter().filter(|(p, _)| is_finite(*p) && rect.contains(*p));
        // A particle is a filled 2 x 2 pixel square.
        chart
            .draw_series(inside.map(|&(p, color)| EmptyElement::at(p) + Rectangle::new([(0, 0), (1, 1)], palette(color).filled())))
            .map_err(draw_error)?;
        root.present().map_err(draw_error)?;
    }
    Ok(Some(buf))
}

/// A checked map figure with its layout and rasters.
struct Prepared<'a> {
    figure: &'a MapFigure,
    panel_width: u32,
    plot_height: u32,
    shared_bar: bool,
    boxes: Vec<PlotBox>,
    rasters: Vec<Option<Vec<u8>>>,
    entries: Vec<Entry>,
    legend: (u32, u32, u32),
}

impl Prepared<'_> {
    fn title_height(&self) -> u32 {
        if self.figure.title.is_empty() {
            0
        } else {
            FIGURE_TITLE_HEIGHT
        }
    }

    fn body_height(&self) -> u32 {
        self.plot_height + X_LABEL_AREA + 2 * MAP_MARGIN
    }

    /// Draws panel `k` (caption, raster, lines, axes, own colour bar) on `area`.
    fn draw_panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, k: usize) -> DrawResult<(), DB> {
        let (panel, b) = (&self.figure.panels[k], self.boxes[k]);
        let (caption, body) = area.split_vertically(PANEL_TITLE_HEIGHT);
        draw_caption(&caption, panel)?;
        let region = body.clone().shrink(((b.left - Y_LABEL_AREA) as i32, b.top as i32), (b.w + Y_LABEL_AREA, b.h + X_LABEL_AREA));
        let [[x0, y0], [x1, y1]] = panel.extent;
        let mut chart = ChartBuilder::on(&region)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(Span::linear(x0, x1).coord(5), Span::linear(y0, y1).coord(5))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(5)
            .y_labels(5)
            .x_desc(self.figure.x_label.as_str())
            .y_desc(self.figure.y_label.as_str())
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .draw()?;
        if let Some(buf) = &self.rasters[k] {
            let image = BitMapElement::with_ref((x0, y1), (b.w, b.h), buf).expect("raster matches its plot box");
            chart.plotting_area().draw(&image)?;
        }
        let rect = Rect { x0, x1, y0, y1 };
        for (line, color) in &panel.lines {
            let style = ShapeStyle::from(palette(*color)).stroke_width(1);
            chart.draw_series(clip_polyline(line, &rect).into_iter().map(|r| PathElement::new(r, style)))?;
        }
        if let Some(why) = &panel.stopped {
            chart.plotting_area().fill(&STOPPED_FILL)?;
            let plot = chart.plotting_area().strip_coord_spec();
            centered_text(&plot, why, (FONT, 14).into_font().color(&CAPTION_GREY))?;
        }
        if let (true, Some((_, scale))) = (b.own_bar, &panel.field) {
            let bar = body.clone().shrink(((b.left + b.w + COLORBAR_GAP) as i32, b.top as i32), (COLORBAR_WIDTH - COLORBAR_GAP, b.h));
            draw_colorbar(&bar, scale)?;
        }
        Ok(())
    }
}

impl Draw for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        let bar = if self.shared_bar { COLORBAR_WIDTH } else { 0 };
        let width = self.panel_width * self.figure.panels.len() as u32 + bar;
        (width, self.title_height() + PANEL_TITLE_HEIGHT + self.body_height() + self.legend.2)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<(), DB> {
        root.fill(&WHITE)?;
        let (title_area, rest) = root.split_vertically(self.title_height());
        if !self.figure.title.is_empty() {
            draw_title(&title_area, &self.figure.title, FontStyle::Bold)?;
        }
        let (panels, key) = rest.split_vertically(PANEL_TITLE_HEIGHT + self.body_height());
        for k in 0..self.figure.panels.len() {
            let left = (k as u32 * self.panel_width) as i32;
            let area = panels.clone().shrink((left, 0), (self.panel_width, PANEL_TITLE_HEIGHT + self.body_height()));
            self.draw_panel(&area, k)?;
        }
        if self.shared_bar {
            let (panel, b) = self.figure.panels.iter().zip(&self.boxes).find(|(p, _)| p.field.is_some()).expect("a shared bar has panels");
            let left = self.panel_width * self.figure.panels.len() as u32 + COLORBAR_GAP;
            let bar = panels.clone().shrink((left as i32, (PANEL_TITLE_HEIGHT + b.top) as i32), (COLORBAR_WIDTH - COLORBAR_GAP, b.h));
            draw_colorbar(&bar, &panel.field.as_ref().expect("found above").1)?;
        }
        legend::draw(&key, &self.entries, self.legend.0, MAP_MARGIN as i32)
    }
}

/// The panel title, and under it the data minimum and maximum when there is a field.
fn draw_caption<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &MapPanel) -> DrawResult<(), DB> {
    let data = panel.field.as_ref().and_then(|(v, _)| finite_min_max(v));
    let Some((min, max)) = data else {
        return centered_text(area, &panel.title, (FONT, 15));
    };
    let (upper, lower) = area.split_vertically(PANEL_TITLE_HEIGHT * 11 / 20);
    centered_text(&upper, &panel.title, (FONT, 15))?;
    let printer = plotters::data::float::FloatPrettyPrinter { allow_scientific: true, min_decimal: 0, max_decimal: 4 };
    let stats = format!("min {}   max {}", printer.print(min), printer.print(max));
    centered_text(&lower, &stats, (FONT, 11).into_font().color(&CAPTION_GREY))
}

/// A vertical colour bar for `scale`: the gradient (a raster), tick labels on its right and
/// the scale's label turned upright beside them.
fn draw_colorbar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, scale: &ColorScale) -> DrawResult<(), DB> {
    let (_, h) = area.dim_in_pixel();
    let (lo, hi) = scale.range();
    let (bar_area, label_area) = area.split_horizontally(COLORBAR_BAR + COLORBAR_TICKS);
    let mut chart =
        ChartBuilder::on(&bar_area).right_y_label_area_size(COLORBAR_TICKS).build_cartesian_2d(0.0..1.0, Span::linear(lo, hi).coord(6))?;
    chart.configure_mesh().disable_mesh().disable_x_axis().y_labels(6).label_style((FONT, 11)).draw()?;
    let (bw, bh) = chart.plotting_area().dim_in_pixel();
    let painter: Painter = scale.painter();
    let mut gradient = Vec::with_capacity((bw * bh * 3) as usize);
    for row in 0..bh {
        let t = 1.0 - (f64::from(row) + 0.5) / f64::from(bh.max(1));
        let c = painter.color(lo + t * (hi - lo));
        for _ in 0..bw {
            gradient.extend([c.0, c.1, c.2]);
        }
    }
    chart.plotting_area().draw(&BitMapElement::with_owned_buffer((0.0, hi), (bw, bh), gradient).expect("gradient matches the bar"))?;
    chart.plotting_area().draw(&Rectangle::new([(0.0, lo), (1.0, hi)], BLACK.mix(0.6)))?;
    let style = TextStyle::from((FONT, 13).into_font().transform(FontTransform::Rotate270)).pos(Pos::new(HPos::Center, VPos::Center));
    let (lw, _) = label_area.dim_in_pixel();
    label_area.draw_text(scale.label(), &style, (lw as i32 / 2, h as i32 / 2))
}

/// Minimum and maximum of the finite entries, if any.
fn finite_min_max(values: &[f64]) -> Option<(f64, f64)> {
    values.iter().filter(|v| v.is_finite()).fold(None, |acc, &v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{check_outputs, file_names, file_size, scratch_dir};
    use super::super::with_suffix;
    use super::super::Colormap;
    use super::*;

    fn grid_quads(nx: usize, ny: usize, h: f64) -> Vec<[[f64; 2]; 4]> {
        let mut quads = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (i as f64 * h, j as f64 * h);
                quads.push([[x, y], [x + h, y], [x + h, y + h], [x, y + h]]);
            }
        }
        quads
    }

    fn centre(q: &[[f64; 2]; 4]) -> (f64, f64) {
        ((q[0][0] + q[2][0]) / 2.0, (q[0][1] + q[2][1]) / 2.0)
    }

    #[test]
    fn heat_map_128_by_64_svg_is_small() {
        // A smooth field with fine structure: every cell its own colour.
        let quads = grid_quads(128, 64, 1.0 / 64.0);
        let values: Vec<f64> = quads.iter().map(|q| (12.0 * centre(q).0).sin() * (9.0 * centre(q).1).cos()).collect();
        let scale = ColorScale::fit(Colormap::Diverging, "B_z (code units)", [&values[..]]);
        let figure = MapFigure::new("Heat map", "x (code units)", "y (code units)")
            .panel(MapPanel::new("128 x 64", [[0.0, 0.0], [2.0, 1.0]]).cells(quads).field(values, &scale));
        let dir = scratch_dir("heat");
        let stem = dir.join("heat");
        figure.write(&stem).unwrap();
        check_outputs(&stem);
        let svg = file_size(&stem, "svg");
        // As a polygon per cell this was about 8192 x 95 bytes = 780 kB.
        assert!(svg < 120_000, "SVG of a 128 x 64 heat map is {svg} bytes");
        let text = std::fs::read_to_string(with_suffix(&stem, "svg")).unwrap();
        assert_eq!(text.matches("data:image/png;base64,").count(), 2, "the cells and the colour bar are one image each");
        assert!(text.contains("B_z (code units)") && text.contains("x (code units)"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn panels_given_one_scale_share_one_colour_bar() {
        let quads = grid_quads(8, 8, 0.125);
        let a: Vec<f64> = quads.iter().map(|q| centre(q).0).collect();
        let b: Vec<f64> = quads.iter().map(|q| -2.0 * centre(q).1).collect();
        let shared = ColorScale::fit(Colormap::Diverging, "w (code units)", [&a[..], &b[..]]);
        let extent = [[0.0, 0.0], [1.0, 1.0]];
        let figure = MapFigure::new("", "x", "y")
            .panel(MapPanel::new("a", extent).cells(quads.clone()).field(a.clone(), &shared))
            .panel(MapPanel::new("b", extent).cells(quads.clone()).field(b.clone(), &shared));
        let prepared = figure.prepare().unwrap();
        assert!(prepared.shared_bar && prepared.boxes.iter().all(|b| !b.own_bar));
        let own = ColorScale::fit(Colormap::Diverging, "w (code units)", [&a[..]]);
        let separate = MapFigure::new("", "x", "y")
            .panel(MapPanel::new("a", extent).cells(quads.clone()).field(a, &own))
            .panel(MapPanel::new("b", extent).cells(quads).field(b, &shared));
        let prepared = separate.prepare().unwrap();
        assert!(!prepared.shared_bar && prepared.boxes.iter().all(|b| b.own_bar));
    }

    #[test]
    fn map_figure_writes_panels_with_overlays_and_a_stopped_panel() {
        let dir = scratch_dir("map");
        let stem = dir.join("map");
        let quads = grid_quads(16, 16, 1.0 / 16.0);
        let values: Vec<f64> = quads.iter().map(|q| centre(q).0 - centre(q).1).collect();
        let circle: Vec<(f64, f64)> = (0..=64)
            .map(|k| {
                let a = k as f64 / 64.0 * std::f64::consts::TAU;
                (0.5 + 0.3 * a.cos(), 0.5 + 0.3 * a.sin())
            })
            .collect();
        let points = (0..200).map(|k| ((k as f64 / 200.0, 0.5), k % 3)).collect();
        let scale = ColorScale::fit(Colormap::Diverging, "x - y (code units)", [&values[..]]);
        let mut nan_values = vec![1.0; quads.len()];
        nan_values[3] = f64::NAN;
        let density = ColorScale::fit(Colormap::Sequential, "density (code units)", [&nan_values[..]]);
        let extent = [[0.0, 0.0], [1.0, 1.0]];
        let figure = MapFigure::new("Test map", "x (code units)", "y (code units)")
            .panel(MapPanel::new("FLIP", extent).cells(quads.clone()).field(values, &scale).mesh().lines(vec![circle], 0).particles(points))
            .panel(MapPanel::new("PPM", [[-0.5, 0.0], [1.5, 1.0]]).cells(quads).field(nan_values, &density))
            .panel(MapPanel::stopped("(c) t = 2", extent, "run stopped at t = 1.2"))
            .key_line("field lines", 0)
            .key_particles("heavy fluid", 1);
        figure.write(&stem).unwrap();
        let (w, h) = check_outputs(&stem);
        assert!(w <= MAP_MAX_WIDTH + COLORBAR_WIDTH && h <= 800, "{w}x{h}");
        let svg = std::fs::read_to_string(with_suffix(&stem, "svg")).unwrap();
        for text in ["run stopped at t = 1.2", "field lines", "heavy fluid", "density (code units)", "x - y (code units)"] {
            assert!(svg.contains(text), "SVG lacks '{text}'");
        }
        assert_eq!(file_names(&dir), vec!["map.png", "map.svg"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn map_figure_rejects_bad_input_and_writes_nothing() {
        let dir = scratch_dir("bad");
        let stem = dir.join("bad");
        let extent = [[0.0, 0.0], [1.0, 1.0]];
        let scale = ColorScale::new(Colormap::Sequential, "rho", 0.0, 1.0);
        let unlabelled = ColorScale::new(Colormap::Sequential, "", 0.0, 1.0);
        let mismatched =
            MapFigure::new("", "x", "y").panel(MapPanel::new("m", extent).cells(grid_quads(2, 2, 0.5)).field(vec![1.0], &scale));
        let flat = MapFigure::new("", "x", "y").panel(MapPanel::new("f", [[0.0, 0.0], [1.0, 0.0]]));
        let no_x = MapFigure::new("", "", "y").panel(MapPanel::new("p", extent));
        let no_bar_label =
            MapFigure::new("", "x", "y").panel(MapPanel::new("p", extent).cells(grid_quads(1, 1, 1.0)).field(vec![0.5], &unlabelled));
        for figure in [mismatched, flat, no_x, no_bar_label, MapFigure::new("", "x", "y")] {
            let err = figure.write(&stem).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::InvalidInput, "{err}");
        }
        assert!(file_names(&dir).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
