//! The sensitivity tables' statistics (thesis Tables 5.7–5.10 and
//! 5.18–5.21) over D_s: for each front D_Pf_i (rows, plus X_Pf_all) and
//! each tested context of Θ_s (columns), the success rate, the number of
//! successful solutions, the best v_mean and the best value of the torque
//! objective.
//!
//! A success is a trial without a fall whose v_mean reaches the minimum
//! speed, when one is given; best values are over the successful trials
//! only (none when there is none). A row's average counts such an empty
//! cell as its table says ([`EmptyCell`], [`row_averages`]).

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

/// What an empty cell (no successful solution there) counts as in a row's
/// average over the tested contexts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EmptyCell {
    /// Left out: the mean of the filled cells.
    Skipped,
    /// 0: thesis Table 5.20 (best speeds), "cells with no value are
    /// considered as 0 (m/s)".
    Zero,
    /// The largest filled cell of the whole table: thesis Table 5.21 (best
    /// torques), "considered as the maximum value of the rest of the
    /// cells". Read as the table's maximum, because that reproduces its
    /// printed averages (e.g. fronts 5, 6, 9, 10 and 11: 8.74, 8.99, 10.96,
    /// 12.93, 9.96 with 17.16 for each empty cell), where the row's own
    /// maximum reproduces none of them (8.44, 8.12, 10.71, 12.43, 9.63).
    /// Neither reproduces fronts 0 and 1 (printed 9.86 and 9.45; table
    /// maximum 10.00 and 9.54, row maximum 9.43 and 9.27).
    TableMax,
}

/// The average of each row of `table` (rows of cells, one per tested
/// context), empty cells counted as `empty` says; `None` for a row with no
/// value to average.
pub fn row_averages(table: &[Vec<Option<f64>>], empty: EmptyCell) -> Vec<Option<f64>> {
    let filled = table.iter().flatten().flatten().copied();
    let fill = match empty {
        EmptyCell::Skipped => None,
        EmptyCell::Zero => Some(0.0),
        EmptyCell::TableMax => filled.reduce(f64::max),
    };
    table.iter().map(|row| crate::mean(row.iter().filter_map(|cell| cell.or(fill)))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(cells: &[f64]) -> Vec<Option<f64>> {
        // -1 marks an empty cell (the thesis's "-").
        cells.iter().map(|&c| (c >= 0.0).then_some(c)).collect()
    }

    #[test]
    fn the_thesis_tables_averages_are_reproduced() {
        // Thesis Table 5.20, fronts 0 and 9 (slopes 0..12), printed average
        // 0.073 and 0.045.
        let speeds = [
            row(&[
                0.154, 0.150, 0.147, 0.143, 0.114, 0.094, 0.066, 0.031, 0.022, 0.018, -1.0, 0.008,
                -1.0,
            ]),
            row(&[
                0.097, 0.073, 0.048, 0.100, 0.036, 0.046, 0.029, 0.022, 0.023, 0.070, 0.029, 0.011,
                -1.0,
            ]),
        ];
        let zero = row_averages(&speeds, EmptyCell::Zero);
        assert_eq!(
            zero.iter().map(|a| format!("{:.3}", a.unwrap())).collect::<Vec<_>>(),
            ["0.073", "0.045"]
        );
        let filled = row_averages(&speeds, EmptyCell::Skipped);
        assert_eq!(format!("{:.3}", filled[0].unwrap()), "0.086", "the mean of 11 filled cells");

        // Thesis Table 5.21, fronts 6 and 10 (two empty cells each) and a
        // full row holding the table's maximum, 17.16 (front 12); printed
        // averages 8.99, 12.93, 11.46.
        let torques = [
            row(&[6.68, 6.24, 6.26, 6.62, 6.77, 6.65, 6.75, 7.77, 9.35, 7.92, 11.52, -1.0, -1.0]),
            row(&[
                10.92, 10.99, 10.77, 10.78, 11.18, 11.59, 13.18, 13.75, 13.56, 13.94, 13.09, -1.0,
                -1.0,
            ]),
            row(&[
                8.12, 7.52, 9.26, 9.31, 9.15, 9.06, 9.06, 11.77, 15.97, 13.83, 17.16, 17.07, 11.65,
            ]),
        ];
        let max = row_averages(&torques, EmptyCell::TableMax);
        assert_eq!(
            max.iter().map(|a| format!("{:.2}", a.unwrap())).collect::<Vec<_>>(),
            ["8.99", "12.93", "11.46"]
        );
        // Zero would make an empty torque cell the best value there is.
        assert!(row_averages(&torques, EmptyCell::Zero)[0].unwrap() < 7.0);
    }

    #[test]
    fn empty_rows_and_tables() {
        let table = [row(&[-1.0, -1.0]), row(&[2.0, -1.0])];
        assert_eq!(row_averages(&table, EmptyCell::Zero), [Some(0.0), Some(1.0)]);
        assert_eq!(row_averages(&table, EmptyCell::TableMax), [Some(2.0), Some(2.0)]);
        assert_eq!(row_averages(&table, EmptyCell::Skipped), [None, Some(2.0)]);
        let nothing = [row(&[-1.0])];
        assert_eq!(row_averages(&nothing, EmptyCell::TableMax), [None]);
        assert_eq!(row_averages(&[], EmptyCell::Zero), Vec::<Option<f64>>::new());
    }
}
