//! Correlation: each parameter against each objective and success, as one
//! heat map on a fixed [−1, 1] scale, with the parameters chosen for the next
//! experiment marked (★ and an outline).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ReportError;
use crate::colormap::Colormap;
use crate::data::{Correlation, Report};
use crate::figure::{self, Figure, Plot};
use crate::heatmap::{self, HeatMap};
use crate::style::{TITLE_SIZE, text};

pub(crate) fn figures(report: &Report, dir: &Path) -> Result<Vec<Figure>, ReportError> {
    let Some(correlation) = &report.correlation else { return Ok(Vec::new()) };
    if correlation.parameters.is_empty() || correlation.columns.is_empty() {
        return Ok(Vec::new());
    }
    let caption = format!(
        "{} correlation of each parameter with each objective and with success. {} ★ and a black outline \
         mark the parameters chosen for the next experiment.",
        correlation.method, correlation.basis
    );
    Ok(vec![figure::render(
        &CorrelationPlot::new(correlation),
        dir,
        "correlation",
        "Correlation",
        &caption,
    )?])
}

struct CorrelationPlot<'a> {
    data: &'a Correlation,
    /// Parameter names with the chosen ones starred.
    rows: Vec<String>,
}

impl<'a> CorrelationPlot<'a> {
    fn new(data: &'a Correlation) -> Self {
        let rows = data
            .parameters
            .iter()
            .enumerate()
            .map(|(i, p)| {
                if data.chosen.get(i).copied().unwrap_or(false) {
                    format!("★ {p}")
                } else {
                    p.clone()
                }
            })
            .collect();
        CorrelationPlot { data, rows }
    }
}

fn coefficient(v: f64) -> String {
    format!("{v:.2}")
}

impl Plot for CorrelationPlot<'_> {
    fn size(&self) -> (u32, u32) {
        let width =
            heatmap::label_width(&self.rows) + 28 + 110 * self.data.columns.len() as u32 + 150;
        (width.max(600), 200 + 44 * self.rows.len() as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let root = root.titled(
            &format!("{} correlation: parameters × objectives", self.data.method),
            text(TITLE_SIZE),
        )?;
        HeatMap {
            title: "",
            rows: &self.rows,
            columns: &self.data.columns,
            row_title: "parameter",
            column_title: "objective / success",
            values: &self.data.values,
            map: Colormap::Cividis,
            range: Some((-1.0, 1.0)),
            bright_is_high: true,
            format: coefficient,
            marked_rows: &self.data.chosen,
        }
        .draw(&root)
    }
}
