//! Exploration: for each context θ of Θ_t, one NSGA-II over the tuned
//! parameters, every trial stored (D_t), the final front kept (D_Pf).
//!
//! The loop is a plain driver of moo's ask/tell state machine. It knows
//! nothing about how trials run ([`Evaluator`]) or how progress is shown
//! ([`Observer`]); the store commits each generation with the optimizer state
//! that follows it, so the loop resumes from the last committed generation
//! and a resumed run is identical to an uninterrupted one.
//!
//! Contexts are explored one after the other; the trials of a generation run
//! in parallel. With `nsga2.warm_start = "neighbours"` a context's initial
//! population starts from the stored fronts of the contexts before it in
//! config order (thesis 8.4.1), which are complete whenever it starts, so a
//! resumed run seeds it alike.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use moo::Nsga2;

use crate::config::{Contexts, Experiment, Vocabulary, WarmStart};
use crate::error::Error;
use crate::objectives::{Objective, objective_vector};
use crate::seeds::{EXPLORE, derive_seed};
use analysis::GenerationStats;
use evaluate::{Backend, Evaluator, Prepared, TrialResult};
use store::{Candidate, Checkpoint, FrontRequest, GenerationRecord, Store, StoreError};

pub use store::ContextTotals;

/// A context about to be explored (or found complete).
#[derive(Debug, Clone)]
pub struct ContextStart<'a> {
    pub context_id: usize,
    pub label: &'a str,
    /// Generations already in the store (resumed from there).
    pub generations_done: usize,
    pub generations: usize,
    pub population: usize,
}

/// One committed generation.
#[derive(Debug, Clone)]
pub struct GenerationReport<'a> {
    pub context_id: usize,
    pub label: &'a str,
    /// 0-based; generation + 1 are now committed.
    pub generation: usize,
    pub generations: usize,
    pub stats: &'a GenerationStats,
    /// The first objective and its best value in this context so far.
    pub objective: &'a Objective,
    pub best: Option<f64>,
}

/// A finished context.
#[derive(Debug, Clone, PartialEq)]
pub struct ContextSummary {
    pub context_id: usize,
    pub label: String,
    /// Over all sessions.
    pub totals: ContextTotals,
    pub objective: &'static str,
    pub best: Option<f64>,
    /// Trials run and seconds spent in this session (0 when already complete).
    pub session_trials: usize,
    pub session_seconds: f64,
    /// When no trial of the context walked its whole duration: the one
    /// that lasted longest.
    pub no_walk: Option<Survival>,
}

/// The longest-lasting trial of a context in which every trial failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Survival {
    pub trial_id: i64,
    /// Seconds walked before the fall (or explosion, or error).
    pub time: f64,
    /// The trial's requested duration, s.
    pub duration: f64,
    /// Its tuned parameters, `id = value`, in genome order.
    pub params: Vec<(&'static str, f64)>,
}

/// Watches an exploration. `trial_done` is called from the worker threads.
pub trait Observer: Sync {
    fn context_started(&mut self, _start: &ContextStart) {}
    fn trial_done(&self, _result: &TrialResult) {}
    /// Return `Break` to stop after this (committed) generation.
    fn generation_done(&mut self, _report: &GenerationReport) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    fn context_done(&mut self, _summary: &ContextSummary) {}
}

/// An observer that watches nothing.
pub struct Silent;
impl Observer for Silent {}

#[derive(Debug, Clone, PartialEq)]
pub enum ExploreEnd {
    /// Every context is done.
    Complete(Vec<ContextSummary>),
    /// The observer stopped the run; the store holds what was committed.
    Stopped,
}

/// The exploration of the config at `config` into the store at `store`:
/// the experiment and its trials (MuJoCo's robot, or the config's external
/// backend, logging beside the store), checked; nothing is written yet.
/// Run it with [`evaluate::Runner::run`], then [`open_store`] and [`run`].
pub fn job(config: &Path, store: &Path) -> Result<Prepared<Experiment>, Error> {
    let experiment = crate::config::load(config, &Vocabulary::builtin())?;
    let backend = Backend::new(experiment.setup(), config, store);
    let contexts = experiment.contexts.points.clone();
    let workers = experiment.workers;
    let what = config.display().to_string();
    Ok(Prepared { input: experiment, backend, contexts, what, workers })
}

/// Where the exploration of `config` is stored unless told otherwise:
/// `runs/<config stem>.sqlite`, relative to the working directory.
pub fn default_store(config: &Path) -> PathBuf {
    let stem = config.file_stem().map_or("explore".into(), |s| s.to_string_lossy().into_owned());
    Path::new("runs").join(format!("{stem}.sqlite"))
}

/// Opens (or resumes) the store of `experiment` at `path`.
pub fn open_store(path: &Path, experiment: &Experiment) -> Result<Store, Error> {
    Ok(Store::open_exploration(path, &experiment.description())?)
}

/// Explores every context of `experiment`, resuming from the store's
/// checkpoints.
pub fn run(
    experiment: &Experiment,
    store: &mut Store,
    evaluator: &dyn Evaluator,
    observer: &mut dyn Observer,
) -> Result<ExploreEnd, Error> {
    // A session without an end time is one that crashed or was killed.
    let session = store.begin_session("explore", evaluator.workers())?;
    let mut summaries = Vec::with_capacity(experiment.contexts.points.len());
    for context_id in 0..experiment.contexts.points.len() {
        match explore_context(experiment, context_id, store, evaluator, observer)? {
            Some(summary) => summaries.push(summary),
            None => {
                store.end_session(session)?;
                return Ok(ExploreEnd::Stopped);
            }
        }
    }
    store.mark_finished()?;
    store.end_session(session)?;
    Ok(ExploreEnd::Complete(summaries))
}

/// The optimizer of a context: from its checkpoint, or new with the
/// context's own seed stream.
fn optimizer(
    experiment: &Experiment,
    context_id: usize,
    store: &Store,
) -> Result<(Nsga2, usize), StoreError> {
    match store.checkpoint(context_id)? {
        Some(checkpoint) => {
            let optimizer = serde_json::from_str(&checkpoint.optimizer).map_err(|error| {
                StoreError::Checkpoint {
                    path: store.path().to_owned(),
                    context_id,
                    message: error.to_string(),
                }
            })?;
            Ok((optimizer, checkpoint.generations_done))
        }
        None => {
            let directions = experiment.objectives.iter().map(|o| o.direction).collect();
            let seed = derive_seed(experiment.seed, EXPLORE, context_id as u64);
            let mut optimizer =
                Nsga2::new(experiment.space.n_var(), directions, experiment.nsga2.clone(), seed);
            if experiment.warm_start == WarmStart::Neighbours {
                optimizer.seed_population(warm_seeds(experiment, context_id, store)?);
            }
            Ok((optimizer, 0))
        }
    }
}

/// A warm start for context `context_id`: the distinct front genomes of the
/// contexts before it, nearest in θ first (ties: config order), front by
/// front in position order, at most a population.
fn warm_seeds(
    experiment: &Experiment,
    context_id: usize,
    store: &Store,
) -> Result<Vec<Vec<f64>>, StoreError> {
    let distance = |other: usize| context_distance(&experiment.contexts, context_id, other);
    let mut earlier: Vec<usize> = (0..context_id).collect();
    earlier.sort_by(|&a, &b| distance(a).total_cmp(&distance(b)));
    let population = experiment.nsga2.population;
    let mut seeds: Vec<Vec<f64>> = Vec::with_capacity(population);
    for other in earlier {
        for genome in store.front_genomes(other)? {
            if seeds.len() == population {
                return Ok(seeds);
            }
            if !seeds.contains(&genome) {
                seeds.push(genome);
            }
        }
    }
    Ok(seeds)
}

/// The Euclidean distance between contexts `a` and `b`, each variable
/// scaled by its range over the config's contexts (variables that never
/// change are left out).
fn context_distance(contexts: &Contexts, a: usize, b: usize) -> f64 {
    let points = &contexts.points;
    contexts
        .variables
        .iter()
        .map(|variable| {
            let values = points.iter().map(|p| p[variable]);
            let span = values.clone().fold(f64::NEG_INFINITY, f64::max)
                - values.fold(f64::INFINITY, f64::min);
            match span > 0.0 {
                true => ((points[a][variable] - points[b][variable]) / span).powi(2),
                false => 0.0,
            }
        })
        .sum::<f64>()
        .sqrt()
}

/// Runs the remaining generations of one context; None when stopped.
fn explore_context(
    experiment: &Experiment,
    context_id: usize,
    store: &mut Store,
    evaluator: &dyn Evaluator,
    observer: &mut dyn Observer,
) -> Result<Option<ContextSummary>, Error> {
    let context = &experiment.contexts.points[context_id];
    let label = features::context_label(context);
    let generations = experiment.nsga2.generations;
    let first = &experiment.objectives[0];
    let (mut optimizer, done) = optimizer(experiment, context_id, store)?;
    observer.context_started(&ContextStart {
        context_id,
        label: &label,
        generations_done: done,
        generations,
        population: experiment.nsga2.population,
    });
    let mut best = store.best_objective(context_id, &first.row())?;
    if done < generations {
        // A store that cannot take the results is refused before the trials run.
        store.ensure_writable()?;
    }
    let session_start = Instant::now();
    let mut session_trials = 0;
    for generation in done..generations {
        let started = Instant::now();
        let genomes = optimizer.ask();
        let tuned_values: Vec<Vec<f64>> =
            genomes.iter().map(|g| experiment.space.tuned_values(g)).collect();
        let batch: Vec<Vec<f64>> =
            tuned_values.iter().map(|v| experiment.space.full_from_tuned(v)).collect();
        let watcher: &dyn Observer = observer;
        let results = evaluator.evaluate(&batch, context, &|result| watcher.trial_done(result))?;
        assert_eq!(
            results.len(),
            batch.len(),
            "an evaluator must return one result per trial, in order"
        );
        let objectives: Vec<Vec<f64>> =
            results.iter().map(|r| objective_vector(&experiment.objectives, &r.outcome)).collect();
        for value in objectives.iter().map(|o| o[0]) {
            if best.is_none_or(|b| first.better(value, b)) {
                best = Some(value);
            }
        }
        optimizer.tell(objectives);
        let stats = GenerationStats::of(results.iter().map(|r| &r.outcome));
        let checkpoint = Checkpoint {
            generations_done: generation + 1,
            optimizer: serde_json::to_string(&optimizer).expect("moo::Nsga2 serialises"),
        };
        let select = |candidates: &[Candidate]| experiment.front.select(candidates);
        let front = (generation + 1 == generations).then(|| FrontRequest {
            genomes: optimizer
                .front()
                .into_iter()
                .map(|individual| individual.genome.as_slice())
                .collect(),
            select: &select,
        });
        let record = GenerationRecord {
            context_id,
            generation,
            genomes: &genomes,
            tuned_values: &tuned_values,
            results: &results,
            stats: &stats,
            wall_time: started.elapsed().as_secs_f64(),
            checkpoint: &checkpoint,
        };
        store.commit_generation(&record, front)?;
        session_trials += results.len();
        let report = GenerationReport {
            context_id,
            label: &label,
            generation,
            generations,
            stats: &stats,
            objective: first,
            best,
        };
        if observer.generation_done(&report).is_break() {
            return Ok(None);
        }
    }
    let totals = store.context_totals(context_id)?;
    let no_walk = match totals.failures == totals.trials {
        true => longest_survival(experiment, context_id, store)?,
        false => None,
    };
    let summary = ContextSummary {
        context_id,
        label,
        totals,
        objective: first.feature,
        best,
        session_trials,
        session_seconds: session_start.elapsed().as_secs_f64(),
        no_walk,
    };
    observer.context_done(&summary);
    Ok(Some(summary))
}

/// The trial of context `context_id` that lasted longest (the first of
/// equals), or `None` when the context has no trial.
fn longest_survival(
    experiment: &Experiment,
    context_id: usize,
    store: &Store,
) -> Result<Option<Survival>, Error> {
    let mut longest: Option<Survival> = None;
    store.each_trial(store::Trials::Context(context_id as i64), |trial| {
        // A trial that failed without a time (a simulator error) lasted 0 s.
        let time = trial.fall_time.unwrap_or(0.0);
        if longest.as_ref().is_none_or(|l| time > l.time) {
            let params = experiment
                .space
                .tuned
                .iter()
                .map(|p| {
                    (p.id, trial.params.get(&(p.spec_index as i64)).copied().unwrap_or(f64::NAN))
                })
                .collect();
            longest =
                Some(Survival { trial_id: trial.trial_id, time, duration: trial.duration, params });
        }
        Ok::<_, Error>(())
    })?;
    Ok(longest)
}
