//! The controller's pieces that need no robot (the whole controller runs
//! in the simulator's tests, crates/sim/tests/wbc.rs).

use super::*;

fn rot_z(angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn rot_x(angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

#[test]
fn the_rotation_error_is_the_axis_angle_from_actual_to_target() {
    let identity = rot_z(0.0);
    for angle in [1e-12, 0.01, 0.5, 2.5] {
        let e = rotation_error(&rot_z(angle), &identity);
        assert!((e[2] - angle).abs() < 1e-9 && e[0].abs() < 1e-12, "{angle}: {e:?}");
        let e = rotation_error(&identity, &rot_x(angle));
        assert!((e[0] + angle).abs() < 1e-9, "{angle}: {e:?}");
    }
    assert_eq!(rotation_error(&identity, &identity), [0.0; 3]);
}

#[test]
fn force_variables_follow_the_torques_foot_by_foot() {
    let layout = Layout::new(12, [4, 4]);
    assert_eq!(layout.n, 12 + 24);
    assert_eq!(layout.torque(3), 3);
    assert_eq!(layout.force(0, 0), 12);
    assert_eq!(layout.force(1, 0), 24);
    assert_eq!(layout.force(1, 3), 33);
    // In single support the swing foot has no force variables.
    let single = Layout::new(10, [0, 4]);
    assert_eq!((single.n, single.force(1, 0)), (22, 10));
}

#[test]
#[should_panic(expected = "needs the robot's dynamics")]
fn without_the_dynamics_it_refuses_to_step() {
    let values: Vec<f64> = PARAMS.iter().map(|spec| (spec.min + spec.max) / 2.0).collect();
    let mut wbc = Wbc::new(&values, 0.008, &Body::default());
    let observation = Observation {
        time: 0.0,
        joint_angles: &[0.0; 12],
        gyro: [0.0; 3],
        torso_quat: [1.0, 0.0, 0.0, 0.0],
        foot_force: [0.0; 2],
    };
    wbc.step(&observation, 0.0, &mut [0.0; 12]);
}
