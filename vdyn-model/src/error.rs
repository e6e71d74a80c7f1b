//! Errors in a model file. Every error names the file and, where the YAML parser gives one,
//! the line and column of the offending value; it also names the key path
//! (`joints[3].axis`) and the names involved, so the message stands on its own.

use serde_saphyr::Location;
use std::path::{Path, PathBuf};

/// Where in the model file an error is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// 1-based line and column, when known.
    pub line_column: Option<(u64, u64)>,
    /// `joints[3].axis`; empty for errors of the whole document (syntax errors).
    pub key_path: String,
}

impl Place {
    pub fn new(location: Location, key_path: impl Into<String>) -> Place {
        let line_column = if location == Location::UNKNOWN || location.line() == 0 {
            None
        } else {
            Some((location.line(), location.column()))
        };
        Place {
            line_column,
            key_path: key_path.into(),
        }
    }

    pub fn key_path(key_path: impl Into<String>) -> Place {
        Place {
            line_column: None,
            key_path: key_path.into(),
        }
    }
}

/// What went wrong underneath, when another error caused this one.
#[derive(Debug, thiserror::Error)]
pub enum Cause {
    #[error(transparent)]
    Io(#[from] std::io::Error),
    #[error(transparent)]
    Table(#[from] vdyn_formulation::table::TableError),
    #[error(transparent)]
    Model(#[from] vdyn_formulation::model::ModelError),
}

/// An error in a model file: `file:line:column: key.path: message`, or
/// `file: key.path: message` when the location is not known.
#[derive(Debug, thiserror::Error)]
#[error("{}", display(.file, .place, .message))]
pub struct ModelFileError {
    pub file: PathBuf,
    pub place: Place,
    pub message: String,
    #[source]
    pub cause: Option<Box<Cause>>,
}

impl ModelFileError {
    pub fn new(file: &Path, place: Place, message: impl Into<String>) -> ModelFileError {
        ModelFileError {
            file: file.to_path_buf(),
            place,
            message: message.into(),
            cause: None,
        }
    }

    pub fn with_cause(mut self, cause: impl Into<Cause>) -> ModelFileError {
        self.cause = Some(Box::new(cause.into()));
        self
    }

    /// The 1-based line of the offending value, when known.
    pub fn line(&self) -> Option<u64> {
        self.place.line_column.map(|(l, _)| l)
    }

    /// The 1-based column of the offending value, when known.
    pub fn column(&self) -> Option<u64> {
        self.place.line_column.map(|(_, c)| c)
    }

    /// Converts a serde-saphyr error (syntax, unknown key, wrong type, missing key) into a
    /// located error. The parser's own message ends in ` at line L, column C`; that suffix is
    /// dropped because the location leads the message.
    pub(crate) fn from_yaml(file: &Path, error: &serde_saphyr::Error) -> ModelFileError {
        let error = error.without_snippet();
        let text = error.to_string();
        let place = match error.location() {
            Some(location) => Place::new(location, ""),
            None => Place::key_path(""),
        };
        let message = match place.line_column {
            Some((line, column)) => text
                .strip_suffix(&format!(" at line {line}, column {column}"))
                .map(str::to_string)
                .unwrap_or(text.clone()),
            None => text.clone(),
        };
        let message = if message.contains("unexpected end of input") {
            format!("{message} (is the file truncated?)")
        } else {
            message
        };
        ModelFileError::new(file, place, message)
    }
}

fn display(file: &Path, place: &Place, message: &str) -> String {
    let mut out = file.display().to_string();
    if let Some((line, column)) = place.line_column {
        out.push_str(&format!(":{line}:{column}"));
    }
    out.push_str(": ");
    if !place.key_path.is_empty() {
        out.push_str(&place.key_path);
        out.push_str(": ");
    }
    out.push_str(message);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_leads_with_file_line_column_then_key_path() {
        let e = ModelFileError::new(
            Path::new("models/car.yaml"),
            Place {
                line_column: Some((12, 7)),
                key_path: "joints[3].axis".into(),
            },
            "joint `spin`: the axis is zero",
        );
        assert_eq!(
            e.to_string(),
            "models/car.yaml:12:7: joints[3].axis: joint `spin`: the axis is zero"
        );
        assert_eq!((e.line(), e.column()), (Some(12), Some(7)));
    }

    #[test]
    fn display_without_location_names_the_key_path() {
        let e = ModelFileError::new(
            Path::new("car.yaml"),
            Place::key_path("joints"),
            "a cycle through `knuckle`",
        );
        assert_eq!(e.to_string(), "car.yaml: joints: a cycle through `knuckle`");
        assert_eq!(e.line(), None);
        let unknown = Place::new(Location::UNKNOWN, "bodies[0]");
        assert_eq!(unknown.line_column, None);
    }
}
