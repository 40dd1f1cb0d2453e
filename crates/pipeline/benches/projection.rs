//! The thesis's ramp study (5.2.4 on ramps, `configs/darwin-ramps.toml`:
//! 13 ramps × NSGA-II 100 × 100 of 20-s trials, then sensitivity — every
//! front solution on every ramp — and adapt-eval as in docs/studies.md),
//! projected from a measured sample onto this machine, beside the goal of
//! issue 16: the whole study in under an hour on 2 cores.
//!
//!     cargo bench -p pipeline --bench projection          (make bench-projection)
//!     GAITLAB_PROJECTION_RAMPS=0,3,6,9,12 GAITLAB_PROJECTION_GENERATIONS=6 \
//!         cargo bench -p pipeline --bench projection      (a bigger sample)
//!
//! The sample is the study itself, cut short: the first generations of a
//! few ramps at full population, full trial length and the thesis's NSGA-II
//! (defaults: ramps 0, 6, 12°, 3 generations, 2 workers:
//! `GAITLAB_BENCH_WORKERS`), then the sensitivity stage on the fronts it
//! reached. Falls end trials early, so what a trial costs depends on how
//! many walk; later generations walk more, so the projection is a range:
//! - low: every later generation as the sample's last one (its simulated
//!   seconds per trial); sensitivity trials as the sample's; the thesis's
//!   front sizes (Table 5.17: 634 solutions with v_mean ≥ 0.0075 m/s);
//! - high: every later trial walks the full 20 s and every front keeps the
//!   whole population (1300 solutions).
//!
//! Simulated seconds become wall seconds at the rate each stage measured
//! (simulated seconds per wall second, on this machine as loaded during the
//! run), and, as a machine with its 2 cores free would run them, at its
//! simulated seconds per CPU second (the process's user and system time)
//! on 2 cores; the latter leaves out idle cores at the end of generations
//! and batches.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

mod common;

use common::{cpu_seconds, load_average};
use evaluate::TrialResult;
use pipeline::explore::{self, ContextStart, ExploreEnd, GenerationReport, Observer};
use pipeline::sensitivity::{self, Plan};
use pipeline::solution_trials::TrialsObserver;
use pipeline::{Experiment, Vocabulary};

/// The goal: the whole study in under an hour on 2 cores.
const GOAL_SECONDS: f64 = 3600.0;
const GOAL_CORES: f64 = 2.0;
/// Front solutions of the thesis's 13 ramps with v_mean ≥ 0.0075 m/s
/// (Table 5.17: 97 + 88 + 81 + 89 + 69 + 62 + 41 + 46 + 22 + 21 + 6 + 7 + 5).
const THESIS_FRONT_SOLUTIONS: usize = 634;
/// The study's minimum front speed, m/s (the config's `[front] min`).
const MIN_SPEED: f64 = 0.0075;
/// adapt-eval as in docs/studies.md: `--unknown ramp=0:12:0.5
/// --requirements speed,balanced-slope --reduced 0,2,…,12 --oracle`.
const UNKNOWN_RAMPS: usize = 25;
const REQUIREMENTS: usize = 2;
const DATASETS: usize = 2;
/// ID, random and naive choose a solution each; the oracle's are the
/// oracle trials themselves.
const APPROACHES: usize = 3;

/// One trial as it ran: simulated seconds, its worker's wall seconds, and
/// whether it walked the whole duration.
#[derive(Debug, Clone, Copy)]
struct Walked {
    sim: f64,
    wall: f64,
    full: bool,
}

impl Walked {
    fn of(result: &TrialResult) -> Walked {
        let outcome = &result.outcome;
        Walked {
            sim: outcome.fall_time.unwrap_or(outcome.duration),
            wall: result.wall_time,
            full: outcome.success,
        }
    }
}

/// Trials and the wall and process CPU time they took together.
#[derive(Debug, Default, Clone)]
struct Measured {
    trials: Vec<Walked>,
    wall: f64,
    cpu: f64,
}

impl Measured {
    fn sim(&self) -> f64 {
        self.trials.iter().map(|t| t.sim).sum()
    }
    fn sim_per_trial(&self) -> f64 {
        self.sim() / self.trials.len() as f64
    }
    fn full_share(&self) -> f64 {
        self.trials.iter().filter(|t| t.full).count() as f64 / self.trials.len() as f64
    }
    /// Simulated seconds per wall second of the stage (all workers).
    fn rate(&self) -> f64 {
        self.sim() / self.wall
    }
    /// Simulated seconds per CPU second of the process (all threads).
    fn cpu_rate(&self) -> f64 {
        self.sim() / self.cpu
    }
    fn absorb(&mut self, other: &Measured) {
        self.trials.extend_from_slice(&other.trials);
        self.wall += other.wall;
        self.cpu += other.cpu;
    }
}

/// Collects every trial, by generation for the exploration.
#[derive(Default)]
struct Collector {
    running: Mutex<Vec<Walked>>,
    /// Wall clock and process CPU seconds at the start of what is measured.
    since: Option<(Instant, f64)>,
    /// Generation → its trials over the sampled ramps.
    generations: Vec<Measured>,
}

impl Collector {
    fn start(&mut self) {
        self.since = Some((Instant::now(), cpu_seconds()));
    }

    fn take(&mut self) -> Measured {
        let (since, cpu) = self.since.expect("started");
        let measured = Measured {
            trials: std::mem::take(self.running.get_mut().unwrap()),
            wall: since.elapsed().as_secs_f64(),
            cpu: cpu_seconds() - cpu,
        };
        self.start();
        measured
    }
}

impl Observer for Collector {
    fn context_started(&mut self, _: &ContextStart) {
        self.start();
    }
    fn trial_done(&self, result: &TrialResult) {
        self.running.lock().unwrap().push(Walked::of(result));
    }
    fn generation_done(&mut self, report: &GenerationReport) -> ControlFlow<()> {
        let measured = self.take();
        if self.generations.len() <= report.generation {
            self.generations.resize(report.generation + 1, Measured::default());
        }
        self.generations[report.generation].absorb(&measured);
        ControlFlow::Continue(())
    }
}

impl TrialsObserver for Collector {
    fn started(&mut self, _: usize, _: usize) {
        self.start();
    }
    fn trial_done(&self, result: &TrialResult) {
        self.running.lock().unwrap().push(Walked::of(result));
    }
}

fn env_list(name: &str, default: &str) -> Vec<f64> {
    std::env::var(name)
        .unwrap_or_else(|_| default.into())
        .split(',')
        .map(|v| v.trim().parse().unwrap_or_else(|_| panic!("{name}: comma-separated numbers")))
        .collect()
}

fn main() {
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/darwin-ramps.toml");
    let study =
        pipeline::config::load(&config, &Vocabulary::builtin()).unwrap_or_else(|e| panic!("{e}"));
    let ramps = env_list("GAITLAB_PROJECTION_RAMPS", "0,6,12");
    let generations = env_list("GAITLAB_PROJECTION_GENERATIONS", "3")[0] as usize;
    let workers = env_list("GAITLAB_BENCH_WORKERS", "2")[0] as usize;
    let sample = sample_of(&study, &ramps, generations);
    let cores = std::thread::available_parallelism().map_or(1, usize::from);

    let contexts = study.contexts.points.len();
    let (population, study_generations) = (study.nsga2.population, study.nsga2.generations);
    let duration = study.trial.duration;
    println!(
        "thesis ramp study (configs/darwin-ramps.toml): {contexts} ramps × {population} × \
         {study_generations} trials of {duration} s, then sensitivity and adapt-eval"
    );
    println!(
        "sample: ramps {} (°), generations 1–{generations} of {study_generations}, population \
         {population}, {duration}-s trials, NSGA-II thesis preset; {workers} workers, {cores} cores, \
         load average {} before",
        ramps.iter().map(|r| r.to_string()).collect::<Vec<_>>().join(", "),
        load_average()
    );

    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-projection");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sample.sqlite");
    let _ = std::fs::remove_file(&path);
    let mut store = explore::open_store(&path, &sample).unwrap();
    let evaluator = sample.setup().evaluator(&sample.contexts.points, workers, &dir).unwrap();
    let mut collector = Collector::default();
    let end = explore::run(&sample, &mut store, evaluator.as_ref(), &mut collector).unwrap();
    assert!(matches!(end, ExploreEnd::Complete(_)), "the collector never stops a run");
    let explored = collector.generations.clone();

    let plan = Plan { min_speed: Some(MIN_SPEED), contexts: Vec::new() };
    // An empty front (nothing walks yet) leaves sensitivity nothing to test.
    let tested = match sensitivity::run(&plan, &mut store, evaluator.as_ref(), &mut collector) {
        Ok(summary) => Some((summary.solutions, collector.take())),
        Err(error) => {
            println!("sensitivity of the sample: {error}");
            None
        }
    };
    let _ = std::fs::remove_file(&path);

    let mut exploration = Measured::default();
    explored.iter().for_each(|generation| exploration.absorb(generation));
    println!(
        "\n{:<21} {:>6} {:>11} {:>11} {:>8} {:>7} {:>7} {:>12} {:>11}",
        "measured",
        "trials",
        "full-length",
        "sim-s/trial",
        "sim-s",
        "wall-s",
        "CPU-s",
        "sim-s/wall-s",
        "sim-s/CPU-s"
    );
    let row = |label: &str, m: &Measured| {
        println!(
            "{label:<21} {:>6} {:>10.1}% {:>11.2} {:>8.0} {:>7.1} {:>7.1} {:>12.1} {:>11.1}",
            m.trials.len(),
            100.0 * m.full_share(),
            m.sim_per_trial(),
            m.sim(),
            m.wall,
            m.cpu,
            m.rate(),
            m.cpu_rate()
        )
    };
    for (g, measured) in explored.iter().enumerate() {
        row(&format!("explore, generation {}", g + 1), measured);
    }
    row("explore", &exploration);
    match &tested {
        Some((solutions, measured)) => {
            row(&format!("sensitivity {solutions} × {}", sample.contexts.points.len()), measured)
        }
        None => {
            println!("sensitivity: none (projected as full-length walks at the exploration's rate)")
        }
    }
    let thread_rate = |full: bool| {
        let (sim, wall) = exploration
            .trials
            .iter()
            .filter(|t| t.full == full)
            .fold((0.0, 0.0), |(s, w), t| (s + t.sim, w + t.wall));
        sim / wall
    };
    println!(
        "exploration trials on their worker thread, sim-s per wall-s: full-length {:.1}, falls {:.1}",
        thread_rate(true),
        thread_rate(false)
    );

    // Exploration: the sampled generations as measured (per ramp), the rest
    // as the last sampled one (low) or all walking (high).
    let sampled = exploration.sim() / sample.contexts.points.len() as f64 * contexts as f64;
    let later = ((study_generations - generations) * population * contexts) as f64;
    let last = explored.last().expect("at least one generation").sim_per_trial();
    let explore_sim = [sampled + later * last, sampled + later * duration];
    // Solution trials: sensitivity, then adapt-eval (the oracle walks every
    // solution at every unknown ramp; the other choices at most once each).
    let solutions = [THESIS_FRONT_SOLUTIONS, contexts * population];
    let sensitivity_trials = solutions.map(|s| s * contexts);
    let adapt_trials =
        solutions.map(|s| UNKNOWN_RAMPS * (s + DATASETS * (1 + REQUIREMENTS * APPROACHES)));
    let solution_trial = match &tested {
        Some((_, measured)) => measured.clone(),
        None => exploration.clone(),
    };
    let per_trial = [tested.as_ref().map_or(duration, |(_, m)| m.sim_per_trial()), duration];
    let times = |trials: [usize; 2]| [0, 1].map(|b| trials[b] as f64 * per_trial[b]);

    let last_share = 100.0 * explored.last().expect("at least one generation").full_share();
    println!(
        "\nprojection: low = generations {}–{study_generations} as generation {generations} \
         ({last_share:.1}% full-length, {last:.2} sim-s per trial), sensitivity and adapt-eval trials \
         as the sample's ({:.2} sim-s each), the thesis's {THESIS_FRONT_SOLUTIONS} front solutions \
         (Table 5.17); high = every later trial walks {duration} s, every front the whole population \
         ({})",
        generations + 1,
        per_trial[0],
        solutions[1]
    );
    println!(
        "{:<12} {:>12} {:>18} {:>20} {:>22}",
        "stage", "trials", "sim-s", "wall at sample rate", "2 free cores (CPU/2)"
    );
    let range = |[low, high]: [f64; 2]| format!("{:.1}–{:.1} h", low / 3600.0, high / 3600.0);
    let mut total = [[0.0; 2]; 2];
    let mut stage = |label: &str, trials: [usize; 2], sim: [f64; 2], rate: &Measured| {
        let wall = sim.map(|s| s / rate.rate());
        let free = sim.map(|s| s / rate.cpu_rate() / GOAL_CORES);
        for b in 0..2 {
            total[0][b] += wall[b];
            total[1][b] += free[b];
        }
        let trials = match trials[0] == trials[1] {
            true => trials[0].to_string(),
            false => format!("{}–{}", trials[0], trials[1]),
        };
        let sim = format!("{:.0}–{:.0}", sim[0], sim[1]);
        println!("{label:<12} {trials:>12} {sim:>18} {:>20} {:>22}", range(wall), range(free));
    };
    let explore_trials = contexts * population * study_generations;
    stage("explore", [explore_trials; 2], explore_sim, &exploration);
    stage("sensitivity", sensitivity_trials, times(sensitivity_trials), &solution_trial);
    stage("adapt-eval", adapt_trials, times(adapt_trials), &solution_trial);
    println!(
        "{:<12} {:>12} {:>18} {:>20} {:>22}",
        "total",
        "",
        "",
        range(total[0]),
        range(total[1])
    );
    println!(
        "goal: under 1 h on {GOAL_CORES} cores; projected {:.1}–{:.1}× the goal \
         at the sample's rate, {:.1}–{:.1}× on {GOAL_CORES} free cores (load average {} after)",
        total[0][0] / GOAL_SECONDS,
        total[0][1] / GOAL_SECONDS,
        total[1][0] / GOAL_SECONDS,
        total[1][1] / GOAL_SECONDS,
        load_average()
    );
}

/// The study cut to `ramps` and its first `generations`: the same config
/// otherwise (robot, parameters, objectives, population, trials, NSGA-II).
fn sample_of(study: &Experiment, ramps: &[f64], generations: usize) -> Experiment {
    let mut sample =
        pipeline::config::parse(&study.path, study.text.clone(), &Vocabulary::builtin())
            .unwrap_or_else(|e| panic!("{e}"));
    sample.contexts.points.retain(|point| ramps.contains(&point["ramp"]));
    assert_eq!(
        sample.contexts.points.len(),
        ramps.len(),
        "GAITLAB_PROJECTION_RAMPS: ramps of the study, out of {:?}",
        study.contexts.points.iter().map(|p| p["ramp"]).collect::<Vec<_>>()
    );
    assert!(
        (1..=study.nsga2.generations).contains(&generations),
        "GAITLAB_PROJECTION_GENERATIONS: 1 to {}",
        study.nsga2.generations
    );
    sample.nsga2.generations = generations;
    sample
}
