//! Rank 0's side of a batch: hand out trials one at a time to whichever
//! worker is free, put each answer at its batch index.
//!
//! A static split (worker k gets trials k, k+n, …) would leave workers idle
//! behind one that drew the long trials: a trial ends at a fall after half
//! a second or walks the full duration, 40 times longer. One trial per
//! message costs a few microseconds, nothing next to a trial, so no
//! batching of jobs is needed to keep workers busy.
//!
//! Which worker ran a trial depends on timing; the results do not, because
//! a trial is a function of its parameters and context only, and each
//! answer is placed by index.

use features::Context;

use super::link::Link;
use super::messages::{Order, Reply};
use crate::TrialResult;

/// Runs `batch` on ranks `1..ranks` through `link`; results in batch order.
/// `on_done` is called as each answer arrives.
///
/// A malformed or unexpected answer is a bug, not a failed trial: it
/// panics, which the MPI session turns into an abort of the job.
pub fn dispatch(
    link: &dyn Link,
    ranks: usize,
    batch: &[Vec<f64>],
    context: &Context,
    on_done: &(dyn Fn(&TrialResult) + Sync),
) -> Vec<TrialResult> {
    assert!(ranks >= 2, "MPI evaluation needs at least one worker rank besides rank 0");
    let mut results: Vec<Option<TrialResult>> = vec![None; batch.len()];
    let mut next = 0..batch.len();
    // The trial each worker is running, by rank (rank 0 runs none).
    let mut running: Vec<Option<usize>> = vec![None; ranks];
    let send_next =
        |rank: usize, running: &mut Vec<Option<usize>>, next: &mut std::ops::Range<usize>| {
            running[rank] = next.next();
            if let Some(index) = running[rank] {
                let order = Order::Job {
                    index: index as u64,
                    params: batch[index].clone(),
                    context: context.clone(),
                };
                link.send(rank, &order.encode());
            }
        };
    for rank in 1..ranks {
        send_next(rank, &mut running, &mut next);
    }
    while running.iter().any(Option::is_some) {
        let (rank, bytes) = link.receive();
        let reply = Reply::decode(&bytes).unwrap_or_else(|error| panic!("rank {rank}: {error}"));
        let index =
            usize::try_from(reply.index).ok().filter(|&i| running.get(rank) == Some(&Some(i)));
        let index = index.unwrap_or_else(|| match running.get(rank).copied().flatten() {
            Some(given) => {
                panic!("rank {rank} answered trial {} but was running trial {given}", reply.index)
            }
            None => panic!("rank {rank} answered trial {} but was running none", reply.index),
        });
        on_done(&reply.result);
        results[index] = Some(reply.result);
        send_next(rank, &mut running, &mut next);
    }
    results.into_iter().map(|r| r.expect("every trial was answered")).collect()
}

/// Tells every worker that no more trials will come.
pub fn stop_workers(link: &dyn Link, ranks: usize) {
    let stop = Order::Stop.encode();
    for rank in 1..ranks {
        link.send(rank, &stop);
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;
    use std::sync::Mutex;
    use std::thread;
    use std::time::Duration;

    use features::{PenaltyMode, TrialOutcome};

    use super::*;
    use crate::mpi::link::channels::mesh;

    /// A worker that answers every job with v_mean = params[0] after
    /// sleeping params[1] ms, and records what it ran.
    fn fake_worker(link: &dyn Link, ran: &Mutex<Vec<(usize, u64)>>, rank: usize) {
        loop {
            let (from, bytes) = link.receive();
            assert_eq!(from, 0);
            match Order::decode(&bytes).unwrap() {
                Order::Stop => return,
                Order::Job { index, params, context } => {
                    thread::sleep(Duration::from_millis(params[1] as u64));
                    ran.lock().unwrap().push((rank, index));
                    let features =
                        [("v_mean".to_owned(), Some(params[0] + context["slope"]))].into();
                    let outcome = TrialOutcome::new(features, None, 1.0, PenaltyMode::TimeScaled);
                    let reply =
                        Reply { index, result: TrialResult { outcome, wall_time: params[1] } };
                    link.send(0, &reply.encode());
                }
            }
        }
    }

    #[test]
    fn answers_land_in_batch_order_and_free_workers_take_the_next_trial() {
        let links = mesh(3);
        let ran = Mutex::new(Vec::new());
        // Trial 0 is long; the other worker should run everything else meanwhile.
        let batch: Vec<Vec<f64>> =
            (0..8).map(|i| vec![i as f64, if i == 0 { 150.0 } else { 2.0 }]).collect();
        let context = Context::from([("slope".to_owned(), 0.5)]);
        let done = Mutex::new(0);
        thread::scope(|scope| {
            for (rank, link) in links.iter().enumerate().skip(1) {
                let ran = &ran;
                scope.spawn(move || fake_worker(link, ran, rank));
            }
            for _ in 0..2 {
                // Two batches through the same workers, as generations are.
                let results =
                    dispatch(&links[0], 3, &batch, &context, &|_| *done.lock().unwrap() += 1);
                let v: Vec<f64> =
                    results.iter().map(|r| r.outcome.features["v_mean"].unwrap()).collect();
                assert_eq!(v, (0..8).map(|i| i as f64 + 0.5).collect::<Vec<_>>());
            }
            stop_workers(&links[0], 3);
        });
        assert_eq!(*done.lock().unwrap(), 16);
        let mut per_rank = BTreeMap::new();
        for (rank, index) in ran.into_inner().unwrap() {
            per_rank.entry(rank).or_insert_with(Vec::new).push(index);
        }
        // Per batch, the rank that drew trial 0 ran it alone: dynamic, not k, k+2, ….
        let long = per_rank.values().find(|indices| indices.contains(&0)).unwrap();
        assert_eq!(long, &vec![0, 0]);
        assert_eq!(per_rank.values().map(Vec::len).sum::<usize>(), 16);
    }

    #[test]
    fn fewer_trials_than_workers_and_empty_batches() {
        let links = mesh(4);
        let ran = Mutex::new(Vec::new());
        thread::scope(|scope| {
            for (rank, link) in links.iter().enumerate().skip(1) {
                let ran = &ran;
                scope.spawn(move || fake_worker(link, ran, rank));
            }
            let context = Context::from([("slope".to_owned(), 0.0)]);
            assert!(dispatch(&links[0], 4, &[], &context, &|_| {}).is_empty());
            let results = dispatch(&links[0], 4, &[vec![7.0, 0.0]], &context, &|_| {});
            assert_eq!(results[0].outcome.features["v_mean"], Some(7.0));
            stop_workers(&links[0], 4);
        });
        assert_eq!(ran.into_inner().unwrap().len(), 1);
    }

    #[test]
    #[should_panic(expected = "rank 1 answered trial 5 but was running trial 0")]
    fn an_answer_to_another_trial_is_a_protocol_bug() {
        let links = mesh(2);
        thread::scope(|scope| {
            let worker = &links[1];
            scope.spawn(move || {
                let (_, bytes) = worker.receive();
                let Order::Job { .. } = Order::decode(&bytes).unwrap() else {
                    panic!("expected a job")
                };
                let outcome = TrialOutcome::new([].into(), None, 1.0, PenaltyMode::Fixed);
                worker.send(
                    0,
                    &Reply { index: 5, result: TrialResult { outcome, wall_time: 0.0 } }.encode(),
                );
            });
            dispatch(&links[0], 2, &[vec![1.0, 0.0]], &Context::new(), &|_| {});
        });
    }
}
