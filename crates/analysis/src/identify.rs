//! IDENTIFY_CONTEXT (Alg. 7): the context of Θ_s whose B_id row is nearest to
//! what x_id measured in the unknown context.

use features::FeatureValues;
use serde::{Deserialize, Serialize};

use crate::{AnalysisError, ContextKey, IdSolution, Normalization, SensitivityData};

/// What a trial in the unknown context observed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    /// True when the robot walked the whole trial without falling.
    pub success: bool,
    /// b_new, as measured; features D_s does not have are ignored.
    pub features: FeatureValues,
}

/// θ_id and the evidence for it.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifiedContext {
    /// θ_id.
    pub context: ContextKey,
    /// The B_id row (row index of D_s) nearest to b_new.
    pub row: usize,
    /// Its Euclidean distance to b_new in normalized feature space.
    pub distance: f64,
    /// True when the candidate rows had the same outcome (walked or fell)
    /// as the identification trial; false when none did and every B_id row
    /// was compared.
    pub outcome_matched: bool,
    /// Identification features (indices in D_s) that b_new does not define:
    /// left out of every distance.
    pub unobserved: Vec<usize>,
    /// Compared features that some compared row of B_id does not define:
    /// each such difference counts as the whole normalized range (1).
    pub undefined: Vec<usize>,
}

/// IDENTIFY_CONTEXT: θ_id = the context of the B_id row nearest to b_new.
///
/// Open cases, decided here:
/// - The outcome is evidence: the simulator is deterministic, so if x_id
///   walked in the unknown context, the contexts where it fell in D_s are
///   unlikely, and vice versa. Only B_id rows with the same outcome are
///   compared; if there are none (x_id fell, but never fell in D_s), all are.
/// - The features compared are x_id's identification features
///   ([`IdSolution::features`]) that b_new defines; the same set for every
///   row, so distances stay comparable. A row that lacks one of them counts a
///   difference of 1, the whole normalized range.
/// - Ties go to the smaller context.
pub fn identify_context(
    data: &SensitivityData,
    norm: &Normalization,
    id: &IdSolution,
    observation: &Observation,
) -> Result<IdentifiedContext, AnalysisError> {
    let (observed, unobserved) = observed_features(data, norm, &id.features, observation)?;
    let same_outcome = id.rows.clone().filter(|&r| data.rows()[r].success == observation.success);
    let outcome_matched = same_outcome.clone().next().is_some();
    let candidates: Vec<usize> =
        if outcome_matched { same_outcome.collect() } else { id.rows.clone().collect() };

    let distance = |r: usize| row_distance(data, norm, &observed, r);
    let undefined = observed
        .iter()
        .map(|&(f, _)| f)
        .filter(|&f| candidates.iter().any(|&r| data.value(r, f).is_none()))
        .collect();
    // B_id rows are sorted by context and `min_by` keeps the first of equal
    // minima, so ties go to the smallest context.
    let (row, distance) = candidates
        .into_iter()
        .map(|r| (r, distance(r)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or(AnalysisError::UnknownSolution(id.solution))?;
    Ok(IdentifiedContext {
        context: data.rows()[row].context,
        row,
        distance,
        outcome_matched,
        unobserved,
        undefined,
    })
}

/// The features b_new defines, normalized ((index in D_s, b)), and those it does not.
type Observed = (Vec<(usize, f64)>, Vec<usize>);

/// The features of `features` that b_new defines, normalized ((index, b)),
/// and those it does not; an error when it defines none.
pub(crate) fn observed_features(
    data: &SensitivityData,
    norm: &Normalization,
    features: &[usize],
    observation: &Observation,
) -> Result<Observed, AnalysisError> {
    let (mut observed, mut unobserved) = (Vec::new(), Vec::new());
    for &f in features {
        let value = observation.features.get(&data.feature_names()[f]).copied().flatten();
        match value.and_then(|v| norm.normalize(f, v)) {
            Some(b) => observed.push((f, b)),
            None => unobserved.push(f),
        }
    }
    if observed.is_empty() {
        let names: Vec<&str> = features.iter().map(|&f| data.feature_names()[f].as_str()).collect();
        return Err(AnalysisError::NoObservedFeatures { allowed: names.join(", ") });
    }
    Ok((observed, unobserved))
}

/// The Euclidean distance of row `row` to the observed (normalized) values;
/// a feature the row does not define counts the whole normalized range (1).
pub(crate) fn row_distance(
    data: &SensitivityData,
    norm: &Normalization,
    observed: &[(usize, f64)],
    row: usize,
) -> f64 {
    observed
        .iter()
        .map(|&(f, b)| match data.value(row, f).and_then(|v| norm.normalize(f, v)) {
            Some(v) => (v - b) * (v - b),
            None => 1.0,
        })
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;
    use crate::{IdentificationOptions, select_id_solution};

    /// x_id = solution 0 over contexts 0..4; v_mean in [0, 1], tau_mean in
    /// [0, 100], so raw distances would be ruled by tau_mean.
    fn data() -> SensitivityData {
        let rows = vec![
            row(0, 0.0, true, &[("v_mean", Some(0.0)), ("tau_mean", Some(50.0))]),
            row(0, 1.0, true, &[("v_mean", Some(0.5)), ("tau_mean", Some(0.0))]),
            row(0, 2.0, true, &[("v_mean", Some(1.0)), ("tau_mean", Some(60.0))]),
            row(0, 3.0, false, &[("v_mean", Some(0.9)), ("tau_mean", Some(100.0))]),
            row(0, 4.0, true, &[("v_mean", None), ("tau_mean", Some(100.0))]),
        ];
        SensitivityData::new(vec!["v_mean".into(), "tau_mean".into()], rows).unwrap()
    }

    fn observe(success: bool, v: Option<f64>, tau: Option<f64>) -> Observation {
        let features = [("v_mean", v), ("tau_mean", tau), ("fr_left", Some(0.3))]
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect();
        Observation { success, features }
    }

    fn identify(observation: &Observation) -> Result<IdentifiedContext, AnalysisError> {
        let data = data();
        let norm = Normalization::of(&data);
        let options =
            IdentificationOptions { min_successes: 1, ..IdentificationOptions::friction() };
        let id = select_id_solution(&data, &norm, &options).unwrap();
        identify_context(&data, &norm, &id, observation)
    }

    #[test]
    fn nearest_in_normalized_space() {
        // Raw: nearest to (0.9, 55) would be context 0 (Δτ = 5, Δv = 0.9) or 2.
        // Normalized: (0.9, 0.55) vs c0 (0, 0.5) → 0.90; c2 (1, 0.6) → 0.11.
        let id = identify(&observe(true, Some(0.9), Some(55.0))).unwrap();
        assert_eq!((id.context, id.outcome_matched), (ContextKey::new(2.0), true));
        assert!((id.distance - (0.1f64.powi(2) + 0.05f64.powi(2)).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn only_the_identification_features_are_compared() {
        let data = data();
        let norm = Normalization::of(&data);
        let options = IdentificationOptions {
            min_successes: 1,
            features: Some(vec!["tau_mean".into()]),
            ..IdentificationOptions::friction()
        };
        let id = select_id_solution(&data, &norm, &options).unwrap();
        // On tau_mean alone, 0.52 is nearest to c0 (0.5); v_mean (0.9, near
        // c2's 1.0), which would make it c2, is not looked at.
        let found = identify_context(&data, &norm, &id, &observe(true, Some(0.9), Some(52.0)));
        assert_eq!(found.unwrap().context, ContextKey::new(0.0));
        assert_eq!(
            identify(&observe(true, Some(0.9), Some(52.0))).unwrap().context,
            ContextKey::new(2.0)
        );
        let none = identify_context(&data, &norm, &id, &observe(true, Some(0.9), None));
        assert_eq!(none, Err(AnalysisError::NoObservedFeatures { allowed: "tau_mean".into() }));
    }

    #[test]
    fn a_fall_is_compared_with_the_contexts_where_x_id_fell() {
        // (0.9, 1.0) matches the fallen context 3 exactly; a success would
        // never be matched to it.
        assert_eq!(
            identify(&observe(false, Some(0.9), Some(100.0))).unwrap().context,
            ContextKey::new(3.0)
        );
        assert_eq!(
            identify(&observe(true, Some(0.9), Some(100.0))).unwrap().context,
            ContextKey::new(2.0)
        );
    }

    #[test]
    fn a_fall_where_x_id_never_fell_compares_all_rows() {
        let rows = vec![
            row(0, 0.0, true, &[("v_mean", Some(0.0))]),
            row(0, 1.0, true, &[("v_mean", Some(1.0))]),
        ];
        let data = SensitivityData::new(vec!["v_mean".into()], rows).unwrap();
        let norm = Normalization::of(&data);
        let id = select_id_solution(&data, &norm, &IdentificationOptions::friction()).unwrap();
        let found = identify_context(&data, &norm, &id, &observe(false, Some(0.8), None)).unwrap();
        assert_eq!((found.context, found.outcome_matched), (ContextKey::new(1.0), false));
    }

    #[test]
    fn missing_values_cost_the_whole_range_and_unobserved_features_are_skipped() {
        // Only tau_mean observed (1.0 normalized): c4 (tau 100, v_mean None)
        // is at distance 0 since v_mean is not compared at all.
        assert_eq!(
            identify(&observe(true, None, Some(100.0))).unwrap().context,
            ContextKey::new(4.0)
        );
        let only_tau = identify(&observe(true, None, Some(100.0))).unwrap();
        assert_eq!((only_tau.unobserved, only_tau.undefined), (vec![0], vec![]));
        // v_mean observed too: c4 pays 1 for its missing v_mean, c2 wins.
        let both = identify(&observe(true, Some(0.5), Some(100.0))).unwrap();
        assert_eq!(
            (both.context, both.unobserved, both.undefined),
            (ContextKey::new(2.0), vec![], vec![0])
        );
        let none = identify(&observe(true, None, None)).unwrap_err();
        assert_eq!(none, AnalysisError::NoObservedFeatures { allowed: "v_mean, tau_mean".into() });
    }

    #[test]
    fn ties_go_to_the_smaller_context() {
        // v_mean 0.25 is equally far from c0 (0.0) and c1 (0.5) on v_mean;
        // tau_mean 25 is equally far from c0 (50) and c1 (0).
        assert_eq!(
            identify(&observe(true, Some(0.25), Some(25.0))).unwrap().context,
            ContextKey::new(0.0)
        );
    }
}
