//! Where a run's rows go as it goes (issue 11 item 2, "no lost runs"). A maneuver pushes every
//! row into a [`RowSink`] at each accepted state, so a run that fails at step `N` has already
//! handed over the rows of the states before it; the sink is then told why and when the run
//! stopped. [`CsvSink`] streams them to a CSV (buffered); [`ManeuverRun::columns`] keeps them
//! in memory for the metrics and for library users who want the rows back.
//!
//! The CSV convention: a header of `name [unit]`, one row per accepted state, numbers as
//! `{:?}` (the shortest text that reads back exactly). A run that failed ends with one comment
//! line `# stopped: <reason> at t = <t> s` after its last complete row; a finished run has no
//! comment line. Readers skip it with `comment='#'` (pandas `read_csv(..., comment='#')`,
//! the `csv` crate's `ReaderBuilder::comment(Some(b'#'))`, which `replay --inputs` and
//! `--compare` use).
//!
//! [`ManeuverRun::columns`]: crate::ManeuverRun::columns

use std::io::Write;

use serde::Serialize;
use vdyn_formulation::error::SolverError;
use vdyn_formulation::model::Model;
use vdyn_formulation::outputs::Channel;

/// Receives a run's rows as they are computed.
pub trait RowSink {
    /// Once, before the first row: the channels in column order.
    fn begin(&mut self, channels: &[Channel]) -> std::io::Result<()>;
    /// One accepted state: a value per channel, in the order of [`RowSink::begin`].
    fn row(&mut self, values: &[f64]) -> std::io::Result<()>;
    /// The run failed at `t` (s) for `reason` after the rows already pushed; the sink records
    /// it and makes the rows durable.
    fn stopped(&mut self, reason: &str, t: f64) -> std::io::Result<()>;
    /// The run ended normally: make the rows durable.
    fn finish(&mut self) -> std::io::Result<()>;
}

/// A sink that drops the rows (the run still keeps them in [`crate::ManeuverRun::columns`]).
#[derive(Debug, Default, Clone, Copy)]
pub struct Discard;

impl RowSink for Discard {
    fn begin(&mut self, _: &[Channel]) -> std::io::Result<()> {
        Ok(())
    }
    fn row(&mut self, _: &[f64]) -> std::io::Result<()> {
        Ok(())
    }
    fn stopped(&mut self, _: &str, _: f64) -> std::io::Result<()> {
        Ok(())
    }
    fn finish(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The comment line that ends the CSV of a failed run (one line: line breaks in `reason`
/// become spaces).
pub fn stop_comment(reason: &str, t: f64) -> String {
    let one_line: String = reason
        .chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .collect();
    format!("# stopped: {one_line} at t = {t:.6} s\n")
}

/// Rows streamed to a CSV through `csv::Writer`'s buffer: the file grows while the run goes,
/// and a failure leaves its rows plus the [`stop_comment`] on disk.
pub struct CsvSink<W: Write> {
    /// The CSV writer while rows come; after [`RowSink::stopped`] the bare writer, which has
    /// the comment line (`csv::Writer` writes records only).
    csv: Option<csv::Writer<W>>,
    bare: Option<W>,
    text: Vec<String>,
}

impl CsvSink<std::io::BufWriter<std::fs::File>> {
    /// A sink writing to a new file at `path` (truncated if it exists).
    pub fn create(path: &std::path::Path) -> std::io::Result<Self> {
        Ok(CsvSink::new(std::io::BufWriter::new(
            std::fs::File::create(path)?,
        )))
    }
}

impl<W: Write> CsvSink<W> {
    pub fn new(writer: W) -> CsvSink<W> {
        CsvSink {
            csv: Some(csv::Writer::from_writer(writer)),
            bare: None,
            text: Vec::new(),
        }
    }

    /// The writer, after flushing the rows into it.
    pub fn into_inner(self) -> std::io::Result<W> {
        match (self.csv, self.bare) {
            (Some(csv), _) => csv.into_inner().map_err(|e| e.into_error()),
            (None, Some(w)) => Ok(w),
            (None, None) => Err(lost()),
        }
    }

    fn writer(&mut self) -> std::io::Result<&mut csv::Writer<W>> {
        self.csv
            .as_mut()
            .ok_or_else(|| std::io::Error::other("a row after the run stopped"))
    }

    /// A header row of any names (`vdyn sim free` writes coordinates, not channels).
    pub fn header<I, S>(&mut self, names: I) -> std::io::Result<()>
    where
        I: IntoIterator<Item = S>,
        S: AsRef<[u8]>,
    {
        self.writer()?.write_record(names).map_err(csv_io)
    }

    /// A row of cells already formatted.
    pub fn record<I, S>(&mut self, cells: I) -> std::io::Result<()>
    where
        I: IntoIterator<Item = S>,
        S: AsRef<[u8]>,
    {
        self.writer()?.write_record(cells).map_err(csv_io)
    }
}

impl<W: Write> RowSink for CsvSink<W> {
    fn begin(&mut self, channels: &[Channel]) -> std::io::Result<()> {
        self.header(channels.iter().map(Channel::header))
    }

    fn row(&mut self, values: &[f64]) -> std::io::Result<()> {
        // `{:?}`: the shortest representation that reads back exactly.
        let mut text = std::mem::take(&mut self.text);
        text.clear();
        text.extend(values.iter().map(|v| format!("{v:?}")));
        let written = self.writer()?.write_record(&text).map_err(csv_io);
        self.text = text;
        written
    }

    fn stopped(&mut self, reason: &str, t: f64) -> std::io::Result<()> {
        // The comment goes after the last complete row: the CSV writer hands over its
        // writer with every row in it.
        let mut w = match (self.csv.take(), self.bare.take()) {
            (Some(csv), _) => csv.into_inner().map_err(|e| e.into_error())?,
            (None, Some(w)) => w,
            (None, None) => return Err(lost()),
        };
        let written = w
            .write_all(stop_comment(reason, t).as_bytes())
            .and_then(|()| w.flush());
        self.bare = Some(w);
        written
    }

    fn finish(&mut self) -> std::io::Result<()> {
        match (&mut self.csv, &mut self.bare) {
            (Some(csv), _) => csv.flush(),
            (None, Some(w)) => w.flush(),
            (None, None) => Err(lost()),
        }
    }
}

/// Which rows of a run are kept at an output rate (`vdyn sim --output-rate`): every row when
/// there is no rate, else the first row at or after each multiple of `1/rate` from the start
/// (within half a step) and always the last row, which the run's owner adds when
/// [`OutputSchedule::due`] left it out ([`OutputSchedule::last_pending`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputSchedule {
    period: Option<f64>,
    t0: f64,
    half_step: f64,
    next: u64,
    pending: bool,
}

impl OutputSchedule {
    /// From `t0` with steps of `dt`, `rate` rows per second (`None`: every row).
    pub fn new(t0: f64, dt: f64, rate: Option<f64>) -> OutputSchedule {
        OutputSchedule {
            period: rate.map(|r| 1.0 / r),
            t0,
            half_step: 0.5 * dt,
            next: 0,
            pending: false,
        }
    }

    /// Whether the row at `t` is kept. Times come in increasing order.
    pub fn due(&mut self, t: f64) -> bool {
        let Some(period) = self.period else {
            return true;
        };
        let due = t >= self.t0 + self.next as f64 * period - self.half_step;
        if due {
            // The next multiple after `t` (a rate above 1/dt keeps every row).
            self.next = ((t - self.t0 + self.half_step) / period).floor() as u64 + 1;
        }
        self.pending = !due;
        due
    }

    /// Whether the last row [`OutputSchedule::due`] was asked about was left out (the run's
    /// owner writes it at the end, or before a stop comment).
    pub fn last_pending(&self) -> bool {
        self.pending
    }
}

/// The writer went with a failed flush (reported then).
fn lost() -> std::io::Error {
    std::io::Error::other("the CSV writer was lost in an earlier write error")
}

fn csv_io(e: csv::Error) -> std::io::Error {
    match e.into_kind() {
        csv::ErrorKind::Io(io) => io,
        other => std::io::Error::other(format!("{other:?}")),
    }
}

/// What a failed step says about itself, for the metrics JSON: the typed fields of the
/// [`SolverError`] (Newton iterations, `‖f‖∞`, the coordinate named).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StepDiagnostics {
    /// `diverged`, `non_finite`, `non_finite_input`, `invalid_parameter`, or another
    /// [`SolverError`] kind.
    pub kind: &'static str,
    /// Newton iterations done in the failing step.
    pub iterations: Option<usize>,
    /// `‖f‖∞` of the last residual evaluated, N or N m.
    pub residual_norm: Option<f64>,
    /// The coordinate the failure names (a non-finite value's coordinate, the matrix row).
    pub coordinate: Option<String>,
    /// For a non-finite value: which quantity (`position`, `generalised force`, `tyre force`
    /// …); the input, body or element named otherwise.
    pub what: Option<String>,
}

impl StepDiagnostics {
    pub fn of(error: &SolverError) -> StepDiagnostics {
        match error {
            SolverError::Diverged {
                iteration,
                residual_norm,
                coordinate,
                ..
            } => StepDiagnostics {
                kind: "diverged",
                iterations: Some(*iteration),
                // A non-finite norm is not a JSON number: report none.
                residual_norm: residual_norm.filter(|r| r.is_finite()),
                coordinate: coordinate.clone(),
                what: None,
            },
            SolverError::NonFinite {
                quantity,
                coordinate,
                element,
                iteration,
                ..
            } => StepDiagnostics {
                kind: "non_finite",
                iterations: *iteration,
                coordinate: coordinate.as_ref().map(|c| c.to_string()),
                what: Some(match element {
                    Some(e) => format!("{quantity} of `{e}`"),
                    None => quantity.label().to_string(),
                }),
                ..StepDiagnostics::default()
            },
            SolverError::NonFiniteInput { name, .. } => StepDiagnostics {
                kind: "non_finite_input",
                what: Some(format!("input `{name}`")),
                ..StepDiagnostics::default()
            },
            SolverError::InvalidParameter { name, defect, .. } => StepDiagnostics {
                kind: "invalid_parameter",
                what: Some(format!("body `{name}`: {defect}")),
                ..StepDiagnostics::default()
            },
            SolverError::Degenerate { element, .. } => StepDiagnostics {
                kind: "degenerate",
                what: Some(element.clone()),
                ..StepDiagnostics::default()
            },
            SolverError::SettleFailed {
                iterations,
                residual,
                coordinate,
                ..
            } => StepDiagnostics {
                kind: "settle_failed",
                iterations: Some(*iterations),
                residual_norm: Some(*residual).filter(|r| r.is_finite()),
                coordinate: Some(coordinate.clone()),
                what: None,
            },
            SolverError::TableRange {
                table, variable, ..
            } => StepDiagnostics {
                kind: "table_range",
                coordinate: Some(variable.clone()),
                what: Some(table.clone()),
                ..StepDiagnostics::default()
            },
            SolverError::Unsupported(_) => StepDiagnostics {
                kind: "unsupported",
                ..StepDiagnostics::default()
            },
            SolverError::InvalidModel(_) => StepDiagnostics {
                kind: "invalid_model",
                ..StepDiagnostics::default()
            },
            SolverError::Dimension { what, .. } => StepDiagnostics {
                kind: "dimension",
                what: Some((*what).to_string()),
                ..StepDiagnostics::default()
            },
        }
    }
}

/// `error` with the coordinate it names spelled as in `model`: a generated module names its
/// coordinates by their Rust constants (`PHI_FL` for `phi_fl`), the generic solver by the
/// model's names; diagnostics of either solver name the model's coordinate.
pub fn with_model_coordinate(model: &Model, error: SolverError) -> SolverError {
    let model_name = |name: String| {
        model
            .coordinates
            .iter()
            .find(|c| c.name == name)
            .or_else(|| {
                model
                    .coordinates
                    .iter()
                    .find(|c| c.name.to_ascii_uppercase() == name)
            })
            .map_or(name, |c| c.name.clone())
    };
    match error {
        SolverError::NonFinite {
            quantity,
            coordinate: Some(name),
            element,
            t,
            iteration,
        } => SolverError::NonFinite {
            quantity,
            coordinate: Some(model_name(name.into_owned()).into()),
            element,
            t,
            iteration,
        },
        SolverError::Diverged {
            t,
            iteration,
            reason,
            residual_norm,
            coordinate: Some(name),
        } => SolverError::Diverged {
            t,
            iteration,
            reason,
            residual_norm,
            coordinate: Some(model_name(name)),
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_output_rate_keeps_one_row_per_period_and_flags_the_last() {
        let dt = 1e-3;
        let mut every = OutputSchedule::new(0.0, dt, None);
        assert!((0..10).all(|n| every.due(n as f64 * dt)));
        assert!(!every.last_pending());

        // 100 Hz at 1 ms: rows 0, 10, 20, ... of 0..=1234; the last (1.234 s) is pending.
        let mut s = OutputSchedule::new(0.0, dt, Some(100.0));
        let kept: Vec<usize> = (0..=1234).filter(|&n| s.due(n as f64 * dt)).collect();
        assert_eq!(kept.len(), 124);
        assert!(
            kept.iter().enumerate().all(|(k, &n)| n == 10 * k),
            "{kept:?}"
        );
        assert!(s.last_pending());
        assert!(s.due(1.240) && !s.last_pending());
        // A rate above 1/dt keeps every row.
        let mut fast = OutputSchedule::new(2.0, dt, Some(5000.0));
        assert!((0..100).all(|n| fast.due(2.0 + n as f64 * dt)));
    }

    #[test]
    fn a_failed_run_ends_with_one_comment_line_after_its_rows() {
        let mut sink = CsvSink::new(Vec::new());
        sink.header(["t [s]", "x [m]"]).unwrap();
        sink.row(&[0.0, 1.5]).unwrap();
        sink.row(&[0.001, 1e-20]).unwrap();
        sink.stopped("Newton diverged\nat step 2", 0.002).unwrap();
        let text = String::from_utf8(sink.into_inner().unwrap()).unwrap();
        assert_eq!(
            text,
            "t [s],x [m]\n0.0,1.5\n0.001,1e-20\n# stopped: Newton diverged at step 2 at t = 0.002000 s\n"
        );
        // A reader with `#` comments sees the rows only.
        let mut r = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        assert_eq!(r.records().count(), 2);
    }

    #[test]
    fn diagnostics_carry_the_typed_fields_of_a_divergence() {
        let e = SolverError::Diverged {
            t: 4.6,
            iteration: 3,
            reason: "singular".into(),
            residual_norm: Some(12.5),
            coordinate: Some("alpha_ra".into()),
        };
        let d = StepDiagnostics::of(&e);
        assert_eq!(
            (
                d.kind,
                d.iterations,
                d.residual_norm,
                d.coordinate.as_deref()
            ),
            ("diverged", Some(3), Some(12.5), Some("alpha_ra"))
        );
    }

    #[test]
    fn diagnostics_of_bad_numbers_name_the_coordinate_input_or_body() {
        use vdyn_formulation::error::NonFiniteQuantity;
        use vdyn_formulation::physical::BodyDefect;
        let e = SolverError::NonFinite {
            quantity: NonFiniteQuantity::GeneralisedForce,
            coordinate: Some("Z_WHEEL".into()),
            element: None,
            t: 0.5,
            iteration: Some(1),
        };
        let d = StepDiagnostics::of(&e);
        assert_eq!(
            (
                d.kind,
                d.iterations,
                d.coordinate.as_deref(),
                d.what.as_deref()
            ),
            (
                "non_finite",
                Some(1),
                Some("Z_WHEEL"),
                Some("generalised force")
            )
        );
        let e = SolverError::NonFinite {
            quantity: NonFiniteQuantity::TyreForce,
            coordinate: None,
            element: Some("tyre_fl".into()),
            t: 0.5,
            iteration: None,
        };
        let d = StepDiagnostics::of(&e);
        assert_eq!(d.what.as_deref(), Some("tyre force of `tyre_fl`"));
        let e = SolverError::NonFiniteInput {
            index: 0,
            name: "steering_wheel_angle".into(),
            value: f64::NAN,
            rate: 0.0,
            accel: 0.0,
            t: 1.0,
        };
        let d = StepDiagnostics::of(&e);
        assert_eq!(
            (d.kind, d.what.as_deref()),
            ("non_finite_input", Some("input `steering_wheel_angle`"))
        );
        let e = SolverError::InvalidParameter {
            index: 0,
            name: "chassis".into(),
            defect: BodyDefect::MassNotPositive { mass: -1.0 },
        };
        let d = StepDiagnostics::of(&e);
        assert_eq!(
            (d.kind, d.what.as_deref()),
            (
                "invalid_parameter",
                Some("body `chassis`: its mass -1 kg is not positive")
            )
        );
    }
}
