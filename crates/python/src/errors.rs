//! gaitlab's errors as Python exceptions, carrying the CLI's messages:
//! bad input (the CLI's exit status 2) is a `UsageError`, a config that
//! does not validate a `ConfigError`, a store that cannot be used a
//! `StoreError`, a batch an evaluator gave up a `StoppedError`, anything
//! else that failed while working the base `Error`.

use std::fmt::Display;

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(gaitlab, Error, PyException, "Something gaitlab could not do.");
create_exception!(
    gaitlab,
    UsageError,
    Error,
    "Bad input: the message names the file, field or value and what is allowed. Nothing was written."
);
create_exception!(
    gaitlab,
    ConfigError,
    UsageError,
    "An experiment config that does not validate (the message names the file, field and value)."
);
create_exception!(
    gaitlab,
    StoreError,
    Error,
    "A run store that cannot be used: missing, not a store, made by another config, or damaged."
);
create_exception!(
    gaitlab,
    StoppedError,
    Error,
    "An evaluator gave a batch up (an external worker or the operator's input ended); nothing of \
     the batch is stored, and the same call resumes once the cause is fixed."
);

pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("Error", py.get_type::<Error>())?;
    module.add("UsageError", py.get_type::<UsageError>())?;
    module.add("ConfigError", py.get_type::<ConfigError>())?;
    module.add("StoreError", py.get_type::<StoreError>())?;
    module.add("StoppedError", py.get_type::<StoppedError>())?;
    Ok(())
}

pub fn usage(message: impl Display) -> PyErr {
    UsageError::new_err(message.to_string())
}

pub fn store(error: pipeline::StoreError) -> PyErr {
    StoreError::new_err(error.to_string())
}

/// A stage's error.
pub fn pipeline(error: pipeline::Error) -> PyErr {
    match error {
        pipeline::Error::Store(error) => store(error),
        pipeline::Error::Stopped(stopped) => StoppedError::new_err(stopped.to_string()),
        error if error.is_usage() => usage(error),
        error => Error::new_err(error.to_string()),
    }
}

/// An error reading an experiment config: bad input is the config's.
pub fn config(error: pipeline::Error) -> PyErr {
    if error.is_usage() && !matches!(error, pipeline::Error::Store(_)) {
        ConfigError::new_err(error.to_string())
    } else {
        pipeline(error)
    }
}

/// A backend that cannot start its trials (`usage`: the input's fault).
pub fn setup(error: evaluate::SetupError, bad_input: impl FnOnce(String) -> PyErr) -> PyErr {
    if error.usage { bad_input(error.message) } else { Error::new_err(error.message) }
}
