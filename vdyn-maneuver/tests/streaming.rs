//! No lost runs (issue 11 item 2): a maneuver's rows go into its sink as it runs, a failing
//! run leaves the rows before the failure plus a `# stopped:` comment line, and a finished
//! run's streamed CSV is exactly the in-memory run formatted as before.
//!
//! Run in release: `cargo test --release -p vdyn-maneuver --test streaming`.

use std::path::{Path, PathBuf};

use vdyn_formulation::model::Model;
use vdyn_maneuver::input_replay::InputReplay;
use vdyn_maneuver::{self as maneuver, Channel, CsvSink, Maneuver, Replay, RowSink, StepSteer};

fn truck() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/truck.yaml");
    vdyn_model::load_model(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-streaming-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The generic solver of `model` at a settled state.
fn generic_solver(
    model: &Model,
    t: f64,
    q: &[f64],
    qd: &[f64],
    inputs: &[vdyn_formulation::InputSample],
) -> Result<Box<dyn vdyn_formulation::Dynamics>, vdyn_formulation::SolverError> {
    vdyn_formulation::GenericSimulation::new(model.clone(), t, q, qd, inputs)
        .map(|s| Box::new(s) as Box<dyn vdyn_formulation::Dynamics>)
}

/// A [`CsvSink`] on a file that notes the file's size on disk when row `probe` arrives.
struct Probe {
    inner: CsvSink<std::io::BufWriter<std::fs::File>>,
    path: PathBuf,
    rows: usize,
    probe: usize,
    size_at_probe: Option<u64>,
}

impl RowSink for Probe {
    fn begin(&mut self, channels: &[Channel]) -> std::io::Result<()> {
        self.inner.begin(channels)
    }
    fn row(&mut self, values: &[f64]) -> std::io::Result<()> {
        self.rows += 1;
        if self.rows == self.probe {
            self.size_at_probe = Some(std::fs::metadata(&self.path)?.len());
        }
        self.inner.row(values)
    }
    fn stopped(&mut self, reason: &str, t: f64) -> std::io::Result<()> {
        self.inner.stopped(reason, t)
    }
    fn finish(&mut self) -> std::io::Result<()> {
        self.inner.finish()
    }
}

#[test]
fn rows_reach_the_disk_while_the_run_goes() {
    let model = truck();
    let mut step = StepSteer::new(60.0 / 3.6, 20f64.to_radians(), 400f64.to_radians()).unwrap();
    step.t_start = 0.05;
    step.duration = 0.6;
    let path = scratch("probe").join("run.csv");
    let mut sink = Probe {
        inner: CsvSink::create(&path).unwrap(),
        path: path.clone(),
        rows: 0,
        probe: 400,
        size_at_probe: None,
    };
    let run = maneuver::run_streaming(
        &model,
        &Maneuver::StepSteer(step),
        |t, q, qd, i| generic_solver(&model, t, q, qd, i),
        &mut sink,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(run.steps, 600);
    drop(sink.inner);
    let on_disk = sink.size_at_probe.expect("the probe row arrived");
    let total = std::fs::metadata(&path).unwrap().len();
    // Row 400 of 601: more than a buffer's worth of rows is already in the file, and the
    // rest came after.
    assert!(
        on_disk > 8192 && on_disk < total,
        "{on_disk} B on disk at row 400, {total} B at the end"
    );
}

/// The CSV as `vdyn sim` wrote it before streaming: the run's columns, rendered at the end.
fn csv_of_columns(run: &maneuver::ManeuverRun) -> Vec<u8> {
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(run.channels.iter().map(|c| c.header()))
        .unwrap();
    for i in 0..run.columns[0].len() {
        csv.write_record(run.columns.iter().map(|c| format!("{:?}", c[i])))
            .unwrap();
    }
    csv.into_inner().unwrap()
}

#[test]
fn a_finished_run_streams_the_csv_its_columns_make() {
    let model = truck();
    let mut step = StepSteer::new(80.0 / 3.6, 22f64.to_radians(), 400f64.to_radians()).unwrap();
    step.t_start = 0.02;
    step.duration = 0.1;
    let mut sink = CsvSink::new(Vec::new());
    let run = maneuver::run_streaming(
        &model,
        &Maneuver::StepSteer(step),
        |t, q, qd, i| generic_solver(&model, t, q, qd, i),
        &mut sink,
    )
    .unwrap();
    let streamed = sink.into_inner().unwrap();
    assert_eq!(run.columns[0].len(), 101);
    assert!(!streamed.contains(&b'#'));
    assert!(streamed == csv_of_columns(&run), "the streamed CSV differs");
}

/// Recorded inputs that brake the front-left wheel with 1e30 N m from just after 0.1 s:
/// the first Newton correction of step 101 (t = 0.101 s at dt = 1 ms) is huge, a divergence
/// of the wheel's spin `phi_fl`.
pub fn write_brake_spike(dir: &Path) -> PathBuf {
    let path = dir.join("spike.csv");
    std::fs::write(
        &path,
        "t,brake_torque_fl [N m]\n0,0\n0.1,0\n0.1005,1e30\n0.3,1e30\n",
    )
    .unwrap();
    path
}

#[test]
fn a_failing_run_leaves_the_rows_before_the_failure_and_the_reason() {
    let model = truck();
    let names: Vec<&str> = model.inputs.iter().map(|i| i.name.as_str()).collect();
    let spike = write_brake_spike(&scratch("spike"));
    let replay = Maneuver::Replay(Replay {
        speed: 30.0 / 3.6,
        inputs: InputReplay::from_csv(&spike, &names).unwrap(),
    });
    let mut sink = CsvSink::new(Vec::new());
    let err = maneuver::run_streaming(
        &model,
        &replay,
        |t, q, qd, i| generic_solver(&model, t, q, qd, i),
        &mut sink,
    )
    .expect_err("the spike makes Newton diverge");
    let maneuver::ManeuverError::Step { step, t, source } = &err else {
        panic!("not a step failure: {err}")
    };
    assert_eq!(*step, 101, "{err}");
    assert!((t - 0.101).abs() < 1e-12, "{err}");
    let d = maneuver::StepDiagnostics::of(source);
    assert_eq!(d.kind, "diverged", "{err}");
    assert_eq!(d.coordinate.as_deref(), Some("phi_fl"), "{err}");
    assert!(d.iterations.is_some_and(|i| i >= 1), "{d:?}");
    assert!(d.residual_norm.is_some_and(|r| r > 1e10), "{d:?}");

    let text = String::from_utf8(sink.into_inner().unwrap()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Header, rows t = 0 .. 0.100 s (steps 0..100), the comment line.
    assert_eq!(lines.len(), 1 + 101 + 1, "{}", lines.len());
    let last = lines[lines.len() - 1];
    assert!(
        last.starts_with("# stopped: step 101: Newton diverged")
            && last.ends_with("at t = 0.101000 s"),
        "{last}"
    );
    let t_last: f64 = lines[lines.len() - 2]
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((t_last - 0.1).abs() < 1e-12, "{t_last}");
    assert!(!text.to_lowercase().contains("nan"));
}
