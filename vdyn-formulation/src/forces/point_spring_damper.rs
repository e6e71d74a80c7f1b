//! The linear spring-damper between two body points (seed eqs. 19–21): tension
//! `F = k (s − s0) + c ṡ` along `u_AB`; `s_q = u_ABᵀ (J_B − J_A)` from the unit velocities of
//! the points (seed eqs. 20–21), `Q −= s_qᵀ F`, `K += s_qᵀ k s_q` (second derivatives of `s`
//! neglected, seed eq. 19), `C += s_qᵀ c s_q` (exact). Its potential ([`potential`], the energy
//! ledger's) is `½ k (s − s0)²`.

use super::{
    add_symmetric, point_state, Accumulator, Dependencies, ElementConstant, ForceWork, Points,
    Tangent, STIFFNESS,
};
use crate::context::{Context, ForceConstant};
use crate::error::SolverError;
use crate::kinematics::{point_jacobian, BodyKinematics, JointKinematics};
use crate::model::{BodyPoint, Model};
use crate::scalar::Scalar;
use crate::spatial::Vec3;

const DAMPING: ForceConstant = ForceConstant("damping");
const FREE_LENGTH: ForceConstant = ForceConstant("free_length");
/// The attachment points in their bodies' frames.
const POINT_A: [ForceConstant; 3] = [
    ForceConstant("a_x"),
    ForceConstant("a_y"),
    ForceConstant("a_z"),
];
const POINT_B: [ForceConstant; 3] = [
    ForceConstant("b_x"),
    ForceConstant("b_y"),
    ForceConstant("b_z"),
];

/// Stiffness, damping, free length, then the two attachment points.
pub(super) fn constants(
    a: &BodyPoint,
    b: &BodyPoint,
    stiffness: f64,
    damping: f64,
    free_length: f64,
    visit: &mut dyn FnMut(ElementConstant),
) {
    visit(
        ElementConstant::fixed(STIFFNESS, stiffness, "Stiffness (N/m).").tunable(
            "Stiffness of",
            "",
            "N/m",
        ),
    );
    visit(
        ElementConstant::fixed(DAMPING, damping, "Damping (N s/m).").tunable(
            "Damping of",
            "",
            "N s/m",
        ),
    );
    visit(ElementConstant::fixed(
        FREE_LENGTH,
        free_length,
        "Free length (m).",
    ));
    for (keys, point) in [(POINT_A, a), (POINT_B, b)] {
        for (key, x) in keys.into_iter().zip(point.point.iter()) {
            visit(ElementConstant::fixed(
                key,
                *x,
                "Attachment point in its body's frame (m).",
            ));
        }
    }
}

/// Reads the distance of its two points (and its rate): both tangents, on the coordinates
/// below the bodies' lowest common ancestor.
pub(super) fn dependencies(a: &BodyPoint, b: &BodyPoint) -> Dependencies {
    Dependencies {
        coordinates: Vec::new(),
        coordinate_values: false,
        points: Points::Between(a.body, b.body),
        stiffness: true,
        damping: true,
    }
}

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
    let k = ctx.force_constant(index, STIFFNESS);
    let c = ctx.force_constant(index, DAMPING);
    let s0 = ctx.force_constant(index, FREE_LENGTH);
    let la = Vec3(POINT_A.map(|key| ctx.force_constant(index, key)));
    let lb = Vec3(POINT_B.map(|key| ctx.force_constant(index, key)));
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

/// The spring's potential `½ k (s − s0)²` at the pose of `bodies` (the energy ledger's,
/// `energy::potential_energy`; `−∂V/∂q = −s_qᵀ k (s − s0)`, the stiffness part of `Q`).
pub fn potential<S: Scalar, C: Context<S>>(
    ctx: &C,
    index: usize,
    a: &BodyPoint,
    b: &BodyPoint,
    bodies: &[BodyKinematics<S>],
) -> S {
    let k = ctx.force_constant(index, STIFFNESS);
    let s0 = ctx.force_constant(index, FREE_LENGTH);
    let la = Vec3(POINT_A.map(|key| ctx.force_constant(index, key)));
    let lb = Vec3(POINT_B.map(|key| ctx.force_constant(index, key)));
    let (r_a, _) = point_state(bodies, a.body, &la);
    let (r_b, _) = point_state(bodies, b.body, &lb);
    let stretch = r_b.sub(&r_a).norm() - s0;
    k * stretch * stretch * 0.5
}
