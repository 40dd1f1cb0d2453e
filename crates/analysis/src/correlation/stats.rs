//! The statistics of the correlation analysis, over plain slices (means: [`crate::mean`]).

use crate::mean;

/// The population standard deviation σ (divided by n, as the thesis's
/// σ of the explored values); `None` for no values.
pub fn std_dev(values: &[f64]) -> Option<f64> {
    let mu = mean(values.iter().copied())?;
    Some((values.iter().map(|v| (v - mu) * (v - mu)).sum::<f64>() / values.len() as f64).sqrt())
}

/// The coefficient of variation cv = σ/|μ|·100 % (thesis eq. 4.9).
///
/// cv compares a spread with a magnitude, which means something only when
/// the values keep one sign. Negative values (e.g. o_hip_pitch in
/// [−40°, −20°]) use |μ|, so cv is their spread relative to their size.
/// Values of both signs (a range across 0, whose μ may be near 0 and cv
/// arbitrarily large) have no cv: `None` (undefined), as have all-zero
/// values and fewer than two values.
pub fn cv(values: &[f64]) -> Option<f64> {
    if values.len() < 2 {
        return None;
    }
    let (low, high) =
        values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
    let mu = mean(values.iter().copied())?;
    if (low < 0.0 && high > 0.0) || mu == 0.0 {
        return None;
    }
    Some(std_dev(values)? / mu.abs() * 100.0)
}

/// Pearson's correlation coefficient r of the pairs; `None` for fewer than
/// two pairs or when either side is constant (r is undefined).
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    assert_eq!(x.len(), y.len(), "pearson needs paired samples");
    if x.len() < 2 {
        return None;
    }
    let (mx, my) = (mean(x.iter().copied())?, mean(y.iter().copied())?);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx <= 0.0 || syy <= 0.0 {
        return None;
    }
    // Rounding can push |r| a hair above 1 for exact copies.
    Some((sxy / (sxx.sqrt() * syy.sqrt())).clamp(-1.0, 1.0))
}

/// Pearson's r over the pairs where `y` is defined.
pub fn pearson_defined(x: &[f64], y: &[Option<f64>]) -> Option<f64> {
    let (xs, ys): (Vec<f64>, Vec<f64>) =
        x.iter().zip(y).filter_map(|(a, b)| b.map(|b| (*a, b))).unzip();
    pearson(&xs, &ys)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Option<f64>, b: f64) {
        let a = a.expect("defined");
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }

    #[test]
    fn hand_computed_values() {
        // x = 1..5, y = 2, 4, 5, 4, 5: x̄ = 3, ȳ = 4, Sxy = 6, Sxx = 10, Syy = 6.
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [2.0, 4.0, 5.0, 4.0, 5.0];
        close(pearson(&x, &y), 6.0 / (10.0f64 * 6.0).sqrt());
        close(pearson(&x, &x.map(|v| -3.0 * v + 1.0)), -1.0);
        assert_eq!(pearson(&x, &[1.0; 5]), None);
        assert_eq!(pearson(&[1.0], &[2.0]), None);
        // σ of 2, 4, 4, 4, 5, 5, 7, 9 is 2 (population), μ = 5: cv = 40 %.
        let v = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        close(std_dev(&v), 2.0);
        close(cv(&v), 40.0);
        // Negative values: |μ|.
        close(cv(&v.map(|x| -x)), 40.0);
        // Both signs: undefined, not a huge number (μ = 0.025 here).
        assert_eq!(cv(&[-1.0, 1.0, -2.0, 2.1]), None);
        assert_eq!(cv(&[0.0, 0.0]), None);
        close(cv(&[0.0, 2.0]), 100.0);
        assert_eq!(cv(&[3.0]), None);
        close(
            pearson_defined(&x, &[Some(2.0), None, Some(5.0), Some(4.0), Some(5.0)]),
            pearson(&[1.0, 3.0, 4.0, 5.0], &[2.0, 5.0, 4.0, 5.0]).unwrap(),
        );
    }
}
