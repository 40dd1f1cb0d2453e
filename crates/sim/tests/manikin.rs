//! The scalable manikin: one robot whose model follows the `height` and
//! `mass` contexts, compiled once per size and shared by threads.

mod common;

use std::sync::Arc;

use common::*;
use sim::{ContextRobot, Robot, SimError, TrialSettings, run_trial};

fn manikin() -> Robot {
    Robot::load("manikin", None).expect("the manikin is built in")
}

fn size(height: f64, mass: f64) -> features::Context {
    context(&[("height", height), ("mass", mass)])
}

fn generated(robot: &ContextRobot) -> Arc<Robot> {
    match robot {
        ContextRobot::Generated(robot) => robot.clone(),
        ContextRobot::Fixed(_) => panic!("the manikin is generated per context"),
    }
}

#[test]
fn mass_and_size_follow_the_context() {
    let robot = manikin();
    // The thesis's smallest and largest sets (Table 5.24).
    let small = robot.for_context(&size(1.60, 51.2)).unwrap();
    let large = robot.for_context(&size(1.90, 108.3)).unwrap();
    assert!((small.mass() - 51.2).abs() < 1e-9 && (large.mass() - 108.3).abs() < 1e-9);
    assert!((small.body().mass - 51.2).abs() < 1e-9, "controllers see the generated body");
    // Fixed proportions: heights and leg lengths scale with the height.
    let ratio = 1.90 / 1.60;
    assert!((large.standing_height() / small.standing_height() - ratio).abs() < 1e-3);
    let thigh = |robot: &Robot| {
        let leg = robot.body().legs.unwrap()[0];
        (0..3).map(|k| (leg.hip[k] - leg.knee[k]).powi(2)).sum::<f64>().sqrt()
    };
    assert!((thigh(&large) / thigh(&small) - ratio).abs() < 1e-9);
    // Winter: hip to knee = (0.530 − 0.285)·H.
    assert!((thigh(&small) - 0.245 * 1.60).abs() < 1e-9, "thigh {}", thigh(&small));
    // Without a size in the context: the default manikin, which is also the
    // one `load` measured.
    let default = robot.for_context(&context(&[("friction", 0.5)])).unwrap();
    assert!(
        (default.mass() - 25.0 * 1.75 * 1.75).abs() < 1e-9
            && (robot.mass() - default.mass()).abs() < 1e-9
    );
}

#[test]
fn each_size_is_compiled_once_and_shared() {
    let robot = manikin();
    let first = generated(&robot.for_context(&size(1.75, 61.25)).unwrap());
    let again = generated(
        &robot.for_context(&context(&[("mass", 61.25), ("height", 1.75), ("slope", 2.0)])).unwrap(),
    );
    assert!(Arc::ptr_eq(&first, &again), "the same size reuses the compiled model");
    let other = generated(&robot.for_context(&size(1.75, 76.5625)).unwrap());
    assert!(!Arc::ptr_eq(&first, &other));
}

#[test]
fn stands_with_its_weight_on_the_feet_at_every_size() {
    let robot = manikin();
    for (height, mass) in [(1.60, 51.2), (1.90, 108.3)] {
        let (hold, seen) = hold();
        let outcome = run_trial(
            &robot,
            &hold,
            &[],
            &size(height, mass),
            &TrialSettings { duration: 3.0, ..TrialSettings::default() },
        );
        assert!(outcome.success, "{height} m, {mass} kg: {outcome:?}");
        let moved = outcome.features["v_mean"].unwrap() * 3.0;
        assert!(moved.abs() < 0.01, "{height} m: the torso moved {moved} m");
        let load: f64 = seen.lock().unwrap().foot_force.iter().sum();
        assert!((load - mass * 9.81).abs() < 0.01 * mass * 9.81, "{height} m: feet carry {load} N");
    }
}

#[test]
fn results_do_not_depend_on_which_thread_compiled_a_size() {
    let sizes = [(1.60, 64.0), (1.90, 72.2)];
    let settings = TrialSettings { duration: 1.0, ..TrialSettings::default() };
    let trial = |robot: &Robot, (height, mass): (f64, f64)| {
        let (hold, _) = hold();
        run_trial(robot, &hold, &[], &size(height, mass), &settings)
    };
    let sequential: Vec<_> = {
        let robot = manikin();
        sizes.iter().map(|&s| trial(&robot, s)).collect()
    };
    // A fresh robot; two threads ask for the sizes in opposite orders.
    let robot = manikin();
    let (forward, backward) = std::thread::scope(|scope| {
        let a = scope.spawn(|| sizes.iter().map(|&s| trial(&robot, s)).collect::<Vec<_>>());
        let b = scope.spawn(|| sizes.iter().rev().map(|&s| trial(&robot, s)).collect::<Vec<_>>());
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(forward, sequential);
    assert_eq!(backward.into_iter().rev().collect::<Vec<_>>(), sequential);
}

#[test]
fn height_and_mass_are_refused_on_robots_with_a_fixed_model() {
    let robot = darwin();
    let error = robot.check_context(&context(&[("height", 1.7)])).unwrap_err();
    assert!(matches!(error, SimError::ContextNotForRobot { .. }), "{error}");
    assert_eq!(
        error.to_string(),
        "context `height` applies only to robot `manikin`; robot `darwin` has a fixed model"
    );
    let outcome = run_trial(
        &robot,
        cpg(),
        &default_params(),
        &context(&[("mass", 70.0)]),
        &TrialSettings::default(),
    );
    assert_eq!(outcome.failure, Some(features::Failure::Error));
    assert!(
        outcome
            .reason
            .as_deref()
            .unwrap()
            .contains("context `mass` applies only to robot `manikin`"),
        "{outcome:?}"
    );
    // Ranges are checked as for every context.
    let range = manikin().check_context(&context(&[("height", 4.0)])).unwrap_err().to_string();
    assert_eq!(range, "context height = 4 is outside its range 0.5..=2.5 m");
}

#[test]
fn the_manikin_takes_no_joint_map_file() {
    let error = Robot::load("manikin", Some(std::path::Path::new("models/darwin.joints.toml")))
        .err()
        .unwrap();
    assert!(error.to_string().contains("robot `manikin` generates its own joint map"), "{error}");
}
