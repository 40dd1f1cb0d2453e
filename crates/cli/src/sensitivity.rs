//! `gaitlab sensitivity STORE`: every solution of every stored front tested
//! in every context of Θ_s (D_s), then the thesis's sensitivity tables.

use std::path::{Path, PathBuf};

use features::context_label;
use pipeline::Store;
use pipeline::analysis::sensitivity::ReportInput;
use pipeline::progress::TrialsProgress;
use pipeline::sensitivity::{self, Plan, Summary};

use crate::CliError;
use crate::common::{RunArgs, context_list, min_speed, pipeline_error, print_and_save};
use evaluate::Prepared;

#[derive(clap::Args)]
pub struct Args {
    /// Run store written by `gaitlab explore`; D_s is added to it.
    pub(crate) store: PathBuf,
    /// Contexts to test besides the explored ones (Θ_s = Θ_t ∪ these), e.g.
    /// slope=0:12:1 (start:stop:step) or slope=1,3,5.
    #[arg(long, value_name = "NAME=VALUES")]
    pub(crate) contexts: Option<String>,
    /// m/s: only front solutions at least this fast in their own context are
    /// tested, and a success must reach it (thesis: 0.0075 for slopes).
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    pub(crate) min_speed: Option<f64>,
    #[command(flatten)]
    pub(crate) run: RunArgs,
}

pub fn run(args: Args) -> Result<(), CliError> {
    if let Some((summary, input)) = execute(&args)? {
        print_summary(&summary, &args.store);
        print_and_save(&pipeline::sensitivity::tables::tables(&input), &args.store)?;
    }
    Ok(())
}

/// Runs (or resumes) the sensitivity analysis; D_s's state and the tables'
/// input (none on an MPI worker rank).
pub(crate) fn execute(args: &Args) -> Result<Option<(Summary, ReportInput)>, CliError> {
    args.run.runner().run(
        || plan(args),
        |(mut store, plan), evaluator| {
            let mut progress = TrialsProgress::terminal("sensitivity");
            let summary = sensitivity::run(&plan, &mut store, evaluator, &mut progress)
                .map_err(pipeline_error)?;
            let input = sensitivity::report_input(&store).map_err(pipeline_error)?;
            Ok((summary, input))
        },
    )
}

/// The plan from the arguments, and the job of the store.
fn plan(args: &Args) -> Result<Prepared<(Store, Plan)>, CliError> {
    let contexts = match &args.contexts {
        Some(text) => context_list(text, "--contexts")?,
        None => Vec::new(),
    };
    let plan = Plan { min_speed: min_speed(args.min_speed)?, contexts };
    let what = format!("--contexts {}", args.contexts.as_deref().unwrap_or_default());
    sensitivity::job(&args.store, plan, what).map_err(pipeline_error)
}

pub(crate) fn print_summary(summary: &Summary, store: &Path) {
    let labels: Vec<String> = summary.contexts.iter().map(context_label).collect();
    println!(
        "D_s: {} solutions × {} contexts = {} trials ({} stored before this run) → {}",
        summary.solutions,
        labels.len(),
        summary.trials,
        summary.already,
        store.display()
    );
    println!("Θ_s: {}", labels.join(", "));
    if !summary.added.is_empty() {
        println!(
            "added to Θ_s now: {}",
            summary.added.iter().map(context_label).collect::<Vec<_>>().join(", ")
        );
    }
    println!();
}
