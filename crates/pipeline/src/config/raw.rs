//! The shape of an experiment config file, exactly as written (serde,
//! `deny_unknown_fields`). Nothing here checks values: see `validate`.

use std::collections::BTreeMap;

use features::PenaltyMode;
use serde::{Deserialize, Serialize};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConfig {
    /// A built-in robot name, or a path to an MJCF file (relative to the
    /// config); with an external backend, only a label (optional).
    pub robot: Option<String>,
    /// Joint map of an MJCF robot (relative to the config).
    pub joint_map: Option<String>,
    /// A registered controller; with an external backend, the name of the
    /// worker's controller (optional, default `external`).
    pub controller: Option<String>,
    /// Parameter file giving the values of the parameters that are not tuned.
    pub base_params: Option<String>,
    /// Feature names; each feature's direction comes from the feature catalog.
    pub objectives: Vec<String>,
    pub seed: u64,
    pub workers: Option<usize>,
    #[serde(default)]
    pub params: RawParams,
    pub context: RawContext,
    pub trial: RawTrial,
    pub nsga2: RawNsga2,
    #[serde(default)]
    pub front: RawFront,
    /// Who runs the trials; absent = MuJoCo.
    pub backend: Option<RawBackend>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawParams {
    /// The tuned parameter ids, in genome order; absent = every parameter of
    /// the controller, in its table order.
    pub tune: Option<Vec<String>>,
    /// `id = [min, max]` narrowing a tuned parameter's table range.
    #[serde(default)]
    pub ranges: BTreeMap<String, [f64; 2]>,
}

/// Either one variable and its values, or explicit multi-variable points.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawContext {
    pub name: Option<String>,
    pub values: Option<Vec<f64>>,
    pub points: Option<Vec<BTreeMap<String, f64>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTrial {
    /// Seconds.
    pub duration: f64,
    /// Seconds; absent = the simulator's default.
    pub control_period: Option<f64>,
    #[serde(default)]
    pub penalty: PenaltyMode,
    /// When a walk may end early; absent = `full`.
    #[serde(default)]
    pub stop: RawStop,
    /// The `steady` stop's relative tolerance and periods; absent = sim's defaults.
    pub steady_tolerance: Option<f64>,
    pub steady_periods: Option<u32>,
}

/// `trial.stop`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawStop {
    /// Every walk runs the whole duration.
    #[default]
    Full,
    /// A walk ends once its gait is steady (thesis 8.5.4).
    Steady,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// The operator settings the thesis used with Sferes2.
    #[default]
    Thesis,
    /// pymoo's defaults.
    Pymoo,
}

/// `nsga2.warm_start`: where a context's initial population comes from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WarmStart {
    /// Every genome random.
    #[default]
    Off,
    /// The stored fronts of the contexts explored before it, nearest in θ
    /// first (thesis 8.4.1), then random genomes.
    Neighbours,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNsga2 {
    #[serde(default)]
    pub preset: Preset,
    pub population: usize,
    pub generations: usize,
    pub crossover_rate: Option<f64>,
    pub eta_c: Option<f64>,
    pub mutation_rate: Option<f64>,
    pub eta_m: Option<f64>,
    #[serde(default)]
    pub warm_start: WarmStart,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFront {
    /// Keep only successful trials in the stored front (default true).
    pub successful_only: Option<bool>,
    /// `feature = threshold`: drop front members whose (penalized) feature
    /// value is below the threshold or undefined, e.g. `v_mean = 0.0075`.
    #[serde(default)]
    pub min: BTreeMap<String, f64>,
}

/// Which backend runs the trials.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BackendKind {
    /// The built-in MuJoCo trial (`sim`).
    #[default]
    Mujoco,
    /// Worker processes speaking the JSON-lines protocol (docs/external-trials.md).
    External,
}

/// `[backend]`: an external trial command and what it declares, since
/// gaitlab cannot introspect an external controller.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBackend {
    #[serde(default)]
    pub kind: BackendKind,
    /// Program and arguments.
    pub command: Option<Vec<String>>,
    /// Working directory of the workers, relative to the config (default: its folder).
    pub cwd: Option<String>,
    /// Variables added to the workers' environment.
    #[serde(default)]
    pub env: BTreeMap<String, String>,
    /// Seconds a trial may take before its worker is killed.
    pub timeout: Option<f64>,
    /// Seconds a worker may take to start and answer the handshake.
    pub startup_timeout: Option<f64>,
    /// Extra attempts of a trial whose worker crashed, hung or answered garbage.
    pub retries: Option<u32>,
    /// The controller's open parameters, in table order.
    #[serde(default)]
    pub parameters: Vec<RawDeclaredParameter>,
    /// The features the worker measures.
    #[serde(default)]
    pub features: Vec<RawDeclaredFeature>,
    /// The context variables the worker can set.
    #[serde(default)]
    pub contexts: Vec<RawDeclaredContext>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDeclaredParameter {
    pub name: String,
    pub min: f64,
    pub max: f64,
    #[serde(default)]
    pub unit: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDeclaredFeature {
    pub name: String,
    pub direction: features::Direction,
    #[serde(default)]
    pub unit: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDeclaredContext {
    pub name: String,
    pub min: f64,
    pub max: f64,
    #[serde(default)]
    pub unit: String,
}
