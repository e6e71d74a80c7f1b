//! `vdyn bench MODEL [--steps N] [--warmup W] [--state FILE] [--json]`: times, in one run, the
//! generic solver's step, the generated Rust step (both through `Dynamics`) and the generated
//! C step (`<m>_step`, linked by build.rs from generated/c) from the same initial state, and
//! prints µs per step (median, mean, 99th and 99.9th percentiles, worst, steps over 3× the
//! median), their ratio, the real-time factor and the Newton iterations per step. The timed
//! steps are taken in rounds (`--rounds`), the solvers in turn in each round.
//!
//! A vehicle (a model with a free chassis and tyres) starts settled in straight running at
//! 80 km/h (`vdyn_formulation::initial_state::settle_at_speed`) and coasts with every input at zero;
//! any other model starts from the zero state or `--state FILE` (as `vdyn sim`).

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use vdyn_formulation::initial_state::settle_at_speed;
use vdyn_formulation::model::Model;
use vdyn_formulation::vehicle::Vehicle;
use vdyn_formulation::{Data, Dynamics, GenericSimulation, InputSample};

use super::eval::StateFile;
use super::sim::generated_module;
use super::CmdError;

/// The benchmark speed of a vehicle, km/h (the settled straight run).
pub const VEHICLE_SPEED_KMH: f64 = 80.0;

#[derive(clap::Args)]
pub struct BenchArgs {
    /// The model (YAML).
    pub model: PathBuf,
    /// Timed steps of each solver.
    #[arg(long, default_value_t = 10_000)]
    pub steps: usize,
    /// Untimed steps before timing (caches, branch predictors, CPU clock).
    #[arg(long, default_value_t = 200)]
    pub warmup: usize,
    /// Initial state of a model that is not a vehicle, as for `vdyn eval` (default: zero).
    #[arg(long)]
    pub state: Option<PathBuf>,
    /// The timed steps are split into this many rounds, each solver timed in turn in every
    /// round (after its warm-up), so that load changes during the run reach all alike.
    #[arg(long, default_value_t = 5)]
    pub rounds: usize,
    /// One line of JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// `generated`: a model without an up-to-date module in vdyn-generated is compiled to C
    /// on demand (as `vdyn sim --solver generated`) and timed in the `compiled C` row in place
    /// of the generated Rust's. Default: the checked-in generated code only.
    #[arg(long, value_enum)]
    pub solver: Option<super::sim::Solver>,
    /// The compile cache of `--solver generated` (as `vdyn sim --cache-dir`).
    #[arg(long, value_name = "DIR")]
    pub cache_dir: Option<PathBuf>,
}

/// Timings of one solver over the timed steps.
#[derive(Debug, Clone, PartialEq)]
pub struct StepTimes {
    pub median_us: f64,
    pub mean_us: f64,
    /// 99th and 99.9th percentiles of the step time.
    pub p99_us: f64,
    pub p999_us: f64,
    pub worst_us: f64,
    /// Steps that took more than 3 times the median (issue 4's worst-step bound).
    pub over_3x_median: usize,
    pub mean_iterations: f64,
    pub max_iterations: usize,
    /// Steps whose Newton iteration stopped at `max_iterations` without converging.
    pub unconverged: usize,
}

/// The step times and Newton iterations of one solver, collected over the rounds.
struct Samples {
    what: &'static str,
    nanos: Vec<f64>,
    iterations: Vec<usize>,
    unconverged: usize,
}

impl Samples {
    /// Room for `steps` timed steps, so that the timed loop does not allocate.
    fn new(what: &'static str, steps: usize) -> Samples {
        Samples {
            what,
            nanos: Vec::with_capacity(steps),
            iterations: Vec::with_capacity(steps),
            unconverged: 0,
        }
    }

    /// Runs `warmup` untimed then `steps` timed calls of `step` (one step: Newton iterations
    /// and convergence, or the error).
    fn run(
        &mut self,
        mut step: impl FnMut() -> Result<(usize, bool), String>,
        warmup: usize,
        steps: usize,
    ) -> Result<(), CmdError> {
        for n in 1..=warmup {
            step().map_err(|e| format!("{} solver, warm-up step {n}: {e}", self.what))?;
        }
        for _ in 0..steps {
            let start = Instant::now();
            let report = step();
            let elapsed = start.elapsed();
            let (used, converged) = report.map_err(|e| {
                format!(
                    "{} solver, timed step {}: {e}",
                    self.what,
                    self.nanos.len() + 1
                )
            })?;
            self.nanos.push(elapsed.as_nanos() as f64);
            self.iterations.push(used);
            self.unconverged += usize::from(!converged);
        }
        Ok(())
    }

    fn times(mut self) -> StepTimes {
        let steps = self.nanos.len().max(1);
        let mean_us = self.nanos.iter().sum::<f64>() / steps as f64 * 1e-3;
        self.nanos.sort_by(f64::total_cmp);
        let at = |fraction: f64| {
            self.nanos
                .get(((steps - 1) as f64 * fraction).round() as usize)
                .copied()
                .unwrap_or(0.0)
                * 1e-3
        };
        let median_us = if steps % 2 == 1 {
            at(0.5)
        } else {
            0.5 * (self.nanos[steps / 2 - 1] + self.nanos[steps / 2]) * 1e-3
        };
        StepTimes {
            median_us,
            mean_us,
            p99_us: at(0.99),
            p999_us: at(0.999),
            worst_us: self.nanos.last().copied().unwrap_or(0.0) * 1e-3,
            over_3x_median: self
                .nanos
                .iter()
                .filter(|&&n| n * 1e-3 > 3.0 * median_us)
                .count(),
            mean_iterations: self.iterations.iter().sum::<usize>() as f64 / steps as f64,
            max_iterations: self.iterations.iter().copied().max().unwrap_or(0),
            unconverged: self.unconverged,
        }
    }
}

/// One step of a solver through `Dynamics`.
fn dynamics_step<'a>(
    solver: &'a mut dyn Dynamics,
    inputs: &'a [InputSample],
) -> impl FnMut() -> Result<(usize, bool), String> + 'a {
    move || {
        solver
            .step(inputs)
            .map(|r| (r.iterations, r.converged))
            .map_err(|e| e.to_string())
    }
}

/// One step of the generated C.
fn c_step<'a>(
    c: &'a mut dyn crate::c_models::CModel,
    inputs: &'a [InputSample],
) -> impl FnMut() -> Result<(usize, bool), String> + 'a {
    move || {
        let status = c.step(inputs);
        match status.code {
            0 | 1 => Ok((status.iterations as usize, status.code == 0)),
            code => Err(format!("C step status {code} ({status:?})")),
        }
    }
}

/// The timed steps split into `rounds` rounds of (nearly) equal size.
fn round_sizes(steps: usize, rounds: usize) -> Vec<usize> {
    let rounds = rounds.clamp(1, steps.max(1));
    (0..rounds)
        .map(|r| steps / rounds + usize::from(r < steps % rounds))
        .collect()
}

/// The generated C of `model` linked into this binary, when it was generated for the model's
/// structure (its `<MODEL>_STRUCTURE_FINGERPRINT` is the plan's as lowered now), with the
/// model file's numbers (`<m>_params_from_values`) and integrator settings; else why not.
fn c_model(model: &Model) -> Result<Box<dyn crate::c_models::CModel>, String> {
    let module = vdyn_gen::codegen::module_name(model);
    let linked = crate::c_models::structure_fingerprint(&module)
        .ok_or_else(|| format!("no generated C for `{module}` in this build"))?;
    let plan = vdyn_gen::codegen::lowered(model).map_err(|e| format!("the model has no C: {e}"))?;
    if linked != plan.structure_fingerprint() {
        return Err(format!(
            "generated/c/{module}.c was generated for another structure of the model (run \
             `vdyn-gen MODEL --emit c` and rebuild)"
        ));
    }
    let mut c = crate::c_models::model(&module).ok_or_else(|| format!("no C model `{module}`"))?;
    match c.set_values(&plan.parameter_values()) {
        0 => {}
        code => return Err(format!("{module}_params_from_values returned {code}")),
    }
    let i = &model.integrator;
    c.set_settings(i.dt, i.max_iterations, i.tolerance, i.max_halvings);
    Ok(c)
}

/// The benchmark's initial state: `(t, q, q̇, description)`.
fn initial_state(
    model: &Model,
    args: &BenchArgs,
    inputs: &[InputSample],
) -> Result<(f64, Vec<f64>, Vec<f64>, String), CmdError> {
    let vehicle = Vehicle::from_model(model)
        .ok()
        .filter(|v| !v.tyres.is_empty());
    match (vehicle, &args.state) {
        (Some(_), Some(path)) => Err(format!(
            "{}: --state is for models that are not vehicles; `{}` is benchmarked settled at {VEHICLE_SPEED_KMH} km/h",
            path.display(),
            model.name
        )
        .into()),
        (Some(vehicle), None) => {
            let mut data = Data::new(model)?;
            let settled =
                settle_at_speed(model, &mut data, &vehicle, VEHICLE_SPEED_KMH / 3.6, inputs)?;
            Ok((
                0.0,
                settled.q.as_slice().to_vec(),
                settled.qd.as_slice().to_vec(),
                format!("settled straight at {VEHICLE_SPEED_KMH} km/h, coasting"),
            ))
        }
        (None, Some(path)) => {
            let s = StateFile::read(path, model)?;
            if !s.inputs.is_empty() || !s.input_rates.is_empty() {
                return Err(format!(
                    "{}: `vdyn bench` holds every input at zero; the state file may not set inputs",
                    path.display()
                )
                .into());
            }
            Ok((s.t, s.q, s.qd, format!("state {}", path.display())))
        }
        (None, None) => {
            let nq = model.nq();
            Ok((0.0, vec![0.0; nq], vec![0.0; nq], "zero state".into()))
        }
    }
}

/// The `--json` line: the fields first (`generated_us`, `ratio`: `null` without an
/// up-to-date generated module; `realtime_factor`, `worst_us`: of the generated step, else of
/// the generic one), then the detail.
#[derive(serde::Serialize)]
struct BenchReport<'a> {
    model: &'a str,
    steps: usize,
    generic_us: f64,
    generated_us: Option<f64>,
    ratio: Option<f64>,
    realtime_factor: f64,
    worst_us: f64,
    dt: f64,
    warmup: usize,
    generic_mean_us: f64,
    generated_mean_us: Option<f64>,
    generic_worst_us: f64,
    generated_worst_us: Option<f64>,
    generic_p999_us: f64,
    generated_p999_us: Option<f64>,
    c_p999_us: Option<f64>,
    /// Steps of the generated step (else generic) over 3× its median.
    over_3x_median: usize,
    rounds: usize,
    generic_iterations_mean: f64,
    generic_iterations_max: usize,
    generated_iterations_mean: Option<f64>,
    generated_iterations_max: Option<usize>,
    /// The generated C step (`null` without up-to-date C).
    c_us: Option<f64>,
    c_mean_us: Option<f64>,
    c_worst_us: Option<f64>,
    c_iterations_mean: Option<f64>,
    /// Generated Rust median over generated C median.
    c_ratio: Option<f64>,
}

pub fn run(args: &BenchArgs) -> Result<(), CmdError> {
    if args.steps == 0 {
        return Err("--steps must be at least 1".into());
    }
    let model = vdyn_model::load_model(&args.model)?;
    let inputs = vec![InputSample::constant(0.0); model.inputs.len()];
    let (t0, q0, qd0, start) = initial_state(&model, args, &inputs)?;
    let dt = model.integrator.dt;

    let mut generic = GenericSimulation::new(model.clone(), t0, &q0, &qd0, &inputs)?;
    // Every solver starts from this state (q̈₀ from M q̈ = Q).
    let qdd0 = generic.qdd().to_vec();
    // the name of the generated row: the checked-in Rust, or the C compiled on demand
    let mut generated_name = "generated";
    // a checked-in module of the model's structure, run with the model file's numbers and road
    let mut generated = match generated_module(&model) {
        Ok(module) => {
            let road = if super::sim::has_tyres(&model) {
                let surface = vdyn_formulation::road::build(&model.road)
                    .map_err(|e| format!("{}: road: {e}", args.model.display()))?;
                Some(vdyn_formulation::road::RoadSurface(std::sync::Arc::from(
                    surface,
                )))
            } else {
                None
            };
            Some(module.simulation(&model, road.as_ref(), t0, &q0, &qd0, &inputs)?)
        }
        Err(_) if args.solver == Some(super::sim::Solver::Generated) => {
            let library = super::sim::compiled_model(&model, args.cache_dir.as_deref())?;
            generated_name = "compiled C";
            Some(Box::new(vdyn_cache::CompiledSimulation::new(
                library, t0, &q0, &qd0, &inputs,
            )?) as Box<dyn Dynamics>)
        }
        Err(why) => {
            eprintln!("note: generic solver only: {why}");
            None
        }
    };
    let mut c = match c_model(&model) {
        Ok(mut c) => {
            c.set_state(t0, &q0, &qd0, &qdd0);
            Some(c)
        }
        Err(why) => {
            eprintln!("note: no generated C step: {why}");
            None
        }
    };

    // Round-robin over the solvers, each round a warm-up and a share of the timed steps per
    // solver: a change of the machine's load during the run then reaches every solver alike.
    let mut generic_samples = Samples::new("generic", args.steps);
    let mut generated_samples = Samples::new("generated", args.steps);
    let mut c_samples = Samples::new("generated C", args.steps);
    for steps in round_sizes(args.steps, args.rounds) {
        generic_samples.run(dynamics_step(&mut generic, &inputs), args.warmup, steps)?;
        if let Some(solver) = generated.as_mut() {
            generated_samples.run(dynamics_step(solver.as_mut(), &inputs), args.warmup, steps)?;
        }
        if let Some(c) = c.as_mut() {
            c_samples.run(c_step(c.as_mut(), &inputs), args.warmup, steps)?;
        }
    }
    let generic_times = generic_samples.times();
    let generated_times = generated.is_some().then(|| generated_samples.times());
    let c_times = c.is_some().then(|| c_samples.times());

    let c_ratio = match (&generated_times, &c_times) {
        (Some(g), Some(c)) => Some(g.median_us / c.median_us),
        _ => None,
    };

    let fastest = generated_times.as_ref().unwrap_or(&generic_times);
    let ratio = generated_times
        .as_ref()
        .map(|g| generic_times.median_us / g.median_us);
    // Real time: one step of simulated `dt` over the wall time of the step.
    let realtime_factor = dt * 1e6 / fastest.median_us;

    let mut out = std::io::stdout().lock();
    if args.json {
        let g = generated_times.as_ref();
        let report = BenchReport {
            model: &model.name,
            steps: args.steps,
            generic_us: generic_times.median_us,
            generated_us: g.map(|t| t.median_us),
            ratio,
            realtime_factor,
            worst_us: fastest.worst_us,
            dt,
            warmup: args.warmup,
            generic_mean_us: generic_times.mean_us,
            generated_mean_us: g.map(|t| t.mean_us),
            generic_worst_us: generic_times.worst_us,
            generated_worst_us: g.map(|t| t.worst_us),
            generic_p999_us: generic_times.p999_us,
            generated_p999_us: g.map(|t| t.p999_us),
            c_p999_us: c_times.as_ref().map(|t| t.p999_us),
            over_3x_median: fastest.over_3x_median,
            rounds: round_sizes(args.steps, args.rounds).len(),
            generic_iterations_mean: generic_times.mean_iterations,
            generic_iterations_max: generic_times.max_iterations,
            generated_iterations_mean: g.map(|t| t.mean_iterations),
            generated_iterations_max: g.map(|t| t.max_iterations),
            c_us: c_times.as_ref().map(|t| t.median_us),
            c_mean_us: c_times.as_ref().map(|t| t.mean_us),
            c_worst_us: c_times.as_ref().map(|t| t.worst_us),
            c_iterations_mean: c_times.as_ref().map(|t| t.mean_iterations),
            c_ratio,
        };
        let line = serde_json::to_string(&report)?;
        writeln!(out, "{line}")?;
        return Ok(());
    }

    writeln!(
        out,
        "{}: {} timed steps of {} ms in {} rounds, {} warm-up steps per round, {start}",
        model.name,
        args.steps,
        dt * 1e3,
        round_sizes(args.steps, args.rounds).len(),
        args.warmup
    )?;
    writeln!(
        out,
        "{:<12} {:>11} {:>10} {:>10} {:>10} {:>11} {:>9} {:>11} {:>10} {:>11}",
        "solver",
        "median [µs]",
        "mean [µs]",
        "p99 [µs]",
        "p99.9 [µs]",
        "worst [µs]",
        "> 3×med",
        "Newton mean",
        "Newton max",
        "unconverged"
    )?;
    let row = |out: &mut std::io::StdoutLock, name: &str, t: &StepTimes| {
        writeln!(
            out,
            "{name:<12} {:>11.3} {:>10.3} {:>10.3} {:>10.3} {:>11.3} {:>9} {:>11.3} {:>10} {:>11}",
            t.median_us,
            t.mean_us,
            t.p99_us,
            t.p999_us,
            t.worst_us,
            t.over_3x_median,
            t.mean_iterations,
            t.max_iterations,
            t.unconverged
        )
    };
    row(&mut out, "generic", &generic_times)?;
    match &generated_times {
        Some(g) => row(&mut out, generated_name, g)?,
        None => writeln!(out, "{:<12} (no up-to-date generated module)", "generated")?,
    }
    match &c_times {
        Some(c) => row(&mut out, "generated C", c)?,
        None => writeln!(out, "{:<12} (no up-to-date generated C)", "generated C")?,
    }
    if let Some(r) = ratio {
        writeln!(out, "ratio generic/{generated_name} (median): {r:.2}")?;
    }
    if let Some(r) = c_ratio {
        writeln!(out, "ratio generated Rust/generated C (median): {r:.2}")?;
    }
    writeln!(
        out,
        "real-time factor ({} median, dt / step): {realtime_factor:.1}",
        if generated_times.is_some() {
            generated_name
        } else {
            "generic"
        }
    )?;
    Ok(())
}
