//! Bringing your own robot: the built-in robots' trials are those of before
//! the low-level layer knew every actuator kind; Unitree H1 (torque motors,
//! 5-joint legs) and ROBOTIS OP3 walk with parameters derived from their
//! bodies; the robot check passes on the four robots and finds what is
//! wrong in bad maps; maps that make no sense are refused; soft servos hold
//! a pose with the gravity feed-forward; fixed joints, optional roles and a
//! joint map's own parameter files.

mod common;

use std::path::{Path, PathBuf};

use common::*;
use features::{Context, TrialOutcome};
use sim::{
    ParamSource, Robot, SimError, StartPose, TrialSettings, Verdict, check_robot, run_trial,
};

fn controller(name: &str) -> &'static dyn control::ControllerKind {
    control::controller(name).unwrap()
}

fn trial(robot: &Robot, name: &str, duration: f64) -> TrialOutcome {
    let (_, values) = robot.default_params(controller(name)).expect("default parameters");
    let settings = TrialSettings { duration, ..TrialSettings::default() };
    run_trial(robot, controller(name), &values, &Context::new(), &settings)
}

/// A scratch folder for this test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-bring-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// darwin's joint map, edited by `edit`, naming the repository's darwin.xml.
fn darwin_map(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("models/darwin.joints.toml")).unwrap();
    let model = repo().join("models/darwin.xml").canonicalize().unwrap();
    let text = text
        .replace("model = \"darwin.xml\"", &format!("model = {:?}", model.display().to_string()));
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

#[test]
fn trials_on_the_built_in_robots_are_those_of_before() {
    // The outcomes main's binary gave before (see the file's header).
    let fixture = include_str!("fixtures/before-outcomes.txt");
    let mut compared = 0;
    for line in fixture.lines().filter(|line| !line.starts_with('#')) {
        let [setup, fall, features] = <[&str; 3]>::try_from(line.split(" | ").collect::<Vec<_>>())
            .unwrap_or_else(|_| panic!("fixture line {line}"));
        let mut words = setup.split_whitespace();
        let (robot, name) = (words.next().unwrap(), words.next().unwrap());
        let duration: f64 = words.next().unwrap().parse().unwrap();
        let (mut context, mut file) = (Context::new(), None);
        for pair in words {
            match pair.split_once('=').unwrap() {
                ("params", name) => file = Some(repo().join("params").join(name)),
                (key, value) => _ = context.insert(key.to_string(), value.parse().unwrap()),
            }
        }
        let robot = Robot::load(robot, None).unwrap();
        let kind = controller(name);
        let (source, values) = robot.load_params(kind, file.as_deref(), &[]).unwrap();
        assert!(matches!(source, ParamSource::File(_)), "{name}: {source}");
        let settings = TrialSettings { duration, ..TrialSettings::default() };
        let outcome = run_trial(&robot, kind, &values, &context, &settings);
        let fall: Option<f64> = (fall != "None").then(|| fall.parse().unwrap());
        assert_eq!(outcome.fall_time, fall, "{setup}");
        for pair in features.split_whitespace() {
            let (feature, value) = pair.split_once('=').unwrap();
            let expected: f64 = value.parse().unwrap();
            assert_eq!(outcome.features[feature], Some(expected), "{setup}: {feature}");
        }
        compared += 1;
    }
    assert_eq!(compared, 6);
}

#[test]
fn the_reference_sizes_are_the_built_in_robots_measures() {
    for (name, reference) in
        [("darwin", control::defaults::DARWIN), ("icub", control::defaults::ICUB)]
    {
        let size = Robot::load(name, None).unwrap().size().unwrap();
        let close = |a: f64, b: f64| (a - b).abs() < 2e-3 * b;
        assert!(close(size.leg_length, reference.leg_length), "{name}: {size:?}");
        assert!(close(size.hip_width, reference.hip_width), "{name}: {size:?}");
        assert!(close(size.foot[0], reference.foot[0]) && close(size.foot[1], reference.foot[1]));
        assert!(close(size.mass, reference.mass) && close(size.com_height, reference.com_height));
    }
}

#[test]
fn unitree_h1_walks_20_s_under_wbc_with_parameters_from_its_body() {
    let Some(_) = shared_robot("unitree_h1/scene.xml") else { return };
    let robot = Robot::load(repo().join("models/h1.joints.toml").to_str().unwrap(), None).unwrap();
    let size = robot.size().expect("H1's legs are mapped");
    assert!((size.hip_width - 0.406).abs() < 1e-3 && (size.mass - 51.44).abs() < 0.01, "{size:?}");
    // The sole: heel capsule on the midline, toe capsule across.
    assert!((size.foot[0] - 0.175).abs() < 1e-9 && (size.foot[1] - 0.06).abs() < 1e-9);
    // Searched step widths are around H1's hips, not icub's.
    let ranges = robot.param_ranges(controller("wbc"));
    let width = ranges.search.iter().find(|spec| spec.id == "step_width").unwrap();
    assert!(width.min < 0.3 && width.max > 0.4, "{width:?}");
    let outcome = trial(&robot, "wbc", 20.0);
    assert!(outcome.success, "{outcome:?}");
    assert!(outcome.features["v_mean"].unwrap() > 0.1, "{outcome:?}");
    // Torque motors: the torque features see joint torques of tens of N·m.
    assert!(outcome.features["tau_mean"].unwrap() > 1e3, "{outcome:?}");
}

#[test]
fn op3_walks_20_s_under_the_cpg_with_parameters_from_its_body() {
    let Some(_) = shared_robot("robotis_op3/scene.xml") else { return };
    let robot = Robot::load(repo().join("models/op3.joints.toml").to_str().unwrap(), None).unwrap();
    let (source, _) = robot.default_params(controller("cpg")).unwrap();
    assert_eq!(source, ParamSource::Derived);
    let outcome = trial(&robot, "cpg", 20.0);
    assert!(outcome.success && outcome.features["v_mean"].unwrap() > 0.05, "{outcome:?}");
}

#[test]
fn the_check_passes_on_darwin_icub_op3_and_h1() {
    let mut robots = vec!["darwin".to_string(), "icub".to_string()];
    for (shared, map) in [("robotis_op3/scene.xml", "op3"), ("unitree_h1/scene.xml", "h1")] {
        if shared_robot(shared).is_some() {
            robots.push(repo().join(format!("models/{map}.joints.toml")).display().to_string());
        }
    }
    for name in robots {
        let robot = Robot::load(&name, None).unwrap();
        let check = check_robot(&robot, control::controllers()).unwrap();
        assert!(check.passed(), "{check}");
        let report = check.to_string();
        assert!(report.contains("check passed") && report.contains("directions"), "{report}");
        if name.ends_with("h1.joints.toml") {
            // The map names H1's keyframe; its legs lack the ankle rolls.
            assert_eq!(check.start, StartPose::Keyframe { name: "home".into(), fallback: false });
            let wbc = check.controllers.iter().find(|line| line.name == "wbc").unwrap();
            assert_eq!(wbc.without, [control::Role::LAnkleRoll, control::Role::RAnkleRoll]);
            assert!(wbc.stand.as_ref().unwrap().fell.is_none(), "{report}");
            assert!(report.contains("torque motor, joint PD kp"), "{report}");
        }
    }
}

#[test]
fn a_model_without_a_stand_keyframe_says_which_it_used() {
    let Some(_) = shared_robot("unitree_h1/scene.xml") else { return };
    let dir = scratch("keyframe");
    let text = std::fs::read_to_string(repo().join("models/h1.joints.toml")).unwrap();
    let scene = repo().join("../shared/robots/unitree_h1/scene.xml").canonicalize().unwrap();
    let text = text.replace("keyframe = \"home\"", "").replace(
        "\"../../shared/robots/unitree_h1/scene.xml\"",
        &format!("{:?}", scene.display().to_string()),
    );
    std::fs::write(dir.join("h1.joints.toml"), &text).unwrap();
    let robot = Robot::load(dir.join("h1.joints.toml").to_str().unwrap(), None).unwrap();
    assert_eq!(*robot.start_pose(), StartPose::Keyframe { name: "home".into(), fallback: true });
    let check = check_robot(&robot, &[controller("wbc")]).unwrap();
    assert!(check.warnings()[0].contains("no `stand` keyframe"), "{:?}", check.warnings());
    std::fs::write(
        dir.join("bad.joints.toml"),
        text.replace("[roles]", "keyframe = \"run\"\n[roles]"),
    )
    .unwrap();
    let error = Robot::load(dir.join("bad.joints.toml").to_str().unwrap(), None).err().unwrap();
    assert!(error.to_string().contains("no such keyframe (it has: home)"), "{error}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn maps_that_make_no_sense_are_refused_with_the_reason() {
    let dir = scratch("refused");
    // (file, replacements in darwin's map, the error's words)
    type Case<'a> = (&'a str, &'a [(&'a str, &'a str)], &'a str);
    let cases: [Case; 5] = [
        (
            "two-roles.toml",
            &[("r_knee = { joint = \"r_knee\"", "r_knee = { joint = \"l_knee\"")],
            "joint `l_knee` plays two roles, `l_knee` and `r_knee`",
        ),
        (
            "one-foot.toml",
            &[("right = \"r_foot\"", "right = \"l_foot\"")],
            "feet.left and feet.right are both `l_foot`",
        ),
        (
            "foot-torso.toml",
            &[("body = \"torso\"", "body = \"l_foot\"")],
            "foot `l_foot` is also the torso body",
        ),
        (
            "foot-holds-torso.toml",
            &[
                ("left = \"l_foot\"", "left = \"l_hip_yaw_link\""),
                ("body = \"torso\"", "body = \"l_thigh\""),
            ],
            "the torso `l_thigh` is inside foot `l_hip_yaw_link`'s subtree",
        ),
        (
            "nested-feet.toml",
            &[
                ("left = \"l_foot\"", "left = \"l_ankle\""),
                ("right = \"r_foot\"", "right = \"l_foot\""),
            ],
            "foot `l_foot` is inside foot `l_ankle`'s subtree",
        ),
    ];
    for (name, edits, message) in cases {
        let map = darwin_map(&dir, name, |text| {
            edits.iter().fold(text, |text, (from, to)| text.replacen(from, to, 1))
        });
        let error =
            Robot::load(map.to_str().unwrap(), None).err().unwrap_or_else(|| panic!("{name}"));
        assert!(matches!(error, SimError::JointMap { .. }), "{name}: {error}");
        assert!(error.to_string().contains(message), "{name}: {error}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_check_names_a_wrong_sign() {
    let dir = scratch("sign");
    let map = darwin_map(&dir, "flipped.toml", |text| {
        text.replace(
            "l_knee = { joint = \"l_knee\", sign = 1 }",
            "l_knee = { joint = \"l_knee\", sign = -1 }",
        )
    });
    let robot = Robot::load(map.to_str().unwrap(), None).unwrap();
    let check = check_robot(&robot, &[controller("cpg")]).unwrap();
    let wrong: Vec<_> = check
        .directions
        .iter()
        .filter(|d| d.verdict == Verdict::Wrong)
        .map(|d| d.role.unwrap())
        .collect();
    assert_eq!(wrong, [control::Role::LKnee]);
    assert!(check.problems().iter().any(|p| p.contains("role `l_knee` moves the wrong way")));
    assert!(check.problems().iter().any(|p| p.contains("tilts the soles")), "{check}");
    assert!(!check.passed() && check.to_string().contains("check FAILED"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn soft_servos_stand_with_the_gravity_feed_forward() {
    // icub with leg servos of kp 40 N·m/rad: the ankles' 80 N·m/rad are
    // below m·g·h (115 N·m/rad).
    let dir = scratch("soft");
    let xml = std::fs::read_to_string(repo().join("models/icub.xml")).unwrap();
    let soft = xml.replace("<position kp=\"1500\" kv=\"15\"", "<position kp=\"40\" kv=\"4\"");
    assert_ne!(soft, xml);
    std::fs::write(dir.join("icub.xml"), soft).unwrap();
    let map = std::fs::read_to_string(repo().join("models/icub.joints.toml")).unwrap();
    std::fs::write(dir.join("plain.toml"), &map).unwrap();
    std::fs::write(dir.join("fed.toml"), map.replace("model = ", "feed_forward = true\nmodel = "))
        .unwrap();
    let stand = |file: &str| {
        let robot = Robot::load(dir.join(file).to_str().unwrap(), None).unwrap();
        let check = check_robot(&robot, &[controller("zmp")]).unwrap();
        assert!(check.margins[0].ratio() < 1.0, "{check}");
        check.controllers[0].stand.clone().unwrap()
    };
    let plain = stand("plain.toml");
    assert!(plain.fell.is_some(), "{plain:?}");
    let fed = stand("fed.toml");
    assert!(fed.fell.is_none() && fed.drift < 0.02 && fed.tilt < 3.0, "{fed:?}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn fixed_joints_optional_roles_and_the_maps_own_parameter_files() {
    let dir = scratch("options");
    std::fs::write(
        dir.join("zmp-small.toml"),
        include_str!("../../../params/zmp-icub-default.toml")
            .replace("step_length = 0.12", "step_length = 0.05"),
    )
    .unwrap();
    let map = darwin_map(&dir, "options.toml", |text| {
        text.replace("head_pan = { joint = \"head_pan\", sign = 1 }\n", "")
            .replace("l_hip_yaw = { joint = \"l_hip_yaw\", sign = 1 }\n", "")
            .replace("[feet]", "[fixed]\nhead_pan = 0.5\nl_hip_yaw = 0.0\n\n[feet]")
            .replace("[roles]", "params = { zmp = \"zmp-small.toml\" }\n\n[roles]")
    });
    let robot = Robot::load(map.to_str().unwrap(), None).unwrap();
    // The hip yaw is optional: cpg still runs on this map.
    robot.check_controller(controller("cpg")).unwrap();
    let check = check_robot(&robot, &[controller("cpg"), controller("zmp")]).unwrap();
    let head = check.held.iter().find(|line| line.joint == "head_pan").unwrap();
    assert!(head.fixed && head.angle == 0.5, "{head:?}");
    assert_eq!(check.controllers[0].without, [control::Role::LHipYaw]);
    // The map's file wins over the derived defaults; a value out of range
    // names the file.
    let (source, values) = robot.default_params(controller("zmp")).unwrap();
    assert!(matches!(&source, ParamSource::File(file) if file.ends_with("zmp-small.toml")));
    assert_eq!(values[0], 0.05);
    let overridden = robot.load_params(controller("zmp"), None, &[("step_width".into(), 0.06)]);
    assert_eq!(overridden.unwrap().1[1], 0.06);
    let error =
        robot.load_params(controller("zmp"), None, &[("step_width".into(), 9.0)]).unwrap_err();
    assert!(error.to_string().contains("zmp-small.toml: parameter `step_width` = 9.0"), "{error}");
    let outcome = trial(&robot, "cpg", 2.0);
    assert!(outcome.success, "{outcome:?}");
    // A required role missing: the controller is refused.
    let map = darwin_map(&dir, "no-knee.toml", |text| {
        text.replace("l_knee = { joint = \"l_knee\", sign = 1 }\n", "")
    });
    let robot = Robot::load(map.to_str().unwrap(), None).unwrap();
    let error = robot.check_controller(controller("cpg")).unwrap_err().to_string();
    assert!(error.contains("drives role `l_knee`"), "{error}");
    std::fs::remove_dir_all(dir).unwrap();
}
