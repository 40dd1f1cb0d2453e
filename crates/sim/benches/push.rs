//! `cargo bench -p sim --bench push`: the largest lateral push icub survives
//! while walking, with the zmp controller's balance feedback off (`zmp`)
//! and on (`zmp_fb`, its default gains), and under the whole-body
//! controller (`wbc`).
//!
//! The push: a force to the robot's left on the torso for 0.1 s at mid-walk
//! (t = 10 s of a 20-s trial), of a fraction of the body weight; the
//! impulse is that fraction × m·g × 0.1 s. Survival = still walking at 20 s.
//! Fractions are tried in steps of 0.05 from 0.05 to 1.0 (a survival
//! threshold need not be monotonic: each fraction is tried).

use features::Context;
use sim::{Push, Robot, TrialSettings, run_trial_pushed};

const DURATION: f64 = 0.1;
const AT: f64 = 10.0;

fn params(name: &str, text: &str) -> Vec<f64> {
    let kind = control::controller(name).unwrap();
    let (_, values) = control::parse_param_file(text).unwrap();
    control::resolve_params(kind.params(), &values).unwrap()
}

fn main() {
    let robot = Robot::load("icub", None).expect("icub loads");
    let settings = TrialSettings::default();
    let weight = robot.mass() * 9.81;
    let cases = [
        ("zmp", params("zmp", include_str!("../../../params/zmp-icub-default.toml"))),
        ("zmp_fb", params("zmp_fb", include_str!("../../../params/zmp_fb-icub-default.toml"))),
        ("wbc", params("wbc", include_str!("../../../params/wbc-icub-default.toml"))),
    ];
    println!(
        "lateral push on icub ({:.1} kg, weight {weight:.1} N) at t = {AT} s for {DURATION} s, 20-s walks",
        robot.mass()
    );
    println!("{:<8} {:>26} {:>12}  fractions survived", "", "largest survived", "impulse");
    for (name, values) in &cases {
        let kind = control::controller(name).unwrap();
        let survived: Vec<f64> = (1..=20)
            .map(|k| k as f64 * 0.05)
            .filter(|&fraction| {
                let push = Push::lateral(&robot, fraction, AT, DURATION);
                run_trial_pushed(&robot, kind, values, &Context::new(), &settings, &push).success
            })
            .collect();
        let largest = survived.iter().copied().fold(0.0, f64::max);
        let list: Vec<String> = survived.iter().map(|f| format!("{f:.2}")).collect();
        println!(
            "{name:<8} {:>20.2} × m·g {:>9.2} N·s  {}",
            largest,
            largest * weight * DURATION,
            list.join(" ")
        );
    }
}
