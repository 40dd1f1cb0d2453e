//! The model-based controllers through the whole pipeline: `zmp` (issue 6,
//! configs/icub-quick.toml) and the whole-body QP controller `wbc` (issue 18,
//! configs/wbc-icub-quick.toml) on `icub` over two floor frictions run
//! explore → sensitivity → adapt-eval → adapt with the commands and code the
//! `cpg` on `darwin` uses; their explorations do not depend on the worker
//! count, and D_s reproduces the front trials. About a minute each on 2 cores.

mod common;

use common::pipeline::{ICUB_FLOORS, pipeline_over_two_frictions};
use testkit::scratch;

#[test]
fn zmp_on_icub_runs_through_sensitivity_and_adaptation_over_two_frictions() {
    pipeline_over_two_frictions(
        &scratch!("icub", "pipeline"),
        "configs/icub-quick.toml",
        &ICUB_FLOORS,
        8,
    );
}

#[test]
fn wbc_on_icub_runs_through_sensitivity_and_adaptation_over_two_frictions() {
    pipeline_over_two_frictions(
        &scratch!("icub", "wbc"),
        "configs/wbc-icub-quick.toml",
        &ICUB_FLOORS,
        7,
    );
}
