//! Errors of robot loading and trial set-up. Physics trouble during a walk is
//! never an error: it is a failed [`features::TrialOutcome`].

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum SimError {
    #[error(
        "unknown robot `{name}`; built-in robots: {allowed}, or give a path to an MJCF file with --joint-map"
    )]
    UnknownRobot { name: String, allowed: String },
    #[error("cannot read {path}: {source}")]
    Read { path: PathBuf, source: std::io::Error },
    #[error("MuJoCo rejected the model {model}: {message}")]
    Model { model: String, message: String },
    #[error("joint map {path}: {message}")]
    JointMap { path: String, message: String },
    #[error(
        "the MJCF file {0} needs a joint map (--joint-map FILE) telling which joint plays which role"
    )]
    MissingJointMap(PathBuf),
    #[error("unknown context `{name}`; allowed: {allowed}")]
    UnknownContext { name: String, allowed: String },
    #[error("context {name} = {} is outside its range {range}", features::number(*value))]
    ContextRange { name: String, value: f64, range: String },
    #[error("context `{name}` applies only to robot `{only}`; robot `{robot}` has a fixed model")]
    ContextNotForRobot { name: String, robot: String, only: &'static str },
    #[error(
        "controller `{controller}` drives role `{role}`, which the joint map of robot `{robot}` does not map"
    )]
    MissingRole { controller: String, robot: String, role: &'static str },
    #[error("{origin}: {message}")]
    Params { origin: String, message: String },
    #[error("{0}")]
    Contexts(String),
    #[error("{0}")]
    Settings(String),
}
