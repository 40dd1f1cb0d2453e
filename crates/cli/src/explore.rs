//! `gaitlab explore CONFIG`: for each context of the config, one NSGA-II over
//! the tuned parameters; every trial goes to the run store, which a rerun
//! resumes.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use evaluate::Evaluator;
use evaluate::RobotChoice;
use pipeline::Experiment;
use pipeline::explore::{self, ContextSummary, ExploreEnd, Survival};
use pipeline::progress::Progress;

use crate::CliError;
use crate::common::{RunArgs, pipeline_error};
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
    let mut store = explore::open_store(store_path, experiment).map_err(|error| match error {
        // Only explore chooses its store's file.
        pipeline::Error::Store(error @ pipeline::StoreError::NotAStore { .. }) => {
            usage(format!("{error}; choose another file with --store"))
        }
        error => pipeline_error(error),
    })?;
    eprintln!(
        "exploring {} context(s) × {} generations × {} individuals on {} worker(s) → {}",
        experiment.contexts.points.len(),
        experiment.nsga2.generations,
        experiment.nsga2.population,
        evaluator.workers(),
        store_path.display()
    );
    if let Some(note) = estimate(experiment, &store, evaluator.workers())? {
        eprintln!("{note}");
    }
    let mut progress = Progress::terminal();
    match explore::run(experiment, &mut store, evaluator, &mut progress).map_err(pipeline_error)? {
        ExploreEnd::Complete(summaries) => {
            for summary in &summaries {
                if let Some(survival) = &summary.no_walk {
                    println!("{}", no_walk(experiment, summary, survival));
                }
            }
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

/// Trials left from which a run counts as large (minutes at the least).
const LARGE_RUN: usize = 10_000;

/// Before a large exploration: what it will add to the store and, on a
/// resumed store, how long it takes at the pace of the stored trials.
fn estimate(
    experiment: &Experiment,
    store: &pipeline::Store,
    workers: usize,
) -> Result<Option<String>, CliError> {
    let totals = store.run_totals().map_err(|e| pipeline_error(e.into()))?;
    let total = experiment.contexts.points.len() * experiment.trials_per_context();
    let left = total.saturating_sub(totals.trials as usize);
    if left < LARGE_RUN {
        return Ok(None);
    }
    let megabytes = left * pipeline::config::limits::STORE_BYTES_PER_TRIAL / 1_000_000;
    let hours = |seconds: f64| format!("{:.1} h", seconds / 3600.0);
    let mut note = format!(
        "note: a large run: {left} trials left ({} of walking); the store grows by about {megabytes} MB",
        hours(left as f64 * experiment.trial.duration)
    );
    if totals.trials > 0 {
        let per_trial = totals.trial_wall_s / totals.trials as f64;
        note += &format!(
            "; at the pace of its {} stored trials ({per_trial:.2} s each), about {} on {workers} worker(s)",
            totals.trials,
            hours(per_trial * left as f64 / workers as f64)
        );
    }
    Ok(Some(note))
}

/// What to say of a context in which no trial walked: not a dead end, but
/// the longest survival and what to try next.
fn no_walk(experiment: &Experiment, summary: &ContextSummary, survival: &Survival) -> String {
    let params: Vec<String> =
        survival.params.iter().map(|(id, value)| format!("{id}={value:.4}")).collect();
    let robot = match &experiment.robot {
        RobotChoice::Builtin(name) => Some(name.clone()),
        RobotChoice::File { robot, joint_map } => Some(match joint_map {
            Some(map) => format!("{} --joint-map {}", robot.display(), map.display()),
            None => robot.display().to_string(),
        }),
        RobotChoice::External(_) => None,
    };
    let mut tries: Vec<String> = robot
        .map(|robot| {
            format!("`gaitlab robot {robot}` (the robot check: signs, actuators, standing)")
        })
        .into_iter()
        .collect();
    tries.push(
        "other ranges (`params.ranges`: wider, or around the robot's defaults) or fewer tuned \
         parameters"
            .into(),
    );
    let feedback: Vec<String> = ["cpg_feedback", "zmp_fb", "wbc"]
        .into_iter()
        .filter(|name| *name != experiment.controller_name())
        .map(|name| format!("`{name}`"))
        .collect();
    if let Some((last, others)) = feedback.split_last() {
        let names = if others.is_empty() {
            last.clone()
        } else {
            format!("{} or {last}", others.join(", "))
        };
        tries.push(format!("a controller with feedback ({names})"));
    }
    format!(
        "{}: no gait walked: all {} trials failed; the longest lasted {:.2} s of {} s (trial {}: {})\n  try: {}",
        summary.label,
        summary.totals.trials,
        survival.time,
        features::number(survival.duration),
        survival.trial_id,
        params.join(" "),
        tries.join("; ")
    )
}
