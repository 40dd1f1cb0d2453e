//! One writer per store: a lock file beside it (`NAME.sqlite.lock`), held
//! with the operating system's advisory lock (`flock`) for as long as the
//! command writes, and naming its holder (process id, command line, start
//! time) so that a second writer can be told who has the store.
//!
//! The operating system drops the lock when its process ends, however it
//! ends, so the lock file of a killed command is stale by construction: the
//! next writer finds it unlocked and takes it over. Readers never lock.

use std::fs::{File, OpenOptions};
use std::io::{ErrorKind, Read, Seek, Write};
use std::path::{Path, PathBuf};

/// The lock file of the store at `store`: `runs/x.sqlite` → `runs/x.sqlite.lock`.
pub fn lock_path(store: &Path) -> PathBuf {
    let mut name = store.as_os_str().to_owned();
    name.push(".lock");
    PathBuf::from(name)
}

/// The write lock of one store, released (and its file removed) on drop.
#[derive(Debug)]
pub(crate) struct WriteLock {
    file: File,
    path: PathBuf,
}

/// Why the lock was not taken.
#[derive(Debug)]
pub(crate) enum Refused {
    /// Another process holds it; what its lock file says about it.
    Held(String),
    /// Nothing can be created beside the store: it can only be read.
    ReadOnly(String),
    Failed(std::io::Error),
}

impl WriteLock {
    /// Takes the lock of `store` for this process, recording `started` (the
    /// time, as the store writes times) with the pid and command line.
    pub(crate) fn take(store: &Path, started: &str) -> Result<WriteLock, Refused> {
        let path = lock_path(store);
        loop {
            // Not truncated: a holder's description is read before it is replaced.
            let opened =
                OpenOptions::new().read(true).write(true).create(true).truncate(false).open(&path);
            let mut file = match opened {
                Ok(file) => file,
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::PermissionDenied | ErrorKind::ReadOnlyFilesystem
                    ) =>
                {
                    return Err(Refused::ReadOnly(format!(
                        "cannot create {}: {e}",
                        path.display()
                    )));
                }
                Err(e) => return Err(Refused::Failed(e)),
            };
            match file.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    let mut holder = String::new();
                    let _ = file.read_to_string(&mut holder);
                    return Err(Refused::Held(holder));
                }
                Err(std::fs::TryLockError::Error(e)) => return Err(Refused::Failed(e)),
            }
            // The holder before us may have removed the file between our
            // open and our lock: then we hold a lock nobody else sees.
            if !same_file(&file, &path) {
                continue;
            }
            // `gaitlab explore …`, the program by its name, not its path.
            let mut command: Vec<String> = std::env::args().collect();
            if let Some(program) = command.first_mut()
                && let Some(name) = Path::new(program.as_str()).file_name()
            {
                *program = name.to_string_lossy().into_owned();
            }
            let text = format!(
                "pid {}\ncommand {}\nstarted {started}\n",
                std::process::id(),
                command.join(" ")
            );
            file.set_len(0)
                .and_then(|()| file.rewind())
                .and_then(|()| file.write_all(text.as_bytes()))
                .and_then(|()| file.flush())
                .map_err(Refused::Failed)?;
            return Ok(WriteLock { file, path });
        }
    }
}

/// Whether another process (or another store of this one) writes the store
/// now: its lock file is locked.
pub(crate) fn is_held(store: &Path) -> bool {
    let Ok(file) = File::open(lock_path(store)) else { return false };
    match file.try_lock_shared() {
        Ok(()) => {
            let _ = file.unlock();
            false
        }
        Err(std::fs::TryLockError::WouldBlock) => true,
        Err(std::fs::TryLockError::Error(_)) => false,
    }
}

impl Drop for WriteLock {
    fn drop(&mut self) {
        // Removed while still locked, so a writer waiting on this file sees
        // that it is gone (see `same_file`); closing the file unlocks it.
        let _ = std::fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

/// The holder as its lock file describes it: `` `COMMAND` (process PID,
/// started TIME) ``.
pub(crate) fn describe(holder: &str) -> String {
    let field = |key: &str| {
        holder.lines().find_map(|line| line.strip_prefix(key)?.strip_prefix(' ')).map(str::trim)
    };
    match (field("pid"), field("command"), field("started")) {
        (Some(pid), Some(command), Some(started)) => {
            format!("`{command}` (process {pid}, started {started})")
        }
        // Locked, but not yet described: the holder is starting.
        _ => "another gaitlab process (starting up)".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("store-lock-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir.join("x.sqlite")
    }

    #[test]
    fn a_second_lock_is_refused_with_the_holder_and_free_again_after_the_drop() {
        let store = scratch("twice");
        let first = WriteLock::take(&store, "T0").unwrap();
        // flock locks belong to the open file, so a second open in the same
        // process is refused as another process would be.
        let Err(Refused::Held(holder)) = WriteLock::take(&store, "T1") else {
            panic!("a second lock was taken")
        };
        let described = describe(&holder);
        assert!(
            described.contains(&format!("process {}", std::process::id()))
                && described.contains("started T0"),
            "{described}"
        );
        assert!(is_held(&store));
        drop(first);
        assert!(!lock_path(&store).exists(), "the lock file is removed");
        assert!(!is_held(&store));
        drop(WriteLock::take(&store, "T2").unwrap());
    }

    #[test]
    fn a_lock_file_left_by_a_dead_process_is_taken_over() {
        let store = scratch("stale");
        std::fs::write(lock_path(&store), "pid 999999\ncommand gaitlab explore x\nstarted T\n")
            .unwrap();
        let lock = WriteLock::take(&store, "T3").unwrap();
        let text = std::fs::read_to_string(lock_path(&store)).unwrap();
        assert!(text.starts_with(&format!("pid {}\n", std::process::id())), "{text}");
        drop(lock);
    }
}
