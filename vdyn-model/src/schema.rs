//! The YAML model file as written (DESIGN §2), before any checking: every value keeps the
//! line and column it came from (`Spanned`), so that semantic errors (an unknown body, a zero
//! axis) point at the offending value, not just at a key path.
//!
//! Joints, forces and the road carry a `type:` key. They are read as one flat record per
//! kind of thing, with every key optional, and checked per type in `build`: serde's
//! internally tagged enums would buffer the values and lose their locations. Which keys
//! belong to which type is said once, in [`JOINT_KINDS`], [`FORCE_KINDS`] and
//! [`ROAD_KINDS`], for the JSON Schema and the reference (a test checks them against what
//! the loader accepts).
//!
//! These structs are the format's reference: `derive(JsonSchema)` turns them into
//! `docs/model.schema.json` and [`crate::reference`] into `docs/model-format.md` (regenerate
//! both with `cargo run --release -p vdyn-model --example model_reference`). Every field's
//! doc comment says what the key means and ends with the conventions the generator reads:
//! `Unit: N/m.` and `Default: 1.206.` (a default in backticks or valid JSON becomes the JSON
//! Schema's `default`; anything else, such as `Default: min(5 mm, length/4).`, is shown as
//! text).
//!
//! Names are identifiers (letters, digits, `_`); `ground` is reserved. Paths are relative to
//! the YAML file.

use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Deserializer};
use serde_saphyr::Location;
use std::borrow::Cow;

/// The name that stands for the ground in `parent:` and `body:` keys.
pub const GROUND: &str = "ground";

/// A value with the place in the file it was read from: serde-saphyr's `Spanned`, held in a
/// type of this crate so that the schema structs can derive `JsonSchema` (a spanned value's
/// schema is its value's; the orphan rule forbids implementing it on serde-saphyr's type).
#[derive(Debug, Clone, PartialEq)]
pub struct Spanned<T> {
    pub value: T,
    /// Where the value is used (an alias's use, not its anchor).
    pub referenced: Location,
    /// Where the value is written.
    pub defined: Location,
}

impl<T> Spanned<T> {
    pub fn new(value: T, referenced: Location, defined: Location) -> Spanned<T> {
        Spanned {
            value,
            referenced,
            defined,
        }
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Spanned<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let s = serde_saphyr::Spanned::<T>::deserialize(deserializer)?;
        Ok(Spanned {
            value: s.value,
            referenced: s.referenced,
            defined: s.defined,
        })
    }
}

impl<T: JsonSchema> JsonSchema for Spanned<T> {
    fn inline_schema() -> bool {
        T::inline_schema()
    }
    fn schema_name() -> Cow<'static, str> {
        T::schema_name()
    }
    fn schema_id() -> Cow<'static, str> {
        T::schema_id()
    }
    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        T::json_schema(generator)
    }
}

pub type Vec3 = Spanned<[f64; 3]>;

/// One `type:` of a joint, force or road and the keys that belong to it (besides the common
/// ones every type has).
#[derive(Debug, Clone, Copy)]
pub struct ElementKind {
    pub name: &'static str,
    /// What the element is, for the reference (Markdown).
    pub doc: &'static str,
    pub required: &'static [&'static str],
    /// Exactly one of these keys must be given (empty: no such choice).
    pub one_of: &'static [&'static str],
    pub optional: &'static [&'static str],
}

impl ElementKind {
    /// Every key this type accepts besides the common ones.
    pub fn keys(&self) -> impl Iterator<Item = &'static str> {
        self.required
            .iter()
            .chain(self.one_of)
            .chain(self.optional)
            .copied()
    }
}

/// Keys every joint has.
pub const JOINT_COMMON: &[&str] = &[
    "name",
    "type",
    "parent",
    "child",
    "coordinates",
    "allow_lints",
];

/// The joint types (`joints[].type`) and their keys, as `build::joint` checks them.
pub const JOINT_KINDS: &[ElementKind] = &[
    ElementKind {
        name: "free",
        doc: "Six coordinates: the child's position x, y, z in the parent frame (m), then its \
              Cardan x-y-z angles (rad), `R = Rx(α) Ry(β) Rz(γ)`. The chassis of a vehicle.",
        required: &[],
        one_of: &[],
        optional: &[],
    },
    ElementKind {
        name: "revolute",
        doc: "One coordinate: rotation `q` (rad) about `axis` through `origin` (both in the \
              parent body's frame). A wheel's spin joint.",
        required: &["axis"],
        one_of: &[],
        optional: &["origin"],
    },
    ElementKind {
        name: "prismatic",
        doc: "One coordinate: translation `origin + axis q` (m) along `axis` (parent frame), no \
              rotation.",
        required: &["axis"],
        one_of: &[],
        optional: &["origin"],
    },
    ElementKind {
        name: "macro",
        doc: "One or two coordinates (plus at most one rheonomic signal, two table variables in \
              all): the child frame's pose in the parent frame is read from a table of the \
              kinematics (a suspension solved beforehand, DESIGN §3): columns the coordinates, \
              then the rheonomic signal, then `x, y, z` (m) and `ax, ay, az` (Cardan angles, \
              rad).",
        required: &["table"],
        one_of: &[],
        optional: &["rheonomic", "extrapolate"],
    },
];

/// Keys every force has.
pub const FORCE_COMMON: &[&str] = &["name", "type", "allow_lints"];

/// The force types (`forces[].type`) and their keys, as `build::force` checks them.
pub const FORCE_KINDS: &[ElementKind] = &[
    ElementKind {
        name: "coordinate_spring",
        doc: "A spring on one joint coordinate `q`: deflection `x = motion_ratio·q`, force \
              `F = preload + stiffness·x` or `F = table(x)`, generalized force \
              `Q_q −= motion_ratio·F` (`F > 0` pushes the coordinate negative: compression \
              positive). Suspension springs, bump stops, a solid axle's roll stiffness.",
        required: &["coordinate"],
        one_of: &["stiffness", "force"],
        optional: &["motion_ratio", "preload"],
    },
    ElementKind {
        name: "coordinate_damper",
        doc: "A damper on one joint coordinate: rate `v = motion_ratio·q̇`, force \
              `F = damping·v` or `F = table(v)`, `Q_q −= motion_ratio·F`.",
        required: &["coordinate"],
        one_of: &["damping", "force"],
        optional: &["motion_ratio"],
    },
    ElementKind {
        name: "point_spring_damper",
        doc: "A linear spring-damper between a point of one body (`a`) and a point of another \
              (`b`, or the ground): `F = stiffness·(s − free_length) + damping·ṡ` along the \
              line between them, `s` their distance.",
        required: &["a", "b", "stiffness", "free_length"],
        one_of: &[],
        optional: &["damping"],
    },
    ElementKind {
        name: "wheel_torque",
        doc: "A pure torque (N m), the value of an input, about the spin axis between a wheel \
              (the child of a revolute joint) and its parent: drive or brake torque.",
        required: &["wheel", "input"],
        one_of: &[],
        optional: &[],
    },
    ElementKind {
        name: "aero",
        doc: "Aerodynamic drag in still air at a body point: `F = −½ ρ cd A |v| v`, `v` the \
              point's velocity.",
        required: &["body", "point", "cd", "area"],
        one_of: &[],
        optional: &["air_density"],
    },
    ElementKind {
        name: "tyre",
        doc: "A Magic Formula tyre (TNO/ADAMS `.tir` property file, MF 5.2/6.1/6.2) on a wheel \
              body whose parent joint is revolute (its spin joint): force and moment at the \
              contact point in ISO-W axes. Dual tyres are two elements on one wheel with \
              lateral offsets.",
        required: &["wheel", "tir"],
        one_of: &[],
        optional: &["offset", "side", "contact", "use_mode", "relaxation"],
    },
    ElementKind {
        name: "anti_roll_bar",
        doc: "A torsion bar coupling two coordinates, left then right: the bar twists by \
              `θ = r_l q_l − r_r q_r`, `r = motion_ratio / lever_arm`, and resists with \
              `stiffness·θ + damping·θ̇`. Point form (bar geometry): `body` the body the bar \
              is mounted on and, per side, the drop link's `body` and `point` instead of \
              `coordinate` and `motion_ratio`: each bar end lifts by its drop-link point's \
              height over the mount, so the motion ratio comes from the kinematics.",
        required: &["stiffness", "left", "right"],
        one_of: &[],
        optional: &["damping", "body"],
    },
];

/// Keys every road has.
pub const ROAD_COMMON: &[&str] = &["type", "mu", "regions"];

/// The road types (`road.type`) and their keys, as `build::road` checks them.
pub const ROAD_KINDS: &[ElementKind] = &[
    ElementKind {
        name: "flat",
        doc: "A plane `z = height0 + x·tan(slope) + y·tan(bank)`.",
        required: &[],
        one_of: &[],
        optional: &["height0", "slope", "bank", "triangle_size"],
    },
    ElementKind {
        name: "ramp",
        doc: "A linear rise of `height` over `[x0, x0 + length]`, level before and after.",
        required: &["x0", "length", "height"],
        one_of: &[],
        optional: &["height0", "triangle_size"],
    },
    ElementKind {
        name: "bump",
        doc: "A (1 − cos) bump of `height` over `[x0, x0 + length]`, across the whole road.",
        required: &["x0", "length", "height"],
        one_of: &[],
        optional: &["height0", "triangle_size"],
    },
    ElementKind {
        name: "cleat",
        doc: "A cleat of `height` across the road over `[x0, x0 + length]`, with flanks of \
              horizontal width `edge`.",
        required: &["x0", "length", "height"],
        one_of: &[],
        optional: &["edge", "height0", "triangle_size"],
    },
    ElementKind {
        name: "sine",
        doc: "`z = height0 + amplitude·sin(2π(x − x0)/wavelength) + \
              amplitude_y·sin(2π y/wavelength_y)` (no lateral wave when `wavelength_y` is 0).",
        required: &["amplitude", "wavelength"],
        one_of: &[],
        optional: &[
            "x0",
            "amplitude_y",
            "wavelength_y",
            "height0",
            "triangle_size",
        ],
    },
    ElementKind {
        name: "height_grid",
        doc: "Heights on an x-y grid from a CSV file: the first row a label, then the y of \
              each column (m); then one row per x (m): x, then the heights (m). Axes strictly \
              increasing (uniform for bicubic); `#` comment lines allowed; off the grid, or in \
              a cell touching a `nan` node, there is no road.",
        required: &["file"],
        one_of: &[],
        optional: &["interpolation", "triangle_size"],
    },
    ElementKind {
        name: "mesh",
        doc: "A triangle mesh from a Wavefront OBJ file (positions in m, ground frame).",
        required: &["file"],
        one_of: &[],
        optional: &["cell_size"],
    },
    ElementKind {
        name: "crg",
        doc: "An ASAM OpenCRG road file (ASCII or binary), placed rigidly in the ground frame.",
        required: &["file"],
        one_of: &[],
        optional: &["placement", "triangle_size"],
    },
];

/// Adds to the schema of a flat record with a `type:` key what each type accepts: the
/// `type` enum (editor completion), an `if type = T then ...` per type (its required keys,
/// its exactly-one-of choice, no key of another type) and `x-kinds` (read by
/// [`crate::reference`] for the per-type tables).
fn typed(schema: &mut Schema, common: &[&'static str], kinds: &[ElementKind]) {
    use serde_json::{json, Value};
    let names: Vec<&str> = kinds.iter().map(|k| k.name).collect();
    if let Some(Value::Object(type_schema)) =
        schema.get_mut("properties").and_then(|p| p.get_mut("type"))
    {
        type_schema.insert("enum".into(), json!(names));
    }
    let rules: Vec<Value> = kinds
        .iter()
        .map(|kind| {
            let allowed: Vec<&str> = common.iter().copied().chain(kind.keys()).collect();
            let mut then = json!({
                "required": kind.required,
                "propertyNames": {"enum": allowed},
            });
            if !kind.one_of.is_empty() {
                then["oneOf"] = kind
                    .one_of
                    .iter()
                    .map(|k| json!({"required": [k]}))
                    .collect();
            }
            json!({
                "if": {"properties": {"type": {"const": kind.name}}, "required": ["type"]},
                "then": then,
            })
        })
        .collect();
    schema.insert("allOf".into(), Value::Array(rules));
    schema.insert(
        "x-kinds".into(),
        kinds
            .iter()
            .map(|k| {
                json!({
                    "name": k.name,
                    "description": k.doc,
                    "required": k.required,
                    "one_of": k.one_of,
                    "optional": k.optional,
                })
            })
            .collect(),
    );
}

fn joint_kinds(schema: &mut Schema) {
    typed(schema, JOINT_COMMON, JOINT_KINDS)
}

fn force_kinds(schema: &mut Schema) {
    typed(schema, FORCE_COMMON, FORCE_KINDS)
}

fn road_kinds(schema: &mut Schema) {
    typed(schema, ROAD_COMMON, ROAD_KINDS)
}

/// A vdyn model file: a multibody vehicle model (bodies joined by a tree of joints, force
/// elements, signals derived from inputs, a road) that `vdyn` simulates and `vdyn-gen`
/// compiles. SI units and radians throughout (the one exception: the `events` angles, named
/// `_deg`), ISO 8855 axes (x forward, y left, z up). Paths are relative to the YAML file. Names
/// are identifiers (letters, digits and `_`, not starting with a digit: they become
/// identifiers in generated code); `ground` is reserved for the fixed frame. Unknown keys
/// are errors.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(title = "vdyn model file")]
pub struct ModelFile {
    /// Format version; this vdyn reads version 1.
    /// Example: `vdyn: 1`.
    #[schemars(extend("const" = 1))]
    pub vdyn: Spanned<u32>,
    /// The model's name, an identifier: it names the generated module (`vdyn-gen`) and is
    /// written in the metrics JSON.
    /// Example: `truck`.
    pub name: Spanned<String>,
    /// Gravitational acceleration in the ground frame.
    /// Unit: m/s². Default: `[0, 0, -9.81]`.
    pub gravity: Option<Vec3>,
    /// Settings of the implicit trapezoidal rule and its Newton iterations (DESIGN §5).
    /// Default: every key's default.
    pub integrator: Option<Spanned<IntegratorFile>>,
    /// Named scalar inputs, set every step by the caller (a maneuver, `replay --inputs`, an
    /// FMU master): steering wheel angle, drive and brake torques, pedals. Signals and
    /// `wheel_torque` forces read them.
    /// Default: `[]`.
    #[serde(default)]
    pub inputs: Vec<Spanned<InputFile>>,
    /// The rigid bodies (at least one). Each is the child of exactly one joint.
    pub bodies: Vec<Spanned<BodyFile>>,
    /// The joints: one tree rooted at the ground (every body the child of exactly one joint,
    /// no cycles). Coordinates are numbered in the order of this list, each joint's in the
    /// order of its `coordinates`.
    pub joints: Vec<Spanned<JointFile>>,
    /// Derived inputs `signal = map(input)`: steering system ratios, Ackermann tables, pedal
    /// maps. A macro joint's `rheonomic` key names one.
    /// Default: `[]`.
    #[serde(default)]
    pub signals: Vec<Spanned<SignalFile>>,
    /// The force elements: springs, dampers, tyres, drive torques, aerodynamic drag, anti-roll
    /// bars.
    /// Default: `[]`.
    #[serde(default)]
    pub forces: Vec<Spanned<ForceFile>>,
    /// The road the model drives on (`vdyn sim --road FILE` replaces it with a road file: the
    /// same keys at its top level).
    /// Default: `{type: flat, mu: 1}`.
    pub road: Option<Spanned<RoadFile>>,
    /// The thresholds of the vehicle events (rollover, spin-out, wheel lift; DESIGN §7).
    /// Default: every key's default.
    pub events: Option<Spanned<EventsFile>>,
    /// `lint: {allow: [angle_degrees, ...]}`: lints silenced for the whole file (DESIGN §7a;
    /// names as `vdyn-gen --lint` prints them).
    /// Default: every lint on.
    pub lint: Option<Spanned<LintFile>>,
    /// The roles of the model's parts in a maneuver (DESIGN §2): chassis, steering, drive,
    /// brakes, wheels, suspension. A role left out is found by the naming convention.
    /// Default: every role by the naming convention.
    pub vehicle: Option<Spanned<VehicleFile>>,
}

/// `events:`: the thresholds of the vehicle events (DESIGN §7). Angles in degrees, the one
/// exception to radians, named `_deg` so no one reads them as radians.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EventsFile {
    /// Roll angle of the chassis beyond which the run reports a rollover; in (0, 180).
    /// Unit: deg. Default: 45.
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 180))]
    pub rollover_angle_deg: Option<Spanned<f64>>,
    /// Angle between the chassis heading and its velocity (sideslip) beyond which the run
    /// reports a spin-out; in (0, 180).
    /// Unit: deg. Default: 30.
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 180))]
    pub spin_out_angle_deg: Option<Spanned<f64>>,
    /// How long a wheel must be off the ground (zero tyre load) before the run reports a
    /// wheel lift; > 0.
    /// Unit: s. Default: 0.05.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub wheel_lift_time: Option<Spanned<f64>>,
}

/// `integrator:`: the implicit trapezoidal rule and its Newton iterations (DESIGN §5).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IntegratorFile {
    /// Time step; > 0. Generated code runs at this step.
    /// Unit: s. Default: 0.001.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub dt: Option<Spanned<f64>>,
    /// Newton iterations allowed per step; at least 1. A step that has not converged by then
    /// is retried with halved steps (`max_halvings`) or counted as not converged.
    /// Default: 4.
    #[schemars(extend("minimum" = 1))]
    pub max_iterations: Option<Spanned<u64>>,
    /// A step has converged when the largest Newton correction of the coordinates is below
    /// this, `‖Δq‖∞ < tolerance`; > 0.
    /// Unit: m or rad (those of the coordinates). Default: 1e-9.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub tolerance: Option<Spanned<f64>>,
    /// Step recovery: how many times a step that failed (no convergence, a non-finite value)
    /// may be retried with `dt` halved; at most 16, 0 turns step recovery off.
    /// Default: 4.
    #[schemars(extend("maximum" = 16))]
    pub max_halvings: Option<Spanned<u64>>,
}

/// One of `inputs:`: a named scalar the caller sets every step.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InputFile {
    /// The input's name, an identifier (the name of the input's column in `replay --inputs`
    /// files and of the FMU's input variable).
    /// Example: `steering_wheel_angle`.
    pub name: Spanned<String>,
    /// The input's unit, a label only: it is written where the input is described (the
    /// FMU's modelDescription.xml) and never converts a value: elements read inputs in SI
    /// (rad for an angle, N m for a `wheel_torque`).
    /// Default: `""`. Example: `N m`.
    pub unit: Option<Spanned<String>>,
}

/// One of `bodies:`: a rigid body. Its frame is its parent joint's child frame.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    /// The body's name, an identifier, not `ground`.
    /// Example: `chassis`.
    pub name: Spanned<String>,
    /// Mass; > 0.
    /// Unit: kg.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub mass: Spanned<f64>,
    /// Centre of mass in the body's frame.
    /// Unit: m. Default: `[0, 0, 0]`.
    pub com: Option<Vec3>,
    /// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`: the inertia tensor's entries about the COM, body
    /// axes (URDF style: the off-diagonals are tensor entries, not products of inertia). It
    /// must be positive definite and satisfy the triangle inequality.
    /// Unit: kg m². Example: `[1800, 6500, 6800, 0, 0, 0]`.
    pub inertia: Spanned<[f64; 6]>,
    /// Lint names silenced for this body (DESIGN §7a; see `lint.allow`).
    /// Default: `[]`.
    pub allow_lints: AllowLints,
}

/// One of `joints:`: a joint between a parent body (or the ground) and a child body, with
/// its coordinates. Which keys besides the common ones belong to it depends on its `type`.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(transform = joint_kinds)]
pub struct JointFile {
    /// The joint's name, an identifier.
    /// Example: `susp_fl`.
    pub name: Spanned<String>,
    /// The joint type: `free`, `revolute`, `prismatic` or `macro` (see the types below).
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    /// The parent: a body, or `ground`.
    pub parent: Spanned<String>,
    /// The child body (not `ground`); its frame is this joint's child frame.
    pub child: Spanned<String>,
    /// The names of the joint's coordinates, identifiers unique in the model: `free` 6 (x,
    /// y, z, then the Cardan x-y-z angles), `revolute` and `prismatic` 1, `macro` 1 or 2.
    /// Example: `[zbar_fl]`.
    pub coordinates: Spanned<Vec<Spanned<String>>>,
    /// (`revolute`, `prismatic`) A point on the axis, parent frame.
    /// Unit: m. Default: `[0, 0, 0]`.
    pub origin: Option<Vec3>,
    /// (`revolute`, `prismatic`) The axis direction, parent frame: non-zero, normalised by
    /// the loader.
    /// Example: `[0, 1, 0]`.
    pub axis: Option<Vec3>,
    /// (`macro`) The kinematics table, a CSV file: a header, then a regular, strictly
    /// increasing grid (first variable slowest), `#` comment lines allowed. Columns: the
    /// coordinates, the rheonomic signal if any, then `x, y, z` (m) and `ax, ay, az` (rad,
    /// Cardan x-y-z): the child frame's origin and orientation in the parent frame.
    /// Interpolated by natural cubic or bicubic splines.
    /// Example: `tables/front_left.csv`.
    pub table: Option<Spanned<String>>,
    /// (`macro`) Outside the table's range: `linear` (C¹ continuation; the evaluations
    /// outside are counted per table) or `error` (stop the run). `clamp` is refused on a
    /// macro-joint table: it would make the mass matrix singular.
    /// Default: `linear`.
    #[schemars(extend("enum" = ["linear", "error"]))]
    pub extrapolate: Option<Spanned<String>>,
    /// (`macro`, one coordinate only) A signal that moves the joint as a second table
    /// variable, prescribed in time (steering).
    /// Example: `steer_fl`.
    pub rheonomic: Option<Spanned<String>>,
    /// Lint names silenced for this joint and its table (DESIGN §7a; see `lint.allow`).
    /// Default: `[]`.
    pub allow_lints: AllowLints,
}

/// One of `signals:`: a derived input `signal = gain·input` or `signal = table(input)`,
/// with its first and second time derivatives by the chain rule. Exactly one of `gain` and
/// `table`.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(extend("oneOf" = [{"required": ["gain"]}, {"required": ["table"]}]))]
pub struct SignalFile {
    /// The signal's name, an identifier (the output column of its table).
    /// Example: `steer_fl`.
    pub name: Spanned<String>,
    /// The input the signal is derived from.
    /// Example: `steering_wheel_angle`.
    pub from: Spanned<String>,
    /// Linear map `signal = gain·input`: the signal per unit of the input, e.g. the road
    /// wheel angle per steering wheel angle (1/steering ratio: a ratio of 16 is a gain of
    /// 0.0625).
    /// Unit: signal unit per input unit (rad/rad for steering). Example: `0.05`.
    pub gain: Option<Spanned<f64>>,
    /// Nonlinear map, a CSV table of columns (the input's name, the signal's name).
    /// Example: `tables/steer_left.csv`.
    pub table: Option<Spanned<String>>,
    /// Outside the table's range: `linear` (C¹ continuation), `clamp` (hold the edge value)
    /// or `error` (stop the run).
    /// Default: `linear`.
    #[schemars(extend("enum" = ["linear", "clamp", "error"]))]
    pub extrapolate: Option<Spanned<String>>,
    /// Lint names silenced for this signal and its table (DESIGN §7a; see `lint.allow`).
    /// Default: `[]`.
    pub allow_lints: AllowLints,
}

/// `force: {table: file.csv}`: the force law of a coordinate spring or damper as a table.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ForceTableFile {
    /// A CSV table of columns `deflection, force` (spring: m or rad, N or N m) or
    /// `velocity, force` (damper: m/s or rad/s, N or N m); the deflection is
    /// `motion_ratio·q`, and a spring's table holds its own preload (force at zero
    /// deflection).
    /// Example: `tables/front_spring.csv`.
    pub table: Spanned<String>,
    /// Outside the table's range: `linear` (C¹ continuation), `clamp` (hold the edge value)
    /// or `error` (stop the run).
    /// Default: `linear`.
    #[schemars(extend("enum" = ["linear", "clamp", "error"]))]
    pub extrapolate: Option<Spanned<String>>,
}

/// A point fixed in a body (or in the ground).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyPointFile {
    /// The body, or `ground`.
    pub body: Spanned<String>,
    /// The point in that body's frame.
    /// Unit: m.
    pub point: Vec3,
}

/// One side of an anti-roll bar, in one of two forms: the coordinate form (`coordinate`,
/// `lever_arm`, `motion_ratio`) or the point form (`body`, `point`, `lever_arm`; the bar's
/// own `body` key names the body it is mounted on).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BarSideFile {
    /// Coordinate form: the joint coordinate this side's drop link follows (a suspension
    /// travel). Not with `body`/`point`.
    /// Example: `zbar_fl`.
    pub coordinate: Option<Spanned<String>>,
    /// Length of this side's lever arm; > 0: the bar end turns by its lift over it.
    /// Unit: m.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub lever_arm: Spanned<f64>,
    /// Coordinate form: bar-end (drop-link) travel per unit of the coordinate; non-zero.
    /// Unit: m per unit of the coordinate (m/m, m/rad). Default: 1.
    pub motion_ratio: Option<Spanned<f64>>,
    /// Point form: the suspension body the drop link attaches to (below the mount).
    /// Example: `knuckle_fl`.
    pub body: Option<Spanned<String>>,
    /// Point form: the drop-link attachment point in that body's frame. Its height over
    /// the mount's x-y plane is the bar end's lift: the motion ratio comes from the
    /// kinematics.
    /// Unit: m.
    pub point: Option<Vec3>,
}

/// One of `forces:`: a force element. Every key of every type is a field here; which
/// belong to the element depends on its `type` (the types below), and a key of another type
/// is an error.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(transform = force_kinds)]
pub struct ForceFile {
    /// The force's name, an identifier.
    /// Example: `spring_fl`.
    pub name: Spanned<String>,
    /// The force type (see the types below).
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    /// (`coordinate_spring`, `coordinate_damper`) The joint coordinate the element acts on.
    /// Example: `zbar_fl`.
    pub coordinate: Option<Spanned<String>>,
    /// (`coordinate_spring`, `coordinate_damper`) Element deflection per unit of the
    /// coordinate (spring or damper travel per wheel travel); non-zero.
    /// Default: 1. Example: `0.65`.
    pub motion_ratio: Option<Spanned<f64>>,
    /// The linear rate: `coordinate_spring` force per unit deflection (N/m on a length
    /// coordinate, N m/rad on an angle; ≥ 0); `point_spring_damper` N/m (≥ 0);
    /// `anti_roll_bar` the bar's torsional rate, N m/rad (≥ 0).
    /// Unit: N/m or N m/rad (by type).
    #[schemars(extend("minimum" = 0))]
    pub stiffness: Option<Spanned<f64>>,
    /// (`coordinate_spring` with `stiffness`) The force at zero deflection, `F = preload +
    /// stiffness·x`, positive in compression (pushing the coordinate negative); a force table
    /// holds its own preload instead.
    /// Unit: N or N m. Default: 0.
    pub preload: Option<Spanned<f64>>,
    /// (`coordinate_spring`, `coordinate_damper`) The force law as a table, instead of
    /// `stiffness` or `damping`.
    pub force: Option<Spanned<ForceTableFile>>,
    /// The linear damping: `coordinate_damper` force per unit rate (N s/m or N m s/rad,
    /// ≥ 0; or `force`); `point_spring_damper` N s/m (≥ 0, default 0); `anti_roll_bar`
    /// torsional damping N m s/rad (≥ 0, default 0).
    /// Unit: N s/m or N m s/rad (by type).
    #[schemars(extend("minimum" = 0))]
    pub damping: Option<Spanned<f64>>,
    /// (`point_spring_damper`) The first end.
    pub a: Option<Spanned<BodyPointFile>>,
    /// (`point_spring_damper`) The second end, on another body than `a`.
    pub b: Option<Spanned<BodyPointFile>>,
    /// (`point_spring_damper`) The distance between the ends at which the spring force is
    /// zero; ≥ 0.
    /// Unit: m.
    #[schemars(extend("minimum" = 0))]
    pub free_length: Option<Spanned<f64>>,
    /// (`wheel_torque`, `tyre`) The wheel body; its parent joint must be revolute (the spin
    /// joint).
    /// Example: `wheel_fl`.
    pub wheel: Option<Spanned<String>>,
    /// (`wheel_torque`) The input giving the torque about the spin axis, positive driving
    /// the wheel's coordinate positive.
    /// Unit: the input's value is read in N m. Example: `drive_torque_rl`.
    pub input: Option<Spanned<String>>,
    /// (`aero`) The body the drag acts on (not `ground`); (`anti_roll_bar`, point form) the
    /// body the bar is mounted on (the chassis).
    /// Example: `chassis`.
    pub body: Option<Spanned<String>>,
    /// (`aero`) The point of application in the body's frame (centre of pressure).
    /// Unit: m.
    pub point: Option<Vec3>,
    /// (`aero`) Drag coefficient; ≥ 0.
    /// Unit: 1 (dimensionless). Example: `0.7`.
    #[schemars(extend("minimum" = 0))]
    pub cd: Option<Spanned<f64>>,
    /// (`aero`) Frontal (reference) area; ≥ 0.
    /// Unit: m². Example: `3.8`.
    #[schemars(extend("minimum" = 0))]
    pub area: Option<Spanned<f64>>,
    /// (`aero`) Density of the air; > 0.
    /// Unit: kg/m³. Default: 1.206.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub air_density: Option<Spanned<f64>>,
    /// (`tyre`) The tyre property file (TNO/ADAMS `.tir`, MF 5.2, 6.1 or 6.2).
    /// Example: `tyres/lt.tir`.
    pub tir: Option<Spanned<String>>,
    /// (`tyre`) The tyre's centre relative to the wheel frame's origin, wheel frame (dual
    /// tyres: two elements with lateral offsets).
    /// Unit: m. Default: `[0, 0, 0]`.
    pub offset: Option<Vec3>,
    /// (`tyre`) The side of the vehicle the tyre is mounted on: a `right` tyre is the mirror
    /// image of the property file's (ADAMS `TYRESIDE`), so a symmetric vehicle has symmetric
    /// tyres.
    /// Default: `left`.
    #[schemars(extend("enum" = ["left", "right"]))]
    pub side: Option<Spanned<String>>,
    /// (`tyre`) How the contact point, normal and penetration are found: `single_point` (the
    /// road plane under the wheel) or `enveloping` (a least-squares plane over the road
    /// under the tread, for short obstacles; DESIGN §6).
    /// Default: `single_point`.
    #[schemars(extend("enum" = ["single_point", "enveloping"]))]
    pub contact: Option<Spanned<String>>,
    /// (`tyre`) The Magic Formula use mode, MFeval's 3-digit code: hundreds 1|2 = input limit
    /// checks on|off, tens 1|2 = TNO `α* = α` | book `α* = tan(α)·sgn(Vx)`, units 1|2 =
    /// combined slip without|with turn slip. The default turns the limit checks off: the
    /// element does its own low-speed treatment (DESIGN §6). Not the `.tir` file's ADAMS
    /// `USE_MODE`.
    /// Default: 211.
    #[schemars(extend("minimum" = 111, "maximum" = 222))]
    pub use_mode: Option<Spanned<i64>>,
    /// (`tyre`) First-order slip relaxation with the file's relaxation lengths (transient
    /// slips integrated inside the implicit step); `false`: steady-state slips.
    /// Default: false.
    pub relaxation: Option<Spanned<bool>>,
    /// (`anti_roll_bar`) The left side of the bar.
    pub left: Option<Spanned<BarSideFile>>,
    /// (`anti_roll_bar`) The right side of the bar, on another coordinate than `left`.
    pub right: Option<Spanned<BarSideFile>>,
    /// Lint names silenced for this force element and its table (DESIGN §7a; see `lint.allow`).
    /// Default: `[]`.
    pub allow_lints: AllowLints,
}

/// `road:` (or a road file): the road surface. Every type takes `mu` and friction
/// `regions`; the other keys depend on its `type` (the types below). Lengths in m, angles in
/// rad.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(transform = road_kinds)]
pub struct RoadFile {
    /// The road type (see the types below).
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    /// Friction coefficient of the road outside the friction `regions`; > 0.
    /// Unit: 1 (dimensionless). Default: 1.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub mu: Option<Spanned<f64>>,
    /// (`flat`, `ramp`, `bump`, `cleat`, `sine`) Height of the road at the origin (before
    /// the obstacle).
    /// Unit: m. Default: 0.
    pub height0: Option<Spanned<f64>>,
    /// (`flat`) Longitudinal slope angle: `z` rises by `x·tan(slope)`.
    /// Unit: rad. Default: 0.
    pub slope: Option<Spanned<f64>>,
    /// (`flat`) Lateral bank angle: `z` rises by `y·tan(bank)`.
    /// Unit: rad. Default: 0.
    pub bank: Option<Spanned<f64>>,
    /// (`ramp`, `bump`, `cleat`: required; `sine`: phase origin, default 0) Where the
    /// obstacle (or the wave) starts along x.
    /// Unit: m.
    pub x0: Option<Spanned<f64>>,
    /// (`ramp`, `bump`, `cleat`) Length of the obstacle along x; > 0.
    /// Unit: m.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub length: Option<Spanned<f64>>,
    /// (`ramp`, `bump`, `cleat`) Height of the obstacle (negative: a dip).
    /// Unit: m.
    pub height: Option<Spanned<f64>>,
    /// (`cleat`) Horizontal width of each flank; > 0, at most half the length.
    /// Unit: m. Default: min(5 mm, length/4).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub edge: Option<Spanned<f64>>,
    /// (`sine`) Amplitude of the longitudinal wave.
    /// Unit: m.
    pub amplitude: Option<Spanned<f64>>,
    /// (`sine`) Wavelength of the longitudinal wave; > 0.
    /// Unit: m.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub wavelength: Option<Spanned<f64>>,
    /// (`sine`) Amplitude of the lateral wave.
    /// Unit: m. Default: 0.
    pub amplitude_y: Option<Spanned<f64>>,
    /// (`sine`) Wavelength of the lateral wave; ≥ 0, 0: no lateral wave.
    /// Unit: m. Default: 0.
    #[schemars(extend("minimum" = 0))]
    pub wavelength_y: Option<Spanned<f64>>,
    /// (`height_grid`: a CSV height grid; `mesh`: a Wavefront OBJ file; `crg`: an OpenCRG
    /// file) The road's file.
    /// Example: `roads/cleat.obj`.
    pub file: Option<Spanned<String>>,
    /// (`height_grid`) Interpolation between the grid nodes (bicubic needs uniform axes).
    /// Default: `bilinear`.
    #[schemars(extend("enum" = ["bilinear", "bicubic"]))]
    pub interpolation: Option<Spanned<String>>,
    /// (every type but `mesh`) Spacing of the triangles the contact search sees of an
    /// analytic road; > 0.
    /// Unit: m. Default: 0.1 on `flat` (exact at any spacing), min(1 cm, edge/2) on `cleat`,
    /// 0.01 otherwise.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub triangle_size: Option<Spanned<f64>>,
    /// (`mesh`) Cell size of the x-y grid that indexes the mesh's triangles; > 0.
    /// Unit: m. Default: the mean x-y extent of a triangle.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub cell_size: Option<Spanned<f64>>,
    /// (`crg`) Rigid placement `[dx, dy, dz, dphi]`: the file's (x, y, z) are turned by
    /// `dphi` about z, then shifted by `(dx, dy, dz)`.
    /// Unit: m, m, m, rad. Default: `[0, 0, 0, 0]`.
    pub placement: Option<Spanned<[f64; 4]>>,
    /// Friction regions, rectangles with their own μ; where they overlap the last one
    /// containing the point wins.
    /// Default: `[]`.
    pub regions: Option<Spanned<Vec<Spanned<FrictionRegionFile>>>>,
}

/// A friction region: a rectangle in the ground's x-y plane (open sides unbounded) with its
/// own μ.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FrictionRegionFile {
    /// Lower x bound.
    /// Unit: m. Default: unbounded.
    pub x_min: Option<Spanned<f64>>,
    /// Upper x bound (above `x_min`).
    /// Unit: m. Default: unbounded.
    pub x_max: Option<Spanned<f64>>,
    /// Lower y bound.
    /// Unit: m. Default: unbounded.
    pub y_min: Option<Spanned<f64>>,
    /// Upper y bound (above `y_min`).
    /// Unit: m. Default: unbounded.
    pub y_max: Option<Spanned<f64>>,
    /// Friction coefficient inside the region; > 0.
    /// Unit: 1 (dimensionless).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub mu: Spanned<f64>,
}

/// `vehicle:`: what the maneuvers need to know about the model, by the names of its parts.
/// Every key is optional; a role left out is found by the naming convention (given with each
/// key), and a maneuver that needs a role neither gives says which key declares it.
///
/// ```yaml
/// vehicle:
///   chassis: chassis
///   steering: {input: handwheel, ratio: 18.0}
///   drive: [torque_rear_left, torque_rear_right]
///   brakes: [bremse_fl, bremse_fr, bremse_rl, bremse_rr]
///   wheels: [wheel_fl, wheel_fr, wheel_rl, wheel_rr]
///   suspension: {fl: zbar_fl, fr: zbar_fr, rear: [zbar_ra, alpha_ra]}
/// ```
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// The chassis: a body on a `free` joint from the ground; its coordinates are the
    /// vehicle's position and attitude. Default: the child of the only `free` joint on the
    /// ground.
    pub chassis: Option<Spanned<String>>,
    /// The steering-wheel input and what it steers. Default: the input named
    /// `steering_wheel_angle`, steering every macro-joint with a `rheonomic` signal.
    pub steering: Option<Spanned<SteeringFile>>,
    /// The drive inputs: one input or a list, each the `input` of `wheel_torque` elements
    /// (N m at the hub; a speed-holding maneuver splits its drive torque evenly over them).
    /// Default: the inputs of `wheel_torque` elements whose names start with `drive`.
    pub drive: Option<Spanned<NameList>>,
    /// The brake inputs (signed hub torque, N m): a list of inputs, each with the wheel of
    /// its `wheel_torque` element, or a map `input: wheel` naming each one's wheel. Default:
    /// the inputs of `wheel_torque` elements whose names start with `brake`.
    pub brakes: Option<Spanned<NameMap>>,
    /// The wheels: a list of wheel bodies (each on a revolute spin joint, with the tyre
    /// elements on it), or a map `wheel: [tyre, ...]` naming each one's tyres. Every tyre
    /// and wheel torque must act on a listed wheel. Default: the bodies that tyre and
    /// `wheel_torque` elements act on, in joint order.
    pub wheels: Option<Spanned<NameMap>>,
    /// The suspension coordinates per corner or axle: a map `corner: coordinate` or
    /// `corner: [coordinate, ...]` (`{fl: zbar_fl, fr: zbar_fr, rear: [zbar_ra, alpha_ra]}`:
    /// independent corners and a rigid axle's heave and roll), or a plain list of
    /// coordinates (each its own corner). Coordinates of joints below the chassis, not wheel
    /// spins, of any joint type (macro, prismatic: m; revolute: rad). They settle with the
    /// chassis before a maneuver and are written as travel channels named by the
    /// coordinate. Default: every coordinate of every joint below the chassis that is not a
    /// wheel's spin joint, one corner per joint.
    pub suspension: Option<Spanned<NameMap>>,
}

/// `vehicle.steering`.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SteeringFile {
    /// The steering-wheel angle input (rad, positive steers left, ISO 8855): the input a
    /// steering maneuver drives. Required.
    pub input: Spanned<String>,
    /// Overall steering ratio at centre: steering-wheel angle per road-wheel angle (-, e.g.
    /// 16 to 20; > 0), for reports (ramp-steer's understeer gradient). Default: found from
    /// the steered knuckles' signals at centre.
    pub ratio: Option<Spanned<f64>>,
    /// The signals the input drives, one or a list (each a `rheonomic` signal of a steered
    /// macro-joint, `from` this input). Default: every macro-joint's rheonomic signal.
    pub signals: Option<Spanned<NameList>>,
}

/// One name or a list of names (`zbar_fl`, `[zbar_ra, alpha_ra]`). A single name carries no
/// location of its own; the loader uses the enclosing value's.
#[derive(Debug)]
pub struct NameList(pub Vec<Spanned<String>>);

/// A list of names (`[a, b]`, each without a value) or a map of names to one name or a list
/// (`{fl: zbar_fl, rear: [zbar_ra, alpha_ra]}`), in file order.
#[derive(Debug)]
pub struct NameMap(pub Vec<(Spanned<String>, Option<Spanned<NameList>>)>);

impl<'de> Deserialize<'de> for NameList {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<NameList, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = NameList;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a name or a list of names")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<NameList, E> {
                let unknown = serde_saphyr::Location::UNKNOWN;
                Ok(NameList(vec![Spanned::new(
                    v.to_string(),
                    unknown,
                    unknown,
                )]))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<NameList, A::Error> {
                let mut names = Vec::new();
                while let Some(name) = seq.next_element::<Spanned<String>>()? {
                    names.push(name);
                }
                Ok(NameList(names))
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl<'de> Deserialize<'de> for NameMap {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<NameMap, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = NameMap;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a list of names or a map of names to a name or a list of names")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<NameMap, A::Error> {
                let mut entries = Vec::new();
                while let Some(name) = seq.next_element::<Spanned<String>>()? {
                    entries.push((name, None));
                }
                Ok(NameMap(entries))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<NameMap, A::Error> {
                let mut entries = Vec::new();
                while let Some(key) = map.next_key::<Spanned<String>>()? {
                    let value = map.next_value::<Spanned<NameList>>()?;
                    entries.push((key, Some(value)));
                }
                Ok(NameMap(entries))
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl JsonSchema for NameList {
    fn schema_name() -> Cow<'static, str> {
        "NameList".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        schemars::json_schema!({
            "description": "One name or a list of names.",
            "oneOf": [
                {"type": "string"},
                {"type": "array", "items": {"type": "string"}}
            ]
        })
    }
}

impl JsonSchema for NameMap {
    fn schema_name() -> Cow<'static, str> {
        "NameMap".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        schemars::json_schema!({
            "description": "A list of names, or a map of names to a name or a list of names.",
            "oneOf": [
                {"type": "array", "items": {"type": "string"}},
                {
                    "type": "object",
                    "additionalProperties": {
                        "oneOf": [
                            {"type": "string"},
                            {"type": "array", "items": {"type": "string"}}
                        ]
                    }
                }
            ]
        })
    }
}

/// `lint:` (the file-wide lint settings).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LintFile {
    /// Lints silenced everywhere in the file: `angle_degrees`, `steering_ratio`,
    /// `length_millimetres`, `stop_engaged`, `ride_height`, `tyre_load`, `table_range`,
    /// `speed_not_held`.
    /// Default: `[]`.
    #[serde(default)]
    pub allow: Vec<Spanned<String>>,
}

/// `allow_lints: [name, ...]` of a body, joint, signal or force: lints silenced for that
/// element only (its keys and its table). Default: none.
pub type AllowLints = Option<Spanned<Vec<Spanned<String>>>>;
