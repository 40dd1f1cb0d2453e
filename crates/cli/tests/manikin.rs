//! Contexts of several variables end to end (thesis 8.5.5): a tiny
//! exploration of the manikin at four body sizes (height × mass), its D_s,
//! then `gaitlab adapt` at a size it never explored and `gaitlab adapt-eval`
//! over a grid of sizes.

mod common;

use common::{gaitlab, ok, text, usage_error};
use testkit::scratch;

/// Two heights × two masses, 8 × 3, 2-s trials: about 4 s on 2 cores.
const CONFIG: &str = r#"
robot = "manikin"
controller = "zmp"
objectives = ["v_mean", "tau_total", "fr_global", "traj_error_mean"]
seed = 1

[params]

[context]
points = [
    { height = 1.60, mass = 51.2 },
    { height = 1.60, mass = 76.8 },
    { height = 1.90, mass = 72.2 },
    { height = 1.90, mass = 108.3 },
]

[trial]
duration = 2.0
penalty = "fixed"

[nsga2]
population = 8
generations = 3
"#;

#[test]
fn a_store_of_heights_and_masses_adapts_and_is_evaluated() {
    let dir = scratch!("manikin-adapt");
    std::fs::write(dir.join("sizes.toml"), CONFIG).unwrap();
    ok(&gaitlab(&dir, &["explore", "sizes.toml", "--store", "sizes.sqlite", "--workers", "2"]));
    ok(&gaitlab(&dir, &["sensitivity", "sizes.sqlite", "--workers", "2"]));

    // One variable, or a list, where D_s needs one point of both: exit 2.
    for (context, fragment) in [
        ("height=1.75", "D_s varies `height` and `mass`; give --context height=VALUE,mass=VALUE"),
        ("height=1.75,mass=60,70", "2 contexts; give one value per variable"),
        ("height=1.75,mass=60,slope=2", "D_s varies `height` and `mass`"),
    ] {
        let stderr = usage_error(&gaitlab(
            &dir,
            &["adapt", "sizes.sqlite", "--context", context, "--requirements", "speed"],
        ));
        assert!(stderr.contains(fragment), "{context}: {stderr}");
    }
    let stderr = usage_error(&gaitlab(
        &dir,
        &[
            "adapt-eval",
            "sizes.sqlite",
            "--unknown",
            "height=1.75,mass=70",
            "--requirements",
            "speed",
            "--reduced",
            "1.6",
        ],
    ));
    assert!(stderr.contains("--reduced works on one context variable"), "{stderr}");

    let adapt = [
        "adapt",
        "sizes.sqlite",
        "--context",
        "height=1.75,mass=70",
        "--requirements",
        "speed",
        "--c-s",
        "2",
        "--json",
    ];
    let report: serde_json::Value = serde_json::from_str(&ok(&gaitlab(&dir, &adapt))).unwrap();
    assert_eq!(report["context"], serde_json::json!({ "height": 1.75, "mass": 70.0 }));
    let identified = &report["identified"]["context"];
    let sizes = [(1.6, 51.2), (1.6, 76.8), (1.9, 72.2), (1.9, 108.3)];
    let size = (identified["height"].as_f64().unwrap(), identified["mass"].as_f64().unwrap());
    assert!(sizes.contains(&size), "θ_id {identified} is an explored size");
    assert_eq!(report["dataset"]["contexts"].as_array().unwrap().len(), 4);

    // adapt-eval over a grid of 3 heights × 2 masses: every approach at each.
    let args = [
        "adapt-eval",
        "sizes.sqlite",
        "--unknown",
        "height=1.6:1.9:0.15,mass=60,90",
        "--requirements",
        "speed",
        "--oracle",
        "--c-s",
        "2",
    ];
    let output = gaitlab(&dir, &args);
    let stdout = ok(&output);
    assert!(text(&output.stderr).contains("6 unknown values × 1 requirements × 7 approaches"));
    let identification =
        std::fs::read_to_string(dir.join("sizes.adapt-eval-identification.csv")).unwrap();
    let mut lines = identification.lines();
    assert!(
        lines.next().unwrap().starts_with(
            "height_real,mass_real,height_identified,mass_identified,height_error,mass_error,x_id,"
        ),
        "{identification}"
    );
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').take(6).map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 6);
    for row in &rows {
        assert!(sizes.contains(&(row[2], row[3])), "θ_id {row:?} is an explored size");
        assert!(
            (row[4] - (row[2] - row[0])).abs() < 1e-9 && (row[5] - (row[3] - row[1])).abs() < 1e-9
        );
    }
    let errors =
        std::fs::read_to_string(dir.join("sizes.adapt-eval-identification-error.csv")).unwrap();
    assert!(errors.starts_with(
        "method,unknowns,height_mean_abs_error,height_max_abs_error,mass_mean_abs_error,mass_max_abs_error"
    ), "{errors}");
    assert!(errors.lines().nth(1).unwrap().starts_with("id,6,"), "{errors}");
    // No curve of θ for points: between chose as ID, and says why.
    assert!(stdout.contains("the contexts are points of several variables"), "{stdout}");
    let summary = std::fs::read_to_string(dir.join("sizes.adapt-eval-summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 1 + 7, "{summary}");
    // The decisions keep their points: read back by the report and the export.
    let export = ok(&gaitlab(&dir, &["export", "sizes.sqlite", "--table", "adaptation"]));
    let id_row = export.lines().find(|l| l.contains(",speed,id,")).unwrap();
    assert!(id_row.contains(",\"(1."), "θ of an ID decision as a point: {id_row}");
    let out = dir.join("report");
    let report = gaitlab(&dir, &["report", "sizes.sqlite", "--out", out.to_str().unwrap()]);
    ok(&report);
    assert!(
        text(&report.stderr)
            .contains("no identification figure: the contexts are points of 2 variables"),
        "{}",
        text(&report.stderr)
    );
}
