//! Experiment configs: what is accepted, and every error listed at once.

mod common;

use std::path::Path;

use common::*;
use evaluate::RobotChoice;
use pipeline::config::Vocabulary;
use testkit::scratch;

fn problems(dir: &Path, config: &str) -> Vec<String> {
    let path = write_config(dir, config);
    match pipeline::config::load(&path, &vocabulary()) {
        Ok(_) => panic!("accepted:\n{config}"),
        Err(error) => {
            let text = error.to_string();
            assert!(
                text.starts_with(&format!("{}: {} error", path.display(), error.problems.len())),
                "{text}"
            );
            error.problems.iter().map(|p| format!("{}: {}", p.field, p.message)).collect()
        }
    }
}

fn has(problems: &[String], fragment: &str) {
    assert!(
        problems.iter().any(|p| p.contains(fragment)),
        "no problem contains {fragment:?}:\n{}",
        problems.join("\n")
    );
}

#[test]
fn a_valid_config_is_resolved() {
    let dir = scratch!("config-valid");
    let experiment = experiment(&dir, CONFIG);
    assert_eq!(experiment.robot, RobotChoice::Builtin("toybot".into()));
    assert_eq!(experiment.controller_name(), "toy");
    let tuned: Vec<_> =
        experiment.space.tuned.iter().map(|p| (p.id, p.spec_index, p.min, p.max)).collect();
    // Genome order is the config's; unranged parameters keep the table range.
    assert_eq!(
        tuned,
        vec![("gain", 0, 0.0, 2.0), ("lean", 2, -25.0, 25.0), ("stiffness", 1, 0.0, 10.0)]
    );
    assert_eq!(experiment.space.base, vec![Some(1.0), Some(5.0), Some(0.0), Some(1.0)]);
    let labels: Vec<_> = experiment.contexts.points.iter().map(features::context_label).collect();
    assert_eq!(labels, ["slope=0", "slope=4", "slope=8"]);
    assert_eq!((experiment.nsga2.population, experiment.nsga2.generations), (8, 6));
    assert_eq!(experiment.trial.control_period, 0.008, "the simulator's default");
    assert_eq!(experiment.trials_per_context(), 48);
    assert!(experiment.front.successful_only);
}

#[test]
fn every_value_error_is_listed_at_once() {
    let dir = scratch!("config-errors");
    let config = r#"
robot = "walker"
controller = "toy"
base_params = "base.toml"
objectives = ["v_mean", "speed", "v_mean"]
seed = 1
workers = 0
[params]
tune = ["gain", "wings", "gain", "lean"]
[params.ranges]
lean = [-40, 0]
gain = [1.5, 1.5]
period = [0.3, 1.0]
[context]
name = "altitude"
values = [0, 0]
[trial]
duration = -1.0
[nsga2]
population = 3
generations = 0
crossover_rate = 1.5
eta_m = -2
[front]
min = { speed = 0.1 }
"#;
    let found = problems(&dir, config);
    has(&found, "robot: unknown robot `walker`; allowed: toybot");
    has(&found, "objectives: unknown feature `speed`; allowed: v_mean, tau_total");
    has(&found, "objectives: feature `v_mean` is listed twice");
    has(&found, "workers: must be at least 1");
    has(
        &found,
        "params.tune: unknown parameter `wings` of controller `toy`; allowed: gain, stiffness, lean, period",
    );
    has(&found, "params.tune: parameter `gain` is listed twice");
    has(&found, "params.ranges.lean: [-40.0, 0.0] is outside the allowed range [-30.0, 30.0] deg");
    has(&found, "params.ranges.gain: [1.5, 1.5] must be [min, max] with min < max");
    has(&found, "params.ranges.period: `period` is not tuned");
    has(&found, "context.name: unknown context variable `altitude`; allowed: slope, friction");
    has(&found, "context: point altitude=0 appears twice");
    has(&found, "trial.duration: -1.0 must be a positive number of seconds");
    has(&found, "nsga2.population: 3 must be at least 4");
    has(&found, "nsga2.generations: must be at least 1");
    has(&found, "nsga2.crossover_rate: crossover_rate = 1.5 is not a probability in [0, 1]");
    has(&found, "nsga2.eta_m: eta_m = -2 must be finite and at least 0");
    has(&found, "front.min.speed: unknown feature `speed`");
    // No word about the control period: it is fine, only the duration is not.
    assert!(!found.iter().any(|p| p.starts_with("trial.control_period")), "{found:?}");
    assert_eq!(found.len(), 17, "{}", found.join("\n"));
}

#[test]
fn controller_and_base_file_errors_name_what_is_allowed() {
    let dir = scratch!("config-controller");
    let found = problems(&dir, &CONFIG.replace("controller = \"toy\"", "controller = \"zmp\""));
    assert_eq!(found, ["controller: unknown controller `zmp`; allowed: toy"]);

    let found = problems(&dir, &CONFIG.replace("base_params = \"base.toml\"\n", ""));
    assert_eq!(found.len(), 1);
    has(
        &found,
        "base_params: required: the untuned parameters (period) take their values from a base parameter file",
    );

    // Tuning everything needs no base file.
    let all = CONFIG
        .replace("base_params = \"base.toml\"\n", "")
        .replace("tune = [\"gain\", \"lean\", \"stiffness\"]\n", "");
    assert_eq!(experiment(&dir, &all).space.n_var(), 4);

    let found = problems(&dir, &CONFIG.replace("base.toml", "missing.toml"));
    has(&found, "base_params: cannot read ");
    std::fs::write(dir.join("other.toml"), "controller = \"cpg\"\n[params]\ngain = 1\n").unwrap();
    let found = problems(&dir, &CONFIG.replace("base.toml", "other.toml"));
    has(&found, "is for controller `cpg`, but the config's controller is `toy`");
    std::fs::write(
        dir.join("wide.toml"),
        "controller = \"toy\"\n[params]\ngain = 9\nstiffness = 1\nlean = 0\nperiod = 1\n",
    )
    .unwrap();
    let found = problems(&dir, &CONFIG.replace("base.toml", "wide.toml"));
    has(&found, "wide.toml: parameter `gain` = 9.0 is outside its range 0.0..=2.0 1");
}

#[test]
fn contexts_can_be_multi_variable_points() {
    let dir = scratch!("config-points");
    let points =
        "[context]\npoints = [{ slope = 2, friction = 0.5 }, { slope = -3.5, friction = 1 }]\n";
    let config = CONFIG.replace("[context]\nname = \"slope\"\nvalues = [0, 4, 8]\n", points);
    let experiment = experiment(&dir, &config);
    assert_eq!(experiment.contexts.variables, ["friction", "slope"]);
    let labels: Vec<_> = experiment.contexts.points.iter().map(features::context_label).collect();
    assert_eq!(labels, ["friction=0.5,slope=2", "friction=1,slope=-3.5"]);

    let bad =
        "[context]\npoints = [{ slope = 2 }, { slope = 30, friction = 1 }]\nname = \"slope\"\n";
    let found =
        problems(&dir, &CONFIG.replace("[context]\nname = \"slope\"\nvalues = [0, 4, 8]\n", bad));
    assert_eq!(found.len(), 1, "either form, not both: {found:?}");
    has(&found, "context: give either `name` and `values`");
    let bad = "[context]\npoints = [{ slope = 2 }, { slope = 30, friction = 1 }]\n";
    let found =
        problems(&dir, &CONFIG.replace("[context]\nname = \"slope\"\nvalues = [0, 4, 8]\n", bad));
    has(&found, "context.points[1]: sets {friction, slope}, but point 0 sets {slope}");
    has(&found, "context: slope = 30 is outside its range [-20, 20] degrees");
}

#[test]
fn shape_errors_give_the_line_and_the_allowed_keys() {
    let dir = scratch!("config-shape");
    let found = problems(&dir, &CONFIG.replace("generations = 6", "generations = 6\npopsize = 3"));
    assert_eq!(found.len(), 1);
    has(&found, "unknown field `popsize`, expected one of `preset`, `population`, `generations`");
    let line = CONFIG.lines().position(|l| l == "generations = 6").unwrap() + 2;
    has(&found, &format!("line {line}: "));
    let found =
        problems(&dir, &CONFIG.replace("penalty = \"time_scaled\"", "penalty = \"linear\""));
    has(&found, "unknown variant `linear`, expected `fixed` or `time_scaled`");
}

#[test]
fn robot_files_need_their_joint_map() {
    let dir = scratch!("config-robot");
    std::fs::write(dir.join("bot.xml"), "<mujoco/>").unwrap();
    let found = problems(&dir, &CONFIG.replace("robot = \"toybot\"", "robot = \"bot.xml\""));
    assert_eq!(
        found,
        ["joint_map: required for an MJCF robot: the file mapping controller roles to its joints"]
    );
    std::fs::write(dir.join("bot.joints.toml"), "").unwrap();
    let config = CONFIG
        .replace("robot = \"toybot\"", "robot = \"bot.xml\"\njoint_map = \"bot.joints.toml\"");
    let experiment = experiment(&dir, &config);
    assert_eq!(
        experiment.robot,
        RobotChoice::File {
            robot: dir.join("bot.xml").canonicalize().unwrap(),
            joint_map: Some(dir.join("bot.joints.toml").canonicalize().unwrap())
        }
    );
    let found = problems(
        &dir,
        &CONFIG.replace("robot = \"toybot\"", "robot = \"gone.xml\"\njoint_map = \"gone.toml\""),
    );
    has(&found, "robot: file ");
    has(&found, "joint_map: file ");
}

#[test]
fn the_shipped_configs_are_valid_for_the_builtin_robot_and_controller() {
    let configs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
    let load = |name: &str| {
        pipeline::config::load(&configs.join(name), &Vocabulary::builtin())
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let stage1 = load("darwin-stage1.toml");
    assert_eq!(stage1.space.n_var(), 20);
    assert_eq!((stage1.nsga2.population, stage1.nsga2.generations), (200, 200));
    let objectives: Vec<_> = stage1.objectives.iter().map(|o| o.feature).collect();
    assert_eq!(objectives, ["v_mean", "tau_mean", "duty_factor_diff", "cop_distance"]);

    let slopes = load("darwin-slopes.toml");
    let ranges: Vec<_> = slopes.space.tuned.iter().map(|p| (p.id, p.min, p.max)).collect();
    assert_eq!(
        ranges,
        [
            ("period", 0.2, 1.5),
            ("a_flexion_ankle_k", 23.0, 44.0),
            ("a_yield_knee", 0.0, 12.0),
            ("o_hip_yaw", -180.0, 0.0),
            ("o_hip_pitch", -40.0, -20.0),
            ("sigma_flexion_hip", 0.01, 1.0),
            ("sigma_flexion_knee", 0.01, 1.0),
        ]
    );
    assert_eq!(slopes.contexts.points.len(), 13);
    assert_eq!(slopes.front.min.get("v_mean"), Some(&0.0075));

    let quick = load("quick.toml");
    // The demo budget: ~300 short trials (under a minute on 2 cores).
    assert!(quick.trials_per_context() * quick.contexts.points.len() <= 300);
    assert!(quick.trial.duration <= 5.0);
}

#[test]
fn every_size_is_bounded_by_what_one_machine_holds() {
    let dir = scratch!("config-bounds");
    let values: Vec<String> = (0..10_001).map(|i| format!("{}", i as f64 * 0.001)).collect();
    let config = CONFIG
        .replace("values = [0, 4, 8]", &format!("values = [{}]", values.join(", ")))
        .replace("population = 8", "population = 1000000000")
        .replace("generations = 6", "generations = 1000000000")
        .replace("duration = 2.0", "duration = 1e9")
        .replace("seed = 7", "seed = 7\nworkers = 100000");
    let found = problems(&dir, &config);
    has(&found, "nsga2.population: 1000000000 must be at least 4 and at most 100000");
    has(&found, "nsga2.generations: 1000000000 is more than 100000");
    has(&found, "trial.duration: 1000000000.0 must be a positive number of seconds, at most 3600");
    has(&found, "workers: 100000 is more than 1024");
    has(&found, "context: 10001 contexts; at most 10000");
    assert_eq!(found.len(), 5, "{}", found.join("\n"));

    // Each size within its bound, but all of them together too many trials.
    let values: Vec<String> = (0..200).map(|i| format!("{}", i as f64 * 0.1 - 10.0)).collect();
    let config = CONFIG
        .replace("values = [0, 4, 8]", &format!("values = [{}]", values.join(", ")))
        .replace("population = 8", "population = 1000")
        .replace("generations = 6", "generations = 1000");
    assert_eq!(
        problems(&dir, &config),
        ["nsga2: 200 contexts × 1000 generations × 1000 individuals = 200000000 trials; at most \
          100000000 (a store takes about 2000 bytes per trial)"]
    );
}

#[test]
fn a_duration_that_is_no_number_is_its_only_error() {
    let dir = scratch!("config-nan");
    for duration in ["nan", "-5.0", "inf"] {
        let found =
            problems(&dir, &CONFIG.replace("duration = 2.0", &format!("duration = {duration}")));
        assert_eq!(found.len(), 1, "{found:?}");
        has(&found, "trial.duration: ");
    }
}

/// A MuJoCo config on `robot` (TOML string) tuning `tune` with `ranges`.
fn robot_config(robot: &str, tune: &str, ranges: &str) -> String {
    format!(
        r#"
robot = {robot}
controller = "cpg"
objectives = ["v_mean"]
seed = 1
[params]
{tune}
[params.ranges]
{ranges}
[context]
name = "slope"
values = [0]
[trial]
duration = 1.0
[nsga2]
population = 4
generations = 1
"#
    )
}

#[test]
fn without_base_params_the_robot_gives_the_defaults_and_its_search_ranges() {
    let dir = scratch!("config-robot");
    let cpg = control::controller("cpg").unwrap();
    let load = |config: &str| {
        let path = dir.join("robot.toml");
        std::fs::write(&path, config).unwrap();
        pipeline::config::load(&path, &Vocabulary::builtin()).unwrap_or_else(|e| panic!("{e}"))
    };
    // darwin: its shipped file for the untuned parameters, the thesis table
    // searched (so its stores read and resume as before).
    let experiment = load(&robot_config("\"darwin\"", "tune = [\"period\"]", ""));
    let darwin = sim::Robot::load("darwin", None).unwrap();
    let (_, defaults) = darwin.default_params(cpg).unwrap();
    let period = cpg.params().iter().position(|spec| spec.id == "period").unwrap();
    for (index, base) in experiment.space.base.iter().enumerate() {
        assert_eq!(*base, Some(defaults[index]), "parameter {index}");
    }
    let spec = &cpg.params()[period];
    assert_eq!(experiment.space.tuned[0].min, spec.min);
    assert_eq!(experiment.space.tuned[0].max, spec.max);

    // OP3: every parameter tuned in its ranges scaled to OP3's body; an
    // explicit range outside what OP3 allows is refused.
    let op3 = testkit::root().join("models/op3.joints.toml");
    if !testkit::root().join("../shared/robots/robotis_op3").is_dir() {
        return testkit::missing("../shared/robots/robotis_op3 is absent");
    }
    let name = format!("{:?}", op3.display().to_string());
    let experiment = load(&robot_config(&name, "", ""));
    let search = sim::Robot::load(op3.to_str().unwrap(), None).unwrap().param_ranges(cpg).search;
    let tuned: Vec<(f64, f64)> = experiment.space.tuned.iter().map(|p| (p.min, p.max)).collect();
    let scaled: Vec<(f64, f64)> = search.iter().map(|spec| (spec.min, spec.max)).collect();
    assert_eq!(tuned, scaled);
    assert!(search.iter().zip(cpg.params()).any(|(s, t)| (s.min, s.max) != (t.min, t.max)));
    let path = dir.join("wide.toml");
    std::fs::write(&path, robot_config(&name, "tune = [\"period\"]", "period = [0.01, 9]"))
        .unwrap();
    let error = pipeline::config::load(&path, &Vocabulary::builtin()).err().unwrap().to_string();
    assert!(
        error.contains("params.ranges.period: [0.01, 9.0] is outside the allowed range"),
        "{error}"
    );
}
