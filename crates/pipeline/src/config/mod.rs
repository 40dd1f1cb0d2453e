//! Experiment configs: TOML read with serde (`deny_unknown_fields`), then
//! validated as a whole before any work starts.
//!
//! Shape errors (TOML syntax, a misspelt key, a value of the wrong type) stop
//! the parser, so they are reported one at a time with their line; every
//! value error (unknown names, bad ranges, impossible settings) is collected
//! and reported at once.

mod backend;
pub(crate) mod raw;
mod validate;
mod vocabulary;

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use control::ControllerKind;
use evaluate::{RobotChoice, TrialSetup};
use features::Context;
use sim::TrialSettings;

use crate::objectives::Objective;
use crate::space::ParameterSpace;

pub use raw::{Preset, WarmStart};
pub use validate::{MIN_POPULATION, limits};
pub use vocabulary::{ContextVariable, LoadModel, Vocabulary};

/// A validated experiment: everything an exploration needs.
pub struct Experiment {
    /// The config file, as given.
    pub path: PathBuf,
    /// Its text, stored with the run.
    pub text: String,
    pub robot: RobotChoice,
    pub controller: &'static dyn ControllerKind,
    pub space: ParameterSpace,
    pub objectives: Vec<Objective>,
    pub contexts: Contexts,
    pub trial: TrialSettings,
    pub nsga2: moo::Settings,
    /// Whether a context starts from its explored neighbours' fronts.
    pub warm_start: WarmStart,
    pub front: FrontFilter,
    pub seed: u64,
    /// Worker threads asked for by the config (the CLI may override it); it
    /// never changes results.
    pub workers: Option<usize>,
}

/// The contexts θ of Θ_t, each explored by its own NSGA-II.
#[derive(Debug, Clone, PartialEq)]
pub struct Contexts {
    /// The variables every point sets, sorted.
    pub variables: Vec<String>,
    pub points: Vec<Context>,
}

/// Which final non-dominated individuals are stored as the context's front.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontFilter {
    pub successful_only: bool,
    /// Feature → smallest accepted penalized value (thesis: v_mean ≥ 0.0075 m/s).
    pub min: BTreeMap<String, f64>,
}

impl Experiment {
    /// Trials of one context: population × generations.
    pub fn trials_per_context(&self) -> usize {
        self.nsga2.population * self.nsga2.generations
    }

    pub fn controller_name(&self) -> &'static str {
        self.controller.name()
    }

    /// What its trials need.
    pub fn setup(&self) -> TrialSetup {
        TrialSetup {
            robot: self.robot.clone(),
            controller: self.controller,
            trial: self.trial,
            seed: self.seed,
        }
    }

    /// Loads its robot (once; every trial thread shares it) and checks that
    /// it fits the controller, the trial settings and every context, so that
    /// a mismatch is reported before any store is created.
    pub fn load_robot(&self) -> Result<sim::Robot, sim::SimError> {
        let robot = self.setup().load_robot()?;
        evaluate::backend::check_contexts(&robot, &self.contexts.points)?;
        Ok(robot)
    }

    /// What a new store records about this experiment.
    pub fn description(&self) -> store::RunDescription {
        let space = &self.space;
        let parameters = space
            .specs
            .iter()
            .zip(&space.base)
            .enumerate()
            .map(|(index, (spec, base))| {
                let gene = space.tuned.iter().position(|p| p.spec_index == index);
                let (min, max) =
                    gene.map_or((spec.min, spec.max), |g| (space.tuned[g].min, space.tuned[g].max));
                store::ParameterRow {
                    param_index: index as i64,
                    id: spec.id.to_owned(),
                    unit: spec.unit.to_owned(),
                    genome_index: gene.map(|g| g as i64),
                    min,
                    max,
                    base_value: *base,
                }
            })
            .collect();
        store::RunDescription {
            config_path: self.path.display().to_string(),
            config_text: self.text.clone(),
            canonical: self.canonical().to_string(),
            // TOML integers are i64, so a config's seed always fits.
            seed: self.seed as i64,
            contexts: self.contexts.points.clone(),
            parameters,
            objectives: self.objectives.iter().map(Objective::row).collect(),
        }
    }

    /// Everything that determines the results, as canonical JSON: two configs
    /// with the same canonical form produce identical stores (comments,
    /// formatting, the base file's path and `workers` do not matter, the base
    /// file's values do).
    pub fn canonical(&self) -> serde_json::Value {
        let robot = match &self.robot {
            RobotChoice::Builtin(name) => serde_json::json!(name),
            RobotChoice::File { robot, joint_map } => serde_json::json!({
                "file": robot.display().to_string(),
                "joint_map": joint_map.as_ref().map(|map| map.display().to_string()),
            }),
            RobotChoice::External(backend) => serde_json::json!({ "external": backend }),
        };
        let tuned: Vec<_> = self
            .space
            .tuned
            .iter()
            .map(|p| serde_json::json!({ "id": p.id, "min": p.min, "max": p.max }))
            .collect();
        let fixed: BTreeMap<_, _> = self
            .space
            .specs
            .iter()
            .zip(&self.space.base)
            .enumerate()
            .filter(|(index, _)| !self.space.is_tuned(*index))
            .map(|(_, (spec, value))| (spec.id, *value))
            .collect();
        let mut trial = serde_json::json!({
            "duration": self.trial.duration,
            "control_period": self.trial.control_period,
            "penalty": self.trial.penalty,
        });
        // Stores of full-length trials (all before `stop`) keep their form.
        if !self.trial.stop.is_full() {
            trial["stop"] = serde_json::to_value(self.trial.stop).expect("sim::Stop serialises");
        }
        let mut nsga2 = serde_json::to_value(&self.nsga2).expect("moo::Settings serialises");
        // Stores of cold starts (all before `warm_start`) keep their form.
        if self.warm_start != WarmStart::Off {
            nsga2["warm_start"] = serde_json::to_value(self.warm_start).expect("serialises");
        }
        serde_json::json!({
            "robot": robot,
            "controller": self.controller.name(),
            "tuned": tuned,
            "fixed": fixed,
            "objectives": self.objectives.iter().map(|o| o.feature).collect::<Vec<_>>(),
            "contexts": self.contexts.points,
            "trial": trial,
            "nsga2": nsga2,
            "front": { "successful_only": self.front.successful_only, "min": self.front.min },
            "seed": self.seed,
        })
    }
}

/// One problem in a config: the field (dotted path) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub field: String,
    pub message: String,
}

/// Why a config was rejected; lists every problem found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ConfigError {
    pub file: PathBuf,
    pub problems: Vec<Problem>,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let count = self.problems.len();
        write!(
            f,
            "{}: {count} error{} in the experiment config",
            self.file.display(),
            if count == 1 { "" } else { "s" }
        )?;
        for problem in &self.problems {
            if problem.field.is_empty() {
                write!(f, "\n  - {}", problem.message)?;
            } else {
                write!(f, "\n  - {}: {}", problem.field, problem.message)?;
            }
        }
        Ok(())
    }
}

/// Reads and validates the config at `path`.
pub fn load(path: &Path, vocabulary: &Vocabulary) -> Result<Experiment, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|error| ConfigError {
        file: path.to_owned(),
        problems: vec![Problem {
            field: String::new(),
            message: format!("cannot read the file: {error}"),
        }],
    })?;
    parse(path, text, vocabulary)
}

/// Validates config `text`; `path` names it in messages and anchors the
/// relative paths it contains.
pub fn parse(
    path: &Path,
    text: String,
    vocabulary: &Vocabulary,
) -> Result<Experiment, ConfigError> {
    let raw: raw::RawConfig = toml::from_str(&text).map_err(|error| ConfigError {
        file: path.to_owned(),
        problems: vec![Problem { field: String::new(), message: shape_message(&text, &error) }],
    })?;
    validate::validate(raw, path, text, vocabulary)
        .map_err(|problems| ConfigError { file: path.to_owned(), problems })
}

/// toml's message, flattened to one line and prefixed with the line number.
fn shape_message(text: &str, error: &toml::de::Error) -> String {
    let message = error.message().trim().replace('\n', " ");
    match error.span() {
        Some(span) => {
            let line = text.as_bytes()[..span.start.min(text.len())]
                .iter()
                .filter(|&&b| b == b'\n')
                .count()
                + 1;
            format!("line {line}: {message}")
        }
        None => message,
    }
}
