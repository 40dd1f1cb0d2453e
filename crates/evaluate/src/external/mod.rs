//! External trials: any program that receives controller parameters, runs
//! a locomotion trial and outputs features (thesis 8.4.2) can stand in for
//! the MuJoCo trial: another simulator, a controller in another language,
//! or the physical robot. gaitlab starts N worker processes of a command
//! the config names and talks to each over stdin/stdout, one JSON object
//! per line (docs/external-trials.md).
//!
//! - [`spec`]: a validated backend (command and declarations);
//! - [`protocol`]: the messages and the answer contract, as pure functions;
//! - [`worker`]: one worker process (handshake, one trial, kill);
//! - `process`: how worker processes are started so that they end with gaitlab;
//! - [`pool`]: N workers and the retry policy;
//! - [`evaluator`]: the [`Evaluator`](crate::Evaluator) over the pool;
//! - [`manual`]: trials run by an operator, typed in.
//!
//! [`TrialSetup::evaluator`](crate::TrialSetup::evaluator) is where a
//! command gets its evaluator, MuJoCo's or this one, so every command runs
//! unchanged on an external backend.

pub mod evaluator;
pub mod manual;
pub mod pool;
mod process;
pub mod protocol;
pub mod spec;
pub mod worker;

pub use evaluator::ExternalEvaluator;
pub use manual::{ManualTrial, OPERATOR};
pub use spec::ExternalBackend;
pub use worker::StartError;
