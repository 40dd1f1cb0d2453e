//! `gaitlab adapt-eval STORE --unknown LIST --requirements R…`: the thesis's
//! evaluation of the adaptation (7.2, 7.3): ID vs random vs naive (and the
//! oracle), and the approaches beyond the thesis (feedback, between,
//! robust), at many unknown context values, with Wilcoxon tests, success
//! rates and the identification tables.

use std::path::PathBuf;

use evaluate::{Evaluator, Prepared};
use pipeline::Store;
use pipeline::adaptation::evaluation::{self, EvalEnd, EvalPlan};
use pipeline::progress::TrialsProgress;
use pipeline::sensitivity::dataset;
use pipeline::table::Table;

use crate::CliError;
use crate::common::store_error;
use crate::common::{
    IdentificationArgs, RunArgs, context_list, min_speed, pipeline_error, print_and_save,
};
use crate::error::usage;

#[derive(clap::Args)]
pub struct Args {
    /// Run store with a sensitivity dataset D_s (`gaitlab sensitivity`).
    pub(crate) store: PathBuf,
    /// The unknown context values θ_new, e.g. slope=0:12:0.5 (start:stop:step) or slope=1,3,5;
    /// for several variables every combination, e.g. height=1.6:1.9:0.1,mass=60:100:10.
    #[arg(long, value_name = "NAME=VALUES")]
    pub(crate) unknown: String,
    /// Requirements, one or more: speed, balanced-friction, balanced-slope, or
    /// TOML files (hierarchy = [...], weights = [...]); comma-separated or repeated.
    #[arg(long, value_name = "R", required = true, value_delimiter = ',')]
    pub(crate) requirements: Vec<String>,
    /// Repeat the evaluation with D_s restricted to these contexts, e.g. 0,2,4,6,8,10,12.
    #[arg(long, value_name = "LIST")]
    pub(crate) reduced: Option<String>,
    /// Also run every solution of D_s at each unknown value, and report each
    /// approach's gap to the best choice possible from D_s.
    #[arg(long)]
    pub(crate) oracle: bool,
    #[command(flatten)]
    pub(crate) identification: IdentificationArgs,
    /// m/s: the second success rate counts walks at least this fast.
    #[arg(long, value_name = "V", default_value_t = 0.0075, allow_negative_numbers = true)]
    pub(crate) min_speed: f64,
    /// Equal pairs in the Wilcoxon tests, as scipy's zero_method: pratt
    /// (ranked, then their ranks dropped: the thesis's), wilcox (dropped
    /// before ranking), zsplit (ranks split between the two sums).
    #[arg(long, value_name = "pratt|wilcox|zsplit", default_value = "pratt")]
    pub(crate) zero_method: pipeline::analysis::ZeroMethod,
    /// The feedback approach's trials at one unknown value, the
    /// identification trial included (≥ 2): after a fall or a walk slower
    /// than --min-speed, another choice at a neighbouring context.
    #[arg(long, value_name = "K", default_value_t = evaluation::DEFAULT_MAX_TRIALS)]
    pub(crate) max_trials: usize,
    /// The robust approach's margin: the fraction of a solution's nearest
    /// neighbours in parameter space (--neighbours) that must walk where it
    /// is chosen.
    #[arg(long, value_name = "FRACTION", default_value_t = 0.8)]
    pub(crate) margin: f64,
    /// The robust approach's neighbours in parameter space.
    #[arg(long, value_name = "K", default_value_t = 5)]
    pub(crate) neighbours: usize,
    #[command(flatten)]
    pub(crate) run: RunArgs,
}

pub fn run(args: Args) -> Result<(), CliError> {
    execute(&args)?;
    Ok(())
}

/// Runs (or resumes) the evaluation and prints and saves its tables; the
/// tables (none on an MPI worker rank).
pub(crate) fn execute(args: &Args) -> Result<Option<Vec<Table>>, CliError> {
    args.run.runner().run(
        || plan(args),
        |(mut store, plan), evaluator| finish(args, &mut store, &plan, evaluator),
    )
}

/// Everything checked; the store and the plan, and the trials.
fn plan(args: &Args) -> Result<Prepared<(Store, EvalPlan)>, CliError> {
    let unknown_contexts = context_list(&args.unknown, "--unknown")?;
    let reduced = match &args.reduced {
        Some(text) => Some(
            pipeline::context_list::parse_values(text, &format!("--reduced {text}"))
                .map_err(usage)?,
        ),
        None => None,
    };
    let min_speed = min_speed(Some(args.min_speed))?.expect("given");
    let robust = evaluation::robust_options(args.margin, args.neighbours).map_err(usage)?;
    evaluation::check_max_trials(args.max_trials).map_err(usage)?;
    let store = Store::open_existing(&args.store).map_err(store_error)?;
    let dataset = dataset::load(&store).map_err(pipeline_error)?;
    let unknown = unknown_contexts
        .iter()
        .map(|c| dataset.key(c, &args.unknown, "--unknown"))
        .collect::<Result<Vec<_>, _>>()
        .map_err(pipeline_error)?;
    let requirements = args
        .requirements
        .iter()
        .map(|r| {
            pipeline::adaptation::requirements::parse(r, &dataset.data).map_err(pipeline_error)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let options = args.identification.options(&store, &dataset)?;
    if let Some(values) = &reduced {
        dataset.restricted(values).map_err(pipeline_error)?;
    }
    let backend = pipeline::setup::stored_backend(&store).map_err(pipeline_error)?;
    let seed = backend.setup.seed;
    let plan = EvalPlan {
        dataset,
        unknown,
        requirements,
        reduced,
        options,
        oracle: args.oracle,
        min_speed,
        seed,
        zero_method: args.zero_method,
        max_trials: args.max_trials,
        robust,
    };
    let what = format!("--unknown {}", args.unknown);
    Ok(Prepared { input: (store, plan), backend, contexts: unknown_contexts, what, workers: None })
}

fn finish(
    args: &Args,
    store: &mut Store,
    plan: &EvalPlan,
    evaluator: &dyn Evaluator,
) -> Result<Vec<Table>, CliError> {
    let (options, dataset) = (&plan.options, &plan.dataset);
    eprintln!(
        "adapt-eval: {} unknown values × {} requirements × {} approaches on {} worker(s); D_s: {} solutions × {} contexts",
        plan.unknown.len(),
        plan.requirements.len(),
        pipeline::analysis::Approach::in_order(plan.oracle).len(),
        evaluator.workers(),
        dataset.solutions.len(),
        dataset.data.contexts().len()
    );
    let mut progress = TrialsProgress::terminal("adapt-eval");
    let EvalEnd::Complete(result) =
        evaluation::run(plan, store, evaluator, &mut progress).map_err(pipeline_error)?
    else {
        return Err(CliError::Failed(anyhow::anyhow!("the evaluation stopped before its end")));
    };
    println!(
        "identification: c_s = {}, c_d = {}, mode {}, features {}; random baseline seeded from the experiment's seed {}; Wilcoxon zero_method {}\n",
        options.min_successes,
        options.dispersion_ratio,
        args.identification.mode,
        args.identification.describe_features(options, dataset),
        plan.seed,
        plan.zero_method
    );
    let tables = result.tables();
    print_and_save(&tables, &args.store)?;
    println!("per-trial results: gaitlab export {} --table adaptation", args.store.display());
    Ok(tables)
}
