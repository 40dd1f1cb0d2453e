//! Trials reuse their robot's model copies and data (one per worker and
//! context): every trial must come out exactly as it would on a robot loaded
//! just for it, whatever ran before on the reused workspace — another
//! context, other masses, a fall, an explosion, a MuJoCo error, a panic.

mod common;

use std::path::{Path, PathBuf};

use common::*;
use control::ControllerKind;
use features::{Context, Failure, TrialOutcome};
use sim::{Robot, TrialSettings, run_trial};

fn settings(duration: f64) -> TrialSettings {
    TrialSettings { duration, ..TrialSettings::default() }
}

/// One trial of a sequence: controller, parameters, context, duration, and
/// how it must end (checked, so that the sequence really covers each case).
struct Step<'a> {
    controller: &'a dyn ControllerKind,
    params: Vec<f64>,
    context: Context,
    duration: f64,
    failure: Option<Failure>,
}

fn step<'a>(
    controller: &'a dyn ControllerKind,
    params: Vec<f64>,
    context: Context,
    duration: f64,
    failure: Option<Failure>,
) -> Step<'a> {
    Step { controller, params, context, duration, failure }
}

/// Runs `steps` in order on one robot, and each again on a robot loaded for
/// it alone; the outcomes must be identical to the bit.
fn assert_reuse_changes_nothing(load: impl Fn() -> Robot, steps: &[Step]) {
    let shared = load();
    let run = |robot: &Robot, s: &Step| -> TrialOutcome {
        run_trial(robot, s.controller, &s.params, &s.context, &settings(s.duration))
    };
    // Twice through, so that every trial also follows every other one.
    for round in 0..2 {
        for (i, s) in steps.iter().enumerate() {
            let reused = run(&shared, s);
            assert_eq!(reused.failure, s.failure, "round {round}, trial {i}: {reused:?}");
            let fresh = run(&load(), s);
            assert_eq!(
                format!("{reused:?}"),
                format!("{fresh:?}"),
                "round {round}, trial {i} ({:?}) differs on a reused workspace",
                s.context
            );
        }
    }
}

#[test]
fn reused_workspaces_give_the_outcomes_of_fresh_ones_on_darwin() {
    let mut wild = default_params();
    set(&mut wild, "o_hip_roll", -60.0);
    set(&mut wild, "a_flexion_hip", 80.0);
    let (mut error, _) = hold();
    // SAFETY: mju_error with a plain message (no format directives).
    error.misbehave =
        Some(|| unsafe { mujoco_rs::mujoco_c::mju_error(c"solver gave up".as_ptr()) });
    let (mut panicking, _) = hold();
    panicking.misbehave = Some(|| panic!("controller bug"));
    let (holding, _) = hold();
    let steps = [
        step(cpg(), default_params(), context(&[]), 2.0, None),
        // Lying on the floor at the end: many contacts, large warm start.
        step(cpg(), wild, context(&[("friction", 0.5)]), 3.0, Some(Failure::Fall)),
        step(cpg(), default_params(), context(&[("mass_scale", 1.3)]), 2.0, None),
        step(cpg(), default_params(), context(&[("slope", 10.0)]), 2.0, Some(Failure::Fall)),
        step(&error, vec![], context(&[("mass_scale", 0.8)]), 2.0, Some(Failure::Error)),
        step(cpg(), default_params(), context(&[("mass_scale", 0.8)]), 2.0, None),
        step(&panicking, vec![], context(&[]), 2.0, Some(Failure::Error)),
        step(&holding, vec![], context(&[("slope", 2.0), ("friction", 0.7)]), 1.5, None),
    ];
    assert_reuse_changes_nothing(darwin, &steps);
}

#[test]
fn reused_workspaces_give_the_outcomes_of_fresh_ones_on_the_manikin() {
    let (holding, _) = hold();
    let (holding_again, _) = hold();
    let size = |height: f64, mass: f64, more: &[(&str, f64)]| {
        let mut pairs = vec![("height", height), ("mass", mass)];
        pairs.extend_from_slice(more);
        context(&pairs)
    };
    let steps = [
        step(&holding, vec![], size(1.6, 51.2, &[]), 1.0, None),
        step(&holding_again, vec![], size(1.6, 51.2, &[("mass_scale", 1.2)]), 1.0, None),
        step(cpg(), default_params(), size(1.9, 108.3, &[("slope", 3.0)]), 1.0, None),
        step(cpg(), default_params(), context(&[("mass_scale", 0.9)]), 1.0, None),
    ];
    let outcomes: Vec<_> = steps
        .iter()
        .map(|s| run_trial(&manikin(), s.controller, &s.params, &s.context, &settings(1.0)))
        .collect();
    // Whatever these trials do on the manikin, they must do it again.
    let steps: Vec<Step> = steps
        .into_iter()
        .zip(&outcomes)
        .map(|(s, outcome)| Step { failure: outcome.failure, ..s })
        .collect();
    assert_reuse_changes_nothing(manikin, &steps);
}

#[test]
fn every_controller_gives_the_outcomes_of_fresh_workspaces_on_ramps_and_floors() {
    // Each registered controller on the built-in robot its defaults are
    // for, between ramps (a model compiled per angle) and friction changes:
    // what a worker does in an exploration, in any order.
    for kind in control::controllers() {
        let robot = if kind.name().starts_with("cpg") { "darwin" } else { "icub" };
        let load = || Robot::load(robot, None).expect("built-in robot loads");
        let (_, params) = load().default_params(*kind).expect("default parameters");
        let contexts = [context(&[("ramp", 6.0)]), context(&[("friction", 0.6)]), context(&[])];
        let steps: Vec<Step> = contexts
            .into_iter()
            .map(|context| {
                let failure = run_trial(&load(), *kind, &params, &context, &settings(1.0)).failure;
                step(*kind, params.clone(), context, 1.0, failure)
            })
            .collect();
        assert_reuse_changes_nothing(load, &steps);
    }
}

fn manikin() -> Robot {
    Robot::load("manikin", None).expect("the manikin is built in")
}

#[test]
fn an_exploded_trial_leaves_nothing_behind() {
    // Servos so stiff that MuJoCo's accelerations blow up at the first step
    // at the model's own masses, while heavier bodies only fall over.
    let dir = std::env::temp_dir().join(format!("gaitlab-reuse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let xml = std::fs::read_to_string(repo.join("models/darwin.xml")).unwrap();
    let stiff = r#"<position kp="1e5" kv="0.3""#;
    let text = xml.replace(r#"<position kp="20" kv="0.3" forcerange="-2.5 2.5""#, stiff);
    assert!(text.contains(stiff), "darwin.xml's servo defaults changed: update this test");
    let model: PathBuf = dir.join("stiff-darwin.xml");
    std::fs::write(&model, text).unwrap();
    let map = repo.join("models/darwin.joints.toml");
    let load = || Robot::load(model.to_str().unwrap(), Some(&map)).unwrap();
    let steps = [
        step(cpg(), default_params(), context(&[]), 1.0, Some(Failure::Explosion)),
        step(cpg(), default_params(), context(&[]), 1.0, Some(Failure::Explosion)),
        step(cpg(), default_params(), context(&[("mass_scale", 3.0)]), 1.0, Some(Failure::Fall)),
    ];
    assert_reuse_changes_nothing(load, &steps);
    std::fs::remove_dir_all(&dir).unwrap();
}
