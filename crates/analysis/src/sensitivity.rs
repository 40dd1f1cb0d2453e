//! The sensitivity tables' statistics (thesis Tables 5.7–5.10 and
//! 5.18–5.21) over D_s: for each front D_Pf_i (rows, plus X_Pf_all) and
//! each tested context of Θ_s (columns), the success rate, the number of
//! successful solutions, the best v_mean and the best value of the torque
//! objective.
//!
//! A success is a trial without a fall whose v_mean reaches the minimum
//! speed, when one is given; best values are over the successful trials
//! only (none when there is none).

/// An explored context, whose front is one row.
#[derive(Debug, Clone, PartialEq)]
pub struct Front {
    pub context_id: i64,
    pub label: String,
}

/// A context of Θ_s, one column.
#[derive(Debug, Clone, PartialEq)]
pub struct Tested {
    pub test_context_id: i64,
    pub label: String,
}

/// One trial of D_s, as the tables need it.
#[derive(Debug, Clone, PartialEq)]
pub struct DsRow {
    pub solution_id: i64,
    pub test_context_id: i64,
    /// No fall.
    pub success: bool,
    /// m/s (penalized; equal to measured on a success).
    pub v_mean: Option<f64>,
    /// The torque objective's value.
    pub torque: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ReportInput {
    pub fronts: Vec<Front>,
    /// Θ_s in column order.
    pub tested: Vec<Tested>,
    /// (solution id, context id of its front).
    pub solutions: Vec<(i64, i64)>,
    pub rows: Vec<DsRow>,
    /// m/s; a success must reach it.
    pub min_speed: Option<f64>,
    /// The torque objective's feature (`tau_mean` or `tau_total`), if the
    /// exploration had one.
    pub torque: Option<String>,
}

/// One cell's statistics: the trials of some solutions in one tested context.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CellStats {
    pub trials: usize,
    pub successes: usize,
    pub best_v_mean: Option<f64>,
    pub best_torque: Option<f64>,
}

impl CellStats {
    /// Percent; `None` without trials.
    pub fn success_rate(&self) -> Option<f64> {
        (self.trials > 0).then(|| 100.0 * self.successes as f64 / self.trials as f64)
    }
}

impl ReportInput {
    fn success(&self, row: &DsRow) -> bool {
        row.success && self.min_speed.is_none_or(|min| row.v_mean.is_some_and(|v| v >= min))
    }

    /// The statistics of the solutions for which `member` holds, at `tested`.
    pub fn cell(&self, member: impl Fn(i64) -> bool, tested: i64) -> CellStats {
        let mut cell = CellStats::default();
        for row in self.rows.iter().filter(|r| r.test_context_id == tested && member(r.solution_id))
        {
            cell.trials += 1;
            if !self.success(row) {
                continue;
            }
            cell.successes += 1;
            if let Some(v) = row.v_mean {
                cell.best_v_mean = Some(cell.best_v_mean.map_or(v, |b| b.max(v)));
            }
            if let Some(t) = row.torque {
                cell.best_torque = Some(cell.best_torque.map_or(t, |b| b.min(t)));
            }
        }
        cell
    }

    /// Per row (each front, then "all"): its label, its number of
    /// solutions, and one cell per tested context.
    pub fn grid(&self) -> Vec<(String, usize, Vec<CellStats>)> {
        let front_of =
            |solution: i64| self.solutions.iter().find(|(s, _)| *s == solution).map(|(_, f)| *f);
        let mut grid: Vec<(String, usize, Vec<CellStats>)> = self
            .fronts
            .iter()
            .map(|front| {
                let size = self.solutions.iter().filter(|(_, f)| *f == front.context_id).count();
                let cells = self
                    .tested
                    .iter()
                    .map(|t| {
                        self.cell(|s| front_of(s) == Some(front.context_id), t.test_context_id)
                    })
                    .collect();
                (front.label.clone(), size, cells)
            })
            .collect();
        let all = self
            .tested
            .iter()
            .map(|t| self.cell(|s| front_of(s).is_some(), t.test_context_id))
            .collect();
        grid.push(("all".to_owned(), self.solutions.len(), all));
        grid
    }
}
