//! One generation's offspring: tournament, crossover, mutation, and
//! (optionally) rejection of duplicates.

use rand::Rng;

use crate::direction::Direction;
use crate::individual::Individual;
use crate::settings::Settings;

/// Rounds of re-mating before duplicates are accepted after all (pymoo gives
/// up after the same number and returns a short batch instead).
const MAX_ROUNDS: usize = 100;

/// `count` children of `population`.
pub(crate) fn offspring<R: Rng + ?Sized>(
    population: &[Individual],
    directions: &[Direction],
    settings: &Settings,
    count: usize,
    rng: &mut R,
) -> Vec<Vec<f64>> {
    let n_var = population[0].genome.len();
    let (crossover, mutation) = (settings.crossover(), settings.mutation(n_var));
    let mut batch: Vec<Vec<f64>> = Vec::with_capacity(count);
    let mut duplicates: Vec<Vec<f64>> = Vec::new();
    for _ in 0..MAX_ROUNDS {
        let remaining = count - batch.len();
        if remaining == 0 {
            break;
        }
        let parents =
            settings.tournament.select(population, directions, 2 * remaining.div_ceil(2), rng);
        for pair in parents.chunks(2) {
            for mut child in
                crossover.cross(&population[pair[0]].genome, &population[pair[1]].genome, rng)
            {
                if batch.len() == count {
                    break;
                }
                mutation.mutate(&mut child, rng);
                if settings.eliminate_duplicates && is_duplicate(&child, population, &batch) {
                    duplicates.push(child);
                } else {
                    batch.push(child);
                }
            }
        }
    }
    let missing = count - batch.len();
    batch.extend(duplicates.into_iter().take(missing));
    batch
}

fn is_duplicate(child: &[f64], population: &[Individual], batch: &[Vec<f64>]) -> bool {
    population
        .iter()
        .map(|p| p.genome.as_slice())
        .chain(batch.iter().map(Vec::as_slice))
        .any(|g| g == child)
}

#[cfg(test)]
mod tests {
    use super::*;
    use Direction::Minimize;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn clones(genome: Vec<f64>, n: usize) -> Vec<Individual> {
        vec![Individual { genome, objectives: vec![0.0], rank: 0, crowding: 0.0 }; n]
    }

    fn without_variation(eliminate_duplicates: bool) -> Settings {
        Settings {
            crossover_rate: 0.0,
            mutant_rate: 0.0,
            eliminate_duplicates,
            ..Settings::thesis()
        }
    }

    #[test]
    fn makes_the_requested_number_of_children_in_bounds() {
        let rng = &mut ChaCha8Rng::seed_from_u64(1);
        let population: Vec<Individual> = (0..10)
            .map(|i| Individual {
                genome: vec![i as f64 / 10.0; 3],
                objectives: vec![i as f64],
                rank: i,
                crowding: 0.0,
            })
            .collect();
        for count in [1, 7, 10] {
            let children = offspring(&population, &[Minimize], &Settings::pymoo(), count, rng);
            assert_eq!(children.len(), count);
            assert!(children.iter().flatten().all(|g| (0.0..=1.0).contains(g)));
        }
    }

    #[test]
    fn duplicates_are_re_drawn() {
        // Without variation every child copies a parent. Two distinct parents
        // cannot yield new genomes, so elimination must fall back to copies;
        // with mutation back on, no child may repeat a parent or another.
        let rng = &mut ChaCha8Rng::seed_from_u64(2);
        let mut population = clones(vec![0.25, 0.25], 3);
        population[0].genome = vec![0.75, 0.75];
        let copies = offspring(&population, &[Minimize], &without_variation(true), 4, rng);
        assert_eq!(copies.len(), 4);
        assert!(copies.iter().all(|c| population.iter().any(|p| &p.genome == c)));
        let varied = Settings { mutant_rate: 1.0, mutation_rate: 0.5, ..without_variation(true) };
        let children = offspring(&population, &[Minimize], &varied, 6, rng);
        for (i, child) in children.iter().enumerate() {
            assert!(!population.iter().any(|p| &p.genome == child));
            assert!(!children[..i].contains(child));
        }
    }

    #[test]
    fn duplicates_are_kept_when_allowed() {
        let rng = &mut ChaCha8Rng::seed_from_u64(3);
        let population = clones(vec![0.5; 4], 4);
        let children = offspring(&population, &[Minimize], &without_variation(false), 4, rng);
        assert_eq!(children, vec![vec![0.5; 4]; 4]);
    }
}
