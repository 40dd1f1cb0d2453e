//! The dispersion index D = σ²/μ (Alg. 5) of each solution's features over
//! the contexts where it walked, and its number of successes.

use serde::{Deserialize, Serialize};

use crate::{Normalization, SensitivityData};

/// Which values the dispersion index is computed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IdentificationMode {
    /// The thesis: σ²/|μ| of the raw feature values, summed over features.
    /// Raw values mix units, so features with large magnitudes (torques)
    /// dominate the sum, and a mean near zero (v_mean) inflates its term.
    #[default]
    Thesis,
    /// σ²/μ of min–max normalized values (eq. 6.5), summed over features.
    /// Scale-free: for values in [0, 1], σ² ≤ μ(1 − μ), so each feature's
    /// term lies in [0, 1] and no feature dominates by its unit.
    Normalized,
}

/// Per-solution summary used by SELECT_ID_SOLUTION.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolutionScore {
    pub solution: usize,
    /// Contexts of Θ_s where the solution walked without falling.
    pub successes: usize,
    /// Σ over features of σ²/μ over those contexts (larger = features vary
    /// more across contexts = contexts easier to tell apart).
    pub dispersion: f64,
}

/// Streaming mean and variance (Welford), so one pass over a solution's rows
/// suffices and large magnitudes do not lose precision.
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    count: usize,
    mean: f64,
    m2: f64,
    max_abs: f64,
}

impl Moments {
    fn add(&mut self, x: f64) {
        self.count += 1;
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
        self.max_abs = self.max_abs.max(x.abs());
    }

    /// σ²/|μ| with the population variance σ² (the contexts are the whole
    /// population of interest, not a sample).
    ///
    /// Open cases, decided here:
    /// - fewer than two values: 0 (no spread can be seen);
    /// - μ < 0 (v_mean of a robot walking backwards): |μ|, so that the index
    ///   still grows with the spread instead of changing sign;
    /// - μ = 0 up to rounding (|μ| ≤ ε·max|b|): 0, since the index is
    ///   undefined there, and letting it blow up would crown whichever
    ///   solution happens to average near zero.
    fn dispersion(&self) -> f64 {
        if self.count < 2 || self.mean.abs() <= f64::EPSILON * self.max_abs {
            return 0.0;
        }
        (self.m2 / self.count as f64) / self.mean.abs()
    }
}

/// The score of every solution of D_s, ascending by solution id.
///
/// O(rows × features): each solution's rows are contiguous in `data`.
/// Undefined values (`None`) are skipped; a feature's term uses the
/// contexts where the solution walked and the feature is defined. The sum
/// is over `features` (indices in `data`), the identification features.
pub fn solution_scores(
    data: &SensitivityData,
    norm: &Normalization,
    mode: IdentificationMode,
    features: &[usize],
) -> Vec<SolutionScore> {
    data.solutions()
        .map(|(solution, rows)| {
            let walked: Vec<usize> = rows.filter(|&r| data.rows()[r].success).collect();
            let dispersion = features
                .iter()
                .map(|&f| {
                    let mut moments = Moments::default();
                    for value in walked.iter().filter_map(|&r| data.value(r, f)) {
                        let value = match mode {
                            IdentificationMode::Thesis => Some(value),
                            IdentificationMode::Normalized => norm.normalize(f, value),
                        };
                        moments.add(value.expect("a defined value has a range"));
                    }
                    moments.dispersion()
                })
                .sum();
            SolutionScore { solution, successes: walked.len(), dispersion }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;

    fn moments(values: &[f64]) -> Moments {
        let mut m = Moments::default();
        values.iter().for_each(|&v| m.add(v));
        m
    }

    #[test]
    fn index_is_population_variance_over_absolute_mean() {
        // mean 2, population variance 2/3.
        assert!((moments(&[1.0, 2.0, 3.0]).dispersion() - 1.0 / 3.0).abs() < 1e-12);
        // Negative mean: same spread, same index.
        assert!((moments(&[-1.0, -2.0, -3.0]).dispersion() - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(moments(&[-1.0, 1.0]).dispersion(), 0.0, "zero mean gives 0, not infinity");
        assert_eq!(moments(&[5.0]).dispersion(), 0.0, "one value shows no spread");
        assert_eq!(moments(&[]).dispersion(), 0.0);
    }

    #[test]
    fn scores_use_only_successful_defined_values() {
        let rows = vec![
            row(0, 0.0, true, &[("v_mean", Some(1.0)), ("tau_mean", Some(10.0))]),
            row(0, 1.0, true, &[("v_mean", Some(3.0)), ("tau_mean", None)]),
            row(0, 2.0, false, &[("v_mean", Some(100.0)), ("tau_mean", Some(50.0))]),
            row(1, 0.0, false, &[("v_mean", Some(1.0))]),
        ];
        let data = SensitivityData::new(vec!["v_mean".into(), "tau_mean".into()], rows).unwrap();
        let norm = Normalization::of(&data);
        let scores = solution_scores(&data, &norm, IdentificationMode::Thesis, &[0, 1]);
        // Solution 0: v_mean {1, 3} → 1/2; tau_mean {10} → 0; the fall is ignored.
        assert_eq!(scores[0], SolutionScore { solution: 0, successes: 2, dispersion: 0.5 });
        assert_eq!(scores[1], SolutionScore { solution: 1, successes: 0, dispersion: 0.0 });
    }

    #[test]
    fn normalized_mode_is_scale_free() {
        // Two solutions with the same relative spread; in the thesis mode the
        // one whose feature has a larger unit scale wins, normalized it
        // does not.
        let rows = vec![
            row(0, 0.0, true, &[("v_mean", Some(0.1)), ("tau_total", Some(1000.0))]),
            row(0, 1.0, true, &[("v_mean", Some(0.3)), ("tau_total", Some(1000.0))]),
            row(1, 0.0, true, &[("v_mean", Some(0.2)), ("tau_total", Some(1000.0))]),
            row(1, 1.0, true, &[("v_mean", Some(0.2)), ("tau_total", Some(3000.0))]),
        ];
        let data = SensitivityData::new(vec!["v_mean".into(), "tau_total".into()], rows).unwrap();
        let norm = Normalization::of(&data);
        let thesis = solution_scores(&data, &norm, IdentificationMode::Thesis, &[0, 1]);
        assert!(thesis[1].dispersion > 100.0 * thesis[0].dispersion, "{thesis:?}");
        let normalized = solution_scores(&data, &norm, IdentificationMode::Normalized, &[0, 1]);
        // v_mean normalized {0, 1} and tau_total {0, 1}: each σ²/μ = 0.25/0.5.
        assert!((normalized[0].dispersion - 0.5).abs() < 1e-12, "{normalized:?}");
        assert!((normalized[1].dispersion - 0.5).abs() < 1e-12, "{normalized:?}");
    }
}
