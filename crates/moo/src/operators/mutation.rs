//! Polynomial mutation, Deb's bounded form on [0, 1].

use rand::Rng;
use serde::{Deserialize, Serialize};

/// What a mutation rate counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MutationScale {
    /// The rate is each gene's probability of mutating (the thesis).
    Gene,
    /// The rate is the expected number of mutated genes per genome, so each
    /// gene mutates with probability rate / n, capped at 0.5 (pymoo's
    /// `min(0.5, 1/n)` for rate 1).
    Genome,
}

impl MutationScale {
    /// Each gene's mutation probability in a genome of `n_var` genes.
    pub fn gene_rate(self, rate: f64, n_var: usize) -> f64 {
        match self {
            MutationScale::Gene => rate,
            MutationScale::Genome => (rate / n_var as f64).min(0.5),
        }
    }
}

/// Polynomial mutation: a child is mutated with probability `genome_rate`,
/// and then each of its genes independently with probability `gene_rate`,
/// with distribution index `eta`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolynomialMutation {
    pub genome_rate: f64,
    pub gene_rate: f64,
    pub eta: f64,
}

impl PolynomialMutation {
    pub fn mutate<R: Rng + ?Sized>(&self, genome: &mut [f64], rng: &mut R) {
        if !rng.gen_bool(self.genome_rate) {
            return;
        }
        for gene in genome {
            if rng.gen_bool(self.gene_rate) {
                *gene = perturb(*gene, rng.r#gen(), self.eta);
            }
        }
    }
}

/// Gene `x` moved by the uniform draw `u`: `u` below one half moves it down,
/// above moves it up, with the polynomial density scaled so that the move
/// reaches the bound exactly at u = 0 or 1.
pub(crate) fn perturb(x: f64, u: f64, eta: f64) -> f64 {
    let power = eta + 1.0;
    let delta = if u <= 0.5 {
        (2.0 * u + (1.0 - 2.0 * u) * (1.0 - x).powf(power)).powf(1.0 / power) - 1.0
    } else {
        1.0 - (2.0 * (1.0 - u) + 2.0 * (u - 0.5) * x.powf(power)).powf(1.0 / power)
    };
    (x + delta).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    const ALWAYS: PolynomialMutation =
        PolynomialMutation { genome_rate: 1.0, gene_rate: 1.0, eta: 15.0 };

    /// CDF of the mutated value of `x`, inverted from `perturb`'s formula.
    fn mutated_cdf(x: f64, y: f64, eta: f64) -> f64 {
        let power = eta + 1.0;
        let (below, above) = ((1.0 - x).powf(power), x.powf(power));
        if y <= x {
            ((1.0 - x + y).powf(power) - below) / (2.0 * (1.0 - below))
        } else {
            ((2.0 - above) - (1.0 - (y - x)).powf(power)) / (2.0 * (1.0 - above))
        }
    }

    #[test]
    fn mutated_values_follow_the_analytic_distribution() {
        let rng = &mut ChaCha8Rng::seed_from_u64(6);
        for (x, eta) in [(0.2, 15.0), (0.9, 2.0), (0.5, 20.0)] {
            let mutation = PolynomialMutation { eta, ..ALWAYS };
            let mut samples: Vec<f64> = (0..40_000)
                .map(|_| {
                    let mut genome = [x];
                    mutation.mutate(&mut genome, rng);
                    genome[0]
                })
                .collect();
            samples.sort_by(f64::total_cmp);
            let n = samples.len() as f64;
            let worst = samples
                .iter()
                .enumerate()
                .map(|(i, &y)| (mutated_cdf(x, y, eta) - (i as f64 + 0.5) / n).abs())
                .fold(0.0, f64::max);
            // 1% Kolmogorov–Smirnov critical distance for 40,000 samples: 0.008.
            assert!(worst < 0.008, "x={x} eta={eta}: KS distance {worst}");
            let below = samples.iter().filter(|&&y| y < x).count() as f64 / n;
            assert!((below - 0.5).abs() < 0.01, "moves down half the time, got {below}");
        }
    }

    #[test]
    fn reaches_but_never_passes_the_bounds() {
        for x in [0.0, 0.3, 1.0] {
            assert!(perturb(x, 0.0, 20.0) < 1e-12);
            assert!(perturb(x, 1.0, 20.0) > 1.0 - 1e-12);
            assert_eq!(perturb(x, 0.5, 20.0), x);
        }
        let rng = &mut ChaCha8Rng::seed_from_u64(8);
        for _ in 0..10_000 {
            let y = perturb(rng.r#gen(), rng.r#gen(), rng.gen_range(0.0..30.0));
            assert!((0.0..=1.0).contains(&y));
        }
    }

    #[test]
    fn rates_gate_genomes_and_genes() {
        let rng = &mut ChaCha8Rng::seed_from_u64(3);
        let count_changed = |mutation: PolynomialMutation, rng: &mut ChaCha8Rng| -> usize {
            (0..1_000)
                .map(|_| {
                    let mut genome = vec![0.5; 10];
                    mutation.mutate(&mut genome, rng);
                    genome.iter().filter(|&&g| g != 0.5).count()
                })
                .sum()
        };
        let some_genes = PolynomialMutation { gene_rate: 0.1, ..ALWAYS };
        let changed = count_changed(some_genes, rng);
        assert!((900..1_100).contains(&changed), "{changed} of 10000 genes at rate 0.1");
        let no_genomes = PolynomialMutation { genome_rate: 0.0, ..ALWAYS };
        assert_eq!(count_changed(no_genomes, rng), 0);
        let most_genomes = PolynomialMutation { genome_rate: 0.9, ..ALWAYS };
        let changed = count_changed(most_genomes, rng);
        assert!((8_800..9_200).contains(&changed), "{changed} of 10000 genes at genome rate 0.9");
    }

    #[test]
    fn genome_scale_divides_by_length() {
        assert_eq!(MutationScale::Genome.gene_rate(1.0, 20), 0.05);
        assert_eq!(MutationScale::Genome.gene_rate(1.0, 1), 0.5);
        assert_eq!(MutationScale::Gene.gene_rate(0.1, 20), 0.1);
    }
}
