//! Configs with an external `[backend]`: what they declare replaces the
//! built-in vocabulary, and every problem is listed at once.

mod common;
mod external_common;

use std::path::Path;

use common::write_config;
use evaluate::RobotChoice;
use external_common::*;
use moo::Direction;
use testkit::scratch;

fn problems(dir: &Path, config: &str) -> Vec<String> {
    let path = write_config(dir, config);
    match pipeline::config::load(&path, &pipeline::Vocabulary::builtin()) {
        Ok(_) => panic!("accepted:\n{config}"),
        Err(error) => {
            error.problems.iter().map(|p| format!("{}: {}", p.field, p.message)).collect()
        }
    }
}

fn has(problems: &[String], expected: &str) {
    assert!(
        problems.iter().any(|p| p == expected),
        "no problem is {expected:?}:\n{}",
        problems.join("\n")
    );
}

#[test]
fn an_external_config_is_resolved_against_its_declarations() {
    let dir = scratch!("external-config-valid");
    // The built-in vocabulary knows neither the toy controller nor its features' owner.
    let path = write_config(&dir, &config("analytic.py"));
    let experiment = pipeline::config::load(&path, &pipeline::Vocabulary::builtin())
        .unwrap_or_else(|e| panic!("{e}"));
    let RobotChoice::External(backend) = &experiment.robot else { panic!("not external") };
    assert_eq!((backend.robot.as_str(), backend.controller.as_str()), ("analytic", "toy"));
    assert_eq!(backend.command, ["python3", "analytic.py"]);
    assert_eq!(backend.cwd, fixtures().canonicalize().unwrap());
    assert_eq!((backend.timeout, backend.retries), (5.0, 1));
    assert_eq!(experiment.controller_name(), "toy");
    let tuned: Vec<_> =
        experiment.space.tuned.iter().map(|p| (p.id, p.spec_index, p.min, p.max)).collect();
    assert_eq!(
        tuned,
        [("gain", 0, 0.0, 2.0), ("lean", 2, -25.0, 25.0), ("stiffness", 1, 0.0, 10.0)]
    );
    let objectives: Vec<_> =
        experiment.objectives.iter().map(|o| (o.feature, o.direction)).collect();
    assert_eq!(
        objectives,
        [
            ("v_mean", Direction::Maximize),
            ("tau_mean", Direction::Minimize),
            ("cop_distance", Direction::Minimize)
        ]
    );
    // Defaults.
    let text = config("analytic.py")
        .replace("timeout = 5.0\nretries = 1\n", "")
        .replace("controller = \"toy\"\n", "")
        .replace("base_params = \"base.toml\"\n", "")
        .replace("tune = [\"gain\", \"lean\", \"stiffness\"]\n", "");
    let experiment = common::experiment(&dir, &text);
    let RobotChoice::External(backend) = &experiment.robot else { panic!("not external") };
    assert_eq!(
        (backend.controller.as_str(), backend.timeout, backend.retries),
        ("external", 60.0 + 10.0 * 2.0, 2)
    );
    assert_eq!(
        experiment.space.tuned.len(),
        4,
        "every declared parameter is tuned when `tune` is left out"
    );
}

#[test]
fn every_backend_problem_is_listed_at_once() {
    let dir = scratch!("external-config-errors");
    let config = config("analytic.py")
        .replace("objectives = [\"v_mean\", \"tau_mean\", \"cop_distance\"]", "objectives = [\"v_mean\", \"fr_global\"]\njoint_map = \"darwin.joints.toml\"")
        .replace("[trial]\n", "[trial]\ncontrol_period = 0.01\n")
        .replace("values = [0, 4, 8]", "values = [0, 40]")
        .replace("command = [\"python3\", \"analytic.py\"]", "command = [\"./no-such-worker\"]\nenv = { \"A=B\" = \"1\" }")
        .replace("timeout = 5.0", "timeout = -1.0\nstartup_timeout = 0.0")
        .replace("retries = 1", "retries = 11")
        .replace("{ name = \"period\", min = 0.2, max = 1.5, unit = \"s\" }", "{ name = \"period\", min = 1.5, max = 0.2 }, { name = \"gain\", min = 0, max = 1 }, { name = \"hip gain\", min = 0, max = 1 }")
        .replace("{ name = \"traj_mse\", unit = \"m²\", direction = \"minimize\" }", "{ name = \"traj_mse\", direction = \"minimize\" }, { name = \"v_mean\", direction = \"minimize\" }")
        .replace("min = { v_mean = 0.0 }", "min = { speed = 0.0 }");
    let problems = problems(&dir, &config);
    let fixtures = fixtures().canonicalize().unwrap();
    for expected in [
        "joint_map: only for MuJoCo robots; an external worker owns its robot (remove joint_map)".to_owned(),
        "trial.control_period: only for the MuJoCo backend; an external worker keeps its own control period".into(),
        format!("backend.command: {}/./no-such-worker is not an executable file (relative to backend.cwd {})", fixtures.display(), fixtures.display()),
        "backend.env: `A=B` is not an environment variable name".into(),
        "backend.timeout: -1.0 must be a positive number of seconds, at most 86400 (a day)".into(),
        "backend.startup_timeout: 0.0 must be a positive number of seconds, at most 86400 (a day)".into(),
        "backend.retries: 11 is more than 10".into(),
        "backend.parameters[3]: `period`: min 1.5, max 0.2 must be finite with min < max".into(),
        "backend.parameters[4]: `gain` is declared twice".into(),
        "backend.parameters[5]: `hip gain` is not a name: use letters, digits and _, starting with a letter (e.g. hip_gain)".into(),
        "backend.features[5]: `v_mean` is declared twice".into(),
        "objectives: unknown feature `fr_global`; allowed: v_mean, tau_mean, cop_distance, duty_factor_diff, traj_mse".into(),
        "context: slope = 40 is outside its range [-20, 20] degrees".into(),
        "front.min.speed: unknown feature `speed`; allowed: v_mean, tau_mean, cop_distance, duty_factor_diff, traj_mse".into(),
        // The base file sets `period`, which no longer has a valid declaration.
        format!("base_params: {}: unknown parameter `period`; allowed: gain, stiffness, lean", dir.join("base.toml").display()),
    ] {
        has(&problems, &expected);
    }
    assert_eq!(problems.len(), 15, "{}", problems.join("\n"));
}

#[test]
fn undeclared_names_and_missing_declarations_are_problems() {
    let dir = scratch!("external-config-names");
    let config = config("analytic.py")
        .replace("command = [\"python3\", \"analytic.py\"]", "command = [\"no-such-program-gaitlab\"]")
        .replace(&format!("cwd = \"{}\"", fixtures().display()), "cwd = \"nowhere\"")
        .replace("[context]\nname = \"slope\"", "[context]\nname = \"mass_scale\"")
        .replace("tune = [\"gain\", \"lean\", \"stiffness\"]", "tune = [\"gain\", \"alpha\"]")
        .replace("[params.ranges]\nlean = [-25, 25]\n", "")
        .replace(
            "contexts = [\n    { name = \"slope\", min = -20.0, max = 20.0, unit = \"degrees\" },\n    { name = \"friction\", min = 0.1, max = 2.0, unit = \"1\" },\n]",
            "contexts = []",
        );
    let problems = problems(&dir, &config);
    has(
        &problems,
        &format!(
            "backend.cwd: {} is not a folder (relative paths start at the config's folder)",
            dir.join("nowhere").display()
        ),
    );
    has(
        &problems,
        "backend.contexts: is empty; declare at least one, e.g. { name = \"gain\", min = 0.0, max = 2.0, unit = \"1\" }",
    );
    has(&problems, "context.name: unknown context variable `mass_scale`; allowed: (none)");
    has(
        &problems,
        "params.tune: unknown parameter `alpha` of controller `toy`; allowed: gain, stiffness, lean, period",
    );
    // The program is checked only once the folder it runs in is known.
    assert!(!problems.iter().any(|p| p.starts_with("backend.command")), "{}", problems.join("\n"));

    let on_path = external_common::config("analytic.py")
        .replace("\"python3\", \"analytic.py\"", "\"no-such-program-gaitlab\"");
    has(
        &self::problems(&dir, &on_path),
        "backend.command: program `no-such-program-gaitlab` is not on PATH; give its path (e.g. \"./no-such-program-gaitlab\") or install it",
    );
}

#[test]
fn the_mujoco_backend_takes_no_external_fields_and_needs_a_robot() {
    let dir = scratch!("external-config-mujoco");
    let config = common::CONFIG.replace("robot = \"toybot\"\n", "")
        + "[backend]\nkind = \"mujoco\"\ncommand = [\"python3\"]\nretries = 1\n";
    let path = write_config(&dir, &config);
    let Err(error) = pipeline::config::load(&path, &common::vocabulary()) else {
        panic!("accepted")
    };
    let problems: Vec<String> =
        error.problems.iter().map(|p| format!("{}: {}", p.field, p.message)).collect();
    has(
        &problems,
        "backend.command: only for kind = \"external\" (the MuJoCo backend knows its own)",
    );
    has(
        &problems,
        "backend.retries: only for kind = \"external\" (the MuJoCo backend knows its own)",
    );
    has(
        &problems,
        "robot: required: a built-in robot (toybot), an MJCF file or a joint map; or a [backend] with kind = \"external\"",
    );
    assert_eq!(problems.len(), 3, "{}", problems.join("\n"));
}

#[test]
fn a_misspelt_direction_is_a_shape_error_with_its_line() {
    let dir = scratch!("external-config-shape");
    let path = write_config(
        &dir,
        &config("analytic.py").replace("direction = \"maximize\"", "direction = \"up\""),
    );
    let Err(error) = pipeline::config::load(&path, &pipeline::Vocabulary::builtin()) else {
        panic!("accepted")
    };
    let error = error.to_string();
    assert!(error.contains("unknown variant `up`, expected `maximize` or `minimize`"), "{error}");
    assert!(error.contains("\n  - line 41: "), "{error}");
}
