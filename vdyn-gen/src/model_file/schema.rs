//! The YAML model file as written (DESIGN §2), before any checking: every value keeps the
//! line and column it came from (`Spanned`), so that semantic errors (an unknown body, a zero
//! axis) point at the offending value, not just at a key path.
//!
//! Joints, forces and the road carry a `type:` key. They are read as one flat record per
//! kind of thing, with every key optional, and checked per type in `build`: serde's
//! internally tagged enums would buffer the values and lose their locations.

use serde::Deserialize;
use serde_saphyr::Spanned;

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
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorFile {
    pub dt: Option<Spanned<f64>>,
    pub max_iterations: Option<Spanned<u64>>,
    pub tolerance: Option<Spanned<f64>>,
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
    pub rheonomic: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalFile {
    pub name: Spanned<String>,
    pub from: Spanned<String>,
    pub gain: Option<Spanned<f64>>,
    pub table: Option<Spanned<String>>,
}

/// `force: {table: file.csv}` of a coordinate spring or damper.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceTableFile {
    pub table: Spanned<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyPointFile {
    pub body: Spanned<String>,
    pub point: Vec3,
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
}

/// Every key of every road type (only `flat` so far; `mesh` and the procedural roads add
/// their keys here and a branch in `build::road`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadFile {
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub mu: Option<Spanned<f64>>,
}
