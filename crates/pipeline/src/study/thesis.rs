//! The thesis's published tables (data/thesis-tables.toml, compiled in):
//! each with its number, section and rows keyed in gaitlab's vocabulary, so
//! that a study can set them beside its own tables.

use serde::Deserialize;

/// One published table: `columns` are gaitlab's names for the thesis's
/// columns; a row is named by its `key` cells (gaitlab's key columns).
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisTable {
    /// The thesis's table number, e.g. `5.18`.
    pub id: String,
    pub section: String,
    /// The caption's line in the thesis text (which has no page numbers).
    pub line: usize,
    pub caption: String,
    pub key: Vec<String>,
    pub columns: Vec<String>,
    pub rows: Vec<ThesisRow>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ThesisRow {
    pub key: Vec<String>,
    /// `None`: a cell the thesis leaves empty.
    pub values: Vec<Option<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    table: Vec<RawTable>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable {
    id: String,
    section: String,
    line: usize,
    caption: String,
    key: Vec<String>,
    columns: Vec<String>,
    rows: Vec<RawRow>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRow {
    key: Vec<String>,
    values: Vec<toml::Value>,
}

const FILE: &str = "data/thesis-tables.toml";
const TEXT: &str = include_str!("../../../../data/thesis-tables.toml");

/// Every table of data/thesis-tables.toml (checked by this module's tests).
pub fn tables() -> Vec<ThesisTable> {
    parse(TEXT).unwrap_or_else(|e| panic!("{FILE}: {e}"))
}

/// The published table `id`, e.g. `5.18`.
pub fn table(id: &str) -> Option<ThesisTable> {
    tables().into_iter().find(|t| t.id == id)
}

/// Parses and checks a thesis-tables file: row shapes, cells (numbers or
/// "-"), unique ids and keys.
pub fn parse(text: &str) -> Result<Vec<ThesisTable>, String> {
    let raw: RawFile = toml::from_str(text).map_err(|e| e.to_string())?;
    let mut tables: Vec<ThesisTable> = Vec::with_capacity(raw.table.len());
    for t in raw.table {
        if tables.iter().any(|other| other.id == t.id) {
            return Err(format!("table {}: the id is used twice", t.id));
        }
        let mut rows: Vec<ThesisRow> = Vec::with_capacity(t.rows.len());
        for (r, row) in t.rows.into_iter().enumerate() {
            let at = format!("table {}, row {}", t.id, r + 1);
            if row.key.len() != t.key.len() {
                return Err(format!(
                    "{at}: {} key cells, the table has {}",
                    row.key.len(),
                    t.key.len()
                ));
            }
            if row.values.len() != t.columns.len() {
                return Err(format!(
                    "{at}: {} values, the table has {} columns",
                    row.values.len(),
                    t.columns.len()
                ));
            }
            if rows.iter().any(|other| other.key == row.key) {
                return Err(format!("{at}: key {:?} is used twice", row.key));
            }
            let values = row
                .values
                .iter()
                .map(|v| match v {
                    toml::Value::Float(x) => Ok(Some(*x)),
                    toml::Value::Integer(x) => Ok(Some(*x as f64)),
                    toml::Value::String(s) if s == "-" => Ok(None),
                    other => Err(format!("{at}: {other} is neither a number nor \"-\"")),
                })
                .collect::<Result<_, _>>()?;
            rows.push(ThesisRow { key: row.key, values });
        }
        tables.push(ThesisTable {
            id: t.id,
            section: t.section,
            line: t.line,
            caption: t.caption,
            key: t.key,
            columns: t.columns,
            rows,
        });
    }
    Ok(tables)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_of_the_data_file_parses_with_unique_ids() {
        let tables = tables();
        let mut ids: Vec<&str> = tables.iter().map(|t| t.id.as_str()).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), tables.len());
        for id in ["5.17", "5.18", "5.19", "5.20", "5.21", "7.3", "7.4", "7.5"] {
            assert!(ids.contains(&id), "{id} missing");
        }
        // Spot checks against the thesis text: Table 5.18's best average, an
        // empty cell of 5.20, a p-value of 7.4.
        let rate = table("5.18").unwrap();
        let front3 = rate.rows.iter().find(|r| r.key == ["slope=3"]).unwrap();
        assert_eq!(front3.values.last(), Some(&Some(50.6)));
        assert_eq!(rate.rows.len(), 13);
        assert!(rate.rows.iter().all(|r| r.values.len() == 14));
        assert_eq!(table("5.20").unwrap().rows[0].values[10], None);
        let reduced = table("7.4").unwrap();
        let row =
            reduced.rows.iter().find(|r| r.key == ["speed", "tau_mean", "ID vs naive"]).unwrap();
        assert_eq!(row.values, [Some(228.0), Some(52.0), Some(0.0072)]);
    }

    #[test]
    fn bad_files_are_refused_with_the_table_and_row() {
        let table = |rows: &str| {
            format!(
                "[[table]]\nid = \"1.1\"\nsection = \"1\"\nline = 1\ncaption = \"c\"\nkey = [\"k\"]\n\
                 columns = [\"a\", \"b\"]\nrows = [{rows}]\n"
            )
        };
        let good = table(r#"{ key = ["x"], values = [1, "-"] }"#);
        assert_eq!(parse(&good).unwrap()[0].rows[0].values, [Some(1.0), None]);
        let twice = format!("{good}{good}");
        assert!(parse(&twice).unwrap_err().contains("1.1: the id is used twice"));
        let short = parse(&table(r#"{ key = ["x"], values = [1] }"#)).unwrap_err();
        assert!(short.contains("row 1: 1 values, the table has 2 columns"), "{short}");
        let text = parse(&table(r#"{ key = ["x"], values = [1, "n/a"] }"#)).unwrap_err();
        assert!(text.contains("neither a number"), "{text}");
        let keys =
            parse(&table(r#"{ key = ["x"], values = [1, 2] }, { key = ["x"], values = [3, 4] }"#))
                .unwrap_err();
        assert!(keys.contains("row 2: key [\"x\"] is used twice"), "{keys}");
    }
}
