//! The maneuver part of `vdyn sim` (`--maneuver NAME`): option parsing with unit conversion
//! (km/h, deg, deg/s on the command line; SI in the library and in files), the output CSV,
//! the metrics JSON and the plots.

use std::io::Write;
use std::path::{Path, PathBuf};

use vdyn_maneuver::input_replay::InputReplay;
use vdyn_maneuver::{
    self as maneuver, ramp_steer, replay, sine_sweep, step_steer, CoastDown, Maneuver, ManeuverRun,
    RampSteer, Replay, SineSweep, StepSteer,
};

use super::sim::{choose_solver, SimArgs};
use super::CmdError;
use crate::plot;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ManeuverName {
    CoastDown,
    StepSteer,
    RampSteer,
    SineSweep,
    Replay,
}

#[derive(Debug, Clone, Default, clap::Args)]
pub struct ManeuverArgs {
    /// Run a maneuver from settled straight running.
    #[arg(long, value_enum)]
    pub maneuver: Option<ManeuverName>,
    /// Speed, km/h (initial speed; held by the speed controller in the steer maneuvers).
    #[arg(long)]
    pub speed: Option<f64>,
    /// step-steer: steering-wheel angle, deg (positive: left).
    #[arg(long, allow_negative_numbers = true)]
    pub swa: Option<f64>,
    /// Steering-wheel rate, deg/s (step-steer: default 400; ramp-steer: default 4, negative
    /// steers right).
    #[arg(long, allow_negative_numbers = true)]
    pub rate: Option<f64>,
    /// sine-sweep: steering-wheel amplitude, deg.
    #[arg(long)]
    pub amplitude: Option<f64>,
    /// sine-sweep: start frequency, Hz (default 0.1).
    #[arg(long)]
    pub f0: Option<f64>,
    /// sine-sweep: end frequency, Hz (default 4).
    #[arg(long)]
    pub f1: Option<f64>,
    /// replay: a measurement to compare with (RMSE, NRMSE of every common signal).
    #[arg(long)]
    pub compare: Option<PathBuf>,
    /// SVG plot of the time histories (sine-sweep adds `<stem>_bode.svg`, ramp-steer
    /// `<stem>_ay_swa.svg`).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Metrics JSON.
    #[arg(long)]
    pub metrics: Option<PathBuf>,
}

const KMH: f64 = 1.0 / 3.6;

impl ManeuverArgs {
    /// Plain `vdyn sim` takes none of the maneuver options.
    pub fn reject_without_maneuver(&self) -> Result<(), CmdError> {
        let given = [
            ("--speed", self.speed.is_some()),
            ("--swa", self.swa.is_some()),
            ("--rate", self.rate.is_some()),
            ("--amplitude", self.amplitude.is_some()),
            ("--f0", self.f0.is_some()),
            ("--f1", self.f1.is_some()),
            ("--compare", self.compare.is_some()),
            ("--plot", self.plot.is_some()),
            ("--metrics", self.metrics.is_some()),
        ];
        match given.iter().find(|(_, g)| *g) {
            Some((flag, _)) => Err(format!("{flag} needs --maneuver").into()),
            None => Ok(()),
        }
    }
}

fn required(value: Option<f64>, flag: &str, maneuver: &str) -> Result<f64, CmdError> {
    value.ok_or_else(|| format!("--maneuver {maneuver} needs {flag}").into())
}

fn unused(args: &SimArgs, flags: &[&str], maneuver: &str) -> Result<(), CmdError> {
    let m = &args.maneuver;
    let given = [
        ("--swa", m.swa.is_some()),
        ("--rate", m.rate.is_some()),
        ("--amplitude", m.amplitude.is_some()),
        ("--f0", m.f0.is_some()),
        ("--f1", m.f1.is_some()),
        ("--compare", m.compare.is_some()),
        ("--inputs", args.inputs.is_some()),
    ];
    for (flag, is_given) in given {
        if is_given && !flags.contains(&flag) {
            return Err(format!("--maneuver {maneuver} does not take {flag}").into());
        }
    }
    Ok(())
}

/// The maneuver the options describe, in SI units. `input_names` are the model's inputs
/// (for replay).
pub fn maneuver_from_args(args: &SimArgs, input_names: &[&str]) -> Result<Maneuver, CmdError> {
    let m = &args.maneuver;
    let Some(name) = m.maneuver else {
        return Err("no --maneuver".into());
    };
    let deg = std::f64::consts::PI / 180.0;
    let positive_duration = |d: f64| -> Result<f64, CmdError> {
        if d.is_finite() && d > 0.0 {
            Ok(d)
        } else {
            Err(format!("--duration must be a positive number of seconds, not {d}").into())
        }
    };
    let maneuver = match name {
        ManeuverName::CoastDown => {
            unused(args, &[], "coast-down")?;
            let mut c = CoastDown::new(required(m.speed, "--speed", "coast-down")? * KMH)?;
            if let Some(d) = args.duration {
                c.max_duration = positive_duration(d)?;
            }
            Maneuver::CoastDown(c)
        }
        ManeuverName::StepSteer => {
            unused(args, &["--swa", "--rate"], "step-steer")?;
            let mut s = StepSteer::new(
                required(m.speed, "--speed", "step-steer")? * KMH,
                required(m.swa, "--swa", "step-steer")? * deg,
                m.rate.unwrap_or(step_steer::DEFAULT_RATE_DEG_S) * deg,
            )?;
            if let Some(d) = args.duration {
                s.duration = positive_duration(d)?;
            }
            Maneuver::StepSteer(s)
        }
        ManeuverName::RampSteer => {
            unused(args, &["--rate"], "ramp-steer")?;
            let mut r = RampSteer::new(
                required(m.speed, "--speed", "ramp-steer")? * KMH,
                m.rate.unwrap_or(ramp_steer::DEFAULT_RATE_DEG_S) * deg,
            )?;
            if let Some(d) = args.duration {
                r.max_duration = positive_duration(d)?;
            }
            Maneuver::RampSteer(r)
        }
        ManeuverName::SineSweep => {
            unused(args, &["--amplitude", "--f0", "--f1"], "sine-sweep")?;
            let sweep = match args.duration {
                Some(d) => positive_duration(d)?,
                None => sine_sweep::DEFAULT_SWEEP_DURATION,
            };
            Maneuver::SineSweep(SineSweep::new(
                required(m.speed, "--speed", "sine-sweep")? * KMH,
                required(m.amplitude, "--amplitude", "sine-sweep")? * deg,
                m.f0.unwrap_or(sine_sweep::DEFAULT_F0),
                m.f1.unwrap_or(sine_sweep::DEFAULT_F1),
                sweep,
            )?)
        }
        ManeuverName::Replay => {
            unused(args, &["--compare", "--inputs"], "replay")?;
            if args.duration.is_some() {
                return Err("--maneuver replay runs over its --inputs file: no --duration".into());
            }
            let Some(path) = &args.inputs else {
                return Err("--maneuver replay needs --inputs".into());
            };
            let speed = m.speed.unwrap_or(0.0);
            if !(speed.is_finite() && speed >= 0.0) {
                return Err(format!("--speed must be a speed in km/h ≥ 0, not {speed}").into());
            }
            Maneuver::Replay(Replay {
                speed: speed * KMH,
                inputs: InputReplay::from_csv(path, input_names)?,
            })
        }
    };
    Ok(maneuver)
}

pub fn run(args: &SimArgs) -> Result<(), CmdError> {
    let model = vdyn_model::load_model(&args.model)?;
    let names: Vec<&str> = model.inputs.iter().map(|i| i.name.as_str()).collect();
    let maneuver = maneuver_from_args(args, &names)?;
    let solver = choose_solver(args.solver, &model)?;
    let run = maneuver::run_with(&model, &maneuver, |t, q, qd, inputs| {
        solver.simulation(&model, t, q, qd, inputs)
    })?;
    write_csv(args.output.as_deref(), &run)?;
    eprintln!(
        "{} {} ({} solver): {} steps of {} s ({}), at most {} Newton iterations per step, {} steps not converged, {} clamped table evaluations",
        model.name,
        run.maneuver,
        solver.name(),
        run.steps,
        model.integrator.dt,
        run.stop_reason,
        run.max_newton_iterations,
        run.unconverged_steps,
        run.table_clamps
    );
    let metrics = maneuver::metrics(&maneuver, &run)?;
    let comparison = match &args.maneuver.compare {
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
                print!("{table}");
            } else {
                eprint!("{table}");
            }
            Some(c)
        }
        None => None,
    };
    if let Some(path) = &args.maneuver.metrics {
        let json = serde_json::json!({
            "maneuver": run.maneuver,
            "model": model.name,
            "solver": solver.name(),
            "stop_reason": run.stop_reason,
            "steps": run.steps,
            "max_newton_iterations": run.max_newton_iterations,
            "unconverged_steps": run.unconverged_steps,
            "table_clamps": run.table_clamps,
            "steering_ratio": run.steering_ratio,
            "wheelbase": run.wheelbase,
            "mass_eff": run.mass_eff,
            "metrics": metrics,
            "comparison": comparison,
        });
        let text = serde_json::to_string_pretty(&json)?;
        std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if let Some(path) = &args.maneuver.plot {
        write_plots(path, &model.name, &maneuver, &run, metrics.as_ref())?;
    }
    Ok(())
}

/// The CSV: `name [unit]` headers, one row per step, `{:?}` numbers (shortest exact).
fn write_csv(path: Option<&Path>, run: &ManeuverRun) -> Result<(), CmdError> {
    let sink: Box<dyn Write> = match path {
        Some(path) => {
            Box::new(std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?)
        }
        None => Box::new(std::io::stdout().lock()),
    };
    let mut csv = csv::Writer::from_writer(std::io::BufWriter::new(sink));
    csv.write_record(run.channels.iter().map(|c| c.header()))?;
    let rows = run.columns.first().map_or(0, Vec::len);
    let mut row: Vec<String> = Vec::with_capacity(run.channels.len());
    for i in 0..rows {
        row.clear();
        row.extend(run.columns.iter().map(|c| format!("{:?}", c[i])));
        csv.write_record(&row)?;
    }
    csv.flush()?;
    Ok(())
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
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        sim: SimArgs,
    }

    fn parse(args: &[&str]) -> Result<Maneuver, CmdError> {
        let cli = Cli::try_parse_from(std::iter::once("vdyn").chain(args.iter().copied()))?;
        maneuver_from_args(&cli.sim, &["steering_wheel_angle"])
    }

    #[test]
    fn options_in_kmh_deg_and_deg_per_s_become_si() {
        let deg = std::f64::consts::PI / 180.0;
        let Maneuver::StepSteer(s) = parse(&[
            "m.yaml",
            "--maneuver",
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
        let Maneuver::StepSteer(d) = parse(&[
            "m.yaml",
            "--maneuver",
            "step-steer",
            "--speed",
            "80",
            "--swa",
            "-5",
        ])
        .unwrap() else {
            panic!()
        };
        assert_eq!(d.rate, step_steer::DEFAULT_RATE_DEG_S * deg);
        assert_eq!(d.swa, -5.0 * deg);
        let Maneuver::RampSteer(r) =
            parse(&["m.yaml", "--maneuver", "ramp-steer", "--speed", "50"]).unwrap()
        else {
            panic!()
        };
        assert_eq!((r.speed, r.rate), (50.0 / 3.6, 4.0 * deg));
        let Maneuver::SineSweep(w) = parse(&[
            "m.yaml",
            "--maneuver",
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
        let Maneuver::CoastDown(c) =
            parse(&["m.yaml", "--maneuver", "coast-down", "--speed", "100"]).unwrap()
        else {
            panic!()
        };
        assert_eq!(c.speed, 100.0 / 3.6);
        assert_eq!(c.stop_speed, 5.0 / 3.6);
    }

    #[test]
    fn missing_or_foreign_options_are_errors() {
        let e = parse(&["m.yaml", "--maneuver", "step-steer", "--speed", "80"]).unwrap_err();
        assert!(e.to_string().contains("needs --swa"), "{e}");
        let e = parse(&[
            "m.yaml",
            "--maneuver",
            "coast-down",
            "--speed",
            "80",
            "--swa",
            "3",
        ])
        .unwrap_err();
        assert!(e.to_string().contains("does not take --swa"), "{e}");
        let e = parse(&["m.yaml", "--maneuver", "replay"]).unwrap_err();
        assert!(e.to_string().contains("needs --inputs"), "{e}");
        let e = parse(&[
            "m.yaml",
            "--maneuver",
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
