//! The native part of the `gaitlab` Python package (`gaitlab._gaitlab`):
//! thin calls into the library crates. The package in `python/gaitlab`
//! gives them their Python shape (keywords and defaults, DataFrames, a
//! progress bar); docs/python.md is the user's guide.
//!
//! - [`trial`]: walks on MuJoCo, one or a parallel batch;
//! - [`store`]: a run store's experiment, tables (as `gaitlab export`) and dump;
//! - [`stages`]: explore, sensitivity, adapt, adapt-eval;
//! - [`progress`]: the stages' progress and Ctrl-C;
//! - [`errors`]: the exceptions.

mod errors;
mod progress;
mod stages;
mod store;
mod trial;

use pyo3::prelude::*;

#[pymodule]
fn _gaitlab(module: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(module)?;
    module.add_function(wrap_pyfunction!(trial::trial, module)?)?;
    module.add_function(wrap_pyfunction!(trial::trials, module)?)?;
    module.add_function(wrap_pyfunction!(trial::last_rust_seconds, module)?)?;
    module.add_function(wrap_pyfunction!(store::store_info, module)?)?;
    module.add_function(wrap_pyfunction!(store::export, module)?)?;
    module.add_function(wrap_pyfunction!(store::dump, module)?)?;
    module.add_function(wrap_pyfunction!(stages::explore, module)?)?;
    module.add_function(wrap_pyfunction!(stages::sensitivity, module)?)?;
    module.add_function(wrap_pyfunction!(stages::adapt, module)?)?;
    module.add_function(wrap_pyfunction!(stages::adapt_eval, module)?)?;
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
