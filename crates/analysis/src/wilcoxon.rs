//! The Wilcoxon signed-rank test on paired samples, agreeing with
//! `scipy.stats.wilcoxon` (correction=False, alternative="two-sided",
//! method="auto") for each of scipy's three ways of treating zero
//! differences ([`ZeroMethod`]); Pratt's, the thesis's, is the default.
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
//!   correction (for Pratt's method with Cureton's adjustment of the mean
//!   and variance for the zeros' ranks, as scipy does).
//!
//! Where scipy returns NaN or a degenerate value, this returns an error:
//! no pairs (scipy: NaN), a non-finite difference (scipy: NaN), and all
//! differences zero (scipy: p = 1 for n ≤ 13, NaN above — there is no
//! evidence either way, so neither is reported).

use std::fmt;
use std::str::FromStr;

use serde::Serialize;
use thiserror::Error;

use crate::normal::normal_sf;

/// How zero differences are treated (scipy's `zero_method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ZeroMethod {
    /// Rank the zeros with the other differences, then drop their ranks
    /// (Pratt 1959): the thesis's treatment. With 25 pairs and two zeros,
    /// W+ + W− = 325 − 3.
    #[default]
    Pratt,
    /// Drop the zeros before ranking (Wilcoxon 1945): W+ + W− = m(m+1)/2
    /// over the m nonzero differences.
    Wilcox,
    /// Rank the zeros and split their ranks evenly between W+ and W−.
    Zsplit,
}

impl ZeroMethod {
    /// Every method, in the order help texts list them.
    pub const ALL: [ZeroMethod; 3] = [ZeroMethod::Pratt, ZeroMethod::Wilcox, ZeroMethod::Zsplit];

    /// scipy's name for it: `pratt`, `wilcox`, `zsplit`.
    pub fn as_str(self) -> &'static str {
        match self {
            ZeroMethod::Pratt => "pratt",
            ZeroMethod::Wilcox => "wilcox",
            ZeroMethod::Zsplit => "zsplit",
        }
    }
}

impl fmt::Display for ZeroMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for ZeroMethod {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        ZeroMethod::ALL.into_iter().find(|method| method.as_str() == text).ok_or_else(|| {
            let allowed: Vec<&str> = ZeroMethod::ALL.iter().map(|m| m.as_str()).collect();
            format!("unknown zero method {text:?}; allowed: {}", allowed.join(", "))
        })
    }
}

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
    /// Zero differences (treated as `zero_method` says).
    pub zeros: usize,
    pub zero_method: ZeroMethod,
    /// Sum of the ranks of the positive differences x − y (with half the
    /// zeros' ranks under [`ZeroMethod::Zsplit`]).
    pub w_plus: f64,
    /// Sum of the ranks of the negative differences (idem).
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
pub fn wilcoxon(
    x: &[f64],
    y: &[f64],
    zero_method: ZeroMethod,
) -> Result<WilcoxonResult, WilcoxonError> {
    if x.len() != y.len() {
        return Err(WilcoxonError::LengthMismatch { x: x.len(), y: y.len() });
    }
    let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    wilcoxon_differences(&d, zero_method)
}

/// Two-sided Wilcoxon signed-rank test of the differences `d` against 0.
pub fn wilcoxon_differences(
    d: &[f64],
    zero_method: ZeroMethod,
) -> Result<WilcoxonResult, WilcoxonError> {
    if d.is_empty() {
        return Err(WilcoxonError::Empty);
    }
    if let Some((index, &value)) = d.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(WilcoxonError::NonFinite { index, value });
    }
    let zeros = d.iter().filter(|&&v| v == 0.0).count();
    if zeros == d.len() {
        return Err(WilcoxonError::AllZero { n: d.len() });
    }
    let ranks = SignedRanks::of(d, zero_method);
    // Zsplit adds half the zeros' ranks to each side; it shifts W+ by the
    // same amount under every sign flip, so the flips' distribution (over
    // the nonzero ranks) is unchanged.
    let split =
        if zero_method == ZeroMethod::Zsplit { ranks.zero_doubled as f64 / 4.0 } else { 0.0 };
    let w_plus = ranks.w_plus_doubled as f64 / 2.0 + split;
    let w_minus = (ranks.flips_doubled() - ranks.w_plus_doubled) as f64 / 2.0 + split;

    let method = if d.len() > EXACT_MAX {
        WilcoxonMethod::Normal
    } else if !ranks.ties && zeros == 0 {
        WilcoxonMethod::Exact
    } else if d.len() <= PERMUTATION_MAX {
        WilcoxonMethod::Permutation
    } else {
        WilcoxonMethod::Normal
    };
    let (p_value, z) = match method {
        WilcoxonMethod::Exact | WilcoxonMethod::Permutation => (ranks.exact_p(), None),
        WilcoxonMethod::Normal => {
            let z = ranks.z(w_plus, zeros, zero_method);
            (2.0 * normal_sf(z.abs()), Some(z))
        }
    };
    Ok(WilcoxonResult {
        n: d.len(),
        zeros,
        zero_method,
        w_plus,
        w_minus,
        statistic: w_plus.min(w_minus),
        p_value,
        z,
        method,
    })
}

/// Mid-ranks of |d| (over the nonzero differences for
/// [`ZeroMethod::Wilcox`], over all of them otherwise), kept doubled so that
/// they are integers (a mid-rank is a whole or half number).
struct SignedRanks {
    /// The nonzero differences' ranks: the ones a sign flip moves.
    flips: Vec<u64>,
    w_plus_doubled: u64,
    /// Sum of the zeros' ranks (0 under Wilcox, where zeros are not ranked).
    zero_doubled: u64,
    /// How many differences were ranked.
    ranked: usize,
    /// Whether two ranked |d| are equal (zeros included when ranked).
    ties: bool,
    /// Σ (t³ − t) over groups of t tied |d| that enter the variance: the
    /// zeros' group is left out under Pratt (scipy, after Cureton 1967).
    tie_sum: f64,
}

impl SignedRanks {
    fn of(d: &[f64], zero_method: ZeroMethod) -> Self {
        let ranked: Vec<f64> = match zero_method {
            ZeroMethod::Wilcox => d.iter().copied().filter(|&v| v != 0.0).collect(),
            ZeroMethod::Pratt | ZeroMethod::Zsplit => d.to_vec(),
        };
        let mut order: Vec<usize> = (0..ranked.len()).collect();
        order.sort_by(|&a, &b| ranked[a].abs().total_cmp(&ranked[b].abs()));
        let mut ranks = SignedRanks {
            flips: Vec::with_capacity(ranked.len()),
            w_plus_doubled: 0,
            zero_doubled: 0,
            ranked: ranked.len(),
            ties: false,
            tie_sum: 0.0,
        };
        let mut start = 0;
        while start < order.len() {
            // Exactly equal magnitudes are ties, as in scipy's rankdata.
            let magnitude = ranked[order[start]].abs();
            let end = start
                + order[start..].iter().take_while(|&&i| ranked[i].abs() == magnitude).count();
            // Positions start..end hold ranks start+1..=end; doubled mean = start+1+end.
            let rank = (start + 1 + end) as u64;
            for &i in &order[start..end] {
                if ranked[i] == 0.0 {
                    ranks.zero_doubled += rank;
                } else {
                    ranks.flips.push(rank);
                    if ranked[i] > 0.0 {
                        ranks.w_plus_doubled += rank;
                    }
                }
            }
            let t = (end - start) as f64;
            ranks.ties |= end - start > 1;
            if !(magnitude == 0.0 && zero_method == ZeroMethod::Pratt) {
                ranks.tie_sum += t * t * t - t;
            }
            start = end;
        }
        ranks
    }

    fn flips_doubled(&self) -> u64 {
        self.flips.iter().sum()
    }

    /// Two-sided p from the distribution of W+ over all 2^m sign patterns:
    /// 2·min(P(W+ ≤ w), P(W+ ≥ w)), capped at 1. Counts stay below 2^50,
    /// so u64 holds them exactly.
    fn exact_p(&self) -> f64 {
        let total = self.flips_doubled() as usize;
        let mut counts = vec![0u64; total + 1];
        counts[0] = 1;
        let mut reach = 0;
        for &r in &self.flips {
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
        let patterns = 2f64.powi(self.flips.len() as i32);
        (2.0 * below.min(above) as f64 / patterns).min(1.0)
    }

    /// (W+ − m(m+1)/4) / σ over the m ranked differences, σ tie-corrected;
    /// under Pratt both lose the zeros' ranks 1..=z0 (scipy's adjustment).
    fn z(&self, w_plus: f64, zeros: usize, zero_method: ZeroMethod) -> f64 {
        let m = self.ranked as f64;
        let (mut mean, mut var) = (m * (m + 1.0) / 4.0, m * (m + 1.0) * (2.0 * m + 1.0));
        if zero_method == ZeroMethod::Pratt {
            let z0 = zeros as f64;
            mean -= z0 * (z0 + 1.0) / 4.0;
            var -= z0 * (z0 + 1.0) * (2.0 * z0 + 1.0);
        }
        (w_plus - mean) / ((var - self.tie_sum / 2.0) / 24.0).sqrt()
    }
}
