//! Experiments over walking trials: configs, the run store (SQLite), the
//! exploration phase (one NSGA-II per context, every trial stored), and the
//! analyses and adaptation that follow it.
//!
//! Everything here works on a trial *function* (`Fn(&[f64], &Context) ->
//! TrialOutcome`), so it is tested with synthetic robots in milliseconds;
//! [`backend`] plugs in MuJoCo.
//!
//! - [`config`]: experiment configs, validated as a whole;
//! - [`space`]: tuned parameters, genome scaling;
//! - [`objectives`]: features → the optimizer's objective vector;
//! - [`evaluate`]: how a batch of trials runs (threads), failure isolation;
//! - [`explore`]: the exploration loop, resumable;
//! - [`front`]: which final non-dominated individuals are stored as the front;
//! - [`progress`]: bars and summaries; [`export`]: CSV.
//! - [`sensitivity`]: X_Pf_all × Θ_s → D_s and its tables;
//! - [`solution_trials`]: stored solutions re-tested in given contexts,
//!   committed in batches (D_s, adaptation trials);
//! - [`setup`]: a stored experiment's trial setup; [`table`]: result tables
//!   as Markdown and CSV; [`context_list`]: `slope=0:12:1` lists.
//! - [`external`]: trials run by worker processes of any program (another
//!   simulator, the real robot) over a JSON-lines protocol, or by an operator;
//! - `mpi` (cargo feature `mpi`): batches evaluated on MPI worker ranks.

pub mod adaptation;
pub mod backend;
pub mod config;
pub mod context_list;
pub mod correlation;
mod csv;
pub mod error;
pub mod evaluate;
pub mod explore;
pub mod export;
pub mod external;
pub mod front;
#[cfg(feature = "mpi")]
pub mod mpi;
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
pub use error::LabError;
pub use evaluate::{Evaluator, ThreadPoolEvaluator, TrialResult};
pub use explore::{ExploreEnd, Observer, explore};
pub use store::{Store, StoreError};
