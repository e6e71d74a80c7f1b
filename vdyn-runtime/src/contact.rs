//! Tyre–road contact geometry (seed §II-C, DESIGN §6): from the wheel centre and spin axis and
//! an effective road plane (a point and an up normal), the ISO-W contact frame, the contact
//! point in the wheel plane, the loaded radius and the penetration. The single-point contact
//! takes the road plane under the wheel; the enveloping one (`enveloping.rs`) a least-squares
//! plane through the tyre's sample points.

// `!(x > 0.0)` checks are meant to reject NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::Vector3;

use crate::road::Road;

/// Contact model of a tyre element (seed §II-C, DESIGN §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactMethod {
    /// The road under the wheel centre, its plane and normal there.
    #[default]
    SinglePoint,
    /// Schmeitz's ellipse-profiled sample points of the tyre projected on the road's
    /// triangles; a least-squares plane gives contact point, normal and penetration.
    Enveloping,
}

/// An effective road plane under a tyre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadPlane {
    /// A point of the plane.
    pub point: Vector3<f64>,
    /// Unit normal, pointing up (out of the road).
    pub normal: Vector3<f64>,
    /// Friction coefficient there.
    pub mu: f64,
}

/// The contact of one tyre: ISO-W frame and contact point (all global).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactFrame {
    /// Contact point: where the wheel plane's line towards the road meets the road plane.
    pub point: Vector3<f64>,
    /// x_W: the wheel plane's heading along the road, `(a × n)/|a × n|`.
    pub x: Vector3<f64>,
    /// y_W = n × x_W (in the road plane).
    pub y: Vector3<f64>,
    /// z_W = the road normal n.
    pub normal: Vector3<f64>,
    /// Inclination angle γ (ISO-W): `sin γ = a·n`.
    pub gamma: f64,
    /// sin γ = a·n (clamped to [−1, 1]).
    pub sin_gamma: f64,
    /// Loaded radius: wheel centre to contact point, in the wheel plane.
    pub loaded_radius: f64,
    /// Penetration `ρ = R0 − R_l` (> 0 in contact).
    pub penetration: f64,
    pub mu: f64,
}

/// The wheel plane against the road plane: heading x_W, the in-plane direction d from the
/// centre towards the road and the loaded radius (what both the contact frame and the
/// contact point alone need).
struct WheelPlaneContact {
    x: Vector3<f64>,
    d: Vector3<f64>,
    loaded_radius: f64,
}

fn wheel_plane_contact(
    centre: &Vector3<f64>,
    axis: &Vector3<f64>,
    plane: &RoadPlane,
) -> Option<WheelPlaneContact> {
    let n = plane.normal;
    let heading = axis.cross(&n);
    let cos_gamma = heading.norm(); // |a × n| = cos γ
    if !(cos_gamma > 1e-6) {
        return None;
    }
    let inverse_cos_gamma = 1.0 / cos_gamma;
    let x = heading * inverse_cos_gamma;
    // In-plane direction from the centre towards the road: d = a × x_W = −(n − (n·a) a)/cos γ.
    let d = axis.cross(&x);
    let height = n.dot(&(centre - plane.point)); // centre above the plane, along n
    if !(height > 0.0) {
        return None;
    }
    // centre + R_l d lies on the plane: n·(c − p0) + R_l n·d = 0, n·d = −cos γ.
    Some(WheelPlaneContact {
        x,
        d,
        loaded_radius: height * inverse_cos_gamma,
    })
}

/// The contact frame of a tyre of unloaded radius `r0` with centre `centre` and unit spin axis
/// `axis` on the road plane `plane`. `None` when the wheel plane is parallel to the road (the
/// wheel lies flat) or the centre is below the plane (no defined contact).
pub fn contact_frame(
    centre: &Vector3<f64>,
    axis: &Vector3<f64>,
    r0: f64,
    plane: &RoadPlane,
) -> Option<ContactFrame> {
    let n = plane.normal;
    let w = wheel_plane_contact(centre, axis, plane)?;
    let sin_gamma = axis.dot(&n).clamp(-1.0, 1.0);
    Some(ContactFrame {
        point: centre + w.d * w.loaded_radius,
        x: w.x,
        y: n.cross(&w.x),
        normal: n,
        gamma: sin_gamma.asin(),
        sin_gamma,
        loaded_radius: w.loaded_radius,
        penetration: r0 - w.loaded_radius,
        mu: plane.mu,
    })
}

/// Single-point contact: the road's tangent plane under the wheel. The road is queried under
/// the wheel centre, then once more under the contact point found with that plane (on a plane
/// road both give the same plane; on a curved one the second is the better estimate).
pub fn single_point_plane(
    road: &dyn Road,
    centre: &Vector3<f64>,
    axis: &Vector3<f64>,
) -> Option<RoadPlane> {
    let at = |x: f64, y: f64| {
        road.surface_near(x, y, centre.z).map(|s| RoadPlane {
            point: Vector3::new(x, y, s.height),
            normal: s.normal,
            mu: s.mu,
        })
    };
    let first = at(centre.x, centre.y)?;
    match wheel_plane_contact(centre, axis, &first) {
        Some(w) => {
            let point = centre + w.d * w.loaded_radius;
            at(point.x, point.y).or(Some(first))
        }
        None => Some(first),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upright_wheel_on_level_plane() {
        let plane = RoadPlane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
            mu: 1.0,
        };
        let c = Vector3::new(1.0, 2.0, 0.3);
        let f = contact_frame(&c, &Vector3::y(), 0.35, &plane).unwrap();
        assert!((f.point - Vector3::new(1.0, 2.0, 0.0)).norm() < 1e-15);
        assert!((f.x - Vector3::x()).norm() < 1e-15);
        assert!((f.y - Vector3::y()).norm() < 1e-15);
        assert!((f.penetration - 0.05).abs() < 1e-15);
        assert_eq!(f.gamma, 0.0);
    }

    #[test]
    fn cambered_wheel_contact_point_lies_on_the_plane_and_in_the_wheel_plane() {
        let plane = RoadPlane {
            point: Vector3::new(0.0, 0.0, 0.1),
            normal: Vector3::new(0.1, -0.05, 1.0).normalize(),
            mu: 0.8,
        };
        let g: f64 = 0.07;
        let axis = Vector3::new(0.02, g.cos(), g.sin()).normalize();
        let c = Vector3::new(0.3, -0.2, 0.45);
        let f = contact_frame(&c, &axis, 0.4, &plane).unwrap();
        assert!(plane.normal.dot(&(f.point - plane.point)).abs() < 1e-15);
        assert!(axis.dot(&(f.point - c)).abs() < 1e-15);
        assert!(((f.point - c).norm() - f.loaded_radius).abs() < 1e-15);
        assert!((f.gamma.sin() - axis.dot(&plane.normal)).abs() < 1e-15);
        assert!((f.sin_gamma - f.gamma.sin()).abs() < 1e-16);
        assert!(f.x.dot(&plane.normal).abs() < 1e-15 && f.y.dot(&plane.normal).abs() < 1e-15);
    }
}
