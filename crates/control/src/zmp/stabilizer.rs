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
//! - **DCM feedback into the ZMP reference** (`dcm_feedback` = k): the
//!   whole previewed ZMP reference is shifted by k·(ξ − ξ_plan), so the
//!   preview plan moves the CoM (and with it the ZMP it commands) towards
//!   the error: the DCM control law p = p_ref + k(ξ − ξ_ref) of
//!   Englsberger et al. 2015 and Kajita et al. 2010, realised through the
//!   pattern generator because the joints are position-controlled. (Blending
//!   the measured state into the preview's own state, as a model-predictive
//!   generator does, was tried and made icub fall unpushed: the torso's
//!   measured velocity swings by ±0.1 m/s within each step.)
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
        "dcm_feedback",
        9,
        "k_ξ",
        "1",
        0.0,
        3.0,
        "shift of the ZMP reference per unit of DCM error (the preview re-plans the CoM towards the shifted reference)",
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
    pub dcm_feedback: f64,
    pub ankle: f64,
    pub hip: f64,
}

impl Gains {
    /// Names the values of a vector in [`PARAMS`] order, checking each is
    /// admissible ([`ParamSpec::admits`]: finite, of its range's sign).
    ///
    /// # Panics
    /// If `values` does not hold one value per gain or one is not admissible.
    pub fn from_values(values: &[f64]) -> Gains {
        let Ok([dcm_feedback, ankle, hip]) = <[f64; 3]>::try_from(values) else {
            panic!("the zmp stabilizer takes {} gains, got {}", PARAMS.len(), values.len());
        };
        for (spec, &value) in PARAMS.iter().zip(values) {
            assert!(
                spec.admits(value),
                "zmp_fb parameter `{}` = {value:?} is not admissible",
                spec.id
            );
        }
        Gains { dcm_feedback, ankle, hip }
    }
}

/// The CoM as the plan models it, measured, in the walking frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Measured {
    /// CoM (x, y), m.
    pub position: [f64; 2],
    /// CoM velocity (x, y), m/s.
    pub velocity: [f64; 2],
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
        assert_eq!(gains, Gains { dcm_feedback: 0.5, ankle: 2.0, hip: 1.0 });
        let refused = std::panic::catch_unwind(|| Gains::from_values(&[-0.5, 0.0, 0.0]));
        assert!(refused.is_err(), "a negative DCM gain is refused");
        let refused = std::panic::catch_unwind(|| Gains::from_values(&[0.5, f64::NAN, 0.0]));
        assert!(refused.is_err(), "NaN is refused");
    }
}
