//! A legend drawn as one row above the panels, so it never hides data and
//! several panels share it.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::style::{self, LABEL_SIZE, Marker, text};

pub(crate) struct Entry {
    pub label: String,
    pub color: RGBColor,
    pub glyph: Glyph,
}

/// What stands for the entry's series.
#[derive(Clone, Copy)]
pub(crate) enum Glyph {
    Marker(Marker),
    /// A line of this width in pixels.
    Line(u32),
    /// A line with a marker on it (a line series with markers).
    Series(Marker),
}

/// Draws the entries left to right, centred, wrapping to a second row when
/// they do not fit (the area should then be taller).
pub(crate) fn strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (width, height) = area.dim_in_pixel();
    let font = text(LABEL_SIZE);
    let widths: Vec<i32> = entries
        .iter()
        .map(|e| area.estimate_text_size(&e.label, &font).map(|(w, _)| w as i32 + 50))
        .collect::<Result<_, _>>()?;
    // Greedy rows.
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = 0;
    for (i, w) in widths.iter().enumerate() {
        if used + w > width as i32 - 20 && !rows.last().is_some_and(Vec::is_empty) {
            rows.push(Vec::new());
            used = 0;
        }
        rows.last_mut().expect("a row").push(i);
        used += w;
    }
    let row_height = (height as i32 / rows.len() as i32).max(22);
    let label_style = font.pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|&i| widths[i]).sum();
        let mut x = (width as i32 - total) / 2;
        let y = row_height * r as i32 + row_height / 2;
        for &i in row {
            let entry = &entries[i];
            match entry.glyph {
                Glyph::Marker(marker) => {
                    area.draw(&style::pixel_marker(
                        marker,
                        (x + 10, y),
                        7,
                        BLACK.mix(0.35).filled(),
                    ))?;
                    area.draw(&style::pixel_marker(marker, (x + 10, y), 6, entry.color.filled()))?;
                }
                Glyph::Line(width) => area.draw(&PathElement::new(
                    vec![(x, y), (x + 20, y)],
                    entry.color.stroke_width(width),
                ))?,
                Glyph::Series(marker) => {
                    area.draw(&PathElement::new(
                        vec![(x - 2, y), (x + 22, y)],
                        entry.color.stroke_width(2),
                    ))?;
                    area.draw(&style::pixel_marker(marker, (x + 10, y), 6, entry.color.filled()))?;
                }
            }
            area.draw_text(&entry.label, &label_style, (x + 28, y))?;
            x += widths[i];
        }
    }
    Ok(())
}
