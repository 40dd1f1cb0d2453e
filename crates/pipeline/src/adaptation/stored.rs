//! What `gaitlab adapt-eval` and `gaitlab adapt` left in the store, read
//! back for the report: the evaluation as adapt-eval computed it
//! ([`DatasetResults`]: identifications and final trials, from which its
//! success rates and Wilcoxon tests follow), and each online adaptation's
//! choices.
//!
//! Both commands write their decisions into the same tables: adapt-eval's
//! are the ones with a random baseline; `adaptation_online` names the ones
//! `gaitlab adapt` made (the same decision when both chose at one context).

use std::collections::{BTreeMap, HashMap};

use analysis::{Approach, ContextKey, DatasetVariant};
use features::Context;
use store::{Decision, IdentificationRow, OnlineRow, Store, TrialSet};

use super::TRIALS;
use crate::error::Error;
use crate::sensitivity::dataset::{context_of, key_of};
use crate::sensitivity::torque_objective;
use crate::solution_trials::StoredTrial;
use analysis::{DatasetResults, Identification, Run};

/// Everything adaptation stored.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredAdaptation {
    /// The context variables of the unknown contexts (those of D_s), by name.
    pub variables: Vec<String>,
    pub evaluation: Option<StoredEvaluation>,
    /// By unknown context, then requirements.
    pub online: Vec<OnlineAdaptation>,
}

/// adapt-eval's results under one identification setting.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredEvaluation {
    /// The identification settings (`identification::settings_key`) with
    /// the most evaluated unknown contexts (the latest written, on a tie).
    pub settings: String,
    /// The identification features they name; `None`: every feature of D_s
    /// (`features=all`, or a store written before the features were recorded).
    pub features: Option<Vec<String>>,
    /// Other settings the store holds evaluations for (not read).
    pub other_settings: Vec<String>,
    /// Requirement names, in the order adapt-eval was given them; a run's
    /// `requirements` indexes this list.
    pub requirements: Vec<String>,
    /// The torque objective's feature, if the exploration had one.
    pub torque: Option<String>,
    /// Per dataset (`full` first): the contexts identification chooses
    /// among (ascending), and the results.
    pub datasets: Vec<(Vec<ContextKey>, DatasetResults)>,
}

impl StoredAdaptation {
    /// The context of a key: D_s's variables with its values.
    pub fn context(&self, key: ContextKey) -> features::Context {
        context_of(&self.variables, key)
    }

    /// `slope=3`, `height=1.75,mass=76.5`.
    pub fn label(&self, key: ContextKey) -> String {
        features::context_label(&self.context(key))
    }
}

/// One `gaitlab adapt`: what it chose at an unknown context.
#[derive(Debug, Clone, PartialEq)]
pub struct OnlineAdaptation {
    /// θ_new.
    pub unknown: ContextKey,
    pub requirements: String,
    /// θ_id, the context x* was chosen at.
    pub identified: ContextKey,
    /// x* and its trial at θ_new.
    pub chosen: Choice,
    /// The naive choice, when it was asked for.
    pub naive: Option<Choice>,
    /// Its trials were an operator's on the robot (`adapt --manual`).
    pub by_operator: bool,
}

/// A chosen solution of D_s and its trial at the unknown context.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    pub solution_id: i64,
    pub trial: StoredTrial,
}

/// The same unknown context, dataset and settings.
fn beside(a: &Decision, b: &Decision) -> bool {
    (&a.settings, &a.dataset, a.test_context_id) == (&b.settings, &b.dataset, b.test_context_id)
}

/// The store's adaptation results; `None` when neither command ran.
pub fn read(store: &Store) -> Result<Option<StoredAdaptation>, Error> {
    if !store.has_adaptation()? {
        return Ok(None);
    }
    let unknown: HashMap<i64, Context> = store.test_contexts(TRIALS)?.into_iter().collect();
    // D_s's variables (an operator's contexts also set `operator`).
    let Some(variables) = unknown
        .values()
        .next()
        .map(|c| c.keys().filter(|k| *k != super::OPERATOR).cloned().collect::<Vec<String>>())
    else {
        return Ok(None);
    };
    let reader = Reader {
        store,
        trials: store
            .solution_trials(TRIALS)?
            .into_iter()
            .map(|t| ((t.solution_id, t.test_context_id), t))
            .collect(),
        decisions: store.decisions()?,
        unknown,
        variables,
    };
    Ok(Some(StoredAdaptation {
        evaluation: reader.evaluation(&store.identifications()?)?,
        online: reader.online(&store.online_adaptations()?)?,
        variables: reader.variables,
    }))
}

struct Reader<'a> {
    store: &'a Store,
    variables: Vec<String>,
    unknown: HashMap<i64, Context>,
    trials: HashMap<(i64, i64), StoredTrial>,
    decisions: Vec<Decision>,
}

impl Reader<'_> {
    fn corrupt(&self, what: String) -> Error {
        Error::Failed(format!("{}: {what}", self.store.path().display()))
    }

    fn value(&self, test_context_id: i64) -> Result<ContextKey, Error> {
        let key = self.unknown.get(&test_context_id).and_then(|c| key_of(&self.variables, c));
        key.ok_or_else(|| {
            self.corrupt(format!(
                "adaptation context {test_context_id} has no value of {}",
                self.variables.join(", ")
            ))
        })
    }

    fn trial(&self, solution: i64, test_context_id: i64) -> Result<&StoredTrial, Error> {
        self.trials.get(&(solution, test_context_id)).ok_or_else(|| {
            self.corrupt(format!("solution {solution} was chosen at adaptation context {test_context_id}, but its trial there is not stored"))
        })
    }

    fn choice(&self, d: &Decision) -> Result<Choice, Error> {
        Ok(Choice {
            solution_id: d.solution_id,
            trial: self.trial(d.solution_id, d.test_context_id)?.clone(),
        })
    }

    /// Whether `d` is one of adapt-eval's decisions: its requirements there
    /// have a random choice.
    fn evaluated(&self, d: &Decision) -> bool {
        self.decisions.iter().any(|r| {
            r.approach == Approach::Random && beside(r, d) && r.requirements == d.requirements
        })
    }

    fn online(&self, marks: &[OnlineRow]) -> Result<Vec<OnlineAdaptation>, Error> {
        let mut online = Vec::new();
        for mark in marks {
            let decision = |approach: Approach| {
                self.decisions.iter().find(|d| {
                    d.approach == approach
                        && d.dataset.is_full()
                        && (&d.settings, d.test_context_id, &d.requirements)
                            == (&mark.settings, mark.test_context_id, &mark.requirements)
                })
            };
            let missing = |approach: Approach| {
                self.corrupt(format!(
                    "the online adaptation at context {} ({}) has no {approach} decision",
                    mark.test_context_id, mark.requirements
                ))
            };
            let id = decision(Approach::Id).ok_or_else(|| missing(Approach::Id))?;
            let naive = if mark.naive {
                Some(decision(Approach::Naive).ok_or_else(|| missing(Approach::Naive))?)
            } else {
                None
            };
            online.push(OnlineAdaptation {
                unknown: self.value(mark.test_context_id)?,
                requirements: mark.requirements.clone(),
                identified: id.theta.ok_or_else(|| {
                    self.corrupt("an ID decision has no identified context".into())
                })?,
                chosen: self.choice(id)?,
                naive: naive.map(|n| self.choice(n)).transpose()?,
                by_operator: self
                    .unknown
                    .get(&mark.test_context_id)
                    .is_some_and(|c| c.contains_key(super::OPERATOR)),
            });
        }
        online.sort_by(|a, b| {
            a.unknown.cmp(&b.unknown).then_with(|| a.requirements.cmp(&b.requirements))
        });
        Ok(online)
    }

    fn evaluation(
        &self,
        identifications: &[IdentificationRow],
    ) -> Result<Option<StoredEvaluation>, Error> {
        // Evaluated unknown contexts per settings; the most wins (ties: the
        // one with the latest decision, decisions being in the order written).
        let random = |i: &IdentificationRow| {
            self.decisions.iter().find(|d| {
                d.approach == Approach::Random
                    && (&d.settings, &d.dataset, d.test_context_id)
                        == (&i.settings, &i.dataset, i.test_context_id)
            })
        };
        let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
        for i in identifications.iter().filter(|i| random(i).is_some()) {
            *counts.entry(&i.settings).or_default() += 1;
        }
        let latest = |settings: &str| self.decisions.iter().rposition(|d| d.settings == settings);
        let Some(settings) = counts
            .iter()
            .max_by_key(|(settings, count)| (**count, latest(settings)))
            .map(|(s, _)| s.to_string())
        else {
            return Ok(None);
        };
        let rows: Vec<&Decision> =
            self.decisions.iter().filter(|d| d.settings == settings && self.evaluated(d)).collect();
        let mut requirements: Vec<String> = Vec::new();
        let mut datasets: Vec<DatasetVariant> = Vec::new();
        for d in &rows {
            if !requirements.contains(&d.requirements) {
                requirements.push(d.requirements.clone());
            }
            if !datasets.contains(&d.dataset) {
                datasets.push(d.dataset.clone());
            }
        }
        datasets.sort_by_key(|d| (!d.is_full(), d.to_string()));
        let torque = torque_objective(self.store)?;
        let order = Approach::in_order(true);
        let mut results = Vec::new();
        for dataset in datasets {
            let mut result =
                DatasetResults { dataset, identifications: Vec::new(), runs: Vec::new() };
            for i in identifications
                .iter()
                .filter(|i| i.settings == settings && i.dataset == result.dataset)
            {
                let Some(random) = random(i) else { continue };
                let unknown = self.value(i.test_context_id)?;
                result.identifications.push(Identification {
                    unknown,
                    id_solution: i.id_solution as usize,
                    id_walked: self.trial(i.id_solution, i.test_context_id)?.success,
                    theta_id: i.theta_id,
                    distance: i.distance,
                    // The random choice's θ is the draw (`adapt` rewriting
                    // the identification row at this context drops it there).
                    random_theta: random.theta.ok_or_else(|| {
                        self.corrupt("a random decision has no drawn context".into())
                    })?,
                    // The between approach's θ (the same for every requirements).
                    theta_between: rows
                        .iter()
                        .find(|d| d.approach == Approach::Between && beside(d, random))
                        .and_then(|d| d.theta?.scalar()),
                });
                for d in rows.iter().filter(|d| beside(d, random)) {
                    let approach = d.approach;
                    let trial = self.trial(d.solution_id, d.test_context_id)?;
                    result.runs.push(Run {
                        unknown,
                        requirements: requirements
                            .iter()
                            .position(|r| *r == d.requirements)
                            .expect("listed above"),
                        approach,
                        theta: d.theta,
                        solution: d.solution_id as usize,
                        success: trial.success,
                        v_mean: trial.penalized.get("v_mean").copied().flatten(),
                        v_mean_measured: trial.measured.get("v_mean").copied().flatten(),
                        torque: torque
                            .as_ref()
                            .and_then(|f| trial.penalized.get(f).copied().flatten()),
                        trials: d.trials.map(|t| t as usize),
                    });
                }
            }
            result.identifications.sort_by_key(|i| i.unknown);
            let rank = |a: Approach| order.iter().position(|o| *o == a);
            result.runs.sort_by(|a, b| {
                a.unknown
                    .cmp(&b.unknown)
                    .then(a.requirements.cmp(&b.requirements))
                    .then(rank(a.approach).cmp(&rank(b.approach)))
            });
            let sampled = match &result.dataset {
                DatasetVariant::Reduced(values) => {
                    values.iter().map(|&v| ContextKey::new(v)).collect()
                }
                DatasetVariant::Full => self.sampled()?,
            };
            results.push((sampled, result));
        }
        let other_settings =
            counts.keys().filter(|s| **s != settings).map(|s| s.to_string()).collect();
        Ok(Some(StoredEvaluation {
            features: super::identification::key_features(&settings),
            settings,
            other_settings,
            requirements,
            torque,
            datasets: results,
        }))
    }

    /// Θ_s: the contexts of D_s, ascending.
    fn sampled(&self) -> Result<Vec<ContextKey>, Error> {
        let contexts = self.store.test_contexts(TrialSet::Sensitivity)?;
        let mut keys: Vec<ContextKey> =
            contexts.iter().filter_map(|(_, c)| key_of(&self.variables, c)).collect();
        keys.sort();
        Ok(keys)
    }
}
