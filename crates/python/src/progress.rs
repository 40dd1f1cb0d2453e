//! A stage's progress and interruption from Python. Every finished trial is
//! reported to the Python callback (from the trial's thread, attached to
//! the interpreter for the call); after each committed generation or batch,
//! on the calling thread, pending signals are handled, so Ctrl-C (or a
//! notebook's stop button) ends the stage there with `KeyboardInterrupt`,
//! everything before it committed.

use std::ops::ControlFlow;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use evaluate::TrialResult;
use pipeline::explore::{ContextStart, GenerationReport, Observer};
use pipeline::solution_trials::TrialsObserver;
use pyo3::prelude::*;

pub struct Watch {
    stage: &'static str,
    /// Called as `callback(stage, label, done, total, failed)`.
    callback: Option<Py<PyAny>>,
    label: Mutex<String>,
    done: AtomicUsize,
    total: AtomicUsize,
    failed: AtomicUsize,
    /// The first exception: a signal handler's (KeyboardInterrupt) or the callback's.
    raised: Mutex<Option<PyErr>>,
}

impl Watch {
    pub fn new(stage: &'static str, callback: Option<Py<PyAny>>) -> Watch {
        Watch {
            stage,
            callback,
            label: Mutex::new(stage.to_owned()),
            done: AtomicUsize::new(0),
            total: AtomicUsize::new(0),
            failed: AtomicUsize::new(0),
            raised: Mutex::new(None),
        }
    }

    /// `total` trials in the stage, `done` of them already stored.
    pub fn start(&self, total: usize, done: usize) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(done, Ordering::Relaxed);
        self.report();
    }

    fn set_label(&self, label: &str) {
        *self.label.lock().unwrap_or_else(|p| p.into_inner()) = label.to_owned();
    }

    fn keep(&self, error: PyErr) {
        self.raised.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(error);
    }

    fn report(&self) {
        let Some(callback) = &self.callback else { return };
        Python::attach(|py| {
            // Read under the GIL, so that successive calls see growing counts.
            let args = (
                self.stage,
                self.label.lock().unwrap_or_else(|p| p.into_inner()).clone(),
                self.done.load(Ordering::Relaxed),
                self.total.load(Ordering::Relaxed),
                self.failed.load(Ordering::Relaxed),
            );
            if let Err(error) = callback.call1(py, args) {
                self.keep(error);
            }
        });
    }

    fn trial(&self, result: &TrialResult) {
        self.done.fetch_add(1, Ordering::Relaxed);
        if !result.outcome.success {
            self.failed.fetch_add(1, Ordering::Relaxed);
        }
        self.report();
    }

    /// After a commit: handles pending signals; `Break` once anything was raised.
    fn checkpoint(&self) -> ControlFlow<()> {
        if let Err(error) = Python::attach(|py| py.check_signals()) {
            self.keep(error);
        }
        match *self.raised.lock().unwrap_or_else(|p| p.into_inner()) {
            Some(_) => ControlFlow::Break(()),
            None => ControlFlow::Continue(()),
        }
    }

    /// The stage's result, unless something was raised while it ran.
    pub fn outcome<T>(self, result: PyResult<T>) -> PyResult<T> {
        match self.raised.into_inner().unwrap_or_else(|p| p.into_inner()) {
            Some(error) => Err(error),
            None => result,
        }
    }
}

impl Observer for Watch {
    fn context_started(&mut self, start: &ContextStart) {
        self.set_label(start.label);
        self.report();
    }

    fn trial_done(&self, result: &TrialResult) {
        self.trial(result);
    }

    fn generation_done(&mut self, _report: &GenerationReport) -> ControlFlow<()> {
        self.checkpoint()
    }
}

impl TrialsObserver for Watch {
    fn started(&mut self, total: usize, done: usize) {
        self.start(total, done);
    }

    fn trial_done(&self, result: &TrialResult) {
        self.trial(result);
    }

    fn batch_done(&mut self, _done: usize, _total: usize) -> ControlFlow<()> {
        self.checkpoint()
    }
}
