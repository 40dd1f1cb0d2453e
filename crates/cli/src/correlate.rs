//! `gaitlab correlate STORE`: the correlation analysis of an exploration's
//! trials (thesis Tables 5.13–5.14), the automatic choice of parameters,
//! pruned ranges, and optionally the next experiment config.

use std::path::PathBuf;

use features::Context;
use pipeline::analysis::correlation::{REDUNDANCY, Rule, Weights};
use pipeline::correlation::{self, ChoiceSettings};
use pipeline::table::rounded;
use pipeline::{Store, Vocabulary};

use crate::CliError;
use crate::common::store_error;
use crate::common::{pipeline_error, print_and_save};
use crate::error::usage;
use crate::params::parse_assignment;

#[derive(clap::Args)]
pub struct Args {
    /// Run store written by `gaitlab explore`.
    pub(crate) store: PathBuf,
    /// Analyse the trials of this explored context only, e.g. --context slope=0
    /// (repeat for several variables) [default: every trial of the store].
    #[arg(long = "context", value_name = "NAME=VALUE")]
    pub(crate) context: Vec<String>,
    /// Keep the K parameters with the best scores.
    #[arg(long, value_name = "K", conflicts_with = "threshold", allow_negative_numbers = true)]
    pub(crate) select: Option<usize>,
    /// Keep the parameters whose score is above T [default: 0, above average].
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub(crate) threshold: Option<f64>,
    /// Column weights of the score, e.g. cv=0.5,objectives=1,success=1,others=0.5 (the defaults).
    #[arg(long, value_name = "NAME=W,...")]
    pub(crate) weights: Option<String>,
    /// |r| with a kept parameter at which a parameter counts as its repeat.
    #[arg(long, value_name = "R", default_value_t = REDUNDANCY, allow_negative_numbers = true)]
    pub(crate) redundancy: f64,
    /// Bins per range for pruning always-failing values.
    #[arg(long, value_name = "N", default_value_t = 10, allow_negative_numbers = true)]
    pub(crate) bins: usize,
    /// Write the next experiment config (kept parameters, pruned ranges) here,
    /// with its base parameters beside it (NAME.params.toml).
    #[arg(long, value_name = "NEW_CONFIG")]
    pub(crate) out: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let weights = match &args.weights {
        Some(text) => Weights::parse(text).map_err(usage)?,
        None => Weights::default(),
    };
    let rule = match (args.select, args.threshold) {
        (Some(0), _) => return Err(usage("--select 0: keep at least one parameter")),
        (Some(k), _) => Rule::Top(k),
        (None, Some(t)) if !t.is_finite() => {
            return Err(usage(format!("--threshold {t}: must be a finite number")));
        }
        (None, Some(t)) => Rule::Threshold(t),
        (None, None) => Rule::default(),
    };
    if !(0.0..=1.0).contains(&args.redundancy) {
        return Err(usage(format!("--redundancy {}: must be in [0, 1]", args.redundancy)));
    }
    if args.bins == 0 {
        return Err(usage("--bins must be at least 1"));
    }
    let context = if args.context.is_empty() {
        None
    } else {
        let mut context = Context::new();
        for assignment in &args.context {
            let (name, value) = parse_assignment(assignment, "--context")?;
            context.insert(name, value);
        }
        Some(context)
    };
    if let Some(out) = &args.out {
        // Checked before any work, so that a bad --out writes nothing.
        let folder =
            out.parent().filter(|f| !f.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
        if !folder.is_dir() {
            return Err(usage(format!(
                "--out {}: folder {} does not exist",
                out.display(),
                folder.display()
            )));
        }
    }
    let mut store = Store::open_existing(&args.store).map_err(store_error)?;
    let settings = ChoiceSettings { weights, rule, redundancy: args.redundancy, bins: args.bins };
    let plan = correlation::Plan { context, settings };
    let (explored, analysis) = correlation::run(&plan, &mut store).map_err(pipeline_error)?;

    let mut tables =
        correlation::tables(&analysis.correlations, &explored.scope, &explored.suffix()).to_vec();
    tables.push(analysis.choice_table(&explored));
    print_and_save(&tables, &args.store)?;
    println!();
    println!(
        "weights: cv {}, objectives {}, success {}, others {} (penalty); {}",
        weights.cv,
        weights.objectives,
        weights.success,
        weights.others,
        match rule {
            Rule::Top(k) => format!("keep the {k} best"),
            Rule::Threshold(t) => format!("keep scores above {t}"),
        }
    );
    for choice in &analysis.choices {
        let name = &explored.data.params[choice.param];
        let range = explored.ranges[choice.param];
        let pruned = analysis.pruned[choice.param]
            .map(|p| {
                if p.all_failed {
                    "range kept (no trial succeeded in it)".to_owned()
                } else if p.dropped_low + p.dropped_high == 0 {
                    format!("range [{}, {}] kept (no always-failing outer bin)", range.0, range.1)
                } else {
                    format!(
                        "range [{}, {}] → [{}, {}]",
                        range.0,
                        range.1,
                        rounded(p.min, 4),
                        rounded(p.max, 4)
                    )
                }
            })
            .unwrap_or_default();
        println!(
            "{} {name}: score {:.3} = cv {:+.3} + objectives {:+.3} + success {:+.3} + others {:+.3}; {}{}",
            if choice.kept { "keep" } else { "drop" },
            choice.score,
            choice.terms[0],
            choice.terms[1],
            choice.terms[2],
            choice.terms[3],
            choice.reason,
            if pruned.is_empty() { String::new() } else { format!("; {pruned}") }
        );
    }
    if let Some(out) = &args.out {
        let written = correlation::next_config::write(
            &store,
            &explored,
            &analysis,
            out,
            &Vocabulary::builtin(),
        )
        .map_err(pipeline_error)?;
        println!();
        println!(
            "next experiment: {} (base parameters: {}; dropped parameters fixed at trial {}: {})",
            written.config.display(),
            written.params.display(),
            written.best_trial,
            written
                .fixed
                .iter()
                .map(|(id, v)| format!("{id} = {}", rounded(*v, 4)))
                .collect::<Vec<_>>()
                .join(", ")
        );
        println!("  gaitlab explore {}", written.config.display());
    }
    Ok(())
}
