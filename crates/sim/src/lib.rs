//! The MuJoCo backend of gaitlab: robots (MJCF + joint map), contexts θ, and
//! the walking trial that turns (robot, controller, parameters, context)
//! into locomotion features. The only crate that touches the physics engine.

mod actuation;
mod bench;
mod check;
mod context;
mod dynamics;
mod error;
mod hooks;
mod joint_map;
mod manikin;
mod push;
mod ramp;
mod record;
mod replay;
mod robot;
mod sole;
mod steady;
mod trial;
mod variants;
mod workspace;

pub use bench::{TrialCost, trial_cost};
pub use check::{
    ControllerLine, Direction, HeldLine, Margin, RobotCheck, RoleLine, STAND_SECONDS, Stand,
    Verdict, check_robot,
};
pub use context::{ContextVariable, check_context, context_names, context_variables};
pub use error::SimError;
pub use hooks::panic_text;
pub use push::{Push, run_trial_pushed};
pub use record::Recorder;
pub use replay::{ReplayRecording, run_trial_replay};
pub use robot::{ContextRobot, ParamRanges, ParamSource, Robot, StartPose, robot_names};
pub use steady::{MIN_SWING, PERIOD_TOLERANCE, Steady, Stop};
pub use trial::{
    CONTACT_THRESHOLD_WEIGHT_FRACTION, FALL_HEIGHT_FRACTION, FALL_TILT_DEGREES, MAX_DURATION,
    TrialSettings, duration_problem, run_trial, run_trial_recorded,
};
