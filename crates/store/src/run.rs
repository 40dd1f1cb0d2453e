//! The experiment a store belongs to (tables `run`, `meta`, `contexts`,
//! `parameters`, `objectives`, written once when the store is created), the
//! study that made it (`meta` rows `study`, `study.scale` and `study.stage`,
//! written by `gaitlab study`) and what a report shows of it: its description and totals.

use features::Context;
use rusqlite::{OptionalExtension, params};

use crate::explore::{ObjectiveRow, ParameterRow};
use crate::{NOW, PROGRAM_VERSION, Store, StoreError, schema};

/// What a new store records about its exploration.
#[derive(Debug, Clone, PartialEq)]
pub struct RunDescription {
    /// The config file, as given on the command line.
    pub config_path: String,
    /// Its text, verbatim.
    pub config_text: String,
    /// The canonical JSON of the validated config: a store is resumed only
    /// by the same canonical experiment.
    pub canonical: String,
    pub seed: i64,
    /// Θ_t in config order.
    pub contexts: Vec<Context>,
    /// The controller's whole parameter table, in its order.
    pub parameters: Vec<ParameterRow>,
    pub objectives: Vec<ObjectiveRow>,
}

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

/// The `gaitlab study NAME --scale SCALE` that made a store.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StudyRecord {
    pub name: String,
    pub scale: String,
    /// Which of the study's explorations the store holds: 1, or 2 for the
    /// stage 2 of a study that has one.
    pub stage: u8,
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
    /// Creates the tables and describes the experiment, in one transaction.
    pub(crate) fn create(&mut self, run: &RunDescription) -> Result<(), StoreError> {
        self.in_transaction(|tx| {
            tx.execute_batch(schema::EXPLORE)?;
            tx.execute(
                "INSERT INTO meta (key, value) VALUES ('schema.explore', ?1)",
                [schema::EXPLORE_SCHEMA_VERSION],
            )?;
            tx.execute(
                &format!(
                    "INSERT INTO run (id, config_path, config_text, experiment, seed, program_version, started_at)
                     VALUES (1, ?1, ?2, ?3, ?4, ?5, {NOW})"
                ),
                params![
                    run.config_path,
                    run.config_text,
                    run.canonical,
                    run.seed,
                    PROGRAM_VERSION
                ],
            )?;
            for (id, context) in run.contexts.iter().enumerate() {
                tx.execute(
                    "INSERT INTO contexts (context_id, label) VALUES (?1, ?2)",
                    params![id as i64, features::context_label(context)],
                )?;
                for (name, value) in context {
                    tx.execute(
                        "INSERT INTO context_values (context_id, name, value) VALUES (?1, ?2, ?3)",
                        params![id as i64, name, value],
                    )?;
                }
            }
            for p in &run.parameters {
                tx.execute(
                    "INSERT INTO parameters (param_index, id, unit, tuned, genome_index, min, max, base_value)
                     VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
                    params![
                        p.param_index,
                        p.id,
                        p.unit,
                        p.genome_index.is_some(),
                        p.genome_index,
                        p.min,
                        p.max,
                        p.base_value
                    ],
                )?;
            }
            for (index, objective) in run.objectives.iter().enumerate() {
                tx.execute(
                    "INSERT INTO objectives (objective_index, feature, direction, worst) VALUES (?1, ?2, ?3, ?4)",
                    params![
                        index as i64,
                        objective.feature,
                        objective.direction.as_str(),
                        objective.worst
                    ],
                )?;
            }
            Ok(())
        })
    }

    /// The canonical experiment of the store (None before it is created).
    pub fn experiment(&self) -> Result<Option<String>, StoreError> {
        if !self.has_table("run")? {
            return Ok(None);
        }
        self.conn
            .query_row("SELECT experiment FROM run WHERE id = 1", [], |row| row.get(0))
            .optional()
            .map_err(|e| self.error(e))
    }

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

    /// Records the study that runs its stages on this store; a store already
    /// recorded as this study is left as it is.
    pub fn record_study(&self, study: &StudyRecord) -> Result<(), StoreError> {
        if self.study()?.as_ref() == Some(study) {
            return Ok(());
        }
        self.write(
            "INSERT OR REPLACE INTO meta (key, value)
             VALUES ('study', ?1), ('study.scale', ?2), ('study.stage', ?3)",
            params![study.name, study.scale, study.stage.to_string()],
        )?;
        Ok(())
    }

    /// The study that made the store, if a study did.
    pub fn study(&self) -> Result<Option<StudyRecord>, StoreError> {
        let value = |key: &str| {
            self.conn
                .query_row("SELECT value FROM meta WHERE key = ?1", [key], |r| {
                    r.get::<_, String>(0)
                })
                .optional()
                .map_err(|e| self.error(e))
        };
        let (Some(name), Some(scale), Some(stage)) =
            (value("study")?, value("study.scale")?, value("study.stage")?)
        else {
            return Ok(None);
        };
        let stage =
            stage.parse().map_err(|_| self.corrupt(format!("meta study.stage {stage:?}")))?;
        Ok(Some(StudyRecord { name, scale, stage }))
    }

    /// Marks the exploration complete (first completion only).
    pub fn mark_finished(&self) -> Result<(), StoreError> {
        if self.run_record()?.is_some_and(|run| run.finished_at.is_some()) {
            return Ok(());
        }
        self.write(&format!("UPDATE run SET finished_at = {NOW} WHERE id = 1"), [])?;
        Ok(())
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
