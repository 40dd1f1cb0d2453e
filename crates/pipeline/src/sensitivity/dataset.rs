//! D_s as the adaptation algorithms take it (`analysis::SensitivityData`),
//! with what the pipeline needs to run its solutions again.
//!
//! Features are the penalized values, as the exploration's optimizer saw
//! them (equal to the measured ones on a success): after a fall, the
//! time-scaled v_mean says how early it fell, which helps identification,
//! and the identification trial's b_new is penalized the same way.

use analysis::{ContextKey, MAX_VARIABLES, Row, SensitivityData};
use features::Context;

use store::{Store, TrialSet};

use crate::error::Error;

/// A solution of X_Pf_all.
#[derive(Debug, Clone, PartialEq)]
pub struct SolutionInfo {
    pub solution_id: usize,
    /// Label of the explored context whose front it came from.
    pub front: String,
    pub trial_id: i64,
    /// The full parameter vector.
    pub params: Vec<f64>,
}

#[derive(Debug, Clone)]
pub struct Dataset {
    pub data: SensitivityData,
    /// The context variables of Θ_s, by name (e.g. `slope`; `height`,
    /// `mass`): a context key's values are theirs, in this order.
    pub variables: Vec<String>,
    /// By solution id.
    pub solutions: Vec<SolutionInfo>,
}

/// The key of `context`'s values of `variables` (in their order); `None`
/// when it does not set them all.
pub fn key_of(variables: &[String], context: &Context) -> Option<ContextKey> {
    let values: Option<Vec<f64>> = variables.iter().map(|v| context.get(v).copied()).collect();
    values.map(|v| ContextKey::point(&v))
}

/// The context of `key`: `variables` with its values.
pub fn context_of(variables: &[String], key: ContextKey) -> Context {
    variables.iter().cloned().zip(key.values().iter().copied()).collect()
}

impl Dataset {
    /// The key of a context given (by `flag`, as `given`): it must set the
    /// variables D_s varies, and no other.
    pub fn key(&self, context: &Context, given: &str, flag: &str) -> Result<ContextKey, Error> {
        let names: Vec<&String> = context.keys().collect();
        if names != self.variables.iter().collect::<Vec<_>>() {
            let example: Vec<String> =
                self.variables.iter().map(|v| format!("{v}=VALUE")).collect();
            return Err(Error::usage(format!(
                "{flag} {given}: the sensitivity dataset D_s varies {}; give {flag} {}",
                self.variables.iter().map(|v| format!("`{v}`")).collect::<Vec<_>>().join(" and "),
                example.join(",")
            )));
        }
        Ok(key_of(&self.variables, context).expect("it sets every variable, checked above"))
    }

    /// The context of a key: its variables with their values.
    pub fn context(&self, key: ContextKey) -> Context {
        context_of(&self.variables, key)
    }

    /// `slope=3`, `height=1.75,mass=76.5`: how people read a context.
    pub fn label(&self, key: ContextKey) -> String {
        features::context_label(&self.context(key))
    }

    /// The one variable of D_s; an error naming `what` for points of several.
    pub fn one_variable(&self, what: &str) -> Result<&str, Error> {
        match self.variables.as_slice() {
            [one] => Ok(one),
            several => Err(Error::usage(format!(
                "{what} works on one context variable; D_s varies {}",
                several.join(" and ")
            ))),
        }
    }

    /// D_s restricted to the rows at `values` (the thesis's reduced
    /// dataset, one context variable); each value must be a context of Θ_s.
    pub fn restricted(&self, values: &[f64]) -> Result<SensitivityData, Error> {
        let variable = self.one_variable("--reduced")?;
        let keys: Vec<ContextKey> = values.iter().map(|&v| ContextKey::new(v)).collect();
        for key in &keys {
            if !self.data.contexts().contains(key) {
                let allowed: Vec<String> =
                    self.data.contexts().iter().map(|c| c.to_string()).collect();
                return Err(Error::usage(format!(
                    "--reduced: {variable}={key} is not a context of D_s; allowed: {}",
                    allowed.join(", ")
                )));
            }
        }
        let rows = self.data.rows().iter().filter(|r| keys.contains(&r.context)).cloned().collect();
        let names = self.data.feature_names().iter().cloned();
        let features = names.enumerate().map(|(f, name)| (name, self.data.direction(f))).collect();
        SensitivityData::with_directions(features, rows).map_err(|e| Error::usage(e.to_string()))
    }
}

/// D_s of the store; it must be complete, its contexts setting the same
/// variables (at most [`MAX_VARIABLES`]).
pub fn load(store: &Store) -> Result<Dataset, Error> {
    let path = store.path().display();
    if store.sensitivity_min_speed()?.is_none() {
        return Err(super::no_sensitivity(store));
    }
    let contexts = store.test_contexts(TrialSet::Sensitivity)?;
    let solutions = store.sensitivity_solutions()?;
    let trials = store.solution_trials(TrialSet::Sensitivity)?;
    if trials.len() < contexts.len() * solutions.len() {
        return Err(Error::usage(format!(
            "{path}: D_s is incomplete ({} of {} trials); run `gaitlab sensitivity {path}` to finish it",
            trials.len(),
            contexts.len() * solutions.len()
        )));
    }
    let variables: Vec<String> = match contexts.first() {
        Some((_, c)) => c.keys().cloned().collect(),
        None => return Err(super::no_sensitivity(store)),
    };
    if variables.len() > MAX_VARIABLES {
        return Err(Error::usage(format!(
            "{path}: its contexts set {} variables ({}); adaptation identifies at most {MAX_VARIABLES}",
            variables.len(),
            variables.join(", ")
        )));
    }
    if let Some((_, other)) = contexts.iter().find(|(_, c)| !c.keys().eq(variables.iter())) {
        return Err(Error::Failed(format!(
            "{path}: D_s's contexts set different variables ({} and {})",
            variables.join(", "),
            other.keys().cloned().collect::<Vec<_>>().join(", ")
        )));
    }
    let value_of = |id: i64| {
        let (_, c) = contexts.iter().find(|(c, _)| *c == id)?;
        key_of(&variables, c)
    };
    // The backend's features (an external one declares its own), in its order.
    let catalog = crate::setup::stored_catalog(store)?;
    let features: Vec<(String, features::Direction)> = catalog
        .iter()
        .filter(|f| trials.iter().any(|t| t.penalized.contains_key(f.name)))
        .map(|f| (f.name.to_owned(), f.direction))
        .collect();
    let rows = trials
        .into_iter()
        .map(|t| Row {
            solution: t.solution_id as usize,
            context: value_of(t.test_context_id).expect("every trial's context is stored"),
            success: t.success,
            features: t
                .penalized
                .into_iter()
                .filter(|(name, _)| features.iter().any(|(f, _)| f == name))
                .collect(),
        })
        .collect();
    let data = SensitivityData::with_directions(features, rows)
        .map_err(|e| Error::Failed(format!("{path}: {e}")))?;
    let labels: std::collections::HashMap<i64, String> =
        store.contexts()?.into_iter().map(|c| (c.context_id, c.label)).collect();
    let solutions = solutions
        .into_iter()
        .map(|s| {
            Ok(SolutionInfo {
                solution_id: s.solution_id as usize,
                front: labels.get(&s.context_id).cloned().unwrap_or_default(),
                trial_id: s.trial_id,
                params: store.trial_params(s.trial_id)?,
            })
        })
        .collect::<Result<_, Error>>()?;
    Ok(Dataset { data, variables, solutions })
}
