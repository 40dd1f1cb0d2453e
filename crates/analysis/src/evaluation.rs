//! The adaptation's evaluation (thesis 7.2, 7.3) as data: the approaches
//! that choose a solution at an unknown context, the D_s they choose from
//! (both stored by name, see `as_str` and `Display`), and the results over
//! many unknown contexts that its tables and tests are computed from.

use std::fmt;
use std::str::FromStr;

use crate::ContextKey;

/// Who chooses a solution of D_s at an unknown context.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Approach {
    /// The framework: x_id's trial → θ_id → Alg. 8 on D_id.
    Id,
    /// θ_id drawn uniformly from Θ_s, then Alg. 8 on its rows.
    Random,
    /// No identification: Alg. 8 over all of D_s.
    Naive,
    /// Alg. 8 on every solution's true trial at the unknown context.
    Oracle,
    /// ID, then feedback after an unsatisfactory final trial (8.5.2):
    /// another choice at a neighbouring context, up to a trial budget.
    Feedback,
    /// θ estimated between the samples from x_id's fitted features (8.5.6),
    /// then Alg. 8 on D_s's rows interpolated there.
    Between,
    /// ID's θ_id, then Alg. 8 among the rows whose neighbours in parameter
    /// space also walk there (a transferability margin, 8.4.1).
    Robust,
}

impl Approach {
    /// In report order: the thesis's three, the three beyond it, and the
    /// oracle when asked for.
    pub fn in_order(oracle: bool) -> Vec<Approach> {
        let mut list = vec![
            Approach::Id,
            Approach::Random,
            Approach::Naive,
            Approach::Feedback,
            Approach::Between,
            Approach::Robust,
        ];
        if oracle {
            list.push(Approach::Oracle);
        }
        list
    }

    /// `id`, `random`, `naive`, `oracle`, `feedback`, `between`, `robust`:
    /// the stored and printed name.
    pub fn as_str(self) -> &'static str {
        match self {
            Approach::Id => "id",
            Approach::Random => "random",
            Approach::Naive => "naive",
            Approach::Oracle => "oracle",
            Approach::Feedback => "feedback",
            Approach::Between => "between",
            Approach::Robust => "robust",
        }
    }
}

impl fmt::Display for Approach {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Approach {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        Approach::in_order(true)
            .into_iter()
            .find(|a| a.as_str() == text)
            .ok_or_else(|| format!("unknown adaptation approach {text:?}"))
    }
}

/// The D_s an evaluation chose from: the whole of it, or D_s restricted to
/// some of its contexts (the thesis's reduced dataset).
#[derive(Debug, Clone, PartialEq)]
pub enum DatasetVariant {
    Full,
    /// The context values kept, in the order given.
    Reduced(Vec<f64>),
}

impl DatasetVariant {
    pub fn is_full(&self) -> bool {
        matches!(self, DatasetVariant::Full)
    }
}

/// `full` or `reduced:0,2,4` (values as Rust prints them, so they read back exactly).
impl fmt::Display for DatasetVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DatasetVariant::Full => f.write_str("full"),
            DatasetVariant::Reduced(values) => {
                let list: Vec<String> = values.iter().map(f64::to_string).collect();
                write!(f, "reduced:{}", list.join(","))
            }
        }
    }
}

impl FromStr for DatasetVariant {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        match text.strip_prefix("reduced:") {
            None if text == "full" => Ok(DatasetVariant::Full),
            Some(list) => list
                .split(',')
                .map(|v| v.parse().ok())
                .collect::<Option<Vec<f64>>>()
                .map(DatasetVariant::Reduced)
                .ok_or_else(|| format!("unreadable adaptation dataset {text:?}")),
            None => Err(format!("unreadable adaptation dataset {text:?}")),
        }
    }
}

/// One approach's final trial at one unknown value.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub unknown: ContextKey,
    /// Index in the plan's requirements.
    pub requirements: usize,
    pub approach: Approach,
    /// The context the choice was made at (ID: θ_id; random: the draw).
    pub theta: Option<ContextKey>,
    pub solution: usize,
    /// No fall.
    pub success: bool,
    /// m/s, penalized (after a fall, eq. 5.9's time-scaled penalty): what
    /// the optimizer and the Wilcoxon tests compare.
    pub v_mean: Option<f64>,
    /// m/s, as measured (equal to `v_mean` without a fall): what thesis
    /// Table 7.5 averages.
    pub v_mean_measured: Option<f64>,
    /// The torque objective, penalized.
    pub torque: Option<f64>,
    /// Trials this approach ran at the unknown value, identification
    /// included (`None`: not recorded, in a store read back).
    pub trials: Option<usize>,
}

/// The identification of one unknown value.
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    pub unknown: ContextKey,
    pub id_solution: usize,
    pub id_walked: bool,
    pub theta_id: ContextKey,
    pub distance: f64,
    pub random_theta: ContextKey,
    /// θ estimated between the samples (the `between` approach), if x_id's
    /// features could be fitted.
    pub theta_between: Option<f64>,
}

/// The results over one dataset (D_s or the reduced one).
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetResults {
    pub dataset: DatasetVariant,
    pub identifications: Vec<Identification>,
    pub runs: Vec<Run>,
}

impl DatasetResults {
    /// The final trials of `approach` under the requirements at index `requirements`.
    pub fn runs_of(
        &self,
        requirements: usize,
        approach: Approach,
    ) -> impl Iterator<Item = &Run> + '_ {
        self.runs
            .iter()
            .filter(move |run| run.requirements == requirements && run.approach == approach)
    }

    /// The Wilcoxon test's pairs of ID against `other`: per unknown value
    /// where both are defined, `value` of ID's final trial and of `other`'s.
    pub fn pairs(
        &self,
        requirements: usize,
        other: Approach,
        value: fn(&Run) -> Option<f64>,
    ) -> (Vec<f64>, Vec<f64>) {
        let pick = |unknown: ContextKey, approach: Approach| {
            self.runs.iter().find(|run| {
                run.requirements == requirements
                    && run.approach == approach
                    && run.unknown == unknown
            })
        };
        self.identifications
            .iter()
            .filter_map(|i| {
                Some((value(pick(i.unknown, Approach::Id)?)?, value(pick(i.unknown, other)?)?))
            })
            .unzip()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_to_the_same_values() {
        for approach in Approach::in_order(true) {
            assert_eq!(approach.as_str().parse::<Approach>(), Ok(approach));
        }
        assert_eq!(Approach::in_order(false).len(), 6);
        assert!("ID".parse::<Approach>().is_err());
        let reduced = DatasetVariant::Reduced(vec![0.0, 2.5, -4.0, 0.1]);
        assert_eq!(reduced.to_string(), "reduced:0,2.5,-4,0.1");
        assert_eq!(reduced.to_string().parse::<DatasetVariant>(), Ok(reduced));
        assert_eq!("full".parse::<DatasetVariant>(), Ok(DatasetVariant::Full));
        assert!("reduced:1,x".parse::<DatasetVariant>().is_err());
        assert!("half".parse::<DatasetVariant>().is_err());
    }
}
