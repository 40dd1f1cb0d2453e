//! Pareto fronts (thesis Fig. 5.6): every context's front on one plot of the
//! two performance objectives (speed vs torque), and for 3–4 objectives the
//! projections on every pair of objectives.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ReportError;
use crate::data::{Front, Objective, Report};
use crate::figure::{self, Figure, Plot};
use crate::legend::{self, Entry, Glyph};
use crate::style::{
    self, AXIS, CATEGORY_MAP, GRID, LABEL_SIZE, PANEL_TITLE_SIZE, TICK_SIZE, TITLE_SIZE, text,
};

pub(crate) fn figures(report: &Report, dir: &Path) -> Result<Vec<Figure>, ReportError> {
    let objectives = &report.objectives;
    let fronts: Vec<&Front> = report.fronts.iter().collect();
    if objectives.len() < 2 || fronts.iter().all(|f| f.points.is_empty()) {
        return Ok(Vec::new());
    }
    let mut figures = Vec::new();
    let (speed, torque) = performance_pair(objectives);
    let plot = FrontPlot { fronts: &fronts, objectives, pairs: vec![(torque, speed)], columns: 1 };
    figures.push(figure::render(
        &plot,
        dir,
        "pareto-speed-torque",
        "Pareto fronts: speed vs torque",
        &format!(
            "Every context's final front on the two performance objectives ({} against {}); one colour and \
             marker per context, the legend gives each front's size.",
            objectives[speed].feature, objectives[torque].feature
        ),
    )?);
    if objectives.len() >= 3 {
        let pairs: Vec<(usize, usize)> = (0..objectives.len())
            .flat_map(|a| (a + 1..objectives.len()).map(move |b| (a, b)))
            .collect();
        let columns = if pairs.len() > 4 { 3 } else { 2 };
        let plot = FrontPlot { fronts: &fronts, objectives, pairs, columns };
        figures.push(figure::render(
            &plot,
            dir,
            "pareto-pairs",
            "Pareto fronts: pairwise projections",
            "Each panel projects the fronts on two objectives; a solution that looks dominated in one panel \
             is better in an objective the panel does not show.",
        )?);
    }
    Ok(figures)
}

/// The speed objective (`v_mean`, else the first maximized one, else the
/// first) and the torque objective (the first `tau_*`, else the first other).
pub(crate) fn performance_pair(objectives: &[Objective]) -> (usize, usize) {
    let speed = objectives
        .iter()
        .position(|o| o.feature == "v_mean")
        .or_else(|| objectives.iter().position(|o| o.maximize))
        .unwrap_or(0);
    let torque = objectives
        .iter()
        .enumerate()
        .position(|(i, o)| i != speed && o.feature.starts_with("tau"))
        .or_else(|| (0..objectives.len()).find(|&i| i != speed))
        .unwrap_or(speed);
    (speed, torque)
}

struct FrontPlot<'a> {
    fronts: &'a [&'a Front],
    objectives: &'a [Objective],
    /// (x objective, y objective) per panel.
    pairs: Vec<(usize, usize)>,
    columns: usize,
}

const PANEL_WIDTH: u32 = 560;
const PANEL_HEIGHT: u32 = 430;

impl Plot for FrontPlot<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, columns) = figure::grid(self.pairs.len(), self.columns);
        let width = if columns == 1 { 1000 } else { PANEL_WIDTH * columns as u32 };
        let height = if columns == 1 { 640 } else { PANEL_HEIGHT * rows as u32 };
        (width, height + 100)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let title = if self.pairs.len() == 1 {
            "Pareto fronts: speed vs torque"
        } else {
            "Pareto fronts, pairwise"
        };
        let root = root.titled(title, text(TITLE_SIZE))?;
        let (legend_area, panels_area) = root.split_vertically(50);
        let colors = CATEGORY_MAP.categories(self.fronts.len());
        let entries: Vec<Entry> = self
            .fronts
            .iter()
            .enumerate()
            .map(|(i, front)| Entry {
                label: format!("{} ({})", front.label, front.points.len()),
                color: colors[i],
                glyph: Glyph::Marker(style::marker_of(i)),
            })
            .collect();
        legend::strip(&legend_area, &entries)?;
        let panels = panels_area.split_evenly(figure::grid(self.pairs.len(), self.columns));
        for (panel, &(x, y)) in panels.iter().zip(&self.pairs) {
            self.scatter(panel, x, y, &colors)?;
        }
        Ok(())
    }
}

impl FrontPlot<'_> {
    fn scatter<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        x: usize,
        y: usize,
        colors: &[RGBColor],
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let point = |p: &Vec<Option<f64>>| {
            Some((p.get(x).copied().flatten()?, p.get(y).copied().flatten()?))
        };
        let all: Vec<(f64, f64)> =
            self.fronts.iter().flat_map(|f| f.points.iter().filter_map(point)).collect();
        let (ox, oy) = (&self.objectives[x], &self.objectives[y]);
        let caption = format!("{} vs {}", oy.feature, ox.feature);
        if all.is_empty() {
            return figure::empty_panel(
                area,
                &caption,
                "no front solution defines both objectives",
            );
        }
        let mut chart = ChartBuilder::on(area)
            .caption(
                if self.pairs.len() > 1 { caption.as_str() } else { "" },
                text(PANEL_TITLE_SIZE),
            )
            .margin(14)
            .x_label_area_size(52)
            .y_label_area_size(84)
            .build_cartesian_2d(
                style::padded_range(all.iter().map(|p| p.0)),
                style::padded_range(all.iter().map(|p| p.1)),
            )?;
        let (x, y) = (chart.x_range(), chart.y_range());
        let direction =
            |o: &Objective| if o.maximize { "higher is better" } else { "lower is better" };
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .bold_line_style(GRID)
            .axis_style(AXIS)
            .x_desc(format!("{}, {}", ox.label(), direction(ox)))
            .y_desc(format!("{}, {}", oy.label(), direction(oy)))
            .x_labels(7)
            .y_labels(7)
            .x_label_formatter(&|v| style::tick(*v, x.end - x.start))
            .y_label_formatter(&|v| style::tick(*v, y.end - y.start))
            .label_style(text(TICK_SIZE))
            .axis_desc_style(text(LABEL_SIZE))
            .draw()?;
        for (i, front) in self.fronts.iter().enumerate() {
            let (marker, color) = (style::marker_of(i), colors[i]);
            // Filled markers with a white rim keep overlapping fronts readable.
            style::draw_markers(
                &mut chart,
                front.points.iter().filter_map(point),
                marker,
                7,
                WHITE.filled(),
            )?;
            style::draw_markers(
                &mut chart,
                front.points.iter().filter_map(point),
                marker,
                5,
                color.filled(),
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn objective(feature: &str, maximize: bool) -> Objective {
        Objective { feature: feature.into(), unit: String::new(), maximize }
    }

    #[test]
    fn speed_and_torque_are_found_by_name_then_by_direction() {
        let three = [
            objective("cop_distance", false),
            objective("tau_mean", false),
            objective("v_mean", true),
        ];
        assert_eq!(performance_pair(&three), (2, 1));
        let no_names = [objective("fr_global", false), objective("traj_mse", false)];
        assert_eq!(performance_pair(&no_names), (0, 1));
        let maximize_second = [objective("fr_global", false), objective("speed", true)];
        assert_eq!(performance_pair(&maximize_second), (1, 0));
    }
}
