//! The thesis's studies as named recipes (data/studies.toml, compiled in):
//! which config, which stages with which settings, at which scale, and
//! which of our tables stand beside which of the thesis's. `gaitlab study`
//! runs a recipe's stages on one store (each resumes like its command) and
//! prints [`compare`]'s side-by-side tables.

pub mod compare;
pub mod stored;
pub mod thesis;

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::Deserialize;

use crate::table::{Table, Value};
use crate::{Error, Store};

/// A config file as a table, its base parameter file's path made absolute
/// (so that the config may be written anywhere); `hint` follows a read error.
fn read_config(path: &Path, hint: &str) -> Result<toml::Table, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::usage(format!("{}: {e}; {hint}", path.display())))?;
    let mut config: toml::Table =
        toml::from_str(&text).map_err(|e| Error::usage(format!("{}: {e}", path.display())))?;
    let folder = path.parent().unwrap_or(Path::new(""));
    if let Some(toml::Value::String(base)) = config.get_mut("base_params") {
        let absolute = folder.join(&*base);
        *base = absolute.canonicalize().unwrap_or(absolute).display().to_string();
    }
    Ok(config)
}

/// m/s: adapt-eval's second success rate in a study counts walks at least
/// this fast (the thesis's 0.0075, Table 7.5).
pub const SUCCESS_SPEED: f64 = 0.0075;

/// How big a study runs: the explorations' population × generations, the
/// trials' length, and (below the thesis's) fewer contexts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// For CI: a few slopes, a small budget.
    Tiny,
    /// Every context, a small budget, shorter trials.
    Small,
    /// Every context, about a fifth of the thesis's budget.
    Medium,
    /// The thesis's own budget: the config as it is.
    Thesis,
}

impl Scale {
    pub const ALL: [Scale; 4] = [Scale::Tiny, Scale::Small, Scale::Medium, Scale::Thesis];

    pub fn as_str(self) -> &'static str {
        match self {
            Scale::Tiny => "tiny",
            Scale::Small => "small",
            Scale::Medium => "medium",
            Scale::Thesis => "thesis",
        }
    }
}

impl fmt::Display for Scale {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Scale {
    type Err = Error;

    fn from_str(text: &str) -> Result<Self, Error> {
        Scale::ALL.into_iter().find(|s| s.as_str() == text).ok_or_else(|| {
            let allowed: Vec<&str> = Scale::ALL.iter().map(|s| s.as_str()).collect();
            Error::usage(format!("--scale {text}: unknown scale; allowed: {}", allowed.join(", ")))
        })
    }
}

/// One study of the thesis.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recipe {
    pub name: String,
    /// One line: robot, controller, contexts, the thesis's sections.
    pub about: String,
    /// The exploration's config, relative to the repository root.
    pub config: PathBuf,
    /// The config's context variables. With one, the thesis's labels
    /// (`slope=3`) and the unknown values are read as this variable's
    /// (`ramp=3`); a study of points of several (`height`, `mass`) keys the
    /// thesis's rows with gaitlab's labels (`height=1.6,mass=51.2`) and has
    /// no adaptation (it needs one variable).
    pub context: Vec<String>,
    /// m/s: sensitivity's minimum speed (thesis: 0.0075 for slopes).
    pub min_speed: Option<f64>,
    /// The adaptation's evaluation, if the study has one.
    pub adapt_eval: Option<AdaptEval>,
    /// Stage 1 → correlation → stage 2, if the study has them (then
    /// sensitivity and adapt-eval are stage 2's).
    pub correlate: Option<Correlate>,
    /// Our table (by name) beside the thesis's (by number).
    #[serde(default)]
    pub compare: Vec<Comparison>,
    pub scales: BTreeMap<Scale, Settings>,
}

/// `gaitlab adapt-eval`'s settings for a study.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptEval {
    /// `--unknown`'s values, e.g. `0:12:0.5`.
    pub unknown: String,
    pub requirements: Vec<String>,
    /// `--reduced`, e.g. `0,2,4,6,8,10,12`.
    pub reduced: Option<String>,
    /// `--c-s` (else the thesis's default for the variable).
    pub c_s: Option<usize>,
}

/// Thesis 5.2.2–5.2.4: `gaitlab correlate` chooses the parameters of stage
/// 1's exploration and proposes the next config, which stage 2 explores.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Correlate {
    /// `--select K`: the parameters kept (thesis: 7).
    pub select: usize,
    /// What stage 2 changes in the proposed config, section by section
    /// (thesis 5.2.4: the ramps, Table 5.16's objectives, 100 × 100).
    pub stage2: toml::Table,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comparison {
    pub thesis: String,
    pub ours: String,
    /// Which exploration's store holds our table: 1, or 2 for a study's
    /// stage 2.
    #[serde(default = "first_stage")]
    pub stage: u8,
}

fn first_stage() -> u8 {
    1
}

/// What a scale changes in the config and the stages; nothing (the thesis
/// scale) leaves them as they are.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    pub population: Option<usize>,
    pub generations: Option<usize>,
    /// s: each trial's length.
    pub duration: Option<f64>,
    /// The explored values of the recipe's context variable (in the
    /// exploration that explores it: stage 2 of a two-stage study).
    pub contexts: Option<Vec<f64>>,
    /// The explored points of the config's context variables.
    pub points: Option<Vec<BTreeMap<String, f64>>>,
    pub unknown: Option<String>,
    pub reduced: Option<String>,
    pub c_s: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    study: Vec<Recipe>,
}

const FILE: &str = "data/studies.toml";
const TEXT: &str = include_str!("../../../../data/studies.toml");

/// Every recipe of data/studies.toml (checked by this module's tests).
pub fn recipes() -> Vec<Recipe> {
    let raw: RawFile = toml::from_str(TEXT).unwrap_or_else(|e| panic!("{FILE}: {e}"));
    raw.study
}

/// The recipe called `name`; an unknown name is a usage error listing the studies.
pub fn find(name: &str) -> Result<Recipe, Error> {
    let recipes = recipes();
    let names: Vec<String> = recipes.iter().map(|r| r.name.clone()).collect();
    recipes.into_iter().find(|r| r.name == name).ok_or_else(|| {
        Error::usage(format!("unknown study {name:?}; allowed: {}", names.join(", ")))
    })
}

impl Recipe {
    pub fn settings(&self, scale: Scale) -> Settings {
        self.scales.get(&scale).cloned().unwrap_or_default()
    }

    /// The adapt-eval stage at `scale`, if the study has one.
    pub fn adapt_eval(&self, scale: Scale) -> Option<AdaptEval> {
        let settings = self.settings(scale);
        self.adapt_eval.clone().map(|stage| AdaptEval {
            unknown: format!("{}={}", self.context[0], settings.unknown.unwrap_or(stage.unknown)),
            requirements: stage.requirements,
            reduced: settings.reduced.or(stage.reduced),
            c_s: settings.c_s.or(stage.c_s),
        })
    }

    /// The text of the recipe's config (read from `root`, the repository)
    /// at `scale`; its relative paths made absolute, so that it may live
    /// beside the store.
    pub fn scaled_config(&self, root: &Path, scale: Scale) -> Result<String, Error> {
        let path = root.join(&self.config);
        let mut config = read_config(&path, "run `gaitlab study` from the repository root")?;
        self.scale(&mut config, scale);
        self.written(&config, &self.config.display().to_string(), scale)
    }

    /// Stage 2's config at `scale`: the config `gaitlab correlate` proposed
    /// (at `proposed`) with the recipe's stage-2 sections.
    pub fn stage2_config(&self, proposed: &Path, scale: Scale) -> Result<String, Error> {
        let mut config = read_config(proposed, "`gaitlab correlate --out` writes it")?;
        if let Some(correlate) = &self.correlate {
            config.extend(correlate.stage2.clone());
        }
        self.scale(&mut config, scale);
        self.written(&config, &format!("stage 2 ({})", proposed.display()), scale)
    }

    fn written(&self, config: &toml::Table, what: &str, scale: Scale) -> Result<String, Error> {
        let body = toml::to_string(config).map_err(|e| Error::Failed(e.to_string()))?;
        Ok(format!(
            "# {what} at scale {scale}, written by `gaitlab study {} --scale {scale}`.\n\n{body}",
            self.name
        ))
    }

    /// What `scale` changes in `config`.
    fn scale(&self, config: &mut toml::Table, scale: Scale) {
        let settings = self.settings(scale);
        let explores_the_variable = config
            .get("context")
            .and_then(|c| c.get("name"))
            .and_then(toml::Value::as_str)
            .is_some_and(|name| self.context == [name]);
        let mut set = |section: &str, key: &str, value: Option<toml::Value>| {
            if let Some(value) = value {
                let table =
                    config.entry(section).or_insert_with(|| toml::Value::Table(toml::Table::new()));
                if let toml::Value::Table(table) = table {
                    table.insert(key.to_owned(), value);
                }
            }
        };
        let integer = |n: Option<usize>| n.map(|n| toml::Value::Integer(n as i64));
        set("nsga2", "population", integer(settings.population));
        set("nsga2", "generations", integer(settings.generations));
        set("trial", "duration", settings.duration.map(toml::Value::Float));
        let values = settings
            .contexts
            .filter(|_| explores_the_variable)
            .map(|v| toml::Value::Array(v.into_iter().map(toml::Value::Float).collect()));
        set("context", "values", values);
        let point = |p: BTreeMap<String, f64>| {
            toml::Value::Table(p.into_iter().map(|(k, v)| (k, toml::Value::Float(v))).collect())
        };
        set(
            "context",
            "points",
            settings.points.map(|p| toml::Value::Array(p.into_iter().map(point).collect())),
        );
    }

    /// Each comparison of the recipe's `stage` whose two tables exist, side by side.
    pub fn side_by_side(&self, ours: &[Table], stage: u8) -> Vec<Table> {
        self.compare
            .iter()
            .filter(|c| c.stage == stage)
            .filter_map(|c| {
                let thesis = self.relabeled(thesis::table(&c.thesis)?);
                let ours = ours.iter().find(|t| t.name == c.ours)?;
                Some(compare::side_by_side(&thesis, ours))
            })
            .collect()
    }

    /// `thesis` with its context labels (`slope=3`) in the recipe's variable
    /// (a study of several variables keys them as gaitlab does already).
    fn relabeled(&self, mut thesis: thesis::ThesisTable) -> thesis::ThesisTable {
        let [variable] = self.context.as_slice() else { return thesis };
        let relabel = |label: &mut String| {
            if let Some((_, value)) = label.split_once('=').filter(|(_, v)| !v.contains('=')) {
                *label = format!("{variable}={value}");
            }
        };
        thesis.columns.iter_mut().for_each(relabel);
        thesis.rows.iter_mut().flat_map(|r| r.key.iter_mut()).for_each(relabel);
        thesis
    }
}

/// Thesis Tables 5.6, 5.17 and 5.25's statistics of each explored
/// context's stored front, restricted to v_mean ≥ `min_speed`: the best
/// v_mean, the best value of every other objective, the torque objective's
/// value at the best v_mean, and the size.
pub fn fronts_table(store: &Store, min_speed: Option<f64>) -> Result<Table, Error> {
    let torque = crate::sensitivity::torque_objective(store)?;
    let mut objectives = vec![("v_mean".to_owned(), true)];
    objectives.extend(
        store
            .objectives()?
            .into_iter()
            .filter(|o| o.feature != "v_mean")
            .map(|o| (o.feature, o.direction == features::Direction::Maximize)),
    );
    let mut features: Vec<String> = objectives.iter().map(|(f, _)| f.clone()).collect();
    let at_best_speed = torque.as_ref().map(|t| {
        features.push(t.clone());
        features.len() - 1
    });
    let members = store.front_values(&features)?;
    let mut header = vec!["context".to_owned()];
    header.extend(
        objectives.iter().map(|(f, max)| format!("{f}_{}", if *max { "max" } else { "min" })),
    );
    header.extend(torque.iter().map(|t| format!("{t}_at_v_mean_max")));
    header.push("size".to_owned());
    let floor = min_speed.unwrap_or(f64::NEG_INFINITY);
    let mut table = Table::new(
        "explore-fronts",
        format!(
            "Each explored context's front{}: each objective's best value{}, size",
            min_speed.map_or(String::new(), |m| format!(", restricted to v_mean ≥ {m} m/s")),
            torque.as_ref().map_or(String::new(), |t| format!(", {t} of the fastest solution"))
        ),
        header,
    );
    for context in store.contexts()? {
        let kept: Vec<&Vec<Option<f64>>> = members
            .iter()
            .filter(|m| m.context_id == context.context_id)
            .map(|m| &m.values)
            .filter(|v| v[0].is_some_and(|speed| speed >= floor))
            .collect();
        let mut row = vec![Value::text(context.label)];
        for (k, (_, maximize)) in objectives.iter().enumerate() {
            let pick = if *maximize { f64::max } else { f64::min };
            row.push(Value::real(kept.iter().filter_map(|v| v[k]).reduce(pick), 4));
        }
        if let Some(k) = at_best_speed {
            let fastest = kept
                .iter()
                .filter(|v| v[0].is_some())
                .max_by(|a, b| a[0].partial_cmp(&b[0]).expect("speeds are numbers"));
            row.push(Value::real(fastest.and_then(|v| v[k]), 4));
        }
        row.push(Value::Int(kept.len() as i64));
        table.rows.push(row);
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    #[test]
    fn every_recipe_has_every_scale_a_config_and_published_tables() {
        let recipes = recipes();
        assert!(recipes.iter().any(|r| r.name == "darwin-slopes"));
        let thesis: Vec<String> = thesis::tables().into_iter().map(|t| t.id).collect();
        for recipe in &recipes {
            let config =
                crate::config::load(&root().join(&recipe.config), &crate::Vocabulary::builtin())
                    .unwrap_or_else(|e| panic!("{}: {e}", recipe.name));
            let variables = |c: &features::Context| c.keys().eq(recipe.context.iter());
            match &recipe.correlate {
                None => assert!(
                    config.contexts.points.iter().all(variables),
                    "{}: context {:?}",
                    recipe.name,
                    recipe.context
                ),
                Some(correlate) => {
                    let stage2 = correlate.stage2["context"]["name"].as_str();
                    assert_eq!(stage2, Some(recipe.context[0].as_str()), "{}", recipe.name);
                }
            }
            if recipe.adapt_eval.is_some() {
                assert_eq!(
                    recipe.context.len(),
                    1,
                    "{}: adaptation needs one variable",
                    recipe.name
                );
            }
            for scale in Scale::ALL {
                assert!(recipe.scales.contains_key(&scale), "{}: no {scale} scale", recipe.name);
            }
            assert_eq!(recipe.settings(Scale::Thesis), Settings::default(), "{}", recipe.name);
            for c in &recipe.compare {
                assert!(
                    thesis.contains(&c.thesis),
                    "{}: no thesis table {}",
                    recipe.name,
                    c.thesis
                );
            }
        }
    }

    #[test]
    fn a_scaled_config_is_a_valid_config_with_the_scale_s_budget() {
        let recipe = find("darwin-slopes").unwrap();
        let dir = std::env::temp_dir().join(format!("pipeline-study-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("darwin-slopes-tiny.toml");
        let text = recipe.scaled_config(&root(), Scale::Tiny).unwrap();
        let tiny = crate::config::parse(&path, text, &crate::Vocabulary::builtin()).unwrap();
        let settings = recipe.settings(Scale::Tiny);
        assert_eq!(Some(tiny.nsga2.population), settings.population);
        assert_eq!(Some(tiny.nsga2.generations), settings.generations);
        assert_eq!(Some(tiny.trial.duration), settings.duration);
        assert_eq!(tiny.contexts.points.len(), settings.contexts.unwrap().len());
        let path = dir.join("darwin-slopes-thesis.toml");
        let text = recipe.scaled_config(&root(), Scale::Thesis).unwrap();
        let full = crate::config::parse(&path, text, &crate::Vocabulary::builtin()).unwrap();
        let original =
            crate::config::load(&root().join(&recipe.config), &crate::Vocabulary::builtin())
                .unwrap();
        assert_eq!(full.canonical(), original.canonical());
        // A study of points of two variables: the scale's points.
        let recipe = find("manikin-sizes").unwrap();
        let path = dir.join("manikin-sizes-tiny.toml");
        let text = recipe.scaled_config(&root(), Scale::Tiny).unwrap();
        let tiny = crate::config::parse(&path, text, &crate::Vocabulary::builtin()).unwrap();
        let labels: Vec<String> =
            tiny.contexts.points.iter().map(features::context_label).collect();
        assert_eq!(labels, ["height=1.6,mass=51.2", "height=1.9,mass=108.3"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn stage_2_is_the_proposed_config_with_the_recipe_s_sections_at_the_scale() {
        let recipe = find("darwin-stage1").unwrap();
        let dir = std::env::temp_dir().join(format!("pipeline-stage2-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A proposal as `gaitlab correlate --out` writes one: stage 1's
        // flat floor and objectives, a base parameter file beside it.
        let proposed = dir.join("s.stage2-proposed.toml");
        let stage1 = std::fs::read_to_string(root().join(&recipe.config)).unwrap();
        std::fs::write(&proposed, format!("base_params = \"s.params.toml\"\n{stage1}")).unwrap();
        let text = recipe.stage2_config(&proposed, Scale::Tiny).unwrap();
        let config: toml::Table = toml::from_str(&text).unwrap();
        let base = dir.join("s.params.toml");
        assert_eq!(config["base_params"].as_str(), Some(base.to_str().unwrap()));
        assert_eq!(config["objectives"], recipe.correlate.as_ref().unwrap().stage2["objectives"]);
        assert_eq!(config["context"]["name"].as_str(), Some("ramp"));
        let settings = recipe.settings(Scale::Tiny);
        let values: Vec<f64> = config["context"]["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect();
        assert_eq!(Some(values), settings.contexts);
        assert_eq!(config["nsga2"]["population"].as_integer(), Some(32));
        assert_eq!(config["front"]["min"]["v_mean"].as_float(), Some(0.0075));
        // Stage 1 keeps its flat floor: the scale's ramps are stage 2's.
        let stage1 = recipe.scaled_config(&root(), Scale::Tiny).unwrap();
        let stage1: toml::Table = toml::from_str(&stage1).unwrap();
        assert_eq!(stage1["context"]["values"].as_array().unwrap().len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_recipe_on_another_variable_reads_the_thesis_s_labels_as_its_own() {
        let mut recipe = find("darwin-slopes").unwrap();
        recipe.context = vec!["ramp".into()];
        assert_eq!(recipe.adapt_eval(Scale::Thesis).unwrap().unknown, "ramp=0:12:0.5");
        let rates = recipe.relabeled(thesis::table("5.18").unwrap());
        assert_eq!(rates.columns[..2], ["ramp=0", "ramp=1"]);
        assert_eq!(rates.columns.last().unwrap(), "average");
        assert_eq!(rates.rows[3].key, ["ramp=3"]);
        let wilcoxon = recipe.relabeled(thesis::table("7.3").unwrap());
        assert_eq!(wilcoxon.rows[0].key, ["balanced-slope", "v_mean", "ID vs random"]);
        // Two variables: the thesis's rows are keyed with gaitlab's labels already.
        let sizes = find("manikin-sizes").unwrap();
        let fronts = sizes.relabeled(thesis::table("5.25").unwrap());
        assert_eq!(fronts.rows[8].key, ["height=1.9,mass=108.3"]);
        assert_eq!(fronts.rows[8].values[0], Some(0.5955));
    }

    #[test]
    fn unknown_studies_and_scales_list_the_allowed_ones() {
        let error = find("darwin").unwrap_err();
        assert!(error.is_usage());
        assert!(
            error
                .to_string()
                .contains("allowed: darwin-slopes, icub-friction, manikin-sizes, darwin-stage1"),
            "{error}"
        );
        let error = "huge".parse::<Scale>().unwrap_err();
        assert_eq!(
            error.to_string(),
            "--scale huge: unknown scale; allowed: tiny, small, medium, thesis"
        );
        assert_eq!("small".parse::<Scale>().unwrap(), Scale::Small);
    }
}
