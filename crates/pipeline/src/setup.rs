//! What a trial of a stored experiment needs (robot, controller, trial
//! settings), read back from the store's canonical experiment, so that the
//! phases after exploration run exactly the exploration's trials without
//! the config file or its base parameter file: with MuJoCo, or with the
//! same worker command and declarations an external backend explored with.

use std::path::PathBuf;

use evaluate::external::ExternalBackend;
use evaluate::{Backend, RobotChoice, TrialSetup};
use serde::Deserialize;
use sim::TrialSettings;
use store::Store;

use crate::config::Vocabulary;
use crate::error::Error;

/// The parts of `Experiment::canonical` read back.
#[derive(Deserialize)]
struct Canonical {
    robot: serde_json::Value,
    controller: String,
    trial: TrialSettings,
    seed: u64,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum CanonicalRobot {
    Builtin(String),
    File { file: PathBuf, joint_map: Option<PathBuf> },
}

fn unreadable(store: &Store) -> impl Fn(serde_json::Error) -> Error + '_ {
    move |e| {
        let path = store.path().display();
        Error::Failed(format!("{path}: the stored experiment cannot be read: {e}"))
    }
}

fn canonical(store: &Store) -> Result<Canonical, Error> {
    let text = store.experiment()?.ok_or_else(|| {
        let path = store.path().display();
        Error::usage(format!("{path} holds no experiment; run `gaitlab explore` first"))
    })?;
    serde_json::from_str(&text).map_err(unreadable(store))
}

/// The external backend the store's experiment ran on, if it did.
fn external(store: &Store, canonical: &Canonical) -> Result<Option<ExternalBackend>, Error> {
    canonical
        .robot
        .get("external")
        .map(|backend| serde_json::from_value(backend.clone()).map_err(unreadable(store)))
        .transpose()
}

/// The features the stored experiment's trials report: an external
/// backend's declared ones, else the built-in catalog.
pub fn stored_catalog(store: &Store) -> Result<&'static [features::FeatureInfo], Error> {
    let canonical = canonical(store)?;
    Ok(external(store, &canonical)?.map_or(features::catalog(), |backend| backend.catalog()))
}

/// The setup of the experiment stored in `store`, whichever backend
/// explored it; a MuJoCo controller must be one `vocabulary` knows.
pub fn stored_setup(store: &Store, vocabulary: &Vocabulary) -> Result<TrialSetup, Error> {
    let path = store.path().display();
    let canonical = canonical(store)?;
    if let Some(backend) = external(store, &canonical)? {
        return Ok(TrialSetup {
            controller: backend.controller_kind(),
            robot: RobotChoice::External(Box::new(backend)),
            trial: canonical.trial,
            seed: canonical.seed,
        });
    }
    let controller = vocabulary.controller(&canonical.controller).ok_or_else(|| {
        Error::usage(format!(
            "{path} was explored with controller `{}`, which this program does not have; allowed: {}",
            canonical.controller,
            vocabulary.controller_names().join(", ")
        ))
    })?;
    let robot = match serde_json::from_value(canonical.robot).map_err(unreadable(store))? {
        CanonicalRobot::Builtin(name) => RobotChoice::Builtin(name),
        CanonicalRobot::File { file, joint_map } => RobotChoice::File { robot: file, joint_map },
    };
    Ok(TrialSetup { robot, controller, trial: canonical.trial, seed: canonical.seed })
}

/// The trials the store's exploration ran, for a later command writing to
/// the store (a MuJoCo controller must be a built-in one).
pub fn stored_backend(store: &Store) -> Result<Backend, Error> {
    let setup = stored_setup(store, &Vocabulary::builtin())?;
    Ok(Backend::new(setup, store.path(), store.path()))
}

/// The tuned parameters of a full vector, `id = value`, in genome order.
pub fn tuned_params(store: &Store, params: &[f64]) -> Result<Vec<(String, f64)>, Error> {
    let mut tuned: Vec<(i64, i64, String)> = store
        .parameters()?
        .into_iter()
        .filter_map(|p| p.genome_index.map(|g| (g, p.param_index, p.id)))
        .collect();
    tuned.sort();
    Ok(tuned.into_iter().map(|(_, index, id)| (id, params[index as usize])).collect())
}
