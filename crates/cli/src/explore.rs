//! `gaitlab explore CONFIG`: for each context of the config, one NSGA-II over
//! the tuned parameters; every trial goes to the run store, which a rerun
//! resumes.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use evaluate::Evaluator;
use pipeline::Experiment;
use pipeline::explore::{self, ExploreEnd};
use pipeline::progress::Progress;

use crate::CliError;
use crate::common::{RunArgs, pipeline_error};

#[derive(clap::Args)]
pub struct Args {
    /// Experiment config (TOML), e.g. configs/quick.toml.
    config: PathBuf,
    /// Run store (SQLite) [default: runs/<config name>.sqlite]. A store of the
    /// same config is resumed; one of another config is refused.
    #[arg(long, value_name = "FILE")]
    store: Option<PathBuf>,
    #[command(flatten)]
    run: RunArgs,
}

fn store_path(args: &Args) -> PathBuf {
    args.store.clone().unwrap_or_else(|| explore::default_store(&args.config))
}

pub fn run(args: Args) -> Result<(), CliError> {
    let store = store_path(&args);
    args.run.runner().run(
        || pipeline::explore::job(&args.config, &store).map_err(pipeline_error),
        |experiment, evaluator| explore_with(&store, &experiment, evaluator),
    )?;
    Ok(())
}

/// Opens (or resumes) the store and explores into it with `evaluator`.
fn explore_with(
    store_path: &Path,
    experiment: &Experiment,
    evaluator: &dyn Evaluator,
) -> Result<(), CliError> {
    let mut store = explore::open_store(store_path, experiment).map_err(pipeline_error)?;
    eprintln!(
        "exploring {} context(s) × {} generations × {} individuals on {} worker(s) → {}",
        experiment.contexts.points.len(),
        experiment.nsga2.generations,
        experiment.nsga2.population,
        evaluator.workers(),
        store_path.display()
    );
    let mut progress = Progress::terminal();
    match explore::run(experiment, &mut store, evaluator, &mut progress).map_err(pipeline_error)? {
        ExploreEnd::Complete(_) => {
            eprintln!(
                "store: {} (export with `gaitlab export {} --table trials`)",
                store_path.display(),
                store_path.display()
            );
            Ok(())
        }
        ExploreEnd::Stopped => {
            Err(CliError::Failed(anyhow!("the exploration stopped before its end")))
        }
    }
}
