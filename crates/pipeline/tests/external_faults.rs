//! Workers that crash, hang, print junk, answer another id or leave a
//! feature out: each such trial ends as a failed trial with its reason, the
//! healthy trials around it are untouched, and the run completes with the
//! same store whatever the worker count.

mod common;
mod external_common;

use std::path::Path;
use std::time::Instant;

use common::toy_trial;
use evaluate::TrialResult;
use external_common::*;
use features::{Context, Failure};
use pipeline::explore::{ExploreEnd, Silent};
use store::inspect::Connection;
use testkit::scratch;

/// Trial timeout of these tests, s: long enough for a healthy answer on a
/// loaded machine, short enough for the hung trials.
const TIMEOUT: f64 = 1.0;

fn slope(value: f64) -> Context {
    Context::from([("slope".to_owned(), value)])
}

/// gain, stiffness, lean, period: the fixtures misbehave when gain > 1.2.
fn batch() -> Vec<Vec<f64>> {
    vec![
        vec![1.0, 5.0, 0.0, 1.0],
        vec![1.8, 2.0, 3.0, 0.5],
        vec![0.5, 1.0, -5.0, 1.2],
        vec![1.9, 4.0, 10.0, 0.8],
        vec![0.1, 3.0, 25.0, 0.3],
    ]
}

/// The batch through `worker` on `workers` workers (the lone retry of each
/// fault in a fresh worker).
fn evaluate(worker: &str, workers: usize, dir: &Path) -> Vec<TrialResult> {
    let experiment = experiment(dir, &config_with(worker, TIMEOUT, 1));
    let setup = experiment.setup();
    let evaluator = setup.evaluator(&[], workers, &dir.join("logs")).unwrap();
    evaluator.evaluate(&batch(), &slope(4.0), &|_| {}).unwrap()
}

/// The healthy trials are the toy trials; the faulty ones are errors with
/// `reason` and no feature values.
fn check(results: &[TrialResult], reason: &str) {
    for (params, result) in batch().iter().zip(results) {
        if params[0] > 1.2 {
            assert_eq!(result.outcome.failure, Some(Failure::Error), "{params:?}");
            assert_eq!(result.outcome.reason.as_deref(), Some(reason), "{params:?}");
            assert!(
                result.outcome.features.values().all(Option::is_none),
                "nothing malformed reaches the store"
            );
            assert_eq!(result.outcome.features.len(), 5, "the declared features, all undefined");
        } else {
            assert_eq!(result.outcome, toy_trial(params, &slope(4.0)), "{params:?}");
        }
    }
}

#[test]
fn a_worker_that_crashes_is_restarted_and_the_trial_retried_then_recorded() {
    let dir = scratch!("fault-crash");
    let results = evaluate("crash.py", 2, &dir);
    check(
        &results,
        "external worker: it exited before answering (exit status: 3) (2 attempts, each in a fresh worker; see the worker logs)",
    );
    let logs: String = ["worker-0.log", "worker-1.log"]
        .iter()
        .map(|f| std::fs::read_to_string(dir.join("logs").join(f)).unwrap())
        .collect();
    assert!(logs.contains("crashing on purpose"), "the worker's stderr is logged:\n{logs}");
    assert!(
        logs.contains("[gaitlab] killing the worker: attempt 2 of 2: it exited before answering"),
        "{logs}"
    );
}

#[test]
fn a_worker_that_hangs_is_killed_at_the_timeout() {
    let dir = scratch!("fault-hang");
    let started = Instant::now();
    let results = evaluate("hang.py", 1, &dir);
    check(
        &results,
        "external worker: no answer within 1 s (backend.timeout) (2 attempts, each in a fresh worker; see the worker logs)",
    );
    // Two hung trials × two attempts, one worker: four timeouts, not an hour.
    let seconds = started.elapsed().as_secs_f64();
    assert!((4.0 * TIMEOUT..4.0 * TIMEOUT + 20.0).contains(&seconds), "{seconds} s");
}

#[test]
fn a_worker_that_prints_junk_is_restarted() {
    let dir = scratch!("fault-junk");
    check(
        &evaluate("junk.py", 2, &dir),
        "external worker: it printed something that is not a JSON answer (expected value at line 1 column 1: \
         `Simulation step 42 done`) (2 attempts, each in a fresh worker; see the worker logs)",
    );
}

#[test]
fn a_worker_that_answers_another_id_is_restarted() {
    let dir = scratch!("fault-wrong-id");
    check(
        &evaluate("wrong_id.py", 1, &dir),
        "external worker: it answered another request's id (2 attempts, each in a fresh worker; see the worker logs)",
    );
    let log = std::fs::read_to_string(dir.join("logs/worker-0.log")).unwrap();
    assert!(log.contains("was answered with id 100"), "the ids are in the log:\n{log}");
}

#[test]
fn an_answer_without_a_declared_feature_is_an_error_at_once() {
    let dir = scratch!("fault-missing");
    check(
        &evaluate("missing_feature.py", 1, &dir),
        "invalid answer: it lacks feature(s) cop_distance (give null for a feature it cannot measure)",
    );
    // In step with gaitlab, so neither killed nor retried.
    let log = std::fs::read_to_string(dir.join("logs/worker-0.log")).unwrap();
    assert_eq!(log.matches("[gaitlab] starting").count(), 1, "{log}");
}

#[test]
fn explorations_with_faulty_workers_complete_with_the_same_store_on_1_and_2_workers() {
    for worker in ["crash.py", "junk.py", "missing_feature.py"] {
        let dir = scratch!(&format!("fault-explore-{}", worker.trim_end_matches(".py")));
        let config = config_with(worker, TIMEOUT, 1)
            .replace("values = [0, 4, 8]", "values = [4]")
            .replace("generations = 6", "generations = 3");
        let experiment = experiment(&dir, &config);
        let (one, two) = (dir.join("one.sqlite"), dir.join("two.sqlite"));
        assert!(matches!(run(&experiment, &one, 1, &mut Silent), ExploreEnd::Complete(_)));
        run(&experiment, &two, 2, &mut Silent);
        assert_eq!(testkit::dump(&one), testkit::dump(&two), "{worker}");
        let conn = Connection::open(&one).unwrap();
        let (errors, faulty): (i64, i64) = conn
            .query_row(
                "SELECT (SELECT count(*) FROM trials WHERE failure = 'error'),
                        (SELECT count(*) FROM trial_params p JOIN parameters q USING (param_index)
                          WHERE q.id = 'gain' AND p.value > 1.2)",
                [],
                |r| Ok((r.get(0)?, r.get(1)?)),
            )
            .unwrap();
        assert!(faulty > 0, "{worker}: the run met the fault");
        assert_eq!(errors, faulty, "{worker}: exactly the faulty trials are errors");
    }
}

#[test]
fn a_worker_that_disagrees_with_the_declarations_is_refused_before_any_trial() {
    let dir = scratch!("fault-mismatch");
    let experiment = experiment(&dir, &config("mismatch.py"));
    let Err(error) = experiment.setup().evaluator(&[], 2, &dir.join("logs")) else {
        panic!("started")
    };
    assert!(error.is_usage());
    let text = error.to_string();
    assert!(text.starts_with("external worker `python3 mismatch.py` (log: "), "{text}");
    assert!(text.ends_with("it confirmed other features than the config declares (backend.features): not confirmed: `v_mean`; not declared: `speed`"), "{text}");
}

#[test]
fn a_worker_that_dies_at_start_is_reported_with_its_log() {
    let dir = scratch!("fault-start");
    let command = r#"["python3", "-c", "import sys; print('no licence for this simulator', file=sys.stderr); sys.exit(1)"]"#;
    let config =
        common::CONFIG.replace("robot = \"toybot\"", "") + &backend_section(command, TIMEOUT, 1);
    let experiment = experiment(&dir, &config);
    let Err(error) = experiment.setup().evaluator(&[], 1, &dir.join("logs")) else {
        panic!("started")
    };
    assert!(!error.is_usage(), "the worker failed; the config is fine");
    let text = error.to_string();
    assert!(text.contains("it exited before answering (exit status: 1); the end of its log:\n    no licence for this simulator"), "{text}");
}
