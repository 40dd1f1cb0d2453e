//! The MuJoCo trial backend: the only place where lab meets `sim`.
//!
//! Exploration builds its trials from the validated config ([`Experiment`]);
//! the later phases (sensitivity, adaptation) from what the store recorded
//! ([`TrialSetup`]), so that they need neither the config file nor its base
//! parameter file on disk.

use features::{Context, TrialOutcome};

use crate::config::{Experiment, RobotChoice};
use crate::setup::TrialSetup;

/// The simulator's settings for the experiment's trials.
pub fn trial_settings(experiment: &Experiment) -> sim::TrialSettings {
    settings(&TrialSetup::of(experiment))
}

fn settings(setup: &TrialSetup) -> sim::TrialSettings {
    sim::TrialSettings {
        duration: setup.trial.duration,
        control_period: setup.trial.control_period,
        penalty: setup.trial.penalty,
    }
}

/// Loads the experiment's robot (once; every trial thread shares it) and
/// checks that it fits the controller and the trial settings, so that a
/// mismatch is reported before any store is created.
pub fn load_robot(experiment: &Experiment) -> Result<sim::Robot, sim::SimError> {
    let robot = load_setup_robot(&TrialSetup::of(experiment))?;
    check_contexts(&robot, &experiment.contexts.points)?;
    Ok(robot)
}

/// Loads the robot of a stored setup and checks it as [`load_robot`] does.
pub fn load_setup_robot(setup: &TrialSetup) -> Result<sim::Robot, sim::SimError> {
    let robot = match &setup.robot {
        RobotChoice::Builtin(name) => sim::Robot::load(name.as_str(), None),
        RobotChoice::File { robot, joint_map } => {
            sim::Robot::load(&robot.to_string_lossy(), joint_map.as_deref())
        }
        // An external backend's robot: MuJoCo does not run it.
        RobotChoice::External(_) => {
            Err(sim::SimError::Settings("this robot's trials do not run in MuJoCo".to_owned()))
        }
    }?;
    robot.check_controller(setup.controller)?;
    settings(setup).check(&robot)?;
    Ok(robot)
}

/// Checks that the robot's simulator knows every context's variables and values.
pub fn check_contexts(robot: &sim::Robot, contexts: &[Context]) -> Result<(), sim::SimError> {
    contexts.iter().try_for_each(|context| robot.check_context(context))
}

/// The trial function of `experiment` on `robot`: full parameter vector and
/// context in, outcome out.
pub fn sim_trial<'a>(
    robot: &'a sim::Robot,
    experiment: &'a Experiment,
) -> impl Fn(&[f64], &Context) -> TrialOutcome + Sync + 'a {
    let settings = trial_settings(experiment);
    move |params, context| sim::run_trial(robot, experiment.controller, params, context, &settings)
}

/// Why the trials of a setup cannot run; nothing has run yet.
#[derive(Debug, thiserror::Error)]
pub enum BackendError {
    #[error(transparent)]
    Sim(#[from] sim::SimError),
    #[error(transparent)]
    External(#[from] crate::external::StartError),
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

/// The evaluator of `setup`'s trials on `workers` workers, once `contexts`
/// are checked against the backend: MuJoCo threads in this process, or the
/// worker processes of an external backend (logging in `logs`). Every
/// command that runs trials gets its evaluator here, so a config's
/// `[backend]` serves them all.
pub fn evaluator(
    setup: &TrialSetup,
    contexts: &[Context],
    workers: usize,
    logs: &std::path::Path,
) -> Result<Box<dyn crate::Evaluator>, BackendError> {
    if let RobotChoice::External(backend) = &setup.robot {
        contexts
            .iter()
            .try_for_each(|context| backend.check_context(context))
            .map_err(BackendError::Context)?;
        return Ok(Box::new(crate::external::ExternalEvaluator::start(
            backend,
            &setup.trial,
            workers,
            logs,
        )?));
    }
    let robot = load_setup_robot(setup)?;
    check_contexts(&robot, contexts).map_err(|e| BackendError::Context(e.to_string()))?;
    let shape = setup.error_shape();
    let (settings, controller) = (settings(setup), setup.controller);
    // The evaluator owns the robot; its trial threads share it.
    let trial = move |params: &[f64], context: &Context| {
        sim::run_trial(&robot, controller, params, context, &settings)
    };
    let evaluator = crate::ThreadPoolEvaluator::new(workers, trial, shape)
        .map_err(|source| BackendError::Threads { workers, source })?;
    Ok(Box::new(evaluator))
}
