//! Open parameters: their specification, parameter files, and validation.
//!
//! A parameter file names its controller and gives every open parameter by id:
//!
//! ```toml
//! controller = "cpg"
//! [params]
//! alpha = 3.0
//! period = 0.5
//! ```
//!
//! Parsing ([`parse_param_file`]) only checks the file's shape; checking the
//! values against a controller's table ([`resolve_params`]) is separate, so
//! the caller can look the controller up by the name the file gives.

use std::collections::BTreeMap;

/// One open parameter of a controller, with the range the optimizer searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// Stable snake_case id used in parameter files and result tables.
    pub id: &'static str,
    /// Position in the thesis's table (1-based), kept for cross-reference.
    pub thesis_index: usize,
    /// The thesis's symbol, e.g. `A_flexion,hip`.
    pub symbol: &'static str,
    /// Unit of the value as written in files (e.g. `deg`, `s`, `1/s`, `rad`).
    pub unit: &'static str,
    /// Smallest allowed value (inclusive).
    pub min: f64,
    /// Largest allowed value (inclusive).
    pub max: f64,
    /// What the parameter does.
    pub doc: &'static str,
}

impl ParamSpec {
    /// A parameter table entry (`const`, for controllers' static tables).
    pub const fn new(
        id: &'static str,
        thesis_index: usize,
        symbol: &'static str,
        unit: &'static str,
        min: f64,
        max: f64,
        doc: &'static str,
    ) -> ParamSpec {
        ParamSpec { id, thesis_index, symbol, unit, min, max, doc }
    }
}

impl ParamSpec {
    /// Whether `value` lies in the range (NaN never does).
    pub fn contains(&self, value: f64) -> bool {
        (self.min..=self.max).contains(&value)
    }

    /// Whether a controller can be built with `value`: finite, and of the
    /// sign of the range (positive where the range is, not negative where it
    /// starts at 0). The range itself is what the optimizer searches, which
    /// the simulator scales to each robot's body ([`crate::defaults`]), so a
    /// controller does not refuse values outside this table.
    pub fn admits(&self, value: f64) -> bool {
        value.is_finite() && (self.min < 0.0 || value >= 0.0) && (self.min <= 0.0 || value > 0.0)
    }

    /// A copy with the range `[min, max]`.
    pub fn with_range(&self, min: f64, max: f64) -> ParamSpec {
        ParamSpec { min, max, ..*self }
    }

    /// The range as written in messages, e.g. `0.1..=1.5 s`.
    fn range_text(&self) -> String {
        let range = format!("{:?}..={:?}", self.min, self.max);
        if self.unit.is_empty() { range } else { format!("{range} {}", self.unit) }
    }
}

/// Why a parameter file or a set of values was rejected. The caller adds the
/// file path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    #[error("invalid TOML at line {line}: {message}")]
    Syntax { line: usize, message: String },
    #[error("unknown key `{key}`; allowed: controller, params")]
    UnknownKey { key: String },
    #[error("missing `controller = \"<name>\"`")]
    MissingController,
    #[error("`controller` must be a string, found {found}")]
    ControllerNotString { found: &'static str },
    #[error("missing `[params]` table")]
    MissingParams,
    #[error("`params` must be a table, found {found}")]
    ParamsNotTable { found: &'static str },
    #[error("parameter `{id}` must be a number, found {found}")]
    NotANumber { id: String, found: &'static str },
    #[error("unknown parameter `{id}`; allowed: {allowed}")]
    UnknownParameter { id: String, allowed: String },
    #[error("missing parameters: {}", ids.join(", "))]
    Missing { ids: Vec<String> },
    #[error("parameter `{id}` = {value:?} is outside its range {range}")]
    OutOfRange { id: String, value: f64, range: String },
}

/// A parameter file: `controller = "cpg"` then a `[params]` table of
/// id = number (unknown top-level keys are errors). Returns the controller
/// name and the named values; integers are accepted as numbers.
pub fn parse_param_file(text: &str) -> Result<(String, BTreeMap<String, f64>), ParamError> {
    let table: toml::Table = text.parse().map_err(|error: toml::de::Error| ParamError::Syntax {
        line: error.span().map_or(1, |span| line_of(text, span.start)),
        message: error.message().to_owned(),
    })?;
    if let Some(key) = table.keys().find(|key| !matches!(key.as_str(), "controller" | "params")) {
        return Err(ParamError::UnknownKey { key: key.clone() });
    }
    let controller = match table.get("controller") {
        None => return Err(ParamError::MissingController),
        Some(toml::Value::String(name)) => name.clone(),
        Some(other) => return Err(ParamError::ControllerNotString { found: other.type_str() }),
    };
    let params = match table.get("params") {
        None => return Err(ParamError::MissingParams),
        Some(toml::Value::Table(params)) => params,
        Some(other) => return Err(ParamError::ParamsNotTable { found: other.type_str() }),
    };
    let values = params
        .iter()
        .map(|(id, value)| match value {
            toml::Value::Float(number) => Ok((id.clone(), *number)),
            // Whole-degree values are naturally written without a point.
            toml::Value::Integer(number) => Ok((id.clone(), *number as f64)),
            other => Err(ParamError::NotANumber { id: id.clone(), found: other.type_str() }),
        })
        .collect::<Result<_, _>>()?;
    Ok((controller, values))
}

/// Full value vector in spec order from named values; every spec must be
/// given exactly once and lie in its range.
pub fn resolve_params(
    specs: &[ParamSpec],
    values: &BTreeMap<String, f64>,
) -> Result<Vec<f64>, ParamError> {
    if let Some(id) = values.keys().find(|id| !specs.iter().any(|spec| spec.id == id.as_str())) {
        let allowed = specs.iter().map(|spec| spec.id).collect::<Vec<_>>().join(", ");
        return Err(ParamError::UnknownParameter { id: id.clone(), allowed });
    }
    let missing: Vec<String> = specs
        .iter()
        .filter(|spec| !values.contains_key(spec.id))
        .map(|spec| spec.id.to_owned())
        .collect();
    if !missing.is_empty() {
        return Err(ParamError::Missing { ids: missing });
    }
    specs
        .iter()
        .map(|spec| {
            let value = values[spec.id];
            if spec.contains(value) {
                Ok(value)
            } else {
                Err(ParamError::OutOfRange {
                    id: spec.id.to_owned(),
                    value,
                    range: spec.range_text(),
                })
            }
        })
        .collect()
}

/// 1-based line of byte offset `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&byte| byte == b'\n').count() + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPECS: [ParamSpec; 2] = [
        ParamSpec {
            id: "alpha",
            thesis_index: 1,
            symbol: "α",
            unit: "1/s",
            min: 0.01,
            max: 10.0,
            doc: "",
        },
        ParamSpec {
            id: "period",
            thesis_index: 2,
            symbol: "T",
            unit: "s",
            min: 0.1,
            max: 1.5,
            doc: "",
        },
    ];

    fn named(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
        pairs.iter().map(|&(id, value)| (id.to_owned(), value)).collect()
    }

    #[test]
    fn parses_controller_and_numbers_including_integers() {
        let (name, values) =
            parse_param_file("# c\ncontroller = \"cpg\"\n[params]\nalpha = 2\nperiod = 0.5\n")
                .unwrap();
        assert_eq!(name, "cpg");
        assert_eq!(values, named(&[("alpha", 2.0), ("period", 0.5)]));
    }

    #[test]
    fn syntax_errors_give_the_line() {
        let error = parse_param_file("controller = \"cpg\"\n[params]\nalpha = = 2\n").unwrap_err();
        assert!(matches!(error, ParamError::Syntax { line: 3, .. }), "{error:?}");
        assert!(error.to_string().starts_with("invalid TOML at line 3: "), "{error}");
    }

    #[test]
    fn shape_errors_name_the_key() {
        let cases = [
            (
                "controller = \"cpg\"\nspeed = 1\n[params]\n",
                "unknown key `speed`; allowed: controller, params",
            ),
            ("[params]\nalpha = 1\n", "missing `controller = \"<name>\"`"),
            ("controller = 3\n[params]\n", "`controller` must be a string, found integer"),
            ("controller = \"cpg\"\n", "missing `[params]` table"),
            ("controller = \"cpg\"\nparams = 1\n", "`params` must be a table, found integer"),
            (
                "controller = \"cpg\"\n[params]\nalpha = \"fast\"\n",
                "parameter `alpha` must be a number, found string",
            ),
        ];
        for (text, message) in cases {
            assert_eq!(parse_param_file(text).unwrap_err().to_string(), message, "for {text:?}");
        }
    }

    #[test]
    fn resolves_in_spec_order() {
        let values = named(&[("period", 0.5), ("alpha", 3.0)]);
        assert_eq!(resolve_params(&SPECS, &values).unwrap(), vec![3.0, 0.5]);
        // Range ends are inclusive.
        let values = named(&[("period", 1.5), ("alpha", 0.01)]);
        assert_eq!(resolve_params(&SPECS, &values).unwrap(), vec![0.01, 1.5]);
    }

    #[test]
    fn unknown_parameter_lists_the_allowed_ids() {
        let error =
            resolve_params(&SPECS, &named(&[("alpha", 1.0), ("period", 0.5), ("foo", 1.0)]))
                .unwrap_err();
        assert_eq!(error.to_string(), "unknown parameter `foo`; allowed: alpha, period");
    }

    #[test]
    fn missing_parameters_are_all_named() {
        let error = resolve_params(&SPECS, &BTreeMap::new()).unwrap_err();
        assert_eq!(error.to_string(), "missing parameters: alpha, period");
    }

    #[test]
    fn out_of_range_names_value_and_range() {
        let error = resolve_params(&SPECS, &named(&[("alpha", 1.0), ("period", 3.0)])).unwrap_err();
        assert_eq!(error.to_string(), "parameter `period` = 3.0 is outside its range 0.1..=1.5 s");
        let error =
            resolve_params(&SPECS, &named(&[("alpha", f64::NAN), ("period", 1.0)])).unwrap_err();
        assert_eq!(
            error.to_string(),
            "parameter `alpha` = NaN is outside its range 0.01..=10.0 1/s"
        );
    }
}
