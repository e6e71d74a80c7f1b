//! Small rotation algebra for the reference solver: skew matrices, the Cardan x-y-z rotation
//! `R = Rx(α) Ry(β) Rz(γ)`, its rate matrix `G` (seed eq. 27) and the time derivative of `G`.

use nalgebra::{Matrix3, Vector3};

use crate::joint;
pub use crate::spatial::{skew, vee};
use crate::spatial::{Mat3, Vec3};

// The rotations and the rate matrix of seed eq. 27 in nalgebra types: the formulation's
// generic functions (`joint.rs`) run with f64.

pub fn rot_x(a: f64) -> Matrix3<f64> {
    joint::rot_x(a).to_nalgebra()
}

pub fn rot_y(a: f64) -> Matrix3<f64> {
    joint::rot_y(a).to_nalgebra()
}

pub fn rot_z(a: f64) -> Matrix3<f64> {
    joint::rot_z(a).to_nalgebra()
}

/// Cardan x-y-z rotation `R(θ) = Rx(α) Ry(β) Rz(γ)`, `θ = (α, β, γ)` (DESIGN §3).
pub fn cardan_rotation(theta: &Vector3<f64>) -> Matrix3<f64> {
    joint::cardan_rotation(&Vec3::from_f64(theta)).to_nalgebra()
}

/// Rate matrix of the Cardan x-y-z angles, seed eq. 27 (`joint::cardan_rate_matrix`).
pub fn cardan_rate_matrix(theta: &Vector3<f64>) -> Matrix3<f64> {
    joint::cardan_rate_matrix(&Vec3::from_f64(theta)).to_nalgebra()
}

/// `dG/dt` (`joint::cardan_rate_matrix_derivative`).
pub fn cardan_rate_matrix_derivative(
    theta: &Vector3<f64>,
    theta_dot: &Vector3<f64>,
) -> Matrix3<f64> {
    joint::cardan_rate_matrix_derivative(&Vec3::from_f64(theta), &Vec3::from_f64(theta_dot))
        .to_nalgebra()
}

/// Rotation by `angle` about the unit `axis` (`joint::axis_angle_rotation`).
pub fn axis_angle_rotation(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    joint::axis_angle_rotation(axis, angle).to_nalgebra()
}

/// Cardan x-y-z angles `(α, β, γ)` of a rotation matrix, the inverse of [`cardan_rotation`]
/// for `|β| < π/2`.
pub fn cardan_angles(r: &Matrix3<f64>) -> Vector3<f64> {
    // R = Rx Ry Rz: R[0,2] = sβ, R[1,2] = −sα cβ, R[2,2] = cα cβ, R[0,1] = −cβ sγ, R[0,0] = cβ cγ.
    let beta = r[(0, 2)].clamp(-1.0, 1.0).asin();
    let alpha = (-r[(1, 2)]).atan2(r[(2, 2)]);
    let gamma = (-r[(0, 1)]).atan2(r[(0, 0)]);
    Vector3::new(alpha, beta, gamma)
}

/// ISO 8855 roll φ, pitch θ, yaw ψ (returned in that order) of a body rotation
/// `A = Rz(ψ) Ry(θ) Rx(φ)` (DESIGN §3: outputs report these from `A_chassis`), `|θ| < π/2`.
/// (`vehicle_outputs::iso8855_angles`).
pub fn iso8855_angles(a: &Matrix3<f64>) -> Vector3<f64> {
    crate::vehicle_outputs::iso8855_angles(&Mat3::from_f64(a)).to_nalgebra()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skew_is_cross_product_and_vee_inverts_it() {
        let a = Vector3::new(0.3, -1.2, 2.0);
        let b = Vector3::new(-0.7, 0.4, 1.1);
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
        assert!((vee(&skew(&a)) - a).norm() < 1e-15);
    }

    #[test]
    fn rate_matrix_matches_finite_differences_of_rotation() {
        let theta = Vector3::new(0.4, -0.3, 1.1);
        let theta_dot = Vector3::new(0.7, -1.3, 0.25);
        let h = 1e-6;
        let rp = cardan_rotation(&(theta + theta_dot * h));
        let rm = cardan_rotation(&(theta - theta_dot * h));
        let r = cardan_rotation(&theta);
        // ω̃ = Ṙ Rᵀ (angular velocity in the parent frame)
        let omega = vee(&((rp - rm) / (2.0 * h) * r.transpose()));
        let g = cardan_rate_matrix(&theta);
        assert!((omega - g * theta_dot).norm() < 1e-9);
        let gd = cardan_rate_matrix_derivative(&theta, &theta_dot);
        let fd = (cardan_rate_matrix(&(theta + theta_dot * h))
            - cardan_rate_matrix(&(theta - theta_dot * h)))
            / (2.0 * h);
        assert!((gd - fd).norm() < 1e-8);
    }

    #[test]
    fn axis_angle_and_cardan_round_trip() {
        let axis = Vector3::new(1.0, 2.0, -0.5).normalize();
        let r = axis_angle_rotation(&axis, 0.8);
        assert!((r * axis - axis).norm() < 1e-15);
        assert!((r * r.transpose() - Matrix3::identity()).norm() < 1e-14);
        let theta = Vector3::new(0.2, -0.5, 2.5);
        assert!((cardan_angles(&cardan_rotation(&theta)) - theta).norm() < 1e-13);
        assert!((rot_x(0.3) * rot_x(-0.3) - Matrix3::identity()).norm() < 1e-15);
        let (roll, pitch, yaw) = (0.05, -0.12, 2.9);
        let a = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        assert!((iso8855_angles(&a) - Vector3::new(roll, pitch, yaw)).norm() < 1e-14);
    }
}
