//! Crowding distance (Deb et al. 2002): how isolated each member of a front
//! is, as the sum over objectives of the normalized gap between its
//! neighbours.

/// Crowding distance of each member of `front` (indices into `points`),
/// in `front`'s order. Direction does not matter: only gaps are measured.
///
/// Conventions, as in pymoo: a front of one or two points is all infinite;
/// otherwise the two extremes of each objective get infinity, except that an
/// objective on which the whole front is equal contributes nothing (it says
/// nothing about spread), so a front of identical points is all zero.
///
/// # Panics
/// If an index is out of range or the points differ in length.
pub fn crowding_distance(points: &[Vec<f64>], front: &[usize]) -> Vec<f64> {
    let n = front.len();
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let m = points[front[0]].len();
    assert!(
        front.iter().all(|&i| points[i].len() == m),
        "points of different lengths in one front"
    );
    let mut distance = vec![0.0; n];
    let columns =
        (0..m).map(|objective| front.iter().map(|&i| points[i][objective]).collect::<Vec<f64>>());
    for values in columns {
        add_gaps(&values, &mut distance);
    }
    distance
}

/// Adds one objective's normalized gaps between neighbours to `distance`
/// (both indexed by front position), making its two extremes infinite.
fn add_gaps(values: &[f64], distance: &mut [f64]) {
    let n = values.len();
    // Stable, so ties stay in front order.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let range = values[order[n - 1]] - values[order[0]];
    if range <= 0.0 {
        return;
    }
    distance[order[0]] = f64::INFINITY;
    distance[order[n - 1]] = f64::INFINITY;
    for w in order.windows(3) {
        distance[w[1]] += (values[w[2]] - values[w[0]]) / range;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    #[test]
    fn evenly_spread_front() {
        let points =
            vec![vec![0.0, 4.0], vec![1.0, 3.0], vec![2.0, 2.0], vec![3.0, 1.0], vec![4.0, 0.0]];
        // Interior gaps are 2/4 in each of the two objectives.
        assert_eq!(crowding_distance(&points, &[0, 1, 2, 3, 4]), vec![INF, 1.0, 1.0, 1.0, INF]);
    }

    #[test]
    fn follows_the_order_of_front_and_ignores_other_points() {
        let points =
            vec![vec![9.0, 9.0], vec![0.0, 10.0], vec![1.0, 6.0], vec![10.0, 0.0], vec![4.0, 5.0]];
        let d = crowding_distance(&points, &[3, 2, 4, 1]);
        // Point 2 sits between x = 0 and 4 and between y = 5 and 10.
        assert_eq!(d[0], INF);
        assert_eq!(d[3], INF);
        assert!((d[1] - (4.0 / 10.0 + 5.0 / 10.0)).abs() < 1e-12);
        assert!((d[2] - (9.0 / 10.0 + 6.0 / 10.0)).abs() < 1e-12);
    }

    #[test]
    fn small_fronts_are_infinitely_isolated() {
        let points = vec![vec![1.0, 2.0], vec![1.0, 2.0]];
        assert_eq!(crowding_distance(&points, &[0, 1]), vec![INF, INF]);
        assert_eq!(crowding_distance(&points, &[1]), vec![INF]);
        assert!(crowding_distance(&points, &[]).is_empty());
    }

    #[test]
    fn identical_points_have_zero_distance() {
        let points = vec![vec![0.5, 0.5]; 4];
        assert_eq!(crowding_distance(&points, &[0, 1, 2, 3]), vec![0.0; 4]);
    }

    #[test]
    fn a_flat_objective_adds_nothing() {
        let points = vec![vec![0.0, 7.0], vec![1.0, 7.0], vec![3.0, 7.0]];
        assert_eq!(crowding_distance(&points, &[0, 1, 2]), vec![INF, 1.0, INF]);
    }

    #[test]
    fn duplicates_split_the_gap() {
        // The two copies of (1, 1) are neighbours: one sees a zero gap on the
        // left, the other on the right, and each gets one gap per objective.
        let points = vec![vec![0.0, 2.0], vec![1.0, 1.0], vec![1.0, 1.0], vec![2.0, 0.0]];
        let d = crowding_distance(&points, &[0, 1, 2, 3]);
        assert_eq!(d[0], INF);
        assert_eq!(d[3], INF);
        assert_eq!(d[1] + d[2], 2.0);
        assert!(d[1] > 0.0 && d[2] > 0.0);
    }

    #[test]
    fn one_objective() {
        let points = vec![vec![3.0], vec![0.0], vec![1.0], vec![4.0]];
        assert_eq!(crowding_distance(&points, &[0, 1, 2, 3]), vec![0.75, INF, 0.75, INF]);
    }
}
