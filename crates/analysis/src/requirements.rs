//! Requirements P = (h_p, w_p): which features matter, in which order, and
//! how far from the best each may fall (Alg. 8's input).

use serde::{Deserialize, Serialize};

use crate::{AnalysisError, SensitivityData};

/// One stage of the hierarchy: a feature and its weight w in (0, 1].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Requirement {
    pub feature: String,
    pub weight: f64,
}

/// The hierarchy h_p (most important first) with one weight per feature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Requirements {
    stages: Vec<Requirement>,
}

/// A requirements file as the caller deserializes it (e.g. from TOML):
/// `hierarchy = ["v_mean", ...]`, `weights = [1.0, ...]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RequirementsFile {
    pub hierarchy: Vec<String>,
    pub weights: Vec<f64>,
}

/// The thesis's presets: (name, hierarchy, weights).
const PRESETS: [(&str, &[&str], &[f64]); 3] = [
    ("speed", &["v_mean"], &[1.0]),
    (
        "balanced-friction",
        &["tau_total", "v_mean", "fr_global", "traj_error_mean"],
        &[0.7, 0.7, 0.5, 0.5],
    ),
    ("balanced-slope", &["tau_mean", "v_mean", "traj_mse", "cop_distance"], &[0.8, 0.7, 0.5, 0.5]),
];

impl Requirements {
    /// Requirements from a hierarchy and its weights: the same lengths, at
    /// least one feature, each feature once, weights in (0, 1].
    pub fn new(hierarchy: Vec<String>, weights: Vec<f64>) -> Result<Self, AnalysisError> {
        if hierarchy.len() != weights.len() {
            return Err(AnalysisError::RequirementsLength {
                hierarchy: hierarchy.len(),
                weights: weights.len(),
            });
        }
        if hierarchy.is_empty() {
            return Err(AnalysisError::EmptyRequirements);
        }
        let mut stages: Vec<Requirement> = Vec::with_capacity(hierarchy.len());
        for (feature, weight) in hierarchy.into_iter().zip(weights) {
            // Written so that NaN fails too.
            if !(weight > 0.0 && weight <= 1.0) {
                return Err(AnalysisError::Weight { feature, weight });
            }
            if stages.iter().any(|s| s.feature == feature) {
                return Err(AnalysisError::DuplicateRequirement(feature));
            }
            stages.push(Requirement { feature, weight });
        }
        Ok(Requirements { stages })
    }

    /// A preset by name: `speed`, `balanced-friction` or `balanced-slope`.
    pub fn preset(name: &str) -> Result<Self, AnalysisError> {
        let (_, hierarchy, weights) =
            PRESETS.iter().find(|(n, _, _)| *n == name).ok_or_else(|| {
                AnalysisError::UnknownPreset {
                    name: name.to_string(),
                    allowed: Self::preset_names().join(", "),
                }
            })?;
        Self::new(hierarchy.iter().map(|f| f.to_string()).collect(), weights.to_vec())
    }

    pub fn preset_names() -> Vec<&'static str> {
        PRESETS.iter().map(|(name, _, _)| *name).collect()
    }

    /// Requirements from a file's contents, validated against D_s.
    pub fn from_file(
        file: RequirementsFile,
        data: &SensitivityData,
    ) -> Result<Self, AnalysisError> {
        let requirements = Self::new(file.hierarchy, file.weights)?;
        requirements.feature_indices(data)?;
        Ok(requirements)
    }

    /// The stages, most important first.
    pub fn stages(&self) -> &[Requirement] {
        &self.stages
    }

    /// The index in `data` of each stage's feature; an error names the first
    /// feature `data` lacks.
    pub fn feature_indices(&self, data: &SensitivityData) -> Result<Vec<usize>, AnalysisError> {
        self.stages
            .iter()
            .map(|s| {
                data.feature_index(&s.feature).ok_or_else(|| AnalysisError::UnknownFeature {
                    feature: s.feature.clone(),
                    allowed: data.allowed_features(),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::tests::row;

    fn data() -> SensitivityData {
        let names = ["v_mean", "tau_mean"].map(String::from).to_vec();
        SensitivityData::new(names, vec![row(0, 0.0, true, &[])]).unwrap()
    }

    fn file(json: &str) -> RequirementsFile {
        serde_json::from_str(json).unwrap()
    }

    #[test]
    fn presets_follow_the_thesis() {
        let stages = |name| {
            let r = Requirements::preset(name).unwrap();
            r.stages().iter().map(|s| (s.feature.clone(), s.weight)).collect::<Vec<_>>()
        };
        assert_eq!(stages("speed"), [("v_mean".to_string(), 1.0)]);
        let friction = stages("balanced-friction");
        assert_eq!(friction[0], ("tau_total".to_string(), 0.7));
        assert_eq!(friction[3], ("traj_error_mean".to_string(), 0.5));
        assert_eq!(stages("balanced-slope")[2], ("traj_mse".to_string(), 0.5));
        let unknown = Requirements::preset("fast").unwrap_err().to_string();
        assert!(
            unknown.contains("'fast'")
                && unknown.contains("speed, balanced-friction, balanced-slope"),
            "{unknown}"
        );
    }

    #[test]
    fn preset_features_are_in_the_catalog() {
        for name in Requirements::preset_names() {
            for stage in Requirements::preset(name).unwrap().stages() {
                assert!(
                    features::feature_info(&stage.feature).is_some(),
                    "{name}: {}",
                    stage.feature
                );
            }
        }
    }

    #[test]
    fn a_file_is_validated_against_the_dataset() {
        let ok = Requirements::from_file(
            file(r#"{"hierarchy": ["tau_mean", "v_mean"], "weights": [0.8, 1.0]}"#),
            &data(),
        );
        assert_eq!(ok.unwrap().stages()[1], Requirement { feature: "v_mean".into(), weight: 1.0 });
        let err = |json| Requirements::from_file(file(json), &data()).unwrap_err();
        let missing = err(r#"{"hierarchy": ["traj_mse"], "weights": [0.5]}"#);
        assert_eq!(
            missing,
            AnalysisError::UnknownFeature {
                feature: "traj_mse".into(),
                allowed: "v_mean, tau_mean".into()
            }
        );
        assert_eq!(
            err(r#"{"hierarchy": ["v_mean"], "weights": [0.5, 0.5]}"#),
            AnalysisError::RequirementsLength { hierarchy: 1, weights: 2 }
        );
        assert_eq!(err(r#"{"hierarchy": [], "weights": []}"#), AnalysisError::EmptyRequirements);
        assert_eq!(
            err(r#"{"hierarchy": ["v_mean"], "weights": [0.0]}"#),
            AnalysisError::Weight { feature: "v_mean".into(), weight: 0.0 }
        );
        assert_eq!(
            err(r#"{"hierarchy": ["v_mean"], "weights": [1.01]}"#),
            AnalysisError::Weight { feature: "v_mean".into(), weight: 1.01 }
        );
        assert_eq!(
            err(r#"{"hierarchy": ["v_mean", "v_mean"], "weights": [1, 1]}"#),
            AnalysisError::DuplicateRequirement("v_mean".into())
        );
        assert!(
            serde_json::from_str::<RequirementsFile>(
                r#"{"hierarchy": [], "weights": [], "order": 1}"#
            )
            .is_err()
        );
    }
}
