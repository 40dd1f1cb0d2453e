//! A study's tables read back from the store it ran on, for `gaitlab
//! report`: the store names its study ([`Store::study`]), the recipe says
//! which of our tables stand beside which of the thesis's, and each of our
//! tables is a function of what the stages stored (the fronts, D_s,
//! adapt-eval's decisions and trials).

use analysis::ZeroMethod;

use super::{Recipe, SUCCESS_SPEED, Scale, fronts_table};
use crate::adaptation::evaluation::Evaluation;
use crate::table::Table;
use crate::{Error, Store};

/// The study that made a store, and its side-by-side tables.
#[derive(Debug, Clone)]
pub struct StoredStudy {
    pub recipe: Recipe,
    pub scale: Scale,
    /// As `gaitlab study` prints them, for the stages the store holds.
    pub side_by_side: Vec<Table>,
}

/// `None` for a store that no study made.
pub fn read(store: &Store) -> Result<Option<StoredStudy>, Error> {
    let Some(record) = store.study()? else { return Ok(None) };
    let recipe = super::find(&record.name)?;
    let scale: Scale = record.scale.parse()?;
    let side_by_side = recipe.side_by_side(&tables(store, &recipe)?);
    Ok(Some(StoredStudy { recipe, scale, side_by_side }))
}

/// Our tables of the stages `store` holds: the fronts', sensitivity's (with
/// D_s) and adapt-eval's (with its evaluation), as the study's stages print
/// them (Pratt's Wilcoxon, the second success rate at [`SUCCESS_SPEED`]).
pub fn tables(store: &Store, recipe: &Recipe) -> Result<Vec<Table>, Error> {
    let mut ours = vec![fronts_table(store, recipe.min_speed)?];
    if store.has_sensitivity()? {
        let input = crate::sensitivity::report_input(store)?;
        ours.extend(crate::sensitivity::tables::tables(&input));
    }
    let Some(adaptation) = crate::adaptation::stored::read(store)? else { return Ok(ours) };
    if let Some(stored) = adaptation.evaluation {
        let evaluation = Evaluation {
            variable: adaptation.variable,
            requirements: stored.requirements,
            torque: stored.torque,
            min_speed: SUCCESS_SPEED,
            oracle: false,
            zero_method: ZeroMethod::Pratt,
            results: stored.datasets.into_iter().map(|(_, results)| results).collect(),
            fallbacks: Vec::new(),
        };
        ours.extend(evaluation.tables());
    }
    Ok(ours)
}
