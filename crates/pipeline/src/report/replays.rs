//! The walks the report replays: each front's fastest solution and the
//! adaptation's chosen solutions, run again with the store's robot,
//! controller and trial settings, recording body poses. Trials are
//! deterministic, so each replay is its stored trial; a mismatch is
//! reported as a note rather than hidden.

use std::collections::HashMap;

use analysis::{Approach, ContextKey};
use features::{Context, TrialOutcome};
use report::{Replay, Report};
use sim::ReplayRecording;
use store::Store;

use crate::adaptation::stored::{Choice, StoredAdaptation};
use crate::error::Error;

/// 30 frames per second is smooth enough for a walk; the recorder takes
/// the first control instant after each frame time.
const FRAME_PERIOD: f64 = 1.0 / 30.0;

/// A walk to replay and the stored trial it repeats.
struct Walk {
    title: String,
    trial_params: Vec<f64>,
    context: Context,
    stored: Stored,
}

/// What a replay is checked against.
#[derive(Clone, Copy)]
enum Stored {
    /// A simulated trial's penalized v_mean (m/s): the replay repeats it.
    Speed(Option<f64>),
    /// An operator's trial on the robot, typed in (`adapt --manual`): the
    /// replay is the simulator's walk of the same solution there.
    ByOperator,
}

/// The replays, and notes on the walks that could not be replayed.
pub(crate) fn replays(
    store: &Store,
    data: &Report,
    adaptation: Option<&StoredAdaptation>,
) -> Result<(Vec<Replay>, Vec<String>), Error> {
    let mut notes = Vec::new();
    let mut walks = fronts_best(store, data, &mut notes)?;
    if let Some(adaptation) = adaptation {
        walks.extend(adaptation_choices(store, adaptation)?);
    }
    if walks.is_empty() {
        return Ok((Vec::new(), notes));
    }
    let loaded = crate::setup::stored_setup(store, &crate::Vocabulary::builtin())
        .map_err(|e| e.to_string())
        .and_then(|setup| {
            setup.load_robot().map(|robot| (setup, robot)).map_err(|e| e.to_string())
        });
    let (setup, robot) = match loaded {
        Ok(loaded) => loaded,
        Err(e) => {
            notes.push(format!("no replay: the store's robot cannot be loaded here: {e}"));
            return Ok((Vec::new(), notes));
        }
    };
    let settings = setup.trial;
    // Walks are independent: one thread each (a handful).
    let recorded: Vec<(TrialOutcome, Option<ReplayRecording>)> = std::thread::scope(|scope| {
        let runs: Vec<_> = walks
            .iter()
            .map(|walk| {
                let (robot, settings, controller) = (&robot, &settings, setup.controller);
                scope.spawn(move || {
                    sim::run_trial_replay(
                        robot,
                        controller,
                        &walk.trial_params,
                        &walk.context,
                        settings,
                        FRAME_PERIOD,
                    )
                })
            })
            .collect();
        runs.into_iter()
            .map(|run| {
                run.join().expect("a replay trial does not panic (the trial catches panics)")
            })
            .collect()
    });
    let mut replays = Vec::new();
    for (walk, (outcome, recording)) in walks.into_iter().zip(recorded) {
        let Some(recording) = recording else {
            notes.push(format!(
                "{} could not be replayed: {}",
                walk.title,
                outcome.reason.unwrap_or_default()
            ));
            continue;
        };
        let replayed = outcome.penalized.get("v_mean").copied().flatten();
        if let Stored::Speed(stored_speed) = walk.stored {
            let same = match (replayed, stored_speed) {
                (Some(now), Some(stored)) => (now - stored).abs() <= 1e-9 * stored.abs().max(1.0),
                (now, stored) => now == stored,
            };
            if !same {
                notes.push(format!(
                    "{}: the replay's v_mean {replayed:?} differs from the stored {stored_speed:?} m/s; \
                     the robot model or the program changed since the trial was stored",
                    walk.title
                ));
            }
        }
        replays.push(replay(walk.title, &walk.context, &outcome, recording));
    }
    Ok((replays, notes))
}

/// The fastest member of each non-empty front, as the optimizer saw it.
fn fronts_best(store: &Store, data: &Report, notes: &mut Vec<String>) -> Result<Vec<Walk>, Error> {
    if !data.objectives.iter().any(|o| o.feature == "v_mean") {
        notes.push("no replay of the fronts: the exploration has no v_mean objective to pick the fastest walk".into());
        return Ok(Vec::new());
    }
    let members = store.front_values(&["v_mean".to_string()])?;
    let mut walks = Vec::new();
    for context in store.contexts()? {
        let fastest = members
            .iter()
            .filter(|m| m.context_id == context.context_id)
            .filter_map(|m| Some((m.trial_id, m.values[0]?)))
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
        let Some((trial, speed)) = fastest else { continue };
        walks.push(Walk {
            title: format!("{}: fastest solution of the front (trial {trial})", context.label),
            trial_params: store.trial_params(trial)?,
            context: context.values,
            stored: Stored::Speed(Some(speed)),
        });
    }
    Ok(walks)
}

/// Each `gaitlab adapt`'s x* (and naive choice); without one, adapt-eval's
/// ID and naive choices at its middle unknown value under its first
/// requirements, as an example of what the evaluation compared.
fn adaptation_choices(store: &Store, adaptation: &StoredAdaptation) -> Result<Vec<Walk>, Error> {
    let label = |key: ContextKey| adaptation.label(key);
    // (title, unknown context, solution, what was stored)
    let mut chosen: Vec<(String, ContextKey, i64, Stored)> = Vec::new();
    let simulated =
        |choice: &Choice| Stored::Speed(choice.trial.penalized.get("v_mean").copied().flatten());
    for online in &adaptation.online {
        let by = if online.by_operator {
            ", the robot's trials typed in by its operator; walked here in simulation"
        } else {
            ""
        };
        let at = format!("adapt at {} ({}{by})", label(online.unknown), online.requirements);
        let stored = |choice: &Choice| {
            if online.by_operator { Stored::ByOperator } else { simulated(choice) }
        };
        let x = &online.chosen;
        let title = format!(
            "{at}: x*, solution {}, chosen for the identified {}",
            x.solution_id,
            label(online.identified)
        );
        chosen.push((title, online.unknown, x.solution_id, stored(x)));
        if let Some(naive) = &online.naive {
            chosen.push((
                format!("{at}: naive choice, solution {}", naive.solution_id),
                online.unknown,
                naive.solution_id,
                stored(naive),
            ));
        }
    }
    if let Some(evaluation) = adaptation.evaluation.as_ref().filter(|_| chosen.is_empty()) {
        let results = evaluation.datasets.first().map(|(_, results)| results);
        let ids = results.map_or(&[][..], |r| &r.identifications[..]);
        if let (Some(results), Some(middle)) = (results, ids.get(ids.len().saturating_sub(1) / 2)) {
            let at =
                format!("adapt-eval at {} ({})", label(middle.unknown), evaluation.requirements[0]);
            for (approach, name) in
                [(Approach::Id, "ID's choice"), (Approach::Naive, "naive choice")]
            {
                if let Some(run) =
                    results.runs_of(0, approach).find(|run| run.unknown == middle.unknown)
                {
                    let title = format!("{at}: {name}, solution {}", run.solution);
                    chosen.push((
                        title,
                        middle.unknown,
                        run.solution as i64,
                        Stored::Speed(run.v_mean),
                    ));
                }
            }
        }
    }
    let front_trials: HashMap<i64, i64> =
        store.sensitivity_solutions()?.into_iter().map(|s| (s.solution_id, s.trial_id)).collect();
    let mut walks: Vec<(i64, Walk)> = Vec::new();
    for (title, unknown, solution, stored) in chosen {
        let context = adaptation.context(unknown);
        // One walk chosen twice (ID and naive alike) is shown once.
        if let Some((_, same)) =
            walks.iter_mut().find(|(s, w)| *s == solution && w.context == context)
        {
            same.title.push_str(&format!("; {title}"));
            continue;
        }
        let trial = front_trials.get(&solution).ok_or_else(|| {
            Error::Failed(format!("{}: solution {solution} is not in D_s", store.path().display()))
        })?;
        let trial_params = store.trial_params(*trial)?;
        walks.push((solution, Walk { title, trial_params, context, stored }));
    }
    Ok(walks.into_iter().map(|(_, walk)| walk).collect())
}

fn replay(
    title: String,
    context: &Context,
    outcome: &TrialOutcome,
    recording: ReplayRecording,
) -> Replay {
    let v_mean = outcome.features.get("v_mean").copied().flatten();
    let speed = v_mean.map_or(String::new(), |v| format!(", v_mean {v:.3} m/s"));
    let context_text = if context.is_empty() {
        String::new()
    } else {
        format!(" on {}", features::context_label(context))
    };
    let outcome_text = match (outcome.success, outcome.fall_time) {
        (true, _) => format!("walked the whole {} s{context_text}{speed}", outcome.duration),
        (false, Some(t)) => {
            format!("fell at {t:.2} s of {} s{context_text}{speed}", outcome.duration)
        }
        (false, None) => {
            format!("failed{context_text}: {}", outcome.reason.clone().unwrap_or_default())
        }
    };
    Replay {
        title,
        outcome: outcome_text,
        gravity: recording.gravity,
        bodies: recording.bodies,
        follow: recording.torso,
        geoms: recording.geoms,
        times: recording.times,
        poses: recording.poses,
    }
}
