//! The correlation analysis of an exploration's trials D_t (thesis 4.5,
//! Tables 5.13–5.14): which tuned parameters matter, and their pruned
//! ranges for the next experiment (the thesis's stage 1 → stage 2 step).
//!
//! - [`stats`]: σ, cv, Pearson's r;
//! - [`matrix`]: Table 5.13 and its centred form;
//! - [`choice`]: weighted scores, top K or threshold, no redundant twins;
//! - [`prune`]: dropping always-failing outer bins of a range.

pub mod choice;
pub mod matrix;
pub mod prune;
pub mod stats;

pub use choice::{Choice, REDUNDANCY, Rule, Weights, choose};
pub use matrix::{Correlations, Dataset, ParamStats, Trial, center, correlate};
pub use prune::{Pruned, prune};
