//! `gaitlab report` as a user runs it, on a real (small) exploration and on
//! a copy that went on through sensitivity, adapt-eval and adapt: bad input
//! exits 2 and writes nothing, the report holds every figure the store
//! supports, the adaptation's figures and tests say what adapt-eval printed,
//! one replay per front and per adaptation choice — and, where Chromium is
//! installed, the page opens offline in a headless browser without console
//! errors and its replay canvas draws the robot.

mod common;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::{gaitlab, ok, text, usage_error};
use testkit::webdriver;
use testkit::{scratch, small_quick};

/// `gaitlab ARGS` in `dir`, which must succeed; its stdout.
fn succeeds(dir: &Path, args: &[&str]) -> String {
    ok(&gaitlab(dir, args))
}

/// Labels of the contexts whose front is not empty: one replay each.
fn fronts(store: &Path) -> Vec<String> {
    let conn = store::inspect::open(store);
    let mut statement = conn
        .prepare("SELECT DISTINCT c.label FROM fronts f JOIN contexts c ON c.context_id = f.context_id ORDER BY c.context_id")
        .unwrap();
    statement.query_map([], |r| r.get(0)).unwrap().collect::<Result<_, _>>().unwrap()
}

/// One small exploration for every test of this file: configs/quick.toml
/// at 8 × 3 with 2-s trials (72 trials, a few seconds).
fn store() -> &'static Path {
    static STORE: OnceLock<PathBuf> = OnceLock::new();
    STORE.get_or_init(|| {
        let dir = scratch!("report", "store");
        small_quick(&dir);
        succeeds(&dir, &["explore", "small.toml", "--workers", "2"]);
        dir.join("runs/small.sqlite")
    })
}

/// Two unknown slopes (1°, 3°) of adapt-eval, on D_s and on D_s reduced to
/// 0° and 4°.
const UNKNOWN: [f64; 2] = [1.0, 3.0];
const DATASETS: [(&str, &str, &[f64]); 2] =
    [("full", "", &[0.0, 2.0, 4.0]), ("reduced", ", reduced:0,4", &[0.0, 4.0])];
const REQUIREMENTS: [&str; 2] = ["speed", "balanced-slope"];
/// ID, random, naive, feedback, between, robust and the oracle.
const APPROACHES: usize = 7;

/// A copy of the exploration taken on: D_s over its three slopes, adapt-eval
/// at [`UNKNOWN`] with every approach, and once more with other settings
/// (which the report leaves out, with a note). The first run's CSV tables
/// are kept in `shown/` beside it.
fn evaluated() -> &'static Path {
    static STORE: OnceLock<PathBuf> = OnceLock::new();
    STORE.get_or_init(|| {
        let dir = scratch!("report", "evaluated");
        std::fs::copy(store(), dir.join("small.sqlite")).unwrap();
        succeeds(&dir, &["sensitivity", "small.sqlite", "--workers", "2"]);
        let requirements = REQUIREMENTS.join(",");
        let unknown = format!("slope={}", UNKNOWN.map(|v| v.to_string()).join(","));
        let eval =
            ["adapt-eval", "small.sqlite", "--unknown", &unknown, "--requirements", &requirements];
        succeeds(
            &dir,
            &[&eval[..], &["--reduced", "0,4", "--oracle", "--c-s", "3", "--workers", "2"]]
                .concat(),
        );
        // The next run writes its tables in the same files.
        std::fs::create_dir(dir.join("shown")).unwrap();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            if name.starts_with("small.adapt-eval-") {
                std::fs::rename(dir.join(&name), dir.join("shown").join(&name)).unwrap();
            }
        }
        succeeds(
            &dir,
            &[
                "adapt-eval",
                "small.sqlite",
                "--unknown",
                "slope=1",
                "--requirements",
                "speed",
                "--c-s",
                "2",
            ],
        );
        dir.join("small.sqlite")
    })
}

/// [`evaluated`] and one online adaptation, at an unknown slope that
/// adapt-eval evaluated too (as after `gaitlab demo` and the adapt-eval it suggests).
fn adapted() -> &'static Path {
    static STORE: OnceLock<PathBuf> = OnceLock::new();
    STORE.get_or_init(|| {
        let dir = scratch!("report", "adapted");
        std::fs::copy(evaluated(), dir.join("small.sqlite")).unwrap();
        let online =
            ["--context", "slope=3", "--requirements", "balanced-slope", "--naive", "--c-s", "3"];
        succeeds(&dir, &[&["adapt", "small.sqlite"][..], &online].concat());
        dir.join("small.sqlite")
    })
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = scratch!("report", "bad");
    let stderr = usage_error(&gaitlab(&dir, &["report", "nowhere.sqlite"]));
    assert!(stderr.contains("nowhere.sqlite does not exist"), "{stderr}");

    std::fs::write(
        dir.join("notes.txt"),
        "not a database, just text that is long enough to have a header",
    )
    .unwrap();
    let stderr = usage_error(&gaitlab(&dir, &["report", "notes.txt"]));
    assert!(stderr.contains("is not a gaitlab store"), "{stderr}");

    std::fs::write(dir.join("blocker"), "a file where a folder should be").unwrap();
    let store = store().display().to_string();
    let stderr =
        usage_error(&gaitlab(&dir, &["report", &store, "--out", "blocker/report", "--no-replay"]));
    assert!(stderr.contains("cannot write the report into blocker/report"), "{stderr}");

    std::fs::create_dir(dir.join("thesis")).unwrap();
    std::fs::write(dir.join("thesis/chapter.tex"), "keep me").unwrap();
    usage_error(&gaitlab(&dir, &["report", &store, "--out", "thesis", "--no-replay"]));
    assert_eq!(std::fs::read_to_string(dir.join("thesis/chapter.tex")).unwrap(), "keep me");

    let mut left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into())
        .collect();
    left.sort();
    assert_eq!(
        left,
        ["blocker", "notes.txt", "thesis"],
        "no report folder or staging folder is left"
    );
}

fn assert_figure(out: &Path, name: &str) {
    for extension in ["png", "svg"] {
        let file = out.join(format!("figures/{name}.{extension}"));
        assert!(std::fs::metadata(&file).is_ok_and(|m| m.len() > 2000), "{}", file.display());
    }
}

#[test]
fn a_report_of_an_exploration_has_its_figures_and_a_replay_per_front() {
    let store = store();
    let out = scratch!("report", "full").join("report");
    let stdout = succeeds(
        store.parent().unwrap(),
        &["report", &store.display().to_string(), "--out", &out.display().to_string()],
    );
    let fronts = fronts(store);
    assert!(!fronts.is_empty(), "the small exploration finds some front");
    assert!(stdout.contains(&format!("{} replays", fronts.len())), "{stdout}");
    for name in [
        "convergence-0-slope_0",
        "convergence-2-slope_4",
        "pareto-speed-torque",
        "pareto-pairs",
        "correlation",
    ] {
        assert_figure(&out, name);
    }
    assert!(
        !out.join("figures/adaptation-evaluation.png").exists(),
        "no adaptation before adapt-eval"
    );
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        html.contains("<dt>robot</dt><dd>darwin</dd>") && html.contains("<dt>seed</dt><dd>1</dd>"),
        "header"
    );
    assert!(html.contains("72 ("), "72 trials in the header");
    assert!(
        html.contains("No adaptation evaluation in this store (run `gaitlab adapt-eval`)."),
        "says what is missing"
    );
    for label in &fronts {
        assert!(
            html.contains(&format!("{label}: fastest solution of the front")),
            "a replay of the {label} front"
        );
    }
    assert!(!html.contains("differs from the stored"), "the replays are the stored trials");
    assert!(
        !html.contains("<section id=\"thesis\">") && !html.contains("href=\"#thesis\""),
        "no study made this store: no side-by-side section"
    );

    // Without replays: same figures, no replay data; the earlier report is replaced.
    succeeds(
        store.parent().unwrap(),
        &[
            "report",
            &store.display().to_string(),
            "--out",
            &out.display().to_string(),
            "--no-replay",
        ],
    );
    assert!(
        !std::fs::read_to_string(out.join("index.html"))
            .unwrap()
            .contains("id=\"gaitlab-replays\"")
    );
}

/// The numbers an SVG prints, in order.
fn svg_numbers(svg: &str) -> Vec<f64> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>')?.1.split_once("</text>")?.0.trim().parse().ok())
        .collect()
}

/// One CSV file of adapt-eval, as rows of named cells.
fn csv(path: &Path) -> Vec<HashMap<String, String>> {
    let content = std::fs::read_to_string(path).unwrap();
    let mut lines = content.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header.iter().map(|h| h.to_string()).zip(l.split(',').map(str::to_string)).collect()
        })
        .collect()
}

#[test]
fn a_report_of_an_adaptation_shows_what_adapt_eval_printed_and_replays_its_choices() {
    let store = adapted();
    // adapt-eval's tables, to compare with.
    let dir = evaluated().parent().unwrap().join("shown");
    let out = scratch!("report", "adaptation").join("report");
    let output = gaitlab(
        &dir,
        &["report", &store.display().to_string(), "--out", &out.display().to_string()],
    );
    let stdout = ok(&output);
    let stderr = text(&output.stderr);
    assert!(
        stderr.contains("shown are the evaluations with identification settings c_s=3,c_d=0.7,mode=thesis,features=v_mean+tau_mean+cop_distance; the store also holds some with c_s=2,c_d=0.7,mode=thesis,features=v_mean+tau_mean+cop_distance"),
        "{stderr}"
    );
    for name in ["sensitivity", "adaptation-identification", "adaptation-evaluation"] {
        assert_figure(&out, name);
    }

    // Identified vs real: one marker (in the points' colour) per unknown
    // slope and dataset, one grey line per sampled slope, each after its legend entry.
    let identification =
        std::fs::read_to_string(out.join("figures/adaptation-identification.svg")).unwrap();
    let points = identification.matches("fill=\"#3B528B\"").count();
    assert_eq!(points, 1 + UNKNOWN.len() * DATASETS.len(), "markers in {identification:.300}");
    let sampled: usize = DATASETS.iter().map(|(_, _, values)| values.len()).sum();
    assert_eq!(identification.matches("stroke=\"#C8C8C8\"").count(), 1 + sampled);
    for panel in ["slope, D_s", "slope, D_s reduced to 0, 4"] {
        assert!(identification.contains(&format!("\n{panel}\n")), "panel {panel}");
    }

    // Success rate and speed: a bar per approach, requirements and dataset
    // in each panel (and the background), each labelled with adapt-eval's value.
    let evaluation =
        std::fs::read_to_string(out.join("figures/adaptation-evaluation.svg")).unwrap();
    let cells = APPROACHES * REQUIREMENTS.len() * DATASETS.len();
    assert_eq!(evaluation.matches("<rect").count(), 1 + 2 * cells);
    let mut printed = svg_numbers(&evaluation);
    for (name, suffix, _) in DATASETS {
        let file = if name == "full" {
            "small.adapt-eval-summary.csv".to_string()
        } else {
            format!("small.adapt-eval-summary-{name}.csv")
        };
        let rows = csv(&dir.join(file));
        assert_eq!(rows.len(), cells / DATASETS.len());
        for row in rows {
            for column in ["success_percent", "v_mean_penalized_all"] {
                let expected: f64 = row[column].parse().unwrap();
                // Printed with three significant digits.
                let found =
                    printed.iter().position(|v| (v - expected).abs() <= 0.0051 * expected.abs());
                let found = found.unwrap_or_else(|| {
                    panic!("{column} {expected} of {row:?}{suffix} not in {printed:?}")
                });
                printed.remove(found);
            }
        }
    }

    // The identification's table: adapt-eval's identified slopes.
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let table =
        html.split("<section id=\"identification\">").nth(1).expect("an identification table");
    let shown = table.split("</table>").next().unwrap();
    for (name, _, _) in DATASETS {
        let file = if name == "full" {
            "small.adapt-eval-identification.csv".to_string()
        } else {
            format!("small.adapt-eval-identification-{name}.csv")
        };
        let panel = if name == "full" { "D_s" } else { "D_s reduced to 0, 4" };
        let rows = csv(&dir.join(file));
        assert_eq!(rows.len(), UNKNOWN.len());
        for row in rows {
            let [real, identified]: [f64; 2] =
                ["slope_real", "slope_identified"].map(|c| row[c].parse().unwrap());
            let line = format!("<tr><td>slope, {panel}</td><td>{real}</td><td>{identified}</td>");
            assert!(shown.contains(&line), "{line} in {shown}");
        }
    }

    // The Wilcoxon table: adapt-eval's p-values, per requirements and dataset.
    let table = html
        .split("<section id=\"wilcoxon\">")
        .nth(1)
        .expect("a Wilcoxon table")
        .split("</table>")
        .next()
        .unwrap();
    let shown: HashMap<(String, String, String), (String, String)> = table
        .split("<tr><td>")
        .skip(1)
        .map(|row| {
            let cells: Vec<String> = row
                .split("</td><td>")
                .map(|c| c.split("</td>").next().unwrap().to_string())
                .collect();
            (
                (cells[0].clone(), cells[1].clone(), cells[2].clone()),
                (cells[3].clone(), cells[4].clone()),
            )
        })
        .collect();
    let mut tests = 0;
    for (name, suffix, _) in DATASETS {
        let file = if name == "full" {
            "small.adapt-eval-wilcoxon.csv".to_string()
        } else {
            format!("small.adapt-eval-wilcoxon-{name}.csv")
        };
        for row in csv(&dir.join(file)) {
            let key = (
                format!("{}{suffix}", row["requirements"]),
                row["feature"].clone(),
                row["comparison"].clone(),
            );
            let (pairs, p) = shown.get(&key).unwrap_or_else(|| panic!("no row {key:?} in {table}"));
            assert_eq!(pairs, &row["pairs"], "{key:?}");
            match row["p_value"].as_str() {
                "" => assert_eq!(p, "undefined", "{key:?}"),
                expected => assert!(
                    (p.parse::<f64>().unwrap() - expected.parse::<f64>().unwrap()).abs() < 1e-3,
                    "{key:?}: {p} ≠ {expected}"
                ),
            }
            tests += 1;
        }
    }
    assert_eq!(shown.len(), tests, "no other test is shown");

    // Replays: each front's fastest walk, then the online adaptation's x*
    // and naive choice (one replay when they are the same solution).
    let fronts = fronts(store);
    let x_star = "adapt at slope=3 (balanced-slope): x*, solution ";
    assert!(html.contains(x_star), "x* is replayed");
    let naive_apart =
        html.contains("\"title\":\"adapt at slope=3 (balanced-slope): naive choice, solution ");
    let replays = fronts.len() + 1 + usize::from(naive_apart);
    assert!(
        naive_apart || html.contains("; adapt at slope=3 (balanced-slope): naive choice"),
        "the naive choice"
    );
    assert!(stdout.contains(&format!("{replays} replays")), "{stdout}");
    assert!(!html.contains("differs from the stored"), "the replays are the stored trials");
    assert!(
        !html.contains("adapt-eval at slope="),
        "adapt-eval's example only without an online adaptation"
    );
}

#[test]
fn without_an_online_adaptation_adapt_eval_s_middle_choices_are_replayed() {
    let dir = scratch!("report", "eval-only");
    std::fs::copy(evaluated(), dir.join("copy.sqlite")).unwrap();
    let stdout = succeeds(&dir, &["report", "copy.sqlite"]);
    let html = std::fs::read_to_string(dir.join("copy-report/index.html")).unwrap();
    // Of slope = 1, 3 the middle (lower) one, under the first requirements.
    let at = "adapt-eval at slope=1 (speed)";
    assert!(html.contains(&format!("\"title\":\"{at}: ID's choice, solution ")), "ID's choice");
    let naive_apart = html.contains(&format!("\"title\":\"{at}: naive choice, solution "));
    assert!(
        naive_apart || html.contains(&format!("; {at}: naive choice, solution ")),
        "the naive choice"
    );
    let replays = fronts(&dir.join("copy.sqlite")).len() + 1 + usize::from(naive_apart);
    assert!(stdout.contains(&format!("{replays} replays")), "{stdout}");
    assert!(!html.contains("adapt at slope="), "no online adaptation");
}

#[test]
fn an_operator_s_adaptation_is_replayed_in_simulation_without_a_mismatch_note() {
    let dir = scratch!("report", "operator");
    std::fs::copy(evaluated(), dir.join("copy.sqlite")).unwrap();
    // The robot walked x_id and x* (a JSON file of what was measured, for both).
    let measured: serde_json::Map<String, serde_json::Value> =
        features::catalog().iter().map(|f| (f.name.to_owned(), serde_json::json!(0.02))).collect();
    std::fs::write(
        dir.join("walked.json"),
        serde_json::json!({ "success": true, "features": measured }).to_string(),
    )
    .unwrap();
    let mut operator = std::process::Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .current_dir(&dir)
        .args([
            "adapt",
            "copy.sqlite",
            "--context",
            "slope=3",
            "--requirements",
            "speed",
            "--c-s",
            "3",
            "--manual",
        ])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(&mut operator.stdin.take().unwrap(), b"walked.json\nwalked.json\n")
        .unwrap();
    ok(&operator.wait_with_output().unwrap());
    succeeds(&dir, &["report", "copy.sqlite"]);
    let html = std::fs::read_to_string(dir.join("copy-report/index.html")).unwrap();
    let title = "adapt at slope=3 (speed, the robot's trials typed in by its operator; walked here in simulation): x*, solution ";
    assert!(html.contains(title), "x* is replayed, marked as the operator's");
    assert!(
        !html.contains("differs from the stored"),
        "the typed trial is not taken for a simulated one"
    );
}

#[test]
fn the_default_folder_is_beside_the_store() {
    let dir = scratch!("report", "default");
    std::fs::copy(store(), dir.join("copy.sqlite")).unwrap();
    succeeds(&dir, &["report", "copy.sqlite", "--no-replay"]);
    assert!(dir.join("copy-report/index.html").is_file());
}

#[test]
fn in_a_browser_the_page_has_no_console_errors_and_the_replay_draws_the_robot() {
    let Some((chromium, chromedriver)) = webdriver::installed() else {
        return testkit::missing(
            "chromium not installed (apt-get install -y --no-install-recommends chromium chromium-driver)",
        );
    };
    let dir = scratch!("report", "browser");
    let out = dir.join("report");
    let stdout = succeeds(&dir, &["report", &adapted().display().to_string(), "--out", "report"]);
    let replays: u64 = stdout
        .split(", ")
        .nth(1)
        .and_then(|s| s.split(' ').next()?.parse().ok())
        .expect("replay count");
    let browser =
        webdriver::Browser::start(&chromium, &chromedriver, &dir.join("profile"), (1280, 1000));
    browser.open(&format!("file://{}", out.join("index.html").display()));
    browser.wait_for("window.gaitlabReplay && document.readyState === 'complete'");
    let broken = browser.script(
        "return [...document.images].filter(i => !(i.complete && i.naturalWidth > 100)).length;",
    );
    assert_eq!(broken, 0, "every figure loads");
    let figures = browser.script("return document.images.length;");
    assert_eq!(figures, 9, "convergence ×3, fronts ×2, sensitivity, correlation, adaptation ×2");
    std::fs::write(dir.join("page-top.png"), browser.screenshot()).unwrap();
    browser.script("document.getElementById('adaptation').scrollIntoView();");
    std::fs::write(dir.join("page-adaptation.png"), browser.screenshot()).unwrap();

    // The last walk is the adaptation's: it too is drawn, well inside the view.
    browser.script(&format!(
        "document.getElementById('replay').scrollIntoView(); window.gaitlabReplay.choose({}); window.gaitlabReplay.seek(1.0);",
        replays - 1
    ));
    std::fs::write(dir.join("page-replay.png"), browser.screenshot()).unwrap();
    let stats = browser.script("return window.gaitlabReplay.stats();");
    assert_eq!(stats["replays"], replays, "{stats}");
    let shown = browser.script(
        "const s = document.getElementById('replay-select');
         return [s.options[s.selectedIndex].textContent, document.getElementById('replay-outcome').textContent];",
    );
    assert!(
        shown[0].as_str().unwrap().starts_with("adapt at slope=3 "),
        "the list shows the walk drawn: {shown}"
    );
    assert!(shown[1].as_str().unwrap().contains("on slope=3"), "{shown}");
    // darwin: ~20 boxes, capsules and cylinders, minus back faces.
    assert!(stats["drawnFaces"].as_u64().unwrap() > 200, "{stats}");
    let b: Vec<f64> = (0..4).map(|i| stats["robotBox"][i].as_f64().unwrap()).collect();
    let (w, h) = (stats["canvas"][0].as_f64().unwrap(), stats["canvas"][1].as_f64().unwrap());
    assert!(b[0] >= 0.0 && b[1] >= 0.0 && b[2] <= w && b[3] <= h, "the robot is in view: {stats}");
    assert!((b[3] - b[1]) > 0.3 * h, "the robot is big enough to see: {stats}");

    let errors: Vec<_> =
        browser.console().into_iter().filter(|(level, _)| level == "SEVERE").collect();
    assert!(errors.is_empty(), "console errors: {errors:?}");
    eprintln!("screenshots in {}", dir.display());
}
