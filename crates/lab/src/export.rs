//! A store's tables as wide CSV for pandas/polars: one row per trial, front
//! member, generation or D_s trial, one column per context variable, parameter and
//! feature (measured `f`, penalized `f_penalized`; statistics `f_n`, `f_min`,
//! `f_mean`, `f_max`). Empty cells are NULL (undefined); booleans are
//! `true`/`false`; floats are written so that they read back exactly.

use std::collections::HashMap;
use std::io::{self, Write};

use rusqlite::Connection;

use crate::csv::{Cell, write_header, write_row};
use crate::store::{ContextRow, Store, StoreError};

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
    let sql_error =
        |source| ExportError::Store(StoreError::Sqlite { path: store.path().to_owned(), source });
    match table {
        Table::Trials => trials(store.connection(), &layout, out, false),
        Table::Fronts => trials(store.connection(), &layout, out, true),
        Table::Generations => generations(store.connection(), &layout, out),
        Table::Sensitivity => {
            if !crate::sensitivity::tables::exists(store.connection()).map_err(sql_error)? {
                return Err(ExportError::Missing(crate::sensitivity::no_sensitivity(store).to_string()));
            }
            solution_trials(store.connection(), &layout, out, crate::sensitivity::tables::TRIALS)
        }
        Table::Adaptation | Table::AdaptationTrials => {
            if !crate::store::table_exists(store.connection(), "adaptation_results").map_err(sql_error)? {
                let path = store.path().display();
                return Err(ExportError::Missing(format!(
                    "{path} has no adaptation results; run `gaitlab adapt {path} …` or `gaitlab adapt-eval {path} …` first"
                )));
            }
            match table {
                Table::Adaptation => adaptation(store.connection(), &layout, out),
                _ => solution_trials(store.connection(), &layout, out, crate::adaptation::TRIALS),
            }
        }
    }
    .map_err(|error| match error {
        Failure::Sql(source) => sql_error(source),
        Failure::Io(error) => ExportError::Io(error),
    })?;
    out.flush()?;
    Ok(())
}

enum Failure {
    Sql(rusqlite::Error),
    Io(io::Error),
}
impl From<rusqlite::Error> for Failure {
    fn from(error: rusqlite::Error) -> Self {
        Failure::Sql(error)
    }
}
impl From<io::Error> for Failure {
    fn from(error: io::Error) -> Self {
        Failure::Io(error)
    }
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
        let conn = store.connection();
        let mut features: Vec<String> = conn
            .prepare("SELECT DISTINCT feature FROM trial_features")
            .and_then(|mut s| s.query_map([], |row| row.get(0))?.collect())
            .map_err(|source| StoreError::Sqlite { path: store.path().to_owned(), source })?;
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
    conn: &Connection,
    layout: &Layout,
    out: &mut dyn Write,
    front_only: bool,
) -> Result<(), Failure> {
    let mut header = layout.context_header();
    if front_only {
        header.push("position".to_owned());
    }
    header.extend(TRIAL_COLUMNS.iter().map(|c| c.to_string()));
    header.extend(layout.tuned.iter().map(|(_, id)| id.clone()));
    header.extend(layout.features.iter().cloned());
    header.extend(layout.features.iter().map(|f| format!("{f}_penalized")));
    write_header(out, &header)?;

    let select = "t.trial_id, t.context_id, t.generation, t.individual, t.success, t.failure, t.reason, \
                  t.fall_time, t.duration, t.wall_time";
    let sql = if front_only {
        format!(
            "SELECT {select}, f.position FROM fronts f JOIN trials t ON t.trial_id = f.trial_id ORDER BY f.context_id, f.position"
        )
    } else {
        format!("SELECT {select}, NULL FROM trials t ORDER BY t.trial_id")
    };
    let mut rows_statement = conn.prepare(&sql)?;
    let mut params =
        conn.prepare("SELECT param_index, value FROM trial_params WHERE trial_id = ?1")?;
    let mut features = conn
        .prepare("SELECT feature, measured, penalized FROM trial_features WHERE trial_id = ?1")?;
    let mut rows = rows_statement.query([])?;
    while let Some(row) = rows.next()? {
        let trial_id: i64 = row.get(0)?;
        let mut cells = layout.context_cells(row.get(1)?);
        if front_only {
            cells.push(Cell::Int(row.get(10)?));
        }
        cells.extend([
            Cell::Int(trial_id),
            Cell::Int(row.get(2)?),
            Cell::Int(row.get(3)?),
            Cell::Bool(row.get(4)?),
            Cell::text(row.get(5)?),
            Cell::text(row.get(6)?),
            Cell::real(row.get(7)?),
            Cell::real(row.get(8)?),
            Cell::real(row.get(9)?),
        ]);
        let values: HashMap<i64, f64> = params
            .query_map([trial_id], |r| Ok((r.get(0)?, r.get(1)?)))?
            .collect::<Result<_, _>>()?;
        cells.extend(layout.tuned.iter().map(|(index, _)| Cell::real(values.get(index).copied())));
        let measured: HashMap<String, (Option<f64>, Option<f64>)> = features
            .query_map([trial_id], |r| Ok((r.get(0)?, (r.get(1)?, r.get(2)?))))?
            .collect::<Result<_, _>>()?;
        cells.extend(layout.features.iter().map(|f| Cell::real(measured.get(f).and_then(|m| m.0))));
        cells.extend(layout.features.iter().map(|f| Cell::real(measured.get(f).and_then(|m| m.1))));
        write_row(out, &cells)?;
    }
    Ok(())
}

const SOLUTION_TRIAL_COLUMNS: [&str; 7] =
    ["success", "failure", "reason", "fall_time", "duration", "wall_time", "front_trial_id"];

/// Trials of the D_s solutions in the contexts of a set (see
/// `solution_trials`): the tested context and its variables, the solution
/// and the front it came from, the outcome, its tuned parameters, features.
fn solution_trials(
    conn: &Connection,
    layout: &Layout,
    out: &mut dyn Write,
    tables: crate::solution_trials::TrialTables,
) -> Result<(), Failure> {
    let contexts = tables.contexts(conn)?;
    let mut variables: Vec<String> = contexts.iter().flat_map(|(_, c)| c.keys().cloned()).collect();
    variables.sort();
    variables.dedup();
    let mut header = vec!["test_context_id".to_owned(), "test_context".to_owned()];
    header.extend(variables.iter().cloned());
    header.extend(["solution_id", "front_context_id", "front_context"].map(String::from));
    header.extend(SOLUTION_TRIAL_COLUMNS.iter().map(|c| c.to_string()));
    header.extend(layout.tuned.iter().map(|(_, id)| id.clone()));
    header.extend(layout.features.iter().cloned());
    header.extend(layout.features.iter().map(|f| format!("{f}_penalized")));
    write_header(out, &header)?;
    let solutions: HashMap<i64, (i64, i64)> = conn
        .prepare("SELECT solution_id, context_id, trial_id FROM sensitivity_solutions")?
        .query_map([], |r| Ok((r.get(0)?, (r.get(1)?, r.get(2)?))))?
        .collect::<Result<_, _>>()?;
    let mut details = conn.prepare(&format!(
        "SELECT reason, duration, wall_time FROM {}_trials WHERE solution_id = ?1 AND test_context_id = ?2",
        tables.prefix
    ))?;
    let mut params =
        conn.prepare("SELECT param_index, value FROM trial_params WHERE trial_id = ?1")?;
    let mut trials = tables.trials(conn)?;
    trials.sort_by_key(|t| (t.test_context_id, t.solution_id));
    for trial in trials {
        let context = contexts.iter().find(|(id, _)| *id == trial.test_context_id).map(|(_, c)| c);
        let mut cells = vec![
            Cell::Int(trial.test_context_id),
            Cell::text(context.map(crate::config::Contexts::label)),
        ];
        cells.extend(variables.iter().map(|v| Cell::real(context.and_then(|c| c.get(v).copied()))));
        let (front, front_trial) = solutions.get(&trial.solution_id).copied().unzip();
        cells.push(Cell::Int(trial.solution_id));
        cells.push(front.map_or(Cell::Null, Cell::Int));
        cells
            .push(Cell::text(front.and_then(|f| layout.contexts.get(&f)).map(|c| c.label.clone())));
        let (reason, duration, wall_time): (Option<String>, f64, f64) = details
            .query_row([trial.solution_id, trial.test_context_id], |r| {
                Ok((r.get(0)?, r.get(1)?, r.get(2)?))
            })?;
        cells.extend([
            Cell::Bool(trial.success),
            Cell::text(trial.failure.clone()),
            Cell::text(reason),
            Cell::real(trial.fall_time),
            Cell::Real(duration),
            Cell::Real(wall_time),
            front_trial.map_or(Cell::Null, Cell::Int),
        ]);
        let values: HashMap<i64, f64> = match front_trial {
            Some(id) => {
                params.query_map([id], |r| Ok((r.get(0)?, r.get(1)?)))?.collect::<Result<_, _>>()?
            }
            None => HashMap::new(),
        };
        cells.extend(layout.tuned.iter().map(|(index, _)| Cell::real(values.get(index).copied())));
        cells.extend(
            layout.features.iter().map(|f| Cell::real(trial.measured.get(f).copied().flatten())),
        );
        cells.extend(
            layout.features.iter().map(|f| Cell::real(trial.penalized.get(f).copied().flatten())),
        );
        write_row(out, &cells)?;
    }
    Ok(())
}

/// Every adaptation decision with the outcome and features of the chosen
/// solution's trial at the unknown context.
fn adaptation(conn: &Connection, layout: &Layout, out: &mut dyn Write) -> Result<(), Failure> {
    let contexts = crate::adaptation::TRIALS.contexts(conn)?;
    let mut variables: Vec<String> = contexts.iter().flat_map(|(_, c)| c.keys().cloned()).collect();
    variables.sort();
    variables.dedup();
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
    let trials: HashMap<(i64, i64), crate::solution_trials::StoredTrial> =
        crate::adaptation::TRIALS
            .trials(conn)?
            .into_iter()
            .map(|t| ((t.solution_id, t.test_context_id), t))
            .collect();
    let solutions: HashMap<i64, (i64, i64)> = conn
        .prepare("SELECT solution_id, context_id, trial_id FROM sensitivity_solutions")?
        .query_map([], |r| Ok((r.get(0)?, (r.get(1)?, r.get(2)?))))?
        .collect::<Result<_, _>>()?;
    let mut params =
        conn.prepare("SELECT param_index, value FROM trial_params WHERE trial_id = ?1")?;
    let mut rows = conn.prepare(
        "SELECT settings, dataset, test_context_id, requirements, approach, theta, solution_id FROM adaptation_results
          ORDER BY settings, dataset, test_context_id, requirements, approach",
    )?;
    let mut rows = rows.query([])?;
    while let Some(row) = rows.next()? {
        let (context_id, solution): (i64, i64) = (row.get(2)?, row.get(6)?);
        let context = contexts.iter().find(|(id, _)| *id == context_id).map(|(_, c)| c);
        let mut cells = vec![
            Cell::Text(row.get(0)?),
            Cell::Text(row.get(1)?),
            Cell::Int(context_id),
            Cell::text(context.map(crate::config::Contexts::label)),
        ];
        cells.extend(variables.iter().map(|v| Cell::real(context.and_then(|c| c.get(v).copied()))));
        let (front, front_trial) = solutions.get(&solution).copied().unzip();
        cells.extend([
            Cell::Text(row.get(3)?),
            Cell::Text(row.get(4)?),
            Cell::real(row.get(5)?),
            Cell::Int(solution),
        ]);
        cells
            .push(Cell::text(front.and_then(|f| layout.contexts.get(&f)).map(|c| c.label.clone())));
        let trial = trials.get(&(solution, context_id));
        cells.push(trial.map_or(Cell::Null, |t| Cell::Bool(t.success)));
        cells.push(Cell::text(trial.and_then(|t| t.failure.clone())));
        cells.push(Cell::real(trial.and_then(|t| t.fall_time)));
        let values: HashMap<i64, f64> = match front_trial {
            Some(id) => {
                params.query_map([id], |r| Ok((r.get(0)?, r.get(1)?)))?.collect::<Result<_, _>>()?
            }
            None => HashMap::new(),
        };
        cells.extend(layout.tuned.iter().map(|(index, _)| Cell::real(values.get(index).copied())));
        cells.extend(
            layout
                .features
                .iter()
                .map(|f| Cell::real(trial.and_then(|t| t.measured.get(f).copied().flatten()))),
        );
        cells.extend(
            layout
                .features
                .iter()
                .map(|f| Cell::real(trial.and_then(|t| t.penalized.get(f).copied().flatten()))),
        );
        write_row(out, &cells)?;
    }
    Ok(())
}

const GENERATION_COLUMNS: [&str; 8] =
    ["generation", "trials", "successes", "failures", "falls", "explosions", "errors", "wall_time"];
const STATISTICS: [&str; 4] = ["n", "min", "mean", "max"];

fn generations(conn: &Connection, layout: &Layout, out: &mut dyn Write) -> Result<(), Failure> {
    let mut header = layout.context_header();
    header.extend(GENERATION_COLUMNS.iter().map(|c| c.to_string()));
    for feature in &layout.features {
        header.extend(STATISTICS.iter().map(|s| format!("{feature}_{s}")));
    }
    write_header(out, &header)?;
    let mut rows_statement = conn.prepare(
        "SELECT context_id, generation, trials, successes, failures, falls, explosions, errors, wall_time
           FROM generations ORDER BY context_id, generation",
    )?;
    let mut stats = conn.prepare(
        "SELECT feature, n, min, mean, max FROM generation_stats WHERE context_id = ?1 AND generation = ?2",
    )?;
    let mut rows = rows_statement.query([])?;
    while let Some(row) = rows.next()? {
        let (context_id, generation): (i64, i64) = (row.get(0)?, row.get(1)?);
        let mut cells = layout.context_cells(context_id);
        cells.push(Cell::Int(generation));
        for column in 2..8 {
            cells.push(Cell::Int(row.get(column)?));
        }
        cells.push(Cell::Real(row.get(8)?));
        type Stat = (i64, Option<f64>, Option<f64>, Option<f64>);
        let by_feature: HashMap<String, Stat> = stats
            .query_map([context_id, generation], |r| {
                Ok((r.get(0)?, (r.get(1)?, r.get(2)?, r.get(3)?, r.get(4)?)))
            })?
            .collect::<Result<_, _>>()?;
        for feature in &layout.features {
            match by_feature.get(feature) {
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
