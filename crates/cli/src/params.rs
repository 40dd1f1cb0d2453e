//! Controller parameters from files and `NAME=VALUE` overrides.

use std::path::Path;

use control::{ControllerKind, parse_param_file, resolve_params};

use crate::CliError;
use crate::error::usage;

/// Parameter sets shipped with gaitlab: (controller, robot, file text).
const BUILT_IN: &[(&str, &str, &str)] = &[
    ("cpg", "darwin", include_str!("../../../params/cpg-darwin-default.toml")),
    ("zmp", "icub", include_str!("../../../params/zmp-icub-default.toml")),
    ("zmp_fb", "icub", include_str!("../../../params/zmp_fb-icub-default.toml")),
    ("wbc", "icub", include_str!("../../../params/wbc-icub-default.toml")),
    ("wbc", "manikin", include_str!("../../../params/wbc-manikin-default.toml")),
];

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
            let (_, _, text) = BUILT_IN.iter().find(|(c, r, _)| *c == kind.name() && *r == robot).ok_or_else(|| {
                usage(format!("no built-in parameters for controller `{}` on robot `{robot}`; give --params FILE", kind.name()))
            })?;
            (format!("(built-in {}-{robot}-default.toml)", kind.name()), text.to_string())
        }
    };
    let (controller, mut values) =
        parse_param_file(&text).map_err(|e| usage(format!("{source}: {e}")))?;
    if controller != kind.name() {
        return Err(usage(format!(
            "{source}: parameters are for controller `{controller}`, not `{}`",
            kind.name()
        )));
    }
    for assignment in overrides {
        let (name, value) = parse_assignment(assignment, "--param")?;
        values.insert(name, value);
    }
    resolve_params(kind.params(), &values).map_err(|e| usage(format!("{source}: {e}")))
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
