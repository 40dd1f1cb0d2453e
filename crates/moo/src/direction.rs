//! Objective directions and Pareto dominance.
//!
//! Internally every algorithm works in minimization form (maximized values
//! negated), so the direction is applied once, at the boundary.

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};

/// Whether an objective is to be made small or large.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    Minimize,
    Maximize,
}

impl Direction {
    /// `value` in minimization form: smaller is better whatever the direction.
    pub fn minimized(self, value: f64) -> f64 {
        // `+ 0.0` turns -0.0 into 0.0, so total (bitwise) orderings agree
        // with numeric ones in the sorts built on top of this.
        match self {
            Direction::Minimize => value + 0.0,
            Direction::Maximize => -value + 0.0,
        }
    }
}

/// Whether objective vector `a` Pareto-dominates `b`: no worse in every
/// objective and strictly better in at least one.
///
/// # Panics
/// If the vectors and `directions` differ in length.
pub fn dominates(a: &[f64], b: &[f64], directions: &[Direction]) -> bool {
    assert!(
        a.len() == directions.len() && b.len() == directions.len(),
        "objective vectors of length {} and {} for {} directions",
        a.len(),
        b.len(),
        directions.len()
    );
    let mut better = false;
    for ((&x, &y), &direction) in a.iter().zip(b).zip(directions) {
        let (x, y) = (direction.minimized(x), direction.minimized(y));
        if x > y {
            return false;
        }
        better |= x < y;
    }
    better
}

/// Lexicographic order of two equally long vectors (total order on floats).
pub(crate) fn lexicographic(a: &[f64], b: &[f64]) -> Ordering {
    a.iter().zip(b).map(|(x, y)| x.total_cmp(y)).find(|o| o.is_ne()).unwrap_or(Ordering::Equal)
}

/// Points in minimization form, stored flat (one row per point) so sorting
/// thousands of points stays cache-friendly.
pub(crate) struct MinRows {
    data: Vec<f64>,
    width: usize,
}

impl MinRows {
    /// # Panics
    /// If there are no directions or a point's length differs from them.
    pub(crate) fn new(points: &[Vec<f64>], directions: &[Direction]) -> MinRows {
        assert!(!directions.is_empty(), "points need at least one objective");
        let width = directions.len();
        let mut data = Vec::with_capacity(points.len() * width);
        for (i, point) in points.iter().enumerate() {
            assert_eq!(
                point.len(),
                width,
                "point {i} has {} objectives, expected {width}",
                point.len()
            );
            data.extend(point.iter().zip(directions).map(|(&v, d)| d.minimized(v)));
        }
        MinRows { data, width }
    }

    pub(crate) fn len(&self) -> usize {
        self.data.len() / self.width
    }

    pub(crate) fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.width..(i + 1) * self.width]
    }

    /// Indices in lexicographic order of their rows. A point can only be
    /// dominated by points before it in this order, which is what the
    /// sorting algorithms rely on.
    pub(crate) fn lexicographic_order(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.len()).collect();
        order.sort_by(|&a, &b| lexicographic(self.row(a), self.row(b)));
        order
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Direction::{Maximize, Minimize};

    #[test]
    fn dominance_respects_directions() {
        assert!(dominates(&[1.0, 5.0], &[2.0, 5.0], &[Minimize, Minimize]));
        assert!(!dominates(&[1.0, 5.0], &[2.0, 5.0], &[Maximize, Minimize]));
        assert!(dominates(&[2.0, 5.0], &[1.0, 5.0], &[Maximize, Maximize]));
        assert!(dominates(&[1.0, 6.0], &[2.0, 5.0], &[Minimize, Maximize]));
    }

    #[test]
    fn equal_and_incomparable_vectors_do_not_dominate() {
        let both = [Minimize, Minimize];
        assert!(!dominates(&[1.0, 1.0], &[1.0, 1.0], &both));
        assert!(!dominates(&[1.0, 2.0], &[2.0, 1.0], &both));
        assert!(!dominates(&[2.0, 1.0], &[1.0, 2.0], &both));
        assert!(!dominates(&[0.0], &[-0.0], &[Minimize]));
    }

    #[test]
    #[should_panic(expected = "for 2 directions")]
    fn length_mismatch_panics() {
        dominates(&[1.0], &[1.0], &[Minimize, Minimize]);
    }

    #[test]
    fn negative_zero_sorts_with_zero() {
        let rows = MinRows::new(&[vec![0.0, 1.0], vec![-0.0, 0.0]], &[Minimize, Minimize]);
        assert_eq!(rows.lexicographic_order(), vec![1, 0]);
        assert_eq!(rows.row(0), &[0.0, 1.0]);
        let maximized = MinRows::new(&[vec![3.0]], &[Maximize]);
        assert_eq!(maximized.row(0), &[-3.0]);
    }
}
