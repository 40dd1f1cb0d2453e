//! The automatic choice of parameters from the correlation table (the
//! thesis: it "can be automatized by assigning a weight to each column").
//!
//! Score of a parameter = Σ weight × its centred column value (Table 5.14
//! style, so 0 is "as good as the average parameter"), over four columns:
//!
//! - `cv`: cv / max cv (rewarded: a parameter the good walks spread over);
//! - `objectives`: mean |r| with the objectives (rewarded);
//! - `success`: |r| with success (rewarded: it decides falling or walking);
//! - `others`: mean |r| with the other parameters (penalized: redundant).
//!
//! An undefined cell contributes 0 (no evidence either way). Parameters are
//! taken in descending score (ties: table order); one whose |r| with an
//! already kept parameter reaches the redundancy limit is not kept (an
//! exact copy is not kept twice); then the top K, or those with a score
//! above the threshold (default 0: above average).

use super::matrix::{Correlations, center};

/// Column weights (≥ 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    pub cv: f64,
    pub objectives: f64,
    pub success: f64,
    pub others: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights { cv: 0.5, objectives: 1.0, success: 1.0, others: 0.5 }
    }
}

impl Weights {
    pub const NAMES: [&'static str; 4] = ["cv", "objectives", "success", "others"];

    /// `cv=0.5,objectives=1,...`: the named weights changed, the others default.
    pub fn parse(text: &str) -> Result<Weights, String> {
        let mut weights = Weights::default();
        for part in text.split(',').filter(|p| !p.trim().is_empty()) {
            let (name, value) = part.split_once('=').ok_or_else(|| {
                format!("--weights {text}: expected NAME=WEIGHT, e.g. --weights cv=0.5,others=1")
            })?;
            let value: f64 =
                value.trim().parse().ok().filter(|v: &f64| v.is_finite() && *v >= 0.0).ok_or_else(
                    || format!("--weights {text}: `{}` must be a number ≥ 0", value.trim()),
                )?;
            match name.trim() {
                "cv" => weights.cv = value,
                "objectives" => weights.objectives = value,
                "success" => weights.success = value,
                "others" => weights.others = value,
                other => {
                    return Err(format!(
                        "--weights {text}: unknown column `{other}`; allowed: {}",
                        Weights::NAMES.join(", ")
                    ));
                }
            }
        }
        Ok(weights)
    }
}

/// How many parameters to keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// The K best non-redundant parameters.
    Top(usize),
    /// Every non-redundant parameter with a score above this.
    Threshold(f64),
}

impl Default for Rule {
    fn default() -> Self {
        Rule::Threshold(0.0)
    }
}

/// |r| at or above which a parameter repeats an already kept one.
pub const REDUNDANCY: f64 = 0.95;

/// The decision on one parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// Index in the table's parameters.
    pub param: usize,
    pub score: f64,
    /// The weighted terms, in [`Weights::NAMES`] order (`others` negative:
    /// a penalty); they sum to the score.
    pub terms: [f64; 4],
    pub kept: bool,
    pub reason: String,
}

/// Scores every parameter and decides, best first.
pub fn choose(table: &Correlations, weights: &Weights, rule: Rule, redundancy: f64) -> Vec<Choice> {
    let n = table.params.len();
    let max_cv = table.stats.iter().filter_map(|s| s.cv).fold(0.0, f64::max);
    let cv: Vec<Option<f64>> =
        table.stats.iter().map(|s| s.cv.filter(|_| max_cv > 0.0).map(|c| c / max_cv)).collect();
    let objectives: Vec<Option<f64>> =
        table.stats.iter().map(|s| s.mean_abs_r_objectives).collect();
    let success: Vec<Option<f64>> = table.stats.iter().map(|s| s.r_success.map(f64::abs)).collect();
    let others: Vec<Option<f64>> = table.stats.iter().map(|s| s.mean_abs_r_params).collect();
    let columns = [center(&cv), center(&objectives), center(&success), center(&others)];
    let signed = [weights.cv, weights.objectives, weights.success, -weights.others];
    let mut choices: Vec<Choice> = (0..n)
        .map(|p| {
            let terms: [f64; 4] =
                std::array::from_fn(|c| signed[c] * columns[c][p].unwrap_or(0.0) + 0.0);
            Choice {
                param: p,
                score: terms.iter().sum(),
                terms,
                kept: false,
                reason: String::new(),
            }
        })
        .collect();
    choices.sort_by(|a, b| b.score.total_cmp(&a.score).then(a.param.cmp(&b.param)));

    let mut kept: Vec<usize> = Vec::new();
    for choice in &mut choices {
        let twin = kept
            .iter()
            .filter_map(|&k| table.r_params[choice.param][k].map(|r| (k, r.abs())))
            .filter(|&(_, r)| r >= redundancy)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let (keep, reason) = match (twin, rule) {
            (Some((k, r)), _) => {
                (false, format!("repeats {} (|r| = {r:.2} ≥ {redundancy})", table.params[k]))
            }
            (None, Rule::Top(k)) if kept.len() < k => (true, format!("among the {k} best scores")),
            (None, Rule::Top(k)) => (false, format!("not among the {k} best scores")),
            (None, Rule::Threshold(t)) if choice.score > t => (true, format!("score above {t}")),
            (None, Rule::Threshold(t)) => (false, format!("score not above {t}")),
        };
        choice.kept = keep;
        choice.reason = reason;
        if keep {
            kept.push(choice.param);
        }
    }
    choices
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_parse_by_name_and_reject_the_rest() {
        assert_eq!(
            Weights::parse("others=2, cv=0").unwrap(),
            Weights { cv: 0.0, others: 2.0, ..Weights::default() }
        );
        assert!(
            Weights::parse("speed=1")
                .unwrap_err()
                .contains("unknown column `speed`; allowed: cv, objectives")
        );
        assert!(Weights::parse("cv=-1").unwrap_err().contains("must be a number ≥ 0"));
        assert!(Weights::parse("cv").unwrap_err().contains("expected NAME=WEIGHT"));
    }
}
