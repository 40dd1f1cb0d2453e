//! The sensitivity tables (thesis Tables 5.7–5.10 and 5.18–5.21) for
//! people and notebooks: for each front D_Pf_i (rows, plus X_Pf_all) and
//! each tested context of Θ_s (columns), the success rate, the number of
//! successful solutions, the best v_mean and the best value of the torque
//! objective, with the row's average over the tested contexts (the
//! statistics: [`analysis::sensitivity`]). The best-value tables average
//! as the thesis's captions say (an empty cell counts as 0 m/s, or as the
//! table's largest torque), with the mean of the filled cells beside.

use analysis::sensitivity::{CellStats, EmptyCell, ReportInput, row_averages};

use crate::table::{Table, Value};

/// One table: its name, what it shows, its cell, decimals, and how an empty
/// cell counts in the row's average (`None`: the table has no empty cells
/// but where nothing was tested).
struct Spec {
    name: String,
    what: String,
    pick: fn(&CellStats) -> Option<f64>,
    decimals: usize,
    empty: Option<(EmptyCell, &'static str)>,
}

/// The four tables of D_s (three without a torque objective).
pub fn tables(input: &ReportInput) -> Vec<Table> {
    let grid = input.grid();
    let speed = input.min_speed.map_or(String::new(), |m| format!(" and v_mean ≥ {m} m/s"));
    let mut specs = vec![
        Spec {
            name: "success-rate".into(),
            what: format!("success rate (%): no fall{speed}"),
            pick: CellStats::success_rate,
            decimals: 1,
            empty: None,
        },
        Spec {
            name: "successes".into(),
            what: format!("successful solutions: no fall{speed}"),
            pick: |c| (c.trials > 0).then_some(c.successes as f64),
            decimals: 1,
            empty: None,
        },
        Spec {
            name: "best-v_mean".into(),
            what: "best v_mean of the successful solutions (m/s)".into(),
            pick: |c| c.best_v_mean,
            decimals: 4,
            empty: Some((EmptyCell::Zero, "an empty cell counts as 0 m/s, as thesis Table 5.20")),
        },
    ];
    if let Some(torque) = &input.torque {
        let unit = features::feature_info(torque).map_or("", |f| f.unit);
        specs.push(Spec {
            name: format!("best-{torque}"),
            what: format!("best {torque} of the successful solutions ({unit})"),
            pick: |c| c.best_torque,
            decimals: 3,
            empty: Some((
                EmptyCell::TableMax,
                "an empty cell counts as the table's largest value, as thesis Table 5.21",
            )),
        });
    }
    specs.into_iter().map(|spec| table(&spec, input, &grid)).collect()
}

fn table(spec: &Spec, input: &ReportInput, grid: &[(String, usize, Vec<CellStats>)]) -> Table {
    let mut header = vec!["front".to_owned(), "solutions".to_owned()];
    header.extend(input.tested.iter().map(|t| t.label.clone()));
    header.push("average".to_owned());
    let mut title = format!(
        "Sensitivity: {}; rows: the front of each explored context, columns: the tested contexts",
        spec.what
    );
    if let Some((_, rule)) = spec.empty {
        header.push("average_filled".to_owned());
        title += &format!("; average: {rule}; average_filled: over the filled cells only");
    }
    let values: Vec<Vec<Option<f64>>> =
        grid.iter().map(|(_, _, cells)| cells.iter().map(spec.pick).collect()).collect();
    let averages = row_averages(&values, spec.empty.map_or(EmptyCell::Skipped, |(rule, _)| rule));
    let filled = row_averages(&values, EmptyCell::Skipped);
    let mut table = Table::new(format!("sensitivity-{}", spec.name), title, header);
    for (k, (label, size, _)) in grid.iter().enumerate() {
        let mut row = vec![Value::text(label.clone()), Value::Int(*size as i64)];
        // Counts are whole numbers; their average is not.
        row.extend(values[k].iter().map(|v| match (spec.name.as_str(), v) {
            ("successes", Some(v)) => Value::Int(*v as i64),
            _ => Value::real(*v, spec.decimals),
        }));
        row.push(Value::real(averages[k], spec.decimals.max(1)));
        if spec.empty.is_some() {
            row.push(Value::real(filled[k], spec.decimals.max(1)));
        }
        table.rows.push(row);
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;
    use analysis::sensitivity::{DsRow, Front, Tested};

    fn row(solution_id: i64, test_context_id: i64, success: bool, v: f64, tau: f64) -> DsRow {
        DsRow { solution_id, test_context_id, success, v_mean: Some(v), torque: Some(tau) }
    }

    /// Two fronts (slope 0: solutions 0, 1; slope 4: solution 2) tested on
    /// slopes 0 and 4.
    fn input(min_speed: Option<f64>) -> ReportInput {
        ReportInput {
            fronts: vec![
                Front { context_id: 0, label: "slope=0".into() },
                Front { context_id: 1, label: "slope=4".into() },
            ],
            tested: vec![
                Tested { test_context_id: 0, label: "slope=0".into() },
                Tested { test_context_id: 1, label: "slope=4".into() },
            ],
            solutions: vec![(0, 0), (1, 0), (2, 1)],
            rows: vec![
                row(0, 0, true, 0.10, 5.0),
                row(1, 0, true, 0.05, 3.0),
                row(2, 0, true, 0.004, 2.0),
                row(0, 1, false, -0.6, 1.0),
                row(1, 1, true, 0.02, 4.0),
                row(2, 1, true, 0.03, 6.0),
            ],
            min_speed,
            torque: Some("tau_mean".into()),
        }
    }

    fn column(table: &Table, c: usize) -> Vec<Value> {
        table.rows.iter().map(|r| r[c].clone()).collect()
    }

    #[test]
    fn the_tables_of_a_hand_built_dataset() {
        let tables = tables(&input(None));
        let names: Vec<&str> = tables.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "sensitivity-success-rate",
                "sensitivity-successes",
                "sensitivity-best-v_mean",
                "sensitivity-best-tau_mean"
            ]
        );
        let rate = &tables[0];
        assert_eq!(rate.header, ["front", "solutions", "slope=0", "slope=4", "average"]);
        assert_eq!(column(rate, 1), [Value::Int(2), Value::Int(1), Value::Int(3)]);
        // Front slope=0: 2/2 on slope 0, 1/2 on slope 4; average 75.
        assert_eq!(
            rate.rows[0][2..],
            [Value::Real(100.0, 1), Value::Real(50.0, 1), Value::Real(75.0, 1)]
        );
        assert_eq!(rate.rows[2][3], Value::Real(200.0 / 3.0, 1));
        assert_eq!(tables[1].rows[2][2..], [Value::Int(3), Value::Int(2), Value::Real(2.5, 1)]);
        // The fall of solution 0 on slope 4 is no candidate for the best.
        assert_eq!(tables[2].rows[0][2..4], [Value::Real(0.10, 4), Value::Real(0.02, 4)]);
        assert_eq!(tables[3].rows[0][2..4], [Value::Real(3.0, 3), Value::Real(4.0, 3)]);
        assert_eq!(
            tables[3].rows[2][2..],
            [Value::Real(2.0, 3), Value::Real(4.0, 3), Value::Real(3.0, 3), Value::Real(3.0, 3)]
        );
    }

    #[test]
    fn a_minimum_speed_turns_slow_walks_into_failures_and_empties_cells() {
        let tables = tables(&input(Some(0.0075)));
        // Solution 2 walks 0.004 m/s on slope 0: no longer a success.
        assert_eq!(
            tables[0].rows[1][2..],
            [Value::Real(0.0, 1), Value::Real(100.0, 1), Value::Real(50.0, 1)]
        );
        assert_eq!(tables[2].rows[1][2], Value::Empty);
        assert_eq!(
            tables[3].rows[1][3..],
            [Value::Real(6.0, 3), Value::Real(6.0, 3), Value::Real(6.0, 3)]
        );
        assert!(tables[0].title.contains("v_mean ≥ 0.0075 m/s"));
        let without_torque = ReportInput { torque: None, ..input(None) };
        assert_eq!(super::tables(&without_torque).len(), 3);
    }

    #[test]
    fn averages_count_empty_cells_as_the_thesis_captions_say() {
        // Front slope=4 (solution 2) walks too slowly on slope 0: an empty cell.
        let mut input = input(Some(0.0075));
        input.rows[5].torque = Some(2.5);
        let tables = tables(&input);
        let (speed, torque) = (&tables[2], &tables[3]);
        for table in [speed, torque] {
            assert_eq!(table.header[4..], ["average", "average_filled"], "{}", table.name);
        }
        assert!(
            speed.title.contains("average: an empty cell counts as 0 m/s, as thesis Table 5.20")
        );
        assert!(torque.title.contains("the table's largest value, as thesis Table 5.21"));
        assert!(speed.title.contains("average_filled: over the filled cells only"));
        // v_mean: (0 + 0.03) / 2 beside 0.03.
        assert_eq!(
            speed.rows[1][2..],
            [Value::Empty, Value::Real(0.03, 4), Value::Real(0.015, 4), Value::Real(0.03, 4)]
        );
        // tau_mean: the table's largest value is front slope=0's 4.0 on
        // slope 4, so (4 + 2.5) / 2 (not the row's own 2.5) beside 2.5.
        assert_eq!(
            torque.rows[1][2..],
            [Value::Empty, Value::Real(2.5, 3), Value::Real(3.25, 3), Value::Real(2.5, 3)]
        );
        // Full rows: both averages agree; count tables have one average.
        assert_eq!(speed.rows[0][4], speed.rows[0][5]);
        assert_eq!(tables[0].header.last().unwrap(), "average");
    }
}
