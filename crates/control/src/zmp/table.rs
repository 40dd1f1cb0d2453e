//! The ZMP walking pattern generator's 8 open parameters (thesis Table 5.2;
//! `thesis_index` follows the order of the list in gaitlab's issue for it,
//! which we could not check against the table itself). Table 5.4 (the
//! friction study) is taken to use the same ranges.

use crate::ParamSpec;

/// The open parameters, in natural units.
pub const PARAMS: [ParamSpec; 8] = [
    ParamSpec::new(
        "step_length",
        1,
        "L_step",
        "m",
        0.07,
        0.15,
        "distance between consecutive footprints along the walk",
    ),
    ParamSpec::new(
        "step_width",
        2,
        "W_step",
        "m",
        0.04,
        0.15,
        "lateral distance between the left and right footprints",
    ),
    ParamSpec::new(
        "step_height",
        3,
        "H_step",
        "m",
        0.003,
        0.0395,
        "peak height of the swing foot above the floor",
    ),
    ParamSpec::new(
        "step_duration",
        4,
        "T_step",
        "s",
        0.5,
        3.5,
        "one step: double support followed by single support",
    ),
    ParamSpec::new(
        "step_phase_ratio",
        5,
        "r_ss",
        "1",
        0.5,
        0.95,
        "fraction of each step spent in single support",
    ),
    ParamSpec::new(
        "zmp_horizon",
        6,
        "T_preview",
        "s",
        1.025,
        2.0,
        "how far ahead the preview controller reads the ZMP reference",
    ),
    ParamSpec::new(
        "r_on_q",
        7,
        "R/Q",
        "1",
        0.0,
        0.00027,
        "weight of the CoM jerk against the ZMP tracking error (larger = smoother, laggier CoM); floored at 1e-10",
    ),
    ParamSpec::new(
        "controller_friction",
        8,
        "μ_c",
        "1",
        0.05,
        2.0,
        "friction the generator assumes: the planned horizontal CoM acceleration stays within μ_c·g",
    ),
];

/// The parameter values by name, in the units of [`PARAMS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpParams {
    pub step_length: f64,
    pub step_width: f64,
    pub step_height: f64,
    pub step_duration: f64,
    pub step_phase_ratio: f64,
    pub zmp_horizon: f64,
    pub r_on_q: f64,
    pub controller_friction: f64,
}

impl ZmpParams {
    /// Names the values of a vector in [`PARAMS`] order, checking each is
    /// admissible ([`ParamSpec::admits`]: finite, of its range's sign).
    ///
    /// # Panics
    /// If `values` does not hold exactly one value per parameter, or one is
    /// outside its range.
    pub fn from_values(values: &[f64]) -> Self {
        let Ok(
            [
                step_length,
                step_width,
                step_height,
                step_duration,
                step_phase_ratio,
                zmp_horizon,
                r_on_q,
                controller_friction,
            ],
        ) = <[f64; 8]>::try_from(values)
        else {
            panic!(
                "the zmp controller takes {} parameter values, got {}",
                PARAMS.len(),
                values.len()
            );
        };
        for (spec, &value) in PARAMS.iter().zip(values) {
            let id = spec.id;
            assert!(spec.admits(value), "zmp parameter `{id}` = {value:?} is not admissible");
        }
        ZmpParams {
            step_length,
            step_width,
            step_height,
            step_duration,
            step_phase_ratio,
            zmp_horizon,
            r_on_q,
            controller_friction,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_follows_the_thesis_ranges_with_unique_ids() {
        for (position, spec) in PARAMS.iter().enumerate() {
            assert_eq!(spec.thesis_index, position + 1, "{}", spec.id);
            assert!(spec.min < spec.max, "{}", spec.id);
            assert!(
                PARAMS[..position].iter().all(|other| other.id != spec.id),
                "duplicate {}",
                spec.id
            );
        }
        let range = |id: &str| {
            PARAMS.iter().find(|spec| spec.id == id).map(|spec| (spec.min, spec.max)).unwrap()
        };
        assert_eq!(range("step_length"), (0.07, 0.15));
        assert_eq!(range("step_height"), (0.003, 0.0395));
        assert_eq!(range("step_duration"), (0.5, 3.5));
        assert_eq!(range("zmp_horizon"), (1.025, 2.0));
        assert_eq!(range("r_on_q"), (0.0, 0.00027));
        assert_eq!(range("controller_friction"), (0.05, 2.0));
    }

    #[test]
    fn every_field_reads_the_value_of_its_id() {
        let values: Vec<f64> = PARAMS.iter().map(|spec| (spec.min + spec.max) / 2.0).collect();
        let p = ZmpParams::from_values(&values);
        let fields = [
            ("step_length", p.step_length),
            ("step_width", p.step_width),
            ("step_height", p.step_height),
            ("step_duration", p.step_duration),
            ("step_phase_ratio", p.step_phase_ratio),
            ("zmp_horizon", p.zmp_horizon),
            ("r_on_q", p.r_on_q),
            ("controller_friction", p.controller_friction),
        ];
        assert_eq!(fields.len(), PARAMS.len());
        for (id, value) in fields {
            let position = PARAMS.iter().position(|spec| spec.id == id).unwrap();
            assert_eq!(value, values[position], "{id}");
        }
    }

    #[test]
    #[should_panic(expected = "zmp parameter `step_duration` = -0.5 is not admissible")]
    fn values_of_the_wrong_sign_are_refused() {
        let mut values: Vec<f64> = PARAMS.iter().map(|spec| spec.min).collect();
        // Beyond the table (a robot's scaled range) is fine; negative is not.
        values[0] = 0.5;
        ZmpParams::from_values(&values);
        values[3] = -0.5;
        ZmpParams::from_values(&values);
    }
}
