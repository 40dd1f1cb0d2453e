//! Shared look of the figures: text sizes, category markers and colours.
//! Categories (contexts, approaches) differ by marker shape as well as by
//! colour, so they stay apart in grey and for colour-blind readers.

use plotters::chart::SeriesAnno;
use plotters::coord::types::RangedCoordf64;
use plotters::element::{EmptyElement, Polygon};
use plotters::prelude::*;

use crate::colormap::Colormap;
use crate::font::FAMILY;

pub(crate) const TITLE_SIZE: u32 = 26;
pub(crate) const PANEL_TITLE_SIZE: u32 = 21;
pub(crate) const LABEL_SIZE: u32 = 19;
pub(crate) const TICK_SIZE: u32 = 16;
pub(crate) const CELL_SIZE: u32 = 17;

pub(crate) fn text(size: u32) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&BLACK)
}

pub(crate) fn colored_text(size: u32, color: RGBColor) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&color)
}

/// Light grid lines that do not compete with the data.
pub(crate) const GRID: RGBColor = RGBColor(225, 225, 225);
pub(crate) const AXIS: RGBColor = RGBColor(90, 90, 90);
/// Grey for "no value" cells and reference marks.
pub(crate) const MISSING: RGBColor = RGBColor(200, 200, 200);

/// The palette for categories.
pub(crate) const CATEGORY_MAP: Colormap = Colormap::Viridis;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Marker {
    Circle,
    Triangle,
    Square,
    Diamond,
    Cross,
    InvertedTriangle,
}

const MARKERS: [Marker; 6] = [
    Marker::Circle,
    Marker::Triangle,
    Marker::Square,
    Marker::Diamond,
    Marker::Cross,
    Marker::InvertedTriangle,
];

/// The marker of the `i`-th category (cycles after six).
pub(crate) fn marker_of(i: usize) -> Marker {
    MARKERS[i % MARKERS.len()]
}

/// Draws filled markers of about `size` pixels radius at `points`. Every
/// shape is one polygon, so a series can choose its shape at run time
/// (plotters' `DynElement` would need a `'static` backend).
pub(crate) fn draw_markers<'c, 'b, DB: DrawingBackend>(
    chart: &'b mut XyChart<'c, DB>,
    points: impl IntoIterator<Item = (f64, f64)>,
    kind: Marker,
    size: i32,
    style: ShapeStyle,
) -> Result<&'b mut SeriesAnno<'c, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let shape = outline(kind, size);
    chart.draw_series(
        points
            .into_iter()
            .map(|at| EmptyElement::at(at) + Polygon::new(shape.clone(), style.filled())),
    )
}

/// The same marker at a pixel position (legends).
pub(crate) fn pixel_marker(
    kind: Marker,
    (x, y): (i32, i32),
    size: i32,
    style: ShapeStyle,
) -> Polygon<(i32, i32)> {
    Polygon::new(
        outline(kind, size).into_iter().map(|(dx, dy)| (x + dx, y + dy)).collect::<Vec<_>>(),
        style.filled(),
    )
}

/// The marker's outline around (0, 0), in pixels (y down).
fn outline(kind: Marker, s: i32) -> Vec<(i32, i32)> {
    let round = |x: f64| x.round() as i32;
    match kind {
        Marker::Circle => (0..16)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 16.0;
                (round(s as f64 * a.cos()), round(s as f64 * a.sin()))
            })
            .collect(),
        Marker::Triangle => vec![(0, -s - 1), (s + 1, s * 2 / 3), (-s - 1, s * 2 / 3)],
        Marker::InvertedTriangle => vec![(-s - 1, -s * 2 / 3), (s + 1, -s * 2 / 3), (0, s + 1)],
        Marker::Square => {
            let h = s * 4 / 5;
            vec![(-h, -h), (h, -h), (h, h), (-h, h)]
        }
        Marker::Diamond => vec![(0, -s - 1), (s + 1, 0), (0, s + 1), (-s - 1, 0)],
        // An X of two bars, `w` pixels thick.
        Marker::Cross => {
            let w = (s / 3).max(1);
            vec![
                (-s, -s + w),
                (-s + w, -s),
                (0, -w),
                (s - w, -s),
                (s, -s + w),
                (w, 0),
                (s, s - w),
                (s - w, s),
                (0, w),
                (-s + w, s),
                (-s, s - w),
                (-w, 0),
            ]
        }
    }
}

/// The chart type every x–y figure uses.
pub(crate) type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A range that shows `values` with a margin; a single value or none gets
/// a unit-wide window so the axis still has ticks.
pub(crate) fn padded_range(values: impl IntoIterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        low = low.min(v);
        high = high.max(v);
    }
    if !low.is_finite() {
        return 0.0..1.0;
    }
    let span = high - low;
    if span <= f64::EPSILON * low.abs().max(1.0) {
        let half = if low == 0.0 { 0.5 } else { low.abs() * 0.1 };
        return (low - half)..(high + half);
    }
    (low - 0.06 * span)..(high + 0.06 * span)
}

/// A number for an axis tick or a cell: few significant digits, no
/// trailing zeros, scientific notation for very large or small magnitudes.
pub(crate) fn number(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs();
    if !(1e-3..1e5).contains(&magnitude) {
        return format!("{x:.2e}");
    }
    let decimals = (3 - magnitude.log10().floor() as i32 - 1).clamp(0, 4) as usize;
    let text = format!("{x:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// A tick label on an axis spanning `span`: plotters places ticks at
/// start + k·step, so zero can come out as ±1e-17.
pub(crate) fn tick(v: f64, span: f64) -> String {
    number(if v.abs() < 1e-9 * span { 0.0 } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tick_at_zero_off_by_rounding_is_zero() {
        assert_eq!(tick(-0.15 + 3.0 * 0.05, 0.2), "0");
        assert_eq!(tick(0.05, 0.2), "0.05");
        assert_eq!(tick(2e-12, 1e-11), "2.00e-12");
    }

    #[test]
    fn numbers_are_short_and_keep_three_significant_digits() {
        assert_eq!(number(0.0), "0");
        assert_eq!(number(0.15882), "0.159");
        assert_eq!(number(4.0958), "4.1");
        assert_eq!(number(81.91), "81.9");
        assert_eq!(number(12.0), "12");
        assert_eq!(number(99999.0), "99999");
        assert_eq!(number(-0.0075), "-0.0075");
        assert_eq!(number(2.5e-5), "2.50e-5");
    }

    #[test]
    fn ranges_pad_the_data_and_never_collapse() {
        let r = padded_range([1.0, 2.0]);
        assert!(r.start < 1.0 && r.end > 2.0);
        let r = padded_range([3.0]);
        assert!(r.start < 3.0 && r.end > 3.0);
        assert_eq!(padded_range([]), 0.0..1.0);
        assert_eq!(padded_range([f64::NAN]), 0.0..1.0);
        let r = padded_range([0.0, 0.0]);
        assert!(r.start < 0.0 && r.end > 0.0);
    }
}
