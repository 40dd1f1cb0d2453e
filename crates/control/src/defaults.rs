//! Default parameters and search ranges derived from a robot's body, so a
//! controller runs on any robot without a parameter file.
//!
//! Each controller's table and default values were written for one robot:
//! `cpg`'s for DARwIn-OP (gaitlab's `darwin`, thesis Table 5.11 and
//! `params/cpg-darwin-default.toml`), the ZMP pattern's (`zmp`, `zmp_fb`,
//! `wbc`) for iCub (gaitlab's `icub`, thesis Tables 5.2/5.4, B.1 and the
//! `params/*-icub-default.toml` files). On another body every value and
//! range end is multiplied by the factor of its parameter's [`Scale`]: the
//! ratio of the robot's measure to the reference robot's (foot length for
//! the step length, leg length for the step height, hip width for the step
//! width, the pendulum time √(h/g) of the CoM height h for durations, m·g·h
//! for torques, the sole's width against the hips' for the single-support
//! fraction, …). Angles, other ratios and task weights do not scale. A parameter none of the reference files gives
//! (a controller added later) defaults to 0 where its range allows it (a
//! gain off, e.g. `cpg_feedback`'s feedback gains, which makes it its open
//! loop `cpg`), else to its lower bound.
//!
//! Which robots use these rather than the thesis's tables is the
//! simulator's choice (`sim::Robot`): the built-in robots keep their tables
//! and parameter files, so stores made with them are unchanged.

use std::collections::BTreeMap;

use crate::{Body, ControllerKind, ParamSpec, parse_param_file};

/// Standard gravity, m/s².
const GRAVITY: f64 = 9.81;

/// The measures of a body that parameters scale with, from its model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Size {
    /// Hip pitch axis to sole, legs straight (every role angle 0), m (the
    /// mean of both legs).
    pub leg_length: f64,
    /// Distance between the hip pitch points, m.
    pub hip_width: f64,
    /// Sole length and width, m.
    pub foot: [f64; 2],
    /// Total mass, kg.
    pub mass: f64,
    /// Height of the whole-body CoM above the soles in the initial pose, m.
    pub com_height: f64,
}

impl Size {
    /// The measures of `body`, if it has legs.
    pub fn of(body: &Body) -> Option<Size> {
        let legs = body.legs.as_ref()?;
        let leg_length = legs.iter().map(|leg| leg.hip[2] - leg.sole[2]).sum::<f64>() / 2.0;
        Some(Size {
            leg_length,
            hip_width: (legs[0].hip[1] - legs[1].hip[1]).abs(),
            foot: body.foot,
            mass: body.mass,
            com_height: body.torso_height + body.com[2],
        })
    }

    /// The linear inverted pendulum's time constant √(h/g), s: the time
    /// scale of balance and of a step.
    pub fn pendulum_time(&self) -> f64 {
        (self.com_height / GRAVITY).sqrt()
    }
}

/// How a parameter scales with the body (the factor multiplies its default
/// value and both ends of its range).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Angles, ratios, weights: factor 1.
    Fixed,
    /// A height (the swing foot's): leg length.
    Length,
    /// A length along the walk (the step): foot length, so a step spans
    /// the same number of feet (icub: 0.8).
    FootLength,
    /// A lateral distance (step width): hip width.
    Width,
    /// A duration: the pendulum time √(h/g).
    Time,
    /// A rate or damping gain (1/s): 1 / pendulum time.
    Rate,
    /// A stiffness gain (1/s²): 1 / pendulum time².
    Stiffness,
    /// A gain per metre (rad/m): 1 / leg length.
    PerLength,
    /// A torque: m·g·h.
    Torque,
    /// The preview's jerk weight R/Q (s⁶): pendulum time⁶.
    JerkWeight,
    /// The fraction of a step in single support: √ of the sole's width
    /// over the hip width, relative to the reference's (capped at 0.95).
    /// In single support only the sole's width holds the sideways sway,
    /// which grows with the hip width; the square root is empirical: it
    /// keeps icub's 0.8 for bodies like icub's and gives Unitree H1 (a
    /// 6-cm sole under hips 0.41 m apart) 0.40, which walks, where the
    /// plain ratio (0.20) falls at 9 s and icub's 0.8 within 3 s.
    Support,
}

impl Scale {
    /// The factor from `reference` to `size`.
    pub fn factor(self, size: &Size, reference: &Size) -> f64 {
        let time = size.pendulum_time() / reference.pendulum_time();
        match self {
            Scale::Fixed => 1.0,
            Scale::Length => size.leg_length / reference.leg_length,
            Scale::Width => size.hip_width / reference.hip_width,
            Scale::Time => time,
            Scale::Rate => 1.0 / time,
            Scale::Stiffness => 1.0 / (time * time),
            Scale::PerLength => reference.leg_length / size.leg_length,
            Scale::Torque => {
                (size.mass * size.com_height) / (reference.mass * reference.com_height)
            }
            Scale::JerkWeight => time.powi(6),
            Scale::FootLength => size.foot[0] / reference.foot[0],
            Scale::Support => {
                let lateral = |s: &Size| s.foot[1] / s.hip_width;
                (lateral(size) / lateral(reference)).sqrt()
            }
        }
    }

    /// The range `[min, max]` scaled by `factor`.
    fn range(self, min: f64, max: f64, factor: f64) -> (f64, f64) {
        match self {
            // A fraction of a step: below 1.
            Scale::Support => (
                (min * factor).min(0.9 * MAX_SINGLE_SUPPORT),
                (max * factor).min(MAX_SINGLE_SUPPORT),
            ),
            _ => (min * factor, max * factor),
        }
    }
}

/// The largest single-support fraction a scaled range reaches.
const MAX_SINGLE_SUPPORT: f64 = 0.95;

/// `darwin`'s measures (as `sim` measures them, rounded): the reference of
/// the `cpg` table.
pub const DARWIN: Size = Size {
    leg_length: 0.2195,
    hip_width: 0.074,
    foot: [0.104, 0.066],
    mass: 2.8,
    com_height: 0.2174,
};

/// `icub`'s measures: the reference of the ZMP pattern's tables.
pub const ICUB: Size = Size {
    leg_length: 0.4776,
    hip_width: 0.1362,
    foot: [0.15, 0.08],
    mass: 24.0,
    com_height: 0.5302,
};

/// The default values the tables were written with, and their robots.
const REFERENCE_FILES: [(&str, &Size); 4] = [
    (include_str!("../../../params/cpg-darwin-default.toml"), &DARWIN),
    (include_str!("../../../params/cpg-feedback-darwin-default.toml"), &DARWIN),
    (include_str!("../../../params/wbc-icub-default.toml"), &ICUB),
    (include_str!("../../../params/zmp_fb-icub-default.toml"), &ICUB),
];

/// How parameter `id` scales, from the unit the tables give it.
pub fn scale(id: &str) -> Scale {
    match id {
        "step_length" => Scale::FootLength,
        "step_height" => Scale::Length,
        "step_phase_ratio" => Scale::Support,
        "step_width" => Scale::Width,
        "period" | "step_duration" | "zmp_horizon" => Scale::Time,
        "r_on_q" => Scale::JerkWeight,
        "torque_limit" => Scale::Torque,
        "ankle_gain" | "hip_gain" => Scale::PerLength,
        "alpha" => Scale::Rate,
        _ if id.ends_with("_kp") => Scale::Stiffness,
        _ if id.ends_with("_kd") => Scale::Rate,
        _ => Scale::Fixed,
    }
}

/// Each parameter id of the reference files: its value and robot.
fn references() -> BTreeMap<String, (f64, &'static Size)> {
    let mut all = BTreeMap::new();
    for (text, size) in REFERENCE_FILES {
        let (_, values) = parse_param_file(text).expect("the shipped parameter files parse");
        for (id, value) in values {
            all.entry(id).or_insert((value, size));
        }
    }
    all
}

/// The robot `kind`'s table was written for: that of its first parameter
/// the reference files give (iCub when none does).
fn reference_of(kind: &dyn ControllerKind, references: &BTreeMap<String, (f64, &Size)>) -> Size {
    kind.params().iter().find_map(|spec| references.get(spec.id)).map_or(ICUB, |(_, size)| **size)
}

/// `kind`'s table with every range scaled to `size`: what an optimizer
/// searches on that body.
pub fn search_ranges(kind: &dyn ControllerKind, size: &Size) -> Vec<ParamSpec> {
    let reference = reference_of(kind, &references());
    kind.params()
        .iter()
        .map(|spec| {
            let scale = scale(spec.id);
            let (min, max) = scale.range(spec.min, spec.max, scale.factor(size, &reference));
            spec.with_range(min, max)
        })
        .collect()
}

/// The union of `kind`'s table and its [`search_ranges`] on `size`: the
/// values a parameter file or an experiment's explicit range may use on
/// that body (so files and configs written against the tables stay valid).
pub fn allowed_ranges(kind: &dyn ControllerKind, size: &Size) -> Vec<ParamSpec> {
    kind.params()
        .iter()
        .zip(search_ranges(kind, size))
        .map(|(table, scaled)| {
            table.with_range(table.min.min(scaled.min), table.max.max(scaled.max))
        })
        .collect()
}

/// Default values of `kind`'s parameters on a body of `size`: the
/// reference robot's defaults scaled, within [`search_ranges`].
pub fn default_values(kind: &dyn ControllerKind, size: &Size) -> Vec<f64> {
    let references = references();
    let reference = reference_of(kind, &references);
    kind.params()
        .iter()
        .zip(search_ranges(kind, size))
        .map(|(spec, range)| match references.get(spec.id) {
            Some((value, _)) => {
                (value * scale(spec.id).factor(size, &reference)).clamp(range.min, range.max)
            }
            None => 0.0f64.clamp(range.min, range.max),
        })
        .collect()
}

/// `values` changed so that `kind` stands in its neutral pose instead of
/// walking: the ZMP pattern's controllers with steps of 1000 s (they bring
/// the CoM over the feet and stay in the first double support), the CPG
/// with every amplitude (`a_…`) 0 (it holds its offsets). `None` for a
/// controller with neither.
pub fn standing(kind: &dyn ControllerKind, values: &[f64]) -> Option<Vec<f64>> {
    let specs = kind.params();
    let mut standing = values.to_vec();
    if let Some(k) = specs.iter().position(|spec| spec.id == "step_duration") {
        standing[k] = 1000.0;
        return Some(standing);
    }
    let amplitudes: Vec<usize> =
        (0..specs.len()).filter(|&k| specs[k].id.starts_with("a_")).collect();
    if amplitudes.is_empty() {
        return None;
    }
    for k in amplitudes {
        standing[k] = 0.0;
    }
    Some(standing)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{controller, controllers, resolve_params};

    /// A body twice icub's size in every length, the same mass.
    fn doubled() -> Size {
        Size {
            leg_length: 2.0 * ICUB.leg_length,
            hip_width: 2.0 * ICUB.hip_width,
            foot: ICUB.foot.map(|x| 2.0 * x),
            com_height: 2.0 * ICUB.com_height,
            ..ICUB
        }
    }

    fn named(kind: &dyn ControllerKind, values: &[f64]) -> BTreeMap<String, f64> {
        kind.params().iter().map(|spec| spec.id.to_string()).zip(values.iter().copied()).collect()
    }

    #[test]
    fn on_the_reference_robot_the_defaults_are_its_files() {
        for (name, file) in [
            ("cpg", include_str!("../../../params/cpg-darwin-default.toml")),
            ("cpg_feedback", include_str!("../../../params/cpg-feedback-darwin-default.toml")),
            ("zmp", include_str!("../../../params/zmp-icub-default.toml")),
            ("zmp_fb", include_str!("../../../params/zmp_fb-icub-default.toml")),
            ("wbc", include_str!("../../../params/wbc-icub-default.toml")),
        ] {
            let kind = controller(name).unwrap();
            let size = if name.starts_with("cpg") { DARWIN } else { ICUB };
            let (_, values) = parse_param_file(file).unwrap();
            let expected = resolve_params(kind.params(), &values).unwrap();
            assert_eq!(default_values(kind, &size), expected, "{name}");
            let ranges = search_ranges(kind, &size);
            assert_eq!(ranges, kind.params(), "{name}: the table itself");
        }
    }

    #[test]
    fn lengths_times_and_gains_scale_with_the_body() {
        let kind = controller("wbc").unwrap();
        let at = |values: &[f64], id: &str| {
            values[kind.params().iter().position(|spec| spec.id == id).unwrap()]
        };
        let (base, big) = (default_values(kind, &ICUB), default_values(kind, &doubled()));
        let root2 = 2f64.sqrt();
        for (id, factor) in [
            ("step_length", 2.0),
            ("step_width", 2.0),
            ("step_height", 2.0),
            ("step_phase_ratio", 1.0),
            ("step_duration", root2),
            ("com_kp", 0.5),
            ("foot_kd", 1.0 / root2),
            ("torque_limit", 2.0),
            ("contact_weight", 1.0),
        ] {
            let (a, b) = (at(&base, id), at(&big, id));
            assert!((b - a * factor).abs() < 1e-9 * a.abs().max(1.0), "{id}: {a} → {b}");
        }
        // A robot whose hips are 0.21 m apart searches step widths around
        // them, not icub's 0.04–0.15 m.
        let wide = Size { hip_width: 0.21, ..ICUB };
        let width = search_ranges(kind, &wide).into_iter().find(|s| s.id == "step_width").unwrap();
        assert!(width.min < 0.21 * 0.75 && width.max > 0.21, "{width:?}");
    }

    #[test]
    fn defaults_lie_in_the_search_ranges_which_lie_in_the_allowed_ones() {
        let tiny = Size {
            leg_length: 0.1,
            hip_width: 0.03,
            foot: [0.05, 0.03],
            mass: 0.5,
            com_height: 0.1,
        };
        for kind in controllers() {
            for size in [DARWIN, ICUB, doubled(), tiny] {
                let values = default_values(*kind, &size);
                let search = search_ranges(*kind, &size);
                let allowed = allowed_ranges(*kind, &size);
                assert!(resolve_params(&search, &named(*kind, &values)).is_ok(), "{}", kind.name());
                for ((s, a), table) in search.iter().zip(&allowed).zip(kind.params()) {
                    assert!(a.min <= s.min && s.max <= a.max, "{}", s.id);
                    assert!(a.min <= table.min && table.max <= a.max, "{}", s.id);
                }
                // And the controller builds with them.
                let body = body_of(&size);
                kind.build(&values, 0.008, &body);
            }
        }
    }

    /// A body with straight legs of `size`.
    fn body_of(size: &Size) -> Body {
        let leg = |y: f64| crate::Leg {
            hip: [0.0, y, -0.1 * size.leg_length],
            hip_yaw: [0.0, y, -0.1 * size.leg_length],
            hip_roll: [0.0, y, -0.1 * size.leg_length],
            knee: [0.0, y, -0.55 * size.leg_length],
            ankle: [0.0, y, -size.leg_length],
            ankle_roll: [0.0, y, -size.leg_length],
            sole: [0.0, y, -1.1 * size.leg_length],
        };
        let half = size.hip_width / 2.0;
        Body {
            mass: size.mass,
            torso_height: 1.1 * size.leg_length,
            com: [0.0, 0.0, size.com_height - 1.1 * size.leg_length],
            legs: Some([leg(half), leg(-half)]),
            foot: size.foot,
        }
    }

    #[test]
    fn scales_follow_the_units() {
        for (id, expected) in [
            ("step_width", Scale::Width),
            ("step_length", Scale::FootLength),
            ("step_phase_ratio", Scale::Support),
            ("period", Scale::Time),
            ("waist_kp", Scale::Stiffness),
            ("posture_kd", Scale::Rate),
            ("o_hip_pitch", Scale::Fixed),
            ("dcm_feedback", Scale::Fixed),
        ] {
            assert_eq!(scale(id), expected, "{id}");
        }
    }
}
