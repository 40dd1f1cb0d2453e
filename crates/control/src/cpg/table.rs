//! The CPG's open parameters: the thesis's 20 (Table 5.11), in thesis order,
//! then the gains of the optional feedback (controller `cpg_feedback`, see
//! [`super::feedback`]), numbered on from 21.

use crate::ParamSpec;

/// How many of [`PARAMS`] are the thesis's (controller `cpg` has only these).
pub const THESIS: usize = 20;

/// The open parameters. Angles are in degrees (as in the thesis); the
/// controller converts them to radians. Feedback gains are ratios (0 = the
/// thesis's open loop).
pub const PARAMS: [ParamSpec; 24] = [
    ParamSpec::new(
        "alpha",
        1,
        "α",
        "1/s",
        0.01,
        10.0,
        "rate at which every joint relaxes to its offset O",
    ),
    ParamSpec::new("period", 2, "T", "s", 0.1, 1.5, "step cycle period; ω = 2π/T"),
    ParamSpec::new(
        "a_balancing_hip",
        3,
        "A_balancing,hip",
        "deg",
        0.0,
        25.0,
        "lateral sway: hip roll amplitude",
    ),
    ParamSpec::new(
        "a_balancing_ankle",
        4,
        "A_balancing,ankle",
        "deg",
        0.0,
        22.0,
        "lateral sway: ankle roll amplitude",
    ),
    ParamSpec::new(
        "a_flexion_hip",
        5,
        "A_flexion,hip",
        "deg",
        0.0,
        80.0,
        "swing: hip pitch bell (thigh forward)",
    ),
    ParamSpec::new(
        "a_flexion_knee",
        6,
        "A_flexion,knee",
        "deg",
        0.0,
        44.0,
        "swing: knee bell (bend, lifts the foot)",
    ),
    ParamSpec::new(
        "a_flexion_ankle_h",
        7,
        "A_flexion,ankle,h",
        "deg",
        0.0,
        44.0,
        "swing: ankle pitch following the hip bell (equal to A_flexion,hip keeps the sole flat)",
    ),
    ParamSpec::new(
        "a_flexion_ankle_k",
        8,
        "A_flexion,ankle,k",
        "deg",
        0.0,
        44.0,
        "swing: ankle pitch following the knee bell (equal to A_flexion,knee keeps the sole flat)",
    ),
    ParamSpec::new(
        "a_compass_hip",
        9,
        "A_compass,hip",
        "deg",
        0.0,
        15.0,
        "compass gait: hip pitch sinusoid",
    ),
    ParamSpec::new(
        "a_compass_ankle",
        10,
        "A_compass,ankle",
        "deg",
        0.0,
        12.0,
        "compass gait: ankle pitch sinusoid (equal to A_compass,hip keeps the sole flat)",
    ),
    ParamSpec::new(
        "a_yield_knee",
        11,
        "A_yield,knee",
        "deg",
        0.0,
        17.0,
        "knee yielding in early stance: knee sinusoid",
    ),
    ParamSpec::new(
        "a_yield_ankle",
        12,
        "A_yield,ankle",
        "deg",
        0.0,
        5.0,
        "knee yielding: ankle pitch sinusoid (equal to A_yield,knee keeps the sole flat)",
    ),
    ParamSpec::new(
        "o_hip_yaw",
        13,
        "O_hip,yaw",
        "deg",
        -180.0,
        180.0,
        "hip yaw offset (positive = toes out)",
    ),
    ParamSpec::new(
        "o_hip_pitch",
        14,
        "O_hip,pitch",
        "deg",
        -40.0,
        5.0,
        "hip pitch offset (negative = thigh forward)",
    ),
    ParamSpec::new(
        "o_knee_pitch",
        15,
        "O_knee,pitch",
        "deg",
        30.0,
        55.0,
        "knee offset (positive = bent)",
    ),
    ParamSpec::new(
        "o_ankle_pitch",
        16,
        "O_ankle,pitch",
        "deg",
        13.0,
        27.0,
        "ankle pitch offset (sole flat when it equals O_hip,pitch + O_knee,pitch)",
    ),
    ParamSpec::new(
        "o_hip_roll",
        17,
        "O_hip,roll",
        "deg",
        -67.0,
        10.0,
        "hip roll offset (positive = abduction)",
    ),
    ParamSpec::new(
        "o_ankle_roll",
        18,
        "O_ankle,roll",
        "deg",
        -38.0,
        9.0,
        "ankle roll offset (sole flat when it equals O_hip,roll)",
    ),
    ParamSpec::new(
        "sigma_flexion_hip",
        19,
        "σ_flexion,hip",
        "rad",
        0.01,
        1.0,
        "width of the hip (and ankle,h) flexion bell",
    ),
    ParamSpec::new(
        "sigma_flexion_knee",
        20,
        "σ_flexion,knee",
        "rad",
        0.01,
        1.0,
        "width of the knee (and ankle,k) flexion bell",
    ),
    ParamSpec::new(
        "fb_phase_reset",
        21,
        "k_reset",
        "1",
        0.0,
        1.0,
        "feedback: at touch-down, move the phases this fraction of the way to heel strike",
    ),
    ParamSpec::new(
        "fb_pitch",
        22,
        "k_pitch",
        "1",
        0.0,
        2.0,
        "feedback: torso pitch error (from the offsets' posture) into hip and ankle pitch",
    ),
    ParamSpec::new(
        "fb_roll",
        23,
        "k_roll",
        "1",
        0.0,
        2.0,
        "feedback: torso roll into hip and ankle roll, pushing the body back over the feet",
    ),
    ParamSpec::new(
        "fb_slope",
        24,
        "k_slope",
        "1",
        0.0,
        1.5,
        "feedback: lean the ankles forward by this fraction of the slope under the stance foot",
    ),
];

/// The parameter values by name, in the units of [`PARAMS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CpgParams {
    pub alpha: f64,
    pub period: f64,
    pub a_balancing_hip: f64,
    pub a_balancing_ankle: f64,
    pub a_flexion_hip: f64,
    pub a_flexion_knee: f64,
    pub a_flexion_ankle_h: f64,
    pub a_flexion_ankle_k: f64,
    pub a_compass_hip: f64,
    pub a_compass_ankle: f64,
    pub a_yield_knee: f64,
    pub a_yield_ankle: f64,
    pub o_hip_yaw: f64,
    pub o_hip_pitch: f64,
    pub o_knee_pitch: f64,
    pub o_ankle_pitch: f64,
    pub o_hip_roll: f64,
    pub o_ankle_roll: f64,
    pub sigma_flexion_hip: f64,
    pub sigma_flexion_knee: f64,
}

impl CpgParams {
    /// Names the values of a vector in [`PARAMS`] order (the field order).
    ///
    /// # Panics
    /// If `values` does not hold exactly one value per parameter.
    pub fn from_values(values: &[f64]) -> Self {
        let Ok(
            [
                alpha,
                period,
                a_balancing_hip,
                a_balancing_ankle,
                a_flexion_hip,
                a_flexion_knee,
                a_flexion_ankle_h,
                a_flexion_ankle_k,
                a_compass_hip,
                a_compass_ankle,
                a_yield_knee,
                a_yield_ankle,
                o_hip_yaw,
                o_hip_pitch,
                o_knee_pitch,
                o_ankle_pitch,
                o_hip_roll,
                o_ankle_roll,
                sigma_flexion_hip,
                sigma_flexion_knee,
            ],
        ) = <[f64; THESIS]>::try_from(values)
        else {
            panic!("the cpg controller takes {THESIS} parameter values, got {}", values.len());
        };
        CpgParams {
            alpha,
            period,
            a_balancing_hip,
            a_balancing_ankle,
            a_flexion_hip,
            a_flexion_knee,
            a_flexion_ankle_h,
            a_flexion_ankle_k,
            a_compass_hip,
            a_compass_ankle,
            a_yield_knee,
            a_yield_ankle,
            o_hip_yaw,
            o_hip_pitch,
            o_knee_pitch,
            o_ankle_pitch,
            o_hip_roll,
            o_ankle_roll,
            sigma_flexion_hip,
            sigma_flexion_knee,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_follows_thesis_order_with_unique_ids_and_sane_ranges() {
        for (position, spec) in PARAMS.iter().enumerate() {
            assert_eq!(spec.thesis_index, position + 1, "{}", spec.id);
            assert!(spec.min < spec.max, "{}", spec.id);
            assert!(
                spec.id.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
            );
            assert!(
                PARAMS[..position].iter().all(|other| other.id != spec.id),
                "duplicate {}",
                spec.id
            );
        }
        // Spot checks against Table 5.11.
        let by_id = |id: &str| PARAMS.iter().find(|spec| spec.id == id).unwrap();
        assert_eq!((by_id("period").min, by_id("period").max), (0.1, 1.5));
        assert_eq!((by_id("o_hip_roll").min, by_id("o_hip_roll").max), (-67.0, 10.0));
        assert_eq!((by_id("sigma_flexion_knee").min, by_id("sigma_flexion_knee").max), (0.01, 1.0));
    }

    #[test]
    fn every_field_reads_the_value_of_its_id() {
        let values: Vec<f64> = (1..=20).map(f64::from).collect();
        let p = CpgParams::from_values(&values);
        let fields = [
            ("alpha", p.alpha),
            ("period", p.period),
            ("a_balancing_hip", p.a_balancing_hip),
            ("a_balancing_ankle", p.a_balancing_ankle),
            ("a_flexion_hip", p.a_flexion_hip),
            ("a_flexion_knee", p.a_flexion_knee),
            ("a_flexion_ankle_h", p.a_flexion_ankle_h),
            ("a_flexion_ankle_k", p.a_flexion_ankle_k),
            ("a_compass_hip", p.a_compass_hip),
            ("a_compass_ankle", p.a_compass_ankle),
            ("a_yield_knee", p.a_yield_knee),
            ("a_yield_ankle", p.a_yield_ankle),
            ("o_hip_yaw", p.o_hip_yaw),
            ("o_hip_pitch", p.o_hip_pitch),
            ("o_knee_pitch", p.o_knee_pitch),
            ("o_ankle_pitch", p.o_ankle_pitch),
            ("o_hip_roll", p.o_hip_roll),
            ("o_ankle_roll", p.o_ankle_roll),
            ("sigma_flexion_hip", p.sigma_flexion_hip),
            ("sigma_flexion_knee", p.sigma_flexion_knee),
        ];
        assert_eq!(fields.len(), THESIS);
        for (id, value) in fields {
            let position = PARAMS.iter().position(|spec| spec.id == id).unwrap();
            assert_eq!(value, values[position], "{id}");
        }
    }

    #[test]
    #[should_panic(expected = "takes 20 parameter values, got 3")]
    fn wrong_length_is_refused() {
        CpgParams::from_values(&[1.0, 2.0, 3.0]);
    }
}
