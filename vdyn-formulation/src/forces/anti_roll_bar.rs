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

/// Rate and damping (tunable), then the lever arms and motion ratios of the two sides.
pub(super) fn constants(bar: &AntiRollBar, visit: &mut dyn FnMut(ElementConstant)) {
    visit(
        ElementConstant::fixed(
            STIFFNESS,
            bar.stiffness,
            "Torsional rate of the bar (N m/rad).",
        )
        .tunable("Torsional rate of the anti-roll bar", "", "N.m/rad"),
    );
    visit(
        ElementConstant::fixed(
            DAMPING,
            bar.damping,
            "Torsional damping of the bar (N m s/rad).",
        )
        .tunable("Torsional damping of the anti-roll bar", "", "N.m.s/rad"),
    );
    for (key, value) in LEVER_ARM.into_iter().zip(bar.lever_arms) {
        visit(ElementConstant::fixed(key, value, "Lever arm length (m)."));
    }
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
