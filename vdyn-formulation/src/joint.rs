//! Joints as kinematic maps (DESIGN §3; seed eqs. 3–4 give the velocity and acceleration
//! transfer `b`, `ḃ` the maps feed, eq. 27 the Cardan rate matrix): every joint kind supplies
//! the child frame in the parent frame, `p̄(q, δ)` and `Ā(q, δ)`, the partial velocities
//! `P̄ = ∂p̄/∂q` and `Ω̄` (relative angular velocity per unit `q̇`, parent frame), their
//! rheonomic counterparts per unit `δ̇`, and the time derivatives of all of these (for `ḃ`,
//! `ė`). The kinematics pass then treats every kind alike.
//!
//! Written once over the scalar: the generic solver runs it with `f64`, the compiler with its
//! traced scalar (joint kinds and axes are structure: the traced rotation of a revolute joint
//! folds its constant `ã`, `ã²`).

use crate::context::{Context, TableOutputs};
use crate::model::JointKind;
use crate::scalar::Scalar;
use crate::signal::Sample;
use crate::spatial::{skew, Mat3, Vec3};

/// The most coordinates a joint has (the free joint).
pub const MAX_JOINT_DOFS: usize = 6;

/// The kinematic map of one joint at one state, all in the parent body's frame. Of the
/// column arrays only the joint's first `n` columns are used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointMap<S> {
    /// Child frame origin `p̄`.
    pub position: Vec3<S>,
    /// Child frame rotation `Ā` (child to parent).
    pub rotation: Mat3<S>,
    /// `P̄ = ∂p̄/∂q`.
    pub position_partials: [Vec3<S>; MAX_JOINT_DOFS],
    /// `Ω̄`: relative angular velocity per unit `q̇_k`.
    pub angular_partials: [Vec3<S>; MAX_JOINT_DOFS],
    /// `dP̄/dt`.
    pub position_partials_rate: [Vec3<S>; MAX_JOINT_DOFS],
    /// `dΩ̄/dt`.
    pub angular_partials_rate: [Vec3<S>; MAX_JOINT_DOFS],
    /// `∂p̄/∂δ` (zero without a rheonomic signal).
    pub position_signal_partial: Vec3<S>,
    /// Relative angular velocity per unit `δ̇`.
    pub angular_signal_partial: Vec3<S>,
    /// `d/dt ∂p̄/∂δ`.
    pub position_signal_partial_rate: Vec3<S>,
    /// `d/dt` of the angular velocity per unit `δ̇`.
    pub angular_signal_partial_rate: Vec3<S>,
}

impl<S: Scalar> JointMap<S> {
    /// The identity map with zero partials.
    pub fn new() -> JointMap<S> {
        let zeros = Vec3::zeros();
        JointMap {
            position: zeros,
            rotation: Mat3::identity(),
            position_partials: [zeros; MAX_JOINT_DOFS],
            angular_partials: [zeros; MAX_JOINT_DOFS],
            position_partials_rate: [zeros; MAX_JOINT_DOFS],
            angular_partials_rate: [zeros; MAX_JOINT_DOFS],
            position_signal_partial: zeros,
            angular_signal_partial: zeros,
            position_signal_partial_rate: zeros,
            angular_signal_partial_rate: zeros,
        }
    }
}

impl Default for JointMap<f64> {
    fn default() -> Self {
        JointMap::new()
    }
}

pub fn rot_x<S: Scalar>(a: S) -> Mat3<S> {
    let (s, c) = (a.sin(), a.cos());
    let (z, o) = (S::zero(), S::one());
    Mat3::from_rows([[o, z, z], [z, c, -s], [z, s, c]])
}

pub fn rot_y<S: Scalar>(a: S) -> Mat3<S> {
    let (s, c) = (a.sin(), a.cos());
    let (z, o) = (S::zero(), S::one());
    Mat3::from_rows([[c, z, s], [z, o, z], [-s, z, c]])
}

pub fn rot_z<S: Scalar>(a: S) -> Mat3<S> {
    let (s, c) = (a.sin(), a.cos());
    let (z, o) = (S::zero(), S::one());
    Mat3::from_rows([[c, -s, z], [s, c, z], [z, z, o]])
}

/// Cardan x-y-z rotation `R(θ) = Rx(α) Ry(β) Rz(γ)`, `θ = (α, β, γ)` (DESIGN §3).
pub fn cardan_rotation<S: Scalar>(theta: &Vec3<S>) -> Mat3<S> {
    rot_x(theta.0[0])
        .mul(&rot_y(theta.0[1]))
        .mul(&rot_z(theta.0[2]))
}

/// Rotation by `angle` about the unit `axis` (Rodrigues: `I + sin q ã + (1 − cos q) ã²`). The
/// axis is structure: `ã`, `ã²` are constants.
pub fn axis_angle_rotation<S: Scalar>(axis: &nalgebra::Vector3<f64>, angle: S) -> Mat3<S> {
    let a = skew(axis);
    let (am, a2m) = (Mat3::from_f64(&a), Mat3::from_f64(&(a * a)));
    let (s, c) = (angle.sin(), angle.cos());
    Mat3::identity()
        .add(&am.scale(s))
        .add(&a2m.scale(S::one() - c))
}

/// Rate matrix of the Cardan x-y-z angles, seed eq. 27: `ω̄ = G(θ) θ̇` with
/// `G = [[1, 0, sβ], [0, cα, −sα cβ], [0, sα, cα cβ]]`.
pub fn cardan_rate_matrix<S: Scalar>(theta: &Vec3<S>) -> Mat3<S> {
    let (sa, ca) = (theta.0[0].sin(), theta.0[0].cos());
    let (sb, cb) = (theta.0[1].sin(), theta.0[1].cos());
    let (z, o) = (S::zero(), S::one());
    Mat3::from_rows([[o, z, sb], [z, ca, -sa * cb], [z, sa, ca * cb]])
}

/// `dG/dt = Σ_i ∂G/∂θ_i θ̇_i` for the rate matrix of seed eq. 27.
pub fn cardan_rate_matrix_derivative<S: Scalar>(theta: &Vec3<S>, theta_dot: &Vec3<S>) -> Mat3<S> {
    let (sa, ca) = (theta.0[0].sin(), theta.0[0].cos());
    let (sb, cb) = (theta.0[1].sin(), theta.0[1].cos());
    let (ad, bd) = (theta_dot.0[0], theta_dot.0[1]);
    let z = S::zero();
    Mat3::from_rows([
        [z, z, cb * bd],
        [z, -sa * ad, -ca * cb * ad + sa * sb * bd],
        [z, ca * ad, -sa * cb * ad - ca * sb * bd],
    ])
}

/// The kinematic map of joint `joint` (of kind `kind`) at coordinates `q`, rates `qd` (both
/// of length `kind.dofs()`) and, for a rheonomic macro-joint, its signal sample. The model
/// must have passed `Data::new`'s checks (table dimensions).
pub fn joint_map<S: Scalar, C: Context<S>>(
    ctx: &C,
    kind: &JointKind,
    joint: usize,
    q: &[S],
    qd: &[S],
    signal: Option<Sample<S>>,
) -> JointMap<S> {
    let mut map = JointMap::new();
    match kind {
        JointKind::Free => {
            // p̄ = (x, y, z), Ā = R(α, β, γ), P̄ = [I 0], Ω̄ = [0 G] (DESIGN §3 table, seed eq. 27).
            let theta = Vec3([q[3], q[4], q[5]]);
            let theta_dot = Vec3([qd[3], qd[4], qd[5]]);
            map.position = Vec3([q[0], q[1], q[2]]);
            map.rotation = cardan_rotation(&theta);
            let g = cardan_rate_matrix(&theta);
            let g_dot = cardan_rate_matrix_derivative(&theta, &theta_dot);
            for k in 0..3 {
                let mut e = Vec3::zeros();
                e.0[k] = S::one();
                map.position_partials[k] = e;
                map.angular_partials[3 + k] = g.column(k);
                map.angular_partials_rate[3 + k] = g_dot.column(k);
            }
        }
        JointKind::Revolute { axis, .. } => {
            // p̄ = p̄₀, Ā = Rot(ā, q), P̄ = 0, Ω̄ = ā: all rates vanish.
            let origin = Vec3([0, 1, 2].map(|k| ctx.joint_origin(joint, k)));
            map.position = origin;
            map.rotation = axis_angle_rotation(axis, q[0]);
            map.angular_partials[0] = Vec3::from_f64(axis);
        }
        JointKind::Prismatic { axis, .. } => {
            // p̄ = p̄₀ + ā q, Ā = I, P̄ = ā, Ω̄ = 0.
            let origin = Vec3([0, 1, 2].map(|k| ctx.joint_origin(joint, k)));
            let axis = Vec3::from_f64(axis);
            map.position = origin.add(&axis.scale(q[0]));
            map.position_partials[0] = axis;
        }
        JointKind::Macro(m) => macro_joint_map(ctx, m.dofs, joint, q, qd, signal, &mut map),
    }
    map
}

/// The macro-joint (seed §II-D, eqs. 24–29): the table gives `r̄(q, δ)` and the Cardan angles
/// `θ̄(q, δ)`; `P̄ = ∂r̄/∂q`, `Ω̄ = G(θ̄) ∂θ̄/∂q` (eq. 27), the `δ` column likewise, and the rates
/// from the table's analytic second derivatives:
/// `d/dt ∂r̄/∂x_i = Σ_m ∂²r̄/∂x_i∂x_m ẋ_m`,
/// `d/dt (G ∂θ̄/∂x_i) = Ġ ∂θ̄/∂x_i + G Σ_m ∂²θ̄/∂x_i∂x_m ẋ_m`, `Ġ = Σ ∂G/∂θ̄ θ̄̇`,
/// over the table variables `x = (q, δ)`.
fn macro_joint_map<S: Scalar, C: Context<S>>(
    ctx: &C,
    n: usize,
    joint: usize,
    q: &[S],
    qd: &[S],
    signal: Option<Sample<S>>,
    map: &mut JointMap<S>,
) {
    // Table variables: the coordinates in order, then the signal.
    let mut x = [q[0]; 2];
    let mut xd = [qd[0]; 2];
    if n > 1 {
        x[1] = q[1];
        xd[1] = qd[1];
    }
    let mut nvar = n.min(2);
    if let Some(s) = signal {
        x[nvar] = s.value;
        xd[nvar] = s.rate;
        nvar += 1;
    }
    let (x, xd) = (&x[..nvar], &xd[..nvar]);
    let out = ctx.joint_table(joint, x);
    let position = Vec3([0, 1, 2].map(|k| out.value(k)));
    let theta = Vec3([3, 4, 5].map(|k| out.value(k)));
    // ∂(·)/∂x_i and d/dt ∂(·)/∂x_i of the three outputs starting at `first`.
    let partial = |first: usize, i: usize| Vec3([0, 1, 2].map(|r| out.d(first + r, i)));
    let partial_rate = |first: usize, i: usize| {
        let mut v = Vec3::zeros();
        for (mm, rate) in xd.iter().enumerate() {
            v = v.add(&Vec3([0, 1, 2].map(|r| out.dd(first + r, i, mm))).scale(*rate));
        }
        v
    };
    let mut theta_dot = Vec3::zeros();
    for (i, rate) in xd.iter().enumerate() {
        theta_dot = theta_dot.add(&partial(3, i).scale(*rate));
    }
    let g = cardan_rate_matrix(&theta);
    let g_dot = cardan_rate_matrix_derivative(&theta, &theta_dot);
    map.position = position;
    map.rotation = cardan_rotation(&theta);
    for i in 0..nvar {
        let pp = partial(0, i);
        let w = g.mul_vec(&partial(3, i));
        let p_rate = partial_rate(0, i);
        let w_rate = g_dot
            .mul_vec(&partial(3, i))
            .add(&g.mul_vec(&partial_rate(3, i)));
        if i < n {
            map.position_partials[i] = pp;
            map.angular_partials[i] = w;
            map.position_partials_rate[i] = p_rate;
            map.angular_partials_rate[i] = w_rate;
        } else {
            map.position_signal_partial = pp;
            map.angular_signal_partial = w;
            map.position_signal_partial_rate = p_rate;
            map.angular_signal_partial_rate = w_rate;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::vee;
    use nalgebra::Vector3;

    /// A context with one joint origin and no other numbers (the kinds tested here read none).
    struct Origin(Vector3<f64>);

    impl Context<f64> for Origin {
        type Table = [crate::table::TableValue; 6];
        fn input(&self, _: usize, _: u8) -> f64 {
            unreachable!()
        }
        fn gravity(&self, _: usize) -> f64 {
            unreachable!()
        }
        fn mass(&self, _: usize) -> f64 {
            unreachable!()
        }
        fn com(&self, _: usize, _: usize) -> f64 {
            unreachable!()
        }
        fn inertia(&self, _: usize, _: usize, _: usize) -> f64 {
            unreachable!()
        }
        fn joint_origin(&self, _: usize, k: usize) -> f64 {
            self.0[k]
        }
        fn signal_gain(&self, _: usize) -> f64 {
            unreachable!()
        }
        fn force_constant(&self, _: usize, _: crate::context::ForceConstant) -> f64 {
            unreachable!()
        }
        fn joint_table(&self, _: usize, _: &[f64]) -> Self::Table {
            unreachable!()
        }
        fn signal_table(&self, _: usize, _: f64) -> Self::Table {
            unreachable!()
        }
        fn force_table(&self, _: usize, _: f64) -> Self::Table {
            unreachable!()
        }
    }

    fn map_of(kind: &JointKind, q: &[f64], qd: &[f64]) -> JointMap<f64> {
        let origin = match kind {
            JointKind::Revolute { origin, .. } | JointKind::Prismatic { origin, .. } => *origin,
            _ => Vector3::zeros(),
        };
        joint_map(&Origin(origin), kind, 0, q, qd, None)
    }

    /// `Σ_k columns[k] qd[k]`.
    fn times(columns: &[Vec3<f64>; MAX_JOINT_DOFS], qd: &[f64]) -> Vector3<f64> {
        columns
            .iter()
            .zip(qd)
            .map(|(c, r)| c.to_nalgebra() * *r)
            .sum()
    }

    /// Finite differences of p̄, Ā along q̇ check P̄, Ω̄ and their rates for the free joint.
    #[test]
    fn free_joint_partials_match_finite_differences() {
        let q = [0.1, -0.2, 0.3, 0.4, -0.6, 1.2];
        let qd = [0.5, 0.2, -0.1, 0.9, -0.4, 0.3];
        let map = map_of(&JointKind::Free, &q, &qd);
        let h = 1e-6;
        let shifted = |s: f64| {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
            map_of(&JointKind::Free, &qs, &qd)
        };
        let (mp, mm) = (shifted(h), shifted(-h));
        let v = (mp.position.to_nalgebra() - mm.position.to_nalgebra()) / (2.0 * h);
        let w = vee(
            &((mp.rotation.to_nalgebra() - mm.rotation.to_nalgebra()) / (2.0 * h)
                * map.rotation.to_nalgebra().transpose()),
        );
        assert!((times(&map.position_partials, &qd) - v).norm() < 1e-9);
        assert!((times(&map.angular_partials, &qd) - w).norm() < 1e-9);
        let mut rate_error = 0.0_f64;
        for k in 0..MAX_JOINT_DOFS {
            let rate = (mp.angular_partials[k].to_nalgebra()
                - mm.angular_partials[k].to_nalgebra())
                / (2.0 * h);
            rate_error += (map.angular_partials_rate[k].to_nalgebra() - rate).norm_squared();
        }
        assert!(rate_error.sqrt() < 1e-8);
    }

    #[test]
    fn revolute_rotates_about_its_axis() {
        let axis = Vector3::new(0.0, 0.6, 0.8);
        let origin = Vector3::new(1.0, 2.0, 3.0);
        let kind = JointKind::Revolute { origin, axis };
        let map = map_of(&kind, &[0.7], &[1.0]);
        assert!((map.rotation.to_nalgebra() * axis - axis).norm() < 1e-15);
        assert_eq!(map.position.to_nalgebra(), origin);
        assert_eq!(map.angular_partials[0].to_nalgebra(), axis);
    }
}
