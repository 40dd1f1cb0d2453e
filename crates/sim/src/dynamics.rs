//! The robot's dynamics for model-based controllers: fills a
//! [`control::Dynamics`] from MuJoCo at a control instant.
//!
//! The state is brought up to date first (`mj_fwdPosition`,
//! `mj_fwdVelocity`, `mj_fwdActuation`: after `mj_step` MuJoCo's derived
//! quantities still describe the state before the step). These only
//! recompute what the next `mj_step` recomputes anyway, so they do not
//! change the simulation.
//!
//! The equation of motion handed over is the one MuJoCo integrates over
//! the next step, `M q̈ + h = Sᵀτ + Σ J_cᵀ f_c` ([`control::Dynamics`]):
//! - `M` is the joint-space inertia (`mj_fullM`, armature included) plus
//!   `h_t · D` on the diagonal, D the velocity damping MuJoCo integrates
//!   implicitly (joint damping for every integrator but RK4, the
//!   actuators' velocity feedback too for `implicit`/`implicitfast`);
//! - `h = qfrc_bias − qfrc_passive − (actuator forces of every actuator
//!   the controller does not drive)`: gravity, Coriolis, springs, joint
//!   damping, and the servos holding the other joints, as they act now.

use control::{DrivenJoint, Dynamics, Frame, Point};
use mujoco_rs::mujoco_c::{
    mj_fullM, mj_fwdActuation, mj_fwdPosition, mj_fwdVelocity, mj_jac, mj_jacDot, mj_jacSubtreeCom,
    mjtIntegrator,
};
use mujoco_rs::prelude::*;

use crate::actuation::TorqueActuator;
use crate::robot::{Robot, RoleJoint};
use crate::workspace::Physics;

/// A driven joint as the probe reads it.
#[derive(Debug, Clone)]
struct Joint {
    /// Its role's index among the controller's roles.
    role: usize,
    qpos: usize,
    dof: usize,
    sign: f64,
    range: Option<[f64; 2]>,
    actuator: usize,
    /// Joint torque per unit of actuator force.
    gear: f64,
    /// Its actuator as a torque source, when it can be one.
    torque: Option<TorqueActuator>,
}

/// Reads the dynamics of one trial's robot (one per trial).
#[derive(Debug, Clone)]
pub(crate) struct Probe {
    joints: Vec<Joint>,
    /// Timestep × the damping MuJoCo integrates implicitly, per dof.
    implicit: Vec<f64>,
    /// Bodies with mass, for the CoM's J̇q̇.
    masses: Vec<(usize, f64)>,
    torso: usize,
    /// Foot bodies, sole centres and contact points in their frames.
    feet: [(usize, [f64; 3], Vec<[f64; 3]>); 2],
    dynamics: Dynamics,
    /// Scratch Jacobians, 3×nv each.
    jacp: Vec<f64>,
    jacr: Vec<f64>,
}

impl Probe {
    /// A probe for `robot` on `model` (the trial's own copy, context
    /// applied), with `joints` driven: (index of its role among the
    /// controller's roles, joint), for each role the robot has.
    pub fn new(model: &MjModel, robot: &Robot, joints: &[(usize, &RoleJoint)]) -> Probe {
        let nv = model.ffi().nv as usize;
        let dt = model.opt().timestep;
        let joints: Vec<Joint> = joints
            .iter()
            .map(|&(role, joint)| {
                let id = model.actuator_trnid()[joint.actuator][0] as usize;
                Joint {
                    role,
                    qpos: joint.qpos,
                    dof: model.jnt_dofadr()[id] as usize,
                    sign: joint.sign,
                    range: joint.range,
                    actuator: joint.actuator,
                    gear: model.actuator_gear()[joint.actuator][0],
                    torque: TorqueActuator::new(model, joint.actuator).ok(),
                }
            })
            .collect();
        let integrator = model.opt().integrator;
        let is = |kind: mjtIntegrator| integrator == kind as i32;
        let mut implicit: Vec<f64> = if is(mjtIntegrator::mjINT_RK4) {
            vec![0.0; nv]
        } else {
            model.dof_damping().iter().map(|d| dt * d).collect()
        };
        if is(mjtIntegrator::mjINT_IMPLICIT) || is(mjtIntegrator::mjINT_IMPLICITFAST) {
            for joint in &joints {
                if let Some(actuator) = &joint.torque {
                    implicit[actuator.dof()] -= dt * actuator.damping();
                }
            }
            for a in held_actuators(model, &joints) {
                if let Ok(actuator) = TorqueActuator::new(model, a) {
                    implicit[actuator.dof()] -= dt * actuator.damping();
                }
            }
        }
        let masses = (1..model.ffi().nbody as usize)
            .map(|b| (b, model.body_mass()[b]))
            .filter(|&(_, m)| m > 0.0)
            .collect();
        let feet = [0, 1].map(|side| {
            let foot = &robot.feet[side];
            (foot.body, foot.centre(), foot.sole.corners().to_vec())
        });
        let contacts = [0, 1].map(|side| feet[side].2.len());
        let mut dynamics = Dynamics::zeroed(nv, joints.len(), contacts);
        // What the trial's model copy fixes.
        dynamics.gravity = model.opt().gravity;
        dynamics.mass = model.body_mass().iter().sum();
        dynamics.timestep = dt;
        Probe {
            dynamics,
            joints,
            implicit,
            masses,
            torso: robot.torso,
            feet,
            jacp: vec![0.0; 3 * nv],
            jacr: vec![0.0; 3 * nv],
        }
    }

    /// The dynamics now (see the module docs).
    pub fn update(&mut self, data: &mut Physics) -> &Dynamics {
        let nv = self.dynamics.nv;
        // SAFETY: the model is the data's own; the calls write only into
        // the data's arrays and the buffers sized for them.
        unsafe {
            let m = data.model().ffi() as *const _;
            let d = data.ffi_mut() as *mut _;
            mj_fwdPosition(m, d);
            mj_fwdVelocity(m, d);
            mj_fwdActuation(m, d);
            mj_fullM(m, d, self.dynamics.mass_matrix.as_mut_ptr());
        }
        let dynamics = &mut self.dynamics;
        for (i, extra) in self.implicit.iter().enumerate() {
            dynamics.mass_matrix[i * nv + i] += extra;
        }
        for i in 0..nv {
            dynamics.bias[i] =
                data.qfrc_bias()[i] - data.qfrc_passive()[i] - data.qfrc_actuator()[i];
        }
        dynamics.velocity.copy_from_slice(data.qvel());
        for (joint, out) in self.joints.iter().zip(&mut dynamics.joints) {
            // The driven actuator's torque is the controller's to choose.
            dynamics.bias[joint.dof] += joint.gear * data.actuator_force()[joint.actuator];
            let (angle, velocity) = (data.qpos()[joint.qpos], data.qvel()[joint.dof]);
            *out = DrivenJoint {
                role: joint.role,
                dof: joint.dof,
                sign: joint.sign,
                angle,
                velocity,
                range: joint.range,
                torque: joint.torque.map_or([f64::NEG_INFINITY, f64::INFINITY], |actuator| {
                    actuator.range(angle, velocity)
                }),
            };
        }

        let (jacp, jacr) = (&mut self.jacp, &mut self.jacr);
        let torso = self.torso;
        frame(data, torso, data.xpos()[torso], jacp, jacr, &mut dynamics.torso);
        for (side, (body, centre, corners)) in self.feet.iter().enumerate() {
            let world = |local: &[f64; 3]| to_world(data, *body, local);
            frame(data, *body, world(centre), jacp, jacr, &mut dynamics.feet[side]);
            for (corner, point) in corners.iter().zip(&mut dynamics.contacts[side]) {
                self::point(data, *body, world(corner), jacp, point);
            }
        }
        self.com(data);
        &self.dynamics
    }

    /// The whole-body CoM: its Jacobian from MuJoCo, its J̇q̇ as the
    /// mass-weighted sum of the bodies' own.
    fn com(&mut self, data: &mut Physics) {
        let nv = self.dynamics.nv;
        let com = &mut self.dynamics.com;
        com.position = data.subtree_com()[0];
        // SAFETY: body 0 exists and the buffer holds 3·nv numbers.
        unsafe {
            let m = data.model().ffi() as *const _;
            mj_jacSubtreeCom(m, data.ffi_mut(), com.jacobian.as_mut_ptr(), 0);
        }
        com.velocity = times(&com.jacobian, &self.dynamics.velocity, nv);
        let total: f64 = self.masses.iter().map(|(_, m)| m).sum();
        let mut bias = [0.0; 3];
        for &(body, mass) in &self.masses {
            let at = data.xipos()[body];
            // SAFETY: a valid body and a 3·nv buffer; no rotational part.
            unsafe {
                mj_jacDot(
                    data.model().ffi(),
                    data.ffi(),
                    self.jacp.as_mut_ptr(),
                    std::ptr::null_mut(),
                    &at,
                    body as i32,
                );
            }
            let body_bias = times(&self.jacp, &self.dynamics.velocity, nv);
            for k in 0..3 {
                bias[k] += mass * body_bias[k] / total;
            }
        }
        self.dynamics.com.bias = bias;
    }
}

/// Actuators other than the driven joints'.
fn held_actuators(model: &MjModel, joints: &[Joint]) -> impl Iterator<Item = usize> {
    let driven: Vec<usize> = joints.iter().map(|joint| joint.actuator).collect();
    (0..model.ffi().nu as usize).filter(move |a| !driven.contains(a))
}

/// Fills `out` for the frame of `body` placed at world point `at`.
fn frame(
    data: &Physics,
    body: usize,
    at: [f64; 3],
    jacp: &mut [f64],
    jacr: &mut [f64],
    out: &mut Frame,
) {
    let model = data.model();
    let nv = model.ffi().nv as usize;
    let velocity = &data.qvel();
    out.position = at;
    let mat = data.xmat()[body];
    out.rotation = std::array::from_fn(|r| std::array::from_fn(|c| mat[3 * r + c]));
    // SAFETY: a valid body; the buffers hold 3·nv numbers each.
    unsafe {
        mj_jac(model.ffi(), data.ffi(), jacp.as_mut_ptr(), jacr.as_mut_ptr(), &at, body as i32);
    }
    out.jacobian[..3 * nv].copy_from_slice(jacp);
    out.jacobian[3 * nv..].copy_from_slice(jacr);
    let (linear, angular) = (times(jacp, velocity, nv), times(jacr, velocity, nv));
    out.velocity = [linear[0], linear[1], linear[2], angular[0], angular[1], angular[2]];
    // SAFETY: as above.
    unsafe {
        mj_jacDot(model.ffi(), data.ffi(), jacp.as_mut_ptr(), jacr.as_mut_ptr(), &at, body as i32);
    }
    let (linear, angular) = (times(jacp, velocity, nv), times(jacr, velocity, nv));
    out.bias = [linear[0], linear[1], linear[2], angular[0], angular[1], angular[2]];
}

/// Fills `out` for the point `at` (world) on `body`.
fn point(data: &Physics, body: usize, at: [f64; 3], jacp: &mut [f64], out: &mut Point) {
    let model = data.model();
    let nv = model.ffi().nv as usize;
    out.position = at;
    // SAFETY: a valid body; the buffers hold 3·nv numbers.
    unsafe {
        mj_jac(
            model.ffi(),
            data.ffi(),
            out.jacobian.as_mut_ptr(),
            std::ptr::null_mut(),
            &at,
            body as i32,
        );
        mj_jacDot(
            model.ffi(),
            data.ffi(),
            jacp.as_mut_ptr(),
            std::ptr::null_mut(),
            &at,
            body as i32,
        );
    }
    out.velocity = times(&out.jacobian, data.qvel(), nv);
    out.bias = times(jacp, data.qvel(), nv);
}

/// A 3×n matrix (row-major) times a vector.
fn times(matrix: &[f64], vector: &[f64], n: usize) -> [f64; 3] {
    std::array::from_fn(|r| (0..n).map(|k| matrix[r * n + k] * vector[k]).sum())
}

/// A point of `body`'s frame in the world.
fn to_world(data: &Physics, body: usize, local: &[f64; 3]) -> [f64; 3] {
    let (pos, mat) = (data.xpos()[body], data.xmat()[body]);
    std::array::from_fn(|r| pos[r] + (0..3).map(|k| mat[3 * r + k] * local[k]).sum::<f64>())
}

#[cfg(test)]
mod tests {
    use super::*;
    use control::Role;
    use mujoco_rs::mujoco_c::{mj_forward, mj_integratePos};

    /// icub in its keyframe, moving: every dof at a small velocity.
    fn start(robot: &Robot) -> Physics {
        let mut data = MjData::new(Box::new(robot.model.clone()));
        data.qpos_mut().copy_from_slice(&robot.qpos0);
        data.ctrl_mut().copy_from_slice(&robot.hold);
        for (i, v) in data.qvel_mut().iter_mut().enumerate() {
            *v = 0.05 * ((i as f64 * 0.7).sin());
        }
        data.forward();
        data
    }

    #[test]
    fn the_equation_of_motion_holds_with_mujocos_own_accelerations() {
        let robot = Robot::load("icub", None).unwrap();
        let model = robot.model.clone();
        let mut data = start(&robot);
        let joints: Vec<(usize, &RoleJoint)> =
            Role::LEGS.iter().enumerate().map(|(k, role)| (k, &robot.roles[role])).collect();
        let mut probe = Probe::new(&model, &robot, &joints);
        let d = probe.update(&mut data).clone();
        // SAFETY: the model is the data's own.
        unsafe {
            let m = data.model().ffi() as *const _;
            mj_forward(m, data.ffi_mut());
        }
        let nv = d.nv;
        let qacc = data.qacc();
        let mut largest: f64 = 0.0;
        for i in 0..nv {
            // Without the implicit damping term, M q̈ + h must equal the
            // driven torques plus the constraint (contact) forces.
            let inertia: f64 = (0..nv).map(|k| d.mass_matrix[i * nv + k] * qacc[k]).sum::<f64>()
                - probe.implicit[i] * qacc[i];
            let driven: f64 = d
                .joints
                .iter()
                .zip(&probe.joints)
                .filter(|(joint, _)| joint.dof == i)
                .map(|(_, j)| {
                    model.actuator_gear()[j.actuator][0] * data.actuator_force()[j.actuator]
                })
                .sum();
            let residual = inertia + d.bias[i] - driven - data.qfrc_constraint()[i];
            largest = largest.max(residual.abs());
        }
        assert!(largest < 1e-8, "largest residual {largest}");
        assert!(probe.implicit.iter().all(|&x| x >= 0.0) && probe.implicit[6] > 0.0);
    }

    #[test]
    fn velocities_are_the_jacobians_times_the_joint_velocities() {
        let robot = Robot::load("icub", None).unwrap();
        let mut data = start(&robot);
        let joints: Vec<(usize, &RoleJoint)> =
            Role::LEGS.iter().enumerate().map(|(k, role)| (k, &robot.roles[role])).collect();
        let mut probe = Probe::new(&robot.model, &robot, &joints);
        let before = probe.update(&mut data).clone();
        // Move the state along q̇ for a short time and compare positions.
        let h = 1e-6;
        let qvel = data.qvel().to_vec();
        // SAFETY: qpos has nq numbers and qvel nv.
        unsafe {
            let m = data.model().ffi() as *const _;
            mj_integratePos(m, data.ffi_mut().qpos, qvel.as_ptr(), h)
        };
        let after = probe.update(&mut data).clone();
        let check = |what: &str, p0: [f64; 3], p1: [f64; 3], v: [f64; 3]| {
            for k in 0..3 {
                let fd = (p1[k] - p0[k]) / h;
                assert!((fd - v[k]).abs() < 1e-5, "{what} axis {k}: {fd} vs {}", v[k]);
            }
        };
        check("CoM", before.com.position, after.com.position, before.com.velocity);
        check("torso", before.torso.position, after.torso.position, {
            let v = before.torso.velocity;
            [v[0], v[1], v[2]]
        });
        for side in 0..2 {
            for (a, b) in before.contacts[side].iter().zip(&after.contacts[side]) {
                check("sole corner", a.position, b.position, a.velocity);
            }
        }
    }
}
