//! `gaitlab export STORE --table trials|fronts|generations`: a run store's
//! table as CSV, for pandas/polars.

use std::fs::File;
use std::io::{BufWriter, ErrorKind};
use std::path::PathBuf;

use anyhow::anyhow;
use pipeline::Store;
use pipeline::export::{ExportError, Table};

use crate::CliError;
use crate::common::store_error;
use crate::error::usage;

#[derive(clap::Args)]
pub struct Args {
    /// Run store written by `gaitlab explore`.
    store: PathBuf,
    /// trials: every trial (D_t); fronts: each context's Pareto front (D_Pf);
    /// generations: per-generation statistics; sensitivity: D_s (after `gaitlab sensitivity`);
    /// adaptation: every adaptation decision with its final trial; adaptation-trials: every
    /// trial at an unknown context (after `gaitlab adapt` or `adapt-eval`).
    #[arg(long, value_enum)]
    table: TableArg,
    #[arg(long, value_enum, default_value = "csv")]
    format: Format,
    /// Write to FILE instead of stdout (written as FILE.partial, renamed when complete).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum TableArg {
    Trials,
    Fronts,
    Generations,
    Sensitivity,
    Adaptation,
    AdaptationTrials,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Format {
    Csv,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let table = match args.table {
        TableArg::Trials => Table::Trials,
        TableArg::Fronts => Table::Fronts,
        TableArg::Generations => Table::Generations,
        TableArg::Sensitivity => Table::Sensitivity,
        TableArg::Adaptation => Table::Adaptation,
        TableArg::AdaptationTrials => Table::AdaptationTrials,
    };
    let Format::Csv = args.format;
    let store = Store::open_existing(&args.store).map_err(store_error)?;
    let failed = |error: ExportError| match error {
        ExportError::Store(error) => store_error(error),
        ExportError::Io(error) => CliError::Failed(anyhow!("writing the CSV: {error}")),
        ExportError::Missing(message) => usage(message),
    };
    match &args.out {
        None => {
            let stdout = std::io::stdout();
            let mut out = BufWriter::new(stdout.lock());
            match pipeline::export::export(&store, table, &mut out) {
                // `gaitlab export … | head` is not an error.
                Err(ExportError::Io(error)) if error.kind() == ErrorKind::BrokenPipe => Ok(()),
                result => result.map_err(failed),
            }
        }
        Some(path) => {
            let partial = PathBuf::from(format!("{}.partial", path.display()));
            let file = File::create(&partial)
                .map_err(|e| usage(format!("cannot create {}: {e}", partial.display())))?;
            let mut out = BufWriter::new(file);
            pipeline::export::export(&store, table, &mut out).map_err(|error| {
                // A half-written (or, for a missing table, empty) file is no result.
                let _ = std::fs::remove_file(&partial);
                failed(error)
            })?;
            out.into_inner()
                .map_err(|e| e.into_error())
                .and_then(|file| file.sync_all())
                .and_then(|()| std::fs::rename(&partial, path))
                .map_err(|e| CliError::Failed(anyhow!("writing {}: {e}", path.display())))
        }
    }
}
