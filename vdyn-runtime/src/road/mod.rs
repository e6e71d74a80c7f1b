//! Road surfaces (DESIGN §6): one trait, [`Road`], answering height, normal and friction at a
//! point and the triangles inside a box, for every road kind alike:
//!
//! * [`flat`]: a plane with grade (slope) and cross slope (bank);
//! * [`procedural`]: ramp, (1 − cos) bump, cleat with rounded flanks, sine waves;
//! * [`height_grid`]: a regular x-y grid of heights from CSV, bilinear or bicubic;
//! * [`mesh`]: a triangular mesh from Wavefront OBJ with a uniform x-y grid for O(1) queries;
//! * [`crg`] / [`crg_road`]: ASAM OpenCRG 1.2 files (ASCII and binary) on a curved reference
//!   line with slope and bank.
//!
//! Axes are the ISO 8855 ground frame: x, y horizontal, z up, metres. Friction is per region
//! ([`friction::FrictionMap`]) on every kind, and per material on meshes.
//!
//! Analytic roads (flat, procedural, height grid, CRG) answer `triangles_in_box` with a local
//! triangulation of the exact surface on a regular x-y grid anchored at the origin (node
//! `(i·h, j·h)`, each square cut along its `(i, j)–(i+1, j+1)` diagonal), so the enveloping
//! tyre contact sees every road as triangles. The spacing `h` is `triangle_size` in
//! [`RoadConfig`]; the default [`DEFAULT_TRIANGLE_SIZE`] is 1 cm (a 20 mm cleat flank is then
//! resolved by a few facets, a wheel-sized box of 0.7 m × 0.3 m holds about 4 200 triangles).
//! A plane is exact at any spacing, so `Flat` defaults to [`FLAT_TRIANGLE_SIZE`].
//!
//! No query allocates: point queries return values, box queries write into a caller-owned
//! [`TriangleBuffer`] of fixed capacity.

// Checks like `!(x > 0.0)` are meant to reject NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analytic;
pub mod build;
pub mod config;
pub mod crg;
pub mod crg_road;
pub mod flat;
pub mod friction;
pub mod grid2d;
pub mod height_grid;
pub mod mesh;
pub mod procedural;
pub mod triangle;

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::Vector3;

pub use build::{build, build_embedded};
pub use config::{
    road_file, CrgNanFill, CrgPlacement, FrictionRegion, GridInterpolation, RoadConfig,
    DEFAULT_TRIANGLE_SIZE, FLAT_TRIANGLE_SIZE,
};
pub use triangle::Triangle;

/// The road under a point: height, unit up-facing normal, height gradient and friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// Road height z at (x, y) \[m\].
    pub height: f64,
    /// Unit normal, `normal.z > 0` (`(−∂z/∂x, −∂z/∂y, 1) / ‖·‖`).
    pub normal: Vector3<f64>,
    /// `[∂z/∂x, ∂z/∂y]` \[-\].
    pub gradient: [f64; 2],
    /// Friction coefficient (scales the tyre's μ: LMUX, LMUY · μ_road) \[-\].
    pub mu: f64,
}

impl SurfacePoint {
    /// A surface point from height and gradient: the normal follows from the gradient.
    pub fn from_gradient(height: f64, gradient: [f64; 2], mu: f64) -> SurfacePoint {
        let normal = Vector3::new(-gradient[0], -gradient[1], 1.0).normalize();
        SurfacePoint {
            height,
            normal,
            gradient,
            mu,
        }
    }
}

/// A road surface in the ISO 8855 ground frame (x, y horizontal, z up).
pub trait Road: Send + Sync {
    /// Height, normal, gradient and friction at (x, y); `None` off the road.
    fn surface(&self, x: f64, y: f64) -> Option<SurfacePoint>;

    /// Road height at (x, y); `None` off the road.
    fn height(&self, x: f64, y: f64) -> Option<f64> {
        self.surface(x, y).map(|s| s.height)
    }

    /// Friction coefficient at (x, y); `None` off the road.
    fn mu(&self, x: f64, y: f64) -> Option<f64> {
        self.surface(x, y).map(|s| s.mu)
    }

    /// For roads with several layers over one (x, y) (a mesh bridge over a road): the surface
    /// nearest below `z` (a wheel centre), else the nearest above. Height fields have one
    /// layer and answer [`Road::surface`].
    fn surface_near(&self, x: f64, y: f64, _z: f64) -> Option<SurfacePoint> {
        self.surface(x, y)
    }

    /// Writes into `out` (after clearing it) the road's triangles that overlap the closed
    /// axis-aligned box `[min, max]` (exact triangle–box overlap test) and returns how many
    /// were written. When `out` is full the query stops and `out.is_truncated()` is set.
    fn triangles_in_box(
        &self,
        min: Vector3<f64>,
        max: Vector3<f64>,
        out: &mut TriangleBuffer,
    ) -> usize;
}

/// The road surface the model drives on, shared by clones of the workspace.
#[derive(Clone)]
pub struct RoadSurface(pub Arc<dyn Road>);

impl RoadSurface {
    pub fn road(&self) -> &dyn Road {
        self.0.as_ref()
    }
}

impl std::fmt::Debug for RoadSurface {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("RoadSurface")
    }
}

/// Caller-owned, fixed-capacity storage for the triangles of a box query. It allocates once,
/// in [`TriangleBuffer::with_capacity`]; pushing past the capacity drops the triangle and marks
/// the buffer truncated instead of growing.
#[derive(Debug, Clone)]
pub struct TriangleBuffer {
    triangles: Vec<Triangle>,
    capacity: usize,
    truncated: bool,
}

impl TriangleBuffer {
    pub fn with_capacity(capacity: usize) -> TriangleBuffer {
        TriangleBuffer {
            triangles: Vec::with_capacity(capacity),
            capacity,
            truncated: false,
        }
    }

    pub fn clear(&mut self) {
        self.triangles.clear();
        self.truncated = false;
    }

    /// Adds a triangle; `false` (and the buffer marked truncated) when full.
    pub fn push(&mut self, triangle: Triangle) -> bool {
        if self.triangles.len() >= self.capacity {
            self.truncated = true;
            return false;
        }
        self.triangles.push(triangle);
        true
    }

    pub(crate) fn mark_truncated(&mut self) {
        self.truncated = true;
    }

    pub fn as_slice(&self) -> &[Triangle] {
        &self.triangles
    }

    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// True when the last query found more triangles than the buffer holds.
    pub fn is_truncated(&self) -> bool {
        self.truncated
    }
}

/// Errors building a road. Every variant that comes from a file names it, and the line
/// (and column where known) for text formats.
#[derive(Debug, thiserror::Error)]
pub enum RoadError {
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        path: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{path}: {message}")]
    File { path: PathBuf, message: String },
    #[error("road configuration: {0}")]
    Config(String),
}

impl RoadError {
    pub(crate) fn parse(
        path: &std::path::Path,
        line: usize,
        column: usize,
        message: impl Into<String>,
    ) -> RoadError {
        RoadError::Parse {
            path: path.to_path_buf(),
            line,
            column,
            message: message.into(),
        }
    }

    pub(crate) fn file(path: &std::path::Path, message: impl Into<String>) -> RoadError {
        RoadError::File {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }

    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> RoadError {
        RoadError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
