//! `gaitlab study` (issue 15): darwin-slopes (on ramps) at the tiny scale end to end,
//! each of our tables beside the thesis's published one, and `gaitlab report`
//! of its store showing the same tables; a rerun resumes every stage (the
//! store unchanged) and writes the same tables; unknown studies and scales
//! are refused. About a minute on 2 cores.

mod common;

use common::{gaitlab, ok, usage_error};
use testkit::{dump, root, scratch};

const TABLES: [&str; 8] = ["5.17", "5.18", "5.19", "5.20", "5.21", "7.3", "7.4", "7.5"];

/// A CSV line's cells (a quoted cell may hold commas: `"height=1.6,mass=51.2"`).
fn cells(line: &str) -> Vec<String> {
    let (mut cells, mut cell, mut quoted) = (Vec::new(), String::new(), false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => cells.push(std::mem::take(&mut cell)),
            c => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

/// The rows of a side-by-side CSV whose first cells are `key` and `source`.
fn row(csv: &str, key: &[&str], source: &str) -> Vec<String> {
    csv.lines()
        .map(cells)
        .find(|cells| {
            cells.len() > key.len() && cells[..key.len()] == *key && cells[key.len()] == source
        })
        .unwrap_or_else(|| panic!("no row {key:?} {source} in\n{csv}"))
}

/// The cells of the markdown table printed under `Thesis Table ID (`.
fn printed_cells(stdout: &str, id: &str) -> Vec<Vec<String>> {
    let (_, after) = stdout
        .split_once(&format!("Thesis Table {id} ("))
        .unwrap_or_else(|| panic!("{id} not printed:\n{stdout}"));
    after
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .filter(|l| !l.contains("---"))
        .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().to_owned()).collect())
        .collect()
}

/// The cells of the report's table `study-ID` (header first).
fn html_cells(html: &str, id: &str) -> Vec<Vec<String>> {
    let (_, after) = html
        .split_once(&format!("<table id=\"study-{id}\">"))
        .unwrap_or_else(|| panic!("no table study-{id} in the report"));
    let table = after.split("</table>").next().unwrap();
    let unescape = |c: &str| c.replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&");
    table
        .split("<tr>")
        .skip(1)
        .map(|row| {
            // `<td>a</td><td>b</td>`: each cell's text follows its last `>`.
            let row = row.split("</tr>").next().unwrap();
            let mut cells: Vec<String> = row
                .split("</t")
                .filter_map(|c| c.rsplit_once('>'))
                .map(|(_, t)| unescape(t))
                .collect();
            cells.pop(); // what follows the last cell's `</td>`
            cells
        })
        .collect()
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
            .find_map(|l| l.strip_prefix(&format!("ramp={slope}: ")))
            .and_then(|rest| rest.split("front of ").nth(1)?.split(',').next())
            .unwrap_or_else(|| panic!("no exploration line of ramp {slope}:\n{stdout}"));
        assert_eq!(row(&fronts, &[&format!("ramp={slope}")], "gaitlab")[4], explored);
    }
    assert_eq!(row(&fronts, &["ramp=0"], "thesis")[2..], ["0.1538", "5.79", "97"]);
    // Table 5.18, the ramp-0 front on ramp 0: ours, the thesis's 90.4, the difference.
    let rates = csv("5.18");
    assert!(rates.starts_with("front,source,ramp=0,ramp=2,ramp=4,average\n"), "{rates}");
    let ours: f64 = row(&rates, &["ramp=0"], "gaitlab")[2].parse().unwrap();
    assert_eq!(row(&rates, &["ramp=0"], "thesis")[2], "90.4");
    let difference: f64 = row(&rates, &["ramp=0"], "difference")[2].parse().unwrap();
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

    // The report of the store: the same side-by-side tables, cell for cell.
    let out = dir.join("report");
    let out_text = out.to_str().unwrap();
    ok(&gaitlab(&root(), &["report", store.to_str().unwrap(), "--no-replay", "--out", out_text]));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("gaitlab study darwin-slopes --scale tiny"), "no study section");
    for id in TABLES {
        let cells = html_cells(&html, id);
        assert!(cells.len() > 1 && cells[1].len() > 2, "Table {id}: {cells:?}");
        assert_eq!(cells, printed_cells(&stdout, id), "Table {id}");
    }

    let stored = dump(&store);
    let before: Vec<String> = TABLES.iter().map(|id| csv(id)).collect();
    ok(&gaitlab(&root(), &args));
    assert!(dump(&store) == stored, "the rerun changed the store");
    let after: Vec<String> = TABLES.iter().map(|id| csv(id)).collect();
    assert_eq!(before, after);
}

/// manikin-sizes at the tiny scale: points of two variables (height × mass),
/// explore → sensitivity, Table 5.25 beside ours, in the printout and the
/// report. About 10 s on 2 cores.
#[test]
fn manikin_sizes_at_the_tiny_scale_compares_its_fronts_on_two_variables() {
    let dir = scratch!("study", "manikin-sizes");
    let store = dir.join("tiny.sqlite");
    let args = ["study", "manikin-sizes", "--scale", "tiny", "--store", store.to_str().unwrap()];
    let stdout = ok(&gaitlab(&root(), &args));
    let csv = |name: &str| std::fs::read_to_string(dir.join(format!("tiny.{name}.csv"))).unwrap();
    let fronts = csv("study-5.25");
    assert!(
        fronts.starts_with(
            "context,source,v_mean_max,tau_total_min,fr_global_min,traj_error_mean_min,tau_total_at_v_mean_max,size\n"
        ),
        "{fronts}"
    );
    for (size, thesis) in [("height=1.6,mass=51.2", "70"), ("height=1.9,mass=108.3", "125")] {
        let explored = stdout
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{size}: ")))
            .and_then(|rest| rest.split("front of ").nth(1)?.split(',').next())
            .unwrap_or_else(|| panic!("no exploration line of {size}:\n{stdout}"));
        assert_eq!(row(&fronts, &[size], "gaitlab")[7], explored);
        assert_eq!(row(&fronts, &[size], "thesis")[7], thesis);
    }
    assert_eq!(row(&fronts, &["height=1.9,mass=108.3"], "thesis")[2], "0.5955");
    // Sensitivity over both sizes; no adaptation (one variable only).
    let rates = csv("sensitivity-success-rate");
    let header = cells(rates.lines().next().unwrap());
    assert_eq!(
        header,
        ["front", "solutions", "height=1.6,mass=51.2", "height=1.9,mass=108.3", "average"]
    );
    assert!(!stdout.contains("adapt-eval"), "{stdout}");

    let out = dir.join("report");
    ok(&gaitlab(
        &root(),
        &["report", store.to_str().unwrap(), "--no-replay", "--out", out.to_str().unwrap()],
    ));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert_eq!(html_cells(&html, "5.25"), printed_cells(&stdout, "5.25"));
}

/// darwin-stage1 at the tiny scale: stage 1 → correlate → stage 2 on the
/// proposed config (its own store) → sensitivity; Tables 5.13–5.15 beside
/// stage 1's correlation, 5.17–5.21 beside stage 2's tables, and each
/// store's report with its own; a rerun changes neither store. About 30 s
/// on 2 cores.
#[test]
fn darwin_stage1_correlates_then_explores_the_proposed_config_in_stage_2() {
    let dir = scratch!("study", "darwin-stage1");
    let (first, second) = (dir.join("tiny.sqlite"), dir.join("tiny-stage2.sqlite"));
    let args = ["study", "darwin-stage1", "--scale", "tiny", "--store", first.to_str().unwrap()];
    let stdout = ok(&gaitlab(&root(), &args));
    let csv = |name: &str| std::fs::read_to_string(dir.join(format!("{name}.csv"))).unwrap();
    // Stage 2 tunes the 7 parameters stage 1's correlation kept, on ramps 0 and 2.
    let kept: Vec<String> = csv("tiny.correlation-choice")
        .lines()
        .skip(1)
        .map(cells)
        .filter(|c| c[6] == "yes")
        .map(|c| c[0].clone())
        .collect();
    assert_eq!(kept.len(), 7, "{kept:?}");
    let config = std::fs::read_to_string(dir.join("tiny-stage2.config.toml")).unwrap();
    let tune = config.lines().find(|l| l.starts_with("tune = [")).expect("a tune list");
    assert_eq!(tune.matches(',').count(), 6, "{tune}");
    assert!(kept.iter().all(|k| tune.contains(&format!("{k:?}"))), "{kept:?} vs {tune}");
    assert!(
        config.contains("objectives = [\"v_mean\", \"tau_mean\", \"traj_mse\", \"cop_distance\"]")
    );
    for id in ["5.13", "5.14", "5.15", "5.17", "5.18", "5.19", "5.20", "5.21"] {
        assert!(stdout.contains(&format!("Thesis Table {id} (")), "{id} not printed:\n{stdout}");
    }
    let correlation = csv("tiny.study-5.13");
    assert_eq!(
        row(&correlation, &["o_hip_yaw"], "thesis")[2..],
        ["25.8", "0.1949", "0.4815", "-0.6519", "0.3576", "-0.3917", "-0.36", "-0.6466"]
    );
    let ours: f64 = row(&correlation, &["o_hip_yaw"], "gaitlab")[5].parse().unwrap();
    let difference: f64 = row(&correlation, &["o_hip_yaw"], "difference")[5].parse().unwrap();
    assert!((difference - (ours + 0.6519)).abs() < 1e-9, "{ours} {difference}");
    let rates = csv("tiny.study-5.18");
    assert!(rates.starts_with("front,source,ramp=0,ramp=2,average\n"), "{rates}");
    assert_eq!(row(&rates, &["ramp=2"], "thesis")[2..], ["94.3", "94.3", "46.3"]);

    // Each store's report shows its stage's tables, as printed.
    for (store, ids) in [(&first, &["5.13", "5.15"][..]), (&second, &["5.17", "5.18"][..])] {
        let out = dir.join(format!("{}-report", store.file_stem().unwrap().to_string_lossy()));
        ok(&gaitlab(
            &root(),
            &["report", store.to_str().unwrap(), "--no-replay", "--out", out.to_str().unwrap()],
        ));
        let html = std::fs::read_to_string(out.join("index.html")).unwrap();
        for id in ids {
            assert_eq!(html_cells(&html, id), printed_cells(&stdout, id), "Table {id}");
        }
        let other = if ids[0] == "5.13" { "5.17" } else { "5.13" };
        assert!(!html.contains(&format!("id=\"study-{other}\"")), "{other} in {}", store.display());
    }

    let stored = [dump(&first), dump(&second)];
    ok(&gaitlab(&root(), &args));
    assert!([dump(&first), dump(&second)] == stored, "the rerun changed a store");
}

#[test]
fn unknown_studies_and_scales_are_refused_with_the_allowed_ones() {
    let dir = scratch!("study", "refused");
    let store = dir.join("s.sqlite");
    let store = store.to_str().unwrap();
    let stderr = usage_error(&gaitlab(&root(), &["study", "darwin", "--store", store]));
    assert!(
        stderr.contains(
            "unknown study \"darwin\"; allowed: darwin-slopes, icub-friction, manikin-sizes, darwin-stage1"
        ),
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
