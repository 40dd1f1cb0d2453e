//! SELECT_SOLUTION (Alg. 8): filter candidate rows through the requirements
//! hierarchy, then take the best on the first requirement.

use std::cmp::Ordering;

use features::Direction;

use crate::{AnalysisError, ContextKey, Requirements, SensitivityData};

/// What one stage of the hierarchy did.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    pub feature: String,
    /// The bound a row had to meet (≥ for maximized, ≤ for minimized
    /// features); `None` when the stage was skipped.
    pub threshold: Option<f64>,
    /// Rows left after the stage.
    pub kept: usize,
    /// True when no remaining row defined the feature, so the stage could
    /// not filter and kept every row.
    pub skipped: bool,
    /// True when the best value was negative, so the bound was mirrored
    /// (see [`select_solution`]).
    pub mirrored: bool,
}

/// The chosen solution x* and how it was reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    /// Solution id of x*.
    pub solution: usize,
    /// The row of D_s that x* was chosen on.
    pub row: usize,
    pub stages: Vec<Stage>,
    /// True when no candidate row walked without falling, so the choice was
    /// made among fallen rows (best effort).
    pub among_falls: bool,
}

/// The bound of a stage: rows must be at least `weight` as good as the best
/// remaining value `best`.
///
/// The thesis's b ≥ w·max (maximized) and b ≤ min/w (minimized) assume
/// positive values. For a negative best (v_mean of robots sliding back),
/// w·max lies *above* the max and would drop every row, so the ratio is
/// applied the other way round (b ≥ max/w, b ≤ w·min): the bound always lies
/// on the worse side of the best, and the best row itself always passes.
fn threshold(best: f64, weight: f64, direction: Direction) -> f64 {
    match (direction, best >= 0.0) {
        (Direction::Maximize, true) | (Direction::Minimize, false) => weight * best,
        (Direction::Maximize, false) | (Direction::Minimize, true) => best / weight,
    }
}

fn passes(value: f64, bound: f64, direction: Direction) -> bool {
    match direction {
        Direction::Maximize => value >= bound,
        Direction::Minimize => value <= bound,
    }
}

/// `Less` when `a` is better than `b`; an undefined value is worst.
fn better(a: Option<f64>, b: Option<f64>, direction: Direction) -> Ordering {
    match (a, b) {
        (Some(a), Some(b)) => match direction {
            Direction::Maximize => b.total_cmp(&a),
            Direction::Minimize => a.total_cmp(&b),
        },
        (Some(_), None) => Ordering::Less,
        (None, Some(_)) => Ordering::Greater,
        (None, None) => Ordering::Equal,
    }
}

/// SELECT_SOLUTION over `candidates` (row indices of `data`).
///
/// Only rows that walked are candidates (a fall in D_s predicts a fall);
/// if none walked, all rows are, and the result says so. For each
/// requirement in hierarchy order, the best value among the rows *still in
/// the list* sets the bound (mirrored for a negative best, so that the best
/// row always passes), and rows that miss it, or do not define the feature,
/// are dropped. The survivors are ranked on `h_p[0]`; ties fall to
/// `h_p[1]`, `h_p[2]`, …, then to the smaller solution id.
/// O(candidates × requirements).
pub fn select_solution(
    data: &SensitivityData,
    candidates: &[usize],
    requirements: &Requirements,
) -> Result<Selection, AnalysisError> {
    let features = requirements.feature_indices(data)?;
    if candidates.is_empty() {
        return Err(AnalysisError::NoCandidates);
    }
    let mut list: Vec<usize> =
        candidates.iter().copied().filter(|&r| data.rows()[r].success).collect();
    let among_falls = list.is_empty();
    if among_falls {
        list = candidates.to_vec();
    }

    let mut stages = Vec::with_capacity(features.len());
    for (requirement, &f) in requirements.stages().iter().zip(&features) {
        let direction = data.direction(f);
        let best = list
            .iter()
            .filter_map(|&r| data.value(r, f))
            .min_by(|a, b| better(Some(*a), Some(*b), direction));
        let threshold = best.map(|best| threshold(best, requirement.weight, direction));
        if let Some(bound) = threshold {
            // The best row passes its own bound, so the list never empties.
            list.retain(|&r| data.value(r, f).is_some_and(|v| passes(v, bound, direction)));
        }
        stages.push(Stage {
            feature: requirement.feature.clone(),
            threshold,
            kept: list.len(),
            skipped: best.is_none(),
            mirrored: best.is_some_and(|best| best < 0.0),
        });
    }

    let rank = |&a: &usize, &b: &usize| {
        features
            .iter()
            .map(|&f| better(data.value(a, f), data.value(b, f), data.direction(f)))
            .find(|o| o.is_ne())
            .unwrap_or(Ordering::Equal)
            .then(data.rows()[a].solution.cmp(&data.rows()[b].solution))
            .then(a.cmp(&b))
    };
    let row = *list.iter().min_by(|a, b| rank(a, b)).expect("the list never empties");
    Ok(Selection { solution: data.rows()[row].solution, row, stages, among_falls })
}

/// SELECT_SOLUTION over D_id, the rows of D_s tested at `context` (θ_id).
pub fn select_at_context(
    data: &SensitivityData,
    context: ContextKey,
    requirements: &Requirements,
) -> Result<Selection, AnalysisError> {
    select_solution(data, data.rows_at(context)?, requirements)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;
    use Direction::{Maximize, Minimize};

    /// x1..x6 of the worked example: [b1 (max), b2 (max), b3 (min)].
    const EXAMPLE: [[f64; 3]; 6] = [
        [30.0, 10.0, 5.0], // x1: best b2, but far worst b3
        [35.0, 6.0, 0.8],  // x2: a finalist, lowest b3 among them
        [20.0, 8.0, 1.0],  // x3: the answer
        [100.0, 4.0, 0.5], // x4: dropped at stage 1, but owns max b1 and min b3
        [2.0, 9.0, 0.9],   // x5: dropped at stage 2 only
        [22.0, 5.5, 1.1],  // x6: a finalist, last in id order
    ];

    fn example_data() -> SensitivityData {
        let rows = EXAMPLE
            .iter()
            .enumerate()
            .map(|(i, b)| {
                row(i + 1, 0.0, true, &[("b1", Some(b[0])), ("b2", Some(b[1])), ("b3", Some(b[2]))])
            })
            .collect();
        let features =
            vec![("b1".into(), Maximize), ("b2".into(), Maximize), ("b3".into(), Minimize)];
        SensitivityData::with_directions(features, rows).unwrap()
    }

    fn requirements(hierarchy: &[&str], weights: &[f64]) -> Requirements {
        Requirements::new(hierarchy.iter().map(|s| s.to_string()).collect(), weights.to_vec())
            .unwrap()
    }

    /// A deliberately naive re-reading of Alg. 8 over EXAMPLE, to show that
    /// each wrong reading picks another row: `stages` are (column, weight,
    /// direction); `running` takes max/min over the remaining rows (true)
    /// or over all of D_id (false). Returns the surviving ids (1-based).
    fn survivors(stages: &[(usize, f64, Direction)], running: bool) -> Vec<usize> {
        let mut list: Vec<usize> = (0..EXAMPLE.len()).collect();
        for &(c, w, d) in stages {
            let pool = if running { list.clone() } else { (0..EXAMPLE.len()).collect() };
            let values = pool.iter().map(|&i| EXAMPLE[i][c]);
            match d {
                Maximize => {
                    let max = values.fold(f64::MIN, f64::max);
                    list.retain(|&i| EXAMPLE[i][c] >= w * max);
                }
                Minimize => {
                    let min = values.fold(f64::MAX, f64::min);
                    list.retain(|&i| EXAMPLE[i][c] <= min / w);
                }
            }
        }
        list.into_iter().map(|i| i + 1).collect()
    }

    fn best_on(ids: &[usize], c: usize, d: Direction) -> usize {
        let key = |id: &&usize| EXAMPLE[**id - 1][c];
        *match d {
            Maximize => ids.iter().max_by(|a, b| key(a).total_cmp(&key(b))),
            Minimize => ids.iter().min_by(|a, b| key(a).total_cmp(&key(b))),
        }
        .unwrap()
    }

    /// The worked example of Tables 6.1–6.2: h_p = (b2, b1, b3),
    /// w_p = (0.5, 0.3, 0.6) gives x3.
    ///
    /// Stage b2: max 10, keep b2 ≥ 5 → x1 x2 x3 x5 x6 (x4 out).
    /// Stage b1: max of those 35, keep b1 ≥ 10.5 → x1 x2 x3 x6 (x5 out).
    /// Stage b3: min of those 0.8, keep b3 ≤ 1.33 → x2 x3 x6 (x1 out).
    /// Best on b2 → x3.
    #[test]
    fn worked_example_selects_x3() {
        let data = example_data();
        let selection = select_solution(
            &data,
            &[0, 1, 2, 3, 4, 5],
            &requirements(&["b2", "b1", "b3"], &[0.5, 0.3, 0.6]),
        )
        .unwrap();
        assert_eq!(selection.solution, 3);
        let kept: Vec<_> = selection.stages.iter().map(|s| s.kept).collect();
        assert_eq!(kept, [5, 4, 3]);
        assert_eq!(selection.stages[1].threshold, Some(0.3 * 35.0));

        // The naive re-reading agrees on the right reading ...
        let right = [(1, 0.5, Maximize), (0, 0.3, Maximize), (2, 0.6, Minimize)];
        assert_eq!(survivors(&right, true), [2, 3, 6]);
        // ... and each wrong reading picks another row:
        // max/min over all of D_id instead of the remaining rows (b1 bound 30);
        assert_eq!(best_on(&survivors(&right, false), 1, Maximize), 2);
        // skipping stage 1, 2 or 3;
        assert_eq!(best_on(&survivors(&right[1..], true), 1, Maximize), 2);
        assert_eq!(best_on(&survivors(&[right[0], right[2]], true), 1, Maximize), 5);
        assert_eq!(best_on(&survivors(&right[..2], true), 1, Maximize), 1);
        // ranking on the last feature (b3) or on `h_p[1]` (b1) instead of `h_p[0]`;
        assert_eq!(best_on(&survivors(&right, true), 2, Minimize), 2);
        assert_eq!(best_on(&survivors(&right, true), 0, Maximize), 2);
        // taking the first or the last survivor in id order;
        assert_eq!(survivors(&right, true).first(), Some(&2));
        assert_eq!(survivors(&right, true).last(), Some(&6));
        // filtering in column order (b1, b2, b3) instead of hierarchy order;
        let column_order = [(0, 0.3, Maximize), (1, 0.5, Maximize), (2, 0.6, Minimize)];
        assert_eq!(best_on(&survivors(&column_order, true), 1, Maximize), 2);
        // reading w as the fraction one may lose (b ≥ (1 − w)·max);
        let complement = [(1, 0.5, Maximize), (0, 0.7, Maximize), (2, 0.4, Minimize)];
        assert_eq!(best_on(&survivors(&complement, true), 1, Maximize), 2);
        // treating the minimized b3 as maximized.
        let b3_max = [(1, 0.5, Maximize), (0, 0.3, Maximize), (2, 0.6, Maximize)];
        assert_eq!(best_on(&survivors(&b3_max, true), 1, Maximize), 1);
    }

    fn speed_rows(values: &[(bool, Option<f64>)]) -> SensitivityData {
        let rows = values
            .iter()
            .enumerate()
            .map(|(i, &(ok, v))| {
                row(i, 0.0, ok, &[("v_mean", v), ("tau_mean", Some(1.0 + i as f64))])
            })
            .collect();
        SensitivityData::new(vec!["v_mean".into(), "tau_mean".into()], rows).unwrap()
    }

    #[test]
    fn fallen_rows_are_not_candidates_unless_all_fell() {
        let data = speed_rows(&[(true, Some(0.2)), (false, Some(0.9)), (true, Some(0.3))]);
        let speed = Requirements::preset("speed").unwrap();
        let s = select_at_context(&data, ContextKey::new(0.0), &speed).unwrap();
        assert_eq!((s.solution, s.among_falls), (2, false));
        let all_fell = speed_rows(&[(false, Some(0.2)), (false, Some(0.9))]);
        let s = select_at_context(&all_fell, ContextKey::new(0.0), &speed).unwrap();
        assert_eq!((s.solution, s.among_falls), (1, true));
    }

    #[test]
    fn negative_best_keeps_rows_on_the_worse_side() {
        // v_mean all negative: the thesis's w·max = −0.05 would drop every row.
        let data = speed_rows(&[(true, Some(-0.1)), (true, Some(-0.15)), (true, Some(-0.3))]);
        let s =
            select_solution(&data, &[0, 1, 2], &requirements(&["v_mean", "tau_mean"], &[0.5, 0.5]))
                .unwrap();
        assert_eq!(s.stages[0].threshold, Some(-0.2));
        assert_eq!(
            (s.stages[0].kept, s.stages[0].mirrored, s.stages[1].mirrored),
            (2, true, false)
        );
        assert_eq!(s.solution, 0);
        // Negative minimized values: the bound w·min lies above the min.
        assert_eq!(threshold(-2.0, 0.5, Minimize), -1.0);
        assert!(passes(-2.0, -1.0, Minimize) && !passes(-0.5, -1.0, Minimize));
    }

    #[test]
    fn undefined_values_fail_a_stage_and_a_stage_no_row_defines_is_skipped() {
        let data = speed_rows(&[(true, Some(0.2)), (true, None), (true, Some(0.1))]);
        let s =
            select_solution(&data, &[0, 1, 2], &requirements(&["tau_mean", "v_mean"], &[0.1, 0.1]))
                .unwrap();
        // tau_mean keeps all (1, 2, 3 ≤ 10); v_mean drops row 1 (undefined).
        assert_eq!(s.stages.iter().map(|s| s.kept).collect::<Vec<_>>(), [3, 2]);
        assert_eq!(s.solution, 0, "best tau_mean among the rows that define v_mean");

        let none = speed_rows(&[(true, None), (true, None)]);
        let s =
            select_solution(&none, &[0, 1], &requirements(&["v_mean", "tau_mean"], &[0.9, 1.0]))
                .unwrap();
        assert!(s.stages[0].skipped && s.stages[0].threshold.is_none() && s.stages[0].kept == 2);
        assert_eq!(s.solution, 0, "ranked on h_p[1] when no row defines h_p[0]");
    }

    #[test]
    fn ties_fall_to_later_requirements_then_the_smaller_solution() {
        let rows = vec![
            row(9, 0.0, true, &[("v_mean", Some(0.3)), ("tau_mean", Some(2.0))]),
            row(4, 0.0, true, &[("v_mean", Some(0.3)), ("tau_mean", Some(1.0))]),
            row(2, 0.0, true, &[("v_mean", Some(0.3)), ("tau_mean", Some(1.0))]),
        ];
        let data = SensitivityData::new(vec!["v_mean".into(), "tau_mean".into()], rows).unwrap();
        let all: Vec<usize> = (0..3).collect();
        assert_eq!(
            select_solution(&data, &all, &requirements(&["v_mean", "tau_mean"], &[1.0, 0.1]))
                .unwrap()
                .solution,
            2
        );
        assert_eq!(
            select_solution(&data, &all, &requirements(&["v_mean"], &[1.0])).unwrap().solution,
            2
        );
    }

    #[test]
    fn bad_inputs_are_errors() {
        let data = speed_rows(&[(true, Some(0.2))]);
        assert_eq!(
            select_solution(&data, &[], &Requirements::preset("speed").unwrap()),
            Err(AnalysisError::NoCandidates)
        );
        let missing =
            select_solution(&data, &[0], &Requirements::preset("balanced-slope").unwrap())
                .unwrap_err();
        assert!(
            matches!(missing, AnalysisError::UnknownFeature { ref feature, .. } if feature == "traj_mse"),
            "{missing}"
        );
        assert!(matches!(
            select_at_context(&data, ContextKey::new(1.0), &Requirements::preset("speed").unwrap()),
            Err(AnalysisError::UnknownContext(_))
        ));
    }
}
