//! Controller `wbc`: the thesis's whole-body controller for the iCub and the
//! XDE-manikin (Appendix B, after Salini, Padois and Bidaud 2011): every
//! control step one weighted QP over the joint accelerations, the contact
//! forces and the joint torques, tracking the walk of the ZMP pattern
//! generator; the torques are its output.
//!
//! # The QP
//! The thesis's dynamic variable is `X = (q̈, τ, w_c)`: all `nv`
//! generalized accelerations (floating base included), one torque per
//! driven joint (the roles, in order), and a 3-D force (world frame) at
//! each corner of each supporting sole. The equation of motion (B.1), as
//! the simulator integrates it, `M q̈ + h = Sᵀτ + Σ J_cᵀ w_c`
//! ([`Dynamics`]), is an equality constraint in X; here it is used to
//! eliminate q̈ exactly, `q̈ = M⁻¹(Sᵀτ + Σ J_cᵀ w_c − h)` (one Cholesky
//! factorization of M), so the QP Clarabel solves has the variables
//! `x = (τ, w_c)` only: on icub 12 + 24 = 36 in double support instead of
//! 38 + 36 = 74, and no equality rows. Same optimum, about 3× less time.
//!
//! Constraints:
//! - Coulomb friction cones `‖w_t‖ ≤ μ_c w_n` at every contact point, as
//!   second-order cones (B.5 linearises them), μ_c = `controller_friction`;
//! - a foot about to lift carries at most 1.5 × (1 − progress) of the
//!   weight in double support, and a swinging foot has no contact forces
//!   (B.6);
//! - torque limits (B.7): the actuator's own at the present state, within
//!   ±`torque_limit`;
//! - joint limits (B.8) with anticipation h₁ = [`LIMIT_HORIZON`], for the
//!   driven joints within [`LIMIT_MARGIN`] of a limit; the QP is solved
//!   again without them if they make it infeasible.
//!
//! Tasks, minimised as `½ Σ w² ‖E X − f‖²` (B.2; weights of Table B.1 as
//! defaults), each servoed as eq. B.3 (`ẍ_des = ẍ_goal + K_p ε + K_d ε̇`,
//! minus the task's `J̇q̇`):
//! - ZMP control: the CoM's horizontal acceleration, planned by ZMP preview
//!   control on the cart-table model (controller `zmp`'s generator: same
//!   footsteps, reference, preview gains and friction bound);
//! - feet trajectories: the swing foot's sole centre and orientation
//!   (6-D), towards the generator's swing path, landing flat;
//! - contact points: zero acceleration of each supporting sole corner;
//! - posture: the driven joints towards their initial angles;
//! - waist rotation and altitude: the torso upright (its initial
//!   orientation) at `crouch` × its initial height above the soles;
//! - minimisation of the action variable: `‖X‖² = ‖q̈‖² + ‖τ‖² + ‖w_c‖²`.
//!
//! # Against Appendix B, point by point
//! - **Same**: the dynamic variable and the equation of motion, the
//!   friction cones and their ratio as the controller's CoF (Table 5.4),
//!   torque limits (80 N·m in the thesis: `torque_limit`), the weighting
//!   strategy (one QP, weights squared as in B.2), the tasks of Table B.1
//!   with its weights and gains as defaults, contacts as tasks rather than
//!   hard equalities (B.2's reason: no infeasible QP when a foot cannot
//!   stop), the walk's parameters (Tables 5.2/5.4).
//! - **Contact model**: the sole's four corners (the thesis's iCub also
//!   had 4 contact points per foot), support phases from the plan, not
//!   from contact detection; exact (second-order) friction cones rather
//!   than linearised ones; MuJoCo's soft contacts rather than XDE's.
//! - **ZMP task**: Table B.1 gives it no gains because the thesis's
//!   pattern generator was a model-predictive controller re-planned from
//!   the measured state every step (Wieber 2006); here the preview plan is
//!   open loop and the task servos the CoM to it (`com_kp`, `com_kd`).
//! - **Minimisation of X**: weight 1e-3 by default, not Table B.1's 1e-7
//!   (whose K_p, K_d mean nothing for a regularisation and are not used):
//!   at 1e-7 nothing but the solver's path settles how the weight is shared
//!   between the feet and the corners (the first version of this QP, with
//!   q̈ as variables, made icub fall on a floor of friction 0.25 at 1e-7 and
//!   walk at 1e-3; the present one walks there at either).
//! - **Posture**: only the driven joints (the roles); the joints without a
//!   role (iCub's torso, shoulder yaw, wrists, neck roll) are held by their
//!   own servos, which the simulator folds into `M` and `h`. Table B.1's
//!   separate arm and back postures therefore do not appear.
//! - **Joint limits**: enforced near a limit (the thesis disabled them, as
//!   they crashed XDE); velocity limits (B.9) are not modelled, as in the
//!   thesis.
//! - **Solver and rates**: Clarabel (interior point, second-order cones)
//!   instead of qld, one QP rather than a group of them; the QP runs at the
//!   trial's control period (default 8 ms; the thesis used 10 ms for both
//!   physics and control) while the physics runs at the model's timestep
//!   (2 ms on icub), each actuator turning the held torque into its control
//!   at every physics step (sim's torque path).
//!
//! The controller needs no particular joint: it works on whatever joints
//! its roles map to (a leg without an ankle roll, like Unitree H1's, has
//! simply one driven joint fewer: hip yaws and ankle rolls are optional
//! roles) and on any actuator the simulator can turn a torque into (motors
//! and position or velocity servos).

mod cholesky;
mod plan;
mod qp;
mod table;

use std::time::Instant;

use crate::{Body, Command, Controller, ControllerKind, Dynamics, Observation, ParamSpec, Role};
use cholesky::Cholesky;
use plan::{Foot, Plan};
use qp::Qp;
pub use table::{PARAMS, Task, WbcParams};

/// Anticipation h₁ of the joint-limit constraint (B.8), s.
pub const LIMIT_HORIZON: f64 = 0.05;

/// How close to a limit (at h₁ ahead) a joint gets its B.8 constraint, rad.
pub const LIMIT_MARGIN: f64 = 0.1;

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

    /// The QP of this instant, or `None` if the inertia is not positive
    /// definite.
    fn problem(&self, walk: &Walk, d: &Dynamics) -> Option<(Qp, Layout, Accelerations)> {
        let p = &self.params;
        let nv = d.nv;
        let feet = walk.plan.feet();
        let contacts = [0, 1].map(|side| match feet[side] {
            Foot::Support { .. } => d.contacts[side].len(),
            Foot::Swing { .. } => 0,
        });
        let layout = Layout::new(d.joints.len(), contacts);
        let q = Accelerations::new(d, &layout)?;
        let mut qp = Qp::new(layout.n);

        // Contact forces: friction cones, the load bound of a lifting foot.
        let weight = d.mass * norm(d.gravity);
        for (side, foot) in feet.iter().enumerate() {
            let Foot::Support { load } = *foot else { continue };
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
        q.task(&mut qp, p.com.weight, &d.com.jacobian[..2 * nv], &target);

        // Waist altitude and rotation.
        let torso = &d.torso;
        let waist = &p.waist;
        let altitude = waist.kp * (walk.waist_height - torso.position[2])
            - waist.kd * torso.velocity[2]
            - torso.bias[2];
        q.task(&mut qp, waist.weight, &torso.jacobian[2 * nv..3 * nv], &[altitude]);
        let error = rotation_error(&walk.torso_rotation, &torso.rotation);
        let target: Vec<f64> = (0..3)
            .map(|k| waist.kp * error[k] - waist.kd * torso.velocity[3 + k] - torso.bias[3 + k])
            .collect();
        q.task(&mut qp, waist.weight, &torso.jacobian[3 * nv..], &target);

        // Feet: the swing foot's trajectory; the supporting soles' corners
        // at rest.
        for (side, plan) in feet.iter().enumerate() {
            let foot = &d.feet[side];
            match *plan {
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
                    q.task(&mut qp, task.weight, &foot.jacobian, &target);
                }
                Foot::Support { .. } => {
                    for point in &d.contacts[side] {
                        let target = point.bias.map(|b| -b);
                        q.task(&mut qp, p.contact_weight, &point.jacobian, &target);
                    }
                }
            }
        }

        // Posture of the driven joints.
        for (j, joint) in d.joints.iter().enumerate() {
            let task = &p.posture;
            let target = task.kp * (walk.posture[j] - joint.angle) - task.kd * joint.velocity;
            qp.task(task.weight, q.row(joint.dof), &[target - q.offset(joint.dof)]);
        }

        // The action variable: accelerations, torques, forces.
        q.minimize(&mut qp, p.effort_weight);
        qp.regularize(p.effort_weight);
        Some((qp, layout, q))
    }

    /// The joint-limit constraints (B.8) on the accelerations of the
    /// driven joints that are near a limit: within [`LIMIT_MARGIN`] of it
    /// h₁ ahead at their present velocity. (Farther away, the constraint
    /// binds only above 2·margin/h₁² = 80 rad/s², and each row, dense in
    /// the QP's variables, costs.)
    fn limit_joints(qp: &mut Qp, q: &Accelerations, d: &Dynamics) {
        let h = LIMIT_HORIZON;
        for joint in &d.joints {
            let ahead = joint.angle + joint.velocity * h;
            let near =
                |[low, high]: [f64; 2]| ahead - low < LIMIT_MARGIN || high - ahead < LIMIT_MARGIN;
            if let Some([low, high]) = joint.range.filter(|&range| near(range)) {
                let (row, offset) = (q.row(joint.dof), q.offset(joint.dof));
                qp.inequality(row, 2.0 * (high - ahead) / (h * h) - offset);
                let negated: Vec<f64> = row.iter().map(|a| -a).collect();
                qp.inequality(&negated, offset - 2.0 * (low - ahead) / (h * h));
            }
        }
    }
}

/// The accelerations as an affine function of the QP's variables, from the
/// equation of motion: `q̈ = M⁻¹ (Sᵀτ + Σ J_cᵀ w_c − h) = A x + a₀`.
#[derive(Debug, Clone)]
struct Accelerations {
    nv: usize,
    nx: usize,
    /// nv × nx, row-major.
    a: Vec<f64>,
    a0: Vec<f64>,
}

impl Accelerations {
    fn new(d: &Dynamics, layout: &Layout) -> Option<Accelerations> {
        let (nv, nx) = (d.nv, layout.n);
        let m = Cholesky::new(&d.mass_matrix, nv)?;
        let mut a = vec![0.0; nv * nx];
        let mut column = vec![0.0; nv];
        let mut solve_into = |x: usize, column: &mut Vec<f64>| {
            m.solve(column);
            for (i, value) in column.iter().enumerate() {
                a[i * nx + x] = *value;
            }
        };
        for (j, joint) in d.joints.iter().enumerate() {
            column.fill(0.0);
            column[joint.dof] = 1.0;
            solve_into(layout.torque(j), &mut column);
        }
        for side in 0..2 {
            for (c, point) in d.contacts[side].iter().take(layout.contacts[side]).enumerate() {
                for axis in 0..3 {
                    column.copy_from_slice(&point.jacobian[axis * nv..(axis + 1) * nv]);
                    solve_into(layout.force(side, c) + axis, &mut column);
                }
            }
        }
        let mut a0: Vec<f64> = d.bias.iter().map(|h| -h).collect();
        m.solve(&mut a0);
        Some(Accelerations { nv, nx, a, a0 })
    }

    /// q̈_i's row of A.
    fn row(&self, i: usize) -> &[f64] {
        &self.a[i * self.nx..(i + 1) * self.nx]
    }

    /// q̈_i at x = 0.
    fn offset(&self, i: usize) -> f64 {
        self.a0[i]
    }

    /// Adds the task `weight² ‖E q̈ − target‖²` for the k×nv matrix `e`.
    fn task(&self, qp: &mut Qp, weight: f64, e: &[f64], target: &[f64]) {
        let (nv, nx) = (self.nv, self.nx);
        let rows = target.len();
        let mut ea = vec![0.0; rows * nx];
        let mut goal = target.to_vec();
        for r in 0..rows {
            let e_row = &e[r * nv..(r + 1) * nv];
            for (i, &eri) in e_row.iter().enumerate() {
                if eri == 0.0 {
                    continue;
                }
                goal[r] -= eri * self.a0[i];
                for (out, &aij) in ea[r * nx..(r + 1) * nx].iter_mut().zip(self.row(i)) {
                    *out += eri * aij;
                }
            }
        }
        qp.task(weight, &ea, &goal);
    }

    /// Adds `weight² ‖q̈‖²`.
    fn minimize(&self, qp: &mut Qp, weight: f64) {
        let goal: Vec<f64> = self.a0.iter().map(|a| -a).collect();
        qp.task(weight, &self.a, &goal);
    }
}

/// Where each variable sits in the QP's x = (τ, w_c).
#[derive(Debug, Clone, Copy)]
struct Layout {
    joints: usize,
    /// Contact points with a force variable, per foot.
    contacts: [usize; 2],
    n: usize,
}

impl Layout {
    fn new(joints: usize, contacts: [usize; 2]) -> Layout {
        Layout { joints, contacts, n: joints + 3 * (contacts[0] + contacts[1]) }
    }

    fn torque(&self, j: usize) -> usize {
        j
    }

    /// The first of the three force components (world x, y, z) of contact
    /// point `c` of foot `side`.
    fn force(&self, side: usize, c: usize) -> usize {
        let before = if side == 0 { 0 } else { self.contacts[0] };
        self.joints + 3 * (before + c)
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
        assert!(
            dynamics.joints.iter().all(|joint| joint.role < torques.len()),
            "one torque per role of the kind"
        );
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
        let joints = dynamics.joints.len();
        let solved = self.problem(&walk, dynamics).and_then(|(mut qp, layout, q)| {
            let unlimited = qp.clone();
            Wbc::limit_joints(&mut qp, &q, dynamics);
            self.stats.variables = self.stats.variables.max(qp.variables());
            self.stats.constraints = self.stats.constraints.max(qp.constraints());
            self.stats.solves += 1;
            let solved = qp.solve().or_else(|| {
                self.stats.solves += 1;
                let solved = unlimited.solve();
                self.stats.relaxed += usize::from(solved.is_some());
                solved
            })?;
            self.stats.iterations += u64::from(solved.iterations);
            Some((0..joints).map(|j| solved.x[layout.torque(j)]).collect())
        });
        match solved {
            Some(torques) => self.torques = torques,
            None => {
                self.stats.failures += 1;
                self.torques.resize(joints, 0.0);
            }
        }
        // Roles the robot lacks get no torque.
        torques.fill(0.0);
        for (tau, joint) in self.torques.iter().zip(&dynamics.joints) {
            torques[joint.role] = joint.sign * tau;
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
