//! Per-generation statistics of an exploration (the thesis's Figs. 5.3–5.5):
//! max, mean and min of each feature over the generation's successful trials,
//! and how many trials failed, by kind.

use std::collections::BTreeMap;

use features::{Failure, TrialOutcome};

/// Summary of one feature over the successful trials where it is defined.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureStats {
    /// Trials that contributed (successful, feature defined).
    pub n: usize,
    pub min: Option<f64>,
    pub mean: Option<f64>,
    pub max: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct GenerationStats {
    pub trials: usize,
    pub successes: usize,
    pub falls: usize,
    pub explosions: usize,
    pub errors: usize,
    /// Every feature any trial of the generation reported.
    pub features: BTreeMap<String, FeatureStats>,
}

impl GenerationStats {
    pub fn failures(&self) -> usize {
        self.trials - self.successes
    }

    /// Statistics of one generation's outcomes (in trial order, so the sums
    /// and hence the means are reproducible to the bit).
    pub fn of<'a>(outcomes: impl IntoIterator<Item = &'a TrialOutcome>) -> Self {
        let mut stats = GenerationStats {
            trials: 0,
            successes: 0,
            falls: 0,
            explosions: 0,
            errors: 0,
            features: BTreeMap::new(),
        };
        let mut sums: BTreeMap<String, f64> = BTreeMap::new();
        for outcome in outcomes {
            stats.trials += 1;
            match outcome.failure {
                None => stats.successes += 1,
                Some(Failure::Fall) => stats.falls += 1,
                Some(Failure::Explosion) => stats.explosions += 1,
                Some(Failure::Error) => stats.errors += 1,
            }
            for (name, value) in &outcome.features {
                let entry = stats.features.entry(name.clone()).or_insert(FeatureStats {
                    n: 0,
                    min: None,
                    mean: None,
                    max: None,
                });
                let Some(value) = value.filter(|v| outcome.success && v.is_finite()) else {
                    continue;
                };
                entry.n += 1;
                entry.min = Some(entry.min.map_or(value, |m| m.min(value)));
                entry.max = Some(entry.max.map_or(value, |m| m.max(value)));
                *sums.entry(name.clone()).or_insert(0.0) += value;
            }
        }
        for (name, sum) in sums {
            let entry = stats.features.get_mut(&name).expect("summed features are recorded");
            entry.mean = Some(sum / entry.n as f64);
        }
        stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use features::PenaltyMode;

    fn outcome(v: Option<f64>, failure: Option<Failure>) -> TrialOutcome {
        let features = [("v_mean".to_owned(), v), ("cop_distance".to_owned(), Some(1.0))].into();
        TrialOutcome::new(
            features,
            failure.map(|kind| (kind, 1.0, String::new())),
            2.0,
            PenaltyMode::TimeScaled,
        )
    }

    #[test]
    fn counts_failures_by_kind_and_summarises_successes_only() {
        let outcomes = [
            outcome(Some(0.1), None),
            outcome(Some(0.3), None),
            outcome(None, None),
            outcome(Some(5.0), Some(Failure::Fall)),
            outcome(Some(5.0), Some(Failure::Explosion)),
            outcome(Some(5.0), Some(Failure::Fall)),
        ];
        let stats = GenerationStats::of(&outcomes);
        assert_eq!((stats.trials, stats.successes, stats.failures()), (6, 3, 3));
        assert_eq!((stats.falls, stats.explosions, stats.errors), (2, 1, 0));
        let v = &stats.features["v_mean"];
        assert_eq!((v.n, v.min, v.max), (2, Some(0.1), Some(0.3)));
        assert!((v.mean.unwrap() - 0.2).abs() < 1e-15);
        assert_eq!(stats.features["cop_distance"].n, 3);
    }

    #[test]
    fn a_generation_without_successes_has_undefined_statistics() {
        let stats = GenerationStats::of(&[outcome(Some(1.0), Some(Failure::Fall))]);
        assert_eq!(
            stats.features["v_mean"],
            FeatureStats { n: 0, min: None, mean: None, max: None }
        );
    }
}
