//! The sensitivity tables (`schema.sensitivity`): the run's settings,
//! X_Pf_all, and D_s (the solution trials of [`TrialSet::Sensitivity`]).

use features::Context;
use rusqlite::{OptionalExtension, params};

use crate::trial_sets::{TrialSet, ensure_contexts};
use crate::{NOW, Store, StoreError, schema};

/// One solution of X_Pf_all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SolutionRow {
    /// 0-based, in (front context, position) order.
    pub solution_id: i64,
    /// The front it came from (the first, if it is on several).
    pub context_id: i64,
    pub position: i64,
    /// Its exploration trial (its parameters: `trial_params`).
    pub trial_id: i64,
}

/// A first sensitivity run: its minimum speed (m/s, if any) and X_Pf_all.
pub struct SensitivityStart<'a> {
    pub min_speed: Option<f64>,
    pub solutions: &'a [SolutionRow],
}

impl Store {
    /// Whether sensitivity ran on this store.
    pub fn has_sensitivity(&self) -> Result<bool, StoreError> {
        self.has_table("sensitivity")
    }

    /// The stored minimum speed: None when sensitivity never ran, Some(None)
    /// when it ran without one.
    pub fn sensitivity_min_speed(&self) -> Result<Option<Option<f64>>, StoreError> {
        if !self.has_sensitivity()? {
            return Ok(None);
        }
        self.conn
            .query_row("SELECT min_speed FROM sensitivity WHERE id = 1", [], |r| r.get(0))
            .optional()
            .map_err(|e| self.error(e))
    }

    /// Creates the sensitivity tables, records a first run (`start`) and
    /// adds `contexts` to Θ_s, in one transaction (none when there is
    /// nothing new).
    pub fn start_sensitivity(
        &mut self,
        start: Option<SensitivityStart>,
        contexts: &[Context],
    ) -> Result<(), StoreError> {
        if start.is_none()
            && self.has_sensitivity()?
            && self.has_contexts(TrialSet::Sensitivity, contexts)?
        {
            return Ok(());
        }
        self.in_transaction(|tx| {
            tx.execute_batch(&schema::sensitivity())?;
            if let Some(start) = start {
                tx.execute(
                    &format!(
                        "INSERT INTO sensitivity (id, min_speed, started_at) VALUES (1, ?1, {NOW})"
                    ),
                    params![start.min_speed],
                )?;
                tx.execute(
                    "INSERT INTO meta (key, value) VALUES ('schema.sensitivity', ?1)",
                    [schema::SENSITIVITY_SCHEMA_VERSION],
                )?;
                let mut insert = tx.prepare(
                    "INSERT INTO sensitivity_solutions (solution_id, context_id, position, trial_id) VALUES (?1, ?2, ?3, ?4)",
                )?;
                for s in start.solutions {
                    insert.execute(params![s.solution_id, s.context_id, s.position, s.trial_id])?;
                }
            }
            ensure_contexts(tx, TrialSet::Sensitivity, contexts)?;
            Ok(())
        })
    }

    /// Marks D_s complete (the first time it is).
    pub fn finish_sensitivity(&self) -> Result<(), StoreError> {
        let finished: Option<String> = self
            .conn
            .query_row("SELECT finished_at FROM sensitivity WHERE id = 1", [], |r| r.get(0))
            .map_err(|e| self.error(e))?;
        if finished.is_none() {
            self.write(&format!("UPDATE sensitivity SET finished_at = {NOW} WHERE id = 1"), [])?;
        }
        Ok(())
    }

    /// X_Pf_all as stored, by solution id.
    pub fn sensitivity_solutions(&self) -> Result<Vec<SolutionRow>, StoreError> {
        self.conn
            .prepare("SELECT solution_id, context_id, position, trial_id FROM sensitivity_solutions ORDER BY solution_id")
            .and_then(|mut s| {
                s.query_map([], |r| {
                    Ok(SolutionRow {
                        solution_id: r.get(0)?,
                        context_id: r.get(1)?,
                        position: r.get(2)?,
                        trial_id: r.get(3)?,
                    })
                })?
                .collect()
            })
            .map_err(|e| self.error(e))
    }
}
