//! [`ExternalEvaluator`]: the [`Evaluator`] over a worker pool. Each slot
//! takes the next trial of the batch as soon as its worker is free, and the
//! results come back in batch order, so they do not depend on the number of
//! workers (given workers whose answers depend only on the request).

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use features::Context;

use super::pool::WorkerPool;
use super::spec::ExternalBackend;
use super::worker::StartError;
use sim::TrialSettings;

use crate::{Evaluator, Stopped, TrialResult};

pub struct ExternalEvaluator {
    pool: WorkerPool,
}

impl ExternalEvaluator {
    /// Starts `workers` worker processes of `backend` for trials of `trial`,
    /// logging their stderr in `logs` (`worker-<i>.log`).
    pub fn start(
        backend: &ExternalBackend,
        trial: &TrialSettings,
        workers: usize,
        logs: &Path,
    ) -> Result<Self, StartError> {
        Ok(ExternalEvaluator { pool: WorkerPool::start(backend, trial, workers, logs)? })
    }
}

impl Evaluator for ExternalEvaluator {
    /// [`Stopped`] when a worker cannot be restarted (its program
    /// vanished, its handshake now fails): the batch's results are not
    /// returned, so nothing of it is stored, and the same command resumes
    /// once the worker is fixed. A trial's own faults are failed trials.
    fn evaluate(
        &self,
        batch: &[Vec<f64>],
        context: &Context,
        on_done: &(dyn Fn(&TrialResult) + Sync),
    ) -> Result<Vec<TrialResult>, Stopped> {
        let next = AtomicUsize::new(0);
        let stop = AtomicBool::new(false);
        let results: Mutex<Vec<Option<TrialResult>>> = Mutex::new(vec![None; batch.len()]);
        let fatal: Mutex<Option<StartError>> = Mutex::new(None);
        std::thread::scope(|scope| {
            for slot in &self.pool.slots {
                scope.spawn(|| {
                    let mut slot = slot.lock().expect("a slot is used by one thread at a time");
                    while !stop.load(Ordering::SeqCst) {
                        let index = next.fetch_add(1, Ordering::SeqCst);
                        let Some(params) = batch.get(index) else { break };
                        match self.pool.run(&mut slot, params, context) {
                            Ok(result) => {
                                on_done(&result);
                                results.lock().expect("results lock")[index] = Some(result);
                            }
                            Err(error) => {
                                stop.store(true, Ordering::SeqCst);
                                fatal.lock().expect("fatal lock").get_or_insert(error);
                            }
                        }
                    }
                });
            }
        });
        if let Some(error) = fatal.into_inner().expect("fatal lock") {
            return Err(Stopped(format!(
                "{error}\nThe trials in flight are not stored; fix the worker and run the same command again to resume."
            )));
        }
        Ok(results
            .into_inner()
            .expect("results lock")
            .into_iter()
            .map(|r| r.expect("every trial ran"))
            .collect())
    }

    fn workers(&self) -> usize {
        self.pool.workers()
    }
}
