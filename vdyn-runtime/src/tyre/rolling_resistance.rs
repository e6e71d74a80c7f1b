//! Rolling resistance moment My: Besselink et al. 2010 eq. A48 (Fz0 prefactor, minus sign in
//! ISO-W); MF 5.2: -R0·Fz·LMY·(QSY1 + QSY2 Fx/Fz0 + QSY3|Vx/V0| + QSY4 (Vx/V0)^4).
//! Plus the reference's low-speed / reversing treatment around kappa = -1.

use super::params::TyreParams;
use crate::scalar::Scalar;
use std::f64::consts::FRAC_PI_2;

/// `fz` unclipped load, `kappa` unclipped slip, `gamma` clipped inclination, `vx` forward
/// speed, `p` pressure, `fx` combined longitudinal force.
pub fn rolling_resistance_moment<S: Scalar>(
    p: &TyreParams<S>,
    fz: S,
    kappa: S,
    gamma: S,
    vx: S,
    pressure: S,
    fx: S,
) -> S {
    let r = &p.rolling;
    let r0 = p.dimension.unloaded_radius;
    let fz0 = p.vertical.fnomin;
    let v0 = p.model.longvl;
    let fzmin = p.ranges.fzmin;
    // Below FZMIN the moment fades as Fz·Fz/FZMIN (empirical, TNO/MFeval).
    let fz = fz.select_less(fzmin, fz * (fz / fzmin), fz);
    let vr = vx / v0;
    let my = if p.is_mf52() {
        -r0 * fz
            * p.scaling.lmy
            * (r.qsy1 + r.qsy2 * fx / fz0 + r.qsy3 * vr.abs() + r.qsy4 * vr.squared().squared())
    } else {
        -r0 * fz0
            * p.scaling.lmy
            * (r.qsy1
                + r.qsy2 * fx / fz0
                + r.qsy3 * vr.abs()
                + r.qsy4 * vr.squared().squared()
                + (r.qsy5 + r.qsy6 * fz / fz0) * gamma * gamma)
            * (power(fz / fz0, r.qsy7) * power(pressure / p.operating.nompres, r.qsy8))
        // (A48)
    };
    let my = vx.select_less(S::zero(), -my, my);
    // Near kappa = -1 (wheel turning backwards / locked) My fades through sin() (empirical):
    // linear in kappa from 0 at kappa = -1 to pi/2 at `high`.
    let high = p.model.vxlow / vx.abs() - 1.0;
    let low = S::constant(-1.0) - p.model.vxlow - high;
    let faded = || {
        let (x0, y0, x1, y1) = (-1.0, 0.0, high, FRAC_PI_2);
        let reduction = ((x1 - kappa) * y0 + (kappa - x0) * y1) / (x1 - x0);
        my * reduction.sin()
    };
    // kappa in [low, high]: faded
    let my = kappa.select_less_with(low, || my, || high.select_less_with(kappa, || my, faded));
    let my = kappa.select_less(low, -my, my);
    vx.abs().select_positive(my, S::zero()) // 0 at standstill
}

/// x^e; the exponents 0 and 1 (files without the load or pressure dependence) exactly,
/// without `powf` (a branch on structure: `e` is a coefficient).
#[inline]
fn power<S: Scalar>(x: S, e: S) -> S {
    match e.as_constant() {
        Some(0.0) => S::one(),
        Some(1.0) => x,
        _ => x.powf(e),
    }
}
