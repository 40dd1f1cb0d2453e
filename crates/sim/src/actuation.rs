//! The trial's low-level layer for controllers that command joint torques
//! ([`control::Command::Torques`]): each driven joint's actuator, read from
//! the compiled model, turns the commanded torque into its `ctrl` at every
//! physics step.
//!
//! Any actuator whose force is affine in its control and its state is
//! driven exactly: MuJoCo's `gain·ctrl + b₀ + b₁·length + b₂·velocity`
//! (fixed gain, affine or no bias, no activation dynamics), which covers
//! torque motors (`<motor>`: gain 1, no bias) and position and velocity
//! servos (`<position>`: gain kp, bias (0, −kp, −kv); `<velocity>`: gain kv,
//! bias (0, 0, −kv)). The control that gives the force F is
//! `(F − b₀ − b₁·length − b₂·velocity) / gain`, recomputed every physics
//! step from the current joint state, so a servo's stiffness and damping
//! are cancelled and it applies the torque (ctrl = q + (τ + kv·q̇)/kp for a
//! position servo with gear 1). Clamping to `ctrlrange` and `forcerange`
//! (MuJoCo's own) bound what it can apply; [`TorqueActuator::range`] tells
//! the controller those bounds in advance.

use mujoco_rs::mujoco_c::{mjtBias, mjtDyn, mjtGain, mjtJoint, mjtTrn};
use mujoco_rs::prelude::*;

use crate::robot::RoleJoint;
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

/// The torques commanded to the driven joints, applied every physics step.
#[derive(Debug, Clone)]
pub(crate) struct TorqueDrive {
    actuators: Vec<TorqueActuator>,
    signs: Vec<f64>,
    /// Model convention, N·m.
    torques: Vec<f64>,
}

impl TorqueDrive {
    /// The drive of `joints` (one per role), or why one cannot take torques.
    pub fn new(model: &MjModel, joints: &[&RoleJoint]) -> Result<TorqueDrive, String> {
        let actuators = joints
            .iter()
            .map(|joint| TorqueActuator::new(model, joint.actuator))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(TorqueDrive {
            signs: joints.iter().map(|joint| joint.sign).collect(),
            torques: vec![0.0; actuators.len()],
            actuators,
        })
    }

    /// Takes the controller's torques (controller convention, one per role).
    pub fn command(&mut self, torques: &[f64]) {
        for ((torque, sign), commanded) in self.torques.iter_mut().zip(&self.signs).zip(torques) {
            *torque = sign * commanded;
        }
    }

    /// Sets each actuator's control for the commanded torque at the current
    /// state; call before every physics step.
    pub fn apply(&self, data: &mut Physics) {
        for (actuator, &torque) in self.actuators.iter().zip(&self.torques) {
            let (q, qd) = (data.qpos()[actuator.qpos], data.qvel()[actuator.dof]);
            data.ctrl_mut()[actuator.actuator] = actuator.ctrl(torque, q, qd);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
