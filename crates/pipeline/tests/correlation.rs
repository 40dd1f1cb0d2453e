//! Correlation analysis on synthetic datasets with known answers, and the
//! next experiment config from a toy exploration.

mod common;

use analysis::correlation::{Dataset, Rule, Trial, Weights};
use common::*;
use pipeline::correlation::{self, ChoiceSettings, Explored};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use store::Store;
use testkit::scratch;

/// Five parameters sampled uniformly: `speed` drives v_mean linearly,
/// `copy` is an exact copy of it, `torque` drives tau_mean, `noise` drives
/// nothing, `lean` makes the walk fall outside [−10, 10] (its outer
/// values only ever fail).
fn synthetic() -> Explored {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let trials = (0..400)
        .map(|_| {
            let speed: f64 = rng.gen_range(0.2..1.5);
            let torque: f64 = rng.gen_range(0.0..10.0);
            let noise: f64 = rng.gen_range(5.0..15.0);
            let lean: f64 = rng.gen_range(-30.0..30.0);
            let v_mean = 0.1 * speed + rng.gen_range(-0.002..0.002);
            let tau_mean = 2.0 + torque + rng.gen_range(-0.05..0.05);
            Trial {
                success: lean.abs() < 10.0,
                params: vec![speed, speed, torque, noise, lean],
                objectives: vec![Some(v_mean), Some(tau_mean)],
            }
        })
        .collect();
    Explored {
        data: Dataset {
            params: ["speed", "copy", "torque", "noise", "lean"].map(String::from).to_vec(),
            objectives: vec!["v_mean".into(), "tau_mean".into()],
            trials,
        },
        param_index: vec![0, 1, 2, 3, 4],
        ranges: vec![(0.2, 1.5), (0.2, 1.5), (0.0, 10.0), (5.0, 15.0), (-30.0, 30.0)],
        trial_ids: (0..400).collect(),
        scope: "synthetic".into(),
        context_id: None,
    }
}

fn kept(explored: &Explored, settings: &ChoiceSettings) -> Vec<String> {
    let analysis = correlation::analyse(explored, settings);
    analysis.kept().into_iter().map(|p| explored.data.params[p].clone()).collect()
}

#[test]
fn speed_and_torque_drivers_are_kept_once_and_noise_is_dropped() {
    let explored = synthetic();
    let analysis = correlation::analyse(&explored, &ChoiceSettings::default());
    let table = &analysis.correlations;
    assert!(table.stats[0].r_objectives[0].unwrap() > 0.99, "speed drives v_mean linearly");
    assert!(table.stats[3].mean_abs_r_objectives.unwrap() < 0.1, "noise drives nothing");
    assert!(
        table.stats[4].r_success.unwrap().abs() < 0.2,
        "falling at both ends: |lean| matters, not lean"
    );
    assert!((table.r_params[0][1].unwrap() - 1.0).abs() < 1e-12, "copy is a copy");

    let names = kept(&explored, &ChoiceSettings::default());
    assert_eq!(names, ["speed", "torque"], "{:#?}", analysis.choices);
    let copy = analysis.choices.iter().find(|c| c.param == 1).unwrap();
    assert!(!copy.kept && copy.reason.contains("repeats speed"), "{}", copy.reason);
    let noise = analysis.choices.iter().find(|c| c.param == 3).unwrap();
    assert!(!noise.kept && noise.score < 0.0, "{noise:?}");
    // The terms add up to the score.
    for choice in &analysis.choices {
        assert!((choice.terms.iter().sum::<f64>() - choice.score).abs() < 1e-12);
    }

    // Top K takes the next best non-redundant parameter instead of the copy.
    let top3 = kept(&explored, &ChoiceSettings { rule: Rule::Top(3), ..ChoiceSettings::default() });
    assert_eq!(top3.len(), 3);
    assert!(top3.contains(&"speed".to_owned()) && !top3.contains(&"copy".to_owned()), "{top3:?}");
    // Without the redundancy limit, the copy is kept too.
    let twins = kept(
        &explored,
        &ChoiceSettings { rule: Rule::Top(3), redundancy: 1.1, ..ChoiceSettings::default() },
    );
    assert_eq!(twins, ["speed", "copy", "torque"]);
    // Weights matter: with only success rewarded, nothing beats the average by much,
    // and lean (its outer bins always fail) prunes to about [−10, 10].
    let settings = ChoiceSettings {
        weights: Weights { cv: 0.0, objectives: 0.0, success: 0.0, others: 0.0 },
        rule: Rule::Top(5),
        redundancy: 1.1,
        bins: 6,
    };
    let analysis = correlation::analyse(&explored, &settings);
    let lean = analysis.pruned[4].unwrap();
    assert_eq!((lean.min, lean.max, lean.dropped_low, lean.dropped_high), (-10.0, 10.0, 2, 2));
    let speed = analysis.pruned[0].unwrap();
    assert_eq!((speed.min, speed.max), (0.2, 1.5), "speed never fails on its own");
}

#[test]
fn the_next_config_tunes_the_kept_parameters_over_pruned_ranges_and_explores() {
    let dir = scratch!("correlate-next");
    let experiment = experiment(&dir, CONFIG);
    let store_path = dir.join("stage1.sqlite");
    run_silent(&experiment, &store_path, 2);
    let mut store = Store::open_existing(&store_path).unwrap();
    let explored = correlation::explored(&store, None).unwrap();
    assert_eq!(explored.data.params, ["gain", "lean", "stiffness"]);
    assert_eq!(explored.data.trials.len(), 3 * 6 * 8);
    let one = correlation::explored(&store, Some(&[("slope".to_owned(), 4.0)].into())).unwrap();
    assert_eq!((one.data.trials.len(), one.suffix().as_str()), (6 * 8, "-slope_4"));
    let missing =
        correlation::explored(&store, Some(&[("slope".to_owned(), 3.0)].into())).unwrap_err();
    assert!(
        missing.is_usage() && missing.to_string().contains("allowed: slope=0, slope=4, slope=8"),
        "{missing}"
    );

    let settings = ChoiceSettings { rule: Rule::Top(2), ..ChoiceSettings::default() };
    let analysis = correlation::analyse(&explored, &settings);
    analysis.save(&mut store, &explored).unwrap();
    let rows: i64 = store::inspect::open(store.path())
        .query_row("SELECT count(*) FROM correlation_objectives", [], |r| r.get(0))
        .unwrap();
    assert_eq!(rows, 3 * 3, "three parameters × three objectives");

    let out = dir.join("next").join("stage2.toml");
    let error = correlation::next_config::write(&store, &explored, &analysis, &out, &vocabulary())
        .unwrap_err();
    assert!(error.is_usage() && error.to_string().contains("does not exist"), "{error}");
    std::fs::create_dir_all(out.parent().unwrap()).unwrap();
    let written =
        correlation::next_config::write(&store, &explored, &analysis, &out, &vocabulary()).unwrap();
    let next = pipeline::config::load(&out, &vocabulary()).unwrap();
    let kept: Vec<&str> =
        analysis.kept().iter().map(|&p| explored.data.params[p].as_str()).collect();
    assert_eq!(next.space.tuned.iter().map(|t| t.id).collect::<Vec<_>>(), kept);
    for tuned in &next.space.tuned {
        let p = explored.data.params.iter().position(|n| n == tuned.id).unwrap();
        let pruned = analysis.pruned[p].unwrap();
        assert_eq!((tuned.min, tuned.max), (pruned.min, pruned.max));
    }
    // The dropped parameter is fixed at its value in the best trial.
    let (dropped, value) = &written.fixed[0];
    let index = pipeline::config::Vocabulary::controller(&vocabulary(), "toy")
        .unwrap()
        .params()
        .iter()
        .position(|s| s.id == dropped)
        .unwrap();
    assert_eq!(next.space.base[index], Some(*value));
    assert_eq!(next.contexts, experiment.contexts);
    // ...and it explores.
    run_silent(&next, &dir.join("stage2.sqlite"), 2);
}
