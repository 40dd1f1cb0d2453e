//! The whole pipeline on a quick two-floor config, as a user runs it:
//! explore (1 and 2 workers give the same store) → sensitivity (D_s
//! reproduces the front trials) → adapt-eval → adapt. crates/cli/tests/icub.rs
//! and robots.rs run it on their robots and controllers.

use super::{gaitlab, ok};
use testkit::{count, dump, root};

/// `friction=0.25: 3 generations, 36 trials, 0 failed, front of 12, …` → (label, front size).
pub fn fronts(explore_stdout: &str) -> Vec<(String, usize)> {
    explore_stdout
        .lines()
        .filter_map(|line| {
            let (label, rest) = line.split_once(": ")?;
            let size = rest.split("front of ").nth(1)?.split(',').next()?.parse().ok()?;
            Some((label.to_owned(), size))
        })
        .collect()
}

/// The floor frictions of a pipeline test: the two explored, the two
/// unknown ones adapt-eval evaluates, and the one adapt adapts to.
pub struct Floors {
    pub explored: [f64; 2],
    pub unknown: [f64; 2],
    pub adapt: f64,
}

/// configs/icub-quick.toml's and configs/wbc-icub-quick.toml's.
pub const ICUB_FLOORS: Floors = Floors { explored: [0.25, 1.0], unknown: [0.5, 0.75], adapt: 0.6 };

/// The pipeline on a config over the two `floors.explored` that tunes
/// `tuned_params` parameters.
pub fn pipeline_over_two_frictions(
    dir: &std::path::Path,
    config: &str,
    floors: &Floors,
    tuned_params: usize,
) {
    let config = root().join(config);
    let config = config.to_str().unwrap();
    let label = |friction: f64| format!("friction={friction}");

    // Exploration: one NSGA-II per floor; 1 and 2 workers give the same store.
    let explored =
        ok(&gaitlab(dir, &["explore", config, "--store", "quick.sqlite", "--workers", "2"]));
    let fronts = fronts(&explored);
    let labels: Vec<&str> = fronts.iter().map(|(label, _)| label.as_str()).collect();
    assert_eq!(labels, floors.explored.map(label), "{explored}");
    assert!(
        fronts.iter().all(|&(_, size)| size > 0),
        "an empty front leaves sensitivity nothing: {explored}"
    );
    ok(&gaitlab(dir, &["explore", config, "--store", "one-worker.sqlite", "--workers", "1"]));
    let store = dir.join("quick.sqlite");
    assert_eq!(
        dump(&dir.join("one-worker.sqlite")),
        dump(&store),
        "the store depends on --workers"
    );
    let tuned = count(&store, "SELECT count(*) FROM parameters WHERE tuned");
    assert_eq!(tuned, tuned_params as i64, "the tuned parameters");

    // Sensitivity: D_s holds every (front solution, explored floor) pair.
    let sensitivity = ok(&gaitlab(dir, &["sensitivity", "quick.sqlite", "--workers", "2"]));
    let solutions = count(&store, "SELECT count(*) FROM sensitivity_solutions");
    // X_Pf_all: the fronts' members, a genome on both fronts once.
    let largest = fronts.iter().map(|&(_, size)| size).max().unwrap();
    let members: usize = fronts.iter().map(|&(_, size)| size).sum();
    assert!(
        (largest..=members).contains(&(solutions as usize)),
        "{solutions} solutions from fronts {fronts:?}"
    );
    let ds = format!("D_s: {solutions} solutions × 2 contexts = {} trials", 2 * solutions);
    assert!(sensitivity.contains(&ds), "{sensitivity}");
    assert_eq!(count(&store, "SELECT count(*) FROM sensitivity_trials"), 2 * solutions);
    assert_eq!(
        count(
            &store,
            "SELECT count(DISTINCT solution_id || ',' || test_context_id) FROM sensitivity_features"
        ),
        2 * solutions
    );
    // Rerun in another process, order and thread, a solution's trial on its
    // own floor reproduces its front trial feature for feature.
    let own_floor = "FROM sensitivity_solutions s JOIN contexts c USING (context_id)
        JOIN sensitivity_contexts t ON t.label = c.label
        JOIN sensitivity_features f ON f.solution_id = s.solution_id AND f.test_context_id = t.test_context_id
        LEFT JOIN trial_features e ON e.trial_id = s.trial_id AND e.feature = f.feature";
    let features = count(&store, &format!("SELECT count(*) {own_floor}"));
    assert!(features >= 8 * solutions, "{features} features on {solutions} own floors");
    let same = count(
        &store,
        &format!(
            "SELECT count(*) {own_floor} WHERE f.measured IS e.measured AND f.penalized IS e.penalized"
        ),
    );
    assert_eq!(same, features, "D_s rows on their own floor that differ from the front trial");

    // The thesis's evaluation at two unknown floors between the explored ones.
    let requirements = "speed,balanced-friction";
    let unknown = format!("friction={},{}", floors.unknown[0], floors.unknown[1]);
    let unknown = [
        "--unknown",
        &unknown,
        "--requirements",
        requirements,
        "--oracle",
        "--c-s",
        "2",
        "--workers",
        "2",
    ];
    ok(&gaitlab(dir, &[&["adapt-eval", "quick.sqlite"], &unknown[..]].concat()));
    let identification =
        std::fs::read_to_string(dir.join("quick.adapt-eval-identification.csv")).unwrap();
    let identified: Vec<f64> = identification
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(identified.len(), 2, "{identification}");
    assert!(
        identified.iter().all(|t| floors.explored.contains(t)),
        "θ_id outside D_s's contexts: {identification}"
    );
    let decisions = "SELECT count(*) FROM adaptation_results WHERE dataset = 'full'";
    assert_eq!(count(&store, decisions), 2 * 2 * 7, "unknowns × requirements × approaches");
    assert_eq!(
        count(&store, "SELECT count(*) FROM adaptation_trials"),
        2 * solutions,
        "the oracle walks every solution once per unknown"
    );
    // Every approach's final trial is one of the oracle's, so under `speed`
    // none is faster than the oracle's choice.
    let summary = std::fs::read_to_string(dir.join("quick.adapt-eval-summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    let gap = header.iter().position(|&h| h == "v_mean_gap_to_oracle").unwrap();
    let speed: Vec<f64> = summary
        .lines()
        .filter(|l| l.starts_with("speed,"))
        .map(|l| l.split(',').nth(gap).unwrap().parse().unwrap())
        .collect();
    assert_eq!(speed.len(), 7, "{summary}");
    assert!(speed.iter().all(|&g| g >= 0.0), "faster than the oracle: {summary}");

    // One adaptation to a floor neither the exploration nor the evaluation walked.
    let context = label(floors.adapt);
    let adapt = [
        "adapt",
        "quick.sqlite",
        "--context",
        &context,
        "--requirements",
        "balanced-friction",
        "--naive",
        "--c-s",
        "2",
        "--json",
    ];
    let report: serde_json::Value = serde_json::from_str(&ok(&gaitlab(dir, &adapt))).unwrap();
    let identified = report["identified"]["context"]["friction"].as_f64().unwrap();
    assert!(floors.explored.contains(&identified), "{report}");
    assert_eq!(
        report["id_solution"]["fallback"], false,
        "x_id walks on both floors of D_s: {report}"
    );
    for key in ["id_solution", "selection", "naive"] {
        let solution = report[key]["solution"].as_i64().unwrap();
        assert!((0..solutions).contains(&solution), "{key}: {report}");
    }
    assert_eq!(
        report["selection"]["params"].as_object().unwrap().len(),
        tuned_params,
        "every tuned parameter: {report}"
    );
    assert!(
        report["b_new"]["features"]["fr_global"].is_number()
            && report["b_star"]["success"].is_boolean(),
        "{report}"
    );
    // Asked again: the stored trials, the same decision.
    let mut again: serde_json::Value = serde_json::from_str(&ok(&gaitlab(dir, &adapt))).unwrap();
    again["decision_seconds"] = report["decision_seconds"].clone();
    assert_eq!(again, report);
}
