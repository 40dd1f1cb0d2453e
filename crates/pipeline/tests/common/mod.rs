//! A synthetic world for the pipeline's tests: a "toy" controller with four
//! parameters and an analytic trial (features are smooth functions of the
//! parameters and the slope; some parameter sets fall), so explorations run
//! in milliseconds without MuJoCo.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use control::{Body, Controller, ControllerKind, ParamSpec, Role};
use evaluate::{ErrorShape, ThreadPoolEvaluator};
use features::{Context, Failure, FeatureValues, PenaltyMode, TrialOutcome};
use pipeline::config::{ContextVariable, Experiment, Vocabulary};
use pipeline::explore::{ExploreEnd, Observer, Silent, run as explore};
use store::Store;

pub struct Toy;

pub static TOY_PARAMS: [ParamSpec; 4] = [
    ParamSpec {
        id: "gain",
        thesis_index: 1,
        symbol: "k",
        unit: "1",
        min: 0.0,
        max: 2.0,
        doc: "speed gain",
    },
    ParamSpec {
        id: "stiffness",
        thesis_index: 2,
        symbol: "s",
        unit: "N·m/rad",
        min: 0.0,
        max: 10.0,
        doc: "",
    },
    ParamSpec {
        id: "lean",
        thesis_index: 3,
        symbol: "l",
        unit: "deg",
        min: -30.0,
        max: 30.0,
        doc: "",
    },
    ParamSpec {
        id: "period",
        thesis_index: 4,
        symbol: "T",
        unit: "s",
        min: 0.2,
        max: 1.5,
        doc: "",
    },
];

impl ControllerKind for Toy {
    fn name(&self) -> &'static str {
        "toy"
    }
    fn roles(&self) -> &'static [Role] {
        &[]
    }
    fn params(&self) -> &'static [ParamSpec] {
        &TOY_PARAMS
    }
    fn build(&self, _values: &[f64], _control_period: f64, _body: &Body) -> Box<dyn Controller> {
        unreachable!("the toy controller is never simulated")
    }
}

pub static TOY: Toy = Toy;

pub fn vocabulary() -> Vocabulary {
    Vocabulary {
        robots: vec!["toybot"],
        contexts: vec![
            ContextVariable { name: "slope", unit: "degrees", min: -20.0, max: 20.0 },
            ContextVariable { name: "friction", unit: "1", min: 0.1, max: 2.0 },
        ],
        controllers: vec![&TOY],
        models: None,
    }
}

/// The analytic trial: a walk of 2 s that falls when the lean fights the slope.
pub fn toy_trial(params: &[f64], context: &Context) -> TrialOutcome {
    let [gain, stiffness, lean, period] = [params[0], params[1], params[2], params[3]];
    let slope = context.get("slope").copied().unwrap_or(0.0);
    let duration = 2.0;
    let v_mean = gain * (1.0 - period / 3.0) - 0.01 * slope.abs() - 0.002 * (lean - slope).powi(2);
    let tau_mean = stiffness * stiffness * 0.1 + gain + slope.abs() * 0.05;
    let mut features: FeatureValues = [
        ("v_mean", Some(v_mean)),
        ("tau_mean", Some(tau_mean)),
        ("cop_distance", Some(0.01 * (lean - slope).abs() + 0.001 * stiffness)),
        // Undefined for slow walkers, as real features sometimes are.
        ("duty_factor_diff", if gain > 0.2 { Some(0.1 / gain) } else { None }),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();
    features.insert("traj_mse".into(), Some(lean.abs() * 1e-4));
    let fall = (lean - slope).abs() > 18.0;
    let failure = fall.then(|| {
        (Failure::Fall, duration * (1.0 - (lean - slope).abs() / 60.0), "torso low".to_owned())
    });
    TrialOutcome::new(features, failure, duration, PenaltyMode::TimeScaled)
}

pub const BASE_PARAMS: &str =
    "controller = \"toy\"\n[params]\ngain = 1.0\nstiffness = 5\nlean = 0\nperiod = 1.0\n";

/// A small valid config (3 contexts × 6 generations × 8 individuals).
pub const CONFIG: &str = r#"
robot = "toybot"
controller = "toy"
base_params = "base.toml"
objectives = ["v_mean", "tau_mean", "cop_distance"]
seed = 7

[params]
tune = ["gain", "lean", "stiffness"]
[params.ranges]
lean = [-25, 25]

[context]
name = "slope"
values = [0, 4, 8]

[trial]
duration = 2.0
penalty = "time_scaled"

[nsga2]
population = 8
generations = 6

[front]
min = { v_mean = 0.0 }
"#;

/// Writes `config` (and the base parameter file) into `dir`; returns its path.
pub fn write_config(dir: &Path, config: &str) -> PathBuf {
    std::fs::write(dir.join("base.toml"), BASE_PARAMS).unwrap();
    let path = dir.join("experiment.toml");
    std::fs::write(&path, config).unwrap();
    path
}

pub fn experiment(dir: &Path, config: &str) -> Experiment {
    let path = write_config(dir, config);
    pipeline::config::load(&path, &vocabulary()).unwrap_or_else(|e| panic!("{e}"))
}

pub fn evaluator<F>(workers: usize, experiment: &Experiment, trial: F) -> ThreadPoolEvaluator<F>
where
    F: Fn(&[f64], &Context) -> TrialOutcome + Sync,
{
    let shape = ErrorShape::catalog(experiment.trial.duration, experiment.trial.penalty);
    ThreadPoolEvaluator::new(workers, trial, shape).unwrap()
}

/// Runs a whole exploration into a new store at `store_path`.
pub fn run<F>(
    experiment: &Experiment,
    store_path: &Path,
    workers: usize,
    trial: F,
    observer: &mut dyn Observer,
) -> ExploreEnd
where
    F: Fn(&[f64], &Context) -> TrialOutcome + Sync,
{
    let mut store = Store::open_exploration(store_path, &experiment.description()).unwrap();
    explore(experiment, &mut store, &evaluator(workers, experiment, trial), observer).unwrap()
}

pub fn run_silent(experiment: &Experiment, store_path: &Path, workers: usize) -> ExploreEnd {
    run(experiment, store_path, workers, toy_trial, &mut Silent)
}
