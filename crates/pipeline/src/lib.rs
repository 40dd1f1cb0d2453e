//! gaitlab's stages over walking trials, as library calls: configs, then
//! explore → sensitivity → correlate → adapt / adapt-eval, and the data of
//! a store's report. Each stage is a `run(plan, &mut Store, &dyn Evaluator,
//! &mut dyn Observer)`: its maths are `analysis`'s, its tables `store`'s,
//! its trials run by whatever [`evaluate::Evaluator`] it is given (so it is
//! tested with synthetic robots in milliseconds), its progress watched by
//! an observer.
//!
//! - [`config`]: experiment configs, validated as a whole;
//! - [`space`]: tuned parameters, genome scaling; [`objectives`]: features →
//!   the optimizer's objective vector; [`seeds`]: independent random streams;
//! - [`explore`]: the exploration loop (D_t, D_Pf), resumable; [`front`]:
//!   which final non-dominated individuals are stored as the front;
//! - [`sensitivity`]: X_Pf_all × Θ_s → D_s and its tables;
//! - [`correlation`]: the parameters that matter, the next experiment config;
//! - [`adaptation`]: one unknown context (`adapt`), or many (`adapt-eval`);
//! - [`solution_trials`]: stored solutions re-tested in given contexts,
//!   committed in batches (D_s, adaptation trials);
//! - [`setup`]: a stored experiment's trials; [`report`]: a store's report data;
//! - [`study`]: the thesis's studies as recipes, our tables beside its;
//! - [`progress`]: bars and summaries; [`export`]: CSV; [`table`]: result
//!   tables as Markdown and CSV; [`context_list`]: `slope=0:12:1` lists.
//!
//! # Exploring a config through the library
//!
//! What `gaitlab explore configs/quick.toml` does, on a smaller budget
//! (4 individuals × 1 generation of 1-s trials per slope). The command
//! itself prepares with [`explore::job`] and runs on the evaluator an
//! [`evaluate::Runner`] chooses (threads here, or an MPI job).
//!
//! ```
//! use pipeline::explore::{self, ExploreEnd, Silent};
//! use pipeline::{Vocabulary, config};
//!
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/quick.toml");
//! let text = std::fs::read_to_string(&path)?
//!     .replace("population = 16", "population = 4")
//!     .replace("generations = 6", "generations = 1")
//!     .replace("duration = 5.0", "duration = 1.0");
//! let experiment = config::parse(&path, text, &Vocabulary::builtin())?;
//!
//! let folder = std::env::temp_dir().join(format!("pipeline-example-{}", std::process::id()));
//! let mut store = explore::open_store(&folder.join("quick.sqlite"), &experiment)?;
//! let evaluator = experiment.setup().evaluator(&experiment.contexts.points, 2, &folder)?;
//! let ExploreEnd::Complete(contexts) =
//!     explore::run(&experiment, &mut store, evaluator.as_ref(), &mut Silent)?
//! else {
//!     unreachable!("Silent never stops an exploration")
//! };
//! let labels: Vec<&str> = contexts.iter().map(|c| c.label.as_str()).collect();
//! assert_eq!(labels, ["slope=0", "slope=2", "slope=4"]);
//! assert!(contexts.iter().all(|c| c.totals.trials == 4));
//! // Every trial is in the store.
//! assert_eq!(store.run_totals()?.trials, 12);
//! # std::fs::remove_dir_all(&folder)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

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
pub mod report;
pub mod seeds;
pub mod sensitivity;
pub mod setup;
pub mod solution_trials;
pub mod space;
pub mod study;
pub mod table;

/// The maths of the stages and the ways to run their trials.
pub use analysis;
pub use config::{ConfigError, Experiment, Vocabulary};
pub use error::Error;
pub use evaluate;
pub use explore::{ExploreEnd, Observer};
pub use store::{Store, StoreError, StudyRecord};
