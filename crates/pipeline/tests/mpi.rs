//! MPI evaluation for real: `mpirun -n 3` of this test binary (in child
//! mode, one test per job) explores the toy world, or runs its sensitivity
//! analysis, with rank 0 holding the store and two worker ranks running
//! trials. Compared with a local run: the same store; a worker SIGKILLed
//! mid-run ends the job, and a rerun resumes it to the same store; a panic
//! outside a trial aborts the job instead of hanging it.
//!
//! Needs Open MPI's `mpirun` (scripts/setup-mpi.sh).

#![cfg(feature = "mpi")]

mod common;

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::{Duration, Instant};

use common::*;
use evaluate::mpi::Mpi;
use evaluate::{ErrorShape, Evaluator};
use features::{Context, TrialOutcome};
use pipeline::Experiment;
use pipeline::explore::{ExploreEnd, GenerationReport, Observer, Silent, run as explore};
use pipeline::sensitivity::{self, Plan};
use pipeline::solution_trials::Quiet;
use store::Store;
use store::inspect::Connection;
use testkit::{count_so_far, dump, scratch};

/// Set in child mode: the test's folder.
const CHILD: &str = "LAB_MPI_TEST_DIR";

/// The toy trial, taking 1–13 ms by its gain, so that trials finish out of
/// batch order and workers draw uneven shares.
fn uneven_trial(params: &[f64], context: &Context) -> TrialOutcome {
    std::thread::sleep(Duration::from_micros(1000 + (params[0] * 6000.0) as u64));
    toy_trial(params, context)
}

/// This test binary, re-run as `mpirun -n 3` in child mode for `test`.
fn mpi_job(dir: &Path, test: &str) -> Command {
    let mut command = evaluate::mpi::launch::mpirun(3);
    command
        .args(["-x", CHILD])
        .arg(std::env::current_exe().unwrap())
        .args(["--exact", test, "--test-threads=1", "--nocapture"])
        .env(CHILD, dir)
        .stdin(Stdio::null());
    command
}

fn finished(output: &Output) -> String {
    format!(
        "{}\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

/// Child mode: this process is one rank of the job. Rank 0 runs `root`
/// with the MPI evaluator, the others serve the uneven toy trial.
fn rank_main(dir: &Path, root: impl FnOnce(&Experiment, &dyn Evaluator)) {
    let mpi = Mpi::init().unwrap();
    mpi.abort_on_panic(|| {
        let experiment =
            pipeline::config::load(&dir.join("experiment.toml"), &vocabulary()).unwrap();
        if mpi.is_root() {
            root(&experiment, &mpi.evaluator().unwrap());
        } else {
            // For the kill test: which process is this worker.
            std::fs::write(
                dir.join(format!("rank-{}.pid", mpi.rank())),
                std::process::id().to_string(),
            )
            .unwrap();
            let shape = ErrorShape::catalog(experiment.trial.duration, experiment.trial.penalty);
            assert!(mpi.serve(&uneven_trial, &shape) > 0, "every worker ran trials");
        }
    });
}

/// Rank 0's part of the exploration tests.
fn explore_into(
    store: &Path,
    experiment: &Experiment,
    evaluator: &dyn Evaluator,
    observer: &mut dyn Observer,
) {
    let mut store = Store::open_exploration(store, &experiment.description()).unwrap();
    let end = explore(experiment, &mut store, evaluator, observer).unwrap();
    assert!(matches!(end, ExploreEnd::Complete(_)));
}

fn child_dir() -> Option<PathBuf> {
    std::env::var_os(CHILD).map(PathBuf::from)
}

fn local_store(dir: &Path, experiment: &pipeline::Experiment) -> PathBuf {
    let path = dir.join("local.sqlite");
    assert!(matches!(
        run(experiment, &path, 2, uneven_trial, &mut Silent),
        ExploreEnd::Complete(_)
    ));
    path
}

#[test]
fn mpi_exploration_stores_what_a_local_run_stores() {
    const TEST: &str = "mpi_exploration_stores_what_a_local_run_stores";
    if let Some(dir) = child_dir() {
        return rank_main(&dir, |experiment, evaluator| {
            explore_into(&dir.join("mpi.sqlite"), experiment, evaluator, &mut Silent)
        });
    }
    let dir = scratch!("mpi-same");
    let experiment = experiment(&dir, CONFIG);
    let output = mpi_job(&dir, TEST).output().unwrap();
    assert!(output.status.success(), "{}", finished(&output));
    let mpi_store = dir.join("mpi.sqlite");
    assert_eq!(dump(&local_store(&dir, &experiment)), dump(&mpi_store));
    let conn = Connection::open(&mpi_store).unwrap();
    let workers: i64 = conn.query_row("SELECT workers FROM sessions", [], |r| r.get(0)).unwrap();
    assert_eq!(workers, 2, "rank 0 records the two worker ranks");
    // Both workers ran trials (each asserts it), and the comparison can fail:
    let other = common::experiment(&dir, &CONFIG.replace("seed = 7", "seed = 8"));
    let other_store = dir.join("other.sqlite");
    run(&other, &other_store, 2, toy_trial, &mut Silent);
    assert_ne!(dump(&other_store), dump(&mpi_store));
}

/// Waits for `child` to end, for at most `limit` (then kills it and fails).
fn wait_at_most(child: &mut Child, limit: Duration, what: &str) -> ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{what}: the MPI job still runs after {limit:?} (hung)");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_killed_worker_ends_the_job_and_a_rerun_resumes_to_the_local_store() {
    const TEST: &str = "a_killed_worker_ends_the_job_and_a_rerun_resumes_to_the_local_store";
    if let Some(dir) = child_dir() {
        return rank_main(&dir, |experiment, evaluator| {
            explore_into(&dir.join("killed.sqlite"), experiment, evaluator, &mut Silent)
        });
    }
    let dir = scratch!("mpi-kill");
    let experiment = experiment(&dir, CONFIG);
    let killed = dir.join("killed.sqlite");
    let mut job = mpi_job(&dir, TEST).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let start = Instant::now();
    while count_so_far(&killed, "SELECT count(*) FROM generations") < 4 {
        assert!(job.try_wait().unwrap().is_none(), "the job ended before a worker was killed");
        assert!(start.elapsed() < Duration::from_secs(60), "the job made no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    let worker = std::fs::read_to_string(dir.join("rank-2.pid")).unwrap();
    assert!(Command::new("kill").args(["-KILL", worker.trim()]).status().unwrap().success());
    let status = wait_at_most(&mut job, Duration::from_secs(30), "after a worker was killed");
    assert!(!status.success(), "a job that lost a worker must not report success");
    let done = count_so_far(&killed, "SELECT count(*) FROM generations");
    assert!((4..18).contains(&done), "killed after {done} of 18 generations");

    let rerun = mpi_job(&dir, TEST).output().unwrap();
    assert!(rerun.status.success(), "{}", finished(&rerun));
    let sessions: i64 = Connection::open(&killed)
        .unwrap()
        .query_row("SELECT count(*) FROM sessions", [], |r| r.get(0))
        .unwrap();
    assert_eq!(sessions, 2, "the rerun resumed the killed store");
    assert_eq!(dump(&local_store(&dir, &experiment)), dump(&killed));
}

/// Panics on rank 0 after the second generation: a bug outside any trial.
struct PanicAfterTwo(usize);

impl Observer for PanicAfterTwo {
    fn generation_done(&mut self, _report: &GenerationReport) -> ControlFlow<()> {
        self.0 += 1;
        assert!(self.0 < 2, "observer bug on rank 0");
        ControlFlow::Continue(())
    }
}

#[test]
fn a_panic_outside_a_trial_aborts_the_job_instead_of_hanging_it() {
    const TEST: &str = "a_panic_outside_a_trial_aborts_the_job_instead_of_hanging_it";
    if let Some(dir) = child_dir() {
        let observer = &mut PanicAfterTwo(0);
        return rank_main(&dir, |experiment, evaluator| {
            explore_into(&dir.join("panic.sqlite"), experiment, evaluator, observer)
        });
    }
    let dir = scratch!("mpi-panic");
    experiment(&dir, CONFIG);
    let mut job = mpi_job(&dir, TEST).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let status = wait_at_most(&mut job, Duration::from_secs(30), "after a panic on rank 0");
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut job.stderr.take().unwrap(), &mut stderr).unwrap();
    assert!(!status.success(), "{stderr}");
    assert!(stderr.contains("observer bug on rank 0"), "{stderr}");
    assert!(
        stderr.contains("rank 0 on") && stderr.contains("panicked: aborting the MPI job"),
        "{stderr}"
    );
    assert_eq!(
        count_so_far(&dir.join("panic.sqlite"), "SELECT count(*) FROM generations"),
        2,
        "what was committed stays"
    );
}

/// Θ_s = Θ_t ∪ {slope 2}.
fn sensitivity_plan() -> Plan {
    Plan { min_speed: None, contexts: vec![Context::from([("slope".to_owned(), 2.0)])] }
}

#[test]
fn mpi_sensitivity_stores_what_a_local_run_stores() {
    const TEST: &str = "mpi_sensitivity_stores_what_a_local_run_stores";
    if let Some(dir) = child_dir() {
        return rank_main(&dir, |_, evaluator| {
            let mut store = Store::open_existing(&dir.join("mpi.sqlite")).unwrap();
            assert!(
                sensitivity::run(&sensitivity_plan(), &mut store, evaluator, &mut Quiet)
                    .unwrap()
                    .complete
            );
        });
    }
    let dir = scratch!("mpi-sensitivity");
    let experiment = experiment(&dir, CONFIG);
    let explored = dir.join("explored.sqlite");
    run_silent(&experiment, &explored, 2);
    let (local, mpi) = (dir.join("local.sqlite"), dir.join("mpi.sqlite"));
    std::fs::copy(&explored, &local).unwrap();
    std::fs::copy(&explored, &mpi).unwrap();
    let mut store = Store::open_existing(&local).unwrap();
    let pool = evaluator(2, &experiment, uneven_trial);
    let summary = sensitivity::run(&sensitivity_plan(), &mut store, &pool, &mut Quiet).unwrap();
    assert!(summary.trials > 0);
    let output = mpi_job(&dir, TEST).output().unwrap();
    assert!(output.status.success(), "{}", finished(&output));
    let trials: i64 = Connection::open(&mpi)
        .unwrap()
        .query_row("SELECT count(*) FROM sensitivity_trials", [], |r| r.get(0))
        .unwrap();
    assert_eq!(trials as usize, summary.trials);
    assert_eq!(dump(&local), dump(&mpi));
    assert_ne!(dump(&explored), dump(&mpi), "D_s was added");
}
