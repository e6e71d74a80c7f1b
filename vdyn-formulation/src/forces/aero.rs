//! Aerodynamic drag at a body point in still air: `F = −½ ρ cd A |v| v`; `Q += J_Pᵀ F`,
//! `C = −∂Q/∂q̇ = J_Pᵀ ½ρ cd A (|v| I + v vᵀ/|v|) J_P` (exact, zero at standstill); `K` is
//! neglected (seed eqs. 20, 22).

use nalgebra::Vector3;

use super::{
    add_symmetric, Accumulator, Dependencies, ElementConstant, ForceWork, Points, Tangent,
};
use crate::context::{Context, ForceConstant};
use crate::kinematics::{point_jacobian, BodyKinematics, JointKinematics};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::Vec3;

const DRAG_COEFFICIENT: ForceConstant = ForceConstant("cd");
const FRONTAL_AREA: ForceConstant = ForceConstant("area");
const AIR_DENSITY: ForceConstant = ForceConstant("air_density");
/// The point of action in the body frame.
const POINT: [ForceConstant; 3] = [
    ForceConstant("point_x"),
    ForceConstant("point_y"),
    ForceConstant("point_z"),
];

pub(super) fn constants(
    point: &Vector3<f64>,
    cd: f64,
    area: f64,
    air_density: f64,
    visit: &mut dyn FnMut(ElementConstant),
) {
    visit(ElementConstant::fixed(
        DRAG_COEFFICIENT,
        cd,
        "Drag coefficient.",
    ));
    visit(ElementConstant::fixed(
        FRONTAL_AREA,
        area,
        "Frontal area (m²).",
    ));
    visit(ElementConstant::fixed(
        AIR_DENSITY,
        air_density,
        "Air density (kg/m³).",
    ));
    for (key, x) in POINT.into_iter().zip(point.iter()) {
        visit(ElementConstant::fixed(
            key,
            *x,
            "Point of action, body frame (m).",
        ));
    }
}

/// Reads the velocity of its point (so, through the pose, its position too): both tangents
/// on the body's path.
pub(super) fn dependencies(body: usize, point: &Vector3<f64>) -> Dependencies {
    Dependencies {
        coordinates: Vec::new(),
        coordinate_values: false,
        points: Points::On {
            body,
            point: *point,
        },
        stiffness: true,
        damping: true,
    }
}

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
        * constant(AIR_DENSITY)
        * constant(DRAG_COEFFICIENT)
        * constant(FRONTAL_AREA);
    let local = Vec3(POINT.map(constant));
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
