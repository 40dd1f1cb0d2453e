//! The whole-body controller and the zmp stabilizer in MuJoCo on icub.

mod common;

use common::context;
use control::ControllerKind;
use features::TrialOutcome;
use sim::{Push, Robot, TrialSettings, run_trial, run_trial_pushed};

fn icub() -> Robot {
    Robot::load("icub", None).expect("built-in robot loads")
}

fn kind(name: &str) -> &'static dyn ControllerKind {
    control::controller(name).unwrap_or_else(|| panic!("{name} is registered"))
}

/// A parameter file's values for `name`, with overrides.
fn params(name: &str, text: &str, overrides: &[(&str, f64)]) -> Vec<f64> {
    let (controller, mut values) = control::parse_param_file(text).unwrap();
    assert_eq!(controller, name);
    for &(id, value) in overrides {
        values.insert(id.to_string(), value);
    }
    control::resolve_params(kind(name).params(), &values).unwrap()
}

fn wbc_default() -> Vec<f64> {
    params("wbc", include_str!("../../../params/wbc-icub-default.toml"), &[])
}

fn settings(duration: f64) -> TrialSettings {
    TrialSettings { duration, ..TrialSettings::default() }
}

fn bits(outcome: &TrialOutcome) -> Vec<(String, Option<u64>)> {
    outcome.features.iter().map(|(name, value)| (name.clone(), value.map(f64::to_bits))).collect()
}

#[test]
fn the_default_wbc_walks_icub_for_20_s_at_the_literature_speed() {
    let outcome = run_trial(&icub(), kind("wbc"), &wbc_default(), &context(&[]), &settings(20.0));
    assert!(outcome.success, "{outcome:?}");
    let v = outcome.features["v_mean"].unwrap();
    assert!(v >= 0.15, "v_mean {v} m/s");
    let error = outcome.features["traj_error_mean"].unwrap();
    assert!(error < 0.05, "the torso follows the planned CoM path: {error} m");
}

#[test]
fn the_default_wbc_walks_a_floor_of_friction_0_25() {
    let floor = context(&[("friction", 0.25)]);
    let outcome = run_trial(&icub(), kind("wbc"), &wbc_default(), &floor, &settings(20.0));
    assert!(outcome.success, "{outcome:?}");
}

#[test]
fn the_torques_stay_within_the_torque_limit() {
    // Standing in icub's crouch takes about 10 N·m at the knees and hips:
    // capped at 5 N·m the QP cannot hold the robot up; at 30 N·m it walks.
    let run = |limit: f64| {
        let values = params(
            "wbc",
            include_str!("../../../params/wbc-icub-default.toml"),
            &[("torque_limit", limit)],
        );
        run_trial(&icub(), kind("wbc"), &values, &context(&[]), &settings(3.0))
    };
    let weak = run(5.0);
    assert!(!weak.success, "{weak:?}");
    let strong = run(30.0);
    assert!(strong.success, "{strong:?}");
}

#[test]
fn a_wbc_trial_run_twice_is_identical() {
    let run = || run_trial(&icub(), kind("wbc"), &wbc_default(), &context(&[]), &settings(4.0));
    let (first, second) = (run(), run());
    assert!(first.success, "{first:?}");
    assert_eq!(bits(&first), bits(&second));
}

#[test]
fn zmp_fb_with_zero_gains_is_the_open_loop_zmp_bit_for_bit() {
    // zmp_fb measures the dynamics every step (extra MuJoCo forward
    // passes) and runs its stabilizer; with every gain 0 neither may change
    // the walk.
    let robot = icub();
    let text = include_str!("../../../params/zmp-icub-default.toml");
    let (_, mut values) = control::parse_param_file(text).unwrap();
    let open = control::resolve_params(kind("zmp").params(), &values).unwrap();
    for gain in ["dcm_feedback", "ankle_gain", "hip_gain"] {
        values.insert(gain.to_string(), 0.0);
    }
    let zeroed = control::resolve_params(kind("zmp_fb").params(), &values).unwrap();
    let flat = context(&[]);
    let a = run_trial(&robot, kind("zmp"), &open, &flat, &settings(8.0));
    let b = run_trial(&robot, kind("zmp_fb"), &zeroed, &flat, &settings(8.0));
    assert!(a.success, "{a:?}");
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn the_stabilizer_keeps_icub_walking_under_a_push_the_open_loop_falls_to() {
    // 0.3 × body weight for 0.1 s to the left at mid-walk (the bench
    // `push` sweeps the size).
    let robot = icub();
    let push = Push::lateral(&robot, 0.3, 10.0, 0.1);
    let flat = context(&[]);
    let open = params("zmp", include_str!("../../../params/zmp-icub-default.toml"), &[]);
    let outcome = run_trial_pushed(&robot, kind("zmp"), &open, &flat, &settings(20.0), &push);
    assert!(!outcome.success, "open loop: {outcome:?}");
    let fb = params("zmp_fb", include_str!("../../../params/zmp_fb-icub-default.toml"), &[]);
    let outcome = run_trial_pushed(&robot, kind("zmp_fb"), &fb, &flat, &settings(20.0), &push);
    assert!(outcome.success, "with feedback: {outcome:?}");
}
