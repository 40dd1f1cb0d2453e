//! The gravity feed-forward of joints held at an angle: the static joint
//! torques that hold the present pose with the robot's weight on its feet.
//!
//! `τ = h(q, q̇) − Σ_f J_f(p_f)ᵀ F_f` at every dof: MuJoCo's bias forces
//! `qfrc_bias` (gravity, Coriolis) less what the floor would contribute if
//! it carried the weight statically: a vertical force F_f = s_f·m·g on each
//! foot f in contact, s_f its share of the measured normal force, applied
//! at p_f = its sole centre shifted (both feet by the same horizontal
//! offset) so that the forces' centre of pressure is under the whole-body
//! CoM. The floating base's rows of τ then vanish for a robot at rest: the
//! joint rows are the torques that keep it there. With no foot on the floor
//! it is `qfrc_bias` alone (a leg in the air holds itself up).
//!
//! Unlike the servo's own error it does not wait for the pose to sag, and
//! unlike the measured actuator torque it is no integrator: only the
//! left/right share of the weight is measured.

use mujoco_rs::mujoco_c::mj_jac;
use mujoco_rs::prelude::*;

use crate::robot::Robot;
use crate::workspace::Physics;

/// The feed-forward of one trial (its scratch buffers).
#[derive(Debug, Clone)]
pub(crate) struct GravityFeedForward {
    /// Foot bodies and sole centres in their frames.
    feet: [(usize, [f64; 3]); 2],
    /// Total mass, kg (the trial's model: `mass_scale` applied).
    mass: f64,
    gravity: [f64; 3],
    jacp: Vec<f64>,
    torques: Vec<f64>,
}

impl GravityFeedForward {
    pub fn new(model: &MjModel, robot: &Robot) -> GravityFeedForward {
        let nv = model.ffi().nv as usize;
        GravityFeedForward {
            feet: [0, 1].map(|side| (robot.feet[side].body, robot.feet[side].centre())),
            mass: model.body_mass().iter().sum(),
            gravity: model.opt().gravity,
            jacp: vec![0.0; 3 * nv],
            torques: vec![0.0; nv],
        }
    }

    /// The torques per dof for the state of `data` (its kinematics, as the
    /// last physics step computed them) and the measured normal force on
    /// each foot.
    pub fn update(&mut self, data: &Physics, foot_force: [f64; 2]) -> &[f64] {
        let nv = self.torques.len();
        self.torques.copy_from_slice(data.qfrc_bias());
        let total = foot_force[0] + foot_force[1];
        if total <= 0.0 || !total.is_finite() {
            return &self.torques;
        }
        let g = self.gravity;
        let g_norm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
        let down = g.map(|x| x / g_norm);
        let horizontal = |v: [f64; 3]| {
            let along: f64 = (0..3).map(|k| v[k] * down[k]).sum();
            std::array::from_fn::<f64, 3, _>(|k| v[k] - along * down[k])
        };
        let centres = self.feet.map(|(body, centre)| (body, to_world(data, body, centre)));
        let shares = foot_force.map(|f| f / total);
        let pressure: [f64; 3] =
            std::array::from_fn(|k| (0..2).map(|side| shares[side] * centres[side].1[k]).sum());
        let shift = horizontal(std::array::from_fn(|k| data.subtree_com()[0][k] - pressure[k]));
        for side in 0..2 {
            if shares[side] <= 0.0 {
                continue;
            }
            let (body, centre) = centres[side];
            let point: [f64; 3] = std::array::from_fn(|k| centre[k] + shift[k]);
            // SAFETY: a valid body; the buffer holds 3·nv numbers.
            unsafe {
                mj_jac(
                    data.model().ffi(),
                    data.ffi(),
                    self.jacp.as_mut_ptr(),
                    std::ptr::null_mut(),
                    &point,
                    body as i32,
                );
            }
            // The floor pushes up: F = −share · m · g.
            let force = g.map(|x| -shares[side] * self.mass * x);
            for (dof, torque) in self.torques.iter_mut().enumerate() {
                *torque -= (0..3).map(|r| self.jacp[r * nv + dof] * force[r]).sum::<f64>();
            }
        }
        &self.torques
    }
}

/// A point of `body`'s frame in the world.
fn to_world(data: &Physics, body: usize, local: [f64; 3]) -> [f64; 3] {
    let (pos, mat) = (data.xpos()[body], data.xmat()[body]);
    std::array::from_fn(|r| pos[r] + (0..3).map(|k| mat[3 * r + k] * local[k]).sum::<f64>())
}
