//! What the command-line tests share: running `gaitlab`, scratch folders, a
//! small version of configs/quick.toml, store dumps.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// `gaitlab ARGS` run in `dir`.
pub fn gaitlab(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("gaitlab runs")
}

pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Asserts that the command succeeded (showing its output if not); its stdout.
pub fn ok(output: &Output) -> String {
    assert!(
        output.status.success(),
        "stdout: {}\nstderr: {}",
        text(&output.stdout),
        text(&output.stderr)
    );
    text(&output.stdout)
}

/// Asserts that the command refused its input (exit 2); its stderr.
pub fn usage_error(output: &Output) -> String {
    assert_eq!(
        output.status.code(),
        Some(2),
        "stdout: {}\nstderr: {}",
        text(&output.stdout),
        text(&output.stderr)
    );
    text(&output.stderr)
}

/// A fresh folder for one test, named after its file and `name`.
pub fn scratch(file: &str, name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("cli-{file}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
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

/// Everything deterministic in a store (store::Store::dump).
pub fn dump(store: &Path) -> String {
    store::Store::open_existing(store).unwrap().dump().unwrap()
}

/// One number from the store.
pub fn count(store: &Path, sql: &str) -> i64 {
    store::inspect::open(store).query_row(sql, [], |r| r.get(0)).unwrap()
}

/// Generations committed so far (0 while the store does not exist yet).
pub fn committed_generations(store: &Path) -> i64 {
    pipeline::Store::open_existing(store)
        .ok()
        .and_then(|s| {
            store::inspect::open(s.path())
                .query_row("SELECT count(*) FROM generations", [], |r| r.get(0))
                .ok()
        })
        .unwrap_or(0)
}
