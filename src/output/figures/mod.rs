//! Figures for run outputs and study reports, drawn with plotters.
//!
//! Two kinds of figure, each built from values that cannot be made without their labels and
//! written in one call as `<stem>.png` and `<stem>.svg` (each atomically, see
//! [`super::atomic`]):
//!
//! - [`LinePlot`]: x-y series on linear, logarithmic or categorical [`Axis`] values. Every
//!   [`Series`] gets its own colour, dash and marker (two labelled series that would look the
//!   same are an error), so none hides under another. A run that stopped has no value: a
//!   [`Series::stopped`] entry marks it in a strip above the plot, never at an invented level.
//!   The legend sits under the plot, outside the data. On a log axis, points `<= 0` are not
//!   drawn and their number is given in the series' legend entry.
//! - [`MapFigure`]: a row of [`MapPanel`]s (cell fields on a quadrilateral mesh, mesh edges,
//!   lines, particles) with equal aspect ratio and axis labels. A field is coloured by a
//!   [`ColorScale`] that names the quantity and unit; panels given the same scale share one
//!   colour bar, so panels meant to be compared are compared on one scale.
//!
//! Labels name the quantity and its unit, e.g. `"t (code units)"`, `"y (cells, dx = 1)"`,
//! `"x / R"`; an empty label is an `InvalidInput` error when the figure is written, and no
//! file is touched.
//!
//! ```no_run
//! use flipmhd::output::figures::{Axis, ColorScale, Colormap, Dash, LinePlot, MapFigure, MapPanel, Series};
//! # fn main() -> std::io::Result<()> {
//! # let dir = std::path::Path::new("/tmp");
//! # let (flip, ppm) = (vec![(16.0, 1e-2), (32.0, 5e-3)], vec![(16.0, 2e-2), (32.0, 6e-3)]);
//! LinePlot::new("Contact: error against resolution", Axis::log("cells per transit"), Axis::log("L1 error of B_z (relative)"))
//!     .series(Series::new("FLIP", flip))
//!     .series(Series::new("PPM", ppm).dash(Dash::Dashed))
//!     .series(Series::reference("first order", vec![(16.0, 2e-2), (32.0, 1e-2)]))
//!     .series(Series::stopped("FLIP, 64 cells", vec![64.0]))
//!     .write(&dir.join("convergence"))?;
//!
//! # let quads: Vec<[[f64; 2]; 4]> = vec![[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]];
//! # let (w_flip, w_ppm) = (vec![1.0], vec![-2.0]);
//! let extent = [[0.0, 0.0], [1.0, 1.0]];
//! // One scale for both panels: the union of their ranges, symmetric about 0.
//! let scale = ColorScale::fit(Colormap::Diverging, "vorticity (code units)", [&w_flip[..], &w_ppm[..]]);
//! MapFigure::new("Vorticity at t = 12.5", "x (code units)", "y (code units)")
//!     .panel(MapPanel::new("(a) FLIP", extent).cells(quads.clone()).field(w_flip, &scale))
//!     .panel(MapPanel::new("(b) PPM", extent).cells(quads).field(w_ppm, &scale).mesh())
//!     .write(&dir.join("vorticity"))?;
//! # Ok(())
//! # }
//! ```
//!
//! Output is deterministic: the same data give the same bytes. Text uses the embedded DejaVu
//! Sans, registered once as the family `"sans-serif"`, so no system font is needed. Cells,
//! mesh edges and particles of a map are drawn into one raster image per panel, embedded in
//! the SVG as a PNG (a vector polygon per cell made a 50 x 50 vorticity map 440 kB); axes,
//! text, lines and colour bars stay vectors.

mod axis;
mod clip;
mod color;
mod contour;
mod legend;
mod line;
mod map;

use std::io;
use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;

use super::atomic::{write_atomic, write_with};

pub use axis::Axis;
pub use color::{ColorScale, Colormap};
pub use contour::{contour_lines, levels};
pub use legend::{Dash, Marker};
pub use line::{LinePlot, Series};
pub use map::{MapFigure, MapPanel};

/// Font family used for all text.
const FONT: &str = "sans-serif";

/// The qualitative palette (matplotlib's tab10); colour indices cycle through it. Index 7
/// (grey) is the default of reference lines.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Palette colour `index`, cycling.
fn palette(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// A figure that can be drawn on any plotters backend.
trait Draw {
    /// Size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<(), DB>;
}

/// Writes `figure` as `<stem>.png` and `<stem>.svg`, each atomically. The SVG is drawn
/// in memory first, so a drawing failure leaves both files as they were.
fn save(stem: &Path, figure: &impl Draw) -> io::Result<()> {
    register_fonts();
    let size = figure.size();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        figure.draw(&root).map_err(draw_error)?;
        root.present().map_err(draw_error)?;
    }
    write_with(&with_suffix(stem, "png"), |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        figure.draw(&root).map_err(draw_error)?;
        root.present().map_err(draw_error)
    })?;
    write_atomic(&with_suffix(stem, "svg"), fix_image_mime(svg).as_bytes())
}

/// plotters-svg 0.3.7 writes an embedded raster as `href="data:png;base64,..."`; a data URL
/// needs the full MIME type `image/png`, without which viewers may refuse the image.
fn fix_image_mime(svg: String) -> String {
    const WRONG: &str = "href=\"data:png;base64,";
    if svg.contains(WRONG) {
        svg.replace(WRONG, "href=\"data:image/png;base64,")
    } else {
        svg
    }
}

/// Registers DejaVu Sans as [`FONT`] (once per process).
fn register_fonts() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        let regular = register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let bold = register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
        assert!(regular.is_ok() && bold.is_ok(), "embedded DejaVu Sans must load");
    });
}

/// `stem` with `.ext` appended (a dot already in the stem's name is kept).
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut name = stem.as_os_str().to_owned();
    name.push(".");
    name.push(ext);
    PathBuf::from(name)
}

fn draw_error(err: impl std::fmt::Display) -> io::Error {
    io::Error::other(format!("drawing failed: {err}"))
}

fn invalid_input(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message)
}

/// `Ok` if `label` names something; otherwise the `InvalidInput` error that `what` (e.g.
/// "x axis") of figure `figure` needs a label.
fn require_label(figure: &str, what: &str, label: &str) -> io::Result<()> {
    if label.trim().is_empty() {
        Err(invalid_input(format!("figure '{figure}': the {what} needs a label (quantity and unit)")))
    } else {
        Ok(())
    }
}

/// Width and height in pixels of `text` in [`FONT`] at `size` points, as plotters lays it out.
///
/// The font is looked up only after [`register_fonts`]: a `FontDesc` made before the
/// registration keeps plotters' "font unavailable" for good, and its text was measured by a
/// guess (8 px a character), so a process's first legend came out in one column, later ones in
/// two (rt's table1_convergence was 757 px high alone, 681 px after another study's figures).
fn text_size(text: &str, size: u32, style: FontStyle) -> (u32, u32) {
    register_fonts();
    let font = FontDesc::new(FontFamily::Name(FONT), f64::from(size), style);
    font.box_size(text).expect("DejaVu Sans is registered before any text is measured")
}

/// The largest font size up to `size` at which `text` fits in `width` pixels (at least 11).
fn fitting_size(text: &str, style: FontStyle, size: u32, width: u32) -> u32 {
    (11..=size).rev().find(|&s| text_size(text, s, style).0 <= width).unwrap_or(11)
}

/// Draws a figure title centred in `area`, shrunk to fit its width.
fn draw_title<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, style: FontStyle) -> DrawResult<(), DB> {
    let (w, _) = area.dim_in_pixel();
    let size = fitting_size(text, style, TITLE_FONT, w.saturating_sub(16));
    centered_text(area, text, (FONT, size).into_font().style(style))
}

/// Font size of figure titles.
const TITLE_FONT: u32 = 19;

fn is_finite(p: (f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Draws `text` centred in `area`.
fn centered_text<'a, DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, style: impl Into<TextStyle<'a>>) -> DrawResult<(), DB> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let (w, h) = area.dim_in_pixel();
    let style: TextStyle = style.into();
    let style = style.pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text(text, &style, (w as i32 / 2, h as i32 / 2))
}

#[cfg(test)]
mod test_util {
    use super::with_suffix;
    use std::path::{Path, PathBuf};

    const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

    /// A fresh scratch directory for one test.
    pub fn scratch_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("flipmhd-figures-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Checks both files of a figure and returns the PNG's (width, height).
    pub fn check_outputs(stem: &Path) -> (u32, u32) {
        let png = std::fs::read(with_suffix(stem, "png")).unwrap();
        assert!(png.len() > 1000, "PNG too small: {} bytes", png.len());
        assert_eq!(png[..8], PNG_SIGNATURE);
        let svg = std::fs::read_to_string(with_suffix(stem, "svg")).unwrap();
        assert!(svg.contains("<svg"));
        assert!(svg.trim_end().ends_with("</svg>"));
        let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
        (be(&png[16..20]), be(&png[20..24]))
    }

    /// File names in `dir`, sorted.
    pub fn file_names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        names.sort();
        names
    }

    /// Size in bytes of `<stem>.ext`.
    pub fn file_size(stem: &Path, ext: &str) -> u64 {
        std::fs::metadata(with_suffix(stem, ext)).unwrap().len()
    }
}

#[cfg(test)]
mod tests {
    use super::text_size;
    use plotters::style::FontStyle;

    /// Text is measured with DejaVu Sans's advances, not the 8 px a character of a font that is
    /// missing: "iiii" is narrower than "WWWW" at the same size, and both grow with the size.
    #[test]
    fn text_is_measured_with_the_registered_font() {
        let (narrow, wide) = (text_size("iiii", 13, FontStyle::Normal).0, text_size("WWWW", 13, FontStyle::Normal).0);
        assert!(narrow * 3 < wide, "iiii {narrow} px, WWWW {wide} px");
        assert!(text_size("WWWW", 26, FontStyle::Normal).0 > wide + wide / 2);
    }
}
