//! The output channels of a maneuver, computed from the model generically by role
//! ([`Vehicle`]), SI units:
//! - `x, y`: position of the CoG point (the whole vehicle's centre of mass at the settled
//!   initial state, fixed in the chassis: an IMU at the CoG) on the ground plane;
//! - `vx, vy, ax, ay`: velocity and acceleration of that point in vehicle axes (ISO 8855
//!   intermediate axes: x forward along the chassis' heading, y left, z vertical), the
//!   acceleration from `q̈` by [`point_acceleration`] (kinematic, no gravity component);
//! - `yaw, roll, pitch`: ISO 8855 angles of the chassis rotation ([`iso8855_angles`]);
//!   `yaw_rate`: vertical component of the chassis angular velocity;
//!   `sideslip = atan2(vy, vx)`;
//! - `steering_wheel_angle`: the steering input; `steer_*`: yaw of each steered knuckle
//!   relative to the chassis (the road-wheel steer angle including bump steer);
//! - `<wheel>_speed`: spin coordinate rates; `<tyre>_fx/_fy/_fz`: tyre forces in the contact
//!   frame (ISO-W); the macro-joint coordinates (suspension travel); `newton_iterations`.

use nalgebra::{Matrix3, Vector3};

use super::vehicle::Vehicle;
use crate::data::Data;
use crate::integrator::State;
use crate::kinematics::point_acceleration;
use crate::math::{iso8855_angles, rot_z};
use crate::model::{JointKind, Model, MACRO_TABLE_OUTPUTS};
use crate::signal::InputSample;
use crate::table::TableValue;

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
        for axis in ["fx", "fy", "fz"] {
            c.push(Channel::new(
                format!("{}_{axis}", model.forces[f].name),
                "N",
            ));
        }
    }
    for &k in &vehicle.suspension {
        c.push(Channel::new(
            model.coordinates[k].name.clone(),
            coordinate_unit(model, k),
        ));
    }
    c.push(Channel::new("newton_iterations", "-"));
    c
}

/// The vehicle-axes quantities of the CoG point after an evaluation at `state`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub position: Vector3<f64>,
    /// ISO 8855 roll, pitch, yaw.
    pub angles: Vector3<f64>,
    /// Velocity and acceleration in vehicle (intermediate) axes.
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
    pub yaw_rate: f64,
}

/// Motion of the CoG point `cog` (chassis frame); `data` must hold the evaluation at `state`.
pub fn cog_motion(
    model: &Model,
    data: &Data,
    vehicle: &Vehicle,
    state: &State,
    cog: &Vector3<f64>,
) -> Motion {
    let chassis = &data.bodies[vehicle.chassis];
    let angles = iso8855_angles(&chassis.rotation);
    let to_vehicle: Matrix3<f64> = rot_z(angles.z).transpose();
    let position = chassis.point_position(cog);
    let velocity = to_vehicle * chassis.point_velocity(cog);
    let acceleration =
        to_vehicle * point_acceleration(model, data, vehicle.chassis, cog, state.qdd.as_slice());
    Motion {
        position,
        angles,
        velocity,
        acceleration,
        yaw_rate: chassis.angular_velocity().z,
    }
}

/// Appends one row of [`channels`] to `row`; `data` must hold the evaluation at `state`.
#[allow(clippy::too_many_arguments)]
pub fn push_row(
    model: &Model,
    data: &Data,
    vehicle: &Vehicle,
    state: &State,
    cog: &Vector3<f64>,
    inputs: &[InputSample],
    newton_iterations: usize,
    row: &mut Vec<f64>,
) {
    let m = cog_motion(model, data, vehicle, state, cog);
    let chassis_rotation = data.bodies[vehicle.chassis].rotation;
    row.extend([
        state.t,
        m.position.x,
        m.position.y,
        m.angles.z,
        m.velocity.x,
        m.velocity.y,
        m.acceleration.x,
        m.acceleration.y,
        m.yaw_rate,
        m.angles.x,
        m.angles.y,
        m.velocity.y.atan2(m.velocity.x),
        vehicle.steering_input.map_or(0.0, |i| inputs[i].value),
    ]);
    for k in &vehicle.steered {
        let relative = chassis_rotation.transpose() * data.bodies[k.body].rotation;
        row.push(iso8855_angles(&relative).z);
    }
    for w in &vehicle.wheels {
        row.push(state.qd[w.spin_coordinate]);
    }
    for &f in &vehicle.tyres {
        match data.tyres.iter().find(|s| s.force == f) {
            Some(s) => row.extend([s.output.fx, s.output.fy, s.output.fz]),
            None => row.extend([f64::NAN; 3]),
        }
    }
    for &k in &vehicle.suspension {
        row.push(state.q[k]);
    }
    row.push(newton_iterations as f64);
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
