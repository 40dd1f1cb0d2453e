//! Reading what a results report shows: the run's description and totals,
//! the objectives, per-generation statistics and the fronts' objective
//! values. Plain rows; the report command turns them into figures.

use rusqlite::OptionalExtension;

use super::{Store, StoreError};

/// The `run` row.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    pub config_path: String,
    pub config_text: String,
    pub seed: i64,
    pub program_version: String,
    pub started_at: String,
    pub finished_at: Option<String>,
    /// The canonical experiment (JSON), as compared on resume.
    pub experiment: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ObjectiveRow {
    pub feature: String,
    /// `minimize` or `maximize`.
    pub direction: String,
}

/// One `generations` row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenerationRow {
    pub context_id: i64,
    pub generation: i64,
    pub trials: i64,
    pub successes: i64,
    pub failures: i64,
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

/// Totals over every stored exploration trial.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunTotals {
    pub trials: i64,
    pub successes: i64,
    /// Time walked: the whole duration, or up to the fall, s.
    pub simulated_s: f64,
    /// Computer time of the trials, summed, s.
    pub trial_wall_s: f64,
    /// Elapsed time of the generations, s.
    pub generation_wall_s: f64,
}

impl Store {
    pub fn run_record(&self) -> Result<Option<RunRecord>, StoreError> {
        self.conn
            .query_row(
                "SELECT config_path, config_text, seed, program_version, started_at, finished_at, experiment
                   FROM run WHERE id = 1",
                [],
                |r| {
                    Ok(RunRecord {
                        config_path: r.get(0)?,
                        config_text: r.get(1)?,
                        seed: r.get(2)?,
                        program_version: r.get(3)?,
                        started_at: r.get(4)?,
                        finished_at: r.get(5)?,
                        experiment: r.get(6)?,
                    })
                },
            )
            .optional()
            .map_err(|e| self.error(e))
    }

    /// The objectives in their order.
    pub fn objective_rows(&self) -> Result<Vec<ObjectiveRow>, StoreError> {
        self.conn
            .prepare("SELECT feature, direction FROM objectives ORDER BY objective_index")
            .and_then(|mut s| {
                s.query_map([], |r| Ok(ObjectiveRow { feature: r.get(0)?, direction: r.get(1)? }))?
                    .collect()
            })
            .map_err(|e| self.error(e))
    }

    /// Every committed generation, by context and generation.
    pub fn generation_rows(&self) -> Result<Vec<GenerationRow>, StoreError> {
        self.conn
            .prepare(
                "SELECT context_id, generation, trials, successes, failures FROM generations ORDER BY context_id, generation",
            )
            .and_then(|mut s| {
                s.query_map([], |r| {
                    Ok(GenerationRow {
                        context_id: r.get(0)?,
                        generation: r.get(1)?,
                        trials: r.get(2)?,
                        successes: r.get(3)?,
                        failures: r.get(4)?,
                    })
                })?
                .collect()
            })
            .map_err(|e| self.error(e))
    }

    /// The per-generation statistics of `features`.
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

    /// Every front member with the penalized values (what the optimizer
    /// saw) of `features`, by context and position.
    pub fn front_values(&self, features: &[String]) -> Result<Vec<FrontValues>, StoreError> {
        let members: Vec<(i64, i64, i64)> = self
            .conn
            .prepare(
                "SELECT context_id, position, trial_id FROM fronts ORDER BY context_id, position",
            )
            .and_then(|mut s| s.query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))?.collect())
            .map_err(|e| self.error(e))?;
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
                            .query_row(rusqlite::params![trial_id, f], |r| r.get(0))
                            .optional()
                            .map(Option::flatten)
                    })
                    .collect::<Result<_, _>>()
                    .map_err(|e| self.error(e))?;
                Ok(FrontValues { context_id, position, trial_id, values })
            })
            .collect()
    }

    pub fn run_totals(&self) -> Result<RunTotals, StoreError> {
        let (trials, successes, simulated_s, trial_wall_s) = self
            .conn
            .query_row(
                "SELECT count(*), coalesce(sum(success), 0),
                        coalesce(sum(CASE WHEN success THEN duration ELSE coalesce(fall_time, duration) END), 0.0),
                        coalesce(sum(wall_time), 0.0)
                   FROM trials",
                [],
                |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)),
            )
            .map_err(|e| self.error(e))?;
        let generation_wall_s = self
            .conn
            .query_row("SELECT coalesce(sum(wall_time), 0.0) FROM generations", [], |r| r.get(0))
            .map_err(|e| self.error(e))?;
        Ok(RunTotals { trials, successes, simulated_s, trial_wall_s, generation_wall_s })
    }
}
