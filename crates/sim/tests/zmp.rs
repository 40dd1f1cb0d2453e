//! The `zmp` controller in MuJoCo: the default walk of the built-in icub,
//! and the same code on other bipeds through their joint maps.

mod common;

use std::path::Path;

use common::*;
use control::ControllerKind;
use features::Failure;
use sim::{Robot, TrialSettings, run_trial};

fn zmp() -> &'static dyn ControllerKind {
    control::controller("zmp").expect("zmp is registered")
}

fn icub() -> Robot {
    Robot::load("icub", None).expect("built-in robot loads")
}

/// Parameters of a file, with overrides.
fn zmp_params(text: &str, overrides: &[(&str, f64)]) -> Vec<f64> {
    let (controller, mut values) = control::parse_param_file(text).unwrap();
    assert_eq!(controller, "zmp");
    for &(id, value) in overrides {
        values.insert(id.to_string(), value);
    }
    control::resolve_params(zmp().params(), &values).unwrap()
}

fn icub_default() -> Vec<f64> {
    zmp_params(include_str!("../../../params/zmp-icub-default.toml"), &[])
}

fn settings(duration: f64) -> TrialSettings {
    TrialSettings { duration, ..TrialSettings::default() }
}

#[test]
fn the_default_walk_on_icub_reaches_the_literature_speed_for_20_s() {
    let outcome =
        run_trial(&icub(), zmp(), &icub_default(), &context(&[("friction", 1.0)]), &settings(20.0));
    assert!(outcome.success, "{outcome:?}");
    let v = outcome.features["v_mean"].unwrap();
    assert!(v >= 0.15, "v_mean {v} m/s");
    // The torso follows the plan (eq. 5.4 against the controller's own path).
    let error = outcome.features["traj_error_mean"].unwrap();
    assert!(error < 0.05, "traj_error_mean {error} m");
    assert!(
        outcome.features.values().all(Option::is_some),
        "every feature is defined on a walk: {outcome:?}"
    );
}

#[test]
fn a_controller_friction_below_what_the_gait_needs_makes_it_fall() {
    // The default gait's lateral sway needs about 0.6 m/s² (0.06 g): capped
    // at 0.05 g the CoM cannot follow the feet and the robot falls.
    let params = zmp_params(
        include_str!("../../../params/zmp-icub-default.toml"),
        &[("controller_friction", 0.05)],
    );
    let outcome = run_trial(&icub(), zmp(), &params, &context(&[]), &settings(20.0));
    assert_eq!(outcome.failure, Some(Failure::Fall), "{outcome:?}");
}

#[test]
fn icub_stands_still_in_its_keyframe() {
    let robot = icub();
    let (hold, seen) = hold();
    let outcome = run_trial(&robot, &hold, &[], &context(&[]), &settings(10.0));
    assert!(outcome.success, "{outcome:?}");
    let moved = outcome.features["v_mean"].unwrap() * 10.0;
    assert!(moved.abs() < 0.005, "the torso moved {moved} m");
    let weight = robot.mass() * 9.81;
    let load: f64 = seen.lock().unwrap().foot_force.iter().sum();
    assert!((load - weight).abs() < 0.01 * weight, "feet carry {load} N of {weight} N");
}

#[test]
fn the_same_controller_walks_darwin_with_small_steps() {
    let params = zmp_params(
        include_str!("../../../params/zmp-icub-default.toml"),
        &[
            ("step_length", 0.07),
            ("step_width", 0.04),
            ("step_height", 0.015),
            ("step_duration", 0.5),
        ],
    );
    let outcome = run_trial(&darwin(), zmp(), &params, &context(&[]), &settings(20.0));
    assert!(outcome.success, "{outcome:?}");
    assert!(outcome.features["v_mean"].unwrap() > 0.1, "{outcome:?}");
}

#[test]
fn the_zmp_controller_runs_on_op3_through_its_joint_map() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    if shared_robot("robotis_op3/scene.xml").is_none() {
        return;
    }
    let robot = Robot::load(repo.join("models/op3.joints.toml").to_str().unwrap(), None)
        .expect("OP3 loads");
    let legs = robot.body().legs.expect("OP3's joint map has every leg role");
    assert!((legs[0].hip[1] - legs[1].hip[1] - 0.108).abs() < 1e-3, "OP3 hips: {legs:?}");
    // Small, slow steps for a 0.3-m robot whose servos lag (kp 21 N·m/rad,
    // joint damping 1.08 N·m·s/rad in the Menagerie model).
    let params = zmp_params(
        include_str!("../../../params/zmp-icub-default.toml"),
        &[
            ("step_length", 0.07),
            ("step_width", 0.08),
            ("step_height", 0.015),
            ("step_duration", 1.5),
        ],
    );
    let outcome = run_trial(&robot, zmp(), &params, &context(&[]), &settings(8.0));
    assert_ne!(outcome.failure, Some(Failure::Error), "{outcome:?}");
    assert!(outcome.success, "OP3 walks these 8 s: {outcome:?}");
    assert!(outcome.features["v_mean"].unwrap() > 0.0, "{outcome:?}");
    assert!(outcome.features["traj_error_mean"].unwrap() < 0.05, "{outcome:?}");
}
