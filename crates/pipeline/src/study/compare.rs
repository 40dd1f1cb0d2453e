//! Our tables beside the thesis's: for each row both share, three rows
//! (gaitlab, thesis, difference) over the columns both have.

use super::thesis::ThesisTable;
use crate::table::{Table, Value};

/// `ours` beside the published `thesis` table, named `study-<id>`. Rows and
/// columns that only one side has are left out; the title says which.
pub fn side_by_side(thesis: &ThesisTable, ours: &Table) -> Table {
    let position = |name: &str| ours.header.iter().position(|h| h == name);
    let key_columns: Option<Vec<usize>> = thesis.key.iter().map(|k| position(k)).collect();
    let columns: Vec<(usize, usize)> = thesis
        .columns
        .iter()
        .enumerate()
        .filter_map(|(t, name)| position(name).map(|o| (t, o)))
        .collect();
    let mut header = thesis.key.clone();
    header.push("source".to_owned());
    header.extend(columns.iter().map(|&(t, _)| thesis.columns[t].clone()));
    // How each of our columns shows its numbers: its first filled cell.
    let like: Vec<Value> = (0..ours.header.len())
        .map(|c| {
            let filled = ours.rows.iter().map(|r| &r[c]).find(|v| number(v).is_some());
            filled.cloned().unwrap_or(Value::Empty)
        })
        .collect();
    let mut rows = Vec::new();
    let mut missing_rows = 0;
    for row in &thesis.rows {
        let found = key_columns.as_ref().and_then(|keys| {
            ours.rows.iter().find(|r| {
                keys.iter()
                    .zip(&row.key)
                    .all(|(&c, key)| matches!(&r[c], Value::Text(t) if t == key))
            })
        });
        let Some(our_row) = found else {
            missing_rows += 1;
            continue;
        };
        let key: Vec<Value> = row.key.iter().map(|k| Value::text(k.clone())).collect();
        let mut line = |source: &str, cells: Vec<Value>| {
            let mut out = key.clone();
            out.push(Value::text(source));
            out.extend(cells);
            rows.push(out);
        };
        let ours_cells: Vec<Value> = columns.iter().map(|&(_, o)| our_row[o].clone()).collect();
        let thesis_cells: Vec<Value> =
            columns.iter().map(|&(t, o)| shaped(row.values[t], &like[o])).collect();
        let differences: Vec<Value> = columns
            .iter()
            .map(|&(t, o)| match (number(&our_row[o]), row.values[t]) {
                (Some(a), Some(b)) => shaped(Some(a - b), &like[o]),
                _ => Value::Empty,
            })
            .collect();
        line("gaitlab", ours_cells);
        line("thesis", thesis_cells);
        line("difference", differences);
    }
    let mut left_out = Vec::new();
    if missing_rows > 0 {
        left_out.push(format!("{missing_rows} of its {} rows", thesis.rows.len()));
    }
    let absent: Vec<&str> =
        thesis.columns.iter().filter(|c| position(c).is_none()).map(String::as_str).collect();
    if !absent.is_empty() {
        left_out.push(format!("its column(s) {}", absent.join(", ")));
    }
    let mut title = format!(
        "Thesis Table {} ({}, {}) beside gaitlab's {}: difference = gaitlab − thesis",
        thesis.id, thesis.section, thesis.caption, ours.name
    );
    if !left_out.is_empty() {
        title += &format!("; not in gaitlab's table, so left out: {}", left_out.join(", "));
    }
    let mut table = Table::new(format!("study-{}", thesis.id), title, header);
    table.rows = rows;
    table
}

fn number(value: &Value) -> Option<f64> {
    match value {
        Value::Int(v) => Some(*v as f64),
        Value::Real(v, _) => Some(*v),
        Value::Empty | Value::Text(_) => None,
    }
}

/// `value` shown like our cell `like`: a count stays a whole number, a real
/// keeps its decimals.
fn shaped(value: Option<f64>, like: &Value) -> Value {
    match (value, like) {
        (None, _) => Value::Empty,
        (Some(v), Value::Int(_)) if v.fract() == 0.0 => Value::Int(v as i64),
        (Some(v), Value::Real(_, decimals)) => Value::Real(v, *decimals),
        (Some(v), _) => Value::Real(v, 4),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::thesis::ThesisRow;

    fn thesis() -> ThesisTable {
        ThesisTable {
            id: "5.18".into(),
            section: "5.2.5".into(),
            line: 1,
            caption: "success rates".into(),
            key: vec!["front".into()],
            columns: vec!["slope=0".into(), "slope=4".into(), "total".into()],
            rows: vec![
                ThesisRow {
                    key: vec!["slope=0".into()],
                    values: vec![Some(90.4), None, Some(3.0)],
                },
                ThesisRow { key: vec!["slope=8".into()], values: vec![Some(1.0), Some(2.0), None] },
            ],
        }
    }

    fn ours() -> Table {
        let mut table = Table::new(
            "sensitivity-success-rate",
            "ours",
            ["front", "solutions", "slope=0", "slope=4"].map(String::from).to_vec(),
        );
        table.rows.push(vec![
            Value::text("slope=0"),
            Value::Int(5),
            Value::Real(80.0, 1),
            Value::Real(40.0, 1),
        ]);
        table.rows.push(vec![Value::text("slope=4"), Value::Int(3), Value::Int(2), Value::Empty]);
        table
    }

    #[test]
    fn shared_rows_and_columns_side_by_side_with_their_difference() {
        let table = side_by_side(&thesis(), &ours());
        assert_eq!(table.name, "study-5.18");
        assert_eq!(table.header, ["front", "source", "slope=0", "slope=4"]);
        let text = |s: &str| Value::text(s);
        assert_eq!(
            table.rows,
            [
                vec![text("slope=0"), text("gaitlab"), Value::Real(80.0, 1), Value::Real(40.0, 1)],
                vec![text("slope=0"), text("thesis"), Value::Real(90.4, 1), Value::Empty],
                vec![
                    text("slope=0"),
                    text("difference"),
                    Value::Real(80.0 - 90.4, 1),
                    Value::Empty
                ],
            ]
        );
        assert!(
            table.title.contains("left out: 1 of its 2 rows, its column(s) total"),
            "{}",
            table.title
        );
    }

    #[test]
    fn counts_stay_whole_numbers_and_nothing_shared_gives_no_rows() {
        let mut thesis = thesis();
        thesis.rows[0].key = vec!["slope=4".into()];
        thesis.rows[0].values[0] = Some(7.0);
        let mut counts = ours();
        counts.rows[0][2] = Value::Int(4);
        let table = side_by_side(&thesis, &counts);
        let column: Vec<Value> = table.rows.iter().map(|r| r[2].clone()).collect();
        assert_eq!(column, [Value::Int(2), Value::Int(7), Value::Int(-5)]);
        let mut unkeyed = ours();
        unkeyed.header[0] = "context".into();
        let table = side_by_side(&thesis, &unkeyed);
        assert!(table.rows.is_empty());
        assert!(table.title.contains("left out: 2 of its 2 rows"), "{}", table.title);
    }
}
