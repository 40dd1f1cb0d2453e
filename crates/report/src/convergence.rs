//! Convergence (thesis Figs. 5.3–5.5, 5.9–5.11): per context, the max / mean
//! / min of each objective per generation over the successful trials, and
//! the failed trials per generation.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::data::{ContextConvergence, Objective, Report};
use crate::figure::{self, Figure, Plot};
use crate::legend::{self, Entry, Glyph};
use crate::style::{
    self, AXIS, GRID, LABEL_SIZE, Marker, PANEL_TITLE_SIZE, TICK_SIZE, TITLE_SIZE, XyChart, text,
};
use crate::{ReportError, colormap::Colormap};

/// One figure per context that has generations.
pub(crate) fn figures(report: &Report, dir: &Path) -> Result<Vec<Figure>, ReportError> {
    report
        .convergence
        .iter()
        .enumerate()
        .filter(|(_, context)| !context.generations.is_empty())
        .map(|(i, context)| {
            let plot = ConvergencePlot { context, objectives: &report.objectives };
            let name = format!("convergence-{i}-{}", figure::slug(&context.label));
            let title = format!("Convergence, context {}", context.label);
            let caption = "Per generation: the largest, mean and smallest value of each objective over the \
                           generation's successful trials (the band spans min to max; gaps are generations \
                           without a success), and the number of failed trials.";
            figure::render(&plot, dir, &name, &title, caption)
        })
        .collect()
}

struct ConvergencePlot<'a> {
    context: &'a ContextConvergence,
    objectives: &'a [Objective],
}

/// Max / mean / min: dark to light, each with its own marker, so the three
/// lines stay apart in grey.
const LINES: [(&str, Marker, f64); 3] = [
    ("max", Marker::Triangle, 0.0),
    ("mean", Marker::Circle, 0.42),
    ("min", Marker::InvertedTriangle, 0.72),
];

const PANEL_HEIGHT: u32 = 360;

impl Plot for ConvergencePlot<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, _) = figure::grid(self.objectives.len() + 1, 2);
        (1200, 100 + PANEL_HEIGHT * rows as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let root =
            root.titled(&format!("Convergence, context {}", self.context.label), text(TITLE_SIZE))?;
        // One legend for every panel, above them, so none hides a curve.
        let (legend_area, root) = root.split_vertically(40);
        let entries: Vec<Entry> = LINES
            .iter()
            .map(|&(name, marker, shade)| Entry {
                label: format!("{name} over the successful trials"),
                color: Colormap::Viridis.color(shade),
                glyph: Glyph::Series(marker),
            })
            .collect();
        legend::strip(&legend_area, &entries)?;
        let panels = root.split_evenly(figure::grid(self.objectives.len() + 1, 2));
        for (k, objective) in self.objectives.iter().enumerate() {
            self.objective_panel(&panels[k], k, objective)?;
        }
        self.failure_panel(&panels[self.objectives.len()])
    }
}

impl ConvergencePlot<'_> {
    fn generation_range(&self) -> std::ops::Range<f64> {
        let last = self.context.generations.iter().map(|g| g.generation).max().unwrap_or(0);
        -0.5..last as f64 + 0.5
    }

    fn objective_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        k: usize,
        objective: &Objective,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let better = if objective.maximize { "higher is better" } else { "lower is better" };
        let title = format!("{} ({better})", objective.feature);
        let spreads: Vec<(f64, crate::data::Spread)> = self
            .context
            .generations
            .iter()
            .filter_map(|g| {
                g.objectives.get(k).copied().flatten().map(|s| (g.generation as f64, s))
            })
            .collect();
        if spreads.is_empty() {
            return figure::empty_panel(area, &title, "no successful trial in any generation");
        }
        let y = style::padded_range(spreads.iter().flat_map(|(_, s)| [s.min, s.max]));
        let mut chart = ChartBuilder::on(area)
            .caption(&title, text(PANEL_TITLE_SIZE))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(78)
            .build_cartesian_2d(self.generation_range(), y)?;
        configure(&mut chart, &objective.label())?;

        // The min–max band, one polygon per run of consecutive generations
        // with successes, so a generation without any is a visible gap.
        let band = Colormap::Viridis.color(LINES[1].2).mix(0.15).filled();
        for run in consecutive_runs(&spreads) {
            let upper = run.iter().map(|(g, s)| (*g, s.max));
            let lower = run.iter().rev().map(|(g, s)| (*g, s.min));
            chart.draw_series(std::iter::once(Polygon::new(
                upper.chain(lower).collect::<Vec<_>>(),
                band,
            )))?;
        }
        for (name, marker, shade) in LINES {
            let color = Colormap::Viridis.color(shade);
            let value = |s: &crate::data::Spread| match name {
                "max" => s.max,
                "mean" => s.mean,
                _ => s.min,
            };
            for run in consecutive_runs(&spreads) {
                chart.draw_series(LineSeries::new(
                    run.iter().map(|(g, s)| (*g, value(s))),
                    color.stroke_width(2),
                ))?;
            }
            style::draw_markers(
                &mut chart,
                spreads.iter().map(|(g, s)| (*g, value(s))),
                marker,
                5,
                color.filled(),
            )?;
        }
        Ok(())
    }

    fn failure_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let generations = &self.context.generations;
        let most = generations.iter().map(|g| g.trials).max().unwrap_or(1).max(1) as f64;
        let mut chart = ChartBuilder::on(area)
            .caption("failed trials (falls, explosions, errors)", text(PANEL_TITLE_SIZE))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(78)
            .build_cartesian_2d(self.generation_range(), 0.0..most * 1.12)?;
        configure(&mut chart, &format!("failed trials (of {})", most as usize))?;
        let color = Colormap::Cividis.color(0.25);
        chart.draw_series(generations.iter().map(|g| {
            let x = g.generation as f64;
            Rectangle::new([(x - 0.3, 0.0), (x + 0.3, g.failures as f64)], color.filled())
        }))?;
        // Counts above the bars while they fit.
        if generations.len() <= 40 {
            let style = text(TICK_SIZE).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Bottom,
            ));
            chart.draw_series(generations.iter().map(|g| {
                Text::new(
                    g.failures.to_string(),
                    (g.generation as f64, g.failures as f64 + most * 0.01),
                    style.clone(),
                )
            }))?;
        }
        Ok(())
    }
}

/// Axes shared by the panels: integer generations on x, `y_label` on y.
fn configure<DB: DrawingBackend>(
    chart: &mut XyChart<'_, DB>,
    y_label: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let y = chart.y_range();
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(GRID)
        .axis_style(AXIS)
        .x_desc("generation")
        .y_desc(y_label)
        .x_labels(12)
        .y_labels(8)
        .x_label_formatter(&integer_label)
        .y_label_formatter(&|v| style::tick(*v, y.end - y.start))
        .label_style(text(TICK_SIZE))
        .axis_desc_style(text(LABEL_SIZE))
        .draw()
}

/// Ticks at whole numbers only (generations, counts).
pub(crate) fn integer_label(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 { format!("{}", v.round() as i64) } else { String::new() }
}

/// Splits points at gaps in x (generations without a value).
fn consecutive_runs<T>(points: &[(f64, T)]) -> Vec<&[(f64, T)]> {
    let mut runs = Vec::new();
    let mut start = 0;
    for i in 1..=points.len() {
        if i == points.len() || points[i].0 - points[i - 1].0 > 1.5 {
            runs.push(&points[start..i]);
            start = i;
        }
    }
    runs.retain(|run| !run.is_empty());
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_break_at_missing_generations() {
        let points = [(0.0, ()), (1.0, ()), (3.0, ()), (4.0, ()), (6.0, ())];
        let lengths: Vec<usize> = consecutive_runs(&points).iter().map(|r| r.len()).collect();
        assert_eq!(lengths, [2, 2, 1]);
        assert!(consecutive_runs::<()>(&[]).is_empty());
    }

    #[test]
    fn only_whole_numbers_get_tick_labels() {
        assert_eq!(integer_label(&3.0), "3");
        assert_eq!(integer_label(&2.5), "");
        assert_eq!(integer_label(&-0.0), "0");
    }
}
