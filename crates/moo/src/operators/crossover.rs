//! Simulated binary crossover (SBX), Deb's bounded form on [0, 1].

use rand::Rng;
use serde::{Deserialize, Serialize};

/// Parents closer than this in a gene are left alone: SBX's spread factor
/// divides by their distance (pymoo's threshold).
const TOO_CLOSE: f64 = 1e-14;

/// SBX: a parent pair is crossed with probability `rate`; then each gene with
/// probability `gene_rate` gets two children spread around the parents with
/// distribution index `eta`, assigned to the two children by a coin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sbx {
    pub rate: f64,
    pub gene_rate: f64,
    pub eta: f64,
}

impl Sbx {
    /// Two children of genomes `a` and `b` (genes in [0, 1]).
    pub fn cross<R: Rng + ?Sized>(&self, a: &[f64], b: &[f64], rng: &mut R) -> [Vec<f64>; 2] {
        let mut children = [a.to_vec(), b.to_vec()];
        if !rng.gen_bool(self.rate) {
            return children;
        }
        for (i, (&x, &y)) in a.iter().zip(b).enumerate() {
            if !rng.gen_bool(self.gene_rate) || (x - y).abs() <= TOO_CLOSE {
                continue;
            }
            let (low, high) = spread(x.min(y), x.max(y), rng.r#gen(), self.eta);
            let (first, second) = if rng.gen_bool(0.5) { (low, high) } else { (high, low) };
            children[0][i] = first;
            children[1][i] = second;
        }
        children
    }
}

/// The lower and upper child of parent genes `y1 < y2` for the uniform draw
/// `u`. Each child's spread factor β follows SBX's polynomial density
/// truncated so the child stays inside [0, 1] (the lower child's truncation
/// from the distance to 0, the upper's from the distance to 1).
pub(crate) fn spread(y1: f64, y2: f64, u: f64, eta: f64) -> (f64, f64) {
    let gap = y2 - y1;
    let power = eta + 1.0;
    // Inverse of the truncated CDF; `beta_max` is the largest spread that
    // stays in bounds, so alpha / 2 is the untruncated CDF there.
    let beta_q = |beta_max: f64| {
        let alpha = 2.0 - beta_max.powf(-power);
        if u <= 1.0 / alpha {
            (u * alpha).powf(1.0 / power)
        } else {
            (1.0 / (2.0 - u * alpha)).powf(1.0 / power)
        }
    };
    let low = 0.5 * ((y1 + y2) - beta_q(1.0 + 2.0 * y1 / gap) * gap);
    let high = 0.5 * ((y1 + y2) + beta_q(1.0 + 2.0 * (1.0 - y2) / gap) * gap);
    (low.clamp(0.0, 1.0), high.clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    const ALWAYS: Sbx = Sbx { rate: 1.0, gene_rate: 1.0, eta: 10.0 };

    /// CDF of SBX's spread factor β, untruncated.
    fn beta_cdf(beta: f64, eta: f64) -> f64 {
        if beta <= 1.0 { 0.5 * beta.powf(eta + 1.0) } else { 1.0 - 0.5 * beta.powf(-(eta + 1.0)) }
    }

    /// Spread factors of the lower child over many crossings of one gene
    /// pair, through the public operator (children sorted to undo the coin).
    fn lower_betas(y1: f64, y2: f64, eta: f64, n: usize) -> Vec<f64> {
        let sbx = Sbx { eta, ..ALWAYS };
        let rng = &mut ChaCha8Rng::seed_from_u64(11);
        (0..n)
            .map(|_| {
                let [a, b] = sbx.cross(&[y1], &[y2], rng);
                ((y1 + y2) - 2.0 * a[0].min(b[0])) / (y2 - y1)
            })
            .collect()
    }

    /// Largest gap between the empirical CDF of `samples` and `cdf`.
    fn ks_distance(mut samples: Vec<f64>, cdf: impl Fn(f64) -> f64) -> f64 {
        samples.sort_by(f64::total_cmp);
        let n = samples.len() as f64;
        samples
            .iter()
            .enumerate()
            .map(|(i, &x)| (cdf(x) - i as f64 / n).abs().max((cdf(x) - (i + 1) as f64 / n).abs()))
            .fold(0.0, f64::max)
    }

    #[test]
    fn spread_factor_follows_the_analytic_distribution() {
        // Near the lower bound, so truncation at β_max = 1 + 2·y1/gap = 2 matters.
        let (y1, y2, eta) = (0.1, 0.3, 2.0);
        let beta_max: f64 = 1.0 + 2.0 * y1 / (y2 - y1);
        let truncated = |b: f64| beta_cdf(b.min(beta_max), eta) / beta_cdf(beta_max, eta);
        let betas = lower_betas(y1, y2, eta, 40_000);
        assert!(betas.iter().all(|&b| b <= beta_max + 1e-9));
        // The 1% critical Kolmogorov–Smirnov distance for 40,000 samples is 0.008.
        let d = ks_distance(betas, truncated);
        assert!(d < 0.008, "KS distance {d}");
    }

    #[test]
    fn mean_spread_far_from_bounds() {
        // E[β] = (η+1)/(2(η+2)) + (η+1)/(2η) when truncation is negligible.
        let eta = 10.0;
        let betas = lower_betas(0.49, 0.51, eta, 100_000);
        let mean = betas.iter().sum::<f64>() / betas.len() as f64;
        let expected = (eta + 1.0) / (2.0 * (eta + 2.0)) + (eta + 1.0) / (2.0 * eta);
        assert!((mean - expected).abs() < 0.002, "mean β {mean}, expected {expected}");
    }

    #[test]
    fn children_stay_in_bounds_and_keep_the_mean() {
        let rng = &mut ChaCha8Rng::seed_from_u64(2);
        for eta in [0.0, 1.0, 15.0] {
            let sbx = Sbx { eta, ..ALWAYS };
            for _ in 0..5_000 {
                let (a, b) = ([rng.r#gen::<f64>(), 0.0, 1.0], [rng.r#gen::<f64>(), 1.0, 1.0]);
                let [c, d] = sbx.cross(&a, &b, rng);
                assert!(c.iter().chain(&d).all(|x| (0.0..=1.0).contains(x)), "{c:?} {d:?}");
                assert_eq!((c[2], d[2]), (1.0, 1.0), "equal genes are left alone");
            }
        }
    }

    #[test]
    fn rates_gate_pairs_and_genes() {
        let rng = &mut ChaCha8Rng::seed_from_u64(4);
        let (a, b) = (vec![0.2; 100], vec![0.8; 100]);
        let never = Sbx { rate: 0.0, ..ALWAYS };
        assert_eq!(never.cross(&a, &b, rng), [a.clone(), b.clone()]);
        let half_genes = Sbx { gene_rate: 0.5, ..ALWAYS };
        let changed: usize = (0..100)
            .map(|_| {
                half_genes.cross(&a, &b, rng)[0].iter().filter(|&&x| x != 0.2 && x != 0.8).count()
            })
            .sum();
        assert!((4_700..5_300).contains(&changed), "{changed} of 10000 genes crossed");
        let half_pairs = Sbx { rate: 0.5, ..ALWAYS };
        let crossed = (0..2_000).filter(|_| half_pairs.cross(&a, &b, rng)[0] != a).count();
        assert!((900..1_100).contains(&crossed), "{crossed} of 2000 pairs crossed");
    }
}
