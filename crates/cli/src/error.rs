//! How commands fail: bad input (exit 2, nothing written) or a failure while
//! working (exit 1).

use std::fmt;

#[derive(Debug)]
pub enum CliError {
    /// The user's input is wrong: the message names the thing and what is allowed.
    Usage(String),
    /// Something went wrong while working.
    Failed(anyhow::Error),
}

impl CliError {
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(message) => write!(f, "{message}"),
            CliError::Failed(error) => write!(f, "{error:#}"),
        }
    }
}

impl From<anyhow::Error> for CliError {
    fn from(error: anyhow::Error) -> Self {
        CliError::Failed(error)
    }
}

impl From<evaluate::SetupError> for CliError {
    fn from(error: evaluate::SetupError) -> Self {
        if error.usage {
            CliError::Usage(error.message)
        } else {
            CliError::Failed(anyhow::anyhow!(error.message))
        }
    }
}

impl evaluate::JobError for CliError {
    fn exit_code(&self) -> i32 {
        CliError::exit_code(self)
    }
}

/// Shorthand for a usage error from anything displayable.
pub fn usage(message: impl fmt::Display) -> CliError {
    CliError::Usage(message.to_string())
}
