//! Controller parameters from files and `NAME=VALUE` overrides.

use std::collections::BTreeMap;
use std::path::Path;

use control::{ControllerKind, builtin_params, file_params};

use crate::CliError;
use crate::error::usage;

/// The full parameter vector: a file (or the built-in set for this
/// controller and robot), then the overrides.
pub fn load_params(
    kind: &dyn ControllerKind,
    robot: &str,
    file: Option<&Path>,
    overrides: &[String],
) -> Result<Vec<f64>, CliError> {
    let (source, text) = match file {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| usage(format!("cannot read {}: {e}", path.display())))?;
            (path.display().to_string(), text)
        }
        None => {
            let text = builtin_params(kind.name(), robot).ok_or_else(|| {
                usage(format!("no built-in parameters for controller `{}` on robot `{robot}`; give --params FILE", kind.name()))
            })?;
            (format!("(built-in {}-{robot}-default.toml)", kind.name()), text.to_string())
        }
    };
    let mut values = BTreeMap::new();
    for assignment in overrides {
        let (name, value) = parse_assignment(assignment, "--param")?;
        values.insert(name, value);
    }
    file_params(kind, &text, &values).map_err(|e| usage(format!("{source}: {e}")))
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
