//! Sensitivity: how each context's front fares in every tested context, as
//! four heat maps (success rate, successes, best speed, best torque), rows =
//! the front's context, columns = the tested context.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ReportError;
use crate::colormap::Colormap;
use crate::data::{Report, Sensitivity};
use crate::figure::{self, Figure, Plot};
use crate::heatmap::{self, HeatMap};
use crate::style::{self, TITLE_SIZE, text};

pub(crate) fn figures(report: &Report, dir: &Path) -> Result<Vec<Figure>, ReportError> {
    let Some(sensitivity) = &report.sensitivity else { return Ok(Vec::new()) };
    if sensitivity.front_contexts.is_empty() || sensitivity.tested_contexts.is_empty() {
        return Ok(Vec::new());
    }
    let caption = format!(
        "Each front's solutions (row: the context the front was explored in) re-tested in each context \
         (column). Success rate and number of successes over the front; best {} and best {} over its \
         successful solutions. Brighter is better in every panel; – marks no successful solution.",
        sensitivity.speed.feature, sensitivity.torque.feature
    );
    Ok(vec![figure::render(
        &SensitivityPlot { data: sensitivity },
        dir,
        "sensitivity",
        "Sensitivity",
        &caption,
    )?])
}

struct SensitivityPlot<'a> {
    data: &'a Sensitivity,
}

const CELL_WIDTH: u32 = 96;
const CELL_HEIGHT: u32 = 52;

fn count(v: f64) -> String {
    format!("{}", v.round() as i64)
}

fn percent(v: f64) -> String {
    format!("{:.0}%", v * 100.0)
}

impl Plot for SensitivityPlot<'_> {
    fn size(&self) -> (u32, u32) {
        let d = self.data;
        let panel_width = heatmap::label_width(&d.front_contexts)
            + 28
            + CELL_WIDTH * d.tested_contexts.len() as u32
            + 150;
        let panel_height = 140 + CELL_HEIGHT * d.front_contexts.len() as u32;
        (2 * panel_width.max(420), 60 + 2 * panel_height.max(300))
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let d = self.data;
        let root = root.titled("Sensitivity of the fronts to the context", text(TITLE_SIZE))?;
        let panels = root.split_evenly((2, 2));
        let speed_title = format!("best {}", d.speed.label());
        let torque_title = format!("best {}", d.torque.label());
        // (title, cells, colour range, brighter is higher, cell text)
        type Panel<'a> =
            (&'a str, &'a [Vec<Option<f64>>], Option<(f64, f64)>, bool, fn(f64) -> String);
        let maps: [Panel; 4] = [
            ("success rate", &d.success_rate, Some((0.0, 1.0)), true, percent),
            ("successful solutions", &d.successes, None, true, count),
            (&speed_title, &d.best_speed, None, d.speed.maximize, style::number),
            (&torque_title, &d.best_torque, None, d.torque.maximize, style::number),
        ];
        for (panel, (title, values, range, bright_is_high, format)) in panels.iter().zip(maps) {
            HeatMap {
                title,
                rows: &d.front_contexts,
                columns: &d.tested_contexts,
                row_title: "front explored in",
                column_title: "tested in",
                values,
                map: Colormap::Viridis,
                range,
                bright_is_high,
                format,
                marked_rows: &[],
            }
            .draw(panel)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_texts() {
        assert_eq!(percent(0.755), "76%");
        assert_eq!(percent(1.0), "100%");
        assert_eq!(count(12.0), "12");
    }
}
