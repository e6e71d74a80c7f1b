//! Carcass stiffnesses and relaxation lengths: MF 6.1 sigma = |K/C| with Cx, Cy from
//! Besselink et al. 2010 eqs. 17-19; MF 5.2 PTX1-3 / PTY1-2 (MF-Tyre 5.2 manual).

use super::params::TyreParams;

/// (Cx, Cy, sigma_kappa, sigma_alpha) at load `fz`, inclination `gamma`, pressure `pressure`.
pub fn relaxation(
    p: &TyreParams,
    fz: f64,
    gamma: f64,
    pressure: f64,
    kxk: f64,
    kya: f64,
) -> (f64, f64, f64, f64) {
    let st = &p.structural;
    let fz0 = p.vertical.fnomin;
    let fz0_prime = p.scaling.lfzo * fz0;
    let dfz = (fz - fz0_prime) / fz0_prime;
    let dpi = (pressure - p.operating.nompres) / p.operating.nompres;
    let cx = st.longitudinal_stiffness
        * (1.0 + st.pcfx1 * dfz + st.pcfx2 * dfz * dfz)
        * (1.0 + st.pcfx3 * dpi); // (17)
    let cy = st.lateral_stiffness
        * (1.0 + st.pcfy1 * dfz + st.pcfy2 * dfz * dfz)
        * (1.0 + st.pcfy3 * dpi); // (18)
    if p.is_mf52() {
        let l = &p.longitudinal;
        let r0 = p.dimension.unloaded_radius;
        let sigma_kappa =
            (l.ptx1 + l.ptx2 * dfz) * (-l.ptx3 * dfz).exp() * p.scaling.lsgkp * r0 * fz / fz0;
        let lat = &p.lateral;
        let sigma_alpha = lat.pty1
            * (2.0 * (fz / (lat.pty2 * fz0_prime)).atan()).sin()
            * (1.0 - lat.pky3 * gamma.abs())
            * r0
            * p.scaling.lfzo
            * p.scaling.lsgal;
        (cx, cy, sigma_kappa, sigma_alpha)
    } else {
        (cx, cy, (kxk / cx).abs(), (kya / cy).abs()) // (19)
    }
}
