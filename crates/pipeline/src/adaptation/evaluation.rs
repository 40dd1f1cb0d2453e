//! The thesis's evaluation of the adaptation (7.2, 7.3): for each unknown
//! context value and each set of requirements, three approaches choose a
//! solution of D_s, and each choice walks at the unknown value:
//!
//! - **ID**: the framework (x_id's trial → θ_id → Alg. 8 on D_id);
//! - **random**: θ_id drawn uniformly from Θ_s (seeded from the
//!   experiment's seed and the unknown value), then Alg. 8 on its rows;
//! - **naive**: no identification, Alg. 8 over all of D_s;
//! - **oracle** (optional): every solution of D_s walks at the unknown
//!   value, and Alg. 8 chooses on those true rows — no selection from this
//!   dataset can do better by the requirements;
//!
//! and three beyond the thesis (its perspectives), each measured the same way:
//!
//! - **feedback** (8.5.2): ID, then, while the last final trial fell or
//!   walked slower than the minimum speed, another choice at the
//!   neighbouring context b* points to, up to `max_trials` trials in all;
//!   the robot keeps the best of its trials;
//! - **between** (8.5.6): θ estimated between the samples on x_id's fitted
//!   features, then Alg. 8 on D_s's rows interpolated there;
//! - **robust** (8.4.1): θ_id, then Alg. 8 among the rows whose neighbours
//!   in parameter space walk there too.
//!
//! Optionally all of it again with D_s restricted to some contexts (the
//! thesis's reduced dataset). Decisions are recomputed from the stored
//! trials on every run (they are cheap and deterministic); only trials are
//! expensive, and each is stored once (see [`super::TrialCache`]).

use std::collections::HashMap;

use analysis::{
    Approach, ContextKey, DatasetResults, DatasetVariant, Fallback, IdSolution, Identification,
    IdentificationOptions, IdentifiedContext, Normalization, RobustOptions, Row, Run, Selection,
    SensitivityData, Tried, WilcoxonError, ZeroMethod, best_tried, estimate_context,
    identify_context, mean, next_choice, random_context, rows_at, select_at_context,
    select_id_solution, select_robust, select_solution, summarize, wilcoxon,
};
use store::{Decision, IdentificationRow, Store};

use super::{NamedRequirements, TrialCache, analysis_error, observation, settings_key, try_again};
use crate::error::Error;
use crate::seeds::derive_seed;
use crate::sensitivity::dataset::Dataset;
use crate::solution_trials::TrialsObserver;
use crate::table::{Table, Value};
use evaluate::Evaluator;

/// The purpose name of the random baseline's streams (one per unknown value).
pub const RANDOM: &str = "adapt-eval.random";

/// What to evaluate.
#[derive(Debug, Clone)]
pub struct EvalPlan {
    /// D_s, read from the store.
    pub dataset: Dataset,
    /// The unknown contexts θ_new (keys of D_s's context variables).
    pub unknown: Vec<ContextKey>,
    pub requirements: Vec<NamedRequirements>,
    /// Contexts of the reduced D_s (one context variable), if the
    /// evaluation is to be repeated on it.
    pub reduced: Option<Vec<f64>>,
    pub options: IdentificationOptions,
    pub oracle: bool,
    /// m/s: the second success rate counts walks at least this fast.
    pub min_speed: f64,
    /// The experiment's seed (the random baseline's streams derive from it).
    pub seed: u64,
    /// How the Wilcoxon tests treat equal pairs.
    pub zero_method: ZeroMethod,
    /// The feedback approach's trial budget at one unknown value, the
    /// identification trial included (≥ 2; 2 is ID).
    pub max_trials: usize,
    /// The robust approach's margin.
    pub robust: RobustOptions,
}

/// The fewest trials the feedback approach may be given: x_id's and one final.
pub const MIN_TRIALS: usize = 2;

/// The feedback approach's trial budget unless told otherwise.
pub const DEFAULT_MAX_TRIALS: usize = 4;

/// The feedback approach's trial budget, checked.
pub fn check_max_trials(max_trials: usize) -> Result<(), String> {
    if max_trials < MIN_TRIALS {
        return Err(format!(
            "--max-trials {max_trials}: at least {MIN_TRIALS} (x_id's trial and one final trial)"
        ));
    }
    Ok(())
}

/// The robust approach's settings, checked: `margin` in [0, 1], at least
/// one neighbour.
pub fn robust_options(margin: f64, neighbours: usize) -> Result<RobustOptions, String> {
    if !(0.0..=1.0).contains(&margin) {
        return Err(format!(
            "--margin {margin}: the fraction of neighbours that must walk, in [0, 1]"
        ));
    }
    if neighbours == 0 {
        return Err("--neighbours 0: at least 1 neighbour in parameter space".to_owned());
    }
    Ok(RobustOptions { neighbours, margin })
}

#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// D_s's context variables.
    pub variables: Vec<String>,
    pub requirements: Vec<String>,
    /// The torque objective's feature, if the exploration had one.
    pub torque: Option<String>,
    pub min_speed: f64,
    pub oracle: bool,
    pub zero_method: ZeroMethod,
    pub max_trials: usize,
    pub results: Vec<DatasetResults>,
    /// Per dataset (as `results`): every fallback Algs. 5–8 took.
    pub fallbacks: Vec<Vec<FallbackAt>>,
}

/// A fallback of Algs. 5–8 in the evaluation, and where it was taken.
#[derive(Debug, Clone, PartialEq)]
pub struct FallbackAt {
    /// The unknown context; `None` for x_id's choice (once per dataset).
    pub unknown: Option<ContextKey>,
    /// For Alg. 8: the requirements (index in the plan's) and the approach.
    pub choice: Option<(usize, Approach)>,
    pub fallback: Fallback,
}

#[derive(Debug, Clone, PartialEq)]
pub enum EvalEnd {
    Complete(Evaluation),
    /// The observer stopped it; the trials run so far are stored.
    Stopped,
}

/// What one approach chose at one unknown context.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Chosen {
    pub approach: Approach,
    /// The context it chose at, if any.
    pub theta: Option<ContextKey>,
    pub solution: usize,
    /// Trials the approach ran at the unknown context, x_id's included.
    pub trials: usize,
}

/// One approach's choice at one unknown value, under the requirements at
/// index `requirements`.
#[derive(Debug, Clone, Copy)]
struct Choice {
    requirements: usize,
    chosen: Chosen,
}

/// The feedback approach at one unknown value, under one requirements.
struct FeedbackLoop {
    /// Index in `decided`.
    decided: usize,
    requirements: usize,
    tried: Vec<Tried>,
    /// The choice of the round in progress (not yet in `tried`).
    pending: Option<(ContextKey, usize)>,
}

/// Runs the evaluation, resuming from the stored trials.
pub fn run(
    plan: &EvalPlan,
    store: &mut Store,
    evaluator: &dyn Evaluator,
    observer: &mut dyn TrialsObserver,
) -> Result<EvalEnd, Error> {
    let dataset = &plan.dataset;
    plan.options.validate().map_err(analysis_error)?;
    check_max_trials(plan.max_trials).map_err(Error::usage)?;
    let mut variants: Vec<(DatasetVariant, SensitivityData)> =
        vec![(DatasetVariant::Full, dataset.data.clone())];
    if let Some(values) = &plan.reduced {
        variants.push((DatasetVariant::Reduced(values.clone()), dataset.restricted(values)?));
    }
    let torque = crate::sensitivity::torque_objective(store)?;
    let session = store.begin_session("adapt-eval", evaluator.workers())?;
    let mut cache = TrialCache::open(store, &dataset.variables, &plan.unknown, evaluator)?;
    let params = |solution: usize| dataset.solutions[solution].params.clone();

    // Stage 1: the identification trials (and, for the oracle, every solution).
    let mut prepared = Vec::with_capacity(variants.len());
    let mut pairs = Vec::new();
    for (name, data) in &variants {
        let norm = Normalization::of(data);
        let id = select_id_solution(data, &norm, &plan.options).map_err(analysis_error)?;
        pairs.extend(plan.unknown.iter().map(|&u| (id.solution, u)));
        prepared.push((name.clone(), data, norm, id));
    }
    if plan.oracle {
        for &u in &plan.unknown {
            pairs.extend(dataset.solutions.iter().map(|s| (s.solution_id, u)));
        }
    }
    if !cache.run(store, &params, &pairs, evaluator, observer)? {
        store.end_session(session)?;
        return Ok(EvalEnd::Stopped);
    }

    // Stage 2: every decision, then the final trials they need.
    let truth: HashMap<ContextKey, SensitivityData> = if plan.oracle {
        plan.unknown
            .iter()
            .map(|&u| Ok((u, truth_at(&cache, dataset, u)?)))
            .collect::<Result<_, Error>>()?
    } else {
        HashMap::new()
    };
    let mut decided: Vec<(usize, Identification, Vec<Choice>)> = Vec::new();
    let mut decisions = Decisions::default();
    let mut fallbacks: Vec<Vec<FallbackAt>> = vec![Vec::new(); prepared.len()];
    let oracle_trials = dataset.solutions.len();
    for (v, (_, data, norm, id)) in prepared.iter().enumerate() {
        let found = &mut fallbacks[v];
        found.extend(id.fallbacks(&plan.options).into_iter().map(|fallback| FallbackAt {
            unknown: None,
            choice: None,
            fallback,
        }));
        let naive: Vec<Selection> = plan
            .requirements
            .iter()
            .map(|r| {
                let all: Vec<usize> = (0..data.rows().len()).collect();
                select_solution(data, &all, &r.requirements).map_err(analysis_error)
            })
            .collect::<Result<_, _>>()?;
        for &u in &plan.unknown {
            let trial = cache.get(id.solution, u).expect("stage 1 stored it");
            let b_new = observation(trial);
            let identified = identify_context(data, norm, id, &b_new).map_err(analysis_error)?;
            let mut at_u = |choice: Option<(usize, Approach)>, fallbacks: Vec<Fallback>| {
                found.extend(fallbacks.into_iter().map(|fallback| FallbackAt {
                    unknown: Some(u),
                    choice,
                    fallback,
                }))
            };
            at_u(None, identified.fallbacks(data, trial.success));
            let estimate = estimate_context(data, norm, id, &b_new).map_err(analysis_error)?;
            let between = match &estimate {
                Some(estimate) => {
                    Some((estimate.value, rows_at(data, estimate.value).map_err(analysis_error)?))
                }
                None => {
                    let several = dataset.variables.len() > 1;
                    at_u(
                        None,
                        vec![if several { Fallback::PointContexts } else { Fallback::NotFitted }],
                    );
                    None
                }
            };
            let drawn = random_context(data, derive_seed(plan.seed, RANDOM, u.stream()));
            let mut choices = Vec::new();
            for (r, requirements) in plan.requirements.iter().enumerate() {
                let requirements = &requirements.requirements;
                let at = |data: &SensitivityData, context: ContextKey| {
                    select_at_context(data, context, requirements).map_err(analysis_error)
                };
                let theta_id = identified.context;
                let robust = select_robust(data, &params, theta_id, requirements, plan.robust)
                    .map_err(analysis_error)?;
                let mut selections = vec![
                    (Approach::Id, Some(theta_id), at(data, theta_id)?, 2, Vec::new()),
                    (Approach::Random, Some(drawn), at(data, drawn)?, 1, Vec::new()),
                    (Approach::Naive, None, naive[r].clone(), 1, Vec::new()),
                    (
                        Approach::Robust,
                        Some(theta_id),
                        robust.selection.clone(),
                        2,
                        robust.fallbacks(plan.robust),
                    ),
                ];
                selections.push(match &between {
                    Some((theta, rows)) => (
                        Approach::Between,
                        Some(ContextKey::new(*theta)),
                        at(rows, ContextKey::new(*theta))?,
                        2,
                        Vec::new(),
                    ),
                    None => (Approach::Between, Some(theta_id), at(data, theta_id)?, 2, Vec::new()),
                });
                if let Some(truth) = truth.get(&u) {
                    let best = at(truth, u)?;
                    selections.push((Approach::Oracle, None, best, oracle_trials, Vec::new()));
                }
                for (approach, theta, selection, trials, mut extra) in selections {
                    extra.extend(selection.fallbacks());
                    at_u(Some((r, approach)), extra);
                    let chosen = Chosen { approach, theta, solution: selection.solution, trials };
                    choices.push(Choice { requirements: r, chosen });
                }
            }
            let identification = Identification {
                unknown: u,
                id_solution: id.solution,
                id_walked: trial.success,
                theta_id: identified.context,
                distance: identified.distance,
                random_theta: drawn,
                theta_between: estimate.as_ref().map(|e| e.value),
            };
            decisions.identification(&prepared[v].0, cache.id(u), id, &identified, Some(drawn));
            decided.push((v, identification, choices));
        }
    }
    let finals: Vec<(usize, ContextKey)> = decided
        .iter()
        .flat_map(|(_, i, choices)| choices.iter().map(|c| (c.chosen.solution, i.unknown)))
        .collect();
    if !cache.run(store, &params, &finals, evaluator, observer)? {
        store.end_session(session)?;
        return Ok(EvalEnd::Stopped);
    }

    // Stage 3: feedback, round by round (each round's trials in one batch).
    let mut loops: Vec<FeedbackLoop> = Vec::new();
    for (d, (_, i, choices)) in decided.iter().enumerate() {
        for c in choices.iter().filter(|c| c.chosen.approach == Approach::Id) {
            loops.push(FeedbackLoop {
                decided: d,
                requirements: c.requirements,
                tried: Vec::new(),
                pending: Some((i.theta_id, c.chosen.solution)),
            });
        }
    }
    for _round in MIN_TRIALS..=plan.max_trials {
        let mut pairs = Vec::new();
        for feedback in &mut loops {
            let (v, identification, _) = &decided[feedback.decided];
            let u = identification.unknown;
            if let Some((context, solution)) = feedback.pending.take() {
                let trial = cache.get(solution, u).expect("the previous round stored it");
                feedback.tried.push(Tried { context, solution, observation: observation(trial) });
            }
            let last = cache.get(feedback.tried.last().expect("tried once").solution, u);
            let last = last.expect("stored");
            if !try_again(last, feedback.tried.len(), plan.min_speed, plan.max_trials) {
                continue;
            }
            let (_, data, norm, id) = &prepared[*v];
            let requirements = &plan.requirements[feedback.requirements].requirements;
            let next = next_choice(data, norm, &id.features, requirements, &feedback.tried)
                .map_err(analysis_error)?;
            if let Some((context, selection)) = next {
                feedback.pending = Some((context, selection.solution));
                pairs.push((selection.solution, u));
            }
        }
        if pairs.is_empty() {
            break;
        }
        if !cache.run(store, &params, &pairs, evaluator, observer)? {
            store.end_session(session)?;
            return Ok(EvalEnd::Stopped);
        }
    }
    for feedback in loops {
        let (v, ..) = decided[feedback.decided];
        let requirements = &plan.requirements[feedback.requirements].requirements;
        let best =
            best_tried(prepared[v].1, requirements, &feedback.tried).map_err(analysis_error)?;
        let kept = &feedback.tried[best];
        decided[feedback.decided].2.push(Choice {
            requirements: feedback.requirements,
            chosen: Chosen {
                approach: Approach::Feedback,
                theta: Some(kept.context),
                solution: kept.solution,
                trials: 1 + feedback.tried.len(),
            },
        });
    }

    // Stage 4: results.
    let mut results: Vec<DatasetResults> = prepared
        .iter()
        .map(|(name, ..)| DatasetResults {
            dataset: name.clone(),
            identifications: Vec::new(),
            runs: Vec::new(),
        })
        .collect();
    for (v, identification, choices) in decided {
        let u = identification.unknown;
        for &Choice { requirements: r, chosen } in &choices {
            let Chosen { approach, theta, solution, trials } = chosen;
            let trial = cache.get(solution, u).expect("stage 2 stored it");
            results[v].runs.push(Run {
                unknown: u,
                requirements: r,
                approach,
                theta,
                solution,
                success: trial.success,
                v_mean: trial.penalized.get("v_mean").copied().flatten(),
                v_mean_measured: trial.measured.get("v_mean").copied().flatten(),
                torque: torque.as_ref().and_then(|f| trial.penalized.get(f).copied().flatten()),
                trials: Some(trials),
            });
            decisions.choice(&results[v].dataset, cache.id(u), &plan.requirements[r].name, chosen);
        }
        results[v].identifications.push(identification);
    }
    decisions.save(store, &plan.options)?;
    store.end_session(session)?;
    Ok(EvalEnd::Complete(Evaluation {
        variables: dataset.variables.clone(),
        requirements: plan.requirements.iter().map(|r| r.name.clone()).collect(),
        torque,
        min_speed: plan.min_speed,
        oracle: plan.oracle,
        zero_method: plan.zero_method,
        max_trials: plan.max_trials,
        results,
        fallbacks,
    }))
}

/// The true rows at `u`: every solution of D_s, as it walked there.
fn truth_at(
    cache: &TrialCache,
    dataset: &Dataset,
    u: ContextKey,
) -> Result<SensitivityData, Error> {
    let names = dataset.data.feature_names();
    let rows = dataset
        .solutions
        .iter()
        .map(|s| {
            let trial = cache.get(s.solution_id, u).expect("the oracle's trials are stored");
            Row {
                solution: s.solution_id,
                context: u,
                success: trial.success,
                features: trial
                    .penalized
                    .iter()
                    .filter(|(f, _)| names.contains(f))
                    .map(|(f, v)| (f.clone(), *v))
                    .collect(),
            }
        })
        .collect();
    SensitivityData::new(names.to_vec(), rows).map_err(analysis_error)
}

/// Decisions to keep in the store, written in one transaction.
#[derive(Default)]
pub(crate) struct Decisions {
    choices: Vec<Decision>,
    identifications: Vec<IdentificationRow>,
}

impl Decisions {
    pub(crate) fn choice(
        &mut self,
        dataset: &DatasetVariant,
        test_context_id: i64,
        requirements: &str,
        chosen: Chosen,
    ) {
        self.choices.push(Decision {
            settings: String::new(),
            dataset: dataset.clone(),
            test_context_id,
            requirements: requirements.to_owned(),
            approach: chosen.approach,
            theta: chosen.theta,
            solution_id: chosen.solution as i64,
            trials: Some(chosen.trials as i64),
        });
    }

    pub(crate) fn identification(
        &mut self,
        dataset: &DatasetVariant,
        test_context_id: i64,
        id: &IdSolution,
        identified: &IdentifiedContext,
        random_theta: Option<ContextKey>,
    ) {
        self.identifications.push(IdentificationRow {
            settings: String::new(),
            dataset: dataset.clone(),
            test_context_id,
            id_solution: id.solution as i64,
            theta_id: identified.context,
            distance: identified.distance,
            outcome_matched: identified.outcome_matched,
            random_theta,
        });
    }

    /// Stores them under the identification settings of `options`,
    /// replacing earlier decisions of the same settings, dataset, context
    /// (and requirements and approach).
    pub(crate) fn save(
        mut self,
        store: &mut Store,
        options: &IdentificationOptions,
    ) -> Result<(), Error> {
        let settings = settings_key(options);
        for choice in &mut self.choices {
            choice.settings = settings.clone();
        }
        for identification in &mut self.identifications {
            identification.settings = settings.clone();
        }
        store.save_decisions(&self.choices, &self.identifications)?;
        Ok(())
    }
}

/// A measure compared: its name, whether higher is better, its value in a run.
type Measure = (String, bool, fn(&Run) -> Option<f64>);

impl Evaluation {
    /// Per dataset: the Wilcoxon tests, the summary, the identification
    /// table (thesis Tables 7.1–7.5, Figs. 7.1–7.3) and the fallbacks taken.
    pub fn tables(&self) -> Vec<Table> {
        let no_fallbacks = Vec::new();
        self.results
            .iter()
            .enumerate()
            .flat_map(|(v, results)| {
                self.dataset_tables(results, self.fallbacks.get(v).unwrap_or(&no_fallbacks))
            })
            .collect()
    }

    fn dataset_tables(&self, results: &DatasetResults, fallbacks: &[FallbackAt]) -> Vec<Table> {
        let suffix = if results.dataset.is_full() { String::new() } else { "-reduced".to_owned() };
        let what = if results.dataset.is_full() {
            "D_s".to_owned()
        } else {
            format!("D_s {}", results.dataset)
        };
        vec![
            self.wilcoxon_table(results, &suffix, &what),
            self.summary_table(results, &suffix, &what),
            identification_table(results, &self.variables, &suffix, &what),
            identification_error_table(results, &self.variables, &suffix, &what),
            self.fallback_table(fallbacks, &suffix, &what),
        ]
    }

    /// The measures compared: v_mean (higher is better) and the torque objective (lower).
    fn measures(&self) -> Vec<Measure> {
        let mut measures: Vec<Measure> = vec![("v_mean".to_owned(), true, |r| r.v_mean)];
        if let Some(torque) = &self.torque {
            measures.push((torque.clone(), false, |r| r.torque));
        }
        measures
    }

    fn wilcoxon_table(&self, results: &DatasetResults, suffix: &str, what: &str) -> Table {
        let header = [
            "requirements",
            "feature",
            "comparison",
            "pairs",
            "equal",
            "ranks_id_better",
            "ranks_other_better",
            "p_value",
            "method",
        ];
        let mut table = Table::new(
            format!("adapt-eval-wilcoxon{suffix}"),
            format!(
                "Wilcoxon signed-rank tests over the unknown contexts ({what}), on v_mean penalized and the torque objective: sums of the ranks where each approach did better, two-sided p; equal pairs: {}",
                match self.zero_method {
                    ZeroMethod::Pratt => "pratt (ranked, then their ranks dropped: the thesis's)",
                    ZeroMethod::Wilcox => "wilcox (dropped before ranking)",
                    ZeroMethod::Zsplit => "zsplit (ranked, their ranks split between the two sums)",
                }
            ),
            header.map(String::from).to_vec(),
        );
        for (r, name) in self.requirements.iter().enumerate() {
            for (feature, higher, value) in self.measures() {
                for other in Approach::in_order(false).into_iter().skip(1) {
                    let (x, y) = results.pairs(r, other, value);
                    let mut row = vec![
                        Value::text(name.clone()),
                        Value::text(feature.clone()),
                        Value::text(format!("ID vs {other}")),
                        Value::Int(x.len() as i64),
                    ];
                    match wilcoxon(&x, &y, self.zero_method) {
                        Ok(test) => {
                            let (id, other) = if higher {
                                (test.w_plus, test.w_minus)
                            } else {
                                (test.w_minus, test.w_plus)
                            };
                            row.extend([
                                Value::Int(test.zeros as i64),
                                Value::Real(id, 1),
                                Value::Real(other, 1),
                                Value::Real(test.p_value, 4),
                            ]);
                            row.push(Value::text(format!("{:?}", test.method).to_lowercase()));
                        }
                        Err(error) => {
                            let equal = if let WilcoxonError::AllZero { n } = error {
                                Value::Int(n as i64)
                            } else {
                                Value::Empty
                            };
                            row.extend([equal, Value::Empty, Value::Empty, Value::Empty]);
                            row.push(Value::text(match error {
                                WilcoxonError::AllZero { .. } => "all pairs equal".to_owned(),
                                WilcoxonError::Empty => "no pairs".to_owned(),
                                other => other.to_string(),
                            }));
                        }
                    }
                    table.rows.push(row);
                }
            }
        }
        table
    }

    fn summary_table(&self, results: &DatasetResults, suffix: &str, what: &str) -> Table {
        let torque = self.torque.clone().unwrap_or_else(|| "torque".to_owned());
        let mut header: Vec<String> = [
            "requirements",
            "approach",
            "trials",
            "trials_used_mean",
            "success_percent",
            "success_min_speed_percent",
            "v_mean_measured_all",
            "v_mean_measured_min_speed",
            "v_mean_penalized_all",
            "v_mean_successful",
        ]
        .map(String::from)
        .to_vec();
        header.extend([format!("{torque}_all"), format!("{torque}_successful")]);
        if self.oracle {
            header.extend(["v_mean_gap_to_oracle".to_owned(), format!("{torque}_gap_to_oracle")]);
        }
        let min = self.min_speed;
        let mut table = Table::new(
            format!("adapt-eval-summary{suffix}"),
            format!(
                "Final trials at the unknown contexts ({what}): success = no fall, min_speed = no fall and v_mean ≥ {min} m/s \
                 (thesis Table 7.5's two rates); v_mean measured over all trials and over the min_speed ones (Table 7.5's \
                 two averages), penalized over all trials (a fall counts its penalty: what the Wilcoxon tests compare), \
                 and over the successful ones; {torque} penalized; trials_used_mean: trials per unknown value, \
                 identification included (feedback: at most {}){}",
                self.max_trials,
                if self.oracle {
                    "; gap = oracle's mean − approach's (v_mean penalized), approach's − oracle's (torque)"
                } else {
                    ""
                }
            ),
            header,
        );
        for (r, name) in self.requirements.iter().enumerate() {
            let of = |approach: Approach| results.runs_of(r, approach);
            let oracle_v = summarize(of(Approach::Oracle).map(|run| (run.success, run.v_mean)));
            let oracle_t = summarize(of(Approach::Oracle).map(|run| (run.success, run.torque)));
            for approach in Approach::in_order(self.oracle) {
                let fast = |run: &Run| run.success && run.v_mean.is_some_and(|v| v >= min);
                let v = summarize(of(approach).map(|run| (run.success, run.v_mean)));
                let measured = summarize(of(approach).map(|run| (fast(run), run.v_mean_measured)));
                let t = summarize(of(approach).map(|run| (run.success, run.torque)));
                let mut row = vec![
                    Value::text(name.clone()),
                    Value::text(approach.as_str()),
                    Value::Int(v.trials as i64),
                    Value::real(
                        mean(of(approach).filter_map(|run| run.trials.map(|t| t as f64))),
                        2,
                    ),
                    Value::real(v.success_rate.map(|s| 100.0 * s), 1),
                    Value::real(measured.success_rate.map(|s| 100.0 * s), 1),
                    Value::real(measured.mean_all, 4),
                    Value::real(measured.mean_successful, 4),
                    Value::real(v.mean_all, 4),
                    Value::real(v.mean_successful, 4),
                    Value::real(t.mean_all, 3),
                    Value::real(t.mean_successful, 3),
                ];
                if self.oracle {
                    row.push(Value::real(oracle_v.mean_all.zip(v.mean_all).map(|(o, a)| o - a), 4));
                    row.push(Value::real(t.mean_all.zip(oracle_t.mean_all).map(|(a, o)| a - o), 3));
                }
                table.rows.push(row);
            }
        }
        table
    }

    /// The fallbacks of Algs. 5–8, one row per kind (and requirements and
    /// approach, for Alg. 8), with the unknown values where it was taken.
    fn fallback_table(&self, fallbacks: &[FallbackAt], suffix: &str, what: &str) -> Table {
        let header = [
            "algorithm".to_owned(),
            "requirements".to_owned(),
            "approach".to_owned(),
            "count".to_owned(),
            format!("{}_at", self.variables.join("_")),
            "what".to_owned(),
        ];
        // The first of each (fallback, choice), with every unknown value it was taken at.
        let mut groups: Vec<(&FallbackAt, Vec<Option<ContextKey>>)> = Vec::new();
        for at in fallbacks {
            let same =
                |first: &&FallbackAt| first.fallback == at.fallback && first.choice == at.choice;
            match groups.iter_mut().find(|(first, _)| same(first)) {
                Some((_, unknown)) => unknown.push(at.unknown),
                None => groups.push((at, vec![at.unknown])),
            }
        }
        let mut table = Table::new(
            format!("adapt-eval-fallbacks{suffix}"),
            format!(
                "Fallbacks ({what}): each time Algs. 5–8 could not do what the thesis describes, what they did instead, how often and where{}",
                if groups.is_empty() { "; none" } else { "" }
            ),
            header.to_vec(),
        );
        for (&FallbackAt { ref fallback, choice, .. }, unknown) in groups {
            let at: Vec<String> = unknown
                .iter()
                .map(|u| u.map_or_else(|| "every".to_owned(), |u| u.to_string()))
                .collect();
            table.rows.push(vec![
                Value::text(fallback.algorithm()),
                choice.map_or(Value::Empty, |(r, _)| Value::text(self.requirements[r].clone())),
                choice.map_or(Value::Empty, |(_, a)| Value::text(a.as_str())),
                Value::Int(unknown.len() as i64),
                Value::text(at.join(", ")),
                Value::text(fallback.to_string()),
            ]);
        }
        table
    }
}

/// The column of a quantity of `variable`, one of `variables`: `{name}`
/// alone for one variable (`error`), `{variable}_{name}` for several
/// (`height_error`).
fn column(variables: &[String], variable: &str, name: &str) -> String {
    if variables.len() == 1 { name.to_owned() } else { format!("{variable}_{name}") }
}

/// [`column`] for each variable.
fn per_variable(variables: &[String], name: &str) -> Vec<String> {
    variables.iter().map(|v| column(variables, v, name)).collect()
}

/// Per variable: `{variable}_{name}`, for every number of variables.
fn named(variables: &[String], name: &str) -> Vec<String> {
    variables.iter().map(|v| format!("{v}_{name}")).collect()
}

/// One cell per variable: its value in `key`, `decimals` places.
fn cells(key: ContextKey, decimals: usize) -> Vec<Value> {
    key.values().iter().map(|&v| Value::Real(v, decimals)).collect()
}

/// Per variable, `a − b`.
fn difference(a: ContextKey, b: ContextKey) -> ContextKey {
    let values: Vec<f64> = a.values().iter().zip(b.values()).map(|(x, y)| x - y).collect();
    ContextKey::point(&values)
}

fn identification_table(
    results: &DatasetResults,
    variables: &[String],
    suffix: &str,
    what: &str,
) -> Table {
    let n = variables.len();
    // The estimate between the samples: contexts of one variable only.
    let between = n == 1;
    let mut header = named(variables, "real");
    header.extend(named(variables, "identified"));
    header.extend(per_variable(variables, "error"));
    if between {
        header.extend(named(variables, "between"));
        header.push("error_between".to_owned());
    }
    header.extend(["x_id", "x_id_walked", "distance"].map(String::from));
    header.extend(named(variables, "random"));
    let mut table = Table::new(
        format!("adapt-eval-identification{suffix}"),
        format!(
            "Identification ({what}): the real unknown context, the identified θ_id (a sampled context, Alg. 7){}, x_id and its walk there, the random draw",
            if between {
                " and θ estimated between the samples, each with its error"
            } else {
                ", with its error"
            }
        ),
        header,
    );
    for i in &results.identifications {
        let mut row = cells(i.unknown, 2);
        row.extend(cells(i.theta_id, 2));
        row.extend(cells(difference(i.theta_id, i.unknown), 2));
        if between {
            let real = i.unknown.scalar().expect("one variable");
            row.push(Value::real(i.theta_between, 2));
            row.push(Value::real(i.theta_between.map(|t| t - real), 2));
        }
        row.extend([
            Value::Int(i.id_solution as i64),
            Value::text(if i.id_walked { "yes" } else { "no" }),
            Value::Real(i.distance, 3),
        ]);
        row.extend(cells(i.random_theta, 2));
        table.rows.push(row);
    }
    table
}

/// Mean and largest absolute identification error, per context variable,
/// of each way of naming θ: Alg. 7's nearest sample, the estimate between
/// the samples (one variable), the random draw.
fn identification_error_table(
    results: &DatasetResults,
    variables: &[String],
    suffix: &str,
    what: &str,
) -> Table {
    let n = variables.len();
    let mut header = vec!["method".to_owned(), "unknowns".to_owned()];
    for v in variables {
        header.extend(["mean_abs_error", "max_abs_error"].map(|stat| column(variables, v, stat)));
    }
    let mut table = Table::new(
        format!("adapt-eval-identification-error{suffix}"),
        format!(
            "Identification error ({what}): mean and largest |θ − real| over the unknown contexts ({}), for Alg. 7's nearest sample (id){} and the random draw",
            variables.join(", "),
            if n == 1 { ", the estimate between the samples (between)" } else { "" }
        ),
        header,
    );
    type Theta = fn(&Identification) -> Option<ContextKey>;
    let mut methods: Vec<(&str, Theta)> = vec![("id", |i| Some(i.theta_id))];
    if n == 1 {
        methods.push(("between", |i| i.theta_between.map(ContextKey::new)));
    }
    methods.push(("random", |i| Some(i.random_theta)));
    for (name, theta) in methods {
        let errors: Vec<ContextKey> = results
            .identifications
            .iter()
            .filter_map(|i| Some(difference(theta(i)?, i.unknown)))
            .collect();
        let mut row = vec![Value::text(name), Value::Int(errors.len() as i64)];
        for v in 0..n {
            let abs = || errors.iter().map(|e| e.values()[v].abs());
            row.push(Value::real(mean(abs()), 3));
            row.push(Value::real(abs().reduce(f64::max), 3));
        }
        table.rows.push(row);
    }
    table
}
