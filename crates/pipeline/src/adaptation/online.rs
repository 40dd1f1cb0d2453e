//! One online adaptation (`gaitlab adapt`): for an unknown context θ_new,
//! pick x_id (Algs. 5–6), run it at θ_new (b_new), identify θ_id (Alg. 7),
//! select x* on D_id (Alg. 8), run x* at θ_new (b*). Optionally the naive
//! choice (Alg. 8 over all of D_s) is run there too, for comparison.

use std::time::{Duration, Instant};

use analysis::{
    Approach, DatasetVariant, IdSolution, IdentificationOptions, IdentifiedContext, Normalization,
    Selection, identify_context, select_at_context, select_id_solution, select_solution,
};

use super::evaluation::Decisions;
use super::{NamedRequirements, TrialCache, analysis_error, observation, settings_key};
use crate::error::Error;
use crate::sensitivity::dataset::Dataset;
use crate::solution_trials::{StoredTrial, TrialsObserver};
use evaluate::Evaluator;
use store::{OnlineRow, Store};

/// What one adaptation decided and measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Online {
    /// θ_new.
    pub unknown: f64,
    pub id_solution: IdSolution,
    /// x_id's trial at θ_new: b_new.
    pub id_trial: StoredTrial,
    pub identified: IdentifiedContext,
    /// x*.
    pub selection: Selection,
    /// x*'s trial at θ_new: b*.
    pub final_trial: StoredTrial,
    /// The naive choice and its trial at θ_new, when asked for.
    pub naive: Option<(Selection, StoredTrial)>,
    /// Time spent deciding (normalization, x_id, θ_id, x*, and the naive
    /// choice), the trials excluded.
    pub decision: Duration,
}

/// What to adapt to, and how.
#[derive(Debug, Clone)]
pub struct AdaptPlan {
    /// D_s, read from the store.
    pub dataset: Dataset,
    /// θ_new: a value of D_s's context variable.
    pub unknown: f64,
    pub options: IdentificationOptions,
    pub requirements: NamedRequirements,
    /// Also walk the naive choice there, for comparison.
    pub naive: bool,
}

/// Adapts to the plan's unknown context.
pub fn run(
    plan: &AdaptPlan,
    store: &mut Store,
    evaluator: &dyn Evaluator,
    observer: &mut dyn TrialsObserver,
) -> Result<Online, Error> {
    let AdaptPlan { ref dataset, unknown, ref options, ref requirements, naive } = *plan;
    options.validate().map_err(analysis_error)?;
    let data = &dataset.data;
    let mut cache = TrialCache::open(store, &dataset.variable, &[unknown], evaluator)?;
    let params = |solution: usize| dataset.solutions[solution].params.clone();
    let stopped = || Error::Failed("the adaptation was stopped before its trials ran".to_owned());

    let start = Instant::now();
    let norm = Normalization::of(data);
    let id_solution = select_id_solution(data, &norm, options).map_err(analysis_error)?;
    let mut decision = start.elapsed();

    if !cache.run(store, &params, &[(id_solution.solution, unknown)], evaluator, observer)? {
        return Err(stopped());
    }
    let id_trial = cache
        .get(id_solution.solution, unknown)
        .expect("the identification trial is stored")
        .clone();

    let start = Instant::now();
    let identified = identify_context(data, &norm, &id_solution, &observation(&id_trial))
        .map_err(analysis_error)?;
    let selection = select_at_context(data, identified.context, &requirements.requirements)
        .map_err(analysis_error)?;
    let naive_selection = if naive {
        let all: Vec<usize> = (0..data.rows().len()).collect();
        Some(select_solution(data, &all, &requirements.requirements).map_err(analysis_error)?)
    } else {
        None
    };
    decision += start.elapsed();

    let mut finals = vec![(selection.solution, unknown)];
    finals.extend(naive_selection.iter().map(|s| (s.solution, unknown)));
    if !cache.run(store, &params, &finals, evaluator, observer)? {
        return Err(stopped());
    }
    let final_trial =
        cache.get(selection.solution, unknown).expect("the final trial is stored").clone();
    let naive = naive_selection.map(|s| {
        let trial = cache.get(s.solution, unknown).expect("the naive trial is stored").clone();
        (s, trial)
    });

    // Kept with adapt-eval's decisions (dataset `full`).
    let mut decisions = Decisions::default();
    let context_id = cache.id(unknown);
    let full = DatasetVariant::Full;
    decisions.identification(&full, context_id, &id_solution, &identified, None);
    decisions.choice(
        &full,
        context_id,
        &requirements.name,
        Approach::Id,
        Some(identified.context.value()),
        selection.solution,
    );
    if let Some((s, _)) = &naive {
        decisions.choice(&full, context_id, &requirements.name, Approach::Naive, None, s.solution);
    }
    decisions.save(store, options)?;
    // These decisions are this command's (adapt-eval may make the same ones).
    store.mark_online(&OnlineRow {
        settings: settings_key(options),
        test_context_id: context_id,
        requirements: requirements.name.clone(),
        naive: naive.is_some(),
    })?;
    Ok(Online {
        unknown,
        id_solution,
        id_trial,
        identified,
        selection,
        final_trial,
        naive,
        decision,
    })
}
