//! Analytic inverse kinematics of a 6-DoF leg: hip yaw → roll → pitch,
//! knee, ankle pitch → roll (Kajita et al., "Introduction to Humanoid
//! Robotics", §2.5, generalised to legs whose thigh and shin are not in
//! line at the zero pose).
//!
//! **Geometry** comes from the model ([`Leg`], measured by the simulator at
//! the role-zero pose, torso frame): hip, knee and ankle pitch-axis points,
//! points of the hip yaw and roll axes, and the sole centre. Assumed: the
//! hip yaw axis is vertical and the roll axis along x at the zero pose; the
//! ankle roll axis crosses the ankle point; thigh and shin lie in the leg's
//! sagittal plane (their lateral components are ignored by [`solve`] but
//! kept by [`forward`]). Where the yaw and roll axes pass through the hip
//! and ankle pitch points (darwin, icub) the solution is closed-form; where
//! they do not (OP3's roll axes pass 1.9 cm inside both pitch points,
//! Unitree H1's hip roll axis 0.115 m inside, so rolling the leg lifts or
//! lowers the pitch joint), the closed form is iterated on the pitch points
//! that the rolls and yaw of the previous iterate put them at.
//!
//! **Angles** are in the role convention (see [`crate::Role`]). Internally
//! the chain is written in rotations about the torso-frame axes of the zero
//! pose: yaw about +z, roll about +x, pitch/knee about +y, so that
//! `R_foot = Rz(yaw) Rx(roll) Ry(pitch + knee + ankle_pitch) Rx(ankle_roll)`.
//! The roles relate to them through the mirror m = +1 (left), −1 (right):
//! role hip yaw = m·yaw, hip roll = m·roll, hip pitch = pitch, knee = knee,
//! ankle pitch = −ankle_pitch (flat sole when role ankle pitch = hip pitch +
//! knee), ankle roll = −m·ankle_roll (flat when it equals the hip roll).
//!
//! Of the two mirror solutions, [`solve`] returns the one with the knee
//! bent forwards (positive role knee for a leg straight at the zero pose)
//! and the hip above the ankle in the foot frame (a foot tilted less than
//! 90° from the hip–ankle line).
//!
//! [`solve`]: LegChain::solve
//! [`forward`]: LegChain::forward

use super::footsteps::LEFT;
use super::matrix::{Mat, mul, transpose};
use crate::Leg;

pub(crate) type Vec3 = [f64; 3];
pub(crate) type Mat3 = Mat<3, 3>;

/// Role angles of one leg: hip yaw, hip roll, hip pitch, knee, ankle pitch,
/// ankle roll (radians).
pub(crate) type LegAngles = [f64; 6];

/// The identity rotation (a foot flat and pointing forward).
pub(crate) const FLAT: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A foot pose the leg cannot reach.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "the ankle would be {distance:.4} m from the hip, but the leg reaches only {min:.4}..={max:.4} m"
)]
pub(crate) struct Unreachable {
    pub distance: f64,
    pub min: f64,
    pub max: f64,
}

/// Points of the hip yaw and roll axes (zero pose, torso frame), and the
/// ankle roll axis's offset from the ankle pitch point.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pivots {
    yaw: Vec3,
    roll: Vec3,
    ankle_roll: Vec3,
}

/// One leg's kinematic chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LegChain {
    hip: Vec3,
    /// Points of the hip yaw, hip roll and ankle roll axes, when one of
    /// them misses its pitch point.
    pivots: Option<Pivots>,
    /// Hip → knee at the zero pose.
    thigh: Vec3,
    /// Knee → ankle at the zero pose.
    shin: Vec3,
    /// Ankle → sole centre at the zero pose (in the foot frame, which is the
    /// torso frame at the zero pose).
    foot: Vec3,
    /// +1 for the left leg, −1 for the right (roll and yaw are mirrored).
    mirror: f64,
}

impl LegChain {
    /// The chain of the leg on `side` (0 = left).
    pub fn new(leg: &Leg, side: usize) -> Self {
        let mirror = if side == LEFT { 1.0 } else { -1.0 };
        let misses = |p: Vec3, axis: usize| {
            let d = minus(leg.hip, p);
            (0..3).filter(|&k| k != axis).any(|k| d[k].abs() > 1e-6)
        };
        let pivots = (misses(leg.hip_yaw, 2) || misses(leg.hip_roll, 0) || {
            let d = minus(leg.ankle, leg.ankle_roll);
            d[1].abs() > 1e-6 || d[2].abs() > 1e-6
        })
        .then_some(Pivots {
            yaw: leg.hip_yaw,
            roll: leg.hip_roll,
            ankle_roll: minus(leg.ankle_roll, leg.ankle),
        });
        let chain = LegChain {
            hip: leg.hip,
            pivots,
            thigh: minus(leg.knee, leg.hip),
            shin: minus(leg.ankle, leg.knee),
            foot: minus(leg.sole, leg.ankle),
            mirror,
        };
        let (min, max) = chain.reach();
        assert!(
            min < max && max > 0.0,
            "degenerate leg geometry {leg:?}: thigh or shin has no length"
        );
        chain
    }

    /// Sagittal lengths of thigh and shin.
    fn lengths(&self) -> (f64, f64) {
        (self.thigh[0].hypot(self.thigh[2]), self.shin[0].hypot(self.shin[2]))
    }

    /// Nearest and farthest hip–ankle distances, m.
    pub fn reach(&self) -> (f64, f64) {
        let (a, b) = self.lengths();
        ((a - b).abs(), a + b)
    }

    /// Height of the ankle point above the sole at the zero pose, m.
    pub fn ankle_height(&self) -> f64 {
        -self.foot[2]
    }

    /// The hip point (torso frame).
    pub fn hip(&self) -> Vec3 {
        self.hip
    }

    /// Role angles that put the sole centre at `sole` with orientation
    /// `rotation` (both in the torso frame).
    #[cfg(test)]
    pub fn solve(&self, sole: Vec3, rotation: &Mat3) -> Result<LegAngles, Unreachable> {
        self.solve_from(self.points(sole, rotation), sole, rotation)
    }

    /// The hip pitch point and the ankle-to-sole vector (foot frame) for
    /// the sole pose: fixed where the roll and yaw axes meet the pitch
    /// points, else the fixed point of points → angles → points (iterates
    /// out of reach are pulled onto the reachable shell).
    fn points(&self, sole: Vec3, rotation: &Mat3) -> (Vec3, Vec3) {
        let mut points = (self.hip, self.foot);
        if self.pivots.is_none() {
            return points;
        }
        for _ in 0..30 {
            let angles = self.solve_clamped(points, sole, rotation);
            let moved = (self.hip_at(&angles), self.foot_at(&angles));
            let change = norm(minus(moved.0, points.0)) + norm(minus(moved.1, points.1));
            points = moved;
            if change < 1e-12 {
                break;
            }
        }
        points
    }

    /// The angles for the sole pose with the hip pitch point and the
    /// ankle-to-sole vector at `points`, the ankle pulled onto the reachable
    /// shell if it is out of reach.
    fn solve_clamped(&self, points: (Vec3, Vec3), sole: Vec3, rotation: &Mat3) -> LegAngles {
        let q = self.ankle_from_hip(points, sole, rotation);
        let (min, max) = self.reach();
        let distance = norm(q);
        let scale = if distance > 0.0 { distance.clamp(min, max) / distance } else { 1.0 };
        self.solve_with(q.map(|x| x * scale), rotation)
    }

    /// The ankle pitch point → sole centre vector in the foot frame at the
    /// ankle roll of `roles`.
    fn foot_at(&self, roles: &LegAngles) -> Vec3 {
        let Some(pivots) = self.pivots else { return self.foot };
        let offset = pivots.ankle_roll;
        let turned = apply(&rot_x(self.mirror * roles[5]), offset);
        std::array::from_fn(|k| self.foot[k] - offset[k] + turned[k])
    }

    /// Where the hip pitch point is at the hip yaw and roll of `roles`.
    fn hip_at(&self, roles: &LegAngles) -> Vec3 {
        let Some(Pivots { yaw: yaw_point, roll: roll_point, .. }) = self.pivots else {
            return self.hip;
        };
        let m = self.mirror;
        let below_roll = apply(&rot_x(m * roles[1]), minus(self.hip, roll_point));
        let below_yaw = apply(
            &rot_z(m * roles[0]),
            std::array::from_fn(|k| roll_point[k] - yaw_point[k] + below_roll[k]),
        );
        std::array::from_fn(|k| yaw_point[k] + below_yaw[k])
    }

    /// [`Self::solve`] with the hip pitch point and the ankle-to-sole
    /// vector at `points`.
    fn solve_from(
        &self,
        points: (Vec3, Vec3),
        sole: Vec3,
        rotation: &Mat3,
    ) -> Result<LegAngles, Unreachable> {
        let q = self.ankle_from_hip(points, sole, rotation);
        let distance = norm(q);
        let (min, max) = self.reach();
        // Rounding at the boundary (a straight knee) is not a failure.
        let slack = 1e-12 * max;
        if distance > max + slack || distance < min - slack {
            return Err(Unreachable { distance, min, max });
        }
        Ok(self.solve_with(q, rotation))
    }

    /// [`Self::solve`], or where the pose is out of reach, the pose with the
    /// ankle pulled onto the reachable shell along the hip–ankle line (a
    /// straight or fully folded knee), foot orientation kept.
    pub fn solve_nearest(&self, sole: Vec3, rotation: &Mat3) -> LegAngles {
        let points = self.points(sole, rotation);
        self.solve_from(points, sole, rotation)
            .unwrap_or_else(|_| self.solve_clamped(points, sole, rotation))
    }

    /// Ankle minus hip (the hip pitch point and the ankle-to-sole vector at
    /// `(hip, foot)`), in the foot frame.
    fn ankle_from_hip(&self, (hip, foot): (Vec3, Vec3), sole: Vec3, rotation: &Mat3) -> Vec3 {
        let offset = apply(rotation, foot);
        let ankle = std::array::from_fn(|k| sole[k] - offset[k]);
        apply(&transpose(rotation), minus(ankle, hip))
    }

    /// The angles for ankle-minus-hip `q` (foot frame), whose length is
    /// within reach.
    fn solve_with(&self, q: Vec3, rotation: &Mat3) -> LegAngles {
        let (a, b) = self.lengths();
        let (theta_a, theta_b) = (down_angle(self.thigh), down_angle(self.shin));
        let distance = norm(q);
        // |q|² = a² + b² + 2ab·cos δ, δ = shin's bend relative to the thigh.
        let bend = ((distance * distance - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0).acos();
        let knee = bend + theta_a - theta_b;
        // Hip → ankle in the shin frame: w = Ry(−knee)·thigh + shin.
        let thigh = rotate_y(self.thigh, -knee);
        let w = [thigh[0] + self.shin[0], 0.0, thigh[2] + self.shin[2]];
        // q = Rx(−ankle_roll) Ry(−ankle_pitch) w, with Ry(−ankle_pitch) w
        // pointing down in the foot's sagittal plane.
        let ankle_roll = (-q[1]).atan2(-q[2]);
        let u = [q[0], 0.0, -q[1].hypot(q[2])];
        let ankle_pitch = down_angle(w) - down_angle(u);
        // Rz(yaw) Rx(roll) Ry(pitch) = R_foot Rx(−ankle_roll) Ry(−knee − ankle_pitch).
        let hip = mul(&mul(rotation, &rot_x(-ankle_roll)), &rot_y(-knee - ankle_pitch));
        let roll = hip[2][1].clamp(-1.0, 1.0).asin();
        let yaw = (-hip[0][1]).atan2(hip[1][1]);
        let pitch = (-hip[2][0]).atan2(hip[2][2]);
        let m = self.mirror;
        [m * yaw, m * roll, pitch, knee, -ankle_pitch, -m * ankle_roll]
    }

    /// Sole centre and foot orientation (torso frame) at role angles `roles`.
    pub fn forward(&self, roles: &LegAngles) -> (Vec3, Mat3) {
        let m = self.mirror;
        let [yaw, roll, pitch, knee, ankle_pitch, ankle_roll] =
            [m * roles[0], m * roles[1], roles[2], roles[3], -roles[4], -m * roles[5]];
        let hip = mul(&rot_z(yaw), &rot_x(roll));
        let thigh_frame = mul(&hip, &rot_y(pitch));
        let shin_frame = mul(&thigh_frame, &rot_y(knee));
        let foot_frame = mul(&mul(&shin_frame, &rot_y(ankle_pitch)), &rot_x(ankle_roll));
        let (t, s, f) = (
            apply(&thigh_frame, self.thigh),
            apply(&shin_frame, self.shin),
            apply(&foot_frame, self.foot_at(roles)),
        );
        let hip = self.hip_at(roles);
        (std::array::from_fn(|k| hip[k] + t[k] + s[k] + f[k]), foot_frame)
    }
}

/// The angle θ of a downward vector v in the x–z plane, v ∝ (−sin θ, ·,
/// −cos θ): a rotation by φ about +y adds φ to it.
fn down_angle(v: Vec3) -> f64 {
    (-v[0]).atan2(-v[2])
}

fn rotate_y(v: Vec3, angle: f64) -> Vec3 {
    apply(&rot_y(angle), v)
}

pub(crate) fn rot_x(angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

pub(crate) fn rot_y(angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

pub(crate) fn rot_z(angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn apply(m: &Mat3, v: Vec3) -> Vec3 {
    std::array::from_fn(|i| (0..3).map(|k| m[i][k] * v[k]).sum())
}

fn minus(a: Vec3, b: Vec3) -> Vec3 {
    std::array::from_fn(|k| a[k] - b[k])
}

fn norm(v: Vec3) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::zmp::footsteps::RIGHT;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// An iCub-like left leg (thigh 0.2236 m, shin 0.213 m, ankle 0.041 m
    /// above the sole), plus one whose knee sits 2 cm ahead of the hip–ankle
    /// line at the zero pose, and its mirror image.
    fn legs() -> Vec<(LegChain, &'static str)> {
        let straight = Leg {
            hip: [0.0, 0.068, -0.08],
            hip_yaw: [0.0, 0.068, 0.0],
            hip_roll: [0.1, 0.068, -0.08],
            knee: [0.0, 0.068, -0.3036],
            ankle: [0.0, 0.068, -0.5166],
            ankle_roll: [0.05, 0.068, -0.5166],
            sole: [0.03, 0.068, -0.5576],
        };
        let offset = Leg { knee: [0.02, 0.068, -0.3036], ..straight };
        let mirrored = Leg {
            hip: [0.0, -0.068, -0.08],
            hip_yaw: [0.0, -0.068, -0.08],
            hip_roll: [0.0, -0.068, -0.08],
            knee: [0.02, -0.068, -0.3036],
            ankle: [0.0, -0.068, -0.5166],
            ankle_roll: [0.0, -0.068, -0.5166],
            sole: [0.03, -0.068, -0.5576],
        };
        // Hip axes like Unitree H1's: yaw and roll 0.115 m inside the pitch
        // point, the roll axis 4 cm behind it.
        let h1 = Leg {
            hip: [0.04, 0.2, -0.17],
            hip_yaw: [0.0, 0.085, 0.0],
            hip_roll: [0.0, 0.085, -0.17],
            knee: [0.04, 0.2, -0.57],
            ankle: [0.04, 0.2, -0.97],
            ankle_roll: [0.04, 0.2, -0.97],
            sole: [0.12, 0.2, -1.04],
        };
        // Roll axes like OP3's: 1.9 cm inside both pitch points.
        let op3 = Leg {
            hip: [0.0, 0.054, -0.0285],
            hip_yaw: [0.0, 0.035, 0.0],
            hip_roll: [-0.024, 0.035, -0.0285],
            knee: [0.0, 0.054, -0.1387],
            ankle: [0.0, 0.054, -0.2487],
            ankle_roll: [-0.024, 0.035, -0.2487],
            sole: [0.02, 0.054, -0.2817],
        };
        let chains = [
            (LegChain::new(&straight, LEFT), "straight"),
            (LegChain::new(&offset, LEFT), "offset knee"),
            (LegChain::new(&mirrored, RIGHT), "right"),
            (LegChain::new(&h1, LEFT), "hip axes offset"),
            (LegChain::new(&op3, LEFT), "roll axes offset"),
        ];
        assert!(chains[..3].iter().all(|(chain, _)| chain.pivots.is_none()));
        assert!(chains[3..].iter().all(|(chain, _)| chain.pivots.is_some()));
        chains.to_vec()
    }

    fn distance(a: Vec3, b: Vec3) -> f64 {
        norm(minus(a, b))
    }

    fn rotation_error(a: &Mat3, b: &Mat3) -> f64 {
        (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| (a[i][j] - b[i][j]).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn reaches_random_reachable_poses_to_a_micrometre() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (chain, name) in legs() {
            let mut tried = 0;
            while tried < 2000 {
                // Random joint angles give a pose that is reachable by
                // construction.
                let roles: LegAngles = [
                    rng.gen_range(-0.5..0.5),
                    rng.gen_range(-0.4..0.4),
                    rng.gen_range(-1.2..0.5),
                    rng.gen_range(0.05..2.0),
                    rng.gen_range(-1.5..2.5),
                    rng.gen_range(-0.4..0.4),
                ];
                let (sole, rotation) = chain.forward(&roles);
                // Keep the branch the IK picks: the hip above the ankle in
                // the foot frame (with some margin from the horizontal).
                let points = (chain.hip_at(&roles), chain.foot_at(&roles));
                let q = chain.ankle_from_hip(points, sole, &rotation);
                if q[2] > -0.2 * norm(q) {
                    continue;
                }
                tried += 1;
                let solved = chain.solve(sole, &rotation).unwrap_or_else(|e| panic!("{name}: {e}"));
                let (reached, orientation) = chain.forward(&solved);
                assert!(
                    distance(reached, sole) < 1e-6,
                    "{name}: {roles:?} → {solved:?}: off by {}",
                    distance(reached, sole)
                );
                assert!(
                    rotation_error(&orientation, &rotation) < 1e-6,
                    "{name}: orientation off for {roles:?}"
                );
                // With the knee bent forward of the singularity the solution
                // is the one we started from.
                for k in 0..6 {
                    assert!((solved[k] - roles[k]).abs() < 1e-6, "{name}: {roles:?} → {solved:?}");
                }
            }
        }
    }

    #[test]
    fn zero_pose_and_flat_crouch_follow_the_role_convention() {
        let (chain, _) = legs()[0];
        let (sole, rotation) = chain.forward(&[0.0; 6]);
        assert!(distance(sole, [0.03, 0.068, -0.5576]) < 1e-12);
        assert!(rotation_error(&rotation, &FLAT) < 1e-12);
        // Sole flat below the hip, 5 cm higher: a symmetric crouch with
        // ankle pitch = hip pitch + knee and no roll.
        let angles = chain.solve([0.03, 0.068, -0.5076], &FLAT).unwrap();
        assert!(angles[2] < 0.0 && angles[3] > 0.0, "thigh forward, knee bent: {angles:?}");
        assert!((angles[4] - (angles[2] + angles[3])).abs() < 1e-9, "flat sole: {angles:?}");
        assert!(angles[0].abs() < 1e-9 && angles[1].abs() < 1e-9 && angles[5].abs() < 1e-9);
        // Foot further out to the side: hip roll positive (abduction) on
        // either leg, ankle roll equal to it (flat sole).
        for (chain, name) in legs() {
            let (mut sole, _) = chain.forward(&[0.0, 0.0, -0.3, 0.6, 0.3, 0.0]);
            sole[1] += chain.mirror * 0.03;
            let angles = chain.solve(sole, &FLAT).unwrap();
            assert!(angles[1] > 0.0 && (angles[5] - angles[1]).abs() < 1e-9, "{name}: {angles:?}");
        }
    }

    #[test]
    fn reports_poses_out_of_reach_and_clamps_them_on_request() {
        let (chain, _) = legs()[0];
        let (_, max) = chain.reach();
        let too_far = [0.03, 0.068, -0.08 - max - 0.041 - 0.01];
        let error = chain.solve(too_far, &FLAT).unwrap_err();
        assert!((error.distance - (max + 0.01)).abs() < 1e-9 && error.max == max, "{error:?}");
        assert!(error.to_string().contains("but the leg reaches only"), "{error}");
        let too_close = [0.03, 0.068, -0.08 - 0.041 + 0.002];
        assert!(chain.solve(too_close, &FLAT).is_err());
        // Nearest: a straight leg pointing at the target.
        let angles = chain.solve_nearest(too_far, &FLAT);
        assert!(angles[3].abs() < 1e-6, "straight knee: {angles:?}");
        let (sole, _) = chain.forward(&angles);
        assert!((sole[2] - (-0.08 - max - 0.041)).abs() < 1e-9);
    }
}
