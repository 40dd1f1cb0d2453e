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
}
