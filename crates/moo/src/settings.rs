//! NSGA-II operator settings as data, with the two presets the project
//! compares: the thesis's Sferes2 run and pymoo's defaults.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::operators::{MutationScale, PolynomialMutation, Sbx, Tournament};

/// Everything that shapes a run besides the problem and the seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Parents kept each generation, and offspring made per generation.
    pub population: usize,
    /// Generations the caller means to run, the initial population counting
    /// as the first (as in pymoo's `n_gen`); the optimizer itself only
    /// reports it through [`crate::Nsga2::finished`].
    pub generations: usize,
    /// Probability that a parent pair is crossed at all (otherwise the
    /// children start as copies of the parents).
    pub crossover_rate: f64,
    /// Probability that each gene of a crossed pair takes part in SBX:
    /// 1 in the thesis (Sferes2 crosses every gene), 0.5 in pymoo and Deb's
    /// reference code.
    pub crossover_gene_rate: f64,
    /// SBX distribution index: larger keeps children closer to the parents.
    pub eta_c: f64,
    /// How likely genes are to mutate; see `mutation_scale` for the unit.
    pub mutation_rate: f64,
    /// Whether `mutation_rate` is each gene's probability or the expected
    /// number of mutated genes per genome.
    pub mutation_scale: MutationScale,
    /// Probability that a child is handed to mutation at all: 1 in the
    /// thesis, 0.9 in pymoo (its `PM(prob=0.9)`).
    pub mutant_rate: f64,
    /// Polynomial-mutation distribution index.
    pub eta_m: f64,
    /// How binary tournaments pick mating parents.
    pub tournament: Tournament,
    /// Re-draw children identical to a parent-population genome or to an
    /// earlier child of the same batch, as pymoo does by default.
    pub eliminate_duplicates: bool,
}

impl Settings {
    /// The thesis's Sferes2 settings (its Table 5.1): every gene of a crossed
    /// pair crossed, each gene mutated with probability 0.1, Deb's crowded
    /// tournament, duplicates kept.
    pub fn thesis() -> Settings {
        Settings {
            population: 100,
            generations: 100,
            crossover_rate: 0.5,
            crossover_gene_rate: 1.0,
            eta_c: 10.0,
            mutation_rate: 0.1,
            mutation_scale: MutationScale::Gene,
            mutant_rate: 1.0,
            eta_m: 15.0,
            tournament: Tournament::Rank,
            eliminate_duplicates: false,
        }
    }

    /// pymoo 0.6's NSGA2 defaults: `SBX(prob=0.9, prob_var=0.5, eta=15)`,
    /// `PM(prob=0.9, eta=20)` with its 1/n per-gene rate, a tournament by
    /// dominance then crowding, duplicate elimination.
    pub fn pymoo() -> Settings {
        Settings {
            population: 100,
            generations: 100,
            crossover_rate: 0.9,
            crossover_gene_rate: 0.5,
            eta_c: 15.0,
            mutation_rate: 1.0,
            mutation_scale: MutationScale::Genome,
            mutant_rate: 0.9,
            eta_m: 20.0,
            tournament: Tournament::Dominance,
            eliminate_duplicates: true,
        }
    }

    /// Checks every field is usable.
    pub fn validate(&self) -> Result<(), SettingsError> {
        if self.population < 2 {
            return Err(SettingsError::Population(self.population));
        }
        let probabilities = [
            ("crossover_rate", self.crossover_rate),
            ("crossover_gene_rate", self.crossover_gene_rate),
            ("mutant_rate", self.mutant_rate),
        ];
        let gene_rate = [("mutation_rate", self.mutation_rate)];
        let per_gene =
            if self.mutation_scale == MutationScale::Gene { &gene_rate[..] } else { &[] };
        for &(field, value) in probabilities.iter().chain(per_gene) {
            if !(0.0..=1.0).contains(&value) {
                return Err(SettingsError::Probability { field, value });
            }
        }
        for (field, value) in
            [("eta_c", self.eta_c), ("eta_m", self.eta_m), ("mutation_rate", self.mutation_rate)]
        {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SettingsError::NonNegative { field, value });
            }
        }
        Ok(())
    }

    /// The crossover these settings describe.
    pub fn crossover(&self) -> Sbx {
        Sbx { rate: self.crossover_rate, gene_rate: self.crossover_gene_rate, eta: self.eta_c }
    }

    /// The mutation these settings describe for genomes of `n_var` genes.
    pub fn mutation(&self, n_var: usize) -> PolynomialMutation {
        PolynomialMutation {
            genome_rate: self.mutant_rate,
            gene_rate: self.mutation_scale.gene_rate(self.mutation_rate, n_var),
            eta: self.eta_m,
        }
    }
}

/// Why [`Settings::validate`] rejected a value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SettingsError {
    #[error("population {0} is below 2")]
    Population(usize),
    #[error("{field} = {value} is not a probability in [0, 1]")]
    Probability { field: &'static str, value: f64 },
    #[error("{field} = {value} must be finite and at least 0")]
    NonNegative { field: &'static str, value: f64 },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_differ() {
        assert_eq!(Settings::thesis().validate(), Ok(()));
        assert_eq!(Settings::pymoo().validate(), Ok(()));
        assert_ne!(Settings::thesis(), Settings::pymoo());
    }

    #[test]
    fn rejects_bad_values() {
        let with = |change: fn(&mut Settings)| {
            let mut settings = Settings::thesis();
            change(&mut settings);
            settings.validate()
        };
        assert_eq!(with(|s| s.population = 1), Err(SettingsError::Population(1)));
        assert_eq!(
            with(|s| s.crossover_rate = 1.5),
            Err(SettingsError::Probability { field: "crossover_rate", value: 1.5 })
        );
        assert_eq!(
            with(|s| s.mutation_rate = 2.0),
            Err(SettingsError::Probability { field: "mutation_rate", value: 2.0 })
        );
        assert_eq!(
            with(|s| s.eta_m = -1.0),
            Err(SettingsError::NonNegative { field: "eta_m", value: -1.0 })
        );
        assert!(with(|s| s.eta_c = f64::NAN).is_err());
        // Per genome, the rate is an expected count and may exceed 1.
        let mut per_genome = Settings::pymoo();
        per_genome.mutation_rate = 2.0;
        assert_eq!(per_genome.validate(), Ok(()));
    }

    #[test]
    fn pymoo_mutates_one_gene_in_n() {
        assert_eq!(Settings::pymoo().mutation(30).gene_rate, 1.0 / 30.0);
        assert_eq!(Settings::pymoo().mutation(1).gene_rate, 0.5);
        assert_eq!(Settings::thesis().mutation(30).gene_rate, 0.1);
    }
}
