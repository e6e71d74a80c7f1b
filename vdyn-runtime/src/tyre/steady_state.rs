//! The steady-state Magic Formula evaluation: forces and moments from (Fz, kappa, alpha,
//! gamma, phit, Vx, p), as MFeval `fullSteadyState`, plus the radii, stiffnesses and
//! relaxation lengths. Scalars only: no allocation.
//!
//! Generic over the scalar: `MagicFormula` (= `MagicFormula<f64>`) is the tyre the generic
//! solver and `vdyn tyre` evaluate; `MagicFormula<S>` with
//! `params: TyreParams::map_coefficients(..)` and `TyreInput<S>` is the same code over a traced
//! scalar (see the module documentation of `tyre`).

use super::aligning::{self, ForcesForMz};
use super::inputs::{Basic, Conditioned, TyreInput};
use super::lateral;
use super::longitudinal;
use super::overturning::overturning_moment;
use super::params::{MfVersion, TyreParams};
use super::relaxation::relaxation;
use super::rolling_resistance::rolling_resistance_moment;
use super::turn_slip::{self, Spin};
use super::use_mode::UseMode;
use super::vertical::{self, VerticalForce};
use crate::scalar::Scalar;

/// All outputs of one evaluation (MFeval's columns; see the data README).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreOutput<S = f64> {
    pub fx: S,
    pub fy: S,
    pub mz: S,
    pub mx: S,
    pub my: S,
    /// Pneumatic trail (m)
    pub t: S,
    /// Residual aligning moment (N·m)
    pub mzr: S,
    pub mux: S,
    pub muy: S,
    /// Longitudinal slip stiffness (N)
    pub kxk: S,
    /// Cornering stiffness (N/rad, negative in ISO-W)
    pub kya: S,
    pub sigma_kappa: S,
    pub sigma_alpha: S,
    /// Carcass longitudinal / lateral stiffness (N/m)
    pub cx: S,
    pub cy: S,
    /// Effective rolling radius (m)
    pub re: S,
    /// Wheel speed (rad/s)
    pub omega: S,
    /// Vertical deflection (m)
    pub rho: S,
    /// Loaded radius (m)
    pub rl: S,
    pub contact_length_2a: S,
    pub contact_width_2b: S,
    /// Secant vertical stiffness Fz/rho (N/m)
    pub cz: S,
    /// dFx/dkappa of the combined-slip force (analytic; 0 where kappa is clipped; with turn
    /// slip the zeta factors are held constant)
    pub dfx_dkappa: S,
    /// dFy/dalpha of the combined-slip force (analytic, same conventions)
    pub dfy_dalpha: S,
}

/// The forces and moments of one evaluation ([`MagicFormula::forces`]): the fields of
/// [`TyreOutput`] of the same names, with the same values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreForces<S = f64> {
    pub fx: S,
    pub fy: S,
    pub mz: S,
    pub mx: S,
    pub my: S,
    pub t: S,
    pub mzr: S,
    pub mux: S,
    pub muy: S,
    pub kxk: S,
    pub kya: S,
    pub omega: S,
    pub dfx_dkappa: S,
    pub dfy_dalpha: S,
}

/// Partial derivatives of the combined-slip forces for tangents (central differences of
/// [`MagicFormula::steady_state`], steps 1e-6 in kappa and alpha).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlipTangent<S = f64> {
    pub dfx_dkappa: S,
    pub dfx_dalpha: S,
    pub dfy_dkappa: S,
    pub dfy_dalpha: S,
    pub dmz_dkappa: S,
    pub dmz_dalpha: S,
}

/// A Magic Formula tyre: its parameters and the road friction it runs on.
#[derive(Debug, Clone, PartialEq)]
pub struct MagicFormula<S = f64> {
    pub params: TyreParams<S>,
    /// Road friction multiplier on LMUX and LMUY (1 = the surface the file was fitted on).
    pub mu_road: S,
}

impl<S: Scalar> MagicFormula<S> {
    pub fn new(params: TyreParams<S>) -> MagicFormula<S> {
        MagicFormula {
            params,
            mu_road: S::one(),
        }
    }

    /// Steady-state forces, moments and extras at one operating point.
    #[inline]
    pub fn steady_state(&self, input: &TyreInput<S>, mode: UseMode) -> TyreOutput<S> {
        let p = &self.params;
        let c = Conditioned::new(p, mode, input);
        let b = Basic::new(p, mode, &c, self.mu_road);
        // Wheel speed: given, or from Vx and kappa (the reference's iteration on Re)
        let (re, omega) = match input.omega {
            // MFeval adds eps to a given omega (keeps R_omega > 0 at omega = 0)
            Some(omega) => (
                vertical::effective_rolling_radius(p, c.u_fz, omega + f64::EPSILON, b.dpi),
                omega + f64::EPSILON,
            ),
            None => vertical::rolling_radius_and_speed(p, c.u_fz, c.u_kappa, c.vx, b.dpi),
        };
        let f = self.forces_at(mode, &c, &b, omega);

        let r_omega = vertical::free_radius(p, omega);
        // MF 6.1/5.2 use Fz raised to FZMIN, MF 6.2 the unclipped load (as the reference)
        let fz_for_deflection = if p.version == MfVersion::Mf62 {
            c.u_fz
        } else {
            c.fz_low_limit
        };
        let (rho, rl, cz) = vertical::deflection_from_load(
            p,
            fz_for_deflection,
            omega,
            c.gamma,
            f.fx,
            f.fy,
            b.dpi,
            r_omega,
        );
        let (a, bw) = vertical::contact_patch(p, c.u_fz, b.dpi);
        let (cx, cy, sigma_kappa, sigma_alpha) = relaxation(p, c.fz, c.gamma, c.p, f.kxk, f.kya);
        TyreOutput {
            fx: f.fx,
            fy: f.fy,
            mz: f.mz,
            mx: f.mx,
            my: f.my,
            t: f.t,
            mzr: f.mzr,
            mux: f.mux,
            muy: f.muy,
            kxk: f.kxk,
            kya: f.kya,
            sigma_kappa,
            sigma_alpha,
            cx,
            cy,
            re,
            omega,
            rho,
            rl,
            contact_length_2a: a * 2.0,
            contact_width_2b: bw * 2.0,
            cz,
            dfx_dkappa: f.dfx_dkappa,
            dfy_dalpha: f.dfy_dalpha,
        }
    }

    /// The forces, moments and slip slopes of [`MagicFormula::steady_state`] alone (what a
    /// vehicle model needs at every evaluation): the same numbers, without the radii,
    /// contact patch, carcass stiffnesses and relaxation lengths (and, when the wheel speed
    /// is given, without the effective rolling radius).
    #[inline]
    pub fn forces(&self, input: &TyreInput<S>, mode: UseMode) -> TyreForces<S> {
        self.forces_on_road(input, mode, S::one())
    }

    /// [`MagicFormula::forces`] on a road whose friction is `road_mu` times that of the
    /// surface the file was fitted on (a friction region of the road): LMUX* and LMUY* get
    /// `mu_road · road_mu` (4.E7). `road_mu = 1` gives exactly [`MagicFormula::forces`].
    #[inline]
    pub fn forces_on_road(&self, input: &TyreInput<S>, mode: UseMode, road_mu: S) -> TyreForces<S> {
        let p = &self.params;
        let c = Conditioned::new(p, mode, input);
        let b = Basic::new(p, mode, &c, self.mu_road * road_mu);
        let omega = match input.omega {
            Some(omega) => omega + f64::EPSILON, // as in `steady_state`
            None => vertical::rolling_radius_and_speed(p, c.u_fz, c.u_kappa, c.vx, b.dpi).1,
        };
        self.forces_at(mode, &c, &b, omega)
    }

    /// Forces and moments from the conditioned inputs, the basic quantities and the wheel
    /// speed `omega`.
    #[inline]
    fn forces_at(
        &self,
        mode: UseMode,
        c: &Conditioned<S>,
        b: &Basic<S>,
        omega: S,
    ) -> TyreForces<S> {
        let p = &self.params;
        let spin_state = mode.turn_slip.then(|| Spin::new(p, c, b.dfz, omega));
        let spin = spin_state.as_ref();
        let zeta1 = spin.map_or(S::one(), |s| turn_slip::zeta1(p, b.dfz, c.kappa, s.phi));

        let pure_x = longitudinal::pure_longitudinal(p, mode, c, b, zeta1);
        let pure_y = lateral::pure_lateral(p, mode, c, b, b.gamma_star, spin, true);
        let (gxa, dgxa) =
            longitudinal::gxa_with_slope(p, mode, c.kappa, b.alpha_star, b.gamma_star, b.dfz);
        let fx = gxa * pure_x.fx0; // (4.E50)
        let dfx_dkappa = (dgxa * pure_x.fx0 + gxa * pure_x.dfx0_dkappa) * c.dkappa_dinput;
        let lat = lateral::combined_lateral(p, mode, c, b, &pure_y);
        let mx = overturning_moment(p, c.fz, c.gamma, lat.fy, b.dpi);
        let my = rolling_resistance_moment(p, c.u_fz, c.u_kappa, c.gamma, c.vx, c.p, fx);
        let mz = aligning::aligning_moment(
            p,
            mode,
            c,
            b,
            spin,
            ForcesForMz {
                pure_lateral: &pure_y,
                kxk: pure_x.kxk,
                fx,
                fy: lat.fy,
                svyk: lat.svyk,
                gyk: lat.gyk,
            },
        );
        let muy = if mode.limit_checks {
            pure_y.muy.abs()
        } else {
            pure_y.muy
        };
        TyreForces {
            fx,
            fy: lat.fy,
            mz: mz.mz,
            mx,
            my,
            t: mz.t,
            mzr: mz.mzr,
            mux: pure_x.mux,
            muy,
            kxk: pure_x.kxk,
            kya: pure_y.kya,
            omega,
            dfx_dkappa,
            dfy_dalpha: lat.dfy_dalpha_star * b.dalpha_star * c.dalpha_dinput,
        }
    }

    /// dFx, dFy, dMz with respect to kappa and alpha at `input` (central differences).
    pub fn slip_tangent(&self, input: &TyreInput<S>, mode: UseMode) -> SlipTangent<S> {
        const H: f64 = 1e-6;
        let at = |dk: f64, da: f64| {
            let mut i = *input;
            i.kappa = i.kappa + dk;
            i.alpha = i.alpha + da;
            self.steady_state(&i, mode)
        };
        let (kp, km) = (at(H, 0.0), at(-H, 0.0));
        let (ap, am) = (at(0.0, H), at(0.0, -H));
        let d = |plus: S, minus: S| (plus - minus) / (2.0 * H);
        SlipTangent {
            dfx_dkappa: d(kp.fx, km.fx),
            dfx_dalpha: d(ap.fx, am.fx),
            dfy_dkappa: d(kp.fy, km.fy),
            dfy_dalpha: d(ap.fy, am.fy),
            dmz_dkappa: d(kp.mz, km.mz),
            dmz_dalpha: d(ap.mz, am.mz),
        }
    }

    /// Normal load from the deflection (for the contact model), with dFz/drho.
    /// `omega` wheel speed, `fx`, `fy` the current horizontal forces, `pressure` <= 0 = INFLPRES.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn vertical_force(
        &self,
        rho: S,
        rho_dot: S,
        omega: S,
        gamma: S,
        fx: S,
        fy: S,
        pressure: S,
    ) -> VerticalForce<S> {
        let pressure = pressure.select_positive(pressure, self.params.operating.inflpres);
        vertical::vertical_force(&self.params, rho, rho_dot, omega, gamma, fx, fy, pressure)
    }
}
