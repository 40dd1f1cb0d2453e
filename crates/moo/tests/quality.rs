//! The quality bar: on ZDT1 (population 100, 250 generations, 11 seeds,
//! reference point 1.1) the median front hypervolume must be within 0.5% of
//! pymoo 0.6.2's with the same operators, as the project measured it.

use moo::Settings;
use moo::problems::TestProblem;

const SEEDS: u64 = 11;
const TOLERANCE: f64 = 0.005;

fn median_hypervolume(problem: TestProblem, preset: Settings) -> f64 {
    let settings = Settings { population: 100, generations: 250, ..preset };
    let reference = vec![1.1; problem.n_obj()];
    let mut volumes: Vec<f64> = (0..SEEDS)
        .map(|seed| problem.front_hypervolume(&problem.solve(settings.clone(), seed), &reference))
        .collect();
    volumes.sort_by(f64::total_cmp);
    volumes[volumes.len() / 2]
}

fn assert_matches(preset: Settings, pymoo: f64) {
    let problem = TestProblem::Zdt1;
    let ours = median_hypervolume(problem, preset);
    let optimum = problem.optimum_hypervolume(&[1.1, 1.1]);
    assert!(ours < optimum, "median {ours} above the optimum {optimum}");
    let difference = (ours - pymoo) / pymoo;
    assert!(
        difference.abs() <= TOLERANCE,
        "median {ours} vs pymoo's {pymoo}: {:+.2}%",
        100.0 * difference
    );
}

#[test]
fn zdt1_with_pymoo_operators_matches_pymoo() {
    assert_matches(Settings::pymoo(), 0.8697);
}

#[test]
fn zdt1_with_thesis_operators_matches_pymoo_running_them() {
    assert_matches(Settings::thesis(), 0.8629);
}
