//! The external backend of an explored store: the later phases
//! (sensitivity, adaptation) run their trials with the same worker command
//! and declarations the exploration used, read from the stored canonical
//! experiment, not from the config file.

use serde::Deserialize;
use store::Store;

use super::spec::ExternalBackend;
use crate::config::{RobotChoice, TrialSpec};
use crate::error::LabError;
use crate::setup::TrialSetup;

/// The parts of `Experiment::canonical` an external setup needs.
#[derive(Deserialize)]
struct Canonical {
    robot: serde_json::Value,
    trial: TrialSpec,
    seed: u64,
}

/// The trial setup of `store` when an external backend explored it; None
/// for a MuJoCo store.
pub fn stored_setup(store: &Store) -> Result<Option<TrialSetup>, LabError> {
    let text = store.experiment()?;
    let Some(text) = text else { return Ok(None) };
    let path = store.path().display();
    let unreadable = |e: serde_json::Error| {
        LabError::Failed(format!("{path}: the stored experiment cannot be read: {e}"))
    };
    let canonical: Canonical = serde_json::from_str(&text).map_err(unreadable)?;
    let Some(backend) = canonical.robot.get("external") else { return Ok(None) };
    let backend: ExternalBackend = serde_json::from_value(backend.clone()).map_err(unreadable)?;
    Ok(Some(TrialSetup {
        controller: backend.controller_kind(),
        robot: RobotChoice::External(Box::new(backend)),
        trial: canonical.trial,
        seed: canonical.seed,
    }))
}
