//! Contexts between the sampled ones (thesis 8.5.6): Alg. 7 can only answer
//! a context of Θ_s, so an unknown half-way between two samples is always
//! off by half a step. Here each identification feature of x_id is fitted
//! as a function of θ over Θ_s, b_new is matched against the fitted curves
//! on a fine grid of θ, and x* is chosen on D_s's rows interpolated at that
//! θ.
//!
//! The curves: straight lines, parabolas (least squares) or the
//! piecewise-linear curves through the samples (a linear spline: exact at
//! each sample, so a b_new equal to a row of B_id lands on its context, as
//! with Alg. 7), one kind for all features. The kind, and which of x_id's
//! identification features to compare, are chosen by leave-one-context-out
//! identification error: each sample of x_id is identified from the curves
//! fitted to the others, and the choice whose estimates land nearest wins
//! (ties to more features, then the simpler kind). A feature that does not
//! follow θ from one sample to the next only adds noise, and this drops it.
//! Fewer than [`MIN_CONTEXTS_TO_CHOOSE`] contexts are too few to judge a
//! kind by (a parabola left out of one of four contexts is fitted to three
//! points): the piecewise-linear curves are used then, the features still
//! chosen. For contexts of one variable (a number θ); points of several are
//! not fitted.

use crate::identify::observed_features;
use crate::{
    AnalysisError, ContextKey, IdSolution, Normalization, Observation, Row, SensitivityData,
};

/// Grid points per interval between two sampled contexts.
const GRID_PER_INTERVAL: usize = 100;

/// The kind of curve that says how x_id's features vary with θ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitKind {
    Linear,
    Quadratic,
    PiecewiseLinear,
}

impl FitKind {
    const ALL: [FitKind; 3] = [FitKind::Linear, FitKind::Quadratic, FitKind::PiecewiseLinear];

    pub fn as_str(self) -> &'static str {
        match self {
            FitKind::Linear => "linear",
            FitKind::Quadratic => "quadratic",
            FitKind::PiecewiseLinear => "piecewise-linear",
        }
    }

    /// The fewest points it needs.
    fn min_points(self) -> usize {
        match self {
            FitKind::Linear | FitKind::PiecewiseLinear => 2,
            FitKind::Quadratic => 3,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Curve {
    Polynomial(Vec<f64>),
    Points(Vec<(f64, f64)>),
}

impl Curve {
    fn fit(kind: FitKind, points: &[(f64, f64)]) -> Option<Curve> {
        if points.len() < kind.min_points() {
            return None;
        }
        match kind {
            FitKind::Linear => least_squares(points, 1).map(Curve::Polynomial),
            FitKind::Quadratic => least_squares(points, 2).map(Curve::Polynomial),
            FitKind::PiecewiseLinear => Some(Curve::Points(points.to_vec())),
        }
    }

    fn at(&self, theta: f64) -> f64 {
        match self {
            Curve::Polynomial(c) => c.iter().rev().fold(0.0, |acc, &k| acc * theta + k),
            Curve::Points(points) => {
                // The segment containing θ; beyond the ends, the end segment's line.
                let i = points.partition_point(|&(t, _)| t < theta).clamp(1, points.len() - 1);
                let ((t0, b0), (t1, b1)) = (points[i - 1], points[i]);
                b0 + (b1 - b0) * (theta - t0) / (t1 - t0)
            }
        }
    }
}

/// Least-squares polynomial of `degree` through `points` (normal equations,
/// solved by Gaussian elimination: degree ≤ 2 keeps them well conditioned
/// on the few contexts of Θ_s); `None` if they are singular.
fn least_squares(points: &[(f64, f64)], degree: usize) -> Option<Vec<f64>> {
    let n = degree + 1;
    // Centre θ so that large context values do not ruin the conditioning.
    let centre = points.iter().map(|p| p.0).sum::<f64>() / points.len() as f64;
    let mut a = vec![vec![0.0; n + 1]; n];
    for &(t, b) in points {
        let powers: Vec<f64> = (0..n).map(|k| (t - centre).powi(k as i32)).collect();
        for i in 0..n {
            for j in 0..n {
                a[i][j] += powers[i] * powers[j];
            }
            a[i][n] += powers[i] * b;
        }
    }
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[pivot][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, pivot);
        let pivot_row = a[col].clone();
        for (_, row) in a.iter_mut().enumerate().filter(|(r, _)| *r != col) {
            let factor = row[col] / pivot_row[col];
            for (x, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= factor * p;
            }
        }
    }
    let centred: Vec<f64> = (0..n).map(|i| a[i][n] / a[i][i]).collect();
    // Back from powers of (θ − centre) to powers of θ.
    let mut coefficients = vec![0.0; n];
    for (k, &c) in centred.iter().enumerate() {
        // (θ − m)^k = Σ_j C(k, j) θ^j (−m)^(k−j)
        let mut binomial = 1.0;
        for (j, coefficient) in coefficients.iter_mut().enumerate().take(k + 1) {
            *coefficient += c * binomial * (-centre).powi((k - j) as i32);
            binomial = binomial * (k - j) as f64 / (j + 1) as f64;
        }
    }
    Some(coefficients)
}

/// The fewest sampled contexts from which the kind of curve is chosen by
/// leave-one-context-out error.
pub const MIN_CONTEXTS_TO_CHOOSE: usize = 5;

/// The most identification features whose subsets are all tried (2^8 − 1);
/// with more, all of them are compared.
const MAX_FEATURES_TO_CHOOSE: usize = 8;

/// The non-empty subsets of `n` columns, the larger first (the whole set
/// first of all).
fn subsets(n: usize) -> Vec<Vec<usize>> {
    if n > MAX_FEATURES_TO_CHOOSE {
        return vec![(0..n).collect()];
    }
    let mut masks: Vec<u32> = (1..1u32 << n).collect();
    masks.sort_by_key(|m| (std::cmp::Reverse(m.count_ones()), std::cmp::Reverse(*m)));
    masks.iter().map(|m| (0..n).filter(|c| m & (1 << c) != 0).collect()).collect()
}

/// x_id's samples: per sampled context θ (ascending), its normalized
/// values of the compared features and whether it walked.
struct Samples {
    theta: Vec<f64>,
    values: Vec<Vec<Option<f64>>>,
    walked: Vec<bool>,
}

impl Samples {
    /// The curves of `kind`, one per observed feature (`None` where too few
    /// samples define it, or for a feature not in `columns`), fitted to the
    /// samples other than `left_out`.
    fn curves(
        &self,
        kind: FitKind,
        columns: &[usize],
        left_out: Option<usize>,
    ) -> Vec<Option<Curve>> {
        let features = self.values.first().map_or(0, Vec::len);
        (0..features)
            .map(|f| {
                if !columns.contains(&f) {
                    return None;
                }
                let points: Vec<(f64, f64)> = (0..self.theta.len())
                    .filter(|&i| Some(i) != left_out)
                    .filter_map(|i| Some((self.theta[i], self.values[i][f]?)))
                    .collect();
                Curve::fit(kind, &points)
            })
            .collect()
    }

    /// The grid point between the first and last sample kept that is
    /// nearest to `b` on `curves`, with its distance. As Alg. 7, the
    /// outcome is evidence: only points whose nearest sample ended as
    /// `walked` are candidates, if any sample did.
    fn nearest(
        &self,
        curves: &[Option<Curve>],
        b: &[Option<f64>],
        walked: bool,
        left_out: Option<usize>,
    ) -> Option<(f64, f64)> {
        let kept: Vec<usize> = (0..self.theta.len()).filter(|&i| Some(i) != left_out).collect();
        let matched = kept.iter().any(|&i| self.walked[i] == walked);
        let nearest_sample = |theta: f64| {
            kept.iter().copied().min_by(|&a, &c| {
                (self.theta[a] - theta).abs().total_cmp(&(self.theta[c] - theta).abs())
            })
        };
        let distance = |theta: f64| {
            let terms = curves
                .iter()
                .zip(b)
                .filter_map(|(curve, b)| Some((curve.as_ref()?.at(theta) - (*b)?).powi(2)));
            terms.sum::<f64>().sqrt()
        };
        let grid = kept.windows(2).flat_map(|w| {
            let (a, c) = (self.theta[w[0]], self.theta[w[1]]);
            (0..GRID_PER_INTERVAL).map(move |k| a + (c - a) * k as f64 / GRID_PER_INTERVAL as f64)
        });
        grid.chain(kept.last().map(|&i| self.theta[i]))
            .filter(|&theta| {
                !matched || nearest_sample(theta).is_some_and(|i| self.walked[i] == walked)
            })
            .map(|theta| (theta, distance(theta)))
            // `min_by` keeps the first of equal minima: the smaller θ.
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// Mean |θ̂ − θ| of identifying each sample from the curves (of the
    /// features in `columns`) fitted to the others; `None` when some sample
    /// cannot be.
    fn loco_error(&self, kind: FitKind, columns: &[usize]) -> Option<f64> {
        let errors: Vec<f64> = (0..self.theta.len())
            .filter_map(|i| {
                let curves = self.curves(kind, columns, Some(i));
                let (theta, _) = self.nearest(&curves, &self.values[i], self.walked[i], Some(i))?;
                Some((theta - self.theta[i]).abs())
            })
            .collect();
        (errors.len() == self.theta.len()).then(|| errors.iter().sum::<f64>() / errors.len() as f64)
    }
}

/// θ estimated from b_new on x_id's fitted curves.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimatedContext {
    /// θ̂, in [min Θ_s, max Θ_s].
    pub value: f64,
    /// Distance of b_new to the curves at θ̂ (normalized features).
    pub distance: f64,
    /// The kind of curve used.
    pub kind: FitKind,
    /// The features compared (indices in D_s).
    pub features: Vec<usize>,
    /// The chosen kind's and features' leave-one-context-out identification
    /// error (θ's units); `None` when too few contexts to leave one out.
    pub loco_error: Option<f64>,
}

/// θ̂: the grid point of [min Θ_s, max Θ_s] where x_id's curves are
/// nearest to b_new (normalized, over x_id's identification features that
/// b_new defines; outcome first, as Alg. 7). `None` when no compared
/// feature has the samples to fit.
pub fn estimate_context(
    data: &SensitivityData,
    norm: &Normalization,
    id: &IdSolution,
    observation: &Observation,
) -> Result<Option<EstimatedContext>, AnalysisError> {
    let (observed, _) = observed_features(data, norm, &id.features, observation)?;
    let b_id = id.b_id(data);
    let Some(theta) = b_id.iter().map(|r| r.context.scalar()).collect::<Option<Vec<f64>>>() else {
        // Points of several variables: no curve of θ to fit.
        return Ok(None);
    };
    let samples = Samples {
        theta,
        values: id
            .rows
            .clone()
            .map(|r| observed.iter().map(|&(f, _)| norm.normalize(f, data.value(r, f)?)).collect())
            .collect(),
        walked: b_id.iter().map(|r| r.success).collect(),
    };
    let b: Vec<Option<f64>> = observed.iter().map(|&(_, b)| Some(b)).collect();
    let kinds: &[FitKind] = if samples.theta.len() >= MIN_CONTEXTS_TO_CHOOSE {
        &FitKind::ALL
    } else {
        &[FitKind::PiecewiseLinear]
    };
    let every: Vec<usize> = (0..observed.len()).collect();
    let mut chosen: (Option<f64>, FitKind, Vec<usize>) = (None, FitKind::PiecewiseLinear, every);
    for &kind in kinds {
        for columns in subsets(observed.len()) {
            let Some(error) = samples.loco_error(kind, &columns) else { continue };
            // Strictly better only: ties keep the earlier (more features, simpler kind).
            if chosen.0.is_none_or(|best| error < best) {
                chosen = (Some(error), kind, columns);
            }
        }
    }
    let (loco_error, kind, columns) = chosen;
    let curves = samples.curves(kind, &columns, None);
    if curves.iter().all(Option::is_none) {
        return Ok(None);
    }
    let features = columns.iter().map(|&c| observed[c].0).collect();
    Ok(samples
        .nearest(&curves, &b, observation.success, None)
        .map(|(value, distance)| EstimatedContext { value, distance, kind, features, loco_error }))
}

/// D_s's rows interpolated at θ (linearly between the two sampled contexts
/// around it, per solution), as a dataset with the one context θ: a feature
/// is defined where both rows define it, and a row walks where both walked.
/// θ outside Θ_s takes the nearest end's rows.
pub fn rows_at(data: &SensitivityData, theta: f64) -> Result<SensitivityData, AnalysisError> {
    if data.contexts().iter().any(|c| c.scalar().is_none()) {
        return Err(AnalysisError::OneVariableOnly("interpolating D_s between contexts"));
    }
    let at = |r: &Row| r.context.scalar().expect("one variable, checked above");
    let context = ContextKey::new(theta);
    let names = data.feature_names();
    let mut rows = Vec::new();
    for (solution, range) in data.solutions() {
        let own = &data.rows()[range.clone()];
        let i = own.partition_point(|r| at(r) < theta);
        let (lo, hi) = match (i.checked_sub(1), own.get(i)) {
            (_, Some(r)) if at(r) == theta => (i, i),
            (Some(lo), Some(_)) => (lo, i),
            (Some(lo), None) => (lo, lo),
            (None, _) => (0, 0),
        };
        let (a, b) = (&own[lo], &own[hi]);
        let weight = if lo == hi { 0.0 } else { (theta - at(a)) / (at(b) - at(a)) };
        let features = names
            .iter()
            .enumerate()
            .map(|(f, name)| {
                let value = data
                    .value(range.start + lo, f)
                    .zip(data.value(range.start + hi, f))
                    .map(|(x, y)| x + (y - x) * weight);
                (name.clone(), value)
            })
            .collect();
        rows.push(Row { solution, context, success: a.success && b.success, features });
    }
    let features = names.iter().enumerate().map(|(f, n)| (n.clone(), data.direction(f))).collect();
    SensitivityData::with_directions(features, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;
    use crate::{IdentificationOptions, select_id_solution};

    #[test]
    fn each_kind_of_curve_fits_what_it_should() {
        let line: Vec<(f64, f64)> = (0..5).map(|i| (i as f64, 1.0 + 2.0 * i as f64)).collect();
        let fit = Curve::fit(FitKind::Linear, &line).unwrap();
        assert!((fit.at(2.5) - 6.0).abs() < 1e-9);
        let parabola: Vec<(f64, f64)> =
            (0..6).map(|i| (2.0 * i as f64, 0.5 * (2.0 * i as f64 - 3.0).powi(2))).collect();
        let fit = Curve::fit(FitKind::Quadratic, &parabola).unwrap();
        assert!((fit.at(5.0) - 2.0).abs() < 1e-9);
        let step = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 1.0)];
        let fit = Curve::fit(FitKind::PiecewiseLinear, &step).unwrap();
        assert_eq!((fit.at(2.5), fit.at(0.5), fit.at(4.0)), (0.5, 0.0, 2.0));
        assert!(Curve::fit(FitKind::Linear, &[(0.0, 1.0)]).is_none());
        assert!(Curve::fit(FitKind::Quadratic, &step[..2]).is_none());
    }

    /// Solution 0's v_mean falls linearly with θ over 0, 2, …, 8; solution 1
    /// is constant.
    fn data() -> SensitivityData {
        let mut rows = Vec::new();
        for c in [0.0, 2.0, 4.0, 6.0, 8.0] {
            rows.push(row(0, c, true, &[("v_mean", Some(0.4 - 0.04 * c))]));
            rows.push(row(1, c, c < 5.0, &[("v_mean", Some(0.1))]));
        }
        SensitivityData::new(vec!["v_mean".into()], rows).unwrap()
    }

    #[test]
    fn an_unknown_between_two_samples_is_estimated_between_them() {
        let data = data();
        let norm = Normalization::of(&data);
        let options =
            IdentificationOptions { min_successes: 1, ..IdentificationOptions::friction() };
        let id = select_id_solution(&data, &norm, &options).unwrap();
        assert_eq!(id.solution, 0);
        // v_mean 0.26 is θ = 3.5 on the line; Alg. 7 would say 2 or 4.
        let b_new =
            Observation { success: true, features: [("v_mean".to_string(), Some(0.26))].into() };
        let estimate = estimate_context(&data, &norm, &id, &b_new).unwrap().unwrap();
        assert!((estimate.value - 3.5).abs() < 0.021, "{}", estimate.value);
        // Five contexts: the kind is chosen; every kind identifies the
        // inner samples of a line exactly, so the simplest wins.
        assert_eq!(estimate.kind, FitKind::Linear);
        assert_eq!(estimate.features, [0]);
        assert!(estimate.loco_error.is_some());
        // Four contexts are too few to choose by: the linear spline.
        let reduced = SensitivityData::new(
            vec!["v_mean".into()],
            data.rows().iter().filter(|r| r.context.scalar() != Some(8.0)).cloned().collect(),
        )
        .unwrap();
        let norm = Normalization::of(&reduced);
        let id = select_id_solution(&reduced, &norm, &options).unwrap();
        let estimate = estimate_context(&reduced, &norm, &id, &b_new).unwrap().unwrap();
        assert_eq!(estimate.kind, FitKind::PiecewiseLinear);
        assert!((estimate.value - 3.5).abs() < 0.021, "{}", estimate.value);
    }

    #[test]
    fn a_feature_that_does_not_follow_theta_is_left_out() {
        // v_mean falls with θ; cop_distance jumps between 0 and 1 from one
        // sample to the next, whatever θ.
        let rows = (0..7)
            .map(|i| {
                let c = 2.0 * i as f64;
                let zigzag = (i % 2) as f64;
                row(0, c, true, &[("v_mean", Some(0.4 - 0.02 * c)), ("cop_distance", Some(zigzag))])
            })
            .collect();
        let data =
            SensitivityData::new(vec!["v_mean".into(), "cop_distance".into()], rows).unwrap();
        let norm = Normalization::of(&data);
        let options =
            IdentificationOptions { min_successes: 1, ..IdentificationOptions::friction() };
        let id = select_id_solution(&data, &norm, &options).unwrap();
        let features = [("v_mean".to_string(), Some(0.3)), ("cop_distance".to_string(), Some(0.9))];
        let b_new = Observation { success: true, features: features.into() };
        let estimate = estimate_context(&data, &norm, &id, &b_new).unwrap().unwrap();
        assert_eq!(estimate.features, [0], "v_mean alone");
        assert!((estimate.value - 5.0).abs() < 0.021, "{}", estimate.value);
    }

    #[test]
    fn the_outcome_keeps_the_estimate_where_x_id_ended_alike() {
        // x_id walks at 0 and 2, falls at 4 and 6; v_mean 0.3 everywhere but
        // the last. A fall measuring 0.3 is put near 4, where x_id fell.
        let rows = [(0.0, true, 0.3), (2.0, true, 0.3), (4.0, false, 0.3), (6.0, false, -0.5)]
            .iter()
            .map(|&(c, ok, v)| row(0, c, ok, &[("v_mean", Some(v))]))
            .collect();
        let data = SensitivityData::new(vec!["v_mean".into()], rows).unwrap();
        let norm = Normalization::of(&data);
        let options =
            IdentificationOptions { min_successes: 1, ..IdentificationOptions::friction() };
        let id = select_id_solution(&data, &norm, &options).unwrap();
        let fell =
            Observation { success: false, features: [("v_mean".to_string(), Some(0.3))].into() };
        let estimate = estimate_context(&data, &norm, &id, &fell).unwrap().unwrap();
        assert!(estimate.value >= 3.0 && estimate.value <= 4.0, "{}", estimate.value);
        let walked = Observation { success: true, ..fell };
        assert_eq!(estimate_context(&data, &norm, &id, &walked).unwrap().unwrap().value, 0.0);
    }

    #[test]
    fn rows_are_interpolated_between_the_samples_around_theta() {
        let at = rows_at(&data(), 5.0).unwrap();
        assert_eq!(at.contexts(), &[ContextKey::new(5.0)]);
        assert!((at.value(0, 0).unwrap() - 0.2).abs() < 1e-12);
        assert!(at.rows()[0].success);
        assert!(!at.rows()[1].success, "solution 1 walks at 4 but not at 6");
        let exact = rows_at(&data(), 4.0).unwrap();
        assert!(exact.rows()[1].success && (exact.value(0, 0).unwrap() - 0.24).abs() < 1e-12);
        let beyond = rows_at(&data(), 9.0).unwrap();
        assert!((beyond.value(0, 0).unwrap() - 0.08).abs() < 1e-12);
    }
}
