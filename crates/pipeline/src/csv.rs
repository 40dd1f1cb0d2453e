//! Minimal RFC 4180 CSV writing (fields quoted only when they need it).

use std::io::{self, Write};

/// One CSV cell.
pub enum Cell {
    Null,
    Int(i64),
    Real(f64),
    Bool(bool),
    Text(String),
}

impl Cell {
    pub fn real(value: Option<f64>) -> Cell {
        value.map_or(Cell::Null, Cell::Real)
    }

    pub fn text(value: Option<String>) -> Cell {
        value.map_or(Cell::Null, Cell::Text)
    }

    fn render(&self) -> String {
        match self {
            Cell::Null => String::new(),
            Cell::Int(v) => v.to_string(),
            // `{:?}` is the shortest text that reads back to the same f64.
            Cell::Real(v) => format!("{v:?}"),
            Cell::Bool(v) => v.to_string(),
            Cell::Text(v) => quote(v),
        }
    }
}

fn quote(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

pub fn write_header(out: &mut dyn Write, names: &[String]) -> io::Result<()> {
    let line: Vec<String> = names.iter().map(|n| quote(n)).collect();
    writeln!(out, "{}", line.join(","))
}

pub fn write_row(out: &mut dyn Write, cells: &[Cell]) -> io::Result<()> {
    let line: Vec<String> = cells.iter().map(Cell::render).collect();
    writeln!(out, "{}", line.join(","))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotes_only_what_needs_it_and_leaves_nulls_empty() {
        let mut out = Vec::new();
        write_header(&mut out, &["a".into(), "b,c".into()]).unwrap();
        let row = [
            Cell::Null,
            Cell::Int(-3),
            Cell::Real(0.1),
            Cell::Real(1.0),
            Cell::Bool(true),
            Cell::Text("say \"hi\",\nbye".into()),
        ];
        write_row(&mut out, &row).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "a,\"b,c\"\n,-3,0.1,1.0,true,\"say \"\"hi\"\",\nbye\"\n"
        );
    }
}
