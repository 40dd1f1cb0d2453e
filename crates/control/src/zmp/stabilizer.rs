//! Balance feedback for the ZMP pattern generator (controller `zmp_fb`): the
//! plan of [`super`] corrected from the measured state every control step.
//!
//! The measured quantity is the divergent component of motion (DCM,
//! "capture point") of the linear inverted pendulum, `ξ = c + ċ/ω` with
//! `ω = √(g/z_c)`: the part of the CoM motion that falls away unless the
//! ZMP moves (Englsberger et al. 2015). `c` is estimated as the plan does
//! (torso origin plus the CoM's offset from it in the initial pose), so the
//! estimate and the plan differ only by what the joints did not do: a push,
//! a slip, a foot rolling on its edge. Three corrections, each with its gain
//! as an open parameter (0 turns it off; all three 0 is the open-loop
//! `zmp` controller, bit for bit):
//!
//! - **CoM feedback** (`com_feedback` = α ∈ [0, 1]): each preview sample
//!   starts from `(1 − α)·planned + α·measured` CoM position and velocity,
//!   so the preview control law — integral, state and preview gains —
//!   re-plans from where the robot is, as a model-predictive walking
//!   controller does (Wieber 2006, the family of the thesis's controller;
//!   Kajita et al. 2010 feed the state back into the ZMP reference the same
//!   way). A push that speeds the CoM up makes the plan brake it, which
//!   moves the ZMP towards the push.
//! - **Ankle strategy** (`ankle_gain`, rad per m of DCM error): the feet on
//!   the floor are tilted so that the stiff ankle servos press the sole's
//!   edge in the direction of the error, moving the centre of pressure
//!   there (the position-controlled form of foot damping control, Kajita et
//!   al. 2010; Caron et al. 2019).
//! - **Hip strategy** (`hip_gain`, rad per m): the torso leans into the
//!   error; the upper body's angular acceleration pushes the ZMP the same
//!   way while the lean builds up (the hip strategy of human balance).
//!
//! Not done: foot-force control of the ZMP distribution and step
//! adjustment (moving the next footprint), which the fixed footstep plan
//! of this generator does not allow.

use crate::ParamSpec;

/// The stabilizer's gains, appended to the generator's parameters by
/// controller `zmp_fb`.
pub(crate) const PARAMS: [ParamSpec; 3] = [
    ParamSpec::new(
        "com_feedback",
        9,
        "α_c",
        "1",
        0.0,
        1.0,
        "share of the measured CoM position and velocity in each preview sample's state (0 = open loop, 1 = re-plan from the measured state)",
    ),
    ParamSpec::new(
        "ankle_gain",
        10,
        "K_ankle",
        "rad/m",
        0.0,
        10.0,
        "tilt of the supporting soles per metre of DCM error, pressing the sole's edge towards the error (ankle strategy)",
    ),
    ParamSpec::new(
        "hip_gain",
        11,
        "K_hip",
        "rad/m",
        0.0,
        10.0,
        "lean of the torso into the DCM error per metre (hip strategy)",
    ),
];

/// The stabilizer's gains by name.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Gains {
    pub com_feedback: f64,
    pub ankle: f64,
    pub hip: f64,
}

impl Gains {
    /// Names the values of a vector in [`PARAMS`] order, checking each
    /// against its range.
    ///
    /// # Panics
    /// If `values` does not hold one value per gain or one is out of range.
    pub fn from_values(values: &[f64]) -> Gains {
        let Ok([com_feedback, ankle, hip]) = <[f64; 3]>::try_from(values) else {
            panic!("the zmp stabilizer takes {} gains, got {}", PARAMS.len(), values.len());
        };
        for (spec, &value) in PARAMS.iter().zip(values) {
            assert!(
                spec.contains(value),
                "zmp_fb parameter `{}` = {value:?} is outside {:?}..={:?}",
                spec.id,
                spec.min,
                spec.max
            );
        }
        Gains { com_feedback, ankle, hip }
    }
}

/// The measured CoM estimate in the walking frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Measured {
    /// CoM (x, y), m.
    pub position: [f64; 2],
    /// CoM velocity (x, y), m/s.
    pub velocity: [f64; 2],
}

/// Blends the measured CoM into a preview sample's state (per axis: c, ċ,
/// c̈), keeping the planned acceleration.
pub(crate) fn blend(state: &mut [[f64; 3]; 2], measured: &Measured, share: f64) {
    for (axis, x) in state.iter_mut().enumerate() {
        x[0] += share * (measured.position[axis] - x[0]);
        x[1] += share * (measured.velocity[axis] - x[1]);
    }
}

/// The DCM of a CoM at `position` moving at `velocity`, for the pendulum
/// frequency `omega` (1/s).
pub(crate) fn dcm(position: [f64; 2], velocity: [f64; 2], omega: f64) -> [f64; 2] {
    [position[0] + velocity[0] / omega, position[1] + velocity[1] / omega]
}

/// Rotation angles (about x, about y) that lean a body into the DCM error
/// `error` by `gain` rad/m: positive x error pitches it forward (about +y),
/// positive y error rolls it to the left (about −x).
pub(crate) fn lean(error: [f64; 2], gain: f64) -> [f64; 2] {
    [-gain * error[1], gain * error[0]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::zmp::ik::{rot_x, rot_y};

    #[test]
    fn a_full_share_replaces_position_and_velocity_and_keeps_the_acceleration() {
        let mut state = [[0.1, 0.2, 0.3], [-0.1, 0.0, 0.5]];
        let measured = Measured { position: [0.15, -0.12], velocity: [0.25, 0.05] };
        blend(&mut state, &measured, 1.0);
        assert_eq!(state, [[0.15, 0.25, 0.3], [-0.12, 0.05, 0.5]]);
        let mut state = [[0.1, 0.2, 0.3], [-0.1, 0.0, 0.5]];
        blend(&mut state, &measured, 0.0);
        assert_eq!(state, [[0.1, 0.2, 0.3], [-0.1, 0.0, 0.5]], "share 0 changes nothing");
    }

    #[test]
    fn leaning_into_the_error_lowers_the_side_it_points_to() {
        // A sole corner ahead (+x) and to the left (+y) of the ankle.
        for (error, corner, lowered) in
            [([0.02, 0.0], [0.1, 0.0, 0.0], true), ([0.0, 0.02], [0.0, 0.05, 0.0], true)]
        {
            let [about_x, about_y] = lean(error, 5.0);
            let r = crate::zmp::matrix::mul(&rot_y(about_y), &rot_x(about_x));
            let z: f64 = (0..3).map(|k| r[2][k] * corner[k]).sum();
            assert_eq!(z < 0.0, lowered, "error {error:?}: corner {corner:?} at z = {z}");
        }
        // For a torso (a point above the pivot), the same lean moves the
        // head towards the error.
        let [about_x, about_y] = lean([0.0, 0.02], 5.0);
        let r = crate::zmp::matrix::mul(&rot_y(about_y), &rot_x(about_x));
        assert!(r[1][2] > 0.0, "the head goes left for a leftward error");
    }

    #[test]
    fn gains_are_read_in_order_and_checked() {
        let gains = Gains::from_values(&[0.5, 2.0, 1.0]);
        assert_eq!(gains, Gains { com_feedback: 0.5, ankle: 2.0, hip: 1.0 });
        let refused = std::panic::catch_unwind(|| Gains::from_values(&[1.5, 0.0, 0.0]));
        assert!(refused.is_err(), "a share above 1 is refused");
    }
}
