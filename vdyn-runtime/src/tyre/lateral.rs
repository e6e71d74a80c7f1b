//! Lateral force: pure slip Fy0 (book 4.E19-4.E30, MF 5.2 shifts from the MF-Tyre 5.2
//! manual) and combined slip Fy = Gyk·Fy0 + SVyk (4.E58-4.E67).

use super::inputs::{
    cos_atan_with_slope, limit_curvature, magic_cosine_with_slope, magic_sine,
    magic_sine_with_slope, sign_nonzero, Basic, Conditioned, EPSILON,
};
use super::params::TyreParams;
use super::turn_slip::{self, Spin};
use super::use_mode::UseMode;
use crate::scalar::Scalar;

#[derive(Debug, Clone, Copy)]
pub struct PureLateral<S = f64> {
    pub fy0: S,
    /// Peak friction coefficient (4.E23)
    pub muy: S,
    /// Cornering stiffness (4.E25), negative in ISO-W
    pub kya: S,
    /// Camber stiffness (4.E30)
    pub kyg0: S,
    pub shy: S,
    pub svy: S,
    pub by: S,
    /// Shape factor Cy (4.E21)
    pub cy: S,
    /// Turn-slip peak reduction (1 without turn slip)
    pub zeta2: S,
    /// dFy0/dalpha* at this slip (analytic; turn-slip factors held constant); 0 when not
    /// asked for
    pub dfy0_dalpha_star: S,
}

/// Pure side slip at inclination `gamma_star` (the aligning moment also needs it at 0);
/// `spin` is `Some` with turn slip; `with_slope`: compute `dfy0_dalpha_star` too.
pub fn pure_lateral<S: Scalar>(
    p: &TyreParams<S>,
    mode: UseMode,
    c: &Conditioned<S>,
    b: &Basic<S>,
    gamma_star: S,
    spin: Option<&Spin<S>>,
    with_slope: bool,
) -> PureLateral<S> {
    let l = &p.lateral;
    let s = &p.scaling;
    let (fz, dfz, dpi, fz0p) = (c.fz, b.dfz, b.dpi, b.fz0_prime);
    let one = S::one();
    let (zeta2, zeta3) = match spin {
        Some(sp) => turn_slip::lateral_zetas(p, dfz, c.alpha, sp.phi),
        None => (one, one),
    };
    // Cornering stiffness at gamma* and at 0 (4.E25)
    let cornering_stiffness = |g: S| {
        l.pky1
            * fz0p
            * (one + l.ppy1 * dpi)
            * (one - l.pky3 * g.abs())
            * (l.pky4 * ((fz / fz0p) / ((l.pky2 + l.pky5 * g * g) * (one + l.ppy2 * dpi))).atan())
                .sin()
            * zeta3
            * s.lky
    };
    let kya = cornering_stiffness(gamma_star);
    let svyg = fz * (l.pvy3 + l.pvy4 * dfz) * gamma_star * s.lkyc * b.lmuy_prime * zeta2; // (4.E28)
    let kyg0 = if p.is_mf52() {
        // MF-Tyre 5.2 manual (as MFeval)
        let kya0 = l.pky1 * fz0p * (l.pky4 * (fz / (l.pky2 * fz0p)).atan()).sin() * s.lkyc;
        (l.phy3 * kya0 + fz * (l.pvy3 + l.pvy4 * dfz)) * s.lkyc
    } else {
        fz * (l.pky6 + l.pky7 * dfz) * (one + l.ppy5 * dpi) * s.lkyc // (4.E30)
    };
    let (zeta0, zeta4) = match spin {
        Some(sp) => {
            let kya0 = cornering_stiffness(S::zero());
            (
                S::zero(),
                turn_slip::zeta4(p, mode, dfz, c.vx, sp, kya, kya0, kyg0, svyg),
            )
        }
        None => (one, one),
    };
    let shy = if p.is_mf52() {
        (l.phy1 + l.phy2 * dfz) * s.lhy + l.phy3 * gamma_star * s.lkyc
    } else {
        (l.phy1 + l.phy2 * dfz) * s.lhy
            + ((kyg0 * gamma_star - svyg) / (kya + sign_nonzero(kya) * EPSILON)) * zeta0
            + zeta4
            - 1.0 // (4.E27)
    };
    let svy = fz * (l.pvy1 + l.pvy2 * dfz) * s.lvy * b.lmuy_prime * zeta2 + svyg; // (4.E29)
                                                                                  // the shifts fade at low speed (reduction_smooth is 1 above it)
    let (svy, shy) = (svy * c.reduction_smooth, shy * c.reduction_smooth);
    let alpha_y = b.alpha_star + shy; // (4.E20)
    let cy = l.pcy1 * s.lcy; // (4.E21)
    let muy_raw = (l.pdy1 + l.pdy2 * dfz)
        * (one + l.ppy3 * dpi + l.ppy4 * dpi * dpi)
        * (one - l.pdy3 * gamma_star * gamma_star)
        * b.lmuy_star; // (4.E23)
    let dy = muy_raw * fz * zeta2; // (4.E22)
    let ey = (l.pey1 + l.pey2 * dfz)
        * (one + l.pey5 * gamma_star * gamma_star
            - (l.pey3 + l.pey4 * gamma_star) * sign_nonzero(alpha_y))
        * s.ley; // (4.E24)
    let ey = limit_curvature(ey, mode);
    let by = kya / (cy * dy + sign_nonzero(dy) * EPSILON); // (4.E26)
    let (sine, slope) = if with_slope {
        magic_sine_with_slope(by, cy, ey, alpha_y)
    } else {
        (magic_sine(by, cy, ey, alpha_y), S::zero())
    };
    let mut fy0 = dy * sine + svy; // (4.E19)
    let mut dfy0_dalpha_star = dy * slope;
    if mode.alpha_star {
        // driving backwards
        fy0 = c.vx.select_less(S::zero(), -fy0, fy0);
        dfy0_dalpha_star =
            c.vx.select_less(S::zero(), -dfy0_dalpha_star, dfy0_dalpha_star);
    }
    let muy = fz.select_positive(muy_raw, S::zero()); // 0 without load (fz >= 0)
    PureLateral {
        fy0,
        muy,
        kya,
        kyg0,
        shy,
        svy,
        by,
        cy,
        zeta2,
        dfy0_dalpha_star,
    }
}

#[derive(Debug, Clone, Copy)]
pub struct CombinedLateral<S = f64> {
    pub fy: S,
    pub gyk: S,
    /// kappa-induced side force (4.E66)
    pub svyk: S,
    /// dFy/dalpha* (analytic; turn-slip factors held constant)
    pub dfy_dalpha_star: S,
}

/// Combined-slip lateral force Fy = Gyk·Fy0 + SVyk (4.E58).
pub fn combined_lateral<S: Scalar>(
    p: &TyreParams<S>,
    mode: UseMode,
    c: &Conditioned<S>,
    b: &Basic<S>,
    pure: &PureLateral<S>,
) -> CombinedLateral<S> {
    let l = &p.lateral;
    let (cos_atan, dcos_atan) = cos_atan_with_slope(l.rvy4, b.alpha_star);
    let peak = pure.muy * c.fz * (l.rvy1 + l.rvy2 * b.dfz + l.rvy3 * b.gamma_star);
    let dvyk = peak * cos_atan * pure.zeta2; // (4.E67)
    let kappa_term = (l.rvy5 * (l.rvy6 * c.kappa).atan()).sin() * p.scaling.lvyka;
    // (4.E66), fading at low speed (reduction_smooth is 1 above it)
    let svyk = dvyk * kappa_term * c.reduction_smooth;
    let dsvyk = peak * dcos_atan * pure.zeta2 * kappa_term * c.reduction_smooth;
    let (g, dg) = gyk_with_slope(p, mode, c.kappa, b.alpha_star, b.gamma_star, b.dfz);
    CombinedLateral {
        fy: g * pure.fy0 + svyk,
        gyk: g,
        svyk,
        dfy_dalpha_star: dg * pure.fy0 + g * pure.dfy0_dalpha_star + dsvyk,
    }
}

/// Combined-slip weighting Gyk (4.E59-4.E65) and its slope dGyk/dalpha* (through Byk).
pub fn gyk_with_slope<S: Scalar>(
    p: &TyreParams<S>,
    mode: UseMode,
    kappa: S,
    alpha_star: S,
    gamma_star: S,
    dfz: S,
) -> (S, S) {
    let l = &p.lateral;
    let shyk = l.rhy1 + l.rhy2 * dfz; // (4.E65)
    let eyk = limit_curvature(l.rey1 + l.rey2 * dfz, mode); // (4.E64)
    let cyk = l.rcy1; // (4.E63)
    let b1 = (l.rby1 + l.rby4 * gamma_star * gamma_star) * p.scaling.lyka;
    let (cos_atan, dcos_atan) = cos_atan_with_slope(l.rby2, alpha_star - l.rby3);
    let byk = b1 * cos_atan; // (4.E62)
    let dbyk = b1 * dcos_atan;
    let kappa_s = kappa + shyk; // (4.E61)
    let (n, dn_db) = magic_cosine_with_slope(byk, cyk, eyk, kappa_s); // (4.E59) numerator
    let (g0, dg0_db) = magic_cosine_with_slope(byk, cyk, eyk, shyk); // (4.E60)
    let (dn, dg0) = (dn_db * dbyk, dg0_db * dbyk);
    (n / g0, (dn * g0 - n * dg0) / (g0 * g0))
}
