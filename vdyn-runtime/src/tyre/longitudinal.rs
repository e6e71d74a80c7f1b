//! Longitudinal force: pure slip Fx0 (book 4.E9-4.E18) and combined slip Fx = Gxa·Fx0
//! (4.E50-4.E57).

use super::inputs::{
    cos_atan_with_slope, limit_curvature, magic_cosine_with_slope, magic_sine_with_slope,
    sign_nonzero, sign_or_zero, Basic, Conditioned, EPSILON,
};
use super::params::TyreParams;
use super::use_mode::UseMode;
use crate::scalar::Scalar;

#[derive(Debug, Clone, Copy)]
pub struct PureLongitudinal<S = f64> {
    pub fx0: S,
    /// Peak friction coefficient (4.E13)
    pub mux: S,
    /// Slip stiffness dFx0/dkappa at kappa_x = 0 (4.E15)
    pub kxk: S,
    /// dFx0/dkappa at this slip (analytic; zeta1 held constant)
    pub dfx0_dkappa: S,
}

/// Pure longitudinal slip; `zeta1` is the turn-slip peak reduction (1 without turn slip).
pub fn pure_longitudinal<S: Scalar>(
    p: &TyreParams<S>,
    mode: UseMode,
    c: &Conditioned<S>,
    b: &Basic<S>,
    zeta1: S,
) -> PureLongitudinal<S> {
    let l = &p.longitudinal;
    let s = &p.scaling;
    let (fz, dfz, dpi) = (c.fz, b.dfz, b.dpi);
    let one = S::one();
    let cx = l.pcx1 * s.lcx; // (4.E11)
    let mux = (l.pdx1 + l.pdx2 * dfz)
        * (one + l.ppx3 * dpi + l.ppx4 * dpi * dpi)
        * (one - l.pdx3 * c.gamma * c.gamma)
        * b.lmux_star; // (4.E13)
    let mux = fz.select_positive(mux, S::zero()); // 0 without load (fz >= 0)
    let dx = mux * fz * zeta1; // (4.E12)
    let kxk = fz
        * (l.pkx1 + l.pkx2 * dfz)
        * (l.pkx3 * dfz).exp()
        * (one + l.ppx1 * dpi + l.ppx2 * dpi * dpi)
        * s.lkx; // (4.E15)
    let bx = kxk / (cx * dx + sign_nonzero(dx) * EPSILON); // (4.E16)
                                                           // the shifts fade at low speed (reduction_smooth is 1 above it)
    let shx = (l.phx1 + l.phx2 * dfz) * s.lhx * c.reduction_smooth; // (4.E17)
    let svx = fz * (l.pvx1 + l.pvx2 * dfz) * s.lvx * b.lmux_prime * zeta1 * c.reduction_smooth; // (4.E18)
    let kappa_x = c.kappa + shx; // (4.E10)
    let ex = (l.pex1 + l.pex2 * dfz + l.pex3 * dfz * dfz)
        * (one - l.pex4 * sign_or_zero(kappa_x))
        * s.lex; // (4.E14)
    let ex = limit_curvature(ex, mode);
    let (sine, slope) = magic_sine_with_slope(bx, cx, ex, kappa_x);
    let fx0 = dx * sine + svx; // (4.E9)
    let dfx0_dkappa = dx * slope;
    // driving backwards
    let backwards = |x: S| c.vx.select_less(S::zero(), -x, x);
    PureLongitudinal {
        fx0: backwards(fx0),
        mux,
        kxk,
        dfx0_dkappa: backwards(dfx0_dkappa),
    }
}

/// Combined-slip weighting Gxa (4.E51-4.E57) and its slope dGxa/dkappa (through Bxa);
/// Fx = Gxa·Fx0 (4.E50).
pub fn gxa_with_slope<S: Scalar>(
    p: &TyreParams<S>,
    mode: UseMode,
    kappa: S,
    alpha_star: S,
    gamma_star: S,
    dfz: S,
) -> (S, S) {
    let l = &p.longitudinal;
    let cxa = l.rcx1; // (4.E55)
    let exa = limit_curvature(l.rex1 + l.rex2 * dfz, mode); // (4.E56)
    let shxa = l.rhx1; // (4.E57)
    let b1 = (l.rbx1 + l.rbx3 * gamma_star * gamma_star) * p.scaling.lxal;
    let (cos_atan, dcos_atan) = cos_atan_with_slope(l.rbx2, kappa);
    let bxa = b1 * cos_atan; // (4.E54)
    let dbxa = b1 * dcos_atan;
    let alpha_s = alpha_star + shxa; // (4.E53)
    let (n, dn_db) = magic_cosine_with_slope(bxa, cxa, exa, alpha_s); // (4.E51) numerator
    let (g0, dg0_db) = magic_cosine_with_slope(bxa, cxa, exa, shxa); // (4.E52)
    let (dn, dg0) = (dn_db * dbxa, dg0_db * dbxa);
    (n / g0, (dn * g0 - n * dg0) / (g0 * g0))
}
