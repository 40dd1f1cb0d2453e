//! The adaptation phase (thesis Chapter 6, Algs. 4–8) and its evaluation
//! (Chapter 7), over the store's D_s. The decisions are `analysis`'s plain
//! functions; this module runs the trials they need (the identification
//! trial of x_id and the final trial of the chosen solution, at the unknown
//! context) and stores every one.
//!
//! - [`requirements`]: presets or a TOML file, checked against D_s;
//! - [`online`]: one unknown terrain (`gaitlab adapt`);
//! - [`evaluation`]: many unknown values × requirements × {ID, random,
//!   naive, oracle} (`gaitlab adapt-eval`) and its tables;
//! - [`stored`]: both read back from the store (for the report).
//!
//! Every trial at an unknown context is a solution trial (prefix
//! `adaptation`, see [`crate::solution_trials`]) keyed by (solution,
//! context): the simulator is deterministic, so a pair already stored is
//! never run again, whichever command or approach needs it, and a killed
//! evaluation resumes with the trials it had.

pub mod evaluation;
pub mod online;
pub mod requirements;
pub mod stored;

use std::collections::HashMap;

use analysis::{AnalysisError, IdentificationOptions, Observation};
use features::Context;

use crate::error::LabError;
use crate::evaluate::Evaluator;
use crate::solution_trials::{
    Pending, StoredTrial, TrialTables, TrialsObserver, batch_size, run_pending,
};
use crate::store::{Store, StoreError};

pub use requirements::NamedRequirements;

pub const SCHEMA_VERSION: &str = "1";

/// Trials of D_s solutions at unknown contexts.
pub const TRIALS: TrialTables = TrialTables { prefix: "adaptation" };

fn create_sql() -> String {
    format!(
        "{}
        -- One decision of adapt-eval (or adapt): which solution an approach chose.
        CREATE TABLE IF NOT EXISTS adaptation_results (
            settings        TEXT NOT NULL,     -- c_s, c_d, mode (and seed) of the identification
            dataset         TEXT NOT NULL,     -- full | reduced:0,2,4 (the contexts D_s was restricted to)
            test_context_id INTEGER NOT NULL REFERENCES adaptation_contexts (test_context_id),  -- θ_new
            requirements    TEXT NOT NULL,     -- preset name or file, as given
            approach        TEXT NOT NULL,     -- id | random | naive | oracle
            theta           REAL,              -- the context chosen at: θ_id (id), the draw (random); NULL otherwise
            solution_id     INTEGER NOT NULL,  -- the chosen solution; its trial: adaptation_trials
            PRIMARY KEY (settings, dataset, test_context_id, requirements, approach)
        );
        -- The identification of each unknown context (Figs. 7.1–7.3).
        CREATE TABLE IF NOT EXISTS adaptation_identifications (
            settings        TEXT NOT NULL,
            dataset         TEXT NOT NULL,
            test_context_id INTEGER NOT NULL REFERENCES adaptation_contexts (test_context_id),
            id_solution     INTEGER NOT NULL,  -- x_id
            theta_id        REAL NOT NULL,     -- the identified context θ_id
            distance        REAL NOT NULL,     -- of b_new to the nearest B_id row (normalized features)
            outcome_matched INTEGER NOT NULL,  -- 0/1: compared with B_id rows of the same outcome
            random_theta    REAL,              -- the random baseline's draw (NULL: gaitlab adapt)
            PRIMARY KEY (settings, dataset, test_context_id)
        );
        -- Each online adaptation (gaitlab adapt): its choices are the id (and
        -- naive) rows of adaptation_results, which adapt-eval may share.
        CREATE TABLE IF NOT EXISTS adaptation_online (
            settings        TEXT NOT NULL,
            test_context_id INTEGER NOT NULL REFERENCES adaptation_contexts (test_context_id),
            requirements    TEXT NOT NULL,
            naive           INTEGER NOT NULL,  -- 0/1: the naive choice walked there too
            PRIMARY KEY (settings, test_context_id, requirements)
        );",
        TRIALS.create_sql()
    )
}

/// The thesis's cut-offs for the context variable: c_s = 10, c_d = 0.7
/// for slopes, c_s = 5, c_d = 0.8 for friction (and anything else).
pub fn default_options(variable: &str) -> IdentificationOptions {
    match variable {
        "slope" => IdentificationOptions::slope(),
        _ => IdentificationOptions::friction(),
    }
}

/// An `analysis` error: about the dataset or the user's settings.
pub(crate) fn analysis_error(error: AnalysisError) -> LabError {
    LabError::usage(error.to_string())
}

/// The observation (b_new) a stored trial makes, with penalized features as in D_s.
pub fn observation(trial: &StoredTrial) -> Observation {
    Observation { success: trial.success, features: trial.penalized.clone() }
}

/// The context variable that keeps an operator's trials (the physical
/// robot's, typed in) apart from the backend's at the same unknown value:
/// `operator=1, slope=3` is not `slope=3`.
pub const OPERATOR: &str = "operator";

/// The adaptation trials of the store: which are stored, and running the
/// missing ones.
pub struct TrialCache {
    variable: String,
    /// The context's other variables: `operator = 1` for an operator's trials.
    extra: Context,
    /// Unknown value (bits) → its test_context_id.
    ids: HashMap<u64, i64>,
    trials: HashMap<(i64, i64), StoredTrial>,
}

impl TrialCache {
    /// Creates the adaptation tables if needed and records the unknown
    /// contexts (one transaction), those of `evaluator`'s trials: an
    /// operator's are not the backend's.
    pub fn open(
        store: &mut Store,
        variable: &str,
        unknown: &[f64],
        evaluator: &dyn Evaluator,
    ) -> Result<TrialCache, LabError> {
        let path = store.path().to_owned();
        let fail = |source| LabError::Store(StoreError::Sqlite { path: path.clone(), source });
        let extra = if evaluator.by_operator() {
            Context::from([(OPERATOR.to_owned(), 1.0)])
        } else {
            Context::new()
        };
        let mut cache = TrialCache {
            variable: variable.to_owned(),
            extra,
            ids: HashMap::new(),
            trials: HashMap::new(),
        };
        let contexts: Vec<Context> = unknown.iter().map(|&v| cache.context(v)).collect();
        let tx = store.transaction()?;
        tx.execute_batch(&create_sql()).map_err(fail)?;
        tx.execute(
            "INSERT OR IGNORE INTO meta (key, value) VALUES ('schema.adaptation', ?1)",
            [SCHEMA_VERSION],
        )
        .map_err(fail)?;
        let ids = TRIALS.ensure_contexts(&tx, &contexts).map_err(fail)?;
        tx.commit().map_err(fail)?;
        cache.ids = unknown.iter().map(|v| v.to_bits()).zip(ids).collect();
        cache.reload(store)?;
        Ok(cache)
    }

    /// The context of the trials at `unknown`.
    fn context(&self, unknown: f64) -> Context {
        let mut context = self.extra.clone();
        context.insert(self.variable.clone(), unknown);
        context
    }

    fn reload(&mut self, store: &Store) -> Result<(), LabError> {
        let trials = TRIALS.trials(store.connection()).map_err(crate::error::sql(store))?;
        self.trials = trials.into_iter().map(|t| ((t.solution_id, t.test_context_id), t)).collect();
        Ok(())
    }

    /// The test_context_id of an unknown value given to [`Self::open`].
    pub fn id(&self, unknown: f64) -> i64 {
        self.ids[&(unknown + 0.0).to_bits()]
    }

    /// The stored trial of `solution` at `unknown`, if any.
    pub fn get(&self, solution: usize, unknown: f64) -> Option<&StoredTrial> {
        self.trials.get(&(solution as i64, self.id(unknown)))
    }

    /// Runs the pairs (solution, unknown value) not yet stored (each once),
    /// then reads the store again. Returns false when the observer stopped it.
    pub fn run(
        &mut self,
        store: &mut Store,
        params: &dyn Fn(usize) -> Vec<f64>,
        pairs: &[(usize, f64)],
        evaluator: &dyn Evaluator,
        observer: &mut dyn TrialsObserver,
    ) -> Result<bool, LabError> {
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
