//! What an external trial costs gaitlab: the round trip of one request to a
//! worker that answers at once (tests/fixtures/external/echo.py), with the
//! shape of a real experiment (the CPG's 20 parameters, the 10 built-in
//! features), next to one MuJoCo trial of configs/quick.toml.
//!
//!     cargo bench -p pipeline --bench protocol
//!     GAITLAB_BENCH_TRIALS=20000 cargo bench -p pipeline --bench protocol

use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use evaluate::external::protocol::{self, Contract};
use features::Context;
use pipeline::Vocabulary;

/// An external config declaring what the MuJoCo experiment has.
fn echo_config(experiment: &pipeline::Experiment) -> String {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/external");
    let mut text = format!(
        "objectives = [\"v_mean\", \"tau_mean\"]\nseed = 1\n[context]\nname = \"slope\"\nvalues = [0]\n\
         [trial]\nduration = {:?}\n[nsga2]\npopulation = 4\ngenerations = 1\n\
         [backend]\nkind = \"external\"\ncommand = [\"python3\", \"echo.py\"]\ncwd = {:?}\n\
         contexts = [{{ name = \"slope\", min = -20.0, max = 20.0 }}]\nparameters = [\n",
        experiment.trial.duration,
        fixtures.display().to_string()
    );
    for spec in experiment.space.specs {
        writeln!(
            text,
            "  {{ name = {:?}, min = {:?}, max = {:?}, unit = {:?} }},",
            spec.id, spec.min, spec.max, spec.unit
        )
        .unwrap();
    }
    text.push_str("]\nfeatures = [\n");
    for feature in features::catalog() {
        let direction = serde_json::to_value(feature.direction).unwrap();
        writeln!(text, "  {{ name = {:?}, direction = {direction} }},", feature.name).unwrap();
    }
    text + "]\n"
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    let trials: usize = std::env::var("GAITLAB_BENCH_TRIALS")
        .map_or(5000, |t| t.parse().expect("GAITLAB_BENCH_TRIALS: a count"));
    let quick = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/quick.toml");
    let experiment =
        pipeline::config::load(&quick, &Vocabulary::builtin()).unwrap_or_else(|e| panic!("{e}"));
    let params = experiment.space.full_vector(&vec![0.5; experiment.space.n_var()]);
    let context = Context::from([("slope".to_owned(), 0.0)]);

    // One MuJoCo trial (mid-range tuned parameters, flat floor), best of 3.
    let robot = experiment.load_robot().expect("robot loads");
    let trial = experiment.setup().sim_trial(&robot);
    let mujoco = (0..3)
        .map(|_| {
            let start = Instant::now();
            std::hint::black_box(trial(&params, &context));
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);

    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-protocol");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("echo.toml");
    std::fs::write(&path, echo_config(&experiment)).unwrap();
    let echo =
        pipeline::config::load(&path, &Vocabulary::builtin()).unwrap_or_else(|e| panic!("{e}"));

    // gaitlab's own share: writing the request, reading and checking the answer.
    let names: Vec<&str> = echo.space.specs.iter().map(|s| s.id).collect();
    let contract = Contract {
        features: features::catalog().iter().map(|f| f.name.to_owned()).collect(),
        duration: echo.trial.duration,
        penalty: echo.trial.penalty,
    };
    let body: serde_json::Map<String, serde_json::Value> =
        features::catalog().iter().map(|f| (f.name.to_owned(), serde_json::json!(0.5))).collect();
    let answer = serde_json::json!({ "id": 1, "success": true, "features": body }).to_string();
    let start = Instant::now();
    for id in 0..trials as u64 {
        std::hint::black_box(protocol::request(id, &names, &params, &context, echo.trial.duration));
        std::hint::black_box(protocol::answer(&answer, 1, &contract).unwrap());
    }
    let codec = start.elapsed().as_secs_f64() / trials as f64;

    println!(
        "external trial overhead: {} parameters, {} features, a worker answering at once",
        names.len(),
        contract.features.len()
    );
    println!("{:>8} {:>14} {:>12}", "workers", "µs per trial", "trials/s");
    let mut single = None;
    for workers in [1, 2] {
        let evaluator = echo.setup().evaluator(&[], workers, &dir.join("logs")).unwrap();
        let batch = vec![params.clone(); 100];
        // Batches of 100, as a generation; the median batch is reported.
        let per_trial: Vec<f64> = (0..trials.div_ceil(100))
            .map(|_| {
                let start = Instant::now();
                let results = evaluator.evaluate(&batch, &context, &|_| {}).unwrap();
                assert!(
                    results.iter().all(|r| r.outcome.success),
                    "the echo worker answers every trial"
                );
                start.elapsed().as_secs_f64() / batch.len() as f64
            })
            .collect();
        let seconds = median(per_trial);
        single.get_or_insert(seconds);
        println!("{workers:>8} {:>14.1} {:>12.0}", seconds * 1e6, 1.0 / seconds);
    }
    let single = single.expect("measured");
    println!("of which gaitlab's JSON encoding and answer checks: {:.1} µs", codec * 1e6);
    println!(
        "MuJoCo trial of configs/quick.toml ({} s walk, one core): {:.3} s; one external round trip is {:.3}% of it",
        experiment.trial.duration,
        mujoco,
        100.0 * single / mujoco
    );
}
