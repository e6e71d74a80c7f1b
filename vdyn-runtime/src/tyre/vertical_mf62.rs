//! MF 6.2 load-deflection law (MF-Tyre/MF-Swift 6.2 equation manual, as MFeval
//! `calculateFz62`): the 6.1 law plus the camber deflection (Q_CAM1-3), the camber/lateral-force
//! asymmetry (Q_FYS1-3) and the deflection-dependent lateral-force term (Q_FCY2). With those
//! coefficients zero it is the 6.1 law. Its inverse (load given) is MFeval's secant on Rl.

use super::params::TyreParams;
use super::vertical::q_fz1;

/// (Fz, rho_z) for the loaded radius `rl`; `r_omega` the free-spinning radius.
#[allow(clippy::too_many_arguments)]
pub fn load_from_loaded_radius(
    p: &TyreParams,
    rl: f64,
    r_omega: f64,
    omega: f64,
    gamma: f64,
    fx: f64,
    fy: f64,
    dpi: f64,
) -> (f64, f64) {
    let v = &p.vertical;
    let r0 = p.dimension.unloaded_radius;
    let fz0 = v.fnomin;
    let ratio = rl / r_omega;
    // asymmetric effect of camber and lateral force
    let sfyg = (v.q_fys1 + v.q_fys2 * ratio + v.q_fys3 * ratio * ratio) * gamma;
    let rho_zfr = (r_omega - rl).max(0.0); // free-rolling deflection
    let rtw = (1.075 - 0.5 * p.dimension.aspect_ratio) * p.dimension.width; // reference tread width
    let cam_rl = (v.q_cam1 * rl + v.q_cam2 * rl * rl) * gamma;
    let cam_ro = (v.q_cam1 * r_omega + v.q_cam2 * r_omega * r_omega) * gamma;
    let mut rho_zg = cam_rl * cam_rl * (rtw / 8.0) * gamma.tan().abs() / (cam_ro * cam_ro)
        - v.q_cam3 * rho_zfr * gamma.abs(); // deflection due to camber
    if rho_zg.is_nan() {
        rho_zg = 0.0; // 0/0 without camber
    }
    let rho_z = (rho_zfr + rho_zg).max(1e-12);
    let lateral = (rho_z / r0).powf(v.q_fcy2) * v.q_fcy * (fy - sfyg) / fz0;
    let fcorr = (1.0 + v.q_v2 * (r0 / p.model.longvl) * omega.abs()
        - (v.q_fcx * fx / fz0).powi(2)
        - lateral * lateral)
        * (1.0 + v.pfz1 * dpi);
    let x = rho_z / r0;
    (fcorr * (q_fz1(p) * x + v.q_fz2 * x * x) * fz0, rho_z)
}

/// (rho_z, Rl, Fz/rho_z) for the load `fz`: the secant iteration of MFeval on Rl (start
/// 0.95 R0 and R0, tolerance 1e-6·FNOMIN, at most 20 evaluations).
#[allow(clippy::too_many_arguments)]
pub fn deflection_from_load(
    p: &TyreParams,
    fz: f64,
    r_omega: f64,
    omega: f64,
    gamma: f64,
    fx: f64,
    fy: f64,
    dpi: f64,
) -> (f64, f64, f64) {
    let r0 = p.dimension.unloaded_radius;
    let tol = p.vertical.fnomin * 1e-6;
    let residual =
        |rl: f64| load_from_loaded_radius(p, rl, r_omega, omega, gamma, fx, fy, dpi).0 - fz;
    let (mut x0, mut x1) = (0.95 * r0, r0);
    let (mut y0, mut y1) = (residual(x0), residual(x1));
    let mut x = x1;
    for _ in 3..=20 {
        x = x1 - (x1 - x0) / (y1 - y0) * y1;
        let y = residual(x);
        if y.abs() <= tol {
            break;
        }
        if y1.abs() < y0.abs() {
            x0 = x1;
            y0 = y1;
        }
        x1 = x;
        y1 = y;
    }
    let (_, rho_z) = load_from_loaded_radius(p, x, r_omega, omega, gamma, fx, fy, dpi);
    let rho_for_cz = if fz == 0.0 { 1e-6 } else { rho_z };
    (rho_z, x, fz / rho_for_cz)
}
