//! The run store: one SQLite file per experiment, holding its config, every
//! trial (D_t), per-generation statistics, the fronts (D_Pf), the optimizer
//! checkpoints, and the tables each later command adds (D_s, correlation,
//! adaptation). The whole schema is in [`schema`]; this is the only crate
//! that speaks SQL. Every read and write is a typed method of [`Store`], one
//! module per phase:
//!
//! - [`run`]: the experiment a store belongs to, sessions, totals;
//! - [`explore`]: a generation and its front, committed together; D_t read back;
//! - [`trial_sets`]: stored solutions re-tested in given contexts (D_s, the
//!   adaptation trials), keyed by (solution, context);
//! - [`sensitivity`], [`adaptation`], [`correlation`]: those commands' tables;
//! - [`dump`]: everything deterministic, as text (to compare two stores).
//!
//! Each generation is written in one transaction together with the optimizer
//! state that follows it, so a killed process loses at most the generation in
//! flight and a rerun resumes exactly where the store left off; the later
//! phases commit their trials in batches the same way.

pub mod adaptation;
pub mod correlation;
pub mod dump;
pub mod explore;
mod generation;
#[cfg(feature = "inspect")]
pub mod inspect;
pub mod run;
pub mod schema;
pub mod sensitivity;
pub mod trial_sets;

use std::path::{Path, PathBuf};

use rusqlite::{Connection, OptionalExtension, params};

pub use adaptation::{Decision, IdentificationRow, OnlineRow};
pub use correlation::CorrelationRow;
pub use dump::{NON_DETERMINISTIC_COLUMNS, NON_DETERMINISTIC_TABLES};
pub use explore::{
    ContextRow, ContextTotals, FrontMember, FrontValues, GenerationRow, GenerationStat,
    ObjectiveRow, ParameterRow, TrialRow, Trials,
};
pub use generation::{Candidate, Checkpoint, FrontRequest, GenerationRecord};
pub use run::{RunDescription, RunRecord, RunTotals};
pub use sensitivity::{SensitivityStart, SolutionRow};
pub use trial_sets::{SolutionTrial, StoredTrial, TrialSet};

/// The program version stored with runs and sessions (the workspace's).
pub const PROGRAM_VERSION: &str = env!("CARGO_PKG_VERSION");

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
    /// A stored value this program cannot read (a damaged or foreign store).
    #[error("{path}: {message}")]
    Corrupt { path: PathBuf, message: String },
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

pub struct Store {
    conn: Connection,
    path: PathBuf,
    /// `parameters.param_index` of each gene, in genome order.
    genome_params: Vec<i64>,
}

/// The current time as stored (UTC, ISO 8601).
const NOW: &str = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

impl Store {
    /// Opens the store of the exploration `run` describes at `path`,
    /// creating it (and its folder) when missing. An existing store must
    /// belong to the same experiment (same canonical config); it is then
    /// resumed.
    pub fn open_exploration(path: &Path, run: &RunDescription) -> Result<Store, StoreError> {
        if let Some(folder) = path.parent().filter(|f| !f.as_os_str().is_empty() && !f.exists()) {
            std::fs::create_dir_all(folder)
                .map_err(|source| StoreError::Folder { path: path.to_owned(), source })?;
        }
        let mut store = Store::connect(path)?;
        match store.experiment()? {
            Some(stored) if stored == run.canonical => {}
            Some(stored) => {
                return Err(StoreError::DifferentConfig {
                    path: path.to_owned(),
                    differences: differences(&stored, &run.canonical),
                });
            }
            None => store.create(run)?,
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
        if store.experiment()?.is_none() {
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

    /// A transaction on the store.
    fn transaction(&mut self) -> Result<rusqlite::Transaction<'_>, StoreError> {
        let path = self.path.clone();
        self.conn.transaction().map_err(|source| StoreError::Sqlite { path, source })
    }

    /// Runs `work` in one transaction, committed when it succeeds.
    fn in_transaction<T>(
        &mut self,
        work: impl FnOnce(&rusqlite::Transaction) -> rusqlite::Result<T>,
    ) -> Result<T, StoreError> {
        let path = self.path.clone();
        let fail = |source| StoreError::Sqlite { path: path.clone(), source };
        let tx = self.transaction()?;
        let value = work(&tx).map_err(fail)?;
        tx.commit().map_err(fail)?;
        Ok(value)
    }

    fn error(&self, source: rusqlite::Error) -> StoreError {
        match source.sqlite_error_code() {
            // Some other file (a CSV, a log): refuse it, never touch it.
            Some(rusqlite::ErrorCode::NotADatabase) => {
                StoreError::NotAStore { path: self.path.clone() }
            }
            _ => StoreError::Sqlite { path: self.path.clone(), source },
        }
    }

    fn corrupt(&self, message: impl Into<String>) -> StoreError {
        StoreError::Corrupt { path: self.path.clone(), message: message.into() }
    }

    /// Whether the store has a table of that name (the tables of a phase
    /// exist once its command ran).
    fn has_table(&self, name: &str) -> Result<bool, StoreError> {
        table_exists(&self.conn, name).map_err(|e| self.error(e))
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
                params![command, PROGRAM_VERSION, workers as i64],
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

    /// Everything deterministic in the store, as text (see [`dump`]).
    pub fn dump(&self) -> Result<String, StoreError> {
        dump::deterministic_dump(&self.conn).map_err(|e| self.error(e))
    }
}

fn table_exists(conn: &Connection, name: &str) -> rusqlite::Result<bool> {
    conn.query_row(
        "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?1",
        [name],
        |r| r.get(0),
    )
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
