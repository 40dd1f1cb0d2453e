//! What a trial needs (robot, controller, trial settings) and who runs it:
//! MuJoCo threads in this process, or the worker processes of an external
//! backend. Every command that runs trials gets its evaluator here, so a
//! config's `[backend]` serves them all.

use std::path::{Path, PathBuf};

use control::ControllerKind;
use features::{Context, FeatureInfo, TrialOutcome};
use sim::TrialSettings;

use crate::external::{ExternalBackend, ExternalEvaluator, StartError};
use crate::{ErrorShape, Evaluator, SetupError, ThreadPoolEvaluator};

#[derive(Debug, Clone, PartialEq)]
pub enum RobotChoice {
    /// A robot the simulator ships, e.g. `darwin`.
    Builtin(String),
    /// A model file: an MJCF file with its joint map, or a joint map whose
    /// `model` field names the MJCF (absolute paths).
    File { robot: PathBuf, joint_map: Option<PathBuf> },
    /// A robot (simulated or physical) behind external worker processes
    /// (`[backend] kind = "external"`): gaitlab knows what the config declares.
    External(Box<ExternalBackend>),
}

/// Everything a trial of an experiment needs, whether it comes from a
/// validated config or from what a store recorded.
#[derive(Clone)]
pub struct TrialSetup {
    pub robot: RobotChoice,
    pub controller: &'static dyn ControllerKind,
    pub trial: TrialSettings,
    /// The experiment's seed (later phases derive their streams from it).
    pub seed: u64,
}

/// Why the trials of a setup cannot run; nothing has run yet.
#[derive(Debug, thiserror::Error)]
pub enum BackendError {
    #[error(transparent)]
    Sim(#[from] sim::SimError),
    #[error(transparent)]
    External(#[from] StartError),
    #[error("{0}")]
    Context(String),
    #[error("cannot start {workers} worker threads: {source}")]
    Threads { workers: usize, source: rayon::ThreadPoolBuildError },
}

impl BackendError {
    /// Whether the user's input (config, store, worker declarations) is at fault.
    pub fn is_usage(&self) -> bool {
        match self {
            BackendError::Sim(_) | BackendError::Context(_) => true,
            BackendError::External(error) => error.usage,
            BackendError::Threads { .. } => false,
        }
    }
}

impl TrialSetup {
    /// The features its trials report: the external backend's declared
    /// ones, else the built-in catalog.
    pub fn catalog(&self) -> &'static [FeatureInfo] {
        match &self.robot {
            RobotChoice::External(backend) => backend.catalog(),
            _ => features::catalog(),
        }
    }

    /// What one of its trials that could not run reports.
    pub fn error_shape(&self) -> ErrorShape {
        ErrorShape {
            feature_names: self.catalog().iter().map(|f| f.name).collect(),
            duration: self.trial.duration,
            penalty: self.trial.penalty,
        }
    }

    /// Loads the robot (once; every trial thread shares it) and checks that
    /// it fits the controller and the trial settings.
    pub fn load_robot(&self) -> Result<sim::Robot, sim::SimError> {
        let robot = match &self.robot {
            RobotChoice::Builtin(name) => sim::Robot::load(name.as_str(), None),
            RobotChoice::File { robot, joint_map } => {
                sim::Robot::load(&robot.to_string_lossy(), joint_map.as_deref())
            }
            // An external backend's robot: MuJoCo does not run it.
            RobotChoice::External(_) => {
                Err(sim::SimError::Settings("this robot's trials do not run in MuJoCo".to_owned()))
            }
        }?;
        robot.check_controller(self.controller)?;
        self.trial.check(&robot)?;
        Ok(robot)
    }

    /// The MuJoCo trial of this setup on `robot`: full parameter vector and
    /// context in, outcome out.
    pub fn sim_trial<'a>(
        &self,
        robot: &'a sim::Robot,
    ) -> impl Fn(&[f64], &Context) -> TrialOutcome + Sync + 'a {
        let (controller, settings) = (self.controller, self.trial);
        move |params, context| sim::run_trial(robot, controller, params, context, &settings)
    }

    /// The evaluator of its trials on `workers` workers, once `contexts`
    /// are checked against the backend: MuJoCo threads in this process, or
    /// the worker processes of an external backend (logging in `logs`).
    pub fn evaluator(
        &self,
        contexts: &[Context],
        workers: usize,
        logs: &Path,
    ) -> Result<Box<dyn Evaluator>, BackendError> {
        if let RobotChoice::External(backend) = &self.robot {
            contexts
                .iter()
                .try_for_each(|context| backend.check_context(context))
                .map_err(BackendError::Context)?;
            return Ok(Box::new(ExternalEvaluator::start(backend, &self.trial, workers, logs)?));
        }
        let robot = self.load_robot()?;
        check_contexts(&robot, contexts).map_err(|e| BackendError::Context(e.to_string()))?;
        let shape = self.error_shape();
        let (settings, controller) = (self.trial, self.controller);
        // The evaluator owns the robot; its trial threads share it.
        let trial = move |params: &[f64], context: &Context| {
            sim::run_trial(&robot, controller, params, context, &settings)
        };
        let evaluator = ThreadPoolEvaluator::new(workers, trial, shape)
            .map_err(|source| BackendError::Threads { workers, source })?;
        Ok(Box::new(evaluator))
    }
}

/// Checks that the robot's simulator knows every context's variables and values.
pub fn check_contexts(robot: &sim::Robot, contexts: &[Context]) -> Result<(), sim::SimError> {
    contexts.iter().try_for_each(|context| robot.check_context(context))
}

/// Where the workers of the command writing to `store` log: `runs/x.sqlite`
/// → `runs/x.workers/`, beside the store.
pub fn log_folder(store: &Path) -> PathBuf {
    store.with_extension("workers")
}

/// The trials of an experiment, run by its backend, for a command writing a
/// store: MuJoCo, or the external worker processes the config declares
/// (they log beside the store).
#[derive(Clone)]
pub struct Backend {
    pub setup: TrialSetup,
    logs: PathBuf,
    /// The config or store they come from, for messages.
    source: PathBuf,
}

impl Backend {
    /// The trials of `setup` (from `source`, a config or a store) for a
    /// command writing `store`.
    pub fn new(setup: TrialSetup, source: &Path, store: &Path) -> Backend {
        Backend { setup, logs: log_folder(store), source: source.to_owned() }
    }

    /// The evaluator of `workers` workers once `contexts` are checked (a
    /// context the backend refuses is reported as given in `what`, e.g.
    /// `--contexts slope=0:12:1`).
    pub fn evaluator(
        &self,
        contexts: &[Context],
        what: &str,
        workers: usize,
    ) -> Result<Box<dyn Evaluator>, SetupError> {
        self.setup.evaluator(contexts, workers, &self.logs).map_err(|error| match error {
            BackendError::Context(message) => SetupError::usage(format!("{what}: {message}")),
            error => SetupError {
                message: format!("{}: {error}", self.source.display()),
                usage: error.is_usage(),
            },
        })
    }

    /// The same trials run by MPI rank `rank`: external workers log apart.
    pub fn for_rank(self, rank: usize) -> Backend {
        Backend { logs: self.logs.join(format!("rank-{rank}")), ..self }
    }
}
