//! Bringing a robot, as a user does (issue 17): `gaitlab robot MAP` passes
//! on darwin, icub, ROBOTIS OP3 and Unitree H1, fails on a wrong sign and
//! refuses maps that make no sense; `gaitlab trial` runs every controller on
//! OP3 and H1 without `--params`; OP3 (cpg) and H1 (wbc, torque motors) run
//! through explore → sensitivity → adapt-eval → adapt (configs/op3-quick.toml,
//! configs/h1-quick.toml). OP3 and H1 come from ../shared/robots: absent,
//! those tests say so and pass, except under CI=true, where they fail.

mod common;

use std::path::{Path, PathBuf};

use common::pipeline::{Floors, pipeline_over_two_frictions};
use common::{gaitlab, ok, text, usage_error};
use testkit::{missing, root, scratch};

/// The shipped joint map `models/NAME.joints.toml` of a robot whose MJCF is
/// in ../shared/robots/FOLDER; `None` (after [`missing`]) when it is absent.
fn shared_map(folder: &str, name: &str) -> Option<PathBuf> {
    let model = root().join("../shared/robots").join(folder);
    if !model.is_dir() {
        missing(&format!(
            "{} is absent (the shared robot models are not beside this checkout)",
            model.display()
        ));
        return None;
    }
    Some(root().join(format!("models/{name}.joints.toml")))
}

/// darwin's joint map with `edits` (from, to) applied, naming the
/// repository's darwin.xml, written to `dir/name`.
fn darwin_map(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let text = std::fs::read_to_string(root().join("models/darwin.joints.toml")).unwrap();
    let model = root().join("models/darwin.xml");
    let text = text
        .replace("model = \"darwin.xml\"", &format!("model = {:?}", model.display().to_string()));
    let edited = edits.iter().fold(text.clone(), |text, (from, to)| text.replacen(from, to, 1));
    assert!(edits.is_empty() || edited != text, "{name}: the edits changed nothing");
    let path = dir.join(name);
    std::fs::write(&path, edited).unwrap();
    path
}

fn here(args: &[&str]) -> std::process::Output {
    gaitlab(Path::new("."), args)
}

#[test]
fn the_robot_check_passes_on_darwin_and_icub() {
    let report = ok(&here(&["robot", "darwin"]));
    for part in [
        "robot darwin",
        "body: 2.",
        "start: keyframe `stand`",
        "l_knee            l_knee",
        "position servo",
        "stiffness of the ankles",
        "legs              a crouch",
        "cpg     parameters (built-in cpg-darwin-default.toml)",
        "zmp     parameters (derived from the robot's body)",
        "check passed",
    ] {
        assert!(report.contains(part), "no {part:?} in\n{report}");
    }
    let json = ok(&here(&["robot", "icub", "--controller", "zmp", "--json"]));
    let check: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(check["passed"], true, "{check}");
    assert_eq!(check["start"]["fallback"], false, "{check}");
    assert_eq!(check["roles"].as_array().unwrap().len(), 20, "{check}");
    let controllers = check["controllers"].as_array().unwrap();
    assert_eq!(controllers.len(), 1, "--controller zmp checks zmp only: {check}");
    assert_eq!(controllers[0]["params"], "(built-in zmp-icub-default.toml)");
    assert!(controllers[0]["stand"]["fall_time"].is_null(), "{check}");
    assert!(check["problems"].as_array().unwrap().is_empty(), "{check}");
}

#[test]
fn a_wrong_sign_fails_the_check_with_exit_1() {
    let dir = scratch!("robots", "sign");
    let from = "l_knee = { joint = \"l_knee\", sign = 1 }";
    let map =
        darwin_map(&dir, "flipped.toml", &[(from, "l_knee = { joint = \"l_knee\", sign = -1 }")]);
    let output = here(&["robot", map.to_str().unwrap(), "--controller", "cpg"]);
    assert_eq!(output.status.code(), Some(1), "{}", text(&output.stderr));
    let report = text(&output.stdout);
    assert!(report.contains("WRONG: the sign looks wrong"), "{report}");
    assert!(report.contains("problem: role `l_knee` moves the wrong way"), "{report}");
    assert!(report.contains("check FAILED"), "{report}");
    let problems = report.matches("\nproblem: ").count();
    let stderr = text(&output.stderr);
    assert!(stderr.contains(&format!("found {problems} problems in")), "{stderr}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn maps_that_make_no_sense_exit_2_naming_the_file_and_the_reason() {
    let dir = scratch!("robots", "refused");
    let cases: [(&str, (&str, &str), &str); 3] = [
        (
            "two-roles.toml",
            ("r_knee = { joint = \"r_knee\"", "r_knee = { joint = \"l_knee\""),
            "joint `l_knee` plays two roles, `l_knee` and `r_knee`",
        ),
        (
            "one-foot.toml",
            ("right = \"r_foot\"", "right = \"l_foot\""),
            "feet.left and feet.right are both `l_foot`",
        ),
        (
            "foot-torso.toml",
            ("body = \"torso\"", "body = \"l_foot\""),
            "foot `l_foot` is also the torso body",
        ),
    ];
    for (name, edit, reason) in cases {
        let map = darwin_map(&dir, name, &[edit]);
        let output = here(&["robot", map.to_str().unwrap()]);
        let stderr = usage_error(&output);
        assert!(stderr.contains(&format!("joint map {}", map.display())), "{name}: {stderr}");
        assert!(stderr.contains(reason), "{name}: {stderr}");
        assert!(output.stdout.is_empty(), "{name}: a report for a refused map");
    }
    let stderr = usage_error(&here(&["robot", "darwin", "--controller", "walker"]));
    assert!(stderr.contains("--controller walker: unknown controller; allowed: cpg"), "{stderr}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn op3_and_h1_pass_the_check_and_walk_every_controller_without_params() {
    let maps = [("robotis_op3", "op3", "cpg"), ("unitree_h1", "h1", "wbc")];
    for (folder, name, walker) in maps {
        let Some(map) = shared_map(folder, name) else { return };
        let map = map.to_str().unwrap();
        let report = ok(&here(&["robot", map]));
        assert!(report.contains("check passed"), "{report}");
        for controller in ["cpg", "zmp", "zmp_fb", "wbc"] {
            let args = ["trial", "--robot", map, "--controller", controller, "--duration", "1"];
            let json = ok(&here(&[&args[..], &["--json"]].concat()));
            let trial: serde_json::Value = serde_json::from_str(&json).unwrap();
            assert_eq!(trial["params_source"], "(derived from the robot's body)", "{trial}");
            assert!(trial["features"]["v_mean"].is_number(), "{name} {controller}: {trial}");
        }
        // A full 20-s walk under the controller that walks it.
        let table = ok(&here(&["trial", "--robot", map, "--controller", walker]));
        assert!(table.contains("outcome: walked the whole 20 s"), "{name} {walker}: {table}");
    }
}

#[test]
fn op3_runs_through_sensitivity_and_adaptation_over_two_frictions() {
    if shared_map("robotis_op3", "op3").is_none() {
        return;
    }
    let floors = Floors { explored: [0.25, 1.0], unknown: [0.5, 0.75], adapt: 0.6 };
    pipeline_over_two_frictions(&scratch!("robots", "op3"), "configs/op3-quick.toml", &floors, 4);
}

#[test]
fn h1_runs_through_sensitivity_and_adaptation_over_two_frictions() {
    if shared_map("unitree_h1", "h1").is_none() {
        return;
    }
    let floors = Floors { explored: [0.5, 1.0], unknown: [0.6, 0.8], adapt: 0.7 };
    pipeline_over_two_frictions(&scratch!("robots", "h1"), "configs/h1-quick.toml", &floors, 3);
}
