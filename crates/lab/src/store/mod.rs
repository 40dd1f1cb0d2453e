//! The run store: one SQLite file holding an experiment's config, every trial
//! (D_t), per-generation statistics, the fronts (D_Pf) and the optimizer
//! checkpoints. See `schema` for the tables.
//!
//! Each generation is written in one transaction together with the optimizer
//! state that follows it, so a killed process loses at most the generation in
//! flight and a rerun resumes exactly where the store left off.

mod dump;
pub(crate) mod read;
mod report_read;
pub mod schema;
pub(crate) mod write;

use std::path::{Path, PathBuf};

use rusqlite::{Connection, OptionalExtension, params};

use crate::config::Experiment;

pub use dump::{NON_DETERMINISTIC_COLUMNS, NON_DETERMINISTIC_TABLES, deterministic_dump};
pub use read::{ContextRow, ContextTotals, FrontMember, ParameterRow};
pub use report_read::{
    FrontValues, GenerationRow, GenerationStat, ObjectiveRow, RunRecord, RunTotals,
};
pub use write::{FrontRequest, GenerationRecord};

/// Whether the store has a table of that name (the tables of a phase exist
/// once its command ran).
pub fn table_exists(conn: &Connection, name: &str) -> rusqlite::Result<bool> {
    conn.query_row(
        "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?1",
        [name],
        |r| r.get(0),
    )
}

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("{path}: {source}")]
    Sqlite { path: PathBuf, source: rusqlite::Error },
    #[error("{path}: cannot create its folder: {source}")]
    Folder { path: PathBuf, source: std::io::Error },
    #[error("{path} is not a gaitlab store; choose another file with --store")]
    NotAStore { path: PathBuf },
    #[error("{path} does not exist")]
    Missing { path: PathBuf },
    #[error(
        "{path} has exploration schema version {found}, this program writes version {expected}"
    )]
    SchemaVersion { path: PathBuf, found: String, expected: &'static str },
    #[error(
        "{path} was made with a different experiment config, so it is not resumed and not overwritten; \
         differences (stored → now): {}. Use the original config, or another store with --store",
        differences.join("; ")
    )]
    DifferentConfig { path: PathBuf, differences: Vec<String> },
    #[error("{path}: corrupt checkpoint of context {context_id}: {message}")]
    Checkpoint { path: PathBuf, context_id: usize, message: String },
}

impl StoreError {
    /// Whether the user's input is at fault (wrong file), not the work.
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            StoreError::NotAStore { .. }
                | StoreError::Missing { .. }
                | StoreError::DifferentConfig { .. }
        )
    }
}

/// The optimizer state after `generations_done` committed generations.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    pub generations_done: usize,
    pub optimizer: String,
}

pub struct Store {
    conn: Connection,
    path: PathBuf,
    /// `parameters.param_index` of each gene, in genome order.
    genome_params: Vec<i64>,
}

pub(crate) const NOW: &str = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

impl Store {
    /// Opens the store of an exploration of `experiment` at `path`, creating
    /// it (and its folder) when missing. An existing store must belong to the
    /// same experiment (same canonical config); it is then resumed.
    pub fn open_exploration(path: &Path, experiment: &Experiment) -> Result<Store, StoreError> {
        if let Some(folder) = path.parent().filter(|f| !f.as_os_str().is_empty() && !f.exists()) {
            std::fs::create_dir_all(folder)
                .map_err(|source| StoreError::Folder { path: path.to_owned(), source })?;
        }
        let mut store = Store::connect(path)?;
        let canonical = experiment.canonical().to_string();
        match store.stored_experiment()? {
            Some(stored) if stored == canonical => {}
            Some(stored) => {
                return Err(StoreError::DifferentConfig {
                    path: path.to_owned(),
                    differences: differences(&stored, &canonical),
                });
            }
            None => store.create(experiment, &canonical)?,
        }
        store.check_version()?;
        store.genome_params = store.load_genome_params()?;
        Ok(store)
    }

    /// Opens an existing store for reading or for adding a later command's tables.
    pub fn open_existing(path: &Path) -> Result<Store, StoreError> {
        if !path.is_file() {
            return Err(StoreError::Missing { path: path.to_owned() });
        }
        let mut store = Store::connect(path)?;
        if store.stored_experiment()?.is_none() {
            return Err(StoreError::NotAStore { path: path.to_owned() });
        }
        store.check_version()?;
        store.genome_params = store.load_genome_params()?;
        Ok(store)
    }

    fn connect(path: &Path) -> Result<Store, StoreError> {
        let conn = Connection::open(path)
            .map_err(|source| StoreError::Sqlite { path: path.to_owned(), source })?;
        let store = Store { conn, path: path.to_owned(), genome_params: Vec::new() };
        // Rollback journal + full sync: each committed generation survives a
        // kill; concurrent readers (e.g. a test watching progress) wait.
        store
            .conn
            .execute_batch(
                "PRAGMA foreign_keys = ON; PRAGMA synchronous = FULL; PRAGMA busy_timeout = 10000;",
            )
            .map_err(|e| store.error(e))?;
        Ok(store)
    }

    /// The path of the store file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The connection, for commands that add their own tables (see `schema`).
    pub fn connection(&self) -> &Connection {
        &self.conn
    }

    /// A transaction on the store, for commands that commit their own tables.
    pub(crate) fn transaction(&mut self) -> Result<rusqlite::Transaction<'_>, StoreError> {
        let path = self.path.clone();
        self.conn.transaction().map_err(|source| StoreError::Sqlite { path, source })
    }

    pub(crate) fn error(&self, source: rusqlite::Error) -> StoreError {
        match source.sqlite_error_code() {
            // Some other file (a CSV, a log): refuse it, never touch it.
            Some(rusqlite::ErrorCode::NotADatabase) => {
                StoreError::NotAStore { path: self.path.clone() }
            }
            _ => StoreError::Sqlite { path: self.path.clone(), source },
        }
    }

    /// The canonical experiment of an existing store; None for a new (empty)
    /// file, or one left empty by a kill before its first commit.
    fn stored_experiment(&self) -> Result<Option<String>, StoreError> {
        let tables: i64 = self
            .conn
            .query_row("SELECT count(*) FROM sqlite_master WHERE type = 'table'", [], |row| {
                row.get(0)
            })
            .map_err(|e| self.error(e))?;
        if tables == 0 {
            return Ok(None);
        }
        if !table_exists(&self.conn, "meta").map_err(|e| self.error(e))? {
            return Err(StoreError::NotAStore { path: self.path.clone() });
        }
        self.conn
            .query_row("SELECT experiment FROM run WHERE id = 1", [], |row| row.get(0))
            .optional()
            .map_err(|e| self.error(e))
    }

    fn check_version(&self) -> Result<(), StoreError> {
        let found: Option<String> = self
            .conn
            .query_row("SELECT value FROM meta WHERE key = 'schema.explore'", [], |row| row.get(0))
            .optional()
            .map_err(|e| self.error(e))?;
        match found {
            Some(found) if found != schema::EXPLORE_SCHEMA_VERSION => {
                Err(StoreError::SchemaVersion {
                    path: self.path.clone(),
                    found,
                    expected: schema::EXPLORE_SCHEMA_VERSION,
                })
            }
            _ => Ok(()),
        }
    }

    /// Creates the tables and describes the experiment, in one transaction.
    fn create(&mut self, experiment: &Experiment, canonical: &str) -> Result<(), StoreError> {
        let path = self.path.clone();
        let fail = |source| StoreError::Sqlite { path: path.clone(), source };
        let tx = self.conn.transaction().map_err(fail)?;
        tx.execute_batch(schema::CREATE).map_err(fail)?;
        tx.execute(
            "INSERT INTO meta (key, value) VALUES ('schema.explore', ?1)",
            [schema::EXPLORE_SCHEMA_VERSION],
        )
        .map_err(fail)?;
        tx.execute(
            &format!(
                "INSERT INTO run (id, config_path, config_text, experiment, seed, program_version, started_at)
                 VALUES (1, ?1, ?2, ?3, ?4, ?5, {NOW})"
            ),
            params![
                experiment.path.display().to_string(),
                experiment.text,
                canonical,
                // TOML integers are i64, so a config's seed always fits.
                experiment.seed as i64,
                crate::PROGRAM_VERSION
            ],
        )
        .map_err(fail)?;
        for (id, point) in experiment.contexts.points.iter().enumerate() {
            tx.execute(
                "INSERT INTO contexts (context_id, label) VALUES (?1, ?2)",
                params![id as i64, crate::config::Contexts::label(point)],
            )
            .map_err(fail)?;
            for (name, value) in point {
                tx.execute(
                    "INSERT INTO context_values (context_id, name, value) VALUES (?1, ?2, ?3)",
                    params![id as i64, name, value],
                )
                .map_err(fail)?;
            }
        }
        let space = &experiment.space;
        for (index, (spec, base)) in space.specs.iter().zip(&space.base).enumerate() {
            let gene = space.tuned.iter().position(|p| p.spec_index == index);
            let (min, max) =
                gene.map_or((spec.min, spec.max), |g| (space.tuned[g].min, space.tuned[g].max));
            tx.execute(
                "INSERT INTO parameters (param_index, id, unit, tuned, genome_index, min, max, base_value)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
                params![index as i64, spec.id, spec.unit, gene.is_some(), gene.map(|g| g as i64), min, max, base],
            )
            .map_err(fail)?;
        }
        for (index, objective) in experiment.objectives.iter().enumerate() {
            tx.execute(
                "INSERT INTO objectives (objective_index, feature, direction, worst) VALUES (?1, ?2, ?3, ?4)",
                params![index as i64, objective.feature, objective.direction_name(), objective.worst()],
            )
            .map_err(fail)?;
        }
        tx.commit().map_err(fail)
    }

    fn load_genome_params(&self) -> Result<Vec<i64>, StoreError> {
        let mut statement = self
            .conn
            .prepare("SELECT param_index FROM parameters WHERE tuned = 1 ORDER BY genome_index")
            .map_err(|e| self.error(e))?;
        let rows = statement.query_map([], |row| row.get(0)).map_err(|e| self.error(e))?;
        rows.collect::<Result<_, _>>().map_err(|e| self.error(e))
    }

    /// Records the start of an invocation; returns its session id.
    pub fn begin_session(&self, command: &str, workers: usize) -> Result<i64, StoreError> {
        self.conn
            .execute(
                &format!("INSERT INTO sessions (command, program_version, workers, started_at) VALUES (?1, ?2, ?3, {NOW})"),
                params![command, crate::PROGRAM_VERSION, workers as i64],
            )
            .map_err(|e| self.error(e))?;
        Ok(self.conn.last_insert_rowid())
    }

    pub fn end_session(&self, session_id: i64) -> Result<(), StoreError> {
        self.conn
            .execute(
                &format!("UPDATE sessions SET ended_at = {NOW} WHERE session_id = ?1"),
                [session_id],
            )
            .map_err(|e| self.error(e))?;
        Ok(())
    }

    /// Marks the exploration complete (first completion only).
    pub fn mark_finished(&self) -> Result<(), StoreError> {
        self.conn
            .execute(
                &format!("UPDATE run SET finished_at = {NOW} WHERE id = 1 AND finished_at IS NULL"),
                [],
            )
            .map_err(|e| self.error(e))?;
        Ok(())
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
}

/// Human-readable differences between two canonical experiments: each leaf
/// (dotted path) that differs, with both values (shortened).
fn differences(stored: &str, now: &str) -> Vec<String> {
    let parse = |text: &str| {
        serde_json::from_str::<serde_json::Value>(text).unwrap_or(serde_json::Value::Null)
    };
    let mut found = Vec::new();
    diff("", Some(&parse(stored)), Some(&parse(now)), &mut found);
    if found.is_empty() { vec!["(formatting of the stored experiment)".to_owned()] } else { found }
}

fn diff(
    path: &str,
    a: Option<&serde_json::Value>,
    b: Option<&serde_json::Value>,
    found: &mut Vec<String>,
) {
    use serde_json::Value;
    if a == b {
        return;
    }
    if let (Some(Value::Object(a)), Some(Value::Object(b))) = (a, b) {
        let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
        for key in keys {
            let path = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
            diff(&path, a.get(key), b.get(key), found);
        }
        return;
    }
    let show = |value: Option<&Value>| {
        let text = value.map_or("(absent)".to_owned(), Value::to_string);
        if text.chars().count() > 80 {
            format!("{}…", text.chars().take(80).collect::<String>())
        } else {
            text
        }
    };
    found.push(format!("{path}: {} → {}", show(a), show(b)));
}
