//! Backward pass of the semi-recursive formulation (DESIGN §3, seed eqs. 5–8): body mass
//! matrices `M̄` and force vectors `Q̄` in body coordinates, composites from the leaves to the
//! root, and the projection onto the joint coordinates, `M = RᵀM̄R`, `Q = Rᵀ(Q̄ − M̄Ṙq̇)`, without
//! forming `R`.

use nalgebra::{Matrix3, Matrix6, Vector6};

use crate::data::Data;
use crate::math::skew;
use crate::model::Model;

/// `M̄` and `Q̄` of every body (DESIGN §3), gravity `m g` applied at the COM:
/// ```text
/// M̄ = [ m I , −m g̃ ; m g̃ , J − m g̃ g̃ ]
/// Q̄ = [ f − m ω × v_G ; n_O − g × (m ω × v_G) − ω × J ω ],  v_G = ṡ + ω × g
/// ```
pub(crate) fn body_mass_and_forces(model: &Model, data: &mut Data) {
    for (body, state) in model.bodies.iter().zip(data.bodies.iter_mut()) {
        let m = body.mass;
        let g = state.com;
        let gt = skew(&g);
        let j = state.inertia;
        let mut mb = Matrix6::zeros();
        mb.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        mb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-gt * m));
        mb.fixed_view_mut::<3, 3>(3, 0).copy_from(&(gt * m));
        mb.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(j - gt * gt * m));
        state.mass_matrix = mb;

        let omega = state.angular_velocity();
        let v_g = state.velocity_at(&g);
        let f = model.gravity * m; // gravity at the COM
        let n_o = g.cross(&f);
        let centripetal = omega.cross(&v_g) * m;
        let top = f - centripetal;
        let bottom = n_o - g.cross(&centripetal) - omega.cross(&(j * omega));
        state.force = Vector6::from_iterator(top.iter().chain(bottom.iter()).copied());
    }
}

/// Composites (leaves to root) `M̂_c = M̄_c + Σ M̂_children`, `Q̂_c = Q̄_c − M̄_c D_c + Σ Q̂_children`,
/// then `Q_j = b_jᵀ Q̂_c(j)` and `M_jk = b_jᵀ M̂_c(k) b_k` for `j` an ancestor of, or equal to,
/// `k` (symmetric fill, zero elsewhere). Overwrites `data.mass` and `data.forces`.
pub(crate) fn composite_and_project(model: &Model, data: &mut Data) {
    for state in data.bodies.iter_mut() {
        state.composite_mass = state.mass_matrix;
        state.composite_force = state.force - state.mass_matrix * state.bias_acceleration;
    }
    for &j in model.order.iter().rev() {
        let joint = &model.joints[j];
        if let Some(p) = joint.parent {
            let (m_c, q_c) = {
                let c = &data.bodies[joint.child];
                (c.composite_mass, c.composite_force)
            };
            data.bodies[p].composite_mass += m_c;
            data.bodies[p].composite_force += q_c;
        }
    }
    data.mass.fill(0.0);
    for &k in &model.order {
        let joint_k = &model.joints[k];
        let child = &data.bodies[joint_k.child];
        let b_k = &data.joints[k].b;
        let rk = joint_k.coordinates();
        // Q_k = b_kᵀ Q̂_c(k)
        let qk = b_k.transpose() * child.composite_force;
        for (a, c) in rk.clone().enumerate() {
            data.forces[c] = qk[a];
        }
        // X = M̂_c(k) b_k; M_jk = b_jᵀ X for j = k and every ancestor joint of k.
        let x = child.composite_mass * b_k;
        let mut current = Some(k);
        while let Some(j) = current {
            let joint_j = &model.joints[j];
            let block = data.joints[j].b.transpose() * x;
            for (a, r) in joint_j.coordinates().enumerate() {
                for (bb, c) in rk.clone().enumerate() {
                    data.mass[(r, c)] = block[(a, bb)];
                    data.mass[(c, r)] = block[(a, bb)];
                }
            }
            current = joint_j.parent.map(|p| model.parent_joint[p]);
        }
    }
}
