//! The error of every stage: the store failed, the evaluator gave a batch
//! up, or the user's input (a config, a store's state, a value) does not
//! allow the stage.

use store::StoreError;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The evaluator gave up a batch (nothing of it is stored).
    #[error(transparent)]
    Stopped(#[from] evaluate::Stopped),
    /// Bad input: the message names the file, field or value and what is
    /// allowed (or which command to run first). Nothing was written.
    #[error("{0}")]
    Usage(String),
    /// Something failed while working (e.g. writing an output file).
    #[error("{0}")]
    Failed(String),
}

impl Error {
    /// Whether the user's input is at fault (exit status 2).
    pub fn is_usage(&self) -> bool {
        match self {
            Error::Store(error) => error.is_usage(),
            Error::Usage(_) => true,
            Error::Stopped(_) | Error::Failed(_) => false,
        }
    }

    pub fn usage(message: impl Into<String>) -> Self {
        Error::Usage(message.into())
    }
}

impl From<crate::ConfigError> for Error {
    fn from(error: crate::ConfigError) -> Self {
        Error::Usage(error.to_string())
    }
}

impl From<evaluate::SetupError> for Error {
    fn from(error: evaluate::SetupError) -> Self {
        if error.usage { Error::Usage(error.message) } else { Error::Failed(error.message) }
    }
}

impl evaluate::JobError for Error {
    fn exit_code(&self) -> i32 {
        if self.is_usage() { 2 } else { 1 }
    }
}
