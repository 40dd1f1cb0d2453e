//! The pattern generator: which primitive drives which joint of a leg, with
//! which sign, and how the joint states relax towards their offsets.
//!
//! Per joint, `ż = α(O − z) + Σ A·φ̇·dG/dφ` (see [`Shape`]). The primitives'
//! joint assignments, signs and phase shifts are tabulated in the `cpg`
//! module docs.

use super::shape::Shape;
use super::table::CpgParams;
use std::f64::consts::PI;

/// Joint slots within one leg, in `Role` declaration order.
pub const HIP_YAW: usize = 0;
pub const HIP_ROLL: usize = 1;
pub const HIP_PITCH: usize = 2;
pub const KNEE: usize = 3;
pub const ANKLE_PITCH: usize = 4;
pub const ANKLE_ROLL: usize = 5;
/// Number of joint slots per leg.
pub const LEG_JOINTS: usize = 6;

/// Hip yaw amplitude of pelvis rotation, degrees. The thesis has the primitive
/// but none of its 20 parameters is this amplitude, so it is fixed, and small
/// (2°) so that a value the optimizer cannot change cannot dominate the gait.
pub const PELVIS_ROTATION_DEG: f64 = 2.0;

/// A primitive's contribution as the thesis prints it (a bell then dips the
/// joint by A, a sinusoid adds `A·cos(φ + ψ)`).
const AS_PRINTED: f64 = 1.0;
/// The opposite direction: a bell then raises the joint by A.
const FLIPPED: f64 = -1.0;

/// One primitive: a shape and the joints it drives, each with a signed
/// amplitude in radians.
#[derive(Debug, Clone, PartialEq)]
struct Primitive {
    shape: Shape,
    drives: Vec<(usize, f64)>,
}

impl Primitive {
    /// `drives` lists (joint slot, sign, amplitude in degrees).
    fn new(shape: Shape, drives: &[(usize, f64, f64)]) -> Self {
        let drives = drives
            .iter()
            .map(|&(joint, sign, degrees)| (joint, sign * degrees.to_radians()))
            .collect();
        Primitive { shape, drives }
    }
}

/// The pattern of one leg (both legs share it, each on its own phase).
#[derive(Debug, Clone, PartialEq)]
pub struct Pattern {
    alpha: f64,
    offsets: [f64; LEG_JOINTS],
    primitives: Vec<Primitive>,
}

impl Pattern {
    pub fn new(p: &CpgParams) -> Self {
        let mut offsets = [0.0; LEG_JOINTS];
        offsets[HIP_YAW] = p.o_hip_yaw;
        offsets[HIP_ROLL] = p.o_hip_roll;
        offsets[HIP_PITCH] = p.o_hip_pitch;
        offsets[KNEE] = p.o_knee_pitch;
        offsets[ANKLE_PITCH] = p.o_ankle_pitch;
        offsets[ANKLE_ROLL] = p.o_ankle_roll;
        let primitives = vec![
            // Balancing: roll = A·cos φ, adducted at mid-stance (body over the
            // stance foot); ankle roll follows hip roll so the sole stays flat.
            Primitive::new(
                Shape::Sinusoid { shift: PI },
                &[
                    (HIP_ROLL, FLIPPED, p.a_balancing_hip),
                    (ANKLE_ROLL, FLIPPED, p.a_balancing_ankle),
                ],
            ),
            // Flexion, hip bell: the printed dip is hip flexion (thigh forward).
            // The ankle takes the same dip to keep `ankle = hip + knee`.
            Primitive::new(
                Shape::Bell { shift: 0.0, sigma: p.sigma_flexion_hip },
                &[
                    (HIP_PITCH, AS_PRINTED, p.a_flexion_hip),
                    (ANKLE_PITCH, AS_PRINTED, p.a_flexion_ankle_h),
                ],
            ),
            // Flexion, knee bell: flipped, since bending the knee is positive.
            Primitive::new(
                Shape::Bell { shift: 0.0, sigma: p.sigma_flexion_knee },
                &[(KNEE, FLIPPED, p.a_flexion_knee), (ANKLE_PITCH, FLIPPED, p.a_flexion_ankle_k)],
            ),
            // Compass: hip = −A·sin φ, furthest forward at heel strike.
            Primitive::new(
                Shape::Sinusoid { shift: PI / 2.0 },
                &[
                    (HIP_PITCH, AS_PRINTED, p.a_compass_hip),
                    (ANKLE_PITCH, AS_PRINTED, p.a_compass_ankle),
                ],
            ),
            // Knee yielding: knee most bent at φ = 3π/4, early stance.
            Primitive::new(
                Shape::Sinusoid { shift: -3.0 * PI / 4.0 },
                &[(KNEE, AS_PRINTED, p.a_yield_knee), (ANKLE_PITCH, AS_PRINTED, p.a_yield_ankle)],
            ),
            // Pelvis rotation: yaw = A·sin φ, toes out at heel strike.
            Primitive::new(
                Shape::Sinusoid { shift: PI / 2.0 },
                &[(HIP_YAW, FLIPPED, PELVIS_ROTATION_DEG)],
            ),
        ];
        Pattern { alpha: p.alpha, offsets: offsets.map(f64::to_radians), primitives }
    }

    /// The forcing's antiderivative per joint at `phase`, rad: `Σ A·G(φ)`.
    pub fn drive(&self, phase: f64) -> [f64; LEG_JOINTS] {
        let mut drive = [0.0; LEG_JOINTS];
        for primitive in &self.primitives {
            let shape = primitive.shape.antiderivative(phase);
            for &(joint, amplitude) in &primitive.drives {
                drive[joint] += amplitude * shape;
            }
        }
        drive
    }

    /// Advances one leg's joint states `z` over `h > 0` seconds during which
    /// the drive changed by `change`. The decay is exact; the forcing is exact
    /// when its rate is constant within the step (first-order exponential
    /// integrator), which the caller's short substeps make a good assumption.
    pub fn relax(&self, z: &mut [f64; LEG_JOINTS], change: [f64; LEG_JOINTS], h: f64) {
        let decay = (-self.alpha * h).exp();
        // (1 − e^(−αh))/(αh): how much of a steady forcing survives the decay.
        let gain = -(-self.alpha * h).exp_m1() / (self.alpha * h);
        for ((state, offset), change) in z.iter_mut().zip(self.offsets).zip(change) {
            *state = offset + (*state - offset) * decay + change * gain;
        }
    }
}
