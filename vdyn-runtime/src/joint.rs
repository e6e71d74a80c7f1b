//! Joints as kinematic maps (DESIGN §3): every joint kind supplies the child frame in the parent
//! frame, `p̄(q, δ)` and `Ā(q, δ)`, the partial velocities `P̄ = ∂p̄/∂q` and `Ω̄` (relative angular
//! velocity per unit `q̇`, parent frame), their rheonomic counterparts per unit `δ̇`, and the time
//! derivatives of all of these (for `ḃ`, `ė`). The kinematics pass then treats every kind alike.

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::math::{
    axis_angle_rotation, cardan_rate_matrix, cardan_rate_matrix_derivative, cardan_rotation,
};
use crate::model::{JointKind, MacroJoint};
use crate::signal::InputSample;
use crate::table::TableValue;

/// The most coordinates a joint has (the free joint).
pub const MAX_JOINT_DOFS: usize = 6;

/// 3 × `MAX_JOINT_DOFS`; only the joint's first `n` columns are used.
pub type JointColumns = SMatrix<f64, 3, MAX_JOINT_DOFS>;

/// The kinematic map of one joint at one state, all in the parent body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointMap {
    /// Child frame origin `p̄`.
    pub position: Vector3<f64>,
    /// Child frame rotation `Ā` (child to parent).
    pub rotation: Matrix3<f64>,
    /// `P̄ = ∂p̄/∂q`.
    pub position_partials: JointColumns,
    /// `Ω̄`: relative angular velocity per unit `q̇_k`.
    pub angular_partials: JointColumns,
    /// `∂p̄/∂δ` (zero without a rheonomic signal).
    pub position_signal_partial: Vector3<f64>,
    /// Relative angular velocity per unit `δ̇`.
    pub angular_signal_partial: Vector3<f64>,
    /// `dP̄/dt`.
    pub position_partials_rate: JointColumns,
    /// `dΩ̄/dt`.
    pub angular_partials_rate: JointColumns,
    /// `d/dt ∂p̄/∂δ`.
    pub position_signal_partial_rate: Vector3<f64>,
    /// `d/dt` of the angular velocity per unit `δ̇`.
    pub angular_signal_partial_rate: Vector3<f64>,
}

impl Default for JointMap {
    fn default() -> Self {
        JointMap {
            position: Vector3::zeros(),
            rotation: Matrix3::identity(),
            position_partials: JointColumns::zeros(),
            angular_partials: JointColumns::zeros(),
            position_signal_partial: Vector3::zeros(),
            angular_signal_partial: Vector3::zeros(),
            position_partials_rate: JointColumns::zeros(),
            angular_partials_rate: JointColumns::zeros(),
            position_signal_partial_rate: Vector3::zeros(),
            angular_signal_partial_rate: Vector3::zeros(),
        }
    }
}

/// Evaluates the kinematic map of a joint at coordinates `q`, rates `qd` (both of length
/// `kind.dofs()`) and, for a rheonomic macro-joint, its signal sample. Returns whether a table
/// clamped its arguments (the caller counts it). The model must have passed `Data::new`'s checks
/// (table dimensions).
pub fn joint_map(
    kind: &JointKind,
    q: &[f64],
    qd: &[f64],
    signal: Option<&InputSample>,
    map: &mut JointMap,
) -> bool {
    *map = JointMap::default();
    match kind {
        JointKind::Free => {
            // p̄ = (x, y, z), Ā = R(α, β, γ), P̄ = [I 0], Ω̄ = [0 G] (DESIGN §3 table, seed eq. 27).
            let theta = Vector3::new(q[3], q[4], q[5]);
            let theta_dot = Vector3::new(qd[3], qd[4], qd[5]);
            map.position = Vector3::new(q[0], q[1], q[2]);
            map.rotation = cardan_rotation(&theta);
            let g = cardan_rate_matrix(&theta);
            let g_dot = cardan_rate_matrix_derivative(&theta, &theta_dot);
            for k in 0..3 {
                map.position_partials[(k, k)] = 1.0;
            }
            map.angular_partials
                .fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&g);
            map.angular_partials_rate
                .fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&g_dot);
            false
        }
        JointKind::Revolute { origin, axis } => {
            // p̄ = p̄₀, Ā = Rot(ā, q), P̄ = 0, Ω̄ = ā: all rates vanish.
            map.position = *origin;
            map.rotation = axis_angle_rotation(axis, q[0]);
            map.angular_partials.set_column(0, axis);
            false
        }
        JointKind::Prismatic { origin, axis } => {
            // p̄ = p̄₀ + ā q, Ā = I, P̄ = ā, Ω̄ = 0.
            map.position = origin + axis * q[0];
            map.position_partials.set_column(0, axis);
            false
        }
        JointKind::Macro(m) => macro_joint_map(m, q, qd, signal, map),
    }
}

/// The macro-joint (seed §II-D, eqs. 24–29): the table gives `r̄(q, δ)` and the Cardan angles
/// `θ̄(q, δ)`; `P̄ = ∂r̄/∂q`, `Ω̄ = G(θ̄) ∂θ̄/∂q` (eq. 27), the `δ` column likewise, and the rates
/// from the table's analytic second derivatives:
/// `d/dt ∂r̄/∂x_i = Σ_m ∂²r̄/∂x_i∂x_m ẋ_m`,
/// `d/dt (G ∂θ̄/∂x_i) = Ġ ∂θ̄/∂x_i + G Σ_m ∂²θ̄/∂x_i∂x_m ẋ_m`, `Ġ = Σ ∂G/∂θ̄ θ̄̇`,
/// over the table variables `x = (q, δ)`.
fn macro_joint_map(
    m: &MacroJoint,
    q: &[f64],
    qd: &[f64],
    signal: Option<&InputSample>,
    map: &mut JointMap,
) -> bool {
    let n = m.dofs;
    // Table variables: the coordinates in order, then the signal.
    let mut x = [0.0; 2];
    let mut xd = [0.0; 2];
    x[..n].copy_from_slice(&q[..n]);
    xd[..n].copy_from_slice(&qd[..n]);
    let mut nvar = n;
    if let Some(s) = signal {
        x[n] = s.value;
        xd[n] = s.rate;
        nvar += 1;
    }
    let mut out = [TableValue::default(); 6];
    let clamped = m.table.eval(&x[..nvar], &mut out);

    let position = Vector3::new(out[0].value, out[1].value, out[2].value);
    let theta = Vector3::new(out[3].value, out[4].value, out[5].value);
    // ∂(·)/∂x_i and d/dt ∂(·)/∂x_i of the three outputs starting at `first`.
    let partial = |first: usize, i: usize| {
        Vector3::new(out[first].d[i], out[first + 1].d[i], out[first + 2].d[i])
    };
    let partial_rate = |first: usize, i: usize| {
        let mut v = Vector3::zeros();
        for (mm, rate) in xd.iter().enumerate().take(nvar) {
            v += Vector3::new(
                out[first].dd[i][mm],
                out[first + 1].dd[i][mm],
                out[first + 2].dd[i][mm],
            ) * *rate;
        }
        v
    };
    let mut theta_dot = Vector3::zeros();
    for (i, rate) in xd.iter().enumerate().take(nvar) {
        theta_dot += partial(3, i) * *rate;
    }
    let g = cardan_rate_matrix(&theta);
    let g_dot = cardan_rate_matrix_derivative(&theta, &theta_dot);

    map.position = position;
    map.rotation = cardan_rotation(&theta);
    for i in 0..nvar {
        let p = partial(0, i);
        let w = g * partial(3, i);
        let p_rate = partial_rate(0, i);
        let w_rate = g_dot * partial(3, i) + g * partial_rate(3, i);
        if i < n {
            map.position_partials.set_column(i, &p);
            map.angular_partials.set_column(i, &w);
            map.position_partials_rate.set_column(i, &p_rate);
            map.angular_partials_rate.set_column(i, &w_rate);
        } else {
            map.position_signal_partial = p;
            map.angular_signal_partial = w;
            map.position_signal_partial_rate = p_rate;
            map.angular_signal_partial_rate = w_rate;
        }
    }
    clamped
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::vee;

    /// Finite differences of p̄, Ā along q̇ check P̄, Ω̄ and their rates for the free joint.
    #[test]
    fn free_joint_partials_match_finite_differences() {
        let q = [0.1, -0.2, 0.3, 0.4, -0.6, 1.2];
        let qd = [0.5, 0.2, -0.1, 0.9, -0.4, 0.3];
        let mut map = JointMap::default();
        joint_map(&JointKind::Free, &q, &qd, None, &mut map);
        let h = 1e-6;
        let shifted = |s: f64| {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
            let mut m = JointMap::default();
            joint_map(&JointKind::Free, &qs, &qd, None, &mut m);
            m
        };
        let (mp, mm) = (shifted(h), shifted(-h));
        let v = (mp.position - mm.position) / (2.0 * h);
        let w = vee(&((mp.rotation - mm.rotation) / (2.0 * h) * map.rotation.transpose()));
        let qdv = nalgebra::SVector::<f64, 6>::from_column_slice(&qd);
        assert!((map.position_partials * qdv - v).norm() < 1e-9);
        assert!((map.angular_partials * qdv - w).norm() < 1e-9);
        let rate = (mp.angular_partials - mm.angular_partials) / (2.0 * h);
        assert!((map.angular_partials_rate - rate).norm() < 1e-8);
    }

    #[test]
    fn revolute_rotates_about_its_axis() {
        let axis = Vector3::new(0.0, 0.6, 0.8);
        let kind = JointKind::Revolute {
            origin: Vector3::new(1.0, 2.0, 3.0),
            axis,
        };
        let mut map = JointMap::default();
        joint_map(&kind, &[0.7], &[1.0], None, &mut map);
        assert!((map.rotation * axis - axis).norm() < 1e-15);
        assert_eq!(map.position, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(map.angular_partials.column(0).into_owned(), axis);
    }
}
