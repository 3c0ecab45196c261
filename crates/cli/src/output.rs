//! Output folders written whole or not at all: [`rodwear_output::atomic::OutputDir`] (its
//! errors become [`crate::error::CliError::Failed`], exit status 1).

pub use rodwear_output::atomic::OutputDir;
