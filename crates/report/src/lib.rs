//! Results reports of gaitlab runs: PNG and SVG figures (plotters) and one
//! self-contained `index.html` with an interactive replay of walks.
//!
//! Plain data in, files out: the CLI fills a [`Report`] from a run store and
//! re-simulates the walks to replay; this crate knows neither SQLite nor
//! MuJoCo, so tests build reports by hand.
//!
//! One module per figure family ([`convergence`](crate) … ), the shared
//! heat map, colour maps, the page and the replay data each in their own.

mod adaptation;
mod base64;
mod colormap;
mod convergence;
mod correlation;
pub mod data;
mod error;
mod figure;
mod font;
mod heatmap;
mod html;
mod legend;
mod output;
mod pareto;
mod replay;
mod sensitivity;
mod style;

use std::path::{Path, PathBuf};

pub use colormap::Colormap;
pub use data::*;
pub use error::ReportError;

/// What [`write`] produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// `OUT/index.html`.
    pub index: PathBuf,
    /// Figure names; each is `OUT/figures/NAME.png` and `.svg`.
    pub figures: Vec<String>,
}

/// Writes the report into folder `out`: `index.html` and `figures/`. The
/// folder appears complete or not at all; an earlier report there is
/// replaced, any other non-empty folder is refused.
pub fn write(report: &Report, out: &Path) -> Result<Written, ReportError> {
    let staging = output::Staging::new(out)?;
    let figures_dir = staging.path().join("figures");
    std::fs::create_dir(&figures_dir)
        .map_err(|source| ReportError::Io { path: figures_dir.clone(), source })?;
    let figures = html::Figures {
        convergence: convergence::figures(report, &figures_dir)?,
        pareto: pareto::figures(report, &figures_dir)?,
        sensitivity: sensitivity::figures(report, &figures_dir)?,
        correlation: correlation::figures(report, &figures_dir)?,
        adaptation: adaptation::figures(report, &figures_dir)?,
    };
    let replay_json = replay::json(&report.replays)?;
    let page = html::page(report, &figures, &replay_json);
    let index = staging.path().join("index.html");
    std::fs::write(&index, page).map_err(|source| ReportError::Io { path: index, source })?;
    let names = [
        &figures.convergence,
        &figures.pareto,
        &figures.sensitivity,
        &figures.correlation,
        &figures.adaptation,
    ]
    .into_iter()
    .flatten()
    .map(|f| f.name.clone())
    .collect();
    staging.commit()?;
    Ok(Written { index: out.join("index.html"), figures: names })
}
