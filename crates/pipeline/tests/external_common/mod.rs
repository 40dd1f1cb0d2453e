//! The toy world of `common`, behind an external worker: the Python
//! fixtures in tests/fixtures/external implement `common::toy_trial`'s
//! formulas, so a run through a worker can be compared exactly with the
//! same run in process.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use evaluate::Evaluator;
use pipeline::Experiment;
use pipeline::explore::{ExploreEnd, Observer, run as explore};
use store::Store;

use crate::common;

pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/external")
}

/// `[backend]` of the analytic robot: the toy controller's parameters
/// (same ids, units and ranges), the features `toy_trial` measures.
pub fn backend_section(command: &str, timeout: f64, retries: u32) -> String {
    format!(
        r#"
[backend]
kind = "external"
command = {command}
cwd = "{cwd}"
timeout = {timeout:?}
retries = {retries}
parameters = [
    {{ name = "gain", min = 0.0, max = 2.0, unit = "1" }},
    {{ name = "stiffness", min = 0.0, max = 10.0, unit = "N·m/rad" }},
    {{ name = "lean", min = -30.0, max = 30.0, unit = "deg" }},
    {{ name = "period", min = 0.2, max = 1.5, unit = "s" }},
]
features = [
    {{ name = "v_mean", unit = "m/s", direction = "maximize" }},
    {{ name = "tau_mean", unit = "N²·m²", direction = "minimize" }},
    {{ name = "cop_distance", unit = "m", direction = "minimize" }},
    {{ name = "duty_factor_diff", unit = "1", direction = "minimize" }},
    {{ name = "traj_mse", unit = "m²", direction = "minimize" }},
]
contexts = [
    {{ name = "slope", min = -20.0, max = 20.0, unit = "degrees" }},
    {{ name = "friction", min = 0.1, max = 2.0, unit = "1" }},
]
"#,
        cwd = fixtures().display()
    )
}

/// `common::CONFIG` with its trials run by `python3 <worker>`.
pub fn config(worker: &str) -> String {
    config_with(worker, 5.0, 1)
}

pub fn config_with(worker: &str, timeout: f64, retries: u32) -> String {
    let robot = common::CONFIG.replace("robot = \"toybot\"", "robot = \"analytic\"");
    format!("{robot}{}", backend_section(&format!("[\"python3\", \"{worker}\"]"), timeout, retries))
}

pub fn experiment(dir: &Path, config: &str) -> Experiment {
    common::experiment(dir, config)
}

/// The evaluator `evaluate::TrialSetup` gives the experiment (logs in `dir/logs`).
pub fn evaluator(experiment: &Experiment, workers: usize, dir: &Path) -> Box<dyn Evaluator> {
    experiment
        .setup()
        .evaluator(&experiment.contexts.points, workers, &dir.join("logs"))
        .unwrap_or_else(|e| panic!("{e}"))
}

pub fn run(
    experiment: &Experiment,
    store_path: &Path,
    workers: usize,
    observer: &mut dyn Observer,
) -> ExploreEnd {
    let mut store = Store::open_exploration(store_path, &experiment.description()).unwrap();
    let dir = store_path.parent().unwrap();
    explore(experiment, &mut store, evaluator(experiment, workers, dir).as_ref(), observer).unwrap()
}

/// A store's dump without its `run` table, the one place where the config
/// text and the backend are recorded: what is left must not depend on who
/// ran the trials.
pub fn results(store_path: &Path) -> String {
    let dump = testkit::dump(store_path);
    let start = dump.find("## run ").expect("a run table");
    let end = dump[start + 3..].find("## ").map_or(dump.len(), |i| start + 3 + i);
    format!("{}{}", &dump[..start], &dump[end..])
}
