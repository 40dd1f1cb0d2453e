//! Quality and speed against pymoo 0.6.2: every test problem under both
//! operator presets (population 100, 250 generations, 11 seeds, reference
//! point 1.1 per objective), then non-dominated sorting of 10,000 points in
//! 4 objectives. Run with `cargo bench -p moo`.

use std::time::{Duration, Instant};

use moo::problems::TestProblem;
use moo::{Direction, Settings, hypervolume, non_dominated_sort};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// pymoo's medians are over seeds 0..11; the extra seeds show how much of a
/// difference is that sample's luck.
const SEEDS: u64 = 11;
const MORE_SEEDS: u64 = 55;

/// pymoo's median hypervolumes as the project measured them:
/// (problem, with pymoo's default operators, with the thesis operators).
const PYMOO: [(TestProblem, f64, f64); 4] = [
    (TestProblem::Zdt1, 0.8697, 0.8629),
    (TestProblem::Zdt2, 0.5364, 0.5281),
    (TestProblem::Zdt3, 1.3275, 1.3179),
    (TestProblem::Dtlz2, 0.7065, 0.6677),
];

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 { values[n / 2] } else { (values[n / 2 - 1] + values[n / 2]) / 2.0 }
}

/// Median front hypervolume over `SEEDS` and over `MORE_SEEDS` seeds, and
/// mean seconds per run.
fn quality(problem: TestProblem, settings: &Settings) -> (f64, f64, f64) {
    let reference = vec![1.1; problem.n_obj()];
    let mut volumes = Vec::new();
    let mut elapsed = Duration::ZERO;
    for seed in 0..MORE_SEEDS {
        let start = Instant::now();
        let nsga2 = problem.solve(settings.clone(), seed);
        elapsed += start.elapsed();
        volumes.push(problem.front_hypervolume(&nsga2, &reference));
    }
    let first = median(&mut volumes[..SEEDS as usize].to_vec());
    (first, median(&mut volumes), elapsed.as_secs_f64() / MORE_SEEDS as f64)
}

/// Best of five wall times of sorting `points`, and the number of fronts.
fn time_sort(points: &[Vec<f64>]) -> (Duration, usize) {
    let directions = vec![Direction::Minimize; points[0].len()];
    (0..5)
        .map(|_| {
            let start = Instant::now();
            let fronts = non_dominated_sort(points, &directions);
            (start.elapsed(), fronts.len())
        })
        .min()
        .expect("five runs")
}

fn main() {
    println!(
        "NSGA-II vs pymoo 0.6.2: population 100, 250 generations, {SEEDS} seeds, median hypervolume (reference 1.1)"
    );
    println!(
        "{:<7} {:<8} {:>9} {:>9} {:>8} {:>9} {:>8} {:>10}",
        "problem", "settings", "median", "pymoo", "diff %", "optimum", "s/run", "median@55"
    );
    for (problem, pymoo_default, pymoo_thesis) in PYMOO {
        let presets = [
            ("pymoo", Settings::pymoo(), pymoo_default),
            ("thesis", Settings::thesis(), pymoo_thesis),
        ];
        for (name, preset, theirs) in presets {
            let settings = Settings { population: 100, generations: 250, ..preset };
            let (ours, more, seconds) = quality(problem, &settings);
            let optimum = problem.optimum_hypervolume(&vec![1.1; problem.n_obj()]);
            let diff = 100.0 * (ours - theirs) / theirs;
            println!(
                "{:<7} {name:<8} {ours:>9.4} {theirs:>9.4} {diff:>+8.2} {optimum:>9.4} {seconds:>8.3} {more:>10.4}",
                problem.name()
            );
        }
    }

    let rng = &mut ChaCha8Rng::seed_from_u64(0);
    let random: Vec<Vec<f64>> =
        (0..10_000).map(|_| (0..4).map(|_| rng.r#gen::<f64>()).collect()).collect();
    // Points on the plane x0 + x1 + x2 + x3 = 1: a single front, the worst case.
    let one_front: Vec<Vec<f64>> =
        random.iter().map(|p| p.iter().map(|v| v / p.iter().sum::<f64>()).collect()).collect();
    println!();
    for (label, points) in [("uniform random", &random), ("all on one front", &one_front)] {
        let (time, fronts) = time_sort(points);
        println!(
            "non-dominated sort, 10,000 x 4, {label}: {:.1} ms ({fronts} fronts)",
            time.as_secs_f64() * 1e3
        );
    }

    // Mutually non-dominated points on the unit sphere: every one counts.
    for (n, d) in [(100, 3), (100, 4), (100, 5), (50, 6)] {
        let sphere: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                let p: Vec<f64> = (0..d).map(|_| rng.r#gen::<f64>()).collect();
                let norm = p.iter().map(|v| v * v).sum::<f64>().sqrt();
                p.iter().map(|v| v / norm).collect()
            })
            .collect();
        let start = Instant::now();
        let volume = hypervolume(&sphere, &vec![1.1; d]);
        println!(
            "hypervolume, {n} points on a sphere in {d} objectives: {:.1} ms (volume {volume:.4})",
            start.elapsed().as_secs_f64() * 1e3
        );
    }
}
