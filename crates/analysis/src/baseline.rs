//! The baselines of the evaluation (thesis 7.2–7.3), each returning the
//! chosen solution id: ID (the framework), random, naive and the oracle.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::{
    AnalysisError, ContextKey, IdentificationOptions, Observation, Requirements, SensitivityData,
    adapt, select_at_context, select_solution,
};

/// ID: the framework itself, identifying the context with one trial of x_id.
pub fn id_choice(
    data: &SensitivityData,
    options: &IdentificationOptions,
    requirements: &Requirements,
    trial: impl FnMut(usize) -> Observation,
) -> Result<usize, AnalysisError> {
    Ok(adapt(data, options, requirements, trial)?.selection.solution)
}

/// θ_id drawn uniformly from Θ_s with ChaCha8 seeded by `seed`: the same
/// seed gives the same context on every platform and worker count.
pub fn random_context(data: &SensitivityData, seed: u64) -> ContextKey {
    let contexts = data.contexts();
    contexts[ChaCha8Rng::seed_from_u64(seed).gen_range(0..contexts.len())]
}

/// Random: Alg. 8 on the rows at a context drawn by [`random_context`].
pub fn random_choice(
    data: &SensitivityData,
    requirements: &Requirements,
    seed: u64,
) -> Result<usize, AnalysisError> {
    Ok(select_at_context(data, random_context(data, seed), requirements)?.solution)
}

/// Naive: no identification; Alg. 8 over every row of D_s.
pub fn naive_choice(
    data: &SensitivityData,
    requirements: &Requirements,
) -> Result<usize, AnalysisError> {
    let all: Vec<usize> = (0..data.rows().len()).collect();
    Ok(select_solution(data, &all, requirements)?.solution)
}

/// Oracle (the upper bound): Alg. 8 over the true rows of every solution at
/// the unknown context, which the caller measured and passes as `truth`.
pub fn oracle_choice(
    truth: &SensitivityData,
    requirements: &Requirements,
) -> Result<usize, AnalysisError> {
    match truth.contexts() {
        [context] => Ok(select_at_context(truth, *context, requirements)?.solution),
        contexts => Err(AnalysisError::OracleContexts(contexts.len())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;

    /// Three solutions over contexts 0..3: solution s is the fastest at
    /// context s (v_mean 1 there, 0.1 elsewhere); at context 3 all are slow
    /// but solution 2 the least.
    fn data() -> SensitivityData {
        let mut rows = Vec::new();
        for s in 0..3 {
            for c in 0..4 {
                let v = if s == c {
                    1.0
                } else if c == 3 && s == 2 {
                    0.2
                } else {
                    0.1 + 0.01 * s as f64
                };
                rows.push(row(
                    s,
                    c as f64,
                    true,
                    &[("v_mean", Some(v)), ("tau_mean", Some(1.0 + c as f64))],
                ));
            }
        }
        SensitivityData::new(vec!["v_mean".into(), "tau_mean".into()], rows).unwrap()
    }

    /// Contexts drawn for seeds 0..8 (ChaCha8, rand 0.8).
    const PINNED: [f64; 8] = [0.0, 0.0, 2.0, 2.0, 0.0, 3.0, 1.0, 2.0];

    #[test]
    fn random_is_reproducible_from_the_seed_and_covers_the_contexts() {
        let data = data();
        let draws: Vec<_> = (0..64).map(|seed| random_context(&data, seed)).collect();
        assert_eq!(draws, (0..64).map(|seed| random_context(&data, seed)).collect::<Vec<_>>());
        for context in data.contexts() {
            assert!(draws.contains(context), "{context} never drawn in 64 seeds");
        }
        // Pinned: a change of generator or of rand's sampling would silently
        // change every published random-baseline figure.
        let first: Vec<f64> = draws[..8].iter().map(|c| c.scalar().unwrap()).collect();
        assert_eq!(first, PINNED);
        let speed = Requirements::preset("speed").unwrap();
        let choice = random_choice(&data, &speed, 5).unwrap();
        assert_eq!(
            choice,
            select_at_context(&data, random_context(&data, 5), &speed).unwrap().solution
        );
    }

    #[test]
    fn naive_picks_over_all_rows_and_the_oracle_over_the_truth() {
        let data = data();
        let speed = Requirements::preset("speed").unwrap();
        // v_mean 1 appears for each solution; ties go to the smaller id.
        assert_eq!(naive_choice(&data, &speed).unwrap(), 0);
        let truth_rows =
            (0..3).map(|s| row(s, 3.0, true, &[("v_mean", Some([0.1, 0.3, 0.2][s]))])).collect();
        let truth = SensitivityData::new(vec!["v_mean".into()], truth_rows).unwrap();
        assert_eq!(oracle_choice(&truth, &speed).unwrap(), 1);
        assert_eq!(oracle_choice(&data, &speed), Err(AnalysisError::OracleContexts(4)));
    }

    #[test]
    fn id_runs_one_trial_of_x_id_and_selects_at_the_identified_context() {
        let data = data();
        let speed = Requirements::preset("speed").unwrap();
        let options =
            IdentificationOptions { min_successes: 1, ..IdentificationOptions::friction() };
        let mut trials = Vec::new();
        // The unknown context behaves like context 1 of D_s.
        let choice = id_choice(&data, &options, &speed, |solution| {
            trials.push(solution);
            let b = &data.rows()[data.rows_of(solution).unwrap().start + 1];
            Observation { success: true, features: b.features.clone() }
        })
        .unwrap();
        assert_eq!(trials.len(), 1, "one identification trial");
        assert_eq!(choice, 1, "the fastest solution at context 1");
    }
}
