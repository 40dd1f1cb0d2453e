//! The pure maths of every analysis of gaitlab, as plain functions over
//! plain data: no physics, no I/O. The caller (the pipeline) fills the
//! datasets from its store and runs the trials they need.
//!
//! - [`GenerationStats`]: an exploration's per-generation statistics.
//! - [`sensitivity`]: the statistics of the sensitivity tables over D_s.
//! - [`correlation`]: Tables 5.13–5.14 of D_t, the automatic choice of
//!   parameters and their pruned ranges.
//!
//! The adaptation stage (thesis Chapter 6, Algs. 4–8) and the statistics of
//! its evaluation (Chapter 7):
//!
//! - [`SensitivityData`] — D_s: every Pareto solution tested in every
//!   context θ of Θ_s ([`Row`], [`ContextKey`]).
//! - [`Normalization`] — NORMALIZE_FEATURES (eq. 6.5), min–max over D_s.
//! - [`select_id_solution`] — SELECT_ID_SOLUTION (Algs. 5–6): x_id and its
//!   rows B_id ([`IdentificationOptions`]: c_s, c_d, [`IdentificationMode`],
//!   the identification features).
//! - [`identify_context`] — IDENTIFY_CONTEXT (Alg. 7): θ_id from x_id's
//!   [`Observation`] b_new in the unknown context.
//! - [`select_solution`], [`select_at_context`] — SELECT_SOLUTION (Alg. 8):
//!   x* on D_id under [`Requirements`] (h_p, w_p; presets and files).
//! - [`adapt`] — the above end to end, given the identification trial.
//! - Beyond the thesis (its perspectives): feedback after an unsatisfactory
//!   final trial ([`next_choice`], 8.5.2), contexts between the samples
//!   ([`estimate_context`], [`rows_at`], 8.5.6), a transferability-aware
//!   choice ([`select_robust`], 8.4.1).
//! - Baselines: [`id_choice`], [`random_choice`], [`naive_choice`],
//!   [`oracle_choice`].
//! - [`Fallback`]: each case below where an algorithm could not do what the
//!   thesis describes, reported by the step that took it.
//! - Statistics: [`wilcoxon`] (as `scipy.stats.wilcoxon`, zero differences
//!   as [`ZeroMethod`] says: Pratt's by default), [`summarize`], [`mean`].
//! - The evaluation's data: [`Approach`], [`DatasetVariant`], [`DatasetResults`].
//!
//! Cost: every step is one pass over the rows it reads (O(rows × features)
//! for SELECT_ID_SOLUTION and the normalization, O(|B_id|) and
//! O(|D_id| × |h_p|) for the other two), so a D_s of tens of thousands of
//! rows decides in milliseconds.
//!
//! # Cases the thesis leaves open, as decided here
//!
//! - Dispersion: larger is better (features that vary tell contexts apart);
//!   d_max is over all solutions; σ² is the population variance; μ < 0 uses
//!   |μ|; μ ≈ 0 or fewer than two values give 0. [`IdentificationMode::Normalized`]
//!   computes σ²/μ on normalized values instead (scale-free, each term ≤ 1).
//! - Identification features: the dispersion (Algs. 5–6) and the distance
//!   (Alg. 7) are over [`IdentificationOptions::features`] (the thesis's:
//!   the exploration's objectives, 7.3.1); selection (Alg. 8) over the
//!   requirements' features.
//! - Identification: a fall of x_id is evidence, so b_new is compared only with
//!   the B_id rows of the same outcome (all rows if none); only features b_new
//!   defines are compared, and a row missing one pays the whole normalized
//!   range (1); a constant feature normalizes to 0.
//! - Selection: fallen rows are no candidates unless all fell; for a negative
//!   best value the bound is mirrored (b ≥ max/w, b ≤ w·min) so the best row
//!   always passes; a row without the stage's feature is dropped; a stage no
//!   remaining row defines is skipped.
//! - Ties: smaller solution id (x_id, x*, after later requirements for x*),
//!   smaller context (θ_id).
//!
//! # One adaptation
//!
//! ```
//! use analysis::*;
//! use features::FeatureValues;
//!
//! fn features(v_mean: f64, tau_mean: f64) -> FeatureValues {
//!     [("v_mean".to_string(), Some(v_mean)), ("tau_mean".to_string(), Some(tau_mean))].into()
//! }
//! // D_s: solutions 0–2 on friction 0.2, 0.5, 1.0. Solution 0 walks
//! // everywhere, and its torque varies most with friction.
//! let table = [
//!     (0, 0.2, true, 0.10, 10.0), (0, 0.5, true, 0.15, 20.0), (0, 1.0, true, 0.20, 40.0),
//!     (1, 0.2, false, -0.5, 30.0), (1, 0.5, true, 0.30, 30.0), (1, 1.0, true, 0.25, 31.0),
//!     (2, 0.2, true, 0.12, 25.0), (2, 0.5, true, 0.20, 26.0), (2, 1.0, true, 0.35, 27.0),
//! ];
//! let rows = table
//!     .iter()
//!     .map(|&(solution, friction, success, v, tau)| Row {
//!         solution,
//!         context: ContextKey::new(friction),
//!         success,
//!         features: features(v, tau),
//!     })
//!     .collect();
//! let data = SensitivityData::new(vec!["v_mean".into(), "tau_mean".into()], rows)?;
//!
//! // x_id: many successes, most dispersed features.
//! let norm = Normalization::of(&data);
//! let options = IdentificationOptions { min_successes: 3, ..IdentificationOptions::friction() };
//! let id = select_id_solution(&data, &norm, &options)?;
//! assert_eq!(id.solution, 0);
//!
//! // The identification trial of x_id in the unknown context (the pipeline runs it
//! // in MuJoCo); here it measures something close to friction 0.5.
//! let b_new = Observation { success: true, features: features(0.16, 21.0) };
//! let identified = identify_context(&data, &norm, &id, &b_new)?;
//! assert_eq!(identified.context, ContextKey::new(0.5));
//!
//! // x*: the fastest solution on D_id, the rows at θ_id.
//! let x_star = select_at_context(&data, identified.context, &Requirements::preset("speed")?)?;
//! assert_eq!(x_star.solution, 1);
//!
//! // The same in one call, with the trial as a closure.
//! let adaptation = adapt(&data, &options, &Requirements::preset("speed")?, |_x_id| b_new.clone())?;
//! assert_eq!(adaptation.selection.solution, 1);
//! # Ok::<(), AnalysisError>(())
//! ```

mod adapt;
mod baseline;
mod between;
mod context;
pub mod correlation;
mod dataset;
mod dispersion;
mod error;
mod evaluation;
mod fallback;
mod feedback;
mod generation;
mod id_solution;
mod identify;
mod normal;
mod normalize;
mod requirements;
mod robust;
mod select;
pub mod sensitivity;
mod summary;
mod wilcoxon;

pub use adapt::{Adaptation, adapt};
pub use baseline::{id_choice, naive_choice, oracle_choice, random_choice, random_context};
pub use between::{EstimatedContext, FitKind, MIN_CONTEXTS_TO_CHOOSE, estimate_context, rows_at};
pub use context::{ContextKey, MAX_VARIABLES};
pub use dataset::{Row, SensitivityData};
pub use dispersion::{IdentificationMode, SolutionScore, solution_scores};
pub use error::AnalysisError;
pub use evaluation::{Approach, DatasetResults, DatasetVariant, Identification, Run};
pub use fallback::Fallback;
pub use feedback::{Tried, best_tried, next_choice, satisfied};
pub use generation::{FeatureStats, GenerationStats};
pub use id_solution::{IdSolution, IdentificationOptions, select_id_solution};
pub use identify::{IdentifiedContext, Observation, identify_context};
pub use normalize::Normalization;
pub use requirements::{Requirement, Requirements, RequirementsFile};
pub use robust::{RobustOptions, RobustSelection, margins, select_robust};
pub use select::{Selection, Stage, select_at_context, select_solution};
pub use summary::{Summary, mean, success_rate, summarize};
pub use wilcoxon::{
    WilcoxonError, WilcoxonMethod, WilcoxonResult, ZeroMethod, wilcoxon, wilcoxon_differences,
};
