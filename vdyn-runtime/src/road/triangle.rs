//! One road triangle and its geometric predicates: up-facing normal, vertical-ray height,
//! and the exact triangle / axis-aligned-box overlap test by the separating-axis theorem
//! (Akenine-Möller, "Fast 3D triangle-box overlap testing", J. Graphics Tools 6(1), 2001).

use nalgebra::Vector3;

/// A road triangle: vertices, unit normal (up-facing unless the triangle is vertical) and
/// the friction coefficient on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    pub vertices: [Vector3<f64>; 3],
    pub normal: Vector3<f64>,
    pub mu: f64,
}

impl Triangle {
    /// A triangle with its normal from the vertices, turned to face up (`normal.z >= 0`).
    /// `None` for a degenerate (zero-area) triangle.
    pub fn new(vertices: [Vector3<f64>; 3], mu: f64) -> Option<Triangle> {
        let normal = up_facing_normal(&vertices)?;
        Some(Triangle {
            vertices,
            normal,
            mu,
        })
    }

    /// True when (x, y) lies in the triangle's projection onto the x-y plane (edges included).
    pub fn contains_xy(&self, x: f64, y: f64) -> bool {
        contains_xy(&self.vertices, x, y)
    }

    /// Height of the triangle's plane above (x, y) (the vertical ray); `None` if vertical.
    pub fn height_at(&self, x: f64, y: f64) -> Option<f64> {
        plane_height(&self.vertices[0], &self.normal, x, y)
    }

    /// Exact overlap with the closed box `[min, max]`.
    pub fn overlaps_box(&self, min: &Vector3<f64>, max: &Vector3<f64>) -> bool {
        triangle_overlaps_box(&self.vertices, min, max)
    }
}

/// Unit normal of a triangle, oriented so that its z component is not negative.
/// `None` when the triangle has (numerically) no area.
pub fn up_facing_normal(v: &[Vector3<f64>; 3]) -> Option<Vector3<f64>> {
    let e1 = v[1] - v[0];
    let e2 = v[2] - v[0];
    let n = e1.cross(&e2);
    let norm = n.norm();
    let scale = e1.norm_squared().max(e2.norm_squared());
    if !(norm > 1.0e-14 * scale) || !norm.is_finite() {
        return None;
    }
    let n = n / norm;
    Some(if n.z < 0.0 { -n } else { n })
}

/// Height of the plane through `p` with normal `n` above (x, y); `None` for a vertical plane.
#[inline]
pub fn plane_height(p: &Vector3<f64>, n: &Vector3<f64>, x: f64, y: f64) -> Option<f64> {
    if n.z.abs() < 1.0e-12 {
        return None;
    }
    Some(p.z - (n.x * (x - p.x) + n.y * (y - p.y)) / n.z)
}

/// Point-in-triangle in the x-y projection by the signs of the three edge functions; points
/// on an edge (within a relative 1e-12) count as inside.
#[inline]
pub fn contains_xy(v: &[Vector3<f64>; 3], x: f64, y: f64) -> bool {
    let edge =
        |a: &Vector3<f64>, b: &Vector3<f64>| (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
    let d0 = edge(&v[0], &v[1]);
    let d1 = edge(&v[1], &v[2]);
    let d2 = edge(&v[2], &v[0]);
    let area2 = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
    let tol = 1.0e-12 * area2.abs();
    if area2 > 0.0 {
        d0 >= -tol && d1 >= -tol && d2 >= -tol
    } else if area2 < 0.0 {
        d0 <= tol && d1 <= tol && d2 <= tol
    } else {
        false
    }
}

/// Separating-axis test of a triangle against the closed box `[min, max]`: the three box
/// axes, the triangle normal and the nine edge × box-axis cross products. Touching counts
/// as overlapping.
pub fn triangle_overlaps_box(
    v: &[Vector3<f64>; 3],
    min: &Vector3<f64>,
    max: &Vector3<f64>,
) -> bool {
    let centre = (min + max) * 0.5;
    let half = (max - min) * 0.5;
    let p = [v[0] - centre, v[1] - centre, v[2] - centre];
    // Box face normals: the triangle's bounding box against the box.
    for k in 0..3 {
        let lo = p[0][k].min(p[1][k]).min(p[2][k]);
        let hi = p[0][k].max(p[1][k]).max(p[2][k]);
        if lo > half[k] || hi < -half[k] {
            return false;
        }
    }
    let e = [p[1] - p[0], p[2] - p[1], p[0] - p[2]];
    // Triangle plane against the box.
    let n = e[0].cross(&e[1]);
    let r = half.x * n.x.abs() + half.y * n.y.abs() + half.z * n.z.abs();
    let s = n.dot(&p[0]);
    if s.abs() > r {
        return false;
    }
    // Edge × axis: a = e_i × u_k with u_k the unit box axes.
    for edge in &e {
        for k in 0..3 {
            let mut unit = Vector3::zeros();
            unit[k] = 1.0;
            let a = edge.cross(&unit);
            let q0 = a.dot(&p[0]);
            let q1 = a.dot(&p[1]);
            let q2 = a.dot(&p[2]);
            let lo = q0.min(q1).min(q2);
            let hi = q0.max(q1).max(q2);
            let r = half.x * a.x.abs() + half.y * a.y.abs() + half.z * a.z.abs();
            if lo > r || hi < -r {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn normal_faces_up_whatever_the_winding() {
        let a = up_facing_normal(&[v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)]).unwrap();
        let b = up_facing_normal(&[v(0., 0., 0.), v(0., 1., 0.), v(1., 0., 0.)]).unwrap();
        assert_eq!(a, v(0., 0., 1.));
        assert_eq!(b, v(0., 0., 1.));
        assert!(up_facing_normal(&[v(0., 0., 0.), v(1., 1., 1.), v(2., 2., 2.)]).is_none());
    }

    #[test]
    fn box_overlap_separating_cases() {
        let tri = [v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)];
        // Box straddling the plane inside the triangle.
        assert!(triangle_overlaps_box(
            &tri,
            &v(0.1, 0.1, -0.1),
            &v(0.2, 0.2, 0.1)
        ));
        // Above the plane.
        assert!(!triangle_overlaps_box(
            &tri,
            &v(0.1, 0.1, 0.01),
            &v(0.2, 0.2, 0.1)
        ));
        // Beyond the hypotenuse: bounding boxes overlap, the edge axis separates.
        assert!(!triangle_overlaps_box(
            &tri,
            &v(0.6, 0.6, -0.1),
            &v(0.9, 0.9, 0.1)
        ));
        // Touching a vertex counts.
        assert!(triangle_overlaps_box(
            &tri,
            &v(1.0, -0.5, -0.5),
            &v(2.0, 0.0, 0.0)
        ));
        // Tilted triangle passing through the box only near one corner.
        let tilted = [v(0., 0., 0.), v(1., 0., 1.), v(0., 1., 1.)];
        assert!(triangle_overlaps_box(
            &tilted,
            &v(0.4, 0.4, 0.75),
            &v(0.5, 0.5, 0.85)
        ));
        assert!(!triangle_overlaps_box(
            &tilted,
            &v(0.1, 0.1, 0.5),
            &v(0.2, 0.2, 0.6)
        ));
    }

    #[test]
    fn box_overlap_agrees_with_dense_sampling() {
        // A box that overlaps per sampling must overlap per SAT; a SAT-separated box must
        // contain no sample of the triangle.
        let tri = [v(0.2, -0.1, 0.05), v(1.3, 0.4, -0.2), v(-0.3, 0.9, 0.4)];
        let mut seed = 12345u64;
        let mut rand = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64)
        };
        let n = 60;
        for _ in 0..300 {
            let c = v(rand() * 1.8 - 0.4, rand() * 1.4 - 0.3, rand() * 0.8 - 0.3);
            let h = v(
                0.02 + 0.2 * rand(),
                0.02 + 0.2 * rand(),
                0.02 + 0.2 * rand(),
            );
            let (lo, hi) = (c - h, c + h);
            let sat = triangle_overlaps_box(&tri, &lo, &hi);
            let mut sampled = false;
            for i in 0..=n {
                for j in 0..=(n - i) {
                    let (a, b) = (i as f64 / n as f64, j as f64 / n as f64);
                    let p = tri[0] + (tri[1] - tri[0]) * a + (tri[2] - tri[0]) * b;
                    if (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k]) {
                        sampled = true;
                    }
                }
            }
            if sampled {
                assert!(sat, "sampling finds overlap, SAT does not: {lo:?} {hi:?}");
            }
        }
    }

    #[test]
    fn contains_and_height() {
        let t = Triangle::new([v(0., 0., 1.), v(2., 0., 1.), v(0., 2., 3.)], 0.8).unwrap();
        assert!(t.contains_xy(0.5, 0.5));
        assert!(t.contains_xy(1.0, 1.0)); // on the hypotenuse
        assert!(!t.contains_xy(1.1, 1.0));
        assert!((t.height_at(0.5, 0.5).unwrap() - 1.5).abs() < 1e-15);
    }
}
