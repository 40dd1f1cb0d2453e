//! Crash safety for real: a child process (this test binary, re-run in child
//! mode) explores into a store and is SIGKILLed mid-run; resuming gives the
//! store an uninterrupted run gives.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::*;
use features::{Context, TrialOutcome};
use pipeline::explore::Silent;
use store::inspect::Connection;
use testkit::{count_so_far, dump, scratch};

const CHILD: &str = "LAB_KILL_TEST_CHILD_DIR";

/// The toy trial, slowed down so that the kill lands mid-run.
fn slow_trial(params: &[f64], context: &Context) -> TrialOutcome {
    std::thread::sleep(Duration::from_millis(15));
    toy_trial(params, context)
}

#[test]
fn a_sigkilled_exploration_resumes_to_the_uninterrupted_store() {
    if let Some(dir) = std::env::var_os(CHILD) {
        // Child mode: explore until killed.
        let dir = Path::new(&dir);
        let experiment =
            pipeline::config::load(&dir.join("experiment.toml"), &vocabulary()).unwrap();
        run(&experiment, &dir.join("killed.sqlite"), 2, slow_trial, &mut Silent);
        return;
    }
    let dir = scratch!("kill");
    let experiment = experiment(&dir, CONFIG);
    let killed = dir.join("killed.sqlite");
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "a_sigkilled_exploration_resumes_to_the_uninterrupted_store",
            "--test-threads=1",
        ])
        .env(CHILD, &dir)
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while count_so_far(&killed, "SELECT count(*) FROM generations") < 5 {
        assert!(child.try_wait().unwrap().is_none(), "the child ended before it was killed");
        assert!(start.elapsed() < Duration::from_secs(60), "the child made no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let done = count_so_far(&killed, "SELECT count(*) FROM generations");
    assert!((5..18).contains(&done), "killed after {done} of 18 generations");
    let unfinished: i64 = Connection::open(&killed)
        .unwrap()
        .query_row("SELECT count(*) FROM sessions WHERE ended_at IS NULL", [], |r| r.get(0))
        .unwrap();
    assert_eq!(unfinished, 1, "the killed session never ended");

    run(&experiment, &killed, 1, toy_trial, &mut Silent);
    let whole = dir.join("whole.sqlite");
    run_silent(&experiment, &whole, 2);
    assert_eq!(dump(&whole), dump(&killed));
}
