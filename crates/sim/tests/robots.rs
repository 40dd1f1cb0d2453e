//! Loading robots: built-in, MJCF + joint map, joint map naming its MJCF, a
//! robot from outside the project (ROBOTIS OP3), and bad models.

mod common;

use common::*;
use sim::{Robot, SimError, TrialSettings, run_trial};

#[test]
fn built_in_darwin_has_the_specified_size() {
    let robot = darwin();
    assert!((robot.mass() - 2.8).abs() < 0.03, "mass {}", robot.mass());
    assert!(robot.standing_height() > 0.2 && robot.standing_height() < 0.455);
}

#[test]
fn leg_geometry_is_measured_from_the_model() {
    let body = darwin().body().clone();
    assert!((body.mass - 2.8).abs() < 0.03);
    let [left, right] = body.legs.expect("darwin's joint map has every leg role");
    let distance =
        |a: [f64; 3], b: [f64; 3]| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
    for leg in [left, right] {
        // ROBOTIS DARwIn-OP: thigh and shin 93 mm, straight legs hang below the hips.
        assert!((distance(leg.hip, leg.knee) - 0.093).abs() < 1e-3, "{leg:?}");
        assert!((distance(leg.knee, leg.ankle) - 0.093).abs() < 1e-3, "{leg:?}");
        assert!(
            leg.ankle[2] < leg.knee[2] && leg.knee[2] < leg.hip[2] && leg.sole[2] < leg.ankle[2]
        );
    }
    assert!((left.hip[1] - right.hip[1] - 0.074).abs() < 1e-3, "hip width: {left:?} {right:?}");
    assert!(body.torso_height > 0.2 && body.torso_height < 0.4, "{}", body.torso_height);
}

#[test]
fn darwin_from_its_files_matches_the_built_in() {
    let models = repo().join("models");
    let from_files = Robot::load(
        models.join("darwin.xml").to_str().unwrap(),
        Some(&models.join("darwin.joints.toml")),
    )
    .unwrap();
    let from_map = Robot::load(models.join("darwin.joints.toml").to_str().unwrap(), None).unwrap();
    let settings = TrialSettings { duration: 2.0, ..TrialSettings::default() };
    let reference = run_trial(&darwin(), cpg(), &default_params(), &context(&[]), &settings);
    for robot in [from_files, from_map] {
        assert_eq!(
            run_trial(&robot, cpg(), &default_params(), &context(&[]), &settings),
            reference
        );
    }
}

#[test]
fn op3_runs_the_cpg_through_its_joint_map() {
    let map = repo().join("models/op3.joints.toml");
    if shared_robot("robotis_op3/scene.xml").is_none() {
        return;
    }
    let robot = Robot::load(map.to_str().unwrap(), None).expect("OP3 loads through its joint map");
    assert!((robot.mass() - 3.15).abs() < 0.2, "OP3 mass {}", robot.mass());
    let settings = TrialSettings { duration: 5.0, ..TrialSettings::default() };
    let outcome = run_trial(&robot, cpg(), &default_params(), &context(&[]), &settings);
    assert_ne!(outcome.failure, Some(features::Failure::Error), "{outcome:?}");
    assert!(outcome.features["tau_total"].unwrap() > 0.0, "the servos worked: {outcome:?}");
    assert!(outcome.features["fr_global"].is_some(), "the feet touched the floor: {outcome:?}");
}

#[test]
fn unknown_robot_names_the_built_in_ones() {
    let error = Robot::load("atlas", None).err().unwrap().to_string();
    assert!(error.contains("unknown robot `atlas`; built-in robots: darwin"), "{error}");
}

#[test]
fn mjcf_without_joint_map_is_refused() {
    let error =
        Robot::load(repo().join("models/darwin.xml").to_str().unwrap(), None).err().unwrap();
    assert!(matches!(error, SimError::MissingJointMap(_)), "{error}");
}

#[test]
fn mujoco_rejections_carry_mujocos_message() {
    let dir = std::env::temp_dir().join(format!("gaitlab-robots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map = repo().join("models/darwin.joints.toml");
    let broken = dir.join("broken.xml");
    std::fs::write(&broken, "<mujoco><worldbody><geom type=\"sphere\"/></worldbody>").unwrap();
    let error = Robot::load(broken.to_str().unwrap(), Some(&map)).err().unwrap().to_string();
    assert!(error.contains("MuJoCo rejected the model") && error.contains("XML"), "{error}");

    // An arena too small for one forward pass: MuJoCo's error is raised deep
    // in its C code and must come back as an error, not end the process.
    let xml = std::fs::read_to_string(repo().join("models/darwin.xml")).unwrap();
    let small = dir.join("small-arena.xml");
    std::fs::write(&small, xml.replace("<size memory=\"2M\"/>", "<size memory=\"40K\"/>")).unwrap();
    let error = Robot::load(small.to_str().unwrap(), Some(&map)).err().unwrap().to_string();
    assert!(error.contains("mj_stackAlloc: out of memory"), "{error}");

    let wrong_joint = dir.join("wrong.joints.toml");
    let text = std::fs::read_to_string(&map).unwrap().replace("\"l_knee\"", "\"l_kne\"");
    std::fs::write(&wrong_joint, text).unwrap();
    let error = Robot::load(repo().join("models/darwin.xml").to_str().unwrap(), Some(&wrong_joint))
        .err()
        .unwrap()
        .to_string();
    assert!(error.contains("the model has no joint named `l_kne`"), "{error}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn built_in_icub_has_the_specified_size_and_leg_geometry() {
    let robot = Robot::load("icub", None).expect("built-in robot loads");
    assert!((robot.mass() - 24.0).abs() < 1e-9, "mass {}", robot.mass());
    let body = robot.body().clone();
    let [left, right] = body.legs.expect("icub's joint map has every leg role");
    let distance =
        |a: [f64; 3], b: [f64; 3]| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
    for leg in [left, right] {
        // iKin's iCub legs: thigh 0.2236 m, shank 0.213 m, sole 0.041 m below the ankle.
        assert!((distance(leg.hip, leg.knee) - 0.2236).abs() < 1e-9, "{leg:?}");
        assert!((distance(leg.knee, leg.ankle) - 0.213).abs() < 1e-9, "{leg:?}");
        assert!((leg.ankle[2] - leg.sole[2] - 0.041).abs() < 1e-9, "{leg:?}");
    }
    assert!((left.hip[1] - right.hip[1] - 0.1362).abs() < 1e-9, "hip width: {left:?} {right:?}");
    // Pelvis about 0.57 m above the soles in the crouch, the CoM a few
    // centimetres below it and above the feet.
    assert!((body.torso_height - 0.571).abs() < 0.002, "{}", body.torso_height);
    assert!(body.com[2] < 0.0 && body.com[2] > -0.1 && body.com[0].abs() < 0.03, "{:?}", body.com);
}

#[test]
fn the_built_in_robots_are_listed() {
    assert_eq!(sim::robot_names(), ["darwin", "icub", "manikin"]);
}
