//! One batch command as an MPI job (docs/mpi.md): every rank prepares the
//! command (config or store, and the trials' backend: the robot model once
//! per rank, or one external worker process per rank); rank 0 finishes the
//! command with an evaluator over the other ranks, which run its trials
//! until it is done. A command takes part through
//! [`Runner::run`](crate::Runner::run).

use features::Context;

use super::{Mpi, MpiError};
use crate::{Evaluator, JobError, Prepared, SetupError};

/// Runs one command as this rank's part of the MPI job: `prepare` on every
/// rank, then `finish` on rank 0 (its result) while the others serve
/// trials (`None`).
///
/// If a rank's preparation fails, no trial runs and every rank ends: rank 0
/// reports its own error, or names the worker ranks that failed (a worker
/// prints its own error only when rank 0 did not fail, e.g. a file missing
/// on its node), so a config error is printed once, not once per rank.
pub fn run<S, T, E: JobError>(
    prepare: impl FnOnce() -> Result<Prepared<S>, E>,
    finish: impl FnOnce(S, &dyn Evaluator) -> Result<T, E>,
) -> Result<Option<T>, E> {
    let mpi = Mpi::init().map_err(|e| SetupError::failed(e.to_string()))?;
    if mpi.size() < 2 {
        return Err(
            SetupError::usage(MpiError::TooFewRanks { size: mpi.size() }.to_string()).into()
        );
    }
    let result = mpi.abort_on_panic(|| {
        // Each rank runs its trials one at a time on a one-worker evaluator
        // of its own (rank 0's only checks that the backend starts there).
        let setup = prepare().and_then(|prepared| {
            let shape = prepared.backend.setup.error_shape();
            let backend = prepared.backend.for_rank(mpi.rank());
            let local = backend.evaluator(&prepared.contexts, &prepared.what, 1)?;
            Ok((prepared.input, local, shape))
        });
        let statuses = mpi.gather_status(setup.as_ref().err().map_or(0, E::exit_code));
        let failed_workers: Vec<usize> =
            (1..statuses.len()).filter(|&rank| statuses[rank] != 0).collect();
        match setup {
            Err(error) if mpi.is_root() => Err(error),
            // Rank 0 reports the failure (the same config, most likely).
            Err(_) if statuses[0] != 0 => Ok(None),
            Err(error) => Err(on_rank(&mpi, error)),
            Ok(_) if statuses[0] != 0 => Ok(None),
            Ok(_) if mpi.is_root() && !failed_workers.is_empty() => {
                let message = format!(
                    "rank(s) {failed_workers:?} could not set up (their messages are above); no trial ran"
                );
                let code = failed_workers.iter().map(|&rank| statuses[rank]).max().unwrap_or(1);
                Err(SetupError { message, usage: code == 2 }.into())
            }
            Ok(_) if !failed_workers.is_empty() => Ok(None),
            Ok((input, local, _)) if mpi.is_root() => {
                drop(local);
                let evaluator =
                    mpi.evaluator().map_err(|e| SetupError::failed(e.to_string()))?;
                // The evaluator is dropped before returning, whatever
                // `finish` returns: that stops the workers.
                finish(input, &evaluator).map(Some)
            }
            Ok((input, local, shape)) => {
                drop(input);
                // A trial's own faults come back as outcomes; a stopped
                // batch is the backend failing for good (an external worker
                // that cannot be restarted), which stops a local run with
                // nothing of the batch stored: here it ends the job, and a
                // rerun resumes.
                let trial = |params: &[f64], context: &Context| {
                    match local.evaluate(&[params.to_vec()], context, &|_| {}) {
                        Ok(results) => {
                            results.into_iter().next().expect("one result per trial").outcome
                        }
                        Err(stopped) => mpi.abort(&stopped.0),
                    }
                };
                mpi.serve(&trial, &shape);
                Ok(None)
            }
        }
    });
    // `mpi` is dropped here, after every rank left its part: MPI_Finalize.
    result
}

/// A worker's own error, named by its rank and node.
fn on_rank<E: JobError>(mpi: &Mpi, error: E) -> E {
    let message = format!("rank {} on {}: {error}", mpi.rank(), mpi.host());
    SetupError { message, usage: error.exit_code() == 2 }.into()
}
