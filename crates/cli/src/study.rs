//! `gaitlab study NAME --scale S`: one of the thesis's studies
//! (data/studies.toml) at a chosen scale: its stages, each the very command
//! a user would type, on one store (a rerun resumes each), then our tables
//! beside the thesis's published ones (data/thesis-tables.toml).

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use pipeline::study::{self, Scale};
use pipeline::table::{Table, output_path, write_atomic};
use pipeline::{Store, StudyRecord};

use crate::CliError;
use crate::chain::{command, stage, strings, with_workers};
use crate::common::{pipeline_error, print_and_save, store_error};

#[derive(clap::Args)]
pub struct Args {
    /// The study (data/studies.toml): darwin-slopes, icub-friction.
    name: String,
    /// tiny (minutes), small (tens of minutes), medium (hours) or thesis
    /// (the thesis's budget: days on 2 cores); see docs/studies.
    #[arg(long, value_name = "tiny|small|medium|thesis", default_value = "small")]
    scale: String,
    /// Run store [default: runs/<study>-<scale>.sqlite]; the scaled config is
    /// written beside it (<store>.config.toml).
    #[arg(long, value_name = "FILE")]
    store: Option<PathBuf>,
    /// Trials run at once [default: every core].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    workers: Option<usize>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let recipe = study::find(&args.name).map_err(pipeline_error)?;
    let scale: Scale = args.scale.parse().map_err(pipeline_error)?;
    let store = args
        .store
        .clone()
        .unwrap_or_else(|| Path::new("runs").join(format!("{}-{scale}.sqlite", recipe.name)));
    let config = output_path(&store, "config", "toml");
    let text = recipe.scaled_config(Path::new(""), scale).map_err(pipeline_error)?;
    if let Some(folder) = store.parent().filter(|f| !f.as_os_str().is_empty()) {
        std::fs::create_dir_all(folder)
            .map_err(|e| CliError::Failed(anyhow!("creating {}: {e}", folder.display())))?;
    }
    if std::fs::read_to_string(&config).ok().as_deref() != Some(text.as_str()) {
        write_atomic(&config, text.as_bytes())
            .map_err(|e| CliError::Failed(anyhow!("writing {}: {e}", config.display())))?;
    }
    let (store_text, config_text) = (store.display().to_string(), config.display().to_string());
    let workers = |argv: &[&str]| with_workers(strings(argv), args.workers);
    println!("study {}: {} (scale {scale}; config {config_text})", recipe.name, recipe.about);

    stage(&format!("1. Exploration of {} at scale {scale}", recipe.config.display()));
    crate::explore::run(command(workers(&["explore", &config_text, "--store", &store_text]))?)?;
    let opened = Store::open_existing(&store).map_err(store_error)?;
    let record = StudyRecord { name: recipe.name.clone(), scale: scale.to_string() };
    opened.record_study(&record).map_err(store_error)?;
    let mut ours = vec![fronts(&opened, recipe.min_speed)?];
    drop(opened);

    stage("2. Sensitivity: every front solution in every explored context (D_s)");
    let min_speed = recipe.min_speed.map(|m| m.to_string());
    let mut argv = vec!["sensitivity", store_text.as_str()];
    if let Some(m) = &min_speed {
        argv.extend(["--min-speed", m]);
    }
    let sensitivity: crate::sensitivity::Args = command(workers(&argv))?;
    let Some((summary, input)) = crate::sensitivity::execute(&sensitivity)? else {
        return Ok(()); // an MPI worker rank: rank 0 prints
    };
    crate::sensitivity::print_summary(&summary, &store);
    let tables = pipeline::sensitivity::tables::tables(&input);
    print_and_save(&tables, &store)?;
    ours.extend(tables);

    let mut adapt_eval_error = None;
    if let Some(eval) = recipe.adapt_eval(scale) {
        stage("3. Adaptation evaluated at unknown contexts: ID vs random vs naive");
        let requirements = eval.requirements.join(",");
        let c_s = eval.c_s.map(|c| c.to_string());
        let success_speed = study::SUCCESS_SPEED.to_string();
        let mut argv = vec![
            "adapt-eval",
            store_text.as_str(),
            "--unknown",
            &eval.unknown,
            "--requirements",
            &requirements,
            "--min-speed",
            &success_speed,
        ];
        if let Some(reduced) = &eval.reduced {
            argv.extend(["--reduced", reduced]);
        }
        if let Some(c_s) = &c_s {
            argv.extend(["--c-s", c_s]);
        }
        match crate::adapt_eval::execute(&command(workers(&argv))?) {
            Ok(tables) => ours.extend(tables.into_iter().flatten()),
            // E.g. no solution of D_s walks: the earlier stages' tables
            // still stand beside the thesis's; the error ends the command.
            Err(error) => {
                println!(
                    "adapt-eval stopped (the error follows at the end): its tables are left out"
                );
                adapt_eval_error = Some(error);
            }
        }
    }

    stage("Beside the thesis: each of our tables with the thesis's published one");
    let side_by_side = recipe.side_by_side(&ours);
    if side_by_side.is_empty() {
        return Err(CliError::Failed(anyhow!("no table of {} to compare", recipe.name)));
    }
    print_and_save(&side_by_side, &store)?;
    adapt_eval_error.map_or(Ok(()), Err)
}

/// Thesis Table 5.17's statistics of the stored fronts, printed.
fn fronts(store: &Store, min_speed: Option<f64>) -> Result<Table, CliError> {
    let table = study::fronts_table(store, min_speed).map_err(pipeline_error)?;
    println!("{}\n\n{}", table.title, table.markdown());
    Ok(table)
}
