//! The trial's low-level layer: how controller commands reach each joint's
//! actuator, whatever kind it is.
//!
//! **Actuators** are read from the compiled model ([`ActuatorKind`]): a
//! position servo (MuJoCo's `gain·ctrl + b₁·length + b₂·velocity` with
//! b₁ = −gain: `<position>`, kp = gain, kv = −b₂), a torque motor (gain,
//! no bias: `<motor>`), a velocity servo (b₂ = −gain: `<velocity>`), or
//! another actuator whose force is affine in its control.
//!
//! **Angle commands** (controllers that write joint targets): a position
//! servo gets the target as its control (times the gear) at each control
//! step and tracks it with its own kp and kv. Every other actuator gets a
//! joint PD that the trial closes at the physics rate,
//! `τ = kp·(target − q) − kd·q̇`, turned into the control that applies τ
//! (see below); its gains come from the joint map's `[gains]`, else from
//! the body ([`derived_gains`]). Joints no controller drives hold their
//! initial (or `fixed`) angle the same way.
//!
//! **Gravity feed-forward** (joint map `feed_forward = true`, off by
//! default): at each control step every joint held at an angle also gets
//! the static torque that holds the present pose with the robot's weight on
//! its feet ([`GravityFeedForward`]); a servo gets it as a target offset
//! τ/(gear·kp), a PD joint adds it. A soft servo then holds a pose its
//! stiffness alone cannot (stiffness below m·g·h).
//!
//! **Torque commands** ([`control::Command::Torques`]): each driven joint's
//! actuator turns the commanded torque into its `ctrl` at every physics
//! step. Any actuator whose force is affine in its control and state is
//! driven exactly: MuJoCo's `gain·ctrl + b₀ + b₁·length + b₂·velocity`
//! (fixed gain, affine or no bias, no activation dynamics), which covers
//! torque motors (`<motor>`: gain 1, no bias) and position and velocity
//! servos (`<position>`: gain kp, bias (0, −kp, −kv); `<velocity>`: gain kv,
//! bias (0, 0, −kv)). The control that gives the force F is
//! `(F − b₀ − b₁·length − b₂·velocity) / gain`, recomputed every physics
//! step from the current joint state, so a servo's stiffness and damping
//! are cancelled and it applies the torque (ctrl = q + (τ + kv·q̇)/kp for a
//! position servo with gear 1).
//!
//! **Limits**: clamping to `ctrlrange` and `forcerange` (MuJoCo's own) and
//! the joint's `actuatorfrcrange` bound what any actuator applies
//! ([`TorqueActuator::range`] tells a controller in advance); the torque
//! features count the joint torque actually applied ([`TorqueMeter`]).

mod feed_forward;

use control::Command;
use mujoco_rs::mujoco_c::{mjtBias, mjtDyn, mjtGain, mjtJoint, mjtTrn};
use mujoco_rs::prelude::*;

pub(crate) use feed_forward::GravityFeedForward;

use crate::joint_map::Gains;
use crate::robot::{Robot, RoleJoint};
use crate::workspace::Physics;

/// One driven joint's actuator, as a torque source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TorqueActuator {
    actuator: usize,
    qpos: usize,
    dof: usize,
    /// Joint torque = gear · actuator force; length = gear · angle.
    gear: f64,
    gain: f64,
    bias: [f64; 3],
    ctrlrange: Option<[f64; 2]>,
    forcerange: Option<[f64; 2]>,
    /// The joint's own bound on the total actuator torque.
    joint_range: Option<[f64; 2]>,
}

impl TorqueActuator {
    /// Actuator `a`, or why it cannot apply a torque.
    pub fn new(model: &MjModel, a: usize) -> Result<TorqueActuator, String> {
        let id = model.actuator_trnid()[a][0] as usize;
        let supported = model.actuator_trntype()[a] == mjtTrn::mjTRN_JOINT
            && matches!(model.jnt_type()[id], mjtJoint::mjJNT_HINGE | mjtJoint::mjJNT_SLIDE)
            && model.actuator_dyntype()[a] == mjtDyn::mjDYN_NONE
            && model.actuator_gaintype()[a] == mjtGain::mjGAIN_FIXED
            && matches!(
                model.actuator_biastype()[a],
                mjtBias::mjBIAS_NONE | mjtBias::mjBIAS_AFFINE
            );
        let gain = model.actuator_gainprm()[a][0];
        let gear = model.actuator_gear()[a][0];
        if !supported || gain == 0.0 || gear == 0.0 {
            return Err(format!(
                "actuator {a} cannot apply a commanded torque: the torque path takes joint actuators \
                 with a fixed gain, affine or no bias and no activation dynamics (motor, position, velocity)"
            ));
        }
        let bias = match model.actuator_biastype()[a] {
            mjtBias::mjBIAS_AFFINE => {
                let b = model.actuator_biasprm()[a];
                [b[0], b[1], b[2]]
            }
            _ => [0.0; 3],
        };
        let limited = |flag: bool, range: [f64; 2]| flag.then_some(range);
        Ok(TorqueActuator {
            actuator: a,
            qpos: model.jnt_qposadr()[id] as usize,
            dof: model.jnt_dofadr()[id] as usize,
            gear,
            gain,
            bias,
            ctrlrange: limited(model.actuator_ctrllimited()[a], model.actuator_ctrlrange()[a]),
            forcerange: limited(model.actuator_forcelimited()[a], model.actuator_forcerange()[a]),
            joint_range: limited(model.jnt_actfrclimited()[id], model.jnt_actfrcrange()[id]),
        })
    }

    /// Its joint's index among the generalized velocities.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The velocity feedback it applies (∂ joint torque / ∂ q̇, ≤ 0 for a
    /// servo's damping), which MuJoCo's implicit integrators treat
    /// implicitly.
    pub fn damping(&self) -> f64 {
        self.gear * self.gear * self.bias[2]
    }

    /// Actuator length and velocity at joint angle `q` and velocity `qd`.
    fn state(&self, q: f64, qd: f64) -> (f64, f64) {
        (self.gear * q, self.gear * qd)
    }

    /// The control that makes it apply `torque` at (`q`, `qd`).
    fn ctrl(&self, torque: f64, q: f64, qd: f64) -> f64 {
        let (length, velocity) = self.state(q, qd);
        let [b0, b1, b2] = self.bias;
        let ctrl = (torque / self.gear - b0 - b1 * length - b2 * velocity) / self.gain;
        match self.ctrlrange {
            Some([low, high]) => ctrl.clamp(low, high),
            None => ctrl,
        }
    }

    /// The joint torques it can apply at (`q`, `qd`), low to high (infinite
    /// where nothing bounds it).
    pub fn range(&self, q: f64, qd: f64) -> [f64; 2] {
        let mut force = self.forcerange.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
        if let Some([low, high]) = self.ctrlrange {
            let (length, velocity) = self.state(q, qd);
            let [b0, b1, b2] = self.bias;
            let at = |ctrl: f64| self.gain * ctrl + b0 + b1 * length + b2 * velocity;
            let (a, b) = (at(low), at(high));
            force = [force[0].max(a.min(b)), force[1].min(a.max(b))];
        }
        let (a, b) = (self.gear * force[0], self.gear * force[1]);
        let mut torque = [a.min(b), a.max(b)];
        if let Some([low, high]) = self.joint_range {
            torque = [torque[0].max(low), torque[1].min(high)];
        }
        torque
    }
}

/// What an actuator is, read from the compiled model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActuatorKind {
    /// A position servo: force = kp·(ctrl − length) − kv·velocity.
    Position { kp: f64, kv: f64 },
    /// A torque motor: force = gain·ctrl.
    Motor { gain: f64 },
    /// A velocity servo: force = kv·(ctrl − velocity).
    Velocity { kv: f64 },
    /// Another actuator whose force is affine in its control.
    Affine,
    /// One the trial cannot drive (activation dynamics on an actuator that
    /// is not a position servo, a gain that is not fixed, …).
    Unsupported,
}

impl ActuatorKind {
    /// Actuator `a` of `model`.
    pub fn of(model: &MjModel, a: usize) -> ActuatorKind {
        let gain = model.actuator_gainprm()[a][0];
        let fixed = model.actuator_gaintype()[a] == mjtGain::mjGAIN_FIXED && gain != 0.0;
        let no_dynamics = model.actuator_dyntype()[a] == mjtDyn::mjDYN_NONE;
        let bias = match model.actuator_biastype()[a] {
            mjtBias::mjBIAS_NONE => Some([0.0; 3]),
            mjtBias::mjBIAS_AFFINE => {
                let b = model.actuator_biasprm()[a];
                Some([b[0], b[1], b[2]])
            }
            _ => None,
        };
        let same = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs();
        match bias {
            Some([b0, b1, b2]) if fixed && b0 == 0.0 && same(-b1, gain) && b2 <= 0.0 => {
                // −0.0 for a servo without damping reads as 0.
                ActuatorKind::Position { kp: gain, kv: 0.0 - b2 }
            }
            Some([0.0, 0.0, 0.0]) if fixed && no_dynamics => ActuatorKind::Motor { gain },
            Some([0.0, 0.0, b2]) if fixed && no_dynamics && same(-b2, gain) => {
                ActuatorKind::Velocity { kv: gain }
            }
            _ if TorqueActuator::new(model, a).is_ok() => ActuatorKind::Affine,
            _ => ActuatorKind::Unsupported,
        }
    }

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            ActuatorKind::Position { .. } => "position servo",
            ActuatorKind::Motor { .. } => "torque motor",
            ActuatorKind::Velocity { .. } => "velocity servo",
            ActuatorKind::Affine => "affine actuator",
            ActuatorKind::Unsupported => "unsupported actuator",
        }
    }
}

/// How the trial holds one actuated joint at an angle (resolved once per
/// robot).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointDrive {
    pub actuator: usize,
    pub joint: usize,
    pub qpos: usize,
    pub dof: usize,
    /// Joint torque = gear · actuator force; length = gear · angle.
    pub gear: f64,
    pub kind: ActuatorKind,
    /// The PD the trial closes, for every actuator but a position servo.
    pub pd: Option<JointLoop>,
    /// The angle held when no controller drives the joint (model, rad).
    pub hold: f64,
    /// Joint limits (model angles), when the joint is limited.
    pub range: Option<[f64; 2]>,
}

/// A joint PD closed by the trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointLoop {
    pub gains: Gains,
    /// Whether the gains were derived from the body (else the joint map's).
    pub derived: bool,
    pub torque: TorqueActuator,
}

impl JointDrive {
    /// The joint's stiffness about its target, N·m/rad: the servo's
    /// gear²·kp or the PD's kp.
    pub fn stiffness(&self) -> f64 {
        match (self.kind, &self.pd) {
            (ActuatorKind::Position { kp, .. }, _) => self.gear * self.gear * kp,
            (_, Some(pd)) => pd.gains.kp,
            _ => 0.0,
        }
    }

    /// The servo's joint stiffness, when it is a position servo.
    fn servo_stiffness(&self) -> Option<f64> {
        match self.kind {
            ActuatorKind::Position { kp, .. } if self.pd.is_none() => {
                Some(self.gear * self.gear * kp)
            }
            _ => None,
        }
    }
}

/// Joint-loop gains derived from the body, for an actuator that is not a
/// position servo and has no `[gains]` entry:
///
/// - stiffness `kp = max(2·L, I·ω²)`: twice the gravity stiffness L the
///   joint works against (m·g·h for a joint between the torso and a foot,
///   m the robot's mass and h its CoM height: the whole robot toppling over
///   the stance leg; for any other joint the static moment m_s·g·r_s of the
///   bodies it moves, r_s the distance of their CoM from its axis), and at
///   least what moves its own inertia I (M's diagonal entry at the initial
///   pose, armature included) at ω = 4/√(h/g), four times the pendulum
///   frequency;
/// - damping `kd = 2·√(kp·I)`: the joint's own motion critically damped;
/// - both capped where the explicit loop at the physics step `dt` stays
///   stable: `kp ≤ I/(4·dt²)`, `kd ≤ I/dt`.
pub(crate) fn derived_gains(load: f64, inertia: f64, pendulum_time: f64, dt: f64) -> Gains {
    let omega = 4.0 / pendulum_time;
    let kp = (2.0 * load).max(inertia * omega * omega).min(inertia / (4.0 * dt * dt));
    let kd = (2.0 * (kp * inertia).sqrt()).min(inertia / dt);
    Gains { kp, kd }
}

/// What one actuated joint follows during a trial.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Goal {
    /// A model angle, rad.
    Angle(f64),
    /// A joint torque, N·m (model convention).
    Torque(f64),
}

/// One actuated joint during a trial.
#[derive(Debug, Clone)]
struct Joint {
    drive: JointDrive,
    /// The actuator as a torque source, for PD joints and torque commands.
    torque: Option<TorqueActuator>,
    goal: Goal,
    /// Feed-forward torque, N·m (model convention).
    feed_forward: f64,
}

/// The low-level layer of one trial (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct LowLevel {
    joints: Vec<Joint>,
    /// Per role of the controller: its joint (index in `joints`), sign and
    /// offset, or `None` where the robot lacks the role.
    roles: Vec<Option<(usize, f64, f64)>>,
    command: Command,
    /// Joints set every physics step (PDs, torques).
    stepped: Vec<usize>,
    feed_forward: Option<GravityFeedForward>,
}

impl LowLevel {
    /// The layer for `roles` (one per controller role; `None` where the
    /// robot lacks it) commanded as `command`, on `model` (the trial's copy),
    /// or why a commanded actuator cannot follow the command.
    pub fn new(
        model: &MjModel,
        robot: &Robot,
        roles: &[Option<&RoleJoint>],
        command: Command,
    ) -> Result<LowLevel, String> {
        let mut joints: Vec<Joint> = robot
            .drives
            .iter()
            .map(|drive| Joint {
                torque: drive.pd.map(|pd| pd.torque),
                goal: Goal::Angle(drive.hold),
                drive: drive.clone(),
                feed_forward: 0.0,
            })
            .collect();
        let mut mapped = Vec::with_capacity(roles.len());
        for joint in roles {
            let Some(joint) = joint else {
                mapped.push(None);
                continue;
            };
            let index = robot.drives.iter().position(|d| d.actuator == joint.actuator).ok_or_else(
                || format!("joint {} has no actuator the trial can drive", joint.qpos),
            )?;
            if command == Command::Torques {
                let entry = &mut joints[index];
                entry.torque = Some(TorqueActuator::new(model, joint.actuator)?);
                entry.goal = Goal::Torque(0.0);
            }
            mapped.push(Some((index, joint.sign, joint.offset)));
        }
        let stepped = (0..joints.len()).filter(|&j| joints[j].torque.is_some()).collect::<Vec<_>>();
        let feed_forward = robot.feed_forward.then(|| GravityFeedForward::new(model, robot));
        Ok(LowLevel { joints, roles: mapped, command, stepped, feed_forward })
    }

    /// Takes the controller's outputs (one per role, controller convention);
    /// position servos get their new targets at once.
    pub fn command(&mut self, outputs: &[f64], data: &mut Physics) {
        for (output, role) in outputs.iter().zip(&self.roles) {
            let Some((j, sign, offset)) = *role else { continue };
            let joint = &mut self.joints[j];
            match self.command {
                Command::Angles => {
                    let mut angle = offset + sign * output;
                    if let Some([low, high]) = joint.drive.range {
                        angle = angle.clamp(low, high);
                    }
                    joint.goal = Goal::Angle(angle);
                    if joint.torque.is_none() {
                        data.ctrl_mut()[joint.drive.actuator] = servo_ctrl(joint, angle);
                    }
                }
                Command::Torques => joint.goal = Goal::Torque(sign * output),
            }
        }
    }

    /// Updates the gravity feed-forward, if on, from the state and the
    /// floor's normal force on each foot; held servos get their offset
    /// targets at once. Call at each control step, before [`Self::command`].
    pub fn update_feed_forward(&mut self, data: &mut Physics, foot_force: [f64; 2]) {
        let Some(feed_forward) = self.feed_forward.as_mut() else { return };
        let torques = feed_forward.update(data, foot_force);
        for joint in &mut self.joints {
            joint.feed_forward = torques[joint.drive.dof];
            if let (Goal::Angle(angle), None) = (joint.goal, joint.torque) {
                data.ctrl_mut()[joint.drive.actuator] = servo_ctrl(joint, angle);
            }
        }
    }

    /// Sets the controls of the PD joints and torque-commanded joints for
    /// the present state; call before every physics step.
    pub fn apply(&self, data: &mut Physics) {
        for &j in &self.stepped {
            let joint = &self.joints[j];
            let Some(actuator) = &joint.torque else { continue };
            let (q, qd) = (data.qpos()[joint.drive.qpos], data.qvel()[joint.drive.dof]);
            let torque = match (joint.goal, joint.drive.pd) {
                (Goal::Torque(torque), _) => torque,
                (Goal::Angle(angle), Some(pd)) => {
                    pd.gains.kp * (angle - q) - pd.gains.kd * qd + joint.feed_forward
                }
                (Goal::Angle(_), None) => continue,
            };
            data.ctrl_mut()[joint.drive.actuator] = actuator.ctrl(torque, q, qd);
        }
    }
}

/// A position servo's control for `angle`, with its feed-forward as a
/// target offset.
fn servo_ctrl(joint: &Joint, angle: f64) -> f64 {
    let target = joint.drive.gear * angle;
    match joint.drive.servo_stiffness() {
        Some(stiffness) if joint.feed_forward != 0.0 => {
            target + joint.feed_forward * joint.drive.gear / stiffness
        }
        _ => target,
    }
}

/// The joint torque each actuator applies, for the torque features: gear ×
/// actuator force (MuJoCo clamps the force to `forcerange`), clamped to the
/// joint's `actuatorfrcrange`.
#[derive(Debug, Clone)]
pub(crate) struct TorqueMeter {
    /// Per actuator: gear and the joint's range (joint transmissions only).
    terms: Vec<(f64, Option<[f64; 2]>)>,
}

impl TorqueMeter {
    pub fn new(model: &MjModel) -> TorqueMeter {
        let terms = (0..model.ffi().nu as usize)
            .map(|a| {
                if model.actuator_trntype()[a] != mjtTrn::mjTRN_JOINT {
                    return (1.0, None);
                }
                let joint = model.actuator_trnid()[a][0] as usize;
                let limited = model.jnt_actfrclimited()[joint];
                (model.actuator_gear()[a][0], limited.then(|| model.jnt_actfrcrange()[joint]))
            })
            .collect();
        TorqueMeter { terms }
    }

    /// τᵀτ over the actuators, N²·m².
    pub fn squared(&self, data: &Physics) -> f64 {
        data.actuator_force()
            .iter()
            .zip(&self.terms)
            .map(|(force, (gear, range))| {
                let torque = gear * force;
                let torque = range.map_or(torque, |[low, high]| torque.clamp(low, high));
                torque * torque
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Five hinges, each with one kind of actuator.
    const ACTUATORS: &str = r#"
        <mujoco>
          <worldbody>
            <body><joint name="a" axis="0 1 0" actuatorfrcrange="-3 3" actuatorfrclimited="true"/>
              <geom size="0.1"/>
              <body><joint name="b" axis="0 1 0"/><geom size="0.1"/>
                <body><joint name="c" axis="0 1 0"/><geom size="0.1"/>
                  <body><joint name="d" axis="0 1 0"/><geom size="0.1"/>
                    <body><joint name="e" axis="0 1 0"/><geom size="0.1"/></body>
                  </body>
                </body>
              </body>
            </body>
          </worldbody>
          <actuator>
            <position joint="a" kp="50" kv="2" gear="2"/>
            <motor joint="b" ctrlrange="-1 1" gear="5"/>
            <velocity joint="c" kv="3"/>
            <general joint="d" gainprm="4" biastype="affine" biasprm="1 -2 0"/>
            <general joint="e" dyntype="filter" dynprm="0.1" gainprm="1"/>
          </actuator>
        </mujoco>"#;

    #[test]
    fn actuators_are_known_by_their_gain_and_bias() {
        let model = MjModel::from_xml_string(ACTUATORS).unwrap();
        let kinds: Vec<ActuatorKind> = (0..5).map(|a| ActuatorKind::of(&model, a)).collect();
        assert_eq!(
            kinds,
            [
                ActuatorKind::Position { kp: 50.0, kv: 2.0 },
                ActuatorKind::Motor { gain: 1.0 },
                ActuatorKind::Velocity { kv: 3.0 },
                ActuatorKind::Affine,
                ActuatorKind::Unsupported,
            ]
        );
    }

    #[test]
    fn the_torque_features_count_joint_torques_within_the_joints_limit() {
        let model = MjModel::from_xml_string(ACTUATORS).unwrap();
        let meter = TorqueMeter::new(&model);
        let mut data: Physics = MjData::new(Box::new(model.clone()));
        // Servo a: force 50·(0.1 − 0) = 5 N, joint torque 10 N·m, limited
        // to 3; motor b: ctrl 1 → 5 N·m at its gear 5; d: its bias 1 N·m.
        data.ctrl_mut()[0] = 0.1;
        data.ctrl_mut()[1] = 1.0;
        data.forward();
        let forces = data.actuator_force().to_vec();
        assert!((forces[0] - 5.0).abs() < 1e-9 && (forces[1] - 1.0).abs() < 1e-12, "{forces:?}");
        assert!(
            (meter.squared(&data) - (9.0 + 25.0 + 1.0)).abs() < 1e-9,
            "{}",
            meter.squared(&data)
        );
    }

    #[test]
    fn derived_gains_hold_the_load_and_stay_stable_at_the_step() {
        // A 50-kg robot, CoM 0.95 m high, on a joint of inertia 0.1 kg·m².
        let load = 50.0 * 9.81 * 0.95;
        let gains = derived_gains(load, 0.1, (0.95f64 / 9.81).sqrt(), 0.002);
        assert!((gains.kp - 2.0 * load).abs() < 1e-9, "{gains:?}");
        assert!((gains.kd - 2.0 * (gains.kp * 0.1).sqrt()).abs() < 1e-9);
        // A joint with no gravity load still moves its inertia; a tiny one is
        // capped where the explicit loop stays stable.
        let free = derived_gains(0.0, 0.5, 0.3, 0.002);
        assert!((free.kp - 0.5 * (4.0 / 0.3f64).powi(2)).abs() < 1e-9, "{free:?}");
        let tiny = derived_gains(load, 1e-4, 0.3, 0.002);
        assert!(tiny.kp <= 1e-4 / (4.0 * 0.002 * 0.002) + 1e-12 && tiny.kd <= 1e-4 / 0.002 + 1e-12);
    }

    fn servo() -> TorqueActuator {
        TorqueActuator {
            actuator: 0,
            qpos: 0,
            dof: 0,
            gear: 1.0,
            gain: 100.0,
            bias: [0.0, -100.0, -2.0],
            ctrlrange: Some([-1.0, 1.0]),
            forcerange: Some([-30.0, 30.0]),
            joint_range: None,
        }
    }

    #[test]
    fn a_position_servo_target_gives_the_torque() {
        let servo = servo();
        let (q, qd, torque) = (0.2, 0.5, 7.0);
        let ctrl = servo.ctrl(torque, q, qd);
        assert!((ctrl - (q + (torque + 2.0 * qd) / 100.0)).abs() < 1e-15);
        let force = servo.gain * ctrl + servo.bias[1] * q + servo.bias[2] * qd;
        assert!((force - torque).abs() < 1e-12);
    }

    #[test]
    fn the_range_is_the_tighter_of_force_and_control_limits() {
        let servo = servo();
        // At q = 0.9 the target can go only 0.1 rad further: 10 N·m, less
        // than the 30 N·m force limit; backwards it is the force limit.
        let [low, high] = servo.range(0.9, 0.0);
        assert!((high - 10.0).abs() < 1e-12 && low == -30.0, "{low} {high}");
        let motor =
            TorqueActuator { gain: 1.0, bias: [0.0; 3], gear: -2.0, forcerange: None, ..servo };
        assert_eq!(motor.range(0.5, 3.0), [-2.0, 2.0], "gear −2 on ctrl ±1");
        assert_eq!(motor.ctrl(1.0, 0.5, 3.0), -0.5);
    }
}
