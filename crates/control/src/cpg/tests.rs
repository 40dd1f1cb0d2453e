//! Controller-level tests: the equations through `Controller::step`.

use super::pattern::{
    ANKLE_PITCH, ANKLE_ROLL, HIP_PITCH, HIP_ROLL, HIP_YAW, KNEE, PELVIS_ROTATION_DEG,
};
use super::shape::wrap;
use super::*;
use crate::{Observation, controller};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

const LEFT: usize = 0;
const RIGHT: usize = LEG_JOINTS;

/// A crouch with every amplitude 0, slow relaxation and T = 0.5 s, changed by
/// `overrides` (parameter id, value).
fn values(overrides: &[(&str, f64)]) -> Vec<f64> {
    let mut values: Vec<f64> = PARAMS[..table::THESIS]
        .iter()
        .map(|spec| match spec.id {
            "alpha" => 0.01,
            "period" => 0.5,
            "o_hip_pitch" => -23.0,
            "o_knee_pitch" => 46.0,
            "o_ankle_pitch" => 23.0,
            "sigma_flexion_hip" | "sigma_flexion_knee" => 0.3,
            _ => spec.min.max(0.0),
        })
        .collect();
    for &(id, value) in overrides {
        values[PARAMS.iter().position(|spec| spec.id == id).expect(id)] = value;
    }
    values
}

fn value(values: &[f64], id: &str) -> f64 {
    values[PARAMS.iter().position(|spec| spec.id == id).expect(id)]
}

/// The offsets O of `values` as a pose, rad.
fn offset_pose(values: &[f64]) -> [f64; 12] {
    let leg =
        ["o_hip_yaw", "o_hip_roll", "o_hip_pitch", "o_knee_pitch", "o_ankle_pitch", "o_ankle_roll"];
    std::array::from_fn(|role| value(values, leg[role % LEG_JOINTS]).to_radians())
}

/// An upright, unloaded robot in `pose`; the CPG reads only the pose.
fn observation(time: f64, pose: &[f64]) -> Observation<'_> {
    Observation {
        time,
        joint_angles: pose,
        gyro: [0.0; 3],
        torso_quat: [1.0, 0.0, 0.0, 0.0],
        foot_force: [0.0; 2],
    }
}

/// Steps a CPG like a trial does, landing exactly on requested times.
struct Driver {
    cpg: Cpg,
    time: f64,
    targets: [f64; 12],
}

impl Driver {
    fn start(cpg: Cpg, pose: [f64; 12]) -> Self {
        let mut driver = Driver { cpg, time: 0.0, targets: [f64::NAN; 12] };
        driver.step(&pose, 0.0);
        assert_eq!(driver.targets, pose);
        driver
    }

    fn step(&mut self, pose: &[f64], dt: f64) {
        self.cpg.step(&observation(self.time, pose), dt, &mut self.targets);
        self.time += dt;
    }

    /// Advances to `time` in control steps of `dt` (a shorter last one),
    /// feeding back the targets as the measured pose.
    fn advance_to(&mut self, time: f64, dt: f64) -> [f64; 12] {
        while time - self.time > 1e-12 {
            let pose = self.targets;
            self.step(&pose, dt.min(time - self.time));
        }
        self.targets
    }

    /// Targets every `dt` until `time`.
    fn record(&mut self, time: f64, dt: f64) -> Vec<[f64; 12]> {
        let steps = ((time - self.time) / dt).round() as usize;
        (0..steps).map(|_| self.advance_to(self.time + dt, dt)).collect()
    }
}

fn driver(values: &[f64]) -> Driver {
    Driver::start(Cpg::new(values), offset_pose(values))
}

/// Time of the third cycle at which the left leg is at `phase` (legs locked,
/// left starting at 0).
fn when_left_at(values: &[f64], phase: f64) -> f64 {
    let period = value(values, "period");
    period * (3.0 + phase.rem_euclid(TAU) / TAU)
}

/// z(left at `at`) − z(left at `from`) per role, `at` being the first time
/// after `from` that the left leg reaches that phase.
fn change(values: &[f64], from: f64, at: f64) -> [f64; 12] {
    let mut driver = driver(values);
    let t_from = when_left_at(values, from);
    let t_at = t_from + value(values, "period") * (at - from).rem_euclid(TAU) / TAU;
    let before = driver.advance_to(t_from, 0.008);
    let after = driver.advance_to(t_at, 0.008);
    std::array::from_fn(|role| after[role] - before[role])
}

fn assert_close(actual: f64, expected: f64, tolerance: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: {actual} vs {expected} (±{tolerance})"
    );
}

#[test]
fn is_registered_with_the_leg_roles_and_the_thesis_table() {
    let kind = controller("cpg").expect("cpg is registered");
    assert_eq!(kind.roles(), &Role::ALL[..12]);
    assert_eq!(kind.params().len(), 20);
    assert_eq!(kind.params()[0].id, "alpha");
    // The pattern's slots index the roles of each leg.
    assert_eq!((ROLES[LEFT + KNEE], ROLES[RIGHT + ANKLE_ROLL]), (Role::LKnee, Role::RAnkleRoll));
    assert_eq!((ROLES[LEFT + HIP_YAW], ROLES[RIGHT + HIP_PITCH]), (Role::LHipYaw, Role::RHipPitch));
    let mut cpg = kind.build(&values(&[]), 0.008, &crate::Body::default());
    let mut targets = [f64::NAN; 12];
    cpg.step(&observation(0.0, &[0.1; 12]), 0.0, &mut targets);
    assert_eq!(targets, [0.1; 12]);
}

#[test]
#[should_panic(expected = "cpg parameter `period` = 2.0 is outside 0.1..=1.5")]
fn out_of_range_values_are_refused() {
    Cpg::new(&values(&[("period", 2.0)]));
}

#[test]
fn random_starting_phases_lock_to_anti_phase_within_four_seconds() {
    for seed in 0..10 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let start = [rng.gen_range(0.0..TAU), rng.gen_range(0.0..TAU)];
        let values = values(&[]);
        let mut driver =
            Driver::start(Cpg::with_initial_phases(&values, start), offset_pose(&values));
        driver.advance_to(4.0, 0.008);
        let [left, right] = driver.cpg.phases();
        assert!(
            wrap(left - right - PI).abs() < 1e-3,
            "seed {seed} from {start:?}: {left} vs {right}"
        );
    }
}

#[test]
fn first_target_is_the_measured_pose_then_joints_relax_to_offsets_at_rate_alpha() {
    let values = values(&[("alpha", 2.0)]);
    let pose: [f64; 12] = std::array::from_fn(|role| 0.05 * role as f64 - 0.3);
    let mut driver = Driver::start(Cpg::new(&values), pose);
    let offsets = offset_pose(&values);
    for time in [0.1, 0.5, 1.0, 2.5] {
        let targets = driver.advance_to(time, 0.008);
        for role in 0..12 {
            if role % LEG_JOINTS == HIP_YAW {
                continue; // pelvis rotation has a fixed amplitude; checked below
            }
            let expected = offsets[role] + (pose[role] - offsets[role]) * (-2.0 * time).exp();
            assert_close(targets[role], expected, 1e-12, &format!("{:?} at {time}", ROLES[role]));
        }
    }
    let yaw = driver.record(5.0, 0.008);
    let excursion =
        yaw.iter().map(|t| (t[LEFT + HIP_YAW] - offsets[LEFT + HIP_YAW]).abs()).fold(0.0, f64::max);
    let residual = (pose[LEFT + HIP_YAW] - offsets[LEFT + HIP_YAW]).abs() * (-2.0f64 * 2.5).exp();
    let pelvis = PELVIS_ROTATION_DEG.to_radians();
    assert!((0.9 * pelvis..=pelvis + residual).contains(&excursion), "{excursion}");
}

#[test]
fn targets_are_in_radians() {
    let values = values(&[("alpha", 10.0), ("o_hip_roll", -30.0), ("a_compass_hip", 10.0)]);
    let mut driver = Driver::start(Cpg::new(&values), [0.0; 12]);
    let targets = driver.advance_to(3.0, 0.008);
    assert_close(targets[LEFT + HIP_ROLL], -30f64.to_radians(), 1e-9, "hip roll");
    assert_close(targets[RIGHT + KNEE], 46f64.to_radians(), 1e-9, "knee");
    let hip = driver.record(3.5, 0.001).iter().map(|t| t[LEFT + HIP_PITCH]).collect::<Vec<_>>();
    let swing =
        hip.iter().fold(f64::MIN, |a, &b| a.max(b)) - hip.iter().fold(f64::MAX, |a, &b| a.min(b));
    // 20° peak to peak, less the high-pass of α = 10 at ω = 4π.
    let gain = TAU / 0.5 / (TAU / 0.5).hypot(10.0);
    assert_close(swing, 20f64.to_radians() * gain, 1e-3, "compass swing");
}

#[test]
fn sinusoid_swings_by_a_for_small_alpha() {
    let values = values(&[("a_compass_hip", 10.0)]);
    let mut driver = driver(&values);
    driver.advance_to(1.0, 0.008);
    let hip: Vec<f64> = driver.record(1.5, 0.001).iter().map(|t| t[LEFT + HIP_PITCH]).collect();
    let (high, low) = hip.iter().fold((f64::MIN, f64::MAX), |(h, l), &z| (h.max(z), l.min(z)));
    assert_close((high - low) / 2.0, 10f64.to_radians(), 0.002 * 10f64.to_radians(), "amplitude");
    assert_close((high + low) / 2.0, -23f64.to_radians(), 0.01 * 10f64.to_radians(), "centre");
}

#[test]
fn bell_dips_by_a_at_minus_psi_with_width_sigma() {
    let a = 20f64.to_radians();
    let sigma = 0.3;
    let values = values(&[("a_flexion_hip", 20.0), ("sigma_flexion_hip", sigma)]);
    let hip = |from: f64, at: f64| change(&values, from, at)[LEFT + HIP_PITCH];
    // ψ = 0: the dip is at φ = 0, reached from the flat part at mid-stance.
    assert_close(hip(-PI, 0.0), -a, 0.01 * a, "depth");
    for side in [-1.0, 1.0] {
        assert_close(hip(-PI, side * sigma), -a * (-0.5f64).exp(), 0.01 * a, "at ±σ");
    }
    assert_close(hip(-PI, -2.5), 0.0, 0.01 * a, "flat far from the centre");
}

#[test]
fn narrow_bell_is_traced_through_the_phase_seam_without_jumps() {
    // The flexion bells sit at φ = 0, where the stored phase wraps from 2π to 0.
    let (a, sigma, period) = (20f64.to_radians(), 0.05, 0.5);
    let values = values(&[("a_flexion_hip", 20.0), ("sigma_flexion_hip", sigma)]);
    let mut driver = driver(&values);
    let centre = when_left_at(&values, 0.0);
    let baseline = driver.advance_to(centre - 0.02, 0.008)[LEFT + HIP_PITCH];
    let dt = 2.5e-4;
    let hip: Vec<f64> =
        driver.record(centre + 0.02, dt).iter().map(|t| t[LEFT + HIP_PITCH]).collect();
    let steepest = a * (-0.5f64).exp() / sigma * TAU / period * dt;
    for pair in hip.windows(2) {
        assert!(
            (pair[1] - pair[0]).abs() <= 1.05 * steepest,
            "jump {} > {steepest}",
            pair[1] - pair[0]
        );
    }
    let deepest = hip.iter().fold(f64::MAX, |l, &z| l.min(z));
    assert_close(deepest - baseline, -a, 0.01 * a, "depth");
    assert_close(hip.last().unwrap() - baseline, 0.0, 0.01 * a, "back to the baseline");
}

#[test]
fn wide_bell_has_no_jump_where_its_argument_wraps() {
    // With σ = 1 the bell is still e^(−π²/2) of its depth at u = ±π (φ = π).
    let (a, sigma, period) = (80f64.to_radians(), 1.0, 0.5);
    let values = values(&[("a_flexion_hip", 80.0), ("sigma_flexion_hip", sigma)]);
    let mut driver = driver(&values);
    let (seam, window, omega) = (when_left_at(&values, PI), 0.01, TAU / period);
    driver.advance_to(seam - window, 0.008);
    let dt = 2.5e-4;
    let hip: Vec<f64> =
        driver.record(seam + window, dt).iter().map(|t| t[LEFT + HIP_PITCH]).collect();
    // The bell's steepest slope in the window (at its edge, nearest the centre).
    let u = PI - omega * window;
    let forcing = a * u / (sigma * sigma) * (-u * u / (2.0 * sigma * sigma)).exp() * omega * dt;
    // Plus the relaxation α·|z − O|, z being within 2A of O.
    let slope = forcing + 0.01 * 2.0 * a * dt;
    for pair in hip.windows(2) {
        assert!((pair[1] - pair[0]).abs() <= 1.02 * slope, "jump {} > {slope}", pair[1] - pair[0]);
    }
}

#[test]
fn narrow_fast_bell_at_a_long_control_period_neither_kicks_nor_drifts() {
    // T = 0.1 s, σ = 0.01 rad: the phase moves 0.5 rad per 8-ms control step,
    // fifty bell widths, so the dip falls between samples.
    let a = 40f64.to_radians();
    let values = values(&[("period", 0.1), ("a_flexion_hip", 40.0), ("sigma_flexion_hip", 0.01)]);
    let mut driver = driver(&values);
    let start = driver.targets[RIGHT + HIP_PITCH];
    let trace = driver.record(5.0, 0.008);
    for targets in &trace {
        let excursion = targets[RIGHT + HIP_PITCH] - start;
        assert!((-a - 1e-9..=1e-3 * a).contains(&excursion), "{excursion}");
    }
    let last = trace.last().unwrap()[RIGHT + HIP_PITCH] - start;
    assert!(last.abs() < 1e-3 * a, "drifted by {last}");
}

#[test]
fn primitives_move_joints_the_way_their_names_say() {
    // (amplitude id, role, from phase, to phase, expected change in units of
    // A), phases of the left leg: 0 mid-swing, π/2 heel strike, π mid-stance.
    let cases = [
        ("a_balancing_hip", LEFT + HIP_ROLL, 0.0, PI, -2.0), // adducts towards mid-stance
        ("a_balancing_hip", RIGHT + HIP_ROLL, 0.0, PI, 2.0), // the other leg abducts meanwhile
        ("a_balancing_ankle", LEFT + ANKLE_ROLL, 0.0, PI, -2.0),
        ("a_flexion_hip", LEFT + HIP_PITCH, -PI, 0.0, -1.0), // thigh forward in swing
        ("a_flexion_knee", LEFT + KNEE, -PI, 0.0, 1.0),      // knee bends in swing
        ("a_flexion_ankle_h", LEFT + ANKLE_PITCH, -PI, 0.0, -1.0),
        ("a_flexion_ankle_k", LEFT + ANKLE_PITCH, -PI, 0.0, 1.0),
        ("a_compass_hip", LEFT + HIP_PITCH, -PI / 2.0, PI / 2.0, -2.0), // forward at heel strike
        ("a_compass_ankle", LEFT + ANKLE_PITCH, -PI / 2.0, PI / 2.0, -2.0),
        ("a_yield_knee", LEFT + KNEE, -PI / 4.0, 3.0 * PI / 4.0, 2.0), // bends in early stance
        ("a_yield_ankle", LEFT + ANKLE_PITCH, -PI / 4.0, 3.0 * PI / 4.0, 2.0),
    ];
    for (id, role, from, at, expected) in cases {
        let a = 5.0;
        let moved = change(&values(&[(id, a)]), from, at)[role];
        assert_close(moved, expected * a.to_radians(), 0.01 * a.to_radians(), id);
    }
    // Pelvis rotation needs no parameter: toes out at heel strike.
    let moved = change(&values(&[]), -PI / 2.0, PI / 2.0);
    assert_close(
        moved[LEFT + HIP_YAW],
        2.0 * PELVIS_ROTATION_DEG.to_radians(),
        1e-4,
        "pelvis left",
    );
    assert_close(
        moved[RIGHT + HIP_YAW],
        -2.0 * PELVIS_ROTATION_DEG.to_radians(),
        1e-4,
        "pelvis right",
    );
}

#[test]
fn matched_ankle_amplitudes_keep_the_soles_flat() {
    let values = values(&[
        ("alpha", 3.0),
        ("a_balancing_hip", 8.0),
        ("a_balancing_ankle", 8.0),
        ("a_flexion_hip", 15.0),
        ("a_flexion_ankle_h", 15.0),
        ("a_flexion_knee", 30.0),
        ("a_flexion_ankle_k", 30.0),
        ("sigma_flexion_knee", 0.5),
        ("a_compass_hip", 10.0),
        ("a_compass_ankle", 10.0),
        ("a_yield_knee", 5.0),
        ("a_yield_ankle", 5.0),
    ]);
    // Flat in the offset pose: ankle pitch = hip pitch + knee, ankle roll = hip roll.
    let mut driver = driver(&values);
    let mut knee_travel: f64 = 0.0;
    for targets in driver.record(3.0, 0.008) {
        for leg in [LEFT, RIGHT] {
            let pitch = targets[leg + ANKLE_PITCH] - targets[leg + HIP_PITCH] - targets[leg + KNEE];
            let roll = targets[leg + ANKLE_ROLL] - targets[leg + HIP_ROLL];
            assert!(
                pitch.abs() < 1e-9 && roll.abs() < 1e-9,
                "sole tilted: pitch {pitch}, roll {roll}"
            );
            knee_travel = knee_travel.max((targets[leg + KNEE] - 46f64.to_radians()).abs());
        }
    }
    assert!(knee_travel > 10f64.to_radians(), "the legs barely moved: {knee_travel}");
}

#[test]
fn trajectories_barely_depend_on_the_control_period() {
    let values = values(&[
        ("alpha", 3.0),
        ("a_balancing_hip", 6.0),
        ("a_balancing_ankle", 6.0),
        ("a_flexion_hip", 12.0),
        ("a_flexion_knee", 25.0),
        ("a_flexion_ankle_h", 12.0),
        ("a_flexion_ankle_k", 25.0),
        ("sigma_flexion_hip", 0.15),
        ("sigma_flexion_knee", 0.15),
        ("a_compass_hip", 6.0),
        ("a_compass_ankle", 6.0),
        ("a_yield_knee", 4.0),
        ("a_yield_ankle", 4.0),
    ]);
    // Sample every 40 ms, a multiple of every period compared.
    let trace = |dt: f64| {
        let mut driver = Driver::start(Cpg::new(&values), [0.0; 12]);
        (1..=100).map(|i| driver.advance_to(0.04 * i as f64, dt)).collect::<Vec<_>>()
    };
    let reference = trace(0.008);
    for dt in [0.002, 0.0025, 0.005] {
        let worst = trace(dt)
            .iter()
            .zip(&reference)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max);
        assert!(worst < 1e-5, "dt {dt}: differs from 8 ms by up to {worst} rad");
    }
}

/// `values` with the feedback gains (id, value) appended, all others 0.
fn with_gains(values: &[f64], gains: &[(&str, f64)]) -> Vec<f64> {
    let mut all = values.to_vec();
    all.extend(
        PARAMS[table::THESIS..].iter().map(|spec| {
            gains.iter().find(|(id, _)| *id == spec.id).map_or(0.0, |&(_, value)| value)
        }),
    );
    all
}

const BODY: crate::Body =
    crate::Body { mass: 2.8, torso_height: 0.3, com: [0.0; 3], legs: None, foot: [0.1, 0.06] };

/// A unit quaternion of `angle` about the unit `axis`.
fn quat(axis: [f64; 3], angle: f64) -> [f64; 4] {
    let (s, c) = (angle / 2.0).sin_cos();
    [c, axis[0] * s, axis[1] * s, axis[2] * s]
}

/// Runs `cpg` for `seconds` in 8-ms steps on a fixed pose and tilt, the
/// foot forces given by `forces(time)`; returns the last targets.
fn hold(
    cpg: &mut Cpg,
    pose: &[f64; 12],
    tilt: [f64; 4],
    seconds: f64,
    forces: &dyn Fn(f64) -> [f64; 2],
) -> [f64; 12] {
    let mut targets = [0.0; 12];
    let steps = (seconds / 0.008).round() as usize;
    for step in 0..=steps {
        let time = step as f64 * 0.008;
        let observation = Observation {
            time,
            joint_angles: pose,
            gyro: [0.0; 3],
            torso_quat: if step == 0 { [1.0, 0.0, 0.0, 0.0] } else { tilt },
            foot_force: forces(time),
        };
        cpg.step(&observation, if step == 0 { 0.0 } else { 0.008 }, &mut targets);
    }
    targets
}

#[test]
fn cpg_feedback_is_registered_with_the_thesis_parameters_then_its_gains() {
    let open = controller("cpg").unwrap();
    let feedback = controller("cpg_feedback").expect("cpg_feedback is registered");
    assert_eq!(feedback.params()[..20], open.params()[..]);
    let gains: Vec<_> = feedback.params()[20..].iter().map(|spec| spec.id).collect();
    assert_eq!(gains, ["fb_phase_reset", "fb_pitch", "fb_roll", "fb_slope"]);
    assert!(feedback.params()[20..].iter().all(|spec| spec.min == 0.0), "0 = open loop is allowed");
    assert_eq!(feedback.roles(), open.roles());
}

#[test]
fn zero_gains_are_the_open_loop_bit_for_bit() {
    let base = values(&[
        ("a_balancing_hip", 5.0),
        ("a_flexion_knee", 15.0),
        ("a_flexion_ankle_k", 15.0),
        ("a_compass_hip", 6.0),
        ("alpha", 3.0),
        ("period", 0.4),
    ]);
    let kinds = [controller("cpg").unwrap(), controller("cpg_feedback").unwrap()];
    let mut open = kinds[0].build(&base, 0.008, &BODY);
    let mut closed = kinds[1].build(&with_gains(&base, &[]), 0.008, &BODY);
    let mut pose = offset_pose(&base);
    let (mut a, mut b) = ([0.0; 12], [0.0; 12]);
    for step in 0..1000 {
        let time = step as f64 * 0.008;
        let observation = Observation {
            time,
            joint_angles: &pose,
            gyro: [0.1, -0.2, 0.05],
            torso_quat: quat([0.6, 0.8, 0.0], 0.1 * (time * 3.0).sin()),
            foot_force: [20.0 * (time * 7.0).sin().max(0.0), 20.0 * (time * 7.0).cos().max(0.0)],
        };
        let dt = if step == 0 { 0.0 } else { 0.008 };
        open.step(&observation, dt, &mut a);
        closed.step(&observation, dt, &mut b);
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "step {step}");
        pose = a;
    }
}

#[test]
fn phase_resetting_moves_both_legs_towards_heel_strike_at_touch_down() {
    let base = values(&[("period", 0.5)]);
    let pose = offset_pose(&base);
    let weight = BODY.mass * 9.81;
    // The left foot lands at t = 0.2 s, the left phase then 0.768π: the legs
    // jump k·(π/2 − 0.768π) and stay in anti-phase.
    let landing = |time: f64| if time < 0.199 { [0.0, weight] } else { [weight, weight] };
    for k in [1.0, 0.5] {
        let mut cpg =
            Cpg::with_body(&with_gains(&base, &[("fb_phase_reset", k)]), [0.0, PI], &BODY);
        hold(&mut cpg, &pose, [1.0, 0.0, 0.0, 0.0], 0.2, &landing);
        let natural = TAU * 0.2 / 0.5;
        let expected = natural + k * wrap(PI / 2.0 - (natural - TAU * 0.008 / 0.5));
        let [left, right] = cpg.phases();
        assert_close(wrap(left - expected), 0.0, 1e-6, "left phase");
        assert_close(wrap(right - left - PI), 0.0, 1e-6, "anti-phase");
    }
    // No landing, no reset; and a gain of 0 ignores landings.
    let mut steady =
        Cpg::with_body(&with_gains(&base, &[("fb_phase_reset", 1.0)]), [0.0, PI], &BODY);
    hold(&mut steady, &pose, [1.0, 0.0, 0.0, 0.0], 0.2, &|_| [weight, weight]);
    let mut off = Cpg::with_body(&with_gains(&base, &[("fb_pitch", 0.1)]), [0.0, PI], &BODY);
    hold(&mut off, &pose, [1.0, 0.0, 0.0, 0.0], 0.2, &landing);
    for cpg in [steady, off] {
        assert_close(wrap(cpg.phases()[0] - TAU * 0.2 / 0.5), 0.0, 1e-6, "unreset phase");
    }
}

/// The targets of `gains` minus those of the open loop, after `seconds` of
/// a fixed tilt and forces.
fn correction(
    gains: &[(&str, f64)],
    pose: &[f64; 12],
    tilt: [f64; 4],
    forces: [f64; 2],
) -> [f64; 12] {
    let base = values(&[]);
    let mut closed = Cpg::with_body(&with_gains(&base, gains), [0.0, PI], &BODY);
    let mut open = Cpg::with_body(&base, [0.0, PI], &BODY);
    // 12 s: eight filter time constants (three cycles of 0.5 s each).
    let with = hold(&mut closed, pose, tilt, 12.0, &|_| forces);
    let without = hold(&mut open, pose, tilt, 12.0, &|_| forces);
    std::array::from_fn(|role| with[role] - without[role])
}

#[test]
fn torso_pitch_feedback_brings_a_torso_tilted_back_forward_from_hips_and_ankles() {
    let base = values(&[]);
    let pose = offset_pose(&base);
    // Without amplitudes the CPG's targets are its offsets, upright on level
    // ground (23 + 23 − 46 = 0), so a torso tilted back by 0.1 rad is an
    // error of −0.1 once filtered.
    let back = quat([0.0, 1.0, 0.0], -0.1);
    let c = correction(&[("fb_pitch", 0.5)], &pose, back, [0.0; 2]);
    for leg in [LEFT, RIGHT] {
        assert_close(c[leg + HIP_PITCH], -0.05, 1e-3, "hip flexes: torso forward");
        assert_close(c[leg + ANKLE_PITCH], 0.05, 1e-3, "ankle leans the leg forward");
        assert_eq!(c[leg + KNEE], 0.0);
        assert_eq!(c[leg + HIP_ROLL], 0.0);
    }
    // Upright: nothing to correct.
    let c = correction(&[("fb_pitch", 0.5)], &pose, [1.0, 0.0, 0.0, 0.0], [0.0; 2]);
    assert!(c.iter().all(|x| x.abs() < 1e-12), "{c:?}");
}

#[test]
fn torso_roll_feedback_rolls_hips_and_ankles_against_the_tilt_mirrored() {
    let pose = offset_pose(&values(&[]));
    // About +x: the right side down, a roll of 0.1.
    let c = correction(&[("fb_roll", 1.0)], &pose, quat([1.0, 0.0, 0.0], 0.1), [0.0; 2]);
    assert_close(c[LEFT + HIP_ROLL], -0.1, 1e-3, "left hip");
    assert_close(c[LEFT + ANKLE_ROLL], 0.1, 1e-3, "left ankle");
    assert_close(c[RIGHT + HIP_ROLL], 0.1, 1e-3, "right hip");
    assert_close(c[RIGHT + ANKLE_ROLL], -0.1, 1e-3, "right ankle");
    assert!([HIP_PITCH, KNEE, ANKLE_PITCH].iter().all(|&j| c[LEFT + j] == 0.0));
}

#[test]
fn slope_lean_reads_the_incline_under_the_stance_foot() {
    let base = values(&[]);
    let weight = BODY.mass * 9.81;
    // Upright torso, the left ankle dorsiflexed by 0.15 rad beyond flat: the
    // left sole, carrying the weight, is pitched toes-up 0.15 rad, i.e. on
    // a 0.15-rad uphill. The right leg is in the air.
    let mut pose = offset_pose(&base);
    let upright = [1.0, 0.0, 0.0, 0.0];
    let lean = |pose: &[f64; 12], forces| correction(&[("fb_slope", 0.8)], pose, upright, forces);
    // At the start both soles are flat; then the left ankle is on the incline.
    pose[LEFT + ANKLE_PITCH] += 0.15;
    let mut closed = Cpg::with_body(&with_gains(&base, &[("fb_slope", 0.8)]), [0.0, PI], &BODY);
    let mut open = Cpg::with_body(&base, [0.0, PI], &BODY);
    let flat = offset_pose(&base);
    let run = |cpg: &mut Cpg| {
        let mut targets = [0.0; 12];
        for step in 0..=1500 {
            let observation = Observation {
                time: step as f64 * 0.008,
                joint_angles: if step == 0 { &flat } else { &pose },
                gyro: [0.0; 3],
                torso_quat: upright,
                foot_force: [weight, 0.0],
            };
            cpg.step(&observation, if step == 0 { 0.0 } else { 0.008 }, &mut targets);
        }
        targets
    };
    let (with, without) = (run(&mut closed), run(&mut open));
    for leg in [LEFT, RIGHT] {
        let c = with[leg + ANKLE_PITCH] - without[leg + ANKLE_PITCH];
        assert_close(c, 0.8 * 0.15, 1e-3, "both ankles lean forward by k·slope");
        assert_eq!(with[leg + HIP_PITCH], without[leg + HIP_PITCH]);
    }
    // Without a stance foot (no weight on either) the slope is not read.
    let c = lean(&pose, [0.0, 0.0]);
    assert!(c.iter().all(|x| x.abs() < 1e-12), "{c:?}");
}

#[test]
fn corrections_are_limited() {
    let pose = offset_pose(&values(&[]));
    let c = correction(
        &[("fb_roll", 2.0), ("fb_pitch", 2.0)],
        &pose,
        quat([1.0, 0.0, 0.0], 1.0),
        [0.0; 2],
    );
    let limit = feedback::MAX_CORRECTION;
    assert!(c.iter().all(|x| x.abs() <= limit + 1e-12), "{c:?}");
    assert_close(c[LEFT + HIP_ROLL], -limit, 1e-12, "saturated");
}
