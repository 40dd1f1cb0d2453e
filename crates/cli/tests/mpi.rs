//! The batch commands with `--mpi` as a user runs them, under `mpirun -n 3`
//! with real MuJoCo trials (and an external backend): explore, sensitivity
//! and adapt-eval store what a local run stores; bad input is reported once
//! (not once per rank) and exits 2, as without MPI.
//!
//! Needs Open MPI's `mpirun` (scripts/setup-mpi.sh).

#![cfg(feature = "mpi")]

mod common;

use std::path::Path;
use std::process::Output;

use common::*;
use testkit::{dump, root, scratch, small_quick};

/// `mpirun -n RANKS gaitlab ARGS` in `dir`.
fn mpi_gaitlab(ranks: usize, dir: &Path, args: &[&str]) -> Output {
    evaluate::mpi::launch::mpirun(ranks)
        .current_dir(dir)
        .arg(env!("CARGO_BIN_EXE_gaitlab"))
        .args(args)
        .output()
        .expect("mpirun runs")
}

#[test]
fn an_mpi_exploration_stores_what_a_local_exploration_stores() {
    let dir = scratch!("mpi", "same");
    small_quick(&dir);
    let local =
        gaitlab(&dir, &["explore", "small.toml", "--store", "local.sqlite", "--workers", "2"]);
    assert!(local.status.success(), "{}", text(&local.stderr));
    let mpi = mpi_gaitlab(3, &dir, &["explore", "small.toml", "--store", "mpi.sqlite", "--mpi"]);
    let stderr = text(&mpi.stderr);
    assert!(mpi.status.success(), "{stderr}");
    assert!(stderr.contains("× 8 individuals on 2 worker(s) → mpi.sqlite"), "{stderr}");
    assert_eq!(stderr.matches("exploring ").count(), 1, "only rank 0 speaks: {stderr}");
    assert_eq!(dump(&dir.join("local.sqlite")), dump(&dir.join("mpi.sqlite")));
    // Rerunning a finished store over MPI resumes nothing and changes nothing.
    let again = mpi_gaitlab(3, &dir, &["explore", "small.toml", "--store", "mpi.sqlite", "--mpi"]);
    assert!(again.status.success(), "{}", text(&again.stderr));
    assert_eq!(dump(&dir.join("local.sqlite")), dump(&dir.join("mpi.sqlite")));
}

#[test]
fn bad_input_under_mpi_is_reported_once_and_exits_2() {
    let dir = scratch!("mpi", "bad");
    let config = std::fs::read_to_string(small_quick(&dir))
        .unwrap()
        .replace("population = 8", "population = 2");
    std::fs::write(dir.join("bad.toml"), config).unwrap();
    let bad = mpi_gaitlab(3, &dir, &["explore", "bad.toml", "--mpi"]);
    let stderr = text(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.matches("nsga2.population: 2 must be at least 4").count(), 1, "{stderr}");
    assert!(!dir.join("runs").exists(), "no store is created");

    // One rank is rank 0 alone: nobody to run trials.
    let alone = mpi_gaitlab(1, &dir, &["explore", "small.toml", "--mpi"]);
    let stderr = text(&alone.stderr);
    assert_eq!(alone.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--mpi needs at least 2 MPI ranks"), "{stderr}");
    assert!(!dir.join("runs").exists(), "no store is created");
}

#[test]
fn sensitivity_and_adapt_eval_over_mpi_store_what_local_runs_store() {
    let dir = scratch!("mpi", "later");
    small_quick(&dir);
    ok(&gaitlab(&dir, &["explore", "small.toml", "--store", "local.sqlite", "--workers", "2"]));
    std::fs::copy(dir.join("local.sqlite"), dir.join("mpi.sqlite")).unwrap();
    let sensitivity = |store: &'static str| vec!["sensitivity", store, "--contexts", "slope=1"];
    let adapt_eval = |store: &'static str| {
        vec!["adapt-eval", store, "--unknown", "slope=1,3", "--requirements", "speed", "--c-s", "3"]
    };
    ok(&gaitlab(&dir, &[sensitivity("local.sqlite"), vec!["--workers", "2"]].concat()));
    let stdout = ok(&mpi_gaitlab(3, &dir, &[sensitivity("mpi.sqlite"), vec!["--mpi"]].concat()));
    assert_eq!(stdout.matches("D_s: ").count(), 1, "only rank 0 reports: {stdout}");
    assert_eq!(dump(&dir.join("local.sqlite")), dump(&dir.join("mpi.sqlite")), "D_s");
    ok(&gaitlab(&dir, &[adapt_eval("local.sqlite"), vec!["--workers", "2"]].concat()));
    // Four ranks: three run trials (a local run here would have two).
    let mpi = mpi_gaitlab(4, &dir, &[adapt_eval("mpi.sqlite"), vec!["--mpi"]].concat());
    ok(&mpi);
    assert!(text(&mpi.stderr).contains("approaches on 3 worker(s)"), "{}", text(&mpi.stderr));
    assert_eq!(
        dump(&dir.join("local.sqlite")),
        dump(&dir.join("mpi.sqlite")),
        "the adaptation's trials"
    );
}

#[test]
fn an_external_backend_over_mpi_stores_what_a_local_run_stores() {
    let dir = scratch!("mpi", "external");
    let example = root().join("examples/external/experiment.toml").display().to_string();
    ok(&gaitlab(&dir, &["explore", &example, "--store", "local.sqlite", "--workers", "2"]));
    ok(&mpi_gaitlab(3, &dir, &["explore", &example, "--store", "mpi.sqlite", "--mpi"]));
    assert_eq!(dump(&dir.join("local.sqlite")), dump(&dir.join("mpi.sqlite")));
    for rank in 1..3 {
        assert!(
            dir.join(format!("mpi.workers/rank-{rank}/worker-0.log")).is_file(),
            "rank {rank} logs apart"
        );
    }
}
