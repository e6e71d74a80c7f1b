//! Reading a table file: CSV with a header row naming the variables then the outputs, `#`
//! comment lines, and rows on a complete regular grid in nested order (first variable slowest,
//! last fastest, like nested loops).

use std::path::Path;

use super::{Axis, TableError};

/// Relative tolerance of grid regularity: a grid value may differ from `start + k step` by this
/// fraction of the axis range (DESIGN §3 tables are written by tools, so only round-off differs).
const GRID_TOLERANCE: f64 = 1e-9;

/// The grid and values read from a file, ready for `Table::from_grid`.
pub(super) struct GridData {
    pub axes: Vec<Axis>,
    /// `values[k]`: output `k`, row-major over the grid (last axis fastest).
    pub values: Vec<Vec<f64>>,
}

/// One data row: its line in the file and its numbers (variables then outputs).
struct Row {
    line: u64,
    numbers: Vec<f64>,
}

pub(super) fn read(
    path: &Path,
    variables: &[&str],
    outputs: &[&str],
) -> Result<GridData, TableError> {
    if variables.is_empty() || variables.len() > 2 || outputs.is_empty() {
        return Err(TableError::Request {
            path: path.to_path_buf(),
            message: format!(
                "a table has 1 or 2 variables and at least 1 output; asked for variables [{}] and outputs [{}]",
                variables.join(", "),
                outputs.join(", ")
            ),
        });
    }
    let columns: Vec<String> = variables
        .iter()
        .chain(outputs)
        .map(|s| s.to_string())
        .collect();
    let rows = read_rows(path, &columns)?;
    match variables.len() {
        1 => grid_1d(path, variables[0], outputs.len(), &rows),
        _ => grid_2d(path, [variables[0], variables[1]], outputs.len(), &rows),
    }
}

fn csv_error(path: &Path, err: csv::Error, columns: &[String]) -> TableError {
    let line = err.position().map_or(0, |p| p.line());
    let message = match err.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!(
            "row has {len} fields, expected {expected_len} (columns {})",
            columns.join(", ")
        ),
        csv::ErrorKind::Utf8 { .. } => "invalid UTF-8".to_string(),
        csv::ErrorKind::Io(io) => {
            return TableError::Io {
                path: path.to_path_buf(),
                source: std::io::Error::new(io.kind(), io.to_string()),
            };
        }
        _ => err.to_string(),
    };
    TableError::Csv {
        path: path.to_path_buf(),
        line,
        message,
    }
}

/// The header (checked against `columns`) and every data row, parsed to finite numbers.
fn read_rows(path: &Path, columns: &[String]) -> Result<Vec<Row>, TableError> {
    let file = std::fs::File::open(path).map_err(|source| TableError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(file);
    let mut records = reader.records();
    let header = match records.next() {
        Some(record) => record.map_err(|e| csv_error(path, e, columns))?,
        None => {
            return Err(TableError::Empty {
                path: path.to_path_buf(),
                line: 1,
            });
        }
    };
    let header_line = header.position().map_or(1, |p| p.line());
    let found: Vec<String> = header
        .iter()
        .enumerate()
        // A spreadsheet may start the file with a UTF-8 byte-order mark.
        .map(|(i, s)| {
            if i == 0 {
                s.trim_start_matches('\u{feff}').trim().to_string()
            } else {
                s.to_string()
            }
        })
        .collect();
    if found != columns {
        return Err(TableError::Header {
            path: path.to_path_buf(),
            line: header_line,
            expected: columns.to_vec(),
            found,
        });
    }
    let mut rows = Vec::new();
    for record in records {
        let record = record.map_err(|e| csv_error(path, e, columns))?;
        let line = record.position().map_or(0, |p| p.line());
        let mut numbers = Vec::with_capacity(columns.len());
        for (text, column) in record.iter().zip(columns) {
            let value: f64 = text.parse().map_err(|_| TableError::NotANumber {
                path: path.to_path_buf(),
                line,
                column: column.clone(),
                text: text.to_string(),
            })?;
            if !value.is_finite() {
                return Err(TableError::NotFinite {
                    path: path.to_path_buf(),
                    line,
                    column: column.clone(),
                    text: text.to_string(),
                });
            }
            numbers.push(value);
        }
        rows.push(Row { line, numbers });
    }
    if rows.is_empty() {
        return Err(TableError::Empty {
            path: path.to_path_buf(),
            line: header_line,
        });
    }
    Ok(rows)
}

/// Checks that `value` (at `line`) is grid value `k` of an axis from `start` with `step`.
/// `previous` is the grid value before it on the same axis, if any, to tell a decreasing row
/// from a merely irregular one.
#[allow(clippy::too_many_arguments)]
fn check_grid_value(
    path: &Path,
    line: u64,
    variable: &str,
    value: f64,
    previous: Option<f64>,
    start: f64,
    step: f64,
    k: usize,
    tolerance: f64,
) -> Result<(), TableError> {
    if let Some(previous) = previous {
        if value <= previous {
            return Err(TableError::NotIncreasing {
                path: path.to_path_buf(),
                line,
                variable: variable.to_string(),
                value,
                previous,
            });
        }
    }
    let expected = start + k as f64 * step;
    if (value - expected).abs() > tolerance {
        return Err(TableError::IrregularGrid {
            path: path.to_path_buf(),
            line,
            variable: variable.to_string(),
            value,
            expected,
            step,
        });
    }
    Ok(())
}

/// The axis as stored: the step from the end points (the best estimate of a regular grid).
fn axis(name: &str, first: f64, last: f64, len: usize) -> Axis {
    Axis {
        name: name.to_string(),
        start: first,
        step: (last - first) / (len - 1) as f64,
        len,
    }
}

fn outputs_of(rows: &[Row], n_vars: usize, n_outputs: usize) -> Vec<Vec<f64>> {
    (0..n_outputs)
        .map(|k| rows.iter().map(|r| r.numbers[n_vars + k]).collect())
        .collect()
}

fn grid_1d(
    path: &Path,
    variable: &str,
    n_outputs: usize,
    rows: &[Row],
) -> Result<GridData, TableError> {
    let n = rows.len();
    let last_line = rows[n - 1].line;
    if n < 2 {
        return Err(TableError::TooFewPoints {
            path: path.to_path_buf(),
            line: last_line,
            variable: variable.to_string(),
            count: n,
        });
    }
    let x = |r: usize| rows[r].numbers[0];
    let start = x(0);
    // The first two rows set the step, so a missing row is reported where it is missing.
    let step = x(1) - start;
    let tolerance = GRID_TOLERANCE * (step * (n - 1) as f64).abs();
    for r in 1..n {
        check_grid_value(
            path,
            rows[r].line,
            variable,
            x(r),
            Some(x(r - 1)),
            start,
            step,
            r,
            tolerance,
        )?;
    }
    Ok(GridData {
        axes: vec![axis(variable, start, x(n - 1), n)],
        values: outputs_of(rows, 1, n_outputs),
    })
}

fn grid_2d(
    path: &Path,
    variables: [&str; 2],
    n_outputs: usize,
    rows: &[Row],
) -> Result<GridData, TableError> {
    let [outer, inner] = variables;
    let n = rows.len();
    let x = |r: usize, v: usize| rows[r].numbers[v];
    // The inner (fastest) axis: the leading rows over which it increases; it wraps round when
    // the outer variable steps.
    let n2 = (1..n).find(|&r| x(r, 1) <= x(r - 1, 1)).unwrap_or(n);
    if n2 < 2 {
        return Err(TableError::TooFewPoints {
            path: path.to_path_buf(),
            line: rows[n2.min(n - 1)].line,
            variable: inner.to_string(),
            count: n2,
        });
    }
    if n <= n2 {
        return Err(TableError::TooFewPoints {
            path: path.to_path_buf(),
            line: rows[n - 1].line,
            variable: outer.to_string(),
            count: 1,
        });
    }
    let n1 = n.div_ceil(n2);
    let (start1, start2) = (x(0, 0), x(0, 1));
    let (step1, step2) = (x(n2, 0) - start1, x(1, 1) - start2);
    let tolerance1 = GRID_TOLERANCE * (step1 * (n1 - 1) as f64).abs();
    let tolerance2 = GRID_TOLERANCE * (step2 * (n2 - 1) as f64).abs();
    for r in 0..n {
        let (i, j) = (r / n2, r % n2);
        let line = rows[r].line;
        // The outer variable is constant within a block and steps between blocks.
        let previous_outer = (i > 0 && j == 0).then(|| x(r - n2, 0));
        check_grid_value(
            path,
            line,
            outer,
            x(r, 0),
            previous_outer,
            start1,
            step1,
            i,
            tolerance1,
        )?;
        let previous_inner = (j > 0).then(|| x(r - 1, 1));
        check_grid_value(
            path,
            line,
            inner,
            x(r, 1),
            previous_inner,
            start2,
            step2,
            j,
            tolerance2,
        )?;
    }
    let short = n % n2;
    if short != 0 {
        return Err(TableError::IncompleteGrid {
            path: path.to_path_buf(),
            line: rows[n - 1].line,
            message: format!(
                "the last block ({outer} = {}) has {short} rows, expected {n2} (one per value of `{inner}`)",
                x(n - 1, 0)
            ),
        });
    }
    Ok(GridData {
        axes: vec![
            axis(outer, start1, x(n - 1, 0), n1),
            axis(inner, start2, x(n2 - 1, 1), n2),
        ],
        values: outputs_of(rows, 2, n_outputs),
    })
}
