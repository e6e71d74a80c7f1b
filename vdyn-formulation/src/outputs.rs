//! The output channels of a maneuver and the stage that computes them (SI units, radians,
//! ISO 8855 axes: x forward, y left, z up).
//!
//! The outputs stage ([`OutputStage`]) evaluates the reference model (generic
//! [`crate::evaluate`] on its own [`Data`]) at the accepted state `(t, q, q̇, inputs)` of
//! whichever solver stepped ([`Dynamics`]: generic or generated), and solves `M q̈ = Q` there
//! for the accelerations. It never reads a solver's workspace: the Newton step does not
//! evaluate at the accepted state (COMMON interface 1), and a generated solver has no `Data`.
//! The accelerations are therefore the model's exact ones at the accepted state, not the
//! trapezoidal `q̈ = 4/dt² q + q̈*`, which carries the Newton tolerance amplified by 4/dt².
//!
//! The channel values are computed by [`crate::vehicle_outputs`], written once over the
//! scalar: the stage runs it with `f64` on its forward pass, the compiler traces it into the
//! plan's outputs kernel.
//!
//! | channel | unit | definition |
//! |---|---|---|
//! | `t` | s | the solver's time |
//! | `x, y` | m | ground-plane position of the CoG point: the whole vehicle's centre of mass at the settled initial state, fixed in the chassis (an IMU at the CoG) |
//! | `yaw` | rad | ISO 8855 yaw ψ of the chassis ([`crate::vehicle_outputs::iso8855_angles`]) |
//! | `vx, vy` | m/s | velocity of the CoG point in the intermediate axes (x along the chassis heading, y left, z vertical) |
//! | `ax, ay` | m/s² | kinematic acceleration of the CoG point in the intermediate axes, from the exact `q̈` ([`crate::kinematics::point_acceleration`]); no gravity component |
//! | `ax_imu, ay_imu` | m/s² | what an accelerometer at the CoG point, fixed to the chassis, reads: the specific force `a − g` (g the model's gravity vector, (0, 0, −9.81)) along the chassis x and y axes. At rest on a level road both are 0; with body roll φ or pitch θ (or on a slope) they see gravity: for a pure roll φ (positive: left side up, as in a left turn) `ay_imu = ay cos φ + (az + g) sin φ`, so in a steady left turn `ay_imu > ay` |
//! | `yaw_rate` | rad/s | vertical (global z) component of the chassis angular velocity |
//! | `roll, pitch` | rad | ISO 8855 roll φ and pitch θ of the chassis |
//! | `sideslip` | rad | `atan2(vy, vx)` at the CoG point |
//! | `steering_wheel_angle` | rad | the steering input (positive: left) |
//! | `steer_*` | rad | yaw of each steered knuckle relative to the chassis (road-wheel steer, including bump steer) |
//! | `<wheel>_speed` | rad/s | spin coordinate rates |
//! | `<tyre>_fx, _fy, _fz` | N | tyre force on the wheel in its contact frame (ISO-W / TYDEX W: x along the wheel heading in the road plane, z the road normal up, y left) |
//! | `<tyre>_mz` | N m | aligning moment on the wheel about the contact-frame z axis (ISO-W; the Magic Formula's Mz: positive turns the wheel left) |
//! | suspension coordinates | m or rad | travel of every suspension coordinate (`vehicle.suspension`, or every joint below the chassis that is not a wheel spin: macro, prismatic, revolute), named by the coordinate ([`coordinate_unit`]) |
//! | model inputs | the input's `unit` (`-` if none) | every model input by its name ([`Vehicle::recorded_inputs`]: all but a steering input named `steering_wheel_angle`, which is that channel already), as the step was driven with: drive and brake torques, pedals, so that `replay --inputs` of the CSV drives the run again |
//! | `<input>_rate`, `<input>_accel` | the input's unit per s, per s² | rate and acceleration of each input that drives a signal ([`Vehicle::rate_recorded_inputs`]: the steering), which a rheonomic knuckle reads; the replay takes them from the file |
//! | `newton_iterations` | - | Newton iterations of the step that produced the row (0 for the initial row) |

use nalgebra::{DMatrix, DVector, Vector3};

use crate::context::ModelValues;
use crate::data::Data;
use crate::dynamics::Dynamics;
use crate::error::{NonFiniteQuantity, SolverError};
use crate::evaluate::evaluate;
use crate::integrator::accelerations;
use crate::model::{JointKind, Model, MACRO_TABLE_OUTPUTS};
use crate::signal::InputSample;
use crate::spatial::Vec3;
use crate::table::TableValue;
use crate::vehicle::Vehicle;
use crate::vehicle_outputs::{cog_motion, vehicle_channels, VehicleState};

/// A column: name and SI unit (written `name [unit]`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Channel {
    pub name: String,
    pub unit: String,
}

impl Channel {
    fn new(name: impl Into<String>, unit: &str) -> Channel {
        Channel {
            name: name.into(),
            unit: unit.into(),
        }
    }

    /// `name [unit]`.
    pub fn header(&self) -> String {
        format!("{} [{}]", self.name, self.unit)
    }
}

/// The channels in column order.
pub fn channels(model: &Model, vehicle: &Vehicle) -> Vec<Channel> {
    let mut c: Vec<Channel> = [
        ("t", "s"),
        ("x", "m"),
        ("y", "m"),
        ("yaw", "rad"),
        ("vx", "m/s"),
        ("vy", "m/s"),
        ("ax", "m/s^2"),
        ("ay", "m/s^2"),
        ("yaw_rate", "rad/s"),
        ("roll", "rad"),
        ("pitch", "rad"),
        ("sideslip", "rad"),
        ("steering_wheel_angle", "rad"),
        ("ax_imu", "m/s^2"),
        ("ay_imu", "m/s^2"),
    ]
    .iter()
    .map(|&(n, u)| Channel::new(n, u))
    .collect();
    for k in &vehicle.steered {
        c.push(Channel::new(k.name.clone(), "rad"));
    }
    for w in &vehicle.wheels {
        c.push(Channel::new(
            format!("{}_speed", model.bodies[w.body].name),
            "rad/s",
        ));
    }
    for &f in &vehicle.tyres {
        for (axis, unit) in [("fx", "N"), ("fy", "N"), ("fz", "N"), ("mz", "N m")] {
            c.push(Channel::new(
                format!("{}_{axis}", model.forces[f].name),
                unit,
            ));
        }
    }
    for &k in &vehicle.suspension {
        c.push(Channel::new(
            model.coordinates[k].name.clone(),
            coordinate_unit(model, k),
        ));
    }
    for i in vehicle.recorded_inputs(model) {
        let input = &model.inputs[i];
        let unit = if input.unit.is_empty() {
            "-"
        } else {
            input.unit.as_str()
        };
        c.push(Channel::new(input.name.clone(), unit));
    }
    for i in vehicle.rate_recorded_inputs(model) {
        let input = &model.inputs[i];
        let unit = if input.unit.is_empty() {
            "1"
        } else {
            input.unit.as_str()
        };
        c.push(Channel::new(
            format!("{}_rate", input.name),
            &format!("{unit}/s"),
        ));
        c.push(Channel::new(
            format!("{}_accel", input.name),
            &format!("{unit}/s^2"),
        ));
    }
    c.push(Channel::new("newton_iterations", "-"));
    c
}

/// The vehicle-axes quantities of the CoG point at the stage's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub position: Vector3<f64>,
    /// ISO 8855 roll, pitch, yaw.
    pub angles: Vector3<f64>,
    /// Velocity and acceleration in vehicle (intermediate) axes.
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
    /// Specific force `a − g` in chassis axes (what an accelerometer fixed there reads).
    pub specific_force: Vector3<f64>,
    pub yaw_rate: f64,
}

/// The outputs stage: the reference model evaluated at a solver's accepted state, with the
/// accelerations solved from `M q̈ = Q` there (module docs).
#[derive(Debug, Clone)]
pub struct OutputStage {
    data: Data,
    q: DVector<f64>,
    qd: DVector<f64>,
    /// `q̈` from `M q̈ = Q` at `(t, q, q̇)`.
    qdd: DVector<f64>,
    /// LU factors of `M`, and its pivots.
    mass_factors: DMatrix<f64>,
    pivots: Vec<usize>,
}

impl OutputStage {
    pub fn new(model: &Model) -> Result<OutputStage, SolverError> {
        let nq = model.nq();
        Ok(OutputStage {
            data: Data::new(model)?,
            q: DVector::zeros(nq),
            qd: DVector::zeros(nq),
            qdd: DVector::zeros(nq),
            mass_factors: DMatrix::zeros(nq, nq),
            pivots: vec![0; nq],
        })
    }

    /// Evaluates `model` at the current state of `solver` with `inputs` (the inputs its last
    /// step was sampled with) and solves `M q̈ = Q` there. Relaxed tyres take the solver's
    /// committed relaxation states, so their forces are the solver's.
    pub fn evaluate(
        &mut self,
        model: &Model,
        solver: &dyn Dynamics,
        inputs: &[InputSample],
    ) -> Result<(), SolverError> {
        let nq = model.nq();
        if solver.nq() != nq {
            return Err(SolverError::Dimension {
                what: "solver state",
                expected: nq,
                found: solver.nq(),
            });
        }
        for (k, slot) in self.data.tyres.iter_mut().enumerate() {
            if let Some(r) = slot.relaxation.as_mut() {
                *r = solver.relaxation_state(k).ok_or_else(|| {
                    SolverError::InvalidModel(format!(
                        "tyre `{}` relaxes its slips but the solver keeps no relaxation states",
                        model.forces[slot.force].name
                    ))
                })?;
            }
        }
        let t = solver.time();
        self.q.copy_from_slice(solver.q());
        self.qd.copy_from_slice(solver.qd());
        evaluate(
            model,
            &mut self.data,
            t,
            self.q.as_slice(),
            self.qd.as_slice(),
            inputs,
        )?;
        self.qdd.copy_from(&self.data.forces);
        accelerations(
            model,
            &self.data.mass,
            &mut self.mass_factors,
            &mut self.pivots,
            t,
            NonFiniteQuantity::Acceleration,
            &mut self.qdd,
        )?;
        Ok(())
    }

    /// The evaluation of the last [`OutputStage::evaluate`].
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// The coordinates of the last evaluated state.
    pub fn q(&self) -> &[f64] {
        self.q.as_slice()
    }

    /// `q̈` from `M q̈ = Q` at the last evaluated state.
    pub fn qdd(&self) -> &[f64] {
        self.qdd.as_slice()
    }

    /// `q`, `q̇` of the last evaluated state.
    pub fn state(&self) -> (&[f64], &[f64]) {
        (self.q.as_slice(), self.qd.as_slice())
    }

    /// The state of the last evaluation, as the channels read it.
    fn vehicle_state(&self) -> VehicleState<'_, f64> {
        VehicleState {
            bodies: &self.data.body_kinematics,
            joints: &self.data.joint_kinematics,
            q: self.q.as_slice(),
            qd: self.qd.as_slice(),
            qdd: self.qdd.as_slice(),
        }
    }

    /// Motion of the CoG point `cog` (chassis frame): `vehicle_outputs::cog_motion`.
    pub fn motion(&self, model: &Model, vehicle: &Vehicle, cog: &Vector3<f64>) -> Motion {
        let ctx = ModelValues::new(model, &[]);
        let m = cog_motion(
            model,
            &ctx,
            vehicle,
            &self.vehicle_state(),
            &Vec3::from_f64(cog),
        );
        Motion {
            position: m.position.to_nalgebra(),
            angles: m.angles.to_nalgebra(),
            velocity: m.velocity.to_nalgebra(),
            acceleration: m.acceleration.to_nalgebra(),
            specific_force: m.specific_force.to_nalgebra(),
            yaw_rate: m.yaw_rate,
        }
    }

    /// Appends one row of [`channels`] at the last evaluated state to `row`: `t`, the state's
    /// channels (`vehicle_outputs::vehicle_channels`, the function the compiler traces into
    /// the outputs kernel), `newton_iterations`.
    #[allow(clippy::too_many_arguments)]
    pub fn push_row(
        &self,
        model: &Model,
        vehicle: &Vehicle,
        cog: &Vector3<f64>,
        inputs: &[InputSample],
        newton_iterations: usize,
        row: &mut Vec<f64>,
    ) {
        let data = &self.data;
        row.push(data.t);
        let ctx = ModelValues::new(model, inputs);
        vehicle_channels(
            model,
            &ctx,
            vehicle,
            &self.vehicle_state(),
            &Vec3::from_f64(cog),
            |f| data.tyre_of_force[f].and_then(|slot| data.tyre_results[slot]),
            row,
        );
        row.push(newton_iterations as f64);
    }
}

/// The unit of coordinate `k`: by joint kind, and for a macro-joint by whether its table
/// moves the child frame mostly in translation or in rotation per unit of the coordinate (at
/// the centre of the table).
pub fn coordinate_unit(model: &Model, k: usize) -> &'static str {
    let joint = &model.joints[model.coordinates[k].joint];
    let local = k - joint.first_coordinate;
    match &joint.kind {
        JointKind::Free => {
            if local < 3 {
                "m"
            } else {
                "rad"
            }
        }
        JointKind::Revolute { .. } => "rad",
        JointKind::Prismatic { .. } => "m",
        JointKind::Macro(m) => {
            let x: Vec<f64> = m
                .table
                .axes()
                .iter()
                .map(|a| a.start + 0.5 * a.step * (a.len - 1) as f64)
                .collect();
            let mut out = [TableValue::default(); MACRO_TABLE_OUTPUTS.len()];
            m.table.eval(&x, &mut out);
            let norm = |r: std::ops::Range<usize>| -> f64 {
                out[r].iter().map(|v| v.d[local] * v.d[local]).sum::<f64>()
            };
            if norm(3..6) > norm(0..3) {
                "rad"
            } else {
                "m"
            }
        }
    }
}
