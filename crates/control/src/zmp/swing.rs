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
    let s = s.clamp(0.0, 1.0);
    let along = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    let lift = 64.0 * (s * (1.0 - s)).powi(3) * height;
    [from[0] + (to[0] - from[0]) * along, from[1] + (to[1] - from[1]) * along, lift]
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
        // Never below the floor, never above the step height.
        for i in 0..=100 {
            let z = swing_position(from, to, 0.03, i as f64 / 100.0)[2];
            assert!((0.0..=0.03 + 1e-15).contains(&z));
        }
    }
}
