//! vdyn-maneuver: maneuvers on any solver of a model, and their metrics (issue 3 item 8,
//! issue 4 item 3, DESIGN §7). Each maneuver is an input program (steering-wheel angle with
//! exact rate and acceleration), a driver (a PI speed controller on the drive torque, neutral,
//! or recorded inputs, [`input_replay`]), a stop condition, and an initial state settled at
//! its speed by the generic solver ([`vdyn_formulation::initial_state`]). Any [`Dynamics`] (the
//! generic solver, a generated model) then steps from the settled state ([`run_with`]; [`run`]
//! is the generic one). The outputs are vehicle signals found from the model by role
//! ([`vdyn_formulation::vehicle`]) and computed by the reference model at each accepted state
//! ([`vdyn_formulation::outputs`]); each maneuver file computes its metrics ([`metrics`]).
//!
//! | maneuver | file | driver | ends |
//! |---|---|---|---|
//! | coast-down | [`coast_down`] | neutral | below 5 km/h |
//! | step steer (ISO 7401) | [`step_steer`] | PI speed | after the hold |
//! | ramp steer (ISO 4138) | [`ramp_steer`] | PI speed | adhesion limit |
//! | sine sweep | [`sine_sweep`] | PI speed | end of sweep |
//! | J-turn (NHTSA) | [`j_turn`] | PI speed, released at the steer | after the hold |
//! | sine with dwell (FMVSS 126) | [`sine_with_dwell`] | PI speed, released at the steer | COS + 3 s |
//! | braking, straight or in a turn | [`brake`] | PI speed, then brake torques | below 1 km/h |
//! | replay | [`replay`] | recorded inputs | end of the file |

pub mod brake;
pub mod coast_down;
pub mod events;
pub mod input_replay;
pub mod j_turn;
pub mod lint;
pub mod metrics;
pub mod profile;
pub mod ramp_steer;
pub mod replay;
pub mod sine_sweep;
pub mod sine_with_dwell;
pub mod sink;
pub mod speed_control;
pub mod step_steer;
pub mod units;

use std::path::PathBuf;

use serde::Serialize;

pub use brake::Brake;
pub use coast_down::CoastDown;
pub use events::{EventReport, EventStop, StopOn};
pub use j_turn::JTurn;
pub use ramp_steer::{AdhesionLimit, RampSteer};
pub use replay::Replay;
pub use sine_sweep::SineSweep;
pub use sine_with_dwell::SineWithDwell;
pub use sink::{CsvSink, OutputSchedule, RowSink, StepDiagnostics};
pub use speed_control::SpeedController;
pub use step_steer::StepSteer;
// The runtime's parts a maneuver's caller handles: its initial state, output channels and the
// vehicle's roles.
pub use vdyn_formulation::initial_state::{settle_at_speed, InitialState};
pub use vdyn_formulation::outputs::{channels, Channel, Motion, OutputStage};
pub use vdyn_formulation::vehicle::{Vehicle, VehicleError};

use crate::input_replay::ReplayError;
use crate::metrics::MetricsError;
use vdyn_formulation::data::Data;
use vdyn_formulation::dynamics::{Dynamics, GenericSimulation};
use vdyn_formulation::energy::{EnergyLedger, EnergySample, ENERGY_CHANNELS};
use vdyn_formulation::error::SolverError;
use vdyn_formulation::model::Model;
use vdyn_formulation::signal::{signal_sample, InputSample};

#[derive(Debug, thiserror::Error)]
pub enum ManeuverError {
    #[error("{name} = {value}: {requirement}")]
    Parameter {
        name: &'static str,
        value: f64,
        requirement: &'static str,
    },
    /// The model lacks a part the maneuver needs.
    #[error("{0}")]
    Vehicle(String),
    #[error(transparent)]
    Solver(#[from] SolverError),
    /// Step `step` (to time `t`) failed; the rows of the states before it were recorded.
    #[error("step {step} at t = {t:.4} s: {source}")]
    Step {
        step: usize,
        t: f64,
        source: SolverError,
    },
    /// The row sink could not take a row (a full disk, a closed pipe).
    #[error("writing the rows: {0}")]
    Sink(#[from] std::io::Error),
    #[error(transparent)]
    Metrics(#[from] MetricsError),
    #[error(transparent)]
    Replay(#[from] ReplayError),
    #[error("{}:{line}: {message}", path.display())]
    Measurement {
        path: PathBuf,
        line: u64,
        message: String,
    },
    #[error("no output channel `{0}`")]
    NoChannel(String),
}

impl ManeuverError {
    /// The time the run stopped at: the failing step's for a step failure, else the start
    /// (the failure came before any step).
    pub fn t_stop(&self) -> f64 {
        match self {
            ManeuverError::Step { t, .. } => *t,
            _ => 0.0,
        }
    }

    /// The diagnostics of the solver failure behind this error, if it is one.
    pub fn diagnostics(&self) -> Option<StepDiagnostics> {
        match self {
            ManeuverError::Step { source, .. } | ManeuverError::Solver(source) => {
                Some(StepDiagnostics::of(source))
            }
            _ => None,
        }
    }

    /// The reason this error stopped a run, for the CSV's comment line and the metrics: the
    /// failing step's number and the solver's message (the time is reported alongside).
    pub fn stop_reason(&self) -> String {
        match self {
            ManeuverError::Step { step, source, .. } => format!("step {step}: {source}"),
            other => other.to_string(),
        }
    }
}

impl From<VehicleError> for ManeuverError {
    fn from(e: VehicleError) -> ManeuverError {
        ManeuverError::Vehicle(e.message)
    }
}

pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<(), ManeuverError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ManeuverError::Parameter {
            name,
            value,
            requirement: "must be a positive finite number",
        })
    }
}

/// A maneuver and its parameters (SI units, radians).
#[derive(Debug, Clone)]
pub enum Maneuver {
    CoastDown(CoastDown),
    StepSteer(StepSteer),
    RampSteer(RampSteer),
    SineSweep(SineSweep),
    JTurn(JTurn),
    SineWithDwell(SineWithDwell),
    Brake(Brake),
    Replay(Replay),
}

impl Maneuver {
    pub fn name(&self) -> &'static str {
        match self {
            Maneuver::CoastDown(_) => "coast-down",
            Maneuver::StepSteer(_) => "step-steer",
            Maneuver::RampSteer(_) => "ramp-steer",
            Maneuver::SineSweep(_) => "sine-sweep",
            Maneuver::JTurn(_) => "j-turn",
            Maneuver::SineWithDwell(_) => "sine-with-dwell",
            Maneuver::Brake(_) => "brake",
            Maneuver::Replay(_) => "replay",
        }
    }

    /// Initial (and, held by the controller, target) speed, m/s.
    pub fn speed(&self) -> f64 {
        match self {
            Maneuver::CoastDown(m) => m.speed,
            Maneuver::StepSteer(m) => m.speed,
            Maneuver::RampSteer(m) => m.speed,
            Maneuver::SineSweep(m) => m.speed,
            Maneuver::JTurn(m) => m.steer.speed,
            Maneuver::SineWithDwell(m) => m.speed,
            Maneuver::Brake(m) => m.speed,
            Maneuver::Replay(m) => m.speed,
        }
    }

    /// Longest run, s.
    pub fn duration(&self) -> f64 {
        match self {
            Maneuver::CoastDown(m) => m.max_duration,
            Maneuver::StepSteer(m) => m.duration,
            Maneuver::RampSteer(m) => m.max_duration,
            Maneuver::SineSweep(m) => m.duration(),
            Maneuver::JTurn(m) => m.steer.duration,
            Maneuver::SineWithDwell(m) => m.duration,
            Maneuver::Brake(m) => m.max_duration,
            Maneuver::Replay(m) => m.duration(),
        }
    }

    /// Until when the speed controller drives (s): the whole run for the constant-speed
    /// maneuvers, up to the start of steer or braking (the throttle released) for J-turn,
    /// sine with dwell and braking, `None` (no drive at all) for coast-down and replay.
    pub fn speed_held_until(&self) -> Option<f64> {
        match self {
            Maneuver::StepSteer(_) | Maneuver::RampSteer(_) | Maneuver::SineSweep(_) => {
                Some(f64::INFINITY)
            }
            Maneuver::JTurn(m) => Some(m.t_start()),
            Maneuver::SineWithDwell(m) => Some(m.t_start),
            Maneuver::Brake(m) => Some(m.t_start),
            Maneuver::CoastDown(_) | Maneuver::Replay(_) => None,
        }
    }

    fn holds_speed(&self) -> bool {
        self.speed_held_until().is_some()
    }

    /// The programmed steering-wheel angle at `t` (none for coast-down and replay).
    pub fn steering(&self, t: f64) -> Option<InputSample> {
        match self {
            Maneuver::StepSteer(m) => Some(m.steering(t)),
            Maneuver::RampSteer(m) => Some(m.steering(t)),
            Maneuver::SineSweep(m) => Some(m.steering(t)),
            Maneuver::JTurn(m) => Some(m.steer.steering(t)),
            Maneuver::SineWithDwell(m) => Some(m.steering(t)),
            Maneuver::Brake(m) => m.steering(t),
            Maneuver::CoastDown(_) | Maneuver::Replay(_) => None,
        }
    }
}

/// The time histories of a run and what the metrics need to know about the vehicle.
#[derive(Debug, Clone)]
pub struct ManeuverRun {
    pub maneuver: &'static str,
    pub channels: Vec<Channel>,
    /// One column per channel, one sample per time step (including `t = 0`).
    pub columns: Vec<Vec<f64>>,
    /// Why the run ended.
    pub stop_reason: String,
    pub initial: InitialState,
    /// Overall steering ratio `dSWA/dδ` at centre (mean over the steered knuckles).
    pub steering_ratio: Option<f64>,
    /// Distance along the chassis x between the steered and the other wheels' centres, m.
    pub wheelbase: Option<f64>,
    /// Mass plus the spin inertias over the rolling radii squared, kg.
    pub mass_eff: f64,
    pub steps: usize,
    pub max_newton_iterations: usize,
    pub unconverged_steps: usize,
    /// Steps whose full solve failed and that substeps recovered (DESIGN §5).
    pub recovered_steps: usize,
    /// Table evaluations outside their range, all tables, settle included (DESIGN §3).
    pub table_clamps: u64,
    /// Per table, by its element's name: evaluations outside its range during the run.
    pub table_range_exits: Vec<(String, u64)>,
    /// Per table left during the run: the variable and the values it reached
    /// (`Dynamics::table_excursions`, for the `table_range` lint).
    pub table_excursions: Vec<vdyn_formulation::table::TableExcursion>,
    /// The vehicle events of the run, in the order they started ([`events`]).
    pub events: Vec<EventReport>,
    /// The event that ended the run early (a successful run: `stop_reason` says which).
    pub event_stop: Option<EventStop>,
    /// The energy ledger's summary, when [`RunOptions::energy`] asked for it.
    pub energy: Option<EnergySummary>,
}

/// The energy ledger at the end of a run (J, s): `E(t) − E(0) − W = residual`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergySummary {
    pub t: f64,
    #[serde(rename = "E0")]
    pub initial: f64,
    #[serde(rename = "E_kin")]
    pub kinetic: f64,
    #[serde(rename = "E_pot")]
    pub potential: f64,
    #[serde(rename = "W_dampers")]
    pub dampers: f64,
    #[serde(rename = "W_tyres")]
    pub tyres: f64,
    #[serde(rename = "W_aero")]
    pub aero: f64,
    #[serde(rename = "W_inputs")]
    pub inputs: f64,
    #[serde(rename = "W_actuators")]
    pub actuators: f64,
    pub residual: f64,
    /// The largest `|residual|` over the run's accepted states.
    pub max_abs_residual: f64,
}

impl EnergySummary {
    fn of(ledger: &EnergyLedger) -> EnergySummary {
        let EnergySample {
            t,
            kinetic,
            potential,
            work,
            residual,
        } = ledger.last();
        EnergySummary {
            t,
            initial: ledger.initial_energy().unwrap_or(0.0),
            kinetic,
            potential,
            dampers: work.dampers,
            tyres: work.tyres,
            aero: work.aero,
            inputs: work.inputs,
            actuators: work.actuators,
            residual,
            max_abs_residual: ledger.max_abs_residual(),
        }
    }
}

impl ManeuverRun {
    pub fn column(&self, name: &str) -> Result<&[f64], ManeuverError> {
        self.channels
            .iter()
            .position(|c| c.name == name)
            .map(|k| self.columns[k].as_slice())
            .ok_or_else(|| ManeuverError::NoChannel(name.into()))
    }
}

/// The metrics of a run, by maneuver (serialised as the maneuver's own object).
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum ManeuverMetrics {
    CoastDown(coast_down::CoastDownReport),
    StepSteer(step_steer::StepSteerReport),
    RampSteer(ramp_steer::RampSteerReport),
    SineSweep(sine_sweep::SineSweepReport),
    JTurn(j_turn::JTurnReport),
    SineWithDwell(sine_with_dwell::SineWithDwellReport),
    Brake(brake::BrakeReport),
    Replay(std::collections::BTreeMap<String, crate::metrics::Comparison>),
}

/// Runs `maneuver` on `model` with the generic solver at the model's `dt`.
pub fn run(model: &Model, maneuver: &Maneuver) -> Result<ManeuverRun, ManeuverError> {
    run_with(model, maneuver, |t, q, qd, inputs| {
        GenericSimulation::new(model.clone(), t, q, qd, inputs)
            .map(|s| Box::new(s) as Box<dyn Dynamics>)
    })
}

/// [`run_streaming`] keeping the rows in memory only ([`ManeuverRun::columns`]).
pub fn run_with<F>(
    model: &Model,
    maneuver: &Maneuver,
    make_solver: F,
) -> Result<ManeuverRun, ManeuverError>
where
    F: FnOnce(f64, &[f64], &[f64], &[InputSample]) -> Result<Box<dyn Dynamics>, SolverError>,
{
    run_streaming(model, maneuver, make_solver, &mut sink::Discard)
}

/// How a run records its rows, and where it ends early.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunOptions {
    /// Rows per simulated second ([`OutputSchedule`]): `None` keeps every step's row; with a
    /// rate the rows nearest each `1/rate` and always the last are kept, in the sink and in
    /// [`ManeuverRun::columns`] (an hour at 1 ms is 3.6 M rows otherwise).
    pub output_rate: Option<f64>,
    /// The energy ledger (`vdyn_formulation::energy`): its channels
    /// (`energy::ENERGY_CHANNELS`) after the vehicle's in every row, and its summary in
    /// [`ManeuverRun::energy`]; it integrates every accepted state, kept rows or not.
    pub energy: bool,
    /// The events that end the run ([`events`]; default: rollover). A run that ends at one is
    /// a successful one: its rows up to and including the event's state in the sink, then the
    /// sink's stop comment (`# stopped: rollover at t = … s`).
    pub stop_on: StopOn,
}

/// [`run_streaming_with`] with every row recorded.
pub fn run_streaming<F>(
    model: &Model,
    maneuver: &Maneuver,
    make_solver: F,
    sink: &mut dyn RowSink,
) -> Result<ManeuverRun, ManeuverError>
where
    F: FnOnce(f64, &[f64], &[f64], &[InputSample]) -> Result<Box<dyn Dynamics>, SolverError>,
{
    run_streaming_with(model, maneuver, &RunOptions::default(), make_solver, sink)
}

/// Runs `maneuver` on `model`, pushing each row (at the `options`' rate) into `sink` as it is
/// computed (and keeping it in [`ManeuverRun::columns`] for the metrics). On any failure the
/// sink is told the reason and time ([`RowSink::stopped`]) after the rows of the states
/// before it, then the error is returned: a failed run leaves its rows 0..N−1 in the sink.
pub fn run_streaming_with<F>(
    model: &Model,
    maneuver: &Maneuver,
    options: &RunOptions,
    make_solver: F,
    sink: &mut dyn RowSink,
) -> Result<ManeuverRun, ManeuverError>
where
    F: FnOnce(f64, &[f64], &[f64], &[InputSample]) -> Result<Box<dyn Dynamics>, SolverError>,
{
    if let Some(rate) = options.output_rate {
        check_positive("output rate", rate)?;
    }
    match run_into(model, maneuver, options, make_solver, sink) {
        Ok(run) => {
            match &run.event_stop {
                Some(stop) => sink.stopped(stop.kind.name(), stop.t)?,
                None => sink.finish()?,
            }
            Ok(run)
        }
        Err(e) => {
            // The sink's own failure is not worth a second try at writing to it.
            if !matches!(e, ManeuverError::Sink(_)) {
                sink.stopped(&e.stop_reason(), e.t_stop())?;
            }
            Err(e)
        }
    }
}

/// Runs `maneuver` on `model` with the solver `make_solver` returns for the settled state
/// `(t, q, q̇)` and the inputs at `t` (a [`GenericSimulation`], or a generated model of the
/// same `model`). Settling is generic ([`settle_at_speed`]); the solver then steps from the
/// settled state, and the outputs are computed from the reference model at each accepted
/// state ([`OutputStage`]), so any two solvers of the same model give the same channels to
/// their agreement in `q, q̇`.
fn run_into<F>(
    model: &Model,
    maneuver: &Maneuver,
    options: &RunOptions,
    make_solver: F,
    sink: &mut dyn RowSink,
) -> Result<ManeuverRun, ManeuverError>
where
    F: FnOnce(f64, &[f64], &[f64], &[InputSample]) -> Result<Box<dyn Dynamics>, SolverError>,
{
    let vehicle = Vehicle::from_model(model)?;
    let steering = match maneuver.steering(0.0) {
        Some(_) => Some(vehicle.require_steering(maneuver.name())?),
        None => None,
    };
    if maneuver.holds_speed() {
        vehicle.require_drive(maneuver.name())?;
    }
    if matches!(maneuver, Maneuver::Brake(_)) {
        vehicle.require_brakes(maneuver.name())?;
    }
    let mut data = Data::new(model)?;
    let mut inputs = vec![InputSample::default(); model.inputs.len()];
    let speed = maneuver.speed();
    let initial = settle_at_speed(model, &mut data, &vehicle, speed, &inputs)?;
    let gravity = model.gravity.norm();

    // Feed-forward of the road load at the settled state (`data` holds the settle's last
    // evaluation there): the drive torque that balances −Q_x through the driven radius and
    // each wheel's spin resistance −Q_spin through its radius (steady straight running, tyre
    // slip neglected).
    let driven_radius = if vehicle.driven_wheels.is_empty() {
        1.0
    } else {
        vehicle
            .driven_wheels
            .iter()
            .map(|&i| initial.rolling_radius[i])
            .sum::<f64>()
            / vehicle.driven_wheels.len() as f64
    };
    let [cx, ..] = vehicle.chassis_coordinates;
    let feed_forward = driven_radius * (-data.forces[cx])
        + vehicle
            .wheels
            .iter()
            .zip(&initial.rolling_radius)
            .map(|(w, r)| -data.forces[w.spin_coordinate] * driven_radius / r)
            .sum::<f64>();
    let controller =
        SpeedController::new(speed, vehicle.mass, driven_radius, gravity, feed_forward);

    let t0 = 0.0;
    let mut program = InputProgram::new(model, maneuver, &vehicle, steering);
    program.set(
        t0,
        maneuver.holds_speed().then_some(feed_forward),
        initial.qd.as_slice(),
        &mut inputs,
    );
    let mut solver = make_solver(t0, initial.q.as_slice(), initial.qd.as_slice(), &inputs)?;
    if solver.nq() != model.nq() || solver.ni() != model.inputs.len() {
        return Err(ManeuverError::Vehicle(format!(
            "the solver has {} coordinates and {} inputs, model `{}` {} and {}",
            solver.nq(),
            solver.ni(),
            model.name,
            model.nq(),
            model.inputs.len()
        )));
    }
    let settle_clamps = data.table_clamps;
    let (steering_ratio, wheelbase) = steering_geometry(model, &vehicle, &initial, &mut data)?;
    let mass_eff = vehicle.mass
        + vehicle
            .wheels
            .iter()
            .zip(&initial.rolling_radius)
            .map(|(w, r)| spin_inertia(model, w) / (r * r))
            .sum::<f64>();
    if let Maneuver::Brake(b) = maneuver {
        // `data` holds the evaluation at the initial state (steering_geometry).
        program.brakes = wheel_brakes(model, &vehicle, &initial, &data, b, mass_eff)?;
    }
    let mut drive = Drive {
        model,
        maneuver,
        vehicle: &vehicle,
        cog: initial.cog_in_chassis,
        controller,
        program,
        inputs,
    };
    let record = drive.run(solver.as_mut(), options, sink)?;
    Ok(ManeuverRun {
        maneuver: maneuver.name(),
        channels: record.channels,
        columns: record.columns,
        stop_reason: record.stop_reason,
        initial,
        steering_ratio,
        wheelbase,
        mass_eff,
        steps: record.steps,
        max_newton_iterations: record.max_newton_iterations,
        unconverged_steps: record.unconverged_steps,
        recovered_steps: record.recovered_steps,
        table_clamps: settle_clamps + solver.table_clamps(),
        table_range_exits: solver.table_range_exits(),
        table_excursions: solver.table_excursions(),
        events: record.events,
        event_stop: record.event_stop,
        energy: record.energy,
    })
}

/// A wheel's spin inertia about its axis, kg m².
fn spin_inertia(model: &Model, w: &vdyn_formulation::vehicle::Wheel) -> f64 {
    let j = model.bodies[w.body].inertia;
    (w.axis.transpose() * j * w.axis)[(0, 0)]
}

/// The brake inputs' torques at the full demand of `b` ([`brake`]): the braking force
/// `m_eff · decel` split front/rear (`b.front_share` or the static axle loads from the wheel
/// centres at the initial state, whose evaluation `data` holds), evenly over an axle's brake
/// inputs, through each wheel's rolling radius.
fn wheel_brakes(
    model: &Model,
    vehicle: &Vehicle,
    initial: &InitialState,
    data: &Data,
    b: &Brake,
    mass_eff: f64,
) -> Result<Vec<brake::WheelBrake>, ManeuverError> {
    let chassis = &data.bodies[vehicle.chassis];
    let wheel_x: Vec<f64> = vehicle
        .wheels
        .iter()
        .map(|w| {
            (chassis.rotation.transpose() * (data.bodies[w.body].position - chassis.position)).x
        })
        .collect();
    let cog_x = initial.cog_in_chassis.x;
    let front_share = match b.front_share {
        Some(f) => f,
        None => brake::static_front_share(&wheel_x, cog_x)?,
    };
    let inputs = &vehicle.brake_inputs;
    let count = |front: bool| {
        inputs
            .iter()
            .filter(|(_, w)| (wheel_x[*w] > cog_x) == front)
            .count()
    };
    let (n_front, n_rear) = (count(true), count(false));
    let force = mass_eff * b.decel;
    let dt = model.integrator.dt;
    inputs
        .iter()
        .map(|&(input, w)| {
            let front = wheel_x[w] > cog_x;
            let (share, n) = if front {
                (front_share, n_front)
            } else {
                (1.0 - front_share, n_rear)
            };
            let wheel = &vehicle.wheels[w];
            let torque = share * force / n as f64 * initial.rolling_radius[w];
            let inertia = spin_inertia(model, wheel);
            // NaN is refused too.
            if inertia.is_nan() || inertia <= 0.0 {
                return Err(ManeuverError::Vehicle(format!(
                    "brake: wheel `{}` has no spin inertia",
                    model.bodies[wheel.body].name
                )));
            }
            Ok(brake::WheelBrake {
                input,
                spin_coordinate: wheel.spin_coordinate,
                torque,
                // A locked wheel's ω loses at most half of itself per step (module docs).
                omega_lock: (2.0 * dt * torque / inertia).max(f64::MIN_POSITIVE),
            })
        })
        .collect()
}

/// The inputs a maneuver feeds at `t`: the recorded ones (replay), the programmed steering,
/// the controller's drive torque, split evenly over the drive inputs, and the brake torques.
struct InputProgram<'a> {
    maneuver: &'a Maneuver,
    vehicle: &'a Vehicle,
    steering: Option<usize>,
    values: Vec<f64>,
    rates: Vec<f64>,
    accels: Vec<f64>,
    /// Braking maneuvers: each brake input's torque at the full demand.
    brakes: Vec<brake::WheelBrake>,
}

impl<'a> InputProgram<'a> {
    fn new(
        model: &Model,
        maneuver: &'a Maneuver,
        vehicle: &'a Vehicle,
        steering: Option<usize>,
    ) -> InputProgram<'a> {
        InputProgram {
            maneuver,
            vehicle,
            steering,
            values: vec![0.0; model.inputs.len()],
            rates: vec![0.0; model.inputs.len()],
            accels: vec![0.0; model.inputs.len()],
            brakes: Vec::new(),
        }
    }

    /// The inputs at `t`; `qd`: the rates of the last accepted state (the brakes' wheel
    /// speeds).
    fn set(&mut self, t: f64, drive: Option<f64>, qd: &[f64], inputs: &mut [InputSample]) {
        if let Maneuver::Replay(r) = self.maneuver {
            r.inputs
                .sample_with_accel(t, &mut self.values, &mut self.rates, &mut self.accels);
            for (k, s) in inputs.iter_mut().enumerate() {
                *s = InputSample {
                    value: self.values[k],
                    rate: self.rates[k],
                    accel: self.accels[k],
                };
            }
        }
        if let (Some(i), Some(s)) = (self.steering, self.maneuver.steering(t)) {
            inputs[i] = s;
        }
        if let Some(torque) = drive {
            let each = torque / self.vehicle.drive_inputs.len() as f64;
            for &i in &self.vehicle.drive_inputs {
                inputs[i] = InputSample::constant(each);
            }
        }
        if let Maneuver::Brake(b) = self.maneuver {
            let fraction = b.demand(t) / b.decel;
            for w in &self.brakes {
                inputs[w.input] =
                    InputSample::constant(w.hub_torque(fraction, qd[w.spin_coordinate]));
            }
        }
    }
}

/// The loop of a maneuver on one solver, from its initial state.
struct Drive<'a> {
    model: &'a Model,
    maneuver: &'a Maneuver,
    vehicle: &'a Vehicle,
    /// The CoG point the outputs report, in the chassis frame.
    cog: nalgebra::Vector3<f64>,
    controller: SpeedController,
    program: InputProgram<'a>,
    /// The inputs of the solver's current state.
    inputs: Vec<InputSample>,
}

/// What [`Drive::run`] records.
struct Record {
    channels: Vec<Channel>,
    columns: Vec<Vec<f64>>,
    stop_reason: String,
    steps: usize,
    max_newton_iterations: usize,
    unconverged_steps: usize,
    recovered_steps: usize,
    events: Vec<EventReport>,
    event_stop: Option<EventStop>,
    energy: Option<EnergySummary>,
}

/// The rows of a run: computed at every accepted state, kept at the output rate
/// ([`OutputSchedule`]) in the columns and the sink; the last row is always kept.
struct Rows {
    columns: Vec<Vec<f64>>,
    row: Vec<f64>,
    schedule: OutputSchedule,
    /// The energy ledger ([`RunOptions::energy`]): it takes every accepted state, at the
    /// stage's evaluation there, and its channels follow the vehicle's in each row.
    ledger: Option<EnergyLedger>,
}

impl Rows {
    /// Computes the row of the stage's state and keeps it if it is due.
    fn record(
        &mut self,
        drive: &Drive<'_>,
        stage: &OutputStage,
        iterations: usize,
        sink: &mut dyn RowSink,
    ) -> Result<(), ManeuverError> {
        self.row.clear();
        stage.push_row(
            drive.model,
            drive.vehicle,
            &drive.cog,
            &drive.inputs,
            iterations,
            &mut self.row,
        );
        if let Some(ledger) = self.ledger.as_mut() {
            let (q, qd) = stage.state();
            let sample =
                ledger.accept(drive.model, stage.data(), q, qd, stage.qdd(), &drive.inputs)?;
            self.row.extend_from_slice(&sample.values());
        }
        if self.schedule.due(self.row[0]) {
            self.keep(sink)?;
        }
        Ok(())
    }

    fn keep(&mut self, sink: &mut dyn RowSink) -> std::io::Result<()> {
        for (c, v) in self.columns.iter_mut().zip(&self.row) {
            c.push(*v);
        }
        sink.row(&self.row)
    }

    /// Keeps the last computed row if the schedule left it out (at the end of a run, and
    /// before a failure's stop comment).
    fn keep_last(&mut self, sink: &mut dyn RowSink) -> std::io::Result<()> {
        if self.schedule.last_pending() {
            self.schedule = OutputSchedule::new(0.0, 0.0, None);
            self.keep(sink)?;
        }
        Ok(())
    }
}

impl Drive<'_> {
    fn run(
        &mut self,
        solver: &mut dyn Dynamics,
        options: &RunOptions,
        sink: &mut dyn RowSink,
    ) -> Result<Record, ManeuverError> {
        let mut channels = channels(self.model, self.vehicle);
        let ledger = if options.energy {
            channels.extend(ENERGY_CHANNELS.iter().map(|&(name, unit)| Channel {
                name: name.into(),
                unit: unit.into(),
            }));
            Some(EnergyLedger::new(self.model)?)
        } else {
            None
        };
        let t0 = solver.time();
        let mut rows = Rows {
            columns: vec![Vec::new(); channels.len()],
            row: Vec::with_capacity(channels.len()),
            schedule: OutputSchedule::new(t0, self.model.integrator.dt, options.output_rate),
            ledger,
        };
        sink.begin(&channels)?;
        let result = self.steps(solver, options.stop_on, &mut rows, sink);
        // The last state reached is on record whatever the outcome.
        rows.keep_last(sink)?;
        let mut record = result?;
        record.channels = channels;
        record.energy = rows.ledger.as_ref().map(EnergySummary::of);
        record.columns = rows.columns;
        Ok(record)
    }

    /// The steps of the run, recording each accepted state into `rows`.
    fn steps(
        &mut self,
        solver: &mut dyn Dynamics,
        stop_on: StopOn,
        rows: &mut Rows,
        sink: &mut dyn RowSink,
    ) -> Result<Record, ManeuverError> {
        let (model, maneuver, vehicle) = (self.model, self.maneuver, self.vehicle);
        let mut stage = OutputStage::new(model)?;
        let t0 = solver.time();
        stage.evaluate(model, solver, &self.inputs)?;
        rows.record(self, &stage, 0, sink)?;

        let dt = model.integrator.dt;
        let steps = (maneuver.duration() / dt - 1e-9).ceil() as usize;
        let limit = AdhesionLimit::default();
        let held_until = maneuver.speed_held_until();
        let mut peak_ay: f64 = 0.0;
        let mut stop_reason = format!("end of the maneuver at {:.3} s", steps as f64 * dt);
        let (mut done, mut max_newton_iterations, mut unconverged_steps) = (0, 0, 0);
        let mut recovered_steps = 0;
        let mut motion = stage.motion(model, vehicle, &self.cog);
        let mut monitor = events::EventMonitor::new(model, vehicle);
        monitor.observe(&stage, &motion);
        let mut event_stop = None;
        for n in 1..=steps {
            let t = t0 + n as f64 * dt;
            // The speed controller drives until its end; then the throttle is released.
            let drive = match held_until {
                Some(end) if t <= end => Some(self.controller.torque(motion.velocity.x, dt)),
                Some(_) => Some(0.0),
                None => None,
            };
            self.program.set(t, drive, solver.qd(), &mut self.inputs);
            let report = solver
                .step(&self.inputs)
                .map_err(|source| ManeuverError::Step {
                    step: n,
                    t,
                    source: sink::with_model_coordinate(model, source),
                })?;
            done = n;
            max_newton_iterations = max_newton_iterations.max(report.iterations);
            unconverged_steps += usize::from(!report.converged);
            recovered_steps += usize::from(report.recovered());
            stage
                .evaluate(model, solver, &self.inputs)
                .map_err(|source| ManeuverError::Step {
                    step: n,
                    t,
                    source: sink::with_model_coordinate(model, source),
                })?;
            rows.record(self, &stage, report.iterations, sink)?;
            motion = stage.motion(model, vehicle, &self.cog);
            let flags = monitor.observe(&stage, &motion);
            if let Some(stop) = monitor.stop(flags, stop_on, t) {
                stop_reason = stop.reason();
                event_stop = Some(stop);
                break;
            }
            let m = &motion;
            let stop = match maneuver {
                Maneuver::CoastDown(c) if m.velocity.x < c.stop_speed => {
                    Some(format!("speed below {:.3} m/s", c.stop_speed))
                }
                Maneuver::Brake(b)
                    if t > b.t_start && m.velocity.x.hypot(m.velocity.y) < b.stop_speed =>
                {
                    Some(format!("speed below {:.3} m/s", b.stop_speed))
                }
                Maneuver::RampSteer(r) if t > r.t_start => {
                    let ay = m.acceleration.y.abs();
                    peak_ay = peak_ay.max(ay);
                    let sideslip = m.velocity.y.atan2(m.velocity.x);
                    if peak_ay > limit.min_peak && ay < limit.drop_fraction * peak_ay {
                        Some(format!(
                            "adhesion limit: |ay| fell to {ay:.3} m/s^2 from its peak {peak_ay:.3}"
                        ))
                    } else if sideslip.abs() > limit.max_angle || m.angles.x.abs() > limit.max_angle
                    {
                        Some(format!(
                            "adhesion limit: sideslip {sideslip:.3} rad, roll {:.3} rad",
                            m.angles.x
                        ))
                    } else if m.velocity.x < limit.min_speed_fraction * r.speed {
                        Some(format!("speed fell to {:.3} m/s", m.velocity.x))
                    } else {
                        None
                    }
                }
                _ => None,
            };
            if let Some(reason) = stop {
                stop_reason = format!("{reason} at t = {t:.3} s");
                break;
            }
        }
        Ok(Record {
            channels: Vec::new(),
            columns: Vec::new(),
            stop_reason,
            steps: done,
            max_newton_iterations,
            unconverged_steps,
            recovered_steps,
            events: monitor.reports(),
            event_stop,
            energy: None,
        })
    }
}

/// Steering ratio at centre and wheelbase, from the model at the settled initial state.
fn steering_geometry(
    model: &Model,
    vehicle: &Vehicle,
    initial: &InitialState,
    data: &mut Data,
) -> Result<(Option<f64>, Option<f64>), ManeuverError> {
    let ratio = if let Some(declared) = vehicle.steering_ratio {
        Some(declared)
    } else if vehicle.steered.is_empty() {
        None
    } else {
        let unit_rate = InputSample {
            value: 0.0,
            rate: 1.0,
            accel: 0.0,
        };
        let slope: f64 = vehicle
            .steered
            .iter()
            .map(|k| {
                signal_sample(&model.signals[k.signal].map, &unit_rate)
                    .0
                    .rate
            })
            .sum::<f64>()
            / vehicle.steered.len() as f64;
        (slope != 0.0).then(|| 1.0 / slope)
    };
    let inputs = vec![InputSample::default(); model.inputs.len()];
    vdyn_formulation::evaluate(
        model,
        data,
        0.0,
        initial.q.as_slice(),
        initial.qd.as_slice(),
        &inputs,
    )?;
    let chassis = &data.bodies[vehicle.chassis];
    let (mut front, mut rear) = (Vec::new(), Vec::new());
    for w in &vehicle.wheels {
        let x =
            (chassis.rotation.transpose() * (data.bodies[w.body].position - chassis.position)).x;
        let steered = model
            .parent_body(w.body)
            .is_some_and(|p| vehicle.steered.iter().any(|k| k.body == p));
        if steered {
            front.push(x);
        } else {
            rear.push(x);
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let wheelbase = (!front.is_empty() && !rear.is_empty()).then(|| mean(&front) - mean(&rear));
    Ok((ratio, wheelbase))
}

/// The names of the channels a run of `model` writes (the vehicle's and the energy ledger's),
/// for reading a run's CSV back ([`input_replay::InputReplay::from_csv_with_outputs`]); empty if `model`
/// is not a vehicle.
pub fn output_channel_names(model: &Model) -> Vec<String> {
    let Ok(vehicle) = Vehicle::from_model(model) else {
        return Vec::new();
    };
    channels(model, &vehicle)
        .into_iter()
        .map(|c| c.name)
        .chain(ENERGY_CHANNELS.iter().map(|&(name, _)| name.to_string()))
        .collect()
}

/// The metrics of `run` for `maneuver` (replay: none here, see [`replay::compare_with`]).
pub fn metrics(
    maneuver: &Maneuver,
    run: &ManeuverRun,
) -> Result<Option<ManeuverMetrics>, ManeuverError> {
    Ok(Some(match maneuver {
        Maneuver::CoastDown(m) => ManeuverMetrics::CoastDown(coast_down::metrics(run, m.speed)?),
        Maneuver::StepSteer(m) => ManeuverMetrics::StepSteer(step_steer::metrics(run, m.speed)?),
        Maneuver::RampSteer(m) => {
            let (Some(ratio), Some(wheelbase)) = (run.steering_ratio, run.wheelbase) else {
                return Err(ManeuverError::Vehicle(
                    "ramp-steer metrics need steered knuckles and unsteered wheels (steering ratio and wheelbase)".into(),
                ));
            };
            ManeuverMetrics::RampSteer(ramp_steer::metrics(run, m, ratio, wheelbase)?)
        }
        Maneuver::SineSweep(m) => ManeuverMetrics::SineSweep(sine_sweep::metrics(run, m)?),
        Maneuver::JTurn(m) => ManeuverMetrics::JTurn(j_turn::metrics(run, m)?),
        Maneuver::SineWithDwell(m) => {
            ManeuverMetrics::SineWithDwell(sine_with_dwell::metrics(run, m)?)
        }
        Maneuver::Brake(m) => ManeuverMetrics::Brake(brake::metrics(run, m)?),
        Maneuver::Replay(_) => return Ok(None),
    }))
}
