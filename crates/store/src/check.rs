//! The checks every open makes, before anything is read for the command or
//! written: SQLite's own integrity check (`PRAGMA quick_check`; skipped
//! while another command writes the store, which ran it itself), the tables
//! and columns of each phase the store went through (those of
//! [`schema`](crate::schema), by the `schema.<phase>` rows of `meta`), and
//! that every committed generation holds all its trials. A store that fails
//! one is refused with what is wrong and how to recover; it is not touched.

use std::collections::{BTreeMap, BTreeSet};

use rusqlite::{Connection, OptionalExtension};

use crate::{Store, StoreError, schema};

/// How to get a sound store again, whatever the damage.
pub(crate) const RECOVERY: &str = "To recover, explore again into a new store from the same \
     config (`gaitlab explore CONFIG --store NEW.sqlite`: the same config and seed give the same \
     trials), then rerun the later commands on it";

/// Tables a phase gained after its first version: a store older than them
/// lacks them, and the phase's next command creates them.
const ADDED_LATER: [&str; 2] = ["adaptation_online", "adaptation_trials_used"];

/// Problems quoted in a message; the rest are counted.
const SHOWN: usize = 3;

/// A table's columns as `PRAGMA table_info` gives them: name, declared
/// type, NOT NULL, position in the primary key.
type Columns = Vec<(String, String, bool, i64)>;

impl Store {
    /// Checks the store as opened; its canonical experiment, None for a new
    /// (empty) file.
    pub(crate) fn checked(&self) -> Result<Option<String>, StoreError> {
        self.check_integrity()?;
        let tables: i64 = self
            .conn
            .query_row("SELECT count(*) FROM sqlite_master WHERE type = 'table'", [], |r| r.get(0))
            .map_err(|e| self.error(e))?;
        if tables == 0 {
            return Ok(None);
        }
        if !self.has_table("meta")? {
            return Err(StoreError::NotAStore { path: self.path.clone() });
        }
        self.check_version()?;
        self.check_schema()?;
        let experiment = self.experiment()?;
        if experiment.is_none() {
            return Err(self.damaged("its `run` row (the experiment it belongs to) is missing"));
        }
        self.check_generations()?;
        Ok(experiment)
    }

    fn check_integrity(&self) -> Result<(), StoreError> {
        // A writer checked the file when it started; checking it again
        // would hold it (about 13 ms per MB) while the writer waits to commit.
        if crate::lock::is_held(&self.path) {
            return Ok(());
        }
        let found: Vec<String> = self
            .conn
            .prepare(&format!("PRAGMA quick_check({})", SHOWN + 1))
            .and_then(|mut s| s.query_map([], |r| r.get(0))?.collect())
            .map_err(|e| match e.sqlite_error_code() {
                Some(rusqlite::ErrorCode::DatabaseCorrupt) => {
                    self.damaged(format!("SQLite reads it as corrupt ({e})"))
                }
                _ => self.error(e),
            })?;
        if found == ["ok"] {
            return Ok(());
        }
        Err(self.damaged(format!(
            "it fails SQLite's integrity check ({}{})",
            found.iter().take(SHOWN).cloned().collect::<Vec<_>>().join("; "),
            if found.len() > SHOWN { "; …" } else { "" }
        )))
    }

    /// Every table of every phase in `meta`, with its columns.
    fn check_schema(&self) -> Result<(), StoreError> {
        // The exploration's tables, whatever `meta` says, and those of the later phases.
        let mut phases: BTreeSet<String> = self
            .conn
            .prepare("SELECT key FROM meta WHERE key LIKE 'schema.%'")
            .and_then(|mut s| s.query_map([], |r| r.get(0))?.collect())
            .map_err(|e| self.error(e))?;
        phases.insert("schema.explore".to_owned());
        let mut problems = Vec::new();
        for phase in &phases {
            let Some(ddl) = phase_tables(phase) else { continue };
            let expected = tables_of(&ddl).expect("the schema's own tables are valid SQL");
            let found = (|| {
                let mut found = BTreeMap::new();
                for table in expected.keys() {
                    if crate::table_exists(&self.conn, table)? {
                        found.insert(table.clone(), columns(&self.conn, table)?);
                    }
                }
                Ok(found)
            })()
            .map_err(|e| self.error(e))?;
            for (table, columns) in &expected {
                match found.get(table) {
                    None if ADDED_LATER.contains(&table.as_str()) => {}
                    None => problems.push(format!("table `{table}` is missing")),
                    Some(stored) if stored != columns => problems.push(format!(
                        "table `{table}` has the columns ({}), not ({})",
                        names(stored),
                        names(columns)
                    )),
                    Some(_) => {}
                }
            }
        }
        match problems.len() {
            0 => Ok(()),
            n => Err(self.damaged(format!(
                "{}{}",
                problems[..n.min(SHOWN)].join("; "),
                if n > SHOWN { format!("; and {} more", n - SHOWN) } else { String::new() }
            ))),
        }
    }

    /// Every committed generation has all its trials, and each context's
    /// checkpoint follows its last generation: rows deleted by hand (or
    /// lost) would make a resumed exploration quietly incomplete.
    fn check_generations(&self) -> Result<(), StoreError> {
        let problems = (|| -> rusqlite::Result<Vec<String>> {
            // One read transaction: the three queries see the same commits.
            let tx = self.conn.unchecked_transaction()?;
            let mut problems: Vec<String> = tx
                .prepare(
                    "SELECT c.label, g.generation, g.trials,
                            (SELECT count(*) FROM trials t
                              WHERE t.context_id = g.context_id AND t.generation = g.generation) AS stored
                       FROM generations g JOIN contexts c USING (context_id)
                      WHERE stored != g.trials
                      ORDER BY g.context_id, g.generation",
                )?
                .query_map([], |r| {
                    let (label, generation, trials, stored): (String, i64, i64, i64) =
                        (r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?);
                    Ok(format!(
                        "generation {generation} of {label} has {stored} of its {trials} trials"
                    ))
                })?
                .collect::<Result<_, _>>()?;
            problems.extend(
                tx.prepare(
                    "SELECT c.label, t.generation, count(*) FROM trials t JOIN contexts c USING (context_id)
                      WHERE NOT EXISTS (SELECT 1 FROM generations g
                                         WHERE g.context_id = t.context_id AND g.generation = t.generation)
                      GROUP BY t.context_id, t.generation ORDER BY t.context_id, t.generation",
                )?
                .query_map([], |r| {
                    let (label, generation, trials): (String, i64, i64) =
                        (r.get(0)?, r.get(1)?, r.get(2)?);
                    Ok(format!(
                        "{trials} trials of {label} belong to generation {generation}, which is not recorded"
                    ))
                })?
                .collect::<Result<Vec<_>, _>>()?,
            );
            problems.extend(
                tx.prepare(
                    "SELECT c.label, k.generations_done,
                            (SELECT count(*) FROM generations g WHERE g.context_id = k.context_id) AS stored
                       FROM checkpoints k JOIN contexts c USING (context_id)
                      WHERE stored != k.generations_done ORDER BY k.context_id",
                )?
                .query_map([], |r| {
                    let (label, done, stored): (String, i64, i64) =
                        (r.get(0)?, r.get(1)?, r.get(2)?);
                    Ok(format!(
                        "the optimizer of {label} is at generation {done}, but {stored} generations are recorded"
                    ))
                })?
                .collect::<Result<Vec<_>, _>>()?,
            );
            Ok(problems)
        })()
        .map_err(|e| self.error(e))?;
        match problems.len() {
            0 => Ok(()),
            n => Err(self.damaged(format!(
                "rows of committed generations are missing ({}{})",
                problems[..n.min(SHOWN)].join("; "),
                if n > SHOWN { format!("; and {} more", n - SHOWN) } else { String::new() }
            ))),
        }
    }

    /// A [`StoreError::Damaged`] with the way back and, when the file can
    /// still be read, what it was made from and how far it got.
    fn damaged(&self, problem: impl Into<String>) -> StoreError {
        let config: Option<String> = self
            .conn
            .query_row("SELECT config_path FROM run WHERE id = 1", [], |r| r.get(0))
            .optional()
            .ok()
            .flatten();
        let mut recovery = match &config {
            Some(config) => RECOVERY.replacen("CONFIG", config, 1),
            None => RECOVERY.to_owned(),
        };
        if let Some(complete) = self.complete_generations().ok().filter(|c| !c.is_empty()) {
            let shown: Vec<String> = complete
                .iter()
                .map(|(label, n)| match n {
                    0 => format!("none of {label}"),
                    1 => format!("generation 0 of {label}"),
                    n => format!("generations 0–{} of {label}", n - 1),
                })
                .collect();
            recovery.push_str(&format!(
                ". The last good generations it still holds: {}; a new store runs them again",
                shown.join(", ")
            ));
        }
        StoreError::Damaged { path: self.path.clone(), problem: problem.into(), recovery }
    }
}

impl Store {
    /// Each context's label and how many generations from the first hold
    /// all their trials.
    fn complete_generations(&self) -> rusqlite::Result<Vec<(String, usize)>> {
        let rows: Vec<(i64, String, Option<bool>)> = self
            .conn
            .prepare(
                "SELECT c.context_id, c.label,
                        g.trials = (SELECT count(*) FROM trials t
                                     WHERE t.context_id = g.context_id AND t.generation = g.generation)
                   FROM contexts c LEFT JOIN generations g USING (context_id)
                  ORDER BY c.context_id, g.generation",
            )?
            .query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))?
            .collect::<Result<_, _>>()?;
        let mut complete: Vec<(i64, String, usize, bool)> = Vec::new();
        for (id, label, whole) in rows {
            if complete.last().is_none_or(|c| c.0 != id) {
                complete.push((id, label, 0, true));
            }
            let last = complete.last_mut().expect("just pushed");
            // A generation counts while every one before it is whole too.
            last.3 &= whole == Some(true);
            if last.3 {
                last.2 += 1;
            }
        }
        Ok(complete.into_iter().map(|(_, label, n, _)| (label, n)).collect())
    }
}

/// The tables a `schema.<phase>` row of `meta` stands for.
fn phase_tables(key: &str) -> Option<String> {
    match key {
        "schema.explore" => Some(schema::EXPLORE.to_owned()),
        "schema.sensitivity" => Some(schema::sensitivity()),
        "schema.adaptation" => Some(schema::adaptation()),
        "schema.correlation" => Some(schema::CORRELATION.to_owned()),
        _ => None,
    }
}

/// Each table `ddl` creates, with its columns (from a scratch database in memory).
fn tables_of(ddl: &str) -> rusqlite::Result<BTreeMap<String, Columns>> {
    let conn = Connection::open_in_memory()?;
    conn.execute_batch(ddl)?;
    let names: Vec<String> = conn
        .prepare(
            "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'",
        )?
        .query_map([], |r| r.get(0))?
        .collect::<Result<_, _>>()?;
    names.into_iter().map(|name| Ok((name.clone(), columns(&conn, &name)?))).collect()
}

fn columns(conn: &Connection, table: &str) -> rusqlite::Result<Columns> {
    conn.prepare("SELECT name, type, \"notnull\", pk FROM pragma_table_info(?1) ORDER BY cid")?
        .query_map([table], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))?
        .collect()
}

fn names(columns: &Columns) -> String {
    columns.iter().map(|c| c.0.as_str()).collect::<Vec<_>>().join(", ")
}
