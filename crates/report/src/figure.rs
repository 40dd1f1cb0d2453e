//! One figure, drawn once per backend: a PNG (embedded in the page) and an
//! SVG (for papers) from the same drawing code.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ReportError;

/// Something drawable at a fixed size on any plotters backend.
pub(crate) trait Plot {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

/// A rendered figure as the page shows it.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem under `figures/` (`NAME.png`, `NAME.svg`).
    pub name: String,
    pub title: String,
    /// What the reader sees and how to read it.
    pub caption: String,
    /// The PNG's bytes, embedded in the page.
    pub png: Vec<u8>,
}

/// Draws `plot` into `DIR/NAME.png` and `DIR/NAME.svg`.
pub(crate) fn render(
    plot: &impl Plot,
    dir: &Path,
    name: &str,
    title: &str,
    caption: &str,
) -> Result<Figure, ReportError> {
    crate::font::register();
    let size = plot.size();
    let failed = |message: String| ReportError::Draw { figure: name.to_string(), message };

    let png_path = dir.join(format!("{name}.png"));
    {
        let root = BitMapBackend::new(&png_path, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(e.to_string()))?;
        plot.draw(&root).map_err(|e| failed(e.to_string()))?;
        root.present().map_err(|e| failed(e.to_string()))?;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(e.to_string()))?;
        plot.draw(&root).map_err(|e| failed(e.to_string()))?;
        root.present().map_err(|e| failed(e.to_string()))?;
    }
    let svg_path = dir.join(format!("{name}.svg"));
    std::fs::write(&svg_path, svg).map_err(|source| ReportError::Io { path: svg_path, source })?;
    let png =
        std::fs::read(&png_path).map_err(|source| ReportError::Io { path: png_path, source })?;
    Ok(Figure {
        name: name.to_string(),
        title: title.to_string(),
        caption: caption.to_string(),
        png,
    })
}

/// A file-name-safe form of a label (`slope=4` → `slope_4`).
pub(crate) fn slug(label: &str) -> String {
    let slug: String = label
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c } else { '_' })
        .collect();
    if slug.is_empty() { "_".into() } else { slug }
}

/// Panel grid for `n` panels: at most `max_columns` per row.
pub(crate) fn grid(n: usize, max_columns: usize) -> (usize, usize) {
    let columns = n.clamp(1, max_columns);
    (n.div_ceil(columns).max(1), columns)
}

/// A message drawn in the middle of a panel that has no data.
pub(crate) fn empty_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    message: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    use crate::style::{LABEL_SIZE, MISSING, PANEL_TITLE_SIZE, text};
    let (w, h) = area.dim_in_pixel();
    area.draw(&Rectangle::new(
        [(10, 40), (w as i32 - 10, h as i32 - 10)],
        MISSING.stroke_width(1),
    ))?;
    area.draw_text(title, &text(PANEL_TITLE_SIZE), (20, 10))?;
    let style = text(LABEL_SIZE).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    ));
    area.draw_text(message, &style, (w as i32 / 2, h as i32 / 2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_are_file_names() {
        assert_eq!(slug("slope=4"), "slope_4");
        assert_eq!(slug("height=1.6,mass=51.2"), "height_1.6_mass_51.2");
        assert_eq!(slug("a/b"), "a_b");
        assert_eq!(slug(""), "_");
    }

    #[test]
    fn grids_hold_every_panel() {
        assert_eq!(grid(1, 2), (1, 1));
        assert_eq!(grid(3, 2), (2, 2));
        assert_eq!(grid(4, 2), (2, 2));
        assert_eq!(grid(6, 3), (2, 3));
        assert_eq!(grid(0, 3), (1, 1));
    }
}
