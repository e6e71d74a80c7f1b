//! The model: everything about a vehicle that does not change during a run (bodies, joints,
//! force elements, tables, parameters). It is plain data, built by `vdyn-gen` from YAML (or by
//! hand in tests); the run-time quantities live in the solver's `Data` (Pinocchio's model/data
//! split). Conventions (DESIGN §2–3):
//! - ISO 8855 axes, SI units, radians;
//! - coordinates are numbered in the order the joints list them, each joint's in order;
//! - a body's frame is its parent joint's child frame; joint `origin` and `axis` are in the
//!   parent body's frame;
//! - `inertia` is the inertia tensor about the COM in body axes (URDF style entries).

use nalgebra::{Matrix3, Vector3};
use std::path::PathBuf;

use crate::road::RoadConfig;
use crate::table::Table;
use crate::tyre::UseMode;

/// Index of a body in [`Model::bodies`].
pub type BodyId = usize;
/// Index of a joint in [`Model::joints`].
pub type JointId = usize;
/// Index of a generalised coordinate in [`Model::coordinates`].
pub type CoordinateId = usize;
/// Index of an input in [`Model::inputs`].
pub type InputId = usize;
/// Index of a signal in [`Model::signals`].
pub type SignalId = usize;

#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub name: String,
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: Vector3<f64>,
    /// Inertia tensor about the COM, body axes.
    pub inertia: Matrix3<f64>,
}

#[derive(Debug, Clone)]
pub struct Joint {
    pub name: String,
    /// `None` is the ground.
    pub parent: Option<BodyId>,
    pub child: BodyId,
    pub kind: JointKind,
    /// Index of this joint's first coordinate; its coordinates are
    /// `first_coordinate .. first_coordinate + kind.dofs()`.
    pub first_coordinate: CoordinateId,
}

impl Joint {
    pub fn dofs(&self) -> usize {
        self.kind.dofs()
    }

    pub fn coordinates(&self) -> std::ops::Range<CoordinateId> {
        self.first_coordinate..self.first_coordinate + self.dofs()
    }
}

#[derive(Debug, Clone)]
pub enum JointKind {
    /// Six coordinates: x, y, z of the child frame origin in the parent frame, then the
    /// Cardan x-y-z angles (α, β, γ), `Ā = Rx(α) Ry(β) Rz(γ)`.
    Free,
    /// Rotation `q` about `axis` (unit, parent frame) through `origin` (parent frame).
    Revolute {
        origin: Vector3<f64>,
        axis: Vector3<f64>,
    },
    /// Translation `origin + axis q` (unit axis, parent frame), no rotation.
    Prismatic {
        origin: Vector3<f64>,
        axis: Vector3<f64>,
    },
    /// Table-driven suspension macro-joint (seed §II-D).
    Macro(MacroJoint),
}

impl JointKind {
    pub fn dofs(&self) -> usize {
        match self {
            JointKind::Free => 6,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::Macro(m) => m.dofs,
        }
    }
}

/// The child frame of a macro-joint as a function of its one or two coordinates and an
/// optional rheonomic signal (steer): the table's variables are the coordinates in order, then
/// the signal; its outputs are `x, y, z, ax, ay, az` (origin and Cardan x-y-z angles of the
/// child frame in the parent frame).
#[derive(Debug, Clone)]
pub struct MacroJoint {
    /// 1 or 2.
    pub dofs: usize,
    pub rheonomic: Option<SignalId>,
    pub table: Table,
}

/// Defined with the tables (a macro table is a table with these columns), named here too because
/// a macro joint of the model reads them.
pub use crate::table::MACRO_TABLE_OUTPUTS;

#[derive(Debug, Clone, PartialEq)]
pub struct Coordinate {
    pub name: String,
    pub joint: JointId,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    pub name: String,
    pub unit: String,
}

/// A derived input: `signal = map(input)` (steering ratio, Ackermann table, pedal maps).
#[derive(Debug, Clone)]
pub struct Signal {
    pub name: String,
    pub input: InputId,
    pub map: SignalMap,
}

#[derive(Debug, Clone)]
pub enum SignalMap {
    Gain(f64),
    /// One variable (the input), one output (the signal).
    Table(Table),
}

/// A scalar force law `F(x)`: linear `offset + slope x`, or a table of one variable with one
/// output.
#[derive(Debug, Clone)]
pub enum Law {
    Linear { slope: f64, offset: f64 },
    Table(Table),
}

/// A point fixed in a body (or in the ground when `body` is `None`), in that body's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyPoint {
    pub body: Option<BodyId>,
    pub point: Vector3<f64>,
}

#[derive(Debug, Clone)]
pub struct Force {
    pub name: String,
    pub kind: ForceKind,
}

#[derive(Debug, Clone)]
pub enum ForceKind {
    /// `F = law(mr q)` on one coordinate: `Q_q -= mr F` (springs, bump stops, anti-roll bars).
    CoordinateSpring {
        coordinate: CoordinateId,
        motion_ratio: f64,
        law: Law,
    },
    /// `F = law(mr q̇)` on one coordinate: `Q_q -= mr F`.
    CoordinateDamper {
        coordinate: CoordinateId,
        motion_ratio: f64,
        law: Law,
    },
    /// Linear spring-damper between two body points, `F = k (s - s0) + c ṡ` along the line.
    PointSpringDamper {
        a: BodyPoint,
        b: BodyPoint,
        stiffness: f64,
        damping: f64,
        free_length: f64,
    },
    /// A pure torque `input` about the spin axis between a wheel (the child of the revolute
    /// joint `joint`) and its parent: only that joint's coordinate receives it.
    WheelTorque { joint: JointId, input: InputId },
    /// Aerodynamic drag `½ ρ cd A |v| v` against the air-relative velocity of `point` of `body`.
    Aero {
        body: BodyId,
        point: Vector3<f64>,
        cd: f64,
        area: f64,
        air_density: f64,
    },
    /// A tyre on a wheel body (implemented with the tyre issue).
    Tyre(TyreElement),
    /// A torsion bar coupling two coordinates (`forces::anti_roll_bar`).
    AntiRollBar(AntiRollBar),
    /// A torsion bar given by its drop-link points (`forces::anti_roll_bar`, the point form).
    PointAntiRollBar(PointAntiRollBar),
}

/// An anti-roll bar mounted on body `mount` whose two drop links attach at points of two
/// suspension bodies, left then right: each end lifts by the height of its point over the
/// mount's x-y plane, `θ = d_l/L_l − d_r/L_r`, resisted with `k θ + c θ̇`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointAntiRollBar {
    /// The body the bar is mounted on (the chassis): an ancestor of both drop-link bodies.
    pub mount: BodyId,
    /// The drop-link attachment points (bodies below `mount`), left then right.
    pub ends: [BodyPoint; 2],
    /// Torsional rate of the bar (N m/rad).
    pub stiffness: f64,
    /// Torsional damping of the bar (N m s/rad).
    pub damping: f64,
    /// Length of each side's lever arm (m), > 0.
    pub lever_arms: [f64; 2],
}

/// An anti-roll bar between two coordinates, left then right: the bar twists by
/// `θ = r_l q_l − r_r q_r`, `r = motion_ratio / lever_arm`, and resists with `k θ + c θ̇`.
#[derive(Debug, Clone, PartialEq)]
pub struct AntiRollBar {
    /// Two different coordinates, left then right.
    pub coordinates: [CoordinateId; 2],
    /// Torsional rate of the bar (N m/rad).
    pub stiffness: f64,
    /// Torsional damping of the bar (N m s/rad).
    pub damping: f64,
    /// Length of each side's lever arm (m), > 0.
    pub lever_arms: [f64; 2],
    /// Bar-end travel per unit of each side's coordinate.
    pub motion_ratios: [f64; 2],
}

#[derive(Debug, Clone, PartialEq)]
pub struct TyreElement {
    pub wheel: BodyId,
    /// The spin joint of the wheel (revolute, child `wheel`).
    pub spin_joint: JointId,
    /// The `.tir` property file (absolute, or relative to the working directory).
    pub tir: PathBuf,
    /// Offset of the tyre's centre from the wheel frame origin, wheel frame (dual tyres).
    pub offset: Vector3<f64>,
    /// Which side of the vehicle the tyre is mounted on: a right tyre is the mirror image of
    /// the property file's (ADAMS `TYRESIDE`), so a symmetric vehicle has symmetric tyres.
    pub side: TyreSide,
    /// How the contact point, normal and penetration are found (DESIGN §6).
    pub contact: ContactMethod,
    /// The Magic Formula use mode (MFeval's 3-digit code, `tyre::UseMode`).
    pub use_mode: UseMode,
    /// First-order slip relaxation (transient slips with the MF relaxation lengths, states
    /// integrated inside the implicit step); `false`: steady-state slips.
    pub relaxation: bool,
}

pub use vdyn_runtime::tyre_force::TyreSide;

pub use vdyn_runtime::contact::ContactMethod;

/// Which road the model drives on (DESIGN §6): the road module's description, built into a
/// road surface by [`crate::road::build`]. File paths in it are as given (the front end makes
/// them relative to the model file).
pub type RoadSpec = RoadConfig;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegratorSettings {
    pub dt: f64,
    pub max_iterations: usize,
    pub tolerance: f64,
    /// Step recovery: halvings of `dt` a failed step may be retried with (DESIGN §5).
    pub max_halvings: usize,
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        IntegratorSettings {
            dt: 1.0e-3,
            max_iterations: 4,
            tolerance: 1.0e-9,
            max_halvings: vdyn_runtime::step_driver::DEFAULT_MAX_HALVINGS,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Model {
    pub name: String,
    pub gravity: Vector3<f64>,
    pub integrator: IntegratorSettings,
    pub inputs: Vec<Input>,
    pub signals: Vec<Signal>,
    pub bodies: Vec<Body>,
    /// In file order; coordinates are numbered in this order.
    pub joints: Vec<Joint>,
    pub coordinates: Vec<Coordinate>,
    pub forces: Vec<Force>,
    pub road: RoadSpec,
    /// The thresholds of the vehicle events (`events:` in the model file, DESIGN §2, §7).
    pub events: vdyn_runtime::events::EventLimits,
    /// The roles of the model's parts in a maneuver as the model file's `vehicle:` block
    /// declares them (DESIGN §2); undeclared roles are found by the naming convention
    /// (`Vehicle::from_model` of the vehicle module, the one place roles are resolved).
    pub roles: VehicleRoles,
    /// Joints in topological order (every parent's joint before its children's).
    pub order: Vec<JointId>,
    /// `parent_joint[b]`: the joint whose child is body `b`.
    pub parent_joint: Vec<JointId>,
}

/// Structural errors found when assembling a [`Model`]. `vdyn-gen` reports the user-facing
/// versions of these (with file, line and column) before it builds a model; these are the
/// runtime's own last line of defence for models built by hand.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("body `{0}` has no parent joint")]
    Orphan(String),
    #[error("body `{body}` is the child of two joints, `{first}` and `{second}`")]
    TwoParents {
        body: String,
        first: String,
        second: String,
    },
    #[error("the joints do not form a tree rooted at ground: a cycle through `{0}`")]
    Cycle(String),
    #[error("joint `{joint}`: coordinates must be numbered in joint order (expected first coordinate {expected}, found {found})")]
    CoordinateNumbering {
        joint: String,
        expected: usize,
        found: usize,
    },
    #[error("joint `{joint}` refers to body index {index}, but the model has {bodies} bodies")]
    BadBody {
        joint: String,
        index: usize,
        bodies: usize,
    },
}

impl Model {
    /// Assembles a model, numbering coordinates in joint order and computing the topological
    /// order. `coordinate_names` lists the coordinates in that order.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: impl Into<String>,
        gravity: Vector3<f64>,
        integrator: IntegratorSettings,
        inputs: Vec<Input>,
        signals: Vec<Signal>,
        bodies: Vec<Body>,
        joints: Vec<Joint>,
        coordinate_names: Vec<String>,
        forces: Vec<Force>,
        road: RoadSpec,
    ) -> Result<Model, ModelError> {
        let nb = bodies.len();
        let nj = joints.len();
        let mut parent_joint: Vec<Option<JointId>> = vec![None; nb];
        let mut coordinates = Vec::with_capacity(coordinate_names.len());
        let mut next = 0;
        for j in 0..nj {
            let joint = &joints[j];
            for index in std::iter::once(joint.child).chain(joint.parent) {
                if index >= nb {
                    return Err(ModelError::BadBody {
                        joint: joint.name.clone(),
                        index,
                        bodies: nb,
                    });
                }
            }
            if joint.first_coordinate != next {
                return Err(ModelError::CoordinateNumbering {
                    joint: joint.name.clone(),
                    expected: next,
                    found: joint.first_coordinate,
                });
            }
            for k in joint.coordinates() {
                let name = coordinate_names
                    .get(k)
                    .cloned()
                    .unwrap_or_else(|| format!("{}_{}", joint.name, k - next));
                coordinates.push(Coordinate { name, joint: j });
            }
            next += joint.dofs();
            if let Some(first) = parent_joint[joint.child] {
                return Err(ModelError::TwoParents {
                    body: bodies[joint.child].name.clone(),
                    first: joints[first].name.clone(),
                    second: joint.name.clone(),
                });
            }
            parent_joint[joint.child] = Some(j);
        }
        let parent_joint: Vec<JointId> = parent_joint
            .iter()
            .enumerate()
            .map(|(b, p)| p.ok_or_else(|| ModelError::Orphan(bodies[b].name.clone())))
            .collect::<Result<_, _>>()?;
        // depth(j) = 0 for a joint on the ground, else 1 + depth of the parent body's joint.
        let mut depth: Vec<Option<usize>> = vec![None; nj];
        for j in 0..nj {
            let mut chain = Vec::new();
            let mut cur = j;
            let base = loop {
                if let Some(d) = depth[cur] {
                    break d;
                }
                if chain.len() > nj {
                    return Err(ModelError::Cycle(joints[j].name.clone()));
                }
                match joints[cur].parent {
                    None => {
                        depth[cur] = Some(0);
                        break 0;
                    }
                    Some(p) => {
                        chain.push(cur);
                        cur = parent_joint[p];
                    }
                }
            };
            let mut d = base;
            while let Some(k) = chain.pop() {
                d += 1;
                depth[k] = Some(d);
            }
        }
        let depth: Vec<usize> = depth.into_iter().map(|d| d.unwrap_or(0)).collect();
        let mut order: Vec<JointId> = (0..joints.len()).collect();
        order.sort_by_key(|&j| (depth[j], j));
        Ok(Model {
            name: name.into(),
            gravity,
            integrator,
            inputs,
            signals,
            bodies,
            joints,
            coordinates,
            forces,
            road,
            events: vdyn_runtime::events::EventLimits::default(),
            roles: VehicleRoles::default(),
            order,
            parent_joint,
        })
    }

    /// Number of generalised coordinates.
    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }

    /// Visits every table with the name of its element, in model order (macro-joints, force
    /// laws, signal maps): the names and order of the generated modules' `for_each_table`.
    pub fn for_each_table(&self, mut visit: impl FnMut(&str, &Table)) {
        for joint in &self.joints {
            if let JointKind::Macro(m) = &joint.kind {
                visit(&joint.name, &m.table);
            }
        }
        for force in &self.forces {
            if let ForceKind::CoordinateSpring {
                law: Law::Table(t), ..
            }
            | ForceKind::CoordinateDamper {
                law: Law::Table(t), ..
            } = &force.kind
            {
                visit(&force.name, t);
            }
        }
        for signal in &self.signals {
            if let SignalMap::Table(t) = &signal.map {
                visit(&signal.name, t);
            }
        }
    }

    /// The error of the first table with `extrapolate: error` evaluated outside its range.
    pub fn table_range_error(&self, t: f64) -> Option<crate::error::SolverError> {
        let mut error = None;
        self.for_each_table(|name, table| {
            if error.is_none() {
                error = table.range_error(name, t);
            }
        });
        error
    }

    pub fn body_index(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name)
    }

    pub fn coordinate_index(&self, name: &str) -> Option<CoordinateId> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    pub fn input_index(&self, name: &str) -> Option<InputId> {
        self.inputs.iter().position(|i| i.name == name)
    }

    /// The parent body of body `b` (`None`: ground).
    pub fn parent_body(&self, b: BodyId) -> Option<BodyId> {
        self.joints[self.parent_joint[b]].parent
    }
}

/// The roles the model file's `vehicle:` block declares, as indices into the model (`None`:
/// found by the convention of the vehicle module's docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VehicleRoles {
    pub chassis: Option<BodyId>,
    pub steering: Option<SteeringRole>,
    pub drive: Option<Vec<InputId>>,
    pub brakes: Option<Vec<BrakeRole>>,
    pub wheels: Option<Vec<WheelRole>>,
    pub suspension: Option<Vec<SuspensionCorner>>,
}

/// `vehicle.steering`: the steering-wheel input and what it steers.
#[derive(Debug, Clone, PartialEq)]
pub struct SteeringRole {
    pub input: InputId,
    /// Overall steering ratio at centre, steering-wheel angle per road-wheel angle (-), for
    /// reports (`None`: from the steered knuckles' signals).
    pub ratio: Option<f64>,
    /// The signals it drives, indices into `Model::signals` (`None`: every rheonomic
    /// macro-joint's signal).
    pub signals: Option<Vec<usize>>,
}

/// `vehicle.brakes`: a brake input and its wheel (`None`: the wheel of its `wheel_torque`
/// element).
#[derive(Debug, Clone, PartialEq)]
pub struct BrakeRole {
    pub input: InputId,
    pub wheel: Option<BodyId>,
}

/// `vehicle.wheels`: a wheel body and its tyre elements (`None`: the tyre elements on it).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelRole {
    pub body: BodyId,
    pub tyres: Option<Vec<usize>>,
}

/// The suspension coordinates of one corner (or axle): `fl`, `rear`, … and their ids.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspensionCorner {
    pub corner: String,
    pub coordinates: Vec<CoordinateId>,
}
