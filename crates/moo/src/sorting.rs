//! Non-dominated sorting (points into Pareto fronts) and the
//! non-dominated filter.
//!
//! Efficient Non-dominated Sort with binary search (ENS-BS, Zhang et al.
//! 2015) rather than Deb's O(MN²) bookkeeping: after a lexicographic sort a
//! point can only be dominated by earlier points, so each point is placed in
//! the first front none of whose members dominates it, found by binary
//! search because "front k dominates p" holds for exactly the fronts before
//! p's own.

use crate::direction::{Direction, MinRows};

/// Fronts of point indices: front 0 is non-dominated, front k+1 is
/// non-dominated once fronts 0..=k are removed. Indices within a front are
/// ascending; identical points share a front.
///
/// # Panics
/// If `directions` is empty or a point's length differs from it. Objectives
/// must not be NaN.
pub fn non_dominated_sort(points: &[Vec<f64>], directions: &[Direction]) -> Vec<Vec<usize>> {
    fronts_of(&MinRows::new(points, directions))
}

/// Indices (ascending) of the points no other point dominates: the first
/// front alone. Duplicates of a non-dominated point are all kept.
///
/// # Panics
/// If `directions` is empty or a point's length differs from it. Objectives
/// must not be NaN.
pub fn pareto_front(points: &[Vec<f64>], directions: &[Direction]) -> Vec<usize> {
    let rows = MinRows::new(points, directions);
    let mut front = Front::default();
    // A dominated point's dominators also dominate everything it dominates,
    // so checking against the non-dominated points found so far is enough.
    for p in rows.lexicographic_order() {
        if !front.dominates(rows.row(p)) {
            front.push(p, rows.row(p));
        }
    }
    front.into_indices()
}

fn fronts_of(rows: &MinRows) -> Vec<Vec<usize>> {
    let mut fronts: Vec<Front> = Vec::new();
    for p in rows.lexicographic_order() {
        let point = rows.row(p);
        let rank = fronts.partition_point(|front| front.dominates(point));
        if rank == fronts.len() {
            fronts.push(Front::default());
        }
        fronts[rank].push(p, point);
    }
    fronts.into_iter().map(Front::into_indices).collect()
}

/// A front under construction, its members' rows copied side by side so the
/// dominance scans (the whole cost of the sort) read memory in order.
#[derive(Default)]
struct Front {
    members: Vec<usize>,
    rows: Vec<f64>,
}

impl Front {
    fn push(&mut self, index: usize, row: &[f64]) {
        self.members.push(index);
        self.rows.extend_from_slice(row);
    }

    /// Whether a member dominates `point`, which comes after every member in
    /// lexicographic order. So each member is already no worse in the first
    /// objective and dominates unless it is worse in a later one or equal.
    /// Newest members first: they are the lexicographically closest, hence
    /// the likeliest dominators.
    fn dominates(&self, point: &[f64]) -> bool {
        self.rows
            .rchunks_exact(point.len())
            .any(|q| q[1..].iter().zip(&point[1..]).all(|(a, b)| a <= b) && q != point)
    }

    fn into_indices(self) -> Vec<usize> {
        let mut members = self.members;
        members.sort_unstable();
        members
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::direction::dominates;
    use Direction::{Maximize, Minimize};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Ranks by peeling: each round, the points no remaining point dominates
    /// get the next rank.
    fn brute_force_ranks(points: &[Vec<f64>], directions: &[Direction]) -> Vec<usize> {
        let n = points.len();
        let mut ranks: Vec<Option<usize>> = vec![None; n];
        let mut rank = 0;
        while ranks.iter().any(Option::is_none) {
            let remaining = |j: usize| ranks[j].is_none();
            let current: Vec<usize> = (0..n)
                .filter(|&i| {
                    remaining(i)
                        && !(0..n)
                            .any(|j| remaining(j) && dominates(&points[j], &points[i], directions))
                })
                .collect();
            for i in current {
                ranks[i] = Some(rank);
            }
            rank += 1;
        }
        ranks.into_iter().map(Option::unwrap).collect()
    }

    fn ranks_of(fronts: &[Vec<usize>], n: usize) -> Vec<usize> {
        let mut ranks = vec![usize::MAX; n];
        for (rank, front) in fronts.iter().enumerate() {
            for &i in front {
                ranks[i] = rank;
            }
        }
        ranks
    }

    #[test]
    fn hand_made_two_objective_set() {
        let points = vec![
            vec![1.0, 4.0],
            vec![2.0, 2.0],
            vec![4.0, 1.0],
            vec![3.0, 3.0],
            vec![4.0, 4.0],
            vec![2.0, 5.0],
        ];
        let fronts = non_dominated_sort(&points, &[Minimize, Minimize]);
        assert_eq!(fronts, vec![vec![0, 1, 2], vec![3, 5], vec![4]]);
    }

    #[test]
    fn ties_and_duplicates_share_a_front() {
        // (1,2) twice, and (1,3) which is dominated only through the tie in x.
        let points = vec![vec![1.0, 2.0], vec![1.0, 3.0], vec![1.0, 2.0], vec![0.5, 3.0]];
        let fronts = non_dominated_sort(&points, &[Minimize, Minimize]);
        assert_eq!(fronts, vec![vec![0, 2, 3], vec![1]]);
    }

    #[test]
    fn one_objective_orders_by_value_with_ties_together() {
        let points = vec![vec![3.0], vec![1.0], vec![2.0], vec![1.0]];
        assert_eq!(non_dominated_sort(&points, &[Minimize]), vec![vec![1, 3], vec![2], vec![0]]);
        assert_eq!(non_dominated_sort(&points, &[Maximize]), vec![vec![0], vec![2], vec![1, 3]]);
    }

    #[test]
    fn identical_points_form_a_single_front() {
        let points = vec![vec![0.5, 0.5, 0.5]; 5];
        assert_eq!(non_dominated_sort(&points, &[Minimize; 3]), vec![vec![0, 1, 2, 3, 4]]);
    }

    #[test]
    fn mixed_directions() {
        // Maximize the first objective, minimize the second.
        let points = vec![vec![1.0, 1.0], vec![2.0, 2.0], vec![2.0, 1.0], vec![0.0, 0.0]];
        let fronts = non_dominated_sort(&points, &[Maximize, Minimize]);
        assert_eq!(fronts, vec![vec![2, 3], vec![0, 1]]);
    }

    #[test]
    fn empty_input_has_no_fronts() {
        assert!(non_dominated_sort(&[], &[Minimize]).is_empty());
    }

    #[test]
    fn matches_the_definition_on_random_sets() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for case in 0..200 {
            let m = 1 + case % 4;
            let n = rng.gen_range(1..60);
            let directions: Vec<Direction> =
                (0..m).map(|_| if rng.gen_bool(0.5) { Maximize } else { Minimize }).collect();
            // A coarse grid of values makes ties and duplicates common.
            let points: Vec<Vec<f64>> =
                (0..n).map(|_| (0..m).map(|_| rng.gen_range(0..5) as f64).collect()).collect();
            let fronts = non_dominated_sort(&points, &directions);
            assert_eq!(
                ranks_of(&fronts, n),
                brute_force_ranks(&points, &directions),
                "case {case}: {points:?}"
            );
        }
    }

    #[test]
    fn keeps_non_dominated_points_and_duplicates() {
        let points =
            vec![vec![1.0, 3.0], vec![2.0, 2.0], vec![2.0, 2.0], vec![3.0, 3.0], vec![3.0, 1.0]];
        assert_eq!(pareto_front(&points, &[Minimize, Minimize]), vec![0, 1, 2, 4]);
        assert_eq!(pareto_front(&points, &[Maximize, Maximize]), vec![3]);
        assert_eq!(pareto_front(&points, &[Maximize, Minimize]), vec![4]);
    }

    #[test]
    fn equals_the_first_front_of_the_sort() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..100 {
            let points: Vec<Vec<f64>> =
                (0..40).map(|_| (0..3).map(|_| rng.gen_range(0..6) as f64).collect()).collect();
            let directions = [Minimize, Maximize, Minimize];
            assert_eq!(
                pareto_front(&points, &directions),
                non_dominated_sort(&points, &directions)[0]
            );
        }
    }
}
