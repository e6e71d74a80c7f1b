//! Turn slip (book 2012 §4.3.3, eqs. 4.75-4.106): the spin phi of the contact and the zeta
//! reduction factors. Without turn slip every zeta is 1 (zeta0 = 1) and this file is unused.

use super::inputs::{
    limit_curvature, magic_sine, sign_nonzero, sign_or_zero, Conditioned, EPSILON,
};
use super::params::TyreParams;
use super::use_mode::UseMode;
use crate::scalar::Scalar;
use std::f64::consts::PI;

/// The spin of the contact.
#[derive(Debug, Clone, Copy)]
pub struct Spin<S = f64> {
    /// phi = -phit - (1 - eps_gamma)·omega·sin(gamma)/Vc' (4.76; MFeval's sign for z up)
    pub phi: S,
    /// Camber reduction factor eps_gamma = PECP1(1 + PECP2 dfz) (4.90)
    pub epsilon_gamma: S,
}

impl<S: Scalar> Spin<S> {
    pub fn new(p: &TyreParams<S>, c: &Conditioned<S>, dfz: S, omega: S) -> Spin<S> {
        let t = &p.turn_slip;
        let vxlow = p.model.vxlow;
        let epsilon_gamma = t.pecp1 * (S::one() + t.pecp2 * dfz); // (4.90)
        let vsy = -c.alpha.tan() * c.vx.abs();
        // speed of the contact centre (TNO equation manual); below VXLOW, VXLOW with the sign
        // of Vx (singularity guard, p. 184)
        let vc_prime =
            c.vx.abs()
                .select_less(vxlow, sign_nonzero(c.vx) * vxlow, c.vx.hypot(vsy));
        let psi_dot = -c.phit * vc_prime; // (4.75)
        let phi = (psi_dot - (S::one() - epsilon_gamma) * omega * c.gamma.sin()) / vc_prime; // (4.76)
        Spin { phi, epsilon_gamma }
    }
}

/// Fx peak reduction zeta1 (4.105, 4.106).
pub fn zeta1<S: Scalar>(p: &TyreParams<S>, dfz: S, kappa: S, phi: S) -> S {
    let t = &p.turn_slip;
    let bxp = t.pdxp1 * (S::one() + t.pdxp2 * dfz) * (t.pdxp3 * kappa).atan().cos(); // (4.106)
    (bxp * p.dimension.unloaded_radius * phi).atan().cos() // (4.105)
}

/// Fy peak reduction zeta2 (4.77, 4.78) and cornering-stiffness reduction zeta3 (4.79).
pub fn lateral_zetas<S: Scalar>(p: &TyreParams<S>, dfz: S, alpha: S, phi: S) -> (S, S) {
    let t = &p.turn_slip;
    let r0 = p.dimension.unloaded_radius;
    let zeta3 = (t.pkyp1 * r0 * r0 * phi * phi).atan().cos(); // (4.79)
    let byp = t.pdyp1 * (S::one() + t.pdyp2 * dfz) * (t.pdyp3 * alpha.tan()).atan().cos(); // (4.78)
    let rphi = r0 * phi.abs();
    let zeta2 = (byp * (rphi + t.pdyp4 * rphi.sqrt())).atan().cos(); // (4.77)
    (zeta2, zeta3)
}

/// zeta4 = 1 + SHyp - SVyg/Kya' (4.84), with the turn-slip lateral shift SHyp (4.80-4.89).
#[allow(clippy::too_many_arguments)]
pub fn zeta4<S: Scalar>(
    p: &TyreParams<S>,
    mode: UseMode,
    dfz: S,
    vx: S,
    spin: &Spin<S>,
    kya: S,
    kya0: S,
    kyg0: S,
    svyg: S,
) -> S {
    let t = &p.turn_slip;
    let r0 = p.dimension.unloaded_radius;
    let kya_prime = kya + sign_nonzero(kya) * EPSILON; // (4.E39)
    let kya0_prime = kya0 + sign_nonzero(kya0) * EPSILON;
    let chyp = t.phyp1; // (4.85)
    let dhyp = (t.phyp2 + t.phyp3 * dfz) * sign_or_zero(vx); // (4.86)
    let ehyp = limit_curvature(t.phyp4, mode); // (4.87)
    let kyrp0 = kyg0 / (S::one() - spin.epsilon_gamma); // (4.89)
    let bhyp = kyrp0 / (chyp * dhyp * kya0_prime); // (4.88)
                                                   // (4.80); at Vx = 0 DHyp = 0 and BHyp is infinite: the shift's limit is 0 (|sin| <= 1)
    let shyp = dhyp.abs().select_positive(
        dhyp * magic_sine(bhyp, chyp, ehyp, r0 * spin.phi) * sign_or_zero(vx),
        S::zero(),
    );
    S::one() + shyp - svyg / kya_prime // (4.84)
}

/// Trail reduction zeta5 (4.91).
pub fn zeta5<S: Scalar>(p: &TyreParams<S>, phi: S) -> S {
    (p.turn_slip.qdtp1 * p.dimension.unloaded_radius * phi)
        .atan()
        .cos()
}

/// Residual-torque slope reduction zeta6 (4.102).
pub fn zeta6<S: Scalar>(p: &TyreParams<S>, phi: S) -> S {
    (p.turn_slip.qbrp1 * p.dimension.unloaded_radius * phi)
        .atan()
        .cos()
}

/// Spin moment factors zeta7 (shape of Mzr) and zeta8 (1 + Drp) (4.94-4.103, TNO manual form).
#[allow(clippy::too_many_arguments)]
pub fn spin_moment<S: Scalar>(
    p: &TyreParams<S>,
    fz: S,
    fz0_prime: S,
    dfz: S,
    gamma: S,
    phit: S,
    muy: S,
    gyk: S,
    epsilon_gamma: S,
) -> (S, S) {
    let t = &p.turn_slip;
    let a = &p.aligning;
    let r0 = p.dimension.unloaded_radius;
    let mzp_inf = t.qcrp1 * muy.abs() * r0 * fz * (fz / fz0_prime).sqrt() * p.scaling.lmp; // (4.95)
    let mzp_inf = mzp_inf.select_less(S::zero(), S::constant(1e-6), mzp_inf); // must stay > 0
    let cdrp = t.qdrp1; // (4.96)
    let ddrp = mzp_inf / (cdrp * (0.5 * PI)).sin(); // (4.94)
                                                    // (4.99) as in the reference (QDZ8·QDZ9·dfz)
    let kzgr0 = fz
        * r0
        * (a.qdz8 * a.qdz9 * dfz + (a.qdz10 + a.qdz11 * dfz * gamma.abs()))
        * p.scaling.lkzc;
    let bdrp = kzgr0 / (cdrp * ddrp * (S::one() - epsilon_gamma));
    let drp = ddrp * (cdrp * (bdrp * r0 * phit).atan()).sin();
    let mzp90 = mzp_inf * (2.0 / PI) * (t.qcrp2 * r0 * phit.abs()).atan() * gyk; // (4.103)
                                                                                 // Mzp90/|Drp| is 0/0 at phit = 0 in the reference (NaN); use its limit there,
                                                                                 // Mzp_inf (2/pi) QCRP2 Gyk (1 - eps_gamma)/|Kzgr0|, and keep acos's argument in [-1, 1]
                                                                                 // (a deliberate guard: the reference's finite results are unchanged).
    let limit = mzp_inf * (2.0 / PI) * t.qcrp2 * gyk * (S::one() - epsilon_gamma) / kzgr0.abs();
    let ratio = drp.abs().select_positive(mzp90 / drp.abs(), limit);
    // clamped to [-1, 1], NaN to 1
    let ratio = ratio.select_less(
        S::constant(-1.0),
        S::constant(-1.0),
        (S::one() - ratio).select_positive(ratio, S::one()),
    );
    let zeta7 = ratio.acos() * (2.0 / PI);
    let zeta8 = drp + 1.0;
    (zeta7, zeta8)
}
