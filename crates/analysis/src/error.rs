//! The one error type of the adaptation algorithms: each variant names the
//! thing at fault and what is allowed instead.

use thiserror::Error;

use crate::ContextKey;

/// What can go wrong building the sensitivity dataset D_s or adapting with it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AnalysisError {
    #[error("the sensitivity dataset D_s has no rows; run the sensitivity stage first")]
    EmptyDataset,
    #[error("the sensitivity dataset D_s has no features; give at least one feature name")]
    NoFeatures,
    #[error(
        "feature '{0}' is listed twice in the sensitivity dataset; each feature name must be unique"
    )]
    DuplicateFeature(String),
    #[error(
        "feature '{0}' is not in the feature catalog, so its direction is unknown; \
         give it with SensitivityData::with_directions"
    )]
    UnknownDirection(String),
    #[error(
        "row (solution {solution}, context {context}) has feature '{feature}', which is not one of the dataset's features [{allowed}]"
    )]
    UnknownRowFeature { solution: usize, context: ContextKey, feature: String, allowed: String },
    #[error(
        "row (solution {solution}, context {context}) has {feature} = {value}; values must be finite (use None for undefined)"
    )]
    NonFiniteValue { solution: usize, context: ContextKey, feature: String, value: f64 },
    #[error("row of solution {solution} has context {context}; contexts must be finite")]
    NonFiniteContext { solution: usize, context: ContextKey },
    #[error(
        "row (solution {solution}, context {context}) has {found} context values, the first row {expected}; every context of D_s sets the same variables"
    )]
    MixedVariables { solution: usize, context: ContextKey, found: usize, expected: usize },
    #[error(
        "solution {solution} appears twice at context {context}; D_s holds one trial per (solution, context)"
    )]
    DuplicateRow { solution: usize, context: ContextKey },
    #[error(
        "requirement feature '{feature}' is not in the sensitivity dataset; allowed: [{allowed}]"
    )]
    UnknownFeature { feature: String, allowed: String },
    #[error(
        "requirements have {hierarchy} hierarchy features but {weights} weights; give one weight per feature"
    )]
    RequirementsLength { hierarchy: usize, weights: usize },
    #[error("requirements have an empty hierarchy; give at least one feature")]
    EmptyRequirements,
    #[error("requirement weight {weight} for '{feature}' is outside (0, 1]")]
    Weight { feature: String, weight: f64 },
    #[error(
        "requirement feature '{0}' appears twice in the hierarchy; each feature may be filtered once"
    )]
    DuplicateRequirement(String),
    #[error("unknown requirements preset '{name}'; allowed: {allowed}")]
    UnknownPreset { name: String, allowed: String },
    #[error(
        "identification feature '{feature}' is not in the sensitivity dataset; allowed: [{allowed}]"
    )]
    UnknownIdentificationFeature { feature: String, allowed: String },
    #[error("identification feature '{0}' is listed twice; give each feature once")]
    DuplicateIdentificationFeature(String),
    #[error("the identification features are an empty list; give at least one feature")]
    NoIdentificationFeatures,
    #[error("dispersion ratio cut-off c_d = {0} is outside [0, 1]")]
    DispersionRatio(f64),
    #[error(
        "no solution of D_s walked without falling in any context; there is no identification solution"
    )]
    NoSuccessfulSolution,
    #[error("{0} works on contexts of one variable; the contexts of D_s are points of several")]
    OneVariableOnly(&'static str),
    #[error("context {0} is not one of the contexts Θ_s of the sensitivity dataset")]
    UnknownContext(ContextKey),
    #[error("solution {0} is not in the sensitivity dataset")]
    UnknownSolution(usize),
    #[error(
        "the identification trial measured none of the dataset's features [{allowed}]; it cannot identify a context"
    )]
    NoObservedFeatures { allowed: String },
    #[error("there are no candidate rows to select a solution from")]
    NoCandidates,
    #[error("the oracle's rows must all be at the one unknown context, but they span {0} contexts")]
    OracleContexts(usize),
}
