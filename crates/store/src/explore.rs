//! Reading an exploration back: its contexts, parameters and objectives,
//! the fronts with their full parameter vectors (what sensitivity re-tests),
//! per-generation statistics, and D_t trial by trial.

use std::collections::HashMap;

use features::{Context, Direction, Failure, FeatureValues};
use rusqlite::{OptionalExtension, params};

use crate::{Checkpoint, Store, StoreError};

#[derive(Debug, Clone, PartialEq)]
pub struct ContextRow {
    pub context_id: i64,
    pub label: String,
    pub values: Context,
}

/// One entry of the controller's parameter table; tuned ones have a genome
/// position.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterRow {
    /// 0-based position in the controller's table (and in full vectors).
    pub param_index: i64,
    pub id: String,
    pub unit: String,
    /// Position in the genome; None when not tuned.
    pub genome_index: Option<i64>,
    /// The search range if tuned, else the table's range.
    pub min: f64,
    pub max: f64,
    /// From the base parameter file: the trial value of untuned parameters.
    pub base_value: Option<f64>,
}

/// One objective of the exploration.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectiveRow {
    pub feature: String,
    pub direction: Direction,
    /// The optimizer's value when the feature is undefined.
    pub worst: f64,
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

/// One `generations` row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenerationRow {
    pub context_id: i64,
    pub generation: i64,
    pub trials: i64,
    pub successes: i64,
    pub failures: i64,
    pub falls: i64,
    pub explosions: i64,
    pub errors: i64,
    /// s for the whole generation (not deterministic).
    pub wall_time: f64,
}

/// One `generation_stats` row (over the generation's successful trials).
#[derive(Debug, Clone, PartialEq)]
pub struct GenerationStat {
    pub context_id: i64,
    pub generation: i64,
    pub feature: String,
    pub n: i64,
    pub min: Option<f64>,
    pub mean: Option<f64>,
    pub max: Option<f64>,
}

/// A front member's penalized values of the requested features.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontValues {
    pub context_id: i64,
    pub position: i64,
    pub trial_id: i64,
    pub values: Vec<Option<f64>>,
}

/// Which trials of D_t to read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trials {
    /// Every trial, by trial id.
    All,
    /// The trials of one context, by trial id.
    Context(i64),
    /// The front members' trials, by context and front position.
    Fronts,
}

/// One trial of D_t, as stored.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRow {
    pub trial_id: i64,
    pub context_id: i64,
    pub generation: i64,
    pub individual: i64,
    /// Its position in its context's front ([`Trials::Fronts`] only).
    pub position: Option<i64>,
    pub success: bool,
    pub failure: Option<Failure>,
    pub reason: Option<String>,
    pub fall_time: Option<f64>,
    pub duration: f64,
    pub wall_time: f64,
    /// The tuned parameters' values, by `param_index`.
    pub params: HashMap<i64, f64>,
    pub measured: FeatureValues,
    pub penalized: FeatureValues,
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

    /// The objectives in their order.
    pub fn objectives(&self) -> Result<Vec<ObjectiveRow>, StoreError> {
        let rows: Vec<(String, String, f64)> = self
            .conn
            .prepare("SELECT feature, direction, worst FROM objectives ORDER BY objective_index")
            .and_then(|mut s| s.query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))?.collect())
            .map_err(|e| self.error(e))?;
        rows.into_iter()
            .map(|(feature, direction, worst)| {
                let direction = direction
                    .parse()
                    .map_err(|e| self.corrupt(format!("objective {feature}: {e}")))?;
                Ok(ObjectiveRow { feature, direction, worst })
            })
            .collect()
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
        objective: &ObjectiveRow,
    ) -> Result<Option<f64>, StoreError> {
        let aggregate = match objective.direction {
            Direction::Minimize => "min",
            Direction::Maximize => "max",
        };
        let sql = format!(
            "SELECT {aggregate}(coalesce(f.penalized, ?3)) FROM trial_features f JOIN trials t ON t.trial_id = f.trial_id
              WHERE t.context_id = ?1 AND f.feature = ?2"
        );
        self.conn
            .query_row(
                &sql,
                params![context_id as i64, objective.feature, objective.worst],
                |row| row.get(0),
            )
            .optional()
            .map(Option::flatten)
            .map_err(|e| self.error(e))
    }

    /// The optimizer state of context `context_id`, if a generation was committed.
    pub fn checkpoint(&self, context_id: usize) -> Result<Option<Checkpoint>, StoreError> {
        self.conn
            .query_row(
                "SELECT generations_done, optimizer FROM checkpoints WHERE context_id = ?1",
                [context_id as i64],
                |row| {
                    Ok(Checkpoint {
                        generations_done: row.get::<_, i64>(0)? as usize,
                        optimizer: row.get(1)?,
                    })
                },
            )
            .optional()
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

    /// The tuned parameters' values of a trial, by `param_index`.
    pub fn tuned_values(&self, trial_id: i64) -> Result<HashMap<i64, f64>, StoreError> {
        self.conn
            .prepare_cached("SELECT param_index, value FROM trial_params WHERE trial_id = ?1")
            .and_then(|mut s| s.query_map([trial_id], |r| Ok((r.get(0)?, r.get(1)?)))?.collect())
            .map_err(|e| self.error(e))
    }

    /// (context, position, trial) of every front member, by context and position.
    fn front_trials(&self) -> Result<Vec<(i64, i64, i64)>, StoreError> {
        self.conn
            .prepare(
                "SELECT context_id, position, trial_id FROM fronts ORDER BY context_id, position",
            )
            .and_then(|mut s| s.query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))?.collect())
            .map_err(|e| self.error(e))
    }

    /// The optimizer genomes (genes in [0, 1], in genome order) of context
    /// `context_id`'s stored front, by position; empty before its last
    /// generation is committed.
    pub fn front_genomes(&self, context_id: usize) -> Result<Vec<Vec<f64>>, StoreError> {
        let run = || -> rusqlite::Result<Vec<Vec<f64>>> {
            let mut genes = self.conn.prepare_cached(
                "SELECT tp.genome FROM trial_params tp
                   JOIN parameters p ON p.param_index = tp.param_index
                  WHERE tp.trial_id = ?1 AND p.genome_index IS NOT NULL
                  ORDER BY p.genome_index",
            )?;
            let trials: Vec<i64> = self
                .conn
                .prepare_cached(
                    "SELECT trial_id FROM fronts WHERE context_id = ?1 ORDER BY position",
                )?
                .query_map([context_id as i64], |row| row.get(0))?
                .collect::<rusqlite::Result<_>>()?;
            trials
                .into_iter()
                .map(|trial| genes.query_map([trial], |row| row.get(0))?.collect())
                .collect()
        };
        run().map_err(|e| self.error(e))
    }

    /// Every stored front solution, by context and position.
    pub fn front_members(&self) -> Result<Vec<FrontMember>, StoreError> {
        self.front_trials()?
            .into_iter()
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

    /// Every front member with the penalized values (what the optimizer
    /// saw) of `features`, by context and position.
    pub fn front_values(&self, features: &[String]) -> Result<Vec<FrontValues>, StoreError> {
        let members = self.front_trials()?;
        let mut value = self
            .conn
            .prepare("SELECT penalized FROM trial_features WHERE trial_id = ?1 AND feature = ?2")
            .map_err(|e| self.error(e))?;
        members
            .into_iter()
            .map(|(context_id, position, trial_id)| {
                let values = features
                    .iter()
                    .map(|f| {
                        value
                            .query_row(params![trial_id, f], |r| r.get(0))
                            .optional()
                            .map(Option::flatten)
                    })
                    .collect::<Result<_, _>>()
                    .map_err(|e| self.error(e))?;
                Ok(FrontValues { context_id, position, trial_id, values })
            })
            .collect()
    }

    /// The penalized value of `feature` in every front member's trial, by trial id.
    pub fn front_feature(&self, feature: &str) -> Result<HashMap<i64, Option<f64>>, StoreError> {
        self.conn
            .prepare(
                "SELECT f.trial_id, tf.penalized FROM fronts f
                   LEFT JOIN trial_features tf ON tf.trial_id = f.trial_id AND tf.feature = ?1",
            )
            .and_then(|mut s| s.query_map([feature], |r| Ok((r.get(0)?, r.get(1)?)))?.collect())
            .map_err(|e| self.error(e))
    }

    /// Every committed generation, by context and generation.
    pub fn generation_rows(&self) -> Result<Vec<GenerationRow>, StoreError> {
        self.conn
            .prepare(
                "SELECT context_id, generation, trials, successes, failures, falls, explosions, errors, wall_time
                   FROM generations ORDER BY context_id, generation",
            )
            .and_then(|mut s| {
                s.query_map([], |r| {
                    Ok(GenerationRow {
                        context_id: r.get(0)?,
                        generation: r.get(1)?,
                        trials: r.get(2)?,
                        successes: r.get(3)?,
                        failures: r.get(4)?,
                        falls: r.get(5)?,
                        explosions: r.get(6)?,
                        errors: r.get(7)?,
                        wall_time: r.get(8)?,
                    })
                })?
                .collect()
            })
            .map_err(|e| self.error(e))
    }

    /// The per-generation statistics of `features`, feature by feature.
    pub fn generation_stats(&self, features: &[String]) -> Result<Vec<GenerationStat>, StoreError> {
        let mut statement = self
            .conn
            .prepare(
                "SELECT context_id, generation, feature, n, min, mean, max FROM generation_stats
                  WHERE feature = ?1 ORDER BY context_id, generation",
            )
            .map_err(|e| self.error(e))?;
        let mut rows = Vec::new();
        for feature in features {
            let found = statement
                .query_map([feature], |r| {
                    Ok(GenerationStat {
                        context_id: r.get(0)?,
                        generation: r.get(1)?,
                        feature: r.get(2)?,
                        n: r.get(3)?,
                        min: r.get(4)?,
                        mean: r.get(5)?,
                        max: r.get(6)?,
                    })
                })
                .and_then(|rows| rows.collect::<Result<Vec<_>, _>>())
                .map_err(|e| self.error(e))?;
            rows.extend(found);
        }
        Ok(rows)
    }

    /// Every feature any exploration trial reported, by name.
    pub fn feature_names(&self) -> Result<Vec<String>, StoreError> {
        self.conn
            .prepare("SELECT DISTINCT feature FROM trial_features ORDER BY feature")
            .and_then(|mut s| s.query_map([], |row| row.get(0))?.collect())
            .map_err(|e| self.error(e))
    }

    /// Calls `each` with every trial `which` selects, in its order (one at
    /// a time: D_t can be large).
    pub fn each_trial<E: From<StoreError>>(
        &self,
        which: Trials,
        mut each: impl FnMut(TrialRow) -> Result<(), E>,
    ) -> Result<(), E> {
        let select = "t.trial_id, t.context_id, t.generation, t.individual, t.success, t.failure, t.reason, \
                      t.fall_time, t.duration, t.wall_time";
        let (sql, context) = match which {
            Trials::All => (format!("SELECT {select}, NULL FROM trials t ORDER BY t.trial_id"), None),
            Trials::Context(id) => (
                format!(
                    "SELECT {select}, NULL FROM trials t WHERE t.context_id = ?1 ORDER BY t.trial_id"
                ),
                Some(id),
            ),
            Trials::Fronts => (
                format!(
                    "SELECT {select}, f.position FROM fronts f JOIN trials t ON t.trial_id = f.trial_id
                      ORDER BY f.context_id, f.position"
                ),
                None,
            ),
        };
        let error = |e| E::from(self.error(e));
        let mut statement = self.conn.prepare(&sql).map_err(error)?;
        let mut features = self
            .conn
            .prepare("SELECT feature, measured, penalized FROM trial_features WHERE trial_id = ?1")
            .map_err(error)?;
        let mut rows = match context {
            Some(id) => statement.query([id]),
            None => statement.query([]),
        }
        .map_err(error)?;
        while let Some(row) = rows.next().map_err(error)? {
            let read = || -> rusqlite::Result<(TrialRow, Option<String>)> {
                Ok((
                    TrialRow {
                        trial_id: row.get(0)?,
                        context_id: row.get(1)?,
                        generation: row.get(2)?,
                        individual: row.get(3)?,
                        success: row.get(4)?,
                        failure: None,
                        reason: row.get(6)?,
                        fall_time: row.get(7)?,
                        duration: row.get(8)?,
                        wall_time: row.get(9)?,
                        position: row.get(10)?,
                        params: HashMap::new(),
                        measured: FeatureValues::new(),
                        penalized: FeatureValues::new(),
                    },
                    row.get(5)?,
                ))
            };
            let (mut trial, failure) = read().map_err(error)?;
            trial.failure = self.failure(failure)?;
            trial.params = self.tuned_values(trial.trial_id)?;
            let values: Vec<(String, Option<f64>, Option<f64>)> = features
                .query_map([trial.trial_id], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))
                .and_then(|m| m.collect())
                .map_err(error)?;
            for (name, measured, penalized) in values {
                trial.measured.insert(name.clone(), measured);
                trial.penalized.insert(name, penalized);
            }
            each(trial)?;
        }
        Ok(())
    }

    /// A stored failure word as the enum.
    pub(crate) fn failure(&self, word: Option<String>) -> Result<Option<Failure>, StoreError> {
        word.map(|w| w.parse().map_err(|e: String| self.corrupt(e))).transpose()
    }
}
