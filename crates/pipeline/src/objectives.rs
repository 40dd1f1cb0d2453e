//! From a trial's penalized features to the objective vector the optimizer
//! sees.
//!
//! A feature that is undefined (`None`, e.g. every feature of a trial that
//! could not run) or not finite becomes the objective's worst value:
//! [`WORST_MINIMIZED`] (99999) for a minimized feature, −99999 for a maximized
//! one. Finite numbers, not infinities, because infinities turn NSGA-II's
//! crowding distances into NaN.

use features::{FeatureValues, TrialOutcome};
use moo::Direction;

/// The value a minimized objective gets when its feature is undefined; the
/// same magnitude as `features::FIXED_TORQUE_PENALTY`.
pub const WORST_MINIMIZED: f64 = 99999.0;

/// One objective: a feature and the direction the catalog gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    pub feature: &'static str,
    pub direction: Direction,
}

impl Objective {
    /// The objective named by catalog feature `name`.
    pub fn from_feature(name: &str) -> Option<Objective> {
        features::feature_info(name).map(Objective::from_info)
    }

    /// The objective of a feature of any catalog (built-in or declared by
    /// an external backend).
    pub fn from_info(info: &'static features::FeatureInfo) -> Objective {
        let direction = match info.direction {
            features::Direction::Minimize => Direction::Minimize,
            features::Direction::Maximize => Direction::Maximize,
        };
        Objective { feature: info.name, direction }
    }

    pub fn worst(&self) -> f64 {
        match self.direction {
            Direction::Minimize => WORST_MINIMIZED,
            Direction::Maximize => -WORST_MINIMIZED,
        }
    }

    /// The optimizer's value of this objective for the penalized features.
    pub fn value(&self, penalized: &FeatureValues) -> f64 {
        match penalized.get(self.feature).copied().flatten() {
            Some(value) if value.is_finite() => value,
            _ => self.worst(),
        }
    }

    /// Whether `a` is better than `b` in this objective's direction.
    pub fn better(&self, a: f64, b: f64) -> bool {
        match self.direction {
            Direction::Minimize => a < b,
            Direction::Maximize => a > b,
        }
    }

    /// The objective as the store records it.
    pub fn row(&self) -> store::ObjectiveRow {
        let direction = match self.direction {
            Direction::Minimize => features::Direction::Minimize,
            Direction::Maximize => features::Direction::Maximize,
        };
        store::ObjectiveRow { feature: self.feature.to_owned(), direction, worst: self.worst() }
    }
}

/// The objective vector of one trial, in objective order.
pub fn objective_vector(objectives: &[Objective], outcome: &TrialOutcome) -> Vec<f64> {
    objectives.iter().map(|objective| objective.value(&outcome.penalized)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use features::PenaltyMode;

    #[test]
    fn undefined_and_non_finite_features_get_the_worst_value() {
        let speed = Objective::from_feature("v_mean").unwrap();
        let torque = Objective::from_feature("tau_mean").unwrap();
        assert_eq!(speed.direction, Direction::Maximize);
        let error =
            TrialOutcome::error("boom".into(), &["v_mean", "tau_mean"], 20.0, PenaltyMode::Fixed);
        // Fixed penalty: v_mean = 0, tau_mean = 99999; cop_distance is absent.
        let cop = Objective::from_feature("cop_distance").unwrap();
        assert_eq!(
            objective_vector(&[speed.clone(), torque.clone(), cop], &error),
            vec![0.0, 99999.0, 99999.0]
        );
        let mut outcome = error.clone();
        outcome.penalized.insert("v_mean".into(), Some(f64::INFINITY));
        outcome.penalized.insert("tau_mean".into(), None);
        assert_eq!(objective_vector(&[speed, torque], &outcome), vec![-99999.0, 99999.0]);
        assert!(Objective::from_feature("speed").is_none());
    }
}
