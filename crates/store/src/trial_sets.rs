//! Trials of stored solutions in given contexts: the sensitivity dataset D_s
//! (every front solution in every context of Θ_s) and the adaptation trials
//! (solutions at unknown contexts) are both sets of (solution, context) →
//! outcome, stored the same way, each in four tables (see
//! [`schema::trial_set`](crate::schema::trial_set)).
//!
//! A trial is keyed by (solution, context), not by when it ran, so a stored
//! set does not depend on batch sizes, worker counts or interruptions: a
//! rerun runs only the pairs that are missing.

use std::collections::{BTreeSet, HashMap};

use features::{Context, Failure, FeatureValues, TrialResult};
use rusqlite::{Connection, OptionalExtension, params};

use crate::generation::feature_rows;
use crate::{Store, StoreError};

/// Which set of solution trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrialSet {
    /// D_s: X_Pf_all × Θ_s (tables `sensitivity_*`).
    Sensitivity,
    /// D_s solutions at unknown contexts (tables `adaptation_*`).
    Adaptation,
}

/// The four tables of a set.
pub(crate) struct Tables {
    pub contexts: &'static str,
    pub values: &'static str,
    pub trials: &'static str,
    pub features: &'static str,
}

impl TrialSet {
    pub(crate) fn tables(self) -> Tables {
        match self {
            TrialSet::Sensitivity => Tables {
                contexts: "sensitivity_contexts",
                values: "sensitivity_context_values",
                trials: "sensitivity_trials",
                features: "sensitivity_features",
            },
            TrialSet::Adaptation => Tables {
                contexts: "adaptation_contexts",
                values: "adaptation_context_values",
                trials: "adaptation_trials",
                features: "adaptation_features",
            },
        }
    }
}

/// One trial read back.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredTrial {
    pub solution_id: i64,
    pub test_context_id: i64,
    pub success: bool,
    pub failure: Option<Failure>,
    pub reason: Option<String>,
    /// s.
    pub fall_time: Option<f64>,
    /// The requested t_f, s.
    pub duration: f64,
    /// s of computer time (not deterministic).
    pub wall_time: f64,
    pub measured: FeatureValues,
    pub penalized: FeatureValues,
}

/// One trial to store: a solution's result in a context of the set.
#[derive(Debug, Clone, Copy)]
pub struct SolutionTrial<'a> {
    pub solution_id: i64,
    pub test_context_id: i64,
    pub result: &'a TrialResult,
}

/// The id of each context (by label), adding the ones not yet stored after
/// the others, in the order given; inside the caller's transaction.
pub(crate) fn ensure_contexts(
    conn: &Connection,
    set: TrialSet,
    contexts: &[Context],
) -> rusqlite::Result<Vec<i64>> {
    let Tables { contexts: table, values, .. } = set.tables();
    let mut ids = Vec::with_capacity(contexts.len());
    for context in contexts {
        let label = features::context_label(context);
        let found: Option<i64> = conn
            .query_row(
                &format!("SELECT test_context_id FROM {table} WHERE label = ?1"),
                [&label],
                |r| r.get(0),
            )
            .optional()?;
        let id = match found {
            Some(id) => id,
            None => {
                let id: i64 = conn.query_row(
                    &format!("SELECT coalesce(max(test_context_id) + 1, 0) FROM {table}"),
                    [],
                    |r| r.get(0),
                )?;
                conn.execute(
                    &format!("INSERT INTO {table} (test_context_id, label) VALUES (?1, ?2)"),
                    params![id, label],
                )?;
                for (name, value) in context {
                    conn.execute(
                        &format!(
                            "INSERT INTO {values} (test_context_id, name, value) VALUES (?1, ?2, ?3)"
                        ),
                        params![id, name, value],
                    )?;
                }
                id
            }
        };
        ids.push(id);
    }
    Ok(ids)
}

impl Store {
    /// Whether every one of `contexts` is a context of the set already.
    pub(crate) fn has_contexts(
        &self,
        set: TrialSet,
        contexts: &[Context],
    ) -> Result<bool, StoreError> {
        let table = set.tables().contexts;
        if !self.has_table(table)? {
            return Ok(contexts.is_empty());
        }
        let mut statement = self
            .conn
            .prepare(&format!("SELECT count(*) FROM {table} WHERE label = ?1"))
            .map_err(|e| self.error(e))?;
        for context in contexts {
            let found: i64 = statement
                .query_row([features::context_label(context)], |r| r.get(0))
                .map_err(|e| self.error(e))?;
            if found == 0 {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Every context of the set, by id; none before its command first ran.
    pub fn test_contexts(&self, set: TrialSet) -> Result<Vec<(i64, Context)>, StoreError> {
        let tables = set.tables();
        if !self.has_table(tables.contexts)? {
            return Ok(Vec::new());
        }
        let run = || -> rusqlite::Result<Vec<(i64, Context)>> {
            let mut rows: Vec<(i64, Context)> = self
                .conn
                .prepare(&format!(
                    "SELECT test_context_id FROM {} ORDER BY test_context_id",
                    tables.contexts
                ))?
                .query_map([], |r| Ok((r.get(0)?, Context::new())))?
                .collect::<Result<_, _>>()?;
            let mut values = self.conn.prepare(&format!(
                "SELECT name, value FROM {} WHERE test_context_id = ?1",
                tables.values
            ))?;
            for (id, context) in &mut rows {
                *context = values
                    .query_map([*id], |r| Ok((r.get(0)?, r.get(1)?)))?
                    .collect::<Result<_, _>>()?;
            }
            Ok(rows)
        };
        run().map_err(|e| self.error(e))
    }

    /// The (solution, context) pairs already stored.
    pub fn done_pairs(&self, set: TrialSet) -> Result<BTreeSet<(i64, i64)>, StoreError> {
        self.conn
            .prepare(&format!("SELECT solution_id, test_context_id FROM {}", set.tables().trials))
            .and_then(|mut s| s.query_map([], |r| Ok((r.get(0)?, r.get(1)?)))?.collect())
            .map_err(|e| self.error(e))
    }

    /// Every stored trial of the set, by (solution, context).
    pub fn solution_trials(&self, set: TrialSet) -> Result<Vec<StoredTrial>, StoreError> {
        let tables = set.tables();
        type Raw = (i64, i64, bool, Option<String>, Option<String>, Option<f64>, f64, f64);
        let raw: Vec<Raw> = self
            .conn
            .prepare(&format!(
                "SELECT solution_id, test_context_id, success, failure, reason, fall_time, duration, wall_time
                   FROM {} ORDER BY solution_id, test_context_id",
                tables.trials
            ))
            .and_then(|mut s| {
                s.query_map([], |r| {
                    Ok((
                        r.get(0)?,
                        r.get(1)?,
                        r.get(2)?,
                        r.get(3)?,
                        r.get(4)?,
                        r.get(5)?,
                        r.get(6)?,
                        r.get(7)?,
                    ))
                })?
                .collect()
            })
            .map_err(|e| self.error(e))?;
        let mut trials = Vec::with_capacity(raw.len());
        for (solution_id, test_context_id, success, failure, reason, fall_time, duration, wall) in
            raw
        {
            trials.push(StoredTrial {
                solution_id,
                test_context_id,
                success,
                failure: self.failure(failure)?,
                reason,
                fall_time,
                duration,
                wall_time: wall,
                measured: FeatureValues::new(),
                penalized: FeatureValues::new(),
            });
        }
        let index: HashMap<(i64, i64), usize> = trials
            .iter()
            .enumerate()
            .map(|(i, t)| ((t.solution_id, t.test_context_id), i))
            .collect();
        type FeatureRow = (i64, i64, String, Option<f64>, Option<f64>);
        let rows: Vec<FeatureRow> = self
            .conn
            .prepare(&format!(
                "SELECT solution_id, test_context_id, feature, measured, penalized FROM {}",
                tables.features
            ))
            .and_then(|mut s| {
                s.query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?, r.get(4)?)))?
                    .collect()
            })
            .map_err(|e| self.error(e))?;
        for (solution, context, name, measured, penalized) in rows {
            let Some(&i) = index.get(&(solution, context)) else { continue };
            trials[i].measured.insert(name.clone(), measured);
            trials[i].penalized.insert(name, penalized);
        }
        Ok(trials)
    }

    /// Stores a batch of the set's trials in one transaction.
    pub fn commit_solution_trials(
        &mut self,
        set: TrialSet,
        batch: &[SolutionTrial],
    ) -> Result<(), StoreError> {
        let tables = set.tables();
        self.in_transaction(|tx| {
            let mut trial = tx.prepare_cached(&format!(
                "INSERT INTO {} (solution_id, test_context_id, success, failure, reason, fall_time, duration, wall_time)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
                tables.trials
            ))?;
            let mut feature = tx.prepare_cached(&format!(
                "INSERT INTO {} (solution_id, test_context_id, feature, measured, penalized) VALUES (?1, ?2, ?3, ?4, ?5)",
                tables.features
            ))?;
            for item in batch {
                let outcome = &item.result.outcome;
                trial.execute(params![
                    item.solution_id,
                    item.test_context_id,
                    outcome.success,
                    outcome.failure.map(|f| f.as_str()),
                    outcome.reason,
                    outcome.fall_time,
                    outcome.duration,
                    item.result.wall_time
                ])?;
                for (name, measured, penalized) in feature_rows(outcome) {
                    feature.execute(params![
                        item.solution_id,
                        item.test_context_id,
                        name,
                        measured,
                        penalized
                    ])?;
                }
            }
            Ok(())
        })
    }
}
