//! Errors of table loading: every one that comes from a file names the file and, where there is
//! one, the 1-based line.

use std::path::{Path, PathBuf};

/// A number in an error message: at most 10 significant digits, so a grid value computed as
/// `start + k step` prints as `0.03`, not `0.030000000000000002`.
fn num(value: &f64) -> String {
    let rounded: f64 = format!("{value:.9e}").parse().unwrap_or(*value);
    format!("{rounded}")
}

#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// The file is missing or unreadable.
    #[error("{}: cannot read table: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A CSV-level problem: wrong number of fields in a row, invalid UTF-8.
    #[error("{}:{line}: {message}", path.display())]
    Csv {
        path: PathBuf,
        line: u64,
        message: String,
    },
    /// The header row does not name exactly the expected columns, in order.
    #[error(
        "{}:{line}: header: expected columns {}, found {}",
        path.display(),
        expected.join(", "),
        found.join(", ")
    )]
    Header {
        path: PathBuf,
        line: u64,
        expected: Vec<String>,
        found: Vec<String>,
    },
    #[error("{}:{line}: column `{column}`: {text:?} is not a number", path.display())]
    NotANumber {
        path: PathBuf,
        line: u64,
        column: String,
        text: String,
    },
    #[error("{}:{line}: column `{column}`: {text:?} is not a finite number", path.display())]
    NotFinite {
        path: PathBuf,
        line: u64,
        column: String,
        text: String,
    },
    #[error(
        "{}:{line}: {variable} = {} is not greater than the previous grid value {}: grid values must be strictly increasing",
        path.display(),
        num(value),
        num(previous)
    )]
    NotIncreasing {
        path: PathBuf,
        line: u64,
        variable: String,
        value: f64,
        previous: f64,
    },
    #[error(
        "{}:{line}: {variable} = {} breaks the regular grid (expected {}, step {})",
        path.display(),
        num(value),
        num(expected),
        num(step)
    )]
    IrregularGrid {
        path: PathBuf,
        line: u64,
        variable: String,
        value: f64,
        expected: f64,
        step: f64,
    },
    /// A 2-D table whose last block of rows is short.
    #[error("{}:{line}: incomplete grid: {message}", path.display())]
    IncompleteGrid {
        path: PathBuf,
        line: u64,
        message: String,
    },
    /// No header, or no data rows after it (`line` is the header's line, or 1).
    #[error("{}:{line}: the table has no data rows", path.display())]
    Empty { path: PathBuf, line: u64 },
    #[error(
        "{}:{line}: `{variable}` has {count} grid point(s); a table needs at least 2 per variable",
        path.display()
    )]
    TooFewPoints {
        path: PathBuf,
        line: u64,
        variable: String,
        count: usize,
    },
    /// The caller asked for a table shape this module does not provide (0 or more than 2
    /// variables, no outputs).
    #[error("{}: {message}", path.display())]
    Request { path: PathBuf, message: String },
    /// `Table::from_grid` was given inconsistent axes or values.
    #[error("table grid: {0}")]
    Shape(String),
}

impl TableError {
    /// The table file the error is about (`None` for `from_grid` shape errors).
    pub fn path(&self) -> Option<&Path> {
        match self {
            TableError::Io { path, .. }
            | TableError::Csv { path, .. }
            | TableError::Header { path, .. }
            | TableError::NotANumber { path, .. }
            | TableError::NotFinite { path, .. }
            | TableError::NotIncreasing { path, .. }
            | TableError::IrregularGrid { path, .. }
            | TableError::IncompleteGrid { path, .. }
            | TableError::Empty { path, .. }
            | TableError::TooFewPoints { path, .. }
            | TableError::Request { path, .. } => Some(path),
            TableError::Shape(_) => None,
        }
    }

    /// The 1-based line in the file, where the error has one.
    pub fn line(&self) -> Option<u64> {
        match self {
            TableError::Csv { line, .. }
            | TableError::Header { line, .. }
            | TableError::NotANumber { line, .. }
            | TableError::NotFinite { line, .. }
            | TableError::NotIncreasing { line, .. }
            | TableError::IrregularGrid { line, .. }
            | TableError::IncompleteGrid { line, .. }
            | TableError::Empty { line, .. }
            | TableError::TooFewPoints { line, .. } => Some(*line),
            TableError::Io { .. } | TableError::Request { .. } | TableError::Shape(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(num(&(0.01 * 3.0)), "0.03");
        assert_eq!(num(&-1.5e-7), "-0.00000015");
        assert_eq!(num(&f64::INFINITY), "inf");
    }
}
