//! `gaitlab adapt STORE --context NAME=VALUE --requirements R`: the online
//! adaptation to one unknown terrain (thesis Chapter 6): x_id walks there,
//! the terrain is identified (θ_id), x* is chosen on D_id and walks there.

use std::path::PathBuf;

use evaluate::Evaluator;
use evaluate::external::ManualTrial;
use pipeline::Store;
use pipeline::adaptation;
use pipeline::adaptation::online::{self, AdaptPlan};
use pipeline::analysis::Fallback;
use pipeline::progress::TrialsProgress;
use pipeline::sensitivity::dataset::{self, Dataset};
use pipeline::solution_trials::StoredTrial;
use pipeline::table::{Table, Value, rounded};

use crate::CliError;
use crate::common::store_error;
use crate::common::{IdentificationArgs, min_speed, pipeline_error, workers};

#[derive(clap::Args)]
pub struct Args {
    /// Run store with a sensitivity dataset D_s (`gaitlab sensitivity`).
    pub(crate) store: PathBuf,
    /// The unknown context θ_new, e.g. --context slope=3 (the variables of D_s:
    /// --context height=1.75,mass=76.5 for several).
    #[arg(long, value_name = "NAME=VALUE")]
    pub(crate) context: String,
    /// Requirements: speed, balanced-friction, balanced-slope, or a TOML file
    /// with hierarchy = ["feature", ...] and weights = [w, ...].
    #[arg(long, value_name = "R")]
    pub(crate) requirements: String,
    #[command(flatten)]
    pub(crate) identification: IdentificationArgs,
    /// Also run the naive choice (no identification: Alg. 8 over all of D_s) there, for comparison.
    #[arg(long)]
    pub(crate) naive: bool,
    /// Trials at the unknown context at most, x_id's included: after a fall
    /// or a walk slower than --min-speed, another choice at a neighbouring
    /// context (2: the thesis's, no feedback).
    #[arg(long, value_name = "K", default_value_t = adaptation::evaluation::DEFAULT_MAX_TRIALS)]
    pub(crate) max_trials: usize,
    /// m/s: a final walk slower than this calls for feedback.
    #[arg(long, value_name = "V", default_value_t = 0.0075, allow_negative_numbers = true)]
    pub(crate) min_speed: f64,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    pub(crate) json: bool,
    /// Trials run at once [default: every core].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub(crate) workers: Option<usize>,
    /// The trials are run by hand (a robot without a software link): each
    /// parameter set to run is printed, and the operator types the measured
    /// features or gives a JSON file of them (docs/external-trials.md).
    #[arg(long, conflicts_with = "workers")]
    pub(crate) manual: bool,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let context = pipeline::context_list::one_context(&args.context, "--context")
        .map_err(crate::error::usage)?;
    let workers = workers(args.workers)?;
    let min_speed = min_speed(Some(args.min_speed))?.expect("given");
    adaptation::evaluation::check_max_trials(args.max_trials).map_err(crate::error::usage)?;
    let mut store = Store::open_existing(&args.store).map_err(store_error)?;
    let dataset = dataset::load(&store).map_err(pipeline_error)?;
    let unknown = dataset.key(&context, &args.context, "--context").map_err(pipeline_error)?;
    let requirements = adaptation::requirements::parse(&args.requirements, &dataset.data)
        .map_err(pipeline_error)?;
    let options = args.identification.options(&store, &dataset)?;
    let identification = format!(
        "identification: c_s = {}, c_d = {}, mode {}, features {}",
        options.min_successes,
        options.dispersion_ratio,
        args.identification.mode,
        args.identification.describe_features(&options, &dataset)
    );
    let backend = pipeline::setup::stored_backend(&store).map_err(pipeline_error)?;
    let evaluator: Box<dyn Evaluator> = if args.manual {
        // Prompts go to stderr, so that stdout holds the report (or JSON) alone.
        Box::new(ManualTrial::for_setup(
            &backend.setup,
            std::io::BufReader::new(std::io::stdin()),
            std::io::stderr(),
        ))
    } else {
        backend.evaluator(&[context], &format!("--context {}", args.context), workers)?
    };
    let mut progress = TrialsProgress::new("adapt", false, std::io::sink());
    let plan = AdaptPlan {
        dataset,
        unknown,
        options,
        requirements,
        naive: args.naive,
        max_trials: args.max_trials,
        min_speed,
    };
    let result = online::run(&plan, &mut store, evaluator.as_ref(), &mut progress)
        .map_err(pipeline_error)?;
    if args.json {
        println!("{}", online::report(&store, &plan, &result).map_err(pipeline_error)?);
        return Ok(());
    }
    let AdaptPlan { dataset, options, requirements, .. } = plan;
    let report = Report {
        store: &store,
        dataset: &dataset,
        result: &result,
        duration: backend.setup.trial.duration,
        identification,
    };
    print!("{}", report.text(&requirements, &options)?);
    Ok(())
}

struct Report<'a> {
    store: &'a Store,
    dataset: &'a Dataset,
    result: &'a online::Online,
    duration: f64,
    /// The identification settings, as people read them.
    identification: String,
}

/// One line per fallback a step took: `   fallback (Alg. 8): …`.
fn fallback_lines(fallbacks: &[Fallback]) -> String {
    fallbacks.iter().map(|f| format!("   fallback ({}): {f}\n", f.algorithm())).collect()
}

/// `walked the whole 5 s` or `fall at 1.23 s`.
pub(crate) fn walk(trial: &StoredTrial, duration: f64) -> String {
    match (&trial.failure, trial.fall_time) {
        (None, _) => format!("walked the whole {duration} s"),
        (Some(kind), Some(time)) => format!("{kind} at {time:.2} s of {duration} s"),
        (Some(kind), None) => kind.to_string(),
    }
}

impl Report<'_> {
    fn label(&self, key: pipeline::analysis::ContextKey) -> String {
        self.dataset.label(key)
    }

    fn params(&self, solution: usize) -> Result<Vec<(String, f64)>, CliError> {
        pipeline::setup::tuned_params(self.store, &self.dataset.solutions[solution].params)
            .map_err(pipeline_error)
    }

    /// The features worth showing: v_mean, the requirements', the torque objective.
    fn features(&self, requirements: &adaptation::NamedRequirements) -> Vec<String> {
        let mut names = vec!["v_mean".to_owned()];
        names.extend(requirements.requirements.stages().iter().map(|s| s.feature.clone()));
        names.extend(pipeline::sensitivity::torque_objective(self.store).ok().flatten());
        let mut unique = Vec::new();
        for name in names {
            if !unique.contains(&name) && self.dataset.data.feature_index(&name).is_some() {
                unique.push(name);
            }
        }
        unique
    }

    fn text(
        &self,
        requirements: &adaptation::NamedRequirements,
        options: &pipeline::analysis::IdentificationOptions,
    ) -> Result<String, CliError> {
        let r = self.result;
        let data = &self.dataset.data;
        let unknown = self.label(r.unknown);
        let contexts: Vec<String> = data.contexts().iter().map(|c| c.to_string()).collect();
        let id = &r.id_solution;
        let mut out = format!(
            "D_s: {} solutions × {} contexts ({} = {}); unknown context θ_new: {unknown}\n{}\n\n",
            self.dataset.solutions.len(),
            contexts.len(),
            self.dataset.variables.join(", "),
            contexts.join(", "),
            self.identification
        );
        out += &format!(
            "1. identification solution x_id = solution {} (front {}): walked in {} of {} contexts of D_s, dispersion {:.4} ({:.0}% of the most dispersed)\n",
            id.solution,
            self.dataset.solutions[id.solution].front,
            id.successes,
            contexts.len(),
            id.dispersion,
            100.0 * id.ratio,
        );
        out += &fallback_lines(&id.fallbacks(options));
        out +=
            &format!("   its trial at {unknown}: {} (b_new)\n", walk(&r.id_trial, self.duration));
        out += &format!(
            "2. identified context θ_id: {} (nearest of x_id's D_s rows to b_new: distance {:.4} in normalized features)\n",
            self.label(r.identified.context),
            r.identified.distance,
        );
        out += &fallback_lines(&r.identified.fallbacks(data, r.id_trial.success));
        let describe = |params: Vec<(String, f64)>| {
            params
                .iter()
                .map(|(id, v)| format!("{id} = {}", rounded(*v, 4)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        out += &format!(
            "3. chosen solution x* = solution {} (front {}), requirements {} ({}):\n",
            r.selection.solution,
            self.dataset.solutions[r.selection.solution].front,
            requirements.name,
            requirements.describe(),
        );
        out += &fallback_lines(&r.selection.fallbacks());
        out += &format!("   {}\n", describe(self.params(r.selection.solution)?));
        out +=
            &format!("4. its trial at {unknown}: {} (b*)\n", walk(&r.final_trial, self.duration));
        for (k, step) in r.feedback.iter().enumerate() {
            out += &format!(
                "{}. feedback (the last walk fell or was slower than the minimum speed): θ = {}, solution {} (front {}): its trial at {unknown}: {}\n",
                5 + k,
                self.label(step.context),
                step.selection.solution,
                self.dataset.solutions[step.selection.solution].front,
                walk(&step.trial, self.duration),
            );
            out += &fallback_lines(&step.selection.fallbacks());
            out += &format!("   {}\n", describe(self.params(step.selection.solution)?));
        }
        if !r.feedback.is_empty() {
            let (solution, trial) = r.kept();
            out += &format!(
                "kept: solution {solution}, the best of the {} final trials at {unknown} by the requirements ({})\n",
                1 + r.feedback.len(),
                walk(trial, self.duration),
            );
        }
        if let Some((naive, trial)) = &r.naive {
            out += &format!(
                "naive choice (no identification; Alg. 8 over all of D_s): solution {}: {}\n",
                naive.solution,
                describe(self.params(naive.solution)?),
            );
            out += &fallback_lines(&naive.fallbacks());
            out += &format!("   its trial at {unknown}: {}\n", walk(trial, self.duration));
        }
        out += &format!(
            "decision: {:.3} ms (x_id, θ_id, x*{}; the trials excluded)\n\n",
            r.decision.as_secs_f64() * 1e3,
            if r.naive.is_some() { " and the naive choice" } else { "" }
        );
        let theta = self.label(r.identified.context);
        let mut header = vec![
            "feature".to_owned(),
            format!("x_id at {unknown} (b_new)"),
            format!("x_id in D_s at {theta}"),
            format!("x* in D_s at {theta}"),
            format!("x* at {unknown} (b*)"),
        ];
        if r.naive.is_some() {
            header.push(format!("naive at {unknown}"));
        }
        let mut table = Table::new("adapt", "", header);
        for feature in self.features(requirements) {
            let f = data.feature_index(&feature).expect("filtered to D_s features");
            let unit = features::feature_info(&feature).map_or("", |i| i.unit);
            let mut row = vec![
                Value::text(if unit.is_empty() || unit == "1" {
                    feature.clone()
                } else {
                    format!("{feature} ({unit})")
                }),
                Value::real(r.id_trial.penalized.get(&feature).copied().flatten(), 4),
                Value::real(data.value(r.identified.row, f), 4),
                Value::real(data.value(r.selection.row, f), 4),
                Value::real(r.final_trial.penalized.get(&feature).copied().flatten(), 4),
            ];
            if let Some((_, trial)) = &r.naive {
                row.push(Value::real(trial.penalized.get(&feature).copied().flatten(), 4));
            }
            table.rows.push(row);
        }
        out += &table.markdown();
        Ok(out)
    }
}
