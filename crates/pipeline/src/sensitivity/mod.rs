//! Sensitivity analysis (thesis 4.4, Fig. 4.2): every solution of every
//! stored front (X_Pf_all) is tested in every context of Θ_s, giving the
//! dataset D_s that the adaptation phase selects from.
//!
//! - [`solutions`]: X_Pf_all from the fronts (minimum speed, no repeats);
//! - [`tables`]: the thesis's tables over D_s (their statistics:
//!   [`analysis::sensitivity`]);
//! - [`dataset`]: D_s as `analysis::SensitivityData`, for adaptation.
//!
//! Θ_s is the store's Θ_t plus any contexts asked for; a later run may add
//! contexts (only their trials run) but not change the minimum speed (the
//! solutions depend on it). Trials are committed in batches, so a killed run
//! continues where it stopped, and the finished D_s does not depend on the
//! number of workers or on interruptions.

pub mod dataset;
pub mod solutions;
pub mod tables;

use std::cmp::Ordering;
use std::path::Path;

use features::{Context, context_label};
use store::{SensitivityStart, SolutionRow, Store, TrialSet};

use crate::error::Error;
use crate::solution_trials::{Pending, TrialsObserver, batch_size, run_pending};
use analysis::sensitivity::{DsRow, Front, ReportInput, Tested};
use evaluate::{Evaluator, Prepared};

/// D_s: X_Pf_all × Θ_s.
const TRIALS: TrialSet = TrialSet::Sensitivity;

/// What to test.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// m/s: fronts are filtered by it (v_mean of the front trial ≥ it), and
    /// a success in the tables must reach it.
    pub min_speed: Option<f64>,
    /// Contexts to test besides Θ_t.
    pub contexts: Vec<Context>,
}

/// The state of D_s after a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// |X_Pf_all|.
    pub solutions: usize,
    /// Θ_s, ascending.
    pub contexts: Vec<Context>,
    /// Contexts this run added to Θ_s.
    pub added: Vec<Context>,
    /// |D_s| when complete.
    pub trials: usize,
    /// Trials that were already stored when this run started.
    pub already: usize,
    pub complete: bool,
}

/// Contexts in ascending order of their values (variable by variable).
pub fn context_order(a: &Context, b: &Context) -> Ordering {
    a.iter()
        .zip(b.iter())
        .map(|((na, va), (nb, vb))| na.cmp(nb).then(va.total_cmp(vb)))
        .find(|o| o.is_ne())
        .unwrap_or(a.len().cmp(&b.len()))
}

/// The sensitivity analysis of the store at `path`: the store and the
/// trials its exploration ran, for `plan`'s contexts (checked as given in
/// `what`, e.g. `--contexts slope=0:12:1`). Run it with
/// [`evaluate::Runner::run`], then [`run`].
pub fn job(path: &Path, plan: Plan, what: String) -> Result<Prepared<(Store, Plan)>, Error> {
    let store = Store::open_existing(path)?;
    let backend = crate::setup::stored_backend(&store)?;
    Ok(Prepared {
        contexts: plan.contexts.clone(),
        input: (store, plan),
        backend,
        what,
        workers: None,
    })
}

/// Tests X_Pf_all in every context of Θ_s, resuming what the store holds.
pub fn run(
    plan: &Plan,
    store: &mut Store,
    evaluator: &dyn Evaluator,
    observer: &mut dyn TrialsObserver,
) -> Result<Summary, Error> {
    let (mut summary, pending) = prepare(store, plan)?;
    let session = store.begin_session("sensitivity", evaluator.workers())?;
    let batch = batch_size(evaluator.workers());
    summary.complete = run_pending(
        store,
        TRIALS,
        pending,
        evaluator,
        batch,
        (summary.trials, summary.already),
        observer,
    )?;
    if summary.complete {
        store.finish_sensitivity()?;
    }
    store.end_session(session)?;
    Ok(summary)
}

/// Checks the plan against the store, records X_Pf_all and Θ_s (one
/// transaction), and lists the trials still to run.
pub fn prepare(store: &mut Store, plan: &Plan) -> Result<(Summary, Vec<Pending>), Error> {
    let path = store.path().display().to_string();
    let finished = store.run_record()?.and_then(|run| run.finished_at);
    if finished.is_none() {
        return Err(Error::usage(format!(
            "{path}: the exploration is not finished, so not every front is stored; finish it with \
             `gaitlab explore CONFIG --store {path}` first"
        )));
    }
    let explored: Vec<Context> = store.contexts()?.into_iter().map(|c| c.values).collect();
    check_variables(&explored, &plan.contexts)?;
    let stored_min = store.sensitivity_min_speed()?;
    if let Some(stored) = stored_min
        && stored != plan.min_speed
    {
        let show = |v: Option<f64>| v.map_or("none".to_owned(), |v| format!("{v} m/s"));
        return Err(Error::usage(format!(
            "{path}: its D_s was made with minimum speed {}, not {}; the solutions tested depend on it, so give \
             the same --min-speed (or none to match `none`), or explore into another store",
            show(stored),
            show(plan.min_speed)
        )));
    }
    let solutions = match stored_min {
        Some(_) => None,
        None => {
            let members = store.front_members()?;
            let speeds = store.front_feature("v_mean")?;
            let solutions = solutions::gather(
                &members,
                |trial| speeds.get(&trial).copied().flatten(),
                plan.min_speed,
            );
            if solutions.is_empty() {
                let reason = match plan.min_speed {
                    Some(min) => {
                        format!("no front solution walks at least {min} m/s in its own context")
                    }
                    None => "every stored front is empty".to_owned(),
                };
                return Err(Error::usage(format!("{path}: {reason}; there is nothing to test")));
            }
            Some(solutions)
        }
    };

    let before: Vec<Context> = store.test_contexts(TRIALS)?.into_iter().map(|(_, c)| c).collect();
    let mut added: Vec<Context> =
        explored.iter().chain(&plan.contexts).filter(|c| !before.contains(c)).cloned().collect();
    added.sort_by(context_order);
    added.dedup();
    let rows: Vec<SolutionRow> = solutions
        .iter()
        .flatten()
        .map(|s| SolutionRow {
            solution_id: s.solution_id,
            context_id: s.context_id,
            position: s.position,
            trial_id: s.trial_id,
        })
        .collect();
    let start = solutions
        .is_some()
        .then_some(SensitivityStart { min_speed: plan.min_speed, solutions: &rows });
    store.start_sensitivity(start, &added)?;

    let theta_s = store.test_contexts(TRIALS)?;
    let stored_solutions = store.sensitivity_solutions()?;
    let done = store.done_pairs(TRIALS)?;
    let mut pending = Vec::new();
    for solution in &stored_solutions {
        let params = store.trial_params(solution.trial_id)?;
        for (test_context_id, context) in &theta_s {
            if !done.contains(&(solution.solution_id, *test_context_id)) {
                pending.push(Pending {
                    solution_id: solution.solution_id,
                    test_context_id: *test_context_id,
                    params: params.clone(),
                    context: context.clone(),
                });
            }
        }
    }
    let mut contexts: Vec<Context> = theta_s.into_iter().map(|(_, c)| c).collect();
    contexts.sort_by(context_order);
    let total = stored_solutions.len() * contexts.len();
    let summary = Summary {
        solutions: stored_solutions.len(),
        contexts,
        // Θ_t itself is not news on a first run.
        added: if before.is_empty() {
            added.into_iter().filter(|c| !explored.contains(c)).collect()
        } else {
            added
        },
        trials: total,
        already: total - pending.len(),
        complete: pending.is_empty(),
    };
    Ok((summary, pending))
}

/// Every context of Θ_s must set the variables Θ_t sets.
fn check_variables(explored: &[Context], asked: &[Context]) -> Result<(), Error> {
    let names = |c: &Context| c.keys().cloned().collect::<Vec<_>>().join(", ");
    let Some(first) = explored.first() else {
        return Err(Error::usage("the store has no explored contexts"));
    };
    for context in asked {
        if context.keys().ne(first.keys()) {
            return Err(Error::usage(format!(
                "--contexts {}: the store's contexts set {}; a tested context must set the same variable{}",
                context_label(context),
                names(first),
                if first.len() == 1 { "" } else { "s" }
            )));
        }
    }
    Ok(())
}

/// The store's torque objective: `tau_mean` or `tau_total`, whichever the
/// exploration optimized (the first, if both).
pub fn torque_objective(store: &Store) -> Result<Option<String>, Error> {
    Ok(store
        .objectives()?
        .into_iter()
        .map(|o| o.feature)
        .find(|f| f == "tau_mean" || f == "tau_total"))
}

/// The tables' input from the store's D_s.
pub fn report_input(store: &Store) -> Result<ReportInput, Error> {
    let min_speed = store.sensitivity_min_speed()?.ok_or_else(|| no_sensitivity(store))?;
    let torque = torque_objective(store)?;
    let fronts = store
        .contexts()?
        .into_iter()
        .map(|c| Front { context_id: c.context_id, label: c.label })
        .collect();
    let mut tested = store.test_contexts(TRIALS)?;
    tested.sort_by(|a, b| context_order(&a.1, &b.1));
    let solutions =
        store.sensitivity_solutions()?.into_iter().map(|s| (s.solution_id, s.context_id)).collect();
    let rows = store
        .solution_trials(TRIALS)?
        .into_iter()
        .map(|t| DsRow {
            solution_id: t.solution_id,
            test_context_id: t.test_context_id,
            success: t.success,
            v_mean: t.penalized.get("v_mean").copied().flatten(),
            torque: torque.as_ref().and_then(|f| t.penalized.get(f).copied().flatten()),
        })
        .collect();
    Ok(ReportInput {
        fronts,
        tested: tested
            .into_iter()
            .map(|(id, c)| Tested { test_context_id: id, label: context_label(&c) })
            .collect(),
        solutions,
        rows,
        min_speed,
        torque,
    })
}

pub(crate) fn no_sensitivity(store: &Store) -> Error {
    let path = store.path().display();
    Error::usage(format!(
        "{path} has no sensitivity dataset D_s; run `gaitlab sensitivity {path}` first"
    ))
}
