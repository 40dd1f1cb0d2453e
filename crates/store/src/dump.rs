//! A textual dump of everything deterministic in a store, to check that two
//! runs are identical (same config + seed ⇒ same dump, whatever the worker
//! count, and whether or not the run was killed and resumed).
//!
//! Left out, because they depend on the machine or the invocation:
//! the columns in [`NON_DETERMINISTIC_COLUMNS`] (computer time and
//! timestamps, and the config path as typed) and the tables in
//! [`NON_DETERMINISTIC_TABLES`] (one row per invocation). See [`Store::dump`](crate::Store::dump).

use rusqlite::Connection;
use rusqlite::types::ValueRef;

pub const NON_DETERMINISTIC_COLUMNS: [&str; 5] =
    ["wall_time", "started_at", "ended_at", "finished_at", "config_path"];
pub const NON_DETERMINISTIC_TABLES: [&str; 1] = ["sessions"];

/// Every table (by name) with its deterministic columns, rows sorted; floats
/// written exactly (`{:?}` round-trips f64).
pub(crate) fn deterministic_dump(conn: &Connection) -> rusqlite::Result<String> {
    let tables: Vec<String> = conn
        .prepare("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name")?
        .query_map([], |row| row.get(0))?
        .collect::<Result<_, _>>()?;
    let mut dump = String::new();
    for table in tables.iter().filter(|t| !NON_DETERMINISTIC_TABLES.contains(&t.as_str())) {
        let columns: Vec<String> = conn
            .prepare(&format!("SELECT name FROM pragma_table_info('{table}') ORDER BY cid"))?
            .query_map([], |row| row.get(0))?
            .collect::<Result<Vec<String>, _>>()?
            .into_iter()
            .filter(|c| !NON_DETERMINISTIC_COLUMNS.contains(&c.as_str()))
            .collect();
        let list = columns.iter().map(|c| format!("\"{c}\"")).collect::<Vec<_>>().join(", ");
        let order = (1..=columns.len()).map(|i| i.to_string()).collect::<Vec<_>>().join(", ");
        dump.push_str(&format!("## {table} ({list})\n"));
        let mut statement =
            conn.prepare(&format!("SELECT {list} FROM \"{table}\" ORDER BY {order}"))?;
        let mut rows = statement.query([])?;
        while let Some(row) = rows.next()? {
            let cells: Vec<String> = (0..columns.len())
                .map(|i| {
                    row.get_ref(i).map(|value| match value {
                        ValueRef::Null => "NULL".to_owned(),
                        ValueRef::Integer(v) => v.to_string(),
                        ValueRef::Real(v) => format!("{v:?}"),
                        ValueRef::Text(v) => format!("{:?}", String::from_utf8_lossy(v)),
                        ValueRef::Blob(v) => format!("blob:{v:02x?}"),
                    })
                })
                .collect::<Result<_, _>>()?;
            dump.push_str(&cells.join("|"));
            dump.push('\n');
        }
    }
    Ok(dump)
}
