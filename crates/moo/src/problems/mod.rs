//! Benchmark problems with known fronts, for checking the optimizer against
//! published results. Genomes are in [0, 1]^n and every objective is
//! minimized.

mod dtlz;
mod zdt;

pub use dtlz::dtlz2;
pub use zdt::{zdt1, zdt2, zdt3};

use crate::direction::Direction;
use crate::nsga2::Nsga2;
use crate::settings::Settings;

/// The problems the project compares against pymoo, at their usual sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TestProblem {
    /// 30 variables.
    Zdt1,
    /// 30 variables.
    Zdt2,
    /// 30 variables.
    Zdt3,
    /// 12 variables, 3 objectives.
    Dtlz2,
}

impl TestProblem {
    pub const ALL: [TestProblem; 4] =
        [TestProblem::Zdt1, TestProblem::Zdt2, TestProblem::Zdt3, TestProblem::Dtlz2];

    pub fn name(self) -> &'static str {
        match self {
            TestProblem::Zdt1 => "ZDT1",
            TestProblem::Zdt2 => "ZDT2",
            TestProblem::Zdt3 => "ZDT3",
            TestProblem::Dtlz2 => "DTLZ2",
        }
    }

    pub fn n_var(self) -> usize {
        match self {
            TestProblem::Dtlz2 => 12,
            _ => 30,
        }
    }

    pub fn n_obj(self) -> usize {
        match self {
            TestProblem::Dtlz2 => 3,
            _ => 2,
        }
    }

    pub fn evaluate(self, x: &[f64]) -> Vec<f64> {
        match self {
            TestProblem::Zdt1 => zdt1(x),
            TestProblem::Zdt2 => zdt2(x),
            TestProblem::Zdt3 => zdt3(x),
            TestProblem::Dtlz2 => dtlz2(x, 3),
        }
    }

    /// At least `n` points sampled from the true Pareto front (ZDT3: the
    /// same number on each of its five pieces; DTLZ2: the smallest simplex
    /// lattice with enough points, projected onto the sphere).
    pub fn true_front(self, n: usize) -> Vec<Vec<f64>> {
        match self {
            TestProblem::Zdt1 => zdt::sampled(n, zdt::zdt1_front),
            TestProblem::Zdt2 => zdt::sampled(n, zdt::zdt2_front),
            TestProblem::Zdt3 => zdt::zdt3_sampled(n.div_ceil(zdt::ZDT3_PIECES.len())),
            TestProblem::Dtlz2 => {
                let divisions = (1..)
                    .find(|p| (p + 1) * (p + 2) / 2 >= n)
                    .expect("some lattice is large enough");
                dtlz::sphere_lattice(3, divisions)
            }
        }
    }

    /// Hypervolume of the whole (continuous) true front against
    /// `reference`, computed analytically.
    ///
    /// # Panics
    /// If the reference does not bound the front's nadir point.
    pub fn optimum_hypervolume(self, reference: &[f64]) -> f64 {
        assert_eq!(reference.len(), self.n_obj(), "reference point of the wrong length");
        match self {
            TestProblem::Zdt1 => zdt::front_hypervolume(|x| x - 2.0 / 3.0 * x.powf(1.5), reference),
            TestProblem::Zdt2 => zdt::front_hypervolume(|x| x - x.powi(3) / 3.0, reference),
            TestProblem::Zdt3 => zdt::zdt3_hypervolume(reference),
            TestProblem::Dtlz2 => {
                assert!(
                    reference.iter().all(|&r| r >= 1.0),
                    "the reference {reference:?} must bound the nadir (1, 1, 1)"
                );
                // The box minus the unit ball's positive octant.
                reference.iter().product::<f64>() - std::f64::consts::PI / 6.0
            }
        }
    }

    /// Runs NSGA-II on this problem for `settings.generations` generations.
    pub fn solve(self, settings: Settings, seed: u64) -> Nsga2 {
        let mut nsga2 =
            Nsga2::new(self.n_var(), vec![Direction::Minimize; self.n_obj()], settings, seed);
        while !nsga2.finished() {
            let objectives = nsga2.ask().iter().map(|x| self.evaluate(x)).collect();
            nsga2.tell(objectives);
        }
        nsga2
    }

    /// Hypervolume of the optimizer's current non-dominated front.
    pub fn front_hypervolume(self, nsga2: &Nsga2, reference: &[f64]) -> f64 {
        let front: Vec<Vec<f64>> = nsga2.front().iter().map(|i| i.objectives.clone()).collect();
        crate::hypervolume(&front, reference)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hypervolume;

    #[test]
    fn optimum_hypervolumes_match_the_published_values() {
        let published = [
            (TestProblem::Zdt1, 0.8767),
            (TestProblem::Zdt2, 0.5433),
            (TestProblem::Zdt3, 1.3318),
            (TestProblem::Dtlz2, 0.8074),
        ];
        for (problem, value) in published {
            let reference = vec![1.1; problem.n_obj()];
            let optimum = problem.optimum_hypervolume(&reference);
            assert!((optimum - value).abs() < 5e-5, "{}: {optimum} vs {value}", problem.name());
        }
    }

    #[test]
    fn dense_true_fronts_approach_the_optimum_from_below() {
        for (problem, n, tolerance) in [
            (TestProblem::Zdt1, 20_000, 1e-4),
            (TestProblem::Zdt2, 20_000, 1e-4),
            (TestProblem::Zdt3, 20_000, 1e-4),
            (TestProblem::Dtlz2, 5_000, 1e-2),
        ] {
            let reference = vec![1.1; problem.n_obj()];
            let front = problem.true_front(n);
            assert!(front.len() >= n);
            let (sampled, optimum) =
                (hypervolume(&front, &reference), problem.optimum_hypervolume(&reference));
            assert!(
                sampled <= optimum + 1e-12 && optimum - sampled < tolerance,
                "{}: {sampled} vs {optimum}",
                problem.name()
            );
        }
    }

    #[test]
    fn pareto_genomes_evaluate_onto_the_front() {
        let mut x = vec![0.0; 30];
        x[0] = 0.2;
        assert_eq!(TestProblem::Zdt2.evaluate(&x), vec![0.2, 0.96]);
        let mut y = vec![0.5; 12];
        y[..2].copy_from_slice(&[1.0, 0.0]);
        let f = TestProblem::Dtlz2.evaluate(&y);
        assert!(f[0].abs() < 1e-12 && f[1].abs() < 1e-12 && (f[2] - 1.0).abs() < 1e-12);
    }

    #[test]
    #[should_panic(expected = "must bound")]
    fn a_reference_inside_the_front_is_rejected() {
        TestProblem::Zdt1.optimum_hypervolume(&[0.9, 1.1]);
    }
}
