//! The result of one trial, and the thesis's failure penalties (eqs. 5.8–5.9).

use serde::{Deserialize, Serialize};

use crate::FeatureValues;

/// Why a trial stopped before its duration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// The robot fell (torso too low or too tilted).
    Fall,
    /// The simulation became unstable (MuJoCo warnings or non-finite state).
    Explosion,
    /// The trial could not be run to the end: a simulator error or a panic.
    Error,
}

impl Failure {
    pub const ALL: [Failure; 3] = [Failure::Fall, Failure::Explosion, Failure::Error];

    /// The word stored, exported and spoken by workers: `fall`, `explosion`, `error`.
    pub fn as_str(self) -> &'static str {
        match self {
            Failure::Fall => "fall",
            Failure::Explosion => "explosion",
            Failure::Error => "error",
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Failure {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        Failure::ALL
            .into_iter()
            .find(|failure| failure.as_str() == text)
            .ok_or_else(|| format!("`{text}` is not a failure; allowed: fall, explosion, error"))
    }
}

/// How failed trials are penalized before they reach the optimizer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PenaltyMode {
    /// v_mean = 0 and torque features = [`FIXED_TORQUE_PENALTY`].
    Fixed,
    /// v_mean = −(1 − t/t_f)·[`V_PENALTY`] (eqs. 5.8–5.9): the earlier the
    /// fall, the worse; other features keep their measured values.
    #[default]
    TimeScaled,
}

/// The torque value of a failed trial under [`PenaltyMode::Fixed`].
pub const FIXED_TORQUE_PENALTY: f64 = 99999.0;
/// v_penalty of eq. 5.9, m/s.
pub const V_PENALTY: f64 = 1.0;

const TORQUE_FEATURES: [&str; 2] = ["tau_total", "tau_mean"];

/// What one walking trial produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialOutcome {
    /// True when the robot walked the whole duration.
    pub success: bool,
    pub failure: Option<Failure>,
    /// Detail of a failure, for people (e.g. MuJoCo's message).
    pub reason: Option<String>,
    /// Time of the fall or explosion, s.
    pub fall_time: Option<f64>,
    /// Requested duration t_f, s.
    pub duration: f64,
    /// Features as measured over the time walked.
    pub features: FeatureValues,
    /// Features after the failure penalty (equal to `features` on success).
    pub penalized: FeatureValues,
}

/// One evaluated trial: its outcome and the computer time it took.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    pub outcome: TrialOutcome,
    /// Seconds the trial took (not deterministic; stored, never compared).
    pub wall_time: f64,
}

impl TrialOutcome {
    /// An outcome from measured features; `failure` with its time, if any.
    pub fn new(
        features: FeatureValues,
        failure: Option<(Failure, f64, String)>,
        duration: f64,
        penalty: PenaltyMode,
    ) -> Self {
        let (failure, fall_time, reason) = match failure {
            Some((kind, time, reason)) => (Some(kind), Some(time), Some(reason)),
            None => (None, None, None),
        };
        let penalized = match fall_time {
            Some(time) => penalize(&features, time, duration, penalty),
            None => features.clone(),
        };
        TrialOutcome {
            success: failure.is_none(),
            failure,
            reason,
            fall_time,
            duration,
            features,
            penalized,
        }
    }

    /// A trial that could not run at all (an error before or during the walk).
    pub fn error(
        reason: String,
        feature_names: &[&str],
        duration: f64,
        penalty: PenaltyMode,
    ) -> Self {
        let features = feature_names.iter().map(|name| (name.to_string(), None)).collect();
        TrialOutcome::new(features, Some((Failure::Error, 0.0, reason)), duration, penalty)
    }
}

fn penalize(
    features: &FeatureValues,
    fall_time: f64,
    duration: f64,
    mode: PenaltyMode,
) -> FeatureValues {
    let mut penalized = features.clone();
    match mode {
        PenaltyMode::Fixed => {
            penalized.insert("v_mean".into(), Some(0.0));
            for name in TORQUE_FEATURES {
                penalized.insert(name.into(), Some(FIXED_TORQUE_PENALTY));
            }
        }
        PenaltyMode::TimeScaled => {
            let walked = (fall_time / duration).clamp(0.0, 1.0);
            penalized.insert("v_mean".into(), Some(-(1.0 - walked) * V_PENALTY));
        }
    }
    penalized
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_read_back_from_their_words() {
        for failure in Failure::ALL {
            assert_eq!(failure.as_str().parse::<Failure>(), Ok(failure));
            assert_eq!(failure.to_string(), failure.as_str());
            // The stored word is the serialized one.
            assert_eq!(serde_json::to_value(failure).unwrap(), failure.as_str());
        }
        assert!("slip".parse::<Failure>().unwrap_err().contains("allowed: fall, explosion, error"));
    }

    fn measured() -> FeatureValues {
        [
            ("v_mean", Some(0.2)),
            ("tau_total", Some(3.0)),
            ("tau_mean", Some(0.6)),
            ("cop_distance", None),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }

    #[test]
    fn success_is_not_penalized() {
        let outcome = TrialOutcome::new(measured(), None, 20.0, PenaltyMode::Fixed);
        assert!(outcome.success);
        assert_eq!(outcome.penalized, outcome.features);
        assert_eq!(outcome.fall_time, None);
    }

    #[test]
    fn fixed_penalty_zeroes_speed_and_maxes_torque() {
        let fall = Some((Failure::Fall, 5.0, "torso low".to_string()));
        let outcome = TrialOutcome::new(measured(), fall, 20.0, PenaltyMode::Fixed);
        assert!(!outcome.success);
        assert_eq!(outcome.penalized["v_mean"], Some(0.0));
        assert_eq!(outcome.penalized["tau_total"], Some(99999.0));
        assert_eq!(outcome.penalized["tau_mean"], Some(99999.0));
        assert_eq!(outcome.penalized["cop_distance"], None);
        assert_eq!(outcome.features["v_mean"], Some(0.2), "measured values are kept");
    }

    #[test]
    fn time_scaled_penalty_follows_eq_5_9() {
        let fall = Some((Failure::Fall, 5.0, String::new()));
        let outcome = TrialOutcome::new(measured(), fall, 20.0, PenaltyMode::TimeScaled);
        assert_eq!(outcome.penalized["v_mean"], Some(-0.75));
        assert_eq!(outcome.penalized["tau_mean"], Some(0.6));
    }

    #[test]
    fn error_outcome_has_every_feature_null_and_worst_speed() {
        let outcome = TrialOutcome::error(
            "boom".into(),
            &["v_mean", "tau_mean"],
            20.0,
            PenaltyMode::TimeScaled,
        );
        assert_eq!(outcome.failure, Some(Failure::Error));
        assert_eq!(outcome.features["tau_mean"], None);
        assert_eq!(outcome.penalized["v_mean"], Some(-1.0));
        assert_eq!(outcome.reason.as_deref(), Some("boom"));
    }

    #[test]
    fn serialises_in_snake_case() {
        assert_eq!(serde_json::to_string(&Failure::Explosion).unwrap(), "\"explosion\"");
        let mode: PenaltyMode = serde_json::from_str("\"time_scaled\"").unwrap();
        assert_eq!(mode, PenaltyMode::TimeScaled);
        assert!(serde_json::from_str::<PenaltyMode>("\"linear\"").is_err());
    }
}
