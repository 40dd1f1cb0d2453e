//! Experiments over walking trials: configs, the run store (SQLite), the
//! exploration phase (one NSGA-II per context, every trial stored), and the
//! analyses and adaptation that follow it.
//!
//! Everything here runs its trials through an [`evaluate::Evaluator`], so it
//! is tested with synthetic robots in milliseconds.
//!
//! - [`config`]: experiment configs, validated as a whole;
//! - [`space`]: tuned parameters, genome scaling;
//! - [`objectives`]: features → the optimizer's objective vector;
//! - [`explore`]: the exploration loop, resumable;
//! - [`front`]: which final non-dominated individuals are stored as the front;
//! - [`progress`]: bars and summaries; [`export`]: CSV.
//! - [`sensitivity`]: X_Pf_all × Θ_s → D_s and its tables;
//! - [`solution_trials`]: stored solutions re-tested in given contexts,
//!   committed in batches (D_s, adaptation trials);
//! - [`setup`]: a stored experiment's trial setup; [`table`]: result tables
//!   as Markdown and CSV; [`context_list`]: `slope=0:12:1` lists.

pub mod adaptation;
pub mod config;
pub mod context_list;
pub mod correlation;
mod csv;
pub mod error;
pub mod explore;
pub mod export;
pub mod front;
pub mod objectives;
pub mod progress;
pub mod seeds;
pub mod sensitivity;
pub mod setup;
pub mod solution_trials;
pub mod space;
pub mod table;

/// The adaptation algorithms lab runs trials for (re-exported for the CLI).
pub use analysis;
pub use config::{ConfigError, Experiment, Vocabulary};
pub use error::Error;
pub use evaluate;
pub use explore::{ExploreEnd, Observer, explore};
pub use store::{Store, StoreError};
