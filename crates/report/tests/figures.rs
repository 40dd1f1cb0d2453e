//! Every figure from hand-made data, including the awkward cases: empty
//! fronts, one context, every trial failed, 2 / 3 / 4 objectives.

mod common;

use common::*;

fn names(written: &report::Written) -> Vec<&str> {
    written.figures.iter().map(String::as_str).collect()
}

fn index(out: &std::path::Path) -> String {
    std::fs::read_to_string(out.join("index.html")).unwrap()
}

#[test]
fn a_full_study_draws_every_figure_as_png_and_svg_and_embeds_them() {
    let out = scratch!("full").join("report");
    let written = report::write(&full(), &out).unwrap();
    assert_eq!(
        names(&written),
        [
            "convergence-0-slope_0",
            "convergence-1-slope_2",
            "convergence-2-slope_4",
            "pareto-speed-torque",
            "pareto-pairs",
            "sensitivity",
            "correlation",
            "adaptation-identification",
            "adaptation-evaluation",
        ]
    );
    for name in &written.figures {
        assert!(is_png(&out.join(format!("figures/{name}.png"))), "{name}.png");
        assert!(is_svg(&out.join(format!("figures/{name}.svg"))), "{name}.svg");
    }
    let html = index(&out);
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), written.figures.len());
    let totals = full().run.totals;
    assert!(
        html.contains(&format!("{} ({} successful", totals.trials, totals.successes)),
        "trial totals"
    );
    for fragment in [
        "<title>gaitlab report: hand-made.sqlite</title>",
        "# &lt;not html&gt;", // the config, escaped
        "id=\"replay-canvas\"",
        "id=\"gaitlab-replays\"",
        "Wilcoxon signed-rank tests",
        "<th>variable, dataset</th>",
        "<tr><td>friction, D_s</td>",
        "<td>ID vs random</td><td>20</td><td>4.0e-4</td><td>yes</td>",
        "<td>undefined</td><td>no</td>",
        "a note for the reader",
        "<a href=\"#thesis\">Beside the thesis</a>",
        "<tr><td>slope=0</td><td>difference</td><td>-10.4</td><td>45.6</td></tr>",
    ] {
        assert!(html.contains(fragment), "index.html lacks {fragment:?}");
    }
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "nothing is fetched from the network"
    );
}

#[test]
fn two_objectives_give_one_front_plot_and_four_give_six_projections() {
    let out = scratch!("two").join("report");
    let written = report::write(&study(2, 2, 3, false), &out).unwrap();
    assert!(names(&written).contains(&"pareto-speed-torque"));
    assert!(
        !names(&written).contains(&"pareto-pairs"),
        "two objectives: the one plot is the whole front"
    );

    let out = scratch!("four").join("report");
    let written = report::write(&study(4, 2, 3, false), &out).unwrap();
    assert!(names(&written).contains(&"pareto-pairs"));
    assert!(is_png(&out.join("figures/pareto-pairs.png")));
    let svg = std::fs::read_to_string(out.join("figures/pareto-pairs.svg")).unwrap();
    for pair in ["tau_mean vs v_mean", "fr_global vs cop_distance", "fr_global vs v_mean"] {
        assert!(svg.contains(pair), "panel {pair}");
    }
}

#[test]
fn one_context_still_draws_convergence_fronts_and_one_cell_heat_maps() {
    let mut report = study(3, 1, 1, false);
    report.sensitivity = Some(sensitivity(1));
    let out = scratch!("one").join("report");
    let written = report::write(&report, &out).unwrap();
    assert_eq!(
        names(&written),
        ["convergence-0-slope_0", "pareto-speed-torque", "pareto-pairs", "sensitivity"]
    );
    assert!(is_png(&out.join("figures/sensitivity.png")));
}

#[test]
fn when_every_trial_failed_convergence_shows_failures_and_fronts_explain_their_absence() {
    let out = scratch!("failed").join("report");
    let written = report::write(&study(3, 2, 4, true), &out).unwrap();
    assert_eq!(names(&written), ["convergence-0-slope_0", "convergence-1-slope_2"]);
    let svg = std::fs::read_to_string(out.join("figures/convergence-0-slope_0.svg")).unwrap();
    assert!(svg.contains("no successful trial in any generation"));
    assert!(svg.contains("failed trials"));
    let html = index(&out);
    assert!(html.contains("No context has a stored front yet"));
    assert!(html.contains("No walk to replay"));
    assert!(!html.contains("id=\"gaitlab-replays\""), "no replay script without replays");
}

#[test]
fn an_empty_store_gives_a_page_that_says_so() {
    let out = scratch!("empty").join("report");
    let written = report::write(&report::Report::default(), &out).unwrap();
    assert!(written.figures.is_empty());
    let html = index(&out);
    for absent in [
        "This store holds no context yet",
        "No generation is stored yet",
        "No sensitivity analysis",
        "No adaptation",
    ] {
        assert!(html.contains(absent), "{absent}");
    }
}

#[test]
fn missing_values_are_dashes_and_cells_print_their_values() {
    let out = scratch!("cells").join("report");
    let mut report = study(2, 3, 2, false);
    let mut sensitivity = sensitivity(3);
    sensitivity.best_speed[0][2] = None;
    report.sensitivity = Some(sensitivity);
    report.correlation = Some(correlation());
    report::write(&report, &out).unwrap();
    let svg = std::fs::read_to_string(out.join("figures/sensitivity.svg")).unwrap();
    assert!(svg.contains("\n100%\n") && svg.contains("\n–\n"), "printed cells");
    let svg = std::fs::read_to_string(out.join("figures/correlation.svg")).unwrap();
    assert!(svg.contains("★ period") && !svg.contains("★ k_coupling"), "chosen parameters starred");
}

#[test]
fn the_same_report_gives_the_same_bytes() {
    let dir = scratch!("deterministic");
    report::write(&full(), &dir.join("a")).unwrap();
    report::write(&full(), &dir.join("b")).unwrap();
    assert_eq!(
        std::fs::read(dir.join("a/index.html")).unwrap(),
        std::fs::read(dir.join("b/index.html")).unwrap()
    );
    for name in ["pareto-pairs.png", "sensitivity.svg"] {
        assert_eq!(
            std::fs::read(dir.join("a/figures").join(name)).unwrap(),
            std::fs::read(dir.join("b/figures").join(name)).unwrap()
        );
    }
}
