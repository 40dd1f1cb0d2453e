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
//! - [`dump`]: everything deterministic, as text (to compare two stores);
//! - [`lock`]: one writer at a time; [`check`]: a damaged store refused at open.
//!
//! Each generation is written in one transaction together with the optimizer
//! state that follows it, so a killed process loses at most the generation in
//! flight and a rerun resumes exactly where the store left off; the later
//! phases commit their trials in batches the same way.
//!
//! Any number of commands may read a store; one at a time writes it. A
//! store is opened without a lock; the first write (or
//! [`Store::begin_session`], or [`Store::ensure_writable`] before work that
//! will be written) takes the store's [`lock`] for the rest of the command,
//! and is refused while another process holds it. A store that cannot be
//! written (its file or folder is read-only) serves every command that has
//! nothing to write.

pub mod adaptation;
mod check;
pub mod correlation;
pub mod dump;
pub mod explore;
mod generation;
#[cfg(feature = "inspect")]
pub mod inspect;
pub mod lock;
pub mod run;
pub mod schema;
pub mod sensitivity;
pub mod trial_sets;

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use rusqlite::{Connection, OptionalExtension, params};

use lock::{Refused, WriteLock};

pub use adaptation::{Decision, IdentificationRow, OnlineRow};
pub use correlation::CorrelationRow;
pub use dump::{NON_DETERMINISTIC_COLUMNS, NON_DETERMINISTIC_TABLES};
pub use explore::{
    ContextRow, ContextTotals, FrontMember, FrontValues, GenerationRow, GenerationStat,
    ObjectiveRow, ParameterRow, TrialRow, Trials,
};
pub use generation::{Candidate, Checkpoint, FrontRequest, GenerationRecord};
pub use lock::lock_path;
pub use run::{RunDescription, RunRecord, RunTotals, StudyRecord};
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
    #[error("{path} is not a gaitlab store")]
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
    /// The file fails SQLite's integrity check, lacks a table or column its
    /// commands wrote, or lost rows of a committed generation.
    #[error("{path} is damaged: {problem}. Nothing was changed. {recovery}")]
    Damaged { path: PathBuf, problem: String, recovery: String },
    #[error(
        "{path} is being written by {holder}; one command writes a store at a time. Wait until \
         it ends (export and report can read the store meanwhile), or write into another store"
    )]
    Locked { path: PathBuf, holder: String },
    #[error(
        "{path} is read-only ({why}), and this command has to write to it; make the file and its \
         folder writable, or work on a writable copy"
    )]
    ReadOnly { path: PathBuf, why: String },
    #[error("{}: cannot lock the store: {source}", lock::lock_path(path).display())]
    Lock { path: PathBuf, source: std::io::Error },
}

impl StoreError {
    /// Whether the user's input is at fault (wrong file), not the work.
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            StoreError::NotAStore { .. }
                | StoreError::Missing { .. }
                | StoreError::DifferentConfig { .. }
                | StoreError::Damaged { .. }
                | StoreError::Locked { .. }
                | StoreError::ReadOnly { .. }
        )
    }
}

pub struct Store {
    conn: Connection,
    path: PathBuf,
    /// `parameters.param_index` of each gene, in genome order.
    genome_params: Vec<i64>,
    /// Whether this command may write, found out at its first write.
    access: RefCell<Access>,
}

/// What this command may do to the store.
#[derive(Debug)]
enum Access {
    /// Nothing written yet: the lock is taken when something is.
    Reading,
    /// This command holds the store's lock (released when it is dropped).
    Writing(#[expect(dead_code, reason = "held for its drop")] WriteLock),
    /// Nothing can be written (why): the file or its folder is read-only.
    ReadOnly(String),
}

/// An invocation recorded in `sessions` ([`Store::begin_session`]); none on
/// a read-only store.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Session(Option<i64>);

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
        match store.checked()? {
            Some(stored) if stored == run.canonical => {
                // Locked now if it can be written: a second explore is refused at once.
                store.may_write()?;
            }
            Some(stored) => {
                return Err(StoreError::DifferentConfig {
                    path: path.to_owned(),
                    differences: differences(&stored, &run.canonical),
                });
            }
            None => store.create(run)?,
        }
        store.genome_params = store.load_genome_params()?;
        Ok(store)
    }

    /// Opens an existing store for reading or for adding a later command's tables.
    pub fn open_existing(path: &Path) -> Result<Store, StoreError> {
        if !path.is_file() {
            return Err(StoreError::Missing { path: path.to_owned() });
        }
        let mut store = Store::connect(path)?;
        if store.checked()?.is_none() {
            return Err(StoreError::NotAStore { path: path.to_owned() });
        }
        store.genome_params = store.load_genome_params()?;
        Ok(store)
    }

    fn connect(path: &Path) -> Result<Store, StoreError> {
        let conn = Connection::open(path)
            .map_err(|source| StoreError::Sqlite { path: path.to_owned(), source })?;
        let store = Store {
            conn,
            path: path.to_owned(),
            genome_params: Vec::new(),
            access: RefCell::new(Access::Reading),
        };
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

    /// Makes sure that this command may write the store, taking its lock
    /// (held until the store is dropped): call it before work whose results
    /// will be stored, so that a store that cannot take them is refused
    /// before the work, not after. Every write calls it.
    pub fn ensure_writable(&self) -> Result<(), StoreError> {
        if self.may_write()? {
            Ok(())
        } else {
            let Access::ReadOnly(why) = &*self.access.borrow() else {
                unreachable!("may_write is false only for a read-only store")
            };
            Err(StoreError::ReadOnly { path: self.path.clone(), why: why.clone() })
        }
    }

    /// Takes the lock unless the store is read-only: whether this command
    /// may write. Err when another process holds the lock.
    fn may_write(&self) -> Result<bool, StoreError> {
        let mut access = self.access.borrow_mut();
        if let Access::Reading = *access {
            let read_only =
                self.conn.is_readonly(rusqlite::DatabaseName::Main).map_err(|e| self.error(e))?;
            *access = if read_only {
                Access::ReadOnly("the file is not writable".to_owned())
            } else {
                let now: String = self
                    .conn
                    .query_row(&format!("SELECT {NOW}"), [], |r| r.get(0))
                    .map_err(|e| self.error(e))?;
                match WriteLock::take(&self.path, &now) {
                    Ok(lock) => Access::Writing(lock),
                    Err(Refused::ReadOnly(why)) => Access::ReadOnly(why),
                    Err(Refused::Held(holder)) => {
                        return Err(StoreError::Locked {
                            path: self.path.clone(),
                            holder: lock::describe(&holder),
                        });
                    }
                    Err(Refused::Failed(source)) => {
                        return Err(StoreError::Lock { path: self.path.clone(), source });
                    }
                }
            };
        }
        Ok(matches!(*access, Access::Writing(_)))
    }

    /// A transaction that writes the store.
    fn transaction(&mut self) -> Result<rusqlite::Transaction<'_>, StoreError> {
        self.ensure_writable()?;
        let path = self.path.clone();
        self.conn.transaction().map_err(|source| classify(&path, source))
    }

    /// Runs `work` in one transaction, committed when it succeeds.
    fn in_transaction<T>(
        &mut self,
        work: impl FnOnce(&rusqlite::Transaction) -> rusqlite::Result<T>,
    ) -> Result<T, StoreError> {
        let path = self.path.clone();
        let fail = |source| classify(&path, source);
        let tx = self.transaction()?;
        let value = work(&tx).map_err(fail)?;
        tx.commit().map_err(fail)?;
        Ok(value)
    }

    /// One statement that writes the store.
    fn write(&self, sql: &str, values: impl rusqlite::Params) -> Result<usize, StoreError> {
        self.ensure_writable()?;
        self.conn.execute(sql, values).map_err(|e| self.error(e))
    }

    fn error(&self, source: rusqlite::Error) -> StoreError {
        classify(&self.path, source)
    }

    fn corrupt(&self, message: impl Into<String>) -> StoreError {
        StoreError::Corrupt { path: self.path.clone(), message: message.into() }
    }

    /// Whether the store has a table of that name (the tables of a phase
    /// exist once its command ran).
    fn has_table(&self, name: &str) -> Result<bool, StoreError> {
        table_exists(&self.conn, name).map_err(|e| self.error(e))
    }

    pub(crate) fn check_version(&self) -> Result<(), StoreError> {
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

    /// Records the start of an invocation, taking the store's lock: a
    /// second writer is refused here. On a read-only store nothing is
    /// recorded (the command may still have nothing to write).
    pub fn begin_session(&self, command: &str, workers: usize) -> Result<Session, StoreError> {
        if !self.may_write()? {
            return Ok(Session(None));
        }
        self.write(
            &format!("INSERT INTO sessions (command, program_version, workers, started_at) VALUES (?1, ?2, ?3, {NOW})"),
            params![command, PROGRAM_VERSION, workers as i64],
        )?;
        Ok(Session(Some(self.conn.last_insert_rowid())))
    }

    pub fn end_session(&self, session: Session) -> Result<(), StoreError> {
        if let Session(Some(id)) = session {
            self.write(
                &format!("UPDATE sessions SET ended_at = {NOW} WHERE session_id = ?1"),
                [id],
            )?;
        }
        Ok(())
    }

    /// Everything deterministic in the store, as text (see [`dump`]).
    pub fn dump(&self) -> Result<String, StoreError> {
        dump::deterministic_dump(&self.conn).map_err(|e| self.error(e))
    }
}

/// A store error from SQLite's: a file that is no database, a damaged one,
/// one that cannot be written, or any other failure.
fn classify(path: &Path, source: rusqlite::Error) -> StoreError {
    use rusqlite::ErrorCode;
    match source.sqlite_error_code() {
        // Some other file (a CSV, a log): refuse it, never touch it.
        Some(ErrorCode::NotADatabase) => StoreError::NotAStore { path: path.to_owned() },
        Some(ErrorCode::DatabaseCorrupt) => StoreError::Damaged {
            path: path.to_owned(),
            problem: format!("SQLite reads it as corrupt ({source})"),
            recovery: check::RECOVERY.to_owned(),
        },
        Some(ErrorCode::ReadOnly) => {
            StoreError::ReadOnly { path: path.to_owned(), why: source.to_string() }
        }
        _ => StoreError::Sqlite { path: path.to_owned(), source },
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
