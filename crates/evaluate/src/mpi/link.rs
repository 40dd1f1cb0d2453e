//! Moving bytes between ranks: the [`Link`] the dispatcher and the worker
//! loop talk through, and its MPI implementation.
//!
//! The dispatcher and the worker loop only see a [`Link`], so their logic is
//! unit-tested in one process over channels; [`WorldLink`] is the one place
//! that calls MPI point-to-point functions.

use std::thread;
use std::time::{Duration, Instant};

use mpi::point_to_point::{Destination, MatchedReceiveVec, Source};
use mpi::topology::{Communicator, SimpleCommunicator};

/// Sends byte messages to ranks and receives them from any rank.
pub trait Link {
    fn send(&self, rank: usize, bytes: &[u8]);
    /// Waits for the next message from any rank: (sender rank, bytes).
    fn receive(&self) -> (usize, Vec<u8>);
}

/// How long to probe back to back before the first sleep: an answer that
/// comes within this time (a short trial; the next job, which rank 0 sends
/// as soon as it reads an answer) is picked up without a sleep's latency,
/// which is 50 µs or more on Linux whatever is asked.
const SPIN: Duration = Duration::from_micros(200);
const FIRST_PAUSE: Duration = Duration::from_micros(20);
/// The longest sleep between probes: at most this much latency per message
/// once a rank has waited long (trials take tens of milliseconds or more).
const LONGEST_PAUSE: Duration = Duration::from_millis(1);

/// Point-to-point messages over an MPI communicator.
pub struct WorldLink<'w> {
    world: &'w SimpleCommunicator,
}

impl<'w> WorldLink<'w> {
    pub fn new(world: &'w SimpleCommunicator) -> Self {
        WorldLink { world }
    }
}

impl Link for WorldLink<'_> {
    fn send(&self, rank: usize, bytes: &[u8]) {
        let rank = i32::try_from(rank).expect("MPI ranks fit in an i32");
        self.world.process_at_rank(rank).send(bytes);
    }

    /// Polls with a growing sleep instead of a blocking receive: MPI
    /// libraries busy-wait inside blocking calls, and a rank that waits
    /// (rank 0 between answers, a worker between generations) would then
    /// take a whole core from the workers that are running trials, which
    /// halves throughput when ranks share cores (`--oversubscribe`, or rank
    /// 0 on a worker's core).
    fn receive(&self) -> (usize, Vec<u8>) {
        let start = Instant::now();
        let mut pause = FIRST_PAUSE;
        loop {
            if let Some(probed) = self.world.any_process().immediate_matched_probe() {
                let (bytes, status) = probed.matched_receive_vec::<u8>();
                let rank =
                    usize::try_from(status.source_rank()).expect("a sender's rank is not negative");
                return (rank, bytes);
            }
            if start.elapsed() > SPIN {
                thread::sleep(pause);
                pause = (pause * 2).min(LONGEST_PAUSE);
            }
        }
    }
}

/// In-process links over channels, for the unit tests of the dispatcher
/// and the worker loop: `mesh(n)[rank]` is that rank's end.
#[cfg(test)]
pub(crate) mod channels {
    use std::sync::Mutex;
    use std::sync::mpsc::{Receiver, Sender, channel};

    use super::Link;

    pub struct ChannelLink {
        rank: usize,
        to: Vec<Sender<(usize, Vec<u8>)>>,
        inbox: Mutex<Receiver<(usize, Vec<u8>)>>,
    }

    pub fn mesh(ranks: usize) -> Vec<ChannelLink> {
        let (senders, receivers): (Vec<_>, Vec<_>) = (0..ranks).map(|_| channel()).unzip();
        receivers
            .into_iter()
            .enumerate()
            .map(|(rank, inbox)| ChannelLink {
                rank,
                to: senders.clone(),
                inbox: Mutex::new(inbox),
            })
            .collect()
    }

    impl Link for ChannelLink {
        fn send(&self, rank: usize, bytes: &[u8]) {
            self.to[rank].send((self.rank, bytes.to_vec())).expect("the other rank is alive");
        }
        fn receive(&self) -> (usize, Vec<u8>) {
            self.inbox.lock().unwrap().recv().expect("the other ranks are alive")
        }
    }
}
