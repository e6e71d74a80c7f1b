//! The tyre element's projection on `Q`, `K`, `C` (the tyre force element; its contact
//! evaluation, which knows nothing of the coordinates, is `tyre_force`). Written once over the
//! scalar: the generic solver runs it with `f64`, the compiler traces it.

use super::{add_symmetric, Accumulator, Dependencies, Points, Tangent};
use crate::context::Context;
use crate::kinematics::JointKinematics;
use crate::model::{Model, TyreElement};
use crate::scalar::Scalar;
use crate::spatial::Vec3;

/// What the projection of a tyre element reads of its evaluation: force and moment (global)
/// applied at the contact point on the wheel, the contact axes and the tangent coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreResult<S> {
    pub force: Vec3<S>,
    pub moment: Vec3<S>,
    pub point: Vec3<S>,
    pub normal: Vec3<S>,
    pub x: Vec3<S>,
    pub y: Vec3<S>,
    pub kz: S,
    pub cz: S,
    pub cx: S,
    pub cy: S,
}

/// Reads the wheel's centre (the tyre's, at `offset`), its axes and velocity: both tangents on
/// the wheel's path; a centre on the spin axis sees nothing of the spin angle.
pub(super) fn dependencies(t: &TyreElement) -> Dependencies {
    Dependencies {
        coordinates: Vec::new(),
        coordinate_values: false,
        points: Points::On {
            body: t.wheel,
            point: t.offset,
        },
        stiffness: true,
        damping: true,
    }
}

/// The tyre element's generalised forces and tangents (`tyre_force`'s module comment), over the wheel's
/// path: `Q_k += J_k·F + W_k·M`, `J_k = s_k + w_k × r_P`, `W_k = w_k`; `K += k_z (n·J)(n·J)ᵀ`,
/// `C += c_z (n·J)(n·J)ᵀ + c_x (x·J)(x·J)ᵀ + c_y (y·J)(y·J)ᵀ`, symmetric rank-1 sums formed
/// on the entries with row ≤ column and mirrored. `path` is scratch (capacity nq).
#[allow(clippy::too_many_arguments)]
pub fn project_tyre<S: Scalar, C: Context<S>, A: Accumulator<S>>(
    model: &Model,
    ctx: &C,
    name: &str,
    wheel: usize,
    joints: &[JointKinematics<S>],
    e: &TyreResult<S>,
    path: &mut Vec<(usize, S, S, S)>,
    acc: &mut A,
) {
    // (coordinate, n·J, x·J, y·J) over the wheel's path
    path.clear();
    let mut current = Some(wheel);
    while let Some(b) = current {
        let j = model.parent_joint[b];
        let joint = &model.joints[j];
        for (k, c) in joint.coordinates().enumerate() {
            let col = joints[j].b[k];
            let w = col.bottom();
            let v = col.top().add(&w.cross(&e.point));
            let q = acc.force(c);
            *q += v.dot(&e.force) + w.dot(&e.moment);
            path.push((c, v.dot(&e.normal), v.dot(&e.x), v.dot(&e.y)));
        }
        current = joint.parent;
    }
    ctx.stage("tyre: K, C", name);
    // `k_z (nᵢ nⱼ)` is symmetric as it stands; `c_x xᵢ xⱼ` is `(c_x xᵢ) xⱼ`.
    for &(i, ni, xi, yi) in path.iter() {
        for &(j, nj, xj, yj) in path.iter() {
            if i > j {
                continue;
            }
            let nn = ni * nj;
            let k = e.kz * nn;
            if !k.is_zero() {
                add_symmetric(acc, Tangent::Stiffness, i, j, k);
            }
            let c = e.cz * nn + e.cx * xi * xj + e.cy * yi * yj;
            if !c.is_zero() {
                add_symmetric(acc, Tangent::Damping, i, j, c);
            }
        }
    }
}
