//! `gaitlab report STORE [--out DIR] [--open]`: figures and one offline
//! `index.html` of everything a run store holds, with 3D replays of each
//! front's fastest walk and of the adaptation's choices (gathered and
//! re-simulated by `pipeline::report`, drawn by the report crate).

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use pipeline::Store;

use crate::CliError;
use crate::common::pipeline_error;
use crate::common::store_error;
use crate::error::usage;

#[derive(clap::Args)]
pub struct Args {
    /// Run store written by `gaitlab explore` (and the later commands).
    store: PathBuf,
    /// Folder to write index.html and figures/ into [default: STORE's name
    /// with `-report`, beside it]. An earlier report there is replaced; any
    /// other non-empty folder is refused.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Open the report in the default browser when it is written.
    #[arg(long)]
    open: bool,
    /// Leave out the replays (no trial is re-simulated).
    #[arg(long)]
    no_replay: bool,
}

/// `runs/quick.sqlite` → `runs/quick-report`.
fn default_out(store: &Path) -> PathBuf {
    let stem = store.file_stem().map_or("gaitlab".into(), |s| s.to_string_lossy().into_owned());
    store.with_file_name(format!("{stem}-report"))
}

pub fn run(args: Args) -> Result<(), CliError> {
    let store = Store::open_existing(&args.store).map_err(store_error)?;
    let data = pipeline::report::gather(&store, !args.no_replay).map_err(pipeline_error)?;
    let out = args.out.unwrap_or_else(|| default_out(&args.store));
    let written = report::write(&data, &out)
        .map_err(|e| if e.is_usage() { usage(e) } else { CliError::Failed(anyhow!(e)) })?;
    for note in &data.notes {
        eprintln!("note: {note}");
    }
    println!(
        "report: {} ({} figures in {}, {} replays)",
        written.index.display(),
        written.figures.len(),
        out.join("figures").display(),
        data.replays.len()
    );
    if args.open {
        open_in_browser(&written.index);
    }
    Ok(())
}

/// Hands the page to the desktop's opener; the report is written whether
/// or not that works, so a failure is only a hint.
fn open_in_browser(index: &Path) {
    let opener = if cfg!(target_os = "macos") { "open" } else { "xdg-open" };
    match std::process::Command::new(opener).arg(index).spawn() {
        Ok(_) => {}
        Err(e) => {
            eprintln!("could not start `{opener}` ({e}); open {} in a browser", index.display())
        }
    }
}
