//! The correlation table of an exploration's trials D_t (thesis 4.5,
//! Table 5.13) and its centred form (Table 5.14).
//!
//! Per tuned parameter: its coefficient of variation, the mean |r| with the
//! other parameters, r with each objective, r with success (1 = no fall,
//! 0 = fall) and the mean |r| with the objectives. Success is correlated
//! over all trials; every other statistic over the successful trials only
//! (what the walks that work look like: a fall's features are cut short).

use super::stats::{cv, pearson, pearson_defined};

/// One trial of D_t.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    pub success: bool,
    /// The tuned parameters' values, in [`Dataset::params`] order.
    pub params: Vec<f64>,
    /// The objectives' measured values, in [`Dataset::objectives`] order.
    pub objectives: Vec<Option<f64>>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    pub params: Vec<String>,
    pub objectives: Vec<String>,
    pub trials: Vec<Trial>,
}

/// One parameter's row of Table 5.13.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamStats {
    /// %.
    pub cv: Option<f64>,
    pub mean_abs_r_params: Option<f64>,
    pub r_objectives: Vec<Option<f64>>,
    pub r_success: Option<f64>,
    pub mean_abs_r_objectives: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Correlations {
    pub params: Vec<String>,
    pub objectives: Vec<String>,
    pub stats: Vec<ParamStats>,
    /// r between parameters i and j (successful trials).
    pub r_params: Vec<Vec<Option<f64>>>,
    pub trials: usize,
    pub successful: usize,
}

fn mean_abs(values: impl IntoIterator<Item = Option<f64>>) -> Option<f64> {
    crate::mean(values.into_iter().flatten().map(f64::abs))
}

/// Table 5.13 of `data`.
pub fn correlate(data: &Dataset) -> Correlations {
    let n = data.params.len();
    let successful: Vec<&Trial> = data.trials.iter().filter(|t| t.success).collect();
    let column =
        |trials: &[&Trial], p: usize| trials.iter().map(|t| t.params[p]).collect::<Vec<f64>>();
    let all: Vec<&Trial> = data.trials.iter().collect();
    let good: Vec<Vec<f64>> = (0..n).map(|p| column(&successful, p)).collect();
    let r_params: Vec<Vec<Option<f64>>> = (0..n)
        .map(|i| {
            (0..n).map(|j| if i == j { Some(1.0) } else { pearson(&good[i], &good[j]) }).collect()
        })
        .collect();
    let outcome: Vec<f64> = data.trials.iter().map(|t| if t.success { 1.0 } else { 0.0 }).collect();
    let stats = (0..n)
        .map(|p| {
            let r_objectives: Vec<Option<f64>> = (0..data.objectives.len())
                .map(|o| {
                    pearson_defined(
                        &good[p],
                        &successful.iter().map(|t| t.objectives[o]).collect::<Vec<_>>(),
                    )
                })
                .collect();
            ParamStats {
                cv: cv(&good[p]),
                mean_abs_r_params: mean_abs((0..n).filter(|&j| j != p).map(|j| r_params[p][j])),
                mean_abs_r_objectives: mean_abs(r_objectives.iter().copied()),
                r_objectives,
                r_success: pearson(&column(&all, p), &outcome),
            }
        })
        .collect();
    Correlations {
        params: data.params.clone(),
        objectives: data.objectives.clone(),
        stats,
        r_params,
        trials: data.trials.len(),
        successful: successful.len(),
    }
}

impl Correlations {
    /// The columns of Table 5.13: name and one value per parameter.
    pub fn columns(&self) -> Vec<(String, Vec<Option<f64>>)> {
        let mut columns = vec![
            ("cv_percent".to_owned(), self.stats.iter().map(|s| s.cv).collect()),
            (
                "mean_abs_r_params".to_owned(),
                self.stats.iter().map(|s| s.mean_abs_r_params).collect(),
            ),
        ];
        for (o, name) in self.objectives.iter().enumerate() {
            columns.push((
                format!("r_{name}"),
                self.stats.iter().map(|s| s.r_objectives[o]).collect(),
            ));
        }
        columns.push(("r_success".to_owned(), self.stats.iter().map(|s| s.r_success).collect()));
        columns.push((
            "mean_abs_r_objectives".to_owned(),
            self.stats.iter().map(|s| s.mean_abs_r_objectives).collect(),
        ));
        columns
    }

    /// Table 5.14: each cell minus its column's mean of absolute values, so
    /// that a positive cell is stronger than the parameters' average.
    pub fn centered(&self) -> Vec<(String, Vec<Option<f64>>)> {
        self.columns().into_iter().map(|(name, values)| (name, center(&values))).collect()
    }
}

/// `values` minus the mean of their absolute values (undefined stay undefined).
pub fn center(values: &[Option<f64>]) -> Vec<Option<f64>> {
    let mean = mean_abs(values.iter().copied());
    values.iter().map(|v| v.zip(mean).map(|(v, m)| v - m)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn success_uses_every_trial_and_features_the_successful_ones() {
        let trial = |success, a: f64, b: f64, v: f64| Trial {
            success,
            params: vec![a, b],
            objectives: vec![Some(v)],
        };
        let data = Dataset {
            params: vec!["a".into(), "b".into()],
            objectives: vec!["v_mean".into()],
            trials: vec![
                trial(true, 1.0, 2.0, 0.1),
                trial(true, 2.0, 1.0, 0.2),
                trial(true, 3.0, 3.0, 0.3),
                // A fall with a wild value: only in the success column.
                trial(false, 10.0, 0.0, -5.0),
            ],
        };
        let c = correlate(&data);
        assert_eq!((c.trials, c.successful), (4, 3));
        let r_av = c.stats[0].r_objectives[0].unwrap();
        assert!((r_av - 1.0).abs() < 1e-12, "a drives v_mean linearly on the successes: {r_av}");
        // r(a, b) over the successes: x = 1, 2, 3; y = 2, 1, 3 → 0.5.
        assert!((c.r_params[0][1].unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(c.stats[0].mean_abs_r_params, c.r_params[0][1]);
        // r(a, success) over all four: a = 1, 2, 3, 10; s = 1, 1, 1, 0.
        let expected = pearson(&[1.0, 2.0, 3.0, 10.0], &[1.0, 1.0, 1.0, 0.0]).unwrap();
        assert_eq!(c.stats[0].r_success, Some(expected));
        assert_eq!(center(&[Some(1.0), Some(-3.0), None]), [Some(-1.0), Some(-5.0), None]);
    }
}
