//! The roles of a model's parts in a maneuver (DESIGN §2 `vehicle:`, §7). The model file's
//! `vehicle:` block declares them ([`VehicleRoles`], names resolved to indices by the
//! loader); a role it leaves out is found by the naming convention, from the model's
//! structure (not by hard-coded indices). [`Vehicle::from_model`] is the one place roles are
//! resolved:
//! - chassis: `vehicle.chassis`, or the child of the `free` joint on the ground (exactly one);
//!   either way the child of a free joint on the ground, whose coordinates are the chassis';
//! - wheels: `vehicle.wheels` (each with its tyres, or the tyre elements on it), or the
//!   children of the revolute spin joints of tyre or wheel-torque elements, in joint order;
//!   their spin coordinate rates are the wheel speeds;
//! - steering input: `vehicle.steering.input`, or the input named [`STEERING_INPUT`]
//!   (optional: coast-down needs none); its `ratio` (steering-wheel angle per road-wheel
//!   angle) overrides the one found from the steered knuckles' signals in reports;
//! - steered knuckles: children of macro-joints with a rheonomic signal (only those whose
//!   signal `vehicle.steering.signals` lists, if given), named by the signal; the steering
//!   lock is where their signal tables end ([`Vehicle::steering_lock`]);
//! - drive inputs: `vehicle.drive`, or the inputs of `wheel_torque` elements whose name starts
//!   with [`DRIVE_PREFIX`];
//! - brake inputs: `vehicle.brakes` (each with its wheel, or the wheel of its `wheel_torque`
//!   element), or likewise with [`BRAKE_PREFIX`] (signed hub torques; a braking maneuver
//!   makes them oppose the wheel's rotation);
//! - suspension: `vehicle.suspension` (coordinates per corner), or the coordinates of every
//!   joint below the chassis that is not a wheel's spin joint (macro, prismatic or revolute),
//!   one corner per joint. They are settled with the chassis and written as travel channels.

use nalgebra::Vector3;

use crate::model::{BodyId, CoordinateId, ForceKind, InputId, JointId, JointKind, Model};

/// The model lacks a part a role needs (no chassis, a wheel joint that is not revolute, no
/// steering or drive input for a maneuver that needs it), or a declared role does not fit
/// the model. `role` is the `vehicle:` key concerned (the loader points at it).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct VehicleError {
    pub role: Option<&'static str>,
    pub message: String,
}

impl VehicleError {
    fn new(role: &'static str, message: String) -> VehicleError {
        VehicleError {
            role: Some(role),
            message,
        }
    }
}

pub const STEERING_INPUT: &str = "steering_wheel_angle";
pub const DRIVE_PREFIX: &str = "drive";
pub const BRAKE_PREFIX: &str = "brake";

pub use crate::model::{BrakeRole, SteeringRole, SuspensionCorner, VehicleRoles, WheelRole};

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
    /// The declared steering ratio (`vehicle.steering.ratio`), steering-wheel angle per
    /// road-wheel angle.
    pub steering_ratio: Option<f64>,
    pub drive_inputs: Vec<InputId>,
    pub wheels: Vec<Wheel>,
    /// Indices into `wheels` of the wheels the drive inputs act on.
    pub driven_wheels: Vec<usize>,
    /// Brake inputs with the index into `wheels` of the wheel each acts on.
    pub brake_inputs: Vec<(InputId, usize)>,
    pub steered: Vec<SteeredKnuckle>,
    /// The suspension coordinates per corner; `suspension` is their concatenation.
    pub corners: Vec<SuspensionCorner>,
    pub suspension: Vec<CoordinateId>,
    /// Tyre elements (indices into `Model::forces`) in force order, as `Data::tyres`.
    pub tyres: Vec<usize>,
    pub mass: f64,
}

/// The wheel-torque elements of `model`: `(force index, spin joint, input)`.
fn wheel_torques(model: &Model) -> impl Iterator<Item = (usize, JointId, InputId)> + '_ {
    model
        .forces
        .iter()
        .enumerate()
        .filter_map(|(f, force)| match force.kind {
            ForceKind::WheelTorque { joint, input } => Some((f, joint, input)),
            _ => None,
        })
}

impl Vehicle {
    pub fn from_model(model: &Model) -> Result<Vehicle, VehicleError> {
        let roles = &model.roles;
        let chassis_joint = match roles.chassis {
            Some(body) => {
                let j = &model.joints[model.parent_joint[body]];
                if j.parent.is_some() || !matches!(j.kind, JointKind::Free) {
                    return Err(VehicleError::new(
                        "chassis",
                        format!(
                            "vehicle.chassis: body `{}` hangs on joint `{}`, which is not a `free` joint on the ground",
                            model.bodies[body].name, j.name
                        ),
                    ));
                }
                j
            }
            None => {
                let free: Vec<_> = model
                    .joints
                    .iter()
                    .filter(|j| j.parent.is_none() && matches!(j.kind, JointKind::Free))
                    .collect();
                let [chassis_joint] = *free.as_slice() else {
                    return Err(VehicleError::new(
                        "chassis",
                        format!(
                            "model `{}` has {} free joints on the ground; a vehicle has exactly one (its chassis) unless the model file declares it: `vehicle: {{chassis: <body>}}`",
                            model.name,
                            free.len()
                        ),
                    ));
                };
                chassis_joint
            }
        };
        let chassis = chassis_joint.child;
        let c0 = chassis_joint.first_coordinate;
        let chassis_coordinates = [c0, c0 + 1, c0 + 2, c0 + 3, c0 + 4, c0 + 5];
        let tyres: Vec<usize> = model
            .forces
            .iter()
            .enumerate()
            .filter(|(_, f)| matches!(f.kind, ForceKind::Tyre(_)))
            .map(|(i, _)| i)
            .collect();
        let tyre_body = |f: usize| match &model.forces[f].kind {
            ForceKind::Tyre(t) => Some(model.joints[t.spin_joint].child),
            _ => None,
        };
        // A wheel: the child of a revolute joint; `what` names the element or key asking.
        let wheel = |body: BodyId, tyres: Vec<usize>, what: String, role: &'static str| {
            let j = &model.joints[model.parent_joint[body]];
            let JointKind::Revolute { axis, .. } = &j.kind else {
                return Err(VehicleError::new(
                    role,
                    format!(
                        "{what}: its wheel's joint `{}` is not revolute (a wheel spins on a revolute joint)",
                        j.name
                    ),
                ));
            };
            Ok(Wheel {
                body,
                spin_coordinate: j.first_coordinate,
                axis: *axis,
                tyres,
            })
        };
        let wheels: Vec<Wheel> =
            match &roles.wheels {
                Some(declared) => {
                    let mut wheels = Vec::with_capacity(declared.len());
                    for w in declared {
                        let name = &model.bodies[w.body].name;
                        let on_it: Vec<usize> = match &w.tyres {
                            Some(t) => {
                                for &f in t {
                                    if tyre_body(f) != Some(w.body) {
                                        return Err(VehicleError::new(
                                            "wheels",
                                            format!(
                                            "vehicle.wheels: `{}` is not a tyre on wheel `{name}`",
                                            model.forces[f].name
                                        ),
                                        ));
                                    }
                                }
                                t.clone()
                            }
                            None => tyres
                                .iter()
                                .copied()
                                .filter(|&f| tyre_body(f) == Some(w.body))
                                .collect(),
                        };
                        wheels.push(wheel(
                            w.body,
                            on_it,
                            format!("vehicle.wheels: `{name}`"),
                            "wheels",
                        )?);
                    }
                    // every tyre and wheel torque acts on a declared wheel: the settle spins the
                    // wheels, the brakes and the drive find theirs among them
                    let elements = tyres
                        .iter()
                        .map(|&f| (f, tyre_body(f).unwrap_or(chassis)))
                        .chain(wheel_torques(model).map(|(f, j, _)| (f, model.joints[j].child)));
                    for (f, body) in elements {
                        if !wheels.iter().any(|w| w.body == body) {
                            return Err(VehicleError::new(
                                "wheels",
                                format!(
                                    "force `{}` acts on `{}`, which `vehicle.wheels` does not list",
                                    model.forces[f].name, model.bodies[body].name
                                ),
                            ));
                        }
                    }
                    wheels
                }
                None => {
                    let mut wheels: Vec<Wheel> = Vec::new();
                    let elements = model.forces.iter().enumerate().filter_map(|(f, force)| {
                        match &force.kind {
                            ForceKind::Tyre(t) => Some((f, t.spin_joint, Some(f))),
                            ForceKind::WheelTorque { joint, .. } => Some((f, *joint, None)),
                            _ => None,
                        }
                    });
                    for (f, joint, tyre) in elements {
                        let body = model.joints[joint].child;
                        match wheels.iter_mut().find(|w| w.body == body) {
                            Some(w) => w.tyres.extend(tyre),
                            None => wheels.push(wheel(
                                body,
                                tyre.into_iter().collect(),
                                format!("force `{}`", model.forces[f].name),
                                "wheels",
                            )?),
                        }
                    }
                    wheels.sort_by_key(|w| w.spin_coordinate);
                    wheels
                }
            };
        let wheel_index = |body: BodyId| wheels.iter().position(|w| w.body == body);

        let drive_inputs: Vec<InputId> = match &roles.drive {
            Some(declared) => {
                for &i in declared {
                    if !wheel_torques(model).any(|(_, _, input)| input == i) {
                        return Err(VehicleError::new(
                            "drive",
                            format!(
                                "vehicle.drive: input `{}` drives no `wheel_torque` element",
                                model.inputs[i].name
                            ),
                        ));
                    }
                }
                declared.clone()
            }
            None => {
                let mut inputs = Vec::new();
                for (_, _, input) in wheel_torques(model) {
                    if model.inputs[input].name.starts_with(DRIVE_PREFIX)
                        && !inputs.contains(&input)
                    {
                        inputs.push(input);
                    }
                }
                inputs
            }
        };
        let mut driven_wheels: Vec<usize> = wheel_torques(model)
            .filter(|(_, _, input)| drive_inputs.contains(input))
            .filter_map(|(_, j, _)| wheel_index(model.joints[j].child))
            .collect();
        driven_wheels.sort_unstable();
        driven_wheels.dedup();

        let brake_inputs: Vec<(InputId, usize)> = match &roles.brakes {
            Some(declared) => {
                let mut brakes = Vec::with_capacity(declared.len());
                for b in declared {
                    let name = &model.inputs[b.input].name;
                    let body = match b.wheel {
                        Some(body) => body,
                        None => {
                            let mut bodies: Vec<BodyId> = wheel_torques(model)
                                .filter(|(_, _, input)| *input == b.input)
                                .map(|(_, j, _)| model.joints[j].child)
                                .collect();
                            bodies.dedup();
                            let [body] = bodies.as_slice() else {
                                return Err(VehicleError::new(
                                    "brakes",
                                    format!(
                                        "vehicle.brakes: input `{name}` drives {} `wheel_torque` elements on different wheels or none; name its wheel: `brakes: {{{name}: <wheel>}}`",
                                        bodies.len()
                                    ),
                                ));
                            };
                            *body
                        }
                    };
                    let Some(w) = wheel_index(body) else {
                        return Err(VehicleError::new(
                            "brakes",
                            format!(
                                "vehicle.brakes: the wheel of `{name}`, `{}`, is not a wheel of the vehicle",
                                model.bodies[body].name
                            ),
                        ));
                    };
                    brakes.push((b.input, w));
                }
                brakes
            }
            None => {
                let mut brakes: Vec<(InputId, usize)> = Vec::new();
                for (_, j, input) in wheel_torques(model) {
                    if model.inputs[input].name.starts_with(BRAKE_PREFIX)
                        && !brakes.iter().any(|(i, _)| *i == input)
                    {
                        if let Some(w) = wheel_index(model.joints[j].child) {
                            brakes.push((input, w));
                        }
                    }
                }
                brakes
            }
        };

        let (steering_input, steering_ratio, steering_signals) = match &roles.steering {
            Some(s) => (Some(s.input), s.ratio, s.signals.clone()),
            None => (model.input_index(STEERING_INPUT), None, None),
        };
        let mut steered = Vec::new();
        for j in &model.joints {
            if let JointKind::Macro(m) = &j.kind {
                if let Some(signal) = m.rheonomic {
                    if steering_signals
                        .as_ref()
                        .is_none_or(|listed| listed.contains(&signal))
                    {
                        steered.push(SteeredKnuckle {
                            body: j.child,
                            name: model.signals[signal].name.clone(),
                            signal,
                        });
                    }
                }
            }
        }
        if let (Some(listed), Some(input)) = (&steering_signals, steering_input) {
            for &signal in listed {
                let s = &model.signals[signal];
                if s.input != input {
                    return Err(VehicleError::new(
                        "steering",
                        format!(
                            "vehicle.steering.signals: signal `{}` is driven by input `{}`, not by the steering input `{}`",
                            s.name, model.inputs[s.input].name, model.inputs[input].name
                        ),
                    ));
                }
                if !steered.iter().any(|k| k.signal == signal) {
                    return Err(VehicleError::new(
                        "steering",
                        format!(
                            "vehicle.steering.signals: signal `{}` steers no macro-joint (no `rheonomic: {}`)",
                            s.name, s.name
                        ),
                    ));
                }
            }
        }

        let below_chassis = |mut body: BodyId| loop {
            match model.parent_body(body) {
                Some(p) if p == chassis => break true,
                Some(p) => body = p,
                None => break false,
            }
        };
        let is_spin = |j: JointId| wheels.iter().any(|w| model.parent_joint[w.body] == j);
        let corners: Vec<SuspensionCorner> = match &roles.suspension {
            Some(declared) => {
                let mut seen: Vec<CoordinateId> = Vec::new();
                for c in declared {
                    for &k in &c.coordinates {
                        let j = model.coordinates[k].joint;
                        let name = &model.coordinates[k].name;
                        if !below_chassis(model.joints[j].child) || is_spin(j) {
                            return Err(VehicleError::new(
                                "suspension",
                                format!(
                                    "vehicle.suspension.{}: `{name}` is not a suspension coordinate (a coordinate of a joint below the chassis that is not a wheel's spin)",
                                    c.corner
                                ),
                            ));
                        }
                        if seen.contains(&k) {
                            return Err(VehicleError::new(
                                "suspension",
                                format!("vehicle.suspension: `{name}` is listed twice"),
                            ));
                        }
                        seen.push(k);
                    }
                }
                declared.clone()
            }
            None => model
                .joints
                .iter()
                .enumerate()
                .filter(|&(j, joint)| joint.dofs() > 0 && below_chassis(joint.child) && !is_spin(j))
                .map(|(_, joint)| SuspensionCorner {
                    corner: joint.name.clone(),
                    coordinates: joint.coordinates().collect(),
                })
                .collect(),
        };
        let suspension = corners
            .iter()
            .flat_map(|c| c.coordinates.iter().copied())
            .collect();
        Ok(Vehicle {
            chassis,
            chassis_coordinates,
            steering_input,
            steering_ratio,
            drive_inputs,
            wheels,
            driven_wheels,
            brake_inputs,
            steered,
            corners,
            suspension,
            tyres,
            mass: model.bodies.iter().map(|b| b.mass).sum(),
        })
    }

    /// The inputs written as channels of their own, by input name (`outputs::channels`):
    /// every model input, except the steering input when it is named [`STEERING_INPUT`]
    /// (the `steering_wheel_angle` channel is that input already). With them a run's CSV
    /// holds every input it was driven with, so `replay --inputs` can drive it again.
    pub fn recorded_inputs<'a>(&'a self, model: &'a Model) -> impl Iterator<Item = InputId> + 'a {
        (0..model.inputs.len()).filter(move |&i| {
            !(Some(i) == self.steering_input && model.inputs[i].name == STEERING_INPUT)
        })
    }

    /// The inputs whose rate and acceleration are channels too (`<input>_rate`,
    /// `<input>_accel`): those that drive a signal, the only place a rate enters the model
    /// (a rheonomic macro-joint's `δ̇`, `δ̈`). With them a steering run's CSV replays exactly.
    pub fn rate_recorded_inputs<'a>(
        &'a self,
        model: &'a Model,
    ) -> impl Iterator<Item = InputId> + 'a {
        (0..model.inputs.len()).filter(move |&i| model.signals.iter().any(|s| s.input == i))
    }

    /// The steering input, or an error naming the maneuver that needs it and the key that
    /// declares it.
    pub fn require_steering(&self, maneuver: &str) -> Result<InputId, VehicleError> {
        self.steering_input.ok_or_else(|| {
            VehicleError::new(
                "steering",
                format!(
                    "{maneuver} needs the vehicle's steering input (role `steering`): declare it in the model file as `vehicle: {{steering: {{input: <input>}}}}`, or name the input `{STEERING_INPUT}`"
                ),
            )
        })
    }

    /// The brake inputs with their wheels, or an error naming the maneuver that needs them.
    pub fn require_brakes(&self, maneuver: &str) -> Result<&[(InputId, usize)], VehicleError> {
        if self.brake_inputs.is_empty() {
            return Err(VehicleError::new(
                "brakes",
                format!(
                    "{maneuver} brakes with hub torque and needs the vehicle's brake inputs (role `brakes`): declare the inputs of its `wheel_torque` brake elements in the model file as `vehicle: {{brakes: [<input>, ...]}}`, or name them `{BRAKE_PREFIX}...`"
                ),
            ));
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
            return Err(VehicleError::new(
                "drive",
                format!(
                    "{maneuver} holds the speed with drive torque and needs the vehicle's drive inputs (role `drive`): declare the inputs of its `wheel_torque` drive elements in the model file as `vehicle: {{drive: [<input>, ...]}}`, or name them `{DRIVE_PREFIX}...`"
                ),
            ));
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
        toy_named(
            free_joints,
            ["steering_wheel_angle", "brake_torque_r", "drive_torque_l"],
        )
    }

    fn toy_named(free_joints: usize, names: [&str; 3]) -> Result<Model, crate::model::ModelError> {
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
        let inputs = names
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

    #[test]
    fn declared_roles_replace_the_naming_convention() {
        // names that break every convention: no role is found without the declaration
        let mut model = toy_named(1, ["handwheel", "bremse_r", "torque_l"]).unwrap();
        let v = Vehicle::from_model(&model).unwrap();
        assert_eq!(v.steering_input, None);
        assert!(v.drive_inputs.is_empty() && v.brake_inputs.is_empty());
        let e = v.require_steering("step-steer").unwrap_err();
        assert_eq!(e.role, Some("steering"));
        assert!(
            e.message
                .contains("`vehicle: {steering: {input: <input>}}`")
                && e.message.contains("step-steer"),
            "{e}"
        );
        let e = v.require_drive("step-steer").unwrap_err().to_string();
        assert!(e.contains("`vehicle: {drive: [<input>, ...]}`"), "{e}");
        let e = v.require_brakes("brake").unwrap_err().to_string();
        assert!(e.contains("`vehicle: {brakes: [<input>, ...]}`"), "{e}");
        // every input but a steering input named `steering_wheel_angle` is a channel
        assert_eq!(v.recorded_inputs(&model).collect::<Vec<_>>(), vec![0, 1, 2]);

        model.roles = VehicleRoles {
            chassis: Some(0),
            steering: Some(SteeringRole {
                input: 0,
                ratio: Some(18.0),
                signals: None,
            }),
            drive: Some(vec![2]),
            // the brake's wheel from its wheel_torque element
            brakes: Some(vec![BrakeRole {
                input: 1,
                wheel: None,
            }]),
            wheels: Some(vec![
                WheelRole {
                    body: 2,
                    tyres: None,
                },
                WheelRole {
                    body: 1,
                    tyres: None,
                },
            ]),
            suspension: None,
        };
        let v = Vehicle::from_model(&model).unwrap();
        assert_eq!(v.steering_input, Some(0));
        assert_eq!(v.steering_ratio, Some(18.0));
        // wheels in the declared order: left (body 2) first
        assert_eq!(v.wheels[0].body, 2);
        assert_eq!(v.drive_inputs, vec![2]);
        assert_eq!(v.driven_wheels, vec![0]);
        assert_eq!(v.brake_inputs, vec![(1, 1)]);

        // a declared chassis that is a wheel, a wheel list missing a braked wheel
        let mut wrong = model.clone();
        wrong.roles.chassis = Some(1);
        let e = Vehicle::from_model(&wrong).unwrap_err();
        assert_eq!(e.role, Some("chassis"));
        assert!(e.message.contains("not a `free` joint"), "{e}");
        let mut wrong = model.clone();
        wrong.roles.wheels = Some(vec![WheelRole {
            body: 2,
            tyres: None,
        }]);
        let e = Vehicle::from_model(&wrong).unwrap_err();
        assert_eq!(e.role, Some("wheels"));
        assert!(e.message.contains("`wheel_r`"), "{e}");
        // a drive input that drives nothing
        let mut wrong = model;
        wrong.roles.drive = Some(vec![0]);
        let e = Vehicle::from_model(&wrong).unwrap_err().to_string();
        assert!(e.contains("`handwheel` drives no `wheel_torque`"), "{e}");
    }

    #[test]
    fn the_default_suspension_is_every_joint_between_chassis_and_wheels() {
        // a prismatic corner between the chassis and the right wheel: its travel is a
        // suspension coordinate, the spins are not
        let mut model = toy(1).unwrap();
        let mut bodies = model.bodies.clone();
        bodies.push(Body {
            name: "corner_r".into(),
            ..bodies[1].clone()
        });
        let mut joints = model.joints.clone();
        joints[1].parent = Some(3);
        joints.push(Joint {
            name: "slide_r".into(),
            parent: Some(0),
            child: 3,
            kind: JointKind::Prismatic {
                origin: Vector3::zeros(),
                axis: Vector3::z(),
            },
            first_coordinate: 8,
        });
        model = Model::new(
            "toy",
            Vector3::zeros(),
            IntegratorSettings::default(),
            model.inputs.clone(),
            Vec::new(),
            bodies,
            joints,
            Vec::new(),
            model.forces.clone(),
            RoadConfig::flat(1.0),
        )
        .unwrap();
        let v = Vehicle::from_model(&model).unwrap();
        assert_eq!(v.suspension, vec![8]);
        assert_eq!(v.corners[0].corner, "slide_r");
        assert_eq!(v.wheels.len(), 2);
    }
}
