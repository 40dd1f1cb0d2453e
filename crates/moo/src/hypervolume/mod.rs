//! Hypervolume: the measure of the objective-space region a set of points
//! dominates, bounded by a reference point (minimization convention).
//!
//! Exact for any number of objectives: a sweep for 2, a staircase sweep for
//! 3 (Beume et al.'s HV3D idea), and WFG-style exclusive-volume recursion
//! (While, Bradstreet & Barone 2012) for 4 or more, bottoming out in the 3D
//! sweep.

mod sweep2d;
mod sweep3d;
mod wfg;

/// Volume of the union of the boxes `[p, reference]` over `points`, all
/// objectives minimized. Points that do not strictly dominate the reference
/// in every objective add nothing.
///
/// # Panics
/// If a point's length differs from the reference's, or the reference is
/// empty.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    assert!(!reference.is_empty(), "a hypervolume needs at least one objective");
    for (i, point) in points.iter().enumerate() {
        assert_eq!(
            point.len(),
            reference.len(),
            "point {i} has {} objectives, the reference {}",
            point.len(),
            reference.len()
        );
    }
    let inside: Vec<&[f64]> = points
        .iter()
        .map(Vec::as_slice)
        .filter(|p| p.iter().zip(reference).all(|(v, r)| v < r))
        .collect();
    volume(&inside, reference)
}

/// Hypervolume of points that all lie strictly inside the reference box.
fn volume(points: &[&[f64]], reference: &[f64]) -> f64 {
    match reference.len() {
        _ if points.is_empty() => 0.0,
        1 => reference[0] - points.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        2 => sweep2d::volume(points, reference),
        3 => sweep3d::volume(points, reference),
        _ => wfg::volume(points, reference),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Exact volume by counting cells of the grid the coordinates span: a
    /// cell is covered when some point is at or below its lower corner.
    fn grid_volume(points: &[Vec<f64>], reference: &[f64]) -> f64 {
        let d = reference.len();
        let axes: Vec<Vec<f64>> = (0..d)
            .map(|j| {
                let mut axis: Vec<f64> =
                    points.iter().map(|p| p[j]).filter(|&v| v < reference[j]).collect();
                axis.push(reference[j]);
                axis.sort_by(f64::total_cmp);
                axis.dedup();
                axis
            })
            .collect();
        let mut total = 0.0;
        let mut cell = vec![0usize; d];
        'cells: loop {
            let corner: Vec<f64> = (0..d).map(|j| axes[j][cell[j]]).collect();
            if cell.iter().zip(&axes).all(|(&c, axis)| c + 1 < axis.len())
                && points.iter().any(|p| p.iter().zip(&corner).all(|(v, c)| v <= c))
            {
                total += (0..d).map(|j| axes[j][cell[j] + 1] - axes[j][cell[j]]).product::<f64>();
            }
            for j in 0..d {
                cell[j] += 1;
                if cell[j] < axes[j].len() {
                    continue 'cells;
                }
                cell[j] = 0;
            }
            return total;
        }
    }

    fn random_set(rng: &mut ChaCha8Rng, n: usize, d: usize, coarse: bool) -> Vec<Vec<f64>> {
        (0..n)
            .map(|_| {
                (0..d)
                    .map(|_| {
                        if coarse {
                            rng.gen_range(0..4) as f64 * 0.3
                        } else {
                            rng.r#gen::<f64>() * 1.2
                        }
                    })
                    .collect()
            })
            .collect()
    }

    fn check_against_grid(d: usize, max_points: usize, cases: usize) {
        let mut rng = ChaCha8Rng::seed_from_u64(d as u64);
        let reference = vec![1.1; d];
        for case in 0..cases {
            let n = rng.gen_range(0..=max_points);
            // Half the cases on a coarse grid: ties, duplicates, points on the reference.
            let points = random_set(&mut rng, n, d, case % 2 == 0);
            let (fast, exact) =
                (hypervolume(&points, &reference), grid_volume(&points, &reference));
            assert!(
                (fast - exact).abs() <= 1e-12 * exact.max(1.0),
                "d={d} case {case}: {fast} vs {exact} for {points:?}"
            );
        }
    }

    #[test]
    fn two_objectives_match_the_grid() {
        check_against_grid(2, 30, 300);
    }

    #[test]
    fn three_objectives_match_the_grid() {
        check_against_grid(3, 20, 300);
    }

    #[test]
    fn four_objectives_match_the_grid() {
        check_against_grid(4, 12, 200);
    }

    #[test]
    fn five_objectives_match_the_grid() {
        check_against_grid(5, 8, 100);
    }

    #[test]
    fn hand_computed_values() {
        assert_eq!(hypervolume(&[vec![1.0, 2.0], vec![2.0, 1.0]], &[3.0, 3.0]), 3.0);
        assert_eq!(hypervolume(&[vec![0.0, 0.0, 0.0]], &[1.0, 2.0, 3.0]), 6.0);
        assert_eq!(hypervolume(&[vec![2.0], vec![0.5]], &[1.0]), 0.5);
        let cube_corners = vec![
            vec![0.0, 1.0, 1.0, 1.0],
            vec![1.0, 0.0, 1.0, 1.0],
            vec![1.0, 1.0, 0.0, 1.0],
            vec![1.0, 1.0, 1.0, 0.0],
        ];
        // The shared unit cube [1, 2]^4 plus one private unit cube per point.
        assert_eq!(hypervolume(&cube_corners, &[2.0; 4]), 5.0);
    }

    #[test]
    fn points_outside_the_reference_add_nothing() {
        let reference = [1.0, 1.0];
        assert_eq!(hypervolume(&[vec![1.0, 0.0], vec![0.0, 1.5]], &reference), 0.0);
        assert_eq!(hypervolume(&[vec![0.5, 0.5], vec![1.0, 0.0]], &reference), 0.25);
        assert_eq!(hypervolume(&[], &reference), 0.0);
    }
}
