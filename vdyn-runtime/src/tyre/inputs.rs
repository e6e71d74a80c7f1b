//! Input conditioning and the basic quantities shared by every force and moment: the limit
//! checks and low-speed reductions of the use mode (MFeval `parseInputs`), then book
//! 4.E1-4.E8 (normalised load and pressure, alpha*, gamma*, alpha', friction scalings).

use super::params::TyreParams;
use super::use_mode::UseMode;
use crate::scalar::Scalar;
use std::f64::consts::PI;

/// One operating point, ISO-W, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreInput<S = f64> {
    /// Normal load (N, positive)
    pub fz: S,
    /// Longitudinal slip ratio
    pub kappa: S,
    /// Slip angle (rad)
    pub alpha: S,
    /// Inclination angle (rad)
    pub gamma: S,
    /// Turn slip (1/m)
    pub phit: S,
    /// Forward speed of the wheel centre (m/s)
    pub vx: S,
    /// Inflation pressure (Pa); <= 0 means INFLPRES of the file
    pub p: S,
    /// Wheel spin speed (rad/s) when the caller knows it (a vehicle model does); `None`:
    /// found from Vx and kappa by the fixed point omega = (1 + kappa)Vx/Re, as MFeval.
    pub omega: Option<S>,
}

impl TyreInput {
    /// An operating point at the file's inflation pressure, wheel speed from Vx and kappa.
    pub fn new(fz: f64, kappa: f64, alpha: f64, gamma: f64, phit: f64, vx: f64) -> TyreInput {
        TyreInput {
            fz,
            kappa,
            alpha,
            gamma,
            phit,
            vx,
            p: 0.0,
            omega: None,
        }
    }
}

/// Numerical guard of the book (4.E6a), added with the sign of the quantity beside it.
pub const EPSILON: f64 = 1e-6;

/// sign() with sign(0) = +1 (the book's guards against division by zero).
#[inline]
pub fn sign_nonzero<S: Scalar>(x: S) -> S {
    x.select_less(S::zero(), S::constant(-1.0), S::one())
}

/// sign() with sign(0) = 0 (MATLAB's, where the reference uses it plainly).
#[inline]
pub fn sign_or_zero<S: Scalar>(x: S) -> S {
    x.select_positive(
        S::one(),
        x.select_less(S::zero(), S::constant(-1.0), S::zero()),
    )
}

/// `f64::clamp` as selects: `lo` below `lo`, `hi` above `hi`, else `x` (NaN stays NaN, and
/// bounds in the wrong order do not panic).
#[inline]
pub fn clamp<S: Scalar>(x: S, lo: S, hi: S) -> S {
    x.select_less(lo, lo, hi.select_less(x, hi, x))
}

/// The inputs after the use mode's checks, plus the unclipped ones some outputs use.
#[derive(Debug, Clone, Copy)]
pub struct Conditioned<S = f64> {
    pub fz: S,
    /// Fz raised to FZMIN (limit checks on) for the moment equations.
    pub fz_low_limit: S,
    pub kappa: S,
    pub alpha: S,
    pub gamma: S,
    pub phit: S,
    /// Forward speed of the contact centre (never clipped).
    pub vx: S,
    pub p: S,
    /// Unclipped load (Fz < 0 set to 0), slip ratio.
    pub u_fz: S,
    pub u_kappa: S,
    /// Below VXLOW (limit checks on): 1 - 0.5(1 + cos(pi Vx/VXLOW)), the smooth fade of the
    /// shifts; else exactly 1 (the shifts are multiplied by it either way).
    pub reduction_smooth: S,
    /// d(kappa)/d(input kappa): 1, the low-speed reduction, or 0 where clipped.
    pub dkappa_dinput: S,
    /// d(alpha)/d(input alpha): 1, the low-speed reduction's derivative, or 0 where clipped.
    pub dalpha_dinput: S,
}

impl<S: Scalar> Conditioned<S> {
    /// MFeval `parseInputs` for steady state.
    pub fn new(params: &TyreParams<S>, mode: UseMode, input: &TyreInput<S>) -> Conditioned<S> {
        let TyreInput {
            fz,
            kappa,
            alpha,
            gamma,
            phit,
            vx,
            p,
            ..
        } = *input;
        let fz = fz.max(S::zero());
        let p = p.select_positive(p, params.operating.inflpres);
        let mut c = Conditioned {
            fz,
            fz_low_limit: fz,
            kappa,
            alpha,
            gamma,
            phit,
            vx,
            p,
            u_fz: fz,
            u_kappa: kappa,
            reduction_smooth: S::one(),
            dkappa_dinput: S::one(),
            dalpha_dinput: S::one(),
        };
        if !mode.limit_checks {
            return c;
        }
        let r = &params.ranges;
        let vxlow = params.model.vxlow;
        // Empirical in MFeval (matches TNO): turn slip seen by the contact is phit·cos(alpha).
        c.phit = phit * alpha.cos();
        // Low speed, |Vx| <= VXLOW: kappa and phit scale with |Vx|/VXLOW, the shifts fade
        // (elsewhere both factors are exactly 1)
        let reduction_linear = vxlow.select_less(vx.abs(), S::one(), (vx / vxlow).abs());
        c.reduction_smooth = vxlow.select_less_with(vx.abs(), S::one, || {
            S::one() - (S::one() + (vx * PI / vxlow).cos()) * 0.5
        });
        c.phit *= reduction_linear;
        c.kappa *= reduction_linear;
        c.dkappa_dinput = reduction_linear;
        c.phit = vx.select_less(S::zero(), -c.phit, c.phit);
        let tan_alpha = alpha.tan();
        let vsy = tan_alpha * vx;
        let speed_sum = vx.abs() + vsy.abs();
        let dvsy = vx * (S::one() + tan_alpha * tan_alpha); // d(vsy)/d(alpha)
        c.dalpha_dinput = speed_sum.select_less(
            vxlow,
            speed_sum / vxlow + alpha * sign_or_zero(vsy) * dvsy / vxlow,
            c.dalpha_dinput,
        );
        c.alpha = speed_sum.select_less(vxlow, c.alpha * (speed_sum / vxlow), c.alpha);
        let zero_outside = |x: S, lo: S, hi: S, slope: S| {
            x.select_less(lo, S::zero(), hi.select_less(x, S::zero(), slope))
        };
        c.dalpha_dinput = zero_outside(c.alpha, r.alpmin, r.alpmax, c.dalpha_dinput);
        c.dkappa_dinput = zero_outside(c.kappa, r.kpumin, r.kpumax, c.dkappa_dinput);
        c.alpha = clamp(c.alpha, r.alpmin, r.alpmax);
        c.gamma = clamp(c.gamma, r.cammin, r.cammax);
        c.fz = c.fz.min(r.fzmax);
        c.fz_low_limit = c.fz.max(r.fzmin);
        c.p = clamp(c.p, r.presmin, r.presmax);
        c.kappa = clamp(c.kappa, r.kpumin, r.kpumax);
        c
    }
}

/// Book 4.E1-4.E8 at one operating point.
#[derive(Debug, Clone, Copy)]
pub struct Basic<S = f64> {
    /// Fz0' = LFZO·Fz0 (4.E1)
    pub fz0_prime: S,
    /// (4.E2a)
    pub dfz: S,
    /// (4.E2b)
    pub dpi: S,
    pub alpha_star: S,
    /// d(alpha*)/d(alpha) (1, or sec²(alpha)·sgn(Vx) with the book definition)
    pub dalpha_star: S,
    pub gamma_star: S,
    /// cos(alpha') = Vcx/Vc' (4.E6)
    pub cos_alpha_prime: S,
    /// LMUX*, LMUY* (4.E7 with LMUV = 0, road friction included)
    pub lmux_star: S,
    pub lmuy_star: S,
    /// LMUX', LMUY' (4.E8 with A_mu = 1: equal to the starred ones, as in TNO)
    pub lmux_prime: S,
    pub lmuy_prime: S,
}

impl<S: Scalar> Basic<S> {
    pub fn new(params: &TyreParams<S>, mode: UseMode, c: &Conditioned<S>, mu_road: S) -> Basic<S> {
        let fz0_prime = params.scaling.lfzo * params.vertical.fnomin; // (4.E1)
        let dfz = (c.fz - fz0_prime) / fz0_prime; // (4.E2a)
        let nompres = params.operating.nompres;
        let dpi = (c.p - nompres) / nompres; // (4.E2b)
        let tan_alpha = c.alpha.tan();
        let (alpha_star, dalpha_star, gamma_star) = if mode.alpha_star {
            let sv = sign_or_zero(c.vx);
            (
                tan_alpha * sv,
                (S::one() + tan_alpha * tan_alpha) * sv,
                c.gamma.sin(),
            ) // (4.E3), (4.E4)
        } else {
            (c.alpha, S::one(), c.gamma)
        };
        // (4.E6): the reference takes cos(acos(Vcx/Vc')); Vc' > |Vcx|, so the ratio is in
        // [-1, 1] and cos(acos(.)) is the ratio itself
        let vcy = tan_alpha * c.vx.abs(); // (2.12), ISO sign
        let vc = (c.vx * c.vx + vcy * vcy).sqrt();
        let vc_prime = vc + sign_nonzero(vc) * EPSILON; // (4.E6a)
        let cos_alpha_prime = c.vx / vc_prime;
        let lmux_star = params.scaling.lmux * mu_road; // (4.E7), LMUV = 0
        let lmuy_star = params.scaling.lmuy * mu_road;
        const A_MU: f64 = 1.0; // TNO; the book suggests 10
        let lmux_prime = lmux_star * A_MU / (lmux_star * (A_MU - 1.0) + 1.0); // (4.E8)
        let lmuy_prime = lmuy_star * A_MU / (lmuy_star * (A_MU - 1.0) + 1.0);
        Basic {
            fz0_prime,
            dfz,
            dpi,
            alpha_star,
            dalpha_star,
            gamma_star,
            cos_alpha_prime,
            lmux_star,
            lmuy_star,
            lmux_prime,
            lmuy_prime,
        }
    }
}

/// The Magic Formula sine version y = D sin(C atan(Bx - E(Bx - atan Bx))) without D.
#[inline]
pub fn magic_sine<S: Scalar>(b: S, c: S, e: S, x: S) -> S {
    let bx = b * x;
    (c * (bx - e * (bx - bx.atan())).atan()).sin()
}

/// The cosine version cos(C atan(Bx - E(Bx - atan Bx))) (weighting functions, trail).
#[inline]
pub fn magic_cosine<S: Scalar>(b: S, c: S, e: S, x: S) -> S {
    let bx = b * x;
    (c * (bx - e * (bx - bx.atan())).atan()).cos()
}

/// [`magic_sine`] and its slope d/dx (E held constant) together: the two atan and the
/// angle are shared, sin and cos of the one angle.
#[inline]
pub fn magic_sine_with_slope<S: Scalar>(b: S, c: S, e: S, x: S) -> (S, S) {
    let bx = b * x;
    let phi = bx - e * (bx - bx.atan());
    let angle = c * phi.atan();
    let (sine, cosine) = (angle.sin(), angle.cos());
    let slope = cosine * c / (S::one() + phi * phi) * (b - e * (b - b / (S::one() + bx * bx)));
    (sine, slope)
}

/// [`magic_cosine`] and its slope d/dB (E held constant) together, as
/// [`magic_sine_with_slope`].
#[inline]
pub fn magic_cosine_with_slope<S: Scalar>(b: S, c: S, e: S, x: S) -> (S, S) {
    let bx = b * x;
    let psi = bx - e * (bx - bx.atan());
    let angle = c * psi.atan();
    let (sine, cosine) = (angle.sin(), angle.cos());
    let slope = -sine * c / (S::one() + psi * psi) * (x - e * (x - x / (S::one() + bx * bx)));
    (cosine, slope)
}

/// cos(atan(a x)) = 1/√(1 + (a x)²) (an identity: no transcendental) and its slope
/// d/dx = −a² x / (1 + (a x)²)^(3/2).
#[inline]
pub fn cos_atan_with_slope<S: Scalar>(a: S, x: S) -> (S, S) {
    let ax = a * x;
    let root = (S::one() + ax * ax).sqrt();
    let cosine = S::one() / root;
    (cosine, -a * ax * cosine * cosine * cosine)
}

/// cos(C atan x); for C = 1 (the residual moment without turn slip: a constant, so a
/// branch on structure) the identity 1/√(1 + x²).
#[inline]
pub fn cos_c_atan<S: Scalar>(c: S, x: S) -> S {
    if c.as_constant() == Some(1.0) {
        S::one() / (S::one() + x * x).sqrt()
    } else {
        (c * x.atan()).cos()
    }
}

/// Clip a curvature factor to <= 1 when the limit checks are on (book "(<= 1)").
#[inline]
pub fn limit_curvature<S: Scalar>(e: S, mode: UseMode) -> S {
    if mode.limit_checks {
        S::one().select_less(e, S::one(), e)
    } else {
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The readable forms the fused functions replace: each quantity on its own.
    fn magic_sine_dx(b: f64, c: f64, e: f64, x: f64) -> f64 {
        let bx = b * x;
        let phi = bx - e * (bx - bx.atan());
        (c * phi.atan()).cos() * c / (1.0 + phi * phi) * (b - e * (b - b / (1.0 + bx * bx)))
    }

    fn magic_cosine_db(b: f64, c: f64, e: f64, x: f64) -> f64 {
        let bx = b * x;
        let psi = bx - e * (bx - bx.atan());
        -(c * psi.atan()).sin() * c / (1.0 + psi * psi) * (x - e * (x - x / (1.0 + bx * bx)))
    }

    const SHAPES: [(f64, f64, f64); 4] = [
        (10.0, 1.6, 0.3),
        (-16.0, 0.94, -1.27),
        (25.0, 1.0, 0.0),
        (3.0, 2.7, 0.9),
    ];

    #[test]
    fn fused_magic_formula_equals_its_separate_terms() {
        for (b, c, e) in SHAPES {
            for k in -20..=20 {
                let x = 0.013 * k as f64;
                let (sine, dsine) = magic_sine_with_slope(b, c, e, x);
                assert_eq!(sine, magic_sine(b, c, e, x));
                assert_eq!(dsine, magic_sine_dx(b, c, e, x));
                let (cosine, dcosine) = magic_cosine_with_slope(b, c, e, x);
                assert_eq!(cosine, magic_cosine(b, c, e, x));
                assert_eq!(dcosine, magic_cosine_db(b, c, e, x));
            }
        }
    }

    #[test]
    fn slopes_match_central_differences() {
        let h = 1e-6;
        for (b, c, e) in SHAPES {
            for k in -20..=20 {
                let x = 0.013 * k as f64 + 0.001;
                let fd = (magic_sine(b, c, e, x + h) - magic_sine(b, c, e, x - h)) / (2.0 * h);
                assert!((magic_sine_with_slope(b, c, e, x).1 - fd).abs() < 1e-6 * (1.0 + fd.abs()));
                let fd = (magic_cosine(b + h, c, e, x) - magic_cosine(b - h, c, e, x)) / (2.0 * h);
                let slope = magic_cosine_with_slope(b, c, e, x).1;
                assert!((slope - fd).abs() < 1e-7 * (1.0 + fd.abs()), "{slope} {fd}");
                let a = b;
                let (cosine, slope) = cos_atan_with_slope(a, x);
                assert!((cosine - (a * x).atan().cos()).abs() < 1e-15);
                let fd = ((a * (x + h)).atan().cos() - (a * (x - h)).atan().cos()) / (2.0 * h);
                assert!((slope - fd).abs() < 1e-7 * (1.0 + fd.abs()), "{slope} {fd}");
            }
        }
    }

    #[test]
    fn cos_c_atan_is_cos_of_c_atan() {
        for c in [1.0, 0.93, 1.2] {
            for k in -20..=20 {
                let x = 0.37 * k as f64;
                assert!((cos_c_atan(c, x) - (c * x.atan()).cos()).abs() < 1e-15);
            }
        }
    }
}
