//! What a user sees when things go wrong (docs/guide/troubleshooting.md):
//! two writers on one store, damaged stores, sizes beyond one machine,
//! gaitlab killed while its external workers hang, messages for bad
//! command lines, and read-only stores. Every case runs real `gaitlab`
//! processes.

mod common;

use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{committed_generations, gaitlab, ok, text, usage_error};
use testkit::{count, root, scratch, small_quick};

fn fixtures() -> PathBuf {
    root().join("crates/pipeline/tests/fixtures/external")
}

/// The analytic robot's config (crates/pipeline/tests/fixtures/external)
/// written into `dir` as analytic.toml: `worker` answers, each trial taking
/// `delay` s, its command line marked with `marker` (to find its processes),
/// `extra` TOML tables at the end.
fn analytic(dir: &Path, worker: &str, delay: f64, marker: &str, extra: &str) -> PathBuf {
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
                "command = [\"python3\", \"{worker}\", \"{marker}\"]\ncwd = {:?}",
                fixtures.display().to_string()
            ),
        )
        .replace("ANALYTIC_DELAY = \"0\"", &format!("ANALYTIC_DELAY = \"{delay}\""));
    let path = dir.join("analytic.toml");
    std::fs::write(&path, config + extra).unwrap();
    path
}

fn spawn(dir: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits (at most a minute) until `done` holds.
fn wait_for(what: &str, mut done: impl FnMut() -> bool) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while !done() {
        assert!(Instant::now() < deadline, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Processes whose command line holds `marker`.
fn processes_with(marker: &str) -> Vec<String> {
    std::fs::read_dir("/proc")
        .unwrap()
        .flatten()
        .filter_map(|entry| std::fs::read(entry.path().join("cmdline")).ok())
        .map(|bytes| String::from_utf8_lossy(&bytes).replace('\0', " "))
        .filter(|cmdline| cmdline.contains(marker))
        .collect()
}

fn signal(child: &Child, name: &str) {
    let sent = Command::new("kill").args(["-s", name, &child.id().to_string()]).status().unwrap();
    assert!(sent.success());
}

/// `gaitlab ARGS` in `dir`, killed (and failed) if it runs for more than a minute.
fn gaitlab_within_a_minute(dir: &Path, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("gaitlab {} ran for more than a minute", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn sessions_left_open(store: &Path) -> i64 {
    count(store, "SELECT count(*) FROM sessions WHERE ended_at IS NULL")
}

// 1. One writer per store.

#[test]
fn a_second_writer_is_refused_at_once_while_readers_read() {
    let dir = scratch!("writers");
    analytic(&dir, "analytic.py", 0.05, "gaitlab-writers", "");
    let store = dir.join("s.sqlite");
    let first = spawn(&dir, &["explore", "analytic.toml", "--store", "s.sqlite", "--workers", "2"]);
    wait_for("a first generation", || committed_generations(&store) >= 1);

    let started = Instant::now();
    let second = gaitlab(&dir, &["explore", "analytic.toml", "--store", "s.sqlite"]);
    let message = usage_error(&second);
    assert!(started.elapsed() < Duration::from_secs(20), "refused at once");
    assert!(
        message.contains(&format!(
            "s.sqlite is being written by `gaitlab explore analytic.toml --store s.sqlite --workers 2` (process {}, started 20",
            first.id()
        )) && message.contains("one command writes a store at a time"),
        "{message}"
    );
    // A reader is no writer.
    let csv = ok(&gaitlab(&dir, &["export", "s.sqlite", "--table", "trials"]));
    assert!(csv.lines().count() > 8, "{csv}");

    let output = first.wait_with_output().unwrap();
    assert!(output.status.success(), "{}", text(&output.stderr));
    assert_eq!(count(&store, "SELECT count(*) FROM trials"), 2 * 8 * 8, "every trial once");
    assert_eq!(sessions_left_open(&store), 0);
    assert!(!store::lock_path(&store).exists(), "the lock is gone with its command");

    // Two sensitivity analyses: the same.
    let first =
        spawn(&dir, &["sensitivity", "s.sqlite", "--contexts", "slope=0:6:0.5", "--workers", "2"]);
    wait_for("the first analysis to lock", || store::lock_path(&store).exists());
    let second = gaitlab(&dir, &["sensitivity", "s.sqlite", "--contexts", "slope=0:6:0.5"]);
    let message = usage_error(&second);
    assert!(
        message.contains("s.sqlite is being written by `gaitlab sensitivity s.sqlite"),
        "{message}"
    );
    let output = first.wait_with_output().unwrap();
    assert!(output.status.success(), "{}", text(&output.stderr));
    let solutions = count(&store, "SELECT count(*) FROM sensitivity_solutions");
    assert_eq!(count(&store, "SELECT count(*) FROM sensitivity_trials"), solutions * 13);
    assert_eq!(sessions_left_open(&store), 0);
}

#[test]
fn the_lock_of_a_killed_writer_is_taken_over() {
    let dir = scratch!("stale");
    analytic(&dir, "analytic.py", 0.02, "gaitlab-stale", "");
    let store = dir.join("s.sqlite");
    let mut killed =
        spawn(&dir, &["explore", "analytic.toml", "--store", "s.sqlite", "--workers", "2"]);
    wait_for("a first generation", || committed_generations(&store) >= 1);
    killed.kill().unwrap();
    killed.wait().unwrap();
    let left = std::fs::read_to_string(store::lock_path(&store)).expect("a lock file is left");
    assert!(left.starts_with(&format!("pid {}\n", killed.id())), "{left}");

    ok(&gaitlab(&dir, &["explore", "analytic.toml", "--store", "s.sqlite"]));
    assert_eq!(count(&store, "SELECT count(*) FROM trials"), 2 * 8 * 8);
    assert!(!store::lock_path(&store).exists());
}

// 2. Damaged stores.

#[test]
fn a_damaged_store_is_refused_by_every_command_and_left_unchanged() {
    let dir = scratch!("damaged");
    analytic(&dir, "analytic.py", 0.0, "gaitlab-damaged", "");
    ok(&gaitlab(&dir, &["explore", "analytic.toml", "--store", "good.sqlite"]));
    let good = std::fs::read(dir.join("good.sqlite")).unwrap();
    std::fs::write(dir.join("truncated.sqlite"), &good[..good.len() / 2]).unwrap();
    let random: Vec<u8> =
        (0..good.len() as u64).map(|i| (i.wrapping_mul(2654435761) >> 7) as u8).collect();
    std::fs::write(dir.join("random.sqlite"), random).unwrap();
    std::fs::write(dir.join("dropped.sqlite"), &good).unwrap();
    store::inspect::open(&dir.join("dropped.sqlite")).execute_batch("DROP TABLE fronts").unwrap();
    std::fs::write(dir.join("deleted.sqlite"), &good).unwrap();
    store::inspect::open(&dir.join("deleted.sqlite"))
        .execute_batch("PRAGMA foreign_keys = OFF; DELETE FROM trials WHERE context_id = 1 AND generation = 4 AND individual = 0")
        .unwrap();

    for (file, problem) in [
        ("truncated.sqlite", "truncated.sqlite is damaged: "),
        ("random.sqlite", "random.sqlite is not a gaitlab store"),
        (
            "dropped.sqlite",
            "dropped.sqlite is damaged: table `fronts` is missing. Nothing was changed. To recover, explore again into a new store from the same config (`gaitlab explore analytic.toml --store NEW.sqlite`",
        ),
        (
            "deleted.sqlite",
            "deleted.sqlite is damaged: rows of committed generations are missing (generation 4 of slope=6 has 7 of its 8 trials)",
        ),
    ] {
        let before = std::fs::read(dir.join(file)).unwrap();
        for args in [
            vec!["explore", "analytic.toml", "--store", file],
            vec!["sensitivity", file],
            vec!["correlate", file],
            vec!["adapt", file, "--context", "slope=3", "--requirements", "speed"],
            vec!["adapt-eval", file, "--unknown", "slope=3", "--requirements", "speed"],
            vec!["export", file, "--table", "fronts"],
            vec!["report", file, "--no-replay", "--out", "report"],
        ] {
            let message = usage_error(&gaitlab(&dir, &args));
            assert!(
                message.contains(problem),
                "gaitlab {}: {problem:?} not in {message}",
                args.join(" ")
            );
            if file != "random.sqlite" {
                assert!(message.contains("Nothing was changed."), "{message}");
            }
        }
        assert_eq!(std::fs::read(dir.join(file)).unwrap(), before, "{file} is unchanged");
    }
    assert!(!dir.join("report").exists());
}

// 3. Bounded inputs.

#[test]
fn sizes_beyond_one_machine_are_refused_with_the_bound() {
    let dir = scratch!("bounds");
    let small = std::fs::read_to_string(small_quick(&dir)).unwrap();
    for (args, message) in [
        (
            vec!["trial", "--duration", "1e9"],
            "duration = 1000000000 s: must be a positive number of seconds, at most 3600",
        ),
        (
            vec!["trial", "--duration", "-5"],
            "duration = -5 s: must be a positive number of seconds",
        ),
        (vec!["explore", "small.toml", "--workers", "100000"], "--workers 100000: at most 1024"),
        (
            vec!["explore", "small.toml", "--workers", "-1"],
            "invalid value '-1' for '--workers <N>'",
        ),
    ] {
        let output = gaitlab_within_a_minute(&dir, &args);
        let stderr = usage_error(&output);
        assert!(
            stderr.contains(message),
            "gaitlab {}: {message:?} not in {stderr}",
            args.join(" ")
        );
    }
    let config = small.replace("generations = 3", "generations = 1000000000");
    std::fs::write(dir.join("huge.toml"), config).unwrap();
    let stderr = usage_error(&gaitlab_within_a_minute(&dir, &["explore", "huge.toml"]));
    assert!(stderr.contains("nsga2.generations: 1000000000 is more than 100000"), "{stderr}");
    assert!(!dir.join("runs").exists());
}

#[test]
fn a_large_run_says_what_it_will_take_before_it_starts() {
    let dir = scratch!("large");
    analytic(&dir, "analytic.py", 0.0, "gaitlab-large", "");
    let config = std::fs::read_to_string(dir.join("analytic.toml"))
        .unwrap()
        .replace("population = 8", "population = 100")
        .replace("generations = 8", "generations = 60");
    std::fs::write(dir.join("analytic.toml"), config).unwrap();
    let log = std::fs::File::create(dir.join("stderr.txt")).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(&dir)
        .args(["explore", "analytic.toml", "--store", "large.sqlite", "--workers", "2"])
        .stdout(Stdio::null())
        .stderr(log)
        .spawn()
        .unwrap();
    let read = || std::fs::read_to_string(dir.join("stderr.txt")).unwrap();
    wait_for("the note", || read().contains("exploring "));
    let _ = child.kill();
    child.wait().unwrap();
    let stderr = read();
    assert!(
        stderr.contains(
            "note: a large run: 12000 trials left (6.7 h of walking); the store grows by about 24 MB"
        ),
        "{stderr}"
    );
}

// 4. Orphaned workers.

#[test]
fn hanging_workers_end_with_gaitlab_however_it_ends() {
    for (signal_name, number) in [("KILL", 9), ("INT", 2), ("TERM", 15)] {
        let dir = scratch!("hang", signal_name);
        let marker = format!("gaitlab-hang-{signal_name}-{}", std::process::id());
        // Every trial hangs (gain > 1.2), and gaitlab would wait a minute for it.
        analytic(&dir, "hang.py", 0.0, &marker, "[params.ranges]\ngain = [1.3, 2.0]\n");
        let config = std::fs::read_to_string(dir.join("analytic.toml"))
            .unwrap()
            .replace("timeout = 10.0", "timeout = 600.0");
        std::fs::write(dir.join("analytic.toml"), config).unwrap();
        let child =
            spawn(&dir, &["explore", "analytic.toml", "--store", "h.sqlite", "--workers", "2"]);
        wait_for("both workers to hang in a trial", || {
            (0..2).all(|i| {
                std::fs::read_to_string(dir.join(format!("h.workers/worker-{i}.log")))
                    .is_ok_and(|log| log.contains("hanging"))
            }) && processes_with(&marker).len() == 2
        });
        signal(&child, signal_name);
        let status = child.wait_with_output().unwrap().status;
        assert_eq!(status.signal(), Some(number), "gaitlab ends by SIG{signal_name}: {status:?}");
        let deadline = Instant::now() + Duration::from_secs(5);
        while !processes_with(&marker).is_empty() {
            assert!(
                Instant::now() < deadline,
                "after SIG{signal_name}, workers left behind: {:?}",
                processes_with(&marker)
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

// 5. Messages.

#[test]
fn bad_values_get_one_clear_message_each() {
    let dir = scratch!("messages");
    let config = std::fs::read_to_string(small_quick(&dir))
        .unwrap()
        .replace("duration = 2.0", "duration = 2.0\ncontrol_period = 0.003")
        .replace("population = 8", "population = 2");
    std::fs::write(dir.join("bad.toml"), config).unwrap();
    let stderr = usage_error(&gaitlab(&dir, &["explore", "bad.toml"]));
    assert!(stderr.contains("bad.toml: 2 errors in the experiment config"), "{stderr}");
    assert!(
        stderr.contains(
            "  - trial.control_period: 0.003 s is not a whole number of physics steps of robot `darwin` (0.002 s each); e.g. 0.004 s"
        ),
        "{stderr}"
    );
    assert!(stderr.contains("  - nsga2.population: 2 must be at least 4"), "{stderr}");

    let stderr = usage_error(&gaitlab(&dir, &["trial", "--context", "slope=1e308"]));
    assert!(stderr.contains("context slope = 1e308 is outside its range"), "{stderr}");
    assert!(stderr.len() < 200, "{stderr}");

    std::fs::write(
        dir.join("notes.txt"),
        "a text file, long enough to look like a header".repeat(4),
    )
    .unwrap();
    let stderr = usage_error(&gaitlab(&dir, &["export", "notes.txt", "--table", "trials"]));
    assert!(
        stderr.contains("notes.txt is not a gaitlab store") && !stderr.contains("--store"),
        "{stderr}"
    );
    let stderr = usage_error(&gaitlab(&dir, &["explore", "small.toml", "--store", "notes.txt"]));
    assert!(
        stderr.contains("notes.txt is not a gaitlab store; choose another file with --store"),
        "{stderr}"
    );
}

// 6. Read-only stores.

/// `gaitlab ARGS` in `dir`, unable to write there: as the user nobody when
/// the tests run as root (who may write anything), else with the folder
/// and its files made read-only for the time of the command.
fn gaitlab_read_only(dir: &Path, args: &[&str]) -> Output {
    use std::os::unix::fs::PermissionsExt;
    let mut command = Command::new(env!("CARGO_BIN_EXE_gaitlab"));
    command.current_dir(dir).args(args);
    let root = std::fs::metadata("/proc/self").is_ok_and(|m| {
        use std::os::unix::fs::MetadataExt;
        m.uid() == 0
    });
    if root {
        return command.uid(65534).gid(65534).output().unwrap();
    }
    let set = |mode: u32| {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            if entry.path().is_file() {
                let _ = std::fs::set_permissions(
                    entry.path(),
                    std::fs::Permissions::from_mode(mode & 0o666),
                );
            }
        }
        std::fs::set_permissions(dir, std::fs::Permissions::from_mode(mode)).unwrap();
    };
    set(0o555);
    let output = command.output().unwrap();
    set(0o755);
    output
}

#[test]
fn commands_with_nothing_to_write_work_on_a_read_only_store() {
    let dir = scratch!("read-only");
    small_quick(&dir);
    let store = "runs/small.sqlite";
    ok(&gaitlab(&dir, &["explore", "small.toml", "--workers", "2"]));
    let sensitivity = ok(&gaitlab(&dir, &["sensitivity", store, "--workers", "2"]));
    let adapt_eval = ok(&gaitlab(
        &dir,
        &[
            "adapt-eval",
            store,
            "--unknown",
            "slope=2",
            "--requirements",
            "speed",
            "--c-s",
            "3",
            "--workers",
            "2",
        ],
    ));
    let correlate = ok(&gaitlab(&dir, &["correlate", store]));
    let adapt =
        ["adapt", "small.sqlite", "--context", "slope=3", "--requirements", "speed", "--c-s", "3"];
    ok(&gaitlab(&dir.join("runs"), &adapt));
    let runs = dir.join("runs");
    let before = std::fs::read(runs.join("small.sqlite")).unwrap();
    // The printed tables, without the lines that name the store's path
    // (another working directory here) or count what was stored before.
    let tables = |stdout: &str| {
        stdout
            .lines()
            .filter(|l| {
                !["CSV: ", "D_s: ", "per-trial results: ", "sensitivity: ", "adapt-eval: "]
                    .iter()
                    .any(|p| l.starts_with(p))
            })
            .collect::<Vec<_>>()
            .join("\n")
    };

    let output = gaitlab_read_only(&runs, &["sensitivity", "small.sqlite"]);
    assert_eq!(tables(&ok(&output)), tables(&sensitivity));
    assert!(
        text(&output.stderr).contains("note: the tables are not saved as CSV beside"),
        "{}",
        text(&output.stderr)
    );
    let output = gaitlab_read_only(
        &runs,
        &[
            "adapt-eval",
            "small.sqlite",
            "--unknown",
            "slope=2",
            "--requirements",
            "speed",
            "--c-s",
            "3",
        ],
    );
    assert_eq!(tables(&ok(&output)), tables(&adapt_eval));
    let output = gaitlab_read_only(&runs, &["correlate", "small.sqlite"]);
    assert_eq!(tables(&ok(&output)), tables(&correlate));
    ok(&gaitlab_read_only(&runs, &adapt));
    ok(&gaitlab_read_only(&runs, &["explore", "../small.toml", "--store", "small.sqlite"]));
    ok(&gaitlab_read_only(&runs, &["export", "small.sqlite", "--table", "sensitivity"]));

    // Something to write: refused before any trial runs.
    let started = Instant::now();
    let output =
        gaitlab_read_only(&runs, &["sensitivity", "small.sqlite", "--contexts", "slope=1"]);
    let stderr = usage_error(&output);
    assert!(
        stderr.contains("small.sqlite is read-only (")
            && stderr.contains("and this command has to write to it"),
        "{stderr}"
    );
    assert!(started.elapsed() < Duration::from_secs(20), "refused before the trials");
    assert_eq!(std::fs::read(runs.join("small.sqlite")).unwrap(), before, "the store is unchanged");

    // An exploration with generations left: the same, before its first trial.
    let mut killed = spawn(&dir, &["explore", "small.toml", "--store", "runs/cut.sqlite"]);
    wait_for("a first generation", || committed_generations(&runs.join("cut.sqlite")) >= 1);
    killed.kill().unwrap();
    killed.wait().unwrap();
    let trials = count(&runs.join("cut.sqlite"), "SELECT count(*) FROM trials");
    let output = gaitlab_read_only(&runs, &["explore", "../small.toml", "--store", "cut.sqlite"]);
    assert!(usage_error(&output).contains("cut.sqlite is read-only ("), "{}", text(&output.stderr));
    assert_eq!(count(&runs.join("cut.sqlite"), "SELECT count(*) FROM trials"), trials);
}
