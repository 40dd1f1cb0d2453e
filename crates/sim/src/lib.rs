//! The MuJoCo backend of gaitlab: robots (MJCF + joint map), contexts θ, and
//! the walking trial that turns (robot, controller, parameters, context)
//! into locomotion features. The only crate that touches the physics engine.

mod bench;
mod context;
mod error;
mod hooks;
mod joint_map;
mod manikin;
mod ramp;
mod record;
mod replay;
mod robot;
mod trial;
mod variants;

pub use bench::{StepRates, step_rates};
pub use context::{ContextVariable, check_context, context_names, context_variables};
pub use error::SimError;
pub use record::Recorder;
pub use replay::{ReplayGeom, ReplayRecording, ReplayShape, run_trial_replay};
pub use robot::{ContextRobot, Robot, robot_names};
pub use trial::{
    CONTACT_THRESHOLD_WEIGHT_FRACTION, FALL_HEIGHT_FRACTION, FALL_TILT_DEGREES, TrialSettings,
    run_trial, run_trial_recorded,
};
