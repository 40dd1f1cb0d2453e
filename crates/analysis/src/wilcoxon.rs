//! The Wilcoxon signed-rank test on paired samples, agreeing with
//! `scipy.stats.wilcoxon` at its defaults (zero_method="wilcox",
//! correction=False, alternative="two-sided", method="auto").
//!
//! Written here rather than taken from a crate: statrs has no signed-rank
//! test, r2rs-nmath ports R's distribution only (GPL, without scipy's
//! choice of method), and stats-claw is a single new release; this crate
//! also keeps its dependencies to the workspace's few.
//!
//! scipy's `method="auto"`, reproduced exactly:
//! - more than 50 pairs (zeros included): normal approximation;
//! - otherwise, no ties and no zero differences: the exact null
//!   distribution of W+;
//! - otherwise, at most 13 pairs: scipy runs a permutation test that
//!   enumerates all 2ⁿ sign flips, i.e. the exact conditional distribution
//!   of W+ given the (mid-)ranks; computed here by convolution;
//! - otherwise: normal approximation with the tie correction, no continuity
//!   correction.
//!
//! Where scipy returns NaN or a degenerate value, this returns an error:
//! no pairs (scipy: NaN), a non-finite difference (scipy: NaN), and all
//! differences zero (scipy: p = 1 for n ≤ 13, NaN above — there is no
//! evidence either way, so neither is reported).

use serde::Serialize;
use thiserror::Error;

use crate::normal::normal_sf;

/// How the p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WilcoxonMethod {
    /// Exact null distribution of W+ (no ties, no zeros, n ≤ 50).
    Exact,
    /// Exact distribution of W+ over all sign flips of the mid-ranks
    /// (ties or zeros, n ≤ 13): scipy's permutation test.
    Permutation,
    /// Normal approximation with tie correction.
    Normal,
}

/// The outcome of a two-sided Wilcoxon signed-rank test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WilcoxonResult {
    /// Number of pairs, zero differences included.
    pub n: usize,
    /// Zero differences, dropped before ranking (zero_method="wilcox").
    pub zeros: usize,
    /// Sum of the ranks of the positive differences x − y.
    pub w_plus: f64,
    /// Sum of the ranks of the negative differences.
    pub w_minus: f64,
    /// min(W+, W−): the statistic scipy reports for a two-sided test.
    pub statistic: f64,
    pub p_value: f64,
    /// The standardized W+ of the normal approximation.
    pub z: Option<f64>,
    pub method: WilcoxonMethod,
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum WilcoxonError {
    #[error("Wilcoxon test needs paired samples of equal length, got {x} and {y} values")]
    LengthMismatch { x: usize, y: usize },
    #[error("Wilcoxon test needs at least one pair, got none")]
    Empty,
    #[error("difference {index} is {value}; Wilcoxon test needs finite values")]
    NonFinite { index: usize, value: f64 },
    #[error("all {n} differences are zero; the Wilcoxon test has nothing to rank")]
    AllZero { n: usize },
}

/// The largest sample for the exact and permutation methods (scipy's).
const EXACT_MAX: usize = 50;
const PERMUTATION_MAX: usize = 13;

/// Two-sided Wilcoxon signed-rank test of the pairs `(x[i], y[i])`.
pub fn wilcoxon(x: &[f64], y: &[f64]) -> Result<WilcoxonResult, WilcoxonError> {
    if x.len() != y.len() {
        return Err(WilcoxonError::LengthMismatch { x: x.len(), y: y.len() });
    }
    let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    wilcoxon_differences(&d)
}

/// Two-sided Wilcoxon signed-rank test of the differences `d` against 0.
pub fn wilcoxon_differences(d: &[f64]) -> Result<WilcoxonResult, WilcoxonError> {
    if d.is_empty() {
        return Err(WilcoxonError::Empty);
    }
    if let Some((index, &value)) = d.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(WilcoxonError::NonFinite { index, value });
    }
    let nonzero: Vec<f64> = d.iter().copied().filter(|&v| v != 0.0).collect();
    if nonzero.is_empty() {
        return Err(WilcoxonError::AllZero { n: d.len() });
    }
    let ranks = SignedRanks::of(&nonzero);
    let w_plus = ranks.w_plus_doubled as f64 / 2.0;
    let w_minus = ranks.total_doubled() as f64 / 2.0 - w_plus;
    let zeros = d.len() - nonzero.len();

    let method = if d.len() > EXACT_MAX {
        WilcoxonMethod::Normal
    } else if ranks.tie_sum == 0.0 && zeros == 0 {
        WilcoxonMethod::Exact
    } else if d.len() <= PERMUTATION_MAX {
        WilcoxonMethod::Permutation
    } else {
        WilcoxonMethod::Normal
    };
    let (p_value, z) = match method {
        WilcoxonMethod::Exact | WilcoxonMethod::Permutation => (ranks.exact_p(), None),
        WilcoxonMethod::Normal => {
            let z = ranks.z(w_plus);
            (2.0 * normal_sf(z.abs()), Some(z))
        }
    };
    Ok(WilcoxonResult {
        n: d.len(),
        zeros,
        w_plus,
        w_minus,
        statistic: w_plus.min(w_minus),
        p_value,
        z,
        method,
    })
}

/// Mid-ranks of |d| over nonzero differences, kept doubled so that they are
/// integers (a mid-rank is a whole or half number).
struct SignedRanks {
    doubled: Vec<u64>,
    w_plus_doubled: u64,
    /// Σ (t³ − t) over groups of t tied |d|.
    tie_sum: f64,
}

impl SignedRanks {
    fn of(nonzero: &[f64]) -> Self {
        let mut order: Vec<usize> = (0..nonzero.len()).collect();
        order.sort_by(|&a, &b| nonzero[a].abs().total_cmp(&nonzero[b].abs()));
        let mut doubled = vec![0; nonzero.len()];
        let (mut w_plus_doubled, mut tie_sum) = (0, 0.0);
        let mut start = 0;
        while start < order.len() {
            // Exactly equal magnitudes are ties, as in scipy's rankdata.
            let magnitude = nonzero[order[start]].abs();
            let end = start
                + order[start..].iter().take_while(|&&i| nonzero[i].abs() == magnitude).count();
            // Positions start..end hold ranks start+1..=end; doubled mean = start+1+end.
            let rank = (start + 1 + end) as u64;
            for &i in &order[start..end] {
                doubled[i] = rank;
                if nonzero[i] > 0.0 {
                    w_plus_doubled += rank;
                }
            }
            let t = (end - start) as f64;
            tie_sum += t * t * t - t;
            start = end;
        }
        SignedRanks { doubled, w_plus_doubled, tie_sum }
    }

    fn total_doubled(&self) -> u64 {
        self.doubled.iter().sum()
    }

    /// Two-sided p from the distribution of W+ over all 2^m sign patterns:
    /// 2·min(P(W+ ≤ w), P(W+ ≥ w)), capped at 1. Counts stay below 2^50,
    /// so u64 holds them exactly.
    fn exact_p(&self) -> f64 {
        let total = self.total_doubled() as usize;
        let mut counts = vec![0u64; total + 1];
        counts[0] = 1;
        let mut reach = 0;
        for &r in &self.doubled {
            let r = r as usize;
            // Descending, so each rank joins a pattern at most once.
            for s in (0..=reach).rev() {
                counts[s + r] += counts[s];
            }
            reach += r;
        }
        let w = self.w_plus_doubled as usize;
        let below: u64 = counts[..=w].iter().sum();
        let above: u64 = counts[w..].iter().sum();
        let patterns = 2f64.powi(self.doubled.len() as i32);
        (2.0 * below.min(above) as f64 / patterns).min(1.0)
    }

    /// (W+ − m(m+1)/4) / σ with the tie-corrected σ.
    fn z(&self, w_plus: f64) -> f64 {
        let m = self.doubled.len() as f64;
        let mean = m * (m + 1.0) / 4.0;
        let sd = ((m * (m + 1.0) * (2.0 * m + 1.0) - self.tie_sum / 2.0) / 24.0).sqrt();
        (w_plus - mean) / sd
    }
}
