//! Hypervolume in four or more objectives by exclusive volumes (WFG).
//!
//! With the points sorted by the last objective, worst first, the volume is
//! the sum of each point's exclusive contribution against the points after
//! it. Those later points are no worse in the last objective, so once
//! "limited" to the current point (componentwise max) they all share its
//! last coordinate: the contribution is a slab height times a hypervolume in
//! one dimension fewer, which recurses down to the 3D sweep.

use super::volume as hypervolume;
use crate::direction::lexicographic;

pub(super) fn volume(points: &[&[f64]], reference: &[f64]) -> f64 {
    let d = reference.len();
    let mut sorted = non_dominated(points);
    sorted.sort_by(|a, b| b[d - 1].total_cmp(&a[d - 1]));
    let (head_reference, last) = (&reference[..d - 1], reference[d - 1]);
    let mut total = 0.0;
    for (i, p) in sorted.iter().enumerate() {
        let head = &p[..d - 1];
        let own: f64 = head.iter().zip(head_reference).map(|(v, r)| r - v).product();
        let limited: Vec<Vec<f64>> = sorted[i + 1..]
            .iter()
            .map(|q| q[..d - 1].iter().zip(head).map(|(a, b)| a.max(*b)).collect())
            .collect();
        let limited: Vec<&[f64]> = limited.iter().map(Vec::as_slice).collect();
        total += (last - p[d - 1]) * (own - hypervolume(&limited, head_reference));
    }
    total
}

/// The points no other point weakly dominates, one copy of each: limited
/// sets are full of dominated points and repeats, and dropping them is what
/// keeps the recursion small.
fn non_dominated<'a>(points: &[&'a [f64]]) -> Vec<&'a [f64]> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| lexicographic(a, b));
    let mut kept: Vec<&[f64]> = Vec::with_capacity(sorted.len());
    // In lexicographic order only earlier points can weakly dominate later ones.
    for p in sorted {
        if !kept.iter().any(|q| q.iter().zip(p).all(|(a, b)| a <= b)) {
            kept.push(p);
        }
    }
    kept
}
