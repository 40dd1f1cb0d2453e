//! Every way a batch of trials gets run: the one swappable piece between a
//! stage (exploration, sensitivity, adaptation) and whatever runs its trials.
//!
//! - [`Evaluator`]: runs a batch, results in batch order, or says why it
//!   gave the batch up ([`Stopped`]);
//! - [`ThreadPoolEvaluator`]: MuJoCo (or any trial function) on threads here;
//! - [`external`]: worker processes of any program over JSON lines, or an
//!   operator typing the results in;
//! - `mpi` (cargo feature `mpi`): the ranks of an MPI job;
//! - [`backend`]: a stored or configured trial setup → its evaluator;
//! - [`run`]: a batch command's preparation and run, on workers here or as
//!   an MPI job.
//!
//! A trial is a function of the full parameter vector and the context. Each
//! trial is isolated: a panic of the controller or the simulator becomes a
//! failed trial ([`features::Failure::Error`]) with the panic message as its
//! reason, and the batch goes on.

pub mod backend;
pub mod external;
#[cfg(feature = "mpi")]
pub mod mpi;
pub mod run;
mod threads;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use features::{Context, PenaltyMode, TrialOutcome};

pub use backend::{Backend, BackendError, RobotChoice, TrialSetup};
pub use external::OPERATOR;
pub use features::TrialResult;
pub use run::{JobError, MAX_WORKERS, Prepared, Runner, SetupError, workers};
pub use threads::ThreadPoolEvaluator;

/// Runs batches of trials. Results come back in batch order, and must not
/// depend on how the work is spread (so results never depend on workers).
pub trait Evaluator {
    /// One trial per full parameter vector of `batch`, all in `context`;
    /// `on_done` is called as each trial finishes (from any thread). A
    /// trial's own failure is a result; `Err` means that the batch could
    /// not be run at all.
    fn evaluate(
        &self,
        batch: &[Vec<f64>],
        context: &Context,
        on_done: &(dyn Fn(&TrialResult) + Sync),
    ) -> Result<Vec<TrialResult>, Stopped>;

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
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct Stopped(pub String);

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

/// Runs `trial` once, turning a panic (the controller's or the
/// simulator's: foreign code) into an error outcome.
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
            let message = sim::panic_text(payload.as_ref()).unwrap_or("(no message)");
            shape.outcome(format!("trial panicked: {message}"))
        });
    TrialResult { outcome, wall_time: start.elapsed().as_secs_f64() }
}
