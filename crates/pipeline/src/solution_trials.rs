//! Trials of stored solutions in given contexts, committed in batches: the
//! sensitivity dataset D_s (every front solution in every context of Θ_s)
//! and the adaptation trials (solutions at unknown contexts) are both sets
//! of (solution, context) → outcome, run and stored the same way (see
//! [`store::trial_sets`]): a rerun runs only the pairs that are missing.

use std::ops::ControlFlow;

use features::Context;
use store::{SolutionTrial, Store, TrialSet};

use crate::error::Error;
use evaluate::{Evaluator, TrialResult};

pub use store::StoredTrial;

/// A trial still to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Pending {
    pub solution_id: i64,
    pub test_context_id: i64,
    /// The full parameter vector.
    pub params: Vec<f64>,
    pub context: Context,
}

/// Watches a run of pending trials. `trial_done` is called from the worker threads.
pub trait TrialsObserver: Sync {
    /// `total` trials in the set, `done` of them already stored.
    fn started(&mut self, _total: usize, _done: usize) {}
    fn trial_done(&self, _result: &TrialResult) {}
    /// After each committed batch; `Break` stops the run there.
    fn batch_done(&mut self, _done: usize, _total: usize) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    fn finished(&mut self) {}
}

/// An observer that watches nothing.
pub struct Quiet;
impl TrialsObserver for Quiet {}

/// Trials per committed batch: enough to keep every worker busy, few enough
/// that a kill loses little.
pub fn batch_size(workers: usize) -> usize {
    (4 * workers).max(8)
}

/// Runs `pending` (all in one transaction per batch of at most `batch`
/// trials of one context) and stores them; `total` and `done` describe the
/// whole set for the observer. Returns false when the observer stopped it.
pub fn run_pending(
    store: &mut Store,
    set: TrialSet,
    mut pending: Vec<Pending>,
    evaluator: &dyn Evaluator,
    batch: usize,
    (total, mut done): (usize, usize),
    observer: &mut dyn TrialsObserver,
) -> Result<bool, Error> {
    if !pending.is_empty() {
        // A store that cannot take the results is refused before the trials run.
        store.ensure_writable()?;
    }
    // Context by context (the evaluator runs one context per batch), then by solution.
    pending.sort_by_key(|p| (p.test_context_id, p.solution_id));
    observer.started(total, done);
    let mut start = 0;
    while start < pending.len() {
        let context_id = pending[start].test_context_id;
        let end = (start..pending.len())
            .take(batch.max(1))
            .take_while(|&i| pending[i].test_context_id == context_id)
            .last()
            .expect("at least one pending trial")
            + 1;
        let chunk = &pending[start..end];
        let params: Vec<Vec<f64>> = chunk.iter().map(|p| p.params.clone()).collect();
        let watcher: &dyn TrialsObserver = observer;
        let results =
            evaluator.evaluate(&params, &chunk[0].context, &|result| watcher.trial_done(result))?;
        assert_eq!(
            results.len(),
            chunk.len(),
            "an evaluator must return one result per trial, in order"
        );
        let trials: Vec<SolutionTrial> = chunk
            .iter()
            .zip(&results)
            .map(|(item, result)| SolutionTrial {
                solution_id: item.solution_id,
                test_context_id: item.test_context_id,
                result,
            })
            .collect();
        store.commit_solution_trials(set, &trials)?;
        done += chunk.len();
        start = end;
        if observer.batch_done(done, total).is_break() {
            return Ok(false);
        }
    }
    observer.finished();
    Ok(true)
}
