//! `gaitlab.Store`'s reads: what the store's exploration was, its tables
//! as `gaitlab export` writes them (the Python layer makes DataFrames of
//! them), and its deterministic dump.

use std::path::{Path, PathBuf};

use pipeline::Store;
use pipeline::export::{ExportError, Table};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{self, usage};

fn open(path: &Path) -> PyResult<Store> {
    Store::open_existing(path).map_err(errors::store)
}

/// The store's experiment: its config (path, text, and as JSON), seed,
/// the contexts of Θ_t in order, and whether the exploration is finished.
#[pyfunction]
pub fn store_info(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let store = open(&path)?;
    let run = store.run_record().map_err(errors::store)?.ok_or_else(|| {
        errors::StoreError::new_err(format!("{} holds no experiment", path.display()))
    })?;
    let config: toml::Value = toml::from_str(&run.config_text).map_err(|e| {
        errors::StoreError::new_err(format!("{}: the stored config: {e}", path.display()))
    })?;
    let contexts: Vec<_> =
        store.contexts().map_err(errors::store)?.into_iter().map(|c| c.values).collect();
    let info = PyDict::new(py);
    info.set_item("config_path", run.config_path)?;
    info.set_item("config_text", run.config_text)?;
    info.set_item("config_json", serde_json::to_string(&config).expect("TOML values serialise"))?;
    info.set_item("seed", run.seed)?;
    info.set_item("finished", run.finished_at.is_some())?;
    info.set_item("contexts", contexts)?;
    Ok(info)
}

/// One table as `gaitlab export STORE --table NAME` writes it (CSV).
#[pyfunction]
pub fn export(py: Python<'_>, path: PathBuf, table: &str) -> PyResult<String> {
    let table = match table {
        "trials" => Table::Trials,
        "fronts" => Table::Fronts,
        "generations" => Table::Generations,
        "sensitivity" => Table::Sensitivity,
        "adaptation" => Table::Adaptation,
        "adaptation-trials" => Table::AdaptationTrials,
        other => {
            return Err(usage(format!(
                "table `{other}`: allowed: trials, fronts, generations, sensitivity, adaptation, adaptation-trials"
            )));
        }
    };
    // A store is used by one thread: opened where it is read.
    py.detach(|| {
        let store = open(&path)?;
        let mut out = Vec::new();
        pipeline::export::export(&store, table, &mut out).map_err(|error| match error {
            ExportError::Store(error) => errors::store(error),
            ExportError::Missing(message) => usage(message),
            ExportError::Io(error) => errors::Error::new_err(error.to_string()),
        })?;
        Ok(String::from_utf8(out).expect("the CSV is UTF-8"))
    })
}

/// Everything deterministic in the store, as text: equal for equal runs,
/// whatever the workers or interruptions.
#[pyfunction]
pub fn dump(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    py.detach(|| open(&path)?.dump().map_err(errors::store))
}
