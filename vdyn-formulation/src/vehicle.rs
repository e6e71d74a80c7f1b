//! The roles of a model's parts in a maneuver, found from the model's structure (not by
//! hard-coded indices):
//! - chassis: the child of the `free` joint on the ground (exactly one);
//! - steering input: the input named [`STEERING_INPUT`] (optional: coast-down needs none);
//! - drive inputs: inputs of `wheel_torque` elements whose name starts with [`DRIVE_PREFIX`];
//! - brake inputs: likewise with [`BRAKE_PREFIX`] (signed hub torques; a braking maneuver
//!   makes them oppose the wheel's rotation), each with its wheel;
//! - wheels: the children of revolute spin joints of tyre or wheel-torque elements, in joint
//!   order; their spin coordinate rates are the wheel speeds;
//! - steered knuckles: children of macro-joints with a rheonomic signal, named by the signal;
//!   the steering lock is where their signal tables end ([`Vehicle::steering_lock`]);
//! - suspension: the coordinates of all macro-joints.

use nalgebra::Vector3;

use crate::model::{BodyId, CoordinateId, ForceKind, InputId, JointKind, Model};

/// The model lacks a part a role needs (no chassis, a wheel joint that is not revolute, no
/// steering or drive input for a maneuver that needs it).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct VehicleError(pub String);

pub const STEERING_INPUT: &str = "steering_wheel_angle";
pub const DRIVE_PREFIX: &str = "drive";
pub const BRAKE_PREFIX: &str = "brake";

#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    pub body: BodyId,
    pub spin_coordinate: CoordinateId,
    /// Unit spin axis in the wheel frame (= the revolute axis, which a rotation about itself
    /// leaves unchanged).
    pub axis: Vector3<f64>,
    /// Indices into `Model::forces` of the tyre elements on this wheel.
    pub tyres: Vec<usize>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SteeredKnuckle {
    pub body: BodyId,
    /// The rheonomic signal of its macro-joint (`steer_fl`).
    pub name: String,
    pub signal: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    pub chassis: BodyId,
    /// The coordinates of the chassis' free joint: x, y, z, α, β, γ.
    pub chassis_coordinates: [CoordinateId; 6],
    pub steering_input: Option<InputId>,
    pub drive_inputs: Vec<InputId>,
    pub wheels: Vec<Wheel>,
    /// Indices into `wheels` of the wheels the drive inputs act on.
    pub driven_wheels: Vec<usize>,
    /// Brake inputs (names starting with [`BRAKE_PREFIX`]) with the index into `wheels` of
    /// the wheel each acts on, in force order.
    pub brake_inputs: Vec<(InputId, usize)>,
    pub steered: Vec<SteeredKnuckle>,
    pub suspension: Vec<CoordinateId>,
    /// Tyre elements (indices into `Model::forces`) in force order, as `Data::tyres`.
    pub tyres: Vec<usize>,
    pub mass: f64,
}

impl Vehicle {
    pub fn from_model(model: &Model) -> Result<Vehicle, VehicleError> {
        let free: Vec<_> = model
            .joints
            .iter()
            .filter(|j| j.parent.is_none() && matches!(j.kind, JointKind::Free))
            .collect();
        let [chassis_joint] = free.as_slice() else {
            return Err(VehicleError(format!(
                "model `{}` has {} free joints on the ground; a vehicle has exactly one (its chassis)",
                model.name,
                free.len()
            )));
        };
        let c0 = chassis_joint.first_coordinate;
        let chassis_coordinates = [c0, c0 + 1, c0 + 2, c0 + 3, c0 + 4, c0 + 5];
        let mut wheels: Vec<Wheel> = Vec::new();
        let mut drive_inputs = Vec::new();
        let mut tyres = Vec::new();
        let mut driven_bodies = Vec::new();
        let mut braked_bodies = Vec::new();
        for (index, force) in model.forces.iter().enumerate() {
            let (joint, tyre) = match &force.kind {
                ForceKind::Tyre(t) => {
                    tyres.push(index);
                    (t.spin_joint, Some(index))
                }
                ForceKind::WheelTorque { joint, input } => {
                    if model.inputs[*input].name.starts_with(DRIVE_PREFIX)
                        && !drive_inputs.contains(input)
                    {
                        drive_inputs.push(*input);
                    }
                    if model.inputs[*input].name.starts_with(DRIVE_PREFIX) {
                        driven_bodies.push(model.joints[*joint].child);
                    }
                    if model.inputs[*input].name.starts_with(BRAKE_PREFIX)
                        && !braked_bodies.iter().any(|(i, _)| i == input)
                    {
                        braked_bodies.push((*input, model.joints[*joint].child));
                    }
                    (*joint, None)
                }
                _ => continue,
            };
            let j = &model.joints[joint];
            let JointKind::Revolute { axis, .. } = &j.kind else {
                return Err(VehicleError(format!(
                    "force `{}`: its wheel's joint `{}` is not revolute",
                    force.name, j.name
                )));
            };
            match wheels.iter_mut().find(|w| w.body == j.child) {
                Some(w) => w.tyres.extend(tyre),
                None => wheels.push(Wheel {
                    body: j.child,
                    spin_coordinate: j.first_coordinate,
                    axis: *axis,
                    tyres: tyre.into_iter().collect(),
                }),
            }
        }
        wheels.sort_by_key(|w| w.spin_coordinate);
        let driven_wheels = (0..wheels.len())
            .filter(|&i| driven_bodies.contains(&wheels[i].body))
            .collect();
        let brake_inputs = braked_bodies
            .iter()
            .filter_map(|&(input, body)| {
                let wheel = wheels.iter().position(|w| w.body == body)?;
                Some((input, wheel))
            })
            .collect();
        let mut steered = Vec::new();
        let mut suspension = Vec::new();
        for j in &model.joints {
            if let JointKind::Macro(m) = &j.kind {
                suspension.extend(j.coordinates());
                if let Some(signal) = m.rheonomic {
                    steered.push(SteeredKnuckle {
                        body: j.child,
                        name: model.signals[signal].name.clone(),
                        signal,
                    });
                }
            }
        }
        Ok(Vehicle {
            chassis: chassis_joint.child,
            chassis_coordinates,
            steering_input: model.input_index(STEERING_INPUT),
            drive_inputs,
            wheels,
            driven_wheels,
            brake_inputs,
            steered,
            suspension,
            tyres,
            mass: model.bodies.iter().map(|b| b.mass).sum(),
        })
    }

    /// The steering input, or an error naming the maneuver that needs it.
    pub fn require_steering(&self, maneuver: &str) -> Result<InputId, VehicleError> {
        self.steering_input.ok_or_else(|| {
            VehicleError(format!(
                "{maneuver} needs a model input named `{STEERING_INPUT}`"
            ))
        })
    }

    /// The brake inputs with their wheels, or an error naming the maneuver that needs them.
    pub fn require_brakes(&self, maneuver: &str) -> Result<&[(InputId, usize)], VehicleError> {
        if self.brake_inputs.is_empty() {
            return Err(VehicleError(format!(
                "{maneuver} brakes with hub torque: the model needs `wheel_torque` elements on inputs named `{BRAKE_PREFIX}...`"
            )));
        }
        Ok(&self.brake_inputs)
    }

    /// The steering lock: the largest steering-wheel angle (rad, positive) every steered
    /// knuckle's signal table covers to the left and to the right, i.e. the smallest of
    /// their range ends in magnitude (`None`: no steered knuckle has a table; a gain has no
    /// lock).
    pub fn steering_lock(&self, model: &Model) -> Option<f64> {
        self.steered
            .iter()
            .filter_map(|k| match &model.signals[k.signal].map {
                crate::model::SignalMap::Table(table) => {
                    let (low, high) = table.range(0);
                    Some(high.min(-low))
                }
                crate::model::SignalMap::Gain(_) => None,
            })
            .reduce(f64::min)
    }

    /// The drive inputs, or an error naming the maneuver that needs them.
    pub fn require_drive(&self, maneuver: &str) -> Result<&[InputId], VehicleError> {
        if self.drive_inputs.is_empty() {
            return Err(VehicleError(format!(
                "{maneuver} holds the speed with drive torque: the model needs `wheel_torque` elements on inputs named `{DRIVE_PREFIX}...`"
            )));
        }
        Ok(&self.drive_inputs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Body, Force, Input, IntegratorSettings, Joint};
    use crate::road::RoadConfig;
    use nalgebra::Matrix3;

    /// A chassis on a free joint with two wheels on revolute joints (no tyres), one driven,
    /// one braked, in zero gravity.
    fn toy(free_joints: usize) -> Result<Model, crate::model::ModelError> {
        let body = |name: &str, mass: f64| Body {
            name: name.into(),
            mass,
            com: Vector3::zeros(),
            inertia: Matrix3::identity() * mass * 0.1,
        };
        let mut bodies = vec![
            body("chassis", 1000.0),
            body("wheel_r", 20.0),
            body("wheel_l", 20.0),
        ];
        let spin = |parent, child, y: f64, first| Joint {
            name: format!("spin_{child}"),
            parent: Some(parent),
            child,
            kind: JointKind::Revolute {
                origin: Vector3::new(0.0, y, 0.0),
                axis: Vector3::y(),
            },
            first_coordinate: first,
        };
        let mut joints = vec![
            Joint {
                name: "chassis".into(),
                parent: None,
                child: 0,
                kind: JointKind::Free,
                first_coordinate: 0,
            },
            spin(0, 1, -0.8, 6),
            spin(0, 2, 0.8, 7),
        ];
        if free_joints == 2 {
            bodies.push(body("trailer", 500.0));
            joints.push(Joint {
                name: "trailer".into(),
                parent: None,
                child: 3,
                kind: JointKind::Free,
                first_coordinate: 8,
            });
        }
        let inputs = ["steering_wheel_angle", "brake_torque_r", "drive_torque_l"]
            .iter()
            .map(|n| Input {
                name: (*n).into(),
                unit: "rad".into(),
            })
            .collect();
        let torque = |name: &str, joint, input| Force {
            name: name.into(),
            kind: ForceKind::WheelTorque { joint, input },
        };
        Model::new(
            "toy",
            Vector3::zeros(),
            IntegratorSettings::default(),
            inputs,
            Vec::new(),
            bodies,
            joints,
            Vec::new(),
            vec![torque("brake_r", 1, 1), torque("drive_l", 2, 2)],
            RoadConfig::flat(1.0),
        )
    }

    #[test]
    fn roles_come_from_the_structure() {
        let model = toy(1).unwrap();
        let v = Vehicle::from_model(&model).unwrap();
        assert_eq!(v.chassis, 0);
        assert_eq!(v.chassis_coordinates, [0, 1, 2, 3, 4, 5]);
        assert_eq!(v.steering_input, Some(0));
        assert_eq!(v.drive_inputs, vec![2]);
        // wheels in coordinate order; the driven one is the left (body 2, coordinate 7)
        let bodies: Vec<_> = v
            .wheels
            .iter()
            .map(|w| (w.body, w.spin_coordinate))
            .collect();
        assert_eq!(bodies, vec![(1, 6), (2, 7)]);
        assert_eq!(v.driven_wheels, vec![1]);
        // the brake on the right wheel (body 1, wheel 0), by its name's prefix
        assert_eq!(v.brake_inputs, vec![(1, 0)]);
        assert!(v.require_brakes("brake").is_ok());
        assert_eq!(v.steering_lock(&model), None);
        assert!(v.tyres.is_empty() && v.steered.is_empty() && v.suspension.is_empty());
        assert_eq!(v.mass, 1040.0);
        let e = Vehicle::from_model(&toy(2).unwrap())
            .unwrap_err()
            .to_string();
        assert!(e.contains("2 free joints"), "{e}");
    }
}
