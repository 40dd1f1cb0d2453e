//! `gaitlab.trial` and `gaitlab.trials`: walks on MuJoCo, as `gaitlab
//! trial` runs them, with the GIL released while they simulate.

use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use control::ControllerKind;
use evaluate::ErrorShape;
use features::{Context, PenaltyMode, TrialOutcome};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use sim::{Recorder, Robot, TrialSettings};

use crate::errors::{self, usage};

/// One trial as the Python layer passes it: every keyword of `gaitlab.trial`
/// (None where the library's default applies).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct Request {
    robot: String,
    joint_map: Option<PathBuf>,
    controller: String,
    params: Option<BTreeMap<String, f64>>,
    params_file: Option<PathBuf>,
    context: Option<Context>,
    duration: Option<f64>,
    control_period: Option<f64>,
    penalty: Option<String>,
    record: bool,
}

/// A checked trial, ready to run.
struct Spec {
    robot: Arc<Robot>,
    kind: &'static dyn ControllerKind,
    params: Vec<f64>,
    context: Context,
    settings: TrialSettings,
    record: bool,
}

/// What a trial gave.
struct Walked {
    outcome: TrialOutcome,
    wall_time: f64,
    /// The time series as CSV, when recorded.
    series: Option<String>,
}

type Robots = HashMap<(String, Option<PathBuf>), Arc<Robot>>;

impl Spec {
    /// Checks everything `gaitlab trial` checks, with its messages; a robot
    /// is loaded once per batch.
    fn new(request: Request, robots: &mut Robots) -> PyResult<Spec> {
        let key = (request.robot.clone(), request.joint_map.clone());
        let robot = match robots.get(&key) {
            Some(robot) => robot.clone(),
            None => {
                let robot = Arc::new(
                    Robot::load(&request.robot, request.joint_map.as_deref()).map_err(usage)?,
                );
                robots.insert(key, robot.clone());
                robot
            }
        };
        let kind = control::controller(&request.controller).ok_or_else(|| {
            let names: Vec<_> = control::controllers().iter().map(|k| k.name()).collect();
            usage(format!(
                "unknown controller `{}`; allowed: {}",
                request.controller,
                names.join(", ")
            ))
        })?;
        robot.check_controller(kind).map_err(usage)?;
        let params = params(&robot, kind, &request)?;
        let context = request.context.unwrap_or_default();
        robot.check_context(&context).map_err(usage)?;
        let defaults = TrialSettings::default();
        let penalty = match request.penalty.as_deref() {
            None => defaults.penalty,
            Some("fixed") => PenaltyMode::Fixed,
            Some("time-scaled" | "time_scaled") => PenaltyMode::TimeScaled,
            Some(other) => {
                return Err(usage(format!("penalty `{other}`: allowed: fixed, time-scaled")));
            }
        };
        let settings = TrialSettings {
            duration: request.duration.unwrap_or(defaults.duration),
            control_period: request.control_period.unwrap_or(defaults.control_period),
            penalty,
            ..defaults
        };
        settings.check(&robot).map_err(usage)?;
        Ok(Spec { robot, kind, params, context, settings, record: request.record })
    }

    /// The walk; a panic of the controller or simulator is a failed trial.
    fn run(&self) -> Walked {
        let recorder = RefCell::new(self.record.then(Recorder::in_memory));
        let walk = |params: &[f64], context: &Context| {
            let mut recorder = recorder.borrow_mut();
            sim::run_trial_recorded(
                &self.robot,
                self.kind,
                params,
                context,
                &self.settings,
                recorder.as_mut(),
            )
        };
        let shape = ErrorShape::catalog(self.settings.duration, self.settings.penalty);
        let result = evaluate::run_isolated(&walk, &self.params, &self.context, &shape);
        let series = recorder.into_inner().and_then(Recorder::into_csv);
        Walked { outcome: result.outcome, wall_time: result.wall_time, series }
    }

    /// The result as `gaitlab trial --json` reports it, plus the wall time
    /// and the series.
    fn result<'py>(&self, py: Python<'py>, walked: Walked) -> PyResult<Bound<'py, PyDict>> {
        let outcome = walked.outcome;
        let named: BTreeMap<&str, f64> =
            self.kind.params().iter().map(|p| p.id).zip(self.params.iter().copied()).collect();
        let result = PyDict::new(py);
        result.set_item("robot", self.robot.name())?;
        result.set_item("controller", self.kind.name())?;
        result.set_item("success", outcome.success)?;
        result.set_item("failure", outcome.failure.map(|f| f.as_str()))?;
        result.set_item("reason", outcome.reason)?;
        result.set_item("fall_time", outcome.fall_time)?;
        result.set_item("duration", outcome.duration)?;
        result.set_item("context", &self.context)?;
        result.set_item("params", named)?;
        result.set_item("features", outcome.features)?;
        result.set_item("penalized", outcome.penalized)?;
        result.set_item("wall_time", walked.wall_time)?;
        result.set_item("series", walked.series)?;
        Ok(result)
    }
}

/// The full parameter vector, as `gaitlab trial` resolves it:
/// `params_file` (else the robot's default for the controller), with
/// `params` replacing its values.
fn params(robot: &Robot, kind: &dyn ControllerKind, request: &Request) -> PyResult<Vec<f64>> {
    let overrides: Vec<(String, f64)> =
        request.params.clone().unwrap_or_default().into_iter().collect();
    let (_, values) =
        robot.load_params(kind, request.params_file.as_deref(), &overrides).map_err(usage)?;
    Ok(values)
}

/// One walk.
#[pyfunction]
pub fn trial(py: Python<'_>, request: Request) -> PyResult<Bound<'_, PyDict>> {
    let start = Instant::now();
    let (spec, walked) = py.detach(|| {
        let spec = Spec::new(request, &mut Robots::new())?;
        let walked = spec.run();
        PyResult::Ok((spec, walked))
    })?;
    LAST_RUST_SECONDS.store(start.elapsed().as_secs_f64().to_bits(), Ordering::Relaxed);
    spec.result(py, walked)
}

/// Walks in parallel on `workers` threads (default: every core), results
/// in the order asked; each is what `trial` gives for it, whatever the
/// number of workers. Signals are handled between rounds of trials, so
/// Ctrl-C raises KeyboardInterrupt within a round.
#[pyfunction]
#[pyo3(signature = (requests, workers=None))]
pub fn trials(
    py: Python<'_>,
    requests: Vec<Request>,
    workers: Option<usize>,
) -> PyResult<Vec<Bound<'_, PyDict>>> {
    let mut robots = Robots::new();
    let specs =
        requests.into_iter().map(|r| Spec::new(r, &mut robots)).collect::<PyResult<Vec<_>>>()?;
    let workers = evaluate::workers(workers).map_err(|e| errors::setup(e, usage))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers)
        .thread_name(|index| format!("gaitlab-trial-{index}"))
        .build()
        .map_err(|e| errors::Error::new_err(format!("cannot start {workers} threads: {e}")))?;
    let round = 4 * workers;
    let mut walked = Vec::with_capacity(specs.len());
    for chunk in specs.chunks(round) {
        let ran: Vec<Walked> =
            py.detach(|| pool.install(|| chunk.par_iter().map(Spec::run).collect()));
        walked.extend(ran);
        py.check_signals()?;
    }
    specs.iter().zip(walked).map(|(spec, walked)| spec.result(py, walked)).collect()
}

/// Seconds the last [`trial`] spent in Rust (checks, robot load, walk),
/// as f64 bits: the overhead benchmark compares it with the whole call.
static LAST_RUST_SECONDS: AtomicU64 = AtomicU64::new(0);

/// For the overhead benchmark (python/bench/overhead.py): seconds that the
/// last `trial` call spent in Rust, without Python's argument and result
/// conversions.
#[pyfunction]
#[pyo3(name = "_last_rust_seconds")]
pub fn last_rust_seconds() -> f64 {
    f64::from_bits(LAST_RUST_SECONDS.load(Ordering::Relaxed))
}
