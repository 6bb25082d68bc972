//! One figure value: what a study's `figures` part returns. [`Figure::write`] draws it as
//! PNG and SVG with the drawing library of the core (`flipmhd::output::figures`) and writes
//! the data behind it as CSV, in one call.

use super::table::Table;
use flipmhd::output::atomic::write_atomic;
use flipmhd::output::figures::{LinePlot, MapFigure, Series};
use std::path::Path;

/// A figure and the data behind it.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem in the study folder: `<stem>.png`, `<stem>.svg`, `<stem>.csv`.
    pub stem: String,
    kind: Kind,
}

#[derive(Clone, Debug)]
enum Kind {
    /// An x-y plot and the CSV column prefix of each series' data.
    Line { plot: LinePlot, columns: Vec<String> },
    /// A row of maps on quadrilateral meshes.
    Map(MapFigure),
}

impl Figure {
    /// An x-y plot: `plot` (title and axes, e.g. `LinePlot::new(title, x, y)`, without series)
    /// with `series` added, each with the CSV column prefix of its data: `<column>_x`,
    /// `<column>_y`.
    pub fn line(stem: impl Into<String>, plot: LinePlot, series: Vec<(&str, Series)>) -> Figure {
        let columns = series.iter().map(|(c, _)| c.to_string()).collect();
        let plot = plot.with_series(series.into_iter().map(|(_, s)| s));
        Figure { stem: stem.into(), kind: Kind::Line { plot, columns } }
    }

    /// A row of map panels; the CSV holds every panel's cell centres and values.
    pub fn map(stem: impl Into<String>, figure: MapFigure) -> Figure {
        Figure { stem: stem.into(), kind: Kind::Map(figure) }
    }

    /// The data behind the figure as a table: for a line plot the columns `<name>_x`,
    /// `<name>_y` of each series, and `<name>_y_se` for a series with error bars (padded with
    /// NaN); for maps one row per cell (panel, x, y, value at the cell centre).
    pub fn data(&self) -> Table {
        match &self.kind {
            Kind::Line { plot, columns } => {
                let series = plot.all_series();
                let header = columns.iter().zip(series).flat_map(|(n, s)| {
                    let se = s.y_errors().map(|_| format!("{n}_y_se"));
                    [format!("{n}_x"), format!("{n}_y")].into_iter().chain(se)
                });
                let len = series.iter().map(|s| s.data().len()).max().unwrap_or(0);
                (0..len).fold(Table::new(header), |t, k| {
                    let row: Vec<f64> = series
                        .iter()
                        .flat_map(|s| {
                            let (x, y) = s.data().get(k).copied().unwrap_or((f64::NAN, f64::NAN));
                            let se = s.y_errors().map(|e| e.get(k).copied().unwrap_or(f64::NAN));
                            [x, y].into_iter().chain(se)
                        })
                        .collect();
                    t.numbers(&row)
                })
            }
            Kind::Map(figure) => {
                let mut t = Table::new(["panel", "x", "y", "value"]);
                for (k, p) in figure.panels().iter().enumerate() {
                    for (c, q) in p.quads().iter().enumerate() {
                        let x = q.iter().map(|v| v[0]).sum::<f64>() / 4.0;
                        let y = q.iter().map(|v| v[1]).sum::<f64>() / 4.0;
                        let v = p.field_values().map_or(f64::NAN, |(v, _)| v[c]);
                        t = t.numbers(&[k as f64, x, y, v]);
                    }
                }
                t
            }
        }
    }

    /// Draw `<stem>.png` and `<stem>.svg` into `dir` and write `<stem>.csv` beside them.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        let stem = dir.join(&self.stem);
        match &self.kind {
            Kind::Line { plot, .. } => plot.write(&stem)?,
            Kind::Map(figure) => figure.write(&stem)?,
        }
        write_atomic(&dir.join(format!("{}.csv", self.stem)), self.data().csv()?.as_bytes())
    }
}

/// Points (x, y, se) of a fitted quantity, split as figures must show them (issue 11): the
/// measurements (|y| at least twice se) with their errors, for a series with error bars (NaN
/// where a point is a bound, so that a line breaks there), and the upper bounds |y| + 2 se of
/// the others, for a series of bound markers (`Series::upper_bounds`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Measured {
    pub points: Vec<(f64, f64)>,
    pub errors: Vec<f64>,
    pub upper_bounds: Vec<(f64, f64)>,
}

impl Measured {
    pub fn new(points: impl IntoIterator<Item = (f64, f64, f64)>) -> Measured {
        let mut m = Measured::default();
        for (x, y, se) in points {
            if y.is_finite() && se.is_finite() && y.abs() < 2.0 * se {
                m.points.push((x, f64::NAN));
                m.errors.push(f64::NAN);
                m.upper_bounds.push((x, y.abs() + 2.0 * se));
            } else {
                m.points.push((x, y));
                m.errors.push(se);
            }
        }
        m
    }

    /// Is there any measurement to draw?
    pub fn any_measured(&self) -> bool {
        self.points.iter().any(|p| p.1.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flipmhd::output::figures::Axis;

    #[test]
    fn a_line_figure_writes_png_svg_and_its_data() {
        let dir = std::env::temp_dir().join(format!("flipmhd-figure-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fig = Figure::line(
            "f",
            LinePlot::new("", Axis::linear("t (s)"), Axis::linear("y (m)")),
            vec![("a", Series::new("a", vec![(0.0, 1.0), (1.0, 2.0)])), ("b", Series::points("b", vec![(0.5, 3.0)]).errors(vec![0.5]))],
        );
        fig.write(&dir).unwrap();
        assert!(dir.join("f.png").is_file() && dir.join("f.svg").is_file());
        assert_eq!(
            std::fs::read_to_string(dir.join("f.csv")).unwrap(),
            "a_x,a_y,b_x,b_y,b_y_se\n0e0,1e0,5e-1,3e0,5e-1\n1e0,2e0,NaN,NaN,NaN\n"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn points_below_twice_their_error_become_upper_bounds() {
        let m = Measured::new([(1.0, 0.25, 0.006), (2.0, 0.0094, 0.04), (3.0, f64::NAN, f64::NAN)]);
        assert_eq!(m.points[0], (1.0, 0.25));
        assert!(m.points[1].1.is_nan() && m.errors[1].is_nan() && m.points[2].1.is_nan());
        assert_eq!(m.upper_bounds, vec![(2.0, 0.0094 + 0.08)]);
        assert!(m.any_measured() && !Measured::new([(1.0, 0.0, 1.0)]).any_measured());
    }
}
