//! Exploration runs on the toy world: determinism, resumption, failure
//! isolation, the stored front and statistics.

mod common;

use std::ops::ControlFlow;
use std::panic::{AssertUnwindSafe, catch_unwind};

use common::*;
use evaluate::{Evaluator, Stopped, TrialResult};
use features::{Context, TrialOutcome};
use pipeline::explore::{ExploreEnd, GenerationReport, Observer, Silent, run as explore};
use pipeline::progress::Progress;
use store::inspect::Connection;
use store::{Store, StoreError};
use testkit::{count, dump, scratch};

#[test]
fn a_fixed_seed_gives_identical_stores_with_1_and_2_workers() {
    let dir = scratch!("workers");
    let experiment = experiment(&dir, CONFIG);
    let (one, two) = (dir.join("one.sqlite"), dir.join("two.sqlite"));
    assert!(matches!(run_silent(&experiment, &one, 1), ExploreEnd::Complete(_)));
    run_silent(&experiment, &two, 2);
    assert_eq!(count(&one, "SELECT count(*) FROM trials"), 3 * 6 * 8);
    assert_eq!(dump(&one), dump(&two));

    // The comparison can fail: another seed gives another store.
    let other = common::experiment(&dir, &CONFIG.replace("seed = 7", "seed = 8"));
    let three = dir.join("three.sqlite");
    run_silent(&other, &three, 2);
    assert_ne!(dump(&one), dump(&three));
}

/// Stops the run after `stop_after` committed generations, like a kill
/// between two commits.
struct StopAfter {
    stop_after: usize,
    seen: usize,
}

impl Observer for StopAfter {
    fn generation_done(&mut self, _report: &GenerationReport) -> ControlFlow<()> {
        self.seen += 1;
        if self.seen == self.stop_after {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

#[test]
fn a_run_stopped_after_a_commit_resumes_to_the_uninterrupted_store() {
    let dir = scratch!("stop");
    let experiment = experiment(&dir, CONFIG);
    let whole = dir.join("whole.sqlite");
    run_silent(&experiment, &whole, 2);

    // 6 generations per context: stop inside the second context (generation 2 of 6).
    let resumed = dir.join("resumed.sqlite");
    let end = run(&experiment, &resumed, 2, toy_trial, &mut StopAfter { stop_after: 9, seen: 0 });
    assert_eq!(end, ExploreEnd::Stopped);
    assert_eq!(count(&resumed, "SELECT count(*) FROM generations"), 9);
    assert_eq!(count(&resumed, "SELECT count(*) FROM fronts WHERE context_id = 1"), 0);
    assert_ne!(dump(&whole), dump(&resumed));
    // Resume with another worker count.
    let end = run(&experiment, &resumed, 1, toy_trial, &mut Silent);
    let ExploreEnd::Complete(summaries) = end else { panic!("not complete") };
    assert_eq!(summaries[0].session_trials, 0, "context 0 was already complete");
    assert_eq!(summaries[1].session_trials, 3 * 8);
    assert_eq!(summaries[1].totals.trials, 6 * 8);
    assert_eq!(dump(&whole), dump(&resumed));
    assert_eq!(count(&resumed, "SELECT count(*) FROM sessions"), 2);
}

/// Panics (outside the per-trial isolation) on batch `crash_at`, after
/// running half of it: a crash in the middle of a generation.
struct CrashingEvaluator<E> {
    inner: E,
    crash_at: usize,
    batches: std::sync::atomic::AtomicUsize,
}

impl<E: Evaluator> Evaluator for CrashingEvaluator<E> {
    fn evaluate(
        &self,
        batch: &[Vec<f64>],
        context: &Context,
        on_done: &(dyn Fn(&TrialResult) + Sync),
    ) -> Result<Vec<TrialResult>, Stopped> {
        let index = self.batches.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        if index == self.crash_at {
            self.inner.evaluate(&batch[..batch.len() / 2], context, on_done)?;
            panic!("simulated crash in generation batch {index}");
        }
        self.inner.evaluate(batch, context, on_done)
    }
    fn workers(&self) -> usize {
        self.inner.workers()
    }
}

#[test]
fn a_crash_in_the_middle_of_a_generation_loses_only_that_generation() {
    let dir = scratch!("crash");
    let experiment = experiment(&dir, CONFIG);
    let whole = dir.join("whole.sqlite");
    run_silent(&experiment, &whole, 1);

    let crashed = dir.join("crashed.sqlite");
    let evaluator = CrashingEvaluator {
        inner: evaluator(2, &experiment, toy_trial),
        crash_at: 14,
        batches: 0.into(),
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let mut store = Store::open_exploration(&crashed, &experiment.description()).unwrap();
        explore(&experiment, &mut store, &evaluator, &mut Silent)
    }));
    assert!(result.is_err(), "the crash propagates");
    assert_eq!(count(&crashed, "SELECT count(*) FROM generations"), 14);
    assert_eq!(
        count(&crashed, "SELECT max(generations_done) FROM checkpoints WHERE context_id = 2"),
        2
    );
    run_silent(&experiment, &crashed, 2);
    assert_eq!(dump(&whole), dump(&crashed));
}

#[test]
fn a_panicking_trial_is_stored_as_an_error_trial_and_the_run_completes() {
    let dir = scratch!("panic");
    let experiment = experiment(&dir, CONFIG);
    let store_path = dir.join("store.sqlite");
    let trial = |params: &[f64], context: &Context| -> TrialOutcome {
        if params[0] > 1.5 {
            panic!("gain {:.3} broke the toy", params[0]);
        }
        toy_trial(params, context)
    };
    let end = run(&experiment, &store_path, 2, trial, &mut Silent);
    assert!(matches!(end, ExploreEnd::Complete(_)));
    let errors = count(&store_path, "SELECT count(*) FROM trials WHERE failure = 'error'");
    let high_gain = count(
        &store_path,
        "SELECT count(*) FROM trial_params p JOIN parameters q USING (param_index) WHERE q.id = 'gain' AND p.value > 1.5",
    );
    assert!(
        errors > 0 && errors == high_gain,
        "{errors} error trials, {high_gain} with gain > 1.5"
    );
    let conn = Connection::open(&store_path).unwrap();
    let (reason, success, fall_time): (String, bool, f64) = conn
        .query_row(
            "SELECT reason, success, fall_time FROM trials WHERE failure = 'error' LIMIT 1",
            [],
            |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)),
        )
        .unwrap();
    assert!(reason.starts_with("trial panicked: gain 1."), "{reason}");
    assert!(!success);
    assert_eq!(fall_time, 0.0);
    // Every feature undefined, v_mean penalized to −v_penalty (time-scaled, fell at 0).
    let defined: i64 = conn
        .query_row(
            "SELECT count(*) FROM trial_features f JOIN trials t USING (trial_id) WHERE t.failure = 'error' AND f.measured IS NOT NULL",
            [],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(defined, 0);
    let errors_counted: i64 =
        conn.query_row("SELECT sum(errors) FROM generations", [], |r| r.get(0)).unwrap();
    assert_eq!(errors_counted, errors);
    // The optimizer saw them as bad: none is in a front.
    let in_front: i64 = conn
        .query_row(
            "SELECT count(*) FROM fronts JOIN trials USING (trial_id) WHERE failure IS NOT NULL",
            [],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(in_front, 0);
}

#[test]
fn a_store_of_another_config_is_refused_and_left_untouched() {
    let dir = scratch!("refuse");
    let experiment = experiment(&dir, CONFIG);
    let store_path = dir.join("store.sqlite");
    run(&experiment, &store_path, 1, toy_trial, &mut StopAfter { stop_after: 2, seen: 0 });
    let before = std::fs::read(&store_path).unwrap();

    let changed = common::experiment(&dir, &CONFIG.replace("population = 8", "population = 10"));
    let Err(error) = Store::open_exploration(&store_path, &changed.description()) else {
        panic!("accepted")
    };
    assert!(matches!(error, StoreError::DifferentConfig { .. }) && error.is_usage());
    let message = error.to_string();
    assert!(
        message.contains("differences (stored → now): nsga2.population: 8 → 10. "),
        "{message}"
    );
    assert!(!message.contains("seed:"), "only differences are listed: {message}");
    assert_eq!(std::fs::read(&store_path).unwrap(), before);

    // Comments, formatting and `workers` are not part of the experiment.
    let same = common::experiment(&dir, &format!("# a comment\nworkers = 3\n{CONFIG}"));
    assert!(Store::open_exploration(&store_path, &same.description()).is_ok());

    // A SQLite file that is not a store is not touched either.
    let foreign = dir.join("foreign.sqlite");
    Connection::open(&foreign).unwrap().execute_batch("CREATE TABLE t (x);").unwrap();
    let Err(error) = Store::open_exploration(&foreign, &experiment.description()) else {
        panic!("accepted")
    };
    assert!(matches!(error, StoreError::NotAStore { .. }), "{error}");
    let text_file = dir.join("notes.txt");
    std::fs::write(&text_file, "not a database, just text that is long enough to have a header")
        .unwrap();
    let Err(error) = Store::open_exploration(&text_file, &experiment.description()) else {
        panic!("accepted")
    };
    assert!(matches!(error, StoreError::NotAStore { .. }) && error.is_usage(), "{error}");
    assert_eq!(
        std::fs::read_to_string(&text_file).unwrap(),
        "not a database, just text that is long enough to have a header"
    );
}

#[test]
fn the_front_is_non_dominated_filtered_and_gives_full_parameter_vectors() {
    let dir = scratch!("front");
    let config = CONFIG.replace("min = { v_mean = 0.0 }", "min = { v_mean = 0.3 }");
    let experiment = experiment(&dir, &config);
    let store_path = dir.join("store.sqlite");
    run_silent(&experiment, &store_path, 2);
    let store = Store::open_existing(&store_path).unwrap();
    let members = store.front_members().unwrap();
    assert!(!members.is_empty());
    let conn = store::inspect::open(store.path());
    let objectives = |trial_id: i64| -> Vec<f64> {
        ["v_mean", "tau_mean", "cop_distance"]
            .iter()
            .map(|f| {
                conn.query_row(
                    "SELECT penalized FROM trial_features WHERE trial_id = ?1 AND feature = ?2",
                    store::inspect::params![trial_id, f],
                    |r| r.get(0),
                )
                .unwrap()
            })
            .collect()
    };
    for context_id in 0..3 {
        let front: Vec<_> = members.iter().filter(|m| m.context_id == context_id).collect();
        assert!(!front.is_empty(), "context {context_id} has a front");
        let points: Vec<Vec<f64>> = front.iter().map(|m| objectives(m.trial_id)).collect();
        let directions =
            [moo::Direction::Maximize, moo::Direction::Minimize, moo::Direction::Minimize];
        assert_eq!(
            moo::pareto_front(&points, &directions).len(),
            points.len(),
            "members do not dominate each other"
        );
        for (member, point) in front.iter().zip(&points) {
            assert!(point[0] >= 0.3, "filtered by front.min.v_mean: {point:?}");
            assert_eq!(member.params.len(), 4);
            assert_eq!(member.params[3], 1.0, "untuned period comes from the base file");
            let success: bool = conn
                .query_row(
                    "SELECT success FROM trials WHERE trial_id = ?1",
                    [member.trial_id],
                    |r| r.get(0),
                )
                .unwrap();
            assert!(success);
        }
    }
}

#[test]
fn generation_statistics_summarise_the_successful_trials() {
    let dir = scratch!("stats");
    let experiment = experiment(&dir, CONFIG);
    let store_path = dir.join("store.sqlite");
    run_silent(&experiment, &store_path, 2);
    let conn = Connection::open(&store_path).unwrap();
    let mismatches: i64 = conn
        .query_row(
            "SELECT count(*) FROM generation_stats s JOIN (
                 SELECT t.context_id, t.generation, f.feature, count(f.measured) AS n,
                        min(f.measured) AS lo, max(f.measured) AS hi, avg(f.measured) AS mean
                   FROM trials t JOIN trial_features f USING (trial_id) WHERE t.success = 1
                  GROUP BY 1, 2, 3) d USING (context_id, generation, feature)
              WHERE s.n != d.n OR s.min IS NOT d.lo OR s.max IS NOT d.hi OR abs(s.mean - d.mean) > 1e-12",
            [],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(mismatches, 0);
    let failures_match: i64 = conn
        .query_row(
            "SELECT count(*) FROM generations g WHERE g.failures != (SELECT count(*) FROM trials t
              WHERE t.context_id = g.context_id AND t.generation = g.generation AND t.success = 0)",
            [],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(failures_match, 0);
    let falls: i64 =
        conn.query_row("SELECT sum(falls) FROM generations", [], |r| r.get(0)).unwrap();
    assert!(falls > 0, "the toy world has falls");
}

#[test]
fn progress_prints_one_summary_per_context_without_a_terminal() {
    let dir = scratch!("progress");
    let experiment = experiment(&dir, CONFIG);
    let store_path = dir.join("store.sqlite");
    let mut progress = Progress::new(false, Vec::new());
    run(&experiment, &store_path, 2, toy_trial, &mut progress);
    let text = String::from_utf8(progress.into_output()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert!(lines[1].starts_with("slope=4: 6 generations, 48 trials, "), "{}", lines[1]);
    assert!(lines[1].contains("best v_mean ") && lines[1].contains(" m/s"), "{}", lines[1]);
    // Rerunning a complete store does no work and says so.
    let mut progress = Progress::new(false, Vec::new());
    run(&experiment, &store_path, 2, toy_trial, &mut progress);
    let text = String::from_utf8(progress.into_output()).unwrap();
    assert!(text.lines().all(|l| l.ends_with("(already complete)")), "{text}");
}

/// Damaged copies of an unfinished store: each is refused (what is wrong,
/// how to recover), and none is changed.
#[test]
fn a_damaged_store_is_refused_unchanged_with_what_is_wrong() {
    let dir = scratch!("damaged");
    let experiment = experiment(&dir, CONFIG);
    let good = dir.join("good.sqlite");
    run(&experiment, &good, 1, toy_trial, &mut StopAfter { stop_after: 3, seen: 0 });
    let damage = |name: &str, sql: &str| {
        let path = dir.join(name);
        std::fs::copy(&good, &path).unwrap();
        store::inspect::open(&path).execute_batch(sql).unwrap();
        path
    };
    let deleted = damage(
        "deleted.sqlite",
        "PRAGMA foreign_keys = OFF; DELETE FROM trials WHERE context_id = 0 AND generation = 1 AND individual < 3",
    );
    let dropped = damage("dropped.sqlite", "DROP TABLE fronts");
    let altered = damage("altered.sqlite", "ALTER TABLE generations DROP COLUMN wall_time");
    let truncated = dir.join("truncated.sqlite");
    let bytes = std::fs::read(&good).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();

    for (path, problem) in [
        (
            &deleted,
            "rows of committed generations are missing (generation 1 of slope=0 has 5 of its 8 trials",
        ),
        (&dropped, "table `fronts` is missing"),
        (
            &altered,
            "table `generations` has the columns (context_id, generation, trials, successes, failures, falls, explosions, errors), not (",
        ),
        (&truncated, "is damaged: "),
    ] {
        let before = std::fs::read(path).unwrap();
        for error in [
            Store::open_exploration(path, &experiment.description()).err(),
            Store::open_existing(path).err(),
        ] {
            let error = error.unwrap_or_else(|| panic!("{} was opened", path.display()));
            let message = error.to_string();
            assert!(matches!(error, StoreError::Damaged { .. }) && error.is_usage(), "{message}");
            assert!(message.contains(problem), "{problem:?} not in {message}");
            assert!(message.contains("Nothing was changed. To recover, explore again into a new store from the same config (`gaitlab explore "), "{message}");
        }
        assert_eq!(std::fs::read(path).unwrap(), before, "{} is unchanged", path.display());
        assert!(!store::lock_path(path).exists());
    }
    // Where the file still reads, the message says from what and how far.
    let message = Store::open_existing(&deleted).err().unwrap().to_string();
    assert!(
        message.contains(&format!(
            "`gaitlab explore {} --store NEW.sqlite`",
            experiment.path.display()
        )),
        "{message}"
    );
    assert!(
        message.contains(
            "The last good generations it still holds: generation 0 of slope=0, none of slope=4, none of slope=8; a new store runs them again"
        ),
        "{message}"
    );
    // The undamaged store resumes.
    assert!(matches!(run(&experiment, &good, 1, toy_trial, &mut Silent), ExploreEnd::Complete(_)));
}
