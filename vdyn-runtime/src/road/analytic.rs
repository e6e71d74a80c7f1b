//! Roads given by a height function z(x, y): point queries evaluate the function exactly;
//! box queries triangulate it on a regular x-y grid anchored at the origin (module docs of
//! [`super`]), so that the triangles do not depend on the box asked for.

use nalgebra::Vector3;

use super::friction::FrictionMap;
use super::{Road, RoadError, SurfacePoint, Triangle, TriangleBuffer};

/// Box queries spanning more grid cells than this are refused (buffer marked truncated).
pub const MAX_BOX_CELLS: f64 = 1.0e8;

/// A single-valued road height z(x, y) with its gradient.
pub trait HeightField: Send + Sync {
    /// `(z, [∂z/∂x, ∂z/∂y])` at (x, y); `None` off the road.
    fn evaluate(&self, x: f64, y: f64) -> Option<(f64, [f64; 2])>;

    /// z at (x, y); `None` off the road.
    fn height(&self, x: f64, y: f64) -> Option<f64> {
        self.evaluate(x, y).map(|(z, _)| z)
    }
}

/// A [`HeightField`] with friction regions and a triangulation spacing: a [`Road`].
pub struct AnalyticRoad<F> {
    field: F,
    friction: FrictionMap,
    triangle_size: f64,
}

impl<F: HeightField> AnalyticRoad<F> {
    pub fn new(field: F, friction: FrictionMap, triangle_size: f64) -> Result<Self, RoadError> {
        if !(triangle_size.is_finite() && triangle_size > 0.0) {
            return Err(RoadError::Config(format!(
                "triangle_size must be finite and > 0, got {triangle_size}"
            )));
        }
        Ok(AnalyticRoad {
            field,
            friction,
            triangle_size,
        })
    }

    pub fn field(&self) -> &F {
        &self.field
    }

    pub fn triangle_size(&self) -> f64 {
        self.triangle_size
    }

    pub fn friction(&self) -> &FrictionMap {
        &self.friction
    }
}

impl<F: HeightField> Road for AnalyticRoad<F> {
    fn surface(&self, x: f64, y: f64) -> Option<SurfacePoint> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let (z, g) = self.field.evaluate(x, y)?;
        Some(SurfacePoint::from_gradient(z, g, self.friction.mu(x, y)))
    }

    fn height(&self, x: f64, y: f64) -> Option<f64> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        self.field.height(x, y)
    }

    fn mu(&self, x: f64, y: f64) -> Option<f64> {
        self.height(x, y).map(|_| self.friction.mu(x, y))
    }

    fn triangles_in_box(
        &self,
        min: Vector3<f64>,
        max: Vector3<f64>,
        out: &mut TriangleBuffer,
    ) -> usize {
        out.clear();
        if !(min.x <= max.x && min.y <= max.y && min.z <= max.z) {
            return 0;
        }
        let h = self.triangle_size;
        let (fi0, fi1) = ((min.x / h).floor(), (max.x / h).floor());
        let (fj0, fj1) = ((min.y / h).floor(), (max.y / h).floor());
        // A box far larger than a wheel's (or unbounded) is refused rather than walked.
        if !((fi1 - fi0 + 1.0) * (fj1 - fj0 + 1.0) <= MAX_BOX_CELLS) {
            out.mark_truncated();
            return 0;
        }
        let (i0, i1, j0, j1) = (fi0 as i64, fi1 as i64, fj0 as i64, fj1 as i64);
        let node = |i: i64, j: i64| -> Option<Vector3<f64>> {
            let (x, y) = (i as f64 * h, j as f64 * h);
            self.field.height(x, y).map(|z| Vector3::new(x, y, z))
        };
        for j in j0..=j1 {
            // Corners of the previous cell's right edge are this cell's left edge.
            let mut left = (node(i0, j), node(i0, j + 1));
            for i in i0..=i1 {
                let right = (node(i + 1, j), node(i + 1, j + 1));
                if let (Some(p00), Some(p01), Some(p10), Some(p11)) =
                    (left.0, left.1, right.0, right.1)
                {
                    for vertices in [[p00, p10, p11], [p00, p11, p01]] {
                        if !super::triangle::triangle_overlaps_box(&vertices, &min, &max) {
                            continue;
                        }
                        let c = (vertices[0] + vertices[1] + vertices[2]) / 3.0;
                        if let Some(t) = Triangle::new(vertices, self.friction.mu(c.x, c.y)) {
                            if !out.push(t) {
                                return out.len();
                            }
                        }
                    }
                }
                left = right;
            }
        }
        out.len()
    }
}
