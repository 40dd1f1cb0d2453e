//! The shipped CPG parameter file stays valid against the CPG's table.

use control::{Observation, controller, parse_param_file, resolve_params};

#[test]
fn default_cpg_file_parses_resolves_and_runs() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../params/cpg-darwin-default.toml");
    let text = std::fs::read_to_string(path).unwrap_or_else(|error| panic!("{path}: {error}"));
    let (name, named) = parse_param_file(&text).unwrap_or_else(|error| panic!("{path}: {error}"));
    assert_eq!(name, "cpg");
    let kind = controller(&name).expect("cpg is registered");
    let values =
        resolve_params(kind.params(), &named).unwrap_or_else(|error| panic!("{path}: {error}"));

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
