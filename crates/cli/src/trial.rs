//! `gaitlab trial`: one walk, its outcome and features.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::Context as _;
use features::{Context, PenaltyMode, TrialOutcome, feature_info};
use serde_json::json;
use sim::{ParamSource, Recorder, Robot, TrialSettings};

use crate::CliError;
use crate::error::usage;
use crate::params::{load_params, parse_assignment};

#[derive(clap::Args)]
pub struct Args {
    /// Built-in robot name, an MJCF file (with --joint-map), or a joint-map file naming its MJCF.
    #[arg(long, default_value = "darwin")]
    robot: String,
    /// Joint map of an MJCF robot (TOML).
    #[arg(long)]
    joint_map: Option<PathBuf>,
    /// Controller name.
    #[arg(long, default_value = "cpg")]
    controller: String,
    /// Parameter file (default: the robot's own for this controller, else values derived from its body).
    #[arg(long)]
    params: Option<PathBuf>,
    /// Override one parameter, e.g. --param period=0.6 (repeatable).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    param: Vec<String>,
    /// Context value, e.g. --context slope=4 --context friction=0.6 (repeatable).
    #[arg(long = "context", value_name = "NAME=VALUE")]
    context: Vec<String>,
    /// Length of the walk, s (at most an hour).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    duration: f64,
    /// Controller period, s (a multiple of the 2-ms physics step).
    #[arg(long, default_value_t = 0.008, allow_negative_numbers = true)]
    control_period: f64,
    /// Failure penalty applied to the penalized features.
    #[arg(long, value_enum, default_value = "time-scaled")]
    penalty: Penalty,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Write the walk's time series (torso pose, joint angles, foot forces, CoP) to this CSV file.
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Penalty {
    Fixed,
    TimeScaled,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let robot = Robot::load(&args.robot, args.joint_map.as_deref()).map_err(usage)?;
    let kind = control::controller(&args.controller).ok_or_else(|| {
        let names: Vec<_> = control::controllers().iter().map(|k| k.name()).collect();
        usage(format!("unknown controller `{}`; allowed: {}", args.controller, names.join(", ")))
    })?;
    robot.check_controller(kind).map_err(usage)?;
    let (source, params) = load_params(&robot, kind, args.params.as_deref(), &args.param)?;
    let mut context = Context::new();
    for assignment in &args.context {
        let (name, value) = parse_assignment(assignment, "--context")?;
        context.insert(name, value);
    }
    robot.check_context(&context).map_err(usage)?;
    let penalty = match args.penalty {
        Penalty::Fixed => PenaltyMode::Fixed,
        Penalty::TimeScaled => PenaltyMode::TimeScaled,
    };
    let settings = TrialSettings {
        duration: args.duration,
        control_period: args.control_period,
        penalty,
        ..TrialSettings::default()
    };
    settings.check(&robot).map_err(usage)?;

    let mut recorder = match &args.record {
        Some(path) => Some(
            Recorder::create(path)
                .map_err(|e| usage(format!("cannot create {}: {e}", path.display())))?,
        ),
        None => None,
    };
    let outcome =
        sim::run_trial_recorded(&robot, kind, &params, &context, &settings, recorder.as_mut());
    if let (Some(recorder), Some(path)) = (recorder, &args.record) {
        recorder.finish().with_context(|| format!("writing {}", path.display()))?;
    }

    let named: BTreeMap<&str, f64> =
        kind.params().iter().map(|p| p.id).zip(params.iter().copied()).collect();
    if args.json {
        let report = json!({
            "robot": robot.name(),
            "controller": kind.name(),
            "params_source": source.to_string(),
            "success": outcome.success,
            "failure": outcome.failure,
            "reason": outcome.reason,
            "fall_time": outcome.fall_time,
            "duration": outcome.duration,
            "context": context,
            "params": named,
            "features": outcome.features,
            "penalized": outcome.penalized,
        });
        println!("{report}");
    } else {
        print!("{}", table(&robot, kind.name(), &source, &context, &outcome));
    }
    Ok(())
}

/// The human-readable report.
fn table(
    robot: &Robot,
    controller: &str,
    source: &ParamSource,
    context: &Context,
    outcome: &TrialOutcome,
) -> String {
    let context_text = if context.is_empty() {
        "flat floor, friction 1".to_string()
    } else {
        context.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(", ")
    };
    let verdict = match (outcome.failure, outcome.fall_time) {
        (None, _) => format!("walked the whole {} s", outcome.duration),
        (Some(kind), Some(time)) => {
            format!("{kind:?} at {time:.2} s of {} s", outcome.duration).to_lowercase()
        }
        (Some(kind), None) => format!("{kind:?}").to_lowercase(),
    };
    let mut text =
        format!("robot {}, controller {controller}, context: {context_text}\n", robot.name());
    text += &format!("parameters: {source}\n");
    text += &format!("outcome: {verdict}\n");
    if let Some(reason) = &outcome.reason {
        text += &format!("reason: {reason}\n");
    }
    text += &format!(
        "\n{:<18} {:>14} {:>14}  {:<9} {}\n",
        "feature", "measured", "penalized", "unit", "better"
    );
    let cell = |v: Option<f64>| v.map_or("null".to_string(), |x| format!("{x:.6}"));
    // Catalog order (speed first), then any other feature.
    let mut names: Vec<&String> = outcome.features.keys().collect();
    names.sort_by_key(|name| {
        features::catalog().iter().position(|f| f.name == name.as_str()).unwrap_or(usize::MAX)
    });
    for name in names {
        let value = &outcome.features[name];
        let info = feature_info(name);
        let unit = info.map_or("", |i| i.unit);
        let better = info.map_or("", |i| match i.direction {
            features::Direction::Maximize => "higher",
            features::Direction::Minimize => "lower",
        });
        let penalized = outcome.penalized.get(name).copied().flatten();
        text += &format!(
            "{name:<18} {:>14} {:>14}  {unit:<9} {better}\n",
            cell(*value),
            cell(penalized)
        );
    }
    text
}
