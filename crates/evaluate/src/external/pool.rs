//! N worker slots and the retry policy: a trial whose worker crashed, hung
//! or answered garbage is retried in a fresh worker, a bounded number of
//! times, and then recorded as an error trial with the reason.
//!
//! Every worker is started (and its handshake checked) when the pool is, so
//! a worker that disagrees with the config is reported before any store is
//! touched; a worker killed after a fault is restarted before its slot's
//! next trial.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use features::Context;

use super::protocol::Contract;
use super::spec::ExternalBackend;
use super::worker::{StartError, Worker};
use sim::TrialSettings;

use crate::TrialResult;

/// How long all workers together may take to exit at the end.
const SHUTDOWN_GRACE: Duration = Duration::from_secs(2);

/// One slot: its log file and its worker, when one is running.
pub(crate) struct Slot {
    log: PathBuf,
    worker: Option<Worker>,
}

pub struct WorkerPool {
    backend: ExternalBackend,
    contract: Contract,
    pub(crate) slots: Vec<Mutex<Slot>>,
}

/// `worker-<index>.log` in `logs`.
pub fn log_path(logs: &Path, index: usize) -> PathBuf {
    logs.join(format!("worker-{index}.log"))
}

impl WorkerPool {
    /// Starts `workers` workers (at once: simulators can be slow to start),
    /// their stderr logged in `logs`.
    pub fn start(
        backend: &ExternalBackend,
        trial: &TrialSettings,
        workers: usize,
        logs: &Path,
    ) -> Result<Self, StartError> {
        let contract = Contract {
            features: backend.features.iter().map(|f| f.name.clone()).collect(),
            duration: trial.duration,
            penalty: trial.penalty,
        };
        let started: Vec<Result<Slot, StartError>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..workers.max(1))
                .map(|index| {
                    let log = log_path(logs, index);
                    scope.spawn(move || {
                        let worker = Worker::start(backend, trial.duration, &log)?;
                        Ok(Slot { log, worker: Some(worker) })
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("starting a worker does not panic"))
                .collect()
        });
        // The first failure is the one reported; the started workers are dropped (killed).
        let slots = started.into_iter().collect::<Result<Vec<_>, _>>()?;
        Ok(WorkerPool {
            backend: backend.clone(),
            contract,
            slots: slots.into_iter().map(Mutex::new).collect(),
        })
    }

    pub fn workers(&self) -> usize {
        self.slots.len()
    }

    pub fn contract(&self) -> &Contract {
        &self.contract
    }

    /// Runs one trial in `slot`, restarting its worker after a fault. Err
    /// only when a worker cannot be started at all.
    pub(crate) fn run(
        &self,
        slot: &mut Slot,
        params: &[f64],
        context: &Context,
    ) -> Result<TrialResult, StartError> {
        let started = Instant::now();
        let names = self.backend.parameter_names();
        let attempts = self.backend.retries + 1;
        let mut attempt = 0;
        let outcome = loop {
            attempt += 1;
            let worker = match &mut slot.worker {
                Some(worker) => worker,
                None => slot.worker.insert(Worker::start(
                    &self.backend,
                    self.contract.duration,
                    &slot.log,
                )?),
            };
            match worker.trial(&names, params, context, &self.contract, self.backend.timeout) {
                Ok(outcome) => break outcome,
                Err(fault) => {
                    let worker = slot.worker.take().expect("the worker just ran");
                    worker.kill(&format!("attempt {attempt} of {attempts}: {fault}"));
                    if attempt == attempts {
                        let tries = if attempts == 1 {
                            "1 attempt".to_owned()
                        } else {
                            format!("{attempts} attempts, each in a fresh worker")
                        };
                        break self.contract.error(format!(
                            "external worker: {fault} ({tries}; see the worker logs)"
                        ));
                    }
                }
            }
        };
        Ok(TrialResult { outcome, wall_time: started.elapsed().as_secs_f64() })
    }
}

impl Drop for WorkerPool {
    /// Closes every worker's input first, so that they all exit together.
    fn drop(&mut self) {
        let mut workers: Vec<Worker> = self
            .slots
            .iter_mut()
            .filter_map(|slot| slot.get_mut().unwrap_or_else(|p| p.into_inner()).worker.take())
            .collect();
        for worker in &mut workers {
            worker.close_input();
        }
        let deadline = Instant::now() + SHUTDOWN_GRACE;
        for worker in workers {
            worker.finish(deadline);
        }
    }
}
