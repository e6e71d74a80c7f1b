//! Open-loop replay (seed Fig. 4): recorded inputs (steering-wheel angle, wheel torques, any
//! model input by name) drive the model from straight running at `speed`; with a
//! measurement, each signal it shares with the outputs is compared by RMSE and NRMSE (seed
//! Tables 2–7).

use std::collections::BTreeMap;
use std::path::Path;

use super::{ManeuverError, ManeuverRun};
use crate::input_replay::InputReplay;
use crate::metrics::{compare, Comparison};

#[derive(Debug, Clone)]
pub struct Replay {
    /// Initial forward speed, m/s (0: from rest).
    pub speed: f64,
    pub inputs: InputReplay,
}

impl Replay {
    /// The run covers the file's span, from `t = 0` or its first time if later.
    pub fn duration(&self) -> f64 {
        self.inputs.span().1
    }
}

/// RMSE and NRMSE of every column of the measurement `path` (header names, optional units in
/// brackets, SI) that is also an output channel, except `t`, by signal name.
pub fn compare_with(
    run: &ManeuverRun,
    path: &Path,
) -> Result<BTreeMap<String, Comparison>, ManeuverError> {
    let bad = |line: u64, message: String| ManeuverError::Measurement {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| bad(0, e.to_string()))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| bad(1, e.to_string()))?
        .iter()
        .map(|h| h.split('[').next().unwrap_or(h).trim().to_string())
        .collect();
    let t_col = header
        .iter()
        .position(|h| h == "t")
        .ok_or_else(|| bad(1, "no `t` column".into()))?;
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for record in reader.records() {
        let record =
            record.map_err(|e| bad(e.position().map_or(0, |p| p.line()), e.to_string()))?;
        let line = record.position().map_or(0, |p| p.line());
        for (k, cell) in record.iter().enumerate().take(header.len()) {
            let v: f64 = cell.parse().map_err(|_| {
                bad(
                    line,
                    format!("column `{}`: `{cell}` is not a number", header[k]),
                )
            })?;
            columns[k].push(v);
        }
    }
    let t_sim = run.column("t")?;
    let mut out = BTreeMap::new();
    for (k, name) in header.iter().enumerate() {
        if k == t_col {
            continue;
        }
        if let Ok(sim) = run.column(name) {
            let c = compare(t_sim, sim, &columns[t_col], &columns[k])?;
            out.insert(name.clone(), c);
        }
    }
    if out.is_empty() {
        return Err(bad(
            1,
            "no column names an output channel (e.g. `yaw_rate`, `ay`, `vx`)".into(),
        ));
    }
    Ok(out)
}
