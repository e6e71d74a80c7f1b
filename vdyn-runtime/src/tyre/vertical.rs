//! Vertical behaviour (MF 6.1 equation manual / book A3.3, Besselink et al. 2010 eqs. 1-10):
//! the load-deflection law both ways (Fz from deflection with its stiffness, for the contact;
//! deflection from Fz, as MFeval), effective rolling radius, loaded radius, contact patch.

use super::params::{MfVersion, TyreParams};
use super::vertical_mf62;

/// Free-spinning radius R_omega = R0(Q_RE0 + Q_V1 (omega R0/V0)²) (paper eq. 1).
pub fn free_radius(p: &TyreParams, omega: f64) -> f64 {
    let r0 = p.dimension.unloaded_radius;
    let v = &p.vertical;
    r0 * (v.q_re0 + v.q_v1 * (omega * r0 / p.model.longvl).powi(2))
}

/// Vertical stiffness at the pressure, Cz = Cz0(1 + PFZ1 dpi) (paper eq. 5).
pub fn pressure_stiffness(p: &TyreParams, dpi: f64) -> f64 {
    p.vertical.vertical_stiffness * (1.0 + p.vertical.pfz1 * dpi)
}

/// Effective rolling radius at load `fz` and wheel speed `omega` (paper eq. 7).
pub fn effective_rolling_radius(p: &TyreParams, fz: f64, omega: f64, dpi: f64) -> f64 {
    let v = &p.vertical;
    let fz0 = v.fnomin;
    let cz = pressure_stiffness(p, dpi);
    free_radius(p, omega)
        - (fz0 / cz) * (v.dreff * (v.breff * fz / fz0).atan() + v.freff * fz / fz0)
}

/// Effective rolling radius and wheel speed when only Vx and kappa are known: the fixed point
/// omega = (1 + kappa)Vx/Re, iterated as the reference does (start 0.965 R0, stop at 1e-9 m).
pub fn rolling_radius_and_speed(
    p: &TyreParams,
    fz: f64,
    kappa: f64,
    vx: f64,
    dpi: f64,
) -> (f64, f64) {
    let r0 = p.dimension.unloaded_radius;
    let mut re = 0.965 * r0;
    let mut re_old = r0;
    let mut omega = 0.0;
    let mut iterations = 0;
    while (re_old - re).abs() > 1e-9 && iterations < 100 {
        re_old = re;
        omega = (kappa * vx + vx) / re; // book (2.5)
        re = effective_rolling_radius(p, fz, omega, dpi);
        iterations += 1;
    }
    (re, omega)
}

/// Q_FZ1 from the vertical stiffness at nominal load (paper eq. 4).
pub fn q_fz1(p: &TyreParams) -> f64 {
    let v = &p.vertical;
    ((v.vertical_stiffness * p.dimension.unloaded_radius / v.fnomin).powi(2) - 4.0 * v.q_fz2).sqrt()
}

/// The factor of the load-deflection law that does not depend on the deflection:
/// (1 + Q_V2 |omega| R0/V0 - (Q_FCX Fx/Fz0)² - (Q_FCY Fy/Fz0)²)(1 + PFZ1 dpi) Fz0.
fn external_effects(p: &TyreParams, omega: f64, fx: f64, fy: f64, dpi: f64) -> f64 {
    let v = &p.vertical;
    let r0 = p.dimension.unloaded_radius;
    let fz0 = v.fnomin;
    (1.0 + v.q_v2 * (r0 / p.model.longvl) * omega.abs()
        - (v.q_fcx * fx / fz0).powi(2)
        - (v.q_fcy * fy / fz0).powi(2))
        * (1.0 + v.pfz1 * dpi)
        * fz0
}

/// Normal load of the tyre from its deflection, with stiffness and damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalForce {
    /// Fz >= 0 (N)
    pub fz: f64,
    /// dFz/drho (N/m): the tangent vertical stiffness, bottoming included
    pub dfz_drho: f64,
    /// dFz/d(rho_dot) (N·s/m): VERTICAL_DAMPING while in contact
    pub dfz_drho_dot: f64,
}

/// Fz from the deflection `rho` (m, > 0 in contact) and its rate (book A3.3 / MF 6.1 manual):
/// Fz = ext·(Q_FZ1 + Q_FZ3 γ²) rho/R0 + Q_FZ2 (rho/R0)²) + damping + bottoming, where ext
/// holds the speed, Fx, Fy and pressure terms; bottoming adds BOTTOM_STIFF beyond
/// R0 - RIM_RADIUS - BOTTOM_OFFST. No contact (rho <= 0) gives zero; the total never pulls.
#[allow(clippy::too_many_arguments)]
pub fn vertical_force(
    p: &TyreParams,
    rho: f64,
    rho_dot: f64,
    omega: f64,
    gamma: f64,
    fx: f64,
    fy: f64,
    pressure: f64,
) -> VerticalForce {
    if rho <= 0.0 {
        return VerticalForce {
            fz: 0.0,
            dfz_drho: 0.0,
            dfz_drho_dot: 0.0,
        };
    }
    let v = &p.vertical;
    let r0 = p.dimension.unloaded_radius;
    let dpi = (pressure - p.operating.nompres) / p.operating.nompres;
    let (mut fz, mut k) = if p.version == MfVersion::Mf62 {
        // MF 6.2: rho is the free-rolling deflection R_omega - Rl; stiffness by a central
        // difference (the camber terms make the closed form long)
        let r_omega = free_radius(p, omega);
        let load = |rho: f64| {
            vertical_mf62::load_from_loaded_radius(
                p,
                r_omega - rho,
                r_omega,
                omega,
                gamma,
                fx,
                fy,
                dpi,
            )
            .0
        };
        let h = 1e-7 * r0;
        (load(rho), (load(rho + h) - load(rho - h)) / (2.0 * h))
    } else {
        let ext = external_effects(p, omega, fx, fy, dpi);
        let q1 = q_fz1(p) + v.q_fz3 * gamma * gamma;
        let x = rho / r0;
        (
            ext * (q1 * x + v.q_fz2 * x * x),
            ext * (q1 + 2.0 * v.q_fz2 * x) / r0,
        )
    };
    let bottoming = r0 - p.dimension.rim_radius - v.bottom_offst;
    if rho > bottoming {
        fz += v.bottom_stiff * (rho - bottoming);
        k += v.bottom_stiff;
    }
    let damped = fz + v.vertical_damping * rho_dot;
    if damped <= 0.0 {
        return VerticalForce {
            fz: 0.0,
            dfz_drho: 0.0,
            dfz_drho_dot: 0.0,
        };
    }
    VerticalForce {
        fz: damped,
        dfz_drho: k,
        dfz_drho_dot: v.vertical_damping,
    }
}

/// Deflection, loaded radius and secant stiffness Fz/rho for a given load (the inverse of the
/// law above without damping and bottoming, as MFeval `calculateRhoRl61`; MF 6.2: the
/// secant of `vertical_mf62`).
#[allow(clippy::too_many_arguments)]
pub fn deflection_from_load(
    p: &TyreParams,
    fz: f64,
    omega: f64,
    gamma: f64,
    fx: f64,
    fy: f64,
    dpi: f64,
    r_omega: f64,
) -> (f64, f64, f64) {
    if p.version == MfVersion::Mf62 {
        return vertical_mf62::deflection_from_load(p, fz, r_omega, omega, gamma, fx, fy, dpi);
    }
    let v = &p.vertical;
    let r0 = p.dimension.unloaded_radius;
    let ext = external_effects(p, omega, fx, fy, dpi);
    let (qa, qb, qc) = (v.q_fz2, q_fz1(p) + v.q_fz3 * gamma * gamma, -fz / ext);
    let x = if qa != 0.0 {
        (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)
    } else {
        -qc / qb
    };
    let rho = (x * r0).max(0.0);
    let rl = (r_omega - rho).max(0.0);
    let rho_for_cz = if fz == 0.0 { 1e-6 } else { rho };
    (rho, rl, fz / rho_for_cz)
}

/// Contact patch half length a and half width b (paper eqs. 9, 10; MF 5.2: Q_A1/Q_A2 with
/// the reference's defaults, b = WIDTH/2).
pub fn contact_patch(p: &TyreParams, fz: f64, dpi: f64) -> (f64, f64) {
    let r0 = p.dimension.unloaded_radius;
    let w = p.dimension.width;
    let v = &p.vertical;
    let cp = &p.contact_patch;
    let ncz = pressure_stiffness(p, dpi);
    let rl = r0 - fz / ncz;
    let bottoming = p.dimension.rim_radius + v.bottom_offst;
    let fz = if rl - bottoming < 0.0 {
        (r0 - bottoming) * ncz
    } else {
        fz
    };
    if p.is_mf52() {
        let (mut q_a1, mut q_a2) = (cp.q_a1, cp.q_a2);
        if q_a1 == 0.0 && q_a2 == 0.0 {
            // Defaults of the reference (empirical fit to the stiffness ratio)
            let y = (r0 * v.vertical_stiffness / v.fnomin).log10();
            q_a1 = -0.0388 * y.powi(3) + 0.2509 * y * y - 0.6283 * y + 0.6279;
            q_a2 = 1.693 * q_a1 * q_a1;
        }
        let f = fz / v.fnomin;
        (r0 * (q_a2 * f + q_a1 * f.sqrt()), w / 2.0)
    } else {
        let f = fz / (ncz * r0);
        (
            r0 * (cp.q_ra2 * f + cp.q_ra1 * f.sqrt()),
            w * (cp.q_rb2 * f + cp.q_rb1 * f.cbrt()),
        )
    }
}
