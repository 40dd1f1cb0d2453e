//! `nsga2.warm_start = "neighbours"` (thesis 8.4.1) against cold starts at
//! an equal budget on `configs/darwin-ramps-quick.toml` (ramps 0, 4 and 8°,
//! 16 × 6, 8-s trials): for each context, the hypervolume of the
//! non-dominated set of every trial run so far, generation by generation
//! (trials = generations × population), warm over cold, for each seed. The
//! objectives are the optimizer's (penalized, maximized ones negated); the
//! reference point of a context is the worst of both runs' trials plus a
//! tenth of their range.
//!
//!     cargo bench -p pipeline --bench warm_start
//!
//! `GAITLAB_WARM_SEEDS=1,2,3` sets the seeds (1,2), `GAITLAB_WARM_RAMPS=0,2,4`
//! the config's context values, `GAITLAB_WARM_CONFIG` another config
//! (relative to the repository), `GAITLAB_BENCH_WORKERS` the workers (2).

mod common;

use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

use common::{cpu_seconds, load_average};
use evaluate::TrialResult;
use moo::Direction;
use pipeline::explore::{self, ExploreEnd, Observer};
use pipeline::{Experiment, Store, Vocabulary};

/// Simulated seconds (to the fall, or the whole walk).
struct Simulated(Mutex<f64>);

impl Observer for Simulated {
    fn trial_done(&self, result: &TrialResult) {
        let outcome = &result.outcome;
        *self.0.lock().unwrap() += outcome.fall_time.unwrap_or(outcome.duration);
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let config = std::env::var("GAITLAB_WARM_CONFIG")
        .unwrap_or_else(|_| "configs/darwin-ramps-quick.toml".to_owned());
    let path = root.join(&config);
    let mut text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{config}: {e}"));
    if let Ok(ramps) = std::env::var("GAITLAB_WARM_RAMPS") {
        let values = format!("values = [{ramps}]");
        text = text
            .lines()
            .map(|l| if l.starts_with("values = ") { values.clone() } else { l.to_owned() })
            .collect::<Vec<_>>()
            .join("\n");
        assert!(text.contains(&values), "{config} has no `values = ` line");
    }
    let workers: usize =
        std::env::var("GAITLAB_BENCH_WORKERS").map_or(2, |w| w.parse().expect("a worker count"));
    let seeds: Vec<u64> = std::env::var("GAITLAB_WARM_SEEDS")
        .map_or(vec![1, 2], |s| s.split(',').map(|v| v.trim().parse().expect("a seed")).collect());
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-warm-start");
    std::fs::create_dir_all(&dir).unwrap();
    println!(
        "{config}, cold against warm_start = \"neighbours\", {workers} workers, seeds {seeds:?}"
    );
    for seed in seeds {
        let seeded = text
            .lines()
            .map(|l| if l.starts_with("seed = ") { format!("seed = {seed}") } else { l.to_owned() })
            .collect::<Vec<_>>()
            .join("\n");
        let warm_text = seeded.replace("[nsga2]\n", "[nsga2]\nwarm_start = \"neighbours\"\n");
        assert_ne!(warm_text, seeded, "{config} has an [nsga2] table");
        let parse = |text: &str| {
            pipeline::config::parse(&path, text.to_owned(), &Vocabulary::builtin())
                .unwrap_or_else(|e| panic!("{e}"))
        };
        let (cold, warm) = (parse(&seeded), parse(&warm_text));
        let mut runs = Vec::new();
        for (label, experiment) in [("cold", &cold), ("warm", &warm)] {
            let store_path = dir.join(format!("{label}-{seed}.sqlite"));
            let _ = std::fs::remove_file(&store_path);
            let mut store = explore::open_store(&store_path, experiment).unwrap();
            let evaluator =
                experiment.setup().evaluator(&experiment.contexts.points, workers, &dir).unwrap();
            let (start, cpu) = (Instant::now(), cpu_seconds());
            let mut simulated = Simulated(Mutex::new(0.0));
            let end =
                explore::run(experiment, &mut store, evaluator.as_ref(), &mut simulated).unwrap();
            assert!(matches!(end, ExploreEnd::Complete(_)));
            println!(
                "seed {seed} {label}: {:.0} sim-s, {:.1} s wall, {:.1} CPU-s, load average {}",
                *simulated.0.lock().unwrap(),
                start.elapsed().as_secs_f64(),
                cpu_seconds() - cpu,
                load_average()
            );
            runs.push(trials_by_generation(&store, experiment));
            drop(store);
            let _ = std::fs::remove_file(&store_path);
        }
        compare(&cold, seed, &runs[0], &runs[1]);
    }
}

/// For each context and generation, the objective vectors of its trials
/// (minimized: maximized objectives negated).
fn trials_by_generation(store: &Store, experiment: &Experiment) -> Vec<Vec<Vec<Vec<f64>>>> {
    let generations = experiment.nsga2.generations;
    (0..experiment.contexts.points.len())
        .map(|context_id| {
            let mut by_generation = vec![Vec::new(); generations];
            store
                .each_trial(store::Trials::Context(context_id as i64), |trial| {
                    let point = experiment
                        .objectives
                        .iter()
                        .map(|o| {
                            let v = o.value(&trial.penalized);
                            if o.direction == Direction::Maximize { -v } else { v }
                        })
                        .collect();
                    by_generation[trial.generation as usize].push(point);
                    Ok::<_, pipeline::Error>(())
                })
                .unwrap();
            by_generation
        })
        .collect()
}

type Run = [Vec<Vec<Vec<f64>>>];

fn compare(experiment: &Experiment, seed: u64, cold: &Run, warm: &Run) {
    let population = experiment.nsga2.population;
    let generations = experiment.nsga2.generations;
    println!(
        "seed {seed}: hypervolume of all trials so far, warm / cold (cold's in brackets), by trials"
    );
    let header: Vec<String> =
        (1..=generations).map(|g| format!("{:>16}", g * population)).collect();
    println!("{:<10}{}", "context", header.join(""));
    for (c, context) in experiment.contexts.points.iter().enumerate() {
        let all: Vec<&Vec<f64>> = cold[c]
            .iter()
            .chain(&warm[c])
            .flatten()
            .filter(|p| p.iter().all(|v| v.abs() < 1e6))
            .collect();
        let reference: Vec<f64> = (0..experiment.objectives.len())
            .map(|k| {
                let (low, high) = all
                    .iter()
                    .map(|p| p[k])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
                high + 0.1 * (high - low).max(1e-9)
            })
            .collect();
        let curve = |run: &Vec<Vec<Vec<f64>>>| -> Vec<f64> {
            (0..generations)
                .map(|g| {
                    let so_far: Vec<Vec<f64>> = run[..=g].iter().flatten().cloned().collect();
                    moo::hypervolume(&so_far, &reference)
                })
                .collect()
        };
        let (cold_hv, warm_hv) = (curve(&cold[c]), curve(&warm[c]));
        let cells: Vec<String> = cold_hv
            .iter()
            .zip(&warm_hv)
            .map(|(c, w)| format!("{:>16}", format!("{:.3} [{:.2e}]", w / c, c)))
            .collect();
        let target = cold_hv[generations - 1];
        let reached = warm_hv
            .iter()
            .position(|&w| w >= target)
            .map_or("never".to_owned(), |g| format!("{} trials", (g + 1) * population));
        println!(
            "{:<10}{}   warm reaches cold's final HV after {reached}",
            features::context_label(context),
            cells.join("")
        );
    }
}
