//! For tests only (cargo feature `inspect`): raw SQL on a store file, to
//! check what a command wrote and to damage a store on purpose. Nothing
//! but tests enables it; programs read and write through [`Store`](crate::Store).

pub use rusqlite::{Connection, params};

/// A connection to the store file at `path` (waiting for a writer, as the
/// store does).
pub fn open(path: &std::path::Path) -> Connection {
    let conn = Connection::open(path).expect("the store file opens");
    conn.busy_timeout(std::time::Duration::from_secs(10)).expect("a busy timeout");
    conn
}
