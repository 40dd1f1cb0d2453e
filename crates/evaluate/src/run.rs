//! A batch command from start to end: `prepare` (every check, before
//! anything is written: the command's input and the [`Backend`] of its
//! trials), then `finish` with the evaluator the [`Runner`] chose, worker
//! threads or processes here, or the ranks of an MPI job.

use std::fmt;

use features::Context;

use crate::{Backend, Evaluator};

/// Why a command cannot run its trials (a backend that does not start, a
/// context it refuses, an MPI job set up wrong); nothing has run yet.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct SetupError {
    /// Names the file, field or value and what to do.
    pub message: String,
    /// Whether the user's input is at fault (exit status 2).
    pub usage: bool,
}

impl SetupError {
    pub fn usage(message: impl Into<String>) -> Self {
        SetupError { message: message.into(), usage: true }
    }

    pub fn failed(message: impl Into<String>) -> Self {
        SetupError { message: message.into(), usage: false }
    }
}

/// A command's error, as a [`Runner`] handles it.
pub trait JobError: From<SetupError> + fmt::Display {
    /// The process's exit status for it: 2 for bad input, 1 for a failure.
    fn exit_code(&self) -> i32;
}

/// A batch command ready to run: its own input and the trials it will run,
/// in `contexts`, checked as given in `what`.
pub struct Prepared<S> {
    pub input: S,
    pub backend: Backend,
    pub contexts: Vec<Context>,
    pub what: String,
    /// Workers when the runner names none (explore's config may say), else every core.
    pub workers: Option<usize>,
}

impl<S> Prepared<S> {
    pub fn evaluator(&self, workers: usize) -> Result<Box<dyn Evaluator>, SetupError> {
        self.backend.evaluator(&self.contexts, &self.what, workers)
    }
}

/// Who runs a batch command's trials.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Runner {
    /// Trials run at once [default: the command's, else every core].
    /// Results do not depend on it.
    pub workers: Option<usize>,
    /// Run as one rank of an MPI job: rank 0 runs the command and its
    /// store, the others run trials. Results do not depend on it.
    #[cfg(feature = "mpi")]
    pub mpi: bool,
}

impl Runner {
    /// Worker threads or processes here.
    pub fn local(workers: Option<usize>) -> Runner {
        Runner {
            workers,
            #[cfg(feature = "mpi")]
            mpi: false,
        }
    }

    /// `prepare`, then `finish` with the evaluator. Under MPI every rank
    /// prepares, rank 0 finishes and the others serve trials; they get `None`.
    pub fn run<S, T, E: JobError>(
        &self,
        prepare: impl FnOnce() -> Result<Prepared<S>, E>,
        finish: impl FnOnce(S, &dyn Evaluator) -> Result<T, E>,
    ) -> Result<Option<T>, E> {
        #[cfg(feature = "mpi")]
        if self.mpi {
            return crate::mpi::job::run(prepare, finish);
        }
        let prepared = prepare()?;
        let evaluator = prepared.evaluator(workers(self.workers.or(prepared.workers))?)?;
        finish(prepared.input, evaluator.as_ref()).map(Some)
    }
}

/// The most trials run at once here: one thread or worker process each.
pub const MAX_WORKERS: usize = 1024;

/// `--workers` (at least 1, at most [`MAX_WORKERS`]), else every core.
pub fn workers(asked: Option<usize>) -> Result<usize, SetupError> {
    match asked {
        Some(0) => Err(SetupError::usage("--workers must be at least 1")),
        Some(workers) if workers > MAX_WORKERS => Err(SetupError::usage(format!(
            "--workers {workers}: at most {MAX_WORKERS} (one thread or worker process each)"
        ))),
        Some(workers) => Ok(workers),
        None => Ok(std::thread::available_parallelism().map_or(1, usize::from)),
    }
}
