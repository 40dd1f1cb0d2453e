//! Correlation analysis (thesis 4.5, Tables 5.13–5.14): which tuned
//! parameters matter, judged from an exploration's trials D_t, and the
//! next experiment with only those, over pruned ranges (the thesis's stage
//! 1 → stage 2 step).
//!
//! The statistics, the choice and the pruning are
//! [`analysis::correlation`]'s; here:
//!
//! - reading D_t from the store, the whole analysis, its tables;
//! - [`next_config`]: the new experiment config.

pub mod next_config;

use analysis::correlation::{
    self, Choice, Correlations, Dataset, Pruned, Rule, Trial, Weights, choose, correlate, prune,
};
use features::Context;
use store::{CorrelationRow, Store, Trials};

use crate::error::Error;
use crate::table::{Table, Value, file_safe};

/// D_t of one context (or all), with what the analysis needs beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct Explored {
    pub data: Dataset,
    /// `parameters.param_index` of each tuned parameter (dataset order).
    pub param_index: Vec<i64>,
    /// Search range of each tuned parameter.
    pub ranges: Vec<(f64, f64)>,
    pub trial_ids: Vec<i64>,
    /// `every context` or the context's label.
    pub scope: String,
    /// The context id when one context was chosen.
    pub context_id: Option<i64>,
}

impl Explored {
    /// The file-name suffix of the scope: "" or `-slope_2`.
    pub fn suffix(&self) -> String {
        if self.context_id.is_some() {
            format!("-{}", file_safe(&self.scope))
        } else {
            String::new()
        }
    }
}

/// What to correlate.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The explored context whose trials are analysed; None: every trial.
    pub context: Option<Context>,
    pub settings: ChoiceSettings,
}

/// The correlation analysis of the store's D_t, stored as Table 5.13 of
/// its scope. It runs no trials.
pub fn run(plan: &Plan, store: &mut Store) -> Result<(Explored, Analysis), Error> {
    let explored = explored(store, plan.context.as_ref())?;
    let analysis = analyse(&explored, &plan.settings);
    analysis.save(store, &explored)?;
    Ok((explored, analysis))
}

/// Reads D_t: every trial of the store, or of the context `context` sets.
pub fn explored(store: &Store, context: Option<&Context>) -> Result<Explored, Error> {
    let contexts = store.contexts()?;
    let chosen = match context {
        None => None,
        Some(wanted) => Some(contexts.iter().find(|c| &c.values == wanted).ok_or_else(|| {
            let allowed: Vec<&str> = contexts.iter().map(|c| c.label.as_str()).collect();
            Error::usage(format!(
                "--context {}: not an explored context of {}; allowed: {}",
                features::context_label(wanted),
                store.path().display(),
                allowed.join(", ")
            ))
        })?),
    };
    let mut tuned: Vec<(i64, i64, String, f64, f64)> = store
        .parameters()?
        .into_iter()
        .filter_map(|p| p.genome_index.map(|g| (g, p.param_index, p.id, p.min, p.max)))
        .collect();
    tuned.sort_by_key(|t| t.0);
    let objectives: Vec<String> = store.objectives()?.into_iter().map(|o| o.feature).collect();
    let context_id = chosen.map(|c| c.context_id);
    let which = context_id.map_or(Trials::All, Trials::Context);
    let (mut trials, mut trial_ids) = (Vec::new(), Vec::new());
    store.each_trial(which, |row| {
        trial_ids.push(row.trial_id);
        trials.push(Trial {
            success: row.success,
            params: tuned
                .iter()
                .map(|t| row.params.get(&t.1).copied().unwrap_or(f64::NAN))
                .collect(),
            objectives: objectives.iter().map(|o| row.measured.get(o).copied().flatten()).collect(),
        });
        Ok::<(), Error>(())
    })?;
    Ok(Explored {
        data: Dataset { params: tuned.iter().map(|t| t.2.clone()).collect(), objectives, trials },
        param_index: tuned.iter().map(|t| t.1).collect(),
        ranges: tuned.iter().map(|t| (t.3, t.4)).collect(),
        trial_ids,
        scope: chosen.map_or("every context".to_owned(), |c| c.label.clone()),
        context_id,
    })
}

/// Settings of the automatic choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChoiceSettings {
    pub weights: Weights,
    pub rule: Rule,
    /// See [`correlation::REDUNDANCY`].
    pub redundancy: f64,
    /// Bins per range for pruning.
    pub bins: usize,
}

impl Default for ChoiceSettings {
    fn default() -> Self {
        ChoiceSettings {
            weights: Weights::default(),
            rule: Rule::default(),
            redundancy: correlation::REDUNDANCY,
            bins: 10,
        }
    }
}

/// The whole analysis of D_t.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub correlations: Correlations,
    /// Best score first.
    pub choices: Vec<Choice>,
    /// Per parameter (dataset order): its pruned range, for kept ones.
    pub pruned: Vec<Option<Pruned>>,
}

pub fn analyse(explored: &Explored, settings: &ChoiceSettings) -> Analysis {
    let correlations = correlate(&explored.data);
    let choices = choose(&correlations, &settings.weights, settings.rule, settings.redundancy);
    let pruned = (0..explored.data.params.len())
        .map(|p| {
            choices.iter().any(|c| c.param == p && c.kept).then(|| {
                let (min, max) = explored.ranges[p];
                let trials: Vec<(f64, bool)> =
                    explored.data.trials.iter().map(|t| (t.params[p], t.success)).collect();
                prune(min, max, settings.bins, &trials)
            })
        })
        .collect();
    Analysis { correlations, choices, pruned }
}

impl Analysis {
    /// Kept parameters (dataset indices), in dataset (genome) order.
    pub fn kept(&self) -> Vec<usize> {
        let mut kept: Vec<usize> =
            self.choices.iter().filter(|c| c.kept).map(|c| c.param).collect();
        kept.sort();
        kept
    }

    /// The choice with its reasons and the pruned ranges.
    pub fn choice_table(&self, explored: &Explored) -> Table {
        let mut header = vec!["parameter".to_owned(), "score".to_owned()];
        header.extend(Weights::NAMES.iter().map(|n| format!("{n}_term")));
        header.extend(
            ["kept", "reason", "range_min", "range_max", "pruned_min", "pruned_max"]
                .map(String::from),
        );
        let mut table = Table::new(
            format!("correlation-choice{}", explored.suffix()),
            "Automatic choice: score = Σ weight × centred column (others: a penalty), best first; pruned ranges of the kept",
            header,
        );
        for choice in &self.choices {
            let p = choice.param;
            let (min, max) = explored.ranges[p];
            let pruned = self.pruned[p];
            let mut row =
                vec![Value::text(explored.data.params[p].clone()), Value::Real(choice.score, 3)];
            row.extend(choice.terms.iter().map(|&t| Value::Real(t, 3)));
            row.push(Value::text(if choice.kept { "yes" } else { "no" }));
            row.push(Value::text(choice.reason.clone()));
            row.extend([Value::Real(min, 3), Value::Real(max, 3)]);
            row.push(Value::real(pruned.map(|p| p.min), 3));
            row.push(Value::real(pruned.map(|p| p.max), 3));
            table.rows.push(row);
        }
        table
    }

    /// Stores Table 5.13 of this scope (replacing an earlier one).
    pub fn save(&self, store: &mut Store, explored: &Explored) -> Result<(), Error> {
        let c = &self.correlations;
        let rows: Vec<CorrelationRow> = c
            .stats
            .iter()
            .enumerate()
            .map(|(p, stats)| CorrelationRow {
                param_index: explored.param_index[p],
                trials: c.trials as i64,
                successful: c.successful as i64,
                cv_percent: stats.cv,
                mean_abs_r_params: stats.mean_abs_r_params,
                r_success: stats.r_success,
                mean_abs_r_objectives: stats.mean_abs_r_objectives,
                r_objectives: c
                    .objectives
                    .iter()
                    .cloned()
                    .zip(stats.r_objectives.clone())
                    .collect(),
            })
            .collect();
        store.save_correlations(&explored.scope, &rows)?;
        Ok(())
    }
}

/// Tables 5.13 and 5.14 of `correlations` for people (`scope` says which trials).
pub fn tables(correlations: &Correlations, scope: &str, suffix: &str) -> [Table; 2] {
    let c = correlations;
    let make = |name: String, title: String, columns: Vec<(String, Vec<Option<f64>>)>| {
        let mut header = vec!["parameter".to_owned()];
        header.extend(columns.iter().map(|(c, _)| c.clone()));
        let mut table = Table::new(name, title, header);
        for (p, param) in c.params.iter().enumerate() {
            let mut row = vec![Value::text(param.clone())];
            row.extend(
                columns
                    .iter()
                    .map(|(c, v)| Value::real(v[p], if c == "cv_percent" { 1 } else { 3 })),
            );
            table.rows.push(row);
        }
        table
    };
    let counts = format!("{} trials, {} successful", c.trials, c.successful);
    [
        make(
            format!("correlation{suffix}"),
            format!("Correlation of the tuned parameters over {scope} ({counts}); success over all trials, the rest over the successful ones"),
            c.columns(),
        ),
        make(
            format!("correlation-centered{suffix}"),
            "Each cell minus its column's mean of absolute values (positive: stronger than the average parameter)".to_owned(),
            c.centered(),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_name_their_columns_and_scope() {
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
                trial(false, 10.0, 0.0, -5.0),
            ],
        };
        let c = correlate(&data);
        let [table, centered] = tables(&c, "every trial", "");
        assert_eq!(
            table.header,
            [
                "parameter",
                "cv_percent",
                "mean_abs_r_params",
                "r_v_mean",
                "r_success",
                "mean_abs_r_objectives"
            ]
        );
        assert_eq!(centered.name, "correlation-centered");
    }
}
