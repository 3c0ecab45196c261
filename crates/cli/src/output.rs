//! Output folders written whole or not at all.
//!
//! Files are staged in a hidden folder inside `--out` and renamed into place only when the
//! command has produced all of them, so an error (or a kill) leaves no partial output.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::CliError;

/// A set of output files being prepared for one `--out` folder.
pub struct OutputDir {
    out: PathBuf,
    staging: PathBuf,
    files: Vec<String>,
}

impl OutputDir {
    /// Prepare staging inside `out` (created if needed).
    pub fn new(out: &Path) -> Result<Self, CliError> {
        fs::create_dir_all(out)
            .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", out.display())))?;
        let staging = out.join(format!(".rodwear-staging-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging)?;
        }
        fs::create_dir_all(&staging)?;
        Ok(OutputDir {
            out: out.to_path_buf(),
            staging,
            files: Vec::new(),
        })
    }

    /// Stage one file (name relative to the output folder, no subfolders).
    pub fn write(&mut self, name: &str, contents: impl AsRef<[u8]>) -> Result<(), CliError> {
        fs::write(self.staging.join(name), contents)
            .map_err(|e| CliError::Failed(format!("cannot write {name}: {e}")))?;
        self.files.push(name.to_string());
        Ok(())
    }

    /// Move every staged file into place.
    pub fn commit(self) -> Result<Vec<PathBuf>, CliError> {
        let mut written = Vec::new();
        for name in &self.files {
            let target = self.out.join(name);
            fs::rename(self.staging.join(name), &target)?;
            written.push(target);
        }
        fs::remove_dir_all(&self.staging)?;
        Ok(written)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.staging);
    }
}
