//! Feedback after an unsatisfactory final trial (thesis 8.5.2): the thesis's
//! adaptation stops after x*'s trial whatever it shows; here, if the robot
//! fell or walked too slowly, that trial b* is evidence too, and the next
//! choice uses it.
//!
//! One step: move θ to the neighbouring sampled context (below or above
//! the current one, per context variable, among those not tried yet) whose
//! row of the solution just tried is nearest to b* (same outcome first, then
//! the normalized distance over the identification features, as Alg. 7),
//! and choose again there (Alg. 8) among the solutions not tried yet. Once
//! every neighbour is tried, stay and choose again among the untried
//! solutions. The caller
//! runs each choice and stops at the first satisfactory trial or after its
//! trial budget (`--max-trials`); then the robot keeps the best of the
//! trials it made ([`best_tried`]): they were measured where it walks.

use crate::identify::{observed_features, row_distance};
use crate::{
    AnalysisError, ContextKey, Normalization, Observation, Requirements, Row, Selection,
    SensitivityData, select_solution,
};

/// A final trial good enough to stop: no fall, and v_mean (measured) at
/// least `min_speed` (the thesis's second success rate, Table 7.5).
pub fn satisfied(success: bool, v_mean: Option<f64>, min_speed: f64) -> bool {
    success && v_mean.is_some_and(|v| v >= min_speed)
}

/// One final trial tried at the unknown context: where it was chosen, which
/// solution, and what it observed (b*).
#[derive(Debug, Clone, PartialEq)]
pub struct Tried {
    pub context: ContextKey,
    pub solution: usize,
    pub observation: Observation,
}

/// The next choice of the feedback loop after the unsatisfactory trials
/// `tried` (in order; the last is the latest).
///
/// `features` are the identification features (indices in `data`).
/// `None` when `tried` is empty or every solution has been tried.
pub fn next_choice(
    data: &SensitivityData,
    norm: &Normalization,
    features: &[usize],
    requirements: &Requirements,
    tried: &[Tried],
) -> Result<Option<(ContextKey, Selection)>, AnalysisError> {
    let Some(last) = tried.last() else { return Ok(None) };
    let context = next_context(data, norm, features, last, tried)?;
    let untried: Vec<usize> = data
        .rows_at(context)?
        .iter()
        .copied()
        .filter(|&r| tried.iter().all(|t| t.solution != data.rows()[r].solution))
        .collect();
    if untried.is_empty() {
        return Ok(None);
    }
    Ok(Some((context, select_solution(data, &untried, requirements)?)))
}

/// The one of `tried` (its index) the robot keeps: Alg. 8 over the trials
/// themselves, as measured at the unknown context (walks first, then the
/// requirements); `data` gives the features and their directions.
pub fn best_tried(
    data: &SensitivityData,
    requirements: &Requirements,
    tried: &[Tried],
) -> Result<usize, AnalysisError> {
    let names = data.feature_names();
    let here = ContextKey::new(0.0);
    let rows = tried
        .iter()
        .map(|t| Row {
            solution: t.solution,
            context: here,
            success: t.observation.success,
            features: t
                .observation
                .features
                .iter()
                .filter(|(name, _)| names.contains(name))
                .map(|(name, value)| (name.clone(), *value))
                .collect(),
        })
        .collect();
    let features = names.iter().enumerate().map(|(f, n)| (n.clone(), data.direction(f))).collect();
    let measured = SensitivityData::with_directions(features, rows)?;
    let chosen = crate::select_at_context(&measured, here, requirements)?.solution;
    Ok(tried.iter().position(|t| t.solution == chosen).expect("a tried solution"))
}

/// The untried neighbour of the last context that b* points to; the last
/// context itself when none is left.
///
/// The neighbours: per context variable and each way (below, above), the
/// nearest untried context of Θ_s that way (distance: each variable scaled
/// by its range over Θ_s). For one variable, the contexts just below and
/// just above. Among them, the one where the tried solution ended as b* did,
/// then the nearest to b* (Alg. 7's distance); ties to the first (below).
fn next_context(
    data: &SensitivityData,
    norm: &Normalization,
    features: &[usize],
    last: &Tried,
    tried: &[Tried],
) -> Result<ContextKey, AnalysisError> {
    let contexts = data.contexts();
    if !contexts.contains(&last.context) {
        return Err(AnalysisError::UnknownContext(last.context));
    }
    let here = last.context.values();
    let ranges: Vec<f64> = (0..here.len())
        .map(|v| {
            let values = contexts.iter().map(|c| c.values()[v]);
            let (lo, hi) = values
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
            hi - lo
        })
        .collect();
    let distance = |c: &ContextKey| {
        let terms = c.values().iter().zip(here).zip(&ranges);
        terms.filter(|(_, r)| **r > 0.0).map(|((x, h), r)| ((x - h) / r).powi(2)).sum::<f64>()
    };
    let untried: Vec<&ContextKey> =
        contexts.iter().filter(|c| tried.iter().all(|t| t.context != **c)).collect();
    let mut neighbours: Vec<ContextKey> = Vec::new();
    for (v, &at) in here.iter().enumerate() {
        for below in [true, false] {
            let that_way = |c: &&&ContextKey| {
                if below { c.values()[v] < at } else { c.values()[v] > at }
            };
            // Contexts are in order, and `min_by` keeps the first of equal distances.
            let nearest =
                untried.iter().filter(that_way).min_by(|a, b| distance(a).total_cmp(&distance(b)));
            if let Some(&&c) = nearest.filter(|c| !neighbours.contains(c)) {
                neighbours.push(c);
            }
        }
    }
    let Some(&first) = neighbours.first() else { return Ok(last.context) };
    // b* against the tried solution's rows at the neighbours.
    let Ok((observed, _)) = observed_features(data, norm, features, &last.observation) else {
        // Nothing to compare (b* defines no identification feature).
        return Ok(first);
    };
    let rows = data.rows_of(last.solution)?;
    let row_at = |c: ContextKey| rows.clone().find(|&r| data.rows()[r].context == c);
    let score = |c: ContextKey| match row_at(c) {
        // Same outcome first (false < true), then the distance.
        Some(r) => (
            data.rows()[r].success != last.observation.success,
            row_distance(data, norm, &observed, r),
        ),
        None => (true, f64::INFINITY),
    };
    let scored = neighbours.into_iter().map(|c| (score(c), c));
    let best = scored.min_by(|(a, _), (b, _)| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    Ok(best.map_or(first, |(_, c)| c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;

    /// Solutions 0–2 at contexts 0, 1, 2, 3; solution 0 is fast and falls at 3;
    /// solution 1 is slow everywhere; solution 2 walks everywhere, medium.
    fn data() -> SensitivityData {
        let mut rows = Vec::new();
        for c in 0..4 {
            let c = c as f64;
            rows.push(row(0, c, c < 3.0, &[("v_mean", Some(0.3 - 0.05 * c))]));
            rows.push(row(1, c, true, &[("v_mean", Some(0.05))]));
            rows.push(row(2, c, true, &[("v_mean", Some(0.2 - 0.04 * c))]));
        }
        SensitivityData::new(vec!["v_mean".into()], rows).unwrap()
    }

    fn tried(context: f64, solution: usize, success: bool, v: f64) -> Tried {
        let features = [("v_mean".to_string(), Some(v))].into();
        Tried {
            context: ContextKey::new(context),
            solution,
            observation: Observation { success, features },
        }
    }

    #[test]
    fn the_next_context_is_the_neighbour_b_star_resembles() {
        let (data, speed) = (data(), Requirements::preset("speed").unwrap());
        let norm = Normalization::of(&data);
        // x* = 0 chosen at 1 walked at 0.19 m/s, not D_s's 0.25 there: its
        // rows at the neighbours walk too, and 0.19 is nearest to its 0.2 at 2.
        let slow = [tried(1.0, 0, true, 0.19)];
        let (context, selection) = next_choice(&data, &norm, &[0], &speed, &slow).unwrap().unwrap();
        assert_eq!(context, ContextKey::new(2.0));
        assert_eq!(selection.solution, 2, "solution 0 was tried: the next fastest at 2");
        // A fall points to the neighbour where the solution fell (3), though
        // its v_mean is nearer to the walk at 1.
        let fell = [tried(2.0, 0, false, 0.3)];
        let (context, _) = next_choice(&data, &norm, &[0], &speed, &fell).unwrap().unwrap();
        assert_eq!(context, ContextKey::new(3.0));
    }

    #[test]
    fn once_both_neighbours_are_tried_it_stays_and_excludes_tried_solutions() {
        let (data, speed) = (data(), Requirements::preset("speed").unwrap());
        let norm = Normalization::of(&data);
        let history = [tried(0.0, 0, false, -0.5), tried(1.0, 2, false, -0.5)];
        // From 1: 0 is tried, 2 is the only untried neighbour.
        let (context, selection) =
            next_choice(&data, &norm, &[0], &speed, &history).unwrap().unwrap();
        assert_eq!((context, selection.solution), (ContextKey::new(2.0), 1));
        let history =
            [tried(0.0, 0, false, -0.5), tried(1.0, 2, false, -0.5), tried(2.0, 1, false, -0.5)];
        // Every solution tried: nothing left.
        assert_eq!(next_choice(&data, &norm, &[0], &speed, &history).unwrap(), None);
        assert_eq!(next_choice(&data, &norm, &[0], &speed, &[]).unwrap(), None);
    }

    #[test]
    fn on_points_of_two_variables_the_neighbours_are_along_each_variable() {
        // A 3 × 2 grid of heights × masses; solution 0 falls at the heavy
        // sizes, solution 1 walks everywhere.
        let mut rows = Vec::new();
        for (h, m) in
            [(1.6, 50.0), (1.6, 70.0), (1.75, 50.0), (1.75, 70.0), (1.9, 50.0), (1.9, 70.0)]
        {
            let at = ContextKey::point(&[h, m]);
            let heavy = m > 60.0;
            let features = [("v_mean".to_string(), Some(if heavy { -0.5 } else { 0.3 }))].into();
            rows.push(Row { solution: 0, context: at, success: !heavy, features });
            let features = [("v_mean".to_string(), Some(0.1))].into();
            rows.push(Row { solution: 1, context: at, success: true, features });
        }
        let data = SensitivityData::new(vec!["v_mean".into()], rows).unwrap();
        let norm = Normalization::of(&data);
        let speed = Requirements::preset("speed").unwrap();
        // Solution 0, chosen at (1.75, 50), fell: of its neighbours (1.6, 50),
        // (1.9, 50) and (1.75, 70), it fell only at the heavier one.
        let fell = Tried {
            context: ContextKey::point(&[1.75, 50.0]),
            solution: 0,
            observation: Observation {
                success: false,
                features: [("v_mean".to_string(), Some(-0.5))].into(),
            },
        };
        let (context, selection) =
            next_choice(&data, &norm, &[0], &speed, std::slice::from_ref(&fell)).unwrap().unwrap();
        assert_eq!(context, ContextKey::point(&[1.75, 70.0]));
        assert_eq!(selection.solution, 1);
    }

    #[test]
    fn the_robot_keeps_the_best_of_its_trials() {
        let (data, speed) = (data(), Requirements::preset("speed").unwrap());
        let history =
            [tried(1.0, 0, true, 0.005), tried(2.0, 2, false, 0.3), tried(3.0, 1, true, 0.004)];
        assert_eq!(best_tried(&data, &speed, &history).unwrap(), 0, "the faster of the two walks");
        let falls = [tried(1.0, 0, false, -0.6), tried(2.0, 2, false, -0.2)];
        assert_eq!(best_tried(&data, &speed, &falls).unwrap(), 1, "all fell: the least bad");
    }

    #[test]
    fn satisfied_needs_a_walk_at_the_minimum_speed() {
        assert!(satisfied(true, Some(0.01), 0.0075));
        assert!(!satisfied(true, Some(0.005), 0.0075));
        assert!(!satisfied(false, Some(0.2), 0.0075));
        assert!(!satisfied(true, None, 0.0075));
    }
}
