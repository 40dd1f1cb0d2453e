//! SELECT_ID_SOLUTION (Algs. 5–6): the solution x_id whose trial in the
//! unknown context will be used to identify that context.

use std::collections::BTreeMap;
use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::dispersion::{SolutionScore, solution_scores};
use crate::{AnalysisError, IdentificationMode, Normalization, Row, SensitivityData};

/// The cut-offs of Alg. 6, the dispersion variant, and the features that
/// identify.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentificationOptions {
    /// c_s: the fewest successes an identification solution may have before
    /// the walk gives up and takes the best of the highest success count.
    pub min_successes: usize,
    /// c_d in [0, 1]: the smallest d/d_max accepted.
    pub dispersion_ratio: f64,
    #[serde(default)]
    pub mode: IdentificationMode,
    /// The features of D_s whose dispersion chooses x_id (Algs. 5–6) and
    /// whose distance identifies θ_id (Alg. 7): the thesis's are the
    /// exploration's objectives (7.3.1). `None`: every feature of D_s.
    /// Selection (Alg. 8) reads the requirements' features, whatever these.
    #[serde(default)]
    pub features: Option<Vec<String>>,
}

impl IdentificationOptions {
    /// The thesis's cut-offs for the friction study: c_s = 5, c_d = 0.8.
    pub fn friction() -> Self {
        IdentificationOptions {
            min_successes: 5,
            dispersion_ratio: 0.8,
            mode: IdentificationMode::Thesis,
            features: None,
        }
    }

    /// The thesis's cut-offs for the slope study: c_s = 10, c_d = 0.7.
    pub fn slope() -> Self {
        IdentificationOptions {
            min_successes: 10,
            dispersion_ratio: 0.7,
            mode: IdentificationMode::Thesis,
            features: None,
        }
    }

    pub fn validate(&self) -> Result<(), AnalysisError> {
        if (0.0..=1.0).contains(&self.dispersion_ratio) {
            Ok(())
        } else {
            Err(AnalysisError::DispersionRatio(self.dispersion_ratio))
        }
    }

    /// The identification features' indices in `data`, in the order given
    /// (every feature of `data` for `None`).
    pub fn feature_indices(&self, data: &SensitivityData) -> Result<Vec<usize>, AnalysisError> {
        let Some(names) = &self.features else {
            return Ok((0..data.feature_names().len()).collect());
        };
        if names.is_empty() {
            return Err(AnalysisError::NoIdentificationFeatures);
        }
        let mut indices = Vec::with_capacity(names.len());
        for name in names {
            let index = data.feature_index(name).ok_or_else(|| {
                AnalysisError::UnknownIdentificationFeature {
                    feature: name.clone(),
                    allowed: data.allowed_features(),
                }
            })?;
            if indices.contains(&index) {
                return Err(AnalysisError::DuplicateIdentificationFeature(name.clone()));
            }
            indices.push(index);
        }
        Ok(indices)
    }
}

/// x_id and its rows B_id.
#[derive(Debug, Clone, PartialEq)]
pub struct IdSolution {
    /// The solution id of x_id.
    pub solution: usize,
    pub successes: usize,
    pub dispersion: f64,
    /// d/d_max (1 when every dispersion is 0).
    pub ratio: f64,
    /// True when no success count ≥ c_s reached the ratio c_d, and x_id is
    /// the most dispersed solution of the highest success count instead.
    pub fallback: bool,
    /// B_id: x_id's rows of D_s (one per tested context), as row indices.
    pub rows: Range<usize>,
    /// The identification features (indices in D_s) that chose it, and
    /// that IDENTIFY_CONTEXT compares.
    pub features: Vec<usize>,
}

impl IdSolution {
    /// B_id: x_id's features (and outcome) in every context of Θ_s.
    pub fn b_id<'a>(&self, data: &'a SensitivityData) -> &'a [Row] {
        &data.rows()[self.rows.clone()]
    }
}

/// SELECT_ID_SOLUTION.
///
/// A good identification solution walks in many contexts (so its trial in
/// the unknown one is likely to succeed) and has features that *vary* across
/// contexts (so the contexts can be told apart): a larger dispersion is
/// better. For each number of successes k, the most dispersed solution is
/// the candidate; walking k down from the highest, the first candidate with
/// d/d_max ≥ c_d is taken; once k < c_s, the candidate of the highest k is.
///
/// d_max is the largest dispersion over *all* solutions, including those
/// with fewer than c_s successes. (Were it the largest over k ≥ c_s only,
/// the walk would always stop at or before that maximum and Alg. 6's
/// fallback could never happen.) Ties in dispersion go to the smaller
/// solution id. Solutions that never walked cannot be x_id.
pub fn select_id_solution(
    data: &SensitivityData,
    norm: &Normalization,
    options: &IdentificationOptions,
) -> Result<IdSolution, AnalysisError> {
    options.validate()?;
    let features = options.feature_indices(data)?;
    // The best (most dispersed) solution per number of successes.
    let mut best: BTreeMap<usize, SolutionScore> = BTreeMap::new();
    let scores = solution_scores(data, norm, options.mode, &features);
    for score in scores.into_iter().filter(|s| s.successes > 0) {
        // Scores come in ascending solution id; replacing only on a strictly
        // larger dispersion keeps the smaller id on ties.
        let entry = best.entry(score.successes).or_insert(score);
        if score.dispersion > entry.dispersion {
            *entry = score;
        }
    }
    let d_max = best.values().map(|s| s.dispersion).fold(0.0, f64::max);
    let ratio = |score: &SolutionScore| if d_max > 0.0 { score.dispersion / d_max } else { 1.0 };

    let highest = *best.values().next_back().ok_or(AnalysisError::NoSuccessfulSolution)?;
    let accepted = best
        .values()
        .rev()
        .take_while(|s| s.successes >= options.min_successes)
        .find(|s| ratio(s) >= options.dispersion_ratio);
    let (chosen, fallback) = match accepted {
        Some(score) => (*score, false),
        None => (highest, true),
    };
    Ok(IdSolution {
        solution: chosen.solution,
        successes: chosen.successes,
        dispersion: chosen.dispersion,
        ratio: ratio(&chosen),
        fallback,
        rows: data.rows_of(chosen.solution)?,
        features,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;

    /// A dataset where solution `s` walks in `successes[s]` of 12 contexts
    /// (falling in the rest) with v_mean alternating mean ± `spread[s]`.
    fn dataset(successes: &[usize], spread: &[f64]) -> SensitivityData {
        let mut rows = Vec::new();
        for (s, (&k, &a)) in successes.iter().zip(spread).enumerate() {
            for c in 0..12 {
                let v = 1.0 + if c % 2 == 0 { a } else { -a };
                rows.push(row(s, c as f64, c < k, &[("v_mean", Some(v))]));
            }
        }
        SensitivityData::new(vec!["v_mean".into()], rows).unwrap()
    }

    fn select(data: &SensitivityData, c_s: usize, c_d: f64) -> IdSolution {
        let options = IdentificationOptions {
            min_successes: c_s,
            dispersion_ratio: c_d,
            ..IdentificationOptions::slope()
        };
        select_id_solution(data, &Normalization::of(data), &options).unwrap()
    }

    #[test]
    fn walks_down_success_counts_to_the_first_dispersed_enough() {
        // Dispersion = spread² (mean 1). By success count: 12 → 0.01 (s0),
        // 10 → 0.36 (s1), 8 → 0.64 (s2, best of s2/s3), 4 → 0.81 (s4).
        let data = dataset(&[12, 10, 8, 8, 4], &[0.1, 0.6, 0.8, 0.7, 0.9]);
        // d_max = 0.81 (s4, below c_s, still counts): 0.64/0.81 = 0.79.
        let id = select(&data, 5, 0.7);
        assert_eq!((id.solution, id.successes, id.fallback), (2, 8, false));
        assert!((id.ratio - 0.64 / 0.81).abs() < 1e-9);
        // Stricter c_d: no k ≥ 5 qualifies → the best of the highest k (s0).
        let id = select(&data, 5, 0.8);
        assert_eq!((id.solution, id.fallback), (0, true));
        // c_s lowered to 4: s4 (k = 4) now qualifies with ratio 1.
        assert_eq!(select(&data, 4, 0.8).solution, 4);
        // c_d = 0: the most successful solution at once.
        assert_eq!(select(&data, 5, 0.0).solution, 0);
    }

    #[test]
    fn larger_dispersion_is_preferred_within_a_success_count() {
        let data = dataset(&[12, 12, 12], &[0.2, 0.5, 0.3]);
        let id = select(&data, 5, 0.8);
        assert_eq!(id.solution, 1, "the most varying features identify best");
        assert_eq!(id.b_id(&data).len(), 12);
        assert!(id.b_id(&data).iter().all(|r| r.solution == 1));
    }

    #[test]
    fn ties_go_to_the_smaller_solution_id() {
        let data = dataset(&[12, 12, 12], &[0.5, 0.5, 0.5]);
        assert_eq!(select(&data, 5, 0.8).solution, 0);
        // All dispersions zero: ratio defined as 1, most successful first.
        let flat = dataset(&[10, 12, 12], &[0.0, 0.0, 0.0]);
        let id = select(&flat, 5, 0.8);
        assert_eq!((id.solution, id.ratio, id.fallback), (1, 1.0, false));
    }

    #[test]
    fn no_walking_solution_and_bad_cut_offs_are_errors() {
        let data = dataset(&[0, 0], &[0.1, 0.2]);
        let options = IdentificationOptions::friction();
        assert_eq!(
            select_id_solution(&data, &Normalization::of(&data), &options),
            Err(AnalysisError::NoSuccessfulSolution)
        );
        let bad = IdentificationOptions { dispersion_ratio: 1.5, ..options };
        assert_eq!(
            select_id_solution(&data, &Normalization::of(&data), &bad),
            Err(AnalysisError::DispersionRatio(1.5))
        );
    }

    #[test]
    fn only_the_identification_features_choose_x_id() {
        // Solution 0's v_mean varies most, solution 1's tau_mean.
        let mut rows = Vec::new();
        for c in 0..4 {
            let sign = if c % 2 == 0 { 1.0 } else { -1.0 };
            let (v0, t0, v1, t1) = (1.0 + 0.5 * sign, 10.0, 1.0 + 0.1 * sign, 10.0 + 2.0 * sign);
            rows.push(row(0, c as f64, true, &[("v_mean", Some(v0)), ("tau_mean", Some(t0))]));
            rows.push(row(1, c as f64, true, &[("v_mean", Some(v1)), ("tau_mean", Some(t1))]));
        }
        let data = SensitivityData::new(vec!["v_mean".into(), "tau_mean".into()], rows).unwrap();
        let norm = Normalization::of(&data);
        let with = |features: Option<&[&str]>| IdentificationOptions {
            min_successes: 1,
            features: features.map(|f| f.iter().map(|s| s.to_string()).collect()),
            ..IdentificationOptions::slope()
        };
        let id = |features| select_id_solution(&data, &norm, &with(features)).unwrap();
        // v_mean: 0.25/1 = 0.25 against 0.01; tau_mean: 0 against 4/10 = 0.4.
        assert_eq!((id(Some(&["v_mean"])).solution, id(Some(&["v_mean"])).features), (0, vec![0]));
        assert_eq!(
            (id(Some(&["tau_mean"])).solution, id(Some(&["tau_mean"])).features),
            (1, vec![1])
        );
        assert_eq!((id(None).solution, id(None).features), (1, vec![0, 1]), "0.25 < 0.41");
        let error = |features| select_id_solution(&data, &norm, &with(features)).unwrap_err();
        assert_eq!(
            error(Some(&["traj_mse"])),
            AnalysisError::UnknownIdentificationFeature {
                feature: "traj_mse".into(),
                allowed: "v_mean, tau_mean".into()
            }
        );
        assert_eq!(error(Some(&[])), AnalysisError::NoIdentificationFeatures);
        assert_eq!(
            error(Some(&["v_mean", "v_mean"])),
            AnalysisError::DuplicateIdentificationFeature("v_mean".into())
        );
    }

    #[test]
    fn options_deserialize_with_thesis_mode_by_default() {
        let options: IdentificationOptions =
            serde_json::from_str(r#"{"min_successes": 10, "dispersion_ratio": 0.7}"#).unwrap();
        assert_eq!(options, IdentificationOptions::slope());
        let normalized: IdentificationOptions = serde_json::from_str(
            r#"{"min_successes": 5, "dispersion_ratio": 0.8, "mode": "normalized"}"#,
        )
        .unwrap();
        assert_eq!(normalized.mode, IdentificationMode::Normalized);
        assert!(
            serde_json::from_str::<IdentificationOptions>(
                r#"{"min_successes": 5, "dispersion_ratio": 0.8, "c_x": 1}"#
            )
            .is_err()
        );
    }
}
