//! The next experiment config (`gaitlab correlate --out`): the stored
//! config with only the kept parameters tuned, over their pruned ranges,
//! and a base parameter file of its own beside it.
//!
//! The parameters the analysis dropped are fixed at their values in the
//! best successful trial of the analysed D_t on the first objective (a gait
//! that worked); those the exploration did not tune keep their base values.
//! Robot files are written as absolute paths, so the new config works from
//! any folder. The config is validated (as `gaitlab explore` will) before it
//! is written.

use std::path::{Path, PathBuf};

use super::{Analysis, Explored};
use evaluate::RobotChoice;

use crate::config::Vocabulary;
use crate::error::Error;
use crate::objectives::Objective;
use crate::table::write_atomic;
use store::Store;

/// What `write` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    pub config: PathBuf,
    pub params: PathBuf,
    /// The trial the dropped parameters' values came from.
    pub best_trial: i64,
    /// (parameter, value) of the tuned parameters that are now fixed.
    pub fixed: Vec<(String, f64)>,
}

/// Writes the next config to `out` and its base parameters beside it
/// (`NAME.params.toml`).
pub fn write(
    store: &Store,
    explored: &Explored,
    analysis: &Analysis,
    out: &Path,
    vocabulary: &Vocabulary,
) -> Result<Written, Error> {
    let kept = analysis.kept();
    if kept.is_empty() {
        return Err(Error::usage(
            "no parameter was kept, so there is no experiment to write; lower --threshold or use --select K",
        ));
    }
    let folder = out.parent().filter(|f| !f.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !folder.is_dir() {
        return Err(Error::usage(format!(
            "--out {}: folder {} does not exist",
            out.display(),
            folder.display()
        )));
    }
    let setup = crate::setup::stored_setup(store, vocabulary)?;
    let first = explored.data.objectives.first().and_then(|o| Objective::from_feature(o));
    let best = first.as_ref().and_then(|objective| {
        explored
            .data
            .trials
            .iter()
            .enumerate()
            .filter(|(_, t)| t.success)
            .filter_map(|(i, t)| t.objectives[0].map(|v| (i, v)))
            // Strictly better replaces, so ties keep the earlier trial.
            .fold(None, |best: Option<(usize, f64)>, (i, v)| match best {
                Some((_, b)) if !objective.better(v, b) => best,
                _ => Some((i, v)),
            })
    });
    let Some((best_index, best_value)) = best else {
        return Err(Error::usage(format!(
            "{}: no successful trial in {} to take the dropped parameters' values from",
            store.path().display(),
            explored.scope
        )));
    };
    let best_trial = &explored.data.trials[best_index];

    // Every parameter's value for the base file.
    let parameters = store.parameters()?;
    let mut fixed = Vec::new();
    let mut lines = Vec::new();
    for parameter in &parameters {
        let tuned_at = explored.param_index.iter().position(|&i| i == parameter.param_index);
        let value = match tuned_at {
            Some(p) => {
                if !kept.contains(&p) {
                    fixed.push((parameter.id.clone(), best_trial.params[p]));
                }
                best_trial.params[p]
            }
            None => parameter.base_value.ok_or_else(|| {
                Error::Failed(format!(
                    "{}: untuned parameter `{}` has no base value",
                    store.path().display(),
                    parameter.id
                ))
            })?,
        };
        lines.push(format!("{} = {value:?}", parameter.id));
    }
    let stem = out.file_stem().map_or("next".into(), |s| s.to_string_lossy().into_owned());
    let params_name = format!("{stem}.params.toml");
    let params_path = folder.join(&params_name);
    let objective = &explored.data.objectives[0];
    let params_text = format!(
        "# Base parameters of {out}, written by `gaitlab correlate` from {store}.\n\
         # Parameters the exploration did not tune: its base values; tuned ones: their values in\n\
         # trial {trial}, the best successful trial of {scope} on {objective} ({best_value:.4}).\n\
         controller = \"{controller}\"\n\n[params]\n{values}\n",
        out = out.display(),
        store = store.path().display(),
        trial = explored.trial_ids[best_index],
        scope = explored.scope,
        controller = setup.controller.name(),
        values = lines.join("\n"),
    );

    let config_text = store
        .run_record()?
        .ok_or_else(|| Error::usage(format!("{} holds no experiment", store.path().display())))?
        .config_text;
    let mut config: toml::Table = toml::from_str(&config_text).map_err(|e| {
        Error::Failed(format!("{}: the stored config does not parse: {e}", store.path().display()))
    })?;
    match &setup.robot {
        RobotChoice::Builtin(name) => {
            config.insert("robot".into(), name.clone().into());
            config.remove("joint_map");
        }
        RobotChoice::File { robot, joint_map } => {
            config.insert("robot".into(), robot.display().to_string().into());
            match joint_map {
                Some(map) => config.insert("joint_map".into(), map.display().to_string().into()),
                None => config.remove("joint_map"),
            };
        }
        // An external backend: the stored config's own [backend] stays.
        RobotChoice::External(_) => {}
    }
    config.insert("base_params".into(), params_name.clone().into());
    let mut params = toml::Table::new();
    let tune: Vec<toml::Value> =
        kept.iter().map(|&p| explored.data.params[p].clone().into()).collect();
    params.insert("tune".into(), tune.into());
    let mut ranges = toml::Table::new();
    for &p in &kept {
        let pruned = analysis.pruned[p].expect("kept parameters are pruned");
        ranges.insert(
            explored.data.params[p].clone(),
            vec![toml::Value::from(pruned.min), pruned.max.into()].into(),
        );
    }
    params.insert("ranges".into(), ranges.into());
    config.insert("params".into(), params.into());

    let describe = |p: usize| {
        let choice =
            analysis.choices.iter().find(|c| c.param == p).expect("every parameter has a choice");
        format!("{} ({:.3})", explored.data.params[p], choice.score)
    };
    let dropped: Vec<usize> =
        (0..explored.data.params.len()).filter(|p| !kept.contains(p)).collect();
    let header = format!(
        "# Written by `gaitlab correlate` from {store} ({scope}): the next exploration,\n\
         # tuning the parameters the correlation analysis kept, over pruned ranges.\n\
         # Kept (score): {kept}.\n\
         # Dropped, fixed in {params_name}: {dropped}.\n\
         #   gaitlab explore {out}\n\n",
        store = store.path().display(),
        scope = explored.scope,
        kept = kept.iter().map(|&p| describe(p)).collect::<Vec<_>>().join(", "),
        dropped = if dropped.is_empty() {
            "none".to_owned()
        } else {
            dropped.iter().map(|&p| describe(p)).collect::<Vec<_>>().join(", ")
        },
        out = out.display(),
    );
    let body = toml::to_string(&config)
        .map_err(|e| Error::Failed(format!("writing the new config: {e}")))?;
    let text = format!("{header}{body}");

    let io =
        |path: &Path, e: std::io::Error| Error::Failed(format!("writing {}: {e}", path.display()));
    write_atomic(&params_path, params_text.as_bytes()).map_err(|e| io(&params_path, e))?;
    if let Err(error) = crate::config::parse(out, text.clone(), vocabulary) {
        let _ = std::fs::remove_file(&params_path);
        return Err(Error::Failed(format!(
            "the new config would not be valid, so it was not written: {error}"
        )));
    }
    write_atomic(out, text.as_bytes()).map_err(|e| io(out, e))?;
    Ok(Written {
        config: out.to_owned(),
        params: params_path,
        best_trial: explored.trial_ids[best_index],
        fixed,
    })
}
