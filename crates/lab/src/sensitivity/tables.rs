//! The sensitivity tables of the store (schema `schema.sensitivity`):
//! the run's settings, X_Pf_all, and D_s (as solution trials, see
//! [`crate::solution_trials`], prefix `sensitivity`).

use rusqlite::{Connection, OptionalExtension, params};

use super::solutions::Solution;
use crate::solution_trials::TrialTables;

pub const SCHEMA_VERSION: &str = "1";

/// D_s: X_Pf_all × Θ_s.
pub const TRIALS: TrialTables = TrialTables { prefix: "sensitivity" };

pub fn create_sql() -> String {
    format!(
        "CREATE TABLE IF NOT EXISTS sensitivity (
            id         INTEGER PRIMARY KEY CHECK (id = 1),
            min_speed  REAL,                  -- m/s: fronts filtered by it, and a success must reach it; NULL: none
            started_at TEXT NOT NULL,
            finished_at TEXT                  -- set when every trial of D_s is stored
        );
        -- X_Pf_all: every front solution once.
        CREATE TABLE IF NOT EXISTS sensitivity_solutions (
            solution_id INTEGER PRIMARY KEY,  -- 0-based, in (context, position) order of the fronts
            context_id  INTEGER NOT NULL REFERENCES contexts (context_id),  -- the front it came from
            position    INTEGER NOT NULL,
            trial_id    INTEGER NOT NULL REFERENCES trials (trial_id),      -- its parameters: trial_params
            UNIQUE (context_id, position)
        );
        {}",
        TRIALS.create_sql()
    )
}

/// Whether the store has the sensitivity tables.
pub fn exists(conn: &Connection) -> rusqlite::Result<bool> {
    crate::store::table_exists(conn, "sensitivity")
}

/// The stored minimum speed: None when sensitivity never ran, Some(None)
/// when it ran without one.
pub fn stored_min_speed(conn: &Connection) -> rusqlite::Result<Option<Option<f64>>> {
    if !exists(conn)? {
        return Ok(None);
    }
    conn.query_row("SELECT min_speed FROM sensitivity WHERE id = 1", [], |r| r.get(0)).optional()
}

pub fn insert_run(conn: &Connection, min_speed: Option<f64>) -> rusqlite::Result<()> {
    conn.execute(
        &format!(
            "INSERT INTO sensitivity (id, min_speed, started_at) VALUES (1, ?1, {})",
            crate::store::NOW
        ),
        params![min_speed],
    )?;
    conn.execute(
        "INSERT INTO meta (key, value) VALUES ('schema.sensitivity', ?1)",
        [SCHEMA_VERSION],
    )?;
    Ok(())
}

pub fn mark_finished(conn: &Connection) -> rusqlite::Result<()> {
    conn.execute(
        &format!("UPDATE sensitivity SET finished_at = {} WHERE id = 1", crate::store::NOW),
        [],
    )?;
    Ok(())
}

pub fn insert_solutions(conn: &Connection, solutions: &[Solution]) -> rusqlite::Result<()> {
    let mut insert = conn.prepare(
        "INSERT INTO sensitivity_solutions (solution_id, context_id, position, trial_id) VALUES (?1, ?2, ?3, ?4)",
    )?;
    for s in solutions {
        insert.execute(params![s.solution_id, s.context_id, s.position, s.trial_id])?;
    }
    Ok(())
}

/// X_Pf_all as stored: (solution id, front context id, position, trial id).
pub fn solutions(conn: &Connection) -> rusqlite::Result<Vec<(i64, i64, i64, i64)>> {
    conn.prepare("SELECT solution_id, context_id, position, trial_id FROM sensitivity_solutions ORDER BY solution_id")?
        .query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))?
        .collect()
}
