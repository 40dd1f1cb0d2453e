//! Trials of stored solutions in given contexts, committed in batches: the
//! sensitivity dataset D_s (every front solution in every context of Θ_s)
//! and the adaptation trials (solutions at unknown contexts) are both sets
//! of (solution, context) → outcome, run and stored the same way.
//!
//! Each set has four tables, named by its prefix (see [`TrialTables`]):
//! `<prefix>_contexts` (`test_context_id`, `label`), `<prefix>_context_values`,
//! `<prefix>_trials` (one row per solution and context: outcome, duration,
//! `wall_time`) and `<prefix>_features` (measured and penalized). A trial is
//! keyed by (solution, context), not by when it ran, so the stored set does
//! not depend on batch sizes, worker counts or interruptions: a rerun runs
//! only the pairs that are missing.

use std::collections::{BTreeSet, HashMap};
use std::ops::ControlFlow;

use features::{Context, FeatureValues};
use rusqlite::{Connection, params};

use crate::config::Contexts;
use crate::error::LabError;
use crate::evaluate::{Evaluator, TrialResult};
use crate::store::write::{failure_name, feature_rows};
use crate::store::{Store, StoreError};

/// The tables of one set of solution trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrialTables {
    pub prefix: &'static str,
}

/// One trial read back.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredTrial {
    pub solution_id: i64,
    pub test_context_id: i64,
    pub success: bool,
    /// `fall`, `explosion` or `error`.
    pub failure: Option<String>,
    /// s.
    pub fall_time: Option<f64>,
    pub measured: FeatureValues,
    pub penalized: FeatureValues,
}

/// A trial still to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Pending {
    pub solution_id: i64,
    pub test_context_id: i64,
    /// The full parameter vector.
    pub params: Vec<f64>,
    pub context: Context,
}

impl TrialTables {
    fn table(&self, name: &str) -> String {
        format!("{}_{name}", self.prefix)
    }

    /// The four tables (CREATE TABLE IF NOT EXISTS).
    pub fn create_sql(&self) -> String {
        let [contexts, values, trials, features] =
            ["contexts", "context_values", "trials", "features"].map(|t| self.table(t));
        format!(
            "CREATE TABLE IF NOT EXISTS {contexts} (
                test_context_id INTEGER PRIMARY KEY,   -- 0-based, in the order first asked for
                label           TEXT NOT NULL UNIQUE   -- e.g. slope=3
            );
            CREATE TABLE IF NOT EXISTS {values} (
                test_context_id INTEGER NOT NULL REFERENCES {contexts} (test_context_id),
                name            TEXT NOT NULL,
                value           REAL NOT NULL,
                PRIMARY KEY (test_context_id, name)
            );
            CREATE TABLE IF NOT EXISTS {trials} (
                solution_id     INTEGER NOT NULL,
                test_context_id INTEGER NOT NULL REFERENCES {contexts} (test_context_id),
                success         INTEGER NOT NULL,     -- 0/1: walked the whole trial
                failure         TEXT,                 -- fall | explosion | error
                reason          TEXT,
                fall_time       REAL,                 -- s
                duration        REAL NOT NULL,        -- requested t_f, s
                wall_time       REAL NOT NULL,        -- s of computer time (not deterministic)
                PRIMARY KEY (solution_id, test_context_id)
            );
            CREATE TABLE IF NOT EXISTS {features} (
                solution_id     INTEGER NOT NULL,
                test_context_id INTEGER NOT NULL,
                feature         TEXT NOT NULL,
                measured        REAL,                 -- NULL: undefined
                penalized       REAL,                 -- after the failure penalty
                PRIMARY KEY (solution_id, test_context_id, feature),
                FOREIGN KEY (solution_id, test_context_id) REFERENCES {trials} (solution_id, test_context_id)
            );"
        )
    }

    /// The id of each context (by label), adding the ones not yet stored
    /// after the others, in the order given.
    pub fn ensure_contexts(
        &self,
        conn: &Connection,
        contexts: &[Context],
    ) -> rusqlite::Result<Vec<i64>> {
        let (table, values) = (self.table("contexts"), self.table("context_values"));
        let mut ids = Vec::with_capacity(contexts.len());
        for context in contexts {
            let label = Contexts::label(context);
            let found: Option<i64> = conn
                .query_row(
                    &format!("SELECT test_context_id FROM {table} WHERE label = ?1"),
                    [&label],
                    |r| r.get(0),
                )
                .map(Some)
                .or_else(|e| {
                    if e == rusqlite::Error::QueryReturnedNoRows { Ok(None) } else { Err(e) }
                })?;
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
                            &format!("INSERT INTO {values} (test_context_id, name, value) VALUES (?1, ?2, ?3)"),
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

    /// Every stored context, by id.
    pub fn contexts(&self, conn: &Connection) -> rusqlite::Result<Vec<(i64, Context)>> {
        let mut rows: Vec<(i64, Context)> = conn
            .prepare(&format!(
                "SELECT test_context_id FROM {} ORDER BY test_context_id",
                self.table("contexts")
            ))?
            .query_map([], |r| Ok((r.get(0)?, Context::new())))?
            .collect::<Result<_, _>>()?;
        let mut values = conn.prepare(&format!(
            "SELECT name, value FROM {} WHERE test_context_id = ?1",
            self.table("context_values")
        ))?;
        for (id, context) in &mut rows {
            *context = values
                .query_map([*id], |r| Ok((r.get(0)?, r.get(1)?)))?
                .collect::<Result<_, _>>()?;
        }
        Ok(rows)
    }

    /// The (solution, context) pairs already stored.
    pub fn done(&self, conn: &Connection) -> rusqlite::Result<BTreeSet<(i64, i64)>> {
        conn.prepare(&format!("SELECT solution_id, test_context_id FROM {}", self.table("trials")))?
            .query_map([], |r| Ok((r.get(0)?, r.get(1)?)))?
            .collect()
    }

    /// Every stored trial, by (solution, context).
    pub fn trials(&self, conn: &Connection) -> rusqlite::Result<Vec<StoredTrial>> {
        let mut trials: Vec<StoredTrial> = conn
            .prepare(&format!(
                "SELECT solution_id, test_context_id, success, failure, fall_time FROM {} ORDER BY solution_id, test_context_id",
                self.table("trials")
            ))?
            .query_map([], |r| {
                Ok(StoredTrial {
                    solution_id: r.get(0)?,
                    test_context_id: r.get(1)?,
                    success: r.get(2)?,
                    failure: r.get(3)?,
                    fall_time: r.get(4)?,
                    measured: FeatureValues::new(),
                    penalized: FeatureValues::new(),
                })
            })?
            .collect::<Result<_, _>>()?;
        let index: HashMap<(i64, i64), usize> = trials
            .iter()
            .enumerate()
            .map(|(i, t)| ((t.solution_id, t.test_context_id), i))
            .collect();
        let mut features = conn.prepare(&format!(
            "SELECT solution_id, test_context_id, feature, measured, penalized FROM {}",
            self.table("features")
        ))?;
        let mut rows = features.query([])?;
        while let Some(row) = rows.next()? {
            let Some(&i) = index.get(&(row.get(0)?, row.get(1)?)) else { continue };
            let name: String = row.get(2)?;
            trials[i].measured.insert(name.clone(), row.get(3)?);
            trials[i].penalized.insert(name, row.get(4)?);
        }
        Ok(trials)
    }

    fn insert(
        &self,
        tx: &rusqlite::Transaction,
        pending: &[Pending],
        results: &[TrialResult],
    ) -> rusqlite::Result<()> {
        let mut trial = tx.prepare_cached(&format!(
            "INSERT INTO {} (solution_id, test_context_id, success, failure, reason, fall_time, duration, wall_time)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
            self.table("trials")
        ))?;
        let mut feature = tx.prepare_cached(&format!(
            "INSERT INTO {} (solution_id, test_context_id, feature, measured, penalized) VALUES (?1, ?2, ?3, ?4, ?5)",
            self.table("features")
        ))?;
        for (item, result) in pending.iter().zip(results) {
            let outcome = &result.outcome;
            trial.execute(params![
                item.solution_id,
                item.test_context_id,
                outcome.success,
                outcome.failure.map(failure_name),
                outcome.reason,
                outcome.fall_time,
                outcome.duration,
                result.wall_time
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
    }
}

/// Watches a run of pending trials. `trial_done` is called from the worker threads.
pub trait TrialsObserver: Sync {
    /// `total` trials in the set, `done` of them already stored.
    fn started(&mut self, _total: usize, _done: usize) {}
    fn trial_done(&self, _result: &TrialResult) {}
    /// After each committed batch; `Break` stops the run there.
    fn batch_done(&mut self, _done: usize, _total: usize) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    fn finished(&mut self) {}
}

/// An observer that watches nothing.
pub struct Quiet;
impl TrialsObserver for Quiet {}

/// Trials per committed batch: enough to keep every worker busy, few enough
/// that a kill loses little.
pub fn batch_size(workers: usize) -> usize {
    (4 * workers).max(8)
}

/// Runs `pending` (all in one transaction per batch of at most `batch`
/// trials of one context) and stores them; `total` and `done` describe the
/// whole set for the observer. Returns false when the observer stopped it.
pub fn run_pending(
    store: &mut Store,
    tables: TrialTables,
    mut pending: Vec<Pending>,
    evaluator: &dyn Evaluator,
    batch: usize,
    (total, mut done): (usize, usize),
    observer: &mut dyn TrialsObserver,
) -> Result<bool, LabError> {
    // Context by context (the evaluator runs one context per batch), then by solution.
    pending.sort_by_key(|p| (p.test_context_id, p.solution_id));
    observer.started(total, done);
    let mut start = 0;
    while start < pending.len() {
        let context_id = pending[start].test_context_id;
        let end = (start..pending.len())
            .take(batch.max(1))
            .take_while(|&i| pending[i].test_context_id == context_id)
            .last()
            .expect("at least one pending trial")
            + 1;
        let chunk = &pending[start..end];
        let params: Vec<Vec<f64>> = chunk.iter().map(|p| p.params.clone()).collect();
        let watcher: &dyn TrialsObserver = observer;
        let results =
            evaluator.evaluate(&params, &chunk[0].context, &|result| watcher.trial_done(result));
        assert_eq!(
            results.len(),
            chunk.len(),
            "an evaluator must return one result per trial, in order"
        );
        let path = store.path().to_owned();
        let fail = |source| LabError::Store(StoreError::Sqlite { path: path.clone(), source });
        let tx = store.transaction()?;
        tables.insert(&tx, chunk, &results).map_err(fail)?;
        tx.commit().map_err(fail)?;
        done += chunk.len();
        start = end;
        if observer.batch_done(done, total).is_break() {
            return Ok(false);
        }
    }
    observer.finished();
    Ok(true)
}
