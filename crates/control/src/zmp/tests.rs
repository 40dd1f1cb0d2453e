//! The generator as a whole, on a synthetic iCub-sized body.

use super::*;
use crate::Leg;

const PERIOD: f64 = 0.008;

/// Legs of an iCub-class robot in its torso frame (thigh 0.2236 m, shin
/// 0.213 m, hips 0.136 m apart).
pub(super) fn body() -> Body {
    let leg = |y: f64| Leg {
        hip: [0.0, y, -0.08],
        hip_yaw: [0.0, y, -0.08],
        hip_roll: [0.0, y, -0.08],
        knee: [0.0, y, -0.3036],
        ankle: [0.0, y, -0.5166],
        ankle_roll: [0.0, y, -0.5166],
        sole: [0.02, y, -0.5576],
    };
    Body {
        mass: 24.0,
        torso_height: 0.55,
        com: [0.015, 0.0, -0.04],
        legs: Some([leg(0.068), leg(-0.068)]),
        foot: [0.15, 0.08],
    }
}

/// step_length, step_width, step_height, step_duration, step_phase_ratio,
/// zmp_horizon, r_on_q, controller_friction.
pub(super) fn values() -> Vec<f64> {
    vec![0.12, 0.12, 0.03, 0.6, 0.8, 1.5, 1e-6, 1.0]
}

/// A crouch with flat feet below the hips.
fn crouch() -> [f64; 12] {
    let leg = [0.0, 0.0, -0.4, 0.8, 0.4, 0.0];
    std::array::from_fn(|k| leg[k % 6])
}

/// Runs `zmp` for `duration` s, calling `inspect` after every step.
fn run(zmp: &mut Zmp, duration: f64, mut inspect: impl FnMut(&Zmp, f64, &[f64; 12])) {
    let pose = crouch();
    let mut targets = [0.0; 12];
    let steps = (duration / PERIOD).round() as usize;
    for step in 0..=steps {
        let time = step as f64 * PERIOD;
        let observation = Observation {
            time,
            joint_angles: &pose,
            gyro: [0.0; 3],
            torso_quat: [1.0, 0.0, 0.0, 0.0],
            foot_force: [0.0; 2],
        };
        zmp.step(&observation, if step == 0 { 0.0 } else { PERIOD }, &mut targets);
        inspect(zmp, time, &targets);
    }
}

#[test]
fn starts_from_the_measured_pose_and_blends_into_the_walk() {
    let mut zmp = Zmp::new(&values(), PERIOD, &body());
    let mut first = None;
    run(&mut zmp, 0.0, |_, _, targets| first = Some(*targets));
    assert_eq!(first.unwrap(), crouch(), "the first targets are the measured pose");
    // The feet start where forward kinematics puts them.
    let walk = zmp.walk.as_ref().unwrap();
    let (left, _) = zmp.legs[LEFT].forward(&leg_angles(&crouch(), LEFT));
    assert!(
        (walk.steps.footprint(1)[1] - left[1]).abs() < 1e-12
            && (walk.steps.footprint(1)[0] - left[0]).abs() < 1e-12
    );
}

#[test]
fn the_feet_follow_the_plan_flat_and_the_swing_foot_reaches_the_step_height() {
    let mut zmp = Zmp::new(&values(), PERIOD, &body());
    let mut highest: f64 = 0.0;
    run(&mut zmp, 6.0, |zmp, time, targets| {
        if time < BLEND {
            return;
        }
        let walk = zmp.walk.as_ref().unwrap();
        let feet = zmp.feet(&walk.steps, time);
        let torso = zmp.torso_at(time).unwrap();
        for side in [LEFT, RIGHT] {
            let (sole, rotation) = zmp.legs[side].forward(&leg_angles(targets, side));
            // World position of the sole = torso + sole in the torso frame.
            let world = [sole[0] + torso[0], sole[1] + torso[1], sole[2] + zmp.walk_height];
            for k in 0..3 {
                assert!(
                    (world[k] - feet[side][k]).abs() < 1e-6,
                    "t = {time}: foot {side} at {world:?}, planned {:?}",
                    feet[side]
                );
            }
            for (i, row) in rotation.iter().enumerate() {
                for (j, value) in row.iter().enumerate() {
                    assert!(
                        (value - if i == j { 1.0 } else { 0.0 }).abs() < 1e-9,
                        "t = {time}: foot {side} not flat"
                    );
                }
            }
            highest = highest.max(world[2]);
        }
    });
    assert!((highest - 0.03).abs() < 1e-3, "the swing foot rose to {highest} m");
}

#[test]
fn the_plan_walks_at_step_length_per_step_duration_with_the_zmp_in_the_feet() {
    let mut zmp = Zmp::new(&values(), PERIOD, &body());
    let mut worst: f64 = 0.0;
    let mut planned = Vec::new();
    run(&mut zmp, 12.0, |zmp, time, _| {
        planned.push(zmp.intended_position(time).unwrap());
        let walk = zmp.walk.as_ref().unwrap();
        let zmp_now = walk.planner.zmp();
        let goal = reference::zmp_reference(&walk.steps, zmp.com_offset(), walk.planner.time());
        if time > STARTUP {
            worst = worst.max((zmp_now[0] - goal[0]).hypot(zmp_now[1] - goal[1]));
        }
    });
    // Within a few centimetres of the reference: inside an iCub-sized sole.
    assert!(worst < 0.03, "ZMP {worst} m off its reference");
    let at = |time: f64| planned[(time / PERIOD).round() as usize];
    let ([x6, _], [x12, y12]) = (at(6.0), at(12.0));
    let speed = (x12 - x6) / 6.0;
    assert!((speed - 0.12 / 0.6).abs() < 0.01, "planned speed {speed} m/s");
    assert!(y12.abs() < 0.08, "the CoM sways about the midline: {y12}");
}

#[test]
fn the_friction_coefficient_bounds_the_planned_acceleration() {
    let peak = |friction: f64| {
        let mut values = values();
        values[7] = friction;
        let mut zmp = Zmp::new(&values, PERIOD, &body());
        let mut peak: f64 = 0.0;
        run(&mut zmp, 8.0, |zmp, _, _| {
            let [ax, ay] = zmp.walk.as_ref().unwrap().planner.acceleration();
            peak = peak.max(ax.hypot(ay));
        });
        peak
    };
    let free = peak(2.0);
    assert!(free > 0.1 * GRAVITY, "the free walk accelerates at {free} m/s²");
    let bounded = peak(0.05);
    assert!(bounded <= 0.05 * GRAVITY * (1.0 + 1e-12), "planned acceleration {bounded} m/s²");
}

#[test]
#[should_panic(expected = "the zmp controller needs the leg geometry")]
fn a_body_without_legs_is_refused() {
    Zmp::new(&values(), PERIOD, &Body::default());
}
