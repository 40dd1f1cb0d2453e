//! Sensitivity analysis on the toy world: D_s = X_Pf_all × Θ_s, resumable
//! (stopped, crashed or SIGKILLed mid-run), deterministic, extendable with
//! contexts, and refusing what it cannot do.

mod common;

use std::ops::ControlFlow;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::*;
use features::{Context, TrialOutcome};
use pipeline::Experiment;
use pipeline::sensitivity::{self, Plan, Summary};
use pipeline::solution_trials::{Quiet, TrialsObserver};
use store::Store;
use store::inspect::Connection;
use testkit::{count, count_so_far, dump, scratch};

fn explored(name: &str) -> (std::path::PathBuf, Experiment, std::path::PathBuf) {
    let dir = scratch!(name);
    let experiment = experiment(&dir, CONFIG);
    let store = dir.join("explored.sqlite");
    run_silent(&experiment, &store, 2);
    (dir, experiment, store)
}

fn plan(contexts: &[f64]) -> Plan {
    Plan {
        min_speed: None,
        contexts: contexts.iter().map(|&s| Context::from([("slope".to_owned(), s)])).collect(),
    }
}

fn sensitivity<F>(
    store: &Path,
    experiment: &Experiment,
    plan: &Plan,
    workers: usize,
    trial: F,
    observer: &mut dyn TrialsObserver,
) -> Result<Summary, pipeline::Error>
where
    F: Fn(&[f64], &Context) -> TrialOutcome + Sync,
{
    let mut store = Store::open_existing(store).unwrap();
    sensitivity::run(plan, &mut store, &evaluator(workers, experiment, trial), observer)
}

fn copy(from: &Path, to: &Path) -> std::path::PathBuf {
    std::fs::copy(from, to).unwrap();
    to.to_owned()
}

#[test]
fn d_s_holds_every_front_solution_in_every_context_whatever_the_workers() {
    let (dir, experiment, explored) = explored("sens-workers");
    let one = copy(&explored, &dir.join("one.sqlite"));
    let two = copy(&explored, &dir.join("two.sqlite"));
    let summary = sensitivity(&one, &experiment, &plan(&[2.0]), 1, toy_trial, &mut Quiet).unwrap();
    sensitivity(&two, &experiment, &plan(&[2.0]), 2, toy_trial, &mut Quiet).unwrap();
    assert!(summary.complete);
    assert_eq!(summary.contexts, plan(&[0.0, 2.0, 4.0, 8.0]).contexts, "Θ_t ∪ asked, ascending");
    assert_eq!(summary.added, plan(&[2.0]).contexts);
    let fronts = count(&one, "SELECT count(*) FROM fronts") as usize;
    assert!(
        summary.solutions > 3 && summary.solutions <= fronts,
        "{} of {fronts}",
        summary.solutions
    );
    assert_eq!(
        count(&one, "SELECT count(*) FROM sensitivity_trials") as usize,
        summary.solutions * 4
    );
    assert_eq!(dump(&one), dump(&two));

    // A stored trial is the toy trial of the solution's front parameters.
    let (trial_id, test_context): (i64, i64) = Connection::open(&one)
        .unwrap()
        .query_row(
            "SELECT s.trial_id, c.test_context_id FROM sensitivity_solutions s, sensitivity_contexts c
              WHERE s.solution_id = 1 AND c.label = 'slope=2'",
            [],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )
        .unwrap();
    let params = Store::open_existing(&one).unwrap().trial_params(trial_id).unwrap();
    let expected = toy_trial(&params, &Context::from([("slope".to_owned(), 2.0)]));
    let stored: f64 = Connection::open(&one)
        .unwrap()
        .query_row(
            "SELECT penalized FROM sensitivity_features WHERE solution_id = 1 AND test_context_id = ?1 AND feature = 'v_mean'",
            [test_context],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(Some(stored), expected.penalized["v_mean"]);

    // A rerun has nothing to do; a later one may add contexts.
    let again = sensitivity(&one, &experiment, &plan(&[]), 2, toy_trial, &mut Quiet).unwrap();
    assert_eq!(
        (again.already, again.trials, again.added.len()),
        (summary.trials, summary.trials, 0)
    );
    let more =
        sensitivity(&one, &experiment, &plan(&[6.0, 2.0]), 2, toy_trial, &mut Quiet).unwrap();
    assert_eq!(more.added, plan(&[6.0]).contexts);
    assert_eq!(more.trials - more.already, summary.solutions);
}

/// Stops after `batches` commits, remembering how many trials were stored.
struct StopAfter {
    batches: usize,
    done: usize,
}

impl TrialsObserver for StopAfter {
    fn batch_done(&mut self, done: usize, _total: usize) -> ControlFlow<()> {
        assert!(done - self.done <= 8, "a batch holds at most 8 trials with 2 workers");
        self.done = done;
        self.batches -= 1;
        if self.batches == 0 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    }
}

#[test]
fn a_stopped_or_crashed_run_resumes_to_the_uninterrupted_d_s() {
    let (dir, experiment, explored) = explored("sens-stop");
    let whole = copy(&explored, &dir.join("whole.sqlite"));
    sensitivity(&whole, &experiment, &plan(&[1.0, 3.0]), 2, toy_trial, &mut Quiet).unwrap();

    let stopped = copy(&explored, &dir.join("stopped.sqlite"));
    let mut stop = StopAfter { batches: 2, done: 0 };
    let summary =
        sensitivity(&stopped, &experiment, &plan(&[1.0, 3.0]), 2, toy_trial, &mut stop).unwrap();
    assert!(!summary.complete);
    assert_eq!(
        count(&stopped, "SELECT count(*) FROM sensitivity_trials") as usize,
        stop.done,
        "what the commits said"
    );
    assert_ne!(dump(&whole), dump(&stopped));
    let resumed =
        sensitivity(&stopped, &experiment, &plan(&[1.0, 3.0]), 1, toy_trial, &mut Quiet).unwrap();
    assert_eq!(resumed.already, stop.done);
    assert_eq!(dump(&whole), dump(&stopped));

    // A panic outside the per-trial isolation (the process dying) after
    // some commits: the committed batches stay, the rest runs on resume.
    let crashed = copy(&explored, &dir.join("crashed.sqlite"));
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        struct Crash<'a>(&'a std::sync::atomic::AtomicUsize);
        impl TrialsObserver for Crash<'_> {
            fn batch_done(&mut self, done: usize, _: usize) -> ControlFlow<()> {
                if self.0.fetch_add(1, std::sync::atomic::Ordering::SeqCst) == 2 {
                    self.0.store(done, std::sync::atomic::Ordering::SeqCst);
                    panic!("simulated crash after the third commit");
                }
                ControlFlow::Continue(())
            }
        }
        sensitivity(&crashed, &experiment, &plan(&[1.0, 3.0]), 2, toy_trial, &mut Crash(&calls))
    }));
    assert!(result.is_err());
    let committed = calls.load(std::sync::atomic::Ordering::SeqCst) as i64;
    assert_eq!(
        count(&crashed, "SELECT count(*) FROM sensitivity_trials"),
        committed,
        "three batches"
    );
    sensitivity(&crashed, &experiment, &plan(&[1.0, 3.0]), 2, toy_trial, &mut Quiet).unwrap();
    assert_eq!(dump(&whole), dump(&crashed));
}

const CHILD: &str = "LAB_SENSITIVITY_KILL_CHILD";

fn slow_trial(params: &[f64], context: &Context) -> TrialOutcome {
    std::thread::sleep(Duration::from_millis(10));
    toy_trial(params, context)
}

#[test]
fn a_sigkilled_sensitivity_run_resumes_to_the_uninterrupted_d_s() {
    let wide = plan(&[1.0, 2.0, 3.0, 5.0, 6.0, 7.0]);
    if let Some(dir) = std::env::var_os(CHILD) {
        let dir = Path::new(&dir);
        let experiment =
            pipeline::config::load(&dir.join("experiment.toml"), &vocabulary()).unwrap();
        sensitivity(&dir.join("killed.sqlite"), &experiment, &wide, 2, slow_trial, &mut Quiet)
            .unwrap();
        return;
    }
    let (dir, experiment, explored) = explored("sens-kill");
    let killed = copy(&explored, &dir.join("killed.sqlite"));
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "a_sigkilled_sensitivity_run_resumes_to_the_uninterrupted_d_s",
            "--test-threads=1",
        ])
        .env(CHILD, &dir)
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while count_so_far(&killed, "SELECT count(*) FROM sensitivity_trials") < 24 {
        assert!(child.try_wait().unwrap().is_none(), "the child ended before it was killed");
        assert!(start.elapsed() < Duration::from_secs(60), "the child made no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let done = count_so_far(&killed, "SELECT count(*) FROM sensitivity_trials");
    let total = count(&killed, "SELECT count(*) FROM sensitivity_solutions") * 9;
    assert!(done < total, "killed after {done} of {total} trials");
    assert_eq!(
        count(
            &killed,
            "SELECT count(*) FROM sessions WHERE command = 'sensitivity' AND ended_at IS NULL"
        ),
        1
    );

    sensitivity(&killed, &experiment, &wide, 1, toy_trial, &mut Quiet).unwrap();
    let whole = copy(&explored, &dir.join("whole.sqlite"));
    sensitivity(&whole, &experiment, &wide, 2, toy_trial, &mut Quiet).unwrap();
    assert_eq!(dump(&whole), dump(&killed));
}

#[test]
fn what_cannot_be_tested_is_refused_and_nothing_is_written() {
    let (dir, experiment, explored) = explored("sens-refuse");
    let usage = |result: Result<Summary, pipeline::Error>| {
        let error = result.unwrap_err();
        assert!(error.is_usage(), "{error}");
        error.to_string()
    };
    // Another variable than Θ_t's.
    let friction =
        Plan { min_speed: None, contexts: vec![Context::from([("friction".to_owned(), 0.5)])] };
    let message = usage(sensitivity(&explored, &experiment, &friction, 1, toy_trial, &mut Quiet));
    assert!(
        message.contains("--contexts friction=0.5") && message.contains("set slope"),
        "{message}"
    );
    // No front solution that fast.
    let fast = Plan { min_speed: Some(100.0), contexts: vec![] };
    let message = usage(sensitivity(&explored, &experiment, &fast, 1, toy_trial, &mut Quiet));
    assert!(message.contains("no front solution walks at least 100 m/s"), "{message}");
    assert_eq!(
        count(&explored, "SELECT count(*) FROM sqlite_master WHERE name LIKE 'sensitivity%'"),
        0
    );

    // A second run must keep the minimum speed its solutions came from.
    let slow = Plan { min_speed: Some(0.1), contexts: vec![] };
    let first = sensitivity(&explored, &experiment, &slow, 1, toy_trial, &mut Quiet).unwrap();
    let message = usage(sensitivity(&explored, &experiment, &plan(&[]), 1, toy_trial, &mut Quiet));
    assert!(message.contains("minimum speed 0.1 m/s, not none"), "{message}");
    assert_eq!(count(&explored, "SELECT count(*) FROM sensitivity_trials") as usize, first.trials);

    // An unfinished exploration has not stored its fronts.
    let stopped = dir.join("stopped.sqlite");
    struct StopNow;
    impl pipeline::explore::Observer for StopNow {
        fn generation_done(&mut self, _: &pipeline::explore::GenerationReport) -> ControlFlow<()> {
            ControlFlow::Break(())
        }
    }
    run(&experiment, &stopped, 1, toy_trial, &mut StopNow);
    let message = usage(sensitivity(&stopped, &experiment, &plan(&[]), 1, toy_trial, &mut Quiet));
    assert!(message.contains("the exploration is not finished"), "{message}");
}

#[test]
fn the_report_covers_every_front_and_tested_context() {
    let (_dir, experiment, explored) = explored("sens-report");
    let fresh = _dir.join("fresh.sqlite");
    std::fs::copy(&explored, &fresh).unwrap();
    let missing = pipeline::export::export(
        &Store::open_existing(&fresh).unwrap(),
        pipeline::export::Table::Sensitivity,
        &mut Vec::new(),
    );
    assert!(missing.unwrap_err().to_string().contains("run `gaitlab sensitivity"));
    let summary = sensitivity(
        &explored,
        &experiment,
        &Plan { min_speed: Some(0.0), contexts: vec![] },
        2,
        toy_trial,
        &mut Quiet,
    )
    .unwrap();
    let store = Store::open_existing(&explored).unwrap();
    let input = sensitivity::report_input(&store).unwrap();
    assert_eq!(input.torque.as_deref(), Some("tau_mean"));
    let tables = sensitivity::tables::tables(&input);
    assert_eq!(tables.len(), 4);
    let sizes = &tables[0];
    assert_eq!(sizes.header, ["front", "solutions", "slope=0", "slope=4", "slope=8", "average"]);
    assert_eq!(sizes.rows.len(), 4, "three fronts and all");
    assert_eq!(sizes.rows[3][1], pipeline::table::Value::Int(summary.solutions as i64));
    // Successes of "all" = stored trials without a fall and with v_mean ≥ 0.
    let successes: i64 = count(
        &explored,
        "SELECT count(*) FROM sensitivity_trials t JOIN sensitivity_features f USING (solution_id, test_context_id)
          WHERE f.feature = 'v_mean' AND t.success = 1 AND f.penalized >= 0",
    );
    let row = &tables[1].rows[3];
    let sum: i64 = row[2..5]
        .iter()
        .map(|v| match v {
            pipeline::table::Value::Int(n) => *n,
            _ => 0,
        })
        .sum();
    assert_eq!(sum, successes);

    // Exported: one CSV row per D_s trial, with the solution's front and parameters.
    let mut csv = Vec::new();
    pipeline::export::export(&store, pipeline::export::Table::Sensitivity, &mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with(
            "test_context_id,test_context,slope,solution_id,front_context_id,front_context,success,"
        ),
        "{header}"
    );
    assert!(
        header.contains(",gain,lean,stiffness,v_mean,") && header.ends_with("_penalized"),
        "{header}"
    );
    assert_eq!(csv.lines().count(), 1 + summary.trials);
}
