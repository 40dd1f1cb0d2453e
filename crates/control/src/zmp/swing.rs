//! The swing foot's path: from one footprint to the next, lifted to the
//! step height, landing flat and at rest.
//!
//! Along the ground the foot follows a minimum-jerk profile
//! `10s³ − 15s⁴ + 6s⁵`; its height is `64·s³(1 − s)³·h`, which peaks at h
//! half-way. Both have zero velocity and acceleration at lift-off and
//! touch-down, so the foot neither scuffs forward at lift-off nor lands
//! with speed; the sole stays parallel to the floor throughout (the
//! controller keeps every foot flat).

/// The sole centre (x, y, height above the floor) at progress `s` ∈ [0, 1]
/// of a swing from `from` to `to` with peak height `height`.
pub(crate) fn swing_position(from: [f64; 2], to: [f64; 2], height: f64, s: f64) -> [f64; 3] {
    swing_motion(from, to, height, s, 1.0)[0]
}

/// Position, velocity and acceleration of the sole centre at progress `s`
/// of a swing that lasts `duration` seconds (zero velocity and acceleration
/// outside [0, 1]).
pub(crate) fn swing_motion(
    from: [f64; 2],
    to: [f64; 2],
    height: f64,
    s: f64,
    duration: f64,
) -> [[f64; 3]; 3] {
    let inside = (0.0..=1.0).contains(&s);
    let s = s.clamp(0.0, 1.0);
    let u = 1.0 - s;
    // Derivatives with respect to s, then chained to time.
    let along = [
        s * s * s * (10.0 - 15.0 * s + 6.0 * s * s),
        30.0 * s * s * u * u,
        60.0 * s * u * (1.0 - 2.0 * s),
    ];
    let lift = [
        64.0 * (s * u).powi(3) * height,
        192.0 * (s * u).powi(2) * (1.0 - 2.0 * s) * height,
        384.0 * s * u * ((1.0 - 2.0 * s).powi(2) - s * u) * height,
    ];
    std::array::from_fn(|order| {
        let scale = if order == 0 {
            1.0
        } else if inside {
            duration.powi(-(order as i32))
        } else {
            0.0
        };
        let base = |k: usize| if order == 0 { from[k] } else { 0.0 };
        [
            base(0) + (to[0] - from[0]) * along[order] * scale,
            base(1) + (to[1] - from[1]) * along[order] * scale,
            lift[order] * scale,
        ]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_and_lands_on_the_footprints_at_rest() {
        let (from, to) = ([0.0, 0.1], [0.2, 0.06]);
        assert_eq!(swing_position(from, to, 0.03, 0.0), [0.0, 0.1, 0.0]);
        let landed = swing_position(from, to, 0.03, 1.0);
        assert!(
            (landed[0] - 0.2).abs() < 1e-15 && (landed[1] - 0.06).abs() < 1e-15 && landed[2] == 0.0
        );
        let top = swing_position(from, to, 0.03, 0.5);
        assert!((top[2] - 0.03).abs() < 1e-15 && (top[0] - 0.1).abs() < 1e-15);
        // Velocity (finite differences) vanishes at both ends.
        let h = 1e-4;
        for s in [0.0, 1.0 - h] {
            let (a, b) = (swing_position(from, to, 0.03, s), swing_position(from, to, 0.03, s + h));
            let speed = (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt() / h;
            assert!(speed < 1e-6, "speed {speed} at s = {s}");
        }
        // The velocity and acceleration are the derivatives of the position.
        let (duration, h) = (0.4, 1e-6);
        for s in [0.1, 0.3, 0.5, 0.8] {
            let at = |s: f64| swing_motion(from, to, 0.03, s, duration);
            let [_, velocity, acceleration] = at(s);
            for k in 0..3 {
                let v = (at(s + h)[0][k] - at(s - h)[0][k]) / (2.0 * h * duration);
                let a = (at(s + h)[1][k] - at(s - h)[1][k]) / (2.0 * h * duration);
                assert!((v - velocity[k]).abs() < 1e-6, "s = {s}, axis {k}: {v} vs {velocity:?}");
                assert!(
                    (a - acceleration[k]).abs() < 1e-5,
                    "s = {s}, axis {k}: {a} vs {acceleration:?}"
                );
            }
        }
        // Never below the floor, never above the step height.
        for i in 0..=100 {
            let z = swing_position(from, to, 0.03, i as f64 / 100.0)[2];
            assert!((0.0..=0.03 + 1e-15).contains(&z));
        }
    }
}
