//! The `zmp` controller through the public controller interface: its
//! shipped parameters, and what its plan promises (speed, friction bound).

use control::{Body, Leg, Observation, controller, parse_param_file, resolve_params};

const PERIOD: f64 = 0.008;

/// An iCub-sized body: legs 0.2236 + 0.213 m, hips 0.136 m apart, the CoM
/// 4 cm below the torso origin.
fn body() -> Body {
    let leg = |y: f64| Leg {
        hip: [0.0, y, -0.12],
        hip_yaw: [0.0, y, -0.12],
        hip_roll: [0.0, y, -0.12],
        knee: [0.0, y, -0.3436],
        ankle: [0.0, y, -0.5566],
        ankle_roll: [0.0, y, -0.5566],
        sole: [0.02, y, -0.5976],
    };
    Body {
        mass: 24.0,
        torso_height: 0.57,
        com: [0.015, 0.0, -0.04],
        legs: Some([leg(0.068), leg(-0.068)]),
        foot: [0.15, 0.08],
    }
}

fn default_values() -> Vec<f64> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../params/zmp-icub-default.toml");
    let text = std::fs::read_to_string(path).unwrap_or_else(|error| panic!("{path}: {error}"));
    let (name, named) = parse_param_file(&text).unwrap_or_else(|error| panic!("{path}: {error}"));
    assert_eq!(name, "zmp");
    resolve_params(controller("zmp").expect("zmp is registered").params(), &named)
        .unwrap_or_else(|error| panic!("{path}: {error}"))
}

fn index(id: &str) -> usize {
    controller("zmp").unwrap().params().iter().position(|p| p.id == id).unwrap()
}

fn set(values: &mut [f64], id: &str, value: f64) {
    values[index(id)] = value;
}

/// Runs the controller from a flat-footed crouch for `duration` s; returns
/// the planned torso position at every control instant.
fn plan(values: &[f64], duration: f64) -> Vec<[f64; 2]> {
    let mut zmp = controller("zmp").unwrap().build(values, PERIOD, &body());
    let crouch = [0.0, 0.0, -0.35, 0.7, 0.35, 0.0, 0.0, 0.0, -0.35, 0.7, 0.35, 0.0];
    let mut targets = [0.0; 12];
    let mut path = Vec::new();
    for step in 0..=(duration / PERIOD).round() as usize {
        let time = step as f64 * PERIOD;
        let observation = Observation {
            time,
            joint_angles: &crouch,
            gyro: [0.0; 3],
            torso_quat: [1.0, 0.0, 0.0, 0.0],
            foot_force: [0.0; 2],
        };
        zmp.step(&observation, if step == 0 { 0.0 } else { PERIOD }, &mut targets);
        assert!(targets.iter().all(|t| t.is_finite() && t.abs() < 2.0), "t = {time}: {targets:?}");
        path.push(zmp.intended_position(time).expect("the zmp controller plans a path"));
    }
    path
}

/// Largest planned horizontal acceleration, from second differences of the
/// sampled plan (an average of the acceleration, so bounded by its maximum).
fn peak_acceleration(path: &[[f64; 2]]) -> f64 {
    path.windows(3)
        .map(|w| {
            let a: [f64; 2] =
                std::array::from_fn(|k| (w[2][k] - 2.0 * w[1][k] + w[0][k]) / (PERIOD * PERIOD));
            a[0].hypot(a[1])
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_default_file_resolves_and_plans_a_walk_at_step_length_per_step_duration() {
    let values = default_values();
    let path = plan(&values, 12.0);
    let (length, duration) = (values[index("step_length")], values[index("step_duration")]);
    let at = |t: f64| path[(t / PERIOD).round() as usize];
    let speed = (at(12.0)[0] - at(6.0)[0]) / 6.0;
    assert!(
        (speed - length / duration).abs() < 0.01,
        "planned {speed} m/s, expected {}",
        length / duration
    );
    assert!(path.iter().all(|p| p[1].abs() < 0.1), "the torso sways within the feet");
    assert_eq!(path[0], [0.0, 0.0], "the plan starts where the torso is");
}

#[test]
fn the_controller_friction_bounds_the_planned_acceleration() {
    let mut values = default_values();
    for friction in [0.05, 0.06] {
        set(&mut values, "controller_friction", friction);
        let peak = peak_acceleration(&plan(&values, 8.0));
        assert!(peak <= friction * 9.81 * (1.0 + 1e-6), "μ_c = {friction}: planned {peak} m/s²");
    }
    // Where the bound is loose the same walk accelerates harder, so the
    // bound above was doing the work.
    set(&mut values, "controller_friction", 2.0);
    assert!(peak_acceleration(&plan(&values, 8.0)) > 0.06 * 9.81);
}

#[test]
fn r_on_q_may_be_zero() {
    let mut values = default_values();
    set(&mut values, "r_on_q", 0.0);
    let path = plan(&values, 6.0);
    assert!(path.iter().all(|p| p[0].is_finite() && p[1].abs() < 0.1));
}

#[test]
#[should_panic(expected = "the zmp controller needs the leg geometry")]
fn a_body_without_leg_geometry_is_refused() {
    controller("zmp").unwrap().build(&default_values(), PERIOD, &Body::default());
}
