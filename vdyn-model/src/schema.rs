//! The YAML model file as written (DESIGN §2), before any checking: every value keeps the
//! line and column it came from (`Spanned`), so that semantic errors (an unknown body, a zero
//! axis) point at the offending value, not just at a key path.
//!
//! Joints, forces and the road carry a `type:` key. They are read as one flat record per
//! kind of thing, with every key optional, and checked per type in `build`: serde's
//! internally tagged enums would buffer the values and lose their locations.
//!
//! Keys (DESIGN §2; `?` optional, with its default):
//! - top level: `vdyn` (must be 1), `name`, `gravity?` [0, 0, -9.81],
//!   `integrator?` {`dt?` 0.001, `max_iterations?` 4, `tolerance?` 1e-9, `max_halvings?` 4
//!   (step recovery, at most 16; 0: off)}, `inputs?`
//!   [{`name`, `unit?` ""}], `bodies`, `joints`, `signals?`, `forces?`, `road?` flat, mu 1,
//!   `events?` {`rollover_angle_deg?` 45, `spin_out_angle_deg?` 30 (both in (0, 180)),
//!   `wheel_lift_time?` 0.05 (s, > 0)} (the vehicle events' thresholds), `lint?` {`allow?`
//!   [] (lint names silenced in the whole file)}; every body, joint, signal and force takes
//!   `allow_lints?` [] (lint names silenced for that element, DESIGN §7a); `vehicle?` (the
//!   roles of the parts in a maneuver, [`VehicleFile`]: `chassis?`, `steering?` {`input`,
//!   `ratio?`, `signals?`}, `drive?`, `brakes?`, `wheels?`, `suspension?`).
//! - body: `name`, `mass` (> 0), `com?` [0, 0, 0], `inertia` [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]
//!   (tensor entries about the COM, body axes).
//! - joint: `name`, `type` (free | revolute | prismatic | macro), `parent` (a body or
//!   `ground`), `child`, `coordinates` (free 6, revolute/prismatic 1, macro 1 or 2);
//!   revolute/prismatic: `axis` (non-zero, normalised), `origin?` [0, 0, 0]; macro: `table`
//!   (columns: coordinates, rheonomic signal, x, y, z, ax, ay, az), `rheonomic?` (a signal).
//! - signal: `name`, `from` (an input), and `gain` or `table` (columns: input, signal).
//! - force: `name`, `type`, and per type: coordinate_spring {`coordinate`, `motion_ratio?` 1,
//!   `stiffness` + `preload?` 0, or `force: {table}` (deflection, force)}; coordinate_damper
//!   {`coordinate`, `motion_ratio?` 1, `damping` or `force: {table}` (velocity, force)};
//!   point_spring_damper {`a`, `b`: {`body` (or ground), `point`}, `stiffness`, `damping?` 0,
//!   `free_length`}; wheel_torque {`wheel`, `input`}; aero {`body`, `point`, `cd`, `area`,
//!   `air_density?` 1.206}; tyre {`wheel`, `tir`, `offset?` [0, 0, 0],
//!   `side?` left (left | right: a right tyre is the mirror image of the file's), `contact?`
//!   single_point (single_point | enveloping), `use_mode?` 211 (MFeval's 3-digit code; the
//!   element's own low-speed treatment wants the limit checks off, DESIGN §6), `relaxation?`
//!   false (first-order slip relaxation with the MF relaxation lengths)}; anti_roll_bar
//!   {`stiffness` (N m/rad, torsional rate of the bar), `damping?` 0 (N m s/rad), `left`,
//!   `right`: {`coordinate`, `lever_arm` (m, > 0), `motion_ratio?` 1 (bar-end travel per unit
//!   coordinate)}, two different coordinates}.
//! - road: `type` and per type (lengths in m, angles in rad; `mu?` 1, `regions?` [{`x_min?`,
//!   `x_max?`, `y_min?`, `y_max?` (open sides unbounded), `mu`}] on every type):
//!   flat {`height0?` 0, `slope?` 0, `bank?` 0, `triangle_size?` 0.1};
//!   ramp, bump {`x0`, `length`, `height`, `height0?` 0, `triangle_size?` 0.01};
//!   cleat {`x0`, `length`, `height`, `edge?` min(5 mm, length/4), `height0?` 0,
//!   `triangle_size?` min(1 cm, edge/2)};
//!   sine {`amplitude`, `wavelength`, `x0?` 0, `amplitude_y?` 0, `wavelength_y?` 0 (none),
//!   `height0?` 0, `triangle_size?` 0.01};
//!   height_grid {`file` (CSV), `interpolation?` bilinear (bilinear | bicubic),
//!   `triangle_size?` 0.01}; mesh {`file` (Wavefront OBJ), `cell_size?` (mean triangle)};
//!   crg {`file` (OpenCRG), `placement?` [dx, dy, dz, dphi] 0, `triangle_size?` 0.01}.
//!
//! Names are identifiers (letters, digits, `_`); `ground` is reserved. Paths are relative to
//! the YAML file.

use serde::Deserialize;
use serde_saphyr::Spanned;

/// The name that stands for the ground in `parent:` and `body:` keys.
pub const GROUND: &str = "ground";

pub type Vec3 = Spanned<[f64; 3]>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    pub vdyn: Spanned<u32>,
    pub name: Spanned<String>,
    pub gravity: Option<Vec3>,
    pub integrator: Option<Spanned<IntegratorFile>>,
    #[serde(default)]
    pub inputs: Vec<Spanned<InputFile>>,
    pub bodies: Vec<Spanned<BodyFile>>,
    pub joints: Vec<Spanned<JointFile>>,
    #[serde(default)]
    pub signals: Vec<Spanned<SignalFile>>,
    #[serde(default)]
    pub forces: Vec<Spanned<ForceFile>>,
    pub road: Option<Spanned<RoadFile>>,
    pub events: Option<Spanned<EventsFile>>,
    /// `lint: {allow: [angle_degrees, ...]}`: lints silenced for the whole file (DESIGN §7a;
    /// names as `vdyn-gen --lint` prints them). Default: every lint on.
    pub lint: Option<Spanned<LintFile>>,
    /// The roles of the model's parts in a maneuver (DESIGN §2). Optional: a role it leaves
    /// out is found by the naming convention.
    pub vehicle: Option<Spanned<VehicleFile>>,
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
#[derive(Debug, Deserialize)]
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
#[derive(Debug, Deserialize)]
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

/// `lint:` (the file-wide lint settings).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LintFile {
    /// Lints silenced everywhere in the file: `angle_degrees`, `steering_ratio`,
    /// `length_millimetres`, `stop_engaged`, `ride_height`, `tyre_load`, `table_range`,
    /// `speed_not_held`. Default: none.
    #[serde(default)]
    pub allow: Vec<Spanned<String>>,
}

/// `allow_lints: [name, ...]` of a body, joint, signal or force: lints silenced for that
/// element only (its keys and its table). Default: none.
pub type AllowLints = Option<Spanned<Vec<Spanned<String>>>>;

/// `events:` (the thresholds of the vehicle events, DESIGN §7).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventsFile {
    pub rollover_angle_deg: Option<Spanned<f64>>,
    pub spin_out_angle_deg: Option<Spanned<f64>>,
    pub wheel_lift_time: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorFile {
    pub dt: Option<Spanned<f64>>,
    pub max_iterations: Option<Spanned<u64>>,
    pub tolerance: Option<Spanned<f64>>,
    pub max_halvings: Option<Spanned<u64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputFile {
    pub name: Spanned<String>,
    pub unit: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    pub name: Spanned<String>,
    pub mass: Spanned<f64>,
    pub com: Option<Vec3>,
    /// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` about the COM, body axes.
    pub inertia: Spanned<[f64; 6]>,
    /// Lints silenced for this body ([`AllowLints`]).
    pub allow_lints: AllowLints,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointFile {
    pub name: Spanned<String>,
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub parent: Spanned<String>,
    pub child: Spanned<String>,
    pub coordinates: Spanned<Vec<Spanned<String>>>,
    pub origin: Option<Vec3>,
    pub axis: Option<Vec3>,
    pub table: Option<Spanned<String>>,
    /// Outside the table's range: `linear` (default) or `error` (`clamp` is refused on a
    /// macro-joint table: it would make the mass matrix singular).
    pub extrapolate: Option<Spanned<String>>,
    pub rheonomic: Option<Spanned<String>>,
    /// Lints silenced for this joint and its table ([`AllowLints`]).
    pub allow_lints: AllowLints,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalFile {
    pub name: Spanned<String>,
    pub from: Spanned<String>,
    pub gain: Option<Spanned<f64>>,
    pub table: Option<Spanned<String>>,
    /// Outside the table's range: `linear` (default), `clamp` or `error`.
    pub extrapolate: Option<Spanned<String>>,
    /// Lints silenced for this signal and its table ([`AllowLints`]).
    pub allow_lints: AllowLints,
}

/// `force: {table: file.csv}` of a coordinate spring or damper.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceTableFile {
    pub table: Spanned<String>,
    /// Outside the table's range: `linear` (default), `clamp` or `error`.
    pub extrapolate: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyPointFile {
    pub body: Spanned<String>,
    pub point: Vec3,
}

/// One side of an anti-roll bar: the coordinate its drop link follows, the lever arm
/// length (m) and the bar-end travel per unit coordinate.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarSideFile {
    pub coordinate: Spanned<String>,
    pub lever_arm: Spanned<f64>,
    pub motion_ratio: Option<Spanned<f64>>,
}

/// Every key of every force type; `build` checks which belong to the given `type`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceFile {
    pub name: Spanned<String>,
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub coordinate: Option<Spanned<String>>,
    pub motion_ratio: Option<Spanned<f64>>,
    pub stiffness: Option<Spanned<f64>>,
    pub preload: Option<Spanned<f64>>,
    pub force: Option<Spanned<ForceTableFile>>,
    pub damping: Option<Spanned<f64>>,
    pub a: Option<Spanned<BodyPointFile>>,
    pub b: Option<Spanned<BodyPointFile>>,
    pub free_length: Option<Spanned<f64>>,
    pub wheel: Option<Spanned<String>>,
    pub input: Option<Spanned<String>>,
    pub body: Option<Spanned<String>>,
    pub point: Option<Vec3>,
    pub cd: Option<Spanned<f64>>,
    pub area: Option<Spanned<f64>>,
    pub air_density: Option<Spanned<f64>>,
    pub tir: Option<Spanned<String>>,
    pub offset: Option<Vec3>,
    pub side: Option<Spanned<String>>,
    pub contact: Option<Spanned<String>>,
    pub use_mode: Option<Spanned<i64>>,
    pub relaxation: Option<Spanned<bool>>,
    pub left: Option<Spanned<BarSideFile>>,
    pub right: Option<Spanned<BarSideFile>>,
    /// Lints silenced for this force element and its table ([`AllowLints`]).
    pub allow_lints: AllowLints,
}

/// Every key of every road type; `build::road` checks which belong to the given `type`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadFile {
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub mu: Option<Spanned<f64>>,
    pub height0: Option<Spanned<f64>>,
    pub slope: Option<Spanned<f64>>,
    pub bank: Option<Spanned<f64>>,
    pub x0: Option<Spanned<f64>>,
    pub length: Option<Spanned<f64>>,
    pub height: Option<Spanned<f64>>,
    pub edge: Option<Spanned<f64>>,
    pub amplitude: Option<Spanned<f64>>,
    pub wavelength: Option<Spanned<f64>>,
    pub amplitude_y: Option<Spanned<f64>>,
    pub wavelength_y: Option<Spanned<f64>>,
    pub file: Option<Spanned<String>>,
    pub interpolation: Option<Spanned<String>>,
    pub triangle_size: Option<Spanned<f64>>,
    pub cell_size: Option<Spanned<f64>>,
    pub placement: Option<Spanned<[f64; 4]>>,
    pub regions: Option<Spanned<Vec<Spanned<FrictionRegionFile>>>>,
}

/// A friction region: a rectangle (open sides unbounded) with its own μ.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionRegionFile {
    pub x_min: Option<Spanned<f64>>,
    pub x_max: Option<Spanned<f64>>,
    pub y_min: Option<Spanned<f64>>,
    pub y_max: Option<Spanned<f64>>,
    pub mu: Spanned<f64>,
}
