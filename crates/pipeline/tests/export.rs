//! CSV export of a store's tables.

mod common;

use common::*;
use features::{Context, TrialOutcome};
use pipeline::explore::Silent;
use pipeline::export::{Table, export};
use store::Store;
use testkit::scratch;

/// RFC 4180 records (quoted fields may hold commas, quotes, newlines).
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let (mut records, mut record, mut field) = (Vec::new(), Vec::new(), String::new());
    let (mut quoted, mut chars) = (false, text.chars().peekable());
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') => quoted = true,
            (false, ',') => record.push(std::mem::take(&mut field)),
            (false, '\n') => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
            }
            (false, c) => field.push(c),
        }
    }
    records
}

fn table(store: &Store, which: Table) -> (Vec<String>, Vec<Vec<String>>) {
    let mut out = Vec::new();
    export(store, which, &mut out).unwrap();
    let mut records = parse_csv(&String::from_utf8(out).unwrap());
    let header = records.remove(0);
    assert!(records.iter().all(|r| r.len() == header.len()), "ragged CSV");
    (header, records)
}

fn column<'a>(header: &[String], row: &'a [String], name: &str) -> &'a str {
    &row[header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"))]
}

fn setup(name: &str) -> Store {
    let dir = scratch!(name);
    let experiment = experiment(&dir, CONFIG);
    let store_path = dir.join("store.sqlite");
    let trial = |params: &[f64], context: &Context| -> TrialOutcome {
        if params[0] > 1.8 {
            panic!("gain, \"too high\"");
        }
        toy_trial(params, context)
    };
    run(&experiment, &store_path, 2, trial, &mut Silent);
    Store::open_existing(&store_path).unwrap()
}

#[test]
fn trials_export_one_row_per_trial_with_every_parameter_and_feature() {
    let store = setup("export-trials");
    let (header, rows) = table(&store, Table::Trials);
    let expected_start = [
        "context_id",
        "context",
        "slope",
        "trial_id",
        "generation",
        "individual",
        "success",
        "failure",
        "reason",
        "fall_time",
        "duration",
        "wall_time",
        "gain",
        "lean",
        "stiffness",
    ];
    assert_eq!(header[..expected_start.len()], expected_start);
    // Features in catalog order, measured then penalized.
    assert_eq!(
        header[expected_start.len()..],
        [
            "v_mean",
            "tau_total",
            "tau_mean",
            "fr_left",
            "fr_right",
            "fr_global",
            "traj_error_mean",
            "traj_mse",
            "duty_factor_diff",
            "cop_distance",
            "v_mean_penalized",
            "tau_total_penalized",
            "tau_mean_penalized",
            "fr_left_penalized",
            "fr_right_penalized",
            "fr_global_penalized",
            "traj_error_mean_penalized",
            "traj_mse_penalized",
            "duty_factor_diff_penalized",
            "cop_distance_penalized",
        ]
    );
    assert_eq!(rows.len(), 3 * 6 * 8);

    // Values read back exactly from the store.
    let conn = store::inspect::open(store.path());
    let row = &rows[50];
    let trial_id: i64 = column(&header, row, "trial_id").parse().unwrap();
    let (context_id, v_mean, gain): (i64, Option<f64>, f64) = conn
        .query_row(
            "SELECT t.context_id, f.measured, p.value FROM trials t
               JOIN trial_features f ON f.trial_id = t.trial_id AND f.feature = 'v_mean'
               JOIN trial_params p ON p.trial_id = t.trial_id AND p.param_index = 0
              WHERE t.trial_id = ?1",
            [trial_id],
            |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)),
        )
        .unwrap();
    assert_eq!(column(&header, row, "context_id"), context_id.to_string());
    assert_eq!(column(&header, row, "slope"), ["0.0", "4.0", "8.0"][context_id as usize]);
    assert_eq!(column(&header, row, "gain").parse::<f64>().unwrap(), gain);
    assert_eq!(column(&header, row, "v_mean").parse::<f64>().ok(), v_mean);

    // Errors: quoted reason, empty (NULL) features, penalized speed.
    let error =
        rows.iter().find(|r| column(&header, r, "failure") == "error").expect("an error trial");
    assert_eq!(column(&header, error, "reason"), "trial panicked: gain, \"too high\"");
    assert_eq!(column(&header, error, "success"), "false");
    assert_eq!(column(&header, error, "v_mean"), "");
    assert_eq!(column(&header, error, "v_mean_penalized"), "-1.0");
    assert!(rows.iter().any(|r| column(&header, r, "failure") == "fall"));
    assert!(rows.iter().any(
        |r| column(&header, r, "success") == "true" && column(&header, r, "failure").is_empty()
    ));
}

#[test]
fn fronts_and_generations_export_their_tables() {
    let store = setup("export-fronts");
    let (header, rows) = table(&store, Table::Fronts);
    let members = store.front_members().unwrap();
    assert_eq!(rows.len(), members.len());
    assert_eq!(header[..5], ["context_id", "context", "slope", "position", "trial_id"]);
    for (row, member) in rows.iter().zip(&members) {
        assert_eq!(column(&header, row, "trial_id"), member.trial_id.to_string());
        assert_eq!(column(&header, row, "position"), member.position.to_string());
        assert_eq!(column(&header, row, "success"), "true");
    }

    let (header, rows) = table(&store, Table::Generations);
    assert_eq!(rows.len(), 3 * 6);
    assert_eq!(
        header[..11],
        [
            "context_id",
            "context",
            "slope",
            "generation",
            "trials",
            "successes",
            "failures",
            "falls",
            "explosions",
            "errors",
            "wall_time"
        ]
    );
    assert!(
        header.contains(&"v_mean_max".to_owned()) && header.contains(&"cop_distance_n".to_owned())
    );
    let last = rows.last().unwrap();
    assert_eq!(
        (column(&header, last, "context"), column(&header, last, "generation")),
        ("slope=8", "5")
    );
    let (max, failures): (f64, i64) = store::inspect::open(store.path())
        .query_row(
            "SELECT s.max, g.failures FROM generation_stats s JOIN generations g USING (context_id, generation)
              WHERE context_id = 2 AND generation = 5 AND feature = 'v_mean'",
            [],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )
        .unwrap();
    assert_eq!(column(&header, last, "v_mean_max").parse::<f64>().unwrap(), max);
    assert_eq!(column(&header, last, "failures"), failures.to_string());
    // A feature no successful trial defines has n = 0 and empty statistics.
    assert_eq!(column(&header, last, "tau_total_n"), "0");
    assert_eq!(column(&header, last, "tau_total_mean"), "");
}
