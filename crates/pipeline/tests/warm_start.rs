//! `nsga2.warm_start` on the toy world: off (or absent) changes nothing;
//! `"neighbours"` starts each context from the stored fronts of the contexts
//! before it, nearest first, and stays deterministic across worker counts
//! and interruptions.

mod common;

use std::ops::ControlFlow;

use common::*;
use pipeline::config::WarmStart;
use pipeline::explore::{ExploreEnd, GenerationReport, Observer, Silent};
use store::Store;
use testkit::{count, dump, scratch};

fn with_warm_start(value: &str) -> String {
    CONFIG.replace("[nsga2]\n", &format!("[nsga2]\nwarm_start = \"{value}\"\n"))
}

/// The genomes of one generation of one context, in batch order.
fn generation_genomes(path: &std::path::Path, context: i64, generation: i64) -> Vec<Vec<f64>> {
    let conn = store::inspect::open(path);
    let mut statement = conn
        .prepare(
            "SELECT t.individual, tp.genome FROM trials t
               JOIN trial_params tp ON tp.trial_id = t.trial_id
               JOIN parameters p ON p.param_index = tp.param_index
              WHERE t.context_id = ?1 AND t.generation = ?2
              ORDER BY t.individual, p.genome_index",
        )
        .unwrap();
    let mut genomes: Vec<Vec<f64>> = Vec::new();
    let rows = statement.query_map([context, generation], |r| Ok((r.get(0)?, r.get(1)?))).unwrap();
    for row in rows {
        let (individual, gene): (usize, f64) = row.unwrap();
        if genomes.len() == individual {
            genomes.push(Vec::new());
        }
        genomes[individual].push(gene);
    }
    genomes
}

fn front_genomes(path: &std::path::Path, context: usize) -> Vec<Vec<f64>> {
    Store::open_existing(path).unwrap().front_genomes(context).unwrap()
}

/// The dump without the config text, the one row where the two configs differ.
fn dump_without_config_text(path: &std::path::Path) -> Vec<String> {
    let lines: Vec<String> = dump(path).lines().map(str::to_owned).collect();
    let kept: Vec<String> = lines.iter().filter(|l| !l.contains("[nsga2]")).cloned().collect();
    assert_eq!(kept.len() + 1, lines.len(), "the config text is one row");
    kept
}

#[test]
fn off_is_the_default_and_leaves_the_store_and_its_experiment_unchanged() {
    let dir = scratch!("warm-off");
    let absent = experiment(&dir, CONFIG);
    assert_eq!(absent.warm_start, WarmStart::Off);
    assert!(absent.canonical()["nsga2"].get("warm_start").is_none());
    let off = experiment(&dir, &with_warm_start("off"));
    assert_eq!(off.canonical(), absent.canonical(), "`off` is stored as before the option");

    let (before, after) = (dir.join("absent.sqlite"), dir.join("off.sqlite"));
    run_silent(&absent, &before, 2);
    run_silent(&off, &after, 2);
    assert_eq!(dump_without_config_text(&before), dump_without_config_text(&after));
    // A store made without the key resumes under a config that says `off`.
    Store::open_exploration(&before, &off.description()).unwrap();

    // The comparison can fail: a warm start changes the store.
    let on = experiment(&dir, &with_warm_start("neighbours"));
    assert_eq!(on.canonical()["nsga2"]["warm_start"], "neighbours");
    let warm = dir.join("warm.sqlite");
    run_silent(&on, &warm, 2);
    assert_ne!(dump_without_config_text(&before), dump_without_config_text(&warm));
}

#[test]
fn a_warm_context_starts_from_the_fronts_before_it_nearest_first() {
    let dir = scratch!("warm-on");
    let on = experiment(&dir, &with_warm_start("neighbours"));
    let cold = experiment(&dir, CONFIG);
    let (warm_path, cold_path) = (dir.join("warm.sqlite"), dir.join("cold.sqlite"));
    run_silent(&on, &warm_path, 2);
    run_silent(&cold, &cold_path, 2);

    // The first context has nothing before it: as cold.
    assert_eq!(generation_genomes(&warm_path, 0, 0), generation_genomes(&cold_path, 0, 0));
    let front0 = front_genomes(&warm_path, 0);
    assert!(!front0.is_empty() && front0.len() < 8, "{front0:?}");
    let first = generation_genomes(&warm_path, 1, 0);
    assert_eq!(first.len(), 8);
    assert_eq!(first[..front0.len()], front0[..], "context 1 starts from context 0's front");
    // The rest is random, from context 1's own stream: the cold start's first genomes.
    let cold_first = generation_genomes(&cold_path, 1, 0);
    assert_eq!(first[front0.len()..], cold_first[..8 - front0.len()]);

    // Context 2 (slope 8) takes slope 4's front before slope 0's, each genome once.
    let front1 = front_genomes(&warm_path, 1);
    assert!(!front1.is_empty() && front1 != front0);
    let mut expected: Vec<Vec<f64>> = Vec::new();
    for genome in front1.iter().chain(&front0) {
        if expected.len() < 8 && !expected.contains(genome) {
            expected.push(genome.clone());
        }
    }
    let third = generation_genomes(&warm_path, 2, 0);
    assert_eq!(third[..expected.len()], expected[..]);
}

#[test]
fn a_warm_start_gives_identical_stores_with_1_and_2_workers() {
    let dir = scratch!("warm-workers");
    let on = experiment(&dir, &with_warm_start("neighbours"));
    let (one, two) = (dir.join("one.sqlite"), dir.join("two.sqlite"));
    run_silent(&on, &one, 1);
    run_silent(&on, &two, 2);
    assert_eq!(count(&one, "SELECT count(*) FROM trials"), 3 * 6 * 8);
    assert_eq!(dump(&one), dump(&two));
}

/// Stops the run after `stop_after` committed generations.
struct StopAfter(usize);

impl Observer for StopAfter {
    fn generation_done(&mut self, _report: &GenerationReport) -> ControlFlow<()> {
        self.0 -= 1;
        if self.0 == 0 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    }
}

#[test]
fn a_warm_run_stopped_and_resumed_gives_the_uninterrupted_store() {
    let dir = scratch!("warm-resume");
    let on = experiment(&dir, &with_warm_start("neighbours"));
    let whole = dir.join("whole.sqlite");
    run_silent(&on, &whole, 2);
    // Right after the first context's front, and inside the second context.
    for stop_after in [6, 7, 13] {
        let resumed = dir.join(format!("resumed-{stop_after}.sqlite"));
        let end = run(&on, &resumed, 2, toy_trial, &mut StopAfter(stop_after));
        assert_eq!(end, ExploreEnd::Stopped);
        assert_ne!(dump(&whole), dump(&resumed));
        let end = run(&on, &resumed, 1, toy_trial, &mut Silent);
        assert!(matches!(end, ExploreEnd::Complete(_)));
        assert_eq!(dump(&whole), dump(&resumed), "stopped after {stop_after} generations");
    }
}

#[test]
fn an_unknown_warm_start_is_refused_with_the_allowed_values() {
    let dir = scratch!("warm-unknown");
    let path = write_config(&dir, &with_warm_start("nearest"));
    let message = pipeline::config::load(&path, &vocabulary()).err().expect("rejected").to_string();
    assert!(message.contains("off") && message.contains("neighbours"), "{message}");
}
