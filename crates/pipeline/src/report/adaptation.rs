//! adapt-eval's stored results → the report's adaptation section: per
//! dataset, identified vs real context among its sampled contexts; per
//! requirements (and dataset) and approach, the success rate and average
//! speed; the Wilcoxon tests of ID against random and naive, as adapt-eval
//! prints them.

use analysis::{Approach, DatasetResults, DatasetVariant, Run, ZeroMethod, summarize, wilcoxon};
use report::{Adaptation, EvaluationCell, IdentifiedVariable, WilcoxonTest};

use crate::adaptation::stored::{StoredAdaptation, StoredEvaluation};

pub(crate) fn adaptation(stored: &StoredAdaptation, notes: &mut Vec<String>) -> Option<Adaptation> {
    let evaluation = stored.evaluation.as_ref()?;
    if !evaluation.other_settings.is_empty() {
        notes.push(format!(
            "adaptation: shown are the evaluations with identification settings {}; the store also holds some with {}",
            evaluation.settings,
            evaluation.other_settings.join("; ")
        ));
    }
    // The identification figure plots the value of one context variable.
    let variable = match stored.variables.as_slice() {
        [one] => Some(one),
        several => {
            notes.push(format!(
                "adaptation: no identification figure: the contexts are points of {} variables ({})",
                several.len(),
                several.join(", ")
            ));
            None
        }
    };
    let several = evaluation.datasets.len() > 1;
    let mut adaptation = Adaptation {
        basis: basis(stored, evaluation),
        speed_unit: features::feature_info("v_mean").map_or(String::new(), |i| i.unit.to_string()),
        ..Adaptation::default()
    };
    for (sampled, results) in &evaluation.datasets {
        if let Some(variable) = variable {
            let unit =
                sim::context_variables().iter().find(|v| v.name == variable).map_or("", |v| v.unit);
            let value = |key: analysis::ContextKey| key.scalar().expect("one variable");
            adaptation.identification.push(IdentifiedVariable {
                name: variable.clone(),
                unit: unit.to_string(),
                dataset: match &results.dataset {
                    DatasetVariant::Reduced(values) => format!(
                        "D_s reduced to {}",
                        values.iter().map(f64::to_string).collect::<Vec<_>>().join(", ")
                    ),
                    DatasetVariant::Full => "D_s".into(),
                },
                sampled: sampled.iter().map(|&k| value(k)).collect(),
                points: results
                    .identifications
                    .iter()
                    .map(|i| (value(i.unknown), value(i.theta_id)))
                    .collect(),
            });
        }
        for (r, requirements) in evaluation.requirements.iter().enumerate() {
            let preset = if several && !results.dataset.is_full() {
                format!("{requirements}, {}", results.dataset)
            } else {
                requirements.clone()
            };
            adaptation.evaluation.extend(cells(results, r, &preset));
            adaptation.tests.extend(tests(results, r, &preset, evaluation.torque.as_deref()));
        }
    }
    Some(adaptation)
}

/// How the approaches are shown (the thesis's names).
fn approach_name(approach: Approach) -> &'static str {
    if approach == Approach::Id { "ID" } else { approach.as_str() }
}

/// `… at 11 unknown slope values (0 to 5); identification
/// c_s=3,c_d=0.7,mode=thesis,features=v_mean+tau_mean; Wilcoxon …`
fn basis(stored: &StoredAdaptation, evaluation: &StoredEvaluation) -> String {
    let unknown: Vec<analysis::ContextKey> = evaluation
        .datasets
        .first()
        .map_or(Vec::new(), |(_, r)| r.identifications.iter().map(|i| i.unknown).collect());
    let range = match unknown.as_slice() {
        [] => String::new(),
        [first, .., last] if unknown.len() > 4 => format!(" ({first} to {last})"),
        few => format!(" ({})", few.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(", ")),
    };
    format!(
        "gaitlab adapt-eval at {} unknown {} values{range}; identification {}; Wilcoxon tests with zero_method={}.",
        unknown.len(),
        stored.variables.join(" × "),
        crate::adaptation::identification::describe_key(&evaluation.settings),
        ZeroMethod::default()
    )
}

fn cells(results: &DatasetResults, requirements: usize, preset: &str) -> Vec<EvaluationCell> {
    let approaches: Vec<Approach> = Approach::in_order(true)
        .into_iter()
        .filter(|&a| results.runs_of(requirements, a).next().is_some())
        .collect();
    approaches
        .into_iter()
        .map(|approach| {
            let summary = summarize(
                results.runs_of(requirements, approach).map(|run| (run.success, run.v_mean)),
            );
            EvaluationCell {
                approach: approach_name(approach).to_string(),
                preset: preset.to_string(),
                trials: summary.trials,
                success_rate: summary.success_rate,
                mean_speed: summary.mean_all,
            }
        })
        .collect()
}

/// ID against each other approach on v_mean and the torque objective, as
/// adapt-eval's Wilcoxon table.
fn tests(
    results: &DatasetResults,
    requirements: usize,
    preset: &str,
    torque: Option<&str>,
) -> Vec<WilcoxonTest> {
    let v_mean: fn(&Run) -> Option<f64> = |run| run.v_mean;
    let torque_of: fn(&Run) -> Option<f64> = |run| run.torque;
    let measures = std::iter::once(("v_mean", v_mean)).chain(torque.map(|t| (t, torque_of)));
    let mut tests = Vec::new();
    for (measure, value) in measures {
        for other in Approach::in_order(false).into_iter().skip(1) {
            let (x, y) = results.pairs(requirements, other, value);
            tests.push(WilcoxonTest {
                preset: preset.to_string(),
                measure: measure.to_string(),
                first: approach_name(Approach::Id).to_string(),
                second: other.to_string(),
                pairs: x.len(),
                p_value: wilcoxon(&x, &y, ZeroMethod::default()).ok().map(|test| test.p_value),
            });
        }
    }
    tests
}
