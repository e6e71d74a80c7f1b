//! `vdyn sim MODEL free --duration T [--inputs inputs.csv] [--state STATE.json] [-o out.csv]
//! [--solver generated|generic] [--params PARAMS.yaml] [--cache-dir DIR]`: integrates a model
//! (trapezoidal rule + Newton, the model's `dt`) on its generated code when `vdyn-generated`
//! holds a module of the model's structure (the default; it runs with the model file's
//! numbers), else on the generic solver (or, with `--solver generated`, on the model's C
//! compiled on demand into a cache: `vdyn_cache`, `--cache-dir`),
//! replaying inputs from a CSV, and writes `t`, every coordinate and its rate, and the Newton
//! iterations of each step.
//!
//! `vdyn sim MODEL NAME [options] [-o out.csv] [--plot out.svg] [--metrics m.json]
//! [--solver generated|generic] [--road ROAD.yaml] [--output-rate HZ]` runs the vehicle
//! maneuver NAME (`coast-down`, `step-steer`, `ramp-steer`, `sine-sweep`, `j-turn`,
//! `sine-with-dwell`, `brake`, `replay`: `vdyn_maneuver`) from settled straight running
//! (settled by the generic solver, then stepped by the chosen one) and writes the vehicle
//! channels (`vdyn_formulation::outputs`). Options are in the units people type (`--speed` km/h,
//! `--swa`/`--amplitude` deg, `--rate` deg/s, `--f0`/`--f1` Hz); files are SI. Each run mode is
//! a clap subcommand with only its own options, so clap rejects an option the mode does not
//! take (`--swa` with coast-down, `--inputs` with step-steer) with a usage message, exit 2.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use vdyn_formulation::model::Model;
use vdyn_formulation::outputs::coordinate_unit;
use vdyn_formulation::road::RoadSurface;
use vdyn_formulation::{Dynamics, GenericSimulation, InputSample, SolverError};
use vdyn_maneuver::input_replay::InputReplay;
use vdyn_maneuver::{CsvSink, RowSink};

use super::eval::StateFile;
use super::maneuver;
use super::CmdError;

#[derive(clap::Args)]
#[command(subcommand_value_name = "RUN", subcommand_help_heading = "Runs")]
pub struct SimArgs {
    /// The model (YAML).
    pub model: PathBuf,
    /// Output CSV (default: standard output); before or after RUN.
    #[arg(short = 'o', long = "output", global = true, value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// `generated` (the default when vdyn-generated has an up-to-date module for MODEL) or
    /// `generic` (the reference solver); before or after RUN.
    #[arg(long, value_enum, global = true)]
    pub solver: Option<Solver>,
    /// Where `--solver generated` keeps the models it compiles (a model without an
    /// up-to-date module in vdyn-generated is compiled to C by `$CC` or `cc` once and loaded
    /// from here after): default `$VDYN_CACHE`, else `$XDG_CACHE_HOME/vdyn` or
    /// `~/.cache/vdyn`. Before or after RUN.
    #[arg(long, global = true, value_name = "DIR")]
    pub cache_dir: Option<PathBuf>,
    /// The vehicle events that end the run: a comma-separated list of `rollover`,
    /// `spin_out`, `wheel_lift`, `off_road`, or `none` (default: rollover). A run that ends at
    /// a requested event is a successful run that ended early: exit status 0, its rows up to
    /// the event and a `# stopped: <event> at t = … s` line in the CSV, `"failed": false` and
    /// the event in the metrics' `stop_reason`. Near the singularity of the chassis' Cardan
    /// angles (|β| > 85°) every run stops, named `cardan_singularity`, also with `none`.
    #[arg(long, global = true, value_name = "EVENTS", value_parser = parse_stop_on)]
    pub stop_on: Option<vdyn_maneuver::StopOn>,
    /// Run on this road instead of the model's: a YAML file with the keys of a model's
    /// `road:` block (paths relative to it). Both solvers use it; the road is run-time data,
    /// so the generated module stays valid. Before or after RUN.
    #[arg(long, global = true, value_name = "ROAD.yaml")]
    pub road: Option<PathBuf>,
    /// Override numbers of the model file for this run: a YAML or JSON mapping from a key
    /// path of the model file to a number or a list of numbers, e.g.
    /// `{spring_fl.stiffness: 30000, chassis.mass: 5200, gravity: [0, 0, -9.80665]}` (a
    /// path starts with a top-level key or the name of a body, joint, force, signal or
    /// input; list items are named by their `name` or by their index). Both solvers run the
    /// changed model; the generated module still fits when the change is in numbers only.
    /// Before or after RUN.
    #[arg(long, global = true, value_name = "PARAMS.yaml")]
    pub params: Option<PathBuf>,
    /// Rows per simulated second in the CSV (and in what the metrics see): every step's
    /// row by default; with a rate, the rows nearest each `1/HZ` and always the last one.
    /// Before or after RUN.
    #[arg(long, global = true, value_name = "HZ")]
    pub output_rate: Option<f64>,
    /// What to run: a free run or a maneuver.
    #[command(subcommand)]
    pub run: SimRun,
}

#[derive(clap::Subcommand)]
pub enum SimRun {
    /// Integrate from a state (default: zero) for --duration, replaying inputs from a CSV.
    Free(FreeArgs),
    #[command(flatten)]
    Maneuver(maneuver::ManeuverCommand),
}

#[derive(clap::Args)]
pub struct FreeArgs {
    /// Simulated time, s.
    #[arg(long, value_name = "S")]
    pub duration: f64,
    /// Inputs to replay: a CSV with a `t` column (s) and input names (SI; linear
    /// interpolation); inputs not in it are 0.
    #[arg(long, value_name = "IN.csv")]
    pub inputs: Option<PathBuf>,
    /// Initial state, as for `vdyn eval` (default: all coordinates and rates 0 at t = 0).
    #[arg(long, value_name = "STATE.json")]
    pub state: Option<PathBuf>,
    /// Run summary JSON (steps, Newton iterations; on failure the stop reason, time and the
    /// failing step's diagnostics).
    #[arg(long, value_name = "OUT.json")]
    pub metrics: Option<PathBuf>,
}

fn parse_stop_on(text: &str) -> Result<vdyn_maneuver::StopOn, String> {
    vdyn_maneuver::StopOn::parse(text)
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solver {
    Generated,
    Generic,
}

/// A checked-in generated module that runs a model: its name and the model file's numbers
/// (`Plan::parameter_values`, the module's `Parameters::from_values` layout).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GeneratedModule {
    pub module: String,
    pub values: Vec<f64>,
}

impl GeneratedModule {
    /// The module at `t, q, q̇` with the model file's numbers, integrator settings and road
    /// (`road`: a `--road` override or the model's own, built at run time).
    pub(crate) fn simulation(
        &self,
        model: &Model,
        road: Option<&RoadSurface>,
        t: f64,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<Box<dyn Dynamics>, SolverError> {
        let i = &model.integrator;
        let settings = vdyn_runtime::compiled::StepSettings {
            dt: i.dt,
            max_iterations: i.max_iterations,
            tolerance: i.tolerance,
            max_halvings: i.max_halvings,
        };
        vdyn_generated::simulation_from_values(
            &self.module,
            &self.values,
            road.cloned(),
            settings,
            t,
            q,
            qd,
            inputs,
        )
        .unwrap_or_else(|| {
            Err(SolverError::InvalidModel(format!(
                "vdyn-generated has no module `{}`",
                self.module
            )))
        })
    }
}

/// The one place a run picks generated code for `model` (DESIGN §5, structure versus
/// numbers): the module of `vdyn-generated` whose `STRUCTURE_FINGERPRINT` equals that of the
/// model's plan as lowered now (vdyn-gen's version, kernels, folded zeros, table grids, tyre
/// kinds; no printing, ~0.1 s on the truck), run with the model file's numbers. A model that
/// differs from the checked-in one only in numbers (a spring rate, a mass, a table, a `.tir`
/// value) reuses the module. `Err` says why no module fits and what to do.
pub(crate) fn generated_module(model: &Model) -> Result<GeneratedModule, String> {
    let module = vdyn_gen::codegen::module_name(model);
    let Some(checked_in) = vdyn_generated::structure_fingerprint(&module) else {
        return Err(format!(
            "vdyn-generated has no module `{module}` (generate one with `vdyn-gen MODEL` into \
             generated/ and rebuild, or run `--solver generic`)"
        ));
    };
    let plan = vdyn_gen::codegen::lowered(model).map_err(|e| e.to_string())?;
    let fresh = plan.structure_fingerprint();
    if checked_in != fresh {
        return Err(format!(
            "generated/src/{module}.rs was generated for another structure of `{}` (structure \
             fingerprint 0x{checked_in:016x}, the model's is 0x{fresh:016x}: a joint, an element \
             or its kind, a table's grid, a tyre's kind or a number that is exactly zero \
             changed; `vdyn-gen MODEL --report` lists the folded zeros): regenerate it \
             (`vdyn-gen MODEL`) and rebuild vdyn, or run `--solver generic`",
            model.name
        ));
    }
    Ok(GeneratedModule {
        module,
        values: plan.parameter_values(),
    })
}

/// The solver a run uses: a generated module with the model file's numbers, the model's C
/// compiled on demand (vdyn-cache, also run with the model file's numbers), or the generic
/// solver.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum SolverChoice {
    Generated(GeneratedModule),
    Compiled {
        library: Arc<vdyn_cache::CompiledModel>,
    },
    Generic,
}

impl SolverChoice {
    pub(crate) fn name(&self) -> &'static str {
        match self {
            SolverChoice::Generated(_) | SolverChoice::Compiled { .. } => "generated",
            SolverChoice::Generic => "generic",
        }
    }

    /// The chosen solver of `model` at `t, q, q̇` with the inputs at `t`. `road`: the road
    /// the tyres run on when it is not the generated module's own (a `--road` override, or
    /// the model's; `model.road` already is its configuration), which the generated module
    /// takes as run-time data.
    pub(crate) fn simulation(
        &self,
        model: &Model,
        road: Option<&RoadSurface>,
        t: f64,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<Box<dyn Dynamics>, SolverError> {
        match self {
            SolverChoice::Generated(module) => module.simulation(model, road, t, q, qd, inputs),
            SolverChoice::Compiled { library } => match road {
                None => vdyn_cache::CompiledSimulation::new(library.clone(), t, q, qd, inputs)
                    .map(|s| Box::new(s) as Box<dyn Dynamics>),
                Some(_) => Err(SolverError::InvalidModel(
                    "--road: a model compiled on demand runs on its model file's road (the \
                     C backend's flat road is compiled in); `--solver generic` runs on any road"
                        .into(),
                )),
            },
            SolverChoice::Generic => GenericSimulation::new(model.clone(), t, q, qd, inputs)
                .map(|s| Box::new(s) as Box<dyn Dynamics>),
        }
    }
}

/// `--solver`: `generated` (the checked-in module when it is up to date, else the model's C
/// compiled into the cache `cache_dir`, `compiled_model`), `generic`, or by default generated
/// when the module is up to date (else generic, with a note on stderr).
pub(crate) fn choose_solver(
    requested: Option<Solver>,
    model: &Model,
    cache_dir: Option<&Path>,
) -> Result<SolverChoice, CmdError> {
    // The freshness check regenerates the module in memory (about 0.7 s for the truck): only
    // when the generated solver may be used.
    if requested == Some(Solver::Generic) {
        return Ok(SolverChoice::Generic);
    }
    match (requested, generated_module(model)) {
        (_, Ok(module)) => Ok(SolverChoice::Generated(module)),
        (Some(Solver::Generated), Err(_)) => Ok(SolverChoice::Compiled {
            library: compiled_model(model, cache_dir)?,
        }),
        (_, Err(why)) => {
            eprintln!("note: using the generic solver: {why}");
            Ok(SolverChoice::Generic)
        }
    }
}

/// `model` compiled to C and loaded from the cache `cache_dir` (`--cache-dir`, else the
/// default of `vdyn_cache::cache_dir`), compiled first on a miss.
pub(crate) fn compiled_model(
    model: &Model,
    cache_dir: Option<&Path>,
) -> Result<Arc<vdyn_cache::CompiledModel>, CmdError> {
    let cache = vdyn_cache::cache_dir(cache_dir).map_err(|e| format!("--solver generated: {e}"))?;
    vdyn_cache::compiled_model(model, &cache).map_err(|e| format!("--solver generated: {e}").into())
}

/// The model of a run and its solver: the model file (with the `--params` numbers, if any),
/// the solver chosen for it (the generated module's structure is checked against the model
/// as run, its own road included), then the `--road` override, if any, in place of the
/// model's road. Returns the road surface the generated solver runs on: the override's, or
/// the model's own built at run time (the road is run-time data, not structure).
pub(crate) fn model_and_solver(
    args: &SimArgs,
) -> Result<(Model, SolverChoice, Option<RoadSurface>), CmdError> {
    let mut model = super::params::load_model(&args.model, args.params.as_deref())?;
    let choice = choose_solver(args.solver, &model, args.cache_dir.as_deref())?;
    let road = match &args.road {
        Some(path) => {
            model.road = vdyn_model::load_road(path)?;
            let surface = vdyn_formulation::road::build(&model.road)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            Some(RoadSurface(std::sync::Arc::from(surface)))
        }
        None => match &choice {
            SolverChoice::Generated(_) if has_tyres(&model) => {
                let surface = vdyn_formulation::road::build(&model.road)
                    .map_err(|e| format!("{}: road: {e}", args.model.display()))?;
                Some(RoadSurface(std::sync::Arc::from(surface)))
            }
            _ => None,
        },
    };
    Ok((model, choice, road))
}

/// Whether the model has tyre elements (a road to run on).
pub(crate) fn has_tyres(model: &Model) -> bool {
    model
        .forces
        .iter()
        .any(|f| matches!(f.kind, vdyn_formulation::model::ForceKind::Tyre(_)))
}

/// `--output-rate`: rows per simulated second, positive and finite.
pub(crate) fn output_rate(args: &SimArgs) -> Result<Option<f64>, CmdError> {
    match args.output_rate {
        Some(hz) if !(hz.is_finite() && hz > 0.0) => Err(format!(
            "--output-rate must be a positive number of rows per second, not {hz}"
        )
        .into()),
        rate => Ok(rate),
    }
}

pub fn run(args: &SimArgs) -> Result<(), CmdError> {
    match &args.run {
        SimRun::Free(free) => free_run(args, free),
        SimRun::Maneuver(command) => maneuver::run(args, command),
    }
}

/// `vdyn sim MODEL free`: the model's own coordinates from a given state.
fn free_run(args: &SimArgs, free: &FreeArgs) -> Result<(), CmdError> {
    let duration = free.duration;
    if !(duration.is_finite() && duration > 0.0) {
        return Err(
            format!("--duration must be a positive number of seconds, not {duration}").into(),
        );
    }
    let (model, choice, road) = model_and_solver(args)?;
    // The file's lints before the run (DESIGN §7a; a free run has no settled state).
    let linter = vdyn_model::lint::Linter::read(&args.model)?;
    for lint in linter.static_lints(&model) {
        eprintln!("{lint}");
    }
    let rate = output_rate(args)?;
    let nq = model.nq();
    let names: Vec<&str> = model.inputs.iter().map(|i| i.name.as_str()).collect();
    let replay = match &free.inputs {
        Some(path) => Some(InputReplay::from_csv(path, &names)?),
        None => None,
    };
    let (t0, q0, qd0) = match &free.state {
        Some(path) => {
            let s = StateFile::read(path, &model)?;
            if !s.inputs.is_empty() || !s.input_rates.is_empty() {
                return Err(format!(
                    "{}: `vdyn sim` takes inputs from --inputs, not from the state file",
                    path.display()
                )
                .into());
            }
            (s.t, s.q, s.qd)
        }
        None => (0.0, vec![0.0; nq], vec![0.0; nq]),
    };
    let mut values = vec![0.0; names.len()];
    let mut rates = vec![0.0; names.len()];
    let mut samples = vec![InputSample::constant(0.0); names.len()];
    let mut sample_inputs = |t: f64, samples: &mut [InputSample]| {
        if let Some(r) = &replay {
            r.sample(t, &mut values, &mut rates);
        }
        for (s, (v, r)) in samples.iter_mut().zip(values.iter().zip(&rates)) {
            *s = InputSample {
                value: *v,
                rate: *r,
                accel: 0.0,
            };
        }
    };

    sample_inputs(t0, &mut samples);
    let mut solver = choice.simulation(&model, road.as_ref(), t0, &q0, &qd0, &samples)?;

    let sink: Box<dyn Write> = match &args.output {
        Some(path) => {
            Box::new(std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?)
        }
        None => Box::new(std::io::stdout().lock()),
    };
    let mut csv = CsvSink::new(std::io::BufWriter::new(sink));
    let mut header = vec!["t [s]".to_string()];
    for (k, c) in model.coordinates.iter().enumerate() {
        header.push(format!("{} [{}]", c.name, coordinate_unit(&model, k)));
    }
    for (k, c) in model.coordinates.iter().enumerate() {
        header.push(format!(
            "{}_rate [{}/s]",
            c.name,
            coordinate_unit(&model, k)
        ));
    }
    header.push("newton_iterations [-]".into());
    csv.header(&header)?;
    let mut row = Vec::with_capacity(header.len());
    // `{:?}` is the shortest representation that reads back exactly, with an exponent for
    // very small and very large values.
    let mut write_row = |csv: &mut CsvSink<_>, t: f64, state: &dyn Dynamics, iterations: usize| {
        row.clear();
        row.push(format!("{t:?}"));
        row.extend(state.q().iter().map(|v| format!("{v:?}")));
        row.extend(state.qd().iter().map(|v| format!("{v:?}")));
        row.push(iterations.to_string());
        csv.record(&row)
    };
    let dt = model.integrator.dt;
    let mut schedule = vdyn_maneuver::OutputSchedule::new(t0, dt, rate);
    schedule.due(t0);
    write_row(&mut csv, t0, solver.as_ref(), 0)?;
    // A vehicle's events, from the reference model at each accepted state (as in maneuvers).
    let mut events = FreeRunEvents::new(&model)?;
    if let Some(ev) = &mut events {
        ev.observe(&model, solver.as_ref(), &samples)?;
    }
    let stop_on = args.stop_on.unwrap_or_default();
    let mut event_stop = None;

    let steps = (duration / dt - 1e-9).ceil() as usize;
    let (mut total_iterations, mut max_iterations, mut unconverged) = (0usize, 0usize, 0usize);
    let (mut recovered, mut last_iterations) = (0usize, 0usize);
    let mut t_last = t0;
    for n in 1..=steps {
        let t = t0 + n as f64 * dt;
        sample_inputs(t, &mut samples);
        let report = match solver.step(&samples) {
            Ok(r) => r,
            Err(e) => {
                let e = vdyn_maneuver::sink::with_model_coordinate(&model, e);
                // The last accepted state's row, if the output rate left it out (the
                // solver's state is unchanged by the failed step).
                if schedule.last_pending() {
                    write_row(&mut csv, solver.time(), solver.as_ref(), last_iterations)?;
                }
                // The rows before the failure are on disk, then the stop reason as a `#`
                // comment line (vdyn_maneuver::sink).
                let reason = format!("step {n}: {e}");
                csv.stopped(&reason, t)?;
                if let Some(path) = &free.metrics {
                    write_json(
                        path,
                        &serde_json::json!({
                            "model": model.name,
                            "solver": choice.name(),
                            "stop_reason": reason,
                            "t_stop": t,
                            "failed": true,
                            "steps": n - 1,
                            "diagnostics": vdyn_maneuver::StepDiagnostics::of(&e),
                            "units": vdyn_maneuver::units::units_object(None),
                        }),
                    )?;
                }
                return Err(format!("step {n} (t = {t:.6} s): {e}").into());
            }
        };
        total_iterations += report.iterations;
        max_iterations = max_iterations.max(report.iterations);
        unconverged += usize::from(!report.converged);
        recovered += usize::from(report.recovered());
        last_iterations = report.iterations;
        t_last = t;
        if schedule.due(t) {
            write_row(&mut csv, t, solver.as_ref(), report.iterations)?;
        }
        if let Some(ev) = &mut events {
            let flags = ev.observe(&model, solver.as_ref(), &samples)?;
            if let Some(stop) = ev.monitor.stop(flags, stop_on, t) {
                event_stop = Some((n, stop));
                break;
            }
        }
    }
    // The last state reached is on record whatever the output rate.
    if schedule.last_pending() {
        write_row(&mut csv, t_last, solver.as_ref(), last_iterations)?;
    }
    let (steps, t_stop, stop_reason) = match &event_stop {
        Some((n, stop)) => {
            csv.stopped(stop.kind.name(), stop.t)?;
            (*n, stop.t, stop.reason())
        }
        None => {
            csv.finish()?;
            let t = t0 + steps as f64 * dt;
            (steps, t, format!("end of the run at {t:.3} s"))
        }
    };
    let reports = events.as_ref().map(|e| e.monitor.reports());
    if let Some(path) = &free.metrics {
        write_json(
            path,
            &serde_json::json!({
                "model": model.name,
                "solver": choice.name(),
                "stop_reason": stop_reason,
                "t_stop": t_stop,
                "failed": false,
                "events": reports,
                "stopped_at_event": event_stop.as_ref().map(|(_, s)| s.kind.name()),
                "steps": steps,
                "max_newton_iterations": max_iterations,
                "unconverged_steps": unconverged,
                "table_clamps": solver.table_clamps(),
                "units": vdyn_maneuver::units::units_object(None),
            }),
        )?;
    }
    eprintln!(
        "{} ({} solver): {steps} steps of {dt} s, Newton iterations per step: mean {:.2}, max {max_iterations}; \
         {unconverged} steps not converged to {}; {recovered} steps recovered by substeps; \
         {} table evaluations outside their range{}",
        model.name,
        choice.name(),
        total_iterations as f64 / steps.max(1) as f64,
        model.integrator.tolerance,
        solver.table_clamps(),
        range_exits_summary(&solver.table_range_exits())
    );
    for e in reports.iter().flatten() {
        eprintln!("  {}", e.line());
    }
    for lint in linter.place(&vdyn_maneuver::lint::table_findings(
        &solver.table_excursions(),
    )) {
        eprintln!("{lint}");
    }
    if let Some((_, stop)) = &event_stop {
        eprintln!("stopped at the event: {}", stop.reason());
    }
    Ok(())
}

/// The vehicle events of a free run: the output stage (the reference model at the solver's
/// accepted state) and the detector; `None` when the model is no vehicle.
struct FreeRunEvents {
    vehicle: vdyn_maneuver::Vehicle,
    stage: vdyn_maneuver::OutputStage,
    monitor: vdyn_maneuver::events::EventMonitor,
    /// The CoG point of the sideslip: the chassis' centre of mass (a free run has no settled
    /// state to take the whole vehicle's from).
    cog: nalgebra::Vector3<f64>,
}

impl FreeRunEvents {
    fn new(model: &Model) -> Result<Option<FreeRunEvents>, CmdError> {
        let Ok(vehicle) = vdyn_maneuver::Vehicle::from_model(model) else {
            return Ok(None);
        };
        Ok(Some(FreeRunEvents {
            stage: vdyn_maneuver::OutputStage::new(model)?,
            monitor: vdyn_maneuver::events::EventMonitor::new(model, &vehicle),
            cog: model.bodies[vehicle.chassis].com,
            vehicle,
        }))
    }

    fn observe(
        &mut self,
        model: &Model,
        solver: &dyn Dynamics,
        inputs: &[InputSample],
    ) -> Result<u32, CmdError> {
        self.stage.evaluate(model, solver, inputs)?;
        let motion = self.stage.motion(model, &self.vehicle, &self.cog);
        Ok(self.monitor.observe(&self.stage, &motion))
    }
}

/// ` (front_left: 12, steer_left: 3)`: the tables that were left, by element, with their
/// counts of evaluations outside the range (DESIGN §3); empty when none was.
pub fn range_exits_summary(exits: &[(String, u64)]) -> String {
    let left: Vec<String> = exits
        .iter()
        .filter(|(_, n)| *n > 0)
        .map(|(name, n)| format!("{name}: {n}"))
        .collect();
    if left.is_empty() {
        String::new()
    } else {
        format!(" ({})", left.join(", "))
    }
}

pub(crate) fn write_json(path: &std::path::Path, json: &serde_json::Value) -> Result<(), CmdError> {
    let text = serde_json::to_string_pretty(json)?;
    std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()).into())
}
