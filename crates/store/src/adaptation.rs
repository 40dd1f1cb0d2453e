//! The adaptation tables (`schema.adaptation`): the trials of D_s solutions
//! at unknown contexts ([`TrialSet::Adaptation`]), the decisions of
//! `gaitlab adapt-eval` and `gaitlab adapt` made with them, and which
//! decisions were an online adaptation's.

use analysis::{Approach, ContextKey, DatasetVariant};
use features::Context;
use rusqlite::params;
use rusqlite::types::{FromSql, FromSqlError, FromSqlResult, ToSql, ToSqlOutput, ValueRef};

use crate::trial_sets::{TrialSet, ensure_contexts};
use crate::{Store, StoreError, schema};

/// One `adaptation_results` row: which solution an approach chose.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// The identification settings (c_s, c_d, mode), as a key.
    pub settings: String,
    pub dataset: DatasetVariant,
    /// θ_new.
    pub test_context_id: i64,
    /// The requirements' preset name or file, as given.
    pub requirements: String,
    pub approach: Approach,
    /// The context chosen at: θ_id (ID), the draw (random); None otherwise.
    pub theta: Option<ContextKey>,
    pub solution_id: i64,
    /// Trials the approach ran at the unknown context, the identification's
    /// included; `None` in a store written before they were recorded.
    pub trials: Option<i64>,
}

/// One `adaptation_identifications` row: the identification at an unknown context.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentificationRow {
    pub settings: String,
    pub dataset: DatasetVariant,
    pub test_context_id: i64,
    /// x_id.
    pub id_solution: i64,
    /// θ_id.
    pub theta_id: ContextKey,
    /// Of b_new to the nearest B_id row (normalized features).
    pub distance: f64,
    /// Compared with B_id rows of the same outcome.
    pub outcome_matched: bool,
    /// The random baseline's draw (None: `gaitlab adapt`).
    pub random_theta: Option<ContextKey>,
}

/// A context θ in a `REAL` column: a number for one variable (as every
/// store before contexts of several variables), the values as text
/// `1.75,76.5625` (the variables in the store's order: by name) for several.
struct Theta(ContextKey);

impl ToSql for Theta {
    fn to_sql(&self) -> rusqlite::Result<ToSqlOutput<'_>> {
        Ok(match self.0.scalar() {
            Some(value) => ToSqlOutput::from(value),
            None => {
                let values: Vec<String> = self.0.values().iter().map(f64::to_string).collect();
                ToSqlOutput::from(values.join(","))
            }
        })
    }
}

impl FromSql for Theta {
    fn column_result(value: ValueRef<'_>) -> FromSqlResult<Self> {
        match value {
            ValueRef::Real(v) => Ok(Theta(ContextKey::new(v))),
            ValueRef::Integer(v) => Ok(Theta(ContextKey::new(v as f64))),
            ValueRef::Text(text) => {
                let text = std::str::from_utf8(text).map_err(|e| FromSqlError::Other(e.into()))?;
                let values: Option<Vec<f64>> = text.split(',').map(|v| v.parse().ok()).collect();
                match values {
                    Some(values) if (1..=analysis::MAX_VARIABLES).contains(&values.len()) => {
                        Ok(Theta(ContextKey::point(&values)))
                    }
                    _ => Err(FromSqlError::Other(format!("unreadable context {text:?}").into())),
                }
            }
            _ => Err(FromSqlError::InvalidType),
        }
    }
}

/// One `adaptation_online` row: an online adaptation (`gaitlab adapt`).
#[derive(Debug, Clone, PartialEq)]
pub struct OnlineRow {
    pub settings: String,
    pub test_context_id: i64,
    pub requirements: String,
    /// The naive choice walked there too.
    pub naive: bool,
}

impl Store {
    /// Creates the adaptation tables if needed and records the unknown
    /// contexts, in one transaction; their ids, in order.
    pub fn open_adaptation(&mut self, contexts: &[Context]) -> Result<Vec<i64>, StoreError> {
        if self.has_table("adaptation_online")?
            && self.has_table("adaptation_trials_used")?
            && self.has_contexts(TrialSet::Adaptation, contexts)?
        {
            // Nothing new: read the ids (a read-only store serves this too).
            return ensure_contexts(&self.conn, TrialSet::Adaptation, contexts)
                .map_err(|e| self.error(e));
        }
        self.in_transaction(|tx| {
            tx.execute_batch(&schema::adaptation())?;
            tx.execute(
                "INSERT OR IGNORE INTO meta (key, value) VALUES ('schema.adaptation', ?1)",
                [schema::ADAPTATION_SCHEMA_VERSION],
            )?;
            ensure_contexts(tx, TrialSet::Adaptation, contexts)
        })
    }

    /// Whether an adaptation command ran on this store.
    pub fn has_adaptation(&self) -> Result<bool, StoreError> {
        self.has_table("adaptation_results")
    }

    /// Stores decisions and identifications in one transaction, replacing
    /// earlier ones of the same settings, dataset, context (and
    /// requirements and approach).
    pub fn save_decisions(
        &mut self,
        decisions: &[Decision],
        identifications: &[IdentificationRow],
    ) -> Result<(), StoreError> {
        // Stored already (a rerun with nothing left to run): nothing to write.
        let (stored, stored_identifications) = match self.has_adaptation()? {
            true => (self.decisions()?, self.identifications()?),
            false => (Vec::new(), Vec::new()),
        };
        if decisions.iter().all(|d| stored.contains(d))
            && identifications.iter().all(|i| stored_identifications.contains(i))
        {
            return Ok(());
        }
        self.in_transaction(|tx| {
            let mut choice = tx.prepare(
                "INSERT OR REPLACE INTO adaptation_results
                   (settings, dataset, test_context_id, requirements, approach, theta, solution_id)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
            )?;
            let mut used = tx.prepare(
                "INSERT OR REPLACE INTO adaptation_trials_used
                   (settings, dataset, test_context_id, requirements, approach, trials)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
            )?;
            for d in decisions {
                choice.execute(params![
                    d.settings,
                    d.dataset.to_string(),
                    d.test_context_id,
                    d.requirements,
                    d.approach.as_str(),
                    d.theta.map(Theta),
                    d.solution_id
                ])?;
                if let Some(trials) = d.trials {
                    used.execute(params![
                        d.settings,
                        d.dataset.to_string(),
                        d.test_context_id,
                        d.requirements,
                        d.approach.as_str(),
                        trials
                    ])?;
                }
            }
            let mut identification = tx.prepare(
                "INSERT OR REPLACE INTO adaptation_identifications
                   (settings, dataset, test_context_id, id_solution, theta_id, distance, outcome_matched, random_theta)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
            )?;
            for i in identifications {
                identification.execute(params![
                    i.settings,
                    i.dataset.to_string(),
                    i.test_context_id,
                    i.id_solution,
                    Theta(i.theta_id),
                    i.distance,
                    i.outcome_matched,
                    i.random_theta.map(Theta)
                ])?;
            }
            Ok(())
        })
    }

    /// Records that these decisions were an online adaptation's.
    pub fn mark_online(&self, online: &OnlineRow) -> Result<(), StoreError> {
        if self.online_adaptations()?.contains(online) {
            return Ok(());
        }
        self.write(
            "INSERT OR REPLACE INTO adaptation_online (settings, test_context_id, requirements, naive) VALUES (?1, ?2, ?3, ?4)",
            params![online.settings, online.test_context_id, online.requirements, online.naive],
        )?;
        Ok(())
    }

    /// Every decision, in the order written (adapt-eval writes the
    /// requirements in the order it was given them).
    pub fn decisions(&self) -> Result<Vec<Decision>, StoreError> {
        type Raw = (String, String, i64, String, String, Option<Theta>, i64, Option<i64>);
        // A store written before the trials were recorded lacks their table.
        let trials = if self.has_table("adaptation_trials_used")? {
            "(SELECT u.trials FROM adaptation_trials_used u
               WHERE (u.settings, u.dataset, u.test_context_id, u.requirements, u.approach)
                   = (r.settings, r.dataset, r.test_context_id, r.requirements, r.approach))"
        } else {
            "NULL"
        };
        let raw: Vec<Raw> = self
            .conn
            .prepare(&format!(
                "SELECT settings, dataset, test_context_id, requirements, approach, theta, solution_id, {trials}
                   FROM adaptation_results r ORDER BY rowid",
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
        raw.into_iter()
            .map(
                |(
                    settings,
                    dataset,
                    test_context_id,
                    requirements,
                    approach,
                    theta,
                    solution_id,
                    trials,
                )| {
                    Ok(Decision {
                        settings,
                        dataset: dataset.parse().map_err(|e: String| self.corrupt(e))?,
                        test_context_id,
                        requirements,
                        approach: approach.parse().map_err(|e: String| self.corrupt(e))?,
                        theta: theta.map(|t| t.0),
                        solution_id,
                        trials,
                    })
                },
            )
            .collect()
    }

    /// Every identification, by settings, dataset and context.
    pub fn identifications(&self) -> Result<Vec<IdentificationRow>, StoreError> {
        type Raw = (String, String, i64, i64, Theta, f64, bool, Option<Theta>);
        let raw: Vec<Raw> = self
            .conn
            .prepare(
                "SELECT settings, dataset, test_context_id, id_solution, theta_id, distance, outcome_matched, random_theta
                   FROM adaptation_identifications ORDER BY settings, dataset, test_context_id",
            )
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
        raw.into_iter()
            .map(
                |(
                    settings,
                    dataset,
                    test_context_id,
                    id_solution,
                    theta_id,
                    distance,
                    matched,
                    random,
                )| {
                    Ok(IdentificationRow {
                        settings,
                        dataset: dataset.parse().map_err(|e: String| self.corrupt(e))?,
                        test_context_id,
                        id_solution,
                        theta_id: theta_id.0,
                        distance,
                        outcome_matched: matched,
                        random_theta: random.map(|t| t.0),
                    })
                },
            )
            .collect()
    }

    /// Every online adaptation; none in a store whose adaptations predate
    /// the table (the next adapt or adapt-eval creates it).
    pub fn online_adaptations(&self) -> Result<Vec<OnlineRow>, StoreError> {
        if !self.has_table("adaptation_online")? {
            return Ok(Vec::new());
        }
        self.conn
            .prepare("SELECT settings, test_context_id, requirements, naive FROM adaptation_online")
            .and_then(|mut s| {
                s.query_map([], |r| {
                    Ok(OnlineRow {
                        settings: r.get(0)?,
                        test_context_id: r.get(1)?,
                        requirements: r.get(2)?,
                        naive: r.get(3)?,
                    })
                })?
                .collect()
            })
            .map_err(|e| self.error(e))
    }
}
