//! Markers and the legend under a plot.
//!
//! The legend is laid out by hand under the plotting area: plotters' series labels
//! (`configure_series_labels`) are drawn inside the plotting area, where they cover data
//! whatever corner is chosen.

use plotters::coord::Shift;
use plotters::element::{DashedPathElement, Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::{text_size, FONT};

/// Line pattern of a [`super::Series`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Dash {
    #[default]
    Solid,
    /// 8 px dashes.
    Dashed,
    /// 2 px dots.
    Dotted,
    /// Long dashes and short gaps (14 px, 4 px).
    LongDash,
    /// No line: markers only.
    None,
}

impl Dash {
    /// (dash, gap) in pixels of a broken line.
    fn pattern(self) -> Option<(u32, u32)> {
        match self {
            Dash::Solid | Dash::None => None,
            Dash::Dashed => Some((8, 5)),
            Dash::Dotted => Some((2, 4)),
            Dash::LongDash => Some((14, 4)),
        }
    }
}

/// Marker shape of a [`super::Series`]. Filled and open shapes alternate in the automatic
/// order, so that a marker drawn over another of the same place still shows both.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Marker {
    Circle,
    OpenSquare,
    Triangle,
    OpenDiamond,
    InvertedTriangle,
    Cross,
    OpenCircle,
    Plus,
    Square,
    /// A bound, never given automatically: a tick at the bound with an arrow towards where
    /// the value lies. `UpperBound` points down (the value is below), `LowerBound` up; the
    /// `Open` variants have an open arrowhead, for a second series of bounds in one colour.
    UpperBound,
    LowerBound,
    OpenUpperBound,
    OpenLowerBound,
    /// No marker.
    None,
}

impl Marker {
    /// Is this one of the bound markers (an arrow)?
    pub fn is_bound(self) -> bool {
        matches!(self, Marker::UpperBound | Marker::LowerBound | Marker::OpenUpperBound | Marker::OpenLowerBound)
    }
}

/// Markers given to series that do not choose one, in order.
pub(super) const AUTO_MARKERS: [Marker; 9] = [
    Marker::Circle,
    Marker::OpenSquare,
    Marker::Triangle,
    Marker::OpenDiamond,
    Marker::InvertedTriangle,
    Marker::Cross,
    Marker::OpenCircle,
    Marker::Plus,
    Marker::Square,
];

/// Half-size of a marker in pixels.
pub(super) const MARKER_SIZE: i32 = 4;

/// A marker at `at` (data or backend coordinates), drawn with the backend's primitives.
pub(super) struct MarkerElement<C> {
    pub at: C,
    pub marker: Marker,
    pub color: RGBColor,
    pub size: i32,
}

impl<'a, C> PointCollection<'a, C> for &'a MarkerElement<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for MarkerElement<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else { return Ok(()) };
        let s = self.size;
        let fill = ShapeStyle::from(self.color).filled();
        let edge = ShapeStyle::from(self.color).stroke_width(2);
        let shifted = |pts: &[(i32, i32)]| pts.iter().map(|&(dx, dy)| (x + dx, y + dy)).collect::<Vec<_>>();
        let closed = |pts: &[(i32, i32)]| {
            let mut v = shifted(pts);
            v.push(v[0]);
            v
        };
        let square = [(-s, -s), (s, -s), (s, s), (-s, s)];
        let diamond = [(0, -s - 1), (s + 1, 0), (0, s + 1), (-s - 1, 0)];
        let up = [(0, -s - 1), (s + 1, s), (-s - 1, s)];
        let down = [(0, s + 1), (s + 1, -s), (-s - 1, -s)];
        match self.marker {
            Marker::Circle => backend.draw_circle((x, y), s as u32, &fill, true),
            Marker::OpenCircle => backend.draw_circle((x, y), s as u32, &edge, false),
            Marker::Square => backend.fill_polygon(shifted(&square), &fill),
            Marker::OpenSquare => backend.draw_path(closed(&square), &edge),
            Marker::OpenDiamond => backend.draw_path(closed(&diamond), &edge),
            Marker::Triangle => backend.fill_polygon(shifted(&up), &fill),
            Marker::InvertedTriangle => backend.fill_polygon(shifted(&down), &fill),
            Marker::Cross => {
                backend.draw_line((x - s, y - s), (x + s, y + s), &edge)?;
                backend.draw_line((x - s, y + s), (x + s, y - s), &edge)
            }
            Marker::Plus => {
                backend.draw_line((x - s - 1, y), (x + s + 1, y), &edge)?;
                backend.draw_line((x, y - s - 1), (x, y + s + 1), &edge)
            }
            Marker::UpperBound | Marker::LowerBound | Marker::OpenUpperBound | Marker::OpenLowerBound => {
                let dir = if matches!(self.marker, Marker::UpperBound | Marker::OpenUpperBound) { 1 } else { -1 };
                let (tip, base) = (y + dir * (3 * s + 1), y + dir * (2 * s - 1));
                backend.draw_line((x - s - 1, y), (x + s + 1, y), &edge)?;
                backend.draw_line((x, y), (x, base), &edge)?;
                let head = [(x, tip), (x + s, base), (x - s, base)];
                if matches!(self.marker, Marker::UpperBound | Marker::LowerBound) {
                    backend.fill_polygon(head.to_vec(), &fill)
                } else {
                    backend.draw_path(head.iter().chain(&head[..1]).copied().collect::<Vec<_>>(), &edge)
                }
            }
            Marker::None => Ok(()),
        }
    }
}

/// How one series is drawn: colour, line, marker, line width.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct Look {
    pub color: RGBColor,
    pub dash: Dash,
    pub marker: Marker,
    pub width: u32,
}

impl Look {
    /// Draws a line through `points` (backend or data coordinates) in this look's pattern.
    pub fn line_element<C: Clone + 'static>(&self, points: Vec<C>) -> Option<LineElement<C>> {
        if self.dash == Dash::None || points.len() < 2 {
            return None;
        }
        let style = ShapeStyle::from(self.color).stroke_width(self.width);
        Some(match self.dash.pattern() {
            None => LineElement::Solid(PathElement::new(points, style)),
            Some((on, off)) => LineElement::Dashed(DashedPathElement::new(points, on, off, style)),
        })
    }
}

/// A solid or broken line.
pub(super) enum LineElement<C: Clone + 'static> {
    Solid(PathElement<C>),
    Dashed(DashedPathElement<std::vec::IntoIter<C>, u32>),
}

impl<'a, C: Clone + 'static> PointCollection<'a, C> for &'a LineElement<C> {
    type Point = C;
    type IntoIter = Vec<C>;
    fn point_iter(self) -> Vec<C> {
        match self {
            LineElement::Solid(p) => p.point_iter().to_vec(),
            LineElement::Dashed(p) => p.point_iter().collect(),
        }
    }
}

impl<C: Clone + 'static, DB: DrawingBackend> Drawable<DB> for LineElement<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        pos: I,
        backend: &mut DB,
        size: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        match self {
            LineElement::Solid(p) => p.draw(pos, backend, size),
            LineElement::Dashed(p) => p.draw(pos, backend, size),
        }
    }
}

/// One legend entry.
#[derive(Clone, Debug)]
pub(super) struct Entry {
    pub label: String,
    pub look: Look,
}

/// Legend text size.
const LEGEND_FONT: u32 = 13;
/// Width of the line sample, gap to the text, gap between columns, row height (pixels).
const SAMPLE: u32 = 30;
const SAMPLE_GAP: u32 = 6;
const COLUMN_GAP: u32 = 18;
const ROW: u32 = 19;
const LEGEND_PAD: u32 = 6;

/// Columns, rows and height of the legend of `entries` in `width` pixels.
pub(super) fn layout(entries: &[Entry], width: u32) -> (u32, u32, u32) {
    if entries.is_empty() {
        return (1, 0, 0);
    }
    let widest = entries.iter().map(|e| text_size(&e.label, LEGEND_FONT, FontStyle::Normal).0).max().unwrap_or(0);
    let column = SAMPLE + SAMPLE_GAP + widest + COLUMN_GAP;
    let cols = (width / column.max(1)).clamp(1, 3).min(entries.len() as u32);
    let rows = (entries.len() as u32).div_ceil(cols);
    (cols, rows, rows * ROW + 2 * LEGEND_PAD)
}

/// Draws `entries` in `cols` columns, column-major, from the top-left of `area` (indented by
/// `left` pixels, the plot's label area).
pub(super) fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, entries: &[Entry], cols: u32, left: i32) -> DrawResult<(), DB> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, _) = area.dim_in_pixel();
    let rows = (entries.len() as u32).div_ceil(cols);
    let column = (w.saturating_sub(left as u32)) / cols;
    let style = TextStyle::from((FONT, LEGEND_FONT).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, entry) in entries.iter().enumerate() {
        let (col, row) = (k as u32 / rows, k as u32 % rows);
        let x = left + (col * column) as i32;
        let y = (LEGEND_PAD + row * ROW + ROW / 2) as i32;
        sample(area, &entry.look, (x, y))?;
        area.draw_text(&entry.label, &style, (x + (SAMPLE + SAMPLE_GAP) as i32, y))?;
    }
    Ok(())
}

/// The legend sample of `look`: a line SAMPLE px long with the marker in its middle.
pub(super) fn sample<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, look: &Look, (x, y): (i32, i32)) -> DrawResult<(), DB> {
    if let Some(line) = look.line_element(vec![(x, y), (x + SAMPLE as i32, y)]) {
        area.draw(&line)?;
    }
    area.draw(&MarkerElement { at: (x + SAMPLE as i32 / 2, y), marker: look.marker, color: look.color, size: MARKER_SIZE })
}
