//! The robot check (`gaitlab robot MAP`): what a user runs on a robot they
//! brought before exploring it. It reports the body measures, the start
//! pose, every role's joint, sign, offset, actuator and torque limits, the
//! joints held without a role, the stiffness margin of ankles and knees,
//! the direction each role moves (from the kinematics, one role at a time)
//! and how each controller's neutral pose stands for a few seconds; it
//! lists the problems (a sign that looks wrong, a crouch that tilts the
//! soles, no controller that can stand the robot) and the warnings.
//!
//! Maps that make no sense (a joint in two roles, one body as both feet, a
//! foot that is the torso or holds it) never get here: [`Robot::load`]
//! refuses them.

use std::fmt;

use control::{ControllerKind, Role, Size, defaults};
use features::Context;
use mujoco_rs::prelude::*;

use crate::actuation::{ActuatorKind, JointDrive, TorqueActuator};
use crate::robot::{ParamSource, Robot, StartPose};
use crate::trial::{self, Frame};
use crate::{FALL_TILT_DEGREES, SimError, TrialSettings};

/// How long the stand test lasts, s.
pub const STAND_SECONDS: f64 = 3.0;

/// The angle each role is moved by in the direction test, rad.
const PROBE_ANGLE: f64 = 0.1;

/// The check's findings (see the module docs); `Display` prints the report.
#[derive(Debug, Clone)]
pub struct RobotCheck {
    pub robot: String,
    pub size: Option<Size>,
    pub mass: f64,
    pub start: StartPose,
    pub roles: Vec<RoleLine>,
    pub held: Vec<HeldLine>,
    pub margins: Vec<Margin>,
    pub feed_forward: bool,
    pub directions: Vec<Direction>,
    pub controllers: Vec<ControllerLine>,
}

/// One mapped role.
#[derive(Debug, Clone)]
pub struct RoleLine {
    pub role: Role,
    pub joint: String,
    pub sign: f64,
    pub offset: f64,
    pub actuator: String,
    /// What it can apply at the start pose, N·m (model convention).
    pub torque: [f64; 2],
}

/// An actuated joint without a role: held at its start (or fixed) angle.
#[derive(Debug, Clone)]
pub struct HeldLine {
    pub joint: String,
    pub angle: f64,
    pub fixed: bool,
    pub actuator: String,
}

/// Stiffness against gravity at a pair of joints.
#[derive(Debug, Clone)]
pub struct Margin {
    pub joints: &'static str,
    /// Both joints' stiffness together, N·m/rad.
    pub stiffness: f64,
    /// m·g·h: h the CoM's height above the joints, N·m/rad.
    pub gravity: f64,
}

impl Margin {
    pub fn ratio(&self) -> f64 {
        self.stiffness / self.gravity
    }
}

/// Whether a role moves the way the convention says.
#[derive(Debug, Clone)]
pub struct Direction {
    /// The role, or `None` for the crouch of both legs.
    pub role: Option<Role>,
    pub expected: &'static str,
    pub verdict: Verdict,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    Right,
    /// The opposite of the convention: the sign looks wrong.
    Wrong,
    /// It turns about another axis (cosine with the expected one): this
    /// check cannot tell.
    Unclear(f64),
    /// A crouch tilts the soles by this many degrees.
    Tilted(f64),
}

/// One controller on this robot.
#[derive(Debug, Clone)]
pub struct ControllerLine {
    pub name: &'static str,
    /// Required roles the joint map lacks: it cannot run.
    pub missing: Vec<Role>,
    /// Optional roles the joint map lacks: it runs without them.
    pub without: Vec<Role>,
    /// Its default parameters' source, or why there are none.
    pub params: Result<ParamSource, String>,
    /// How its neutral pose stands.
    pub stand: Option<Stand>,
}

/// The stand test of one controller.
#[derive(Debug, Clone)]
pub struct Stand {
    /// Whether it stood with the controller's neutral pose (else it held the
    /// start pose).
    pub neutral: bool,
    /// The fall (time and reason), if it fell.
    pub fell: Option<(f64, String)>,
    /// Horizontal distance the torso moved, m.
    pub drift: f64,
    /// Largest torso tilt from upright, degrees.
    pub tilt: f64,
    /// How far the torso sank, m.
    pub sink: f64,
}

impl RobotCheck {
    /// What makes the robot unusable as mapped.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        for direction in &self.directions {
            match (direction.verdict, direction.role) {
                (Verdict::Wrong, Some(role)) => problems.push(format!(
                    "role `{}` moves the wrong way ({}): flip its sign",
                    role.name(),
                    direction.expected
                )),
                (Verdict::Tilted(degrees), _) => problems.push(format!(
                    "{} tilts the soles by {degrees:.1}°: check the ankle pitch signs and offsets",
                    direction.expected
                )),
                _ => {}
            }
        }
        let runnable = self.controllers.iter().filter(|c| c.missing.is_empty()).count();
        if runnable == 0 {
            problems.push("no controller can run: each lacks a role it needs".into());
        }
        let stood = self.controllers.iter().filter_map(|c| c.stand.as_ref());
        if runnable > 0 && stood.clone().all(|stand| stand.fell.is_some()) {
            problems.push(format!(
                "no controller keeps the robot standing for {STAND_SECONDS} s in its neutral pose"
            ));
        }
        problems
    }

    /// What deserves a look but does not stop the robot.
    pub fn warnings(&self) -> Vec<String> {
        let mut warnings = Vec::new();
        match &self.start {
            StartPose::Keyframe { name, fallback: true } => warnings.push(format!(
                "no `stand` keyframe: starting from the model's first keyframe `{name}` (name the \
                 one to use with `keyframe = \"...\"` in the joint map)"
            )),
            StartPose::Reference => warnings.push(
                "no keyframe: starting from the model's reference pose qpos0, which may not stand \
                 on the floor"
                    .into(),
            ),
            StartPose::Keyframe { .. } => {}
        }
        for margin in self.margins.iter().filter(|m| m.ratio() < 1.0) {
            warnings.push(format!(
                "the {} are softer ({:.0} N·m/rad) than gravity's pull m·g·h ({:.0} N·m/rad): \
                 position targets alone cannot hold the robot{}",
                margin.joints,
                margin.stiffness,
                margin.gravity,
                if self.feed_forward { "" } else { " (try `feed_forward = true`)" }
            ));
        }
        for direction in &self.directions {
            if let (Verdict::Unclear(cosine), Some(role)) = (direction.verdict, direction.role) {
                warnings.push(format!(
                    "role `{}` turns about another axis than the convention's (cosine {cosine:.2}): \
                     check by hand that {}",
                    role.name(),
                    direction.expected
                ));
            }
        }
        for line in &self.controllers {
            if let Some((time, reason)) = line.stand.as_ref().and_then(|s| s.fell.as_ref()) {
                warnings.push(format!("`{}` does not stand: {reason} ({time:.2} s)", line.name));
            }
        }
        warnings
    }

    pub fn passed(&self) -> bool {
        self.problems().is_empty()
    }
}

/// Checks `robot` with `controllers` (see the module docs).
pub fn check_robot(
    robot: &Robot,
    controllers: &[&dyn ControllerKind],
) -> Result<RobotCheck, SimError> {
    crate::hooks::catch_mujoco(|| check(robot, controllers))
        .map_err(|message| SimError::Model { model: robot.name.clone(), message })
}

fn check(robot: &Robot, controllers: &[&dyn ControllerKind]) -> RobotCheck {
    let model = &robot.model;
    let joint_name = |j: usize| model.id_to_name(MjtObjBase::mjOBJ_JOINT, j).unwrap_or("?");
    let drive_of = |actuator: usize| robot.drives.iter().find(|d| d.actuator == actuator);
    let mut data = MjData::new(model);
    data.qpos_mut().copy_from_slice(&robot.qpos0);
    data.forward();
    let roles = robot
        .roles
        .iter()
        .map(|(&role, joint)| {
            let q = robot.qpos0[joint.qpos];
            RoleLine {
                role,
                joint: joint_name(joint.joint).to_string(),
                sign: joint.sign,
                offset: joint.offset,
                actuator: describe(model, joint.actuator, drive_of(joint.actuator)),
                torque: TorqueActuator::new(model, joint.actuator)
                    .map_or([f64::NAN; 2], |actuator| actuator.range(q, 0.0)),
            }
        })
        .collect();
    let held = robot
        .drives
        .iter()
        .filter(|drive| !robot.roles.values().any(|joint| joint.actuator == drive.actuator))
        .map(|drive| HeldLine {
            joint: joint_name(drive.joint).to_string(),
            angle: drive.hold,
            fixed: robot.fixed.iter().any(|&(joint, _)| joint == drive.joint),
            actuator: describe(model, drive.actuator, Some(drive)),
        })
        .collect();
    let margins = margins(robot, &data);
    let directions = directions(robot);
    let controllers = controllers.iter().map(|kind| controller_line(robot, *kind)).collect();
    RobotCheck {
        robot: robot.name.clone(),
        size: robot.size(),
        mass: robot.mass(),
        start: robot.start.clone(),
        roles,
        held,
        margins,
        feed_forward: robot.feed_forward,
        directions,
        controllers,
    }
}

/// An actuator as the report names it.
fn describe(model: &MjModel, actuator: usize, drive: Option<&JointDrive>) -> String {
    let kind = ActuatorKind::of(model, actuator);
    let gains = match (kind, drive.and_then(|d| d.pd)) {
        (ActuatorKind::Position { kp, kv }, _) => format!(" kp {kp:.4} kv {kv:.4}"),
        (_, Some(pd)) => format!(
            ", joint PD kp {:.4} kd {:.4} ({})",
            pd.gains.kp,
            pd.gains.kd,
            if pd.derived { "derived" } else { "joint map" }
        ),
        _ => ": its control stays 0".into(),
    };
    format!("{}{gains}", kind.name())
}

/// Stiffness margins of the ankle pitch and knee joints at the start pose.
fn margins(robot: &Robot, data: &MjData<&MjModel>) -> Vec<Margin> {
    let g = robot.model.opt().gravity[2].abs();
    let com = data.subtree_com()[0][2];
    let pairs =
        [("ankles", [Role::LAnklePitch, Role::RAnklePitch]), ("knees", [Role::LKnee, Role::RKnee])];
    pairs
        .into_iter()
        .filter_map(|(joints, pair)| {
            let [left, right] = pair.map(|role| robot.roles.get(&role));
            let (left, right) = (left?, right?);
            let stiffness = |joint: &crate::robot::RoleJoint| {
                robot
                    .drives
                    .iter()
                    .find(|d| d.actuator == joint.actuator)
                    .map_or(0.0, |d| d.stiffness())
            };
            let height = (data.xanchor()[left.joint][2] + data.xanchor()[right.joint][2]) / 2.0;
            Some(Margin {
                joints,
                stiffness: stiffness(left) + stiffness(right),
                gravity: robot.mass() * g * (com - height),
            })
        })
        .collect()
}

/// What each role should do, as a rotation of its joint's body about a
/// torso axis (x forward, y left, z up; the left leg's for mirrored roles).
fn expectation(role: Role) -> ([f64; 3], &'static str) {
    use Role::*;
    let mirror = |left: bool, axis: [f64; 3]| if left { axis } else { axis.map(|a| -a) };
    match role {
        LHipPitch | RHipPitch => ([0.0, 1.0, 0.0], "− brings the foot forward"),
        LKnee | RKnee => ([0.0, 1.0, 0.0], "+ bends the knee"),
        LAnklePitch | RAnklePitch => ([0.0, -1.0, 0.0], "+ lifts the toe"),
        LHipRoll | RHipRoll => {
            (mirror(role == LHipRoll, [1.0, 0.0, 0.0]), "+ moves the foot away from the midline")
        }
        LAnkleRoll | RAnkleRoll => {
            (mirror(role == LAnkleRoll, [-1.0, 0.0, 0.0]), "+ lifts the sole's inner edge")
        }
        LHipYaw | RHipYaw => (mirror(role == LHipYaw, [0.0, 0.0, 1.0]), "+ turns the toes out"),
        LShoulderPitch | RShoulderPitch => ([0.0, -1.0, 0.0], "+ swings the arm forward"),
        LShoulderRoll | RShoulderRoll => {
            (mirror(role == LShoulderRoll, [1.0, 0.0, 0.0]), "+ lifts the arm sideways")
        }
        LElbow | RElbow => ([0.0, -1.0, 0.0], "+ bends the elbow (forearm forward)"),
        HeadPan => ([0.0, 0.0, 1.0], "+ looks left"),
        HeadTilt => ([0.0, 1.0, 0.0], "+ looks down"),
    }
}

/// The direction of every mapped role and the flatness of a crouch, from
/// the kinematics at the role-zero pose (torso where it starts).
fn directions(robot: &Robot) -> Vec<Direction> {
    let model = &robot.model;
    let mut data = MjData::new(model);
    let zero: Vec<f64> = {
        let mut q = robot.qpos0.clone();
        for joint in robot.roles.values() {
            q[joint.qpos] = joint.offset;
        }
        q
    };
    let mut pose = |roles: &[(Role, f64)]| {
        data.qpos_mut().copy_from_slice(&zero);
        for &(role, angle) in roles {
            let joint = &robot.roles[&role];
            data.qpos_mut()[joint.qpos] = joint.offset + joint.sign * angle;
        }
        data.forward();
        let mats: Vec<[f64; 9]> = data.xmat().to_vec();
        mats
    };
    let rest = pose(&[]);
    let torso = rest[robot.torso];
    let mut directions: Vec<Direction> = robot
        .roles
        .iter()
        .map(|(&role, joint)| {
            let body = model.jnt_bodyid()[joint.joint] as usize;
            let moved = pose(&[(role, PROBE_ANGLE)]);
            // The body's rotation, world frame, then in the torso frame.
            let turn = rotation_vector(&moved[body], &rest[body]);
            let local: [f64; 3] =
                std::array::from_fn(|c| (0..3).map(|r| torso[3 * r + c] * turn[r]).sum());
            let (axis, expected) = expectation(role);
            let length = local.iter().map(|x| x * x).sum::<f64>().sqrt();
            let cosine = (0..3).map(|k| local[k] * axis[k]).sum::<f64>() / length.max(1e-12);
            let verdict = match cosine {
                c if c > 0.7 => Verdict::Right,
                c if c < -0.7 => Verdict::Wrong,
                c => Verdict::Unclear(c),
            };
            Direction { role: Some(role), expected, verdict }
        })
        .collect();
    let legs = [
        [Role::LHipPitch, Role::LKnee, Role::LAnklePitch],
        [Role::RHipPitch, Role::RKnee, Role::RAnklePitch],
    ];
    if legs.iter().flatten().all(|role| robot.roles.contains_key(role)) {
        let crouch: Vec<(Role, f64)> = legs
            .iter()
            .flat_map(|[hip, knee, ankle]| [(*hip, -0.3), (*knee, 0.6), (*ankle, 0.3)])
            .collect();
        let bent = pose(&crouch);
        let tilt = (0..2)
            .map(|side| {
                let foot = robot.feet[side].body;
                let turn = rotation_vector(&bent[foot], &rest[foot]);
                turn.iter().map(|x| x * x).sum::<f64>().sqrt().to_degrees()
            })
            .fold(0.0, f64::max);
        directions.push(Direction {
            role: None,
            expected: "a crouch (hip pitch −0.3, knee 0.6, ankle pitch 0.3 rad)",
            verdict: if tilt < 2.0 { Verdict::Right } else { Verdict::Tilted(tilt) },
        });
    }
    directions
}

/// The rotation vector (world frame) from orientation `from` to `to`
/// (row-major rotation matrices).
fn rotation_vector(to: &[f64; 9], from: &[f64; 9]) -> [f64; 3] {
    // r = to · fromᵀ
    let r: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).map(|k| to[3 * i + k] * from[3 * j + k]).sum())
    });
    let axis = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]];
    let sine = axis.iter().map(|x| x * x).sum::<f64>().sqrt() / 2.0;
    let cosine = ((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0).clamp(-1.0, 1.0);
    let angle = sine.atan2(cosine);
    let scale = if sine > 1e-12 { angle / (2.0 * sine) } else { 0.5 };
    axis.map(|a| a * scale)
}

fn controller_line(robot: &Robot, kind: &dyn ControllerKind) -> ControllerLine {
    let absent: Vec<Role> =
        kind.roles().iter().copied().filter(|role| !robot.roles.contains_key(role)).collect();
    let (without, missing): (Vec<Role>, Vec<Role>) =
        absent.into_iter().partition(|role| kind.optional_roles().contains(role));
    let defaults = robot.default_params(kind);
    let stand = match (&defaults, missing.is_empty()) {
        (Ok((_, values)), true) => Some(stand(robot, kind, values)),
        _ => None,
    };
    ControllerLine {
        name: kind.name(),
        missing,
        without,
        params: defaults.map(|(source, _)| source).map_err(|e| e.to_string()),
        stand,
    }
}

/// Stands the robot for [`STAND_SECONDS`] in `kind`'s neutral pose, or
/// holding its start pose where the controller has none.
fn stand(robot: &Robot, kind: &dyn ControllerKind, values: &[f64]) -> Stand {
    let settings = TrialSettings { duration: STAND_SECONDS, ..TrialSettings::default() };
    let mut start = None;
    let (mut drift, mut tilt, mut sink) = (0.0f64, 0.0f64, 0.0f64);
    let mut observe = |frame: &Frame| {
        let torso = frame.data.xpos()[robot.torso];
        let mat = frame.data.xmat()[robot.torso];
        let [x0, y0, z0] = *start.get_or_insert(torso);
        drift = (torso[0] - x0).hypot(torso[1] - y0);
        sink = sink.max(z0 - torso[2]);
        tilt = tilt.max(mat[8].clamp(-1.0, 1.0).acos().to_degrees());
    };
    let context = Context::new();
    let neutral = defaults::standing(kind, values);
    let outcome = match &neutral {
        Some(values) => trial::run_observed(robot, kind, values, &context, &settings, &mut observe),
        None => {
            let hold = Hold { roles: kind.roles(), optional: kind.optional_roles() };
            trial::run_observed(robot, &hold, &[], &context, &settings, &mut observe)
        }
    };
    let fell = outcome.fall_time.map(|time| {
        let reason = outcome.reason.clone().unwrap_or_default();
        let reason = reason.split(" at t =").next().unwrap_or_default().to_string();
        (time, reason)
    });
    Stand { neutral: neutral.is_some(), fell, drift, tilt: tilt.min(FALL_TILT_DEGREES), sink }
}

/// A controller that holds its roles at their start angles.
struct Hold {
    roles: &'static [Role],
    optional: &'static [Role],
}

impl ControllerKind for Hold {
    fn name(&self) -> &'static str {
        "hold"
    }
    fn roles(&self) -> &'static [Role] {
        self.roles
    }
    fn optional_roles(&self) -> &'static [Role] {
        self.optional
    }
    fn params(&self) -> &'static [control::ParamSpec] {
        &[]
    }
    fn build(&self, _: &[f64], _: f64, _: &control::Body) -> Box<dyn control::Controller> {
        Box::new(Holding(Vec::new()))
    }
}

struct Holding(Vec<f64>);

impl control::Controller for Holding {
    fn step(&mut self, observation: &control::Observation, _: f64, targets: &mut [f64]) {
        if self.0.is_empty() {
            self.0 = observation.joint_angles.to_vec();
        }
        targets.copy_from_slice(&self.0);
    }
}

impl fmt::Display for RobotCheck {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        writeln!(f, "robot {}", self.robot)?;
        match &self.size {
            Some(size) => writeln!(
                f,
                "body: {:.2} kg, legs {:.3} m (hip to sole), hips {:.3} m apart, sole {:.3} × {:.3} m, \
                 CoM {:.3} m above the soles, pendulum time √(h/g) {:.3} s",
                size.mass,
                size.leg_length,
                size.hip_width,
                size.foot[0],
                size.foot[1],
                size.com_height,
                size.pendulum_time()
            )?,
            None => writeln!(
                f,
                "body: {:.2} kg; no leg geometry (hip pitch, knee, ankle pitch roles)",
                self.mass
            )?,
        }
        match &self.start {
            StartPose::Keyframe { name, fallback } => writeln!(
                f,
                "start: keyframe `{name}`{}",
                if *fallback { " (no `stand` keyframe: the model's first)" } else { "" }
            )?,
            StartPose::Reference => writeln!(f, "start: the model's reference pose (no keyframe)")?,
        }
        writeln!(f, "roles (model angle = offset + sign · role angle, rad):")?;
        for line in &self.roles {
            writeln!(
                f,
                "  {:<17} {:<22} {:+} {:+.4}  {}, torque {:.1}..{:.1} N·m",
                line.role.name(),
                line.joint,
                line.sign,
                line.offset,
                line.actuator,
                line.torque[0],
                line.torque[1]
            )?;
        }
        let unmapped: Vec<&str> = Role::ALL
            .iter()
            .filter(|role| !self.roles.iter().any(|line| line.role == **role))
            .map(|role| role.name())
            .collect();
        if !unmapped.is_empty() {
            writeln!(f, "  not mapped: {}", unmapped.join(", "))?;
        }
        if !self.held.is_empty() {
            writeln!(f, "held without a role:")?;
            for line in &self.held {
                let how = if line.fixed { "fixed at" } else { "at" };
                writeln!(
                    f,
                    "  {:<22} {how} {:+.4} rad, {}",
                    line.joint, line.angle, line.actuator
                )?;
            }
        }
        for margin in &self.margins {
            writeln!(
                f,
                "stiffness of the {}: {:.0} N·m/rad against m·g·h = {:.0} N·m/rad (margin {:.2})",
                margin.joints,
                margin.stiffness,
                margin.gravity,
                margin.ratio()
            )?;
        }
        writeln!(
            f,
            "gravity feed-forward: {}",
            if self.feed_forward { "on" } else { "off (`feed_forward = true` turns it on)" }
        )?;
        writeln!(f, "directions (each role alone, {PROBE_ANGLE} rad from the role-zero pose):")?;
        for direction in &self.directions {
            let name = direction.role.map_or("legs", Role::name);
            let verdict = match direction.verdict {
                Verdict::Right => "ok".to_string(),
                Verdict::Wrong => "WRONG: the sign looks wrong".to_string(),
                Verdict::Unclear(cosine) => {
                    format!("another axis (cosine {cosine:.2}): not checked")
                }
                Verdict::Tilted(degrees) => format!("TILTS the soles by {degrees:.1}°"),
            };
            let what = match direction.role {
                Some(_) => direction.expected.to_string(),
                None => format!("{} keeps the soles flat", direction.expected),
            };
            writeln!(f, "  {name:<17} {what:<46} {verdict}")?;
        }
        writeln!(f, "controllers (stand {STAND_SECONDS} s in the neutral pose):")?;
        for line in &self.controllers {
            let roles =
                |roles: &[Role]| roles.iter().map(|r| r.name()).collect::<Vec<_>>().join(", ");
            if !line.missing.is_empty() {
                writeln!(f, "  {:<7} cannot run: lacks {}", line.name, roles(&line.missing))?;
                continue;
            }
            let params = match &line.params {
                Ok(source) => format!("parameters {source}"),
                Err(error) => format!("no default parameters: {error}"),
            };
            let stood = match &line.stand {
                None => String::new(),
                Some(stand) => {
                    let pose = if stand.neutral { "" } else { " (holding the start pose)" };
                    match &stand.fell {
                        Some((time, reason)) => format!("; FELL at {time:.2} s ({reason}){pose}"),
                        None => format!(
                            "; stood: drift {:.3} m, tilt {:.1}°, sank {:.3} m{pose}",
                            stand.drift, stand.tilt, stand.sink
                        ),
                    }
                }
            };
            let without = if line.without.is_empty() {
                String::new()
            } else {
                format!("; without {}", roles(&line.without))
            };
            writeln!(f, "  {:<7} {params}{without}{stood}", line.name)?;
        }
        for warning in self.warnings() {
            writeln!(f, "warning: {warning}")?;
        }
        let problems = self.problems();
        if problems.is_empty() {
            writeln!(f, "check passed")
        } else {
            for problem in &problems {
                writeln!(f, "problem: {problem}")?;
            }
            writeln!(
                f,
                "check FAILED ({} problem{})",
                problems.len(),
                if problems.len() == 1 { "" } else { "s" }
            )
        }
    }
}
