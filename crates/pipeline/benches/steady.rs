//! `trial.stop = "steady"` (thesis 8.5.4) against full-length trials on
//! `configs/quick.toml` (5-s trials) and on the same config with the
//! thesis's 20-s trials: the exploration's time with each, and how far the
//! front found with steady trials is from the one found with full trials,
//! both fronts walked again at full length (best v_mean and hypervolume per
//! context, the reference point the worst of both fronts plus a tenth of
//! their range).
//!
//!     cargo bench -p pipeline --bench steady
//!
//! `GAITLAB_STEADY_TOLERANCE=0.05` sets `trial.steady_tolerance`,
//! `GAITLAB_BENCH_WORKERS` the workers (2).

mod common;

use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

use common::{cpu_seconds, load_average};
use evaluate::{Evaluator, TrialResult};
use moo::Direction;
use pipeline::explore::{self, ExploreEnd, Observer};
use pipeline::objectives::objective_vector;
use pipeline::{Experiment, Store, Vocabulary};

/// Simulated seconds, trials, and trials the steady stop ended before the
/// `asked` duration.
struct Tally {
    asked: f64,
    counts: Mutex<(f64, usize, usize)>,
}

impl Observer for Tally {
    fn trial_done(&self, result: &TrialResult) {
        let outcome = &result.outcome;
        let mut counts = self.counts.lock().unwrap();
        counts.0 += outcome.fall_time.unwrap_or(outcome.duration);
        counts.1 += 1;
        counts.2 += usize::from(outcome.success && outcome.duration < self.asked);
    }
}

fn main() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/quick.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let workers: usize =
        std::env::var("GAITLAB_BENCH_WORKERS").map_or(2, |w| w.parse().expect("a worker count"));
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-steady");
    std::fs::create_dir_all(&dir).unwrap();
    let stop = match std::env::var("GAITLAB_STEADY_TOLERANCE") {
        Ok(tolerance) => format!("stop = \"steady\"\nsteady_tolerance = {tolerance}"),
        Err(_) => "stop = \"steady\"".to_owned(),
    };
    println!(
        "configs/quick.toml, full-length against steady trials ({}), {workers} workers, load \
         average {}",
        stop.replace('\n', ", "),
        load_average()
    );
    for duration in [5.0, 20.0] {
        let full_text = text.replace("duration = 5.0", &format!("duration = {duration:.1}"));
        let steady_text = full_text.replace("[trial]\n", &format!("[trial]\n{stop}\n"));
        assert_ne!(steady_text, full_text, "quick.toml has a [trial] table");
        let parse = |text: &str| {
            pipeline::config::parse(&path, text.to_owned(), &Vocabulary::builtin())
                .unwrap_or_else(|e| panic!("{e}"))
        };
        let (full, steady) = (parse(&full_text), parse(&steady_text));
        println!("\n{duration}-s trials:");
        println!(
            "{:<8} {:>7} {:>12} {:>8} {:>8} {:>8}",
            "trials", "count", "ended early", "sim-s", "wall-s", "CPU-s"
        );
        // Both fronts are walked again by full-length trials.
        let again = full.setup().evaluator(&full.contexts.points, workers, &dir).unwrap();
        let mut fronts = Vec::new();
        for (label, experiment) in [("full", &full), ("steady", &steady)] {
            let store_path = dir.join(format!("{label}-{duration}.sqlite"));
            let _ = std::fs::remove_file(&store_path);
            let mut store = explore::open_store(&store_path, experiment).unwrap();
            let evaluator =
                experiment.setup().evaluator(&experiment.contexts.points, workers, &dir).unwrap();
            let mut tally = Tally { asked: duration, counts: Mutex::default() };
            let (start, cpu) = (Instant::now(), cpu_seconds());
            let end = explore::run(experiment, &mut store, evaluator.as_ref(), &mut tally).unwrap();
            let (wall, cpu) = (start.elapsed().as_secs_f64(), cpu_seconds() - cpu);
            assert!(matches!(end, ExploreEnd::Complete(_)));
            let (sim, count, early) = *tally.counts.lock().unwrap();
            println!("{label:<8} {count:>7} {early:>12} {sim:>8.0} {wall:>8.1} {cpu:>8.1}");
            fronts.push(front_at_full_length(&store, &full, again.as_ref()));
            let _ = std::fs::remove_file(&store_path);
        }
        compare(&full, &fronts[0], &fronts[1]);
    }
}

/// Each context's stored front walked again with full-length trials: its
/// objective vectors (minimized: maximized objectives negated).
fn front_at_full_length(
    store: &Store,
    full: &Experiment,
    evaluator: &dyn Evaluator,
) -> Vec<Vec<Vec<f64>>> {
    let members = store.front_members().unwrap();
    full.contexts
        .points
        .iter()
        .enumerate()
        .map(|(context_id, context)| {
            let params: Vec<Vec<f64>> = members
                .iter()
                .filter(|m| m.context_id == context_id as i64)
                .map(|m| m.params.clone())
                .collect();
            let results = evaluator.evaluate(&params, context, &|_| {}).unwrap();
            results
                .iter()
                .map(|r| {
                    let values = objective_vector(&full.objectives, &r.outcome);
                    values
                        .iter()
                        .zip(&full.objectives)
                        .map(|(v, o)| if o.direction == Direction::Maximize { -v } else { *v })
                        .collect()
                })
                .collect()
        })
        .collect()
}

fn compare(full: &Experiment, with_full: &[Vec<Vec<f64>>], with_steady: &[Vec<Vec<f64>>]) {
    let speed = full.objectives.iter().position(|o| o.feature == "v_mean").expect("v_mean");
    println!("fronts walked again at full length:");
    println!(
        "{:<10} {:>16} {:>18} {:>20} {:>17}",
        "context", "front full/steady", "best v_mean full", "best v_mean steady", "HV steady/full"
    );
    for (c, context) in full.contexts.points.iter().enumerate() {
        let (a, b) = (&with_full[c], &with_steady[c]);
        let both: Vec<&Vec<f64>> =
            a.iter().chain(b).filter(|p| p.iter().all(|v| v.abs() < 1e6)).collect();
        let reference: Vec<f64> = (0..full.objectives.len())
            .map(|k| {
                let values = both.iter().map(|p| p[k]);
                let (low, high) = values
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
                high + 0.1 * (high - low).max(1e-9)
            })
            .collect();
        let best =
            |front: &[Vec<f64>]| front.iter().map(|p| -p[speed]).fold(f64::NEG_INFINITY, f64::max);
        let (hv_full, hv_steady) =
            (moo::hypervolume(a, &reference), moo::hypervolume(b, &reference));
        println!(
            "{:<10} {:>16} {:>18.4} {:>20.4} {:>17.3}",
            features::context_label(context),
            format!("{}/{}", a.len(), b.len()),
            best(a),
            best(b),
            hv_steady / hv_full
        );
    }
}
