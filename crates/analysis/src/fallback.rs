//! The cases where Algs. 5–8 cannot do what the thesis describes and do
//! something else instead (see the crate's "cases the thesis leaves open"),
//! as data, so that every report can say when one happened.

use std::fmt;

use crate::{IdSolution, IdentificationOptions, IdentifiedContext, Selection, SensitivityData};

/// One fallback taken by SELECT_ID_SOLUTION, IDENTIFY_CONTEXT or SELECT_SOLUTION.
#[derive(Debug, Clone, PartialEq)]
pub enum Fallback {
    /// Alg. 5: no success count ≥ c_s had a solution with d/d_max ≥ c_d, so
    /// x_id is the most dispersed of the most successful solutions.
    IdCutOffs { min_successes: usize, dispersion_ratio: f64, successes: usize, ratio: f64 },
    /// Alg. 7: x_id's trial in the unknown context ended as none of its D_s
    /// rows did (`walked`: it walked there), so b_new was compared with all
    /// of them.
    OutcomeUnmatched { walked: bool },
    /// Alg. 7: b_new does not define these identification features; the
    /// distances leave them out.
    Unobserved(Vec<String>),
    /// Alg. 7: some compared rows of B_id do not define these features; each
    /// such difference counts as the whole normalized range.
    Undefined(Vec<String>),
    /// Alg. 8: no candidate walked at the context chosen at, so the choice
    /// was made among falls.
    AmongFalls,
    /// Alg. 8: no remaining candidate defines the feature, so its stage
    /// kept every row.
    StageSkipped(String),
    /// Alg. 8: the best value of the feature was negative, so its bound was
    /// mirrored.
    Mirrored(String),
    /// Between the samples: no identification feature of x_id could be
    /// fitted, so θ_id (Alg. 7's) was used.
    NotFitted,
    /// Between the samples: the contexts are points of several variables,
    /// with no curve of θ to fit, so θ_id (Alg. 7's) was used.
    PointContexts,
    /// Transferability: no row at θ reached the margin, so the rows of the
    /// highest margin were the candidates.
    MarginRelaxed { margin: f64, highest: f64 },
}

impl Fallback {
    /// The thesis's algorithm the fallback belongs to (`Alg. 5`, `Alg. 7`,
    /// `Alg. 8`), or the approach beyond it (`between`, `robust`).
    pub fn algorithm(&self) -> &'static str {
        match self {
            Fallback::IdCutOffs { .. } => "Alg. 5",
            Fallback::OutcomeUnmatched { .. }
            | Fallback::Unobserved(_)
            | Fallback::Undefined(_) => "Alg. 7",
            Fallback::AmongFalls | Fallback::StageSkipped(_) | Fallback::Mirrored(_) => "Alg. 8",
            Fallback::NotFitted | Fallback::PointContexts => "between",
            Fallback::MarginRelaxed { .. } => "robust",
        }
    }
}

impl fmt::Display for Fallback {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fallback::IdCutOffs { min_successes, dispersion_ratio, successes, ratio } => write!(
                f,
                "no solution had ≥ c_s = {min_successes} successes with d/d_max ≥ c_d = {dispersion_ratio}: \
                 x_id is the most dispersed of the most successful ({successes} successes, d/d_max = {ratio:.2})"
            ),
            Fallback::OutcomeUnmatched { walked } => {
                let (there, in_d_s) =
                    if *walked { ("walked", "fell in every") } else { ("fell", "walked in every") };
                write!(
                    f,
                    "x_id {there} in the unknown context but {in_d_s} context of D_s: b_new was \
                     compared with all its rows, not only those of the same outcome"
                )
            }
            Fallback::Unobserved(features) => write!(
                f,
                "b_new does not define {}: the distances leave it out",
                features.join(", ")
            ),
            Fallback::Undefined(features) => write!(
                f,
                "some of x_id's D_s rows do not define {}: each such difference counts as 1, the whole normalized range",
                features.join(", ")
            ),
            Fallback::AmongFalls => f.write_str(
                "no candidate walked at the context chosen at: the choice was made among falls",
            ),
            Fallback::StageSkipped(feature) => {
                write!(f, "no remaining candidate defines {feature}: its stage was skipped")
            }
            Fallback::Mirrored(feature) => write!(
                f,
                "the best {feature} was negative: its bound was mirrored, so that the best row passes"
            ),
            Fallback::NotFitted => f.write_str(
                "no identification feature of x_id had enough samples to fit: θ_id of Alg. 7 was used",
            ),
            Fallback::PointContexts => f.write_str(
                "the contexts are points of several variables, with no curve of θ to fit: θ_id of Alg. 7 was used",
            ),
            Fallback::MarginRelaxed { margin, highest } => write!(
                f,
                "no row reached the margin {margin}: the candidates were those of the highest margin, {highest:.2}"
            ),
        }
    }
}

impl IdSolution {
    /// Alg. 5's fallback, if it was taken under `options`.
    pub fn fallbacks(&self, options: &IdentificationOptions) -> Vec<Fallback> {
        if !self.fallback {
            return Vec::new();
        }
        vec![Fallback::IdCutOffs {
            min_successes: options.min_successes,
            dispersion_ratio: options.dispersion_ratio,
            successes: self.successes,
            ratio: self.ratio,
        }]
    }
}

impl IdentifiedContext {
    /// Alg. 7's fallbacks; `walked`: the outcome of x_id's trial.
    pub fn fallbacks(&self, data: &SensitivityData, walked: bool) -> Vec<Fallback> {
        let names = |features: &[usize]| {
            features.iter().map(|&f| data.feature_names()[f].clone()).collect()
        };
        let mut fallbacks = Vec::new();
        if !self.outcome_matched {
            fallbacks.push(Fallback::OutcomeUnmatched { walked });
        }
        if !self.unobserved.is_empty() {
            fallbacks.push(Fallback::Unobserved(names(&self.unobserved)));
        }
        if !self.undefined.is_empty() {
            fallbacks.push(Fallback::Undefined(names(&self.undefined)));
        }
        fallbacks
    }
}

impl Selection {
    /// Alg. 8's fallbacks, in hierarchy order.
    pub fn fallbacks(&self) -> Vec<Fallback> {
        let mut fallbacks = Vec::new();
        if self.among_falls {
            fallbacks.push(Fallback::AmongFalls);
        }
        for stage in &self.stages {
            if stage.skipped {
                fallbacks.push(Fallback::StageSkipped(stage.feature.clone()));
            }
            if stage.mirrored {
                fallbacks.push(Fallback::Mirrored(stage.feature.clone()));
            }
        }
        fallbacks
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;
    use crate::{
        ContextKey, Normalization, Observation, Requirements, identify_context, select_at_context,
        select_id_solution,
    };

    #[test]
    fn every_fallback_of_one_adaptation_is_reported() {
        // Two solutions over three contexts: solution 0 falls at 2, solution 1
        // walks only at 0; cop_distance is undefined at solution 0's context 1.
        let rows = vec![
            row(0, 0.0, true, &[("v_mean", Some(-0.1)), ("cop_distance", Some(0.2))]),
            row(0, 1.0, true, &[("v_mean", Some(-0.2)), ("cop_distance", None)]),
            row(0, 2.0, false, &[("v_mean", Some(-0.9)), ("cop_distance", Some(0.1))]),
            row(1, 0.0, true, &[("v_mean", Some(0.3)), ("cop_distance", Some(0.3))]),
            row(1, 1.0, false, &[("v_mean", Some(-0.5)), ("cop_distance", Some(0.4))]),
            row(1, 2.0, false, &[("v_mean", Some(-0.6)), ("cop_distance", Some(0.5))]),
        ];
        let data =
            SensitivityData::new(vec!["v_mean".into(), "cop_distance".into()], rows).unwrap();
        let norm = Normalization::of(&data);
        let options = IdentificationOptions::friction(); // c_s = 5 > 3 contexts
        let id = select_id_solution(&data, &norm, &options).unwrap();
        let fallbacks = id.fallbacks(&options);
        assert_eq!(
            fallbacks,
            [Fallback::IdCutOffs {
                min_successes: 5,
                dispersion_ratio: 0.8,
                successes: 2,
                ratio: 1.0
            }]
        );
        assert_eq!(fallbacks[0].algorithm(), "Alg. 5");
        assert!(fallbacks[0].to_string().contains("c_s = 5"), "{}", fallbacks[0]);

        // x_id (solution 0) walks in the unknown context, without cop_distance:
        // compared with its walks on v_mean alone, which both define.
        let walked =
            Observation { success: true, features: [("v_mean".to_string(), Some(-0.15))].into() };
        let found = identify_context(&data, &norm, &id, &walked).unwrap();
        assert_eq!(
            found.fallbacks(&data, true),
            [Fallback::Unobserved(vec!["cop_distance".into()])]
        );
        // It falls: its one fall in D_s, which defines both features, is the
        // only candidate; nothing to fall back on.
        let fell = Observation {
            success: false,
            features: [("v_mean".into(), Some(-0.9)), ("cop_distance".into(), Some(0.1))].into(),
        };
        assert!(
            identify_context(&data, &norm, &id, &fell).unwrap().fallbacks(&data, false).is_empty()
        );

        // An x_id that walked in every context of D_s falls in the unknown one.
        let walker = SensitivityData::new(
            vec!["v_mean".into()],
            vec![
                row(0, 0.0, true, &[("v_mean", Some(0.1))]),
                row(0, 1.0, true, &[("v_mean", Some(0.2))]),
            ],
        )
        .unwrap();
        let norm = Normalization::of(&walker);
        let id = select_id_solution(&walker, &norm, &options).unwrap();
        let down = Observation { success: false, features: [("v_mean".into(), Some(-0.7))].into() };
        let found = identify_context(&walker, &norm, &id, &down).unwrap();
        assert_eq!(found.fallbacks(&walker, false), [Fallback::OutcomeUnmatched { walked: false }]);

        // Alg. 8 at context 2, where both fell, by a hierarchy whose second
        // feature is undefined once and whose first is negative.
        let speed_first =
            Requirements::new(vec!["v_mean".into(), "cop_distance".into()], vec![0.5, 0.5])
                .unwrap();
        let at2 = select_at_context(&data, ContextKey::new(2.0), &speed_first).unwrap();
        assert_eq!(at2.fallbacks(), [Fallback::AmongFalls, Fallback::Mirrored("v_mean".into())]);
        let all_algs: Vec<&str> = at2.fallbacks().iter().map(Fallback::algorithm).collect();
        assert_eq!(all_algs, ["Alg. 8", "Alg. 8"]);
        // At context 1 only solution 0 walked, and it lacks cop_distance.
        let at1 = select_at_context(&data, ContextKey::new(1.0), &speed_first).unwrap();
        assert_eq!(
            at1.fallbacks(),
            [Fallback::Mirrored("v_mean".into()), Fallback::StageSkipped("cop_distance".into())]
        );
    }
}
