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
//!   `wheel_lift_time?` 0.05 (s, > 0)} (the vehicle events' thresholds).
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
}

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

/// One side of an anti-roll bar, in one of two forms: the coordinate form (`coordinate`,
/// `lever_arm`, `motion_ratio`) or the point form (`body`, `point`, `lever_arm`; the bar's
/// own `body` key names the body it is mounted on).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarSideFile {
    /// Coordinate form: the coordinate the side's drop link follows (e.g. a wheel travel).
    pub coordinate: Option<Spanned<String>>,
    /// Length of the side's lever arm (m, > 0): the bar end turns by its lift over it.
    pub lever_arm: Spanned<f64>,
    /// Coordinate form: bar-end (drop-link) travel per unit of the coordinate (non-zero;
    /// default 1).
    pub motion_ratio: Option<Spanned<f64>>,
    /// Point form: the suspension body the drop link attaches to (below the mount).
    pub body: Option<Spanned<String>>,
    /// Point form: the drop-link attachment point in that body's frame (m). Its height over
    /// the mount's x-y plane is the bar end's lift: the motion ratio comes from the
    /// kinematics.
    pub point: Option<Vec3>,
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
