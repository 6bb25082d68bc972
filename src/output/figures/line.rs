//! Line plots: x-y series on linear, logarithmic or categorical axes, with stopped runs
//! marked in a strip above the plot and the legend under it.

use std::collections::HashMap;
use std::io;
use std::path::Path;

use plotters::coord::Shift;
use plotters::element::{DottedPathElement, ErrorBar};
use plotters::prelude::*;

use super::axis::{Axis, Coord, Span};
use super::clip::{clip_polyline, Polyline, Rect};
use super::legend::{self, Dash, Entry, Look, Marker, MarkerElement, AUTO_MARKERS, MARKER_SIZE};
use super::{draw_title, invalid_input, is_finite, palette, require_label, save, text_size, Draw, FONT};

/// What a [`Series`] stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// Measured or computed values.
    Data,
    /// A theory, a paper's value or a guide line: drawn beneath the data, without markers.
    Reference,
    /// Runs that stopped: x positions only, marked in the strip above the plot.
    Stopped,
}

/// One series of a [`LinePlot`]. Its label is its legend entry and must not be empty.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    label: String,
    points: Vec<(f64, f64)>,
    kind: Kind,
    dash: Dash,
    marker: Option<Marker>,
    color: Option<usize>,
    /// Standard errors of the points' y, drawn as error bars.
    errors: Option<Vec<f64>>,
}

impl Series {
    /// Data drawn as a solid line with markers (an automatic marker unless [`Series::marker`]
    /// chooses one). Non-finite points are skipped and break the line.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self { label: label.into(), points, kind: Kind::Data, dash: Dash::Solid, marker: None, color: None, errors: None }
    }

    /// Upper bounds (the value lies below each point, e.g. a rate below twice its standard
    /// error drawn as |rate| + 2 se): markers only, an arrow pointing down
    /// ([`Marker::OpenUpperBound`] via [`Series::marker`] for a second series in one colour).
    pub fn upper_bounds(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::points(label, points).marker(Marker::UpperBound)
    }

    /// Lower bounds (the value lies above each point): markers only, an arrow pointing up.
    pub fn lower_bounds(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::points(label, points).marker(Marker::LowerBound)
    }

    /// Data drawn as markers only.
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self { dash: Dash::None, ..Self::new(label, points) }
    }

    /// A reference (theory, the paper's value, a slope guide): a grey line without markers,
    /// drawn beneath the data. [`Series::color`] and [`Series::dash`] may change it.
    pub fn reference(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self { kind: Kind::Reference, marker: Some(Marker::None), ..Self::new(label, points) }
    }

    /// Runs that stopped and so have no value at the x positions `xs`: each is marked with a
    /// cross in a strip labelled "stopped" above the plot, in this series' colour.
    pub fn stopped(label: impl Into<String>, xs: Vec<f64>) -> Self {
        let points = xs.into_iter().map(|x| (x, f64::NAN)).collect();
        Self { kind: Kind::Stopped, dash: Dash::None, marker: Some(Marker::Cross), ..Self::new(label, points) }
    }

    /// The same series with error bars: `se[k]` is the standard error of point k's y, drawn
    /// as a bar from y - se to y + se (NaN: no bar). A point below twice its error is not a
    /// measurement (issue 11): writing the plot refuses it; draw its bound
    /// ([`Series::upper_bounds`]) instead.
    pub fn errors(mut self, se: Vec<f64>) -> Self {
        self.errors = Some(se);
        self
    }

    /// The standard errors of the points' y, if the series has error bars.
    pub fn y_errors(&self) -> Option<&[f64]> {
        self.errors.as_deref()
    }

    /// The same series with line pattern `dash`.
    pub fn dash(mut self, dash: Dash) -> Self {
        self.dash = dash;
        self
    }

    /// The same series with marker `marker` ([`Marker::None`] for none).
    pub fn marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    /// The same series in palette colour `index` (tab10: 0 blue, 1 orange, 2 green, 3 red,
    /// 4 purple, 5 brown, 6 pink, 7 grey, 8 olive, 9 cyan; cycling).
    pub fn color(mut self, index: usize) -> Self {
        self.color = Some(index);
        self
    }

    pub fn label(&self) -> &str {
        &self.label
    }

    /// The points; a stopped series has NaN as y.
    pub fn data(&self) -> &[(f64, f64)] {
        &self.points
    }

    pub fn is_stopped(&self) -> bool {
        self.kind == Kind::Stopped
    }

    pub fn is_reference(&self) -> bool {
        self.kind == Kind::Reference
    }
}

/// An x-y plot: a title, two labelled axes and the series.
#[derive(Clone, Debug, PartialEq)]
pub struct LinePlot {
    title: String,
    x: Axis,
    y: Axis,
    series: Vec<Series>,
}

impl LinePlot {
    /// An empty plot; `title` may be empty, the axes' labels may not.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self { title: title.into(), x, y, series: Vec::new() }
    }

    /// The plot with `series` added.
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The plot with all of `series` added, in order.
    pub fn with_series(mut self, series: impl IntoIterator<Item = Series>) -> Self {
        self.series.extend(series);
        self
    }

    /// Adds `series`.
    pub fn push(&mut self, series: Series) {
        self.series.push(series);
    }

    pub fn title(&self) -> &str {
        &self.title
    }

    pub fn x_axis(&self) -> &Axis {
        &self.x
    }

    pub fn y_axis(&self) -> &Axis {
        &self.y
    }

    pub fn all_series(&self) -> &[Series] {
        &self.series
    }

    /// The data behind the plot as CSV: `series,kind,x,y` (kind is data, reference or
    /// stopped; a stopped entry has an empty y), and a last column `standard error` of y when
    /// a series has error bars.
    pub fn csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let with_errors = self.series.iter().any(|s| s.errors.is_some());
        let row = |w: &mut csv::Writer<Vec<u8>>, rec: [&str; 5]| {
            w.write_record(if with_errors { &rec[..] } else { &rec[..4] }).expect("CSV into memory")
        };
        row(&mut w, ["series", "kind", self.x.label(), self.y.label(), "standard error"]);
        for s in &self.series {
            let kind = match s.kind {
                Kind::Data => "data",
                Kind::Reference => "reference",
                Kind::Stopped => "stopped",
            };
            for (k, &(x, y)) in s.points.iter().enumerate() {
                let y = if s.kind == Kind::Stopped { String::new() } else { format!("{y:e}") };
                let se = s.errors.as_ref().and_then(|e| e.get(k)).map_or(String::new(), |e| format!("{e:e}"));
                row(&mut w, [&s.label, kind, &format!("{x:e}"), &y, &se]);
            }
        }
        String::from_utf8(w.into_inner().expect("CSV into memory")).expect("CSV of UTF-8 text")
    }

    /// Writes the plot as `<stem>.png` and `<stem>.svg`.
    ///
    /// # Errors
    /// `InvalidInput` (and no file written) if an axis or series has an empty label, two
    /// labelled series would look the same, or a series has neither line nor marker;
    /// otherwise any error of writing the files.
    pub fn write(&self, stem: &Path) -> io::Result<()> {
        save(stem, &self.prepare()?)
    }

    /// Checks the plot and resolves colours, markers, ranges, legend and layout.
    fn prepare(&self) -> io::Result<Prepared<'_>> {
        require_label(&self.title, "x axis", self.x.label())?;
        require_label(&self.title, "y axis", self.y.label())?;
        let looks = self.looks()?;
        self.check_errors()?;
        let offsets = self.dodge(&looks);
        let xs = || self.series.iter().zip(&offsets).flat_map(|(s, &dx)| s.points.iter().map(move |p| self.x.shift(p.0, dx)));
        let x = self.x.span(xs());
        let in_x = |v: f64| {
            let (a, b) = x.linear_bounds();
            let t = x.to_linear(v);
            t >= a && t <= b
        };
        let ys = self
            .series
            .iter()
            .zip(&offsets)
            .filter(|(s, _)| s.kind != Kind::Stopped)
            .flat_map(|(s, &dx)| bar_ends(s).filter(move |p| in_x(self.x.shift(p.0, dx))).flat_map(|p| [p.1, p.2, p.3]));
        let y = self.y.span(ys);
        let entries =
            self.series.iter().zip(&looks).map(|(s, look)| Entry { label: self.legend_label(s), look: *look }).collect::<Vec<_>>();
        let legend = legend::layout(&entries, PLOT_WIDTH - LEFT - RIGHT_MARGIN);
        let x_area = x_label_area(&x);
        Ok(Prepared { plot: self, looks, offsets, x, y, entries, legend, x_area })
    }

    /// The look of each series: explicit choices, else the series' palette position, the
    /// next automatic marker (data) and grey (references).
    fn looks(&self) -> io::Result<Vec<Look>> {
        let mut looks = Vec::with_capacity(self.series.len());
        let mut seen: HashMap<Look, &str> = HashMap::new();
        let mut data_index = 0;
        for (index, s) in self.series.iter().enumerate() {
            require_label(&self.title, "series", &s.label)?;
            let auto = AUTO_MARKERS[data_index % AUTO_MARKERS.len()];
            let (color, marker, width) = match s.kind {
                Kind::Data => {
                    data_index += 1;
                    (s.color.unwrap_or(index), s.marker.unwrap_or(auto), 2)
                }
                Kind::Reference => (s.color.unwrap_or(REFERENCE_COLOR), s.marker.unwrap_or(Marker::None), 1),
                Kind::Stopped => (s.color.unwrap_or(index), Marker::Cross, 2),
            };
            let look = Look { color: palette(color), dash: s.dash, marker, width };
            if look.dash == Dash::None && look.marker == Marker::None {
                return Err(invalid_input(format!("figure '{}': series '{}' has neither line nor marker", self.title, s.label)));
            }
            if s.kind != Kind::Stopped {
                if let Some(other) = seen.insert(look, &s.label) {
                    return Err(invalid_input(format!(
                        "figure '{}': series '{other}' and '{}' would look the same (choose a colour, dash or marker)",
                        self.title, s.label
                    )));
                }
            }
            looks.push(look);
        }
        Ok(looks)
    }

    /// Error bars: one error per point, and no point below twice its error (a bound is drawn
    /// as a bound, not as a point with a bar).
    fn check_errors(&self) -> io::Result<()> {
        for s in &self.series {
            let Some(errors) = &s.errors else { continue };
            if errors.len() != s.points.len() || s.kind != Kind::Data {
                return Err(invalid_input(format!(
                    "figure '{}': series '{}' has {} errors for {} points (error bars are for data series, one per point)",
                    self.title,
                    s.label,
                    errors.len(),
                    s.points.len()
                )));
            }
            let below = s.points.iter().zip(errors).find(|(p, &se)| p.1.is_finite() && se.is_finite() && p.1.abs() < 2.0 * se);
            if let Some((p, se)) = below {
                return Err(invalid_input(format!(
                    "figure '{}': series '{}' has y = {:e} at x = {:e} below twice its standard error {se:e}: draw it as a bound",
                    self.title, s.label, p.1, p.0
                )));
            }
        }
        Ok(())
    }

    /// Sideways offsets (along the x axis where straight lines are straight: decades on a
    /// log axis), one slot per colour, so that the methods at one x sit side by side: on a
    /// categorical axis slots of up to a quarter of a case, on a [`Axis::dodged`] one slots of
    /// [`DODGE`] of the data's extent; zero on other axes.
    fn dodge(&self, looks: &[Look]) -> Vec<f64> {
        let categories = matches!(self.x.scale, super::axis::Scale::Categories(_));
        if !categories && !self.x.dodge {
            return vec![0.0; self.series.len()];
        }
        let mut colors: Vec<RGBColor> = Vec::new();
        for (s, look) in self.series.iter().zip(looks) {
            if s.kind != Kind::Reference && !colors.contains(&look.color) {
                colors.push(look.color);
            }
        }
        let n = colors.len().max(1) as f64;
        let width = if categories {
            (0.7 / n).min(0.25)
        } else {
            let (lo, hi) = self.x.span(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0))).linear_bounds();
            DODGE * (hi - lo)
        };
        self.series
            .iter()
            .zip(looks)
            .map(|(s, look)| match colors.iter().position(|c| *c == look.color) {
                Some(k) if s.kind != Kind::Reference => (k as f64 - (n - 1.0) / 2.0) * width,
                _ => 0.0,
            })
            .collect()
    }

    /// The legend text of `s`, noting points a log axis cannot show.
    fn legend_label(&self, s: &Series) -> String {
        if s.kind == Kind::Stopped {
            return s.label.clone();
        }
        let hidden = s.points.iter().filter(|&&(x, y)| is_finite((x, y)) && !(self.x.drawable(x) && self.y.drawable(y))).count();
        match hidden {
            0 => s.label.clone(),
            1 => format!("{} (1 point ≤ 0 not shown)", s.label),
            n => format!("{} ({n} points ≤ 0 not shown)", s.label),
        }
    }
}

/// Slot width of a dodged continuous axis, as a fraction of its extent.
const DODGE: f64 = 0.02;
/// Palette index of reference lines (grey).
const REFERENCE_COLOR: usize = 7;
/// Width of a line plot and height without legend (pixels).
const PLOT_WIDTH: u32 = 720;
const PLOT_HEIGHT: u32 = 540;
/// Title, left margin with the y label area, right margin, x label area, stopped strip.
const TITLE_HEIGHT: u32 = 34;
const MARGIN: u32 = 14;
const Y_LABEL_AREA: u32 = 78;
const LEFT: u32 = MARGIN + Y_LABEL_AREA;
const RIGHT_MARGIN: u32 = 24;
const X_LABEL_AREA: u32 = 48;
const STRIP_HEIGHT: u32 = 30;
/// Labelled ticks on each axis, at most.
const X_LABELS: usize = 10;
const Y_LABELS: usize = 10;
/// A series with at most this many visible points has a marker on each; a longer one has
/// markers every [`MARKER_SPACING`] pixels along its line.
const MARK_EVERY_POINT: usize = 40;
const MARKER_SPACING: u32 = 64;
/// Width of an error bar's caps (pixels; plotters also rings the point with half of it, which
/// the marker drawn over the bar covers).
const ERROR_CAP: u32 = 6;
/// Tick labels and axis descriptions.
const TICK_FONT: u32 = 14;
const DESC_FONT: u32 = 15;

/// Height of the x label area: tick labels (turned upright when a categorical axis' names do
/// not fit side by side) and the description.
fn x_label_area(x: &Span) -> u32 {
    match rotated_names(x) {
        Some(widest) => widest + 40,
        None => X_LABEL_AREA,
    }
}

/// The widest case name if the names of a categorical axis must be turned upright to fit.
fn rotated_names(x: &Span) -> Option<u32> {
    let names = x.names.as_ref()?;
    let widest = names.iter().map(|n| text_size(n, TICK_FONT, FontStyle::Normal).0).max().unwrap_or(0);
    let slot = (PLOT_WIDTH - LEFT - RIGHT_MARGIN) / names.len().max(1) as u32;
    (widest + 6 > slot).then_some(widest)
}

/// A checked plot with everything resolved, ready to draw.
struct Prepared<'a> {
    plot: &'a LinePlot,
    looks: Vec<Look>,
    offsets: Vec<f64>,
    x: Span,
    y: Span,
    entries: Vec<Entry>,
    /// Legend columns, rows and height.
    legend: (u32, u32, u32),
    x_area: u32,
}

impl Prepared<'_> {
    fn title_height(&self) -> u32 {
        if self.plot.title.is_empty() {
            0
        } else {
            TITLE_HEIGHT
        }
    }

    fn has_stopped(&self) -> bool {
        self.plot.series.iter().any(|s| s.kind == Kind::Stopped)
    }

    /// The x coordinate. Plotters anchors a tick label at its centre, also when turned upright, so
    /// an upright case name would reach as far into the plot as below the axis; each name is
    /// led by no-break spaces (kept by SVG, unlike plain ones) as wide as itself, which put the
    /// visible half entirely below the axis.
    fn x_coord(&self) -> Coord {
        let mut x = self.x.clone();
        if let (Some(_), Some(names)) = (rotated_names(&self.x), x.names.as_mut()) {
            let blank = text_size("\u{a0}", TICK_FONT, FontStyle::Normal).0.max(1);
            for name in names.iter_mut() {
                let lead = text_size(name, TICK_FONT, FontStyle::Normal).0.div_ceil(blank) as usize;
                *name = format!("{}{name}", "\u{a0}".repeat(lead));
            }
        }
        x.coord(X_LABELS)
    }

    fn draw_chart<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<(), DB> {
        let top = if self.has_stopped() { 2 } else { MARGIN };
        let mut chart = ChartBuilder::on(area)
            .margin_left(MARGIN)
            .margin_right(RIGHT_MARGIN)
            .margin_top(top)
            .margin_bottom(4)
            .x_label_area_size(self.x_area)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(self.x_coord(), self.y.coord(Y_LABELS))?;
        let tick_font = (FONT, TICK_FONT).into_font();
        let x_ticks = match rotated_names(&self.x) {
            Some(_) => tick_font.clone().transform(FontTransform::Rotate90),
            None => tick_font.clone(),
        };
        chart
            .configure_mesh()
            .x_desc(self.plot.x.label())
            .y_desc(self.plot.y.label())
            .x_labels(X_LABELS.max(self.x.names.as_ref().map_or(0, Vec::len)))
            .y_labels(Y_LABELS)
            .x_label_style(x_ticks)
            .y_label_style(tick_font)
            .axis_desc_style((FONT, DESC_FONT))
            .bold_line_style(BLACK.mix(0.15))
            .light_line_style(BLACK.mix(0.05))
            .max_light_lines(4)
            .draw()?;
        let order = (0..self.plot.series.len()).filter(|&k| self.plot.series[k].kind == Kind::Reference);
        let data = (0..self.plot.series.len()).filter(|&k| self.plot.series[k].kind == Kind::Data);
        for (rank, k) in order.chain(data).enumerate() {
            self.draw_series(&mut chart, k, rank)?;
        }
        Ok(())
    }

    /// Draws series `k`; `rank` staggers the markers along long lines.
    fn draw_series<DB: DrawingBackend>(
        &self,
        chart: &mut ChartContext<'_, DB, Cartesian2d<Coord, Coord>>,
        k: usize,
        rank: usize,
    ) -> DrawResult<(), DB> {
        let (s, look) = (&self.plot.series[k], self.looks[k]);
        let dx = self.offsets[k];
        let shifted: Vec<(f64, f64)> = s.points.iter().map(|&(x, y)| (self.plot.x.shift(x, dx), y)).collect();
        let (runs, markers) = visible_parts(&shifted, (&self.x, &self.y));
        chart.draw_series(runs.iter().filter_map(|r| look.line_element(r.clone())))?;
        self.draw_errors(chart, k)?;
        if look.marker == Marker::None {
            return Ok(());
        }
        let (marker, color) = (look.marker, look.color);
        if markers.len() <= MARK_EVERY_POINT || look.dash == Dash::None {
            chart.draw_series(markers.iter().map(|&at| MarkerElement { at, marker, color, size: MARKER_SIZE }))?;
        } else {
            let shift = 8 + (rank as u32 * 23) % MARKER_SPACING;
            chart.draw_series(runs.into_iter().map(|r| {
                DottedPathElement::new(r, shift, MARKER_SPACING, move |at| MarkerElement { at, marker, color, size: MARKER_SIZE })
            }))?;
        }
        Ok(())
    }

    /// The error bars of series `k` (plotters' `ErrorBar`, y - se to y + se, cut at the plot's
    /// y range), drawn before its markers so that a filled marker sits on its bar.
    fn draw_errors<DB: DrawingBackend>(&self, chart: &mut ChartContext<'_, DB, Cartesian2d<Coord, Coord>>, k: usize) -> DrawResult<(), DB> {
        let s = &self.plot.series[k];
        let (dx, color) = (self.offsets[k], self.looks[k].color);
        let (x0, x1) = self.x.linear_bounds();
        let (y0, y1) = self.y.linear_bounds();
        let cut = |v: f64| self.y.value_at(self.y.to_linear(v).clamp(y0, y1));
        let bars = bar_ends(s)
            .map(|(x, y, lo, hi)| (self.plot.x.shift(x, dx), y, lo, hi))
            .filter(|&(x, y, lo, hi)| {
                let (tx, ty) = (self.x.to_linear(x), self.y.to_linear(y));
                lo < hi && tx >= x0 && tx <= x1 && ty >= y0 && ty <= y1 && self.y.to_linear(lo).is_finite()
            })
            .map(|(x, y, lo, hi)| ErrorBar::new_vertical(x, cut(lo), y, cut(hi), ShapeStyle::from(color).stroke_width(1), ERROR_CAP));
        chart.draw_series(bars)?;
        Ok(())
    }

    /// The strip above the plot with a cross for each stopped run (one row per series).
    fn draw_stopped<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<(), DB> {
        let row = Span { lo: -0.5, hi: 0.5, log: false, names: Some(vec!["stopped".into()]) };
        let mut strip = ChartBuilder::on(area)
            .margin_left(MARGIN)
            .margin_right(RIGHT_MARGIN)
            .margin_top(MARGIN)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(self.x.coord(X_LABELS), row.coord(1))?;
        strip.plotting_area().fill(&RGBColor(246, 246, 246))?;
        strip.configure_mesh().disable_x_axis().disable_mesh().y_label_style((FONT, TICK_FONT)).draw()?;
        let stopped: Vec<usize> = (0..self.plot.series.len()).filter(|&k| self.plot.series[k].kind == Kind::Stopped).collect();
        let m = stopped.len() as f64;
        for (j, &k) in stopped.iter().enumerate() {
            let y = -0.5 + (j as f64 + 1.0) / (m + 1.0);
            let (lo, hi) = self.x.linear_bounds();
            let look = self.looks[k];
            let xs = self.plot.series[k].points.iter().map(|p| self.plot.x.shift(p.0, self.offsets[k]));
            let visible = xs.filter(|&x| self.x.to_linear(x) >= lo && self.x.to_linear(x) <= hi);
            strip.draw_series(visible.map(|x| MarkerElement {
                at: (x, y),
                marker: Marker::Cross,
                color: look.color,
                size: MARKER_SIZE + 1,
            }))?;
        }
        Ok(())
    }
}

impl Draw for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        let strip = if self.has_stopped() { STRIP_HEIGHT } else { 0 };
        let extra_x = self.x_area.saturating_sub(X_LABEL_AREA);
        (PLOT_WIDTH, PLOT_HEIGHT + self.title_height() + strip + extra_x + self.legend.2)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<(), DB> {
        root.fill(&WHITE)?;
        let (title, rest) = root.split_vertically(self.title_height());
        if !self.plot.title.is_empty() {
            draw_title(&title, &self.plot.title, FontStyle::Normal)?;
        }
        let (_, h) = rest.dim_in_pixel();
        let (plot, legend_area) = rest.split_vertically(h - self.legend.2);
        let plot = if self.has_stopped() {
            let (strip, plot) = plot.split_vertically(STRIP_HEIGHT);
            self.draw_stopped(&strip)?;
            plot
        } else {
            plot
        };
        self.draw_chart(&plot)?;
        legend::draw(&legend_area, &self.entries, self.legend.0, LEFT as i32)
    }
}

/// Each finite point of `s` as (x, y, y - se, y + se); without errors (or where an error is
/// not finite) the bar is the point itself.
fn bar_ends(s: &Series) -> impl Iterator<Item = (f64, f64, f64, f64)> + '_ {
    s.points.iter().enumerate().filter(|(_, p)| is_finite(**p)).map(|(k, &(x, y))| {
        let se = s.errors.as_ref().and_then(|e| e.get(k)).copied().filter(|e| e.is_finite()).unwrap_or(0.0);
        (x, y, y - se, y + se)
    })
}

/// The visible parts of a series: clipped line runs (cut in the axes' linear space, so on a
/// log axis too) and the points inside the plot for markers.
fn visible_parts(points: &[(f64, f64)], (x, y): (&Span, &Span)) -> (Vec<Polyline>, Vec<(f64, f64)>) {
    let (x0, x1) = x.linear_bounds();
    let (y0, y1) = y.linear_bounds();
    let rect = Rect { x0, x1, y0, y1 };
    let linear: Vec<(f64, f64)> = points.iter().map(|&(px, py)| (x.to_linear(px), y.to_linear(py))).collect();
    let back = |(tx, ty): (f64, f64)| (x.value_at(tx), y.value_at(ty));
    let runs = clip_polyline(&linear, &rect).into_iter().map(|run| run.into_iter().map(back).collect()).collect();
    let markers = points.iter().zip(&linear).filter(|(_, t)| is_finite(**t) && rect.contains(**t)).map(|(&p, _)| p).collect();
    (runs, markers)
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{check_outputs, file_names, scratch_dir};
    use super::super::with_suffix;
    use super::*;

    fn convergence() -> LinePlot {
        LinePlot::new("Convergence", Axis::log("cells"), Axis::log("L1 error (relative)"))
            .series(Series::new("FLIP", vec![(16.0, 1e-2), (32.0, f64::NAN), (64.0, 6e-4), (128.0, 1.5e-4)]))
            .series(Series::new("PPM", vec![(16.0, 4e-3), (32.0, 1e-3), (64.0, -1.0), (128.0, 0.0)]).dash(Dash::Dashed))
            .series(Series::reference("first order", vec![(16.0, 2e-2), (128.0, 2e-2 / 8.0)]))
            .series(Series::stopped("FLIP, 256 cells", vec![256.0]))
    }

    #[test]
    fn line_plot_writes_png_and_svg_with_legend_stopped_strip_and_hidden_count() {
        let dir = scratch_dir("line");
        let stem = dir.join("convergence.t1.0");
        let plot = convergence();
        plot.write(&stem).unwrap();
        let (w, h) = check_outputs(&stem);
        assert_eq!(w, PLOT_WIDTH);
        assert!(h > PLOT_HEIGHT + TITLE_HEIGHT + STRIP_HEIGHT, "legend and strip add height: {h}");
        let svg = std::fs::read_to_string(with_suffix(&stem, "svg")).unwrap();
        for text in ["FLIP", "PPM (2 points ≤ 0 not shown)", "first order", "stopped", "Convergence", "L1 error (relative)"] {
            assert!(svg.contains(text), "SVG lacks '{text}'");
        }
        assert_eq!(file_names(&dir), vec!["convergence.t1.0.png", "convergence.t1.0.svg"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_same_plot_gives_the_same_bytes() {
        let dir = scratch_dir("determinism");
        let (a, b) = (dir.join("a"), dir.join("b"));
        convergence().write(&a).unwrap();
        convergence().write(&b).unwrap();
        for ext in ["png", "svg"] {
            assert_eq!(std::fs::read(with_suffix(&a, ext)).unwrap(), std::fs::read(with_suffix(&b, ext)).unwrap(), "{ext}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn missing_labels_and_look_alike_series_are_errors_and_write_nothing() {
        let dir = scratch_dir("labels");
        let stem = dir.join("bad");
        let pts = vec![(0.0, 1.0), (1.0, 2.0)];
        let no_x = LinePlot::new("t", Axis::linear(""), Axis::linear("y (m)")).series(Series::new("a", pts.clone()));
        let no_y = LinePlot::new("t", Axis::linear("x (m)"), Axis::linear("  ")).series(Series::new("a", pts.clone()));
        let no_series_label = LinePlot::new("t", Axis::linear("x (m)"), Axis::linear("y (m)")).series(Series::new("", pts.clone()));
        let twins = LinePlot::new("t", Axis::linear("x (m)"), Axis::linear("y (m)"))
            .series(Series::new("a", pts.clone()).color(1).marker(Marker::Circle))
            .series(Series::new("b", pts.clone()).color(1).marker(Marker::Circle));
        let invisible =
            LinePlot::new("t", Axis::linear("x (m)"), Axis::linear("y (m)")).series(Series::points("a", pts).marker(Marker::None));
        for plot in [no_x, no_y, no_series_label, twins, invisible] {
            let err = plot.write(&stem).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::InvalidInput, "{err}");
        }
        assert!(file_names(&dir).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn automatic_looks_differ_and_references_are_grey_without_markers() {
        let pts = vec![(0.0, 1.0), (1.0, 2.0)];
        let mut plot = LinePlot::new("t", Axis::linear("x (m)"), Axis::linear("y (m)"));
        for k in 0..12 {
            plot.push(Series::new(format!("s{k}"), pts.clone()));
        }
        plot.push(Series::reference("theory", pts.clone()));
        let looks = plot.looks().unwrap();
        for (i, a) in looks.iter().enumerate() {
            for b in &looks[..i] {
                assert_ne!(a, b);
            }
        }
        let reference = looks.last().unwrap();
        assert_eq!((reference.color, reference.marker), (palette(REFERENCE_COLOR), Marker::None));
        assert_ne!(looks[0].marker, looks[1].marker);
    }

    #[test]
    fn categorical_axis_spreads_methods_and_names_cases() {
        let names = ["low Mach a/u = 0.01", "low beta 1e-3", "density contrast 100"];
        let plot = LinePlot::new("Stability map", Axis::categories("case", names), Axis::log("relative energy drift"))
            .series(Series::points("FLIP", vec![(0.0, 1e-8), (2.0, 1e-4)]).color(0))
            .series(Series::stopped("FLIP stopped", vec![1.0]).color(0))
            .series(Series::points("PPM", vec![(0.0, 1e-16), (1.0, 1e-14), (2.0, 1e-15)]).color(1));
        let prepared = plot.prepare().unwrap();
        assert_eq!(prepared.offsets[0], prepared.offsets[1], "a method's stopped runs sit in its own slot");
        assert!(prepared.offsets[0] < 0.0 && prepared.offsets[2] > 0.0);
        assert_eq!((prepared.x.lo, prepared.x.hi), (-0.5, 2.5));
        // The y range spans the data only: the stopped run adds no invented value.
        assert!(prepared.y.lo > 1e-17 && prepared.y.hi < 1e-3, "{:?}", prepared.y);
        let dir = scratch_dir("categories");
        plot.write(&dir.join("map")).unwrap();
        let svg = std::fs::read_to_string(dir.join("map.svg")).unwrap();
        assert!(names.iter().all(|n| svg.contains(n)));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_dodged_log_axis_spreads_methods_by_decades_and_keeps_the_data() {
        let both = |x: Axis| {
            LinePlot::new("Speed-up", x, Axis::linear("speed-up (dimensionless)"))
                .series(Series::new("FLIP", vec![(1e3, 1.3), (1e5, 1.1)]).errors(vec![0.05, 0.05]).color(0))
                .series(Series::new("PPM", vec![(1e3, 0.9), (1e5, 1.1)]).errors(vec![0.05, 0.05]).color(1))
                .series(Series::reference("ideal", vec![(1e3, 2.0), (1e5, 2.0)]))
        };
        let plot = both(Axis::log("cells").dodged());
        let prepared = plot.prepare().unwrap();
        // Two decades of data, two colours: slots of DODGE x 2 decades either side of the point.
        let d = DODGE * 2.0 * (1.0 + 2.0 * 0.04);
        assert!(
            (prepared.offsets[0] + d / 2.0).abs() < 1e-3 * d && (prepared.offsets[1] - d / 2.0).abs() < 1e-3 * d,
            "{:?}",
            prepared.offsets
        );
        assert_eq!(prepared.offsets[2], 0.0, "references stay in place");
        assert!(prepared.x.lo < plot.x.shift(1e3, prepared.offsets[0]) && plot.x.shift(1e3, prepared.offsets[0]) < 1e3);
        // Drawing only: the data keep their x.
        assert_eq!(plot.csv(), both(Axis::log("cells")).csv());
        assert!(both(Axis::log("cells")).prepare().unwrap().offsets.iter().all(|&o| o == 0.0));
    }

    #[test]
    fn error_bars_widen_the_range_and_a_point_below_twice_its_error_is_refused() {
        let rates = Series::new("rate", vec![(1.0, 1.0), (2.0, 2.0), (3.0, f64::NAN)]).errors(vec![0.25, 0.5, 1.0]);
        let plot = LinePlot::new("t", Axis::linear("C (dimensionless)"), Axis::linear("rate (1/s)"))
            .series(rates.clone())
            .series(Series::upper_bounds("rate: upper bound (< 2 se)", vec![(4.0, 0.3)]).color(0));
        let prepared = plot.prepare().unwrap();
        assert!(prepared.y.hi >= 2.5 && prepared.y.lo <= 0.3, "the bars and the bound are inside the y range: {:?}", prepared.y);
        assert!(prepared.looks[1].marker.is_bound() && !AUTO_MARKERS.iter().any(|m| m.is_bound()));
        assert_eq!(plot.csv().lines().nth(1), Some("rate,data,1e0,1e0,2.5e-1"));
        let dir = scratch_dir("errors");
        plot.write(&dir.join("bars")).unwrap();
        let svg = std::fs::read_to_string(dir.join("bars.svg")).unwrap();
        assert!(svg.matches("<line").count() + svg.matches("<polyline").count() > 0);
        let noise = LinePlot::new("t", Axis::linear("C (dimensionless)"), Axis::linear("rate (1/s)"))
            .series(Series::new("rate", vec![(1.0, 1.0), (2.0, 6.6e-6)]).errors(vec![0.1, 1.3e-3]));
        let err = noise.write(&dir.join("noise")).unwrap_err();
        assert!(err.to_string().contains("below twice its standard error"), "{err}");
        let short = LinePlot::new("t", Axis::linear("C (dimensionless)"), Axis::linear("rate (1/s)")).series(rates.errors(vec![0.1]));
        assert_eq!(short.write(&dir.join("short")).unwrap_err().kind(), io::ErrorKind::InvalidInput);
        assert_eq!(file_names(&dir), vec!["bars.png", "bars.svg"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn csv_lists_every_point_with_its_series() {
        let csv = convergence().csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "series,kind,cells,L1 error (relative)");
        assert_eq!(lines.len(), 1 + 4 + 4 + 2 + 1);
        assert_eq!(*lines.last().unwrap(), "\"FLIP, 256 cells\",stopped,2.56e2,");
    }
}
