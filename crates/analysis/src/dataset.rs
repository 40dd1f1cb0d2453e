//! The sensitivity dataset D_s: every Pareto solution re-tested in every
//! context of Θ_s, as plain data with the indexes the algorithms need.

use std::ops::Range;

use features::{Direction, FeatureValues, feature_info};
use serde::{Deserialize, Serialize};

use crate::{AnalysisError, ContextKey};

/// One trial of D_s: a solution (parameter vector x, by id) in a context.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Id of the Pareto solution x.
    pub solution: usize,
    /// The tested context θ.
    pub context: ContextKey,
    /// True when the robot walked the whole trial without falling.
    pub success: bool,
    /// The measured features; a missing key or `None` means undefined.
    pub features: FeatureValues,
}

/// D_s, validated and indexed.
///
/// Rows are kept sorted by (solution, context), so that each solution's rows
/// are contiguous and every per-solution pass is one sweep over the rows.
/// Feature values are also stored in a dense row-major table, so that the
/// algorithms index by position rather than look names up in maps.
#[derive(Debug, Clone)]
pub struct SensitivityData {
    feature_names: Vec<String>,
    directions: Vec<Direction>,
    rows: Vec<Row>,
    values: Vec<Option<f64>>,
    solutions: Vec<(usize, Range<usize>)>,
    contexts: Vec<ContextKey>,
    by_context: Vec<Vec<usize>>,
}

impl SensitivityData {
    /// D_s over catalog features (their directions come from the catalog).
    pub fn new(feature_names: Vec<String>, rows: Vec<Row>) -> Result<Self, AnalysisError> {
        let features = feature_names
            .into_iter()
            .map(|name| match feature_info(&name) {
                Some(info) => Ok((name, info.direction)),
                None => Err(AnalysisError::UnknownDirection(name)),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::with_directions(features, rows)
    }

    /// D_s over features with the given directions (for features outside the
    /// catalog).
    pub fn with_directions(
        features: Vec<(String, Direction)>,
        mut rows: Vec<Row>,
    ) -> Result<Self, AnalysisError> {
        if features.is_empty() {
            return Err(AnalysisError::NoFeatures);
        }
        if rows.is_empty() {
            return Err(AnalysisError::EmptyDataset);
        }
        let (feature_names, directions): (Vec<String>, Vec<Direction>) =
            features.into_iter().unzip();
        for (i, name) in feature_names.iter().enumerate() {
            if feature_names[..i].contains(name) {
                return Err(AnalysisError::DuplicateFeature(name.clone()));
            }
        }
        rows.sort_by(|a, b| a.solution.cmp(&b.solution).then(a.context.cmp(&b.context)));

        let mut values = Vec::with_capacity(rows.len() * feature_names.len());
        let variables = rows.first().map_or(1, |r| r.context.values().len());
        for (i, row) in rows.iter().enumerate() {
            check_row(row, &feature_names)?;
            if row.context.values().len() != variables {
                return Err(AnalysisError::MixedVariables {
                    solution: row.solution,
                    context: row.context,
                    found: row.context.values().len(),
                    expected: variables,
                });
            }
            if i > 0 && rows[i - 1].solution == row.solution && rows[i - 1].context == row.context {
                return Err(AnalysisError::DuplicateRow {
                    solution: row.solution,
                    context: row.context,
                });
            }
            values
                .extend(feature_names.iter().map(|name| row.features.get(name).copied().flatten()));
        }

        let mut solutions: Vec<(usize, Range<usize>)> = Vec::new();
        for (i, row) in rows.iter().enumerate() {
            match solutions.last_mut() {
                Some((solution, range)) if *solution == row.solution => range.end = i + 1,
                _ => solutions.push((row.solution, i..i + 1)),
            }
        }

        let mut contexts: Vec<ContextKey> = rows.iter().map(|row| row.context).collect();
        contexts.sort();
        contexts.dedup();
        let mut by_context = vec![Vec::new(); contexts.len()];
        for (i, row) in rows.iter().enumerate() {
            let c = contexts.binary_search(&row.context).expect("every row's context is listed");
            by_context[c].push(i);
        }

        Ok(SensitivityData {
            feature_names,
            directions,
            rows,
            values,
            solutions,
            contexts,
            by_context,
        })
    }

    pub fn feature_names(&self) -> &[String] {
        &self.feature_names
    }

    /// Position of feature `name` in [`Self::feature_names`].
    pub fn feature_index(&self, name: &str) -> Option<usize> {
        self.feature_names.iter().position(|f| f == name)
    }

    /// The direction of the feature at `feature` (an index).
    pub fn direction(&self, feature: usize) -> Direction {
        self.directions[feature]
    }

    /// The rows, sorted by (solution, context).
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// Value of the feature at index `feature` in row `row` (`None` if undefined).
    pub fn value(&self, row: usize, feature: usize) -> Option<f64> {
        self.values[row * self.feature_names.len() + feature]
    }

    /// The distinct solution ids, ascending, each with its rows (a range of
    /// row indices).
    pub fn solutions(&self) -> impl Iterator<Item = (usize, Range<usize>)> + '_ {
        self.solutions.iter().cloned()
    }

    /// The rows of `solution`.
    pub fn rows_of(&self, solution: usize) -> Result<Range<usize>, AnalysisError> {
        self.solutions
            .binary_search_by_key(&solution, |(s, _)| *s)
            .map(|i| self.solutions[i].1.clone())
            .map_err(|_| AnalysisError::UnknownSolution(solution))
    }

    /// Θ_s: the distinct tested contexts, ascending.
    pub fn contexts(&self) -> &[ContextKey] {
        &self.contexts
    }

    /// The rows tested at `context` (ascending row index, hence by solution).
    pub fn rows_at(&self, context: ContextKey) -> Result<&[usize], AnalysisError> {
        self.contexts
            .binary_search(&context)
            .map(|c| self.by_context[c].as_slice())
            .map_err(|_| AnalysisError::UnknownContext(context))
    }

    /// Joined feature names, for error messages.
    pub(crate) fn allowed_features(&self) -> String {
        self.feature_names.join(", ")
    }
}

fn check_row(row: &Row, feature_names: &[String]) -> Result<(), AnalysisError> {
    if row.context.values().iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NonFiniteContext {
            solution: row.solution,
            context: row.context,
        });
    }
    for (name, value) in &row.features {
        if !feature_names.contains(name) {
            return Err(AnalysisError::UnknownRowFeature {
                solution: row.solution,
                context: row.context,
                feature: name.clone(),
                allowed: feature_names.join(", "),
            });
        }
        if let Some(v) = value.filter(|v| !v.is_finite()) {
            return Err(AnalysisError::NonFiniteValue {
                solution: row.solution,
                context: row.context,
                feature: name.clone(),
                value: v,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A row with the given named feature values.
    pub(crate) fn row(
        solution: usize,
        context: f64,
        success: bool,
        features: &[(&str, Option<f64>)],
    ) -> Row {
        let features = features.iter().map(|(name, v)| (name.to_string(), *v)).collect();
        Row { solution, context: ContextKey::new(context), success, features }
    }

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn rows_are_indexed_by_solution_and_context() {
        let rows = vec![
            row(7, 0.5, true, &[("v_mean", Some(0.2))]),
            row(3, 0.5, false, &[("v_mean", Some(-0.4)), ("tau_mean", None)]),
            row(3, 0.1, true, &[("tau_mean", Some(2.0))]),
        ];
        let data = SensitivityData::new(names(&["v_mean", "tau_mean"]), rows).unwrap();
        assert_eq!(data.contexts(), [ContextKey::new(0.1), ContextKey::new(0.5)]);
        assert_eq!(data.solutions().collect::<Vec<_>>(), [(3, 0..2), (7, 2..3)]);
        assert_eq!(
            data.rows()[0].context,
            ContextKey::new(0.1),
            "sorted by context within a solution"
        );
        assert_eq!(data.value(0, 0), None, "a missing key is undefined");
        assert_eq!(data.value(0, 1), Some(2.0));
        assert_eq!(data.value(1, 0), Some(-0.4));
        assert_eq!(data.rows_at(ContextKey::new(0.5)).unwrap(), [1, 2]);
        assert_eq!(data.rows_of(7).unwrap(), 2..3);
        assert_eq!(data.direction(0), Direction::Maximize);
        assert_eq!(
            data.rows_at(ContextKey::new(0.3)),
            Err(AnalysisError::UnknownContext(ContextKey::new(0.3)))
        );
        assert_eq!(data.rows_of(4), Err(AnalysisError::UnknownSolution(4)));
    }

    #[test]
    fn invalid_datasets_are_rejected_with_the_culprit() {
        let ok = || vec![row(0, 0.0, true, &[("v_mean", Some(0.1))])];
        let err =
            |features: &[&str], rows| SensitivityData::new(names(features), rows).unwrap_err();
        assert_eq!(err(&["v_mean"], vec![]), AnalysisError::EmptyDataset);
        assert_eq!(err(&[], ok()), AnalysisError::NoFeatures);
        assert_eq!(
            err(&["v_mean", "v_mean"], ok()),
            AnalysisError::DuplicateFeature("v_mean".into())
        );
        assert_eq!(err(&["b1"], ok()), AnalysisError::UnknownDirection("b1".into()));
        let unknown = err(&["tau_mean"], ok());
        assert!(
            unknown.to_string().contains("'v_mean'") && unknown.to_string().contains("[tau_mean]"),
            "{unknown}"
        );
        let nan = err(&["v_mean"], vec![row(0, 0.0, true, &[("v_mean", Some(f64::NAN))])]);
        assert!(matches!(nan, AnalysisError::NonFiniteValue { .. }), "{nan}");
        let inf = err(&["v_mean"], vec![row(0, f64::INFINITY, true, &[])]);
        assert!(matches!(inf, AnalysisError::NonFiniteContext { .. }), "{inf}");
        let twice = err(&["v_mean"], vec![row(2, 0.0, true, &[]), row(2, -0.0, false, &[])]);
        assert_eq!(
            twice,
            AnalysisError::DuplicateRow { solution: 2, context: ContextKey::new(0.0) }
        );
    }

    #[test]
    fn custom_features_carry_their_direction() {
        let rows = vec![row(0, 0.0, true, &[("b1", Some(1.0))])];
        let data = SensitivityData::with_directions(vec![("b1".into(), Direction::Minimize)], rows)
            .unwrap();
        assert_eq!(data.direction(data.feature_index("b1").unwrap()), Direction::Minimize);
    }
}
