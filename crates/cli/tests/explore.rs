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
