//! The `ramp` context in whole trials: any robot, flat floor bit for bit at
//! 0°, features measured along the ground, identical on any thread.

mod common;

use std::path::PathBuf;

use common::{context, cpg, darwin, default_params};
use features::Failure;
use features::ReplayShape;
use sim::{Robot, TrialSettings, run_trial, run_trial_replay};

fn settings(duration: f64) -> TrialSettings {
    TrialSettings { duration, ..TrialSettings::default() }
}

#[test]
fn ramp_zero_is_the_flat_floor_bit_for_bit() {
    let robot = darwin();
    let params = default_params();
    let flat = run_trial(&robot, cpg(), &params, &context(&[]), &settings(4.0));
    let zero = run_trial(&robot, cpg(), &params, &context(&[("ramp", 0.0)]), &settings(4.0));
    assert_eq!(format!("{zero:?}"), format!("{flat:?}"));
}

#[test]
fn the_default_gait_walks_up_4_degrees_and_is_stopped_by_12() {
    // Measured 2026-12-16: 0.132 m/s for 20 s on 4°, a backward fall at
    // 4.04 s on 12° (the open loop meets the incline at about 3 s).
    let robot = darwin();
    let params = default_params();
    let gentle = run_trial(&robot, cpg(), &params, &context(&[("ramp", 4.0)]), &settings(20.0));
    assert!(gentle.success, "{gentle:?}");
    let v = gentle.features["v_mean"].unwrap();
    assert!((0.10..0.16).contains(&v), "v_mean {v}");
    let steep = run_trial(&robot, cpg(), &params, &context(&[("ramp", 12.0)]), &settings(20.0));
    assert_eq!(steep.failure, Some(Failure::Fall), "{steep:?}");
    assert!(steep.fall_time.unwrap() > 3.0, "it reached the incline first: {steep:?}");
}

#[test]
fn ramp_trials_are_identical_on_any_thread() {
    // Several threads ask for the same ramp at once: whichever builds it,
    // every trial sees the same model.
    let robot = darwin();
    let params = default_params();
    let contexts = [context(&[("ramp", 6.0)]), context(&[("ramp", 9.5), ("friction", 0.6)])];
    let run =
        |c: usize| format!("{:?}", run_trial(&robot, cpg(), &params, &contexts[c], &settings(3.0)));
    let threaded = std::thread::scope(|s| {
        [0, 1, 0, 1].map(|c| s.spawn(move || run(c))).map(|h| h.join().unwrap())
    });
    assert_eq!(threaded, [run(0), run(1), run(0), run(1)]);
    assert_ne!(threaded[0], threaded[1]);
}

#[test]
fn a_users_mjcf_gets_the_ramp_too() {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = repo.join("../shared/robots/robotis_op3/scene.xml");
    if !scene.exists() {
        let why = format!("{} is absent (the shared robot models)", scene.display());
        assert!(std::env::var("CI").as_deref() != Ok("true"), "{why}");
        eprintln!("SKIPPED: {why}");
        return;
    }
    let map = repo.join("models/op3.joints.toml");
    let robot = Robot::load(map.to_str().unwrap(), None).expect("OP3 loads");
    let world = |degrees: f64| {
        let ramp = context(&[("ramp", degrees)]);
        let (outcome, replay) =
            run_trial_replay(&robot, cpg(), &default_params(), &ramp, &settings(1.0), 0.5);
        assert_ne!(outcome.failure, Some(Failure::Error), "{outcome:?}");
        let geoms = replay.unwrap().geoms;
        geoms.into_iter().filter(|g| g.body.is_none()).map(|g| g.shape).collect::<Vec<_>>()
    };
    let (flat, ramp) = (world(0.0), world(6.0));
    assert_eq!(ramp.len(), flat.len() + 2, "{ramp:?}");
    assert_eq!(ramp.iter().filter(|&&s| s == ReplayShape::Box).count(), 2, "incline and top");
}

/// The default parameters of `controller` with the 7 ramp parameters of a
/// walk from the open loop's 8° front.
fn ramp_walk(controller: &str) -> Vec<f64> {
    let file = match controller {
        "cpg" => include_str!("../../../params/cpg-darwin-default.toml"),
        _ => include_str!("../../../params/cpg-feedback-darwin-default.toml"),
    };
    let (_, mut values) = control::parse_param_file(file).unwrap();
    let tuned = [
        ("period", 0.37),
        ("o_hip_pitch", -29.6),
        ("o_hip_yaw", 3.33),
        ("sigma_flexion_hip", 0.37),
        ("sigma_flexion_knee", 0.68),
    ];
    values.extend(tuned.map(|(id, value)| (id.to_string(), value)));
    let kind = control::controller(controller).unwrap();
    control::resolve_params(kind.params(), &values).unwrap()
}

#[test]
fn feedback_with_zero_gains_walks_exactly_like_the_open_loop() {
    let robot = darwin();
    let open = control::controller("cpg").unwrap();
    let feedback = control::controller("cpg_feedback").unwrap();
    let mut values = ramp_walk("cpg");
    let with_gains = |values: &[f64]| [values, &[0.0; 4]].concat();
    for ramp in [0.0, 8.0] {
        let ctx = context(&[("ramp", ramp)]);
        let a = run_trial(&robot, open, &values, &ctx, &settings(6.0));
        let b = run_trial(&robot, feedback, &with_gains(&values), &ctx, &settings(6.0));
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "ramp {ramp}");
    }
    values[0] = 1.0; // alpha: another walk, same identity
    let a = run_trial(&robot, open, &values, &context(&[]), &settings(3.0));
    let b = run_trial(&robot, feedback, &with_gains(&values), &context(&[]), &settings(3.0));
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
}

#[test]
fn the_default_feedback_walks_up_12_degrees_where_the_open_loop_falls() {
    // Measured 2026-12-16: open loop falls at 4.75 s (at the incline);
    // feedback walks 20 s at 0.089 m/s.
    let robot = darwin();
    let ctx = context(&[("ramp", 12.0)]);
    let open = run_trial(&robot, cpg(), &ramp_walk("cpg"), &ctx, &settings(20.0));
    assert_eq!(open.failure, Some(Failure::Fall), "{open:?}");
    let feedback = control::controller("cpg_feedback").unwrap();
    let closed = run_trial(&robot, feedback, &ramp_walk("cpg_feedback"), &ctx, &settings(20.0));
    assert!(closed.success, "{closed:?}");
    assert!(closed.features["v_mean"].unwrap() > 0.06, "{closed:?}");
}
