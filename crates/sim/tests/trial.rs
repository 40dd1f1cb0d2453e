//! The MuJoCo trial on the built-in robot: standing, contexts, walking,
//! falling, failures, determinism.

mod common;

use common::*;
use features::{Failure, PenaltyMode};
use sim::{TrialSettings, run_trial};

fn settings(duration: f64) -> TrialSettings {
    TrialSettings { duration, ..TrialSettings::default() }
}

#[test]
fn stands_still_for_20_s_in_its_initial_crouch() {
    let robot = darwin();
    let (hold, seen) = hold();
    let outcome = run_trial(&robot, &hold, &[], &context(&[]), &settings(20.0));
    assert!(outcome.success, "{outcome:?}");
    let moved = outcome.features["v_mean"].unwrap() * 20.0;
    assert!(moved.abs() < 0.005, "the torso moved {moved} m");
    let weight = robot.mass() * 9.81;
    let load: f64 = seen.lock().unwrap().foot_force.iter().sum();
    assert!((load - weight).abs() < 0.01 * weight, "feet carry {load} N of {weight} N");
    assert_eq!(outcome.features["duty_factor_diff"], Some(0.0), "both feet stay down");
}

/// Ankle lean that keeps the crouch upright on a 10° slope, degrees.
const LEAN: f64 = 5.0;

#[test]
fn slope_slides_at_low_friction_and_holds_at_high() {
    let robot = darwin();
    let (mut hold, _) = hold();
    hold.lean = LEAN.to_radians();
    let slide = |friction| {
        let outcome = run_trial(
            &robot,
            &hold,
            &[],
            &context(&[("slope", 10.0), ("friction", friction)]),
            &settings(3.0),
        );
        // Displacement along the slope (+x is uphill).
        outcome.features["v_mean"].unwrap() * outcome.fall_time.unwrap_or(3.0)
    };
    let (slippery, grippy) = (slide(0.05), slide(1.0));
    assert!(slippery < -0.5, "at friction 0.05 the robot slid only {slippery} m");
    // No slide downhill; the torso settles forward as the crouch leans over
    // its feet (0.014 m, measured 2026-12-16).
    assert!((0.0..0.02).contains(&grippy), "at friction 1.0 the robot moved {grippy} m");
}

#[test]
fn standing_on_a_slope_well_below_the_friction_limit_barely_creeps() {
    // 6° at friction 1: a tenth of the friction limit, where Coulomb friction
    // (the thesis's Webots) holds the feet still. MuJoCo's soft friction
    // creeps; darwin.xml's impratio keeps it to millimetres.
    let robot = darwin();
    let (hold, _) = hold();
    let torso_travel = |duration: f64| {
        let slope = context(&[("slope", 6.0)]);
        let outcome = run_trial(&robot, &hold, &[], &slope, &settings(duration));
        assert!(outcome.success, "{outcome:?}");
        outcome.features["v_mean"].unwrap() * duration
    };
    let creep = torso_travel(20.0) - torso_travel(2.0);
    assert!(creep.abs() < 0.005, "crept {creep} m in 18 s");
}

#[test]
fn mass_scale_changes_the_weight_on_the_feet() {
    let robot = darwin();
    let weight = robot.mass() * 9.81;
    for scale in [0.5, 1.5] {
        let (hold, seen) = hold();
        let outcome =
            run_trial(&robot, &hold, &[], &context(&[("mass_scale", scale)]), &settings(2.0));
        assert!(outcome.success, "{outcome:?}");
        let load: f64 = seen.lock().unwrap().foot_force.iter().sum();
        assert!((load - scale * weight).abs() < 0.02 * scale * weight, "scale {scale}: {load} N");
    }
}

#[test]
fn default_parameters_walk_forward_for_20_s() {
    let outcome = run_trial(&darwin(), cpg(), &default_params(), &context(&[]), &settings(20.0));
    assert!(outcome.success, "{outcome:?}");
    let v = outcome.features["v_mean"].unwrap();
    assert!(v >= 0.05, "v_mean {v} m/s");
    assert!(outcome.features.values().all(Option::is_some), "every feature is defined on a walk");
}

#[test]
fn extreme_parameters_fall_and_are_reported_as_falls() {
    let mut params = default_params();
    set(&mut params, "o_hip_roll", -60.0);
    set(&mut params, "a_flexion_hip", 80.0);
    let outcome = run_trial(&darwin(), cpg(), &params, &context(&[]), &settings(20.0));
    assert_eq!(outcome.failure, Some(Failure::Fall), "{outcome:?}");
    let t = outcome.fall_time.unwrap();
    assert!(t > 0.0 && t < 20.0);
    // Time-scaled penalty (eq. 5.9), measured values kept beside it.
    let penalized = outcome.penalized["v_mean"].unwrap();
    assert!((penalized + (1.0 - t / 20.0)).abs() < 1e-12);
    assert!(outcome.features["v_mean"].is_some());
    let fixed = run_trial(
        &darwin(),
        cpg(),
        &params,
        &context(&[]),
        &TrialSettings { penalty: PenaltyMode::Fixed, ..settings(20.0) },
    );
    assert_eq!(fixed.penalized["tau_total"], Some(99999.0));
}

#[test]
fn identical_inputs_give_bit_identical_outcomes_on_any_thread() {
    let robot = darwin();
    let params = default_params();
    let ctx = context(&[("slope", 2.0), ("friction", 0.7)]);
    let run = || run_trial(&robot, cpg(), &params, &ctx, &settings(3.0));
    let first = run();
    let threaded = std::thread::scope(|s| [s.spawn(run), s.spawn(run)].map(|h| h.join().unwrap()));
    for other in threaded.iter().chain([&run()]) {
        assert_eq!(format!("{other:?}"), format!("{first:?}"));
    }
}

#[test]
fn a_panicking_controller_is_a_failed_trial_not_a_crash() {
    let (mut hold, _) = hold();
    hold.misbehave = Some(|| panic!("controller bug"));
    let outcome = run_trial(&darwin(), &hold, &[], &context(&[]), &settings(3.0));
    assert_eq!(outcome.failure, Some(Failure::Error));
    assert_eq!(outcome.reason.as_deref(), Some("panic: controller bug"));
    assert!(outcome.features.values().all(Option::is_none));
}

#[test]
fn a_mujoco_error_is_a_failed_trial_with_mujocos_message() {
    let (mut hold, _) = hold();
    // SAFETY: mju_error with a plain message (no format directives).
    hold.misbehave = Some(|| unsafe { mujoco_rs::mujoco_c::mju_error(c"solver gave up".as_ptr()) });
    let outcome = run_trial(&darwin(), &hold, &[], &context(&[]), &settings(3.0));
    assert_eq!(outcome.failure, Some(Failure::Error));
    assert_eq!(outcome.reason.as_deref(), Some("MuJoCo error: solver gave up"));
    // The process and MuJoCo are fine afterwards.
    assert!(run_trial(&darwin(), cpg(), &default_params(), &context(&[]), &settings(1.0)).success);
}

#[test]
fn invalid_set_up_is_a_failed_trial_with_the_reason() {
    let outcome = run_trial(
        &darwin(),
        cpg(),
        &default_params(),
        &context(&[("gravity", 1.0)]),
        &settings(1.0),
    );
    assert_eq!(outcome.failure, Some(Failure::Error));
    assert!(outcome.reason.unwrap().contains("unknown context `gravity`"));
    let bad_period = TrialSettings { control_period: 0.003, ..settings(1.0) };
    let outcome = run_trial(&darwin(), cpg(), &default_params(), &context(&[]), &bad_period);
    assert!(outcome.reason.unwrap().contains("whole multiple of the physics timestep 0.002 s"));
}

#[test]
fn a_recording_in_memory_is_the_csv_file_byte_for_byte() {
    let (robot, params) = (darwin(), default_params());
    let settings = settings(0.5);
    let path = std::env::temp_dir().join(format!("sim-record-{}.csv", std::process::id()));
    let mut file = sim::Recorder::create(&path).unwrap();
    let on_file =
        sim::run_trial_recorded(&robot, cpg(), &params, &context(&[]), &settings, Some(&mut file));
    file.finish().unwrap();
    let mut memory = sim::Recorder::in_memory();
    let in_memory = sim::run_trial_recorded(
        &robot,
        cpg(),
        &params,
        &context(&[]),
        &settings,
        Some(&mut memory),
    );
    let text = memory.into_csv().expect("an in-memory recording");
    assert_eq!(in_memory, on_file);
    assert_eq!(text, std::fs::read_to_string(&path).unwrap());
    // A header and one row per control period (0.5 s / 8 ms), at least.
    assert!(text.lines().count() > 60, "{} lines", text.lines().count());
    std::fs::remove_file(&path).unwrap();
}
