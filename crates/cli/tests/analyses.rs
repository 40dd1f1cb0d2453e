//! The commands after `explore`, as a user runs them, on one tiny real
//! exploration (configs/quick.toml at 8 × 3, 2-s trials): sensitivity,
//! correlate, and their refusals of bad input (exit 2, nothing written).

mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::{gaitlab, text, usage_error};
use testkit::{scratch, small_quick};

/// The tiny exploration, made once per test binary; each test copies it.
fn explored() -> &'static Path {
    static STORE: OnceLock<PathBuf> = OnceLock::new();
    STORE.get_or_init(|| {
        let dir = scratch!("explored");
        std::fs::rename(small_quick(&dir), dir.join("tiny.toml")).unwrap();
        common::ok(&gaitlab(
            &dir,
            &["explore", "tiny.toml", "--store", "tiny.sqlite", "--workers", "2"],
        ));
        dir.join("tiny.sqlite")
    })
}

/// A fresh copy of the tiny store in its own folder.
fn copy_store(name: &str) -> (PathBuf, PathBuf) {
    let dir = scratch!(name);
    let store = dir.join("tiny.sqlite");
    std::fs::copy(explored(), &store).unwrap();
    (dir, store)
}

/// Number of tables whose name starts with `prefix`.
fn tables(store: &Path, prefix: &str) -> i64 {
    store::inspect::open(store)
        .query_row(
            "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name LIKE ?1 || '%'",
            [prefix],
            |r| r.get(0),
        )
        .unwrap()
}

#[test]
fn sensitivity_tests_every_front_solution_and_prints_the_tables() {
    let (dir, _store) = copy_store("sensitivity");
    // Bad input first: exit 2, nothing added to the store.
    for (args, fragment) in [
        (vec!["--contexts", "slope=1,x"], "`x` is not a number"),
        (vec!["--contexts", "friction=0.5"], "a tested context must set the same variable"),
        (vec!["--contexts", "slope=0:90:30"], "slope = 60 is outside its range"),
        (vec!["--min-speed", "inf"], "--min-speed inf"),
        (vec!["--workers", "0"], "--workers must be at least 1"),
    ] {
        let mut all = vec!["sensitivity", "tiny.sqlite"];
        all.extend(args.iter().copied());
        let stderr = usage_error(&gaitlab(&dir, &all));
        assert!(stderr.contains(fragment), "{args:?}: {stderr}");
    }
    assert_eq!(tables(&dir.join("tiny.sqlite"), "sensitivity"), 0, "nothing written");
    let stderr = usage_error(&gaitlab(&dir, &["sensitivity", "nowhere.sqlite"]));
    assert!(stderr.contains("nowhere.sqlite does not exist"), "{stderr}");

    let output =
        gaitlab(&dir, &["sensitivity", "tiny.sqlite", "--contexts", "slope=1", "--workers", "2"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    assert_eq!(tables(&dir.join("tiny.sqlite"), "sensitivity"), 6);
    let stdout = text(&output.stdout);
    assert!(stdout.contains("Θ_s: slope=0, slope=1, slope=2, slope=4"), "{stdout}");
    assert!(
        stdout
            .contains("| front   | solutions | slope=0 | slope=1 | slope=2 | slope=4 | average |"),
        "{stdout}"
    );
    for name in ["success-rate", "successes", "best-v_mean", "best-tau_mean"] {
        let csv =
            std::fs::read_to_string(dir.join(format!("tiny.sensitivity-{name}.csv"))).unwrap();
        // The best-feature tables also give the mean of their filled cells
        // beside the thesis's average (Tables 5.20/5.21).
        let filled = if name.starts_with("best-") { ",average_filled" } else { "" };
        let header = format!("front,solutions,slope=0,slope=1,slope=2,slope=4,average{filled}\n");
        assert!(csv.starts_with(&header), "{csv}");
        assert_eq!(csv.lines().count(), 1 + 4, "three fronts and all");
    }
    let export = gaitlab(&dir, &["export", "tiny.sqlite", "--table", "sensitivity"]);
    assert!(export.status.success(), "{}", text(&export.stderr));
    let solutions: usize =
        stdout.split("D_s: ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert_eq!(text(&export.stdout).lines().count(), 1 + 4 * solutions);
    // Done already: nothing runs again, the same tables come out.
    let again = gaitlab(&dir, &["sensitivity", "tiny.sqlite", "--contexts", "slope=1"]);
    assert!(text(&again.stdout).contains("every trial already stored"), "{}", text(&again.stdout));
    let stderr =
        usage_error(&gaitlab(&dir, &["sensitivity", "tiny.sqlite", "--min-speed", "0.01"]));
    assert!(stderr.contains("minimum speed none, not 0.01 m/s"), "{stderr}");
}

#[test]
fn correlate_prints_the_tables_and_writes_the_next_config() {
    let (dir, _store) = copy_store("correlate");
    for (args, fragment) in [
        (vec!["--weights", "speed=1"], "unknown column `speed`"),
        (vec!["--select", "0"], "keep at least one parameter"),
        (vec!["--context", "slope=3"], "allowed: slope=0, slope=2, slope=4"),
        (vec!["--out", "missing/next.toml"], "folder missing does not exist"),
    ] {
        let mut all = vec!["correlate", "tiny.sqlite"];
        all.extend(args.iter().copied());
        let stderr = usage_error(&gaitlab(&dir, &all));
        assert!(stderr.contains(fragment), "{args:?}: {stderr}");
    }
    assert!(!dir.join("tiny.correlation.csv").exists(), "nothing written");
    assert_eq!(tables(&dir.join("tiny.sqlite"), "correlation"), 0);

    let output =
        gaitlab(&dir, &["correlate", "tiny.sqlite", "--select", "2", "--out", "next.toml"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let stdout = text(&output.stdout);
    assert!(
        stdout.contains("| parameter         | cv_percent | mean_abs_r_params | r_v_mean |"),
        "{stdout}"
    );
    assert_eq!(stdout.lines().filter(|l| l.starts_with("keep ")).count(), 2, "{stdout}");
    assert_eq!(stdout.lines().filter(|l| l.starts_with("drop ")).count(), 2, "{stdout}");
    let csv = std::fs::read_to_string(dir.join("tiny.correlation.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4);
    assert!(
        dir.join("tiny.correlation-centered.csv").exists()
            && dir.join("tiny.correlation-choice.csv").exists()
    );
    let next = std::fs::read_to_string(dir.join("next.toml")).unwrap();
    assert!(
        next.contains("base_params = \"next.params.toml\"") && next.contains("[params.ranges]"),
        "{next}"
    );
    // The next config is one `gaitlab explore` accepts (checked without running it: a bad one exits 2).
    let check =
        gaitlab(&dir, &["explore", "next.toml", "--store", "next.sqlite", "--workers", "0"]);
    assert!(
        text(&check.stderr).contains("--workers must be at least 1"),
        "{}",
        text(&check.stderr)
    );
}

/// A copy of the tiny store with D_s (sensitivity over its three slopes).
fn with_sensitivity(name: &str) -> (PathBuf, PathBuf) {
    let (dir, store) = copy_store(name);
    let output = gaitlab(&dir, &["sensitivity", "tiny.sqlite", "--workers", "2"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    (dir, store)
}

#[test]
fn adapt_refuses_bad_input_with_exit_2_and_reports_json() {
    let (dir, _store) = copy_store("adapt");
    // No D_s yet.
    let stderr = usage_error(&gaitlab(
        &dir,
        &["adapt", "tiny.sqlite", "--context", "slope=3", "--requirements", "speed"],
    ));
    assert!(
        stderr.contains(
            "has no sensitivity dataset D_s; run `gaitlab sensitivity tiny.sqlite` first"
        ),
        "{stderr}"
    );
    assert!(gaitlab(&dir, &["sensitivity", "tiny.sqlite"]).status.success());
    std::fs::write(dir.join("typo.toml"), "hierarchy = [\"v_mean\"]\nweigths = [1.0]\n").unwrap();
    std::fs::write(dir.join("unknown.toml"), "hierarchy = [\"speed\"]\nweights = [1.0]\n").unwrap();
    for (context, requirements, fragment) in [
        (
            "slope=3",
            "fastest",
            "unknown requirements preset; allowed: speed, balanced-friction, balanced-slope",
        ),
        ("slope=3", "typo.toml", "typo.toml: line 2"),
        (
            "slope=3",
            "unknown.toml",
            "requirement feature 'speed' is not in the sensitivity dataset",
        ),
        ("slope=3", "missing.toml", "cannot read the file"),
        ("slope=steep", "speed", "`steep` is not a number"),
        ("friction=0.5", "speed", "D_s varies `slope`; give --context slope=VALUE"),
        ("slope=60", "speed", "slope = 60 is outside its range"),
    ] {
        let stderr = usage_error(&gaitlab(
            &dir,
            &["adapt", "tiny.sqlite", "--context", context, "--requirements", requirements],
        ));
        assert!(stderr.contains(fragment), "{context} {requirements}: {stderr}");
    }
    let stderr = usage_error(&gaitlab(
        &dir,
        &["adapt", "tiny.sqlite", "--context", "slope=3", "--requirements", "speed", "--c-d", "2"],
    ));
    assert!(stderr.contains("--c-d 2: must be in [0, 1]"), "{stderr}");
    let stderr = usage_error(&gaitlab(
        &dir,
        &[
            "adapt",
            "tiny.sqlite",
            "--context",
            "slope=3",
            "--requirements",
            "speed",
            "--features",
            "v_mean,speed",
        ],
    ));
    assert!(
        stderr.contains(
            "--features v_mean,speed: identification feature 'speed' is not in the sensitivity dataset; allowed: [v_mean,"
        ),
        "{stderr}"
    );
    let trials = |store: &Path| tables(store, "adaptation");
    assert_eq!(trials(&dir.join("tiny.sqlite")), 0, "nothing written");

    let output = gaitlab(
        &dir,
        &[
            "adapt",
            "tiny.sqlite",
            "--context",
            "slope=3",
            "--requirements",
            "speed",
            "--naive",
            "--json",
        ],
    );
    assert!(output.status.success(), "{}", text(&output.stderr));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["context"]["slope"], 3.0);
    assert_eq!(report["requirements"]["name"], "speed");
    assert_eq!(report["requirements"]["hierarchy"][0], "v_mean");
    assert_eq!(report["options"]["min_successes"], 10, "the thesis's c_s for slopes");
    // The thesis's identification features: the exploration's objectives.
    assert_eq!(
        report["options"]["features"],
        serde_json::json!(["v_mean", "tau_mean", "cop_distance"])
    );
    // c_s = 10 with 3 contexts: Alg. 5's fallback, in the JSON and the human report.
    assert_eq!(report["id_solution"]["fallback"], true);
    assert_eq!(report["fallbacks"][0]["algorithm"], "Alg. 5");
    let identified = report["identified"]["context"]["slope"].as_f64().unwrap();
    assert!([0.0, 2.0, 4.0].contains(&identified), "{identified}");
    for key in ["id_solution", "selection", "naive"] {
        assert!(report[key]["solution"].as_u64().is_some(), "{key}: {report}");
    }
    assert_eq!(report["selection"]["params"].as_object().unwrap().len(), 4, "the tuned parameters");
    assert!(
        report["b_new"]["penalized"]["v_mean"].is_number()
            && report["b_star"]["success"].is_boolean()
    );
    assert_eq!(report["walked"], report["b_star"]["success"]);
    assert!(report["decision_seconds"].as_f64().unwrap() < 0.1);
    // The human report says the same.
    let output =
        gaitlab(&dir, &["adapt", "tiny.sqlite", "--context", "slope=3", "--requirements", "speed"]);
    let stdout = text(&output.stdout);
    assert!(stdout.contains(&format!("identified context θ_id: slope={identified}")), "{stdout}");
    assert!(stdout.contains("decision: ") && stdout.contains("| v_mean (m/s)"), "{stdout}");
    assert!(
        stdout.contains(
            "identification: c_s = 10, c_d = 0.7, mode thesis, features objectives (v_mean, tau_mean, cop_distance)"
        ),
        "{stdout}"
    );
    assert!(
        stdout.contains(
            "   fallback (Alg. 5): no solution had ≥ c_s = 10 successes with d/d_max ≥ c_d = 0.7"
        ),
        "{stdout}"
    );
    // Cut-offs that can be met: no fallback; every feature, as asked.
    let output = gaitlab(
        &dir,
        &[
            "adapt",
            "tiny.sqlite",
            "--context",
            "slope=3",
            "--requirements",
            "speed",
            "--c-s",
            "1",
            "--c-d",
            "0",
            "--features",
            "all",
        ],
    );
    let stdout = text(&output.stdout);
    assert!(output.status.success() && !stdout.contains("fallback (Alg. 5)"), "{stdout}");
    assert!(stdout.contains("features all (v_mean, "), "{stdout}");
}

#[test]
fn adapt_eval_runs_every_approach_on_a_tiny_store() {
    let (dir, _store) = with_sensitivity("adapt-eval");
    for (args, fragment) in [
        (
            vec!["--unknown", "slope=1,3", "--requirements", "speed", "--reduced", "0,3"],
            "--reduced: slope=3 is not a context of D_s",
        ),
        (
            vec!["--unknown", "slope=1,3", "--requirements", "speed,quick"],
            "--requirements quick: unknown requirements preset",
        ),
        (vec!["--unknown", "friction=0.5", "--requirements", "speed"], "D_s varies `slope`"),
        (vec!["--unknown", "slope=1:x:1", "--requirements", "speed"], "`x` is not a number"),
        (
            vec!["--unknown", "slope=1,3", "--requirements", "speed", "--zero-method", "median"],
            "unknown zero method \"median\"; allowed: pratt, wilcox, zsplit",
        ),
    ] {
        let mut all = vec!["adapt-eval", "tiny.sqlite"];
        all.extend(args.iter().copied());
        let stderr = usage_error(&gaitlab(&dir, &all));
        assert!(stderr.contains(fragment), "{args:?}: {stderr}");
    }
    assert_eq!(tables(&dir.join("tiny.sqlite"), "adaptation"), 0, "nothing written");

    let args = [
        "adapt-eval",
        "tiny.sqlite",
        "--unknown",
        "slope=1,3",
        "--requirements",
        "speed,balanced-slope",
        "--reduced",
        "0,4",
        "--oracle",
        "--c-s",
        "3",
    ];
    let output = gaitlab(&dir, &args);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let stdout = text(&output.stdout);
    assert!(
        stdout.contains("| requirements   | feature  | comparison     | pairs | equal |")
            && stdout.contains("| ID vs feedback |"),
        "{stdout}"
    );
    assert!(
        stdout.contains("features objectives (v_mean, tau_mean, cop_distance)")
            && stdout.contains("Wilcoxon zero_method pratt")
            && stdout.contains("equal pairs: pratt (ranked, then their ranks dropped"),
        "{stdout}"
    );
    for name in [
        "wilcoxon",
        "summary",
        "identification",
        "identification-error",
        "fallbacks",
        "wilcoxon-reduced",
        "summary-reduced",
        "identification-reduced",
        "identification-error-reduced",
        "fallbacks-reduced",
    ] {
        assert!(dir.join(format!("tiny.adapt-eval-{name}.csv")).exists(), "{name}");
    }
    let summary = std::fs::read_to_string(dir.join("tiny.adapt-eval-summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 1 + 2 * 7, "requirements × approaches");
    assert!(
        summary.starts_with(
            "requirements,approach,trials,trials_used_mean,success_percent,success_min_speed_percent,\
             v_mean_measured_all,v_mean_measured_min_speed,v_mean_penalized_all,v_mean_successful,"
        ),
        "{summary}"
    );
    let export = gaitlab(&dir, &["export", "tiny.sqlite", "--table", "adaptation"]);
    assert!(export.status.success(), "{}", text(&export.stderr));
    let csv = text(&export.stdout);
    assert!(csv.starts_with("settings,dataset,test_context_id,test_context,slope,requirements,approach,theta,solution_id,"), "{csv}");
    assert_eq!(
        csv.lines().count(),
        1 + 2 * 2 * 2 * 7,
        "datasets × unknowns × requirements × approaches"
    );
    // The oracle ran every solution at both unknown values; a rerun runs nothing.
    let trials =
        text(&gaitlab(&dir, &["export", "tiny.sqlite", "--table", "adaptation-trials"]).stdout)
            .lines()
            .count();
    let again = gaitlab(&dir, &args);
    let tables_only = |out: &str| {
        out.lines().filter(|l| !l.starts_with("adapt-eval: ")).collect::<Vec<_>>().join("\n")
    };
    assert_eq!(
        tables_only(&text(&again.stdout)),
        tables_only(&stdout),
        "the same tables from the stored trials"
    );
    assert_eq!(
        text(&gaitlab(&dir, &["export", "tiny.sqlite", "--table", "adaptation-trials"]).stdout)
            .lines()
            .count(),
        trials
    );

    // Cut-offs no solution meets, and wilcox's zeros: the fallback is printed
    // (and saved), the tests say how they ranked.
    let mut strict = args[..args.len() - 2].to_vec();
    strict.extend(["--c-s", "99", "--zero-method", "wilcox"]);
    let output = gaitlab(&dir, &strict);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let stdout = text(&output.stdout);
    assert!(stdout.contains("equal pairs: wilcox (dropped before ranking)"), "{stdout}");
    assert!(
        stdout.contains("| Alg. 5    |") && stdout.contains("no solution had ≥ c_s = 99 successes"),
        "{stdout}"
    );
    let fallbacks = std::fs::read_to_string(dir.join("tiny.adapt-eval-fallbacks.csv")).unwrap();
    assert!(
        fallbacks
            .starts_with("algorithm,requirements,approach,count,slope_at,what\nAlg. 5,,,1,every,"),
        "{fallbacks}"
    );
}

#[test]
fn demo_runs_the_pipeline_and_reuses_its_store() {
    let dir = scratch!("demo");
    std::fs::copy(explored().with_file_name("tiny.toml"), dir.join("tiny.toml")).unwrap();
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    std::fs::copy(explored(), dir.join("runs/tiny.sqlite")).unwrap();
    let stderr = usage_error(&gaitlab(&dir, &["demo"]));
    assert!(
        stderr
            .contains("configs/quick.toml not found; run `gaitlab demo` from the repository root"),
        "{stderr}"
    );

    let output = gaitlab(&dir, &["demo", "--config", "tiny.toml", "--slope", "3"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let stdout = text(&output.stdout);
    for fragment in [
        "$ gaitlab explore tiny.toml --store runs/tiny.sqlite",
        "(already complete)",
        "$ gaitlab sensitivity runs/tiny.sqlite",
        "$ gaitlab adapt runs/tiny.sqlite --context slope=3 --requirements balanced-slope --naive --c-s 3",
        "identified context θ_id: slope=",
        "naive choice (no identification",
        "store (SQLite;",
    ] {
        assert!(stdout.contains(fragment), "missing {fragment:?} in {stdout}");
    }
    let again = gaitlab(&dir, &["demo", "--config", "tiny.toml", "--slope", "3"]);
    assert!(
        text(&again.stdout).contains("sensitivity: every trial already stored"),
        "{}",
        text(&again.stdout)
    );
}

#[test]
fn a_reader_that_closes_stdout_ends_the_command_quietly() {
    let (dir, _store) = with_sensitivity("pipe");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(&dir)
        .args(["sensitivity", "tiny.sqlite"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Closed before the command prints (it opens the store and loads the robot first).
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(141), "{}", text(&output.stderr));
    assert_eq!(text(&output.stderr), "", "no panic message");
}
