//! Elitist survival: the best of parents and children by front, then by
//! crowding distance.

use rand::Rng;
use rand::seq::SliceRandom;

use crate::crowding::crowding_distance;
use crate::direction::Direction;
use crate::individual::Individual;
use crate::sorting::non_dominated_sort;

/// The `count` survivors of `candidates`: whole fronts while they fit, then
/// the most isolated members of the first front that does not (ties broken
/// at random). Survivors come front by front, with rank and crowding set;
/// crowding is measured within the whole front, before it is cut.
pub fn rank_and_crowding<R: Rng + ?Sized>(
    candidates: Vec<Individual>,
    directions: &[Direction],
    count: usize,
    rng: &mut R,
) -> Vec<Individual> {
    let objectives: Vec<Vec<f64>> = candidates.iter().map(|c| c.objectives.clone()).collect();
    let mut chosen: Vec<(usize, usize, f64)> = Vec::with_capacity(count);
    for (rank, front) in non_dominated_sort(&objectives, directions).iter().enumerate() {
        let room = count - chosen.len();
        if room == 0 {
            break;
        }
        let mut members: Vec<(usize, f64)> =
            front.iter().copied().zip(crowding_distance(&objectives, front)).collect();
        if members.len() > room {
            members.shuffle(rng);
            // Stable, so equally crowded members stay in shuffled order.
            members.sort_by(|a, b| b.1.total_cmp(&a.1));
            members.truncate(room);
        }
        chosen.extend(members.into_iter().map(|(i, crowding)| (i, rank, crowding)));
    }
    let mut slots: Vec<Option<Individual>> = candidates.into_iter().map(Some).collect();
    chosen
        .into_iter()
        .map(|(i, rank, crowding)| {
            let individual = slots[i].take().expect("each candidate is chosen at most once");
            Individual { rank, crowding, ..individual }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use Direction::{Maximize, Minimize};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn candidates(objectives: &[[f64; 2]]) -> Vec<Individual> {
        objectives
            .iter()
            .enumerate()
            .map(|(i, o)| Individual {
                genome: vec![i as f64],
                objectives: o.to_vec(),
                rank: 99,
                crowding: -1.0,
            })
            .collect()
    }

    fn ids(survivors: &[Individual]) -> Vec<usize> {
        survivors.iter().map(|s| s.genome[0] as usize).collect()
    }

    #[test]
    fn keeps_whole_fronts_then_the_least_crowded() {
        // Front 0: four points, point 1 crowded against point 2 (crowding
        // 0.55 against 1.5); front 1: two points.
        let pool =
            candidates(&[[0.0, 4.0], [1.0, 3.0], [1.1, 2.9], [4.0, 0.0], [3.0, 5.0], [5.0, 3.0]]);
        let rng = &mut ChaCha8Rng::seed_from_u64(1);
        let survivors = rank_and_crowding(pool.clone(), &[Minimize, Minimize], 5, rng);
        let kept = ids(&survivors);
        assert_eq!(kept[..4], [0, 1, 2, 3]);
        assert!(kept[4] == 4 || kept[4] == 5);
        assert!(survivors[..4].iter().all(|s| s.rank == 0));
        assert_eq!(survivors[4].rank, 1);
        assert_eq!(survivors[4].crowding, f64::INFINITY);
        // Cutting into front 0 drops the most crowded point.
        let cut = rank_and_crowding(pool, &[Minimize, Minimize], 3, rng);
        let mut kept = ids(&cut);
        kept.sort_unstable();
        assert_eq!(kept, [0, 2, 3]);
        assert!((cut[2].crowding - 1.5).abs() < 1e-12);
    }

    #[test]
    fn equal_crowding_ties_are_broken_at_random() {
        // Six identical points: all crowding 0, any three may survive.
        let pool = candidates(&[[1.0, 1.0]; 6]);
        let rng = &mut ChaCha8Rng::seed_from_u64(2);
        let mut seen = [0usize; 6];
        for _ in 0..600 {
            for id in ids(&rank_and_crowding(pool.clone(), &[Minimize, Minimize], 3, rng)) {
                seen[id] += 1;
            }
        }
        assert!(seen.iter().all(|&s| (250..350).contains(&s)), "{seen:?}");
    }

    #[test]
    fn uses_the_directions() {
        let pool = candidates(&[[0.0, 0.0], [1.0, 1.0]]);
        let rng = &mut ChaCha8Rng::seed_from_u64(3);
        assert_eq!(ids(&rank_and_crowding(pool.clone(), &[Minimize, Minimize], 1, rng)), vec![0]);
        assert_eq!(ids(&rank_and_crowding(pool, &[Maximize, Maximize], 1, rng)), vec![1]);
    }
}
