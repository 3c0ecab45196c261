//! Input errors: one message naming the file, the line and the field.

use std::fmt;
use std::path::PathBuf;

/// A problem with something the user wrote. Commands exit with status 2 on these.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// File at fault; empty for a well built or changed in code (see [`InputError::in_code`]).
    pub file: PathBuf,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// Field (TOML key path such as `rods[1].diameter`, or CSV column), where known.
    pub field: Option<String>,
    /// What is wrong, in words.
    pub message: String,
}

impl InputError {
    pub fn new(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        InputError {
            file: file.into(),
            line: None,
            field: None,
            message: message.into(),
        }
    }
    /// A problem with a value set in code: no file, no line; give it a field path with
    /// [`InputError::field`]. Shown as `rods[1].rod_length: message`.
    pub fn in_code(message: impl Into<String>) -> Self {
        InputError::new(PathBuf::new(), message)
    }
    pub fn at_line(mut self, line: usize) -> Self {
        self.line = Some(line);
        self
    }
    pub fn field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }
}

impl fmt::Display for InputError {
    /// `wells/x/survey.csv:7: md_m: 350 m is not greater than the previous station (350 m)`;
    /// without a file, `field: message`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.file.as_os_str().is_empty() {
            write!(f, "{}", self.file.display())?;
            if let Some(line) = self.line {
                write!(f, ":{line}")?;
            }
            write!(f, ": ")?;
        }
        if let Some(field) = &self.field {
            write!(f, "{field}: ")?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for InputError {}
