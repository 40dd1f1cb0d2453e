//! The MuJoCo-Python example worker (examples/external/mujoco_worker.py):
//! real physics behind the protocol. Needs the `mujoco` Python package
//! (scripts/setup-python-mujoco.sh); the test says SKIPPED and passes
//! without it, but under `CI=true`, where it fails.

use std::path::Path;
use std::process::{Command, Stdio};

use features::Context;

fn has_mujoco_bindings() -> bool {
    Command::new("python3")
        .args(["-c", "import mujoco"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

#[test]
fn the_mujoco_worker_runs_darwin_trials_that_depend_on_the_request_only() {
    if !has_mujoco_bindings() {
        return testkit::missing("python3 cannot import mujoco (pip install mujoco)");
    }
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/external/mujoco.toml");
    let experiment = pipeline::config::load(&config, &pipeline::Vocabulary::builtin())
        .unwrap_or_else(|e| panic!("{e}"));
    let logs = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("external-mujoco-{}", std::process::id()));
    let evaluator = experiment.setup().evaluator(&[], 2, &logs).unwrap_or_else(|e| panic!("{e}"));
    // period, hip, knee, roll amplitudes: standing still, and a sinusoidal gait twice.
    let batch =
        vec![vec![0.5, 0.0, 0.0, 0.0], vec![0.5, 0.1, 0.2, 0.08], vec![0.5, 0.1, 0.2, 0.08]];
    let results =
        evaluator.evaluate(&batch, &Context::from([("slope".to_owned(), 0.0)]), &|_| {}).unwrap();
    let stand = &results[0].outcome;
    assert!(stand.success, "the stand keyframe holds for 5 s: {stand:?}");
    assert!(stand.features["v_mean"].unwrap().abs() < 0.01, "{stand:?}");
    let walk = &results[1].outcome;
    assert!(walk.features["tau_total"].unwrap() > stand.features["tau_total"].unwrap(), "{walk:?}");
    assert_eq!(
        results[1].outcome, results[2].outcome,
        "the same request, the same answer, in either worker"
    );
}
