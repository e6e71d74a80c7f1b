//! Replay of recorded inputs: a CSV with a `t` column and one column per model input,
//! linearly interpolated (the seed's open-loop validation feeds measured steering-wheel angle
//! and wheel torques this way, Fig. 4). Inputs the file does not name stay 0. The CSV a
//! maneuver writes can be replayed as it is: it holds every model input as a channel
//! (`outputs::channels`), and its other channels are passed over.

use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}:{line}: {message}")]
    Format {
        path: PathBuf,
        line: u64,
        message: String,
    },
}

/// Recorded inputs, column `k` driving model input `inputs[k]`.
#[derive(Debug, Clone)]
pub struct InputReplay {
    time: Vec<f64>,
    /// `(model input index, samples)` per replayed column.
    columns: Vec<(usize, Vec<f64>)>,
    /// `(model input index, order 1 or 2, samples)` of the `<input>_rate` and
    /// `<input>_accel` columns of a run's CSV (`outputs::channels`): the rate and
    /// acceleration the run was driven with, in place of the segments' slope and 0.
    derivatives: Vec<(usize, u8, Vec<f64>)>,
}

impl InputReplay {
    /// Reads `path`; `input_names` are the model's inputs in order. A column that is neither
    /// `t` nor an input name is an error (a misspelt input would otherwise be silently 0).
    pub fn from_csv(path: &Path, input_names: &[&str]) -> Result<InputReplay, ReplayError> {
        InputReplay::from_csv_with_outputs(path, input_names, &[])
    }

    /// As [`InputReplay::from_csv`], passing over the columns named in `outputs` that are not
    /// inputs (the other output channels of a run's CSV, so that it replays as written).
    pub fn from_csv_with_outputs(
        path: &Path,
        input_names: &[&str],
        outputs: &[&str],
    ) -> Result<InputReplay, ReplayError> {
        let format = |line: u64, message: String| ReplayError::Format {
            path: path.to_path_buf(),
            line,
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|source| ReplayError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header = reader
            .headers()
            .map_err(|e| format(1, e.to_string()))?
            .clone();
        // The header is the first line that is not a `#` comment.
        let header_line = 1 + text
            .lines()
            .take_while(|l| l.trim_start().starts_with('#'))
            .count() as u64;
        let mut t_column = None;
        let mut columns = Vec::new();
        let mut derivatives: Vec<(usize, usize, u8)> = Vec::new();
        let derivative_of = |bare: &str| {
            [("_rate", 1u8), ("_accel", 2)]
                .iter()
                .find_map(|(suffix, order)| {
                    let input = bare.strip_suffix(suffix)?;
                    Some((input_names.iter().position(|n| *n == input)?, *order))
                })
        };
        for (k, name) in header.iter().enumerate() {
            // A unit in brackets after the name is allowed: `steering_wheel_angle [rad]`.
            let bare = name.split('[').next().unwrap_or(name).trim();
            if bare == "t" {
                t_column = Some(k);
            } else if let Some(i) = input_names.iter().position(|n| *n == bare) {
                columns.push((k, i));
            } else if let Some((i, order)) = derivative_of(bare) {
                derivatives.push((k, i, order));
            } else if outputs.contains(&bare) {
                // an output channel of a run's CSV: not an input, nothing to replay
            } else {
                return Err(format(
                    header_line,
                    format!(
                        "column `{bare}` is not `t` nor an input of the model (inputs: {})",
                        input_names.join(", ")
                    ),
                ));
            }
        }
        let t_column = t_column.ok_or_else(|| format(header_line, "no `t` column".into()))?;
        let mut time = Vec::new();
        let mut samples: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
        let mut derivative_samples: Vec<Vec<f64>> = vec![Vec::new(); derivatives.len()];
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line());
                format(line, e.to_string())
            })?;
            let line = record.position().map_or(0, |p| p.line());
            let number = |k: usize| -> Result<f64, ReplayError> {
                let cell = record.get(k).unwrap_or("");
                match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(format(
                        line,
                        format!("column `{}`: `{cell}` is not a finite number", &header[k]),
                    )),
                }
            };
            let t = number(t_column)?;
            if let Some(&last) = time.last() {
                if t <= last {
                    return Err(format(
                        line,
                        format!("t = {t} does not increase (previous row t = {last})"),
                    ));
                }
            }
            time.push(t);
            for (s, &(k, _)) in samples.iter_mut().zip(&columns) {
                s.push(number(k)?);
            }
            for (s, &(k, _, _)) in derivative_samples.iter_mut().zip(&derivatives) {
                s.push(number(k)?);
            }
        }
        if time.len() < 2 {
            return Err(format(
                header_line,
                "at least two rows are needed to replay inputs".into(),
            ));
        }
        Ok(InputReplay {
            time,
            columns: columns.into_iter().map(|(_, i)| i).zip(samples).collect(),
            derivatives: derivatives
                .into_iter()
                .zip(derivative_samples)
                .map(|((_, i, order), s)| (i, order, s))
                .collect(),
        })
    }

    /// The time span the file covers.
    pub fn span(&self) -> (f64, f64) {
        (self.time[0], self.time[self.time.len() - 1])
    }

    /// Writes value and rate of every replayed input at `t` (held constant outside the span,
    /// piecewise linear inside, so the rate is the segment's slope). Does not allocate.
    ///
    /// Within [`SNAP`] of a segment of a row, the value is the row's sample itself: the rows
    /// of a run's CSV are stamped with the integrator's accumulated `t`, which differs from
    /// the `n·dt` a replay samples at by rounding only (~1e-12 s after 1000 steps of 1 ms),
    /// and replaying a run must feed back the inputs it was driven with, not an
    /// interpolation a few ulps off them.
    pub fn sample(&self, t: f64, values: &mut [f64], rates: &mut [f64]) {
        let n = self.time.len();
        let (t0, t1) = self.span();
        let (k, outside) = if t <= t0 {
            (0, true)
        } else if t >= t1 {
            (n - 2, true)
        } else {
            // Last k with time[k] <= t.
            (self.time.partition_point(|&tk| tk <= t) - 1, false)
        };
        let tc = t.clamp(t0, t1);
        let h = self.time[k + 1] - self.time[k];
        let w = (tc - self.time[k]) / h;
        for (i, s) in &self.columns {
            values[*i] = Self::at(s, k, w);
            rates[*i] = if outside { 0.0 } else { (s[k + 1] - s[k]) / h };
        }
        // the file's own rates, where it has them (a run's CSV): at a row and within the
        // span; held values beyond it have none
        let beyond = t < t0 - SNAP * h || t > t1 + SNAP * h;
        for (i, order, s) in &self.derivatives {
            if *order == 1 {
                rates[*i] = if beyond { 0.0 } else { Self::at(s, k, w) };
            }
        }
    }

    /// [`InputReplay::sample`] with the accelerations: the file's `<input>_accel` columns
    /// where it has them, else 0 (piecewise linear).
    pub fn sample_with_accel(
        &self,
        t: f64,
        values: &mut [f64],
        rates: &mut [f64],
        accels: &mut [f64],
    ) {
        self.sample(t, values, rates);
        for (i, _) in &self.columns {
            accels[*i] = 0.0;
        }
        let (t0, t1) = self.span();
        let n = self.time.len();
        let k = if t <= t0 {
            0
        } else if t >= t1 {
            n - 2
        } else {
            self.time.partition_point(|&tk| tk <= t) - 1
        };
        let h = self.time[k + 1] - self.time[k];
        let w = (t.clamp(t0, t1) - self.time[k]) / h;
        let beyond = t < t0 - SNAP * h || t > t1 + SNAP * h;
        for (i, order, s) in &self.derivatives {
            if *order == 2 {
                accels[*i] = if beyond { 0.0 } else { Self::at(s, k, w) };
            }
        }
    }

    /// Samples `s` at weight `w` into segment `k`: the row's sample within [`SNAP`] of it
    /// (`a + 1·(b − a)` may round off b), else linear.
    fn at(s: &[f64], k: usize, w: f64) -> f64 {
        if w <= SNAP {
            s[k]
        } else if w >= 1.0 - SNAP {
            s[k + 1]
        } else {
            s[k] + w * (s[k + 1] - s[k])
        }
    }
}

/// The fraction of a segment within which [`InputReplay::sample`] takes the row's sample:
/// far above the rounding of accumulated time stamps, far below any real sub-step time.
pub const SNAP: f64 = 1e-6;

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("vdyn-replay-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn interpolates_values_and_rates() {
        let p = write("ok.csv", "t,b [N m],a\n0,0,1\n1,10,1\n3,30,-1\n");
        let r = InputReplay::from_csv(&p, &["a", "b", "c"]).unwrap();
        let (mut v, mut d) = ([0.0; 3], [0.0; 3]);
        r.sample(2.0, &mut v, &mut d);
        assert_eq!(v, [0.0, 20.0, 0.0]);
        assert_eq!(d, [-1.0, 10.0, 0.0]);
        r.sample(5.0, &mut v, &mut d);
        assert_eq!(v, [-1.0, 30.0, 0.0]);
        assert_eq!(d, [0.0, 0.0, 0.0]);
        r.sample(0.5, &mut v, &mut d);
        assert_eq!(v[1], 5.0);
    }

    #[test]
    fn a_file_that_ends_with_the_stop_comment_of_a_failed_run_is_read() {
        // vdyn_maneuver::sink: a failed run's CSV ends with `# stopped: ...`.
        let text = format!(
            "t,a\n0,0\n1,2\n{}",
            crate::sink::stop_comment("step 2: Newton diverged, iteration 1", 2.0)
        );
        let p = write("stopped.csv", &text);
        let r = InputReplay::from_csv(&p, &["a"]).unwrap();
        assert_eq!(r.span(), (0.0, 1.0));
    }

    #[test]
    fn a_runs_rate_and_acceleration_columns_replace_the_slopes() {
        let p = write(
            "rates.csv",
            "t,a [rad],a_rate [rad/s],a_accel [rad/s^2]\n0,0,0.5,3\n1,1,1.5,-1\n",
        );
        let r = InputReplay::from_csv(&p, &["a"]).unwrap();
        let (mut v, mut d, mut dd) = ([0.0], [0.0], [0.0]);
        r.sample_with_accel(1.0, &mut v, &mut d, &mut dd);
        assert_eq!((v, d, dd), ([1.0], [1.5], [-1.0]));
        r.sample_with_accel(0.5, &mut v, &mut d, &mut dd);
        assert_eq!((v, d, dd), ([0.5], [1.0], [1.0]));
        // held beyond the end: no rate
        r.sample_with_accel(2.0, &mut v, &mut d, &mut dd);
        assert_eq!((v, d, dd), ([1.0], [0.0], [0.0]));
    }

    #[test]
    fn the_other_channels_of_a_run_are_passed_over() {
        let p = write("run.csv", "t [s],x [m],a [N m]\n0,5,1\n1,6,2\n");
        let r = InputReplay::from_csv_with_outputs(&p, &["a"], &["x", "a"]).unwrap();
        let (mut v, mut d) = ([0.0], [0.0]);
        r.sample(1.0, &mut v, &mut d);
        assert_eq!((v, d), ([2.0], [0.0]));
        // without them named, `x` is a misspelt input
        assert!(InputReplay::from_csv(&p, &["a"]).is_err());
    }

    #[test]
    fn errors_name_file_and_line() {
        let p = write("bad_col.csv", "t,steer\n0,0\n1,1\n");
        let e = InputReplay::from_csv(&p, &["swa"]).unwrap_err().to_string();
        assert!(e.contains("bad_col.csv:1") && e.contains("`steer`"), "{e}");
        let p = write("bad_num.csv", "t,swa\n0,0\n1,x\n");
        let e = InputReplay::from_csv(&p, &["swa"]).unwrap_err().to_string();
        assert!(e.contains("bad_num.csv:3") && e.contains("`x`"), "{e}");
        let p = write("bad_t.csv", "t,swa\n0,0\n0,1\n");
        let e = InputReplay::from_csv(&p, &["swa"]).unwrap_err().to_string();
        assert!(
            e.contains("bad_t.csv:3") && e.contains("does not increase"),
            "{e}"
        );
        let p = write("no_t.csv", "swa\n0\n1\n");
        let e = InputReplay::from_csv(&p, &["swa"]).unwrap_err().to_string();
        assert!(e.contains("no `t` column"), "{e}");
    }
}
