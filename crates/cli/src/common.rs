//! What the commands share: error mapping, worker counts, who runs a batch
//! command's trials, and printing/saving result tables.

use std::io::ErrorKind;
use std::path::Path;

use anyhow::anyhow;
use evaluate::Runner;
use features::Context;
use pipeline::table::Table;

use crate::CliError;
use crate::error::usage;

pub fn store_error(error: pipeline::StoreError) -> CliError {
    if error.is_usage() { usage(error) } else { CliError::Failed(anyhow!(error)) }
}

pub fn pipeline_error(error: pipeline::Error) -> CliError {
    match error {
        pipeline::Error::Store(error) => store_error(error),
        error if error.is_usage() => usage(error),
        error => CliError::Failed(anyhow!(error)),
    }
}

/// `--workers` (at least 1), else every core.
pub fn workers(asked: Option<usize>) -> Result<usize, CliError> {
    Ok(evaluate::workers(asked)?)
}

/// A minimum speed given on the command line: a finite number.
pub fn min_speed(value: Option<f64>) -> Result<Option<f64>, CliError> {
    match value {
        Some(v) if !v.is_finite() => {
            Err(usage(format!("--min-speed {v}: must be a finite number of m/s")))
        }
        other => Ok(other),
    }
}

/// `NAME=VALUES[,NAME=VALUES…]` (see `pipeline::context_list`) → the
/// contexts: one per value, or per combination of values (the evaluator
/// checks them).
pub fn context_list(text: &str, flag: &str) -> Result<Vec<Context>, CliError> {
    pipeline::context_list::parse_grid(text, flag).map_err(usage)
}

/// Who runs a batch command's trials: worker threads or processes here, or
/// the ranks of an MPI job.
#[derive(clap::Args, Clone, Debug)]
pub struct RunArgs {
    /// Trials run at once [default: every core, or explore's config
    /// `workers`]. Results do not depend on it.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub(crate) workers: Option<usize>,
    /// Run as one rank of an MPI job (`mpirun -n N gaitlab COMMAND … --mpi`):
    /// rank 0 runs the command and its store, the other N−1 ranks run
    /// trials. Results do not depend on it (docs/mpi.md).
    #[cfg(feature = "mpi")]
    #[arg(long, conflicts_with = "workers")]
    pub(crate) mpi: bool,
}

impl RunArgs {
    pub fn runner(&self) -> Runner {
        Runner {
            workers: self.workers,
            #[cfg(feature = "mpi")]
            mpi: self.mpi,
        }
    }
}

/// Prints each table as Markdown (title above) and saves it as CSV next to
/// the store; lists the files at the end. Beside a read-only store the
/// tables are only printed, with a note.
pub fn print_and_save(tables: &[Table], store: &Path) -> Result<(), CliError> {
    let mut saved = Vec::new();
    let mut unsaved = None;
    for table in tables {
        println!("{}\n\n{}", table.title, table.markdown());
        if unsaved.is_some() {
            continue;
        }
        match table.save_next_to(store) {
            Ok(path) => saved.push(path.display().to_string()),
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::PermissionDenied | ErrorKind::ReadOnlyFilesystem
                ) =>
            {
                unsaved = Some(e)
            }
            Err(e) => return Err(CliError::Failed(anyhow!("writing {}: {e}", table.name))),
        }
    }
    match unsaved {
        None => println!("CSV: {}", saved.join(", ")),
        Some(e) => eprintln!(
            "note: the tables are not saved as CSV beside {} ({e}); they are printed above",
            store.display()
        ),
    }
    Ok(())
}

/// The identification's cut-offs, dispersion variant and features (adapt, adapt-eval).
#[derive(clap::Args, Clone, Debug)]
pub struct IdentificationArgs {
    /// c_s: the fewest successes an identification solution should have
    /// [default: 10 for slope and ramp, 5 otherwise (the thesis's)].
    #[arg(long = "c-s", value_name = "N", allow_negative_numbers = true)]
    pub(crate) c_s: Option<usize>,
    /// c_d in [0, 1]: the smallest dispersion ratio accepted [default: 0.7 for slope and ramp, 0.8 otherwise].
    #[arg(long = "c-d", value_name = "X", allow_negative_numbers = true)]
    pub(crate) c_d: Option<f64>,
    /// Dispersion of the identification features: thesis (σ²/|μ| of raw values) or normalized (of min–max normalized values).
    #[arg(long, value_enum, default_value = "thesis")]
    pub(crate) mode: Mode,
    /// The features that choose x_id and identify the context: objectives
    /// (the exploration's, as the thesis), all (every feature of D_s), or a
    /// comma-separated list of D_s's features. Selection uses the requirements' features.
    #[arg(long, value_name = "objectives|all|LIST", default_value = "objectives")]
    pub(crate) features: pipeline::adaptation::IdFeatures,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum Mode {
    Thesis,
    Normalized,
}

/// As given on the command line: `thesis`, `normalized`.
impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let value = clap::ValueEnum::to_possible_value(self).expect("no variant is skipped");
        f.write_str(value.get_name())
    }
}

impl IdentificationArgs {
    /// The options for `dataset` of `store`: the thesis's defaults, overridden.
    pub fn options(
        &self,
        store: &pipeline::Store,
        dataset: &pipeline::sensitivity::dataset::Dataset,
    ) -> Result<pipeline::analysis::IdentificationOptions, CliError> {
        let mut options =
            pipeline::adaptation::default_options(store, dataset).map_err(pipeline_error)?;
        options.features = self.features.resolve(store, &dataset.data).map_err(pipeline_error)?;
        if let Some(c_s) = self.c_s {
            options.min_successes = c_s;
        }
        if let Some(c_d) = self.c_d {
            if !(0.0..=1.0).contains(&c_d) {
                return Err(usage(format!("--c-d {c_d}: must be in [0, 1]")));
            }
            options.dispersion_ratio = c_d;
        }
        options.mode = match self.mode {
            Mode::Thesis => pipeline::analysis::IdentificationMode::Thesis,
            Mode::Normalized => pipeline::analysis::IdentificationMode::Normalized,
        };
        Ok(options)
    }

    /// `objectives (v_mean, tau_mean)` or `all (…)`: the features that identify.
    pub fn describe_features(
        &self,
        options: &pipeline::analysis::IdentificationOptions,
        dataset: &pipeline::sensitivity::dataset::Dataset,
    ) -> String {
        let names = options.features.as_deref().unwrap_or(dataset.data.feature_names());
        match self.features {
            pipeline::adaptation::IdFeatures::List(_) => names.join(", "),
            ref choice => format!("{choice} ({})", names.join(", ")),
        }
    }
}
