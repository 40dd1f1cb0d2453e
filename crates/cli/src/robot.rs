//! `gaitlab robot MAP`: the robot check (`sim::check_robot`) a user runs on
//! a robot before exploring it. Exit 0 when it passes, 1 when it finds a
//! problem (the report says which), 2 when the joint map cannot be loaded.

use std::path::PathBuf;

use anyhow::anyhow;
use control::{ControllerKind, Role};
use serde_json::{Value, json};
use sim::{RobotCheck, StartPose, Verdict};

use crate::CliError;
use crate::error::usage;

#[derive(clap::Args)]
pub struct Args {
    /// A joint-map file naming its MJCF (`model = "…"`), an MJCF file (with --joint-map) or a built-in robot name.
    map: String,
    /// Joint map of an MJCF robot (TOML).
    #[arg(long)]
    joint_map: Option<PathBuf>,
    /// Check only this controller (repeatable) [default: every controller].
    #[arg(long = "controller", value_name = "NAME")]
    controllers: Vec<String>,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let robot = sim::Robot::load(&args.map, args.joint_map.as_deref()).map_err(usage)?;
    let controllers = controllers(&args.controllers)?;
    let check = sim::check_robot(&robot, &controllers).map_err(|e| CliError::Failed(anyhow!(e)))?;
    if args.json {
        println!("{}", report(&check));
    } else {
        print!("{check}");
    }
    match check.problems().len() {
        0 => Ok(()),
        n => Err(CliError::Failed(anyhow!(
            "the robot check found {n} problem{} in {} (see above)",
            if n == 1 { "" } else { "s" },
            args.map
        ))),
    }
}

/// The controllers named (every one without a name).
fn controllers(names: &[String]) -> Result<Vec<&'static dyn ControllerKind>, CliError> {
    if names.is_empty() {
        return Ok(control::controllers().to_vec());
    }
    names
        .iter()
        .map(|name| {
            control::controller(name).ok_or_else(|| {
                let allowed: Vec<_> = control::controllers().iter().map(|k| k.name()).collect();
                usage(format!(
                    "--controller {name}: unknown controller; allowed: {}",
                    allowed.join(", ")
                ))
            })
        })
        .collect()
}

/// The check as JSON: the report's findings, its warnings and problems.
fn report(check: &RobotCheck) -> Value {
    let names = |roles: &[Role]| roles.iter().map(|role| role.name()).collect::<Vec<_>>();
    let size = check.size.map(|size| {
        json!({
            "leg_length": size.leg_length,
            "hip_width": size.hip_width,
            "foot": size.foot,
            "com_height": size.com_height,
            "pendulum_time": size.pendulum_time(),
        })
    });
    let start = match &check.start {
        StartPose::Keyframe { name, fallback } => json!({ "keyframe": name, "fallback": fallback }),
        StartPose::Reference => json!({ "keyframe": null, "fallback": true }),
    };
    let roles: Vec<Value> = check
        .roles
        .iter()
        .map(|line| {
            json!({
                "role": line.role.name(),
                "joint": line.joint,
                "sign": line.sign,
                "offset": line.offset,
                "actuator": line.actuator,
                "torque": line.torque,
            })
        })
        .collect();
    let held: Vec<Value> = check
        .held
        .iter()
        .map(|line| {
            json!({
                "joint": line.joint,
                "angle": line.angle,
                "fixed": line.fixed,
                "actuator": line.actuator,
            })
        })
        .collect();
    let margins: Vec<Value> = check
        .margins
        .iter()
        .map(|margin| {
            json!({
                "joints": margin.joints,
                "stiffness": margin.stiffness,
                "gravity": margin.gravity,
                "ratio": margin.ratio(),
            })
        })
        .collect();
    let directions: Vec<Value> = check
        .directions
        .iter()
        .map(|direction| {
            let (verdict, value) = match direction.verdict {
                Verdict::Right => ("right", None),
                Verdict::Wrong => ("wrong", None),
                Verdict::Unclear(cosine) => ("unclear", Some(cosine)),
                Verdict::Tilted(degrees) => ("tilted", Some(degrees)),
            };
            json!({
                "role": direction.role.map(Role::name),
                "expected": direction.expected,
                "verdict": verdict,
                "value": value,
            })
        })
        .collect();
    let controllers: Vec<Value> = check
        .controllers
        .iter()
        .map(|line| {
            let stand = line.stand.as_ref().map(|stand| {
                json!({
                    "neutral": stand.neutral,
                    "fall_time": stand.fell.as_ref().map(|(time, _)| time),
                    "reason": stand.fell.as_ref().map(|(_, reason)| reason),
                    "drift": stand.drift,
                    "tilt": stand.tilt,
                    "sink": stand.sink,
                })
            });
            json!({
                "name": line.name,
                "missing": names(&line.missing),
                "without": names(&line.without),
                "params": line.params.as_ref().ok().map(ToString::to_string),
                "params_error": line.params.as_ref().err(),
                "stand": stand,
            })
        })
        .collect();
    json!({
        "robot": check.robot,
        "passed": check.passed(),
        "mass": check.mass,
        "size": size,
        "start": start,
        "roles": roles,
        "held": held,
        "margins": margins,
        "feed_forward": check.feed_forward,
        "directions": directions,
        "controllers": controllers,
        "warnings": check.warnings(),
        "problems": check.problems(),
    })
}
