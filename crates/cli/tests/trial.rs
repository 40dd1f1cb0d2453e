//! `gaitlab trial` as a user runs it.

mod common;

use std::path::Path;
use std::process::Output;
use testkit::scratch;

/// `gaitlab ARGS` (no file argument is relative).
fn gaitlab(args: &[&str]) -> Output {
    common::gaitlab(Path::new("."), args)
}

fn stdout(output: &Output) -> String {
    common::text(&output.stdout)
}

fn stderr(output: &Output) -> String {
    common::text(&output.stderr)
}

#[test]
fn json_has_the_documented_fields_and_is_identical_on_repeats() {
    let args =
        ["trial", "--duration", "3", "--context", "slope=2", "--context", "friction=0.8", "--json"];
    let first = gaitlab(&args);
    assert!(first.status.success(), "{}", stderr(&first));
    let value: serde_json::Value = serde_json::from_str(&stdout(&first)).expect("one JSON object");
    for key in [
        "success",
        "failure",
        "fall_time",
        "duration",
        "context",
        "params",
        "features",
        "penalized",
    ] {
        assert!(value.get(key).is_some(), "missing `{key}` in {value}");
    }
    assert_eq!(value["context"]["slope"], 2.0);
    assert_eq!(value["params"]["period"], 0.4);
    assert!(value["features"]["v_mean"].is_number());
    assert_eq!(stdout(&gaitlab(&args)), stdout(&first), "same inputs, same bytes");
}

#[test]
fn table_shows_outcome_and_features() {
    let output = gaitlab(&["trial", "--duration", "2"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("outcome: walked the whole 2 s"), "{text}");
    assert!(text.contains("v_mean") && text.contains("m/s") && text.contains("higher"), "{text}");
}

#[test]
fn a_fall_is_reported_with_its_time() {
    let output =
        gaitlab(&["trial", "--param", "o_hip_roll=-60", "--param", "a_flexion_hip=80", "--json"]);
    assert!(output.status.success(), "a fall is data, not an error: {}", stderr(&output));
    let value: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(value["success"], false);
    assert_eq!(value["failure"], "fall");
    assert!(value["fall_time"].as_f64().unwrap() < 20.0);
}

#[test]
fn record_writes_a_csv_time_series() {
    let dir = scratch!("record");
    let csv = dir.join("walk.csv");
    let output = gaitlab(&["trial", "--duration", "1", "--record", csv.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<_> = text.lines().next().unwrap().split(',').collect();
    for column in
        ["time", "torso_x", "torso_qw", "l_knee", "left_normal_force", "right_sole3_y", "cop_x"]
    {
        assert!(header.contains(&column), "no column {column}");
    }
    // One row per 8-ms control period over 1 s, plus the header.
    assert_eq!(text.lines().count(), 1 + 125);
    assert!(text.lines().all(|line| line.split(',').count() == header.len()));
    assert!(!dir.join("walk.csv.partial").exists());
    std::fs::remove_dir_all(dir).unwrap();
}

/// Runs `args` and checks exit status 2 and that stderr names `expected`.
fn refused(args: &[&str], expected: &str) {
    let output = gaitlab(args);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {}", stderr(&output));
    assert!(stderr(&output).contains(expected), "{args:?}: stderr was {}", stderr(&output));
    assert!(stdout(&output).is_empty(), "{args:?} printed a result");
}

#[test]
fn bad_input_exits_2_and_says_what_is_allowed() {
    refused(&["trial", "--robot", "atlas"], "unknown robot `atlas`; built-in robots: darwin");
    refused(&["trial", "--controller", "zmp2"], "unknown controller `zmp2`; allowed: cpg");
    refused(&["trial", "--param", "speed=1"], "unknown parameter `speed`");
    refused(&["trial", "--param", "period=3"], "`period` = 3");
    refused(&["trial", "--param", "period=fast"], "`fast` is not a number");
    refused(&["trial", "--param", "period"], "expected NAME=VALUE");
    refused(
        &["trial", "--context", "gravity=2"],
        "unknown context `gravity`; allowed: friction, slope, mass_scale",
    );
    refused(&["trial", "--context", "friction=-1"], "friction = -1 is outside its range");
    refused(&["trial", "--duration", "abc"], "invalid value 'abc'");
    refused(&["trial", "--duration=-1"], "duration = -1 s: must be a positive number of seconds");
    refused(&["trial", "--control-period", "0.003"], "whole multiple of the physics timestep");
    refused(&["trial", "--params", "/nonexistent/p.toml"], "cannot read /nonexistent/p.toml");
    refused(&["trial", "--penalty", "harsh"], "invalid value 'harsh'");
}

#[test]
fn bad_files_exit_2_naming_the_file_and_line() {
    let dir = scratch!("files");
    let params = dir.join("p.toml");
    std::fs::write(&params, "controller = \"cpg\"\n[params]\nalpha = \n").unwrap();
    refused(
        &["trial", "--params", params.to_str().unwrap()],
        &format!("{}: invalid TOML at line 3", params.display()),
    );
    let mjcf = dir.join("robot.xml");
    std::fs::write(
        &mjcf,
        "<mujoco><worldbody><body><geom type=\"boxx\"/></body></worldbody></mujoco>",
    )
    .unwrap();
    let map = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/darwin.joints.toml");
    refused(
        &["trial", "--robot", mjcf.to_str().unwrap(), "--joint-map", map],
        "MuJoCo rejected the model",
    );
    refused(&["trial", "--robot", mjcf.to_str().unwrap()], "needs a joint map");
    let record = dir.join("no-such-dir").join("walk.csv");
    refused(&["trial", "--duration", "1", "--record", record.to_str().unwrap()], "cannot create");
    std::fs::remove_dir_all(dir).unwrap();
}
