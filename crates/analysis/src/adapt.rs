//! One adaptation, end to end: D_s → x_id → (trial) → b_new → θ_id → x*.

use crate::{
    AnalysisError, IdSolution, IdentificationOptions, IdentifiedContext, Normalization,
    Observation, Requirements, Selection, SensitivityData, identify_context, select_at_context,
    select_id_solution,
};

/// Everything one adaptation decided, for reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Adaptation {
    pub id_solution: IdSolution,
    /// What x_id's trial in the unknown context observed (b_new).
    pub observation: Observation,
    pub identified: IdentifiedContext,
    /// x*, chosen on D_id.
    pub selection: Selection,
}

/// Adapts to an unknown context: picks x_id, runs `trial(x_id)` (the one
/// simulator call; the final trial of x* is the caller's), identifies θ_id
/// and selects x* on D_id.
///
/// For many unknown contexts over one D_s, compute [`Normalization`] and
/// [`select_id_solution`] once and call the steps directly.
pub fn adapt(
    data: &SensitivityData,
    options: &IdentificationOptions,
    requirements: &Requirements,
    mut trial: impl FnMut(usize) -> Observation,
) -> Result<Adaptation, AnalysisError> {
    // Validate the requirements before spending a trial.
    requirements.feature_indices(data)?;
    let norm = Normalization::of(data);
    let id_solution = select_id_solution(data, &norm, options)?;
    let observation = trial(id_solution.solution);
    let identified = identify_context(data, &norm, &id_solution, &observation)?;
    let selection = select_at_context(data, identified.context, requirements)?;
    Ok(Adaptation { id_solution, observation, identified, selection })
}
