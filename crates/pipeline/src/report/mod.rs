//! A run store → the report's plain data (the `report` crate draws it): the
//! header, convergence, fronts, the later phases' results where the store
//! has them, and replays of chosen walks, re-simulated here (the report
//! crate never runs trials).

mod adaptation;
mod replays;

use std::collections::BTreeMap;

use report::{
    ContextConvergence, Correlation, Front, Generation, Objective, Report, RunInfo, Sensitivity,
    Spread, Study, TextTable, Totals,
};
use store::{FrontValues, GenerationRow, GenerationStat, Store};

use crate::adaptation::stored::StoredAdaptation;
use crate::error::Error;

/// Everything the report of `store` shows; with the walks replayed (they
/// take a few seconds of simulation) when `replay`.
pub fn gather(store: &Store, replay: bool) -> Result<Report, Error> {
    let adaptation = crate::adaptation::stored::read(store)?;
    let mut data = report(store, adaptation.as_ref())?;
    if replay {
        let (found, notes) = replays::replays(store, &data, adaptation.as_ref())?;
        data.replays = found;
        data.notes.extend(notes);
    }
    Ok(data)
}

fn report(store: &Store, adaptation: Option<&StoredAdaptation>) -> Result<Report, Error> {
    let objectives = objectives(store)?;
    let features: Vec<String> = objectives.iter().map(|o| o.feature.clone()).collect();
    let contexts = store.contexts()?;
    let generations = store.generation_rows()?;
    let stats = store.generation_stats(&features)?;
    let fronts = store.front_values(&features)?;
    let mut notes = Vec::new();
    let report = Report {
        run: run_info(store)?,
        convergence: contexts
            .iter()
            .map(|c| convergence(c.context_id, &c.label, &features, &generations, &stats))
            .collect(),
        fronts: contexts.iter().map(|c| front(c.context_id, &c.label, &fronts)).collect(),
        sensitivity: sensitivity(store, &objectives)?,
        correlation: correlation(store, &generations, &mut notes),
        adaptation: adaptation.and_then(|a| adaptation::adaptation(a, &mut notes)),
        study: study(store, &mut notes),
        objectives,
        replays: Vec::new(),
        notes,
    };
    Ok(report)
}

fn objectives(store: &Store) -> Result<Vec<Objective>, Error> {
    Ok(store
        .objectives()?
        .into_iter()
        .map(|row| Objective {
            unit: features::feature_info(&row.feature)
                .map_or(String::new(), |i| i.unit.to_string()),
            maximize: row.direction == features::Direction::Maximize,
            feature: row.feature,
        })
        .collect())
}

fn run_info(store: &Store) -> Result<RunInfo, Error> {
    let record = store.run_record()?.ok_or_else(|| {
        Error::usage(format!(
            "{} holds no experiment; run `gaitlab explore` first",
            store.path().display()
        ))
    })?;
    let totals = store.run_totals()?;
    let experiment: serde_json::Value =
        serde_json::from_str(&record.experiment).unwrap_or_default();
    Ok(RunInfo {
        title: store
            .path()
            .file_name()
            .map_or_else(|| store.path().display().to_string(), |n| n.to_string_lossy().into()),
        config_path: record.config_path,
        config_text: record.config_text,
        seed: record.seed,
        program_version: record.program_version,
        robot: robot_name(&experiment["robot"]),
        controller: experiment["controller"].as_str().unwrap_or("?").to_string(),
        started_at: Some(record.started_at),
        finished_at: record.finished_at,
        totals: Totals {
            trials: totals.trials as usize,
            successes: totals.successes as usize,
            simulated_s: totals.simulated_s,
            wall_s: totals.generation_wall_s,
            trial_cpu_s: totals.trial_wall_s,
        },
    })
}

/// The canonical experiment's robot: a built-in name, a model file, or an
/// external backend.
fn robot_name(robot: &serde_json::Value) -> String {
    match robot {
        serde_json::Value::String(name) => name.clone(),
        other => {
            other.get("file").and_then(|f| f.as_str()).map(str::to_string).unwrap_or_else(|| {
                if other.get("external").is_some() {
                    "external backend".into()
                } else {
                    other.to_string()
                }
            })
        }
    }
}

fn convergence(
    context_id: i64,
    label: &str,
    features: &[String],
    generations: &[GenerationRow],
    stats: &[GenerationStat],
) -> ContextConvergence {
    let spread = |generation: i64, feature: &String| {
        let stat = stats.iter().find(|s| {
            s.context_id == context_id && s.generation == generation && &s.feature == feature
        })?;
        Some(Spread { min: stat.min?, mean: stat.mean?, max: stat.max? }).filter(|_| stat.n > 0)
    };
    ContextConvergence {
        label: label.to_string(),
        generations: generations
            .iter()
            .filter(|g| g.context_id == context_id)
            .map(|g| Generation {
                generation: g.generation as usize,
                trials: g.trials as usize,
                failures: g.failures as usize,
                objectives: features.iter().map(|f| spread(g.generation, f)).collect(),
            })
            .collect(),
    }
}

fn front(context_id: i64, label: &str, fronts: &[FrontValues]) -> Front {
    Front {
        label: label.to_string(),
        points: fronts
            .iter()
            .filter(|m| m.context_id == context_id)
            .map(|m| m.values.clone())
            .collect(),
    }
}

/// The sensitivity tables' cells as heat maps, when the store has D_s.
fn sensitivity(store: &Store, objectives: &[Objective]) -> Result<Option<Sensitivity>, Error> {
    if !store.has_sensitivity()? {
        return Ok(None);
    }
    let input = crate::sensitivity::report_input(store)?;
    let grid = input.grid();
    let find = |name: &str| objectives.iter().find(|o| o.feature == name).cloned();
    let speed = find("v_mean").unwrap_or(Objective {
        feature: "v_mean".into(),
        unit: "m/s".into(),
        maximize: true,
    });
    let torque = input.torque.as_deref().and_then(find).unwrap_or(Objective {
        feature: "torque (no torque objective)".into(),
        unit: String::new(),
        maximize: false,
    });
    let matrix = |cell: &dyn Fn(&analysis::sensitivity::CellStats) -> Option<f64>| {
        grid.iter().map(|(_, _, cells)| cells.iter().map(cell).collect()).collect()
    };
    Ok(Some(Sensitivity {
        // The last row is every front together (X_Pf_all).
        front_contexts: grid
            .iter()
            .map(|(label, size, _)| {
                if label == "all" {
                    format!("all fronts ({size})")
                } else {
                    format!("{label} ({size})")
                }
            })
            .collect(),
        tested_contexts: input.tested.iter().map(|t| t.label.clone()).collect(),
        success_rate: matrix(&|c| c.success_rate().map(|percent| percent / 100.0)),
        successes: matrix(&|c| (c.trials > 0).then_some(c.successes as f64)),
        best_speed: matrix(&|c| c.best_v_mean),
        best_torque: matrix(&|c| c.best_torque),
        speed,
        torque,
    }))
}

/// The study that made the store, its tables beside the thesis's; a study
/// this program does not know is a note, not a failed report.
fn study(store: &Store, notes: &mut Vec<String>) -> Option<Study> {
    let stored = match crate::study::stored::read(store) {
        Ok(stored) => stored?,
        Err(e) => {
            notes.push(format!("no side-by-side tables with the thesis: {e}"));
            return None;
        }
    };
    Some(Study {
        name: stored.recipe.name,
        scale: stored.scale.to_string(),
        about: stored.recipe.about,
        tables: stored
            .side_by_side
            .into_iter()
            .map(|t| TextTable {
                rows: t.rows.iter().map(|r| r.iter().map(|v| v.shown()).collect()).collect(),
                name: t.name,
                title: t.title,
                header: t.header,
            })
            .collect(),
    })
}

/// Parameter × (objectives, success) correlations over D_t and the
/// parameters `gaitlab correlate` keeps with its default weights (the
/// analysis is a pure function of the stored trials, so it is recomputed).
fn correlation(
    store: &Store,
    generations: &[GenerationRow],
    notes: &mut Vec<String>,
) -> Option<Correlation> {
    if generations.is_empty() {
        return None;
    }
    let explored = match crate::correlation::explored(store, None) {
        Ok(explored) => explored,
        Err(e) => {
            notes.push(format!("no correlation figure: {e}"));
            return None;
        }
    };
    let analysis =
        crate::correlation::analyse(&explored, &crate::correlation::ChoiceSettings::default());
    let c = &analysis.correlations;
    let kept: BTreeMap<usize, bool> =
        analysis.choices.iter().map(|choice| (choice.param, choice.kept)).collect();
    let mut columns = c.objectives.clone();
    columns.push("success".into());
    Some(Correlation {
        method: "Pearson".into(),
        basis: format!(
            "r with the objectives over the {} successful trials of every context, with success over all {} \
             trials; chosen: what `gaitlab correlate` keeps with its default weights.",
            c.successful, c.trials
        ),
        parameters: c.params.clone(),
        columns,
        values: c
            .stats
            .iter()
            .map(|s| s.r_objectives.iter().copied().chain([s.r_success]).collect())
            .collect(),
        chosen: (0..c.params.len()).map(|p| kept.get(&p).copied().unwrap_or(false)).collect(),
    })
}
