//! The loaders' error: which field of which file is wrong, and why.

use std::fmt;

/// A scene or OBJ file that cannot be loaded. Displays as `"{file}: {field}: {message}"`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadError {
    /// The file at fault, as it was named to the loader (scene file, or the OBJ file).
    pub file: String,
    /// Where in the file: a JSON path such as `objects[0].material.exponent` (the whole
    /// document is `(top level)`), or `line 12` for OBJ files.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl LoadError {
    /// A new error.
    pub fn new(
        file: impl Into<String>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        LoadError {
            file: file.into(),
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.file, self.field, self.message)
    }
}

impl std::error::Error for LoadError {}
