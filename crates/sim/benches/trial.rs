//! `cargo bench -p sim --bench trial`: simulated seconds per wall second of
//! the default CPG walk on darwin (one thread) against bare `mj_step`
//! replaying the same controls, and the overhead of gaitlab's own code.

use features::Context;
use sim::{Robot, TrialSettings, step_rates};

fn main() {
    let robot = Robot::load("darwin", None).expect("darwin loads");
    let kind = control::controller("cpg").unwrap();
    let (_, values) =
        control::parse_param_file(include_str!("../../../params/cpg-darwin-default.toml")).unwrap();
    let params = control::resolve_params(kind.params(), &values).unwrap();
    let settings = TrialSettings::default();
    let rates = step_rates(&robot, kind, &params, &Context::new(), &settings, 5);
    let steps = 1.0 / robot.timestep();
    println!(
        "default CPG walk on darwin, {} s simulated, dt {} s, best of 5, one thread",
        rates.simulated,
        robot.timestep()
    );
    println!("{:<34} {:>12} {:>12}", "loop", "sim s/wall s", "steps/s");
    println!(
        "{:<34} {:>12.1} {:>12.0}",
        "gaitlab trial (CPG + features)",
        rates.trial,
        rates.trial * steps
    );
    println!(
        "{:<34} {:>12.1} {:>12.0}",
        "bare mj_step, same controls",
        rates.bare,
        rates.bare * steps
    );
    println!(
        "overhead of controller + features + checks: {:.1}% (goal ≤ 10%)",
        (rates.bare / rates.trial - 1.0) * 100.0
    );
}
