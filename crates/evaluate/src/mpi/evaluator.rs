//! [`MpiEvaluator`]: the [`Evaluator`] that rank 0 hands to any command
//! (exploration, sensitivity, adaptation trials): batches go to the worker
//! ranks, results come back in batch order.

use features::Context;

use super::dispatcher::{dispatch, stop_workers};
use super::link::WorldLink;
use crate::{Evaluator, Stopped, TrialResult};

/// Evaluates batches on ranks `1..size` of the world; lives on rank 0.
///
/// Dropping it tells the workers to stop, so every way out of a command on
/// rank 0 (done, a store error, a refused store) releases them and the job
/// ends cleanly instead of leaving them waiting for trials.
pub struct MpiEvaluator<'w> {
    link: WorldLink<'w>,
    ranks: usize,
}

impl<'w> MpiEvaluator<'w> {
    /// Made by [`super::Mpi::evaluator`], which checks the rank and size.
    pub(super) fn new(link: WorldLink<'w>, ranks: usize) -> Self {
        MpiEvaluator { link, ranks }
    }
}

impl Evaluator for MpiEvaluator<'_> {
    fn evaluate(
        &self,
        batch: &[Vec<f64>],
        context: &Context,
        on_done: &(dyn Fn(&TrialResult) + Sync),
    ) -> Result<Vec<TrialResult>, Stopped> {
        Ok(dispatch(&self.link, self.ranks, batch, context, on_done))
    }

    /// One trial at a time per worker rank.
    fn workers(&self) -> usize {
        self.ranks - 1
    }
}

impl Drop for MpiEvaluator<'_> {
    fn drop(&mut self) {
        stop_workers(&self.link, self.ranks);
    }
}
