//! Walking controllers, independent of any physics engine.
//!
//! A controller reads an [`Observation`] every control period and writes joint
//! targets for the [`Role`]s it drives, in one convention shared by all
//! controllers (see [`Role`]). A joint map (in `sim`) turns roles into a
//! particular model's joints and signs, so one controller drives many robots.
//!
//! Controllers are registered by name ([`controller`]); each declares its open
//! parameters ([`ParamSpec`]) with the ranges the optimizer searches.

mod cpg;
mod params;
mod role;
mod zmp;

pub use cpg::Cpg;
pub use params::{ParamError, ParamSpec, parse_param_file, resolve_params};
pub use role::Role;

/// What a controller sees at one control instant.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// Seconds since the start of the trial.
    pub time: f64,
    /// Measured joint angles in radians, in the controller convention, one per
    /// role of [`ControllerKind::roles`] in that order.
    pub joint_angles: &'a [f64],
    /// Torso angular velocity in the torso frame, rad/s.
    pub gyro: [f64; 3],
    /// Torso orientation as a unit quaternion (w, x, y, z) in the world frame.
    pub torso_quat: [f64; 4],
    /// Summed normal contact force under the left and right foot, N.
    pub foot_force: [f64; 2],
}

/// One running controller (one per trial).
pub trait Controller: Send {
    /// Advances the controller by `dt` seconds and writes one target angle
    /// (radians, controller convention) per role into `targets`. The first
    /// call has `dt = 0` and sees the initial pose.
    fn step(&mut self, observation: &Observation, dt: f64, targets: &mut [f64]);

    /// Where the controller intends the torso to be at `time`, as (x, y) in
    /// metres relative to its start, in the walking frame. `None` means a
    /// straight line along +x through the start (controllers without a plan).
    fn intended_position(&self, _time: f64) -> Option<[f64; 2]> {
        None
    }
}

/// A kind of controller: its roles, open parameters, and how to build one.
pub trait ControllerKind: Sync {
    /// Stable name used in configs and the CLI, e.g. `cpg`.
    fn name(&self) -> &'static str;
    /// The joint roles this controller drives, in the order of its targets.
    fn roles(&self) -> &'static [Role];
    /// The open parameters, in the controller's own (thesis) order.
    fn params(&self) -> &'static [ParamSpec];
    /// Builds a controller from one value per [`Self::params`] entry (natural
    /// units, inside the ranges), the control period in seconds, and the body
    /// it will drive.
    fn build(&self, values: &[f64], control_period: f64, body: &Body) -> Box<dyn Controller>;
}

/// What a controller may know of the robot it drives, measured from the
/// model by the simulator (so model-based controllers need no hard-coded
/// geometry).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Body {
    /// Total mass, kg.
    pub mass: f64,
    /// Height of the torso origin above the soles in the initial pose, m.
    pub torso_height: f64,
    /// Whole-body centre of mass in the initial pose, in the torso frame
    /// (x forward, y left, z up), m.
    pub com: [f64; 3],
    /// The legs (left, right), when the joint map has every leg role.
    pub legs: Option<[Leg; 2]>,
}

/// One leg at the role-zero pose (all role angles 0: legs straight), as
/// points in the torso frame (x forward, y left, z up), metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// Where the hip pitch axis crosses the leg.
    pub hip: [f64; 3],
    /// The knee axis.
    pub knee: [f64; 3],
    /// The ankle pitch axis.
    pub ankle: [f64; 3],
    /// Centre of the sole.
    pub sole: [f64; 3],
}

/// All registered controller kinds.
pub fn controllers() -> &'static [&'static dyn ControllerKind] {
    &[&cpg::CpgKind::OPEN_LOOP, &cpg::CpgKind::FEEDBACK, &zmp::ZmpKind]
}

/// The controller kind registered under `name`.
pub fn controller(name: &str) -> Option<&'static dyn ControllerKind> {
    controllers().iter().copied().find(|kind| kind.name() == name)
}
