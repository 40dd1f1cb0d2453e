//! `gaitlab demo`: the whole pipeline on the built-in robot, small enough for
//! a few minutes on 2 cores: an exploration over a few slopes
//! (configs/quick.toml), the sensitivity analysis, then the adaptation to a
//! slope the exploration never walked, against the naive choice. Each stage
//! is the very command a user would type (shown), so a second run reuses
//! the finished store.

use std::path::{Path, PathBuf};

use anyhow::anyhow;

use crate::CliError;
use crate::chain::{command, stage, strings, with_workers};
use crate::error::usage;

#[derive(clap::Args)]
pub struct Args {
    /// The exploration's experiment config.
    #[arg(long, default_value = "configs/quick.toml")]
    pub(crate) config: PathBuf,
    /// Run store [default: runs/<config name>.sqlite].
    #[arg(long, value_name = "FILE")]
    pub(crate) store: Option<PathBuf>,
    /// The slope to adapt to, degrees (one the exploration did not walk).
    #[arg(long, default_value_t = 4.5, allow_negative_numbers = true)]
    pub(crate) slope: f64,
    /// The requirements of the adaptation (see `gaitlab adapt`).
    #[arg(long, value_name = "R", default_value = "balanced-slope")]
    pub(crate) requirements: String,
    /// Trials run at once [default: every core].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub(crate) workers: Option<usize>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    if !args.config.is_file() {
        return Err(usage(format!(
            "{} not found; run `gaitlab demo` from the repository root, or give --config",
            args.config.display()
        )));
    }
    if !args.slope.is_finite() {
        return Err(usage(format!("--slope {}: must be a number of degrees", args.slope)));
    }
    let stem = args.config.file_stem().map_or("demo".into(), |s| s.to_string_lossy().into_owned());
    let store =
        args.store.clone().unwrap_or_else(|| Path::new("runs").join(format!("{stem}.sqlite")));
    let store_text = store.display().to_string();
    let with_workers = |argv: Vec<String>| with_workers(argv, args.workers);

    stage(&format!(
        "1. Exploration: one NSGA-II per slope of {} tunes the CPG's parameters; every trial is stored",
        args.config.display()
    ));
    let config = args.config.display().to_string();
    crate::explore::run(command(with_workers(strings(&[
        "explore",
        &config,
        "--store",
        &store_text,
    ])))?)?;

    stage(
        "2. Sensitivity: every solution of every slope's Pareto front walks on every explored slope (D_s)",
    );
    let sensitivity: crate::sensitivity::Args =
        command(with_workers(strings(&["sensitivity", &store_text])))?;
    let (summary, input) =
        crate::sensitivity::execute(&sensitivity)?.expect("a local run finishes here");
    crate::sensitivity::print_summary(&summary, &store);
    let tables = pipeline::sensitivity::tables::tables(&input);
    for table in &tables {
        table
            .save_next_to(&store)
            .map_err(|e| CliError::Failed(anyhow!("writing {}: {e}", table.name)))?;
    }
    for table in tables
        .iter()
        .filter(|t| t.name == "sensitivity-success-rate" || t.name == "sensitivity-best-v_mean")
    {
        println!("{}\n\n{}", table.title, table.markdown());
    }

    let explored: Vec<String> =
        summary.contexts.iter().filter_map(|c| c.get("slope")).map(|v| v.to_string()).collect();
    let slope = format!("slope={}", args.slope);
    stage(&format!(
        "3. Adaptation to {slope}°, a slope the exploration never walked (it walked {}°): one trial of x_id there \
         identifies the slope, then the solution of D_s that best meets the requirements ({}) at that slope walks \
         it; the naive choice (the best over all of D_s, no identification) walks it too",
        explored.join("°, "),
        args.requirements
    ));
    // c_s = every context of this small D_s (the thesis's 10 needs 10 contexts or more).
    let c_s = summary.contexts.len().to_string();
    let adapt = strings(&[
        "adapt",
        &store_text,
        "--context",
        &slope,
        "--requirements",
        &args.requirements,
        "--naive",
        "--c-s",
        &c_s,
    ]);
    crate::adapt::run(command(with_workers(adapt))?)?;

    stage("Where it is");
    println!(
        "store (SQLite; `gaitlab export {store_text} --table trials|fronts|sensitivity|adaptation`): {store_text}"
    );
    println!(
        "sensitivity tables (CSV): {}",
        tables
            .iter()
            .map(|t| pipeline::table::output_path(&store, &t.name, "csv").display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "next: the thesis's evaluation over many slopes, ID vs random vs naive vs the best possible:"
    );
    println!(
        "  gaitlab adapt-eval {store_text} --unknown slope=0:5:0.5 --requirements speed,balanced-slope --oracle --c-s {c_s}"
    );
    Ok(())
}
