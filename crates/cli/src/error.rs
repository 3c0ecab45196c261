//! The command line's error: bad input (exit 2) or anything else (exit 1).

use rodwear_well::InputError;

#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Something the user wrote is wrong: exit status 2.
    #[error("{0}")]
    Input(#[from] InputError),
    /// Bad command-line usage that clap cannot catch (exit status 2).
    #[error("{0}")]
    Usage(String),
    /// A run failed (divergence, I/O): exit status 1.
    #[error("{0}")]
    Failed(String),
}

impl CliError {
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) | CliError::Usage(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Failed(e.to_string())
    }
}

impl From<rodwear_output::atomic::AtomicError> for CliError {
    fn from(e: rodwear_output::atomic::AtomicError) -> Self {
        CliError::Failed(e.to_string())
    }
}
