//! `gaitlab explore CONFIG`: for each context of the config, one NSGA-II over
//! the tuned parameters; every trial goes to the run store, which a rerun
//! resumes.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use evaluate::{Backend, Evaluator, Prepared};
use pipeline::explore::ExploreEnd;
use pipeline::progress::Progress;
use pipeline::{Experiment, Store, Vocabulary};

use crate::CliError;
use crate::common::{RunArgs, pipeline_error, store_error};
use crate::error::usage;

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

/// `runs/<config stem>.sqlite`, relative to the working directory.
fn default_store(config: &Path) -> PathBuf {
    let stem = config.file_stem().map_or("explore".into(), |s| s.to_string_lossy().into_owned());
    Path::new("runs").join(format!("{stem}.sqlite"))
}

fn store_path(args: &Args) -> PathBuf {
    args.store.clone().unwrap_or_else(|| default_store(&args.config))
}

pub fn run(args: Args) -> Result<(), CliError> {
    args.run.runner().run(
        || prepare(&args),
        |experiment, evaluator| explore_with(&args, &experiment, evaluator),
    )?;
    Ok(())
}

/// The config, checked, and its trials (MuJoCo's robot, or the config's
/// external backend, logging beside the store); nothing is written yet.
fn prepare(args: &Args) -> Result<Prepared<Experiment>, CliError> {
    let experiment = pipeline::config::load(&args.config, &Vocabulary::builtin()).map_err(usage)?;
    let backend = Backend::new(experiment.setup(), &args.config, &store_path(args));
    let contexts = experiment.contexts.points.clone();
    let workers = experiment.workers;
    Ok(Prepared {
        input: experiment,
        backend,
        contexts,
        what: args.config.display().to_string(),
        workers,
    })
}

/// Opens (or resumes) the store and explores into it with `evaluator`.
fn explore_with(
    args: &Args,
    experiment: &Experiment,
    evaluator: &dyn Evaluator,
) -> Result<(), CliError> {
    let store_path = store_path(args);
    let mut store =
        Store::open_exploration(&store_path, &experiment.description()).map_err(store_error)?;
    eprintln!(
        "exploring {} context(s) × {} generations × {} individuals on {} worker(s) → {}",
        experiment.contexts.points.len(),
        experiment.nsga2.generations,
        experiment.nsga2.population,
        evaluator.workers(),
        store_path.display()
    );
    let mut progress = Progress::terminal();
    match pipeline::explore(experiment, &mut store, evaluator, &mut progress).map_err(pipeline_error)? {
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
