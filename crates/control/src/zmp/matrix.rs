//! Tiny fixed-size matrix helpers for the preview controller's Riccati
//! equation (3×3 and 4×4 systems with one input): row-major arrays, no
//! linear-algebra crate. Vectors are plain arrays and, where a product needs
//! them as matrices, single columns (`[[f64; 1]; N]`).

/// An R×C matrix, row-major.
pub(crate) type Mat<const R: usize, const C: usize> = [[f64; C]; R];

pub(crate) fn mul<const R: usize, const K: usize, const C: usize>(
    a: &Mat<R, K>,
    b: &Mat<K, C>,
) -> Mat<R, C> {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..K).map(|k| a[i][k] * b[k][j]).sum()))
}

pub(crate) fn transpose<const R: usize, const C: usize>(a: &Mat<R, C>) -> Mat<C, R> {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

pub(crate) fn add<const R: usize, const C: usize>(a: &Mat<R, C>, b: &Mat<R, C>) -> Mat<R, C> {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + b[i][j]))
}

pub(crate) fn sub<const R: usize, const C: usize>(a: &Mat<R, C>, b: &Mat<R, C>) -> Mat<R, C> {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] - b[i][j]))
}

pub(crate) fn scale<const R: usize, const C: usize>(a: &Mat<R, C>, factor: f64) -> Mat<R, C> {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] * factor))
}

/// A vector as a one-column matrix.
pub(crate) fn column<const N: usize>(v: [f64; N]) -> Mat<N, 1> {
    v.map(|x| [x])
}

/// A one-column matrix as a vector.
pub(crate) fn flatten<const N: usize>(m: &Mat<N, 1>) -> [f64; N] {
    m.map(|[x]| x)
}

/// Largest absolute entry (the norm used for convergence tests).
pub(crate) fn max_abs<const R: usize, const C: usize>(a: &Mat<R, C>) -> f64 {
    a.iter().flatten().fold(0.0, |m, x| m.max(x.abs()))
}

pub(crate) fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_and_transposes_follow_the_definitions() {
        let a: Mat<2, 3> = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let b: Mat<3, 2> = [[7.0, 8.0], [9.0, 10.0], [11.0, 12.0]];
        assert_eq!(mul(&a, &b), [[58.0, 64.0], [139.0, 154.0]]);
        assert_eq!(transpose(&a), [[1.0, 4.0], [2.0, 5.0], [3.0, 6.0]]);
        assert_eq!(sub(&add(&a, &a), &a), a);
        assert_eq!(scale(&a, 2.0)[1][2], 12.0);
        assert_eq!(flatten(&column([1.0, 2.0])), [1.0, 2.0]);
        assert_eq!(max_abs(&[[1.0, -7.0]]), 7.0);
        assert_eq!(dot(&[1.0, 2.0], &[3.0, 4.0]), 11.0);
    }
}
