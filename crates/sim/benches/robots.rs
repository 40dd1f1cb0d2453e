//! `cargo bench -p sim --bench robots`: every robot with every controller's
//! default parameters (the shipped files on darwin and icub, the values
//! derived from the body on ROBOTIS OP3 and Unitree H1): how the neutral
//! pose stands (the robot check's 3-s stand: torso drift and tilt) and how
//! the default walk does on flat ground over 20 s (survival time, v_mean),
//! with the CPU time of the walk.
//!
//! OP3 and H1 come from `../shared/robots` (see models/op3.joints.toml and
//! models/h1.joints.toml); without it they are skipped with a message, and
//! under `CI=true` the benchmark fails.

use std::path::Path;
use std::time::Instant;

use features::Context;
use sim::{Robot, TrialSettings, check_robot, run_trial};

fn main() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let op3 = repo.join("models/op3.joints.toml");
    let h1 = repo.join("models/h1.joints.toml");
    let robots = [
        ("darwin", "darwin".to_string()),
        ("icub", "icub".to_string()),
        ("OP3", op3.display().to_string()),
        ("H1", h1.display().to_string()),
    ];
    let settings = TrialSettings::default();
    println!(
        "{:<7} {:<7} {:<34} {:>24} {:>24} {:>8}",
        "robot",
        "control",
        "parameters",
        "stand 3 s (drift, tilt)",
        "20-s walk (survival, v)",
        "CPU s"
    );
    for (label, name) in robots {
        let robot = match Robot::load(&name, None) {
            Ok(robot) => robot,
            Err(error) if std::env::var("CI").as_deref() == Ok("true") => {
                panic!("{label}: {error} (CI has ../shared/robots)")
            }
            Err(error) => {
                println!("{label:<7} SKIPPED: {error}");
                continue;
            }
        };
        let check = check_robot(&robot, control::controllers()).expect("the check runs");
        for line in check.controllers.iter().filter(|line| line.missing.is_empty()) {
            let kind = control::controller(line.name).unwrap();
            let stand = match &line.stand {
                Some(stand) => match &stand.fell {
                    Some((time, _)) => format!("fell at {time:.2} s"),
                    None => format!("{:.3} m, {:.1}°", stand.drift, stand.tilt),
                },
                None => "—".into(),
            };
            let (source, values) = match robot.default_params(kind) {
                Ok(defaults) => defaults,
                Err(error) => {
                    println!("{label:<7} {:<7} {error}", line.name);
                    continue;
                }
            };
            let clock = Instant::now();
            let outcome = run_trial(&robot, kind, &values, &Context::new(), &settings);
            let cpu = clock.elapsed().as_secs_f64();
            let survival = outcome.fall_time.unwrap_or(settings.duration);
            let v_mean = outcome.features.get("v_mean").copied().flatten().unwrap_or(f64::NAN);
            let walk = format!(
                "{survival:>5.2} s{} {v_mean:>7.3} m/s",
                if outcome.success { " (all)" } else { "      " }
            );
            let source = source.to_string();
            let source = source.rsplit('/').next().unwrap_or(&source).to_string();
            println!("{label:<7} {:<7} {source:<34} {stand:>24} {walk:>24} {cpu:>8.2}", line.name);
        }
    }
}
