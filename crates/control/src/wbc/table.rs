//! The `wbc` controller's open parameters: the walking pattern's (thesis
//! Tables 5.2 and 5.4, shared with controller `zmp`), then the task weights
//! and servo gains of Table B.1 that a study may tune.
//!
//! Table B.1 gives one weight w and gains K_p (s⁻²), K_d (s⁻¹) per task;
//! the QP minimises Σ w²·‖error‖² (Appendix B.2), so a weight counts
//! squared. The waist's rotation and altitude tasks share one row of values
//! in Table B.1 and share them here. Ranges span about a decade around the
//! table's value, wider where a gain of 0 (no feedback) makes sense.

use crate::ParamSpec;
use crate::zmp::table::{PARAMS as PATTERN, ZmpParams};

/// The pattern's 8 parameters, then the controller's own.
pub const PARAMS: [ParamSpec; 24] = [
    PATTERN[0],
    PATTERN[1],
    PATTERN[2],
    PATTERN[3],
    PATTERN[4],
    PATTERN[5],
    PATTERN[6],
    PATTERN[7],
    ParamSpec::new(
        "crouch",
        9,
        "z_w/z_w0",
        "1",
        0.85,
        1.02,
        "walking height of the waist above the soles, as a fraction of its height in the initial pose",
    ),
    ParamSpec::new(
        "com_weight",
        10,
        "w_ZMP",
        "1",
        0.1,
        100.0,
        "weight of the ZMP task: the CoM's horizontal acceleration planned by the preview controller (Table B.1: 10)",
    ),
    ParamSpec::new(
        "com_kp",
        11,
        "K_p,ZMP",
        "1/s²",
        0.0,
        200.0,
        "stiffness of the CoM's horizontal tracking of the plan (Table B.1: 0, the thesis's MPC re-planned from the measured state instead)",
    ),
    ParamSpec::new(
        "com_kd",
        12,
        "K_d,ZMP",
        "1/s",
        0.0,
        40.0,
        "damping of the CoM's horizontal tracking of the plan (Table B.1: 0)",
    ),
    ParamSpec::new(
        "foot_weight",
        13,
        "w_foot",
        "1",
        0.1,
        100.0,
        "weight of each swing foot's trajectory task (Table B.1: 10)",
    ),
    ParamSpec::new(
        "foot_kp",
        14,
        "K_p,foot",
        "1/s²",
        10.0,
        1000.0,
        "stiffness of the swing foot's tracking of its trajectory (Table B.1: 100)",
    ),
    ParamSpec::new(
        "foot_kd",
        15,
        "K_d,foot",
        "1/s",
        2.0,
        60.0,
        "damping of the swing foot's tracking (Table B.1: 20)",
    ),
    ParamSpec::new(
        "contact_weight",
        16,
        "w_contact",
        "1",
        0.1,
        100.0,
        "weight of the contact points' tasks: no acceleration of a supporting sole's corners (Table B.1: 1)",
    ),
    ParamSpec::new(
        "posture_weight",
        17,
        "w_posture",
        "1",
        0.0,
        1.0,
        "weight of the posture task holding the driven joints at their initial angles (Table B.1, legs: 0.01)",
    ),
    ParamSpec::new(
        "posture_kp",
        18,
        "K_p,posture",
        "1/s²",
        0.0,
        100.0,
        "stiffness of the posture task (Table B.1, legs: 9)",
    ),
    ParamSpec::new(
        "posture_kd",
        19,
        "K_d,posture",
        "1/s",
        0.0,
        20.0,
        "damping of the posture task (Table B.1, legs: 6)",
    ),
    ParamSpec::new(
        "waist_weight",
        20,
        "w_waist",
        "1",
        0.1,
        100.0,
        "weight of the waist's rotation and altitude tasks: upright at the walking height (Table B.1: 10)",
    ),
    ParamSpec::new(
        "waist_kp",
        21,
        "K_p,waist",
        "1/s²",
        1.0,
        200.0,
        "stiffness of the waist's rotation and altitude (Table B.1: 9)",
    ),
    ParamSpec::new(
        "waist_kd",
        22,
        "K_d,waist",
        "1/s",
        0.5,
        40.0,
        "damping of the waist's rotation and altitude (Table B.1: 6)",
    ),
    ParamSpec::new(
        "effort_weight",
        23,
        "w_0",
        "1",
        0.0,
        0.01,
        "weight of the action variable's norm: accelerations, torques and contact forces (Table B.1: 1e-7)",
    ),
    ParamSpec::new(
        "torque_limit",
        24,
        "τ_max",
        "N·m",
        1.0,
        500.0,
        "bound on every driven joint's torque, within the actuator's own (thesis B.3: 80)",
    ),
];

/// The parameter values by name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WbcParams {
    /// The walking pattern (footsteps, timing, preview, friction).
    pub pattern: ZmpParams,
    pub crouch: f64,
    pub com: Task,
    pub foot: Task,
    pub contact_weight: f64,
    pub posture: Task,
    pub waist: Task,
    pub effort_weight: f64,
    pub torque_limit: f64,
}

/// A task's weight and servo gains (eq. B.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Task {
    pub weight: f64,
    pub kp: f64,
    pub kd: f64,
}

impl WbcParams {
    /// Names the values of a vector in [`PARAMS`] order, checking each is
    /// admissible ([`ParamSpec::admits`]: finite, of its range's sign).
    ///
    /// # Panics
    /// If `values` does not hold one value per parameter or one is not
    /// admissible.
    pub fn from_values(values: &[f64]) -> WbcParams {
        assert_eq!(
            values.len(),
            PARAMS.len(),
            "the wbc controller takes {} parameter values, got {}",
            PARAMS.len(),
            values.len()
        );
        for (spec, &value) in PARAMS.iter().zip(values) {
            assert!(
                spec.admits(value),
                "wbc parameter `{}` = {value:?} is not admissible",
                spec.id
            );
        }
        let (pattern, own) = values.split_at(PATTERN.len());
        let task = |k: usize| Task { weight: own[k], kp: own[k + 1], kd: own[k + 2] };
        WbcParams {
            pattern: ZmpParams::from_values(pattern),
            crouch: own[0],
            com: task(1),
            foot: task(4),
            contact_weight: own[7],
            posture: task(8),
            waist: task(11),
            effort_weight: own[14],
            torque_limit: own[15],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_unique_and_indices_follow_the_table() {
        for (position, spec) in PARAMS.iter().enumerate() {
            assert_eq!(spec.thesis_index, position + 1, "{}", spec.id);
            assert!(spec.min < spec.max, "{}", spec.id);
            assert!(PARAMS[..position].iter().all(|other| other.id != spec.id), "{}", spec.id);
        }
    }

    #[test]
    fn every_field_reads_the_value_of_its_id() {
        let values: Vec<f64> = PARAMS.iter().map(|spec| (spec.min + spec.max) / 2.0).collect();
        let p = WbcParams::from_values(&values);
        let at = |id: &str| values[PARAMS.iter().position(|spec| spec.id == id).unwrap()];
        let fields = [
            ("step_length", p.pattern.step_length),
            ("controller_friction", p.pattern.controller_friction),
            ("crouch", p.crouch),
            ("com_weight", p.com.weight),
            ("com_kp", p.com.kp),
            ("com_kd", p.com.kd),
            ("foot_weight", p.foot.weight),
            ("foot_kp", p.foot.kp),
            ("foot_kd", p.foot.kd),
            ("contact_weight", p.contact_weight),
            ("posture_weight", p.posture.weight),
            ("posture_kp", p.posture.kp),
            ("posture_kd", p.posture.kd),
            ("waist_weight", p.waist.weight),
            ("waist_kp", p.waist.kp),
            ("waist_kd", p.waist.kd),
            ("effort_weight", p.effort_weight),
            ("torque_limit", p.torque_limit),
        ];
        for (id, value) in fields {
            assert_eq!(value, at(id), "{id}");
        }
    }
}
