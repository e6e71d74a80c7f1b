//! Turn slip (book 2012 §4.3.3, eqs. 4.75-4.106): the spin phi of the contact and the zeta
//! reduction factors. Without turn slip every zeta is 1 (zeta0 = 1) and this file is unused.

use super::inputs::{magic_sine, sign_nonzero, sign_or_zero, Conditioned, EPSILON};
use super::params::TyreParams;
use super::use_mode::UseMode;

/// The spin of the contact.
#[derive(Debug, Clone, Copy)]
pub struct Spin {
    /// phi = -phit - (1 - eps_gamma)·omega·sin(gamma)/Vc' (4.76; MFeval's sign for z up)
    pub phi: f64,
    /// Camber reduction factor eps_gamma = PECP1(1 + PECP2 dfz) (4.90)
    pub epsilon_gamma: f64,
}

impl Spin {
    pub fn new(p: &TyreParams, c: &Conditioned, dfz: f64, omega: f64) -> Spin {
        let t = &p.turn_slip;
        let epsilon_gamma = t.pecp1 * (1.0 + t.pecp2 * dfz); // (4.90)
        let vsy = -c.alpha.tan() * c.vx.abs();
        let mut vc_prime = c.vx.hypot(vsy); // speed of the contact centre (TNO equation manual)
        if c.vx.abs() < p.model.vxlow {
            vc_prime = p.model.vxlow * sign_nonzero(c.vx); // singularity guard (p. 184)
        }
        let psi_dot = -c.phit * vc_prime; // (4.75)
        let phi = (psi_dot - (1.0 - epsilon_gamma) * omega * c.gamma.sin()) / vc_prime; // (4.76)
        Spin { phi, epsilon_gamma }
    }
}

/// Fx peak reduction zeta1 (4.105, 4.106).
pub fn zeta1(p: &TyreParams, dfz: f64, kappa: f64, phi: f64) -> f64 {
    let t = &p.turn_slip;
    let bxp = t.pdxp1 * (1.0 + t.pdxp2 * dfz) * (t.pdxp3 * kappa).atan().cos(); // (4.106)
    (bxp * p.dimension.unloaded_radius * phi).atan().cos() // (4.105)
}

/// Fy peak reduction zeta2 (4.77, 4.78) and cornering-stiffness reduction zeta3 (4.79).
pub fn lateral_zetas(p: &TyreParams, dfz: f64, alpha: f64, phi: f64) -> (f64, f64) {
    let t = &p.turn_slip;
    let r0 = p.dimension.unloaded_radius;
    let zeta3 = (t.pkyp1 * r0 * r0 * phi * phi).atan().cos(); // (4.79)
    let byp = t.pdyp1 * (1.0 + t.pdyp2 * dfz) * (t.pdyp3 * alpha.tan()).atan().cos(); // (4.78)
    let rphi = r0 * phi.abs();
    let zeta2 = (byp * (rphi + t.pdyp4 * rphi.sqrt())).atan().cos(); // (4.77)
    (zeta2, zeta3)
}

/// zeta4 = 1 + SHyp - SVyg/Kya' (4.84), with the turn-slip lateral shift SHyp (4.80-4.89).
#[allow(clippy::too_many_arguments)]
pub fn zeta4(
    p: &TyreParams,
    mode: UseMode,
    dfz: f64,
    vx: f64,
    spin: &Spin,
    kya: f64,
    kya0: f64,
    kyg0: f64,
    svyg: f64,
) -> f64 {
    let t = &p.turn_slip;
    let r0 = p.dimension.unloaded_radius;
    let kya_prime = kya + EPSILON * sign_nonzero(kya); // (4.E39)
    let kya0_prime = kya0 + EPSILON * sign_nonzero(kya0);
    let chyp = t.phyp1; // (4.85)
    let dhyp = (t.phyp2 + t.phyp3 * dfz) * sign_or_zero(vx); // (4.86)
    let mut ehyp = t.phyp4; // (4.87)
    if mode.limit_checks && ehyp > 1.0 {
        ehyp = 1.0;
    }
    let kyrp0 = kyg0 / (1.0 - spin.epsilon_gamma); // (4.89)
    let bhyp = kyrp0 / (chyp * dhyp * kya0_prime); // (4.88)
                                                   // (4.80); at Vx = 0 DHyp = 0 and BHyp is infinite: the shift's limit is 0 (|sin| <= 1)
    let shyp = if dhyp == 0.0 {
        0.0
    } else {
        dhyp * magic_sine(bhyp, chyp, ehyp, r0 * spin.phi) * sign_or_zero(vx)
    };
    1.0 + shyp - svyg / kya_prime // (4.84)
}

/// Trail reduction zeta5 (4.91).
pub fn zeta5(p: &TyreParams, phi: f64) -> f64 {
    (p.turn_slip.qdtp1 * p.dimension.unloaded_radius * phi)
        .atan()
        .cos()
}

/// Residual-torque slope reduction zeta6 (4.102).
pub fn zeta6(p: &TyreParams, phi: f64) -> f64 {
    (p.turn_slip.qbrp1 * p.dimension.unloaded_radius * phi)
        .atan()
        .cos()
}

/// Spin moment factors zeta7 (shape of Mzr) and zeta8 (1 + Drp) (4.94-4.103, TNO manual form).
#[allow(clippy::too_many_arguments)]
pub fn spin_moment(
    p: &TyreParams,
    fz: f64,
    fz0_prime: f64,
    dfz: f64,
    gamma: f64,
    phit: f64,
    muy: f64,
    gyk: f64,
    epsilon_gamma: f64,
) -> (f64, f64) {
    let t = &p.turn_slip;
    let a = &p.aligning;
    let r0 = p.dimension.unloaded_radius;
    let mut mzp_inf = t.qcrp1 * muy.abs() * r0 * fz * (fz / fz0_prime).sqrt() * p.scaling.lmp; // (4.95)
    if mzp_inf < 0.0 {
        mzp_inf = 1e-6; // must stay > 0
    }
    let cdrp = t.qdrp1; // (4.96)
    let ddrp = mzp_inf / (0.5 * std::f64::consts::PI * cdrp).sin(); // (4.94)
                                                                    // (4.99) as in the reference (QDZ8·QDZ9·dfz)
    let kzgr0 = fz
        * r0
        * (a.qdz8 * a.qdz9 * dfz + (a.qdz10 + a.qdz11 * dfz * gamma.abs()))
        * p.scaling.lkzc;
    let bdrp = kzgr0 / (cdrp * ddrp * (1.0 - epsilon_gamma));
    let drp = ddrp * (cdrp * (bdrp * r0 * phit).atan()).sin();
    let mzp90 = mzp_inf * (2.0 / std::f64::consts::PI) * (t.qcrp2 * r0 * phit.abs()).atan() * gyk; // (4.103)
                                                                                                   // Mzp90/|Drp| is 0/0 at phit = 0 in the reference (NaN); use its limit there,
                                                                                                   // Mzp_inf (2/pi) QCRP2 Gyk (1 - eps_gamma)/|Kzgr0|, and keep acos's argument in [-1, 1]
                                                                                                   // (a deliberate guard: the reference's finite results are unchanged).
    let ratio = if drp != 0.0 {
        mzp90 / drp.abs()
    } else {
        mzp_inf * (2.0 / std::f64::consts::PI) * t.qcrp2 * gyk * (1.0 - epsilon_gamma) / kzgr0.abs()
    };
    let ratio = if ratio.is_nan() {
        1.0
    } else {
        ratio.clamp(-1.0, 1.0)
    };
    let zeta7 = (2.0 / std::f64::consts::PI) * ratio.acos();
    let zeta8 = 1.0 + drp;
    (zeta7, zeta8)
}
