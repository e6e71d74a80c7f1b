//! Carcass stiffnesses and relaxation lengths: MF 6.1 sigma = |K/C| with Cx, Cy from
//! Besselink et al. 2010 eqs. 17-19; MF 5.2 PTX1-3 / PTY1-2 (MF-Tyre 5.2 manual).

use super::params::TyreParams;
use crate::scalar::Scalar;
use std::f64::consts::PI;

/// (Cx, Cy, sigma_kappa, sigma_alpha) at load `fz`, inclination `gamma`, pressure `pressure`.
pub fn relaxation<S: Scalar>(
    p: &TyreParams<S>,
    fz: S,
    gamma: S,
    pressure: S,
    kxk: S,
    kya: S,
) -> (S, S, S, S) {
    let st = &p.structural;
    let one = S::one();
    let fz0 = p.vertical.fnomin;
    let fz0_prime = p.scaling.lfzo * fz0;
    let dfz = (fz - fz0_prime) / fz0_prime;
    let dpi = (pressure - p.operating.nompres) / p.operating.nompres;
    let cx = st.longitudinal_stiffness
        * (one + st.pcfx1 * dfz + st.pcfx2 * dfz * dfz)
        * (one + st.pcfx3 * dpi); // (17)
    let cy = st.lateral_stiffness
        * (one + st.pcfy1 * dfz + st.pcfy2 * dfz * dfz)
        * (one + st.pcfy3 * dpi); // (18)
    if p.is_mf52() {
        let l = &p.longitudinal;
        let r0 = p.dimension.unloaded_radius;
        let sigma_kappa =
            (l.ptx1 + l.ptx2 * dfz) * (-l.ptx3 * dfz).exp() * p.scaling.lsgkp * r0 * fz / fz0;
        let lat = &p.lateral;
        let sigma_alpha = lat.pty1
            * ((fz / (lat.pty2 * fz0_prime)).atan() * 2.0).sin()
            * (one - lat.pky3 * gamma.abs())
            * r0
            * p.scaling.lfzo
            * p.scaling.lsgal;
        (cx, cy, sigma_kappa, sigma_alpha)
    } else {
        (cx, cy, (kxk / cx).abs(), (kya / cy).abs()) // (19)
    }
}

/// Low-speed damping of the first-order relaxation model, N s/m (longitudinal, lateral).
///
/// At low speed the relaxation model `u̇ = −V_sx − (V/σ) u` is the carcass spring `F = C u`
/// in series with the damper `C σ/V`, which vanishes with V: the wheel's spin (and the
/// vehicle) ring on the carcass spring. Pacejka (*Tyre and Vehicle Dynamics*, 2nd ed. 2006,
/// ch. 7, the single-contact-point transient model at low speed) adds a damping force on the
/// slip velocity, in parallel with the spring, that fades out with speed; written on the
/// transient slips: `κ'' = κ' − (k_Vlow/C_Fκ) V_sx`, `tan α'' = tan α' + (k_Vlow/C_Fα) V_sy`,
/// `k_Vlow = ½ k_Vlow0 (1 + cos(π V_x/V_low))` for `|V_x| ≤ V_low`, 0 above.
/// Here `k_Vlow0 = DAMP_VLOW · C` per direction (MF-Tyre's `[STRUCTURAL]` key: the low-speed
/// damping as a fraction of the carcass stiffness, seconds) and `V_low = 2 VXLOW`, the band in
/// which the element's speed `V̂ = smooth_speed(V_x, VXLOW)` differs from `|V_x|` (with
/// `V_low = VXLOW` the damping is gone at the top of that band, where `C σ/V̂` is still
/// small against the spin mode: `vdyn-runtime/tests/tyre_contact.rs` rings there).
pub fn low_speed_damping<S: Scalar>(p: &TyreParams<S>, vx: S, vxlow: S, cx: S, cy: S) -> (S, S) {
    let v_low = vxlow * 2.0;
    // inside the band only (a NaN speed gives no damping)
    let in_band = |damping: S| vx.abs().select_less(v_low, damping, S::zero());
    let d = vx.abs().select_less_with(
        v_low,
        || p.structural.damp_vlow * ((S::one() + (vx * PI / v_low).cos()) * 0.5),
        S::zero,
    );
    (in_band(d * cx.abs()), in_band(d * cy.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn truck_tyre() -> TyreParams {
        let path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/tyres/truck_195_75R16C.tir");
        TyreParams::from_file(&path).unwrap()
    }

    #[test]
    fn low_speed_damping_is_damp_vlow_times_stiffness_at_rest_and_fades_out_smoothly() {
        let p = truck_tyre();
        let (cx, cy) = (391_219.8, 189_871.8);
        let vxlow = p.model.vxlow;
        let damp = p.structural.damp_vlow;
        assert_eq!(damp, 0.001);
        let (dx, dy) = low_speed_damping(&p, 0.0, vxlow, cx, cy);
        assert!((dx - damp * cx).abs() < 1e-9 && (dy - damp * cy).abs() < 1e-9);
        // half at VXLOW, gone at 2 VXLOW and above, even in V_x
        let (hx, _) = low_speed_damping(&p, vxlow, vxlow, cx, cy);
        assert!((hx - 0.5 * damp * cx).abs() < 1e-9);
        for v in [2.0 * vxlow, 3.0, 30.0, -2.0 * vxlow, f64::INFINITY] {
            assert_eq!(low_speed_damping(&p, v, vxlow, cx, cy), (0.0, 0.0), "{v}");
        }
        let (nx, ny) = low_speed_damping(&p, -0.7, vxlow, cx, cy);
        assert_eq!((nx, ny), low_speed_damping(&p, 0.7, vxlow, cx, cy));
        assert_eq!(low_speed_damping(&p, f64::NAN, vxlow, cx, cy), (0.0, 0.0));
        // C¹ at the band's edge: the slope just inside tends to zero
        let v = 2.0 * vxlow * (1.0 - 1e-4);
        let (ex, _) = low_speed_damping(&p, v, vxlow, cx, cy);
        assert!(ex < 1e-7 * damp * cx, "{ex}");
    }
}
