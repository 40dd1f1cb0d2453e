//! The run store's tables (one SQLite file per experiment): the
//! exploration's, created with the store, and those each later command adds
//! when it first runs (sensitivity's D_s, correlation, adaptation).
//!
//! Conventions for a command's tables: create them with `CREATE TABLE IF
//! NOT EXISTS`, reference `contexts.context_id` and `trials.trial_id`, name
//! non-deterministic columns `wall_time`, `started_at`, `ended_at` or
//! `finished_at` (see `dump`), and add a `meta` row `schema.<command>` with
//! their own version.

use crate::trial_sets::{Tables, TrialSet};

/// Version of the exploration tables below; stored in `meta` as `schema.explore`.
pub const EXPLORE_SCHEMA_VERSION: &str = "1";

pub const EXPLORE: &str = r#"
CREATE TABLE IF NOT EXISTS meta (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
);

-- The experiment this store belongs to (one row).
CREATE TABLE IF NOT EXISTS run (
    id              INTEGER PRIMARY KEY CHECK (id = 1),
    config_path     TEXT NOT NULL,     -- as given on the command line
    config_text     TEXT NOT NULL,     -- the config file, verbatim
    experiment      TEXT NOT NULL,     -- canonical JSON of the validated config (compared on resume)
    seed            INTEGER NOT NULL,
    program_version TEXT NOT NULL,     -- of the program that created the store
    started_at      TEXT NOT NULL,     -- UTC, ISO 8601
    finished_at     TEXT               -- set when every context is done
);

-- Each invocation that worked on the store (resumes add rows).
CREATE TABLE IF NOT EXISTS sessions (
    session_id      INTEGER PRIMARY KEY,
    command         TEXT NOT NULL,
    program_version TEXT NOT NULL,
    workers         INTEGER NOT NULL,
    started_at      TEXT NOT NULL,
    ended_at        TEXT
);

-- Θ_t: the contexts, in config order.
CREATE TABLE IF NOT EXISTS contexts (
    context_id INTEGER PRIMARY KEY,    -- 0-based, config order
    label      TEXT NOT NULL           -- e.g. slope=4
);
CREATE TABLE IF NOT EXISTS context_values (
    context_id INTEGER NOT NULL REFERENCES contexts (context_id),
    name       TEXT NOT NULL,          -- e.g. slope (unit: see sim::context_names)
    value      REAL NOT NULL,
    PRIMARY KEY (context_id, name)
);

-- The controller's parameter table; tuned ones have a genome position.
CREATE TABLE IF NOT EXISTS parameters (
    param_index  INTEGER PRIMARY KEY,  -- 0-based position in the controller's table
    id           TEXT NOT NULL UNIQUE,
    unit         TEXT NOT NULL,
    tuned        INTEGER NOT NULL,     -- 0/1
    genome_index INTEGER UNIQUE,       -- position in the genome; NULL if not tuned
    min          REAL NOT NULL,        -- search range if tuned, else the table range
    max          REAL NOT NULL,
    base_value   REAL                  -- from base_params; the trial value of untuned parameters
);

CREATE TABLE IF NOT EXISTS objectives (
    objective_index INTEGER PRIMARY KEY,
    feature         TEXT NOT NULL,
    direction       TEXT NOT NULL,     -- minimize | maximize
    worst           REAL NOT NULL      -- the optimizer's value when the feature is undefined
);

-- D_t: every trial of the exploration.
CREATE TABLE IF NOT EXISTS trials (
    trial_id   INTEGER PRIMARY KEY,
    context_id INTEGER NOT NULL REFERENCES contexts (context_id),
    generation INTEGER NOT NULL,       -- 0 = initial population
    individual INTEGER NOT NULL,       -- position in the generation's batch
    success    INTEGER NOT NULL,       -- 0/1
    failure    TEXT,                   -- fall | explosion | error
    reason     TEXT,
    fall_time  REAL,                   -- s
    duration   REAL NOT NULL,          -- requested t_f, s
    wall_time  REAL NOT NULL,          -- s of computer time (not deterministic)
    UNIQUE (context_id, generation, individual)
);
-- The tuned parameters of each trial (untuned ones: parameters.base_value).
CREATE TABLE IF NOT EXISTS trial_params (
    trial_id    INTEGER NOT NULL REFERENCES trials (trial_id),
    param_index INTEGER NOT NULL REFERENCES parameters (param_index),
    genome      REAL NOT NULL,         -- the optimizer's gene in [0, 1]
    value       REAL NOT NULL,         -- scaled to the parameter's range
    PRIMARY KEY (trial_id, param_index)
);
CREATE TABLE IF NOT EXISTS trial_features (
    trial_id  INTEGER NOT NULL REFERENCES trials (trial_id),
    feature   TEXT NOT NULL,
    measured  REAL,                    -- NULL: undefined
    penalized REAL,                    -- after the failure penalty (= measured on success)
    PRIMARY KEY (trial_id, feature)
);

-- Per-generation statistics (Figs. 5.3–5.5).
CREATE TABLE IF NOT EXISTS generations (
    context_id INTEGER NOT NULL REFERENCES contexts (context_id),
    generation INTEGER NOT NULL,
    trials     INTEGER NOT NULL,
    successes  INTEGER NOT NULL,
    failures   INTEGER NOT NULL,
    falls      INTEGER NOT NULL,
    explosions INTEGER NOT NULL,
    errors     INTEGER NOT NULL,
    wall_time  REAL NOT NULL,          -- s for the whole generation (not deterministic)
    PRIMARY KEY (context_id, generation)
);
CREATE TABLE IF NOT EXISTS generation_stats (
    context_id INTEGER NOT NULL,
    generation INTEGER NOT NULL,
    feature    TEXT NOT NULL,
    n          INTEGER NOT NULL,       -- successful trials where the feature is defined
    min        REAL,
    mean       REAL,
    max        REAL,
    PRIMARY KEY (context_id, generation, feature),
    FOREIGN KEY (context_id, generation) REFERENCES generations (context_id, generation)
);

-- D_Pf: each context's final Pareto front, after the front filter.
CREATE TABLE IF NOT EXISTS fronts (
    context_id INTEGER NOT NULL REFERENCES contexts (context_id),
    position   INTEGER NOT NULL,
    trial_id   INTEGER NOT NULL REFERENCES trials (trial_id),
    PRIMARY KEY (context_id, position)
);

-- Optimizer state after the last committed generation (moo::Nsga2 as JSON,
-- RNG included): resuming continues from here.
CREATE TABLE IF NOT EXISTS checkpoints (
    context_id       INTEGER PRIMARY KEY REFERENCES contexts (context_id),
    generations_done INTEGER NOT NULL,
    optimizer        TEXT NOT NULL
);
"#;

/// Version of the sensitivity tables; stored in `meta` as `schema.sensitivity`.
pub const SENSITIVITY_SCHEMA_VERSION: &str = "1";
/// Version of the adaptation tables; stored in `meta` as `schema.adaptation`.
pub const ADAPTATION_SCHEMA_VERSION: &str = "1";
/// Version of the correlation tables; stored in `meta` as `schema.correlation`.
pub const CORRELATION_SCHEMA_VERSION: &str = "1";

/// The four tables of a set of solution trials (see `trial_sets`):
/// `<set>_contexts` (`test_context_id`, `label`), `<set>_context_values`,
/// `<set>_trials` (one row per solution and context: outcome, duration,
/// `wall_time`) and `<set>_features` (measured and penalized).
pub fn trial_set(set: TrialSet) -> String {
    let Tables { contexts, values, trials, features } = set.tables();
    format!(
        "CREATE TABLE IF NOT EXISTS {contexts} (
            test_context_id INTEGER PRIMARY KEY,   -- 0-based, in the order first asked for
            label           TEXT NOT NULL UNIQUE   -- e.g. slope=3
        );
        CREATE TABLE IF NOT EXISTS {values} (
            test_context_id INTEGER NOT NULL REFERENCES {contexts} (test_context_id),
            name            TEXT NOT NULL,
            value           REAL NOT NULL,
            PRIMARY KEY (test_context_id, name)
        );
        CREATE TABLE IF NOT EXISTS {trials} (
            solution_id     INTEGER NOT NULL,
            test_context_id INTEGER NOT NULL REFERENCES {contexts} (test_context_id),
            success         INTEGER NOT NULL,     -- 0/1: walked the whole trial
            failure         TEXT,                 -- fall | explosion | error
            reason          TEXT,
            fall_time       REAL,                 -- s
            duration        REAL NOT NULL,        -- requested t_f, s
            wall_time       REAL NOT NULL,        -- s of computer time (not deterministic)
            PRIMARY KEY (solution_id, test_context_id)
        );
        CREATE TABLE IF NOT EXISTS {features} (
            solution_id     INTEGER NOT NULL,
            test_context_id INTEGER NOT NULL,
            feature         TEXT NOT NULL,
            measured        REAL,                 -- NULL: undefined
            penalized       REAL,                 -- after the failure penalty
            PRIMARY KEY (solution_id, test_context_id, feature),
            FOREIGN KEY (solution_id, test_context_id) REFERENCES {trials} (solution_id, test_context_id)
        );"
    )
}

/// The sensitivity tables (`schema.sensitivity`): the run's settings,
/// X_Pf_all, and D_s as the solution trials of [`TrialSet::Sensitivity`].
pub fn sensitivity() -> String {
    format!(
        "CREATE TABLE IF NOT EXISTS sensitivity (
            id         INTEGER PRIMARY KEY CHECK (id = 1),
            min_speed  REAL,                  -- m/s: fronts filtered by it, and a success must reach it; NULL: none
            started_at TEXT NOT NULL,
            finished_at TEXT                  -- set when every trial of D_s is stored
        );
        -- X_Pf_all: every front solution once.
        CREATE TABLE IF NOT EXISTS sensitivity_solutions (
            solution_id INTEGER PRIMARY KEY,  -- 0-based, in (context, position) order of the fronts
            context_id  INTEGER NOT NULL REFERENCES contexts (context_id),  -- the front it came from
            position    INTEGER NOT NULL,
            trial_id    INTEGER NOT NULL REFERENCES trials (trial_id),      -- its parameters: trial_params
            UNIQUE (context_id, position)
        );
        {}",
        trial_set(TrialSet::Sensitivity)
    )
}

/// The adaptation tables (`schema.adaptation`): the trials of
/// [`TrialSet::Adaptation`] and the decisions made with them.
pub fn adaptation() -> String {
    format!(
        "{}
        -- One decision of adapt-eval (or adapt): which solution an approach chose.
        CREATE TABLE IF NOT EXISTS adaptation_results (
            settings        TEXT NOT NULL,     -- c_s, c_d, mode (and seed) of the identification
            dataset         TEXT NOT NULL,     -- full | reduced:0,2,4 (the contexts D_s was restricted to)
            test_context_id INTEGER NOT NULL REFERENCES adaptation_contexts (test_context_id),  -- θ_new
            requirements    TEXT NOT NULL,     -- preset name or file, as given
            approach        TEXT NOT NULL,     -- id | random | naive | oracle | feedback | between | robust
            theta           REAL,              -- the context chosen at: θ_id (id), the draw (random); NULL otherwise; several variables: text `1.75,76.5625` (by name)
            solution_id     INTEGER NOT NULL,  -- the chosen solution; its trial: adaptation_trials
            PRIMARY KEY (settings, dataset, test_context_id, requirements, approach)
        );
        -- The identification of each unknown context (Figs. 7.1–7.3).
        CREATE TABLE IF NOT EXISTS adaptation_identifications (
            settings        TEXT NOT NULL,
            dataset         TEXT NOT NULL,
            test_context_id INTEGER NOT NULL REFERENCES adaptation_contexts (test_context_id),
            id_solution     INTEGER NOT NULL,  -- x_id
            theta_id        REAL NOT NULL,     -- the identified context θ_id (several variables: as theta)
            distance        REAL NOT NULL,     -- of b_new to the nearest B_id row (normalized features)
            outcome_matched INTEGER NOT NULL,  -- 0/1: compared with B_id rows of the same outcome
            random_theta    REAL,              -- the random baseline's draw (NULL: gaitlab adapt)
            PRIMARY KEY (settings, dataset, test_context_id)
        );
        -- Each online adaptation (gaitlab adapt): its choices are the id (and
        -- naive) rows of adaptation_results, which adapt-eval may share.
        CREATE TABLE IF NOT EXISTS adaptation_online (
            settings        TEXT NOT NULL,
            test_context_id INTEGER NOT NULL REFERENCES adaptation_contexts (test_context_id),
            requirements    TEXT NOT NULL,
            naive           INTEGER NOT NULL,  -- 0/1: the naive choice walked there too
            PRIMARY KEY (settings, test_context_id, requirements)
        );
        -- The trials each decision's approach ran at its unknown context,
        -- the identification's included (feedback's vary with its trials).
        CREATE TABLE IF NOT EXISTS adaptation_trials_used (
            settings        TEXT NOT NULL,
            dataset         TEXT NOT NULL,
            test_context_id INTEGER NOT NULL REFERENCES adaptation_contexts (test_context_id),
            requirements    TEXT NOT NULL,
            approach        TEXT NOT NULL,
            trials          INTEGER NOT NULL,
            PRIMARY KEY (settings, dataset, test_context_id, requirements, approach)
        );",
        trial_set(TrialSet::Adaptation)
    )
}

/// The correlation tables (`schema.correlation`): Table 5.13 per scope
/// (`every context` or a context's label). The choice depends on the
/// command's weights, so it is printed and saved as CSV, not stored.
pub const CORRELATION: &str = "
CREATE TABLE IF NOT EXISTS correlations (
    scope                 TEXT NOT NULL,     -- every context | a context label
    param_index           INTEGER NOT NULL REFERENCES parameters (param_index),
    trials                INTEGER NOT NULL,
    successful            INTEGER NOT NULL,
    cv_percent            REAL,              -- σ/|μ|·100 over the successful trials; NULL: undefined
    mean_abs_r_params     REAL,
    r_success             REAL,              -- over all trials
    mean_abs_r_objectives REAL,
    PRIMARY KEY (scope, param_index)
);
CREATE TABLE IF NOT EXISTS correlation_objectives (
    scope       TEXT NOT NULL,
    param_index INTEGER NOT NULL,
    feature     TEXT NOT NULL,
    r           REAL,                        -- over the successful trials
    PRIMARY KEY (scope, param_index, feature),
    FOREIGN KEY (scope, param_index) REFERENCES correlations (scope, param_index)
);
";
