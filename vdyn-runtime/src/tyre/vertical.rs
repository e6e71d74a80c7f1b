//! Vertical behaviour (MF 6.1 equation manual / book A3.3, Besselink et al. 2010 eqs. 1-10):
//! the load-deflection law both ways (Fz from deflection with its stiffness, for the contact;
//! deflection from Fz, as MFeval), effective rolling radius, loaded radius, contact patch.

use super::params::{q_fz1, MfVersion, TyreParams};
use super::vertical_mf62;
use crate::scalar::Scalar;

/// Free-spinning radius R_omega = R0(Q_RE0 + Q_V1 (omega R0/V0)²) (paper eq. 1).
pub fn free_radius<S: Scalar>(p: &TyreParams<S>, omega: S) -> S {
    let r0 = p.dimension.unloaded_radius;
    let v = &p.vertical;
    r0 * (v.q_re0 + v.q_v1 * (omega * r0 / p.model.longvl).squared())
}

/// Vertical stiffness at the pressure, Cz = Cz0(1 + PFZ1 dpi) (paper eq. 5).
pub fn pressure_stiffness<S: Scalar>(p: &TyreParams<S>, dpi: S) -> S {
    p.vertical.vertical_stiffness * (S::one() + p.vertical.pfz1 * dpi)
}

/// Effective rolling radius at load `fz` and wheel speed `omega` (paper eq. 7).
pub fn effective_rolling_radius<S: Scalar>(p: &TyreParams<S>, fz: S, omega: S, dpi: S) -> S {
    let v = &p.vertical;
    let fz0 = v.fnomin;
    let cz = pressure_stiffness(p, dpi);
    free_radius(p, omega)
        - (fz0 / cz) * (v.dreff * (v.breff * fz / fz0).atan() + v.freff * fz / fz0)
}

/// Effective rolling radius and wheel speed when only Vx and kappa are known: the fixed point
/// omega = (1 + kappa)Vx/Re, iterated as the reference does (start 0.965 R0, stop at 1e-9 m,
/// at most 100 updates). On `f64` the loop stops at convergence; a traced scalar runs all the
/// updates, each a select that keeps the converged values (the same numbers).
pub fn rolling_radius_and_speed<S: Scalar>(
    p: &TyreParams<S>,
    fz: S,
    kappa: S,
    vx: S,
    dpi: S,
) -> (S, S) {
    const TOLERANCE: f64 = 1e-9;
    let r0 = p.dimension.unloaded_radius;
    let mut re = r0 * 0.965;
    let mut re_old = r0;
    let mut omega = S::zero();
    for _ in 0..100 {
        let change = (re_old - re).abs();
        // known (f64): stop when converged (or NaN), as the reference's `while`
        if let Some(c) = change.as_constant() {
            if c.is_nan() || c <= TOLERANCE {
                break;
            }
        }
        let iterating = |new: S, old: S| S::constant(TOLERANCE).select_less(change, new, old);
        let omega_new = (kappa * vx + vx) / re; // book (2.5)
        let re_new = effective_rolling_radius(p, fz, omega_new, dpi);
        re_old = iterating(re, re_old);
        omega = iterating(omega_new, omega);
        re = iterating(re_new, re);
    }
    (re, omega)
}

/// The factor of the load-deflection law that does not depend on the deflection:
/// (1 + Q_V2 |omega| R0/V0 - (Q_FCX Fx/Fz0)² - (Q_FCY Fy/Fz0)²)(1 + PFZ1 dpi) Fz0.
fn external_effects<S: Scalar>(p: &TyreParams<S>, omega: S, fx: S, fy: S, dpi: S) -> S {
    let v = &p.vertical;
    let r0 = p.dimension.unloaded_radius;
    let fz0 = v.fnomin;
    (S::one() + v.q_v2 * (r0 / p.model.longvl) * omega.abs()
        - (v.q_fcx * fx / fz0).squared()
        - (v.q_fcy * fy / fz0).squared())
        * (S::one() + v.pfz1 * dpi)
        * fz0
}

/// Normal load of the tyre from its deflection, with stiffness and damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalForce<S = f64> {
    /// Fz >= 0 (N)
    pub fz: S,
    /// dFz/drho (N/m): the tangent vertical stiffness, bottoming included
    pub dfz_drho: S,
    /// dFz/d(rho_dot) (N·s/m): VERTICAL_DAMPING while in contact
    pub dfz_drho_dot: S,
}

/// Fz from the deflection `rho` (m, > 0 in contact) and its rate (book A3.3 / MF 6.1 manual):
/// Fz = ext·(Q_FZ1 + Q_FZ3 γ²) rho/R0 + Q_FZ2 (rho/R0)²) + damping + bottoming, where ext
/// holds the speed, Fx, Fy and pressure terms; bottoming adds BOTTOM_STIFF beyond
/// R0 - RIM_RADIUS - BOTTOM_OFFST. No contact (rho <= 0) gives zero; the total never pulls.
#[allow(clippy::too_many_arguments)]
pub fn vertical_force<S: Scalar>(
    p: &TyreParams<S>,
    rho: S,
    rho_dot: S,
    omega: S,
    gamma: S,
    fx: S,
    fy: S,
    pressure: S,
) -> VerticalForce<S> {
    let v = &p.vertical;
    let r0 = p.dimension.unloaded_radius;
    let dpi = (pressure - p.operating.nompres) / p.operating.nompres;
    let (fz, k) = if p.version == MfVersion::Mf62 {
        // MF 6.2: rho is the free-rolling deflection R_omega - Rl; stiffness by a central
        // difference (the camber terms make the closed form long)
        let r_omega = free_radius(p, omega);
        let load = |rho: S| {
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
        let h = r0 * 1e-7;
        (load(rho), (load(rho + h) - load(rho - h)) / (h * 2.0))
    } else {
        let ext = external_effects(p, omega, fx, fy, dpi);
        let q1 = q_fz1(p) + v.q_fz3 * gamma * gamma;
        let x = rho / r0;
        (
            ext * (q1 * x + v.q_fz2 * x * x),
            ext * (q1 + v.q_fz2 * 2.0 * x) / r0,
        )
    };
    // bottoming beyond R0 - RIM_RADIUS - BOTTOM_OFFST
    let bottoming = r0 - p.dimension.rim_radius - v.bottom_offst;
    let bottomed = |below: S, beyond: S| bottoming.select_less(rho, beyond, below);
    let fz = bottomed(fz, fz + v.bottom_stiff * (rho - bottoming));
    let k = bottomed(k, k + v.bottom_stiff);
    let damped = fz + v.vertical_damping * rho_dot;
    // in contact (rho > 0) and pressing (damped > 0), else no force
    let pressing = |x: S| rho.select_positive(damped.select_positive(x, S::zero()), S::zero());
    VerticalForce {
        fz: pressing(damped),
        dfz_drho: pressing(k),
        dfz_drho_dot: pressing(v.vertical_damping),
    }
}

/// Deflection, loaded radius and secant stiffness Fz/rho for a given load (the inverse of the
/// law above without damping and bottoming, as MFeval `calculateRhoRl61`; MF 6.2: the
/// secant of `vertical_mf62`).
#[allow(clippy::too_many_arguments)]
pub fn deflection_from_load<S: Scalar>(
    p: &TyreParams<S>,
    fz: S,
    omega: S,
    gamma: S,
    fx: S,
    fy: S,
    dpi: S,
    r_omega: S,
) -> (S, S, S) {
    if p.version == MfVersion::Mf62 {
        return vertical_mf62::deflection_from_load(p, fz, r_omega, omega, gamma, fx, fy, dpi);
    }
    let v = &p.vertical;
    let r0 = p.dimension.unloaded_radius;
    let ext = external_effects(p, omega, fx, fy, dpi);
    let (qa, qb, qc) = (v.q_fz2, q_fz1(p) + v.q_fz3 * gamma * gamma, -fz / ext);
    // quadratic in rho/R0, linear without Q_FZ2 (a branch on structure)
    let x = if !qa.is_zero() {
        (-qb + (qb * qb - qa * 4.0 * qc).sqrt()) / (qa * 2.0)
    } else {
        -qc / qb
    };
    let rho = (x * r0).max(S::zero());
    let rl = (r_omega - rho).max(S::zero());
    let rho_for_cz = fz.abs().select_positive(rho, S::constant(1e-6));
    (rho, rl, fz / rho_for_cz)
}

/// Contact patch half length a and half width b (paper eqs. 9, 10; MF 5.2: Q_A1/Q_A2 with
/// the reference's defaults, b = WIDTH/2).
pub fn contact_patch<S: Scalar>(p: &TyreParams<S>, fz: S, dpi: S) -> (S, S) {
    let r0 = p.dimension.unloaded_radius;
    let w = p.dimension.width;
    let v = &p.vertical;
    let cp = &p.contact_patch;
    let ncz = pressure_stiffness(p, dpi);
    let rl = r0 - fz / ncz;
    let bottoming = p.dimension.rim_radius + v.bottom_offst;
    // the load at the rim when the loaded radius is below it
    let fz = (rl - bottoming).select_less(S::zero(), (r0 - bottoming) * ncz, fz);
    if p.is_mf52() {
        let (mut q_a1, mut q_a2) = (cp.q_a1, cp.q_a2);
        if q_a1.is_zero() && q_a2.is_zero() {
            // Defaults of the reference (empirical fit to the stiffness ratio)
            let y = (r0 * v.vertical_stiffness / v.fnomin).log10();
            q_a1 = y * y.squared() * -0.0388 + y * 0.2509 * y - y * 0.6283 + 0.6279;
            q_a2 = q_a1 * 1.693 * q_a1;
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
