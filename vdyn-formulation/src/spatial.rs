//! The small algebra the formulation is written in, generic over the scalar: 3-vectors, 3×3
//! matrices (row-major), body-coordinate 6-vectors `[ṡ; ω]` / forces `[f; n]` and 6×6 body
//! mass matrices, with the products the seed's equations need and nothing else.
//!
//! Every sum is written out in one fixed order (`x₀y₀ + x₁y₁ + x₂y₂`, left to right), so the
//! generic solver (`S = f64`) and the traced plan (`S` the compiler's `Sym`) do the same
//! arithmetic in the same order, and a traced product with a structural zero folds away.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::scalar::Scalar;

/// The skew (cross-product) matrix `ã` with `ã b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The vector of the skew-symmetric part of `m` (inverse of [`skew`] on skew matrices).
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vec3<S>(pub [S; 3]);

/// Row-major: `self.0[row][column]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mat3<S>(pub [[S; 3]; 3]);

/// A body-coordinate vector `[ṡ; ω]` or force `[f; n]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vec6<S>(pub [S; 6]);

/// Row-major 6×6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mat6<S>(pub [[S; 6]; 6]);

impl<S: Scalar> Vec3<S> {
    pub fn zeros() -> Self {
        Vec3([S::zero(); 3])
    }

    pub fn constant(v: [f64; 3]) -> Self {
        Vec3(v.map(S::constant))
    }

    /// A model vector (an axis, a point) as constants.
    pub fn from_f64(v: &Vector3<f64>) -> Self {
        Vec3::constant([v.x, v.y, v.z])
    }

    pub fn add(&self, o: &Self) -> Self {
        Vec3([0, 1, 2].map(|i| self.0[i] + o.0[i]))
    }

    pub fn sub(&self, o: &Self) -> Self {
        Vec3([0, 1, 2].map(|i| self.0[i] - o.0[i]))
    }

    pub fn scale(&self, s: S) -> Self {
        Vec3([0, 1, 2].map(|i| self.0[i] * s))
    }

    pub fn neg(&self) -> Self {
        Vec3([0, 1, 2].map(|i| -self.0[i]))
    }

    pub fn dot(&self, o: &Self) -> S {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    pub fn cross(&self, o: &Self) -> Self {
        let (a, b) = (self.0, o.0);
        Vec3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }

    /// `√(v·v)` (nalgebra's `norm`).
    pub fn norm(&self) -> S {
        self.dot(self).sqrt()
    }

    /// Every entry a structural zero.
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|s| s.is_zero())
    }
}

impl Vec3<f64> {
    pub fn to_nalgebra(&self) -> Vector3<f64> {
        Vector3::new(self.0[0], self.0[1], self.0[2])
    }
}

impl<S: Scalar> Mat3<S> {
    pub fn identity() -> Self {
        Mat3::constant([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    }

    pub fn zeros() -> Self {
        Mat3([[S::zero(); 3]; 3])
    }

    pub fn constant(m: [[f64; 3]; 3]) -> Self {
        Mat3(m.map(|r| r.map(S::constant)))
    }

    /// A model matrix as constants.
    pub fn from_f64(m: &Matrix3<f64>) -> Self {
        Mat3::constant([0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)])))
    }

    pub fn from_rows(r: [[S; 3]; 3]) -> Self {
        Mat3(r)
    }

    pub fn mul(&self, o: &Self) -> Self {
        let mut out = Mat3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                out.0[i][j] =
                    self.0[i][0] * o.0[0][j] + self.0[i][1] * o.0[1][j] + self.0[i][2] * o.0[2][j];
            }
        }
        out
    }

    pub fn mul_vec(&self, v: &Vec3<S>) -> Vec3<S> {
        Vec3(
            [0, 1, 2]
                .map(|i| self.0[i][0] * v.0[0] + self.0[i][1] * v.0[1] + self.0[i][2] * v.0[2]),
        )
    }

    pub fn transpose(&self) -> Self {
        Mat3([0, 1, 2].map(|i| [0, 1, 2].map(|j| self.0[j][i])))
    }

    pub fn add(&self, o: &Self) -> Self {
        Mat3([0, 1, 2].map(|i| [0, 1, 2].map(|j| self.0[i][j] + o.0[i][j])))
    }

    pub fn sub(&self, o: &Self) -> Self {
        Mat3([0, 1, 2].map(|i| [0, 1, 2].map(|j| self.0[i][j] - o.0[i][j])))
    }

    pub fn scale(&self, s: S) -> Self {
        Mat3([0, 1, 2].map(|i| [0, 1, 2].map(|j| self.0[i][j] * s)))
    }

    pub fn neg(&self) -> Self {
        Mat3([0, 1, 2].map(|i| [0, 1, 2].map(|j| -self.0[i][j])))
    }

    /// The skew matrix `ã` with `ã b = a × b`.
    pub fn skew(a: &Vec3<S>) -> Self {
        let z = S::zero();
        let [x, y, w] = a.0;
        Mat3([[z, -w, y], [w, z, -x], [-y, x, z]])
    }

    /// `A J Aᵀ` of a symmetric `J` (an inertia tensor into another frame): the upper
    /// triangle summed as the full product sums it, `Σ_k (A J)_ik A_jk`, and mirrored, so the
    /// result is exactly symmetric and its lower triangle costs nothing.
    pub fn congruence_symmetric(a: &Self, j: &Self) -> Self {
        let aj = a.mul(j);
        let mut out = Mat3::zeros();
        for r in 0..3 {
            for c in r..3 {
                let v = aj.0[r][0] * a.0[c][0] + aj.0[r][1] * a.0[c][1] + aj.0[r][2] * a.0[c][2];
                out.0[r][c] = v;
                out.0[c][r] = v;
            }
        }
        out
    }

    pub fn column(&self, c: usize) -> Vec3<S> {
        Vec3([self.0[0][c], self.0[1][c], self.0[2][c]])
    }
}

impl Mat3<f64> {
    pub fn to_nalgebra(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.0[i][j])
    }
}

impl<S: Scalar> Vec6<S> {
    pub fn zeros() -> Self {
        Vec6([S::zero(); 6])
    }

    pub fn from_parts(top: &Vec3<S>, bottom: &Vec3<S>) -> Self {
        Vec6([
            top.0[0],
            top.0[1],
            top.0[2],
            bottom.0[0],
            bottom.0[1],
            bottom.0[2],
        ])
    }

    pub fn top(&self) -> Vec3<S> {
        Vec3([self.0[0], self.0[1], self.0[2]])
    }

    pub fn bottom(&self) -> Vec3<S> {
        Vec3([self.0[3], self.0[4], self.0[5]])
    }

    pub fn add(&self, o: &Self) -> Self {
        Vec6(std::array::from_fn(|i| self.0[i] + o.0[i]))
    }

    pub fn sub(&self, o: &Self) -> Self {
        Vec6(std::array::from_fn(|i| self.0[i] - o.0[i]))
    }

    pub fn scale(&self, s: S) -> Self {
        Vec6(std::array::from_fn(|i| self.0[i] * s))
    }

    pub fn dot(&self, o: &Self) -> S {
        let mut acc = S::zero();
        for i in 0..6 {
            acc += self.0[i] * o.0[i];
        }
        acc
    }
}

impl Vec6<f64> {
    pub fn to_nalgebra(&self) -> Vector6<f64> {
        Vector6::from_column_slice(&self.0)
    }
}

impl<S: Scalar> Mat6<S> {
    pub fn zeros() -> Self {
        Mat6([[S::zero(); 6]; 6])
    }

    /// `[a b; c d]` from 3×3 blocks.
    pub fn from_blocks(a: &Mat3<S>, b: &Mat3<S>, c: &Mat3<S>, d: &Mat3<S>) -> Self {
        let mut m = [[S::zero(); 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = a.0[i][j];
                m[i][j + 3] = b.0[i][j];
                m[i + 3][j] = c.0[i][j];
                m[i + 3][j + 3] = d.0[i][j];
            }
        }
        Mat6(m)
    }

    pub fn add(&self, o: &Self) -> Self {
        Mat6(std::array::from_fn(|i| {
            std::array::from_fn(|j| self.0[i][j] + o.0[i][j])
        }))
    }

    pub fn mul_vec(&self, v: &Vec6<S>) -> Vec6<S> {
        Vec6(std::array::from_fn(|i| {
            let mut acc = S::zero();
            for k in 0..6 {
                acc += self.0[i][k] * v.0[k];
            }
            acc
        }))
    }
}

impl Mat6<f64> {
    pub fn to_nalgebra(&self) -> Matrix6<f64> {
        Matrix6::from_fn(|i, j| self.0[i][j])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_agree_with_nalgebra() {
        let a = Vector3::new(0.3, -1.2, 2.5);
        let b = Vector3::new(-0.7, 0.4, 1.1);
        let m = Matrix3::new(1.0, 2.0, -0.5, 0.3, -1.0, 0.7, 2.2, 0.1, 0.9);
        let (va, vb, mm) = (
            Vec3::<f64>::from_f64(&a),
            Vec3::<f64>::from_f64(&b),
            Mat3::<f64>::from_f64(&m),
        );
        assert!((va.cross(&vb).to_nalgebra() - a.cross(&b)).norm() < 1e-15);
        assert!((va.dot(&vb) - a.dot(&b)).abs() < 1e-15);
        assert!((mm.mul_vec(&va).to_nalgebra() - m * a).norm() < 1e-14);
        assert!((mm.mul(&mm).to_nalgebra() - m * m).norm() < 1e-14);
        assert!((Mat3::skew(&va).mul_vec(&vb).to_nalgebra() - a.cross(&b)).norm() < 1e-15);
        let j = m * m.transpose();
        let jj = Mat3::<f64>::from_f64(&j);
        let c = Mat3::congruence_symmetric(&mm, &jj).to_nalgebra();
        assert!((c - m * j * m.transpose()).norm() < 1e-12);
        assert_eq!(c, c.transpose());
    }
}
