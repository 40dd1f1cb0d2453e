//! Progress for people. An exploration: one indicatif bar per context
//! (generation, trials/s, ETA, failures in the generation in flight, best
//! value of the first objective so far) and a one-line summary per context.
//! A set of solution trials (sensitivity, adaptation): one bar, one summary.
//!
//! Bars are drawn only on a terminal; the summaries are always written.

use std::io::Write;
use std::ops::ControlFlow;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::explore::{ContextStart, ContextSummary, GenerationReport, Observer};
use crate::solution_trials::TrialsObserver;
use evaluate::TrialResult;

/// What the bar's message shows; updated from the worker threads.
#[derive(Default)]
struct Live {
    generation: usize,
    generations: usize,
    failures: usize,
    objective: &'static str,
    best: Option<f64>,
}

impl Live {
    fn message(&self) -> String {
        let best = self.best.map_or("-".to_owned(), |b| format_value(self.objective, b));
        format!(
            "gen {}/{} · {} failed · best {} {best}",
            self.generation + 1,
            self.generations,
            self.failures,
            self.objective
        )
    }
}

pub struct Progress<W: Write + Send> {
    bars: bool,
    bar: Option<ProgressBar>,
    live: Mutex<Live>,
    out: Mutex<W>,
}

impl Progress<std::io::Stdout> {
    /// Bars on stderr when it is a terminal; summaries on stdout.
    pub fn terminal() -> Self {
        use std::io::IsTerminal;
        Progress::new(std::io::stderr().is_terminal(), std::io::stdout())
    }
}

impl<W: Write + Send> Progress<W> {
    pub fn new(bars: bool, out: W) -> Self {
        Progress { bars, bar: None, live: Mutex::new(Live::default()), out: Mutex::new(out) }
    }

    /// The summary writer back (for tests).
    pub fn into_output(self) -> W {
        self.out.into_inner().expect("no thread panicked while writing")
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Live> {
        // The state is plain counters: a poisoned lock is still usable.
        self.live.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

/// A bar on stderr of `total` trials, `done` of them from earlier sessions.
fn trial_bar(prefix: &str, total: u64, done: u64) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:20}] {pos}/{len} trials {per_sec} ETA {eta} {wide_msg}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix(prefix.to_owned());
    bar.set_position(done);
    // The resumed trials were not run now: keep them out of the rate.
    bar.reset_eta();
    bar
}

/// Progress of a set of solution trials (sensitivity, adaptation): a bar
/// with the failures so far, and one summary line at the end.
pub struct TrialsProgress<W: Write + Send> {
    label: String,
    bars: bool,
    bar: Option<ProgressBar>,
    failures: AtomicUsize,
    run: AtomicUsize,
    started: Option<Instant>,
    out: Mutex<W>,
}

impl TrialsProgress<std::io::Stdout> {
    /// Bar on stderr when it is a terminal; the summary on stdout.
    pub fn terminal(label: impl Into<String>) -> Self {
        use std::io::IsTerminal;
        TrialsProgress::new(label, std::io::stderr().is_terminal(), std::io::stdout())
    }
}

impl<W: Write + Send> TrialsProgress<W> {
    pub fn new(label: impl Into<String>, bars: bool, out: W) -> Self {
        TrialsProgress {
            label: label.into(),
            bars,
            bar: None,
            failures: AtomicUsize::new(0),
            run: AtomicUsize::new(0),
            started: None,
            out: Mutex::new(out),
        }
    }

    pub fn into_output(self) -> W {
        self.out.into_inner().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

impl<W: Write + Send> TrialsObserver for TrialsProgress<W> {
    fn started(&mut self, total: usize, done: usize) {
        self.started = Some(Instant::now());
        if self.bars && done < total {
            self.bar = Some(trial_bar(&self.label, total as u64, done as u64));
        }
    }

    fn trial_done(&self, result: &TrialResult) {
        self.run.fetch_add(1, Ordering::Relaxed);
        let failures =
            self.failures.fetch_add(usize::from(!result.outcome.success), Ordering::Relaxed)
                + usize::from(!result.outcome.success);
        if let Some(bar) = &self.bar {
            bar.inc(1);
            bar.set_message(format!("{failures} failed"));
        }
    }

    fn finished(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
        let run = self.run.load(Ordering::Relaxed);
        let line = if run == 0 {
            format!("{}: every trial already stored", self.label)
        } else {
            let seconds = self.started.map_or(0.0, |s| s.elapsed().as_secs_f64());
            let failures = self.failures.load(Ordering::Relaxed);
            format!(
                "{}: {run} trials now in {seconds:.1} s ({:.1} trials/s), {failures} failed",
                self.label,
                run as f64 / seconds.max(1e-9)
            )
        };
        let mut out = self.out.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let _ = writeln!(out, "{line}");
    }
}

/// `0.1234 m/s`: the value with its feature's unit.
fn format_value(feature: &str, value: f64) -> String {
    let unit = features::feature_info(feature).map_or("", |info| info.unit);
    if unit.is_empty() || unit == "1" {
        format!("{value:.4}")
    } else {
        format!("{value:.4} {unit}")
    }
}

impl<W: Write + Send> Observer for Progress<W> {
    fn context_started(&mut self, start: &ContextStart) {
        let total = (start.generations * start.population) as u64;
        let done = (start.generations_done * start.population) as u64;
        {
            let mut live = self.lock();
            *live = Live {
                generation: start.generations_done,
                generations: start.generations,
                ..Live::default()
            };
        }
        if !self.bars || done == total {
            return;
        }
        let bar = trial_bar(start.label, total, done);
        bar.set_message(self.lock().message());
        self.bar = Some(bar);
    }

    fn trial_done(&self, result: &TrialResult) {
        let message = {
            let mut live = self.lock();
            if !result.outcome.success {
                live.failures += 1;
            }
            live.message()
        };
        if let Some(bar) = &self.bar {
            bar.inc(1);
            bar.set_message(message);
        }
    }

    fn generation_done(&mut self, report: &GenerationReport) -> ControlFlow<()> {
        let message = {
            let mut live = self.lock();
            live.generation = (report.generation + 1).min(report.generations.saturating_sub(1));
            live.failures = 0;
            live.objective = report.objective.feature;
            live.best = report.best;
            live.message()
        };
        if let Some(bar) = &self.bar {
            bar.set_message(message);
        }
        ControlFlow::Continue(())
    }

    fn context_done(&mut self, summary: &ContextSummary) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
        let totals = summary.totals;
        let best = summary.best.map_or("-".to_owned(), |b| format_value(summary.objective, b));
        let session = if summary.session_trials == 0 {
            "already complete".to_owned()
        } else {
            let rate = summary.session_trials as f64 / summary.session_seconds.max(1e-9);
            format!(
                "{} trials now in {:.1} s, {rate:.1} trials/s",
                summary.session_trials, summary.session_seconds
            )
        };
        let line = format!(
            "{}: {} generations, {} trials, {} failed, front of {}, best {} {best} ({session})",
            summary.label,
            totals.generations,
            totals.trials,
            totals.failures,
            totals.front_size,
            summary.objective
        );
        let mut out = self.out.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        // A closed stdout must not abort the exploration: the store has it all.
        let _ = writeln!(out, "{line}");
    }
}
