//! Explorations whose trials run in external worker processes (Python
//! fixtures): the same stores as in process, whatever the worker count,
//! resumable, and the later phases on the same workers.

mod common;
mod external_common;

use std::ops::ControlFlow;

use common::toy_trial;
use external_common::*;
use features::Context;
use pipeline::explore::{ExploreEnd, GenerationReport, Observer, Silent};
use pipeline::sensitivity::{self, Plan};
use pipeline::solution_trials::Quiet;
use store::Store;
use testkit::{count, scratch};

#[test]
fn exploring_through_the_analytic_worker_gives_the_in_process_store_with_1_and_2_workers() {
    let dir = scratch!("external-explore");
    let experiment = experiment(&dir, &config("analytic.py"));
    let (one, two, local) =
        (dir.join("one.sqlite"), dir.join("two.sqlite"), dir.join("local.sqlite"));
    assert!(matches!(run(&experiment, &one, 1, &mut Silent), ExploreEnd::Complete(_)));
    run(&experiment, &two, 2, &mut Silent);
    // The same exploration with the same formulas in process.
    let toy = common::experiment(&dir, common::CONFIG);
    common::run(&toy, &local, 2, toy_trial, &mut Silent);

    assert_eq!(count(&one, "SELECT count(*) FROM trials"), 3 * 6 * 8);
    assert!(
        count(&one, "SELECT count(*) FROM trials WHERE failure = 'fall'") > 0,
        "falls come back as falls"
    );
    assert!(count(&one, "SELECT count(*) FROM fronts") > 0);
    assert_eq!(testkit::dump(&one), testkit::dump(&two), "1 and 2 workers");
    assert_eq!(
        results(&one),
        results(&local),
        "the worker's trials are the in-process trials, to the bit"
    );
    // The comparison can fail: another seed gives other results.
    let other =
        external_common::experiment(&dir, &config("analytic.py").replace("seed = 7", "seed = 8"));
    let three = dir.join("three.sqlite");
    run(&other, &three, 2, &mut Silent);
    assert_ne!(results(&one), results(&three));
}

struct StopAfter(usize);

impl Observer for StopAfter {
    fn generation_done(&mut self, _report: &GenerationReport) -> ControlFlow<()> {
        self.0 -= 1;
        if self.0 == 0 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    }
}

#[test]
fn an_external_run_stopped_between_generations_resumes_to_the_uninterrupted_store() {
    let dir = scratch!("external-resume");
    let experiment = experiment(&dir, &config("analytic.py"));
    let (whole, resumed) = (dir.join("whole.sqlite"), dir.join("resumed.sqlite"));
    run(&experiment, &whole, 2, &mut Silent);
    assert_eq!(run(&experiment, &resumed, 2, &mut StopAfter(8)), ExploreEnd::Stopped);
    assert_eq!(count(&resumed, "SELECT count(*) FROM generations"), 8);
    assert_ne!(testkit::dump(&whole), testkit::dump(&resumed));
    // Resumed with another worker count, in fresh worker processes.
    let ExploreEnd::Complete(summaries) = run(&experiment, &resumed, 1, &mut Silent) else {
        panic!("not complete")
    };
    assert_eq!(summaries[1].session_trials, 4 * 8);
    assert_eq!(testkit::dump(&whole), testkit::dump(&resumed));
}

#[test]
fn a_store_explored_externally_refuses_another_worker_command() {
    let dir = scratch!("external-other-command");
    let experiment = experiment(&dir, &config("analytic.py"));
    let store = dir.join("store.sqlite");
    run(&experiment, &store, 2, &mut StopAfter(1));
    let other = external_common::experiment(&dir, &config("crash.py"));
    let Err(error) = Store::open_exploration(&store, &other.description()) else {
        panic!("accepted another worker")
    };
    assert!(
        error.to_string().contains(
            "robot.external.command: [\"python3\",\"analytic.py\"] → [\"python3\",\"crash.py\"]"
        ),
        "{error}"
    );
}

#[test]
fn sensitivity_runs_on_the_stored_external_backend_and_matches_in_process() {
    let dir = scratch!("external-sensitivity");
    let experiment = experiment(&dir, &config("analytic.py"));
    let (external, local) = (dir.join("external.sqlite"), dir.join("local.sqlite"));
    run(&experiment, &external, 2, &mut Silent);
    let toy = common::experiment(&dir, common::CONFIG);
    common::run(&toy, &local, 2, toy_trial, &mut Silent);
    let plan =
        Plan { min_speed: Some(0.0), contexts: vec![Context::from([("slope".to_owned(), 2.0)])] };

    // The later phase reads the backend from the store, not from the config.
    let mut store = Store::open_existing(&external).unwrap();
    let setup = pipeline::setup::stored_setup(&store, &pipeline::Vocabulary::builtin()).unwrap();
    assert!(matches!(setup.robot, evaluate::RobotChoice::External(_)));
    let evaluator = setup.evaluator(&plan.contexts, 2, &dir.join("logs")).unwrap();
    let summary = sensitivity::run(&plan, &mut store, evaluator.as_ref(), &mut Quiet).unwrap();
    assert!(summary.complete && summary.solutions > 0);

    let mut store = Store::open_existing(&local).unwrap();
    sensitivity::run(&plan, &mut store, &common::evaluator(2, &toy, toy_trial), &mut Quiet)
        .unwrap();
    assert_eq!(results(&external), results(&local));

    // A context the backend does not declare is refused before any trial.
    let bad = [Context::from([("mass_scale".to_owned(), 2.0)])];
    let Err(error) = setup.evaluator(&bad, 1, &dir.join("logs")) else { panic!("accepted") };
    assert!(error.is_usage());
    assert!(
        error.to_string().contains(
            "`mass_scale` is not declared by the external backend; declared: slope, friction"
        ),
        "{error}"
    );
}

mod later_phases {
    use std::path::{Path, PathBuf};

    use analysis::{ContextKey, IdentificationOptions};
    use evaluate::Evaluator;
    use evaluate::external::ManualTrial;
    use features::{Context, TrialOutcome};
    use pipeline::adaptation::evaluation::{self, EvalEnd, EvalPlan};
    use pipeline::adaptation::online::AdaptPlan;
    use pipeline::adaptation::{online, requirements};
    use pipeline::explore::Silent;
    use pipeline::sensitivity::{self, Plan, dataset};
    use pipeline::solution_trials::Quiet;
    use store::Store;

    use crate::common::{self, toy_trial};
    use crate::external_common::*;
    use testkit::scratch;

    fn slopes(values: impl IntoIterator<Item = f64>) -> Vec<Context> {
        values.into_iter().map(|s| Context::from([("slope".to_owned(), s)])).collect()
    }

    /// The evaluator a later command gets for `store`: from what the store recorded.
    fn stored_evaluator(store: &Store, contexts: &[Context], dir: &Path) -> Box<dyn Evaluator> {
        let setup = pipeline::setup::stored_setup(store, &pipeline::Vocabulary::builtin()).unwrap();
        setup.evaluator(contexts, 2, &dir.join("logs")).unwrap()
    }

    fn options() -> IdentificationOptions {
        IdentificationOptions { min_successes: 3, ..IdentificationOptions::slope() }
    }

    /// Explore, then D_s over slopes 0..8: through the worker, and in process.
    fn explored(name: &str) -> (PathBuf, PathBuf, PathBuf) {
        let dir = scratch!(name);
        let experiment = experiment(&dir, &config("analytic.py"));
        let (external, local) = (dir.join("external.sqlite"), dir.join("local.sqlite"));
        run(&experiment, &external, 2, &mut Silent);
        let toy = common::experiment(&dir, common::CONFIG);
        common::run(&toy, &local, 2, toy_trial, &mut Silent);
        let plan = Plan { min_speed: None, contexts: slopes((0..=8).map(f64::from)) };
        let mut store = Store::open_existing(&external).unwrap();
        let evaluator = stored_evaluator(&store, &plan.contexts, &dir);
        sensitivity::run(&plan, &mut store, evaluator.as_ref(), &mut Quiet).unwrap();
        let mut store = Store::open_existing(&local).unwrap();
        sensitivity::run(&plan, &mut store, &common::evaluator(2, &toy, toy_trial), &mut Quiet)
            .unwrap();
        (dir, external, local)
    }

    #[test]
    fn explore_sensitivity_and_adapt_eval_through_the_worker_equal_the_in_process_runs() {
        let (dir, external, local) = explored("external-later");
        let toy = common::experiment(&dir, common::CONFIG);
        let evaluate = |path: &Path, evaluator: &dyn Evaluator| {
            let mut store = Store::open_existing(path).unwrap();
            let data = dataset::load(&store).unwrap();
            let plan = EvalPlan {
                dataset: data.clone(),
                unknown: [0.5, 3.0, 6.5].map(ContextKey::new).to_vec(),
                requirements: vec![requirements::parse("speed", &data.data).unwrap()],
                reduced: Some(vec![0.0, 4.0, 8.0]),
                options: options(),
                oracle: true,
                min_speed: 0.0075,
                seed: 7,
                zero_method: analysis::ZeroMethod::Pratt,
                max_trials: 4,
                robust: analysis::RobustOptions::default(),
            };
            let EvalEnd::Complete(result) =
                evaluation::run(&plan, &mut store, evaluator, &mut Quiet).unwrap()
            else {
                panic!("stopped")
            };
            result
        };
        let worker = stored_evaluator(
            &Store::open_existing(&external).unwrap(),
            &slopes([0.5, 3.0, 6.5]),
            &dir,
        );
        let through_worker = evaluate(&external, worker.as_ref());
        let in_process = evaluate(&local, &common::evaluator(2, &toy, toy_trial));
        assert_eq!(through_worker.results[0].identifications.len(), 3);
        assert_eq!(
            through_worker.results, in_process.results,
            "the same identifications and choices"
        );
        assert_eq!(results(&external), results(&local), "every stored table, to the bit");
    }

    /// An operator's answer for a trial, as a JSON file (what the robot measured).
    fn answer_file(dir: &Path, name: &str, outcome: &TrialOutcome) -> PathBuf {
        let path = dir.join(name);
        let json = serde_json::json!({
            "success": outcome.success,
            "failure": outcome.failure,
            "fall_time": outcome.fall_time,
            "reason": outcome.reason,
            "features": outcome.features,
        });
        std::fs::write(&path, json.to_string()).unwrap();
        path
    }

    #[test]
    fn an_adaptation_with_an_operator_typing_the_results_chooses_what_the_worker_run_chooses() {
        let (dir, external, _) = explored("external-manual");
        let manual_store = dir.join("manual.sqlite");
        std::fs::copy(&external, &manual_store).unwrap();
        let slope5 = slopes([5.0]);

        let mut store = Store::open_existing(&external).unwrap();
        let data = dataset::load(&store).unwrap();
        let speed = requirements::parse("speed", &data.data).unwrap();
        let evaluator = stored_evaluator(&store, &slope5, &dir);
        let automatic = online::run(
            &AdaptPlan {
                dataset: data.clone(),
                unknown: ContextKey::new(5.0),
                options: options(),
                requirements: speed.clone(),
                naive: false,
                max_trials: 2,
                min_speed: 0.0075,
            },
            &mut store,
            evaluator.as_ref(),
            &mut Quiet,
        )
        .unwrap();

        // The operator runs what is shown and answers with files of the measurements.
        let params = |solution: usize| data.solutions[solution].params.clone();
        let id = answer_file(
            &dir,
            "id.json",
            &toy_trial(&params(automatic.id_solution.solution), &slope5[0]),
        );
        let last = answer_file(
            &dir,
            "final.json",
            &toy_trial(&params(automatic.selection.solution), &slope5[0]),
        );
        let input = format!("{}\n{}\n", id.display(), last.display());
        let mut store = Store::open_existing(&manual_store).unwrap();
        let setup =
            pipeline::setup::stored_setup(&store, &pipeline::Vocabulary::builtin()).unwrap();
        let operator = ManualTrial::for_setup(&setup, input.as_bytes(), Vec::new());
        let manual = online::run(
            &AdaptPlan {
                dataset: data.clone(),
                unknown: ContextKey::new(5.0),
                options: options(),
                requirements: speed.clone(),
                naive: false,
                max_trials: 2,
                min_speed: 0.0075,
            },
            &mut store,
            &operator,
            &mut Quiet,
        )
        .unwrap();
        assert_eq!(
            (manual.identified.clone(), manual.selection.clone()),
            (automatic.identified.clone(), automatic.selection.clone())
        );
        assert_eq!(manual.final_trial.penalized, automatic.final_trial.penalized);
        let shown = String::from_utf8(operator.into_inner().1).unwrap();
        assert!(shown.contains("== a trial to run on the robot: 2 s, context slope=5"), "{shown}");
    }
}
