//! Controller parameters from files and `NAME=VALUE` overrides.

use std::path::Path;

use control::ControllerKind;
use sim::{ParamSource, Robot};

use crate::CliError;
use crate::error::usage;

/// The full parameter vector and where it came from: `file` (else the
/// robot's default for this controller: its joint map's file, a built-in
/// robot's shipped one, or values derived from its body), then the
/// `--param` overrides.
pub fn load_params(
    robot: &Robot,
    kind: &dyn ControllerKind,
    file: Option<&Path>,
    overrides: &[String],
) -> Result<(ParamSource, Vec<f64>), CliError> {
    let overrides = overrides
        .iter()
        .map(|assignment| parse_assignment(assignment, "--param"))
        .collect::<Result<Vec<_>, _>>()?;
    robot.load_params(kind, file, &overrides).map_err(usage)
}

/// Parses `NAME=VALUE` with a finite number.
pub fn parse_assignment(text: &str, flag: &str) -> Result<(String, f64), CliError> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| usage(format!("{flag} {text}: expected NAME=VALUE, e.g. {flag} slope=4")))?;
    let number: f64 = value
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| usage(format!("{flag} {text}: `{value}` is not a number")))?;
    Ok((name.trim().to_string(), number))
}
