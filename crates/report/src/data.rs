//! What a report shows, as plain data. The CLI fills it from a run store;
//! tests build it by hand. Nothing here knows about SQLite or MuJoCo.
//!
//! Missing values are `None` (a feature that could not be computed, a
//! generation without successful trials), never NaN.

pub use features::{ReplayGeom, ReplayShape};
use serde::Serialize;

/// Everything one report shows. Sections without data are left out of the
/// page (with a line saying why), never drawn empty.
#[derive(Debug, Clone, Default)]
pub struct Report {
    pub run: RunInfo,
    /// The exploration's objectives, in the store's order.
    pub objectives: Vec<Objective>,
    /// Per context θ of the exploration, its generations.
    pub convergence: Vec<ContextConvergence>,
    /// Per context, its final Pareto front (may be empty).
    pub fronts: Vec<Front>,
    pub sensitivity: Option<Sensitivity>,
    pub correlation: Option<Correlation>,
    pub adaptation: Option<Adaptation>,
    /// When `gaitlab study` made the store: its tables beside the thesis's.
    pub study: Option<Study>,
    pub replays: Vec<Replay>,
    /// Lines for the reader about what could not be shown and why (e.g. a
    /// replay that could not be re-run).
    pub notes: Vec<String>,
}

/// The header: which experiment, which program, how much work.
#[derive(Debug, Clone, Default)]
pub struct RunInfo {
    /// Shown as the page title, e.g. the store's file name.
    pub title: String,
    pub config_path: String,
    /// The config file, verbatim.
    pub config_text: String,
    pub seed: i64,
    pub program_version: String,
    pub robot: String,
    pub controller: String,
    /// UTC, ISO 8601, as stored.
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    pub totals: Totals,
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Totals {
    pub trials: usize,
    pub successes: usize,
    /// Simulated time walked over all trials (to the fall for failures), s.
    pub simulated_s: f64,
    /// Elapsed time of the exploration (its generations), s.
    pub wall_s: f64,
    /// Computer time of the trials summed over workers, s.
    pub trial_cpu_s: f64,
}

/// An objective: a feature and which way is better.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    /// Feature name, e.g. `v_mean`.
    pub feature: String,
    /// Unit as the feature catalog writes it (`m/s`, `N²·m²`, `1`).
    pub unit: String,
    pub maximize: bool,
}

impl Objective {
    /// Axis label with unit, e.g. `v_mean (m/s)`; unitless features get none.
    pub fn label(&self) -> String {
        axis_label(&self.feature, &self.unit)
    }
}

/// `name (unit)`, or `name` for dimensionless quantities.
pub fn axis_label(name: &str, unit: &str) -> String {
    if unit.is_empty() || unit == "1" { name.to_string() } else { format!("{name} ({unit})") }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ContextConvergence {
    /// The context's label, e.g. `slope=4`.
    pub label: String,
    pub generations: Vec<Generation>,
}

/// One generation of one context.
#[derive(Debug, Clone, PartialEq)]
pub struct Generation {
    /// 0 = initial population.
    pub generation: usize,
    pub trials: usize,
    pub failures: usize,
    /// Per objective (same order as [`Report::objectives`]): min / mean / max
    /// over the generation's successful trials; `None` when none succeeded.
    pub objectives: Vec<Option<Spread>>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub min: f64,
    pub mean: f64,
    pub max: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Front {
    pub label: String,
    /// Per solution, its objective values (same order as the objectives).
    pub points: Vec<Vec<Option<f64>>>,
}

/// The sensitivity analysis: every front's solutions re-tested in every
/// context of Θ_s. Matrices are indexed `[front's context][tested context]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// Contexts the fronts were explored in (rows).
    pub front_contexts: Vec<String>,
    /// Contexts the solutions were tested in (columns).
    pub tested_contexts: Vec<String>,
    /// Fraction of the front's solutions that walked the whole trial.
    pub success_rate: Vec<Vec<Option<f64>>>,
    /// Number of the front's solutions that walked the whole trial.
    pub successes: Vec<Vec<Option<f64>>>,
    /// Best speed of a successful solution; `speed` names the feature.
    pub best_speed: Vec<Vec<Option<f64>>>,
    pub speed: Objective,
    /// Best (lowest) torque of a successful solution; `torque` names it.
    pub best_torque: Vec<Vec<Option<f64>>>,
    pub torque: Objective,
}

/// Correlation of each parameter with each objective and with success.
#[derive(Debug, Clone, PartialEq)]
pub struct Correlation {
    /// How the coefficients were computed, e.g. `Spearman`.
    pub method: String,
    /// Over which trials, and how the chosen parameters were chosen (the
    /// caption's second sentence).
    pub basis: String,
    pub parameters: Vec<String>,
    /// Objectives, then `success`.
    pub columns: Vec<String>,
    /// `[parameter][column]`, each in [−1, 1].
    pub values: Vec<Vec<Option<f64>>>,
    /// Per parameter: kept for the next experiment.
    pub chosen: Vec<bool>,
}

/// The adaptation phase and its evaluation.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Adaptation {
    /// What was evaluated and how (the captions' last sentence), e.g. the
    /// unknown contexts and the identification settings.
    pub basis: String,
    /// Per context variable and dataset: identified vs real (Figs. 7.1–7.3).
    pub identification: Vec<IdentifiedVariable>,
    /// Success rate and average speed per approach × requirement preset.
    pub evaluation: Vec<EvaluationCell>,
    /// Paired Wilcoxon signed-rank tests between approaches.
    pub tests: Vec<WilcoxonTest>,
    /// Unit of the speed measure, e.g. `m/s`.
    pub speed_unit: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct IdentifiedVariable {
    /// Context variable, e.g. `friction`.
    pub name: String,
    pub unit: String,
    /// The dataset identification chose among, for the panel title, e.g.
    /// `D_s` or `D_s reduced to 0, 4`.
    pub dataset: String,
    /// The sampled contexts Θ_s (the values identification can return).
    pub sampled: Vec<f64>,
    /// (real, identified) per unknown context.
    pub points: Vec<(f64, f64)>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EvaluationCell {
    /// e.g. `ID`, `random`, `naive`.
    pub approach: String,
    /// Requirement preset, e.g. `speed` (with the dataset where several
    /// were evaluated, e.g. `speed, reduced:0,4`).
    pub preset: String,
    pub trials: usize,
    pub success_rate: Option<f64>,
    /// Average speed over all trials (failures penalized).
    pub mean_speed: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct WilcoxonTest {
    pub preset: String,
    /// What was compared, e.g. `v_mean`.
    pub measure: String,
    /// The two approaches, e.g. (`ID`, `random`).
    pub first: String,
    pub second: String,
    /// Number of pairs.
    pub pairs: usize,
    /// `None` when the test is undefined (all differences zero).
    pub p_value: Option<f64>,
}

/// A thesis study (`gaitlab study NAME --scale SCALE`) and each of its
/// tables beside the thesis's published one, as the command prints them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Study {
    pub name: String,
    pub scale: String,
    /// One line: robot, controller, contexts, the thesis's sections.
    pub about: String,
    pub tables: Vec<TextTable>,
}

/// A table as printed: its cells as text (numbers already rounded; an
/// empty cell is undefined or not applicable).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TextTable {
    /// As its CSV file is named, e.g. `study-5.18`.
    pub name: String,
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// A recorded walk to replay in the page: the robot's geoms (fixed shapes
/// on bodies) and every body's pose per frame. Serialized as JSON for the
/// page's renderer (see `assets/replay.js`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Replay {
    /// e.g. `slope=2: fastest solution of the front`.
    pub title: String,
    /// e.g. `walked 5 s, v_mean 0.17 m/s` or `fell at 2.31 s`.
    pub outcome: String,
    /// World gravity (m/s²): the page turns the scene so it points down, so
    /// a ramp (gravity rotated) shows as a tilted floor.
    pub gravity: [f64; 3],
    /// Names of the bodies whose poses are recorded.
    pub bodies: Vec<String>,
    /// Index into `bodies` the camera follows (the torso).
    pub follow: usize,
    pub geoms: Vec<ReplayGeom>,
    /// Time of each frame, s.
    pub times: Vec<f64>,
    /// Per frame, per body: position (m) then quaternion (w, x, y, z).
    pub poses: Vec<Vec<[f64; 7]>>,
}
