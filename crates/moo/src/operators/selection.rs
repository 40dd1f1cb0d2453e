//! Binary tournament selection of mating parents.

use std::cmp::Ordering;

use rand::Rng;
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

use crate::direction::{Direction, dominates};
use crate::individual::Individual;

/// How a binary tournament decides; both fall back to the larger crowding
/// distance, then to a coin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tournament {
    /// Deb's crowded comparison: the lower non-domination rank wins (the
    /// thesis, Sferes2).
    Rank,
    /// The Pareto-dominating individual wins (pymoo's NSGA2). Unlike rank,
    /// two members of different fronts may be incomparable.
    Dominance,
}

impl Tournament {
    /// The winner between `population[a]` and `population[b]`.
    pub fn winner<R: Rng + ?Sized>(
        self,
        population: &[Individual],
        a: usize,
        b: usize,
        directions: &[Direction],
        rng: &mut R,
    ) -> usize {
        let (x, y) = (&population[a], &population[b]);
        // Greater means `a` is better.
        let first = match self {
            Tournament::Rank => y.rank.cmp(&x.rank),
            Tournament::Dominance if dominates(&x.objectives, &y.objectives, directions) => {
                Ordering::Greater
            }
            Tournament::Dominance if dominates(&y.objectives, &x.objectives, directions) => {
                Ordering::Less
            }
            Tournament::Dominance => Ordering::Equal,
        };
        match first.then(x.crowding.total_cmp(&y.crowding)) {
            Ordering::Greater => a,
            Ordering::Less => b,
            Ordering::Equal if rng.gen_bool(0.5) => a,
            Ordering::Equal => b,
        }
    }

    /// Indices of `count` tournament winners. Competitors are drawn from
    /// back-to-back random permutations of the population, so every
    /// individual competes equally often (as in Deb's code and pymoo).
    pub fn select<R: Rng + ?Sized>(
        self,
        population: &[Individual],
        directions: &[Direction],
        count: usize,
        rng: &mut R,
    ) -> Vec<usize> {
        let n = population.len();
        let mut competitors = Vec::with_capacity(2 * count + n);
        while competitors.len() < 2 * count {
            let mut permutation: Vec<usize> = (0..n).collect();
            permutation.shuffle(rng);
            competitors.extend(permutation);
        }
        competitors[..2 * count]
            .chunks(2)
            .map(|pair| self.winner(population, pair[0], pair[1], directions, rng))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Direction::Minimize;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn individual(objectives: Vec<f64>, rank: usize, crowding: f64) -> Individual {
        Individual { genome: vec![0.0], objectives, rank, crowding }
    }

    const BOTH: [Direction; 2] = [Minimize, Minimize];

    #[test]
    fn lower_rank_wins_whatever_the_crowding() {
        let population =
            vec![individual(vec![1.0, 1.0], 0, 0.1), individual(vec![2.0, 2.0], 1, f64::INFINITY)];
        let rng = &mut ChaCha8Rng::seed_from_u64(0);
        assert_eq!(Tournament::Rank.winner(&population, 0, 1, &BOTH, rng), 0);
        assert_eq!(Tournament::Rank.winner(&population, 1, 0, &BOTH, rng), 0);
    }

    #[test]
    fn equal_rank_goes_to_the_larger_crowding() {
        let population =
            vec![individual(vec![1.0, 2.0], 0, 0.5), individual(vec![2.0, 1.0], 0, 0.7)];
        let rng = &mut ChaCha8Rng::seed_from_u64(0);
        for kind in [Tournament::Rank, Tournament::Dominance] {
            assert_eq!(kind.winner(&population, 0, 1, &BOTH, rng), 1);
            assert_eq!(kind.winner(&population, 1, 0, &BOTH, rng), 1);
        }
    }

    #[test]
    fn dominance_ignores_rank_of_incomparable_individuals() {
        // Different ranks, but neither dominates the other: crowding decides.
        let population =
            vec![individual(vec![1.0, 5.0], 0, 0.2), individual(vec![5.0, 0.5], 2, 0.9)];
        let rng = &mut ChaCha8Rng::seed_from_u64(0);
        assert_eq!(Tournament::Dominance.winner(&population, 0, 1, &BOTH, rng), 1);
        assert_eq!(Tournament::Rank.winner(&population, 0, 1, &BOTH, rng), 0);
        let dominated =
            vec![individual(vec![1.0, 1.0], 0, 0.0), individual(vec![2.0, 2.0], 1, 9.0)];
        assert_eq!(Tournament::Dominance.winner(&dominated, 1, 0, &BOTH, rng), 0);
    }

    #[test]
    fn full_ties_are_a_fair_coin() {
        let population = vec![individual(vec![1.0, 1.0], 0, f64::INFINITY); 2];
        let rng = &mut ChaCha8Rng::seed_from_u64(5);
        let wins = (0..10_000)
            .filter(|_| Tournament::Rank.winner(&population, 0, 1, &BOTH, rng) == 0)
            .count();
        assert!((4_800..5_200).contains(&wins), "{wins} wins of 10000");
    }

    #[test]
    fn everyone_competes_equally_often_and_the_best_wins_its_share() {
        // Ranks 0..10: the best individual wins every tournament it enters,
        // and in 10 winners from 20 competitors it enters exactly twice.
        let population: Vec<Individual> =
            (0..10).map(|r| individual(vec![r as f64, r as f64], r, 0.0)).collect();
        let rng = &mut ChaCha8Rng::seed_from_u64(9);
        for _ in 0..50 {
            let winners = Tournament::Rank.select(&population, &BOTH, 10, rng);
            assert_eq!(winners.len(), 10);
            assert_eq!(winners.iter().filter(|&&w| w == 0).count(), 2);
            assert!(!winners.contains(&9), "the worst always meets a better rank");
        }
    }
}
