//! The result tables of the analyses, printed as Markdown on the terminal
//! and saved as CSV next to the store (`runs/quick.sqlite` →
//! `runs/quick.<name>.csv`), written atomically.
//!
//! Markdown rounds numbers for people; CSV keeps every digit (floats read
//! back exactly), so that reports and notebooks start from the full values.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::csv::{Cell, write_header, write_row};

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Undefined or not applicable: an empty cell.
    Empty,
    Int(i64),
    /// A number and the decimals Markdown shows.
    Real(f64, usize),
    Text(String),
}

impl Value {
    pub fn real(value: Option<f64>, decimals: usize) -> Value {
        value.map_or(Value::Empty, |v| Value::Real(v, decimals))
    }

    pub fn text(text: impl Into<String>) -> Value {
        Value::Text(text.into())
    }

    /// As people read it: a real rounded to its decimals, empty for `Empty`.
    pub fn shown(&self) -> String {
        match self {
            Value::Empty => String::new(),
            Value::Int(v) => v.to_string(),
            Value::Real(v, decimals) => rounded(*v, *decimals),
            Value::Text(text) => text.clone(),
        }
    }

    fn markdown(&self) -> String {
        self.shown().replace('|', "\\|")
    }

    fn cell(&self) -> Cell {
        match self {
            Value::Empty => Cell::Null,
            Value::Int(v) => Cell::Int(*v),
            Value::Real(v, _) => Cell::Real(*v),
            Value::Text(text) => Cell::Text(text.clone()),
        }
    }

    fn is_number(&self) -> bool {
        matches!(self, Value::Int(_) | Value::Real(..))
    }
}

/// `v` with `decimals` decimals, or more for a small non-zero value, so
/// that it keeps two significant digits (a RonQ of 0.00027 is not 0.000);
/// below 1e-6, in scientific notation.
pub fn rounded(v: f64, decimals: usize) -> String {
    let magnitude = v.abs();
    if magnitude == 0.0 || !v.is_finite() || magnitude >= 10f64.powi(1 - decimals as i32) {
        format!("{v:.decimals$}")
    } else if magnitude < 1e-6 {
        format!("{v:.1e}")
    } else {
        let needed = (-magnitude.log10()).ceil() as usize + 1;
        let decimals = needed.max(decimals);
        format!("{v:.decimals$}")
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// File name part: `sensitivity-success-rate` → `<store>.sensitivity-success-rate.csv`.
    pub name: String,
    /// One line saying what the table shows (printed above it).
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<Value>>,
}

impl Table {
    pub fn new(name: impl Into<String>, title: impl Into<String>, header: Vec<String>) -> Self {
        Table { name: name.into(), title: title.into(), header, rows: Vec::new() }
    }

    /// A GitHub Markdown table, columns padded; numbers right-aligned.
    pub fn markdown(&self) -> String {
        let cells: Vec<Vec<String>> =
            self.rows.iter().map(|row| row.iter().map(Value::markdown).collect()).collect();
        let columns = self.header.len();
        let width = |c: usize| {
            let cell_width = cells
                .iter()
                .filter_map(|row| row.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0);
            cell_width.max(self.header[c].chars().count()).max(3)
        };
        let widths: Vec<usize> = (0..columns).map(width).collect();
        let numeric: Vec<bool> = (0..columns)
            .map(|c| self.rows.iter().any(|row| row.get(c).is_some_and(Value::is_number)))
            .collect();
        let line = |texts: Vec<String>| format!("| {} |\n", texts.join(" | "));
        let pad = |text: &str, c: usize| {
            if numeric[c] {
                format!("{text:>w$}", w = widths[c])
            } else {
                format!("{text:<w$}", w = widths[c])
            }
        };
        let mut out = line((0..columns).map(|c| pad(&self.header[c], c)).collect());
        out.push_str(&line(
            (0..columns)
                .map(|c| {
                    if numeric[c] {
                        format!("{}:", "-".repeat(widths[c] - 1))
                    } else {
                        "-".repeat(widths[c])
                    }
                })
                .collect(),
        ));
        for row in &cells {
            out.push_str(&line(
                (0..columns).map(|c| pad(row.get(c).map_or("", String::as_str), c)).collect(),
            ));
        }
        out
    }

    pub fn csv(&self) -> String {
        let mut out = Vec::new();
        self.write_csv(&mut out).expect("writing to memory does not fail");
        String::from_utf8(out).expect("CSV is UTF-8")
    }

    fn write_csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_header(out, &self.header)?;
        for row in &self.rows {
            write_row(out, &row.iter().map(Value::cell).collect::<Vec<_>>())?;
        }
        Ok(())
    }

    /// Saves the table as CSV at [`output_path`]`(store, name)`; returns the path.
    pub fn save_next_to(&self, store: &Path) -> io::Result<PathBuf> {
        let path = output_path(store, &self.name, "csv");
        write_atomic(&path, self.csv().as_bytes())?;
        Ok(path)
    }
}

/// `runs/quick.sqlite`, `sensitivity-success-rate`, `csv` →
/// `runs/quick.sensitivity-success-rate.csv`.
pub fn output_path(store: &Path, name: &str, extension: &str) -> PathBuf {
    let stem = store.file_stem().map_or("store".into(), |s| s.to_string_lossy().into_owned());
    store.with_file_name(format!("{stem}.{name}.{extension}"))
}

/// Writes `contents` to `path.partial`, syncs it and renames it to `path`:
/// a reader never sees half a file, and a crash leaves the old one.
pub fn write_atomic(path: &Path, contents: &[u8]) -> io::Result<()> {
    let partial = PathBuf::from(format!("{}.partial", path.display()));
    let mut file = std::fs::File::create(&partial)?;
    file.write_all(contents)?;
    file.sync_all()?;
    std::fs::rename(&partial, path)
}

/// A file-name-safe form of a label: `slope=2` → `slope_2`.
pub fn file_safe(label: &str) -> String {
    label
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') { c } else { '_' })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_values_keep_two_significant_digits() {
        assert_eq!(rounded(0.1193, 4), "0.1193");
        assert_eq!(rounded(12.5, 1), "12.5");
        assert_eq!(rounded(0.00027, 3), "0.00027");
        assert_eq!(rounded(-0.005, 3), "-0.0050");
        assert_eq!(rounded(0.0, 3), "0.000");
        assert_eq!(rounded(3e-9, 4), "3.0e-9");
        assert_eq!(rounded(f64::NAN, 2), "NaN");
    }

    fn table() -> Table {
        let mut table =
            Table::new("demo", "A demo", vec!["front".into(), "slope=0".into(), "avg".into()]);
        table.rows.push(vec![Value::text("slope=0"), Value::Real(87.5, 1), Value::Empty]);
        table.rows.push(vec![Value::text("a|b"), Value::Int(3), Value::Real(0.123456789, 3)]);
        table
    }

    #[test]
    fn markdown_rounds_and_aligns_while_csv_keeps_every_digit() {
        let table = table();
        assert_eq!(
            table.markdown(),
            "| front   | slope=0 |   avg |\n\
             | ------- | ------: | ----: |\n\
             | slope=0 |    87.5 |       |\n\
             | a\\|b    |       3 | 0.123 |\n"
        );
        assert_eq!(table.csv(), "front,slope=0,avg\nslope=0,87.5,\na|b,3,0.123456789\n");
    }

    #[test]
    fn files_go_next_to_the_store_and_are_replaced_whole() {
        let dir = std::env::temp_dir().join(format!("pipeline-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let store = dir.join("quick.sqlite");
        assert_eq!(output_path(&store, "demo", "csv"), dir.join("quick.demo.csv"));
        let path = table().save_next_to(&store).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), table().csv());
        assert!(!dir.join("quick.demo.csv.partial").exists());
        assert_eq!(file_safe("slope=2,friction=0.5"), "slope_2_friction_0.5");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
