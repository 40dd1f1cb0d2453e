//! Validation of a config's `[backend]` section with `kind = "external"`:
//! the command, its options, and the declared parameters, features and
//! context variables. Problems are collected (never the first only), like
//! the rest of the config's validation.
//!
//! A declared backend also replaces the built-in vocabulary for the rest of
//! the config: `params.tune`, `objectives`, `[context]` and `front.min` are
//! checked against what it declares, not against MuJoCo's.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use evaluate::external::spec::{
    DEFAULT_CONTROLLER, DEFAULT_RETRIES, DEFAULT_ROBOT, DEFAULT_STARTUP_TIMEOUT, DeclaredFeature,
    DeclaredVariable, ExternalBackend, default_timeout,
};
use features::FeatureInfo;

use super::raw::{BackendKind, RawBackend, RawConfig, RawDeclaredContext, RawDeclaredParameter};
use super::{ContextVariable, Problem, Vocabulary};

/// The longest a worker may take for a trial or to start, s: a longer wait
/// is a typo (and more than a wait can be told to last).
const MAX_TIMEOUT: f64 = 86_400.0;
/// Most parameters, features or context variables a backend declares (each
/// is a column of every trial's rows).
const MAX_DECLARED: usize = 1_000;
/// Retries beyond this are a typo, not a policy (each may wait a timeout).
const MAX_RETRIES: u32 = 10;

/// What an external `[backend]` brings to the config's validation.
pub(crate) struct Declared {
    /// None when a problem was found.
    pub backend: Option<ExternalBackend>,
    /// The declared names (those that are valid), for the rest of the config.
    pub vocabulary: Vocabulary,
    pub catalog: &'static [FeatureInfo],
    pub controller: String,
}

/// The caller's problem list (the whole config's).
struct Problems<'a>(&'a mut Vec<Problem>);

impl Problems<'_> {
    fn add(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.0.push(Problem { field: field.into(), message: message.into() });
    }
}

/// The external backend of `raw`, or None when the trials run in MuJoCo
/// (no `[backend]`, or `kind = "mujoco"`, where external-only fields are
/// problems). Problems are added to `found`.
pub(crate) fn declare(
    raw: &RawConfig,
    folder: &Path,
    found: &mut Vec<Problem>,
) -> Option<Declared> {
    let backend = raw.backend.as_ref()?;
    if backend.kind == BackendKind::Mujoco {
        found.extend(mujoco_problems(backend));
        return None;
    }
    let before = found.len();
    let mut problems = Problems(found);
    if raw.joint_map.is_some() {
        problems.add(
            "joint_map",
            "only for MuJoCo robots; an external worker owns its robot (remove joint_map)",
        );
    }
    if raw.trial.control_period.is_some() {
        problems.add(
            "trial.control_period",
            "only for the MuJoCo backend; an external worker keeps its own control period",
        );
    }
    let cwd = cwd(backend, folder, &mut problems);
    let command = cwd.as_ref().and_then(|cwd| command(backend, cwd, &mut problems));
    for key in backend.env.keys().filter(|key| key.is_empty() || key.contains(['=', '\0'])) {
        problems.add("backend.env", format!("`{key}` is not an environment variable name"));
    }
    let seconds = |field: &str, value: Option<f64>, default: f64, problems: &mut Problems| {
        let value = value.unwrap_or(default);
        if !(value.is_finite() && value > 0.0 && value <= MAX_TIMEOUT) {
            problems.add(
                field,
                format!(
                    "{value:?} must be a positive number of seconds, at most {MAX_TIMEOUT} (a day)"
                ),
            );
        }
        value
    };
    let timeout = seconds(
        "backend.timeout",
        backend.timeout,
        default_timeout(raw.trial.duration.max(0.0)),
        &mut problems,
    );
    let startup_timeout = seconds(
        "backend.startup_timeout",
        backend.startup_timeout,
        DEFAULT_STARTUP_TIMEOUT,
        &mut problems,
    );
    let retries = backend.retries.unwrap_or(DEFAULT_RETRIES);
    if retries > MAX_RETRIES {
        problems.add("backend.retries", format!("{retries} is more than {MAX_RETRIES}"));
    }
    for (field, declared) in [
        ("backend.parameters", backend.parameters.len()),
        ("backend.features", backend.features.len()),
        ("backend.contexts", backend.contexts.len()),
    ] {
        if declared > MAX_DECLARED {
            problems.add(field, format!("{declared} declared; at most {MAX_DECLARED}"));
        }
    }
    let parameters = variables(
        "backend.parameters",
        &backend.parameters.iter().map(RawVariable::from).collect::<Vec<_>>(),
        &mut problems,
    );
    let contexts = variables(
        "backend.contexts",
        &backend.contexts.iter().map(RawVariable::from).collect::<Vec<_>>(),
        &mut problems,
    );
    let features = declared_features(backend, &mut problems);

    let controller = raw.controller.clone().unwrap_or_else(|| DEFAULT_CONTROLLER.to_owned());
    let valid = ExternalBackend {
        robot: raw.robot.clone().unwrap_or_else(|| DEFAULT_ROBOT.to_owned()),
        controller: controller.clone(),
        command: command.unwrap_or_default(),
        cwd: cwd.unwrap_or_default(),
        env: backend.env.clone(),
        timeout,
        startup_timeout,
        retries,
        parameters,
        features,
        contexts,
    };
    let vocabulary = Vocabulary {
        robots: Vec::new(),
        contexts: valid.context_variables().iter().map(ContextVariable::from).collect(),
        controllers: vec![valid.controller_kind()],
        models: None,
    };
    let catalog = valid.catalog();
    Some(Declared {
        backend: (problems.0.len() == before).then_some(valid),
        vocabulary,
        catalog,
        controller,
    })
}

/// Fields that mean nothing to the MuJoCo backend.
fn mujoco_problems(backend: &RawBackend) -> Vec<Problem> {
    let given = [
        ("command", backend.command.is_some()),
        ("cwd", backend.cwd.is_some()),
        ("env", !backend.env.is_empty()),
        ("timeout", backend.timeout.is_some()),
        ("startup_timeout", backend.startup_timeout.is_some()),
        ("retries", backend.retries.is_some()),
        ("parameters", !backend.parameters.is_empty()),
        ("features", !backend.features.is_empty()),
        ("contexts", !backend.contexts.is_empty()),
    ];
    given
        .iter()
        .filter(|(_, given)| *given)
        .map(|(field, _)| Problem {
            field: format!("backend.{field}"),
            message: "only for kind = \"external\" (the MuJoCo backend knows its own)".to_owned(),
        })
        .collect()
}

fn cwd(backend: &RawBackend, folder: &Path, problems: &mut Problems) -> Option<PathBuf> {
    let cwd = folder.join(backend.cwd.as_deref().unwrap_or("."));
    match cwd.canonicalize() {
        // Absolute, so that resuming from another directory is the same experiment.
        Ok(absolute) if absolute.is_dir() => Some(absolute),
        _ => {
            problems.add(
                "backend.cwd",
                format!(
                    "{} is not a folder (relative paths start at the config's folder)",
                    cwd.display()
                ),
            );
            None
        }
    }
}

/// The command with its program checked: a path (relative to `cwd`) must
/// be an executable file; a bare name must be found on PATH.
fn command(backend: &RawBackend, cwd: &Path, problems: &mut Problems) -> Option<Vec<String>> {
    let Some(command) = &backend.command else {
        problems.add(
            "backend.command",
            "required: the worker's program and arguments, e.g. [\"python3\", \"worker.py\"]",
        );
        return None;
    };
    let Some(program) = command.first().filter(|p| !p.is_empty()) else {
        problems.add("backend.command", "is empty; give the program first, then its arguments");
        return None;
    };
    let mut command = command.clone();
    if program.contains('/') {
        let path = cwd.join(program);
        if !is_executable(&path) {
            problems.add(
                "backend.command",
                format!(
                    "{} is not an executable file (relative to backend.cwd {})",
                    path.display(),
                    cwd.display()
                ),
            );
            return None;
        }
        command[0] = path.canonicalize().unwrap_or(path).display().to_string();
    } else {
        let search = backend
            .env
            .get("PATH")
            .cloned()
            .or_else(|| std::env::var("PATH").ok())
            .unwrap_or_default();
        if !std::env::split_paths(&search).any(|folder| is_executable(&folder.join(program))) {
            problems.add("backend.command", format!("program `{program}` is not on PATH; give its path (e.g. \"./{program}\") or install it"));
            return None;
        }
    }
    Some(command)
}

fn is_executable(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        path.metadata().is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    }
    #[cfg(not(unix))]
    {
        path.is_file()
    }
}

/// Names become JSON keys, store values and CSV columns: keep them plain.
fn is_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn name_problem(
    field: &str,
    name: &str,
    seen: &mut BTreeSet<String>,
    problems: &mut Problems,
) -> bool {
    if !is_name(name) {
        problems.add(field, format!("`{name}` is not a name: use letters, digits and _, starting with a letter (e.g. hip_gain)"));
    } else if !seen.insert(name.to_owned()) {
        problems.add(field, format!("`{name}` is declared twice"));
    } else {
        return false;
    }
    true
}

/// A parameter or context variable as written.
struct RawVariable<'a> {
    name: &'a str,
    unit: &'a str,
    min: f64,
    max: f64,
}

impl<'a> From<&'a RawDeclaredParameter> for RawVariable<'a> {
    fn from(raw: &'a RawDeclaredParameter) -> Self {
        RawVariable { name: &raw.name, unit: &raw.unit, min: raw.min, max: raw.max }
    }
}

impl<'a> From<&'a RawDeclaredContext> for RawVariable<'a> {
    fn from(raw: &'a RawDeclaredContext) -> Self {
        RawVariable { name: &raw.name, unit: &raw.unit, min: raw.min, max: raw.max }
    }
}

/// The valid declarations of `field`, in order; problems for the others.
fn variables(field: &str, raw: &[RawVariable], problems: &mut Problems) -> Vec<DeclaredVariable> {
    if raw.is_empty() {
        problems.add(field, "is empty; declare at least one, e.g. { name = \"gain\", min = 0.0, max = 2.0, unit = \"1\" }");
    }
    let mut seen = BTreeSet::new();
    let mut valid = Vec::new();
    for (index, variable) in raw.iter().enumerate() {
        let entry = format!("{field}[{index}]");
        if name_problem(&entry, variable.name, &mut seen, problems) {
            continue;
        }
        let (min, max) = (variable.min, variable.max);
        if !(min.is_finite() && max.is_finite()) || min >= max {
            problems.add(
                entry,
                format!(
                    "`{}`: min {min:?}, max {max:?} must be finite with min < max",
                    variable.name
                ),
            );
            continue;
        }
        valid.push(DeclaredVariable {
            name: variable.name.to_owned(),
            unit: variable.unit.to_owned(),
            min,
            max,
        });
    }
    valid
}

fn declared_features(backend: &RawBackend, problems: &mut Problems) -> Vec<DeclaredFeature> {
    if backend.features.is_empty() {
        problems.add("backend.features", "is empty; declare at least one, e.g. { name = \"v_mean\", unit = \"m/s\", direction = \"maximize\" }");
    }
    let mut seen = BTreeSet::new();
    let mut valid = Vec::new();
    for (index, feature) in backend.features.iter().enumerate() {
        if !name_problem(&format!("backend.features[{index}]"), &feature.name, &mut seen, problems)
        {
            valid.push(DeclaredFeature {
                name: feature.name.clone(),
                unit: feature.unit.clone(),
                direction: feature.direction,
            });
        }
    }
    valid
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_plain_identifiers() {
        assert!(is_name("v_mean") && is_name("_x") && is_name("hip2"));
        assert!(!is_name("") && !is_name("2x") && !is_name("hip gain") && !is_name("a-b"));
    }
}
