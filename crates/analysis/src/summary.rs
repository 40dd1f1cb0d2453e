//! Summary statistics for the evaluation tables: success rates and averages
//! over all trials and over the successful ones.

use serde::Serialize;

/// A column of an evaluation table: one method's trials on one measure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    pub trials: usize,
    pub successes: usize,
    /// successes / trials; `None` without trials.
    pub success_rate: Option<f64>,
    /// Mean of the defined values over all trials.
    pub mean_all: Option<f64>,
    /// Mean of the defined values over the successful trials.
    pub mean_successful: Option<f64>,
}

/// The mean; `None` for no values.
pub fn mean(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.into_iter().fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The fraction of `true`; `None` for no outcomes.
pub fn success_rate(outcomes: impl IntoIterator<Item = bool>) -> Option<f64> {
    mean(outcomes.into_iter().map(|ok| if ok { 1.0 } else { 0.0 }))
}

/// Summarizes (success, value) pairs; undefined values (`None`) count as
/// trials but not in the means.
pub fn summarize(trials: impl IntoIterator<Item = (bool, Option<f64>)>) -> Summary {
    let trials: Vec<(bool, Option<f64>)> = trials.into_iter().collect();
    Summary {
        trials: trials.len(),
        successes: trials.iter().filter(|(ok, _)| *ok).count(),
        success_rate: success_rate(trials.iter().map(|(ok, _)| *ok)),
        mean_all: mean(trials.iter().filter_map(|(_, v)| *v)),
        mean_successful: mean(trials.iter().filter(|(ok, _)| *ok).filter_map(|(_, v)| *v)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_and_means_over_all_and_successful_trials() {
        let s =
            summarize([(true, Some(0.4)), (false, Some(-0.5)), (true, Some(0.2)), (true, None)]);
        assert_eq!((s.trials, s.successes), (4, 3));
        assert_eq!(s.success_rate, Some(0.75));
        assert!((s.mean_all.unwrap() - 0.1 / 3.0).abs() < 1e-12);
        assert!((s.mean_successful.unwrap() - 0.3).abs() < 1e-12);
        let empty = summarize([]);
        assert_eq!((empty.success_rate, empty.mean_all, empty.mean_successful), (None, None, None));
        assert_eq!(summarize([(false, Some(1.0))]).mean_successful, None);
    }
}
