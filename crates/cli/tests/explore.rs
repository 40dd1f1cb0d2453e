//! `gaitlab explore` and `gaitlab export` as a user runs them, with real
//! MuJoCo trials: bad configs, a SIGKILL mid-run and its resumption, refusal
//! of a foreign store, CSV export.

mod common;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{committed_generations, gaitlab, text};
use testkit::{dump, scratch, small_quick};

#[test]
fn bad_configs_exit_2_with_every_error_and_create_nothing() {
    let dir = scratch!("bad");
    let config = std::fs::read_to_string(small_quick(&dir))
        .unwrap()
        .replace("robot = \"darwin\"", "robot = \"asimo\"")
        .replace("\"cop_distance\"]", "\"cop_distance\", \"grace\"]")
        .replace("o_hip_pitch = [-40, -20]", "o_hip_pitch = [-60, -20]")
        .replace("population = 8", "population = 2");
    std::fs::write(dir.join("bad.toml"), config).unwrap();
    let output = gaitlab(&dir, &["explore", "bad.toml"]);
    assert_eq!(output.status.code(), Some(2), "{}", text(&output.stderr));
    let stderr = text(&output.stderr);
    assert!(stderr.contains("bad.toml: 4 errors in the experiment config"), "{stderr}");
    for fragment in [
        "robot: unknown robot `asimo`",
        "unknown feature `grace`",
        "params.ranges.o_hip_pitch",
        "nsga2.population",
    ] {
        assert!(stderr.contains(fragment), "missing {fragment:?} in {stderr}");
    }
    assert!(!dir.join("runs").exists(), "no store folder is created");
}

#[test]
fn a_sigkilled_explore_resumes_to_the_uninterrupted_store_and_exports_csv() {
    let dir = scratch!("kill");
    small_quick(&dir);
    let killed = dir.join("runs/small.sqlite");
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(&dir)
        .args(["explore", "small.toml", "--workers", "2"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while committed_generations(&killed) < 2 {
        assert!(child.try_wait().unwrap().is_none(), "explore ended before it was killed");
        assert!(start.elapsed() < Duration::from_secs(120), "no generation committed");
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let done = committed_generations(&killed);
    assert!(done < 9, "killed after {done} of 9 generations");

    // The same command resumes (default store path), with another worker count.
    let resumed = gaitlab(&dir, &["explore", "small.toml", "--workers", "1"]);
    assert!(resumed.status.success(), "{}", text(&resumed.stderr));
    let summary = text(&resumed.stdout);
    assert_eq!(summary.lines().count(), 3, "one summary per context: {summary}");
    assert!(summary.starts_with("slope=0: 3 generations, 24 trials, "), "{summary}");

    let whole = dir.join("whole.sqlite");
    let output = gaitlab(&dir, &["explore", "small.toml", "--store", "whole.sqlite"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    assert_eq!(dump(&whole), dump(&killed));

    // Export: stdout and --out give the same CSV.
    let stdout = gaitlab(&dir, &["export", "whole.sqlite", "--table", "trials"]);
    assert!(stdout.status.success(), "{}", text(&stdout.stderr));
    let csv = text(&stdout.stdout);
    assert!(
        csv.starts_with("context_id,context,slope,trial_id,generation,individual,success,"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 1 + 72);
    let output = gaitlab(
        &dir,
        &["export", "whole.sqlite", "--table", "trials", "--format", "csv", "--out", "trials.csv"],
    );
    assert!(output.status.success(), "{}", text(&output.stderr));
    assert_eq!(std::fs::read_to_string(dir.join("trials.csv")).unwrap(), csv);
    assert!(!dir.join("trials.csv.partial").exists());
    for table in ["fronts", "generations"] {
        let output = gaitlab(&dir, &["export", "whole.sqlite", "--table", table]);
        assert!(
            output.status.success()
                && text(&output.stdout).starts_with("context_id,context,slope,")
        );
    }

    // A store of another config is refused, exit 2, untouched.
    let before = std::fs::read(&whole).unwrap();
    let other =
        std::fs::read_to_string(dir.join("small.toml")).unwrap().replace("seed = 1", "seed = 2");
    std::fs::write(dir.join("other.toml"), other).unwrap();
    let output = gaitlab(&dir, &["explore", "other.toml", "--store", "whole.sqlite"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(text(&output.stderr).contains("seed: 1 → 2"), "{}", text(&output.stderr));
    assert_eq!(std::fs::read(&whole).unwrap(), before);
}

#[test]
fn export_of_a_missing_store_exits_2() {
    let dir = scratch!("missing");
    let output = gaitlab(&dir, &["export", "nowhere.sqlite", "--table", "trials"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        text(&output.stderr).contains("nowhere.sqlite does not exist"),
        "{}",
        text(&output.stderr)
    );
    assert!(!dir.join("nowhere.sqlite").exists());
}

#[test]
fn an_exploration_in_which_every_trial_falls_says_so_and_what_to_try() {
    let dir = scratch!("fallen");
    // Hips rolled far out with big steps: darwin falls within a second. No
    // base file: the untuned parameters take darwin's defaults.
    let config = r#"
robot = "darwin"
controller = "cpg"
objectives = ["v_mean", "tau_mean"]
seed = 1

[params]
tune = ["o_hip_roll", "a_flexion_hip"]

[params.ranges]
o_hip_roll = [-60, -50]
a_flexion_hip = [70, 80]

[context]
name = "slope"
values = [0, 2]

[trial]
duration = 3.0

[nsga2]
population = 4
generations = 2
"#;
    std::fs::write(dir.join("fallen.toml"), config).unwrap();
    let output = gaitlab(&dir, &["explore", "fallen.toml", "--store", "fallen.sqlite"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let stdout = text(&output.stdout);
    let store = dir.join("fallen.sqlite");
    for (context, label) in ["slope=0", "slope=2"].iter().enumerate() {
        // The longest survival of the context, as the store has it.
        let (trial, time): (i64, f64) = store::inspect::open(&store)
            .query_row(
                "SELECT trial_id, fall_time FROM trials WHERE context_id = ?1
                 ORDER BY fall_time DESC, trial_id LIMIT 1",
                [context as i64],
                |row| Ok((row.get(0)?, row.get(1)?)),
            )
            .unwrap();
        let note = format!(
            "{label}: no gait walked: all 8 trials failed; the longest lasted {time:.2} s of 3 s (trial {trial}: o_hip_roll="
        );
        assert!(stdout.contains(&note), "no {note:?} in\n{stdout}");
    }
    assert_eq!(stdout.matches("  try: `gaitlab robot darwin` (the robot check").count(), 2);
    let feedback = "a controller with feedback (`cpg_feedback`, `zmp_fb` or `wbc`)";
    assert!(stdout.contains(feedback), "{stdout}");
    // The untuned parameters were darwin's shipped defaults.
    let base = testkit::count(
        &store,
        "SELECT count(*) FROM parameters WHERE NOT tuned AND id = 'period' AND base_value = 0.4",
    );
    assert_eq!(base, 1, "period's base value is cpg-darwin-default.toml's");
    std::fs::remove_dir_all(dir).unwrap();
}
