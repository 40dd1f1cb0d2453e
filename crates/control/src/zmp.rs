//! Controller `zmp`: a walking pattern generator after Kajita's ZMP preview
//! control on the cart-table (linear inverted pendulum) model — the family
//! the thesis's iCub controller builds on.
//!
//! Every control period:
//! 1. [`footsteps`] says where the gait is (standing, double or single
//!    support of step k) and where the feet go: a straight walk along +x,
//!    `step_length` between footprints, `step_width` across.
//! 2. [`reference`] gives the ZMP reference: the stance sole's centre in
//!    single support, moving between the feet in double support.
//! 3. [`preview`] plans the CoM from that reference `zmp_horizon` seconds
//!    ahead (gains from the Riccati equation with weight ratio `r_on_q`),
//!    keeping the horizontal CoM acceleration within `controller_friction`·g.
//! 4. [`swing`] lifts the swing foot to `step_height` and lands it flat.
//! 5. [`ik`] turns torso and foot poses into the 12 leg joint targets, from
//!    the leg geometry the simulator measured on the model ([`Body::legs`]),
//!    so the same code drives any biped whose joint map gives the leg roles.
//!
//! **Assumptions** (the usual ones of this pattern generator, kept simple
//! on purpose): the torso stays upright and at a constant height; the CoM
//! moves with it, keeping the offset from the torso it has in the initial
//! pose ([`Body::com`]), so the pendulum's height is that of the CoM while
//! walking. The plan is open loop: nothing measured after the first control
//! step changes it, which is what the exploration tunes against. Controller
//! `zmp_fb` is the same generator with balance feedback on the measured
//! torso ([`stabilizer`]: DCM feedback into the ZMP reference, ankle and hip
//! strategies), its gains 3 more open parameters.
//!
//! **Start.** The first step reads the joint angles: forward kinematics
//! places the feet where they stand (their x, y in the torso frame), which
//! is where the walk starts. The robot stands for [`STARTUP`] s while the
//! ZMP reference moves from below the CoM to the feet's midpoint, so the
//! plan first brings the CoM over the feet and then starts to sway as the
//! first step enters the preview horizon; the joint targets blend from the
//! measured pose to the walking posture over [`BLEND`] s.

pub(crate) mod footsteps;
mod ik;
mod matrix;
pub(crate) mod preview;
pub(crate) mod reference;
mod stabilizer;
pub(crate) mod swing;
pub(crate) mod table;

use crate::{Body, Controller, ControllerKind, Dynamics, Observation, ParamSpec, Role};
use footsteps::{Footsteps, Gait, LEFT, Phase, RIGHT};
use ik::{FLAT, LegAngles, LegChain, Mat3, rot_x, rot_y};
use matrix::{mul, transpose};
use preview::{CartTable, ComPlanner, PreviewGains};
use stabilizer::{Gains, Measured};
use table::{PARAMS, ZmpParams};

/// Standard gravity, m/s² (the trial's weight uses the same).
pub(crate) const GRAVITY: f64 = 9.81;

/// Standing time before the first step, s.
pub const STARTUP: f64 = 1.0;

/// Time over which the joint targets blend from the starting pose to the
/// walking posture, s.
pub const BLEND: f64 = 0.5;

/// Walking posture: the hip–ankle distance as a fraction of the leg's full
/// reach. Bent knees keep the IK away from the straight-knee singularity
/// and leave reach for the step length.
pub const CROUCH: f64 = 0.9;

/// The driven roles: both legs, left first, each in the order of
/// [`ik::LegAngles`]. Arms, head and torso are held by the trial.
const ROLES: [Role; 12] = Role::LEGS;

/// The `zmp` controller kinds: the open-loop pattern generator (`zmp`,
/// the thesis's 8 parameters) and the same with the balance feedback of
/// [`stabilizer`] (`zmp_fb`, 3 gains more).
pub struct ZmpKind {
    stabilized: bool,
}

impl ZmpKind {
    pub const OPEN_LOOP: ZmpKind = ZmpKind { stabilized: false };
    pub const STABILIZED: ZmpKind = ZmpKind { stabilized: true };
}

/// The generator's parameters, then the stabilizer's gains.
const PARAMS_FB: [ParamSpec; 11] = {
    let mut all = [PARAMS[0]; 11];
    let mut k = 0;
    while k < all.len() {
        all[k] = if k < PARAMS.len() { PARAMS[k] } else { stabilizer::PARAMS[k - PARAMS.len()] };
        k += 1;
    }
    all
};

impl ControllerKind for ZmpKind {
    fn name(&self) -> &'static str {
        if self.stabilized { "zmp_fb" } else { "zmp" }
    }

    fn roles(&self) -> &'static [Role] {
        &ROLES
    }

    fn params(&self) -> &'static [ParamSpec] {
        if self.stabilized { &PARAMS_FB } else { &PARAMS }
    }

    /// The plan is sampled at the control period (the preview's dt).
    ///
    /// # Panics
    /// If `body` has no leg geometry (a joint map without the leg roles).
    fn build(&self, values: &[f64], control_period: f64, body: &Body) -> Box<dyn Controller> {
        Box::new(Zmp::new(values, control_period, body))
    }
}

/// A running ZMP walking pattern generator (one per trial).
#[derive(Debug, Clone)]
pub struct Zmp {
    params: ZmpParams,
    /// The stabilizer's gains (`zmp_fb`); `None` for the open-loop `zmp`.
    gains: Option<Gains>,
    legs: [LegChain; 2],
    /// Preview sampling period, s.
    period: f64,
    /// Sole plane below the torso origin while walking, m.
    walk_height: f64,
    /// The CoM in the torso frame (initial pose).
    com: [f64; 3],
    /// Set at the first step, from the measured pose.
    walk: Option<Walk>,
}

#[derive(Debug, Clone)]
struct Walk {
    steps: Footsteps,
    /// The CoM plan, in the walking frame: the torso's starting position
    /// is the origin, the CoM starts at [`Zmp::com_offset`].
    planner: ComPlanner,
    /// Joint angles measured at the first step.
    start_pose: [f64; 12],
    /// Torso origin (world x, y) at the first step: the walking frame's
    /// origin.
    origin: [f64; 2],
    /// Seconds since the first step.
    time: f64,
    /// The stabilizer's lean of the torso and of the supporting soles
    /// (about x, about y), rad.
    lean: Lean,
    /// The stabilizer's offset of the ZMP reference (x, y), m.
    zmp_shift: Option<[f64; 2]>,
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Lean {
    torso: [f64; 2],
    soles: [f64; 2],
}

impl Zmp {
    /// A generator for one value per `controller("zmp")` parameter (table
    /// order), or per `controller("zmp_fb")` parameter (the same, then the
    /// stabilizer's gains), sampling its plan every `control_period`
    /// seconds, for the legs of `body`.
    ///
    /// # Panics
    /// If a value is missing or out of range, the period is not positive,
    /// or `body` has no leg geometry.
    pub fn new(values: &[f64], control_period: f64, body: &Body) -> Self {
        let (plan, gains) = values.split_at(values.len().min(PARAMS.len()));
        let params = ZmpParams::from_values(plan);
        let gains = (!gains.is_empty()).then(|| Gains::from_values(gains));
        assert!(
            control_period > 0.0 && control_period.is_finite(),
            "control period {control_period} s must be positive"
        );
        let Some(legs) = &body.legs else {
            panic!(
                "the zmp controller needs the leg geometry (hip, knee, ankle, sole); the joint map must give every leg role"
            );
        };
        let legs = [LegChain::new(&legs[LEFT], LEFT), LegChain::new(&legs[RIGHT], RIGHT)];
        // Sole plane where each hip is CROUCH·reach above its ankle; the
        // legs are mirror images, so take the mean.
        let walk_height = legs
            .iter()
            .map(|leg| CROUCH * leg.reach().1 + leg.ankle_height() - leg.hip()[2])
            .sum::<f64>()
            / 2.0;
        let zmp = Zmp {
            params,
            gains,
            legs,
            period: control_period,
            walk_height,
            com: body.com,
            walk: None,
        };
        assert!(
            zmp.com_height() > 0.0,
            "the CoM {:?} (torso frame) is not above the soles while walking",
            body.com
        );
        zmp
    }

    /// The pendulum's height: the CoM above the floor while walking.
    fn com_height(&self) -> f64 {
        self.walk_height + self.com[2]
    }

    /// The CoM's horizontal offset from the torso origin.
    fn com_offset(&self) -> [f64; 2] {
        [self.com[0], self.com[1]]
    }

    /// Sets up the walk from the measured starting pose, with the walking
    /// frame's origin at `origin` (world x, y of the torso).
    fn start(&self, angles: &[f64], origin: [f64; 2]) -> Walk {
        assert_eq!(
            angles.len(),
            ROLES.len(),
            "the zmp controller needs one measured angle per leg role"
        );
        let start_pose: [f64; 12] = std::array::from_fn(|k| angles[k]);
        let feet = [LEFT, RIGHT].map(|side| {
            let (sole, _) = self.legs[side].forward(&leg_angles(&start_pose, side));
            [sole[0], sole[1]]
        });
        let p = &self.params;
        let gait = Gait {
            step_length: p.step_length,
            step_width: p.step_width,
            step_duration: p.step_duration,
            single_support: p.step_phase_ratio,
            startup: STARTUP,
        };
        let steps = Footsteps::new(gait, feet);
        let model = CartTable::new(self.period, self.com_height());
        let samples = (p.zmp_horizon / self.period).round().max(1.0) as usize;
        let gains = PreviewGains::new(&model, p.r_on_q, samples);
        let start = self.com_offset();
        let reference = |t: f64| reference::zmp_reference(&steps, start, t);
        let planner =
            ComPlanner::new(model, gains, p.controller_friction * GRAVITY, start, &reference);
        Walk {
            steps,
            planner,
            start_pose,
            origin,
            time: 0.0,
            lean: Lean::default(),
            zmp_shift: None,
        }
    }

    /// The feet (sole centre x, y, height above the floor) at `time`.
    fn feet(&self, steps: &Footsteps, time: f64) -> [[f64; 3]; 2] {
        let on_floor = |j: usize| {
            let [x, y] = steps.footprint(j);
            [x, y, 0.0]
        };
        let mut feet = [[0.0; 3]; 2];
        match steps.phase(time) {
            Phase::Startup => {
                feet[Footsteps::side(0)] = on_floor(0);
                feet[Footsteps::side(1)] = on_floor(1);
            }
            Phase::Double { step, .. } => {
                feet[Footsteps::side(step)] = on_floor(step);
                feet[Footsteps::side(step + 1)] = on_floor(step + 1);
            }
            Phase::Single { step, progress } => {
                feet[Footsteps::side(step + 1)] = on_floor(step + 1);
                let (from, to) = (steps.footprint(step), steps.footprint(step + 2));
                feet[Footsteps::side(step)] =
                    swing::swing_position(from, to, self.params.step_height, progress);
            }
        }
        feet
    }

    /// Joint targets for the plan at the walk's current time: both soles
    /// flat at their planned places below the planned torso, blended in
    /// from the starting pose.
    fn write_targets(&self, targets: &mut [f64]) {
        let walk = self.walk.as_ref().expect("the walk has started");
        let torso = self.torso_at(walk.time).expect("the walk has started");
        let feet = self.feet(&walk.steps, walk.time);
        let blend = smoothstep(walk.time / BLEND);
        let supporting = supporting(&walk.steps, walk.time);
        for side in [LEFT, RIGHT] {
            let [x, y, lift] = feet[side];
            let mut sole = [x - torso[0], y - torso[1], lift - self.walk_height];
            let mut rotation = FLAT;
            if walk.lean != Lean::default() {
                // Soles and their places seen from the leaning torso.
                let to_torso = transpose(&tilt(walk.lean.torso));
                let foot = if supporting[side] { tilt(walk.lean.soles) } else { FLAT };
                sole = std::array::from_fn(|i| (0..3).map(|k| to_torso[i][k] * sole[k]).sum());
                rotation = mul(&to_torso, &foot);
            }
            let angles = self.legs[side].solve_nearest(sole, &rotation);
            for (k, angle) in angles.into_iter().enumerate() {
                let (index, from) = (6 * side + k, walk.start_pose[6 * side + k]);
                targets[index] = from + blend * (angle - from);
            }
        }
    }

    /// The planned torso origin (x, y) at `time`: the CoM plan less the
    /// CoM's offset from the torso.
    fn torso_at(&self, time: f64) -> Option<[f64; 2]> {
        let com = self.walk.as_ref()?.planner.position_at(time);
        let [dx, dy] = self.com_offset();
        Some([com[0] - dx, com[1] - dy])
    }
}

/// Which feet the plan has on the floor at `time` (left, right).
fn supporting(steps: &Footsteps, time: f64) -> [bool; 2] {
    match steps.phase(time) {
        Phase::Startup | Phase::Double { .. } => [true, true],
        Phase::Single { step, .. } => {
            let mut on_floor = [false; 2];
            on_floor[Footsteps::side(step + 1)] = true;
            on_floor
        }
    }
}

/// The rotation by `angles` (about x, about y).
fn tilt([about_x, about_y]: [f64; 2]) -> Mat3 {
    mul(&rot_y(about_y), &rot_x(about_x))
}

/// One leg's six role angles out of the 12 of [`ROLES`].
fn leg_angles(all: &[f64; 12], side: usize) -> LegAngles {
    std::array::from_fn(|k| all[6 * side + k])
}

/// 0 → 0, 1 → 1, with zero slope at both ends (for s clamped to [0, 1]).
fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

impl Zmp {
    /// Advances the walk by `dt` and writes the joint targets; with a
    /// measurement, the stabilizer corrects the plan first.
    fn advance(&mut self, dt: f64, measured: Option<Measured>) {
        assert!(
            dt >= 0.0 && dt.is_finite(),
            "control step dt = {dt} s must be finite and not negative"
        );
        let start = self.com_offset();
        let omega = (GRAVITY / self.com_height()).sqrt();
        let gains = self.gains.unwrap_or_default();
        let walk = self.walk.as_mut().expect("started by the caller");
        walk.time += dt;
        // The plan advances in whole samples; a step that is not a whole
        // number of periods reads the plan between samples.
        while walk.planner.time() + walk.planner.dt() / 2.0 <= walk.time {
            match walk.zmp_shift {
                None => {
                    walk.planner.advance(&|t: f64| reference::zmp_reference(&walk.steps, start, t))
                }
                Some([dx, dy]) => walk.planner.advance(&|t: f64| {
                    let [x, y] = reference::zmp_reference(&walk.steps, start, t);
                    [x + dx, y + dy]
                }),
            }
        }
        if let Some(measured) = measured {
            let [plan_x, plan_y] = walk.planner.motion_at(walk.time);
            let planned = stabilizer::dcm([plan_x[0], plan_y[0]], [plan_x[1], plan_y[1]], omega);
            let actual = stabilizer::dcm(measured.position, measured.velocity, omega);
            let error = [actual[0] - planned[0], actual[1] - planned[1]];
            walk.lean = Lean {
                torso: stabilizer::lean(error, gains.hip),
                soles: stabilizer::lean(error, gains.ankle),
            };
            walk.zmp_shift =
                (gains.dcm_feedback != 0.0).then(|| error.map(|e| gains.dcm_feedback * e));
        }
    }

    /// The CoM estimate of the plan's model (torso origin plus the CoM's
    /// initial offset) from the measured torso, in the walking frame.
    fn measure(&self, dynamics: &Dynamics) -> Measured {
        let origin = self.walk.as_ref().expect("started by the caller").origin;
        let torso = &dynamics.torso;
        let [dx, dy] = self.com_offset();
        Measured {
            position: [torso.position[0] - origin[0] + dx, torso.position[1] - origin[1] + dy],
            velocity: [torso.velocity[0], torso.velocity[1]],
        }
    }
}

impl Controller for Zmp {
    fn step(&mut self, observation: &Observation, dt: f64, targets: &mut [f64]) {
        assert_eq!(targets.len(), ROLES.len(), "the zmp controller writes one target per leg role");
        if self.walk.is_none() {
            self.walk = Some(self.start(observation.joint_angles, [0.0; 2]));
        }
        self.advance(dt, None);
        self.write_targets(targets);
    }

    /// `zmp_fb` measures the torso; the open-loop `zmp` does not.
    fn uses_dynamics(&self) -> bool {
        self.gains.is_some()
    }

    fn step_dynamic(
        &mut self,
        observation: &Observation,
        dynamics: &Dynamics,
        dt: f64,
        targets: &mut [f64],
    ) {
        assert_eq!(targets.len(), ROLES.len(), "the zmp controller writes one target per leg role");
        if self.walk.is_none() {
            let [x, y, _] = dynamics.torso.position;
            self.walk = Some(self.start(observation.joint_angles, [x, y]));
        }
        let measured = self.measure(dynamics);
        self.advance(dt, Some(measured));
        self.write_targets(targets);
    }

    /// The planned torso, which carries the CoM, relative to its start.
    fn intended_position(&self, time: f64) -> Option<[f64; 2]> {
        self.torso_at(time)
    }
}

#[cfg(test)]
mod tests;
