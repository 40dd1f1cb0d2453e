//! How a batch of trials is evaluated: the one swappable piece between the
//! exploration loop and whatever runs trials (threads here; external
//! processes or MPI later).
//!
//! A trial is a function of the full parameter vector and the context. Each
//! trial is isolated: a panic becomes a failed trial
//! ([`features::Failure::Error`]) with the panic message as its reason, and
//! the batch goes on.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use features::{Context, PenaltyMode, TrialOutcome};

pub use features::TrialResult;
use rayon::prelude::*;

/// Runs batches of trials. Results come back in batch order, and must not
/// depend on how the work is spread (so results never depend on workers).
pub trait Evaluator {
    /// One trial per full parameter vector of `batch`, all in `context`;
    /// `on_done` is called as each trial finishes (from any thread).
    fn evaluate(
        &self,
        batch: &[Vec<f64>],
        context: &Context,
        on_done: &(dyn Fn(&TrialResult) + Sync),
    ) -> Vec<TrialResult>;

    /// How many trials run at once.
    fn workers(&self) -> usize;

    /// Whether a person runs the trials (on the physical robot) and types
    /// the results: such trials are stored apart from the backend's.
    fn by_operator(&self) -> bool {
        false
    }
}

/// Why an evaluator gave up a batch (an operator's input ended; an external
/// worker cannot be restarted): nothing of the batch is returned, so nothing
/// of it is stored, and the same command resumes once the cause is fixed.
/// [`Evaluator::evaluate`] returns results only, so this travels as a
/// panic's payload ([`Stopped::raise`]); the command line reports it as an
/// error, without a panic's noise.
#[derive(Debug, Clone, PartialEq)]
pub struct Stopped(pub String);

impl Stopped {
    pub fn raise(message: String) -> ! {
        std::panic::panic_any(Stopped(message))
    }
}

/// What a trial that could not run reports: its features (all undefined),
/// duration and penalty mode, as any other failed trial.
#[derive(Debug, Clone)]
pub struct ErrorShape {
    pub feature_names: Vec<&'static str>,
    pub duration: f64,
    pub penalty: PenaltyMode,
}

impl ErrorShape {
    /// Every catalog feature, so error trials have the same feature rows as others.
    pub fn catalog(duration: f64, penalty: PenaltyMode) -> Self {
        ErrorShape {
            feature_names: features::catalog().iter().map(|f| f.name).collect(),
            duration,
            penalty,
        }
    }

    pub fn outcome(&self, reason: String) -> TrialOutcome {
        TrialOutcome::error(reason, &self.feature_names, self.duration, self.penalty)
    }
}

/// Runs `trial` once, turning a panic into an error outcome.
pub fn run_isolated<F>(
    trial: &F,
    params: &[f64],
    context: &Context,
    shape: &ErrorShape,
) -> TrialResult
where
    F: Fn(&[f64], &Context) -> TrialOutcome + ?Sized,
{
    let start = Instant::now();
    // The trial's state is dropped with the panic; nothing shared is left
    // half-updated, so asserting unwind safety is sound.
    let outcome =
        catch_unwind(AssertUnwindSafe(|| trial(params, context))).unwrap_or_else(|payload| {
            shape.outcome(format!("trial panicked: {}", panic_message(payload.as_ref())))
        });
    TrialResult { outcome, wall_time: start.elapsed().as_secs_f64() }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        (*text).to_owned()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "(no message)".to_owned()
    }
}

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
    ) -> Vec<TrialResult> {
        self.pool.install(|| {
            // Indexed parallel map: the output keeps the batch's order.
            batch
                .par_iter()
                .map(|params| {
                    let result = run_isolated(&self.trial, params, context, &self.shape);
                    on_done(&result);
                    result
                })
                .collect()
        })
    }

    fn workers(&self) -> usize {
        self.pool.current_num_threads()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use features::Failure;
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
        let results = evaluator.evaluate(&batch, &context, &|_| {
            done.fetch_add(1, Ordering::Relaxed);
        });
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
            evaluator.evaluate(&batch, &Context::from([("slope".to_owned(), 0.0)]), &|_| {});
            assert_eq!(peak.load(Ordering::SeqCst), workers);
        }
    }
}
