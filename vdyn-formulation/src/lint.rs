//! Lints (DESIGN §7a): unit and sign mistakes that give a valid model and a plausible-looking
//! but wrong run. A [`Finding`] names its lint, the model element it is about and what was
//! found; the model loader (`vdyn_model::lint`) turns the element into file:line:column and
//! applies the file's `allow` lists. The lints that need the settled state live here
//! ([`settled_state`]: stops engaged, ride height off design, tyre loads outside the `.tir`'s
//! range); the file-only ones in `vdyn_model::lint`, the run-time ones in
//! `vdyn_maneuver::lint`.

use nalgebra::Vector3;

use crate::data::Data;
use crate::error::SolverError;
use crate::initial_state::{settle_at_speed, InitialState};
use crate::model::{ForceKind, Law, Model};
use crate::signal::InputSample;
use crate::table::Table;
use crate::vehicle::Vehicle;

/// The lints, by the name the file's `allow` lists use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LintName {
    /// An angle (a macro table's `ax`/`ay`/`az` column, a steer signal's table, the road's
    /// `bank`) beyond 2π: degrees suspected.
    AngleDegrees,
    /// A steering signal's gain above 1: a ratio (16) where its inverse (1/16) was meant.
    SteeringRatio,
    /// A length component (COM, point, origin, offset) beyond [`MILLIMETRE_LENGTH`], or a
    /// body's COM far outside the vehicle: millimetres suspected.
    LengthMillimetres,
    /// A bump or rebound stop engaged at the settled state (a preload of the wrong sign).
    StopEngaged,
    /// A settled ride height more than [`RIDE_HEIGHT_TOLERANCE`] from the design height.
    RideHeight,
    /// A tyre's load outside its `.tir`'s FZMIN..FZMAX (settled, or during a run).
    TyreLoad,
    /// A table evaluated outside its range during a run (clamped or extrapolated).
    TableRange,
    /// The speed of a constant-speed maneuver not held (the controller saturating).
    SpeedNotHeld,
}

impl LintName {
    pub const ALL: [LintName; 8] = [
        LintName::AngleDegrees,
        LintName::SteeringRatio,
        LintName::LengthMillimetres,
        LintName::StopEngaged,
        LintName::RideHeight,
        LintName::TyreLoad,
        LintName::TableRange,
        LintName::SpeedNotHeld,
    ];

    pub fn name(self) -> &'static str {
        match self {
            LintName::AngleDegrees => "angle_degrees",
            LintName::SteeringRatio => "steering_ratio",
            LintName::LengthMillimetres => "length_millimetres",
            LintName::StopEngaged => "stop_engaged",
            LintName::RideHeight => "ride_height",
            LintName::TyreLoad => "tyre_load",
            LintName::TableRange => "table_range",
            LintName::SpeedNotHeld => "speed_not_held",
        }
    }

    pub fn from_name(name: &str) -> Option<LintName> {
        LintName::ALL.into_iter().find(|l| l.name() == name)
    }
}

impl std::fmt::Display for LintName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The model element a finding is about, by its name in the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Element {
    /// The file as a whole (a maneuver's finding with no element of its own).
    Model,
    Body(String),
    Joint(String),
    Signal(String),
    Force(String),
    /// The table of the macro-joint, force or signal of that name (`Model::for_each_table`).
    Table(String),
    Road,
}

/// One lint's finding: `key` is the element's key the finding points at (`com`, `gain`,
/// `table`), when it is a key's value rather than the whole element.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    pub lint: LintName,
    pub element: Element,
    pub key: Option<&'static str>,
    pub message: String,
}

/// A settled ride height further than this from the design one is linted (m).
pub const RIDE_HEIGHT_TOLERANCE: f64 = 0.03;
/// A length component beyond this is linted as millimetres (m).
pub const MILLIMETRE_LENGTH: f64 = 50.0;

/// One corner's ride height: the chassis frame's height above the wheel centre, along the
/// chassis z axis (m; its change is the suspension's travel at that wheel, rebound positive).
#[derive(Debug, Clone, PartialEq)]
pub struct RideHeight {
    /// The wheel body.
    pub wheel: String,
    /// At the design state (every coordinate zero).
    pub design: f64,
    /// At the settled state.
    pub settled: f64,
}

/// One tyre's vertical load at the settled state and its `.tir`'s range (N).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelLoad {
    pub tyre: String,
    pub fz: f64,
    pub fz_min: f64,
    pub fz_max: f64,
}

/// The settled state and what the lints found there.
#[derive(Debug, Clone, PartialEq)]
pub struct SettledState {
    pub initial: InitialState,
    pub ride_heights: Vec<RideHeight>,
    pub wheel_loads: Vec<WheelLoad>,
    pub findings: Vec<Finding>,
}

impl SettledState {
    /// `ride heights (m, chassis frame above the wheel centre; design → settled): wheel_fl
    /// 0.3145 → 0.3145, ...` and `wheel loads (N): tyre_fl 11026, ...`: two lines for the
    /// run summary.
    pub fn summary(&self) -> String {
        let heights: Vec<String> = self
            .ride_heights
            .iter()
            .map(|r| format!("{} {:.4} → {:.4}", r.wheel, r.design, r.settled))
            .collect();
        let loads: Vec<String> = self
            .wheel_loads
            .iter()
            .map(|w| format!("{} {:.0}", w.tyre, w.fz))
            .collect();
        format!(
            "settled ride heights (m, the chassis frame above each wheel centre; design → settled): {}\n\
             settled wheel loads (N): {}",
            heights.join(", "),
            loads.join(", ")
        )
    }
}

/// The chassis frame's height above each wheel centre at the state `data` was evaluated at.
fn corner_heights(data: &Data, vehicle: &Vehicle) -> Vec<f64> {
    let chassis = &data.bodies[vehicle.chassis];
    vehicle
        .wheels
        .iter()
        .map(|w| {
            let local: Vector3<f64> =
                chassis.rotation.transpose() * (data.bodies[w.body].position - chassis.position);
            -local.z
        })
        .collect()
}

/// Settles `model` in straight running at `speed` (m/s, neutral inputs) as a maneuver does
/// ([`settle_at_speed`]) and lints the settled state: stops engaged, ride heights off design,
/// tyre loads outside FZMIN..FZMAX.
pub fn settled_state(model: &Model, speed: f64) -> Result<SettledState, SolverError> {
    // A copy: the lints' settle does not add to the tables' range-exit counts of the run.
    let model = &model.clone();
    let vehicle = Vehicle::from_model(model).map_err(|e| SolverError::InvalidModel(e.message))?;
    let mut data = Data::new(model)?;
    let inputs = vec![InputSample::default(); model.inputs.len()];
    let zeros = vec![0.0; model.nq()];
    crate::evaluate(model, &mut data, 0.0, &zeros, &zeros, &inputs)?;
    let design = corner_heights(&data, &vehicle);
    let initial = settle_at_speed(model, &mut data, &vehicle, speed, &inputs)?;
    let settled = corner_heights(&data, &vehicle);
    let ride_heights: Vec<RideHeight> = vehicle
        .wheels
        .iter()
        .zip(design.iter().zip(&settled))
        .map(|(w, (&design, &settled))| RideHeight {
            wheel: model.bodies[w.body].name.clone(),
            design,
            settled,
        })
        .collect();
    let wheel_loads: Vec<WheelLoad> = data
        .tyres
        .iter()
        .map(|s| WheelLoad {
            tyre: model.forces[s.force].name.clone(),
            fz: s.output.fz,
            fz_min: s.tyre.params.ranges.fzmin,
            fz_max: s.tyre.params.ranges.fzmax,
        })
        .collect();
    let mut findings = stops_engaged(model, &initial);
    for r in &ride_heights {
        let change = r.settled - r.design;
        if change.abs() > RIDE_HEIGHT_TOLERANCE {
            findings.push(Finding {
                lint: LintName::RideHeight,
                element: Element::Body(r.wheel.clone()),
                key: None,
                message: format!(
                    "wheel `{}`: the settled ride height is {:+.1} mm from the design height \
                     ({:.4} m settled, {:.4} m at the design state, every coordinate zero; \
                     more than {:.0} mm): a spring preload or rate that does not carry the \
                     corner's load",
                    r.wheel,
                    1e3 * change,
                    r.settled,
                    r.design,
                    1e3 * RIDE_HEIGHT_TOLERANCE
                ),
            });
        }
    }
    for w in &wheel_loads {
        if let Some(message) = load_outside(w.fz, w.fz_min, w.fz_max) {
            findings.push(Finding {
                lint: LintName::TyreLoad,
                element: Element::Force(w.tyre.clone()),
                key: Some("tir"),
                message: format!("tyre `{}` at the settled state: {message}", w.tyre),
            });
        }
    }
    Ok(SettledState {
        initial,
        ride_heights,
        wheel_loads,
        findings,
    })
}

/// `Fz = 21000 N is above FZMAX = 18000 N of the .tir` when a load is outside the range.
pub fn load_outside(fz: f64, fz_min: f64, fz_max: f64) -> Option<String> {
    if fz > fz_max {
        Some(format!(
            "Fz = {fz:.0} N is above the .tir's FZMAX = {fz_max:.0} N (the Magic Formula is \
             clipped there)"
        ))
    } else if fz < fz_min {
        Some(format!(
            "Fz = {fz:.0} N is below the .tir's FZMIN = {fz_min:.0} N"
        ))
    } else {
        None
    }
}

/// A stop's force is "free" below this fraction of the law's largest |force| over its table.
pub const STOP_FREE_FRACTION: f64 = 1e-3;

/// The free band of a stop's force law: the deflections of the longest run of grid points
/// where |force| ≤ [`STOP_FREE_FRACTION`] of its largest, if that run spans at least a tenth
/// of the table's range (a spring through zero force has a run of a point or two: not a
/// stop); `None` otherwise.
fn free_band(table: &Table) -> Option<(f64, f64)> {
    let [axis] = table.axes() else { return None };
    let forces: Vec<f64> = (0..axis.len)
        .map(|k| {
            table
                .eval_output(0, &[axis.start + axis.step * k as f64])
                .value
        })
        .collect();
    let scale = forces.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    if scale == 0.0 {
        return None;
    }
    let free = |f: f64| f.abs() <= STOP_FREE_FRACTION * scale;
    let (mut best, mut start) = (None::<(usize, usize)>, None::<usize>);
    let close = |s: usize, e: usize, best: &mut Option<(usize, usize)>| {
        if best.is_none_or(|(a, b)| b - a < e - s) {
            *best = Some((s, e));
        }
    };
    for (k, &f) in forces.iter().enumerate() {
        match (free(f), start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                close(s, k - 1, &mut best);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        close(s, forces.len() - 1, &mut best);
    }
    let (a, b) = best?;
    let at = |k: usize| axis.start + axis.step * k as f64;
    (10 * (b - a) >= axis.len - 1).then(|| (at(a), at(b)))
}

/// Coordinate springs whose force table has a free band (stops) and whose settled
/// deflection is outside it.
fn stops_engaged(model: &Model, initial: &InitialState) -> Vec<Finding> {
    let mut findings = Vec::new();
    for force in &model.forces {
        let ForceKind::CoordinateSpring {
            coordinate,
            motion_ratio,
            law: Law::Table(table),
        } = &force.kind
        else {
            continue;
        };
        let Some((low, high)) = free_band(table) else {
            continue;
        };
        let deflection = motion_ratio * initial.q[*coordinate];
        if (low..=high).contains(&deflection) {
            continue;
        }
        let side = if deflection > high {
            "bump (jounce) stop"
        } else {
            "rebound stop"
        };
        // A copy: the lint's evaluation is not the run's (its range exits are not counted).
        let value = table.clone().eval_output(0, &[deflection]).value;
        findings.push(Finding {
            lint: LintName::StopEngaged,
            element: Element::Force(force.name.clone()),
            key: None,
            message: format!(
                "force `{}`: the {side} is engaged at the settled state: deflection {deflection:.4} m \
                 (coordinate `{}` = {:.4}) is outside its free band {low:.4} .. {high:.4} m, \
                 force {value:.0} N; a spring preload of the wrong sign (or a spring that does \
                 not carry the load) settles the vehicle on its stops",
                force.name, model.coordinates[*coordinate].name, initial.q[*coordinate]
            ),
        });
    }
    findings
}
