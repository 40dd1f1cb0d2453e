//! MPI against threads: trials/s of `configs/quick.toml` (real MuJoCo
//! trials) on a local pool of 2 threads and as `mpirun -n 3` (rank 0 with
//! the optimizer and the store, 2 worker ranks), a check that both stores
//! are identical, and the messaging cost per trial: trials that do nothing,
//! rank 0 → worker → rank 0, as `mpirun -n 2` (a core each on 2 cores) and
//! `mpirun -n 3` (3 ranks sharing 2 cores, as in the exploration).
//!
//!     cargo bench -p pipeline --features mpi --bench mpi
//!     GAITLAB_BENCH_MPIRUN_ARGS="--mca btl tcp,self" cargo bench …   # messages over TCP
//!
//! The benchmark re-runs itself under mpirun (`--mpi-rank explore|messages DIR`).

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::Instant;

use evaluate::mpi::Mpi;
use evaluate::{ErrorShape, Evaluator, ThreadPoolEvaluator};
use features::{Context, TrialOutcome};
use pipeline::explore::{ExploreEnd, Silent, run as explore};
use pipeline::{Experiment, Store, Vocabulary};

/// Do-nothing trials timed for the messaging cost, in batches of a generation's size.
const EMPTY_TRIALS: usize = 20_000;
const EMPTY_BATCH: usize = 100;

fn quick() -> Experiment {
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/quick.toml");
    pipeline::config::load(&config, &Vocabulary::builtin()).unwrap_or_else(|e| panic!("{e}"))
}

fn shape(experiment: &Experiment) -> ErrorShape {
    ErrorShape::catalog(experiment.trial.duration, experiment.trial.penalty)
}

/// What a do-nothing trial answers: a whole feature set, as real replies carry.
fn empty_trial(_params: &[f64], _context: &Context) -> TrialOutcome {
    let features = features::catalog().iter().map(|f| (f.name.to_owned(), Some(0.5))).collect();
    TrialOutcome::new(features, None, 5.0, features::PenaltyMode::TimeScaled)
}

/// Explores quick.toml into a new store at `path`; seconds and trials.
fn timed_explore(experiment: &Experiment, path: &Path, evaluator: &dyn Evaluator) -> (f64, usize) {
    let _ = std::fs::remove_file(path);
    let mut store = Store::open_exploration(path, &experiment.description()).unwrap();
    let start = Instant::now();
    let ExploreEnd::Complete(summaries) =
        explore(experiment, &mut store, evaluator, &mut Silent).unwrap()
    else {
        panic!("stopped")
    };
    (start.elapsed().as_secs_f64(), summaries.iter().map(|s| s.session_trials).sum())
}

/// One rank of an MPI run. `explore`: rank 0 explores quick.toml and
/// writes `seconds trials` to DIR/explore.txt. `messages`: rank 0 times
/// empty trials and writes the seconds per trial to DIR/messages-RANKS.txt.
fn rank_main(mode: &str, dir: &Path) {
    let mpi = Mpi::init().unwrap();
    mpi.abort_on_panic(|| {
        let experiment = quick();
        match (mode, mpi.is_root()) {
            ("explore", true) => {
                let (seconds, trials) = timed_explore(
                    &experiment,
                    &dir.join("quick-mpi.sqlite"),
                    &mpi.evaluator().unwrap(),
                );
                std::fs::write(dir.join("explore.txt"), format!("{seconds} {trials}")).unwrap();
            }
            ("explore", false) => {
                let robot = experiment.load_robot().expect("robot loads");
                mpi.serve(&experiment.setup().sim_trial(&robot), &shape(&experiment));
            }
            ("messages", true) => {
                let evaluator = mpi.evaluator().unwrap();
                let batch = vec![vec![0.0; experiment.space.n_var()]; EMPTY_BATCH];
                let context = &experiment.contexts.points[0];
                let start = Instant::now();
                for _ in 0..EMPTY_TRIALS / EMPTY_BATCH {
                    evaluator.evaluate(&batch, context, &|_| {}).unwrap();
                }
                let per_trial = start.elapsed().as_secs_f64() / EMPTY_TRIALS as f64;
                std::fs::write(
                    dir.join(format!("messages-{}.txt", mpi.size())),
                    per_trial.to_string(),
                )
                .unwrap();
            }
            ("messages", false) => {
                mpi.serve(&empty_trial, &shape(&experiment));
            }
            _ => panic!("unknown mode {mode}"),
        }
    });
}

/// Runs this benchmark as `mpirun -n RANKS` in `mode`; seconds of the whole job.
fn mpi_job(ranks: usize, mode: &str, dir: &Path, extra: &str) -> f64 {
    let start = Instant::now();
    let status = evaluate::mpi::launch::mpirun(ranks)
        .args(extra.split_whitespace())
        .arg(std::env::current_exe().unwrap())
        .args(["--mpi-rank", mode, &dir.display().to_string()])
        .stdin(Stdio::null())
        .status()
        .expect("mpirun starts (scripts/setup-mpi.sh installs it)");
    assert!(status.success(), "the MPI run failed: {status}");
    start.elapsed().as_secs_f64()
}

fn numbers(path: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.split_whitespace().map(|f| f.parse().unwrap()).collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(at) = args.iter().position(|a| a == "--mpi-rank") {
        return rank_main(&args[at + 1], Path::new(&args[at + 2]));
    }
    let experiment = quick();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-mpi");
    std::fs::create_dir_all(&dir).unwrap();
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let trials_per_run = experiment.trials_per_context() * experiment.contexts.points.len();
    println!("configs/quick.toml: {trials_per_run} trials per run, {cores} cores available");

    let robot = experiment.load_robot().expect("robot loads");
    let pool =
        ThreadPoolEvaluator::new(2, experiment.setup().sim_trial(&robot), shape(&experiment))
            .unwrap();
    let (local_seconds, trials) =
        timed_explore(&experiment, &dir.join("quick-local.sqlite"), &pool);

    let extra = std::env::var("GAITLAB_BENCH_MPIRUN_ARGS").unwrap_or_default();
    for old in ["explore.txt", "messages-2.txt", "messages-3.txt"] {
        let _ = std::fs::remove_file(dir.join(old));
    }
    let job_seconds = mpi_job(3, "explore", &dir, &extra);
    let [mpi_seconds, mpi_trials] = numbers(&dir.join("explore.txt"))[..] else {
        panic!("explore.txt")
    };
    assert_eq!(mpi_trials as usize, trials);

    println!("{:<34} {:>9} {:>9}", "", "seconds", "trials/s");
    println!(
        "{:<34} {local_seconds:>9.2} {:>9.2}",
        "local, 2 worker threads",
        trials as f64 / local_seconds
    );
    println!(
        "{:<34} {mpi_seconds:>9.2} {:>9.2}",
        "mpirun -n 3 (2 worker ranks)",
        trials as f64 / mpi_seconds
    );
    println!(
        "{:<34} {job_seconds:>9.2} {:>9.2}",
        "  the whole job, with MPI start-up",
        trials as f64 / job_seconds
    );
    println!(
        "messaging per trial, {EMPTY_TRIALS} empty trials{}:",
        if extra.is_empty() { String::new() } else { format!(" (mpirun {extra})") }
    );
    for (ranks, what) in [(2, "1 worker, a core each"), (3, "2 workers, 3 ranks on 2 cores")] {
        mpi_job(ranks, "messages", &dir, &extra);
        let [seconds] = numbers(&dir.join(format!("messages-{ranks}.txt")))[..] else {
            panic!("messages-{ranks}.txt")
        };
        println!("  mpirun -n {ranks} ({what}): {:.1} µs", 1e6 * seconds);
    }
    let dump = |name: &str| {
        let store = Store::open_existing(&dir.join(name)).unwrap();
        store.dump().unwrap()
    };
    assert_eq!(
        dump("quick-local.sqlite"),
        dump("quick-mpi.sqlite"),
        "the MPI store differs from the local one"
    );
    println!("stores identical (local and MPI)");
}
