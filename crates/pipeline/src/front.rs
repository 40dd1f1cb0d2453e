//! Which members of a context's final non-dominated set are stored as its
//! Pareto front D_Pf.
//!
//! The front is NSGA-II's rank-0 set of the final population (over the
//! objective values the optimizer saw). The thesis then dropped solutions that
//! do not really walk: [`FrontFilter`] keeps only successful trials (by
//! default) whose penalized features reach the given minima (thesis 5.2.4:
//! v_mean ≥ 0.0075 m/s on slopes).

use store::Candidate;

use crate::config::FrontFilter;

impl FrontFilter {
    /// Whether `candidate` belongs to the stored front.
    pub fn keeps(&self, candidate: &Candidate) -> bool {
        if self.successful_only && !candidate.success {
            return false;
        }
        self.min.iter().all(|(feature, &min)| {
            candidate.penalized.get(feature).copied().flatten().is_some_and(|value| value >= min)
        })
    }

    /// The kept candidates' trial ids, in candidate order, without repeats
    /// (two individuals with identical genomes are one solution).
    pub fn select(&self, candidates: &[Candidate]) -> Vec<i64> {
        let mut kept: Vec<i64> = Vec::new();
        for candidate in candidates.iter().filter(|c| self.keeps(c)) {
            if !kept.contains(&candidate.trial_id) {
                kept.push(candidate.trial_id);
            }
        }
        kept
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn candidate(trial_id: i64, success: bool, v: Option<f64>) -> Candidate {
        Candidate { trial_id, success, penalized: [("v_mean".to_owned(), v)].into() }
    }

    #[test]
    fn drops_failures_slow_and_undefined_members_and_repeats() {
        let filter = FrontFilter {
            successful_only: true,
            min: BTreeMap::from([("v_mean".to_owned(), 0.0075)]),
        };
        let candidates = [
            candidate(1, true, Some(0.1)),
            candidate(2, false, Some(0.2)),
            candidate(3, true, Some(0.007)),
            candidate(4, true, None),
            candidate(1, true, Some(0.1)),
            candidate(5, true, Some(0.0075)),
        ];
        assert_eq!(filter.select(&candidates), vec![1, 5]);
        let lenient = FrontFilter { successful_only: false, min: BTreeMap::new() };
        assert_eq!(lenient.select(&candidates), vec![1, 2, 3, 4, 5]);
    }
}
