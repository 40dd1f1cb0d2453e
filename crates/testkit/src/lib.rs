//! What the workspace's tests share (a dev-dependency only): scratch
//! folders, numbers and dumps from a store, the small quick config, the
//! WebDriver client of the browser tests, and [`missing`] for a test whose
//! dependency is absent.

pub mod webdriver;

use std::path::{Path, PathBuf};

/// The repository's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("the repository")
}

/// A fresh folder for one test: `<target tmp>/<test crate>-<parts>-<pid>`,
/// emptied if it exists.
#[macro_export]
macro_rules! scratch {
    ($($part:expr),+ $(,)?) => {
        $crate::scratch_in(
            env!("CARGO_TARGET_TMPDIR"),
            &format!("{}-{}", env!("CARGO_CRATE_NAME"), [$(format!("{}", $part)),+].join("-")),
        )
    };
}

/// [`scratch!`] in the folder `tmp`.
pub fn scratch_in(tmp: &str, name: &str) -> PathBuf {
    let dir = PathBuf::from(tmp).join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// A test's dependency (a browser, the shared robot models, …) is absent:
/// the test says so and passes, but under `CI=true`, where it fails with
/// the reason, so that a broken CI set-up cannot hide. Call it as the
/// test's last statement (`return missing(…)`).
pub fn missing(what: &str) {
    if std::env::var("CI").is_ok_and(|ci| ci == "true") {
        panic!("{what}; under CI=true a test whose dependency is missing fails");
    }
    eprintln!("SKIPPED: {what}");
}

/// configs/quick.toml made smaller (8 × 3, 2-s trials: 72 trials, seconds),
/// written into `dir` as small.toml with its base parameter file found from there.
pub fn small_quick(dir: &Path) -> PathBuf {
    let root = root();
    let quick = std::fs::read_to_string(root.join("configs/quick.toml")).unwrap();
    let base = root.join("params/cpg-darwin-default.toml");
    let config = quick
        .replace(
            "\"../params/cpg-darwin-default.toml\"",
            &format!("{:?}", base.display().to_string()),
        )
        .replace("population = 16", "population = 8")
        .replace("generations = 6", "generations = 3")
        .replace("duration = 5.0", "duration = 2.0");
    assert_ne!(config, quick);
    let path = dir.join("small.toml");
    std::fs::write(&path, config).unwrap();
    path
}

/// Everything deterministic in a store (`store::Store::dump`).
pub fn dump(store: &Path) -> String {
    store::Store::open_existing(store).unwrap().dump().unwrap()
}

/// One number from the store.
pub fn count(store: &Path, sql: &str) -> i64 {
    store::inspect::open(store).query_row(sql, [], |r| r.get(0)).unwrap()
}

/// One number from a store another process is writing: 0 until the store
/// and its tables exist.
pub fn count_so_far(store: &Path, sql: &str) -> i64 {
    if !store.is_file() {
        return 0;
    }
    store::inspect::open(store).query_row(sql, [], |r| r.get(0)).unwrap_or(0)
}
