//! `cargo bench -p sim --bench trial`: what a trial costs beyond bare
//! `mj_step` (one thread), on darwin (no meshes) and ROBOTIS OP3 (meshes,
//! `../shared`), for a short trial that falls after about 0.5 s and a full
//! 20-s walk. The bare loop replays the trial's own controls, so both
//! simulate the same walk; the overhead is the trial's time less the bare
//! loop's, in ms per trial and in % of the bare stepping (thread CPU time).

use std::path::Path;

use features::Context;
use sim::{Robot, TrialSettings, trial_cost};

const REPEATS: usize = 9;

/// A robot, its walking parameters and a slope on which it falls at about 0.5 s.
struct Case {
    name: &'static str,
    robot: Robot,
    params: &'static str,
    falling_slope: f64,
}

fn main() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut cases = vec![Case {
        name: "darwin",
        robot: Robot::load("darwin", None).expect("darwin loads"),
        params: include_str!("../../../params/cpg-darwin-default.toml"),
        falling_slope: 10.0,
    }];
    let op3 = repo.join("models/op3.joints.toml");
    match Robot::load(&op3.to_string_lossy(), None) {
        Ok(robot) => cases.push(Case {
            name: "op3",
            robot,
            params: include_str!("../../../params/cpg-op3-walk.toml"),
            falling_slope: 15.0,
        }),
        Err(e) => println!("OP3 skipped: {e} (../shared must be beside the checkout)"),
    }

    let kind = control::controller("cpg").unwrap();
    let settings = TrialSettings::default();
    println!(
        "per-trial cost over bare mj_step replaying the same controls, CPG, best of {REPEATS}, thread CPU time"
    );
    println!(
        "{:<7} {:<14} {:>9} {:>9} {:>9} {:>9} {:>9} {:>11}",
        "robot", "trial", "sim s", "trial ms", "bare ms", "over ms", "over %", "bare sim/cpu"
    );
    for case in &cases {
        let (_, values) = control::parse_param_file(case.params).unwrap();
        let params = control::resolve_params(kind.params(), &values).unwrap();
        let fall: Context = [("slope".to_string(), case.falling_slope)].into();
        for (label, context) in
            [(format!("fall, {}°", case.falling_slope), fall), ("walk".into(), Context::new())]
        {
            let cost = trial_cost(&case.robot, kind, &params, &context, &settings, REPEATS);
            println!(
                "{:<7} {:<14} {:>9.3} {:>9.2} {:>9.2} {:>9.3} {:>9.2} {:>11.1}",
                case.name,
                label,
                cost.simulated,
                cost.trial * 1e3,
                cost.bare * 1e3,
                cost.overhead_ms(),
                cost.overhead_percent(),
                cost.bare_rate()
            );
        }
    }
    println!("goal: overhead on OP3 ≤ 1 ms per trial, or ≤ 2 % of a 1-s trial");
}
