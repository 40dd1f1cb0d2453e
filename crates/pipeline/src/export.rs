//! A store's tables as wide CSV for pandas/polars: one row per trial, front
//! member, generation or D_s trial, one column per context variable, parameter and
//! feature (measured `f`, penalized `f_penalized`; statistics `f_n`, `f_min`,
//! `f_mean`, `f_max`). Empty cells are NULL (undefined); booleans are
//! `true`/`false`; floats are written so that they read back exactly.

use std::collections::HashMap;
use std::io::{self, Write};

use features::{Context, context_label};
use store::{ContextRow, Store, StoreError, StoredTrial, TrialSet, Trials};

use crate::csv::{Cell, write_header, write_row};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Table {
    /// D_t: every trial.
    Trials,
    /// D_Pf: the stored front of each context.
    Fronts,
    /// Per-generation statistics.
    Generations,
    /// D_s: every front solution in every context of Θ_s.
    Sensitivity,
    /// Every adaptation decision (adapt, adapt-eval) with its final trial.
    Adaptation,
    /// Every trial of a D_s solution at an unknown context.
    AdaptationTrials,
}

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("writing the CSV: {0}")]
    Io(#[from] io::Error),
    /// The table's command has not run on this store (the message says which to run).
    #[error("{0}")]
    Missing(String),
}

pub fn export(store: &Store, table: Table, out: &mut dyn Write) -> Result<(), ExportError> {
    let layout = Layout::read(store)?;
    match table {
        Table::Trials => trials(store, &layout, out, Trials::All)?,
        Table::Fronts => trials(store, &layout, out, Trials::Fronts)?,
        Table::Generations => generations(store, &layout, out)?,
        Table::Sensitivity => {
            if !store.has_sensitivity()? {
                let missing = crate::sensitivity::no_sensitivity(store).to_string();
                return Err(ExportError::Missing(missing));
            }
            solution_trials(store, &layout, out, TrialSet::Sensitivity)?
        }
        Table::Adaptation | Table::AdaptationTrials => {
            if !store.has_adaptation()? {
                let path = store.path().display();
                return Err(ExportError::Missing(format!(
                    "{path} has no adaptation results; run `gaitlab adapt {path} …` or `gaitlab adapt-eval {path} …` first"
                )));
            }
            match table {
                Table::Adaptation => adaptation(store, &layout, out)?,
                _ => solution_trials(store, &layout, out, TrialSet::Adaptation)?,
            }
        }
    }
    out.flush()?;
    Ok(())
}

/// The columns every table shares: contexts and their variables, the tuned
/// parameters, the features present.
struct Layout {
    contexts: HashMap<i64, ContextRow>,
    variables: Vec<String>,
    /// (param_index, id) of the tuned parameters, in genome order.
    tuned: Vec<(i64, String)>,
    features: Vec<String>,
}

impl Layout {
    fn read(store: &Store) -> Result<Layout, StoreError> {
        let contexts = store.contexts()?;
        let mut variables: Vec<String> =
            contexts.iter().flat_map(|c| c.values.keys().cloned()).collect();
        variables.sort();
        variables.dedup();
        let mut tuned: Vec<(i64, i64, String)> = store
            .parameters()?
            .into_iter()
            .filter_map(|p| p.genome_index.map(|gene| (gene, p.param_index, p.id)))
            .collect();
        tuned.sort();
        let mut features = store.feature_names()?;
        // Catalog order first (the order people know), then any others by name.
        let rank = |name: &str| {
            features::catalog().iter().position(|f| f.name == name).unwrap_or(usize::MAX)
        };
        features.sort_by(|a, b| (rank(a), a).cmp(&(rank(b), b)));
        Ok(Layout {
            contexts: contexts.into_iter().map(|c| (c.context_id, c)).collect(),
            variables,
            tuned: tuned.into_iter().map(|(_, index, id)| (index, id)).collect(),
            features,
        })
    }

    fn context_header(&self) -> Vec<String> {
        let mut names = vec!["context_id".to_owned(), "context".to_owned()];
        names.extend(self.variables.iter().cloned());
        names
    }

    fn context_cells(&self, context_id: i64) -> Vec<Cell> {
        let context = self.contexts.get(&context_id);
        let mut cells = vec![Cell::Int(context_id), Cell::text(context.map(|c| c.label.clone()))];
        cells.extend(
            self.variables
                .iter()
                .map(|v| Cell::real(context.and_then(|c| c.values.get(v).copied()))),
        );
        cells
    }
}

/// The variables any of `contexts` sets, by name.
fn variables(contexts: &[(i64, Context)]) -> Vec<String> {
    let mut variables: Vec<String> = contexts.iter().flat_map(|(_, c)| c.keys().cloned()).collect();
    variables.sort();
    variables.dedup();
    variables
}

/// X_Pf_all: solution id → (front context id, front trial id).
fn solutions(store: &Store) -> Result<HashMap<i64, (i64, i64)>, StoreError> {
    Ok(store
        .sensitivity_solutions()?
        .into_iter()
        .map(|s| (s.solution_id, (s.context_id, s.trial_id)))
        .collect())
}

/// The measured, then the penalized value of every feature (empty without a trial).
fn feature_cells(layout: &Layout, trial: Option<&StoredTrial>) -> Vec<Cell> {
    let value = |values: Option<&features::FeatureValues>, f: &String| {
        Cell::real(values.and_then(|v| v.get(f).copied().flatten()))
    };
    let measured = layout.features.iter().map(|f| value(trial.map(|t| &t.measured), f));
    let penalized = layout.features.iter().map(|f| value(trial.map(|t| &t.penalized), f));
    measured.chain(penalized).collect()
}

fn failure_cell(failure: Option<features::Failure>) -> Cell {
    Cell::text(failure.map(|f| f.as_str().to_owned()))
}

const TRIAL_COLUMNS: [&str; 9] = [
    "trial_id",
    "generation",
    "individual",
    "success",
    "failure",
    "reason",
    "fall_time",
    "duration",
    "wall_time",
];

fn trials(
    store: &Store,
    layout: &Layout,
    out: &mut dyn Write,
    which: Trials,
) -> Result<(), ExportError> {
    let mut header = layout.context_header();
    if which == Trials::Fronts {
        header.push("position".to_owned());
    }
    header.extend(TRIAL_COLUMNS.iter().map(|c| c.to_string()));
    header.extend(layout.tuned.iter().map(|(_, id)| id.clone()));
    header.extend(layout.features.iter().cloned());
    header.extend(layout.features.iter().map(|f| format!("{f}_penalized")));
    write_header(out, &header)?;
    store.each_trial(which, |trial| {
        let mut cells = layout.context_cells(trial.context_id);
        if let Some(position) = trial.position {
            cells.push(Cell::Int(position));
        }
        cells.extend([
            Cell::Int(trial.trial_id),
            Cell::Int(trial.generation),
            Cell::Int(trial.individual),
            Cell::Bool(trial.success),
            failure_cell(trial.failure),
            Cell::text(trial.reason),
            Cell::real(trial.fall_time),
            Cell::Real(trial.duration),
            Cell::Real(trial.wall_time),
        ]);
        cells.extend(
            layout.tuned.iter().map(|(index, _)| Cell::real(trial.params.get(index).copied())),
        );
        let value = |values: &features::FeatureValues, f: &String| {
            Cell::real(values.get(f).copied().flatten())
        };
        cells.extend(layout.features.iter().map(|f| value(&trial.measured, f)));
        cells.extend(layout.features.iter().map(|f| value(&trial.penalized, f)));
        write_row(out, &cells).map_err(ExportError::Io)
    })
}

const SOLUTION_TRIAL_COLUMNS: [&str; 7] =
    ["success", "failure", "reason", "fall_time", "duration", "wall_time", "front_trial_id"];

/// Trials of the D_s solutions in the contexts of a set (see
/// `solution_trials`): the tested context and its variables, the solution
/// and the front it came from, the outcome, its tuned parameters, features.
fn solution_trials(
    store: &Store,
    layout: &Layout,
    out: &mut dyn Write,
    set: TrialSet,
) -> Result<(), ExportError> {
    let contexts = store.test_contexts(set)?;
    let variables = variables(&contexts);
    let mut header = vec!["test_context_id".to_owned(), "test_context".to_owned()];
    header.extend(variables.iter().cloned());
    header.extend(["solution_id", "front_context_id", "front_context"].map(String::from));
    header.extend(SOLUTION_TRIAL_COLUMNS.iter().map(|c| c.to_string()));
    header.extend(layout.tuned.iter().map(|(_, id)| id.clone()));
    header.extend(layout.features.iter().cloned());
    header.extend(layout.features.iter().map(|f| format!("{f}_penalized")));
    write_header(out, &header)?;
    let solutions = solutions(store)?;
    let mut trials = store.solution_trials(set)?;
    trials.sort_by_key(|t| (t.test_context_id, t.solution_id));
    for trial in &trials {
        let context = contexts.iter().find(|(id, _)| *id == trial.test_context_id).map(|(_, c)| c);
        let mut cells =
            vec![Cell::Int(trial.test_context_id), Cell::text(context.map(context_label))];
        cells.extend(variables.iter().map(|v| Cell::real(context.and_then(|c| c.get(v).copied()))));
        let (front, front_trial) = solutions.get(&trial.solution_id).copied().unzip();
        cells.push(Cell::Int(trial.solution_id));
        cells.push(front.map_or(Cell::Null, Cell::Int));
        cells
            .push(Cell::text(front.and_then(|f| layout.contexts.get(&f)).map(|c| c.label.clone())));
        cells.extend([
            Cell::Bool(trial.success),
            failure_cell(trial.failure),
            Cell::text(trial.reason.clone()),
            Cell::real(trial.fall_time),
            Cell::Real(trial.duration),
            Cell::Real(trial.wall_time),
            front_trial.map_or(Cell::Null, Cell::Int),
        ]);
        let values = match front_trial {
            Some(id) => store.tuned_values(id)?,
            None => HashMap::new(),
        };
        cells.extend(layout.tuned.iter().map(|(index, _)| Cell::real(values.get(index).copied())));
        cells.extend(feature_cells(layout, Some(trial)));
        write_row(out, &cells)?;
    }
    Ok(())
}

/// Every adaptation decision with the outcome and features of the chosen
/// solution's trial at the unknown context.
fn adaptation(store: &Store, layout: &Layout, out: &mut dyn Write) -> Result<(), ExportError> {
    let contexts = store.test_contexts(TrialSet::Adaptation)?;
    let variables = variables(&contexts);
    let mut header: Vec<String> =
        ["settings", "dataset", "test_context_id", "test_context"].map(String::from).to_vec();
    header.extend(variables.iter().cloned());
    header.extend(
        [
            "requirements",
            "approach",
            "theta",
            "solution_id",
            "front_context",
            "success",
            "failure",
            "fall_time",
        ]
        .map(String::from),
    );
    header.extend(layout.tuned.iter().map(|(_, id)| id.clone()));
    header.extend(layout.features.iter().cloned());
    header.extend(layout.features.iter().map(|f| format!("{f}_penalized")));
    write_header(out, &header)?;
    let trials: HashMap<(i64, i64), StoredTrial> = store
        .solution_trials(TrialSet::Adaptation)?
        .into_iter()
        .map(|t| ((t.solution_id, t.test_context_id), t))
        .collect();
    let solutions = solutions(store)?;
    let mut decisions = store.decisions()?;
    // By the table's key, as stored text.
    decisions.sort_by_cached_key(|d| {
        (
            d.settings.clone(),
            d.dataset.to_string(),
            d.test_context_id,
            d.requirements.clone(),
            d.approach.as_str(),
        )
    });
    for decision in decisions {
        let (context_id, solution) = (decision.test_context_id, decision.solution_id);
        let context = contexts.iter().find(|(id, _)| *id == context_id).map(|(_, c)| c);
        let mut cells = vec![
            Cell::Text(decision.settings),
            Cell::Text(decision.dataset.to_string()),
            Cell::Int(context_id),
            Cell::text(context.map(context_label)),
        ];
        cells.extend(variables.iter().map(|v| Cell::real(context.and_then(|c| c.get(v).copied()))));
        let (front, front_trial) = solutions.get(&solution).copied().unzip();
        cells.extend([
            Cell::Text(decision.requirements),
            Cell::Text(decision.approach.as_str().to_owned()),
            match decision.theta {
                Some(theta) if theta.scalar().is_none() => Cell::Text(theta.to_string()),
                theta => Cell::real(theta.and_then(|t| t.scalar())),
            },
            Cell::Int(solution),
        ]);
        cells
            .push(Cell::text(front.and_then(|f| layout.contexts.get(&f)).map(|c| c.label.clone())));
        let trial = trials.get(&(solution, context_id));
        cells.push(trial.map_or(Cell::Null, |t| Cell::Bool(t.success)));
        cells.push(failure_cell(trial.and_then(|t| t.failure)));
        cells.push(Cell::real(trial.and_then(|t| t.fall_time)));
        let values = match front_trial {
            Some(id) => store.tuned_values(id)?,
            None => HashMap::new(),
        };
        cells.extend(layout.tuned.iter().map(|(index, _)| Cell::real(values.get(index).copied())));
        cells.extend(feature_cells(layout, trial));
        write_row(out, &cells)?;
    }
    Ok(())
}

const GENERATION_COLUMNS: [&str; 8] =
    ["generation", "trials", "successes", "failures", "falls", "explosions", "errors", "wall_time"];
const STATISTICS: [&str; 4] = ["n", "min", "mean", "max"];

fn generations(store: &Store, layout: &Layout, out: &mut dyn Write) -> Result<(), ExportError> {
    let mut header = layout.context_header();
    header.extend(GENERATION_COLUMNS.iter().map(|c| c.to_string()));
    for feature in &layout.features {
        header.extend(STATISTICS.iter().map(|s| format!("{feature}_{s}")));
    }
    write_header(out, &header)?;
    type Stat = (i64, Option<f64>, Option<f64>, Option<f64>);
    let stats: HashMap<(i64, i64, String), Stat> = store
        .generation_stats(&layout.features)?
        .into_iter()
        .map(|s| ((s.context_id, s.generation, s.feature), (s.n, s.min, s.mean, s.max)))
        .collect();
    for row in store.generation_rows()? {
        let mut cells = layout.context_cells(row.context_id);
        cells.push(Cell::Int(row.generation));
        let counts =
            [row.trials, row.successes, row.failures, row.falls, row.explosions, row.errors];
        cells.extend(counts.map(Cell::Int));
        cells.push(Cell::Real(row.wall_time));
        for feature in &layout.features {
            match stats.get(&(row.context_id, row.generation, feature.clone())) {
                Some(&(n, min, mean, max)) => {
                    cells.extend([Cell::Int(n), Cell::real(min), Cell::real(mean), Cell::real(max)])
                }
                None => cells.extend([Cell::Int(0), Cell::Null, Cell::Null, Cell::Null]),
            }
        }
        write_row(out, &cells)?;
    }
    Ok(())
}
