//! Reading a table file: CSV with a header row naming the variables then the outputs, `#`
//! comment lines, and rows on a complete regular grid in nested order (first variable slowest,
//! last fastest, like nested loops).

use std::path::Path;

use super::{Axis, TableError};

/// Relative tolerance of grid regularity: a grid value may differ from `start + k step` by this
/// fraction of the axis range, enough for values printed from a generator's floating-point loop
/// and far below any real grid error.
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

/// The data lines of a file: comment (`#`) and blank lines removed, with the 1-based line in
/// the file of every kept line. (The csv crate's own comment skipping reports the line where
/// skipping began, not the record's line, so it is not used.)
struct DataLines {
    text: String,
    file_line: Vec<u64>,
}

impl DataLines {
    fn new(file_text: &str) -> DataLines {
        // A spreadsheet may start the file with a UTF-8 byte-order mark.
        let file_text = file_text.strip_prefix('\u{feff}').unwrap_or(file_text);
        let mut text = String::with_capacity(file_text.len());
        let mut file_line = Vec::new();
        for (i, line) in file_text.lines().enumerate() {
            let trimmed = line.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            text.push_str(line);
            text.push('\n');
            file_line.push(i as u64 + 1);
        }
        DataLines { text, file_line }
    }

    /// The file line of a csv position (1-based line in `text`).
    fn line(&self, position: Option<&csv::Position>) -> u64 {
        let kept = position.map_or(0, |p| p.line());
        (kept as usize)
            .checked_sub(1)
            .and_then(|k| self.file_line.get(k))
            .copied()
            .unwrap_or(kept)
    }
}

fn csv_error(path: &Path, lines: &DataLines, err: csv::Error, columns: &[String]) -> TableError {
    let line = lines.line(err.position());
    let message = match err.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!(
            "row has {len} fields, expected {expected_len} (columns {})",
            columns.join(", ")
        ),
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
    let file_text = crate::files::read_text(path).map_err(|source| TableError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let lines = DataLines::new(&file_text);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(false)
        .trim(csv::Trim::All)
        .from_reader(lines.text.as_bytes());
    let mut records = reader.records();
    let header = match records.next() {
        Some(record) => record.map_err(|e| csv_error(path, &lines, e, columns))?,
        None => {
            return Err(TableError::Empty {
                path: path.to_path_buf(),
                line: 1,
            });
        }
    };
    let header_line = lines.line(header.position());
    let found: Vec<String> = header.iter().map(str::to_string).collect();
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
        let record = record.map_err(|e| csv_error(path, &lines, e, columns))?;
        let line = lines.line(record.position());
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

// Rows are compared with their neighbours by index (`r - 1`, `r - n2`).
#[allow(clippy::needless_range_loop)]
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

// Rows are compared with their neighbours by index (`r - 1`, `r - n2`).
#[allow(clippy::needless_range_loop)]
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

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::super::{Table, TableError, TableValue};
    use crate::table::MACRO_TABLE_OUTPUTS;

    /// Writes `text` to a fresh file `name` in this process's test folder.
    fn write(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("vdyn-table-tests-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("create temp dir");
        let path = dir.join(name);
        std::fs::write(&path, text).expect("write test table");
        path
    }

    /// The error loading `text` as a table of `variables` → `outputs`, which must name the file
    /// and carry `line` as `file:line:`.
    fn error(name: &str, text: &str, variables: &[&str], outputs: &[&str], line: u64) -> String {
        let path = write(name, text);
        let err = match Table::from_csv(&path, variables, outputs) {
            Err(e) => e,
            Ok(t) => panic!("{name}: expected an error, loaded {t:?}"),
        };
        let message = err.to_string();
        assert_eq!(err.path(), Some(path.as_path()));
        assert_eq!(err.line(), Some(line), "{message}");
        let location = format!("{}:{line}:", path.display());
        assert!(
            message.starts_with(&location),
            "{message:?} does not start with {location:?}"
        );
        message
    }

    const SPRING: &str = "\
# provenance: test spring, N vs m
x, f
0.00, 0
0.01, 100
0.02, 200
0.03, 300
";

    #[test]
    fn a_1d_file_with_comments_and_whitespace_loads() {
        let path = write("spring.csv", SPRING);
        let table = Table::from_csv(&path, &["x"], &["f"]).expect("valid table");
        assert_eq!(table.source(), Some(path.as_path()));
        assert_eq!(table.axes().len(), 1);
        let axis = &table.axes()[0];
        assert_eq!((axis.name.as_str(), axis.start, axis.len), ("x", 0.0, 4));
        assert!((axis.step - 0.01).abs() < 1e-17);
        assert_eq!(table.outputs(), ["f".to_string()]);
        let v = table.eval_output(0, &[0.015]);
        assert!((v.value - 150.0).abs() < 1e-11, "{v:?}");
        assert!((v.d[0] - 1e4).abs() < 1e-8, "{v:?}");
        assert_eq!(v.dd[0][0], 0.0);
    }

    #[test]
    fn a_2d_macro_table_loads_with_its_grid_in_nested_order() {
        // z = zbar + 0.01 steer², ay = 0.1 zbar: a front knuckle in caricature.
        let mut text = String::from("# provenance: synthetic knuckle\n");
        text += "zbar_fl, steer_fl, x, y, z, ax, ay, az\n";
        for i in 0..5 {
            // Comment lines inside the data are ignored too.
            text += &format!("# block {i}\n");
            for j in 0..4 {
                let (zbar, steer) = (-0.1 + 0.05 * i as f64, -0.3 + 0.2 * j as f64);
                text += &format!(
                    "{zbar}, {steer}, 0.1, 0.75, {}, 0, {}, {steer}\n",
                    zbar + 0.01 * steer * steer,
                    0.1 * zbar
                );
            }
        }
        let path = write("knuckle.csv", &text);
        let table =
            Table::from_csv(&path, &["zbar_fl", "steer_fl"], &MACRO_TABLE_OUTPUTS).expect("valid");
        let axes = table.axes();
        assert_eq!((axes[0].name.as_str(), axes[0].len), ("zbar_fl", 5));
        assert_eq!((axes[1].name.as_str(), axes[1].len), ("steer_fl", 4));
        assert!((axes[0].step - 0.05).abs() < 1e-15 && (axes[1].step - 0.2).abs() < 1e-15);
        let mut out = [TableValue::default(); 6];
        // At a grid point the table returns the data.
        assert!(!table.eval(&[0.0, 0.1], &mut out));
        assert!((out[2].value - 0.0001).abs() < 1e-15, "{:?}", out[2]);
        assert!((out[1].value - 0.75).abs() < 1e-15);
        assert_eq!(out[1].d, [0.0, 0.0]);
        // ay is linear in zbar and independent of steer; az = steer.
        assert!((out[4].d[0] - 0.1).abs() < 1e-13 && out[4].d[1] == 0.0);
        assert!((out[5].d[1] - 1.0).abs() < 1e-13 && out[5].d[0] == 0.0);
        assert_eq!(out[5].dd, [[0.0; 2]; 2]);
        assert!((out[2].d[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn missing_file_names_the_path() {
        let path = std::env::temp_dir().join("vdyn-no-such-dir/missing_table.csv");
        let err = Table::from_csv(&path, &["x"], &["f"]).expect_err("missing file");
        assert!(matches!(err, TableError::Io { .. }));
        let message = err.to_string();
        assert!(
            message.contains("vdyn-no-such-dir/missing_table.csv: cannot read table"),
            "{message}"
        );
    }

    #[test]
    fn header_must_name_the_expected_columns_in_order() {
        let vars = ["zbar_fl", "steer_fl"];
        let text = "# made by hand\nzbar_fl, x, y, z, ax, ay, az\n0, 0, 0, 0, 0, 0, 0\n";
        let m = error("header_missing.csv", text, &vars, &MACRO_TABLE_OUTPUTS, 2);
        assert!(
            m.ends_with(
                "header: expected columns zbar_fl, steer_fl, x, y, z, ax, ay, az, \
                 found zbar_fl, x, y, z, ax, ay, az"
            ),
            "{m}"
        );
        let m = error("header_order.csv", "f, x\n0, 0\n", &["x"], &["f"], 1);
        assert!(m.contains("expected columns x, f, found f, x"), "{m}");
        let m = error("header_extra.csv", "x, f, g\n0, 0, 0\n", &["x"], &["f"], 1);
        assert!(m.contains("found x, f, g"), "{m}");
        let m = error("header_name.csv", "x, F\n0, 0\n", &["x"], &["f"], 1);
        assert!(m.contains("found x, F"), "{m}");
    }

    #[test]
    fn cells_must_be_finite_numbers() {
        let text = "x, z\n0, 1\n0.01, 2\n0.02, abc\n";
        let m = error("not_a_number.csv", text, &["x"], &["z"], 4);
        assert!(m.ends_with("column `z`: \"abc\" is not a number"), "{m}");
        let text = "x, z\n0, 1\nNaN, 2\n";
        let m = error("nan.csv", text, &["x"], &["z"], 3);
        assert!(
            m.ends_with("column `x`: \"NaN\" is not a finite number"),
            "{m}"
        );
        let text = "x, z\n0, 1\n1, -inf\n";
        let m = error("inf.csv", text, &["x"], &["z"], 3);
        assert!(
            m.contains("column `z`: \"-inf\" is not a finite number"),
            "{m}"
        );
        let text = "x, z\n0, 1\n1, \n";
        let m = error("empty_cell.csv", text, &["x"], &["z"], 3);
        assert!(m.contains("column `z`: \"\" is not a number"), "{m}");
    }

    #[test]
    fn every_row_has_one_field_per_column() {
        let text = "# c\nx, z\n0, 1\n0.01, 2, 3\n";
        let m = error("fields.csv", text, &["x"], &["z"], 4);
        assert!(
            m.contains("row has 3 fields, expected 2 (columns x, z)"),
            "{m}"
        );
        let text = "x, z\n0, 1\n0.01\n";
        let m = error("fields_short.csv", text, &["x"], &["z"], 3);
        assert!(m.contains("row has 1 fields, expected 2"), "{m}");
    }

    #[test]
    fn a_1d_grid_must_be_regular_and_increasing() {
        let text = "x, z\n0.00, 0\n0.01, 0\n0.02, 0\n0.031, 0\n0.04, 0\n";
        let m = error("irregular.csv", text, &["x"], &["z"], 5);
        assert!(
            m.ends_with("x = 0.031 breaks the regular grid (expected 0.03, step 0.01)"),
            "{m}"
        );
        // A missing row is reported where it is missing.
        let text = "x, z\n0.00, 0\n0.01, 0\n0.03, 0\n0.04, 0\n";
        let m = error("missing_row.csv", text, &["x"], &["z"], 4);
        assert!(
            m.contains("x = 0.03 breaks the regular grid (expected 0.02, step 0.01)"),
            "{m}"
        );
        let text = "x, z\n0.00, 0\n0.01, 0\n0.01, 0\n";
        let m = error("repeated.csv", text, &["x"], &["z"], 4);
        assert!(
            m.contains("x = 0.01 is not greater than the previous grid value 0.01"),
            "{m}"
        );
        let text = "x, z\n0.00, 0\n-0.01, 0\n-0.02, 0\n";
        let m = error("decreasing.csv", text, &["x"], &["z"], 3);
        assert!(m.contains("strictly increasing"), "{m}");
        // Round-off in a printed grid is accepted.
        let path = write(
            "round_off.csv",
            "x, z\n0, 0\n0.1, 1\n0.20000000000000004, 2\n0.3, 3\n",
        );
        assert!(Table::from_csv(&path, &["x"], &["z"]).is_ok());
    }

    #[test]
    fn a_2d_grid_must_be_complete_and_regular() {
        let vars = ["a", "b"];
        let row = |a: f64, b: f64| format!("{a}, {b}, {}\n", a + b);
        let good: Vec<String> = (0..3)
            .flat_map(|i| (0..4).map(move |j| (i as f64, 0.5 * j as f64)))
            .map(|(a, b)| row(a, b))
            .collect();
        let file = |rows: &[String]| format!("# grid\na, b, f\n{}", rows.concat());
        // Rows 0.. are on lines 3..; line of row r is r + 3.
        assert!(Table::from_csv(&write("grid_ok.csv", &file(&good)), &vars, &["f"]).is_ok());

        let mut short = good.clone();
        short.pop();
        let m = error("grid_short.csv", &file(&short), &vars, &["f"], 13);
        assert!(
            m.contains("incomplete grid: the last block (a = 2) has 3 rows, expected 4 (one per value of `b`)"),
            "{m}"
        );
        // A block that ends early: the next block's first row breaks the outer variable.
        let mut early = good.clone();
        early.remove(7);
        let m = error("grid_early.csv", &file(&early), &vars, &["f"], 10);
        assert!(
            m.ends_with("a = 2 breaks the regular grid (expected 1, step 1)"),
            "{m}"
        );
        // An irregular inner value in a later block.
        let mut inner = good.clone();
        inner[6] = row(1.0, 1.2);
        let m = error("grid_inner.csv", &file(&inner), &vars, &["f"], 9);
        assert!(
            m.ends_with("b = 1.2 breaks the regular grid (expected 1, step 0.5)"),
            "{m}"
        );
        // The outer variable changing inside a block.
        let mut outer = good.clone();
        outer[2] = row(0.5, 1.0);
        let m = error("grid_outer.csv", &file(&outer), &vars, &["f"], 5);
        assert!(
            m.ends_with("a = 0.5 breaks the regular grid (expected 0, step 1)"),
            "{m}"
        );
        // The outer variable going back.
        let back: Vec<String> = good[..4].iter().chain(&good[..4]).cloned().collect();
        let m = error("grid_back.csv", &file(&back), &vars, &["f"], 7);
        assert!(
            m.contains("a = 0 is not greater than the previous grid value 0"),
            "{m}"
        );
        // One inner value only, or one block only.
        let single_inner: Vec<String> = (0..3).map(|i| row(i as f64, 0.0)).collect();
        let m = error("grid_one_b.csv", &file(&single_inner), &vars, &["f"], 4);
        assert!(
            m.contains("`b` has 1 grid point(s); a table needs at least 2"),
            "{m}"
        );
        let m = error("grid_one_a.csv", &file(&good[..4]), &vars, &["f"], 6);
        assert!(m.contains("`a` has 1 grid point(s)"), "{m}");
    }

    #[test]
    fn too_few_points_and_empty_files_are_errors() {
        let m = error("one_point.csv", "# c\nx, z\n0, 1\n", &["x"], &["z"], 3);
        assert!(
            m.ends_with("`x` has 1 grid point(s); a table needs at least 2 per variable"),
            "{m}"
        );
        let m = error("header_only.csv", "# c\nx, z\n", &["x"], &["z"], 2);
        assert!(m.ends_with("the table has no data rows"), "{m}");
        let m = error("empty.csv", "", &["x"], &["z"], 1);
        assert!(m.ends_with("the table has no data rows"), "{m}");
    }

    #[test]
    fn byte_order_mark_and_crlf_line_ends_are_accepted() {
        let text = "\u{feff}# from a spreadsheet\r\nx,f\r\n0,1\r\n0.5,2\r\n1,zz\r\n";
        let m = error("crlf.csv", text, &["x"], &["f"], 5);
        assert!(m.contains("\"zz\" is not a number"), "{m}");
        let path = write("crlf_ok.csv", "\u{feff}x,f\r\n0,1\r\n0.5,2\r\n");
        let table = Table::from_csv(&path, &["x"], &["f"]).expect("valid table");
        assert!((table.eval_output(0, &[0.25]).value - 1.5).abs() < 1e-15);
    }

    #[test]
    fn line_numbers_count_comment_and_blank_lines() {
        let text = "# one\n\n# three\nx, z\n\n0, 1\n# seven\n0.5, 2\n\n1.0, zz\n";
        let m = error("lines.csv", text, &["x"], &["z"], 10);
        assert!(m.contains("\"zz\" is not a number"), "{m}");
    }

    #[test]
    fn a_table_has_one_or_two_variables() {
        let path = write("three_vars.csv", "a, b, c, f\n");
        let err = Table::from_csv(&path, &["a", "b", "c"], &["f"]).expect_err("3 variables");
        assert!(
            err.to_string()
                .contains("three_vars.csv: a table has 1 or 2 variables"),
            "{err}"
        );
        assert_eq!(err.path(), Some(path.as_path()));
    }
}
