//! Overturning moment Mx: TNO equation manual form (book 4.E69 plus QSX12-14); when both
//! QSX1-11 and QSX12-14 are non-zero, Besselink's draft-paper eq. 49 (as MF-Tyre).

use super::params::TyreParams;
use crate::scalar::Scalar;

/// `fz` is the (clipped) load, `gamma` the inclination, `fy` the combined lateral force.
pub fn overturning_moment<S: Scalar>(p: &TyreParams<S>, fz: S, gamma: S, fy: S, dpi: S) -> S {
    let o = &p.overturning;
    let s = &p.scaling;
    let r0 = p.dimension.unloaded_radius;
    let fz0 = p.vertical.fnomin;
    // Below FZMIN the moment fades as Fz·(Fz/FZMIN)² (empirical, TNO/MFeval).
    let fzmin = p.ranges.fzmin;
    let fz = fz.select_less(fzmin, fz * (fz / fzmin).squared(), fz);
    // which form: a branch on structure (the coefficients that are not exactly zero)
    let set_a = [
        o.qsx1, o.qsx2, o.qsx3, o.qsx4, o.qsx5, o.qsx6, o.qsx7, o.qsx8, o.qsx9, o.qsx10, o.qsx11,
    ]
    .iter()
    .any(|q| !q.is_zero());
    let set_b = [o.qsx12, o.qsx13, o.qsx14].iter().any(|q| !q.is_zero());
    let core = o.qsx1 * s.lvmx - o.qsx2 * gamma * (S::one() + o.ppmx1 * dpi)
        + o.qsx3 * fy / fz0
        + o.qsx4
            * (o.qsx5 * (o.qsx6 * fz / fz0).squared().atan()).cos()
            * (o.qsx7 * gamma + o.qsx8 * (o.qsx9 * fy / fz0).atan()).sin()
        + o.qsx10 * (o.qsx11 * fz / fz0).atan() * gamma;
    if set_a && set_b {
        // draft paper eq. 49
        r0 * fz * s.lmx * (core - o.qsx12 * gamma * gamma.abs())
            + r0 * fy * s.lmx * (o.qsx13 + o.qsx14 * gamma.abs())
    } else {
        r0 * fz * s.lmx * core
            + r0 * s.lmx
                * (fy * (o.qsx13 + o.qsx14 * gamma.abs()) - fz * o.qsx12 * gamma * gamma.abs())
    }
}
