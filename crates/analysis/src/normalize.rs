//! NORMALIZE_FEATURES (eq. 6.5): min–max scaling of each feature over all of
//! D_s, so that features of different units weigh alike in distances.

use crate::SensitivityData;

/// The per-feature range [min, max] over every row of D_s (falls included,
/// as the thesis normalizes over the whole dataset).
#[derive(Debug, Clone, PartialEq)]
pub struct Normalization {
    /// `None` for a feature that no row of D_s defines.
    ranges: Vec<Option<(f64, f64)>>,
}

impl Normalization {
    /// The ranges of `data`'s features: one pass over the rows.
    pub fn of(data: &SensitivityData) -> Self {
        let mut ranges: Vec<Option<(f64, f64)>> = vec![None; data.feature_names().len()];
        for row in 0..data.rows().len() {
            for (feature, range) in ranges.iter_mut().enumerate() {
                if let Some(v) = data.value(row, feature) {
                    *range = Some(range.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
                }
            }
        }
        Normalization { ranges }
    }

    /// [min, max] of the feature at index `feature`; `None` if D_s never defines it.
    pub fn range(&self, feature: usize) -> Option<(f64, f64)> {
        self.ranges[feature]
    }

    /// (b − min)/(max − min) for the feature at index `feature`.
    ///
    /// A feature that is constant over D_s maps to 0 whatever `value` is: it
    /// cannot tell contexts apart, and dividing by a zero range would not be
    /// defined. `None` when D_s never defines the feature. Values outside the
    /// range of D_s (a new observation) map outside [0, 1].
    pub fn normalize(&self, feature: usize, value: f64) -> Option<f64> {
        let (lo, hi) = self.ranges[feature]?;
        Some(if hi > lo { (value - lo) / (hi - lo) } else { 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;

    #[test]
    fn min_max_over_all_rows_including_falls() {
        let rows = vec![
            row(0, 0.0, true, &[("v_mean", Some(0.1)), ("tau_mean", Some(3.0))]),
            row(0, 1.0, false, &[("v_mean", Some(-0.3)), ("tau_mean", Some(3.0))]),
            row(1, 0.0, true, &[("v_mean", Some(0.5)), ("tau_mean", Some(3.0))]),
        ];
        let names = vec!["v_mean".to_string(), "tau_mean".into(), "cop_distance".into()];
        let data = SensitivityData::new(names, rows).unwrap();
        let norm = Normalization::of(&data);
        assert_eq!(norm.range(0), Some((-0.3, 0.5)), "the fall's value widens the range");
        assert!((norm.normalize(0, 0.1).unwrap() - 0.5).abs() < 1e-12);
        assert!(
            (norm.normalize(0, 0.9).unwrap() - 1.5).abs() < 1e-12,
            "outside D_s maps outside [0, 1]"
        );
        assert_eq!(norm.normalize(1, 7.0), Some(0.0), "a constant feature maps to 0");
        assert_eq!(norm.normalize(2, 1.0), None, "a feature D_s never defines has no scale");
    }
}
