//! `gaitlab study NAME --scale S`: one of the thesis's studies
//! (data/studies.toml) at a chosen scale: its stages, each the very command
//! a user would type, on one store (a rerun resumes each; a study with a
//! stage 2 explores the config its correlation proposed into a second store
//! beside the first), then our tables beside the thesis's published ones
//! (data/thesis-tables.toml).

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
    /// The study (data/studies.toml): darwin-slopes, icub-friction,
    /// manikin-sizes, darwin-stage1.
    name: String,
    /// tiny (minutes), small (tens of minutes), medium (hours) or thesis
    /// (the thesis's budget: days on 2 cores); see docs/studies.
    #[arg(long, value_name = "tiny|small|medium|thesis", default_value = "small")]
    scale: String,
    /// Run store [default: runs/<study>-<scale>.sqlite]; the scaled config is
    /// written beside it (<store>.config.toml), and a stage 2 into
    /// <store stem>-stage2.sqlite.
    #[arg(long, value_name = "FILE")]
    store: Option<PathBuf>,
    /// Trials run at once [default: every core].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    workers: Option<usize>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let recipe = study::find(&args.name).map_err(pipeline_error)?;
    let scale: Scale = args.scale.parse().map_err(pipeline_error)?;
    let first = args
        .store
        .clone()
        .unwrap_or_else(|| Path::new("runs").join(format!("{}-{scale}.sqlite", recipe.name)));
    let text = recipe.scaled_config(Path::new(""), scale).map_err(pipeline_error)?;
    if let Some(folder) = first.parent().filter(|f| !f.as_os_str().is_empty()) {
        std::fs::create_dir_all(folder)
            .map_err(|e| CliError::Failed(anyhow!("creating {}: {e}", folder.display())))?;
    }
    let study = Study { recipe: &recipe, scale, workers: args.workers };
    println!(
        "study {}: {} (scale {scale}; config {})",
        recipe.name,
        recipe.about,
        output_path(&first, "config", "toml").display()
    );
    let mut step = Steps(0);
    step.next(&format!("Exploration of {} at scale {scale}", recipe.config.display()));
    let mut ours = study.explore(&first, &text, 1)?;
    let mut side_by_side = Vec::new();
    let (store, last) = match &recipe.correlate {
        None => (first.clone(), 1),
        Some(correlate) => {
            step.next(&format!(
                "Correlation of stage 1's trials: the {} parameters kept and the next config",
                correlate.select
            ));
            let proposed = output_path(&first, "stage2-proposed", "toml");
            let (first_text, proposed_text) =
                (first.display().to_string(), proposed.display().to_string());
            let select = correlate.select.to_string();
            crate::correlate::run(command(strings(&[
                "correlate",
                &first_text,
                "--select",
                &select,
                "--out",
                &proposed_text,
            ]))?)?;
            let opened = Store::open_existing(&first).map_err(store_error)?;
            ours.extend(
                study::stored::correlation_tables(&opened, correlate).map_err(pipeline_error)?,
            );
            side_by_side.extend(recipe.side_by_side(&ours, 1));
            let second = stage2_store(&first);
            let text = recipe.stage2_config(&proposed, scale).map_err(pipeline_error)?;
            step.next(&format!("Stage 2: exploration of the proposed config at scale {scale}"));
            ours = study.explore(&second, &text, 2)?;
            (second, 2)
        }
    };
    let store_text = store.display().to_string();
    let workers = |argv: &[&str]| with_workers(strings(argv), args.workers);

    step.next("Sensitivity: every front solution in every explored context (D_s)");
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
        step.next("Adaptation evaluated at unknown contexts: ID vs random vs naive");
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
    side_by_side.extend(recipe.side_by_side(&ours, last));
    if side_by_side.is_empty() {
        return Err(CliError::Failed(anyhow!("no table of {} to compare", recipe.name)));
    }
    print_and_save(&side_by_side, &first)?;
    adapt_eval_error.map_or(Ok(()), Err)
}

/// Stage 2's store, beside stage 1's: `runs/S.sqlite` → `runs/S-stage2.sqlite`.
fn stage2_store(first: &Path) -> PathBuf {
    let stem = first.file_stem().map_or("study".into(), |s| s.to_string_lossy().into_owned());
    first.with_file_name(format!("{stem}-stage2.sqlite"))
}

/// The numbered stage headings.
struct Steps(usize);

impl Steps {
    fn next(&mut self, title: &str) {
        self.0 += 1;
        stage(&format!("{}. {title}", self.0));
    }
}

struct Study<'a> {
    recipe: &'a study::Recipe,
    scale: Scale,
    workers: Option<usize>,
}

impl Study<'_> {
    /// Explores `text` (the scaled config, written beside the store as
    /// `<store>.config.toml`) into `store`, records the study and its
    /// `stage` there, and prints the fronts' table; that table.
    fn explore(&self, store: &Path, text: &str, stage: u8) -> Result<Vec<Table>, CliError> {
        let config = output_path(store, "config", "toml");
        if std::fs::read_to_string(&config).ok().as_deref() != Some(text) {
            write_atomic(&config, text.as_bytes())
                .map_err(|e| CliError::Failed(anyhow!("writing {}: {e}", config.display())))?;
        }
        let (store_text, config_text) = (store.display().to_string(), config.display().to_string());
        let argv = strings(&["explore", &config_text, "--store", &store_text]);
        crate::explore::run(command(with_workers(argv, self.workers))?)?;
        let opened = Store::open_existing(store).map_err(store_error)?;
        let record =
            StudyRecord { name: self.recipe.name.clone(), scale: self.scale.to_string(), stage };
        opened.record_study(&record).map_err(store_error)?;
        let table = study::fronts_table(&opened, self.recipe.min_speed).map_err(pipeline_error)?;
        println!("{}\n\n{}", table.title, table.markdown());
        Ok(vec![table])
    }
}
