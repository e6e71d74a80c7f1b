//! Height grid road read from CSV: a matrix of heights on x-y nodes.
//!
//! ```text
//! # comment lines start with '#'
//! x\y,  -1.0,  0.0,   1.0      <- first row: any label, then the y of each column \[m\]
//! 0.0,  0.000, 0.010, 0.000    <- then one row per x \[m\]: x, heights z(x, y_j) \[m\]
//! 0.5,  0.002, 0.012, 0.001
//! ```
//!
//! Axes must increase strictly; bicubic interpolation needs them uniform. Off the grid the
//! road is absent (`None`); so is any cell touching a node written `nan`.

use std::path::Path;

use super::analytic::HeightField;
use super::config::GridInterpolation;
use super::grid2d::{Axis, Grid2};
use super::RoadError;

/// Reads a height grid CSV; errors name the file and line.
pub fn read_height_grid(path: &Path, interpolation: GridInterpolation) -> Result<Grid2, RoadError> {
    let text = crate::files::read_text(path).map_err(|e| RoadError::io(path, e))?;
    parse_height_grid(path, &text, interpolation)
}

/// Parses height grid CSV text (`path` only names the source in errors: generated code
/// embeds the file's text and reads no file).
pub fn parse_height_grid(
    path: &Path,
    text: &str,
    interpolation: GridInterpolation,
) -> Result<Grid2, RoadError> {
    let mut ys: Option<(Vec<f64>, usize)> = None;
    let mut xs = Vec::new();
    let mut xs_lines = Vec::new();
    let mut z = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let content = raw.trim_end_matches('\r');
        if content.trim().is_empty() || content.trim_start().starts_with('#') {
            continue;
        }
        // Fields with the 1-based column where each starts.
        let mut fields = Vec::new();
        let mut at = 0;
        for f in content.split(',') {
            let lead = f.len() - f.trim_start().len();
            fields.push((f.trim(), at + lead + 1));
            at += f.len() + 1;
        }
        let number = |(field, column): (&str, usize)| -> Result<f64, RoadError> {
            field.parse::<f64>().map_err(|_| {
                RoadError::parse(
                    path,
                    line,
                    column,
                    format!("expected a number, found `{field}`"),
                )
            })
        };
        match &ys {
            None => {
                let values = fields
                    .iter()
                    .skip(1)
                    .map(|&f| number(f))
                    .collect::<Result<Vec<_>, _>>()?;
                if values.len() < 2 {
                    return Err(RoadError::parse(
                        path,
                        line,
                        1,
                        "the first row needs a label and at least two y values",
                    ));
                }
                ys = Some((values, line));
            }
            Some((y, _)) => {
                if fields.len() != y.len() + 1 {
                    return Err(RoadError::parse(
                        path,
                        line,
                        1,
                        format!(
                            "{} fields, expected {} (x and one height per y)",
                            fields.len(),
                            y.len() + 1
                        ),
                    ));
                }
                xs.push(number(fields[0])?);
                xs_lines.push(line);
                for &f in &fields[1..] {
                    z.push(if f.0.eq_ignore_ascii_case("nan") {
                        f64::NAN
                    } else {
                        number(f)?
                    });
                }
            }
        }
    }
    let (y, y_line) = ys.ok_or_else(|| {
        RoadError::file(
            path,
            "no data: expected a row of y values, then rows of x and heights",
        )
    })?;
    let y_axis = Axis::new(y).map_err(|k| {
        RoadError::parse(
            path,
            y_line,
            1,
            format!("y value {} is not above the one before", k + 1),
        )
    })?;
    if xs.len() < 2 {
        return Err(RoadError::file(
            path,
            format!("{} rows of heights, need at least 2", xs.len()),
        ));
    }
    let x_axis = Axis::new(xs)
        .map_err(|k| RoadError::parse(path, xs_lines[k], 1, "x is not above the row before"))?;
    Grid2::new(x_axis, y_axis, z, interpolation).map_err(|m| RoadError::file(path, m))
}

impl HeightField for Grid2 {
    #[inline]
    fn evaluate(&self, x: f64, y: f64) -> Option<(f64, [f64; 2])> {
        Grid2::evaluate(self, x, y)
    }
}
