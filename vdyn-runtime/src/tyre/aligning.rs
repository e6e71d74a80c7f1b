//! Aligning moment Mz = -t·Fy' + Mzr + s·Fx (book 4.E31-4.E49, 4.E71-4.E78) with the TNO
//! forms of Besselink et al. 2010: Bt (A58, QBZ4·gamma), Dt (A60, QDZ3·gamma), the equivalent
//! slips alpha_t,eq / alpha_r,eq (A54, A55), s (A56, Fz0), t scaled by LFZO, and
//! Fy' = Gyk·Fy0 with Fy0 at gamma = 0 (4.E74). MF 5.2: Mz = -t(Fy - SVyk) + Mzr + s·Fx.

use super::inputs::{
    cos_c_atan, limit_curvature, magic_cosine, sign_nonzero, sign_or_zero, Basic, Conditioned,
    EPSILON,
};
use super::lateral::{self, PureLateral};
use super::params::TyreParams;
use super::turn_slip::{self, Spin};
use super::use_mode::UseMode;
use crate::scalar::Scalar;
use std::f64::consts::PI;

#[derive(Debug, Clone, Copy)]
pub struct AligningMoment<S = f64> {
    pub mz: S,
    /// Pneumatic trail (4.E73)
    pub t: S,
    /// Residual moment (4.E75)
    pub mzr: S,
}

/// Everything Mz needs from the forces.
#[derive(Debug, Clone, Copy)]
pub struct ForcesForMz<'a, S = f64> {
    pub pure_lateral: &'a PureLateral<S>,
    pub kxk: S,
    pub fx: S,
    pub fy: S,
    pub svyk: S,
    /// Gyk at the actual inclination (Fy' of 4.E74, turn-slip spin moment)
    pub gyk: S,
}

pub fn aligning_moment<S: Scalar>(
    p: &TyreParams<S>,
    mode: UseMode,
    c: &Conditioned<S>,
    b: &Basic<S>,
    spin: Option<&Spin<S>>,
    f: ForcesForMz<'_, S>,
) -> AligningMoment<S> {
    let a = &p.aligning;
    let s = &p.scaling;
    let r0 = p.dimension.unloaded_radius;
    let (dfz, dpi, gamma, gs) = (b.dfz, b.dpi, c.gamma, b.gamma_star);
    let one = S::one();
    let fz = if mode.limit_checks {
        // FZMIN-raised load, 0 without load (fz >= 0)
        c.fz.select_positive(c.fz_low_limit, S::zero())
    } else {
        c.fz
    };
    let pl = f.pure_lateral;
    // Trail (4.E33-4.E44)
    let sht = a.qhz1 + a.qhz2 * dfz + (a.qhz3 + a.qhz4 * dfz) * gs; // (4.E35)
    let kya_prime = pl.kya + sign_nonzero(pl.kya) * EPSILON; // (4.E39)
    let shf = pl.shy + pl.svy / kya_prime; // (4.E38)
    let alpha_r = b.alpha_star + shf; // (4.E37)
    let alpha_t = b.alpha_star + sht; // (4.E34)
    let zeta5 = spin.map_or(one, |sp| turn_slip::zeta5(p, sp.phi));
    let dt = (a.qdz1 + a.qdz2 * dfz)
        * (one - a.ppz1 * dpi)
        * (one + a.qdz3 * gamma + a.qdz4 * gamma * gamma)
        * fz
        * (r0 / b.fz0_prime)
        * s.ltr
        * zeta5; // (A60)
    let bt = (a.qbz1 + a.qbz2 * dfz + a.qbz3 * dfz * dfz)
        * (one + a.qbz4 * gamma + a.qbz5 * gamma.abs())
        * s.lky
        / b.lmuy_star; // (A58)
    let ct = a.qcz1; // (4.E41)
    let et = (a.qez1 + a.qez2 * dfz + a.qez3 * dfz * dfz)
        * (one + (a.qez4 + a.qez5 * gs) * (2.0 / PI) * (bt * ct * alpha_t).atan()); // (4.E44)
    let et = limit_curvature(et, mode);
    // Residual moment (4.E45-4.E47) with the turn-slip factors
    let (zeta0, zeta2, zeta6, zeta7, zeta8) = match spin {
        Some(sp) => {
            let (z7, z8) = turn_slip::spin_moment(
                p,
                fz,
                b.fz0_prime,
                dfz,
                gamma,
                c.phit,
                pl.muy,
                f.gyk,
                sp.epsilon_gamma,
            );
            (S::zero(), pl.zeta2, turn_slip::zeta6(p, sp.phi), z7, z8)
        }
        None => (one, one, one, one, one),
    };
    let dr = fz
        * r0
        * ((a.qdz6 + a.qdz7 * dfz) * s.lres * zeta2
            + ((a.qdz8 + a.qdz9 * dfz) * (one + a.ppz2 * dpi)
                + (a.qdz10 + a.qdz11 * dfz) * gs.abs())
                * gs
                * s.lkzc
                * zeta0)
        * b.lmuy_star
        * sign_or_zero(c.vx)
        * b.alpha_star.cos()
        + zeta8
        - 1.0; // (4.E47)
    let br = (a.qbz9 * s.lky / b.lmuy_star + a.qbz10 * pl.by * pl.cy) * zeta6; // (4.E45)
    let cr = zeta7; // (4.E46)
                    // Combined slip (4.E71-4.E78, A54-A56)
    let k_ratio = f.kxk / kya_prime;
    let kk = k_ratio * k_ratio * c.kappa * c.kappa;
    let alpha_r_eq = (alpha_r.tan().squared() + kk).sqrt().atan() * sign_or_zero(alpha_r); // (A54)
    let alpha_t_eq = (alpha_t.tan().squared() + kk).sqrt().atan() * sign_or_zero(alpha_t); // (A55)
    let arm = r0
        * (a.ssz1 + a.ssz2 * (f.fy / p.vertical.fnomin) + (a.ssz3 + a.ssz4 * dfz) * gamma)
        * s.ls; // (A56)
                // (4.E75), (4.E73), fading at low speed (reduction_smooth is 1 above it)
    let mzr = dr * cos_c_atan(cr, br * alpha_r_eq) * c.reduction_smooth;
    let t =
        dt * magic_cosine(bt, ct, et, alpha_t_eq) * b.cos_alpha_prime * s.lfzo * c.reduction_smooth;
    let mz = if p.is_mf52() {
        -t * (f.fy - f.svyk) + mzr + arm * f.fx
    } else {
        // Fy' = Gyk·Fy0 with Fy0 at gamma = 0 (4.E74); Gyk at the actual gamma* (TNO). At
        // gamma* = 0 that is the pure-slip force already computed (known when gamma* is a
        // constant: always for f64, where this is only a saving).
        let fy0_sub0 = if gs.is_zero() {
            pl.fy0
        } else {
            lateral::pure_lateral(p, mode, c, b, S::zero(), spin, false).fy0
        };
        -t * f.gyk * fy0_sub0 + mzr + arm * f.fx // (4.E72), (4.E71)
    };
    AligningMoment { mz, t, mzr }
}
