//! [`ThreadPoolEvaluator`]: trials on threads of this process.

use features::{Context, TrialOutcome};
use rayon::prelude::*;

use crate::{ErrorShape, Evaluator, Stopped, TrialResult, run_isolated};

/// Trials on a rayon pool of a fixed number of threads in this process.
pub struct ThreadPoolEvaluator<F> {
    pool: rayon::ThreadPool,
    trial: F,
    shape: ErrorShape,
}

impl<F> ThreadPoolEvaluator<F>
where
    F: Fn(&[f64], &Context) -> TrialOutcome + Sync,
{
    pub fn new(
        workers: usize,
        trial: F,
        shape: ErrorShape,
    ) -> Result<Self, rayon::ThreadPoolBuildError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(workers.max(1))
            .thread_name(|index| format!("gaitlab-trial-{index}"))
            .build()?;
        Ok(ThreadPoolEvaluator { pool, trial, shape })
    }
}

impl<F> Evaluator for ThreadPoolEvaluator<F>
where
    F: Fn(&[f64], &Context) -> TrialOutcome + Sync,
{
    fn evaluate(
        &self,
        batch: &[Vec<f64>],
        context: &Context,
        on_done: &(dyn Fn(&TrialResult) + Sync),
    ) -> Result<Vec<TrialResult>, Stopped> {
        Ok(self.pool.install(|| {
            // Indexed parallel map: the output keeps the batch's order.
            batch
                .par_iter()
                .map(|params| {
                    let result = run_isolated(&self.trial, params, context, &self.shape);
                    on_done(&result);
                    result
                })
                .collect()
        }))
    }

    fn workers(&self) -> usize {
        self.pool.current_num_threads()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use features::{Failure, PenaltyMode};
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn trial(params: &[f64], context: &Context) -> TrialOutcome {
        if params[0] < 0.0 {
            panic!("negative gain {}", params[0]);
        }
        let features = [("v_mean".to_owned(), Some(params[0] + context["slope"]))].into();
        TrialOutcome::new(features, None, 1.0, PenaltyMode::TimeScaled)
    }

    #[test]
    fn keeps_batch_order_and_isolates_panics() {
        let shape = ErrorShape::catalog(1.0, PenaltyMode::TimeScaled);
        let evaluator = ThreadPoolEvaluator::new(2, trial, shape).unwrap();
        let batch: Vec<Vec<f64>> =
            (0..20).map(|i| vec![if i == 7 { -1.0 } else { i as f64 }]).collect();
        let context = Context::from([("slope".to_owned(), 0.5)]);
        let done = AtomicUsize::new(0);
        let results = evaluator
            .evaluate(&batch, &context, &|_| {
                done.fetch_add(1, Ordering::Relaxed);
            })
            .unwrap();
        assert_eq!(done.load(Ordering::Relaxed), 20);
        for (i, result) in results.iter().enumerate() {
            if i == 7 {
                assert_eq!(result.outcome.failure, Some(Failure::Error));
                assert_eq!(
                    result.outcome.reason.as_deref(),
                    Some("trial panicked: negative gain -1")
                );
                assert_eq!(result.outcome.features.len(), features::catalog().len());
            } else {
                assert_eq!(result.outcome.features["v_mean"], Some(i as f64 + 0.5));
            }
        }
        assert_eq!(evaluator.workers(), 2);
    }

    #[test]
    fn runs_as_many_trials_at_once_as_there_are_workers() {
        for workers in [1, 3] {
            let (in_flight, peak) = (AtomicUsize::new(0), AtomicUsize::new(0));
            let counting = |params: &[f64], context: &Context| {
                let now = in_flight.fetch_add(1, Ordering::SeqCst) + 1;
                peak.fetch_max(now, Ordering::SeqCst);
                // Long enough for the other workers to start theirs.
                std::thread::sleep(std::time::Duration::from_millis(15));
                in_flight.fetch_sub(1, Ordering::SeqCst);
                trial(params, context)
            };
            let evaluator = ThreadPoolEvaluator::new(
                workers,
                counting,
                ErrorShape::catalog(1.0, PenaltyMode::Fixed),
            )
            .unwrap();
            let batch = vec![vec![1.0]; 12];
            evaluator
                .evaluate(&batch, &Context::from([("slope".to_owned(), 0.0)]), &|_| {})
                .unwrap();
            assert_eq!(peak.load(Ordering::SeqCst), workers);
        }
    }
}
