//! What an external backend is, once validated: the worker command and the
//! names gaitlab cannot introspect (parameters, features, context
//! variables), as the config declared them.
//!
//! The rest of gaitlab speaks in `&'static` tables (a controller's
//! [`ParamSpec`]s, the feature catalog, the context vocabulary), because the
//! built-in ones are compiled in. A declared backend lives as long as the
//! command that loaded it, so its tables are leaked once per load to give
//! them that same lifetime.

use std::collections::BTreeMap;
use std::path::PathBuf;

use control::{Body, Controller, ControllerKind, ParamSpec, Role};
use features::{Direction, FeatureInfo};
use serde::{Deserialize, Serialize};

/// The controller name of an external backend whose config names none.
pub const DEFAULT_CONTROLLER: &str = "external";
/// The robot label of an external backend whose config names none.
pub const DEFAULT_ROBOT: &str = "external";
/// Attempts after the first one when a worker crashes, hangs or answers garbage.
pub const DEFAULT_RETRIES: u32 = 2;
/// Seconds a worker may take to start and answer the handshake (a
/// simulator with a GUI or a GPU can take long to come up).
pub const DEFAULT_STARTUP_TIMEOUT: f64 = 60.0;

/// Seconds a trial of `duration` seconds may take by default: generous, so
/// that only a hung worker reaches it (a physical robot needs resetting).
pub fn default_timeout(duration: f64) -> f64 {
    60.0 + 10.0 * duration
}

/// A declared parameter or context variable: a name and its inclusive range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeclaredVariable {
    pub name: String,
    pub unit: String,
    pub min: f64,
    pub max: f64,
}

/// A declared feature and whether larger or smaller values are better.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeclaredFeature {
    pub name: String,
    pub unit: String,
    pub direction: Direction,
}

/// A validated external backend. Everything here can change a trial's
/// outcome (the timeout and retries decide when a trial fails), so all of
/// it is part of the experiment's canonical form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExternalBackend {
    /// A label for people (the worker owns the robot).
    pub robot: String,
    /// The worker's controller, as base parameter files name it.
    pub controller: String,
    /// Program and arguments; a program given as a path is absolute.
    pub command: Vec<String>,
    /// The workers' working directory (absolute).
    pub cwd: PathBuf,
    /// Variables added to the inherited environment.
    pub env: BTreeMap<String, String>,
    /// Seconds per trial attempt.
    pub timeout: f64,
    /// Seconds to start and answer the handshake.
    pub startup_timeout: f64,
    /// Attempts after the first one (worker faults only).
    pub retries: u32,
    /// In table order: full parameter vectors follow it.
    pub parameters: Vec<DeclaredVariable>,
    pub features: Vec<DeclaredFeature>,
    pub contexts: Vec<DeclaredVariable>,
}

fn leak(text: &str) -> &'static str {
    Box::leak(text.to_owned().into_boxed_str())
}

impl ExternalBackend {
    pub fn feature_names(&self) -> Vec<&str> {
        self.features.iter().map(|f| f.name.as_str()).collect()
    }

    pub fn parameter_names(&self) -> Vec<&str> {
        self.parameters.iter().map(|p| p.name.as_str()).collect()
    }

    /// Whether the worker can run `context`: every variable declared, every
    /// value in its declared range.
    pub fn check_context(&self, context: &features::Context) -> Result<(), String> {
        for (name, &value) in context {
            let Some(variable) = self.contexts.iter().find(|c| &c.name == name) else {
                let declared =
                    self.contexts.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ");
                return Err(format!(
                    "context variable `{name}` is not declared by the external backend; declared: {declared}"
                ));
            };
            if !(variable.min..=variable.max).contains(&value) {
                return Err(format!(
                    "context {name} = {} is outside its declared range [{}, {}] {}",
                    features::number(value),
                    variable.min,
                    variable.max,
                    variable.unit
                ));
            }
        }
        Ok(())
    }

    /// The command line as one string, for messages.
    pub fn command_line(&self) -> String {
        self.command.join(" ")
    }

    /// The declared parameters as a controller kind (its table), so that
    /// parameter spaces, base parameter files and the store work unchanged.
    pub fn controller_kind(&self) -> &'static dyn ControllerKind {
        let params: Vec<ParamSpec> = self
            .parameters
            .iter()
            .enumerate()
            .map(|(index, p)| {
                let name = leak(&p.name);
                ParamSpec {
                    id: name,
                    thesis_index: index + 1,
                    symbol: name,
                    unit: leak(&p.unit),
                    min: p.min,
                    max: p.max,
                    doc: "",
                }
            })
            .collect();
        Box::leak(Box::new(DeclaredController {
            name: leak(&self.controller),
            params: Box::leak(params.into_boxed_slice()),
        }))
    }

    /// The declared features as a feature catalog.
    pub fn catalog(&self) -> &'static [FeatureInfo] {
        let infos: Vec<FeatureInfo> = self
            .features
            .iter()
            .map(|f| FeatureInfo {
                name: leak(&f.name),
                unit: leak(&f.unit),
                direction: f.direction,
                doc: "declared by the external backend",
            })
            .collect();
        Box::leak(infos.into_boxed_slice())
    }

    /// The declared context variables, as the simulator's are described.
    pub fn context_variables(&self) -> Vec<sim::ContextVariable> {
        self.contexts
            .iter()
            .map(|c| sim::ContextVariable {
                name: leak(&c.name),
                unit: leak(&c.unit),
                min: c.min,
                max: c.max,
                doc: "declared by the external backend",
            })
            .collect()
    }
}

/// The parameter table of an external controller. It is never built here:
/// the controller runs inside the worker process.
struct DeclaredController {
    name: &'static str,
    params: &'static [ParamSpec],
}

impl ControllerKind for DeclaredController {
    fn name(&self) -> &'static str {
        self.name
    }
    fn roles(&self) -> &'static [Role] {
        &[]
    }
    fn params(&self) -> &'static [ParamSpec] {
        self.params
    }
    fn build(&self, _values: &[f64], _control_period: f64, _body: &Body) -> Box<dyn Controller> {
        unreachable!("controller `{}` runs in the external worker, never in gaitlab", self.name)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small backend for unit tests.
    pub(crate) fn backend() -> ExternalBackend {
        let variable = |name: &str, unit: &str, min, max| DeclaredVariable {
            name: name.into(),
            unit: unit.into(),
            min,
            max,
        };
        ExternalBackend {
            robot: "bench".into(),
            controller: "cat".into(),
            command: vec!["cat".into()],
            cwd: PathBuf::from("."),
            env: BTreeMap::new(),
            timeout: 1.0,
            startup_timeout: 1.0,
            retries: 1,
            parameters: vec![variable("gain", "1", 0.0, 2.0), variable("lean", "deg", -30.0, 30.0)],
            features: vec![
                DeclaredFeature {
                    name: "v_mean".into(),
                    unit: "m/s".into(),
                    direction: Direction::Maximize,
                },
                DeclaredFeature {
                    name: "effort".into(),
                    unit: "J".into(),
                    direction: Direction::Minimize,
                },
            ],
            contexts: vec![variable("slope", "deg", -10.0, 10.0)],
        }
    }

    #[test]
    fn declarations_become_static_tables_in_declared_order() {
        let backend = backend();
        let kind = backend.controller_kind();
        assert_eq!(kind.name(), "cat");
        let ids: Vec<_> = kind.params().iter().map(|p| (p.id, p.unit, p.min, p.max)).collect();
        assert_eq!(ids, [("gain", "1", 0.0, 2.0), ("lean", "deg", -30.0, 30.0)]);
        let catalog = backend.catalog();
        assert_eq!(catalog[1].name, "effort");
        assert_eq!(catalog[1].direction, Direction::Minimize);
        assert_eq!(backend.context_variables()[0].name, "slope");
        let context = |name: &str, value| features::Context::from([(name.to_owned(), value)]);
        assert_eq!(backend.check_context(&context("slope", 10.0)), Ok(()));
        assert!(
            backend
                .check_context(&context("slope", 11.0))
                .unwrap_err()
                .contains("outside its declared range [-10, 10] deg")
        );
        assert!(
            backend
                .check_context(&context("friction", 1.0))
                .unwrap_err()
                .contains("declared: slope")
        );
        // The canonical form reads back to the same backend.
        let json = serde_json::to_string(&backend).unwrap();
        assert_eq!(serde_json::from_str::<ExternalBackend>(&json).unwrap(), backend);
    }
}
