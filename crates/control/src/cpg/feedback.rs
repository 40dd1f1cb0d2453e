//! Sensory feedback on top of the thesis's open-loop CPG (controller
//! `cpg_feedback`): four terms, each scaled by its gain, 0 = open loop. With
//! every gain 0 the controller is the thesis's `cpg` bit for bit.
//!
//! The torso's tilt is measured from its orientation at the start (the
//! robot stands on level ground then), in its current heading: pitch
//! forward positive, roll positive when the right side is down.
//!
//! - **Phase resetting** (`fb_phase_reset`, k in [0, 1]): when a foot
//!   touches down (its normal force rises through a quarter of the weight),
//!   both legs' phases move by k·wrap(π/2 − φ) of that leg, towards heel
//!   strike (φ = π/2), keeping their anti-phase. The joint states stay
//!   continuous; the pattern carries on from the new phase.
//! - **Torso pitch** (`fb_pitch`, rad/rad): the pitch error is the torso's
//!   pitch from upright minus the pitch the CPG's own leg targets would give
//!   it on level ground (ankle − hip − knee), both low-passed over three step
//!   cycles; both hips pitch by +k·e and both ankles by −k·e, so a torso
//!   tilted back (e < 0: by the ground, or by the servos giving way) is
//!   brought forward from the hips and the ankles.
//! - **Torso roll** (`fb_roll`, rad/rad): the roll, low-passed likewise,
//!   rolls both hips and ankles against it (left hip −k·r, left ankle +k·r,
//!   mirrored on the right; the sign that measured straighter walks: 0.25 on
//!   the default walk cut the mean lateral error from 0.14 to 0.03 m).
//! - **Slope lean** (`fb_slope`, rad/rad): the ground's slope under the
//!   stance foot (the foot carrying most of the weight, at least 60 %), from
//!   the torso's pitch and the leg's measured angles, on the assumption that
//!   the stance sole is flat on the ground; low-passed likewise. Both ankles
//!   pitch forward by k·slope: k = 1 stands the body upright on an incline.
//!
//! Every correction is limited to ±[`MAX_CORRECTION`] and added to the joint
//! targets (not to the offsets, so α does not delay it).

use std::f64::consts::PI;

use super::pattern::{ANKLE_PITCH, ANKLE_ROLL, HIP_PITCH, HIP_ROLL, KNEE, LEG_JOINTS};
use super::shape::wrap;
use crate::{Body, Observation};

/// Largest correction of a joint target, rad (30°).
pub const MAX_CORRECTION: f64 = PI / 6.0;
/// Touch-down: the foot's normal force rises through this fraction of the weight.
const TOUCH_DOWN: f64 = 0.25;
/// A stance foot for the slope estimate carries at least this fraction of it.
const STANCE: f64 = 0.6;
/// The estimates are low-passed over this many step cycles: one cycle let the
/// pitch term oscillate at 0.5 on the default walk (a fall after 3 s on level
/// ground); three keep it walking and still lean it within a few steps.
const FILTER_CYCLES: f64 = 3.0;
/// Heel strike in the pattern's phase convention.
const HEEL_STRIKE: f64 = PI / 2.0;
const GRAVITY: f64 = 9.81;

/// The feedback gains, in the units of the parameter table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    pub phase_reset: f64,
    pub pitch: f64,
    pub roll: f64,
    pub slope: f64,
}

impl Gains {
    pub fn is_open_loop(&self) -> bool {
        [self.phase_reset, self.pitch, self.roll, self.slope].iter().all(|&gain| gain == 0.0)
    }
}

/// The running feedback of one trial.
#[derive(Debug, Clone)]
pub struct Feedback {
    gains: Gains,
    /// One step cycle, s.
    period: f64,
    weight: f64,
    /// Set by the first step.
    start: Option<Start>,
    previous_force: [f64; 2],
    /// Low-passed torso pitch from upright, commanded pitch on level ground,
    /// roll and slope, rad.
    pitch: f64,
    commanded: f64,
    roll: f64,
    slope: f64,
}

/// What the first step measured.
#[derive(Debug, Clone, Copy)]
struct Start {
    /// The torso's up and forward axes, in its own frame.
    up: [f64; 3],
    forward: [f64; 3],
    /// The torso's pitch relative to the soles (mean of the legs), rad.
    pitch_on_soles: f64,
}

impl Feedback {
    pub fn new(gains: Gains, period: f64, body: &Body) -> Self {
        Feedback {
            gains,
            period,
            weight: body.mass * GRAVITY,
            start: None,
            previous_force: [0.0; 2],
            pitch: 0.0,
            commanded: 0.0,
            roll: 0.0,
            slope: 0.0,
        }
    }

    /// The phase shift of both legs at this step: non-zero when a foot
    /// touched down since the last one.
    pub fn phase_shift(&mut self, observation: &Observation, phases: [f64; 2]) -> f64 {
        let force = observation.foot_force;
        let previous = std::mem::replace(&mut self.previous_force, force);
        if self.start.is_none() || self.gains.phase_reset == 0.0 {
            return 0.0;
        }
        let threshold = TOUCH_DOWN * self.weight;
        let landed = (0..2).find(|&leg| previous[leg] < threshold && force[leg] >= threshold);
        landed.map_or(0.0, |leg| self.gains.phase_reset * wrap(HEEL_STRIKE - phases[leg]))
    }

    /// Updates the estimates with the observation after `dt` seconds and the
    /// CPG's targets `commanded` (per leg, rad), and returns the correction
    /// of each leg's joint targets, rad.
    pub fn corrections(
        &mut self,
        observation: &Observation,
        dt: f64,
        commanded: &[[f64; LEG_JOINTS]; 2],
    ) -> [[f64; LEG_JOINTS]; 2] {
        let angles = observation.joint_angles;
        let measured = |leg: usize| leg_pitch(&angles[leg * LEG_JOINTS..(leg + 1) * LEG_JOINTS]);
        if self.start.is_none() {
            let (up, forward) = body_axes(observation.torso_quat);
            let pitch_on_soles = (measured(0) + measured(1)) / 2.0;
            (self.pitch, self.commanded) = (pitch_on_soles, pitch_on_soles);
            self.start = Some(Start { up, forward, pitch_on_soles });
        }
        let start = self.start.expect("set above");
        let (pitch, roll) = tilt(observation.torso_quat, &start);
        // From upright: on level ground at the start the soles were flat.
        let upright_pitch = pitch + start.pitch_on_soles;
        let smooth = -(-dt / (FILTER_CYCLES * self.period)).exp_m1();
        let target = (leg_pitch(&commanded[0]) + leg_pitch(&commanded[1])) / 2.0;
        self.pitch += smooth * (upright_pitch - self.pitch);
        self.commanded += smooth * (target - self.commanded);
        self.roll += smooth * (roll - self.roll);
        let force = observation.foot_force;
        let stance = if force[0] >= force[1] { 0 } else { 1 };
        if force[stance] >= STANCE * self.weight {
            // Uphill slope = minus the stance sole's pitch (toes up is negative).
            let slope = measured(stance) - upright_pitch;
            self.slope += smooth * (slope - self.slope);
        }
        let Gains { pitch: k_pitch, roll: k_roll, slope: k_slope, .. } = self.gains;
        let limit = |x: f64| x.clamp(-MAX_CORRECTION, MAX_CORRECTION);
        let error = self.pitch - self.commanded;
        [1.0, -1.0].map(|mirror| {
            let mut correction = [0.0; LEG_JOINTS];
            correction[HIP_PITCH] = limit(k_pitch * error);
            correction[ANKLE_PITCH] = limit(-k_pitch * error + k_slope * self.slope);
            correction[HIP_ROLL] = limit(-mirror * k_roll * self.roll);
            correction[ANKLE_ROLL] = limit(mirror * k_roll * self.roll);
            correction
        })
    }
}

/// The torso's pitch relative to the sole of a leg of role angles `leg`
/// (the sole is flat when `ankle = hip + knee`), rad, forward positive.
fn leg_pitch(leg: &[f64]) -> f64 {
    leg[ANKLE_PITCH] - leg[HIP_PITCH] - leg[KNEE]
}

/// Rotates `v` by the unit quaternion `q` (w, x, y, z).
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let [w, x, y, z] = q;
    let u = [x, y, z];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    std::array::from_fn(|i| v[i] + w * t[i] + ut[i])
}

/// The world's up and forward (+x) directions in the torso's frame.
fn body_axes(q: [f64; 4]) -> ([f64; 3], [f64; 3]) {
    let inverse = [q[0], -q[1], -q[2], -q[3]];
    (rotate(inverse, [0.0, 0.0, 1.0]), rotate(inverse, [1.0, 0.0, 0.0]))
}

/// The torso's pitch and roll from its start orientation, in its heading.
fn tilt(q: [f64; 4], start: &Start) -> (f64, f64) {
    let up = rotate(q, start.up);
    let forward = rotate(q, start.forward);
    let norm = forward[0].hypot(forward[1]);
    let heading = if norm > 1e-9 { [forward[0] / norm, forward[1] / norm] } else { [1.0, 0.0] };
    let ahead = up[0] * heading[0] + up[1] * heading[1];
    let left = -up[0] * heading[1] + up[1] * heading[0];
    (ahead.atan2(up[2]), (-left).atan2(up[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rotation of `angle` about the unit `axis`.
    fn quat(axis: [f64; 3], angle: f64) -> [f64; 4] {
        let (s, c) = (angle / 2.0).sin_cos();
        [c, axis[0] * s, axis[1] * s, axis[2] * s]
    }

    fn product(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        let [aw, ax, ay, az] = a;
        let [bw, bx, by, bz] = b;
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    }

    #[test]
    fn tilt_is_pitch_forward_and_roll_right_in_the_torsos_heading() {
        let start = Start { up: [0.0, 0.0, 1.0], forward: [1.0, 0.0, 0.0], pitch_on_soles: 0.0 };
        // About +y: the top goes forward.
        let (pitch, roll) = tilt(quat([0.0, 1.0, 0.0], 0.2), &start);
        assert!((pitch - 0.2).abs() < 1e-12 && roll.abs() < 1e-12, "{pitch} {roll}");
        // About +x: the left side goes up, the right down.
        let (pitch, roll) = tilt(quat([1.0, 0.0, 0.0], 0.1), &start);
        assert!(pitch.abs() < 1e-12 && (roll - 0.1).abs() < 1e-12, "{pitch} {roll}");
        // Turned 90° left, then pitched forward in its own heading: still pitch.
        let turned = product(quat([0.0, 0.0, 1.0], PI / 2.0), quat([0.0, 1.0, 0.0], 0.3));
        let (pitch, roll) = tilt(turned, &start);
        assert!((pitch - 0.3).abs() < 1e-12 && roll.abs() < 1e-12, "{pitch} {roll}");
        // A torso whose body frame was not upright at the start: tilt is
        // measured from the start.
        let skew = quat([0.0, 0.0, 1.0], 0.7);
        let (up, forward) = body_axes(skew);
        let start = Start { up, forward, pitch_on_soles: 0.0 };
        assert!(tilt(skew, &start).0.abs() < 1e-12);
        let (pitch, _) = tilt(product(quat([0.0, 1.0, 0.0], -0.25), skew), &start);
        assert!((pitch + 0.25).abs() < 1e-12, "{pitch}");
    }
}
