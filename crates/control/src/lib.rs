//! Walking controllers, independent of any physics engine.
//!
//! A controller reads an [`Observation`] every control period and writes joint
//! targets for the [`Role`]s it drives, in one convention shared by all
//! controllers (see [`Role`]). A joint map (in `sim`) turns roles into a
//! particular model's joints and signs, so one controller drives many robots.
//!
//! Controllers are registered by name ([`controller`]); each declares its open
//! parameters ([`ParamSpec`]) with the ranges the optimizer searches.
//!
//! Model-based controllers may also read the robot's [`Dynamics`] each step
//! ([`Controller::uses_dynamics`]) and command joint torques instead of
//! angles ([`ControllerKind::command`]).

mod cpg;
pub mod defaults;
mod dynamics;
mod params;
mod role;
pub mod wbc;
mod zmp;

pub use cpg::Cpg;
pub use defaults::Size;
pub use dynamics::{DrivenJoint, Dynamics, Frame, Point};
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

    /// Whether this controller reads the robot's [`Dynamics`]: the trial
    /// then calls [`Controller::step_dynamic`] instead of
    /// [`Controller::step`] (measuring the dynamics costs time, so
    /// controllers that do not need it say no).
    fn uses_dynamics(&self) -> bool {
        false
    }

    /// [`Controller::step`] with the robot's dynamics at this instant;
    /// `output` holds one value per role: an angle or a torque (controller
    /// convention, radians or N·m), as [`ControllerKind::command`] says.
    fn step_dynamic(
        &mut self,
        observation: &Observation,
        _dynamics: &Dynamics,
        dt: f64,
        output: &mut [f64],
    ) {
        self.step(observation, dt, output);
    }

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
    /// The roles of [`Self::roles`] it can do without: a robot whose joint
    /// map lacks one still runs it (the trial shows the controller an angle
    /// of 0 for it and drops its target). By default the hip yaws and ankle
    /// rolls, so legs of 5 joints (no ankle roll, as on Unitree H1) or
    /// without hip yaw walk with the joints they have; a controller that
    /// truly needs them says so by returning fewer.
    fn optional_roles(&self) -> &'static [Role] {
        &OPTIONAL_LEG_ROLES
    }
    /// The open parameters, in the controller's own (thesis) order.
    fn params(&self) -> &'static [ParamSpec];
    /// Builds a controller from one value per [`Self::params`] entry (natural
    /// units, inside the ranges), the control period in seconds, and the body
    /// it will drive.
    fn build(&self, values: &[f64], control_period: f64, body: &Body) -> Box<dyn Controller>;
    /// What its outputs are.
    fn command(&self) -> Command {
        Command::Angles
    }
}

/// The leg roles a controller can usually do without: hip yaw (walking
/// straight, it stays 0) and ankle roll (the sole then rolls with the leg).
pub const OPTIONAL_LEG_ROLES: [Role; 4] =
    [Role::LHipYaw, Role::LAnkleRoll, Role::RHipYaw, Role::RAnkleRoll];

/// What a controller's outputs are, one per role.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// Joint target angles, rad: position servos track them.
    Angles,
    /// Joint torques, N·m: motors apply them; the trial turns them into
    /// position servo targets where the actuators are servos.
    Torques,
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
    /// The legs (left, right), when the joint map has each leg's hip pitch,
    /// knee and ankle pitch.
    pub legs: Option<[Leg; 2]>,
    /// Sole length (along x) and width (along y), m, the mean of both feet.
    pub foot: [f64; 2],
}

/// One leg at the role-zero pose (all role angles 0: legs straight), as
/// points in the torso frame (x forward, y left, z up), metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// Where the hip pitch axis crosses the leg.
    pub hip: [f64; 3],
    /// A point of the hip yaw axis and one of the hip roll axis (`hip` on
    /// legs whose hip axes meet there, or that lack those joints): on
    /// Unitree H1 the roll axis passes 0.115 m inside the pitch point.
    pub hip_yaw: [f64; 3],
    pub hip_roll: [f64; 3],
    /// The knee axis.
    pub knee: [f64; 3],
    /// The ankle pitch axis.
    pub ankle: [f64; 3],
    /// A point of the ankle roll axis (`ankle` where it crosses there, or
    /// the leg has no ankle roll).
    pub ankle_roll: [f64; 3],
    /// Centre of the sole.
    pub sole: [f64; 3],
}

/// All registered controller kinds.
pub fn controllers() -> &'static [&'static dyn ControllerKind] {
    &[
        &cpg::CpgKind::OPEN_LOOP,
        &cpg::CpgKind::FEEDBACK,
        &zmp::ZmpKind::OPEN_LOOP,
        &zmp::ZmpKind::STABILIZED,
        &wbc::WbcKind,
    ]
}

/// The controller kind registered under `name`.
pub fn controller(name: &str) -> Option<&'static dyn ControllerKind> {
    controllers().iter().copied().find(|kind| kind.name() == name)
}
