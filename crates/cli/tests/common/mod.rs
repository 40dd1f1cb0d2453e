//! What the command-line tests share: running `gaitlab` and reading its
//! output (the rest: `testkit`).

#![allow(dead_code)]

pub mod pipeline;

use std::path::Path;
use std::process::{Command, Output};

/// Generations committed so far (0 while the store does not exist yet).
pub fn committed_generations(store: &Path) -> i64 {
    testkit::count_so_far(store, "SELECT count(*) FROM generations")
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
