//! The anti-roll bar: a torsion bar coupling two coordinates, the left and right suspension
//! travels of an axle (any two coordinates of a model).
//!
//! Each side's drop link moves its bar end by `m q` (motion ratio `m`: bar-end travel per unit
//! of the coordinate) on a lever arm of length `L` (m), turning that end by `m q / L` (small
//! angles); so side `s` turns its end by `r_s q_s`, `r_s = m_s / L_s`. The bar twists by
//!   `θ = r_l q_l − r_r q_r`
//! and resists with the torque `T = k θ + c θ̇` (`k`: torsional rate of the bar, N m/rad; `c`:
//! its damping, N m s/rad). Its virtual work `−T δθ` gives
//!   `Q_l = −r_l T`,  `Q_r = +r_r T`,
//! and, with `a = (r_l, −r_r)` on `(q_l, q_r)`, the exact tangents (the law is linear)
//!   `K = −∂Q/∂q = k a aᵀ`,  `C = −∂Q/∂q̇ = c a aᵀ`
//! (the cross terms `−k r_l r_r`, `−c r_l r_r` couple the sides). An equal lift of both sides
//! (`r_l q_l = r_r q_r`) does not twist the bar; an opposite lift `±x` of a symmetric bar
//! loads each side with `2 k r² x`; one side moved by `x`, the other held, gives `∓k r² x`.
//! Its potential ([`potential`], the energy ledger's) is `½ k θ²`, so `−∂V/∂q` is the
//! spring part of `Q` above.

use super::{add, Accumulator, Dependencies, ElementConstant, Points, Tangent, STIFFNESS};
use crate::context::{Context, ForceConstant};
use crate::model::{AntiRollBar, CoordinateId};
use crate::scalar::Scalar;

const DAMPING: ForceConstant = ForceConstant("damping");
/// Lever arm length, left then right.
const LEVER_ARM: [ForceConstant; 2] = [
    ForceConstant("lever_arm_left"),
    ForceConstant("lever_arm_right"),
];
/// Bar-end travel per unit coordinate, left then right.
const MOTION_RATIO: [ForceConstant; 2] = [
    ForceConstant("motion_ratio_left"),
    ForceConstant("motion_ratio_right"),
];

/// The constants both forms share: rate and damping (tunable), then the lever arms.
fn bar_constants(
    stiffness: f64,
    damping: f64,
    lever_arms: [f64; 2],
    visit: &mut dyn FnMut(ElementConstant),
) {
    visit(
        ElementConstant::fixed(STIFFNESS, stiffness, "Torsional rate of the bar (N m/rad).")
            .tunable("Torsional rate of the anti-roll bar", "", "N.m/rad"),
    );
    visit(
        ElementConstant::fixed(
            DAMPING,
            damping,
            "Torsional damping of the bar (N m s/rad).",
        )
        .tunable("Torsional damping of the anti-roll bar", "", "N.m.s/rad"),
    );
    for (key, value) in LEVER_ARM.into_iter().zip(lever_arms) {
        visit(ElementConstant::fixed(key, value, "Lever arm length (m)."));
    }
}

/// Rate and damping (tunable), then the lever arms and motion ratios of the two sides.
pub(super) fn constants(bar: &AntiRollBar, visit: &mut dyn FnMut(ElementConstant)) {
    bar_constants(bar.stiffness, bar.damping, bar.lever_arms, visit);
    for (key, value) in MOTION_RATIO.into_iter().zip(bar.motion_ratios) {
        visit(ElementConstant::fixed(
            key,
            value,
            "Bar-end travel per unit coordinate (motion ratio).",
        ));
    }
}

/// Reads the values and rates of its two coordinates: both tangents on them.
pub(super) fn dependencies(bar: &AntiRollBar) -> Dependencies {
    Dependencies {
        coordinates: bar.coordinates.to_vec(),
        coordinate_values: true,
        points: Points::None,
        stiffness: true,
        damping: true,
    }
}

/// Adds the bar `index` acting on `coordinates` (left, right) at `q, q̇` (module comment).
pub fn anti_roll_bar<S: Scalar, C: Context<S>, A: Accumulator<S>>(
    ctx: &C,
    index: usize,
    coordinates: [CoordinateId; 2],
    q: &[S],
    qd: &[S],
    acc: &mut A,
) {
    let k = ctx.force_constant(index, STIFFNESS);
    let c = ctx.force_constant(index, DAMPING);
    let a = twist_gradient(ctx, index);
    let [l, r] = coordinates;
    let twist = a[0] * q[l] + a[1] * q[r];
    let twist_rate = a[0] * qd[l] + a[1] * qd[r];
    let torque = k * twist + c * twist_rate;
    for (s, &i) in coordinates.iter().enumerate() {
        let e = acc.force(i);
        *e -= a[s] * torque;
        // k a aᵀ, c a aᵀ, every entry (right even if a hand-built model gave one coordinate
        // twice: then the two sides' entries add up)
        for (t, &j) in coordinates.iter().enumerate() {
            let aa = a[s] * a[t];
            add(acc, Tangent::Stiffness, i, j, k * aa);
            add(acc, Tangent::Damping, i, j, c * aa);
        }
    }
}

/// `a = (r_l, −r_r) = ∂θ/∂(q_l, q_r)`, `r = m / L` (module comment).
fn twist_gradient<S: Scalar, C: Context<S>>(ctx: &C, index: usize) -> [S; 2] {
    std::array::from_fn(|s| {
        let r =
            ctx.force_constant(index, MOTION_RATIO[s]) / ctx.force_constant(index, LEVER_ARM[s]);
        if s == 0 {
            r
        } else {
            -r
        }
    })
}

/// The bar's potential `½ k θ²`, `θ = r_l q_l − r_r q_r` (module comment): the energy ledger's
/// (`energy::potential_energy`).
pub fn potential<S: Scalar, C: Context<S>>(
    ctx: &C,
    index: usize,
    coordinates: [CoordinateId; 2],
    q: &[S],
) -> S {
    let k = ctx.force_constant(index, STIFFNESS);
    let a = twist_gradient(ctx, index);
    let twist = a[0] * q[coordinates[0]] + a[1] * q[coordinates[1]];
    k * twist * twist * 0.5
}

// --- The point form -------------------------------------------------------------------------
//
// A bar given by its geometry: mounted on a body (the chassis), each drop link attached at a
// point of a suspension body. Side `s` lifts its bar end by the height of its drop-link point
// over the mount's x-y plane, `d_s = e·(p_s − o)` (`e` the mount's z axis, `o` its origin, in
// global axes), turning the end by `d_s / L_s` on a lever arm `L_s`. The bar twists by
//   `θ = d_l / L_l − d_r / L_r`
// (untwisted when the two ends stand at the same height over the mount, lever-arm weighted:
// a mirror-symmetric vehicle at any symmetric pose) and resists with `T = k θ + c θ̇`, so
//   `Q_i = −T a_i`,  `a_i = ∂θ/∂q_i = (∂d_l/∂q_i)/L_l − (∂d_r/∂q_i)/L_r`,
//   `K = k a aᵀ`, `C = c a aᵀ`
// (the second derivatives of `d` neglected in `K`, as for the point spring, seed eq. 19).
// `∂d/∂q_i` is the motion ratio the coordinate form is given: the drop-link point's vertical
// travel relative to the mount per unit coordinate, here from the kinematics. It is
// `e·(J_p,i − J_m,i)` (`J_m` the velocity of the mount's point at `p`): zero for every
// coordinate at or above the mount (a rigid motion of both), `e·(b_top + b_bottom × p)` of the
// joint column for a coordinate on the path from the mount down to the drop-link body. On a
// coordinate with `d = d_0 + m q` (a prismatic travel, or a table linear in it) the two forms
// are the same element: `θ = (m_l q_l)/L_l − (m_r q_r)/L_r`.

use super::{add_symmetric, point_state, ForceWork};
use crate::kinematics::{BodyKinematics, JointKinematics};
use crate::model::{Model, PointAntiRollBar};
use crate::spatial::Vec3;

/// The drop-link points in their bodies' frames, left then right.
const POINT: [[ForceConstant; 3]; 2] = [
    [
        ForceConstant("point_left_x"),
        ForceConstant("point_left_y"),
        ForceConstant("point_left_z"),
    ],
    [
        ForceConstant("point_right_x"),
        ForceConstant("point_right_y"),
        ForceConstant("point_right_z"),
    ],
];

/// Rate and damping (tunable), the lever arms, then the drop-link points.
pub(super) fn point_constants(bar: &PointAntiRollBar, visit: &mut dyn FnMut(ElementConstant)) {
    bar_constants(bar.stiffness, bar.damping, bar.lever_arms, visit);
    for (keys, end) in POINT.iter().zip(&bar.ends) {
        for (key, x) in keys.iter().zip(end.point.iter()) {
            visit(ElementConstant::fixed(
                *key,
                *x,
                "Drop-link point in its body's frame (m).",
            ));
        }
    }
}

/// Reads the two drop-link points relative to the mount: the coordinates below the bodies'
/// lowest common ancestor (the mount or below), both tangents.
pub(super) fn point_dependencies(bar: &PointAntiRollBar) -> Dependencies {
    Dependencies {
        coordinates: Vec::new(),
        coordinate_values: false,
        points: Points::Between(bar.ends[0].body, bar.ends[1].body),
        stiffness: true,
        damping: true,
    }
}

/// Height `d` of side `s`'s drop-link point over the mount's x-y plane and its rate
/// (module comment).
fn end_height<S: Scalar, C: Context<S>>(
    ctx: &C,
    index: usize,
    bar: &PointAntiRollBar,
    s: usize,
    bodies: &[BodyKinematics<S>],
) -> (Vec3<S>, Vec3<S>, S, S) {
    let mount = &bodies[bar.mount];
    let e = mount.rotation.column(2);
    let local = Vec3(POINT[s].map(|key| ctx.force_constant(index, key)));
    let (p, v) = point_state(bodies, bar.ends[s].body, &local);
    let height = e.dot(&p.sub(&mount.position));
    let rate = e.dot(&v.sub(&mount.velocity_at(&p)));
    (e, p, height, rate)
}

/// Adds the point-form bar `index` (module comment, "The point form").
#[allow(clippy::too_many_arguments)]
pub fn point_anti_roll_bar<S: Scalar, C: Context<S>, A: Accumulator<S>>(
    model: &Model,
    ctx: &C,
    index: usize,
    bar: &PointAntiRollBar,
    bodies: &[BodyKinematics<S>],
    joints: &[JointKinematics<S>],
    work: &mut ForceWork<S>,
    acc: &mut A,
) {
    let k = ctx.force_constant(index, STIFFNESS);
    let c = ctx.force_constant(index, DAMPING);
    let a = &mut work.length_partials;
    a.fill(S::zero());
    let mut twist = S::zero();
    let mut twist_rate = S::zero();
    for (s, lever) in LEVER_ARM.into_iter().enumerate() {
        let sign = if s == 0 { S::one() } else { -S::one() };
        let per_lever = sign / ctx.force_constant(index, lever);
        let (e, p, height, rate) = end_height(ctx, index, bar, s, bodies);
        twist += height * per_lever;
        twist_rate += rate * per_lever;
        // ∂d/∂q on the path from the drop-link body up to the mount (module comment)
        let mut current = bar.ends[s].body;
        while let Some(b) = current {
            if b == bar.mount {
                break;
            }
            let j = model.parent_joint[b];
            let joint = &model.joints[j];
            for (kk, q) in joint.coordinates().enumerate() {
                let col = joints[j].b[kk];
                a[q] += e.dot(&col.top().add(&col.bottom().cross(&p))) * per_lever;
            }
            current = joint.parent;
        }
    }
    let torque = k * twist + c * twist_rate;
    let nq = model.nq();
    for i in 0..nq {
        let ai = a[i];
        if ai.is_zero() {
            continue;
        }
        let e = acc.force(i);
        *e -= ai * torque;
        for (j, &aj) in a.iter().enumerate().skip(i) {
            if aj.is_zero() {
                continue;
            }
            add_symmetric(acc, Tangent::Stiffness, i, j, ai * k * aj);
            add_symmetric(acc, Tangent::Damping, i, j, ai * c * aj);
        }
    }
}

/// The point-form bar's potential `½ k θ²` (the energy ledger's).
pub fn point_potential<S: Scalar, C: Context<S>>(
    ctx: &C,
    index: usize,
    bar: &PointAntiRollBar,
    bodies: &[BodyKinematics<S>],
) -> S {
    let k = ctx.force_constant(index, STIFFNESS);
    let mut twist = S::zero();
    for (s, lever) in LEVER_ARM.into_iter().enumerate() {
        let sign = if s == 0 { S::one() } else { -S::one() };
        let (_, _, height, _) = end_height(ctx, index, bar, s, bodies);
        twist += height * sign / ctx.force_constant(index, lever);
    }
    k * twist * twist * 0.5
}
