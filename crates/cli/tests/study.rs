//! `gaitlab study` (issue 15): darwin-slopes at the tiny scale end to end,
//! each of our tables beside the thesis's published one; a rerun resumes
//! every stage (the store unchanged) and writes the same tables; unknown studies
//! and scales are refused. About a minute on 2 cores.

mod common;

use common::{gaitlab, ok, usage_error};
use testkit::{dump, root, scratch};

const TABLES: [&str; 8] = ["5.17", "5.18", "5.19", "5.20", "5.21", "7.3", "7.4", "7.5"];

/// The rows of a side-by-side CSV whose first cells are `key` and `source`.
fn row(csv: &str, key: &[&str], source: &str) -> Vec<String> {
    csv.lines()
        .map(|line| line.split(',').map(String::from).collect::<Vec<_>>())
        .find(|cells| {
            cells.len() > key.len() && cells[..key.len()] == *key && cells[key.len()] == source
        })
        .unwrap_or_else(|| panic!("no row {key:?} {source} in\n{csv}"))
}

#[test]
fn darwin_slopes_at_the_tiny_scale_sets_our_tables_beside_the_thesis_s() {
    let dir = scratch!("study", "darwin-slopes");
    let store = dir.join("tiny.sqlite");
    let args = ["study", "darwin-slopes", "--scale", "tiny", "--store", store.to_str().unwrap()];
    let stdout = ok(&gaitlab(&root(), &args));
    let csv = |id: &str| std::fs::read_to_string(dir.join(format!("tiny.study-{id}.csv"))).unwrap();
    for id in TABLES {
        assert!(stdout.contains(&format!("Thesis Table {id} (")), "{id} not printed:\n{stdout}");
    }
    // Table 5.17: each front's size is the exploration's (its fronts keep
    // v_mean ≥ 0.0075 m/s only), beside the thesis's.
    let fronts = csv("5.17");
    for slope in ["0", "2", "4"] {
        let explored = stdout
            .lines()
            .find_map(|l| l.strip_prefix(&format!("slope={slope}: ")))
            .and_then(|rest| rest.split("front of ").nth(1)?.split(',').next())
            .unwrap_or_else(|| panic!("no exploration line of slope {slope}:\n{stdout}"));
        assert_eq!(row(&fronts, &[&format!("slope={slope}")], "gaitlab")[4], explored);
    }
    assert_eq!(row(&fronts, &["slope=0"], "thesis")[2..], ["0.1538", "5.79", "97"]);
    // Table 5.18, the slope-0 front on slope 0: ours, the thesis's 90.4, the difference.
    let rates = csv("5.18");
    assert!(rates.starts_with("front,source,slope=0,slope=2,slope=4,average\n"), "{rates}");
    let ours: f64 = row(&rates, &["slope=0"], "gaitlab")[2].parse().unwrap();
    assert_eq!(row(&rates, &["slope=0"], "thesis")[2], "90.4");
    let difference: f64 = row(&rates, &["slope=0"], "difference")[2].parse().unwrap();
    assert!((difference - (ours - 90.4)).abs() < 1e-9, "{ours} {difference}");
    // Table 7.5: every approach under both requirements, the thesis's rates beside ours.
    let summary = csv("7.5");
    for requirements in ["speed", "balanced-slope"] {
        for approach in ["id", "random", "naive"] {
            let ours = row(&summary, &[requirements, approach], "gaitlab");
            assert!(ours[3].parse::<f64>().is_ok(), "{ours:?}");
            row(&summary, &[requirements, approach], "thesis");
        }
    }
    assert_eq!(row(&summary, &["balanced-slope", "id"], "thesis")[3..5], ["44.0", "100.0"]);
    let wilcoxon = csv("7.4");
    assert_eq!(
        row(&wilcoxon, &["speed", "tau_mean", "ID vs naive"], "thesis")[4..],
        ["228.0", "52.0", "0.0072"]
    );

    let stored = dump(&store);
    let before: Vec<String> = TABLES.iter().map(|id| csv(id)).collect();
    ok(&gaitlab(&root(), &args));
    assert!(dump(&store) == stored, "the rerun changed the store");
    let after: Vec<String> = TABLES.iter().map(|id| csv(id)).collect();
    assert_eq!(before, after);
}

#[test]
fn unknown_studies_and_scales_are_refused_with_the_allowed_ones() {
    let dir = scratch!("study", "refused");
    let store = dir.join("s.sqlite");
    let store = store.to_str().unwrap();
    let stderr = usage_error(&gaitlab(&root(), &["study", "darwin", "--store", store]));
    assert!(
        stderr.contains("unknown study \"darwin\"; allowed: darwin-slopes, icub-friction"),
        "{stderr}"
    );
    let stderr = usage_error(&gaitlab(
        &root(),
        &["study", "darwin-slopes", "--scale", "huge", "--store", store],
    ));
    assert!(
        stderr.contains("--scale huge: unknown scale; allowed: tiny, small, medium, thesis"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing is written");
}
