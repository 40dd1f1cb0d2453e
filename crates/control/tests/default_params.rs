//! The shipped CPG parameter files stay valid against the CPG's tables.

use control::{Observation, controller, parse_param_file, resolve_params};

/// Parses and resolves `params/FILE` for its controller, which must be `expected`.
fn load(file: &str, expected: &str) -> (&'static dyn control::ControllerKind, Vec<f64>) {
    let path = format!("{}/../../params/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|error| panic!("{path}: {error}"));
    let (name, named) = parse_param_file(&text).unwrap_or_else(|error| panic!("{path}: {error}"));
    assert_eq!(name, expected);
    let kind = controller(&name).expect("registered");
    let values =
        resolve_params(kind.params(), &named).unwrap_or_else(|error| panic!("{path}: {error}"));
    (kind, values)
}

#[test]
fn default_cpg_file_parses_resolves_and_runs() {
    let (kind, values) = load("cpg-darwin-default.toml", "cpg");
    // It runs: 2 s from a straight-legged pose give finite targets that stay
    // within a few tens of degrees of the crouch.
    let mut cpg = kind.build(&values, 0.008, &control::Body::default());
    let pose = [0.0; 12];
    let mut targets = [0.0; 12];
    for step in 0..=250 {
        let observation = Observation {
            time: step as f64 * 0.008,
            joint_angles: &pose,
            gyro: [0.0; 3],
            torso_quat: [1.0, 0.0, 0.0, 0.0],
            foot_force: [0.0; 2],
        };
        cpg.step(&observation, if step == 0 { 0.0 } else { 0.008 }, &mut targets);
        assert!(targets.iter().all(|t| t.is_finite() && t.abs() < 1.5), "step {step}: {targets:?}");
    }
}

#[test]
fn default_feedback_file_is_the_cpg_file_plus_gains() {
    let (_, open) = load("cpg-darwin-default.toml", "cpg");
    let (kind, feedback) = load("cpg-feedback-darwin-default.toml", "cpg_feedback");
    assert_eq!(feedback[..open.len()], open[..], "the thesis's 20 parameters agree");
    let gains = kind.params()[open.len()..].iter().zip(&feedback[open.len()..]);
    let on: Vec<_> = gains.filter(|(_, gain)| **gain != 0.0).map(|(spec, _)| spec.id).collect();
    assert_eq!(on, ["fb_pitch", "fb_roll", "fb_slope"]);
}
