//! Exploration throughput: trials/s of `configs/quick.toml` (real MuJoCo
//! trials) with 1 and 2 workers, the parallel efficiency, and a check that
//! the stores are identical.
//!
//!     cargo bench -p pipeline --bench explore
//!     GAITLAB_BENCH_WORKERS=1,2,4,8 cargo bench -p pipeline --bench explore
//!
//! Trial cost varies with the gait (falls end early), so every worker count
//! runs the same exploration: same seed, same trials.

use std::path::{Path, PathBuf};
use std::time::Instant;

use evaluate::{ErrorShape, ThreadPoolEvaluator};
use pipeline::explore::{ExploreEnd, Silent, run as explore};
use pipeline::{Store, Vocabulary};

fn main() {
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/quick.toml");
    let experiment =
        pipeline::config::load(&config, &Vocabulary::builtin()).unwrap_or_else(|e| panic!("{e}"));
    let robot = experiment.load_robot().expect("robot loads");
    let workers: Vec<usize> = std::env::var("GAITLAB_BENCH_WORKERS")
        .unwrap_or_else(|_| "1,2".into())
        .split(',')
        .map(|w| w.trim().parse().expect("GAITLAB_BENCH_WORKERS: comma-separated counts"))
        .collect();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-explore");
    std::fs::create_dir_all(&dir).unwrap();
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    println!(
        "configs/quick.toml: {} trials per run, {cores} cores available",
        experiment.trials_per_context() * experiment.contexts.points.len()
    );
    println!("{:>8} {:>10} {:>10} {:>11}", "workers", "seconds", "trials/s", "efficiency");
    let mut base_rate = None;
    let mut first_dump: Option<String> = None;
    for &count in &workers {
        let path = dir.join(format!("quick-{count}.sqlite"));
        let _ = std::fs::remove_file(&path);
        let mut store = Store::open_exploration(&path, &experiment.description()).unwrap();
        let shape = ErrorShape::catalog(experiment.trial.duration, experiment.trial.penalty);
        let evaluator =
            ThreadPoolEvaluator::new(count, experiment.setup().sim_trial(&robot), shape).unwrap();
        let start = Instant::now();
        let end = explore(&experiment, &mut store, &evaluator, &mut Silent).unwrap();
        let seconds = start.elapsed().as_secs_f64();
        let ExploreEnd::Complete(summaries) = end else { panic!("stopped") };
        let trials: usize = summaries.iter().map(|s| s.session_trials).sum();
        let rate = trials as f64 / seconds;
        let base = *base_rate.get_or_insert(rate / count as f64);
        println!(
            "{count:>8} {seconds:>10.2} {rate:>10.2} {:>10.0}%",
            100.0 * rate / (count as f64 * base)
        );
        let dump = store.dump().unwrap();
        match &first_dump {
            None => first_dump = Some(dump),
            Some(first) => assert_eq!(first, &dump, "stores differ with {count} workers"),
        }
    }
    println!("stores identical across worker counts");
}
