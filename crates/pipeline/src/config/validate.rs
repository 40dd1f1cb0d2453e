//! Value checks of a parsed config. Every check records its problems and the
//! validation goes on, so the user sees all of them at once.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use control::{ControllerKind, ParamSpec};
use features::{Context, FeatureInfo, FeatureSet};

use super::raw::{Preset, RawConfig, RawContext, RawFront, RawNsga2, RawParams, RawStop, RawTrial};
use evaluate::RobotChoice;
use sim::{ParamRanges, Steady, Stop, TrialSettings};

use super::{Contexts, Experiment, FrontFilter, Problem, Vocabulary};
use crate::objectives::Objective;
use crate::space::{ParameterSpace, TunedParam};

/// The smallest population accepted: binary tournaments need a few distinct
/// parents to choose from (odd sizes are fine, moo mates in pairs and trims).
pub const MIN_POPULATION: usize = 4;

/// The largest experiment one machine holds: every size a config sets is
/// bounded, so that a typo (`population = 1000000000`) is an error rather
/// than a run that fills the memory or never ends.
pub mod limits {
    /// Individuals of a generation: its trials are held in memory together.
    pub const POPULATION: usize = 100_000;
    pub const GENERATIONS: usize = 100_000;
    /// Contexts of Θ_t, each explored by its own NSGA-II.
    pub const CONTEXTS: usize = crate::context_list::MAX_VALUES;
    /// Trials of the whole exploration (contexts × generations × population).
    pub const TRIALS: usize = 100_000_000;
    /// Bytes a stored trial takes in the store, about (its parameters and
    /// features, with their indexes), for estimates.
    pub const STORE_BYTES_PER_TRIAL: usize = 2_000;
}

#[derive(Default)]
struct Problems(Vec<Problem>);

impl Problems {
    fn add(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.0.push(Problem { field: field.into(), message: message.into() });
    }
}

fn list(names: impl IntoIterator<Item = impl AsRef<str>>) -> String {
    let names: Vec<String> = names.into_iter().map(|n| n.as_ref().to_owned()).collect();
    if names.is_empty() { "(none)".to_owned() } else { names.join(", ") }
}

pub(super) fn validate(
    raw: RawConfig,
    path: &Path,
    text: String,
    vocabulary: &Vocabulary,
) -> Result<Experiment, Vec<Problem>> {
    let folder = path.parent().unwrap_or(Path::new(""));
    let mut problems = Problems::default();
    // An external backend declares the parameters, features and context
    // variables that MuJoCo and the built-in controllers provide otherwise.
    let declared = super::backend::declare(&raw, folder, &mut problems.0);
    let vocabulary = declared.as_ref().map_or(vocabulary, |d| &d.vocabulary);
    let catalog = declared.as_ref().map_or(features::catalog(), |d| d.catalog);
    let robot = match (&declared, raw.robot.as_deref()) {
        (Some(declared), _) => {
            declared.backend.clone().map(|backend| RobotChoice::External(Box::new(backend)))
        }
        (None, Some(name)) => {
            robot(name, raw.joint_map.as_deref(), folder, vocabulary, &mut problems)
        }
        (None, None) => {
            problems.add(
                "robot",
                format!(
                    "required: a built-in robot ({}), an MJCF file or a joint map; or a [backend] with kind = \"external\"",
                    list(&vocabulary.robots)
                ),
            );
            None
        }
    };
    let controller_name =
        declared.as_ref().map(|d| d.controller.as_str()).or(raw.controller.as_deref());
    let controller = controller_name.and_then(|name| vocabulary.controller(name));
    match controller_name {
        None => problems.add(
            "controller",
            format!("required; allowed: {}", list(vocabulary.controller_names())),
        ),
        Some(name) if controller.is_none() => problems.add(
            "controller",
            format!(
                "unknown controller `{name}`; allowed: {}",
                list(vocabulary.controller_names())
            ),
        ),
        Some(_) => {}
    }
    // The robot's model, where validation may load it: its body scales the
    // search ranges and gives the untuned parameters' defaults.
    let loaded =
        match robot.as_ref().and_then(|robot| vocabulary.models.and_then(|load| load(robot))) {
            Some(Ok(loaded)) => Some(loaded),
            Some(Err(message)) => {
                problems.add("robot", message);
                None
            }
            None => None,
        };
    let space = controller.and_then(|kind| {
        let base = raw.base_params.as_deref();
        params(kind, &raw.params, base, folder, loaded.as_ref(), &mut problems)
    });
    let objectives = objectives(&raw.objectives, catalog, &mut problems);
    let contexts = contexts(&raw.context, vocabulary, &mut problems);
    let stop = stop(&raw.trial, declared.is_some(), &objectives, &mut problems);
    let trial = trial(&raw.trial, &mut problems).map(|trial| TrialSettings { stop, ..trial });
    let nsga2 = nsga2(&raw.nsga2, &mut problems);
    let front = front(&raw.front, catalog, &mut problems);
    match raw.workers {
        Some(0) => problems.add("workers", "must be at least 1 (leave it out to use every core)"),
        Some(n) if n > evaluate::MAX_WORKERS => {
            problems.add("workers", format!("{n} is more than {}", evaluate::MAX_WORKERS))
        }
        _ => {}
    }
    if let (Some(contexts), Some(nsga2)) = (&contexts, &nsga2) {
        let trials = (contexts.points.len() as u128)
            * (nsga2.generations as u128)
            * (nsga2.population as u128);
        if trials > limits::TRIALS as u128 {
            problems.add(
                "nsga2",
                format!(
                    "{} contexts × {} generations × {} individuals = {trials} trials; at most {} \
                     (a store takes about {} bytes per trial)",
                    contexts.points.len(),
                    nsga2.generations,
                    nsga2.population,
                    limits::TRIALS,
                    limits::STORE_BYTES_PER_TRIAL
                ),
            );
        }
    }
    if let (Some(robot), Some(trial)) = (&loaded, &trial) {
        check_control_period(robot, trial, &mut problems);
    }
    if !problems.0.is_empty() {
        return Err(problems.0);
    }
    // Every part is Some when no problem was recorded.
    Ok(Experiment {
        path: path.to_owned(),
        text,
        robot: robot.expect("robot validated"),
        controller: controller.expect("controller validated"),
        space: space.expect("params validated"),
        objectives,
        contexts: contexts.expect("context validated"),
        trial: trial.expect("trial validated"),
        nsga2: nsga2.expect("nsga2 validated"),
        warm_start: raw.nsga2.warm_start,
        front,
        seed: raw.seed,
        workers: raw.workers,
    })
}

fn robot(
    name: &str,
    joint_map: Option<&str>,
    folder: &Path,
    vocabulary: &Vocabulary,
    problems: &mut Problems,
) -> Option<RobotChoice> {
    if vocabulary.robots.contains(&name) {
        if joint_map.is_some() {
            problems.add(
                "joint_map",
                format!("only for robot files; built-in robot `{name}` has its own"),
            );
            return None;
        }
        return Some(RobotChoice::Builtin(name.to_owned()));
    }
    let extension = Path::new(name).extension().and_then(|e| e.to_str()).unwrap_or("");
    if !matches!(extension, "xml" | "toml") {
        problems.add(
            "robot",
            format!(
                "unknown robot `{name}`; allowed: {}, an MJCF file (.xml, with `joint_map`) or a joint map \
                 naming its model (.toml), relative to the config",
                list(&vocabulary.robots)
            ),
        );
        return None;
    }
    let before = problems.0.len();
    let robot = folder.join(name);
    if !robot.is_file() {
        problems.add("robot", format!("file {} does not exist", robot.display()));
    }
    let joint_map = joint_map.map(|map| folder.join(map));
    match (&joint_map, extension) {
        (None, "xml") => problems.add(
            "joint_map",
            "required for an MJCF robot: the file mapping controller roles to its joints",
        ),
        (Some(_), "toml") => {
            problems.add("joint_map", format!("`{name}` is itself a joint map; remove joint_map"))
        }
        (Some(map), _) if !map.is_file() => {
            problems.add("joint_map", format!("file {} does not exist", map.display()))
        }
        _ => {}
    }
    // Absolute paths: resuming from another working directory is the same experiment.
    let absolute = |path: PathBuf| path.canonicalize().unwrap_or(path);
    (problems.0.len() == before)
        .then(|| RobotChoice::File { robot: absolute(robot), joint_map: joint_map.map(absolute) })
}

/// The tuned parameters and the untuned ones' values. On a robot MuJoCo
/// loads, a tuned parameter's default range is the robot's search range
/// (the controller's table on the built-in robots, else scaled to its
/// body), an explicit range may use the robot's allowed ranges, and the
/// untuned parameters take the robot's defaults unless `base_params` is
/// given; without a model (an external backend), the controller's table and
/// a base file.
fn params(
    kind: &'static dyn ControllerKind,
    raw: &RawParams,
    base_params: Option<&str>,
    folder: &Path,
    robot: Option<&sim::Robot>,
    problems: &mut Problems,
) -> Option<ParameterSpace> {
    let specs: &'static [ParamSpec] = kind.params();
    let ranges = robot.map_or_else(
        || ParamRanges { search: specs.to_vec(), allowed: specs.to_vec() },
        |robot| robot.param_ranges(kind),
    );
    let unknown = |id: &str| {
        let allowed = list(specs.iter().map(|s| s.id));
        format!("unknown parameter `{id}` of controller `{}`; allowed: {allowed}", kind.name())
    };
    let index_of = |id: &str| specs.iter().position(|spec| spec.id == id);
    let before = problems.0.len();

    // The tuned ids, in genome order.
    let tuned_ids: Vec<&str> = match &raw.tune {
        None => specs.iter().map(|spec| spec.id).collect(),
        Some(ids) => {
            if ids.is_empty() {
                problems.add(
                    "params.tune",
                    "is empty; name at least one parameter (or leave `tune` out to tune all)",
                );
            }
            let mut tuned: Vec<&str> = Vec::new();
            for id in ids {
                if index_of(id).is_none() {
                    problems.add("params.tune", unknown(id));
                } else if tuned.contains(&id.as_str()) {
                    problems.add("params.tune", format!("parameter `{id}` is listed twice"));
                } else {
                    tuned.push(id);
                }
            }
            tuned
        }
    };

    for (id, range) in &raw.ranges {
        let field = format!("params.ranges.{id}");
        let Some(index) = index_of(id) else {
            problems.add(field, unknown(id));
            continue;
        };
        if !tuned_ids.contains(&id.as_str()) {
            problems.add(
                field,
                format!("`{id}` is not tuned; add it to params.tune or remove its range"),
            );
            continue;
        }
        let spec = &ranges.allowed[index];
        let [min, max] = *range;
        let unit = if spec.unit.is_empty() { String::new() } else { format!(" {}", spec.unit) };
        if !(min.is_finite() && max.is_finite()) || min >= max {
            problems.add(field, format!("[{min:?}, {max:?}] must be [min, max] with min < max"));
        } else if min < spec.min || max > spec.max {
            problems.add(
                field,
                format!(
                    "[{min:?}, {max:?}] is outside the allowed range [{:?}, {:?}]{unit}",
                    spec.min, spec.max
                ),
            );
        }
    }

    let tuned: Vec<TunedParam> = tuned_ids
        .iter()
        .map(|&id| {
            let spec_index = index_of(id).expect("filtered to known ids");
            let spec = &ranges.search[spec_index];
            let [min, max] = raw.ranges.get(id).copied().unwrap_or([spec.min, spec.max]);
            TunedParam { spec_index, id: spec.id, min, max }
        })
        .collect();

    let untuned: Vec<&str> =
        specs.iter().map(|s| s.id).filter(|id| !tuned_ids.contains(id)).collect();
    let base = match (base_params, robot) {
        (Some(file), _) => base_values(kind, &folder.join(file), &ranges.allowed, problems),
        (None, _) if untuned.is_empty() => Some(vec![None; specs.len()]),
        (None, Some(robot)) => match robot.default_params(kind) {
            Ok((_, values)) => Some(values.into_iter().map(Some).collect()),
            Err(error) => {
                problems.add(
                    "base_params",
                    format!(
                        "required here: the untuned parameters ({}) have no default on this robot: {error}",
                        list(&untuned)
                    ),
                );
                None
            }
        },
        (None, None) => {
            problems.add(
                "base_params",
                format!(
                    "required: the untuned parameters ({}) take their values from a base parameter file \
                     (`controller = \"{}\"` and a [params] table of id = value)",
                    list(&untuned),
                    kind.name()
                ),
            );
            None
        }
    };
    (problems.0.len() == before).then(|| ParameterSpace {
        specs,
        tuned,
        base: base.expect("no base problem"),
    })
}

/// The full value vector of a base parameter file, checked against the
/// `allowed` ranges.
fn base_values(
    kind: &dyn ControllerKind,
    file: &Path,
    allowed: &[ParamSpec],
    problems: &mut Problems,
) -> Option<Vec<Option<f64>>> {
    let shown = file.display();
    let text = match std::fs::read_to_string(file) {
        Ok(text) => text,
        Err(error) => {
            problems.add("base_params", format!("cannot read {shown}: {error}"));
            return None;
        }
    };
    let result = control::parse_param_file(&text).and_then(|(controller, values)| {
        if controller != kind.name() {
            problems.add(
                "base_params",
                format!(
                    "{shown} is for controller `{controller}`, but the config's controller is `{}`",
                    kind.name()
                ),
            );
            return Ok(None);
        }
        control::resolve_params(allowed, &values).map(Some)
    });
    match result {
        Ok(values) => values.map(|values| values.into_iter().map(Some).collect()),
        Err(error) => {
            problems.add("base_params", format!("{shown}: {error}"));
            None
        }
    }
}

fn objectives(
    names: &[String],
    catalog: &'static [FeatureInfo],
    problems: &mut Problems,
) -> Vec<Objective> {
    if names.is_empty() {
        problems.add(
            "objectives",
            format!("is empty; name at least one feature of: {}", feature_names(catalog)),
        );
    }
    let mut seen = BTreeSet::new();
    let mut objectives = Vec::new();
    for name in names {
        match catalog.iter().find(|f| f.name == name).map(Objective::from_info) {
            None => problems.add(
                "objectives",
                format!("unknown feature `{name}`; allowed: {}", feature_names(catalog)),
            ),
            Some(_) if !seen.insert(name.as_str()) => {
                problems.add("objectives", format!("feature `{name}` is listed twice"))
            }
            Some(objective) => objectives.push(objective),
        }
    }
    objectives
}

fn feature_names(catalog: &[FeatureInfo]) -> String {
    list(catalog.iter().map(|f| f.name))
}

fn contexts(
    raw: &RawContext,
    vocabulary: &Vocabulary,
    problems: &mut Problems,
) -> Option<Contexts> {
    let before = problems.0.len();
    let allowed = list(vocabulary.contexts.iter().map(|v| v.name));
    let check_name = |field: &str, name: &str, problems: &mut Problems| {
        if vocabulary.context(name).is_none() {
            problems.add(field, format!("unknown context variable `{name}`; allowed: {allowed}"));
        }
    };
    let points: Vec<Context> = match (&raw.name, &raw.values, &raw.points) {
        (Some(name), Some(values), None) => {
            check_name("context.name", name, problems);
            if values.is_empty() {
                problems.add("context.values", "is empty; give at least one value");
            }
            for value in values.iter().filter(|v| !v.is_finite()) {
                problems.add("context.values", format!("{value:?} is not a finite number"));
            }
            values.iter().map(|&value| Context::from([(name.clone(), value)])).collect()
        }
        (None, None, Some(points)) => {
            if points.is_empty() {
                problems.add("context.points", "is empty; give at least one point");
            }
            let first: BTreeSet<&String> =
                points.first().map(|p| p.keys().collect()).unwrap_or_default();
            for name in &first {
                check_name("context.points", name, problems);
            }
            if points.first().is_some_and(|p| p.is_empty()) {
                problems.add("context.points[0]", "is empty; set at least one variable");
            }
            for (index, point) in points.iter().enumerate() {
                let keys: BTreeSet<&String> = point.keys().collect();
                if keys != first {
                    problems.add(
                        format!("context.points[{index}]"),
                        format!("sets {{{}}}, but point 0 sets {{{}}}; every point must set the same variables", list(&keys), list(&first)),
                    );
                }
                for (name, value) in point.iter().filter(|(_, v)| !v.is_finite()) {
                    problems.add(
                        format!("context.points[{index}].{name}"),
                        format!("{value:?} is not a finite number"),
                    );
                }
            }
            points.iter().map(|point| point.clone().into_iter().collect()).collect()
        }
        _ => {
            problems.add(
                "context",
                "give either `name` and `values` (e.g. name = \"slope\", values = [0, 4, 8]) or `points` \
                 (e.g. points = [{ slope = 0, friction = 1.0 }])",
            );
            Vec::new()
        }
    };
    let mut seen = std::collections::HashSet::new();
    for point in &points {
        for (name, &value) in point {
            let Some(variable) = vocabulary.context(name) else { continue };
            if value.is_finite() && !(variable.min..=variable.max).contains(&value) {
                problems.add(
                    "context",
                    format!(
                        "{name} = {} is outside its range [{}, {}] {}",
                        features::number(value),
                        variable.min,
                        variable.max,
                        variable.unit
                    ),
                );
            }
        }
        let key: Vec<(&String, u64)> =
            point.iter().map(|(n, v)| (n, (v + 0.0).to_bits())).collect();
        if !seen.insert(key) {
            problems
                .add("context", format!("point {} appears twice", features::context_label(point)));
        }
    }
    if points.len() > limits::CONTEXTS {
        problems.add(
            "context",
            format!(
                "{} contexts; at most {} (each is explored on its own)",
                points.len(),
                limits::CONTEXTS
            ),
        );
    }
    let variables = points.first().map(|p| p.keys().cloned().collect()).unwrap_or_default();
    (problems.0.len() == before).then_some(Contexts { variables, points })
}

fn trial(raw: &RawTrial, problems: &mut Problems) -> Option<TrialSettings> {
    let before = problems.0.len();
    let duration_ok = raw.duration.is_finite() && raw.duration > 0.0;
    if let Some(problem) = sim::duration_problem(raw.duration) {
        problems.add("trial.duration", format!("{:?} {problem}", raw.duration));
    }
    let control_period =
        raw.control_period.unwrap_or_else(|| TrialSettings::default().control_period);
    let period_ok = control_period.is_finite() && control_period > 0.0;
    // Compared with the duration only when that is a duration itself.
    if !period_ok || (duration_ok && control_period > raw.duration) {
        problems.add(
            "trial.control_period",
            format!(
                "{control_period:?} must be a positive number of seconds, at most trial.duration"
            ),
        );
    }
    (problems.0.len() == before).then_some(TrialSettings {
        duration: raw.duration,
        control_period,
        penalty: raw.penalty,
        stop: Stop::Full,
    })
}

/// `trial.stop` and its settings: a steady stop watches the objectives.
fn stop(raw: &RawTrial, external: bool, objectives: &[Objective], problems: &mut Problems) -> Stop {
    if raw.stop == RawStop::Full {
        for (field, given) in [
            ("trial.steady_tolerance", raw.steady_tolerance.is_some()),
            ("trial.steady_periods", raw.steady_periods.is_some()),
        ] {
            if given {
                problems.add(field, "only with trial.stop = \"steady\"");
            }
        }
        return Stop::Full;
    }
    if external {
        problems.add(
            "trial.stop",
            "\"steady\" is for MuJoCo trials; an external backend's worker decides how long its trials run",
        );
    }
    let tolerance = raw.steady_tolerance.unwrap_or(Steady::TOLERANCE);
    if !(tolerance > 0.0 && tolerance < 1.0) {
        problems.add(
            "trial.steady_tolerance",
            format!("{tolerance:?} must be a relative change between 0 and 1 (e.g. 0.01 for 1 %)"),
        );
    }
    let periods = raw.steady_periods.unwrap_or(Steady::PERIODS);
    if periods == 0 {
        problems.add("trial.steady_periods", "must be at least 1");
    }
    // A total grows with the walk: its running mean is the mean feature.
    let mean = |feature| if feature == "tau_total" { "tau_mean" } else { feature };
    let watch = FeatureSet::of(objectives.iter().map(|o| mean(o.feature))).unwrap_or_default();
    Stop::Steady(Steady { tolerance, periods, watch })
}

/// The control period must be a whole number of the robot's physics steps;
/// the robot's model says how long one is.
fn check_control_period(robot: &sim::Robot, trial: &TrialSettings, problems: &mut Problems) {
    if trial.check(robot).is_err() {
        let step = robot.timestep();
        let nearest = (trial.control_period / step).round().max(1.0) * step;
        problems.add(
            "trial.control_period",
            format!(
                "{} s is not a whole number of physics steps of robot `{}` ({step} s each); e.g. {} s",
                features::number(trial.control_period),
                robot.name(),
                features::number((nearest * 1e9).round() / 1e9)
            ),
        );
    }
}

fn nsga2(raw: &RawNsga2, problems: &mut Problems) -> Option<moo::Settings> {
    let before = problems.0.len();
    if !(MIN_POPULATION..=limits::POPULATION).contains(&raw.population) {
        problems.add(
            "nsga2.population",
            format!(
                "{} must be at least {MIN_POPULATION} and at most {} (a generation's trials are held in memory together)",
                raw.population,
                limits::POPULATION
            ),
        );
    }
    if raw.generations == 0 {
        problems
            .add("nsga2.generations", "must be at least 1 (the initial population counts as one)");
    } else if raw.generations > limits::GENERATIONS {
        problems.add(
            "nsga2.generations",
            format!("{} is more than {}", raw.generations, limits::GENERATIONS),
        );
    }
    let mut settings = match raw.preset {
        Preset::Thesis => moo::Settings::thesis(),
        Preset::Pymoo => moo::Settings::pymoo(),
    };
    settings.population = raw.population.clamp(MIN_POPULATION, limits::POPULATION);
    settings.generations = raw.generations;
    let overrides = [
        (raw.crossover_rate, &mut settings.crossover_rate),
        (raw.eta_c, &mut settings.eta_c),
        (raw.mutation_rate, &mut settings.mutation_rate),
        (raw.eta_m, &mut settings.eta_m),
    ];
    for (value, field) in overrides {
        if let Some(value) = value {
            *field = value;
        }
    }
    // The optimizer knows which values it can use (e.g. a per-genome
    // mutation rate may exceed 1); ask it, one field at a time.
    while let Err(error) = settings.validate() {
        let field = match &error {
            moo::SettingsError::Probability { field, .. }
            | moo::SettingsError::NonNegative { field, .. } => *field,
            moo::SettingsError::Population(_) => "population",
        };
        problems.add(format!("nsga2.{field}"), error.to_string());
        // Reset the field to the preset's value to look for further problems.
        let preset = match raw.preset {
            Preset::Thesis => moo::Settings::thesis(),
            Preset::Pymoo => moo::Settings::pymoo(),
        };
        match field {
            "crossover_rate" => settings.crossover_rate = preset.crossover_rate,
            "eta_c" => settings.eta_c = preset.eta_c,
            "mutation_rate" => settings.mutation_rate = preset.mutation_rate,
            "eta_m" => settings.eta_m = preset.eta_m,
            _ => break,
        }
    }
    settings.population = raw.population;
    (problems.0.len() == before).then_some(settings)
}

fn front(raw: &RawFront, catalog: &[FeatureInfo], problems: &mut Problems) -> FrontFilter {
    for (name, value) in &raw.min {
        let field = format!("front.min.{name}");
        if !catalog.iter().any(|f| f.name == name) {
            problems.add(
                field,
                format!("unknown feature `{name}`; allowed: {}", feature_names(catalog)),
            );
        } else if !value.is_finite() {
            problems.add(field, format!("{value:?} is not a finite number"));
        }
    }
    FrontFilter { successful_only: raw.successful_only.unwrap_or(true), min: raw.min.clone() }
}
