//! Aerodynamic drag at a body point in still air: `F = −½ ρ cd A |v| v`; `Q += J_Pᵀ F`,
//! `C = −∂Q/∂q̇ = J_Pᵀ ½ρ cd A (|v| I + v vᵀ/|v|) J_P` (exact, zero at standstill); `K` is
//! neglected (seed eqs. 20, 22).

use super::{add_symmetric, Accumulator, ForceWork, Tangent};
use crate::context::{Context, ForceConstant};
use crate::kinematics::{point_jacobian, BodyKinematics, JointKinematics};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::Vec3;

#[allow(clippy::too_many_arguments)]
pub fn aero<S: Scalar, C: Context<S>, A: Accumulator<S>>(
    model: &Model,
    ctx: &C,
    index: usize,
    body: usize,
    bodies: &[BodyKinematics<S>],
    joints: &[JointKinematics<S>],
    work: &mut ForceWork<S>,
    acc: &mut A,
) {
    let constant = |c| ctx.force_constant(index, c);
    let h = S::constant(0.5)
        * constant(ForceConstant::AirDensity)
        * constant(ForceConstant::DragCoefficient)
        * constant(ForceConstant::FrontalArea);
    let local = Vec3([0, 1, 2].map(|k| constant(ForceConstant::AeroPoint(k))));
    let state = &bodies[body];
    let r = state.point_position(&local);
    let v = state.velocity_at(&r);
    let speed = v.norm();
    let f = v.neg().scale(h * speed);
    // dF/dv = ½ρcdA (|v| I + v vᵀ/|v|), zero at standstill.
    let dfdv: [[S; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let diag = if i == j { speed } else { S::zero() };
            let value = (diag + v.0[i] * v.0[j] / speed) * h;
            speed.select_positive(value, S::zero())
        })
    });
    point_jacobian(model, joints, Some(body), &r, &mut work.jacobian_a);
    ctx.stage("force element K, C", &model.forces[index].name);
    let jac = &work.jacobian_a;
    for (i, ji) in jac.iter().enumerate() {
        if ji.is_zero() {
            continue;
        }
        let e = acc.force(i);
        *e += ji.dot(&f);
        let row: [S; 3] = std::array::from_fn(|c| {
            ji.0[0] * dfdv[0][c] + ji.0[1] * dfdv[1][c] + ji.0[2] * dfdv[2][c]
        });
        // Jᵀ (dF/dv) J is symmetric: the upper triangle, mirrored
        for (j, jj) in jac.iter().enumerate().skip(i) {
            let v = row[0] * jj.0[0] + row[1] * jj.0[1] + row[2] * jj.0[2];
            if !v.is_zero() {
                add_symmetric(acc, Tangent::Damping, i, j, v);
            }
        }
    }
}
