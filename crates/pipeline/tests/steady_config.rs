//! `trial.stop` in experiment configs: absent, the settings and the stored
//! experiment are what they were before it existed; `"steady"` watches the
//! objectives and is stored; its settings are checked.

mod common;

use common::*;
use features::FeatureSet;
use sim::{Steady, Stop, TrialSettings};
use testkit::scratch;

fn with_trial(lines: &str) -> String {
    CONFIG.replace("[trial]\n", &format!("[trial]\n{lines}\n"))
}

fn problems(dir: &std::path::Path, config: &str) -> Vec<String> {
    let path = write_config(dir, config);
    let error = pipeline::config::load(&path, &vocabulary()).err().expect("rejected");
    error.problems.iter().map(|p| format!("{}: {}", p.field, p.message)).collect()
}

#[test]
fn without_stop_trials_run_full_length_and_the_stored_experiment_is_unchanged() {
    let dir = scratch!("steady-absent");
    let absent = experiment(&dir, CONFIG);
    assert_eq!(absent.trial.stop, Stop::Full);
    let trial = &absent.canonical()["trial"];
    assert_eq!(
        trial,
        &serde_json::json!({"duration": 2.0, "control_period": 0.008, "penalty": "time_scaled"})
    );
    let full = experiment(&dir, &with_trial("stop = \"full\""));
    assert_eq!(full.canonical(), absent.canonical(), "`full` is the default, stored the same");
}

#[test]
fn a_steady_stop_watches_the_objectives_and_is_stored() {
    let dir = scratch!("steady-given");
    let defaults = experiment(&dir, &with_trial("stop = \"steady\""));
    let watch = FeatureSet::of(["v_mean", "tau_mean", "cop_distance"]).unwrap();
    let expected = Steady { tolerance: Steady::TOLERANCE, periods: Steady::PERIODS, watch };
    assert_eq!(defaults.trial.stop, Stop::Steady(expected));
    let set = experiment(
        &dir,
        &with_trial("stop = \"steady\"\nsteady_tolerance = 0.02\nsteady_periods = 5"),
    );
    let Stop::Steady(steady) = set.trial.stop else { panic!("{:?}", set.trial.stop) };
    assert_eq!((steady.tolerance, steady.periods), (0.02, 5));
    // The stored experiment names it, and later stages read it back.
    let stored = &set.canonical()["trial"];
    assert_eq!(stored["stop"]["steady"]["periods"], 5);
    let back: TrialSettings = serde_json::from_value(stored.clone()).unwrap();
    assert_eq!(back, set.trial);
    assert_ne!(set.canonical(), defaults.canonical());
}

#[test]
fn steady_settings_are_checked() {
    let dir = scratch!("steady-errors");
    let found = problems(&dir, &with_trial("steady_tolerance = 0.02\nsteady_periods = 2"));
    assert!(found.contains(&"trial.steady_tolerance: only with trial.stop = \"steady\"".into()));
    assert!(found.contains(&"trial.steady_periods: only with trial.stop = \"steady\"".into()));
    let found = problems(
        &dir,
        &with_trial("stop = \"steady\"\nsteady_tolerance = 1.5\nsteady_periods = 0"),
    );
    assert_eq!(
        found,
        [
            "trial.steady_tolerance: 1.5 must be a relative change between 0 and 1 (e.g. 0.01 for 1 %)",
            "trial.steady_periods: must be at least 1",
        ]
    );
    let shape =
        pipeline::config::load(&write_config(&dir, &with_trial("stop = \"soon\"")), &vocabulary())
            .err()
            .expect("rejected")
            .to_string();
    assert!(shape.contains("full") && shape.contains("steady"), "{shape}");
}
