//! Hand-made reports for the tests: a small study with every section, and
//! knobs for the edge cases (objective count, contexts, failures).

#![allow(dead_code)]

use std::path::Path;

use report::*;

pub use testkit::scratch;

const FEATURES: [(&str, &str, bool); 4] = [
    ("v_mean", "m/s", true),
    ("tau_mean", "N²·m²", false),
    ("cop_distance", "m", false),
    ("fr_global", "1", false),
];

pub fn objectives(n: usize) -> Vec<Objective> {
    FEATURES[..n]
        .iter()
        .map(|&(f, u, m)| Objective { feature: f.into(), unit: u.into(), maximize: m })
        .collect()
}

/// A deterministic pseudo-random number in [0, 1) from integers.
pub fn noise(a: usize, b: usize) -> f64 {
    let mut x = (a as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (b as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    x ^= x >> 29;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 32;
    (x % 10_000) as f64 / 10_000.0
}

/// `contexts` contexts × `generations` generations of 16 trials; with
/// `all_failed` no trial succeeds (no statistics, no fronts).
pub fn study(n_objectives: usize, contexts: usize, generations: usize, all_failed: bool) -> Report {
    let objectives = objectives(n_objectives);
    let labels: Vec<String> = (0..contexts).map(|c| format!("slope={}", 2 * c)).collect();
    let convergence: Vec<ContextConvergence> = labels
        .iter()
        .enumerate()
        .map(|(c, label)| ContextConvergence {
            label: label.clone(),
            generations: (0..generations)
                .map(|g| {
                    let failures =
                        if all_failed { 16 } else { 12usize.saturating_sub(2 * g).max(1) + c };
                    let objectives = objectives
                        .iter()
                        .enumerate()
                        .map(|(k, o)| {
                            (!all_failed).then(|| {
                                let progress = g as f64 / generations.max(1) as f64;
                                let centre = if o.maximize {
                                    0.05 + 0.1 * progress
                                } else {
                                    5.0 - 2.0 * progress + k as f64
                                };
                                let spread = 0.3 * centre.abs() * (1.0 - 0.5 * progress);
                                Spread {
                                    min: centre - spread,
                                    mean: centre + 0.1 * spread * noise(g, k),
                                    max: centre + spread,
                                }
                            })
                        })
                        .collect();
                    Generation { generation: g, trials: 16, failures: failures.min(16), objectives }
                })
                .collect(),
        })
        .collect();
    let fronts = labels
        .iter()
        .enumerate()
        .map(|(c, label)| Front {
            label: label.clone(),
            points: if all_failed {
                Vec::new()
            } else {
                (0..8)
                    .map(|i| {
                        let t = i as f64 / 7.0;
                        objectives
                            .iter()
                            .enumerate()
                            .map(|(k, o)| {
                                Some(if o.maximize {
                                    0.04 + 0.12 * t - 0.01 * c as f64
                                } else {
                                    2.0 + 3.0 * t * t + k as f64 * noise(i, k)
                                })
                            })
                            .collect()
                    })
                    .collect()
            },
        })
        .collect();
    let trials = contexts * generations * 16;
    let failures: usize =
        convergence.iter().flat_map(|c| c.generations.iter().map(|g| g.failures)).sum();
    Report {
        run: RunInfo {
            title: "hand-made.sqlite".into(),
            config_path: "configs/hand-made.toml".into(),
            config_text: "robot = \"darwin\"\n# <not html>\nseed = 7\n".into(),
            seed: 7,
            program_version: "0.1.0".into(),
            robot: "darwin".into(),
            controller: "cpg".into(),
            started_at: Some("2026-12-13T10:00:00.000Z".into()),
            finished_at: None,
            totals: Totals {
                trials,
                successes: trials - failures,
                simulated_s: trials as f64 * 3.5,
                wall_s: 21.0,
                trial_cpu_s: 40.0,
            },
        },
        objectives,
        convergence,
        fronts,
        ..Report::default()
    }
}

pub fn sensitivity(contexts: usize) -> Sensitivity {
    let labels: Vec<String> = (0..contexts).map(|c| format!("slope={}", 2 * c)).collect();
    let matrix = |f: &dyn Fn(usize, usize) -> Option<f64>| -> Vec<Vec<Option<f64>>> {
        (0..contexts).map(|r| (0..contexts).map(|c| f(r, c)).collect()).collect()
    };
    let rate = |r: usize, c: usize| if c > r + 1 { 0.0 } else { 1.0 - 0.2 * c.abs_diff(r) as f64 };
    Sensitivity {
        front_contexts: labels.clone(),
        tested_contexts: labels,
        success_rate: matrix(&|r, c| Some(rate(r, c))),
        successes: matrix(&|r, c| Some((8.0 * rate(r, c)).round())),
        best_speed: matrix(&|r, c| (rate(r, c) > 0.0).then_some(0.15 - 0.02 * c as f64)),
        speed: objectives(1)[0].clone(),
        best_torque: matrix(&|r, c| {
            (rate(r, c) > 0.0).then_some(3.0 + c as f64 * 0.5 + r as f64 * 0.1)
        }),
        torque: objectives(2)[1].clone(),
    }
}

pub fn correlation() -> Correlation {
    let parameters: Vec<String> =
        ["period", "a_flexion_ankle_k", "a_yield_knee", "o_hip_pitch", "k_coupling"]
            .map(String::from)
            .into();
    let columns: Vec<String> =
        ["v_mean", "tau_mean", "cop_distance", "success"].map(String::from).into();
    let values = (0..parameters.len())
        .map(|p| {
            (0..columns.len())
                .map(|c| if p == 4 && c == 2 { None } else { Some(2.0 * noise(p, c) - 1.0) })
                .collect()
        })
        .collect();
    Correlation {
        method: "Spearman".into(),
        basis: "Over 288 trials.".into(),
        parameters,
        columns,
        values,
        chosen: vec![true, false, true, true, false],
    }
}

pub fn adaptation() -> Adaptation {
    let sampled = vec![0.2, 0.5, 1.0, 1.5];
    let points = (0..20)
        .map(|i| {
            let real = 0.15 + 1.4 * noise(i, 1);
            let nearest = *sampled
                .iter()
                .min_by(|a: &&f64, b: &&f64| (*a - real).abs().total_cmp(&(*b - real).abs()))
                .unwrap();
            (real, if i % 7 == 3 { 1.5 } else { nearest })
        })
        .collect();
    let mut evaluation = Vec::new();
    let mut tests = Vec::new();
    for (p, preset) in ["speed", "torque", "balanced"].iter().enumerate() {
        for (a, approach) in ["ID", "random", "naive"].iter().enumerate() {
            evaluation.push(EvaluationCell {
                approach: approach.to_string(),
                preset: preset.to_string(),
                trials: 20,
                success_rate: Some(0.9 - 0.25 * a as f64 + 0.02 * p as f64),
                mean_speed: Some(0.12 - 0.07 * a as f64),
            });
        }
        for second in ["random", "naive"] {
            tests.push(WilcoxonTest {
                preset: preset.to_string(),
                measure: "v_mean".into(),
                first: "ID".into(),
                second: second.into(),
                pairs: 20,
                p_value: Some(0.0004 * (p + 1) as f64),
            });
        }
    }
    tests.push(WilcoxonTest {
        preset: "speed".into(),
        measure: "success".into(),
        first: "ID".into(),
        second: "naive".into(),
        pairs: 20,
        p_value: None,
    });
    Adaptation {
        basis: "20 unknown friction values.".into(),
        identification: vec![IdentifiedVariable {
            name: "friction".into(),
            unit: "1".into(),
            dataset: "D_s".into(),
            sampled,
            points,
        }],
        evaluation,
        tests,
        speed_unit: "m/s".into(),
    }
}

/// A crude walker: a torso box, capsule legs swinging, moving along +x.
pub fn replay(title: &str) -> Replay {
    let geom = |body, shape, size: [f64; 3], pos: [f64; 3], rgba| ReplayGeom {
        body,
        shape,
        size,
        pos,
        quat: [1.0, 0.0, 0.0, 0.0],
        rgba,
    };
    let geoms = vec![
        geom(None, ReplayShape::Plane, [0.0, 0.0, 0.05], [0.0; 3], [0.35, 0.45, 0.5, 1.0]),
        geom(
            Some(0),
            ReplayShape::Box,
            [0.045, 0.06, 0.058],
            [0.0, 0.0, -0.03],
            [0.85, 0.85, 0.88, 1.0],
        ),
        geom(
            Some(0),
            ReplayShape::Sphere,
            [0.04, 0.0, 0.0],
            [0.0, 0.0, 0.07],
            [0.15, 0.15, 0.15, 1.0],
        ),
        geom(
            Some(1),
            ReplayShape::Capsule,
            [0.019, 0.09, 0.0],
            [0.0, 0.0, -0.09],
            [0.85, 0.85, 0.88, 1.0],
        ),
        geom(
            Some(2),
            ReplayShape::Capsule,
            [0.019, 0.09, 0.0],
            [0.0, 0.0, -0.09],
            [0.85, 0.85, 0.88, 1.0],
        ),
        geom(
            Some(1),
            ReplayShape::Box,
            [0.05, 0.033, 0.004],
            [0.0, 0.0, -0.2],
            [0.25, 0.25, 0.3, 1.0],
        ),
        geom(
            Some(2),
            ReplayShape::Cylinder,
            [0.03, 0.01, 0.0],
            [0.0, 0.0, -0.2],
            [0.25, 0.25, 0.3, 1.0],
        ),
        geom(
            Some(0),
            ReplayShape::Ellipsoid,
            [0.02, 0.03, 0.01],
            [0.05, 0.0, 0.0],
            [0.1, 0.3, 0.9, 1.0],
        ),
    ];
    let frames = 60;
    let times: Vec<f64> = (0..frames).map(|i| i as f64 * 0.032).collect();
    let poses = times
        .iter()
        .map(|&t| {
            let x = 0.15 * t;
            let swing = 0.3 * (2.0 * std::f64::consts::PI * t).sin();
            // A rotation about y by `a`: (cos a/2, 0, sin a/2, 0).
            let leg = |a: f64, y: f64| [x, y, 0.22, (a / 2.0).cos(), 0.0, (a / 2.0).sin(), 0.0];
            vec![[x, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0], leg(swing, 0.04), leg(-swing, -0.04)]
        })
        .collect();
    Replay {
        title: title.into(),
        outcome: "walked 1.9 s, v_mean 0.15 m/s".into(),
        gravity: [0.0, 0.0, -9.81],
        bodies: vec!["torso".into(), "l_leg".into(), "r_leg".into()],
        follow: 0,
        geoms,
        times,
        poses,
    }
}

/// Every section filled.
pub fn full() -> Report {
    let mut report = study(3, 3, 6, false);
    report.sensitivity = Some(sensitivity(3));
    report.correlation = Some(correlation());
    report.adaptation = Some(adaptation());
    report.study = Some(Study {
        name: "darwin-slopes".into(),
        scale: "tiny".into(),
        about: "DARwIn-OP on ramps".into(),
        tables: vec![TextTable {
            name: "study-5.18".into(),
            title: "Thesis Table 5.18 beside gaitlab's sensitivity-success-rate".into(),
            header: ["front", "source", "slope=0", "average"].map(String::from).to_vec(),
            rows: [
                ["gaitlab", "80.0", "80.0"],
                ["thesis", "90.4", "34.4"],
                ["difference", "-10.4", "45.6"],
            ]
            .iter()
            .map(|r| {
                std::iter::once("slope=0").chain(r.iter().copied()).map(String::from).collect()
            })
            .collect(),
        }],
    });
    report.replays = vec![
        replay("slope=0: fastest solution of the front"),
        replay("slope=2: fastest solution of the front"),
    ];
    report.notes = vec!["a note for the reader".into()];
    report
}

pub fn is_png(path: &Path) -> bool {
    std::fs::read(path).is_ok_and(|b| b.len() > 4000 && b.starts_with(b"\x89PNG\r\n\x1a\n"))
}

pub fn is_svg(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .is_ok_and(|s| s.len() > 2000 && s.contains("<svg") && s.trim_end().ends_with("</svg>"))
}
