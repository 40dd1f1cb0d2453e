//! Locomotion features of one walking trial, computed from plain per-step
//! samples, with no physics engine in sight (so every formula is testable on
//! synthetic series).
//!
//! - [`catalog`]: the built-in features with unit and direction;
//! - [`FeatureAccumulator`]: streams [`Sample`]s of a walk into features;
//! - [`TrialOutcome`]: what a trial returns, with the failure penalties;
//!   [`TrialResult`]: an outcome with the computer time it took;
//! - [`ReplayGeom`]: what a recorded walk draws (sim records, report draws).

mod accumulator;
mod catalog;
mod outcome;
mod replay;
mod support;

use std::collections::BTreeMap;

pub use accumulator::{ContactPoint, FeatureAccumulator, Sample, centre_of_pressure};
pub use catalog::{Direction, FeatureInfo, FeatureSet, catalog, feature_info};
pub use outcome::{
    FIXED_TORQUE_PENALTY, Failure, PenaltyMode, TrialOutcome, TrialResult, V_PENALTY,
};
pub use replay::{ReplayGeom, ReplayShape};

/// A terrain/robot context θ: named scalars such as `slope` (degrees) or
/// `friction`. Ordered, so its serialisation is deterministic.
pub type Context = BTreeMap<String, f64>;

/// A context's label, as stores, tables and messages show it: `slope=4`, or
/// `height=1.6,mass=51.2` for several variables.
pub fn context_label(context: &Context) -> String {
    context.iter().map(|(name, value)| format!("{name}={value}")).collect::<Vec<_>>().join(",")
}

/// A number as messages show it: `4`, `0.25`, and `1e308` rather than its
/// 309 digits (Rust's `{}` never uses an exponent).
pub fn number(value: f64) -> String {
    let short = format!("{value:?}");
    if short.contains('e') || !value.is_finite() { short } else { value.to_string() }
}

/// Feature name → value; `None` where the feature cannot be computed.
pub type FeatureValues = BTreeMap<String, Option<f64>>;

#[cfg(test)]
mod tests {
    #[test]
    fn labels_list_the_variables_in_order() {
        assert_eq!(super::context_label(&[("slope".to_owned(), 4.0)].into()), "slope=4");
        let point = [("mass".to_owned(), 51.2), ("height".to_owned(), 1.6)].into();
        assert_eq!(super::context_label(&point), "height=1.6,mass=51.2");
    }

    #[test]
    fn numbers_in_messages_are_short() {
        let shown: Vec<String> = [4.0, 0.25, -3.5, 1e308, -2e-9, f64::NAN, f64::INFINITY]
            .into_iter()
            .map(super::number)
            .collect();
        assert_eq!(shown, ["4", "0.25", "-3.5", "1e308", "-2e-9", "NaN", "inf"]);
    }
}
