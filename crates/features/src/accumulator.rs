//! Streams the samples of one walk into the locomotion features.
//!
//! Streaming (rather than storing the walk) keeps a trial's memory constant
//! and its cost a few additions per physics step.

use crate::FeatureValues;
use crate::support::support_centre;

/// One contact point of a foot with the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// Position in the ground plane (x forward, y left), m.
    pub position: [f64; 2],
    /// Normal force, N (≥ 0).
    pub normal: f64,
    /// Magnitude of the tangential (friction) force, N.
    pub tangential: f64,
}

/// The state of the walk after one physics step.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Seconds since the start of the walk.
    pub time: f64,
    /// Torso position (x forward along the walking direction, y left, z up), m.
    pub torso: [f64; 3],
    /// Where the controller intended the torso to be, (x, y), m.
    pub intended: [f64; 2],
    /// τᵀτ over all actuated joints, N²·m².
    pub torque_sq: f64,
    /// Contact points of the left and right foot.
    pub feet: [&'a [ContactPoint]; 2],
    /// Outline of the left and right sole in the ground plane (its corners,
    /// whether touching or not), m.
    pub soles: [[[f64; 2]; 4]; 2],
}

/// Accumulates [`Sample`]s taken every `h` seconds into features.
///
/// The support polygon is the outline of the sole of each foot in contact
/// (their convex hull in double support), so a foot rolled onto its heel
/// still has its CoP measured against the whole sole.
///
/// A contact point counts (for ratios, duty factors and the centre of
/// pressure) only when its normal force exceeds `contact_threshold` newtons:
/// below it MuJoCo's soft contacts report grazing touches whose
/// tangential/normal ratio is meaningless.
#[derive(Debug, Clone)]
pub struct FeatureAccumulator {
    h: f64,
    contact_threshold: f64,
    start: [f64; 3],
    last_time: f64,
    last_torso: [f64; 3],
    samples: u64,
    torque_sq_sum: f64,
    ratio_max: [Option<f64>; 2],
    ratio_sum: f64,
    ratio_count: u64,
    traj_error_sum: f64,
    traj_sq_sum: f64,
    contact_samples: [u64; 2],
    cop_distance_sum: f64,
    cop_samples: u64,
    support: Vec<[f64; 2]>,
}

impl FeatureAccumulator {
    /// A new walk starting with the torso at `start`, sampled every `h` s.
    pub fn new(h: f64, contact_threshold: f64, start: [f64; 3]) -> Self {
        FeatureAccumulator {
            h,
            contact_threshold,
            start,
            last_time: 0.0,
            last_torso: start,
            samples: 0,
            torque_sq_sum: 0.0,
            ratio_max: [None; 2],
            ratio_sum: 0.0,
            ratio_count: 0,
            traj_error_sum: 0.0,
            traj_sq_sum: 0.0,
            contact_samples: [0; 2],
            cop_distance_sum: 0.0,
            cop_samples: 0,
            support: Vec::with_capacity(16),
        }
    }

    /// Adds the state after one step.
    pub fn push(&mut self, sample: &Sample) {
        self.samples += 1;
        self.last_time = sample.time;
        self.last_torso = sample.torso;
        self.torque_sq_sum += sample.torque_sq;

        let dx = sample.torso[0] - sample.intended[0];
        let dy = sample.torso[1] - sample.intended[1];
        let error_sq = dx * dx + dy * dy;
        self.traj_error_sum += error_sq.sqrt();
        self.traj_sq_sum += error_sq;

        self.support.clear();
        for (side, points) in sample.feet.iter().enumerate() {
            let mut in_contact = false;
            for p in points.iter().filter(|p| p.normal > self.contact_threshold) {
                in_contact = true;
                let ratio = p.tangential / p.normal;
                self.ratio_max[side] = Some(self.ratio_max[side].map_or(ratio, |m| m.max(ratio)));
                self.ratio_sum += ratio;
                self.ratio_count += 1;
            }
            if in_contact {
                self.contact_samples[side] += 1;
                self.support.extend_from_slice(&sample.soles[side]);
            }
        }
        let cop = centre_of_pressure(sample.feet, self.contact_threshold);
        if let (Some(cop), Some(centre)) = (cop, support_centre(&self.support)) {
            self.cop_distance_sum += (cop[0] - centre[0]).hypot(cop[1] - centre[1]);
            self.cop_samples += 1;
        }
    }

    /// The features of the walk so far (`None` where undefined).
    pub fn features(&self) -> FeatureValues {
        let walked = self.last_time;
        let per_time = |value: f64| (walked > 0.0).then(|| value / walked);
        let per_sample = |value: f64, n: u64| (n > 0).then(|| value / n as f64);
        let tau_total = self.h * self.torque_sq_sum;
        let duty = |side: usize| per_sample(self.contact_samples[side] as f64, self.samples);
        let duty_factor_diff = duty(0).zip(duty(1)).map(|(l, r)| (l - r).abs());
        [
            ("v_mean", per_time(self.last_torso[0] - self.start[0])),
            ("tau_total", (self.samples > 0).then_some(tau_total)),
            ("tau_mean", per_time(tau_total)),
            ("fr_left", self.ratio_max[0]),
            ("fr_right", self.ratio_max[1]),
            ("fr_global", per_sample(self.ratio_sum, self.ratio_count)),
            ("traj_error_mean", per_sample(self.traj_error_sum, self.samples)),
            ("traj_mse", per_sample(self.traj_sq_sum, self.samples)),
            ("duty_factor_diff", duty_factor_diff),
            ("cop_distance", per_sample(self.cop_distance_sum, self.cop_samples)),
        ]
        .into_iter()
        .map(|(name, value)| (name.to_string(), value))
        .collect()
    }
}

/// The centre of pressure of the contact points above `threshold` newtons
/// (force-weighted mean position); `None` without contact.
pub fn centre_of_pressure(feet: [&[ContactPoint]; 2], threshold: f64) -> Option<[f64; 2]> {
    let (mut force, mut moment) = (0.0, [0.0, 0.0]);
    for p in feet.iter().flat_map(|points| points.iter()).filter(|p| p.normal > threshold) {
        force += p.normal;
        moment[0] += p.normal * p.position[0];
        moment[1] += p.normal * p.position[1];
    }
    (force > 0.0).then(|| [moment[0] / force, moment[1] / force])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;

    const H: f64 = 0.01;

    fn point(x: f64, y: f64, normal: f64, tangential: f64) -> ContactPoint {
        ContactPoint { position: [x, y], normal, tangential }
    }

    /// The corners of a unit-square sole at (x, y).
    fn outline(x: f64, y: f64) -> [[f64; 2]; 4] {
        [[x, y], [x + 1.0, y], [x + 1.0, y + 1.0], [x, y + 1.0]]
    }

    /// The left sole at (0, 1) and the right at (0, −1).
    const SOLES: [[[f64; 2]; 4]; 2] = [
        [[0.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]],
        [[0.0, -1.0], [1.0, -1.0], [1.0, 0.0], [0.0, 0.0]],
    ];

    /// Equal forces at the corners of a sole.
    fn loaded(sole: [[f64; 2]; 4], normal: f64) -> [ContactPoint; 4] {
        sole.map(|[x, y]| point(x, y, normal, 0.0))
    }

    /// A sample with the torso still at the origin.
    fn s<'a>(time: f64, feet: [&'a [ContactPoint]; 2]) -> Sample<'a> {
        Sample { time, torso: [0.0; 3], intended: [0.0; 2], torque_sq: 0.0, feet, soles: SOLES }
    }

    fn value(acc: &FeatureAccumulator, name: &str) -> Option<f64> {
        acc.features()[name]
    }

    fn assert_close(actual: Option<f64>, expected: f64) {
        let actual = actual.expect("feature is defined");
        assert!((actual - expected).abs() < 1e-12, "{actual} != {expected}");
    }

    #[test]
    fn every_catalog_feature_is_reported() {
        let names: Vec<_> =
            FeatureAccumulator::new(H, 0.1, [0.0; 3]).features().into_keys().collect();
        let mut expected: Vec<_> = catalog().iter().map(|f| f.name.to_string()).collect();
        expected.sort();
        assert_eq!(names, expected);
    }

    #[test]
    fn empty_walk_is_all_null() {
        let acc = FeatureAccumulator::new(H, 0.1, [0.0; 3]);
        assert!(acc.features().values().all(Option::is_none));
    }

    #[test]
    fn speed_and_torque_integrals() {
        // 100 samples over 1 s, torso moving 0.3 m forward with lateral wobble;
        // τᵀτ alternates 2 and 4 (mean 3).
        let mut acc = FeatureAccumulator::new(H, 0.1, [0.5, 0.0, 0.3]);
        for k in 1..=100 {
            let t = k as f64 * H;
            let torso = [0.5 + 0.3 * t, 0.01 * (k % 2) as f64, 0.3];
            let torque_sq = if k % 2 == 0 { 2.0 } else { 4.0 };
            acc.push(&Sample {
                time: t,
                torso,
                intended: [torso[0], 0.0],
                torque_sq,
                ..s(t, [&[], &[]])
            });
        }
        assert_close(value(&acc, "v_mean"), 0.3);
        assert_close(value(&acc, "tau_total"), 3.0); // h·Σ = 0.01 · 300
        assert_close(value(&acc, "tau_mean"), 3.0); // (h/t_f)·Σ with t_f = 1
        assert_close(value(&acc, "traj_error_mean"), 0.005); // half the samples 0.01 off
        assert_close(value(&acc, "traj_mse"), 0.00005);
        assert_eq!(value(&acc, "fr_left"), None, "never in contact");
        assert_close(value(&acc, "duty_factor_diff"), 0.0);
        assert_eq!(value(&acc, "cop_distance"), None);
    }

    #[test]
    fn backward_walk_has_negative_speed() {
        let mut acc = FeatureAccumulator::new(H, 0.1, [0.0; 3]);
        acc.push(&Sample { torso: [-0.1, 0.0, 0.0], ..s(2.0, [&[], &[]]) });
        assert_close(value(&acc, "v_mean"), -0.05);
    }

    #[test]
    fn friction_ratios_and_duty_factors() {
        let mut acc = FeatureAccumulator::new(H, 0.5, [0.0; 3]);
        let left = [point(0.0, 0.0, 10.0, 1.0), point(1.0, 0.0, 10.0, 3.0)]; // ratios 0.1, 0.3
        let right = [point(0.0, -1.0, 4.0, 2.0), point(1.0, -1.0, 0.4, 0.39)]; // 0.5; second below threshold
        acc.push(&s(0.01, [&left, &right]));
        acc.push(&s(0.02, [&left, &[]]));
        acc.push(&s(0.03, [&left, &[]]));
        acc.push(&s(0.04, [&[], &[]]));
        assert_close(value(&acc, "fr_left"), 0.3);
        assert_close(value(&acc, "fr_right"), 0.5);
        // Points counted: 3 samples × (0.1, 0.3) + one 0.5 → (1.2 + 0.5) / 7.
        assert_close(value(&acc, "fr_global"), 1.7 / 7.0);
        // df_left = 3/4, df_right = 1/4.
        assert_close(value(&acc, "duty_factor_diff"), 0.5);
    }

    #[test]
    fn cop_distance_single_and_double_support() {
        let mut acc = FeatureAccumulator::new(H, 0.1, [0.0; 3]);
        // Single support, CoP at the sole's centre: distance 0.
        acc.push(&s(0.01, [&loaded(SOLES[0], 5.0), &[]]));
        // Single support rolled onto one corner (0, 1): the other corner is
        // below the threshold. CoP (0, 1), the sole's centre (0.5, 1.5).
        let corner = [point(0.0, 1.0, 8.0, 0.0), point(1.0, 1.0, 0.05, 0.0)];
        acc.push(&s(0.02, [&corner, &[]]));
        // Double support, left loaded 3× the right: the hull of both soles is
        // the 1 × 3 box, centre (0.5, 0.5); CoP (0.5, 0.75·1.5 + 0.25·(−0.5)) = (0.5, 1.0).
        acc.push(&s(0.03, [&loaded(SOLES[0], 3.0), &loaded(SOLES[1], 1.0)]));
        // Right foot only, soles staggered: its own sole's centre counts.
        let staggered =
            Sample { soles: [outline(5.0, 5.0), outline(2.0, -1.0)], ..s(0.04, [&[], &[]]) };
        let right = loaded(outline(2.0, -1.0), 2.0);
        acc.push(&Sample { feet: [&[], &right], ..staggered });
        let expected = (0.0 + 0.5f64.hypot(0.5) + 0.5 + 0.0) / 4.0;
        assert_close(value(&acc, "cop_distance"), expected);
    }
}
