//! The standard normal upper tail, for the Wilcoxon normal approximation.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// P(Z > z) for Z ~ N(0, 1), to about 1e-12 relative (checked against
/// scipy.special.erfc on [0, 20]).
pub(crate) fn normal_sf(z: f64) -> f64 {
    0.5 * erfc(z * FRAC_1_SQRT_2)
}

/// The complementary error function.
fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 2.5 {
        // erf(x) = 2/√π · e^{−x²} · Σ 2ⁿ x^{2n+1} / (1·3·…·(2n+1)): all terms
        // positive, so no cancellation inside the sum.
        let (mut term, mut sum, mut n) = (x, x, 0.0);
        while term > 1e-17 * sum {
            n += 1.0;
            term *= 2.0 * x * x / (2.0 * n + 1.0);
            sum += term;
        }
        1.0 - 2.0 / PI.sqrt() * (-x * x).exp() * sum
    } else {
        // The continued fraction erfc(x) = e^{−x²}/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + …)))),
        // evaluated from the back; 120 levels converge well for x ≥ 2.5.
        let mut f = x;
        for k in (1..=120).rev() {
            f = x + (k as f64 / 2.0) / f;
        }
        (-x * x).exp() / (PI.sqrt() * f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tail_matches_reference_values() {
        // scipy.stats.norm.sf, scipy 1.17.1.
        let cases = [
            (0.0, 0.5),
            (1.0, 0.15865525393145707),
            (1.96, 0.024997895148220435),
            (-1.5, 0.9331927987311419),
            (3.5, 0.00023262907903552502),
            (6.0, 9.865876450376946e-10),
        ];
        for (z, expected) in cases {
            let got = normal_sf(z);
            assert!(
                (got - expected).abs() <= 1e-12 * expected.max(1e-3),
                "sf({z}) = {got}, expected {expected}"
            );
        }
    }
}
