//! Perceptually uniform colour maps that stay readable in grey and for
//! colour-blind readers: lightness rises monotonically from one end to the
//! other, so a grey print still orders the values.
//!
//! Both are the published 256-entry tables (see `tables`), interpolated
//! linearly between entries.

mod tables;

use plotters::style::RGBColor;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colormap {
    Viridis,
    Cividis,
}

impl Colormap {
    fn table(self) -> &'static [[f64; 3]; 256] {
        match self {
            Colormap::Viridis => &tables::VIRIDIS,
            Colormap::Cividis => &tables::CIVIDIS,
        }
    }

    /// The colour at `t` in [0, 1] as sRGB channels in [0, 1] (clamped;
    /// NaN maps to 0).
    pub fn rgb(self, t: f64) -> [f64; 3] {
        let table = self.table();
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let x = t * (table.len() - 1) as f64;
        let i = (x.floor() as usize).min(table.len() - 2);
        let f = x - i as f64;
        std::array::from_fn(|c| table[i][c] + f * (table[i + 1][c] - table[i][c]))
    }

    pub fn color(self, t: f64) -> RGBColor {
        let [r, g, b] = self.rgb(t).map(|c| (c * 255.0).round() as u8);
        RGBColor(r, g, b)
    }

    /// `n` distinct colours for categories (contexts, approaches), spread
    /// over the map but stopping short of its lightest end, which is hard
    /// to see on a white background.
    pub fn categories(self, n: usize) -> Vec<RGBColor> {
        const LIGHTEST: f64 = 0.85;
        match n {
            0 => Vec::new(),
            1 => vec![self.color(0.0)],
            _ => (0..n).map(|i| self.color(LIGHTEST * i as f64 / (n - 1) as f64)).collect(),
        }
    }
}

/// Relative luminance (WCAG) of an sRGB colour.
pub fn luminance(color: RGBColor) -> f64 {
    let linear = |c: u8| {
        let c = c as f64 / 255.0;
        if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    0.2126 * linear(color.0) + 0.7152 * linear(color.1) + 0.0722 * linear(color.2)
}

/// Black or white, whichever contrasts more with `background` (for values
/// printed in heat-map cells).
pub fn text_on(background: RGBColor) -> RGBColor {
    // Contrast ratios against white (L = 1) and black (L = 0) cross at L ≈ 0.179.
    if luminance(background) > 0.179 { RGBColor(0, 0, 0) } else { RGBColor(255, 255, 255) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_interpolation_match_the_published_tables() {
        // Entries 0, 127, 200 and 255 of the tables, and halfway between two.
        let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
        assert!(close(Colormap::Viridis.rgb(0.0), [0.267004, 0.004874, 0.329415]));
        assert!(close(Colormap::Viridis.rgb(127.0 / 255.0), [0.128729, 0.563265, 0.551229]));
        assert!(close(Colormap::Viridis.rgb(1.0), [0.993248, 0.906157, 0.143936]));
        assert!(close(Colormap::Cividis.rgb(0.0), [0.0, 0.135112, 0.304751]));
        assert!(close(Colormap::Viridis.rgb(200.0 / 255.0), [0.440137, 0.811138, 0.340967]));
        assert!(close(Colormap::Cividis.rgb(127.0 / 255.0), [0.485141, 0.482451, 0.470384]));
        assert!(close(Colormap::Cividis.rgb(200.0 / 255.0), [0.769353, 0.707035, 0.408516]));
        let half = Colormap::Viridis.rgb(0.5 / 255.0);
        assert!(close(
            half,
            [(0.267004 + 0.26851) / 2.0, (0.004874 + 0.009605) / 2.0, (0.329415 + 0.335427) / 2.0]
        ));
        assert!(close(Colormap::Cividis.rgb(1.0), [0.995737, 0.909344, 0.217772]));
        assert_eq!(Colormap::Viridis.rgb(-1.0), Colormap::Viridis.rgb(0.0));
        assert_eq!(Colormap::Viridis.rgb(f64::NAN), Colormap::Viridis.rgb(0.0));
    }

    #[test]
    fn lightness_rises_monotonically_so_grey_prints_keep_the_order() {
        for map in [Colormap::Viridis, Colormap::Cividis] {
            let grey: Vec<f64> =
                (0..=100).map(|i| luminance(map.color(i as f64 / 100.0))).collect();
            assert!(grey.windows(2).all(|w| w[1] >= w[0] - 1e-3), "{map:?}: {grey:?}");
            assert!(grey[100] - grey[0] > 0.6, "{map:?} spans dark to light");
        }
    }

    #[test]
    fn categories_are_distinct_and_avoid_the_lightest_end() {
        let colors = Colormap::Viridis.categories(4);
        assert_eq!(colors.len(), 4);
        assert!(colors.windows(2).all(|w| w[0] != w[1]));
        assert!(luminance(colors[3]) < luminance(Colormap::Viridis.color(1.0)));
        assert!(Colormap::Cividis.categories(0).is_empty());
    }

    #[test]
    fn cell_text_contrasts_with_its_background() {
        assert_eq!(text_on(Colormap::Viridis.color(0.0)), RGBColor(255, 255, 255));
        assert_eq!(text_on(Colormap::Viridis.color(1.0)), RGBColor(0, 0, 0));
    }
}
