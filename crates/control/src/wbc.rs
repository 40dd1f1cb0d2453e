//! Controller `wbc`: the thesis's whole-body controller for the iCub and the
//! XDE-manikin (Appendix B, after Salini, Padois and Bidaud 2011): every
//! control step one weighted QP over the joint accelerations, the contact
//! forces and the joint torques, tracking the walk of the ZMP pattern
//! generator; the torques are its output.
//!
//! # The QP
//! Variables `X = (q̈, τ, w_c)`: all `nv` generalized accelerations
//! (floating base included), one torque per driven joint (the roles, in
//! order), and a 3-D force at each corner of each supporting sole.
//!
//! Constraints:
//! - equation of motion (B.1) as the simulator integrates it:
//!   `M q̈ + h = Sᵀ τ + Σ J_cᵀ w_c` ([`Dynamics`]);
//! - Coulomb friction cones `‖w_t‖ ≤ μ_c w_n` at every contact point, as
//!   second-order cones (B.5 linearises them), μ_c = `controller_friction`;
//! - a foot about to lift carries at most 1.5 × (1 − progress) of the
//!   weight in double support, and a swinging foot has no contact forces
//!   (B.6);
//! - torque limits (B.7): the actuator's, within ±`torque_limit`;
//! - joint limits (B.8) with anticipation h₁ = [`LIMIT_HORIZON`]: the QP
//!   is solved again without them if they make it infeasible.
//!
//! Tasks, minimised as `½ Σ w² ‖E X − f‖²` (B.2, weights of Table B.1 as
//! defaults), each servoed as eq. B.3 (`ẍ_des = ẍ_goal + K_p ε + K_d ε̇`):
//! - ZMP control: the CoM's horizontal acceleration, planned by ZMP preview
//!   control on the cart-table model (controller `zmp`'s generator: same
//!   footsteps, reference, preview gains and friction bound);
//! - feet trajectories: the swing foot's sole centre and orientation
//!   (6-D), towards the generator's swing path, landing flat;
//! - contact points: zero acceleration of each supporting sole corner;
//! - posture: the driven joints towards their initial angles;
//! - waist rotation and altitude: the torso upright (its initial
//!   orientation) at `crouch` × its initial height above the soles;
//! - minimisation of the action variable: `‖X‖²`.
//!
//! # Against Appendix B, point by point
//! - **Same**: the variables, the equation of motion, the friction cones
//!   and their ratio as the controller's CoF (Table 5.4), torque limits
//!   (80 N·m in the thesis, `torque_limit` here), the weighting strategy
//!   (one QP, weights squared as in B.2), the list of tasks of Table B.1
//!   and its weights and gains as defaults, contacts as tasks rather than
//!   hard equalities (B.2's reason: no infeasible QP when a foot cannot
//!   stop), the walk's parameters (Tables 5.2/5.4).
//! - **Contact model**: the sole's four corners (the thesis's iCub also
//!   had 4 contact points per foot), with the support phases taken from
//!   the plan, not from contact detection; friction cones exact (SOC)
//!   rather than linearised.
//! - **ZMP task**: Table B.1 gives it no gains because the thesis's
//!   pattern generator was a model-predictive controller re-planned from
//!   the measured state every step (Wieber 2006); here the preview plan is
//!   open loop and the task servos the CoM to it with `com_kp`, `com_kd`.
//! - **Posture**: only the driven joints (the roles); the joints without a
//!   role (iCub's torso, shoulder yaw, wrists, neck roll) are held by their
//!   own servos, which the simulator folds into `M` and `h`. Table B.1's
//!   separate arm and back postures therefore do not appear.
//! - **Joint limits**: enforced (the thesis disabled them, as they crashed
//!   XDE); velocity limits (B.9) are not modelled, as in the thesis.
//! - **Solver and rates**: Clarabel (interior point, second-order cones)
//!   instead of qld; the QP runs at the trial's control period (default
//!   8 ms; the thesis used 10 ms for both physics and control) while the
//!   physics runs at the model's timestep (2 ms on icub) with the torques
//!   held in between; the simulator is MuJoCo with its soft contacts, not
//!   XDE.
//!
//! The controller needs no particular joint: it works on whatever joints
//! its roles map to (a leg without an ankle roll has simply one driven
//! joint fewer) and on any actuator the simulator can turn a torque into.

mod plan;
mod qp;
mod table;

use std::time::Instant;

use crate::{Body, Command, Controller, ControllerKind, Dynamics, Observation, ParamSpec, Role};
use plan::{Foot, Plan};
use qp::Qp;
pub use table::{PARAMS, Task, WbcParams};

/// Anticipation h₁ of the joint-limit constraint (B.8), s.
pub const LIMIT_HORIZON: f64 = 0.05;

/// The driven roles of the registered `wbc`: both legs (see
/// [`Wbc::new`] to drive another set).
const ROLES: [Role; 12] = Role::LEGS;

/// The `wbc` controller kind.
pub struct WbcKind;

impl ControllerKind for WbcKind {
    fn name(&self) -> &'static str {
        "wbc"
    }

    fn roles(&self) -> &'static [Role] {
        &ROLES
    }

    fn params(&self) -> &'static [ParamSpec] {
        &PARAMS
    }

    fn build(&self, values: &[f64], control_period: f64, body: &Body) -> Box<dyn Controller> {
        Box::new(Wbc::new(values, control_period, body))
    }

    fn command(&self) -> Command {
        Command::Torques
    }
}

/// What the QPs of one trial cost.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct QpStats {
    /// QPs solved (one per control step, two when the joint limits had to
    /// be dropped).
    pub solves: usize,
    /// Control steps whose QP had no solution even without the joint
    /// limits (the previous torques were kept).
    pub failures: usize,
    /// Control steps solved only without the joint limits.
    pub relaxed: usize,
    /// Interior-point iterations, summed.
    pub iterations: u64,
    /// Wall time spent building and solving, s.
    pub seconds: f64,
    /// Largest number of variables and of constraint rows.
    pub variables: usize,
    pub constraints: usize,
}

/// A running whole-body controller (one per trial).
#[derive(Debug, Clone)]
pub struct Wbc {
    params: WbcParams,
    period: f64,
    walk: Option<Walk>,
    /// The last torques (model convention), kept when a QP fails.
    torques: Vec<f64>,
    stats: QpStats,
}

/// What the controller fixes at its first step.
#[derive(Debug, Clone)]
struct Walk {
    plan: Plan,
    /// Initial torso and feet orientations: the waist and sole targets.
    torso_rotation: [[f64; 3]; 3],
    feet_rotation: [[[f64; 3]; 3]; 2],
    /// The waist's target height, world z.
    waist_height: f64,
    /// Initial driven joint angles (model): the posture target.
    posture: Vec<f64>,
}

impl Wbc {
    /// A controller for one value per [`PARAMS`] entry, solving its QP every
    /// `control_period` seconds. The body's geometry is measured from the
    /// dynamics at the first step, so `_body` is not needed; the driven
    /// joints are whatever the dynamics lists (one per role of the kind
    /// that built it).
    ///
    /// # Panics
    /// If a value is missing or out of range, or the period is not positive.
    pub fn new(values: &[f64], control_period: f64, _body: &Body) -> Wbc {
        assert!(
            control_period > 0.0 && control_period.is_finite(),
            "control period {control_period} s must be positive"
        );
        Wbc {
            params: WbcParams::from_values(values),
            period: control_period,
            walk: None,
            torques: Vec::new(),
            stats: QpStats::default(),
        }
    }

    /// What the QPs have cost so far.
    pub fn stats(&self) -> QpStats {
        self.stats
    }

    /// Fixes the walk from the first measured state.
    fn start(&self, dynamics: &Dynamics) -> Walk {
        let p = &self.params;
        let soles = dynamics.feet.each_ref().map(|foot| foot.position);
        let floor = (soles[0][2] + soles[1][2]) / 2.0;
        let torso = &dynamics.torso;
        let waist_height = floor + p.crouch * (torso.position[2] - floor);
        let lowered = torso.position[2] - waist_height;
        let com = dynamics.com.position;
        let pendulum = com[2] - floor - lowered;
        assert!(pendulum > 0.0, "the CoM {com:?} is not above the soles {soles:?}");
        Walk {
            plan: Plan::new(&p.pattern, self.period, soles, [com[0], com[1]], pendulum),
            torso_rotation: torso.rotation,
            feet_rotation: dynamics.feet.each_ref().map(|foot| foot.rotation),
            waist_height,
            posture: dynamics.joints.iter().map(|joint| joint.angle).collect(),
        }
    }

    /// The QP of this instant.
    fn problem(&self, walk: &Walk, d: &Dynamics) -> (Qp, Layout) {
        let p = &self.params;
        let nv = d.nv;
        let feet = walk.plan.feet();
        let contacts = [0, 1].map(|side| match feet[side] {
            Foot::Support { .. } => d.contacts[side].len(),
            Foot::Swing { .. } => 0,
        });
        let layout = Layout::new(nv, d.joints.len(), contacts);
        let mut qp = Qp::new(layout.n);

        // Equation of motion: M q̈ − Sᵀτ − Σ J_cᵀ w_c = −h.
        let mut row = vec![0.0; layout.n];
        for i in 0..nv {
            row.fill(0.0);
            row[..nv].copy_from_slice(&d.mass_matrix[i * nv..(i + 1) * nv]);
            for (j, joint) in d.joints.iter().enumerate() {
                if joint.dof == i {
                    row[layout.torque(j)] = -1.0;
                }
            }
            for (side, points) in d.contacts.iter().enumerate() {
                for c in 0..layout.contacts[side] {
                    for axis in 0..3 {
                        row[layout.force(side, c) + axis] = -points[c].jacobian[axis * nv + i];
                    }
                }
            }
            qp.equality(&row, -d.bias[i]);
        }

        // Contact forces: friction cones, the load bound of a lifting foot.
        let weight = d.mass * norm(d.gravity);
        for side in 0..2 {
            let Foot::Support { load } = feet[side] else { continue };
            for c in 0..layout.contacts[side] {
                let force = layout.force(side, c);
                qp.friction_cone(force, p.pattern.controller_friction);
                qp.bound(force + 2, 1.0, load * weight);
            }
        }

        // Torque limits (B.7).
        for (j, joint) in d.joints.iter().enumerate() {
            let [low, high] = joint.torque;
            qp.bound(layout.torque(j), 1.0, high.min(p.torque_limit));
            qp.bound(layout.torque(j), -1.0, low.max(-p.torque_limit));
        }

        // ZMP task: the planned CoM acceleration, servoed (B.3).
        let com = walk.plan.com();
        let target: Vec<f64> = (0..2)
            .map(|axis| {
                let [c, v, a] = com[axis];
                let (x, xd) = (d.com.position[axis], d.com.velocity[axis]);
                a + p.com.kp * (c - x) + p.com.kd * (v - xd) - d.com.bias[axis]
            })
            .collect();
        qp.task(p.com.weight, nv, &d.com.jacobian[..2 * nv], &target);

        // Waist altitude and rotation.
        let torso = &d.torso;
        let waist = &p.waist;
        let altitude = waist.kp * (walk.waist_height - torso.position[2])
            - waist.kd * torso.velocity[2]
            - torso.bias[2];
        qp.task(waist.weight, nv, &torso.jacobian[2 * nv..3 * nv], &[altitude]);
        let error = rotation_error(&walk.torso_rotation, &torso.rotation);
        let target: Vec<f64> = (0..3)
            .map(|k| waist.kp * error[k] - waist.kd * torso.velocity[3 + k] - torso.bias[3 + k])
            .collect();
        qp.task(waist.weight, nv, &torso.jacobian[3 * nv..], &target);

        // Feet: the swing foot's trajectory; the supporting soles' corners
        // at rest.
        for side in 0..2 {
            let foot = &d.feet[side];
            match feet[side] {
                Foot::Swing { motion: [position, velocity, acceleration] } => {
                    let task = &p.foot;
                    let error = rotation_error(&walk.feet_rotation[side], &foot.rotation);
                    let target: Vec<f64> = (0..6)
                        .map(|k| {
                            let servo = if k < 3 {
                                acceleration[k]
                                    + task.kp * (position[k] - foot.position[k])
                                    + task.kd * (velocity[k] - foot.velocity[k])
                            } else {
                                task.kp * error[k - 3] - task.kd * foot.velocity[k]
                            };
                            servo - foot.bias[k]
                        })
                        .collect();
                    qp.task(task.weight, nv, &foot.jacobian, &target);
                }
                Foot::Support { .. } => {
                    for point in &d.contacts[side] {
                        let target = point.bias.map(|b| -b);
                        qp.task(p.contact_weight, nv, &point.jacobian, &target);
                    }
                }
            }
        }

        // Posture of the driven joints.
        for (j, joint) in d.joints.iter().enumerate() {
            let task = &p.posture;
            let target = task.kp * (walk.posture[j] - joint.angle) - task.kd * joint.velocity;
            qp.track(task.weight, joint.dof, target);
        }

        qp.regularize(p.effort_weight);
        (qp, layout)
    }

    /// The joint-limit constraints (B.8) on the driven joints' accelerations.
    fn limit_joints(qp: &mut Qp, d: &Dynamics) {
        let h = LIMIT_HORIZON;
        for joint in &d.joints {
            if let Some([low, high]) = joint.range {
                let ahead = joint.angle + joint.velocity * h;
                qp.bound(joint.dof, 1.0, 2.0 * (high - ahead) / (h * h));
                qp.bound(joint.dof, -1.0, 2.0 * (low - ahead) / (h * h));
            }
        }
    }
}

/// Where each variable sits in X.
#[derive(Debug, Clone, Copy)]
struct Layout {
    nv: usize,
    joints: usize,
    /// Contact points with a force variable, per foot.
    contacts: [usize; 2],
    n: usize,
}

impl Layout {
    fn new(nv: usize, joints: usize, contacts: [usize; 2]) -> Layout {
        Layout { nv, joints, contacts, n: nv + joints + 3 * (contacts[0] + contacts[1]) }
    }

    fn torque(&self, j: usize) -> usize {
        self.nv + j
    }

    /// The first of the three force components of contact point `c` of
    /// foot `side`.
    fn force(&self, side: usize, c: usize) -> usize {
        let before = if side == 0 { 0 } else { self.contacts[0] };
        self.nv + self.joints + 3 * (before + c)
    }
}

impl Controller for Wbc {
    /// # Panics
    /// Always: the whole-body controller needs the robot's dynamics, which
    /// the simulator gives it through [`Controller::step_dynamic`] (it says
    /// so by [`Controller::uses_dynamics`]).
    fn step(&mut self, _: &Observation, _: f64, _: &mut [f64]) {
        panic!("the wbc controller needs the robot's dynamics (Controller::step_dynamic)");
    }

    fn uses_dynamics(&self) -> bool {
        true
    }

    fn step_dynamic(
        &mut self,
        _observation: &Observation,
        dynamics: &Dynamics,
        dt: f64,
        torques: &mut [f64],
    ) {
        assert_eq!(torques.len(), dynamics.joints.len(), "one torque per driven joint");
        assert!(
            dt >= 0.0 && dt.is_finite(),
            "control step dt = {dt} s must be finite and not negative"
        );
        let clock = Instant::now();
        let mut walk = match self.walk.take() {
            Some(walk) => walk,
            None => self.start(dynamics),
        };
        walk.plan.advance(dt);
        let (mut qp, layout) = self.problem(&walk, dynamics);
        let unlimited = qp.clone();
        Wbc::limit_joints(&mut qp, dynamics);
        self.stats.variables = self.stats.variables.max(qp.variables());
        self.stats.constraints = self.stats.constraints.max(qp.constraints());
        self.stats.solves += 1;
        let mut solved = qp.solve();
        if solved.is_none() {
            self.stats.solves += 1;
            solved = unlimited.solve();
            self.stats.relaxed += usize::from(solved.is_some());
        }
        match solved {
            Some(solution) => {
                self.stats.iterations += u64::from(solution.iterations);
                self.torques = (0..layout.joints).map(|j| solution.x[layout.torque(j)]).collect();
            }
            None => {
                self.stats.failures += 1;
                self.torques.resize(layout.joints, 0.0);
            }
        }
        for ((out, tau), joint) in torques.iter_mut().zip(&self.torques).zip(&dynamics.joints) {
            *out = joint.sign * tau;
        }
        self.walk = Some(walk);
        self.stats.seconds += clock.elapsed().as_secs_f64();
    }

    /// The planned CoM path relative to its start (the torso carries it).
    fn intended_position(&self, time: f64) -> Option<[f64; 2]> {
        Some(self.walk.as_ref()?.plan.displacement_at(time))
    }
}

/// The rotation vector (world frame) that turns `actual` into `target`:
/// the axis-angle of `target · actualᵀ`.
fn rotation_error(target: &[[f64; 3]; 3], actual: &[[f64; 3]; 3]) -> [f64; 3] {
    let r: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).map(|k| target[i][k] * actual[j][k]).sum())
    });
    let axis = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]];
    let sine = norm(axis) / 2.0;
    let cosine = ((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0).clamp(-1.0, 1.0);
    let angle = sine.atan2(cosine);
    // angle / sin(angle) → 1 for small angles.
    let scale = if sine > 1e-9 { angle / (2.0 * sine) } else { 0.5 };
    axis.map(|a| a * scale)
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests;
