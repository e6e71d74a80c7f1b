//! The maneuver part of `vdyn sim` (`vdyn sim MODEL NAME`): option parsing with unit conversion
//! (km/h, deg, deg/s on the command line; SI in the library and in files), the output CSV,
//! the metrics JSON and the plots.

use std::io::Write;
use std::path::{Path, PathBuf};

use vdyn_maneuver::input_replay::InputReplay;
use vdyn_maneuver::{
    self as maneuver, j_turn, ramp_steer, replay, sine_sweep, sine_with_dwell, step_steer, Brake,
    CoastDown, JTurn, Maneuver, ManeuverRun, RampSteer, Replay, SineSweep, SineWithDwell,
    StepSteer,
};

use super::sim::{model_and_solver, output_rate, write_json, SimArgs};
use super::CmdError;
use crate::plot;

/// The maneuvers of `vdyn sim MODEL NAME`, each from settled straight running, each with only
/// the options it takes: clap rejects any other (exit 2, with the usage).
#[derive(Debug, Clone, clap::Subcommand)]
pub enum ManeuverCommand {
    /// Neutral coast-down from --speed to 5 km/h (road-load coefficients A, B, C).
    CoastDown(CoastDownArgs),
    /// ISO 7401 step steer at constant speed (yaw-rate gain, response times, overshoot).
    StepSteer(StepSteerArgs),
    /// ISO 4138 ramp steer at constant speed to the adhesion limit (understeer gradient).
    RampSteer(RampSteerArgs),
    /// Steering-wheel sine sweep at constant speed (H1 gain and phase, -3 dB bandwidth).
    SineSweep(SineSweepArgs),
    /// NHTSA J-turn: throttle released, steer at --rate to --swa and hold (peak ay, roll).
    JTurn(JTurnArgs),
    /// FMVSS 126 / ECE R13-H sine with dwell, throttle released (yaw-rate ratios at 1.0 s
    /// and 1.75 s after the end of steer, lateral displacement).
    SineWithDwell(SineWithDwellArgs),
    /// Braking from --speed at --decel to 1 km/h, straight or in a turn (--swa, ISO 7975):
    /// stopping distance, MFDD, yaw and lateral deviation.
    Brake(BrakeArgs),
    /// Measured inputs replayed from settled straight running at --speed.
    Replay(ReplayArgs),
}

/// The files every maneuver can write besides the CSV.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ManeuverFiles {
    /// SVG plot of the time histories (sine-sweep adds `<stem>_bode.svg`, ramp-steer
    /// `<stem>_ay_swa.svg`).
    #[arg(long, value_name = "OUT.svg")]
    pub plot: Option<PathBuf>,
    /// Metrics JSON.
    #[arg(long, value_name = "OUT.json")]
    pub metrics: Option<PathBuf>,
    /// Keep the energy ledger: channels `E_kin`, `E_pot`, `W_dampers`, `W_tyres`, `W_aero`,
    /// `W_inputs`, `W_actuators`, `energy_residual` (J) after the others, and `"energy"` (the
    /// final ledger and the largest |residual|) in the metrics.
    #[arg(long)]
    pub energy: bool,
}

#[derive(Debug, Clone, clap::Args)]
pub struct CoastDownArgs {
    /// Initial speed, km/h.
    #[arg(long, value_name = "KM/H")]
    pub speed: f64,
    /// Longest run, s (default: until 5 km/h or the library's limit).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub files: ManeuverFiles,
}

#[derive(Debug, Clone, clap::Args)]
pub struct StepSteerArgs {
    /// Speed, km/h (initial, then held by the speed controller).
    #[arg(long, value_name = "KM/H")]
    pub speed: f64,
    /// Steering-wheel angle of the step, deg (positive: left).
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        required_unless_present = "full_lock"
    )]
    pub swa: Option<f64>,
    /// Steer to the model's steering lock to the left (the end of its steering tables'
    /// range) instead of --swa.
    #[arg(long, conflicts_with = "swa")]
    pub full_lock: bool,
    /// Steering-wheel rate of the step, deg/s.
    #[arg(long, value_name = "DEG/S", default_value_t = step_steer::DEFAULT_RATE_DEG_S)]
    pub rate: f64,
    /// Length of the run, s.
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub files: ManeuverFiles,
}

#[derive(Debug, Clone, clap::Args)]
pub struct RampSteerArgs {
    /// Speed, km/h (initial, then held by the speed controller).
    #[arg(long, value_name = "KM/H")]
    pub speed: f64,
    /// Steering-wheel rate, deg/s (negative steers right).
    #[arg(
        long,
        value_name = "DEG/S",
        allow_negative_numbers = true,
        default_value_t = ramp_steer::DEFAULT_RATE_DEG_S
    )]
    pub rate: f64,
    /// Longest run, s (default: to the adhesion limit or the library's limit).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub files: ManeuverFiles,
}

#[derive(Debug, Clone, clap::Args)]
pub struct SineSweepArgs {
    /// Speed, km/h (initial, then held by the speed controller).
    #[arg(long, value_name = "KM/H")]
    pub speed: f64,
    /// Steering-wheel amplitude, deg.
    #[arg(long, value_name = "DEG")]
    pub amplitude: f64,
    /// Start frequency, Hz.
    #[arg(long, value_name = "HZ", default_value_t = sine_sweep::DEFAULT_F0)]
    pub f0: f64,
    /// End frequency, Hz.
    #[arg(long, value_name = "HZ", default_value_t = sine_sweep::DEFAULT_F1)]
    pub f1: f64,
    /// Length of the sweep, s.
    #[arg(long, value_name = "S", default_value_t = sine_sweep::DEFAULT_SWEEP_DURATION)]
    pub duration: f64,
    #[command(flatten)]
    pub files: ManeuverFiles,
}

#[derive(Debug, Clone, clap::Args)]
pub struct JTurnArgs {
    /// Entry speed, km/h (held until the start of steer, then the throttle is released).
    #[arg(long, value_name = "KM/H")]
    pub speed: f64,
    /// Steering-wheel angle, deg (positive: left).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub swa: f64,
    /// Steering-wheel rate, deg/s.
    #[arg(long, value_name = "DEG/S", default_value_t = j_turn::DEFAULT_RATE_DEG_S)]
    pub rate: f64,
    /// Length of the run, s.
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub files: ManeuverFiles,
}

#[derive(Debug, Clone, clap::Args)]
pub struct SineWithDwellArgs {
    /// Entry speed, km/h (held until the beginning of steer, then the throttle is released).
    #[arg(long, value_name = "KM/H")]
    pub speed: f64,
    /// Steering-wheel amplitude, deg (positive: left first).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub amplitude: f64,
    /// Sine frequency, Hz.
    #[arg(long, value_name = "HZ", default_value_t = sine_with_dwell::DEFAULT_FREQUENCY)]
    pub frequency: f64,
    /// Dwell at the second peak, s.
    #[arg(long, value_name = "S", default_value_t = sine_with_dwell::DEFAULT_DWELL)]
    pub dwell: f64,
    /// Length of the run, s (default: 3 s after the completion of steer).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub files: ManeuverFiles,
}

#[derive(Debug, Clone, clap::Args)]
pub struct BrakeArgs {
    /// Initial speed, km/h (held until braking starts).
    #[arg(long, value_name = "KM/H")]
    pub speed: f64,
    /// Deceleration demand, m/s².
    #[arg(long, value_name = "M/S^2")]
    pub decel: f64,
    /// The front axle's share of the braking force, 0..1 (default: its static load share).
    #[arg(long, value_name = "FRACTION")]
    pub front_share: Option<f64>,
    /// Brake in a turn (ISO 7975): the steering-wheel angle, deg (positive: left), reached
    /// at 400 deg/s from 1 s and held; braking starts 2 s after (default: straight).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub swa: Option<f64>,
    /// Longest run, s (default: until 1 km/h or the library's limit).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub files: ManeuverFiles,
}

#[derive(Debug, Clone, clap::Args)]
pub struct ReplayArgs {
    /// The inputs: a CSV with a `t` column (s) and input names (SI; linear interpolation).
    /// The run lasts as long as the file.
    #[arg(long, value_name = "IN.csv")]
    pub inputs: PathBuf,
    /// Speed of the settled straight running the replay starts from, km/h.
    #[arg(long, value_name = "KM/H", default_value_t = 0.0)]
    pub speed: f64,
    /// A measurement to compare with (RMSE, NRMSE of every common signal).
    #[arg(long, value_name = "MEASURED.csv")]
    pub compare: Option<PathBuf>,
    #[command(flatten)]
    pub files: ManeuverFiles,
}

const KMH: f64 = 1.0 / 3.6;

impl ManeuverCommand {
    /// The plot and metrics files asked for.
    pub fn files(&self) -> &ManeuverFiles {
        match self {
            ManeuverCommand::CoastDown(a) => &a.files,
            ManeuverCommand::StepSteer(a) => &a.files,
            ManeuverCommand::RampSteer(a) => &a.files,
            ManeuverCommand::SineSweep(a) => &a.files,
            ManeuverCommand::JTurn(a) => &a.files,
            ManeuverCommand::SineWithDwell(a) => &a.files,
            ManeuverCommand::Brake(a) => &a.files,
            ManeuverCommand::Replay(a) => &a.files,
        }
    }

    /// The measurement to compare with (replay only).
    pub fn compare(&self) -> Option<&Path> {
        match self {
            ManeuverCommand::Replay(a) => a.compare.as_deref(),
            _ => None,
        }
    }
}

/// The maneuver the options describe, in SI units. `input_names` are the model's inputs
/// (for replay), `output_names` the channels a run of it writes (a replayed run's CSV has
/// them too); `steering_lock` the model's (rad, for `--full-lock`).
pub fn maneuver_from_args(
    command: &ManeuverCommand,
    input_names: &[&str],
    output_names: &[&str],
    steering_lock: Option<f64>,
) -> Result<Maneuver, CmdError> {
    let deg = std::f64::consts::PI / 180.0;
    let positive_duration = |d: f64| -> Result<f64, CmdError> {
        if d.is_finite() && d > 0.0 {
            Ok(d)
        } else {
            Err(format!("--duration must be a positive number of seconds, not {d}").into())
        }
    };
    let maneuver = match command {
        ManeuverCommand::CoastDown(a) => {
            let mut c = CoastDown::new(a.speed * KMH)?;
            if let Some(d) = a.duration {
                c.max_duration = positive_duration(d)?;
            }
            Maneuver::CoastDown(c)
        }
        ManeuverCommand::StepSteer(a) => {
            let swa = match (a.swa, a.full_lock) {
                (_, true) => steering_lock.ok_or(
                    "--full-lock: the model's steering has no lock (no steered knuckle with a steering table)",
                )?,
                (Some(swa), false) => swa * deg,
                (None, false) => return Err("step-steer needs --swa or --full-lock".into()),
            };
            let mut s = StepSteer::new(a.speed * KMH, swa, a.rate * deg)?;
            if let Some(d) = a.duration {
                s.duration = positive_duration(d)?;
            }
            Maneuver::StepSteer(s)
        }
        ManeuverCommand::RampSteer(a) => {
            let mut r = RampSteer::new(a.speed * KMH, a.rate * deg)?;
            if let Some(d) = a.duration {
                r.max_duration = positive_duration(d)?;
            }
            Maneuver::RampSteer(r)
        }
        ManeuverCommand::SineSweep(a) => Maneuver::SineSweep(SineSweep::new(
            a.speed * KMH,
            a.amplitude * deg,
            a.f0,
            a.f1,
            positive_duration(a.duration)?,
        )?),
        ManeuverCommand::JTurn(a) => {
            let mut j = JTurn::new(a.speed * KMH, a.swa * deg, a.rate * deg)?;
            if let Some(d) = a.duration {
                j.steer.duration = positive_duration(d)?;
            }
            Maneuver::JTurn(j)
        }
        ManeuverCommand::SineWithDwell(a) => {
            let mut m = SineWithDwell::new(a.speed * KMH, a.amplitude * deg, a.frequency, a.dwell)?;
            if let Some(d) = a.duration {
                m.duration = positive_duration(d)?;
            }
            Maneuver::SineWithDwell(m)
        }
        ManeuverCommand::Brake(a) => {
            let mut b = Brake::new(a.speed * KMH, a.decel, a.front_share)?;
            if let Some(swa) = a.swa {
                b = b.in_turn(swa * deg)?;
            }
            if let Some(d) = a.duration {
                b.max_duration = positive_duration(d)?;
            }
            Maneuver::Brake(b)
        }
        ManeuverCommand::Replay(a) => {
            if !(a.speed.is_finite() && a.speed >= 0.0) {
                return Err(format!("--speed must be a speed in km/h ≥ 0, not {}", a.speed).into());
            }
            Maneuver::Replay(Replay {
                speed: a.speed * KMH,
                inputs: InputReplay::from_csv_with_outputs(&a.inputs, input_names, output_names)?,
            })
        }
    };
    Ok(maneuver)
}

pub fn run(args: &SimArgs, command: &ManeuverCommand) -> Result<(), CmdError> {
    let (model, solver, road) = model_and_solver(args)?;
    let options = maneuver::RunOptions {
        output_rate: output_rate(args)?,
        energy: command.files().energy,
        stop_on: args.stop_on.unwrap_or_default(),
    };
    let names: Vec<&str> = model.inputs.iter().map(|i| i.name.as_str()).collect();
    let lock = maneuver::Vehicle::from_model(&model)
        .ok()
        .and_then(|v| v.steering_lock(&model));
    let outputs = maneuver::output_channel_names(&model);
    let outputs: Vec<&str> = outputs.iter().map(String::as_str).collect();
    let maneuver = maneuver_from_args(command, &names, &outputs, lock)?;
    // The lints before the run (DESIGN §7a), on standard error: the file's, then the settled
    // state's (the maneuver's own settle, at its speed) with the ride heights and wheel loads.
    let linter = vdyn_model::lint::Linter::read(&args.model)?;
    let static_lints = linter.static_lints(&model);
    for lint in &static_lints {
        eprintln!("{lint}");
    }
    if maneuver::Vehicle::from_model(&model).is_ok() {
        // A settle that fails here fails the run's own settle too: reported there.
        if let Ok(settled) = vdyn_formulation::lint::settled_state(&model, maneuver.speed()) {
            for lint in linter.place(&settled.findings) {
                eprintln!("{lint}");
            }
            eprintln!("{}", settled.summary());
        }
    }
    // The rows stream to the CSV as the run goes: a failure leaves them on disk, with the
    // stop reason as a final `#` comment line (vdyn_maneuver::sink), and the metrics JSON
    // says why and when the run stopped.
    let mut sink = csv_sink(args.output.as_deref())?;
    let run = match maneuver::run_streaming_with(
        &model,
        &maneuver,
        &options,
        |t, q, qd, inputs| solver.simulation(&model, road.as_ref(), t, q, qd, inputs),
        &mut sink,
    ) {
        Ok(run) => run,
        Err(e) => {
            if let Some(path) = &command.files().metrics {
                let json = serde_json::json!({
                    "maneuver": maneuver.name(),
                    "model": model.name,
                    "solver": solver.name(),
                    "stop_reason": e.stop_reason(),
                    "t_stop": e.t_stop(),
                    "failed": true,
                    "steps": match &e {
                        maneuver::ManeuverError::Step { step, .. } => step - 1,
                        _ => 0,
                    },
                    "diagnostics": e.diagnostics(),
                    "metrics": null,
                    "units": maneuver::units::units_object(None),
                });
                write_json(path, &json)?;
            }
            // A settle that fails after lints fired: they are the likely cause.
            if let maneuver::ManeuverError::Solver(
                source @ vdyn_formulation::error::SolverError::SettleFailed { .. },
            ) = &e
            {
                return Err(
                    vdyn_model::lint::settle_failure(&source.to_string(), &static_lints).into(),
                );
            }
            return Err(e.into());
        }
    };
    drop(sink);
    eprintln!(
        "{} {} ({} solver): {} steps of {} s ({}), at most {} Newton iterations per step, {} steps not converged, {} steps recovered by substeps, {} table evaluations outside their range{}",
        model.name,
        run.maneuver,
        solver.name(),
        run.steps,
        model.integrator.dt,
        run.stop_reason,
        run.max_newton_iterations,
        run.unconverged_steps,
        run.recovered_steps,
        run.table_clamps,
        crate::cmd::sim::range_exits_summary(&run.table_range_exits)
    );
    for e in &run.events {
        eprintln!("  {}", e.line());
    }
    // The run-time lints: tables left (named, with the range reached), speed not held, tyre
    // loads outside the `.tir`'s range.
    for lint in linter.place(&maneuver::lint::run_findings(&model, &maneuver, &run)) {
        eprintln!("{lint}");
    }
    if let Some(stop) = &run.event_stop {
        eprintln!("stopped at the event: {}", stop.reason());
    }
    // A run that ended at an event may be too short for its maneuver's metrics: then they
    // are null and the JSON says why.
    let (metrics, metrics_error) = match maneuver::metrics(&maneuver, &run) {
        Ok(m) => (m, None),
        Err(e) if run.event_stop.is_some() => (None, Some(e.to_string())),
        Err(e) => return Err(e.into()),
    };
    let comparison = match command.compare() {
        Some(path) => {
            let c = replay::compare_with(&run, path)?;
            let mut table = String::from("signal                  RMSE           NRMSE\n");
            for (name, v) in &c {
                let nrmse = v
                    .nrmse
                    .map_or("-".to_string(), |x| format!("{:.3} %", 100.0 * x));
                table.push_str(&format!("{name:<22} {:<14.6e} {nrmse}\n", v.rmse));
            }
            // The CSV goes to standard output when there is no -o.
            if args.output.is_some() {
                std::io::stdout().lock().write_all(table.as_bytes())?;
            } else {
                eprint!("{table}");
            }
            Some(c)
        }
        None => None,
    };
    if let Some(path) = &command.files().metrics {
        let json = serde_json::json!({
            "maneuver": run.maneuver,
            "model": model.name,
            "solver": solver.name(),
            "stop_reason": run.stop_reason,
            "t_stop": run.column("t")?.last().copied().unwrap_or(0.0),
            "failed": false,
            "steps": run.steps,
            "max_newton_iterations": run.max_newton_iterations,
            "unconverged_steps": run.unconverged_steps,
            "recovered_steps": run.recovered_steps,
            "table_clamps": run.table_clamps,
            "table_range_exits": run
                .table_range_exits
                .iter()
                .map(|(name, n)| (name.clone(), serde_json::json!(n)))
                .collect::<serde_json::Map<_, _>>(),
            "steering_ratio": run.steering_ratio,
            "wheelbase": run.wheelbase,
            "mass_eff": run.mass_eff,
            "events": run.events,
            "stopped_at_event": run.event_stop.as_ref().map(|s| s.kind.name()),
            "metrics": metrics,
            "metrics_error": metrics_error,
            "comparison": comparison,
            "energy": run.energy,
            // The unit of every number above, by key path (docs/metrics.md).
            "units": maneuver::units::units_object(metrics.as_ref()),
        });
        write_json(path, &json)?;
    }
    if let Some(path) = &command.files().plot {
        write_plots(path, &model.name, &maneuver, &run, metrics.as_ref())?;
    }
    Ok(())
}

/// The CSV the rows stream into (`name [unit]` headers, one row per step, `{:?}` numbers):
/// the file `path`, else standard output.
fn csv_sink(
    path: Option<&Path>,
) -> Result<maneuver::CsvSink<std::io::BufWriter<Box<dyn Write>>>, CmdError> {
    let sink: Box<dyn Write> = match path {
        Some(path) => {
            Box::new(std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?)
        }
        None => Box::new(std::io::stdout().lock()),
    };
    Ok(maneuver::CsvSink::new(std::io::BufWriter::new(sink)))
}

/// A sibling of `path` with `suffix` added to its stem (`run.svg` → `run_bode.svg`).
fn sibling(path: &Path, suffix: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}_{suffix}.svg"))
}

/// Time histories are drawn from at most this many samples per line (every k-th sample):
/// a 150 s coast-down at 1 ms would otherwise make a 4 MB SVG.
const PLOT_SAMPLES: usize = 4000;

fn decimated(x: &[f64]) -> Vec<f64> {
    let stride = x.len().div_ceil(PLOT_SAMPLES).max(1);
    x.iter().step_by(stride).copied().collect()
}

fn write_plots(
    path: &Path,
    model: &str,
    maneuver: &Maneuver,
    run: &ManeuverRun,
    metrics: Option<&maneuver::ManeuverMetrics>,
) -> Result<(), CmdError> {
    let names: &[&str] = match maneuver {
        Maneuver::CoastDown(_) => &["vx", "ax", "pitch"],
        _ => &[
            "steering_wheel_angle",
            "vx",
            "yaw_rate",
            "ay",
            "sideslip",
            "roll",
        ],
    };
    let mut series = Vec::new();
    for name in names {
        let channel = run
            .channels
            .iter()
            .find(|c| c.name == *name)
            .ok_or_else(|| format!("no channel {name}"))?;
        series.push((
            channel.name.as_str(),
            channel.unit.as_str(),
            run.column(name)?,
        ));
    }
    let title = format!("{model}: {}", run.maneuver);
    plot::time_histories(path, &title, run.column("t")?, &series)?;
    match (maneuver, metrics) {
        (Maneuver::SineSweep(_), Some(maneuver::ManeuverMetrics::SineSweep(m))) => {
            plot::bode(
                &sibling(path, "bode"),
                &format!("{title}: yaw rate / steering-wheel angle"),
                &m.yaw_rate.frequency,
                &m.yaw_rate.gain,
                &m.yaw_rate.phase_deg,
            )?;
        }
        (Maneuver::RampSteer(_), _) => {
            let deg: Vec<f64> = decimated(run.column("steering_wheel_angle")?)
                .iter()
                .map(|x| x.to_degrees())
                .collect();
            plot::xy(
                &sibling(path, "ay_swa"),
                &format!("{title}: lateral acceleration"),
                "Steering-wheel angle [deg]",
                &deg,
                "Lateral acceleration [m/s²]",
                &decimated(run.column("ay")?),
            )?;
        }
        _ => {}
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cmd::sim::SimRun;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        sim: SimArgs,
    }

    fn parse_cli(args: &[&str]) -> Result<Cli, clap::Error> {
        Cli::try_parse_from(std::iter::once("vdyn").chain(args.iter().copied()))
    }

    fn parse(args: &[&str]) -> Result<Maneuver, CmdError> {
        let cli = parse_cli(args)?;
        let SimRun::Maneuver(command) = &cli.sim.run else {
            return Err("not a maneuver".into());
        };
        maneuver_from_args(command, &["steering_wheel_angle"], &[], Some(12.5))
    }

    #[test]
    fn options_in_kmh_deg_and_deg_per_s_become_si() {
        let deg = std::f64::consts::PI / 180.0;
        let Maneuver::StepSteer(s) = parse(&[
            "m.yaml",
            "step-steer",
            "--speed",
            "80",
            "--swa",
            "22",
            "--rate",
            "400",
        ])
        .unwrap() else {
            panic!("not a step steer")
        };
        assert_eq!(s.speed, 80.0 / 3.6);
        assert_eq!(s.swa, 22.0 * deg);
        assert_eq!(s.rate, 400.0 * deg);
        let Maneuver::StepSteer(d) =
            parse(&["m.yaml", "step-steer", "--speed", "80", "--swa", "-5"]).unwrap()
        else {
            panic!()
        };
        assert_eq!(d.rate, step_steer::DEFAULT_RATE_DEG_S * deg);
        assert_eq!(d.swa, -5.0 * deg);
        let Maneuver::RampSteer(r) = parse(&["m.yaml", "ramp-steer", "--speed", "50"]).unwrap()
        else {
            panic!()
        };
        assert_eq!((r.speed, r.rate), (50.0 / 3.6, 4.0 * deg));
        let Maneuver::SineSweep(w) = parse(&[
            "m.yaml",
            "sine-sweep",
            "--speed",
            "80",
            "--amplitude",
            "20",
            "--duration",
            "30",
        ])
        .unwrap() else {
            panic!()
        };
        assert_eq!(
            (w.amplitude, w.f0, w.f1, w.sweep_duration),
            (20.0 * deg, 0.1, 4.0, 30.0)
        );
        let Maneuver::CoastDown(c) = parse(&["m.yaml", "coast-down", "--speed", "100"]).unwrap()
        else {
            panic!()
        };
        assert_eq!(c.speed, 100.0 / 3.6);
        assert_eq!(c.stop_speed, 5.0 / 3.6);
        // --full-lock is the model's steering lock (12.5 rad given to `parse`)
        let Maneuver::StepSteer(l) =
            parse(&["m.yaml", "step-steer", "--speed", "10", "--full-lock"]).unwrap()
        else {
            panic!()
        };
        assert_eq!((l.speed, l.swa), (10.0 / 3.6, 12.5));
        let Maneuver::JTurn(j) =
            parse(&["m.yaml", "j-turn", "--speed", "100", "--swa", "-250"]).unwrap()
        else {
            panic!()
        };
        assert_eq!((j.steer.swa, j.steer.rate), (-250.0 * deg, 1000.0 * deg));
        let Maneuver::SineWithDwell(w) = parse(&[
            "m.yaml",
            "sine-with-dwell",
            "--speed",
            "80",
            "--amplitude",
            "270",
        ])
        .unwrap() else {
            panic!()
        };
        assert_eq!((w.amplitude, w.frequency, w.dwell), (270.0 * deg, 0.7, 0.5));
        let Maneuver::Brake(b) = parse(&[
            "m.yaml",
            "brake",
            "--speed",
            "80",
            "--decel",
            "6",
            "--front-share",
            "0.7",
        ])
        .unwrap() else {
            panic!()
        };
        assert_eq!(
            (b.speed, b.decel, b.front_share),
            (80.0 / 3.6, 6.0, Some(0.7))
        );
    }

    #[test]
    fn output_and_solver_go_before_or_after_the_run() {
        for args in [
            &[
                "m.yaml",
                "-o",
                "x.csv",
                "--solver",
                "generic",
                "coast-down",
                "--speed",
                "9",
            ][..],
            &[
                "m.yaml",
                "coast-down",
                "--speed",
                "9",
                "-o",
                "x.csv",
                "--solver",
                "generic",
            ][..],
        ] {
            let cli = parse_cli(args).unwrap();
            assert_eq!(
                cli.sim.output.as_deref(),
                Some(Path::new("x.csv")),
                "{args:?}"
            );
            assert_eq!(cli.sim.solver, Some(crate::cmd::sim::Solver::Generic));
        }
    }

    #[test]
    fn missing_or_foreign_options_are_usage_errors() {
        use clap::error::ErrorKind;
        let kind = |args: &[&str]| parse_cli(args).err().map(|e| e.kind());
        assert_eq!(
            kind(&["m.yaml", "step-steer", "--speed", "80"]),
            Some(ErrorKind::MissingRequiredArgument)
        );
        assert_eq!(
            kind(&["m.yaml", "coast-down", "--speed", "80", "--swa", "3"]),
            Some(ErrorKind::UnknownArgument)
        );
        assert_eq!(
            kind(&[
                "m.yaml",
                "step-steer",
                "--speed",
                "80",
                "--swa",
                "3",
                "--inputs",
                "a.csv"
            ]),
            Some(ErrorKind::UnknownArgument)
        );
        assert_eq!(
            kind(&["m.yaml", "replay"]),
            Some(ErrorKind::MissingRequiredArgument)
        );
        assert_eq!(
            kind(&["m.yaml", "free"]),
            Some(ErrorKind::MissingRequiredArgument)
        );
        assert_eq!(
            kind(&[
                "m.yaml",
                "step-steer",
                "--speed",
                "80",
                "--swa",
                "3",
                "--state",
                "s.json"
            ]),
            Some(ErrorKind::UnknownArgument)
        );
        assert_eq!(
            kind(&[
                "m.yaml",
                "step-steer",
                "--speed",
                "10",
                "--swa",
                "30",
                "--full-lock"
            ]),
            Some(ErrorKind::ArgumentConflict)
        );
        assert_eq!(
            kind(&["m.yaml", "brake", "--speed", "80"]),
            Some(ErrorKind::MissingRequiredArgument)
        );
        // The old spelling is gone: a maneuver is named by its subcommand.
        assert!(parse_cli(&["m.yaml", "--maneuver", "coast-down", "--speed", "80"]).is_err());
        // Values the library refuses are still named.
        let e = parse(&[
            "m.yaml",
            "sine-sweep",
            "--speed",
            "80",
            "--amplitude",
            "2",
            "--f0",
            "3",
            "--f1",
            "1",
        ])
        .unwrap_err();
        assert!(e.to_string().contains("f1"), "{e}");
    }
}
