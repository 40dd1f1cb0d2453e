//! `gaitlab explore` on external backends, as a user runs it: the
//! documented worker and config, the shipped example, a bad backend (exit
//! 2, nothing created), and a SIGKILL mid-run (the workers exit, the rerun
//! resumes to the uninterrupted store).

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use common::{committed_generations, gaitlab, ok, text};
use testkit::{count, dump, root, scratch};

fn fixtures() -> PathBuf {
    root().join("crates/pipeline/tests/fixtures/external")
}

/// The first fenced block of `language` after `marker` in the doc.
fn doc_block(doc: &str, marker: &str, language: &str) -> String {
    let start = doc.find(marker).unwrap_or_else(|| panic!("no {marker:?} in the doc"));
    let fence = format!("```{language}\n");
    let body = start + doc[start..].find(&fence).expect("a fenced block") + fence.len();
    doc[body..body + doc[body..].find("```").expect("a closing fence")].to_owned()
}

#[test]
fn the_documented_worker_runs_the_documented_config_with_1_and_2_workers() {
    let dir = scratch!("doc");
    let doc = std::fs::read_to_string(root().join("docs/external-trials.md")).unwrap();
    std::fs::write(dir.join("worker.py"), doc_block(&doc, "## A complete worker", "python"))
        .unwrap();
    let config = doc_block(&doc, "## The config", "toml")
        .replace("population = 40", "population = 10")
        .replace("generations = 30", "generations = 4");
    std::fs::write(dir.join("doc.toml"), config).unwrap();
    std::fs::write(
        dir.join("cpg-py-base.toml"),
        "controller = \"cpg-py\"\n[params]\nstep_length = 0.05\nstep_frequency = 1.5\nlean = 0\n",
    )
    .unwrap();
    for (workers, store) in [("1", "one.sqlite"), ("2", "two.sqlite")] {
        let output =
            gaitlab(&dir, &["explore", "doc.toml", "--workers", workers, "--store", store]);
        ok(&output);
        assert!(
            String::from_utf8_lossy(&output.stdout).contains("slope=10: 4 generations, 40 trials"),
            "{output:?}"
        );
    }
    assert_eq!(dump(&dir.join("one.sqlite")), dump(&dir.join("two.sqlite")));
    assert!(dir.join("two.workers/worker-1.log").is_file(), "each worker logs beside the store");
}

fn example() -> PathBuf {
    root().join("examples/external/experiment.toml")
}

/// The shipped example explored once per test binary (3 slopes × 12 × 5).
fn explored_example() -> &'static Path {
    static STORE: OnceLock<PathBuf> = OnceLock::new();
    STORE.get_or_init(|| {
        let dir = scratch!("example");
        ok(&gaitlab(
            &dir,
            &[
                "explore",
                &example().display().to_string(),
                "--store",
                "example.sqlite",
                "--workers",
                "2",
            ],
        ));
        dir.join("example.sqlite")
    })
}

#[test]
fn the_example_explores_and_a_bad_backend_exits_2_creating_nothing() {
    assert!(count(explored_example(), "SELECT count(*) FROM fronts") > 0);
    let dir = scratch!("bad");
    let example = example();
    let text = std::fs::read_to_string(&example)
        .unwrap()
        .replace("[\"python3\", \"worker.py\"]", "[\"python4\", \"worker.py\"]");
    let bad = example.with_file_name("bad-test-config.toml");
    let bad = dir.join(bad.file_name().unwrap());
    // From the scratch folder, the worker's folder must be named.
    std::fs::write(
        &bad,
        text.replace(
            "# cwd = \".\"",
            &format!("cwd = {:?}", root().join("examples/external").display().to_string()),
        ),
    )
    .unwrap();
    let output = gaitlab(&dir, &["explore", "bad-test-config.toml", "--store", "bad.sqlite"]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("backend.command: program `python4` is not on PATH"), "{stderr}");
    assert!(
        !dir.join("bad.sqlite").exists() && !dir.join("bad.workers").exists(),
        "nothing is created"
    );
}

/// Processes whose command line holds `marker`.
fn processes_with(marker: &str) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir("/proc") else { return Vec::new() };
    entries
        .flatten()
        .filter_map(|entry| std::fs::read(entry.path().join("cmdline")).ok())
        .map(|bytes| String::from_utf8_lossy(&bytes).replace('\0', " "))
        .filter(|cmdline| cmdline.contains(marker))
        .collect()
}

#[test]
fn a_killed_external_run_leaves_no_workers_and_resumes_to_the_uninterrupted_store() {
    let dir = scratch!("kill");
    let marker = format!("gaitlab-kill-test-{}", std::process::id());
    let fixtures = fixtures();
    let config = std::fs::read_to_string(fixtures.join("analytic.toml"))
        .unwrap()
        .replace(
            "base_params = \"analytic-base.toml\"",
            &format!(
                "base_params = {:?}",
                fixtures.join("analytic-base.toml").display().to_string()
            ),
        )
        .replace(
            "command = [\"python3\", \"analytic.py\"]",
            &format!(
                "command = [\"python3\", \"analytic.py\", \"{marker}\"]\ncwd = {:?}",
                fixtures.display().to_string()
            ),
        )
        .replace("ANALYTIC_DELAY = \"0\"", "ANALYTIC_DELAY = \"0.01\"");
    std::fs::write(dir.join("analytic.toml"), config).unwrap();
    ok(&gaitlab(&dir, &["explore", "analytic.toml", "--store", "whole.sqlite", "--workers", "2"]));

    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(&dir)
        .args(["explore", "analytic.toml", "--store", "killed.sqlite", "--workers", "2"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while committed_generations(&dir.join("killed.sqlite")) < 3 {
        assert!(Instant::now() < deadline, "no progress");
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let done = committed_generations(&dir.join("killed.sqlite"));
    assert!(done < 16, "killed before the end ({done} of 16 generations)");
    // The workers end with gaitlab (see evaluate::external::process).
    let deadline = Instant::now() + Duration::from_secs(10);
    while !processes_with(&marker).is_empty() {
        assert!(Instant::now() < deadline, "workers left behind: {:?}", processes_with(&marker));
        std::thread::sleep(Duration::from_millis(20));
    }
    ok(&gaitlab(&dir, &["explore", "analytic.toml", "--store", "killed.sqlite", "--workers", "1"]));
    assert_eq!(dump(&dir.join("whole.sqlite")), dump(&dir.join("killed.sqlite")));
}

/// The phases after exploration read the backend from the store: D_s keeps
/// the worker's own features (here `cost_of_transport`, not a MuJoCo
/// feature), adapt-eval chooses by them, and an operator can run the
/// adaptation's trials by hand.
#[test]
fn sensitivity_adapt_eval_and_a_manual_adapt_run_on_an_externally_explored_store() {
    let dir = scratch!("later");
    std::fs::copy(explored_example(), dir.join("example.sqlite")).unwrap();
    let stdout = ok(&gaitlab(
        &dir,
        &["sensitivity", "example.sqlite", "--contexts", "slope=7.5", "--workers", "2"],
    ));
    assert!(stdout.contains("Θ_s: slope=0, slope=5, slope=7.5, slope=10"), "{stdout}");
    assert!(
        dir.join("example.workers/worker-1.log").is_file(),
        "the store's workers log beside it"
    );
    std::fs::write(
        dir.join("cheap.toml"),
        "hierarchy = [\"cost_of_transport\", \"v_mean\"]\nweights = [0.8, 1.0]\n",
    )
    .unwrap();
    let args = [
        "adapt-eval",
        "example.sqlite",
        "--unknown",
        "slope=2.5,8",
        "--requirements",
        "speed,cheap.toml",
        "--c-s",
        "3",
    ];
    ok(&gaitlab(&dir, &args));
    let summary = std::fs::read_to_string(dir.join("example.adapt-eval-summary.csv")).unwrap();
    assert_eq!(
        summary.lines().filter(|l| l.starts_with("cheap.toml,")).count(),
        6,
        "ID, random, naive, feedback, between, robust: {summary}"
    );

    let adapt = [
        "adapt",
        "example.sqlite",
        "--context",
        "slope=8",
        "--requirements",
        "cheap.toml",
        "--c-s",
        "3",
        "--manual",
    ];
    // An operator who ends the input (Ctrl-D): an error, not a panic, and nothing stored.
    let ended = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(&dir)
        .args(adapt)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(ended.status.code(), Some(1));
    let stderr = text(&ended.stderr);
    assert!(stderr.ends_with("\ngaitlab: the operator's input ended before the trial's outcome was complete; nothing of it is stored\n"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");

    // The operator walks x_id, then x*, and types what was measured: at
    // slope=8 too, where adapt-eval ran the same solutions in simulation.
    let mut operator = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(&dir)
        .args(adapt)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // walked? v_mean, cost_of_transport, slip; twice.
    operator.stdin.take().unwrap().write_all(b"y\n0.2\n0.9\n0.05\ny\n0.25\n0.7\n\n").unwrap();
    let output = operator.wait_with_output().unwrap();
    let report = ok(&output);
    let prompts = text(&output.stderr);
    assert_eq!(
        prompts.matches("== a trial to run on the robot: 10 s, context slope=8").count(),
        2,
        "{prompts}"
    );
    assert!(prompts.contains("cost_of_transport (1, blank = not measured): "), "{prompts}");
    assert!(report.contains("identified context θ_id: slope="), "{report}");
    assert!(report.contains("4. its trial at slope=8: walked the whole 10 s (b*)"), "{report}");
    assert!(
        report.contains("| cost_of_transport") && report.contains(" 0.7000 |"),
        "the typed b* is reported: {report}"
    );
    // The typed trials are stored: the same command asks nothing again.
    let again = ok(&gaitlab(&dir, &adapt));
    assert_eq!(
        again.lines().filter(|l| !l.starts_with("decision: ")).collect::<Vec<_>>(),
        report.lines().filter(|l| !l.starts_with("decision: ")).collect::<Vec<_>>()
    );
}
