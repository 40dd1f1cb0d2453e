//! The adaptation phase (thesis Chapter 6, Algs. 4–8) and its evaluation
//! (Chapter 7), over the store's D_s. The decisions are `analysis`'s plain
//! functions; this module runs the trials they need (the identification
//! trial of x_id and the final trial of the chosen solution, at the unknown
//! context) and stores every one.
//!
//! - [`requirements`]: presets or a TOML file, checked against D_s;
//! - [`identification`]: the identification features and the settings key
//!   stored with each decision;
//! - [`online`]: one unknown terrain (`gaitlab adapt`);
//! - [`evaluation`]: many unknown values × requirements × {ID, random,
//!   naive, oracle} (`gaitlab adapt-eval`) and its tables;
//! - [`stored`]: both read back from the store (for the report).
//!
//! Every trial at an unknown context is a solution trial
//! ([`TrialSet::Adaptation`], see [`crate::solution_trials`]) keyed by (solution,
//! context): the simulator is deterministic, so a pair already stored is
//! never run again, whichever command or approach needs it, and a killed
//! evaluation resumes with the trials it had.

pub mod evaluation;
pub mod identification;
pub mod online;
pub mod requirements;
pub mod stored;

use std::collections::HashMap;

use analysis::{AnalysisError, ContextKey, IdentificationOptions, Observation};
use features::Context;

use store::{Store, TrialSet};

use crate::error::Error;
use crate::sensitivity::dataset::Dataset;
use crate::solution_trials::{Pending, StoredTrial, TrialsObserver, batch_size, run_pending};
use evaluate::Evaluator;

pub use identification::{IdFeatures, settings_key};
pub use requirements::NamedRequirements;

/// Trials of D_s solutions at unknown contexts.
const TRIALS: TrialSet = TrialSet::Adaptation;

/// The thesis's settings for `dataset` of `store`: the cut-offs of its
/// context variable (c_s = 10, c_d = 0.7 for slopes and ramps; c_s = 5, c_d = 0.8 for
/// friction and anything else) and the exploration's objectives as the
/// identification features (7.3.1).
pub fn default_options(store: &Store, dataset: &Dataset) -> Result<IdentificationOptions, Error> {
    let mut options = match dataset.variables.as_slice() {
        [one] if one == "slope" || one == "ramp" => IdentificationOptions::slope(),
        _ => IdentificationOptions::friction(),
    };
    options.features = IdFeatures::Objectives.resolve(store, &dataset.data)?;
    Ok(options)
}

/// An `analysis` error: about the dataset or the user's settings.
pub(crate) fn analysis_error(error: AnalysisError) -> Error {
    Error::usage(error.to_string())
}

/// Whether the feedback tries again after the final trial `last`, `tried`
/// final trials made so far (x_id's makes one more): `last` fell or walked
/// slower than `min_speed`, and the budget of `max_trials` allows another.
pub(crate) fn try_again(
    last: &StoredTrial,
    tried: usize,
    min_speed: f64,
    max_trials: usize,
) -> bool {
    let speed = last.measured.get("v_mean").copied().flatten();
    !analysis::satisfied(last.success, speed, min_speed) && 1 + tried < max_trials
}

/// The observation (b_new) a stored trial makes, with penalized features as in D_s.
pub fn observation(trial: &StoredTrial) -> Observation {
    Observation { success: trial.success, features: trial.penalized.clone() }
}

pub use evaluate::OPERATOR;

/// The adaptation trials of the store: which are stored, and running the
/// missing ones.
pub struct TrialCache {
    /// D_s's context variables: an unknown context's key holds their values.
    variables: Vec<String>,
    /// The context's other variables: `operator = 1` for an operator's trials.
    extra: Context,
    /// Unknown context → its test_context_id.
    ids: HashMap<ContextKey, i64>,
    trials: HashMap<(i64, i64), StoredTrial>,
}

impl TrialCache {
    /// Creates the adaptation tables if needed and records the unknown
    /// contexts (one transaction), those of `evaluator`'s trials: an
    /// operator's are not the backend's.
    pub fn open(
        store: &mut Store,
        variables: &[String],
        unknown: &[ContextKey],
        evaluator: &dyn Evaluator,
    ) -> Result<TrialCache, Error> {
        let extra = if evaluator.by_operator() {
            Context::from([(OPERATOR.to_owned(), 1.0)])
        } else {
            Context::new()
        };
        let mut cache = TrialCache {
            variables: variables.to_vec(),
            extra,
            ids: HashMap::new(),
            trials: HashMap::new(),
        };
        let contexts: Vec<Context> = unknown.iter().map(|&v| cache.context(v)).collect();
        let ids = store.open_adaptation(&contexts)?;
        cache.ids = unknown.iter().copied().zip(ids).collect();
        cache.reload(store)?;
        Ok(cache)
    }

    /// The context of the trials at `unknown`.
    fn context(&self, unknown: ContextKey) -> Context {
        let mut context = self.extra.clone();
        context.extend(crate::sensitivity::dataset::context_of(&self.variables, unknown));
        context
    }

    fn reload(&mut self, store: &Store) -> Result<(), Error> {
        let trials = store.solution_trials(TRIALS)?;
        self.trials = trials.into_iter().map(|t| ((t.solution_id, t.test_context_id), t)).collect();
        Ok(())
    }

    /// The test_context_id of an unknown context given to [`Self::open`].
    pub fn id(&self, unknown: ContextKey) -> i64 {
        self.ids[&unknown]
    }

    /// The stored trial of `solution` at `unknown`, if any.
    pub fn get(&self, solution: usize, unknown: ContextKey) -> Option<&StoredTrial> {
        self.trials.get(&(solution as i64, self.id(unknown)))
    }

    /// Runs the pairs (solution, unknown value) not yet stored (each once),
    /// then reads the store again. Returns false when the observer stopped it.
    pub fn run(
        &mut self,
        store: &mut Store,
        params: &dyn Fn(usize) -> Vec<f64>,
        pairs: &[(usize, ContextKey)],
        evaluator: &dyn Evaluator,
        observer: &mut dyn TrialsObserver,
    ) -> Result<bool, Error> {
        let mut pending: Vec<Pending> = Vec::new();
        for &(solution, unknown) in pairs {
            let key = (solution as i64, self.id(unknown));
            if self.trials.contains_key(&key)
                || pending.iter().any(|p| (p.solution_id, p.test_context_id) == key)
            {
                continue;
            }
            pending.push(Pending {
                solution_id: key.0,
                test_context_id: key.1,
                params: params(solution),
                context: self.context(unknown),
            });
        }
        if pending.is_empty() {
            return Ok(true);
        }
        let count = pending.len();
        let batch = batch_size(evaluator.workers());
        let complete = run_pending(store, TRIALS, pending, evaluator, batch, (count, 0), observer)?;
        self.reload(store)?;
        Ok(complete)
    }
}
