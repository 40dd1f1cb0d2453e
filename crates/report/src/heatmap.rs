//! A labelled matrix drawn as coloured cells with each value printed in its
//! cell (so no value has to be read off the colour), a colour bar, and
//! optionally some rows marked. Used by the sensitivity and correlation
//! figures.

use plotters::coord::Shift;
use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::colormap::{self, Colormap};
use crate::style::{self, AXIS, CELL_SIZE, LABEL_SIZE, MISSING, PANEL_TITLE_SIZE, TICK_SIZE, text};

pub(crate) struct HeatMap<'a> {
    pub title: &'a str,
    /// Top to bottom.
    pub rows: &'a [String],
    /// Left to right.
    pub columns: &'a [String],
    pub row_title: &'a str,
    pub column_title: &'a str,
    /// `[row][column]`.
    pub values: &'a [Vec<Option<f64>>],
    pub map: Colormap,
    /// Colour range; `None`: the data's own.
    pub range: Option<(f64, f64)>,
    /// Light colours for low values when false (lower is better).
    pub bright_is_high: bool,
    pub format: fn(f64) -> String,
    /// Rows drawn with a heavy outline (e.g. chosen parameters).
    pub marked_rows: &'a [bool],
}

/// `n` cells on an axis. plotters' integer ranges are inclusive when
/// segmented, so 0..n−1 gives n segments (callers never pass 0).
fn segments(
    n: usize,
) -> plotters::coord::ranged1d::SegmentedCoord<plotters::coord::types::RangedCoordusize> {
    (0..n.saturating_sub(1)).into_segmented()
}

/// Pixel width a label column needs for `labels` at the tick size.
pub(crate) fn label_width(labels: &[String]) -> u32 {
    // DejaVu Sans averages ~0.6 em per character.
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(1) as f64;
    (longest * TICK_SIZE as f64 * 0.62 + 24.0) as u32
}

impl HeatMap<'_> {
    fn value_range(&self) -> (f64, f64) {
        if let Some(range) = self.range {
            return range;
        }
        let values = self.values.iter().flatten().filter_map(|v| *v).filter(|v| v.is_finite());
        let (low, high) =
            values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        if !low.is_finite() { (0.0, 1.0) } else { (low, high) }
    }

    /// Position of `v` on the colour map, in [0, 1].
    fn shade(&self, v: f64) -> f64 {
        let (low, high) = self.value_range();
        let t = if high > low { (v - low) / (high - low) } else { 0.5 };
        if self.bright_is_high { t } else { 1.0 - t }
    }

    pub(crate) fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (width, _) = area.dim_in_pixel();
        let (matrix_area, bar_area) = area.split_horizontally(width.saturating_sub(110));
        let (n_rows, n_columns) = (self.rows.len(), self.columns.len());
        let mut chart = ChartBuilder::on(&matrix_area)
            .caption(self.title, text(PANEL_TITLE_SIZE))
            .margin(10)
            .x_label_area_size(58)
            .y_label_area_size(label_width(self.rows) + 28)
            .build_cartesian_2d(segments(n_columns), segments(n_rows))?;
        let rows = self.rows;
        let columns = self.columns;
        // Row 0 at the top: the y axis counts upwards.
        let row_at = move |y: usize| n_rows - 1 - y;
        chart
            .configure_mesh()
            .disable_mesh()
            .axis_style(AXIS)
            .x_desc(self.column_title)
            .y_desc(self.row_title)
            .x_labels(n_columns)
            .y_labels(n_rows)
            .x_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) if *i < n_columns => columns[*i].clone(),
                _ => String::new(),
            })
            .y_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) if *i < n_rows => rows[row_at(*i)].clone(),
                _ => String::new(),
            })
            .label_style(text(TICK_SIZE))
            .axis_desc_style(text(LABEL_SIZE))
            .draw()?;

        let centred = Pos::new(HPos::Center, VPos::Center);
        for (r, row) in self.values.iter().enumerate().take(n_rows) {
            let y = row_at(r);
            for (c, value) in row.iter().enumerate().take(n_columns) {
                let corners = [
                    (SegmentValue::Exact(c), SegmentValue::Exact(y + 1)),
                    (SegmentValue::Exact(c + 1), SegmentValue::Exact(y)),
                ];
                let (fill, label) = match value {
                    Some(v) if v.is_finite() => (self.map.color(self.shade(*v)), (self.format)(*v)),
                    _ => (MISSING, "–".to_string()),
                };
                chart.draw_series([
                    Rectangle::new(corners.clone(), fill.filled()),
                    Rectangle::new(corners, WHITE.stroke_width(2)),
                ])?;
                let style = style::colored_text(CELL_SIZE, colormap::text_on(fill)).pos(centred);
                chart.draw_series([Text::new(
                    label,
                    (SegmentValue::CenterOf(c), SegmentValue::CenterOf(y)),
                    style,
                )])?;
            }
            if self.marked_rows.get(r).copied().unwrap_or(false) {
                let corners = [
                    (SegmentValue::Exact(0), SegmentValue::Exact(y + 1)),
                    (SegmentValue::Exact(n_columns), SegmentValue::Exact(y)),
                ];
                chart.draw_series([Rectangle::new(corners, BLACK.stroke_width(3))])?;
            }
        }
        self.colour_bar(&bar_area)
    }

    fn colour_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (low, high) = self.value_range();
        let (low, high) = if high > low { (low, high) } else { (low - 0.5, high + 0.5) };
        let mut bar = ChartBuilder::on(area)
            .margin_top(50)
            .margin_bottom(68)
            .margin_right(10)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, low..high)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .axis_style(AXIS)
            .y_labels(6)
            .y_label_formatter(&|v| style::tick(*v, high - low))
            .label_style(text(TICK_SIZE))
            .draw()?;
        const STEPS: usize = 64;
        let step = (high - low) / STEPS as f64;
        bar.draw_series((0..STEPS).map(|i| {
            let v = low + step * i as f64;
            Rectangle::new(
                [(0.0, v), (1.0, v + step)],
                self.map.color(self.shade(v + step / 2.0)).filled(),
            )
        }))?;
        Ok(())
    }
}
