//! Backward pass of the semi-recursive formulation (DESIGN §3, seed eqs. 5–8): body mass
//! matrices `M̄` and force vectors `Q̄` in body coordinates, composites from the leaves to the
//! root, and the projection onto the joint coordinates, `M = RᵀM̄R`, `Q = Rᵀ(Q̄ − M̄Ṙq̇)`, without
//! forming `R`. Written once over the scalar ([`mass_matrix_and_inertial_forces`]): the generic
//! solver runs it with `f64`, the compiler traces it into the plan.

use crate::context::{Context, ModelValues};
use crate::data::Data;
use crate::joint::MAX_JOINT_DOFS;
use crate::kinematics::{BodyKinematics, JointKinematics};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Mat3, Mat6, Vec3, Vec6};

/// `M̄` of every body and `Q̄ − M̄ D` (seed eqs. 5–6), gravity `m γ` applied at the COM:
/// ```text
/// M̄ = [ m I , −m g̃ ; m g̃ , J − m g̃ g̃ ]
/// Q̄ = [ m γ − m ω × v_G ; g × (m γ − m ω × v_G) − ω × J ω ],  v_G = ṡ + ω × g
/// ```
/// `Q̄ − M̄ D` in one pass: with `D = [d_s; d_ω]` it is `[m a; g × (m a) − (ω × Jω + J d_ω)]`,
/// `a = (g × d_ω − d_s) + (γ − ω × v_G)`. Into `composite_mass`, `composite_force` (per body).
pub fn body_mass_and_forces<S: Scalar, C: Context<S>>(
    model: &Model,
    ctx: &C,
    bodies: &[BodyKinematics<S>],
    composite_mass: &mut [Mat6<S>],
    composite_force: &mut [Vec6<S>],
) {
    let gravity = Vec3([0, 1, 2].map(|k| ctx.gravity(k)));
    for (b, state) in bodies.iter().enumerate() {
        ctx.stage("mass: body blocks", &model.bodies[b].name);
        let m = ctx.mass(b);
        let g = state.com;
        let gt = Mat3::skew(&g);
        let j = state.inertia;
        let mb = Mat6::from_blocks(
            &Mat3::identity().scale(m),
            &gt.neg().scale(m),
            &gt.scale(m),
            &j.sub(&gt.mul(&gt).scale(m)),
        );
        ctx.stage("Q: body gravity, velocity terms", &model.bodies[b].name);
        let omega = state.angular_velocity();
        let v_g = state.velocity_at(&g);
        let (d_s, d_omega) = (
            state.bias_acceleration.top(),
            state.bias_acceleration.bottom(),
        );
        let a = g
            .cross(&d_omega)
            .sub(&d_s)
            .add(&gravity.sub(&omega.cross(&v_g)));
        let top = a.scale(m);
        let bottom = g
            .cross(&top)
            .sub(&omega.cross(&j.mul_vec(&omega)).add(&j.mul_vec(&d_omega)));
        composite_force[b] = Vec6::from_parts(&top, &bottom);
        composite_mass[b] = mb;
    }
}

/// Composites (leaves to root, seed eq. 7) `M̂_c = M̄_c + Σ M̂_children`,
/// `Q̂_c = Q̄_c − M̄_c D_c + Σ Q̂_children`, then (seed eq. 8) `Q_j = b_jᵀ Q̂_c(j)` into `forces`
/// and `M_jk = b_jᵀ M̂_c(k) b_k` for `j` an ancestor of, or equal to, `k`, given to
/// `set_mass(r, c, value)` once per entry with `r` a coordinate of `j`, `c` one of `k` (the
/// caller fills both `(r, c)` and `(c, r)`; every other entry is zero).
pub fn composite_and_project<S: Scalar, C: Context<S>>(
    model: &Model,
    ctx: &C,
    joints: &[JointKinematics<S>],
    composite_mass: &mut [Mat6<S>],
    composite_force: &mut [Vec6<S>],
    forces: &mut [S],
    mut set_mass: impl FnMut(usize, usize, S),
) {
    for &j in model.order.iter().rev() {
        let joint = &model.joints[j];
        if let Some(parent) = joint.parent {
            ctx.stage("composites", &joint.name);
            let (m_c, q_c) = (composite_mass[joint.child], composite_force[joint.child]);
            composite_mass[parent] = composite_mass[parent].add(&m_c);
            composite_force[parent] = composite_force[parent].add(&q_c);
        }
    }
    for &k in &model.order {
        let joint_k = &model.joints[k];
        let child = joint_k.child;
        let b_k = &joints[k].b;
        let rk = joint_k.coordinates();
        ctx.stage("Q: projection b·F", &joint_k.name);
        for (a, c) in rk.clone().enumerate() {
            forces[c] = b_k[a].dot(&composite_force[child]);
        }
        ctx.stage("mass: projection", &joint_k.name);
        // X = M̂_c(k) b_k; M_jk = b_jᵀ X for j = k and every ancestor joint of k.
        let mut x = [Vec6::zeros(); MAX_JOINT_DOFS];
        for (col, x) in b_k.iter().zip(x.iter_mut()).take(rk.len()) {
            *x = composite_mass[child].mul_vec(col);
        }
        let mut current = Some(k);
        while let Some(j) = current {
            let joint_j = &model.joints[j];
            for (a, r) in joint_j.coordinates().enumerate() {
                for (bb, c) in rk.clone().enumerate() {
                    set_mass(r, c, joints[j].b[a].dot(&x[bb]));
                }
            }
            current = joint_j.parent.map(|pb| model.parent_joint[pb]);
        }
    }
}

/// The backward pass of the generic solver (after the forward pass): `M` into `data.mass`
/// and the inertial part of `Q` (gravity, velocity terms) into `data.forces`, overwriting both.
pub(crate) fn backward_pass_f64(model: &Model, data: &mut Data) {
    let ctx = ModelValues::new(model, &[]);
    body_mass_and_forces(
        model,
        &ctx,
        &data.body_kinematics,
        &mut data.composite_mass,
        &mut data.composite_force,
    );
    data.mass.fill(0.0);
    let mass = &mut data.mass;
    composite_and_project(
        model,
        &ctx,
        &data.joint_kinematics,
        &mut data.composite_mass,
        &mut data.composite_force,
        data.forces.as_mut_slice(),
        |r, c, v| {
            mass[(r, c)] = v;
            mass[(c, r)] = v;
        },
    );
}
