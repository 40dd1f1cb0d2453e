//! The stages of the commands (`explore`, `sensitivity`, `adapt`,
//! `adapt-eval`) on trials run here, with the GIL released while they run,
//! progress reported to Python and Ctrl-C honoured after each commit
//! ([`Watch`]).

use std::path::PathBuf;

use evaluate::Evaluator;
use features::Context;
use pipeline::Store;
use pipeline::adaptation::IdFeatures;
use pipeline::adaptation::evaluation::{self, EvalEnd, EvalPlan};
use pipeline::adaptation::online::{self, AdaptPlan};
use pipeline::analysis::{IdentificationMode, IdentificationOptions, ZeroMethod};
use pipeline::explore::ExploreEnd;
use pipeline::sensitivity::dataset::Dataset;
use pipeline::sensitivity::{Plan, dataset};
use pipeline::table::Table;
use pyo3::prelude::*;

use crate::errors::{self, ConfigError, usage};
use crate::progress::Watch;

/// A result table: name, title and CSV.
type TableText = (String, String, String);

fn texts(tables: &[Table]) -> Vec<TableText> {
    tables.iter().map(|t| (t.name.clone(), t.title.clone(), t.csv())).collect()
}

fn workers(asked: Option<usize>) -> PyResult<usize> {
    evaluate::workers(asked).map_err(|e| errors::setup(e, usage))
}

/// `NAME=VALUES[,NAME=VALUES…]` (as on the command line) → the contexts.
fn context_list(text: &str, what: &str) -> PyResult<Vec<Context>> {
    pipeline::context_list::parse_grid(text, what).map_err(usage)
}

fn stopped(stage: &str) -> PyErr {
    errors::Error::new_err(format!("the {stage} stopped before its end"))
}

/// Explores every context of the config into the store (created, or
/// resumed when it holds the same experiment); returns the store's path.
#[pyfunction]
#[pyo3(signature = (config, store=None, workers=None, progress=None))]
pub fn explore(
    py: Python<'_>,
    config: PathBuf,
    store: Option<PathBuf>,
    workers: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<PathBuf> {
    let path = store.unwrap_or_else(|| pipeline::explore::default_store(&config));
    let mut watch = Watch::new("explore", progress);
    let result = py.detach(|| {
        let prepared = pipeline::explore::job(&config, &path).map_err(errors::config)?;
        let workers = self::workers(workers.or(prepared.workers))?;
        let evaluator =
            prepared.evaluator(workers).map_err(|e| errors::setup(e, ConfigError::new_err))?;
        let experiment = prepared.input;
        let mut store =
            pipeline::explore::open_store(&path, &experiment).map_err(errors::pipeline)?;
        let stored = store.run_totals().map_err(errors::store)?.trials;
        let total = experiment.contexts.points.len() * experiment.trials_per_context();
        watch.start(total, usize::try_from(stored).unwrap_or(0));
        match pipeline::explore::run(&experiment, &mut store, evaluator.as_ref(), &mut watch)
            .map_err(errors::pipeline)?
        {
            ExploreEnd::Complete(_) => Ok(()),
            ExploreEnd::Stopped => Err(stopped("exploration")),
        }
    });
    watch.outcome(result)?;
    Ok(path)
}

/// The sensitivity analysis (D_s) of an explored store; returns its tables.
#[pyfunction]
#[pyo3(signature = (store, contexts=None, min_speed=None, workers=None, progress=None))]
pub fn sensitivity(
    py: Python<'_>,
    store: PathBuf,
    contexts: Option<String>,
    min_speed: Option<f64>,
    workers: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Vec<TableText>> {
    if let Some(v) = min_speed.filter(|v| !v.is_finite()) {
        return Err(usage(format!("min_speed = {v}: must be a finite number of m/s")));
    }
    let mut watch = Watch::new("sensitivity", progress);
    let result = py.detach(|| {
        let text = contexts.as_deref().unwrap_or_default();
        let contexts = if text.is_empty() { Vec::new() } else { context_list(text, "contexts")? };
        let plan = Plan { min_speed, contexts };
        let prepared = pipeline::sensitivity::job(&store, plan, format!("contexts {text}"))
            .map_err(errors::pipeline)?;
        let evaluator =
            prepared.evaluator(self::workers(workers)?).map_err(|e| errors::setup(e, usage))?;
        let (mut store, plan) = prepared.input;
        let summary = pipeline::sensitivity::run(&plan, &mut store, evaluator.as_ref(), &mut watch)
            .map_err(errors::pipeline)?;
        if !summary.complete {
            return Err(stopped("sensitivity analysis"));
        }
        let input = pipeline::sensitivity::report_input(&store).map_err(errors::pipeline)?;
        Ok(texts(&pipeline::sensitivity::tables::tables(&input)))
    });
    watch.outcome(result)
}

/// The identification's options for D_s of `store`: the thesis's defaults
/// (its cut-offs, the objectives as features), overridden (the stages check
/// them).
fn options(
    store: &Store,
    dataset: &Dataset,
    c_s: Option<usize>,
    c_d: Option<f64>,
    mode: Option<&str>,
    features: Option<&str>,
) -> PyResult<IdentificationOptions> {
    let mut options =
        pipeline::adaptation::default_options(store, dataset).map_err(errors::pipeline)?;
    options.min_successes = c_s.unwrap_or(options.min_successes);
    options.dispersion_ratio = c_d.unwrap_or(options.dispersion_ratio);
    options.mode = match mode {
        None | Some("thesis") => IdentificationMode::Thesis,
        Some("normalized") => IdentificationMode::Normalized,
        Some(other) => {
            return Err(usage(format!("mode `{other}`: allowed: thesis, normalized")));
        }
    };
    if let Some(features) = features {
        let features: IdFeatures = features.parse().map_err(|e: String| usage(e))?;
        options.features = features.resolve(store, &dataset.data).map_err(errors::pipeline)?;
    }
    Ok(options)
}

/// One online adaptation to the unknown context `name = unknown`; returns
/// `gaitlab adapt --json`'s report (JSON text).
#[pyfunction]
#[pyo3(signature = (store, context, requirements, naive, c_s, c_d, mode, features, max_trials, min_speed, workers=None, progress=None))]
#[allow(clippy::too_many_arguments)] // the keywords of `gaitlab.adapt`
pub fn adapt(
    py: Python<'_>,
    store: PathBuf,
    context: String,
    requirements: String,
    naive: bool,
    c_s: Option<usize>,
    c_d: Option<f64>,
    mode: Option<String>,
    features: Option<String>,
    max_trials: usize,
    min_speed: f64,
    workers: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    if !min_speed.is_finite() {
        return Err(usage(format!("min_speed = {min_speed}: must be a finite number of m/s")));
    }
    let mut watch = Watch::new("adapt", progress);
    let result = py.detach(|| {
        let workers = self::workers(workers)?;
        let context = pipeline::context_list::one_context(&context, "context").map_err(usage)?;
        let mut store = Store::open_existing(&store).map_err(errors::store)?;
        let dataset = dataset::load(&store).map_err(errors::pipeline)?;
        let given = features::context_label(&context);
        let unknown = dataset.key(&context, &given, "context").map_err(errors::pipeline)?;
        let requirements = pipeline::adaptation::requirements::parse(&requirements, &dataset.data)
            .map_err(errors::pipeline)?;
        let options = options(&store, &dataset, c_s, c_d, mode.as_deref(), features.as_deref())?;
        let backend = pipeline::setup::stored_backend(&store).map_err(errors::pipeline)?;
        let evaluator = backend
            .evaluator(&[context], &format!("context {given}"), workers)
            .map_err(|e| errors::setup(e, usage))?;
        let plan =
            AdaptPlan { dataset, unknown, options, requirements, naive, max_trials, min_speed };
        let result = online::run(&plan, &mut store, evaluator.as_ref(), &mut watch)
            .map_err(errors::pipeline)?;
        let report = online::report(&store, &plan, &result).map_err(errors::pipeline)?;
        Ok(report.to_string())
    });
    watch.outcome(result)
}

/// The evaluation of the adaptation at many unknown values (`gaitlab
/// adapt-eval`); returns its tables.
#[pyfunction]
#[pyo3(signature = (store, unknown, requirements, reduced, oracle, c_s, c_d, mode, features, zero_method, min_speed, max_trials, margin, neighbours, workers=None, progress=None))]
#[allow(clippy::too_many_arguments)] // the keywords of `gaitlab.adapt_eval`
pub fn adapt_eval(
    py: Python<'_>,
    store: PathBuf,
    unknown: String,
    requirements: Vec<String>,
    reduced: Option<String>,
    oracle: bool,
    c_s: Option<usize>,
    c_d: Option<f64>,
    mode: Option<String>,
    features: Option<String>,
    zero_method: Option<String>,
    min_speed: f64,
    max_trials: usize,
    margin: f64,
    neighbours: usize,
    workers: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Vec<TableText>> {
    if !min_speed.is_finite() {
        return Err(usage(format!("min_speed = {min_speed}: must be a finite number of m/s")));
    }
    if requirements.is_empty() {
        return Err(usage("requirements: give at least one"));
    }
    let mut watch = Watch::new("adapt-eval", progress);
    let result = py.detach(|| {
        let unknown_contexts = context_list(&unknown, "unknown")?;
        let reduced = match &reduced {
            Some(text) => Some(
                pipeline::context_list::parse_values(text, &format!("reduced {text}"))
                    .map_err(usage)?,
            ),
            None => None,
        };
        let mut store = Store::open_existing(&store).map_err(errors::store)?;
        let dataset = dataset::load(&store).map_err(errors::pipeline)?;
        let keys = unknown_contexts
            .iter()
            .map(|c| dataset.key(c, &unknown, "unknown"))
            .collect::<Result<Vec<_>, _>>()
            .map_err(errors::pipeline)?;
        let requirements = requirements
            .iter()
            .map(|r| pipeline::adaptation::requirements::parse(r, &dataset.data))
            .collect::<Result<Vec<_>, _>>()
            .map_err(errors::pipeline)?;
        let options = options(&store, &dataset, c_s, c_d, mode.as_deref(), features.as_deref())?;
        if let Some(values) = &reduced {
            dataset.restricted(values).map_err(errors::pipeline)?;
        }
        let backend = pipeline::setup::stored_backend(&store).map_err(errors::pipeline)?;
        let evaluator: Box<dyn Evaluator> = backend
            .evaluator(&unknown_contexts, &format!("unknown {unknown}"), self::workers(workers)?)
            .map_err(|e| errors::setup(e, usage))?;
        let zero_method = match zero_method.as_deref() {
            None => ZeroMethod::default(),
            Some(name) => name.parse::<ZeroMethod>().map_err(usage)?,
        };
        let plan = EvalPlan {
            dataset,
            unknown: keys,
            requirements,
            reduced,
            options,
            oracle,
            zero_method,
            min_speed,
            seed: backend.setup.seed,
            max_trials,
            robust: pipeline::adaptation::evaluation::robust_options(margin, neighbours)
                .map_err(usage)?,
        };
        match evaluation::run(&plan, &mut store, evaluator.as_ref(), &mut watch)
            .map_err(errors::pipeline)?
        {
            EvalEnd::Complete(result) => Ok(texts(&result.tables())),
            EvalEnd::Stopped => Err(stopped("evaluation")),
        }
    });
    watch.outcome(result)
}
