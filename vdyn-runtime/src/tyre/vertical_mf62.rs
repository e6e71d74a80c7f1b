//! MF 6.2 load-deflection law (MF-Tyre/MF-Swift 6.2 equation manual, as MFeval
//! `calculateFz62`): the 6.1 law plus the camber deflection (Q_CAM1-3), the camber/lateral-force
//! asymmetry (Q_FYS1-3) and the deflection-dependent lateral-force term (Q_FCY2). With those
//! coefficients zero it is the 6.1 law. Its inverse (load given) is MFeval's secant on Rl.

use super::params::{q_fz1, TyreParams};
use crate::scalar::Scalar;

/// (Fz, rho_z) for the loaded radius `rl`; `r_omega` the free-spinning radius.
#[allow(clippy::too_many_arguments)]
pub fn load_from_loaded_radius<S: Scalar>(
    p: &TyreParams<S>,
    rl: S,
    r_omega: S,
    omega: S,
    gamma: S,
    fx: S,
    fy: S,
    dpi: S,
) -> (S, S) {
    let v = &p.vertical;
    let r0 = p.dimension.unloaded_radius;
    let fz0 = v.fnomin;
    let ratio = rl / r_omega;
    // asymmetric effect of camber and lateral force
    let sfyg = (v.q_fys1 + v.q_fys2 * ratio + v.q_fys3 * ratio * ratio) * gamma;
    let rho_zfr = (r_omega - rl).max(S::zero()); // free-rolling deflection
                                                 // reference tread width
    let rtw = (S::constant(1.075) - p.dimension.aspect_ratio * 0.5) * p.dimension.width;
    let cam_rl = (v.q_cam1 * rl + v.q_cam2 * rl * rl) * gamma;
    let cam_ro = (v.q_cam1 * r_omega + v.q_cam2 * r_omega * r_omega) * gamma;
    // deflection due to camber; 0 (the reference's 0/0 -> 0) without camber or without the
    // camber coefficients
    let rho_zg = (cam_ro * cam_ro).select_positive(
        cam_rl * cam_rl * (rtw / 8.0) * gamma.tan().abs() / (cam_ro * cam_ro)
            - v.q_cam3 * rho_zfr * gamma.abs(),
        S::zero(),
    );
    let rho_z = (rho_zfr + rho_zg).max(S::constant(1e-12));
    let lateral = (rho_z / r0).powf(v.q_fcy2) * v.q_fcy * (fy - sfyg) / fz0;
    let fcorr = (S::one() + v.q_v2 * (r0 / p.model.longvl) * omega.abs()
        - (v.q_fcx * fx / fz0).squared()
        - lateral * lateral)
        * (S::one() + v.pfz1 * dpi);
    let x = rho_z / r0;
    (fcorr * (q_fz1(p) * x + v.q_fz2 * x * x) * fz0, rho_z)
}

/// (rho_z, Rl, Fz/rho_z) for the load `fz`: the secant iteration of MFeval on Rl (start
/// 0.95 R0 and R0, tolerance 1e-6·FNOMIN, at most 20 evaluations). On `f64` the loop stops
/// at convergence; a traced scalar runs all the steps, each a select that keeps the
/// converged iterate (the same numbers).
#[allow(clippy::too_many_arguments)]
pub fn deflection_from_load<S: Scalar>(
    p: &TyreParams<S>,
    fz: S,
    r_omega: S,
    omega: S,
    gamma: S,
    fx: S,
    fy: S,
    dpi: S,
) -> (S, S, S) {
    let r0 = p.dimension.unloaded_radius;
    let tol = p.vertical.fnomin * 1e-6;
    let residual =
        |rl: S| load_from_loaded_radius(p, rl, r_omega, omega, gamma, fx, fy, dpi).0 - fz;
    let (mut x0, mut x1) = (r0 * 0.95, r0);
    let (mut y0, mut y1) = (residual(x0), residual(x1));
    let mut x = x1;
    // > 0 while the iteration has not converged
    let mut searching = S::one();
    for _ in 3..=20 {
        let step = x1 - (x1 - x0) / (y1 - y0) * y1;
        let y = residual(step);
        x = searching.select_positive(step, x);
        match (y.abs().as_constant(), tol.as_constant()) {
            (Some(y), Some(tol)) if y <= tol => break,
            (Some(_), Some(_)) => {}
            // traced: searching while |y| > tol
            _ => searching = tol.select_less(y.abs(), searching, S::zero()),
        }
        // keep the better of the two old points
        let closer = y1.abs().select_less(y0.abs(), searching, S::zero());
        x0 = closer.select_positive(x1, x0);
        y0 = closer.select_positive(y1, y0);
        x1 = searching.select_positive(x, x1);
        y1 = searching.select_positive(y, y1);
    }
    let (_, rho_z) = load_from_loaded_radius(p, x, r_omega, omega, gamma, fx, fy, dpi);
    let rho_for_cz = fz.abs().select_positive(rho_z, S::constant(1e-6));
    (rho_z, x, fz / rho_for_cz)
}
