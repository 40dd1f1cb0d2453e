//! Reading a store back: descriptions, summaries, and the fronts with their
//! full parameter vectors (what sensitivity re-tests).

use features::Context;
use rusqlite::{OptionalExtension, params};

use super::{Store, StoreError};
use crate::objectives::Objective;

#[derive(Debug, Clone, PartialEq)]
pub struct ContextRow {
    pub context_id: i64,
    pub label: String,
    pub values: Context,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ParameterRow {
    pub param_index: i64,
    pub id: String,
    pub unit: String,
    pub genome_index: Option<i64>,
    pub min: f64,
    pub max: f64,
    pub base_value: Option<f64>,
}

/// One solution of a stored front.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontMember {
    pub context_id: i64,
    pub position: i64,
    pub trial_id: i64,
    /// The full parameter vector, in the controller's table order.
    pub params: Vec<f64>,
}

/// Totals of one context over every committed generation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ContextTotals {
    pub trials: usize,
    pub failures: usize,
    pub generations: usize,
    pub front_size: usize,
}

impl Store {
    pub fn contexts(&self) -> Result<Vec<ContextRow>, StoreError> {
        let run = || -> rusqlite::Result<Vec<ContextRow>> {
            let mut rows: Vec<ContextRow> = self
                .conn
                .prepare("SELECT context_id, label FROM contexts ORDER BY context_id")?
                .query_map([], |row| {
                    Ok(ContextRow {
                        context_id: row.get(0)?,
                        label: row.get(1)?,
                        values: Context::new(),
                    })
                })?
                .collect::<Result<_, _>>()?;
            let mut values = self
                .conn
                .prepare("SELECT name, value FROM context_values WHERE context_id = ?1")?;
            for row in &mut rows {
                row.values = values
                    .query_map([row.context_id], |r| Ok((r.get(0)?, r.get(1)?)))?
                    .collect::<Result<_, _>>()?;
            }
            Ok(rows)
        };
        run().map_err(|e| self.error(e))
    }

    /// The controller's parameter table as stored, in table order.
    pub fn parameters(&self) -> Result<Vec<ParameterRow>, StoreError> {
        let run = || -> rusqlite::Result<Vec<ParameterRow>> {
            self.conn
                .prepare(
                    "SELECT param_index, id, unit, genome_index, min, max, base_value FROM parameters ORDER BY param_index",
                )?
                .query_map([], |row| {
                    Ok(ParameterRow {
                        param_index: row.get(0)?,
                        id: row.get(1)?,
                        unit: row.get(2)?,
                        genome_index: row.get(3)?,
                        min: row.get(4)?,
                        max: row.get(5)?,
                        base_value: row.get(6)?,
                    })
                })?
                .collect()
        };
        run().map_err(|e| self.error(e))
    }

    pub fn context_totals(&self, context_id: usize) -> Result<ContextTotals, StoreError> {
        let context = context_id as i64;
        let run = || -> rusqlite::Result<ContextTotals> {
            let (trials, failures, generations): (i64, i64, i64) = self.conn.query_row(
                "SELECT coalesce(sum(trials), 0), coalesce(sum(failures), 0), count(*) FROM generations WHERE context_id = ?1",
                [context],
                |row| Ok((row.get(0)?, row.get(1)?, row.get(2)?)),
            )?;
            let front_size: i64 = self.conn.query_row(
                "SELECT count(*) FROM fronts WHERE context_id = ?1",
                [context],
                |row| row.get(0),
            )?;
            Ok(ContextTotals {
                trials: trials as usize,
                failures: failures as usize,
                generations: generations as usize,
                front_size: front_size as usize,
            })
        };
        run().map_err(|e| self.error(e))
    }

    /// The best value the optimizer saw for `objective` in a context (over
    /// penalized values; undefined values count as the objective's worst).
    pub fn best_objective(
        &self,
        context_id: usize,
        objective: &Objective,
    ) -> Result<Option<f64>, StoreError> {
        let aggregate = match objective.direction {
            moo::Direction::Minimize => "min",
            moo::Direction::Maximize => "max",
        };
        let sql = format!(
            "SELECT {aggregate}(coalesce(f.penalized, ?3)) FROM trial_features f JOIN trials t ON t.trial_id = f.trial_id
              WHERE t.context_id = ?1 AND f.feature = ?2"
        );
        self.conn
            .query_row(
                &sql,
                params![context_id as i64, objective.feature, objective.worst()],
                |row| row.get(0),
            )
            .optional()
            .map(Option::flatten)
            .map_err(|e| self.error(e))
    }

    /// The full parameter vector of a trial (untuned entries from the base file).
    pub fn trial_params(&self, trial_id: i64) -> Result<Vec<f64>, StoreError> {
        let run = || -> rusqlite::Result<Vec<f64>> {
            self.conn
                .prepare_cached(
                    "SELECT coalesce(tp.value, p.base_value) FROM parameters p
                       LEFT JOIN trial_params tp ON tp.param_index = p.param_index AND tp.trial_id = ?1
                      ORDER BY p.param_index",
                )?
                .query_map([trial_id], |row| row.get(0))?
                .collect()
        };
        run().map_err(|e| self.error(e))
    }

    /// Every stored front solution, by context and position.
    pub fn front_members(&self) -> Result<Vec<FrontMember>, StoreError> {
        let rows: Vec<(i64, i64, i64)> = self
            .conn
            .prepare(
                "SELECT context_id, position, trial_id FROM fronts ORDER BY context_id, position",
            )
            .and_then(|mut s| s.query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))?.collect())
            .map_err(|e| self.error(e))?;
        rows.into_iter()
            .map(|(context_id, position, trial_id)| {
                Ok(FrontMember {
                    context_id,
                    position,
                    trial_id,
                    params: self.trial_params(trial_id)?,
                })
            })
            .collect()
    }
}
