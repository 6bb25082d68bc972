//! Axes: what the caller describes ([`Axis`]), the range fitted to the data ([`Span`]) and the
//! plotters coordinate drawn from it ([`Coord`]), which delegates mapping and tick positions
//! to plotters' `RangedCoordf64` and `LogCoord` (`(a..b).log_scale()`).

use std::ops::Range;

use plotters::coord::combinators::{IntoLogRange, LogCoord};
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::data::float::FloatPrettyPrinter;

/// One axis of a [`super::LinePlot`]: its label (quantity and unit), scale and range.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub(super) label: String,
    pub(super) scale: Scale,
    pub(super) fixed: Option<(f64, f64)>,
    /// Series spread sideways by colour ([`Axis::dodged`]).
    pub(super) dodge: bool,
}

/// How values are placed along an axis.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Scale {
    Linear,
    /// Logarithmic; values `<= 0` cannot be drawn.
    Log,
    /// Named cases at 0, 1, 2, ...; ticks carry the names.
    Categories(Vec<String>),
}

impl Axis {
    /// A linear axis; `label` names the quantity and unit, e.g. `"t (code units)"`.
    pub fn linear(label: impl Into<String>) -> Self {
        Self { label: label.into(), scale: Scale::Linear, fixed: None, dodge: false }
    }

    /// A logarithmic axis (plotters' log coordinate). Its fitted range spans the positive data
    /// with a margin of 4 % of their decades; points `<= 0` are left out and counted in the
    /// legend.
    pub fn log(label: impl Into<String>) -> Self {
        Self { label: label.into(), scale: Scale::Log, fixed: None, dodge: false }
    }

    /// A categorical axis: case `k` of `names` sits at x = k, with its name as the tick label
    /// (a stability map's axis names its cases). Series on it are spread sideways by colour,
    /// so that two methods at one case do not hide each other.
    pub fn categories<S: Into<String>>(label: impl Into<String>, names: impl IntoIterator<Item = S>) -> Self {
        Self { label: label.into(), scale: Scale::Categories(names.into_iter().map(Into::into).collect()), fixed: None, dodge: false }
    }

    /// The same axis with the fixed range `[lo, hi]` instead of one fitted to the data. An
    /// empty or non-finite range, or one reaching `<= 0` on a log axis, is ignored.
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.fixed = Some((lo, hi));
        self
    }

    /// The same linear or log axis with the series spread sideways by colour, as on a
    /// categorical axis: where two methods share an x (a case run by both), their markers and
    /// error bars sit side by side instead of over each other. Drawing only: the data, the CSV
    /// and the tick positions keep the true x.
    pub fn dodged(mut self) -> Self {
        self.dodge = true;
        self
    }

    /// `v` moved by `d` along the axis where straight lines are straight (decades on a log
    /// axis); `v` itself for `d = 0`.
    pub(super) fn shift(&self, v: f64, d: f64) -> f64 {
        let log = self.scale == Scale::Log;
        if d == 0.0 {
            v
        } else {
            from_linear(log, to_linear(log, v) + d)
        }
    }

    /// The axis label.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// Whether the axis is logarithmic.
    pub fn is_log(&self) -> bool {
        self.scale == Scale::Log
    }

    /// Whether a value can be placed on this axis (finite, and positive on a log axis).
    pub(super) fn drawable(&self, v: f64) -> bool {
        v.is_finite() && (self.scale != Scale::Log || v > 0.0)
    }

    /// The visible range: the fixed one if usable, else one fitted to `data`.
    pub(super) fn span(&self, data: impl Iterator<Item = f64>) -> Span {
        let log = self.scale == Scale::Log;
        if let Scale::Categories(names) = &self.scale {
            return Span { lo: -0.5, hi: names.len().max(1) as f64 - 0.5, log, names: Some(names.clone()) };
        }
        if let Some((a, b)) = self.fixed {
            let (lo, hi) = (a.min(b), a.max(b));
            if lo < hi && lo.is_finite() && hi.is_finite() && (!log || lo > 0.0) {
                return Span { lo, hi, log, names: None };
            }
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for t in data.filter(|&v| self.drawable(v)).map(|v| to_linear(log, v)) {
            lo = lo.min(t);
            hi = hi.max(t);
        }
        let (lo, hi) = padded(lo, hi, log);
        Span { lo: from_linear(log, lo), hi: from_linear(log, hi), log, names: None }
    }
}

/// The visible range of an axis.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Span {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
    /// Case names of a categorical axis.
    pub names: Option<Vec<String>>,
}

impl Span {
    /// A linear span over [lo, hi].
    pub fn linear(lo: f64, hi: f64) -> Self {
        Self { lo, hi, log: false, names: None }
    }

    /// `v` where straight lines are straight: log10(v) on a log axis (NaN if `v <= 0`).
    pub fn to_linear(&self, v: f64) -> f64 {
        to_linear(self.log, v)
    }

    pub fn value_at(&self, t: f64) -> f64 {
        from_linear(self.log, t)
    }

    /// The range in linear space.
    pub fn linear_bounds(&self) -> (f64, f64) {
        (self.to_linear(self.lo), self.to_linear(self.hi))
    }

    /// The plotters coordinate of this span, labelled with about `labels` ticks.
    pub fn coord(&self, labels: usize) -> Coord {
        let inner = if self.log { Inner::Log((self.lo..self.hi).log_scale().into()) } else { Inner::Linear((self.lo..self.hi).into()) };
        let mut coord = Coord { inner, names: self.names.clone(), step: 1.0, scientific: false };
        let ticks = coord.key_points(labels);
        coord.step = ticks.windows(2).map(|w| (w[1] - w[0]).abs()).fold(f64::INFINITY, f64::min);
        if !coord.step.is_finite() {
            coord.step = (self.hi - self.lo).abs();
        }
        let magnitude = self.lo.abs().max(self.hi.abs());
        coord.scientific = if self.log { self.lo < 1e-2 || self.hi > 1e4 } else { !(1e-2..1e5).contains(&magnitude) };
        coord
    }
}

/// `v` in the linear space of a linear or (`log`) logarithmic axis; NaN if v <= 0 on a log axis.
fn to_linear(log: bool, v: f64) -> f64 {
    match (log, v > 0.0) {
        (false, _) => v,
        (true, true) => v.log10(),
        (true, false) => f64::NAN,
    }
}

fn from_linear(log: bool, t: f64) -> f64 {
    if log {
        10f64.powf(t)
    } else {
        t
    }
}

/// Fraction of the data's span added on each side of a fitted range.
const MARGIN: f64 = 0.04;

/// [lo, hi] (in linear space) widened by [`MARGIN`] of its span; a single value gets a
/// margin of 10 % of itself (a tenth of a decade on a log axis); no data gives (0, 1) or
/// (1, 10) on a log axis.
fn padded(lo: f64, hi: f64, log: bool) -> (f64, f64) {
    if lo > hi {
        // (0, 1) in linear space: 1..10 on a log axis.
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        MARGIN * span
    } else if log {
        0.1
    } else if lo != 0.0 {
        0.1 * lo.abs()
    } else {
        0.5
    };
    (lo - pad, hi + pad)
}

/// A plotters coordinate for one axis: plotters' linear or log coordinate does the mapping
/// and (where it gives any) the tick positions; categorical axes put a tick on every case.
pub(super) struct Coord {
    inner: Inner,
    names: Option<Vec<String>>,
    /// Smallest spacing of the labelled ticks, for the number of decimals of a label.
    step: f64,
    /// Whether every label is in scientific notation (one notation per axis: plotters'
    /// printer chooses per value, which put 0.001 beside 5e-4 on one axis).
    scientific: bool,
}

enum Inner {
    Linear(RangedCoordf64),
    Log(LogCoord<f64>),
}

impl Ranged for Coord {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        match &self.inner {
            Inner::Linear(c) => c.map(value, limit),
            // plotters maps v <= 0 to an undefined pixel; such points are never drawn.
            Inner::Log(c) => c.map(value, limit),
        }
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if let Some(names) = &self.names {
            return (0..names.len()).map(|k| k as f64).collect();
        }
        match &self.inner {
            Inner::Linear(c) => c.key_points(hint),
            Inner::Log(c) => {
                let range = c.range();
                if range.end <= range.start * FEW_DECADES {
                    let finer = sub_decade_key_points(range.start, range.end, hint.max_num_points());
                    if finer.len() >= 2 {
                        return finer;
                    }
                }
                c.key_points(hint)
            }
        }
    }

    fn range(&self) -> Range<f64> {
        match &self.inner {
            Inner::Linear(c) => c.range(),
            Inner::Log(c) => c.range(),
        }
    }
}

impl ValueFormatter<f64> for Coord {
    fn format(value: &f64) -> String {
        FloatPrettyPrinter { allow_scientific: true, min_decimal: 0, max_decimal: 6 }.print(*value)
    }

    fn format_ext(&self, value: &f64) -> String {
        if let Some(names) = &self.names {
            let k = value.round();
            return if (value - k).abs() < 1e-9 && k >= 0.0 { names.get(k as usize).cloned().unwrap_or_default() } else { String::new() };
        }
        let v = *value;
        match (&self.inner, self.scientific) {
            (Inner::Log(_), true) => scientific(v, 2),
            (Inner::Log(_), false) => pretty(v, 12),
            (Inner::Linear(_), _) if v.abs() <= self.step * 1e-6 => "0".to_string(),
            (Inner::Linear(_), true) => {
                let magnitude = self.range().start.abs().max(self.range().end.abs());
                let digits = (magnitude.log10().floor() - self.step.log10().floor()).clamp(0.0, 6.0) as usize;
                scientific(v, digits)
            }
            (Inner::Linear(_), false) => pretty(v, (1.0 - self.step.log10().floor()).clamp(0.0, 15.0) as i32),
        }
    }
}

/// plotters' float printer in fixed notation: the shortest form within 10^-`max_decimal`
/// (plotters' own f64 label keeps at most 5 decimals, so 1e-6 prints as "0.0", and always one,
/// "1.0").
fn pretty(v: f64, max_decimal: i32) -> String {
    FloatPrettyPrinter { allow_scientific: false, min_decimal: 0, max_decimal }.print(v)
}

/// `v` as `m e k` with at most `digits` decimals of the mantissa, trailing zeros dropped
/// ("1.5e-3", "1e0"). plotters has no scientific-only printer.
fn scientific(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$e}");
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
        _ => s,
    }
}

/// A log axis spanning at most this ratio (two and a half decades) gets the ticks of
/// [`sub_decade_key_points`]: plotters gives powers of ten, or 1..9 multiples from the top
/// down as far as its tick budget goes, so an axis over one or two decades had two labels, or
/// none over its lower part (galilean's error_vs_wall_time had none below 0.1).
const FEW_DECADES: f64 = 300.0;

/// The fewest ticks [`sub_decade_key_points`] takes from a set of multiples.
const MIN_LOG_TICKS: usize = 4;

/// Ticks of a log axis over a range of a decade or two: 1-2-5 or 1..9 multiples of powers of
/// ten inside [lo, hi] (the first set with at least [`MIN_LOG_TICKS`] and at most
/// `max_points`), else evenly spaced ticks. plotters' `LogCoord` gives no tick inside a decade
/// (0.3..0.9 has none; see the test `plotters_log_coord_has_no_ticks_inside_a_decade`).
fn sub_decade_key_points(lo: f64, hi: f64, max_points: usize) -> Vec<f64> {
    let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let in_range = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
    for mantissas in [&[1.0, 2.0, 5.0][..], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]] {
        let ticks: Vec<f64> = (a..=b).flat_map(|k| mantissas.iter().map(move |m| times_pow10(*m, k))).filter(in_range).collect();
        if ticks.len() >= MIN_LOG_TICKS && ticks.len() <= max_points.max(MIN_LOG_TICKS) {
            return ticks;
        }
    }
    RangedCoordf64::from(lo..hi).key_points(max_points)
}

/// m 10^k, correctly rounded for small integers m and |k| <= 22 (so `times_pow10(3.0, -1) == 0.3`).
fn times_pow10(m: f64, k: i32) -> f64 {
    if k >= 0 {
        m * 10f64.powi(k)
    } else {
        m / 10f64.powi(-k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decades(s: &Span) -> f64 {
        (s.hi / s.lo).log10()
    }

    #[test]
    fn log_range_from_data_spans_the_data_decades_plus_at_most_one() {
        // 1e-16 .. 1e-7 (9 decades), with a zero and a negative value that cannot be drawn.
        let data = [1e-16, 3e-12, 1e-7, 0.0, -1.0, f64::NAN];
        let span = Axis::log("drift").span(data.into_iter());
        assert!(span.lo < 1e-16 && span.lo > 1e-17, "{span:?}");
        assert!(span.hi > 1e-7 && span.hi < 1e-6, "{span:?}");
        assert!(decades(&span) > 9.0 && decades(&span) <= 10.0, "{} decades", decades(&span));
        // A single value: one fifth of a decade around it.
        let one = Axis::log("e").span([5e-3].into_iter());
        assert!((decades(&one) - 0.2).abs() < 1e-12 && one.lo < 5e-3 && one.hi > 5e-3, "{one:?}");
    }

    #[test]
    fn linear_range_fits_data_with_margin_and_fixed_range_wins() {
        let x = Axis::linear("x").span([1.0, 3.0].into_iter());
        assert!((x.lo - 0.92).abs() < 1e-12 && (x.hi - 3.08).abs() < 1e-12, "{x:?}");
        let fixed = Axis::linear("x").range(2.0, 0.0).span([5.0].into_iter());
        assert_eq!((fixed.lo, fixed.hi), (0.0, 2.0));
        let bad_log = Axis::log("x").range(0.0, 1.0).span([2.0, 20.0].into_iter());
        assert!(bad_log.lo > 1.0 && bad_log.hi < 30.0, "a non-positive fixed range is ignored: {bad_log:?}");
        let empty = Axis::linear("x").span(std::iter::empty());
        assert!(empty.lo < empty.hi);
    }

    #[test]
    fn categories_put_one_named_tick_on_each_case() {
        let span = Axis::categories("case", ["low Mach", "low beta", "RT"]).span([7.0].into_iter());
        assert_eq!((span.lo, span.hi), (-0.5, 2.5));
        let coord = span.coord(10);
        assert_eq!(coord.key_points(10), vec![0.0, 1.0, 2.0]);
        assert_eq!(coord.format_ext(&1.0), "low beta");
        assert_eq!(coord.format_ext(&1.3), "");
    }

    #[test]
    fn plotters_log_coord_has_no_ticks_inside_a_decade() {
        // The reason for `sub_decade_key_points`: if plotters starts giving ticks here, drop it.
        let plotters: LogCoord<f64> = (0.3..0.9).log_scale().into();
        assert!(plotters.key_points(10).is_empty());
        let ticks = Span { lo: 0.3, hi: 0.9, log: true, names: None }.coord(10).key_points(10);
        assert_eq!(ticks, vec![0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]);
        let ticks = Span { lo: 0.25, hi: 0.9, log: true, names: None }.coord(10).key_points(10);
        assert!(ticks.len() >= 2 && ticks.iter().all(|t| (0.25..=0.9).contains(t)), "{ticks:?}");
    }

    #[test]
    fn log_axes_over_a_decade_or_two_get_at_least_four_ticks() {
        // plotters alone: 1e-8 and 1e-7 on the first, 0.05 and 0.1 on the second.
        for (lo, hi) in [(5e-9, 8e-7), (0.03, 0.17), (28.0, 290.0), (0.018, 1.1)] {
            let ticks = Span { lo, hi, log: true, names: None }.coord(10).key_points(10);
            assert!(ticks.len() >= MIN_LOG_TICKS && ticks.len() <= 10, "{lo}..{hi}: {ticks:?}");
            assert!(ticks.iter().all(|t| *t >= lo && *t <= hi), "{lo}..{hi}: {ticks:?}");
        }
        let ticks = Span { lo: 5e-9, hi: 8e-7, log: true, names: None }.coord(10).key_points(10);
        assert_eq!(ticks, vec![5e-9, 1e-8, 2e-8, 5e-8, 1e-7, 2e-7, 5e-7]);
        // The whole range is labelled, not its top decade only.
        let ticks = Span { lo: 0.018, hi: 1.1, log: true, names: None }.coord(10).key_points(10);
        assert_eq!(ticks, vec![0.02, 0.05, 0.1, 0.2, 0.5, 1.0]);
    }

    #[test]
    fn log_ticks_over_many_decades_are_powers_of_ten_from_plotters() {
        let coord = Span { lo: 1e-16, hi: 1.0, log: true, names: None }.coord(10);
        let ticks = coord.key_points(10);
        assert!(ticks.len() >= 5 && ticks.len() <= 10, "{ticks:?}");
        for t in &ticks {
            let e = t.log10();
            assert!((e - e.round()).abs() < 1e-9, "{t} is not a power of ten");
        }
        assert_eq!(coord.format_ext(&1e-16), "1e-16");
        assert_eq!(coord.format_ext(&0.01), "1e-2", "one notation on the whole axis");
        let narrow = Span { lo: 0.05, hi: 20.0, log: true, names: None }.coord(10);
        assert_eq!((narrow.format_ext(&0.1), narrow.format_ext(&10.0)), ("0.1".to_string(), "10".to_string()));
    }

    #[test]
    fn linear_tick_labels_are_short() {
        let coord = Span { lo: 0.0, hi: 1.0, log: false, names: None }.coord(10);
        assert_eq!(coord.format_ext(&0.30000000000000004), "0.3");
        assert_eq!(coord.format_ext(&1.0), "1");
        let coord = Span { lo: -1.0, hi: 1.0, log: false, names: None }.coord(10);
        assert_eq!(coord.format_ext(&1e-17), "0");
        let coord = Span { lo: 0.0, hi: 2.5e-6, log: false, names: None }.coord(10);
        let labels: Vec<String> = coord.key_points(10).iter().map(|t| coord.format_ext(t)).collect();
        assert!(labels.contains(&"1.5e-6".to_string()) && labels.contains(&"2e-6".to_string()), "{labels:?}");
        let coord = Span { lo: -1.6e-3, hi: 1.6e-3, log: false, names: None }.coord(10);
        assert_eq!((coord.format_ext(&1e-3), coord.format_ext(&5e-4)), ("1e-3".to_string(), "5e-4".to_string()));
        let coord = Span { lo: 0.0, hi: 1000.0, log: false, names: None }.coord(10);
        assert_eq!(coord.format_ext(&250.0), "250");
    }
}
