//! Reading well.toml and survey.csv into [`Well`], with errors naming file, line and field.
//!
//! API CONTRACT (implementation to be completed).

use std::path::Path;

use crate::{InputError, Survey, Well};

/// Read a well from its folder or its well.toml.
pub fn load_well(path: &Path) -> Result<Well, InputError> {
    Err(InputError::new(path, "well loading is not implemented yet"))
}

/// Parse survey.csv text; `path` is used in messages.
pub fn parse_survey(text: &str, path: &Path) -> Result<Survey, InputError> {
    let _ = text;
    Err(InputError::new(path, "survey parsing is not implemented yet"))
}
