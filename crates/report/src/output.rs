//! Writing the report folder all at once: everything goes into a hidden
//! sibling folder first, which replaces the target only when complete, so
//! an error or a kill never leaves a half-written report under the real
//! name (at worst a `.NAME.partial-PID` folder beside it, which the next
//! report there removes).

use std::path::{Path, PathBuf};

use crate::ReportError;

pub(crate) struct Staging {
    dir: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl Staging {
    /// Prepares to write `target`: a missing folder, an empty one or an
    /// earlier report (it has an `index.html`) is fine; anything else is
    /// refused so no user file is ever deleted.
    pub(crate) fn new(target: &Path) -> Result<Staging, ReportError> {
        if target.exists() {
            let earlier_report = target.join("index.html").is_file();
            let empty = target.is_dir()
                && std::fs::read_dir(target)
                    .map_err(|source| ReportError::OutDir { path: target.into(), source })?
                    .next()
                    .is_none();
            if !target.is_dir() || !(earlier_report || empty) {
                return Err(ReportError::NotAReport { path: target.into() });
            }
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target.file_name().map_or("report".into(), |n| n.to_string_lossy().into_owned());
        std::fs::create_dir_all(&parent)
            .map_err(|source| ReportError::OutDir { path: target.into(), source })?;
        remove_leftovers(&parent, &name, target.exists());
        let dir = parent.join(format!(".{name}.partial-{}", std::process::id()));
        // A leftover of an earlier run of this very process id.
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir(&dir)
            .map_err(|source| ReportError::OutDir { path: target.into(), source })?;
        Ok(Staging { dir, target: target.to_path_buf(), committed: false })
    }

    /// Where to write the report's files.
    pub(crate) fn path(&self) -> &Path {
        &self.dir
    }

    /// Moves the finished folder to the target, replacing an earlier report.
    pub(crate) fn commit(mut self) -> Result<(), ReportError> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| ReportError::Io { path, source }
        };
        if self.target.exists() {
            let old = self.dir.with_file_name(format!(
                ".{}.old-{}",
                self.target.file_name().map_or("report".into(), |n| n.to_string_lossy()),
                std::process::id()
            ));
            std::fs::rename(&self.target, &old).map_err(io(&self.target))?;
            std::fs::rename(&self.dir, &self.target).map_err(io(&self.target))?;
            std::fs::remove_dir_all(&old).map_err(io(&old))?;
        } else {
            std::fs::rename(&self.dir, &self.target).map_err(io(&self.target))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// Removes what killed reports of `name` left in `parent`: their staging
/// folders, and the earlier report they were replacing when the new one is
/// in place. A report still being written (its process runs) is left alone.
fn remove_leftovers(parent: &Path, name: &str, target_exists: bool) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    let (partial, old) = (format!(".{name}.partial-"), format!(".{name}.old-"));
    for entry in entries.flatten() {
        let file_name = entry.file_name().to_string_lossy().into_owned();
        let pid = match (file_name.strip_prefix(&partial), file_name.strip_prefix(&old)) {
            (Some(pid), _) => pid,
            (None, Some(pid)) if target_exists => pid,
            _ => continue,
        };
        if let Ok(pid) = pid.parse::<u32>()
            && pid != std::process::id()
            && !running(pid)
        {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// Whether process `pid` is running.
fn running(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        std::process::Command::new("kill")
            .args(["-0", &pid.to_string()])
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|status| status.success())
    }
}
