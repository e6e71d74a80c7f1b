//! The linear spring-damper between two body points (seed eqs. 19–21): tension
//! `F = k (s − s0) + c ṡ` along `u_AB`; `s_q = u_ABᵀ (J_B − J_A)` from the unit velocities of
//! the points (seed eqs. 20–21), `Q −= s_qᵀ F`, `K += s_qᵀ k s_q` (second derivatives of `s`
//! neglected, seed eq. 19), `C += s_qᵀ c s_q` (exact).

use super::{add_symmetric, point_state, Accumulator, ForceWork, Tangent};
use crate::context::{Context, ForceConstant};
use crate::error::SolverError;
use crate::kinematics::{point_jacobian, BodyKinematics, JointKinematics};
use crate::model::{BodyPoint, Model};
use crate::scalar::Scalar;
use crate::spatial::Vec3;

#[allow(clippy::too_many_arguments)]
pub fn point_spring_damper<S: Scalar, C: Context<S>, A: Accumulator<S>>(
    model: &Model,
    ctx: &C,
    index: usize,
    a: &BodyPoint,
    b: &BodyPoint,
    bodies: &[BodyKinematics<S>],
    joints: &[JointKinematics<S>],
    work: &mut ForceWork<S>,
    acc: &mut A,
) -> Result<(), SolverError> {
    let k = ctx.force_constant(index, ForceConstant::Stiffness);
    let c = ctx.force_constant(index, ForceConstant::Damping);
    let s0 = ctx.force_constant(index, ForceConstant::FreeLength);
    let la = Vec3([0, 1, 2].map(|i| ctx.force_constant(index, ForceConstant::PointA(i))));
    let lb = Vec3([0, 1, 2].map(|i| ctx.force_constant(index, ForceConstant::PointB(i))));
    let (r_a, v_a) = point_state(bodies, a.body, &la);
    let (r_b, v_b) = point_state(bodies, b.body, &lb);
    let d = r_b.sub(&r_a);
    let s = d.norm();
    // A length known now (f64, or structurally constant when traced) must define a line of
    // action; a traced length that varies reaches the generated step's non-finite check.
    if let Some(length) = s.as_constant() {
        if length.is_nan() || length <= 1e-12 {
            return Err(SolverError::Degenerate {
                element: model.forces[index].name.clone(),
                reason: format!(
                    "its two points coincide (length {length:e}): the line of action is undefined"
                ),
            });
        }
    }
    let u = Vec3(d.0.map(|x| x / s));
    let s_dot = u.dot(&v_b.sub(&v_a));
    let tension = k * (s - s0) + c * s_dot;
    point_jacobian(model, joints, a.body, &r_a, &mut work.jacobian_a);
    point_jacobian(model, joints, b.body, &r_b, &mut work.jacobian_b);
    let nq = model.nq();
    for i in 0..nq {
        work.length_partials[i] = u.dot(&work.jacobian_b[i].sub(&work.jacobian_a[i]));
    }
    let sq = &work.length_partials;
    for i in 0..nq {
        let si = sq[i];
        if si.is_zero() {
            continue;
        }
        ctx.stage("force element K, C", &model.forces[index].name);
        let e = acc.force(i);
        *e -= si * tension;
        // k s sᵀ, c s sᵀ: the upper triangle, mirrored
        for (j, &sj) in sq.iter().enumerate().skip(i) {
            if sj.is_zero() {
                continue;
            }
            add_symmetric(acc, Tangent::Stiffness, i, j, si * k * sj);
            add_symmetric(acc, Tangent::Damping, i, j, si * c * sj);
        }
    }
    Ok(())
}
