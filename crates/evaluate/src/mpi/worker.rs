//! A worker rank's loop: run each trial rank 0 sends, answer, until told to
//! stop.
//!
//! The trial function is built once by the caller (robot model loaded once
//! per rank) and runs isolated exactly as in a local run
//! ([`run_isolated`]): a panic inside a trial is a failed trial, reported
//! like any other, so MPI and local stores agree on failures too.

use features::{Context, TrialOutcome};

use super::link::Link;
use super::messages::{Order, Reply};
use crate::{ErrorShape, run_isolated};

/// Serves trials from rank 0 until [`Order::Stop`]; returns how many ran.
///
/// A message that is not an order is a bug (or mismatched builds): it
/// panics, which the MPI session turns into an abort of the job.
pub fn serve<F>(link: &dyn Link, trial: &F, shape: &ErrorShape) -> usize
where
    F: Fn(&[f64], &Context) -> TrialOutcome + ?Sized,
{
    let mut trials = 0;
    loop {
        let (from, bytes) = link.receive();
        assert_eq!(from, 0, "workers take orders from rank 0 only");
        match Order::decode(&bytes).unwrap_or_else(|error| panic!("from rank 0: {error}")) {
            Order::Job { index, params, context } => {
                let result = run_isolated(trial, &params, &context, shape);
                link.send(0, &Reply { index, result }.encode());
                trials += 1;
            }
            Order::Stop => return trials,
        }
    }
}

#[cfg(test)]
mod tests {
    use std::thread;

    use features::{Failure, PenaltyMode};

    use super::*;
    use crate::mpi::dispatcher::{dispatch, stop_workers};
    use crate::mpi::link::channels::mesh;

    fn trial(params: &[f64], context: &Context) -> TrialOutcome {
        assert!(params[0] >= 0.0, "negative gain {}", params[0]);
        let features = [("v_mean".to_owned(), Some(params[0] * context["slope"]))].into();
        TrialOutcome::new(features, None, 1.0, PenaltyMode::TimeScaled)
    }

    #[test]
    fn workers_run_trials_isolated_and_stop_on_order() {
        let links = mesh(3);
        let shape = ErrorShape::catalog(1.0, PenaltyMode::TimeScaled);
        let batch: Vec<Vec<f64>> =
            (0..10).map(|i| vec![if i == 3 { -1.0 } else { i as f64 }]).collect();
        let context = Context::from([("slope".to_owned(), 2.0)]);
        let (results, served) = thread::scope(|scope| {
            let workers: Vec<_> =
                links[1..].iter().map(|link| scope.spawn(|| serve(link, &trial, &shape))).collect();
            let results = dispatch(&links[0], 3, &batch, &context, &|_| {});
            stop_workers(&links[0], 3);
            (results, workers.into_iter().map(|w| w.join().unwrap()).sum::<usize>())
        });
        assert_eq!(served, 10, "every trial ran once, and both workers stopped");
        for (i, result) in results.iter().enumerate() {
            if i == 3 {
                // As the thread pool reports a panicking trial.
                assert_eq!(result.outcome.failure, Some(Failure::Error));
                assert_eq!(
                    result.outcome.reason.as_deref(),
                    Some("trial panicked: negative gain -1")
                );
            } else {
                assert_eq!(result.outcome.features["v_mean"], Some(2.0 * i as f64));
            }
        }
    }
}
