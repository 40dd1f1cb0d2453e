//! What a trial of a stored experiment needs (robot, controller, trial
//! settings), read back from the store's canonical experiment, so that the
//! phases after exploration run exactly the exploration's trials without
//! the config file or its base parameter file.

use std::path::PathBuf;

use control::ControllerKind;
use features::FeatureInfo;
use serde::Deserialize;
use store::Store;

use crate::config::{Experiment, RobotChoice, TrialSpec, Vocabulary};
use crate::error::LabError;
use crate::evaluate::ErrorShape;

#[derive(Clone)]
pub struct TrialSetup {
    pub robot: RobotChoice,
    pub controller: &'static dyn ControllerKind,
    pub trial: TrialSpec,
    /// The experiment's seed (later phases derive their streams from it).
    pub seed: u64,
}

/// The parts of `Experiment::canonical` read back.
#[derive(Deserialize)]
struct Canonical {
    robot: CanonicalRobot,
    controller: String,
    trial: TrialSpecJson,
    seed: u64,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum CanonicalRobot {
    Builtin(String),
    File { file: PathBuf, joint_map: Option<PathBuf> },
}

#[derive(Deserialize)]
struct TrialSpecJson {
    duration: f64,
    control_period: f64,
    penalty: features::PenaltyMode,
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

    pub fn of(experiment: &Experiment) -> Self {
        TrialSetup {
            robot: experiment.robot.clone(),
            controller: experiment.controller,
            trial: experiment.trial,
            seed: experiment.seed,
        }
    }

    /// The setup of the experiment stored in `store`, whichever backend
    /// explored it; a MuJoCo controller must be one `vocabulary` knows.
    pub fn from_store(store: &Store, vocabulary: &Vocabulary) -> Result<Self, LabError> {
        if let Some(setup) = crate::external::stored_setup(store)? {
            return Ok(setup);
        }
        let text = store.experiment()?;
        let path = store.path().display();
        let text = text.ok_or_else(|| {
            LabError::usage(format!("{path} holds no experiment; run `gaitlab explore` first"))
        })?;
        let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
            LabError::Failed(format!("{path}: the stored experiment cannot be read: {e}"))
        })?;
        let canonical: Canonical = serde_json::from_value(value).map_err(|e| {
            LabError::Failed(format!("{path}: the stored experiment cannot be read: {e}"))
        })?;
        let controller = vocabulary.controller(&canonical.controller).ok_or_else(|| {
            LabError::usage(format!(
                "{path} was explored with controller `{}`, which this program does not have; allowed: {}",
                canonical.controller,
                vocabulary.controller_names().join(", ")
            ))
        })?;
        let robot = match canonical.robot {
            CanonicalRobot::Builtin(name) => RobotChoice::Builtin(name),
            CanonicalRobot::File { file, joint_map } => {
                RobotChoice::File { robot: file, joint_map }
            }
        };
        let trial = TrialSpec {
            duration: canonical.trial.duration,
            control_period: canonical.trial.control_period,
            penalty: canonical.trial.penalty,
        };
        Ok(TrialSetup { robot, controller, trial, seed: canonical.seed })
    }
}
