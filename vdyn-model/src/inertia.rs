//! Physical admissibility of a rigid body's inertia tensor: symmetric positive definite, and
//! its principal moments satisfy the triangle inequality `I1 ≤ I2 + I3` (and permutations),
//! which holds for every real mass distribution because `I1 + I2 - I3 = 2 ∫ x3² dm ≥ 0`.

use nalgebra::{Matrix3, SymmetricEigen};

/// Builds the tensor from the file's `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (URDF-style tensor
/// entries, no sign flip).
pub fn inertia_tensor(entries: [f64; 6]) -> Matrix3<f64> {
    let [ixx, iyy, izz, ixy, ixz, iyz] = entries;
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// Why an inertia tensor is not physical.
#[derive(Debug, Clone, PartialEq)]
pub enum InertiaDefect {
    /// Principal moments (ascending) with at least one ≤ 0.
    NotPositiveDefinite([f64; 3]),
    /// Principal moments (ascending) with the largest above the sum of the other two.
    TriangleInequality([f64; 3]),
}

/// Checks a tensor. A thin plate (`I3 = I1 + I2`) or rod is physical, so the triangle
/// inequality allows a rounding margin of 1e-9 of the trace.
pub fn check_inertia(tensor: &Matrix3<f64>) -> Result<[f64; 3], InertiaDefect> {
    let eigen = SymmetricEigen::new(*tensor);
    let mut moments = [
        eigen.eigenvalues[0],
        eigen.eigenvalues[1],
        eigen.eigenvalues[2],
    ];
    moments.sort_by(f64::total_cmp);
    let trace = moments.iter().sum::<f64>().abs();
    // Positive definite: the smallest principal moment is positive beyond rounding.
    if moments[0] <= 1e-12 * trace || moments[0] <= 0.0 {
        return Err(InertiaDefect::NotPositiveDefinite(moments));
    }
    if moments[2] > moments[0] + moments[1] + 1e-9 * trace {
        return Err(InertiaDefect::TriangleInequality(moments));
    }
    Ok(moments)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solid_box_is_physical() {
        // Box 1 x 2 x 3 m, 6 kg: I = m/12 (b² + c²) ...
        let m = 6.0;
        let t = inertia_tensor([
            m / 12.0 * (4.0 + 9.0),
            m / 12.0 * (1.0 + 9.0),
            m / 12.0 * (1.0 + 4.0),
            0.0,
            0.0,
            0.0,
        ]);
        let moments = check_inertia(&t).unwrap();
        assert!((moments[0] - 2.5).abs() < 1e-12);
        assert!((moments[2] - 6.5).abs() < 1e-12);
    }

    #[test]
    fn thin_plate_is_on_the_boundary_and_accepted() {
        assert!(check_inertia(&inertia_tensor([1.0, 2.0, 3.0, 0.0, 0.0, 0.0])).is_ok());
    }

    #[test]
    fn rotated_tensor_is_checked_by_principal_moments() {
        // diag(1, 2, 2.5) rotated 30° about z: off-diagonal Ixy appears, moments unchanged.
        let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
        let r = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let t = r * Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 2.0, 2.5)) * r.transpose();
        let moments = check_inertia(&t).unwrap();
        assert!((moments[0] - 1.0).abs() < 1e-12);
        assert!((moments[1] - 2.0).abs() < 1e-12);
        assert!((moments[2] - 2.5).abs() < 1e-12);
    }

    #[test]
    fn defects_are_found() {
        assert!(matches!(
            check_inertia(&inertia_tensor([1.0, 1.0, 0.0, 0.0, 0.0, 0.0])),
            Err(InertiaDefect::NotPositiveDefinite(_))
        ));
        // Large off-diagonal: eigenvalues of [[1, 2], [2, 1]] are -1 and 3.
        assert!(matches!(
            check_inertia(&inertia_tensor([1.0, 1.0, 1.0, 2.0, 0.0, 0.0])),
            Err(InertiaDefect::NotPositiveDefinite(_))
        ));
        assert!(matches!(
            check_inertia(&inertia_tensor([1.0, 1.0, 3.0, 0.0, 0.0, 0.0])),
            Err(InertiaDefect::TriangleInequality(_))
        ));
    }
}
