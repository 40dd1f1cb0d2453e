//! `trial.stop = "steady"` (thesis 8.5.4) on the built-in robot: a walk
//! ends once its gait repeats and its objectives have settled, with the
//! features of the full-length walk; falls and the full stop are untouched.

mod common;

use common::*;
use features::{Failure, FeatureSet};
use sim::{Steady, Stop, TrialSettings, run_trial};

/// configs/quick.toml's objectives.
const OBJECTIVES: [&str; 3] = ["v_mean", "tau_mean", "cop_distance"];

fn full(duration: f64) -> TrialSettings {
    TrialSettings { duration, ..TrialSettings::default() }
}

fn watching(duration: f64, tolerance: f64, watch: &[&str]) -> TrialSettings {
    let watch = FeatureSet::of(watch.iter().copied()).unwrap();
    let stop = Stop::Steady(Steady { tolerance, periods: Steady::PERIODS, watch });
    TrialSettings { stop, ..full(duration) }
}

fn steady(duration: f64, tolerance: f64) -> TrialSettings {
    watching(duration, tolerance, &OBJECTIVES)
}

#[test]
fn a_steady_walk_ends_early_with_the_full_walks_features() {
    let (robot, params, flat) = (darwin(), default_params(), context(&[]));
    let whole = run_trial(&robot, cpg(), &params, &flat, &full(20.0));
    let early = run_trial(&robot, cpg(), &params, &flat, &steady(20.0, Steady::TOLERANCE));
    assert!(whole.success && early.success, "{early:?}");
    // The stored duration is the time walked.
    assert!(early.duration < 12.0, "walked {} s of 20", early.duration);
    assert_eq!(early.fall_time, None);
    for name in OBJECTIVES {
        let (a, b) = (early.features[name].unwrap(), whole.features[name].unwrap());
        assert!(
            (a - b).abs() <= 0.05 * b.abs(),
            "{name}: {a} after {} s, {b} after 20 s",
            early.duration
        );
    }
}

#[test]
fn a_walk_whose_watched_mean_drifts_runs_its_full_duration_bit_for_bit() {
    // The default gait's torso drifts off its intended path: traj_mse (a
    // mean of squared distances) keeps growing, 4 % over its last 2 s.
    let (robot, params, flat) = (darwin(), default_params(), context(&[]));
    let whole = run_trial(&robot, cpg(), &params, &flat, &full(20.0));
    let drifting = watching(20.0, Steady::TOLERANCE, &["v_mean", "traj_mse"]);
    let watched = run_trial(&robot, cpg(), &params, &flat, &drifting);
    assert_eq!(format!("{watched:?}"), format!("{whole:?}"), "watching changes nothing");
}

#[test]
fn a_falling_trial_still_falls() {
    let mut params = default_params();
    set(&mut params, "o_hip_roll", -60.0);
    set(&mut params, "a_flexion_hip", 80.0);
    let flat = context(&[]);
    let fall = run_trial(&darwin(), cpg(), &params, &flat, &full(20.0));
    let steady = run_trial(&darwin(), cpg(), &params, &flat, &steady(20.0, Steady::TOLERANCE));
    assert_eq!(steady.failure, Some(Failure::Fall), "{steady:?}");
    assert_eq!(format!("{steady:?}"), format!("{fall:?}"), "the same fall, the same penalty");
}

#[test]
fn on_a_ramp_a_steady_walk_ends_past_the_foot_of_the_incline() {
    // Run-up: 1.5 torso heights (0.49 m on darwin) from the torso to the
    // foot of the incline.
    let run_up = 1.5 * darwin().body().torso_height;
    let outcome = run_trial(
        &darwin(),
        cpg(),
        &default_params(),
        &context(&[("ramp", 2.0)]),
        &steady(20.0, Steady::TOLERANCE),
    );
    assert!(outcome.success, "{outcome:?}");
    assert!(outcome.duration < 20.0, "steady on the incline before 20 s");
    let walked = outcome.features["v_mean"].unwrap() * outcome.duration;
    assert!(walked > run_up, "ended after {walked} m, before the incline at {run_up} m");
}

#[test]
fn full_settings_serialise_as_before_and_old_ones_read_as_full() {
    let settings = TrialSettings::default();
    let json = serde_json::to_value(settings).unwrap();
    assert_eq!(
        json,
        serde_json::json!({"duration": 20.0, "control_period": 0.008, "penalty": "time_scaled"})
    );
    let back: TrialSettings = serde_json::from_value(json).unwrap();
    assert_eq!(back.stop, Stop::Full);
    let steady = steady(20.0, 0.02);
    let json = serde_json::to_value(steady).unwrap();
    let stop =
        serde_json::json!({"steady": {"tolerance": 0.02, "periods": 3, "watch": OBJECTIVES}});
    assert_eq!(json["stop"], stop);
    assert_eq!(serde_json::from_value::<TrialSettings>(json).unwrap(), steady);
}
