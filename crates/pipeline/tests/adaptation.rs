//! Adaptation on the toy world: one online adaptation, the thesis's
//! evaluation (ID, random, naive, oracle; full and reduced D_s), its
//! determinism and resumption, and its tables on hand-made runs.

mod common;

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use analysis::{
    ContextKey, DatasetResults, Fallback, Identification, IdentificationOptions, Requirements,
    RobustOptions, Run, ZeroMethod, select_at_context, wilcoxon,
};
use common::*;
use features::Context;
use pipeline::Experiment;
use pipeline::adaptation::evaluation::{self, EvalEnd, EvalPlan, Evaluation};
use pipeline::adaptation::online::AdaptPlan;
use pipeline::adaptation::{IdFeatures, NamedRequirements, online, requirements};
use pipeline::sensitivity::{self, Plan, dataset};
use pipeline::solution_trials::{Quiet, TrialsObserver};
use pipeline::table::Value;
use store::Store;
use testkit::{count, dump, scratch};

/// A toy exploration with D_s over slopes 0..8 (every degree).
fn with_sensitivity(name: &str) -> (PathBuf, Experiment, PathBuf) {
    let dir = scratch!(name);
    let experiment = experiment(&dir, CONFIG);
    let store = dir.join("store.sqlite");
    run_silent(&experiment, &store, 2);
    let contexts = (0..=8).map(|s| Context::from([("slope".to_owned(), s as f64)])).collect();
    let mut opened = Store::open_existing(&store).unwrap();
    sensitivity::run(
        &Plan { min_speed: None, contexts },
        &mut opened,
        &evaluator(2, &experiment, toy_trial),
        &mut Quiet,
    )
    .unwrap();
    (dir, experiment, store)
}

fn options() -> IdentificationOptions {
    IdentificationOptions { min_successes: 3, ..IdentificationOptions::slope() }
}

fn named(name: &str, data: &analysis::SensitivityData) -> NamedRequirements {
    requirements::parse(name, data).unwrap()
}

#[test]
fn one_adaptation_identifies_chooses_on_d_id_and_walks_there() {
    let (_dir, experiment, path) = with_sensitivity("adapt-online");
    let mut store = Store::open_existing(&path).unwrap();
    let data = dataset::load(&store).unwrap();
    assert_eq!((data.variables.clone(), data.data.contexts().len()), (vec!["slope".into()], 9));
    let speed = named("speed", &data.data);
    let evaluator = evaluator(2, &experiment, toy_trial);
    let result = online::run(
        &AdaptPlan {
            dataset: data.clone(),
            unknown: ContextKey::new(5.0),
            options: options(),
            requirements: speed.clone(),
            naive: true,
            max_trials: 2,
            min_speed: 0.0075,
        },
        &mut store,
        &evaluator,
        &mut Quiet,
    )
    .unwrap();

    // b_new is x_id's toy trial at slope 5; x* is Alg. 8 at θ_id; b* its toy trial.
    let slope5 = Context::from([("slope".to_owned(), 5.0)]);
    let params = |s: usize| data.solutions[s].params.clone();
    assert_eq!(
        Some(result.id_trial.penalized["v_mean"].unwrap()),
        toy_trial(&params(result.id_solution.solution), &slope5).penalized["v_mean"]
    );
    let expected = select_at_context(
        &data.data,
        result.identified.context,
        &Requirements::preset("speed").unwrap(),
    )
    .unwrap();
    assert_eq!(result.selection.solution, expected.solution);
    assert_eq!(
        result.final_trial.penalized,
        toy_trial(&params(expected.solution), &slope5).penalized
    );
    assert!(result.naive.is_some());
    // The toy's features change with the slope, so x_id's walk at 5 looks like D_s's slope 5.
    assert_eq!(result.identified.context.scalar().unwrap(), 5.0);
    assert!(result.decision.as_secs_f64() < 0.5);
    let trials = count(&path, "SELECT count(*) FROM adaptation_trials");
    assert!((2..=3).contains(&trials), "{trials}");

    // Again: the stored trials are reused, the decisions are the same.
    let again = online::run(
        &AdaptPlan {
            dataset: data.clone(),
            unknown: ContextKey::new(5.0),
            options: options(),
            requirements: speed.clone(),
            naive: true,
            max_trials: 2,
            min_speed: 0.0075,
        },
        &mut store,
        &evaluator,
        &mut Quiet,
    )
    .unwrap();
    assert_eq!(
        (again.selection.solution, again.final_trial.clone()),
        (result.selection.solution, result.final_trial)
    );
    assert_eq!(count(&path, "SELECT count(*) FROM adaptation_trials"), trials);
    assert_eq!(
        count(&path, "SELECT count(*) FROM adaptation_results WHERE approach IN ('id', 'naive')"),
        2
    );
}

#[test]
fn after_a_slow_final_trial_the_online_adaptation_tries_again_and_keeps_the_best() {
    let (_dir, experiment, path) = with_sensitivity("adapt-feedback");
    let mut store = Store::open_existing(&path).unwrap();
    let data = dataset::load(&store).unwrap();
    let evaluator = evaluator(2, &experiment, toy_trial);
    let plan = |unknown: f64, max_trials: usize| AdaptPlan {
        dataset: data.clone(),
        unknown: ContextKey::new(unknown),
        options: options(),
        requirements: named("balanced-slope", &data.data),
        naive: false,
        max_trials,
        min_speed: MIN_SPEED,
    };
    let mut fed_back = 0;
    for unknown in [0.5, 2.5, 4.5, 6.5] {
        let thesis = online::run(&plan(unknown, 2), &mut store, &evaluator, &mut Quiet).unwrap();
        let result = online::run(&plan(unknown, 4), &mut store, &evaluator, &mut Quiet).unwrap();
        // The thesis's two trials: no feedback, the same x*.
        assert!(thesis.feedback.is_empty() && thesis.kept.is_none());
        assert_eq!(thesis.selection.solution, result.selection.solution);
        let slow = !(result.final_trial.success
            && result.final_trial.measured["v_mean"].is_some_and(|v| v >= MIN_SPEED));
        assert_eq!(slow, !result.feedback.is_empty(), "{result:?}");
        assert!(result.trials() <= 4);
        if slow {
            fed_back += 1;
            // Each step tried a solution not tried before, and the robot
            // keeps one that walked if any did.
            let mut solutions: Vec<usize> =
                result.feedback.iter().map(|s| s.selection.solution).collect();
            solutions.push(result.selection.solution);
            solutions.sort();
            solutions.dedup();
            assert_eq!(solutions.len(), result.trials() - 1);
            let any_walked =
                result.final_trial.success || result.feedback.iter().any(|s| s.trial.success);
            assert_eq!(result.kept().1.success, any_walked);
        }
    }
    assert!(fed_back > 0, "some final trial is slower than {MIN_SPEED} m/s");
    let feedback = "SELECT count(*) FROM adaptation_results WHERE approach = 'feedback'";
    assert_eq!(count(&path, feedback), fed_back);
}

/// m/s: adapt-eval's minimum speed in these tests.
const MIN_SPEED: f64 = 0.5;

fn plan(data: &dataset::Dataset, oracle: bool) -> EvalPlan {
    EvalPlan {
        dataset: data.clone(),
        unknown: (0..8).map(|i| 0.5 + i as f64).chain([3.0]).map(ContextKey::new).collect(),
        requirements: vec![named("speed", &data.data), named("balanced-slope", &data.data)],
        reduced: Some(vec![0.0, 4.0, 8.0]),
        options: options(),
        oracle,
        // Fast enough that some final trials call for feedback.
        min_speed: MIN_SPEED,
        seed: 7,
        zero_method: ZeroMethod::Pratt,
        max_trials: 4,
        robust: RobustOptions::default(),
    }
}

fn evaluate(
    path: &Path,
    experiment: &Experiment,
    workers: usize,
    oracle: bool,
    observer: &mut dyn TrialsObserver,
) -> EvalEnd {
    let mut store = Store::open_existing(path).unwrap();
    let data = dataset::load(&store).unwrap();
    evaluation::run(
        &plan(&data, oracle),
        &mut store,
        &evaluator(workers, experiment, toy_trial),
        observer,
    )
    .unwrap()
}

struct StopAfterFirstBatch;
impl TrialsObserver for StopAfterFirstBatch {
    fn batch_done(&mut self, _: usize, _: usize) -> ControlFlow<()> {
        ControlFlow::Break(())
    }
}

#[test]
fn the_evaluation_runs_every_approach_is_deterministic_and_resumes() {
    let (dir, experiment, path) = with_sensitivity("adapt-eval");
    let other = dir.join("other.sqlite");
    std::fs::copy(&path, &other).unwrap();
    let stopped = dir.join("stopped.sqlite");
    std::fs::copy(&path, &stopped).unwrap();

    let EvalEnd::Complete(result) = evaluate(&path, &experiment, 2, true, &mut Quiet) else {
        panic!("stopped")
    };
    assert_eq!(result.results.len(), 2, "full and reduced");
    assert_eq!(result.results[1].dataset.to_string(), "reduced:0,4,8");
    let full = &result.results[0];
    assert_eq!(full.identifications.len(), 9);
    assert_eq!(full.runs.len(), 9 * 2 * 7, "unknowns × requirements × approaches");
    // The oracle ran every solution at every unknown value.
    let solutions = count(&path, "SELECT count(*) FROM sensitivity_solutions");
    assert_eq!(count(&path, "SELECT count(*) FROM adaptation_trials"), solutions * 9);
    // An unknown value that is in Θ_s is identified exactly (the toy is deterministic).
    let at3 = full.identifications.iter().find(|i| i.unknown == ContextKey::new(3.0)).unwrap();
    assert_eq!(at3.theta_id, ContextKey::new(3.0));
    // Under `speed`, no approach walks faster among the successes than the oracle.
    for u in full.identifications.iter().map(|i| i.unknown) {
        let runs: Vec<&Run> =
            full.runs.iter().filter(|r| r.unknown == u && r.requirements == 0).collect();
        let oracle = runs.iter().find(|r| r.approach.as_str() == "oracle").unwrap();
        for run in runs.iter().filter(|r| r.success) {
            assert!(oracle.success && run.v_mean <= oracle.v_mean, "{run:?} beats {oracle:?}");
        }
    }
    // Feedback: ID's choice when that walked fast enough; otherwise more
    // trials, within the budget of 4, and the best of them.
    let mut fed_back = 0;
    for id in full.runs.iter().filter(|r| r.approach.as_str() == "id") {
        let feedback = full
            .runs
            .iter()
            .find(|r| {
                r.approach.as_str() == "feedback"
                    && (r.unknown, r.requirements) == (id.unknown, id.requirements)
            })
            .unwrap();
        let fast = id.success && id.v_mean_measured.is_some_and(|v| v >= MIN_SPEED);
        if fast {
            assert_eq!((feedback.solution, feedback.trials), (id.solution, Some(2)), "{id:?}");
        } else {
            let trials = feedback.trials.unwrap();
            assert!((3..=4).contains(&trials), "{feedback:?}");
            // It keeps the best of its trials, ID's choice among them.
            assert!(feedback.success || !id.success, "{feedback:?} against {id:?}");
            fed_back += 1;
        }
    }
    assert!(fed_back > 0, "the toy's ID choice is unsatisfactory somewhere");
    let between = full.identifications.iter().filter(|i| i.theta_between.is_some()).count();
    assert_eq!(between, 9, "x_id's features are fitted at every unknown");
    let tables = result.tables();
    let names: Vec<&str> = tables.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "adapt-eval-wilcoxon",
            "adapt-eval-summary",
            "adapt-eval-identification",
            "adapt-eval-identification-error",
            "adapt-eval-fallbacks",
            "adapt-eval-wilcoxon-reduced",
            "adapt-eval-summary-reduced",
            "adapt-eval-identification-reduced",
            "adapt-eval-identification-error-reduced",
            "adapt-eval-fallbacks-reduced"
        ]
    );
    assert_eq!(tables[1].rows.len(), 2 * 7);
    assert_eq!(count(&path, "SELECT count(*) FROM adaptation_results"), 2 * 9 * 2 * 7);

    // One worker gives the same store; so does a run stopped after its first batch, resumed.
    evaluate(&other, &experiment, 1, true, &mut Quiet);
    assert_eq!(dump(&path), dump(&other));
    assert_eq!(
        evaluate(&stopped, &experiment, 2, true, &mut StopAfterFirstBatch),
        EvalEnd::Stopped
    );
    assert!(count(&stopped, "SELECT count(*) FROM adaptation_trials") > 0);
    evaluate(&stopped, &experiment, 2, true, &mut Quiet);
    assert_eq!(dump(&path), dump(&stopped));

    // Without the oracle, only the trials the choices need run.
    let lean = dir.join("lean.sqlite");
    std::fs::copy(dir.join("other.sqlite"), &lean).unwrap();
    let conn = store::inspect::Connection::open(&lean).unwrap();
    conn.execute_batch("DELETE FROM adaptation_features; DELETE FROM adaptation_trials;").unwrap();
    drop(conn);
    let EvalEnd::Complete(lean_result) = evaluate(&lean, &experiment, 2, false, &mut Quiet) else {
        panic!()
    };
    assert!(count(&lean, "SELECT count(*) FROM adaptation_trials") < solutions * 9);
    assert_eq!(lean_result.results[0].runs.len(), 9 * 2 * 6);
}

/// A final trial; a fall (v < 0) measured −v/10 m/s before it.
fn run(unknown: f64, approach: &'static str, success: bool, v: f64, tau: f64) -> Run {
    Run {
        unknown: ContextKey::new(unknown),
        requirements: 0,
        approach: approach.parse().unwrap(),
        theta: None,
        solution: 0,
        success,
        v_mean: Some(v),
        v_mean_measured: Some(if success { v } else { -v / 10.0 }),
        torque: Some(tau),
        trials: Some(if approach == "id" { 2 } else { 1 }),
    }
}

fn hand_made(runs: Vec<Run>, zero_method: ZeroMethod) -> Evaluation {
    let mut unknown: Vec<ContextKey> = runs.iter().map(|r| r.unknown).collect();
    unknown.dedup();
    let identifications = unknown
        .iter()
        .map(|&u| Identification {
            unknown: u,
            id_solution: 1,
            id_walked: true,
            theta_id: ContextKey::new(u.scalar().unwrap() + 0.5),
            distance: 0.1,
            random_theta: ContextKey::new(0.0),
            theta_between: Some(u.scalar().unwrap() + 0.25),
        })
        .collect();
    Evaluation {
        variables: vec!["slope".into()],
        requirements: vec!["speed".into()],
        torque: Some("tau_mean".into()),
        min_speed: 0.1,
        oracle: false,
        zero_method,
        max_trials: 4,
        results: vec![DatasetResults { dataset: "full".parse().unwrap(), identifications, runs }],
        fallbacks: Vec::new(),
    }
}

#[test]
fn the_tables_of_hand_made_runs() {
    let ids = [0.5, 1.5, 2.5, 3.5];
    // ID: 0.10, 0.12, 0.08, 0.11; random: 0.05, 0.13, -0.6 (a fall), 0.02; naive: 0.07 everywhere.
    let id_v = [0.10, 0.12, 0.08, 0.11];
    let random_v = [0.05, 0.13, -0.6, 0.02];
    let mut runs = Vec::new();
    for (k, &u) in ids.iter().enumerate() {
        runs.push(run(u, "id", true, id_v[k], 2.0 + k as f64));
        runs.push(run(u, "random", random_v[k] > 0.0, random_v[k], 3.0));
        runs.push(run(u, "naive", true, 0.07, 2.0));
    }
    let tables = hand_made(runs, ZeroMethod::Pratt).tables();
    let [wilcoxon_table, summary, identification, errors, fallbacks] = &tables[..] else {
        panic!("five tables")
    };
    // ID vs random on v_mean, as analysis::wilcoxon computes it; ID better in 3 of 4.
    let test = wilcoxon(&id_v, &random_v, ZeroMethod::Pratt).unwrap();
    let row = &wilcoxon_table.rows[0];
    assert_eq!(
        row[..4],
        [Value::text("speed"), Value::text("v_mean"), Value::text("ID vs random"), Value::Int(4)]
    );
    assert_eq!(
        row[4..8],
        [
            Value::Int(0),
            Value::Real(test.w_plus, 1),
            Value::Real(test.w_minus, 1),
            Value::Real(test.p_value, 4)
        ]
    );
    assert_eq!(test.w_minus, 1.0, "random was better only at 1.5, the smallest difference");
    // Torque is minimized: ID (2, 3, 4, 5) vs random (3 everywhere): ID better once.
    let torque_row = wilcoxon_table
        .rows
        .iter()
        .find(|r| r[1] == Value::text("tau_mean") && r[2] == Value::text("ID vs random"))
        .unwrap();
    let test = wilcoxon(&[2.0, 3.0, 4.0, 5.0], &[3.0; 4], ZeroMethod::Pratt).unwrap();
    assert_eq!(
        torque_row[4..7],
        [Value::Int(1), Value::Real(test.w_minus, 1), Value::Real(test.w_plus, 1)]
    );
    // Summary: success 100 / 75 / 100 %; v ≥ 0.1: 3 of 4 for ID, 1 of 4 random, none naive.
    let cells = |approach: &str| {
        summary.rows.iter().find(|r| r[1] == Value::text(approach)).unwrap().clone()
    };
    assert_eq!(summary.header[3], "trials_used_mean");
    assert_eq!(cells("id")[3], Value::Real(2.0, 2));
    assert_eq!(cells("random")[3], Value::Real(1.0, 2));
    assert_eq!(
        summary.header[4..10],
        [
            "success_percent",
            "success_min_speed_percent",
            "v_mean_measured_all",
            "v_mean_measured_min_speed",
            "v_mean_penalized_all",
            "v_mean_successful"
        ]
    );
    assert_eq!(
        cells("id")[4..10],
        [
            Value::Real(100.0, 1),
            Value::Real(75.0, 1),
            Value::Real(0.1025, 4),
            Value::Real((0.10 + 0.12 + 0.11) / 3.0, 4),
            Value::Real(0.1025, 4),
            Value::Real(0.1025, 4)
        ]
    );
    let random = cells("random");
    assert_eq!(random[4..6], [Value::Real(75.0, 1), Value::Real(25.0, 1)]);
    // The fall at 2.5: measured 0.06 m/s before it, penalized −0.6.
    let real = |value: &Value| match value {
        Value::Real(v, _) => *v,
        other => panic!("{other:?}"),
    };
    assert!((real(&random[6]) - (0.05 + 0.13 + 0.06 + 0.02) / 4.0).abs() < 1e-12);
    assert_eq!(random[7], Value::Real(0.13, 4), "the one success at least 0.1 m/s");
    assert!((real(&random[8]) - (-0.4 / 4.0)).abs() < 1e-12);
    assert_eq!(random[9], Value::Real((0.05 + 0.13 + 0.02) / 3.0, 4));
    assert_eq!(
        (cells("naive")[5].clone(), cells("naive")[7].clone()),
        (Value::Real(0.0, 1), Value::Empty)
    );
    assert!(summary.title.contains("thesis Table 7.5's two rates"), "{}", summary.title);
    assert!(fallbacks.rows.is_empty() && fallbacks.title.ends_with("; none"), "{fallbacks:?}");
    assert_eq!(
        identification.rows[0][..5],
        [
            Value::Real(0.5, 2),
            Value::Real(1.0, 2),
            Value::Real(0.5, 2),
            Value::Real(0.75, 2),
            Value::Real(0.25, 2)
        ]
    );
    // Mean |error|: 0.5 for the nearest sample, 0.25 between, 0.5 + 1.5 + 2.5 + 3.5 over 4 random.
    let error_of =
        |method: &str| errors.rows.iter().find(|r| r[0] == Value::text(method)).unwrap()[2].clone();
    assert_eq!(
        [error_of("id"), error_of("between"), error_of("random")],
        [Value::Real(0.5, 3), Value::Real(0.25, 3), Value::Real(2.0, 3)]
    );
}

#[test]
fn the_store_reads_back_as_the_evaluation_computed_it_and_apart_from_online_adaptations() {
    let (_dir, experiment, path) = with_sensitivity("adapt-stored");
    let EvalEnd::Complete(result) = evaluate(&path, &experiment, 2, true, &mut Quiet) else {
        panic!("stopped")
    };
    let mut store = Store::open_existing(&path).unwrap();
    let data = dataset::load(&store).unwrap();
    let speed = named("speed", &data.data);
    let evaluator = evaluator(2, &experiment, toy_trial);
    let adapted = online::run(
        &AdaptPlan {
            dataset: data.clone(),
            unknown: ContextKey::new(5.0),
            options: options(),
            requirements: speed.clone(),
            naive: true,
            max_trials: 2,
            min_speed: 0.0075,
        },
        &mut store,
        &evaluator,
        &mut Quiet,
    )
    .unwrap();
    // At an unknown value adapt-eval evaluated too: the same decision, now also an online one.
    let at3 = online::run(
        &AdaptPlan {
            dataset: data.clone(),
            unknown: ContextKey::new(3.0),
            options: options(),
            requirements: speed.clone(),
            naive: false,
            max_trials: 2,
            min_speed: 0.0075,
        },
        &mut store,
        &evaluator,
        &mut Quiet,
    )
    .unwrap();

    let stored = pipeline::adaptation::stored::read(&store).unwrap().expect("adaptation results");
    assert_eq!(stored.variables, ["slope"]);
    let evaluation = stored.evaluation.expect("adapt-eval's results");
    assert_eq!(evaluation.settings, pipeline::adaptation::settings_key(&options()));
    assert!(evaluation.other_settings.is_empty());
    assert_eq!(
        (&evaluation.requirements, &evaluation.torque),
        (&result.requirements, &result.torque)
    );
    // The same identifications and final trials, in the store's order (the
    // plan asks for slope 3 twice; the store holds it once).
    let ordered = |results: &DatasetResults| {
        let mut results = results.clone();
        results.identifications.sort_by_key(|i| i.unknown);
        results.identifications.dedup();
        results.runs.sort_by(|a, b| {
            (a.unknown, a.requirements, a.approach)
                .partial_cmp(&(b.unknown, b.requirements, b.approach))
                .unwrap()
        });
        results.runs.dedup();
        results
    };
    let read: Vec<DatasetResults> = evaluation.datasets.iter().map(|(_, r)| ordered(r)).collect();
    assert_eq!(read, result.results.iter().map(ordered).collect::<Vec<_>>());
    let sampled: Vec<Vec<f64>> = evaluation
        .datasets
        .iter()
        .map(|(s, _)| s.iter().map(|k| k.scalar().unwrap()).collect())
        .collect();
    assert_eq!(sampled, [(0..=8).map(f64::from).collect::<Vec<_>>(), vec![0.0, 4.0, 8.0]]);

    let [first, online] = &stored.online[..] else {
        panic!("two online adaptations: {:?}", stored.online)
    };
    assert_eq!(
        (first.unknown, first.chosen.solution_id, &first.naive),
        (ContextKey::new(3.0), at3.selection.solution as i64, &None)
    );
    assert_eq!((online.unknown, online.requirements.as_str()), (ContextKey::new(5.0), "speed"));
    assert_eq!(online.identified, adapted.identified.context);
    assert_eq!(
        (online.chosen.solution_id, &online.chosen.trial),
        (adapted.selection.solution as i64, &adapted.final_trial)
    );
    let (naive, naive_trial) = adapted.naive.unwrap();
    assert_eq!(
        online.naive.as_ref().map(|n| (n.solution_id, &n.trial)),
        Some((naive.solution as i64, &naive_trial))
    );
}

#[test]
fn the_wilcoxon_tests_treat_equal_pairs_as_the_zero_method_says() {
    // ID against naive at ten unknown values, three of them equal: Pratt
    // ranks the three zeros (ranks 1–3) then drops them; wilcox drops them
    // first (analysis's scipy case `zeros_small`).
    let id_v = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];
    let naive_v = [1.0, 2.5, 1.0, 4.0, 2.0, 7.5, 3.0, 8.0, 4.5, 6.0];
    let runs: Vec<Run> = id_v
        .iter()
        .zip(naive_v)
        .enumerate()
        .flat_map(|(k, (&id, naive))| {
            let u = k as f64;
            [
                run(u, "id", true, id, 1.0),
                run(u, "random", true, 0.05, 1.0),
                run(u, "naive", true, naive, 1.0),
            ]
        })
        .collect();
    let p = |method| wilcoxon(&id_v, &naive_v, method).unwrap().p_value;
    assert_ne!(p(ZeroMethod::Pratt), p(ZeroMethod::Wilcox), "the data tell the methods apart");
    for method in ZeroMethod::ALL {
        let tables = hand_made(runs.clone(), method).tables();
        let row = tables[0]
            .rows
            .iter()
            .find(|r| r[1] == Value::text("v_mean") && r[2] == Value::text("ID vs naive"))
            .unwrap();
        let test = wilcoxon(&id_v, &naive_v, method).unwrap();
        assert_eq!(
            row[4..8],
            [
                Value::Int(3),
                Value::Real(test.w_plus, 1),
                Value::Real(test.w_minus, 1),
                Value::Real(p(method), 4)
            ],
            "{method}"
        );
        assert!(
            tables[0].title.contains(&format!("equal pairs: {method} (")),
            "{}",
            tables[0].title
        );
    }
    // Pratt's rank sums leave out the zeros' ranks 1 to 3: 55 − 6.
    let pratt = wilcoxon(&id_v, &naive_v, ZeroMethod::Pratt).unwrap();
    assert_eq!((pratt.w_plus + pratt.w_minus, p(ZeroMethod::Pratt)), (49.0, 0.125));
}

#[test]
fn the_objectives_identify_by_default_and_the_store_says_which_features_did() {
    let (_dir, experiment, path) = with_sensitivity("adapt-features");
    let mut store = Store::open_existing(&path).unwrap();
    let data = dataset::load(&store).unwrap();
    assert_eq!(data.data.feature_names().len(), 5, "D_s holds every feature the toy measures");
    let defaults = pipeline::adaptation::default_options(&store, &data).unwrap();
    let objectives: Vec<String> = ["v_mean", "tau_mean", "cop_distance"].map(String::from).to_vec();
    assert_eq!(defaults.features.as_ref(), Some(&objectives));
    assert_eq!((defaults.min_successes, defaults.dispersion_ratio), (10, 0.7), "slopes");
    // --features: all, a list of D_s's features, or a refusal naming the allowed ones.
    let resolve = |text: &str| text.parse::<IdFeatures>().unwrap().resolve(&store, &data.data);
    assert_eq!(resolve("all").unwrap(), None);
    assert_eq!(resolve("traj_mse").unwrap(), Some(vec!["traj_mse".to_owned()]));
    let error = resolve("v_mean,speed").unwrap_err();
    assert!(error.is_usage(), "{error}");
    assert!(
        error.to_string().contains("--features v_mean,speed: identification feature 'speed'"),
        "{error}"
    );

    // x_id and θ_id from the objectives alone, stored under a key that names them.
    let options = IdentificationOptions { min_successes: 3, ..defaults };
    let mut plan = plan(&data, false);
    plan.options = options.clone();
    let evaluator = evaluator(2, &experiment, toy_trial);
    let EvalEnd::Complete(result) =
        evaluation::run(&plan, &mut store, &evaluator, &mut Quiet).unwrap()
    else {
        panic!("stopped")
    };
    let norm = analysis::Normalization::of(&data.data);
    let id = analysis::select_id_solution(&data.data, &norm, &options).unwrap();
    assert_eq!(id.features, [0, 1, 2].map(|i| data.data.feature_index(&objectives[i]).unwrap()));
    assert!(result.results[0].identifications.iter().all(|i| i.id_solution == id.solution));
    let stored = pipeline::adaptation::stored::read(&store).unwrap().unwrap().evaluation.unwrap();
    assert!(
        stored.settings.ends_with(",features=v_mean+tau_mean+cop_distance"),
        "{}",
        stored.settings
    );
    assert_eq!(stored.features, Some(objectives));
    // Every feature, as before the choice existed, is another evaluation in the same store.
    plan.options.features = None;
    evaluation::run(&plan, &mut store, &evaluator, &mut Quiet).unwrap();
    let stored = pipeline::adaptation::stored::read(&store).unwrap().unwrap().evaluation.unwrap();
    assert_eq!((stored.features, stored.other_settings.len()), (None, 1), "the latest shown");
}

#[test]
fn a_store_written_before_the_features_were_recorded_reads_as_every_feature() {
    let (_dir, experiment, path) = with_sensitivity("adapt-old-store");
    evaluate(&path, &experiment, 2, false, &mut Quiet);
    // The key as gaitlab wrote it then, without `features=`.
    let old = "c_s=3,c_d=0.7,mode=thesis";
    let conn = store::inspect::Connection::open(&path).unwrap();
    for table in ["adaptation_results", "adaptation_identifications"] {
        conn.execute(&format!("UPDATE {table} SET settings = ?1"), [old]).unwrap();
    }
    drop(conn);
    let store = Store::open_existing(&path).unwrap();
    let stored = pipeline::adaptation::stored::read(&store).unwrap().unwrap().evaluation.unwrap();
    assert_eq!((stored.settings.as_str(), stored.features), (old, None));
    let report = pipeline::report::gather(&store, false).unwrap();
    let basis = report.adaptation.unwrap().basis;
    assert!(basis.contains("identification c_s=3,c_d=0.7,mode=thesis,features=all"), "{basis}");
    assert!(basis.contains("Wilcoxon tests with zero_method=pratt"), "{basis}");
}

#[test]
fn the_evaluation_tables_every_fallback_it_took() {
    let (_dir, experiment, path) = with_sensitivity("adapt-fallbacks");
    let mut store = Store::open_existing(&path).unwrap();
    let data = dataset::load(&store).unwrap();
    let mut plan = plan(&data, false);
    // c_s above |Θ_s| = 9: Alg. 5 falls back on both datasets.
    plan.options.min_successes = 10;
    let EvalEnd::Complete(result) =
        evaluation::run(&plan, &mut store, &evaluator(2, &experiment, toy_trial), &mut Quiet)
            .unwrap()
    else {
        panic!("stopped")
    };
    for (v, fallbacks) in result.fallbacks.iter().enumerate() {
        let first = &fallbacks[0];
        assert!(
            matches!(first.fallback, Fallback::IdCutOffs { min_successes: 10, .. }),
            "{first:?}"
        );
        assert_eq!((first.unknown, first.choice), (None, None), "once per dataset");
        assert_eq!(fallbacks.iter().filter(|f| f.unknown.is_none()).count(), 1, "dataset {v}");
    }
    let tables = result.tables();
    let table = tables.iter().find(|t| t.name == "adapt-eval-fallbacks").unwrap();
    assert_eq!(
        table.header,
        ["algorithm", "requirements", "approach", "count", "slope_at", "what"]
    );
    assert_eq!(
        table.rows[0][..5],
        [Value::text("Alg. 5"), Value::Empty, Value::Empty, Value::Int(1), Value::text("every")]
    );
    let Value::Text(what) = &table.rows[0][5] else { panic!() };
    assert!(what.starts_with("no solution had ≥ c_s = 10 successes"), "{what}");
    assert!(tables.iter().any(|t| t.name == "adapt-eval-fallbacks-reduced"));
    // Each Alg. 8 row counts the unknown values it lists.
    for row in table.rows.iter().filter(|r| r[0] == Value::text("Alg. 8")) {
        let (Value::Int(count), Value::Text(at)) = (&row[3], &row[4]) else { panic!() };
        assert_eq!(at.split(", ").count() as i64, *count, "{row:?}");
    }
}
