//! The correlation tables (`schema.correlation`): Table 5.13 of each scope
//! (`every context` or a context's label).

use rusqlite::params;

use crate::{Store, StoreError, schema};

/// One tuned parameter's row of Table 5.13.
#[derive(Debug, Clone, PartialEq)]
pub struct CorrelationRow {
    pub param_index: i64,
    pub trials: i64,
    pub successful: i64,
    /// %, over the successful trials.
    pub cv_percent: Option<f64>,
    pub mean_abs_r_params: Option<f64>,
    /// Over all trials.
    pub r_success: Option<f64>,
    pub mean_abs_r_objectives: Option<f64>,
    /// (objective feature, r over the successful trials).
    pub r_objectives: Vec<(String, Option<f64>)>,
}

impl Store {
    /// Stores Table 5.13 of `scope`, replacing an earlier one, in one transaction.
    pub fn save_correlations(
        &mut self,
        scope: &str,
        rows: &[CorrelationRow],
    ) -> Result<(), StoreError> {
        if self.correlations(scope)? == rows {
            // The same analysis again: nothing to write (a read-only store serves it).
            return Ok(());
        }
        self.in_transaction(|tx| {
            tx.execute_batch(schema::CORRELATION)?;
            tx.execute(
                "INSERT OR IGNORE INTO meta (key, value) VALUES ('schema.correlation', ?1)",
                [schema::CORRELATION_SCHEMA_VERSION],
            )?;
            tx.execute("DELETE FROM correlation_objectives WHERE scope = ?1", [scope])?;
            tx.execute("DELETE FROM correlations WHERE scope = ?1", [scope])?;
            for row in rows {
                tx.execute(
                    "INSERT INTO correlations (scope, param_index, trials, successful, cv_percent, mean_abs_r_params, r_success,
                                               mean_abs_r_objectives) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
                    params![
                        scope,
                        row.param_index,
                        row.trials,
                        row.successful,
                        row.cv_percent,
                        row.mean_abs_r_params,
                        row.r_success,
                        row.mean_abs_r_objectives
                    ],
                )?;
                for (feature, r) in &row.r_objectives {
                    tx.execute(
                        "INSERT INTO correlation_objectives (scope, param_index, feature, r) VALUES (?1, ?2, ?3, ?4)",
                        params![scope, row.param_index, feature, r],
                    )?;
                }
            }
            Ok(())
        })
    }

    /// Table 5.13 of `scope` as stored (empty when never stored).
    fn correlations(&self, scope: &str) -> Result<Vec<CorrelationRow>, StoreError> {
        if !self.has_table("correlations")? {
            return Ok(Vec::new());
        }
        let read = || -> rusqlite::Result<Vec<CorrelationRow>> {
            let mut rows: Vec<CorrelationRow> = self
                .conn
                .prepare(
                    "SELECT param_index, trials, successful, cv_percent, mean_abs_r_params, r_success,
                            mean_abs_r_objectives FROM correlations WHERE scope = ?1 ORDER BY rowid",
                )?
                .query_map([scope], |r| {
                    Ok(CorrelationRow {
                        param_index: r.get(0)?,
                        trials: r.get(1)?,
                        successful: r.get(2)?,
                        cv_percent: r.get(3)?,
                        mean_abs_r_params: r.get(4)?,
                        r_success: r.get(5)?,
                        mean_abs_r_objectives: r.get(6)?,
                        r_objectives: Vec::new(),
                    })
                })?
                .collect::<Result<_, _>>()?;
            let mut objectives = self.conn.prepare(
                "SELECT feature, r FROM correlation_objectives WHERE scope = ?1 AND param_index = ?2 ORDER BY rowid",
            )?;
            for row in &mut rows {
                row.r_objectives = objectives
                    .query_map(params![scope, row.param_index], |r| Ok((r.get(0)?, r.get(1)?)))?
                    .collect::<Result<_, _>>()?;
            }
            Ok(rows)
        };
        read().map_err(|e| self.error(e))
    }
}
