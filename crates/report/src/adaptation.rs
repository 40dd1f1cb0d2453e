//! Adaptation: identified vs real context with the sampled contexts marked
//! (thesis Figs. 7.1–7.3), and the evaluation's success rate and average
//! speed per approach and requirement preset. The Wilcoxon p-values go in
//! the page's table (see `html`).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::ReportError;
use crate::convergence::integer_label;
use crate::data::{Adaptation, EvaluationCell, IdentifiedVariable, Report, axis_label};
use crate::figure::{self, Figure, Plot};
use crate::legend::{self, Entry, Glyph};
use crate::style::{
    self, AXIS, CATEGORY_MAP, GRID, LABEL_SIZE, MISSING, Marker, PANEL_TITLE_SIZE, TICK_SIZE,
    TITLE_SIZE, text,
};

pub(crate) fn figures(report: &Report, dir: &Path) -> Result<Vec<Figure>, ReportError> {
    let Some(adaptation) = &report.adaptation else { return Ok(Vec::new()) };
    let mut figures = Vec::new();
    let variables: Vec<&IdentifiedVariable> =
        adaptation.identification.iter().filter(|v| !v.points.is_empty()).collect();
    if !variables.is_empty() {
        figures.push(figure::render(
            &IdentificationPlot { variables },
            dir,
            "adaptation-identification",
            "Identified vs real context",
            &format!(
                "Each unknown context (x) and the sampled context the identification trial matched (y). Grey \
                 lines are the sampled contexts Θ_s, the only values identification can return; on the diagonal \
                 the identification is exact. {}",
                adaptation.basis
            ),
        )?);
    }
    if !adaptation.evaluation.is_empty() {
        figures.push(figure::render(
            &EvaluationPlot::new(adaptation),
            dir,
            "adaptation-evaluation",
            "Adaptation: success rate and speed",
            &format!(
                "Per requirement preset, the share of unknown contexts each approach walked through and its \
                 average speed over all of them (falls penalized). The Wilcoxon tests below compare the approaches \
                 pair by pair. {}",
                adaptation.basis
            ),
        )?);
    }
    Ok(figures)
}

struct IdentificationPlot<'a> {
    variables: Vec<&'a IdentifiedVariable>,
}

impl Plot for IdentificationPlot<'_> {
    fn size(&self) -> (u32, u32) {
        let (_, columns) = figure::grid(self.variables.len(), 3);
        ((600 * columns as u32).max(760), 660)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let root = root.titled("Identified vs real context", text(TITLE_SIZE))?;
        let (legend_area, panels) = root.split_vertically(50);
        let unknown: usize = self.variables.iter().map(|v| v.points.len()).max().unwrap_or(0);
        let entries = [
            Entry {
                label: format!("unknown contexts ({unknown})"),
                color: POINT,
                glyph: Glyph::Marker(Marker::Circle),
            },
            Entry { label: "sampled contexts Θ_s".into(), color: MISSING, glyph: Glyph::Line(3) },
            Entry { label: "identified = real".into(), color: AXIS, glyph: Glyph::Line(1) },
        ];
        legend::strip(&legend_area, &entries)?;
        let panels = panels.split_evenly(figure::grid(self.variables.len(), 3));
        for (panel, variable) in panels.iter().zip(&self.variables) {
            identification_panel(panel, variable)?;
        }
        Ok(())
    }
}

fn identification_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    variable: &IdentifiedVariable,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    // One range on both axes, so the diagonal is at 45°.
    let values =
        variable.points.iter().flat_map(|&(a, b)| [a, b]).chain(variable.sampled.iter().copied());
    let range = style::padded_range(values);
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{}, {}", variable.name, variable.dataset), text(PANEL_TITLE_SIZE))
        .margin(14)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(range.clone(), range.clone())?;
    let label = axis_label(&variable.name, &variable.unit);
    chart
        .configure_mesh()
        .disable_mesh()
        .axis_style(AXIS)
        .x_desc(format!("real {label}"))
        .y_desc(format!("identified {label}"))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| style::tick(*v, range.end - range.start))
        .y_label_formatter(&|v| style::tick(*v, range.end - range.start))
        .label_style(text(TICK_SIZE))
        .axis_desc_style(text(LABEL_SIZE))
        .draw()?;
    for &s in &variable.sampled {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(range.start, s), (range.end, s)],
            MISSING.stroke_width(2),
        )))?;
    }
    chart.draw_series(DashedLineSeries::new(
        [(range.start, range.start), (range.end, range.end)],
        8,
        6,
        AXIS.stroke_width(1),
    ))?;
    // Several unknown contexts often land on the same identified value:
    // a white rim keeps neighbours apart.
    style::draw_markers(
        &mut chart,
        variable.points.iter().copied(),
        Marker::Circle,
        7,
        WHITE.filled(),
    )?;
    style::draw_markers(
        &mut chart,
        variable.points.iter().copied(),
        Marker::Circle,
        5,
        POINT.filled(),
    )?;
    Ok(())
}

/// Colour of the unknown contexts' points.
const POINT: RGBColor = RGBColor(59, 82, 139);

struct EvaluationPlot<'a> {
    cells: &'a [EvaluationCell],
    speed_unit: &'a str,
    presets: Vec<String>,
    approaches: Vec<String>,
}

impl<'a> EvaluationPlot<'a> {
    fn new(adaptation: &'a Adaptation) -> Self {
        let mut presets: Vec<String> = Vec::new();
        let mut approaches: Vec<String> = Vec::new();
        // First-seen order: the caller's order is the meaningful one.
        for cell in &adaptation.evaluation {
            if !presets.contains(&cell.preset) {
                presets.push(cell.preset.clone());
            }
            if !approaches.contains(&cell.approach) {
                approaches.push(cell.approach.clone());
            }
        }
        EvaluationPlot {
            cells: &adaptation.evaluation,
            speed_unit: &adaptation.speed_unit,
            presets,
            approaches,
        }
    }

    fn cell(&self, preset: usize, approach: usize) -> Option<&EvaluationCell> {
        self.cells
            .iter()
            .find(|c| c.preset == self.presets[preset] && c.approach == self.approaches[approach])
    }

    /// Many bars stack the two panels, so that a bar keeps room for its value.
    fn stacked(&self) -> bool {
        self.presets.len() * self.approaches.len() > 8
    }
}

impl Plot for EvaluationPlot<'_> {
    fn size(&self) -> (u32, u32) {
        let width = ((self.presets.len() * self.approaches.len()) as u32 * 72 + 200).max(520);
        if self.stacked() { (width, 1060) } else { (2 * width, 600) }
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let root = root.titled("Adaptation to unknown contexts", text(TITLE_SIZE))?;
        let (legend_area, panels) = root.split_vertically(44);
        let colors = CATEGORY_MAP.categories(self.approaches.len());
        let entries: Vec<Entry> = self
            .approaches
            .iter()
            .enumerate()
            .map(|(i, a)| Entry {
                label: a.clone(),
                color: colors[i],
                glyph: Glyph::Marker(Marker::Square),
            })
            .collect();
        legend::strip(&legend_area, &entries)?;
        let panels = panels.split_evenly(if self.stacked() { (2, 1) } else { (1, 2) });
        self.bars(
            &panels[0],
            "success rate",
            |c| c.success_rate.map(|r| r * 100.0),
            "success rate (%)",
            &colors,
        )?;
        let speed_label = axis_label("average v_mean", self.speed_unit);
        self.bars(&panels[1], "average speed", |c| c.mean_speed, &speed_label, &colors)
    }
}

impl EvaluationPlot<'_> {
    fn bars<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        title: &str,
        value: impl Fn(&EvaluationCell) -> Option<f64>,
        y_label: &str,
        colors: &[RGBColor],
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let n = self.approaches.len();
        let values: Vec<f64> = self.cells.iter().filter_map(&value).collect();
        // Bars start at zero; speeds can be negative (penalized falls).
        let low = values.iter().copied().fold(0.0, f64::min);
        let high = values.iter().copied().fold(0.0, f64::max);
        let span = (high - low).max(1e-9);
        let y = (low - if low < 0.0 { 0.1 * span } else { 0.0 })..(high + 0.12 * span);
        let presets = &self.presets;
        let mut chart = ChartBuilder::on(area)
            .caption(title, text(PANEL_TITLE_SIZE))
            .margin(14)
            .x_label_area_size(52)
            .y_label_area_size(78)
            .build_cartesian_2d(-0.5..presets.len() as f64 - 0.5, y)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .light_line_style(WHITE)
            .bold_line_style(GRID)
            .axis_style(AXIS)
            .x_desc("requirement preset")
            .y_desc(y_label)
            .x_labels(presets.len() * 2 + 1)
            .y_labels(8)
            .x_label_formatter(&|v| {
                let label = integer_label(v);
                label
                    .parse::<usize>()
                    .ok()
                    .and_then(|i| presets.get(i).cloned())
                    .unwrap_or_default()
            })
            .y_label_formatter(&|v| style::tick(*v, span))
            .label_style(text(TICK_SIZE))
            .axis_desc_style(text(LABEL_SIZE))
            .draw()?;
        let width = 0.8 / n as f64;
        // Each value at its bar's end: above a positive bar, below a negative one.
        let above = text(TICK_SIZE).pos(Pos::new(HPos::Center, VPos::Bottom));
        let below = text(TICK_SIZE).pos(Pos::new(HPos::Center, VPos::Top));
        for p in 0..presets.len() {
            for (a, color) in colors.iter().enumerate().take(n) {
                let Some(v) = self.cell(p, a).and_then(&value) else { continue };
                let left = p as f64 - 0.4 + a as f64 * width;
                chart.draw_series([Rectangle::new(
                    [(left + 0.02, 0.0), (left + width - 0.02, v)],
                    color.filled(),
                )])?;
                let (at, style) =
                    if v < 0.0 { (v - 0.01 * span, &below) } else { (v + 0.01 * span, &above) };
                chart.draw_series([Text::new(
                    style::number(v),
                    (left + width / 2.0, at),
                    style.clone(),
                )])?;
            }
        }
        Ok(())
    }
}
