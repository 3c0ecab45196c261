//! `rodwear report` (to be written).

use std::path::PathBuf;

use crate::error::CliError;

#[derive(clap::Args)]
pub struct Args {
    /// Well folder or its well.toml.
    pub well: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let _ = (&args.well, &args.out);
    Err(CliError::Failed("`rodwear report` is not implemented yet".into()))
}
