//! MPI evaluation (cargo feature `mpi`): one command runs as an MPI job;
//! rank 0 runs the command itself (optimizer, store) and evaluates its
//! batches through an [`MpiEvaluator`], every other rank [`Mpi::serve`]s
//! trials. As Sferes2's MPI `eval`, it is an evaluation strategy beside the
//! thread pool, so any command that evaluates through an [`Evaluator`]
//! works over MPI unchanged, with the same results.
//!
//! - [`messages`]: the orders and replies, as bytes (f64 bit-exact);
//! - [`link`]: moving bytes between ranks (polling, so waiting ranks sleep);
//! - [`dispatcher`]: rank 0 hands out one trial at a time to free workers;
//! - [`worker`]: a worker's loop;
//! - [`evaluator`]: the [`Evaluator`] over the dispatcher;
//! - [`launch`]: how tests and benchmarks start `mpirun` on this machine;
//! - [`job`]: a batch command as an MPI job (what `--mpi` runs).
//!
//! Failures: in MPI a dead rank ends the whole job (mpirun kills the
//! others). A panic that unwinds past [`Mpi::abort_on_panic`] calls
//! `MPI_Abort` rather than reaching `MPI_Finalize`, where it would wait
//! forever for ranks still waiting on it. The store's per-generation commit
//! is the recovery: the same command, rerun, resumes (docs/mpi.md).
//!
//! [`Evaluator`]: crate::Evaluator

pub mod dispatcher;
pub mod evaluator;
pub mod job;
pub mod launch;
pub mod link;
pub mod messages;
pub mod worker;

use std::panic::{AssertUnwindSafe, catch_unwind};

use features::{Context, TrialOutcome};
use mpi::collective::CommunicatorCollectives;
use mpi::environment::Universe;
use mpi::topology::{Communicator, SimpleCommunicator};

use crate::ErrorShape;
pub use evaluator::MpiEvaluator;
use link::WorldLink;

/// The exit status of a job aborted after a panic (Rust's own for panics).
pub const PANIC_EXIT_CODE: i32 = 101;

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum MpiError {
    #[error("MPI is already initialized in this process (one MPI session per process)")]
    AlreadyInitialized,
    #[error(
        "--mpi needs at least 2 MPI ranks (rank 0 runs the command and the store, the others run trials), \
         but this job has {size}: start it with `mpirun -n N` (N ≥ 2; see docs/mpi.md)"
    )]
    TooFewRanks { size: usize },
    #[error("only rank 0 evaluates batches; this is rank {rank}")]
    NotRoot { rank: usize },
}

/// This process's part in an MPI job, from `MPI_Init` to `MPI_Finalize`
/// (when dropped).
pub struct Mpi {
    world: SimpleCommunicator,
    // Dropped last: finalizes MPI.
    _universe: Universe,
}

impl Mpi {
    /// Initializes MPI. Only this thread may make MPI calls afterwards
    /// (`MPI_THREAD_SINGLE`): rank 0's progress and store work need none.
    pub fn init() -> Result<Mpi, MpiError> {
        let universe = mpi::initialize().ok_or(MpiError::AlreadyInitialized)?;
        Ok(Mpi { world: universe.world(), _universe: universe })
    }

    pub fn rank(&self) -> usize {
        usize::try_from(self.world.rank()).expect("ranks are not negative")
    }

    /// Ranks in the job, rank 0 included.
    pub fn size(&self) -> usize {
        usize::try_from(self.world.size()).expect("sizes are not negative")
    }

    pub fn is_root(&self) -> bool {
        self.rank() == 0
    }

    /// The node this rank runs on (`MPI_Get_processor_name`), for messages.
    pub fn host(&self) -> String {
        mpi::environment::processor_name().unwrap_or_else(|_| "(unnamed host)".into())
    }

    /// Every rank's status after its set-up (0: ready; else the exit code
    /// it will end with), by rank, on every rank. Collective: every rank
    /// calls it once, so a rank that cannot take part (its config or
    /// robot failed to load there) stops the job cleanly instead of
    /// leaving the others waiting for it.
    pub fn gather_status(&self, status: i32) -> Vec<i32> {
        let mut all = vec![0i32; self.size()];
        self.world.all_gather_into(&status, &mut all[..]);
        all
    }

    /// Rank 0's evaluator over the other ranks.
    pub fn evaluator(&self) -> Result<MpiEvaluator<'_>, MpiError> {
        if !self.is_root() {
            return Err(MpiError::NotRoot { rank: self.rank() });
        }
        if self.size() < 2 {
            return Err(MpiError::TooFewRanks { size: self.size() });
        }
        Ok(MpiEvaluator::new(WorldLink::new(&self.world), self.size()))
    }

    /// A worker rank's part: runs the trials rank 0 sends until its
    /// evaluator is dropped; returns how many ran here.
    pub fn serve<F>(&self, trial: &F, shape: &ErrorShape) -> usize
    where
        F: Fn(&[f64], &Context) -> TrialOutcome + ?Sized,
    {
        worker::serve(&WorldLink::new(&self.world), trial, shape)
    }

    /// Runs `body`; a panic escaping it (not one inside a trial: those are
    /// failed trials) aborts the whole job with [`PANIC_EXIT_CODE`].
    /// Unwinding further would drop the session, and `MPI_Finalize` waits
    /// for the other ranks, which wait for this one: the job would hang.
    pub fn abort_on_panic<T>(&self, body: impl FnOnce() -> T) -> T {
        match catch_unwind(AssertUnwindSafe(body)) {
            Ok(value) => value,
            // The panic hook has printed the message already.
            Err(_) => self.abort_job("panicked"),
        }
    }

    /// Ends the whole job with [`PANIC_EXIT_CODE`] after printing why: this
    /// rank cannot go on (its trials' backend failed for good).
    pub fn abort(&self, message: &str) -> ! {
        eprintln!("gaitlab: {message}");
        self.abort_job("stopped")
    }

    fn abort_job(&self, what: &str) -> ! {
        eprintln!("gaitlab: rank {} on {} {what}: aborting the MPI job", self.rank(), self.host());
        self.world.abort(PANIC_EXIT_CODE)
    }
}
