//! A transferability-aware choice (thesis 8.4.1, after Koos, Mouret and
//! Doncieux 2013, who make sim-to-real transferability an objective): a
//! solution whose neighbours in parameter space also walk at θ is less
//! likely to fall when the real context, or the robot, is a little off. The
//! margin of a solution at θ is the fraction of its nearest neighbours
//! (normalized parameter space, over the solutions of D_s) that walked at
//! θ; Alg. 8 then chooses among the rows whose margin reaches the
//! threshold (those of the highest margin, if none does).

use crate::{AnalysisError, ContextKey, Requirements, Selection, SensitivityData, select_solution};

/// The robustness margin's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustOptions {
    /// k: the neighbours in parameter space each margin counts.
    pub neighbours: usize,
    /// The smallest margin (fraction of the k neighbours that walked) a
    /// candidate needs.
    pub margin: f64,
}

impl Default for RobustOptions {
    fn default() -> Self {
        RobustOptions { neighbours: 5, margin: 0.8 }
    }
}

/// The robust choice and its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustSelection {
    pub selection: Selection,
    /// The chosen row's margin.
    pub margin: f64,
    /// True when no row reached the threshold, so the candidates were the
    /// rows of the highest margin.
    pub relaxed: bool,
}

/// Each row at `context` with its margin: the fraction of its k nearest
/// solutions (Euclidean, each parameter scaled to [0, 1] over the
/// solutions; ties by solution id) that walked at `context`.
/// `params(solution)` is the solution's parameter vector.
pub fn margins(
    data: &SensitivityData,
    params: &dyn Fn(usize) -> Vec<f64>,
    context: ContextKey,
    neighbours: usize,
) -> Result<Vec<(usize, f64)>, AnalysisError> {
    let rows = data.rows_at(context)?;
    let vectors: Vec<Vec<f64>> = rows.iter().map(|&r| params(data.rows()[r].solution)).collect();
    let dims = vectors.iter().map(Vec::len).max().unwrap_or(0);
    let ranges: Vec<(f64, f64)> = (0..dims)
        .map(|d| {
            let values = vectors.iter().filter_map(|v| v.get(d).copied());
            values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
        })
        .collect();
    let scaled = |v: &[f64], d: usize| {
        let (lo, hi) = ranges[d];
        if hi > lo { (v.get(d).copied().unwrap_or(lo) - lo) / (hi - lo) } else { 0.0 }
    };
    let distance = |a: usize, b: usize| {
        (0..dims).map(|d| (scaled(&vectors[a], d) - scaled(&vectors[b], d)).powi(2)).sum::<f64>()
    };
    let k = neighbours.min(rows.len().saturating_sub(1));
    Ok((0..rows.len())
        .map(|i| {
            let mut others: Vec<(f64, usize)> =
                (0..rows.len()).filter(|&j| j != i).map(|j| (distance(i, j), j)).collect();
            // Rows at one context are in solution order, so index order breaks ties by id.
            others.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let walked = others[..k].iter().filter(|(_, j)| data.rows()[rows[*j]].success).count();
            (rows[i], if k == 0 { 0.0 } else { walked as f64 / k as f64 })
        })
        .collect())
}

/// SELECT_SOLUTION at `context` among the rows whose margin reaches
/// `options.margin` (the rows of the highest margin if none does).
pub fn select_robust(
    data: &SensitivityData,
    params: &dyn Fn(usize) -> Vec<f64>,
    context: ContextKey,
    requirements: &Requirements,
    options: RobustOptions,
) -> Result<RobustSelection, AnalysisError> {
    let margins = margins(data, params, context, options.neighbours)?;
    let highest = margins.iter().map(|m| m.1).fold(0.0, f64::max);
    let relaxed = highest < options.margin;
    let bound = if relaxed { highest } else { options.margin };
    let candidates: Vec<usize> = margins.iter().filter(|m| m.1 >= bound).map(|m| m.0).collect();
    let selection = select_solution(data, &candidates, requirements)?;
    let margin = margins.iter().find(|m| m.0 == selection.row).map_or(0.0, |m| m.1);
    Ok(RobustSelection { selection, margin, relaxed })
}

impl RobustSelection {
    /// Its fallbacks: the margin's, then Alg. 8's. `options`: as chosen with.
    pub fn fallbacks(&self, options: RobustOptions) -> Vec<crate::Fallback> {
        let mut fallbacks = Vec::new();
        if self.relaxed {
            fallbacks.push(crate::Fallback::MarginRelaxed {
                margin: options.margin,
                highest: self.margin,
            });
        }
        fallbacks.extend(self.selection.fallbacks());
        fallbacks
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;

    /// At context 0: solution 0 is fastest but sits among fallers (1–2);
    /// solution 3 is slower, among walkers (4–5).
    fn data() -> (SensitivityData, Vec<Vec<f64>>) {
        let table = [
            (0, true, 0.3, [0.0, 0.0]),
            (1, false, -0.5, [0.1, 0.0]),
            (2, false, -0.5, [0.0, 0.1]),
            (3, true, 0.2, [1.0, 1.0]),
            (4, true, 0.1, [0.9, 1.0]),
            (5, true, 0.1, [1.0, 0.9]),
        ];
        let rows =
            table.iter().map(|&(s, ok, v, _)| row(s, 0.0, ok, &[("v_mean", Some(v))])).collect();
        let params = table.iter().map(|t| t.3.to_vec()).collect();
        (SensitivityData::new(vec!["v_mean".into()], rows).unwrap(), params)
    }

    #[test]
    fn the_fastest_among_walking_neighbours_is_chosen() {
        let (data, params) = data();
        let params = |s: usize| params[s].clone();
        let speed = Requirements::preset("speed").unwrap();
        let c = ContextKey::new(0.0);
        let m = margins(&data, &params, c, 2).unwrap();
        assert_eq!(m[0], (0, 0.0), "both neighbours of solution 0 fell");
        assert_eq!(m[3], (3, 1.0));
        let options = RobustOptions { neighbours: 2, margin: 0.8 };
        let robust = select_robust(&data, &params, c, &speed, options).unwrap();
        assert_eq!((robust.selection.solution, robust.margin, robust.relaxed), (3, 1.0, false));
        // Alg. 8 alone takes the fastest, 0.
        assert_eq!(crate::select_at_context(&data, c, &speed).unwrap().solution, 0);
        // Nobody reaches a margin above 1: the highest margin's rows are kept.
        let strict = RobustOptions { neighbours: 2, margin: 1.5 };
        let robust = select_robust(&data, &params, c, &speed, strict).unwrap();
        assert_eq!((robust.selection.solution, robust.relaxed), (3, true));
    }
}
