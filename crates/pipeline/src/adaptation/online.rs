//! One online adaptation (`gaitlab adapt`): for an unknown context θ_new,
//! pick x_id (Algs. 5–6), run it at θ_new (b_new), identify θ_id (Alg. 7),
//! select x* on D_id (Alg. 8), run x* at θ_new (b*). If b* fell or walked
//! slower than the minimum speed, feedback (thesis 8.5.2, see
//! `analysis::next_choice`) chooses again at a neighbouring context, up to
//! the trial budget. Optionally the naive choice (Alg. 8 over all of D_s)
//! is run there too, for comparison.

use std::time::{Duration, Instant};

use analysis::{
    Approach, ContextKey, DatasetVariant, IdSolution, IdentificationOptions, IdentifiedContext,
    Normalization, Selection, Tried, identify_context, next_choice, select_at_context,
    select_id_solution, select_solution,
};

use super::evaluation::{Chosen, Decisions};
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
    pub unknown: ContextKey,
    pub id_solution: IdSolution,
    /// x_id's trial at θ_new: b_new.
    pub id_trial: StoredTrial,
    pub identified: IdentifiedContext,
    /// x*.
    pub selection: Selection,
    /// x*'s trial at θ_new: b*.
    pub final_trial: StoredTrial,
    /// The feedback's choices after an unsatisfactory b*, each with its
    /// trial at θ_new, in order.
    pub feedback: Vec<FeedbackStep>,
    /// The trial the robot keeps: the best of x*'s and the feedback's by the
    /// requirements (`None`: x*'s; `Some(k)`: `feedback[k]`'s).
    pub kept: Option<usize>,
    /// The naive choice and its trial at θ_new, when asked for.
    pub naive: Option<(Selection, StoredTrial)>,
    /// Time spent deciding (normalization, x_id, θ_id, x*, and the naive
    /// choice), the trials excluded.
    pub decision: Duration,
}

/// One choice of the feedback: the context it was made at, and its trial.
#[derive(Debug, Clone, PartialEq)]
pub struct FeedbackStep {
    pub context: ContextKey,
    pub selection: Selection,
    pub trial: StoredTrial,
}

impl Online {
    /// Trials run at θ_new: x_id's, x*'s and the feedback's (the naive choice's not counted).
    pub fn trials(&self) -> usize {
        2 + self.feedback.len()
    }

    /// The kept solution and its trial at θ_new.
    pub fn kept(&self) -> (usize, &StoredTrial) {
        match self.kept {
            None => (self.selection.solution, &self.final_trial),
            Some(k) => (self.feedback[k].selection.solution, &self.feedback[k].trial),
        }
    }
}

/// What to adapt to, and how.
#[derive(Debug, Clone)]
pub struct AdaptPlan {
    /// D_s, read from the store.
    pub dataset: Dataset,
    /// θ_new: a context of D_s's variables.
    pub unknown: ContextKey,
    pub options: IdentificationOptions,
    pub requirements: NamedRequirements,
    /// Also walk the naive choice there, for comparison.
    pub naive: bool,
    /// Trials at θ_new at most, x_id's included (2: the thesis's, no feedback).
    pub max_trials: usize,
    /// m/s: a final trial slower than this (or a fall) calls for feedback.
    pub min_speed: f64,
}

/// Adapts to the plan's unknown context.
pub fn run(
    plan: &AdaptPlan,
    store: &mut Store,
    evaluator: &dyn Evaluator,
    observer: &mut dyn TrialsObserver,
) -> Result<Online, Error> {
    let AdaptPlan {
        ref dataset,
        unknown,
        ref options,
        ref requirements,
        naive,
        max_trials,
        min_speed,
    } = *plan;
    options.validate().map_err(analysis_error)?;
    super::evaluation::check_max_trials(max_trials).map_err(Error::usage)?;
    let data = &dataset.data;
    let mut cache = TrialCache::open(store, &dataset.variables, &[unknown], evaluator)?;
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

    let mut tried = vec![Tried {
        context: identified.context,
        solution: selection.solution,
        observation: observation(&final_trial),
    }];
    let mut feedback: Vec<FeedbackStep> = Vec::new();
    loop {
        let last = feedback.last().map_or(&final_trial, |step| &step.trial);
        if !super::try_again(last, tried.len(), min_speed, max_trials) {
            break;
        }
        let start = Instant::now();
        let next =
            next_choice(data, &norm, &id_solution.features, &requirements.requirements, &tried)
                .map_err(analysis_error)?;
        decision += start.elapsed();
        let Some((context, selection)) = next else { break };
        if !cache.run(store, &params, &[(selection.solution, unknown)], evaluator, observer)? {
            return Err(stopped());
        }
        let trial = cache.get(selection.solution, unknown).expect("stored").clone();
        tried.push(Tried {
            context,
            solution: selection.solution,
            observation: observation(&trial),
        });
        feedback.push(FeedbackStep { context, selection, trial });
    }

    // Kept with adapt-eval's decisions (dataset `full`).
    let mut decisions = Decisions::default();
    let context_id = cache.id(unknown);
    let full = DatasetVariant::Full;
    decisions.identification(&full, context_id, &id_solution, &identified, None);
    let id_choice = Chosen {
        approach: Approach::Id,
        theta: Some(identified.context),
        solution: selection.solution,
        trials: 2,
    };
    decisions.choice(&full, context_id, &requirements.name, id_choice);
    if let Some((s, _)) = &naive {
        let naive =
            Chosen { approach: Approach::Naive, theta: None, solution: s.solution, trials: 1 };
        decisions.choice(&full, context_id, &requirements.name, naive);
    }
    let kept = if feedback.is_empty() {
        None
    } else {
        let best = analysis::best_tried(data, &requirements.requirements, &tried)
            .map_err(analysis_error)?;
        let (context, solution) = (tried[best].context, tried[best].solution);
        let kept = Chosen {
            approach: Approach::Feedback,
            theta: Some(context),
            solution,
            trials: 1 + tried.len(),
        };
        decisions.choice(&full, context_id, &requirements.name, kept);
        best.checked_sub(1)
    };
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
        feedback,
        kept,
        naive,
        decision,
    })
}

/// The adaptation as data (`gaitlab adapt --json`, Python's `gaitlab.adapt`):
/// θ_new, the requirements and options, D_s's size, x_id and b_new, θ_id,
/// x* with its selection stages and b*, the naive choice if run, and the
/// decision time.
pub fn report(store: &Store, plan: &AdaptPlan, r: &Online) -> Result<serde_json::Value, Error> {
    use serde_json::json;
    let AdaptPlan { ref dataset, ref options, ref requirements, .. } = *plan;
    let context = |key: ContextKey| {
        serde_json::Value::from(
            dataset
                .context(key)
                .into_iter()
                .map(|(k, v)| (k, json!(v)))
                .collect::<serde_json::Map<_, _>>(),
        )
    };
    let trial = |t: &StoredTrial| json!({ "success": t.success, "failure": t.failure, "fall_time": t.fall_time, "features": t.measured, "penalized": t.penalized });
    let params = |s: usize| -> Result<serde_json::Value, Error> {
        let tuned = crate::setup::tuned_params(store, &dataset.solutions[s].params)?;
        Ok(serde_json::Value::Object(tuned.into_iter().map(|(k, v)| (k, json!(v))).collect()))
    };
    let stages: Vec<_> = r
        .selection
        .stages
        .iter()
        .map(|s| json!({ "feature": s.feature, "threshold": s.threshold, "kept": s.kept, "skipped": s.skipped }))
        .collect();
    // `[{"algorithm": "Alg. 8", "what": "…"}, …]`.
    let fallback_json = |fallbacks: &[analysis::Fallback]| -> Vec<serde_json::Value> {
        fallbacks
            .iter()
            .map(|f| json!({ "algorithm": f.algorithm(), "what": f.to_string() }))
            .collect()
    };
    let mut fallbacks = r.id_solution.fallbacks(options);
    fallbacks.extend(r.identified.fallbacks(&dataset.data, r.id_trial.success));
    fallbacks.extend(r.selection.fallbacks());
    let naive = match &r.naive {
        Some((s, t)) => {
            json!({ "solution": s.solution, "params": params(s.solution)?, "trial": trial(t), "walked": t.success, "fallbacks": fallback_json(&s.fallbacks()) })
        }
        None => serde_json::Value::Null,
    };
    Ok(json!({
        "store": store.path().display().to_string(),
        "context": context(r.unknown),
        "requirements": {
            "name": requirements.name,
            "hierarchy": requirements.requirements.stages().iter().map(|s| &s.feature).collect::<Vec<_>>(),
            "weights": requirements.requirements.stages().iter().map(|s| s.weight).collect::<Vec<_>>(),
        },
        "options": options,
        "dataset": {
            "solutions": dataset.solutions.len(),
            "contexts": dataset.data.contexts().iter().map(|&c| c.scalar().map_or_else(|| context(c), |v| json!(v))).collect::<Vec<_>>(),
        },
        "id_solution": {
            "solution": r.id_solution.solution,
            "successes": r.id_solution.successes,
            "dispersion": r.id_solution.dispersion,
            "ratio": r.id_solution.ratio,
            "fallback": r.id_solution.fallback,
            "params": params(r.id_solution.solution)?,
        },
        "b_new": trial(&r.id_trial),
        "identified": {
            "context": context(r.identified.context),
            "distance": r.identified.distance,
            "outcome_matched": r.identified.outcome_matched,
        },
        "selection": {
            "solution": r.selection.solution,
            "params": params(r.selection.solution)?,
            "stages": stages,
            "among_falls": r.selection.among_falls,
        },
        "b_star": trial(&r.final_trial),
        "feedback": r.feedback.iter().map(|step| Ok(json!({
            "context": context(step.context),
            "solution": step.selection.solution,
            "params": params(step.selection.solution)?,
            "trial": trial(&step.trial),
            "walked": step.trial.success,
        }))).collect::<Result<Vec<_>, Error>>()?,
        "trials": r.trials(),
        "kept": r.kept().0,
        "walked": r.kept().1.success,
        "decision_seconds": r.decision.as_secs_f64(),
        "fallbacks": fallback_json(&fallbacks),
        "naive": naive,
    }))
}
