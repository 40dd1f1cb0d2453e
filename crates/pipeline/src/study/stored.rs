//! A study's tables read back from the store it ran on, for `gaitlab
//! report`: the store names its study ([`Store::study`]), the recipe says
//! which of our tables stand beside which of the thesis's, and each of our
//! tables is a function of what the stages stored (the fronts, D_t for the
//! correlation, D_s, adapt-eval's decisions and trials).

use analysis::ZeroMethod;
use analysis::correlation::Rule;

use super::{Correlate, Recipe, SUCCESS_SPEED, Scale, fronts_table};
use crate::adaptation::evaluation::Evaluation;
use crate::correlation::ChoiceSettings;
use crate::table::Table;
use crate::{Error, Store};

/// The study that made a store, and its side-by-side tables.
#[derive(Debug, Clone)]
pub struct StoredStudy {
    pub recipe: Recipe,
    pub scale: Scale,
    /// Which of its explorations the store holds (1, or 2).
    pub stage: u8,
    /// As `gaitlab study` prints them, for the stages the store holds.
    pub side_by_side: Vec<Table>,
}

/// `None` for a store that no study made.
pub fn read(store: &Store) -> Result<Option<StoredStudy>, Error> {
    let Some(record) = store.study()? else { return Ok(None) };
    let recipe = super::find(&record.name)?;
    let scale: Scale = record.scale.parse()?;
    let side_by_side = recipe.side_by_side(&tables(store, &recipe, record.stage)?, record.stage);
    Ok(Some(StoredStudy { recipe, scale, stage: record.stage, side_by_side }))
}

/// Our tables of the stages `store` (the study's exploration `stage`)
/// holds: the fronts', stage 1's correlation (in a two-stage study),
/// sensitivity's (with D_s) and adapt-eval's (with its evaluation), as the
/// study's stages print them (Pratt's Wilcoxon, the second success rate at
/// [`SUCCESS_SPEED`]).
pub fn tables(store: &Store, recipe: &Recipe, stage: u8) -> Result<Vec<Table>, Error> {
    let mut ours = vec![fronts_table(store, recipe.min_speed)?];
    if let Some(correlate) = recipe.correlate.as_ref().filter(|_| stage == 1) {
        ours.extend(correlation_tables(store, correlate)?);
    }
    if store.has_sensitivity()? {
        let input = crate::sensitivity::report_input(store)?;
        ours.extend(crate::sensitivity::tables::tables(&input));
    }
    let Some(adaptation) = crate::adaptation::stored::read(store)? else { return Ok(ours) };
    if let Some(stored) = adaptation.evaluation {
        let evaluation = Evaluation {
            variables: adaptation.variables,
            requirements: stored.requirements,
            torque: stored.torque,
            min_speed: SUCCESS_SPEED,
            oracle: false,
            zero_method: ZeroMethod::Pratt,
            // A study runs adapt-eval with the default budget.
            max_trials: crate::adaptation::evaluation::DEFAULT_MAX_TRIALS,
            results: stored.datasets.into_iter().map(|(_, results)| results).collect(),
            fallbacks: Vec::new(),
        };
        ours.extend(evaluation.tables());
    }
    Ok(ours)
}

/// Tables 5.13–5.15 as `gaitlab correlate --select K` prints them: the
/// correlations of every trial of the store, centred, and the choice.
pub fn correlation_tables(store: &Store, correlate: &Correlate) -> Result<Vec<Table>, Error> {
    let explored = crate::correlation::explored(store, None)?;
    let settings =
        ChoiceSettings { rule: Rule::Top(correlate.select), ..ChoiceSettings::default() };
    let analysis = crate::correlation::analyse(&explored, &settings);
    let mut tables =
        crate::correlation::tables(&analysis.correlations, &explored.scope, &explored.suffix())
            .to_vec();
    tables.push(analysis.choice_table(&explored));
    Ok(tables)
}
