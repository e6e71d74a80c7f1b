//! Rolling resistance moment My: Besselink et al. 2010 eq. A48 (Fz0 prefactor, minus sign in
//! ISO-W); MF 5.2: -R0·Fz·LMY·(QSY1 + QSY2 Fx/Fz0 + QSY3|Vx/V0| + QSY4 (Vx/V0)^4).
//! Plus the reference's low-speed / reversing treatment around kappa = -1.

use super::params::TyreParams;

/// `fz` unclipped load, `kappa` unclipped slip, `gamma` clipped inclination, `vx` forward
/// speed, `p` pressure, `fx` combined longitudinal force.
pub fn rolling_resistance_moment(
    p: &TyreParams,
    fz: f64,
    kappa: f64,
    gamma: f64,
    vx: f64,
    pressure: f64,
    fx: f64,
) -> f64 {
    let r = &p.rolling;
    let r0 = p.dimension.unloaded_radius;
    let fz0 = p.vertical.fnomin;
    let v0 = p.model.longvl;
    let fzmin = p.ranges.fzmin;
    // Below FZMIN the moment fades as Fz·Fz/FZMIN (empirical, TNO/MFeval).
    let fz = if fz < fzmin { fz * (fz / fzmin) } else { fz };
    let vr = vx / v0;
    let mut my = if p.is_mf52() {
        -r0 * fz
            * p.scaling.lmy
            * (r.qsy1 + r.qsy2 * fx / fz0 + r.qsy3 * vr.abs() + r.qsy4 * vr.powi(4))
    } else {
        -r0 * fz0
            * p.scaling.lmy
            * (r.qsy1
                + r.qsy2 * fx / fz0
                + r.qsy3 * vr.abs()
                + r.qsy4 * vr.powi(4)
                + (r.qsy5 + r.qsy6 * fz / fz0) * gamma * gamma)
            * (power(fz / fz0, r.qsy7) * power(pressure / p.operating.nompres, r.qsy8))
        // (A48)
    };
    if vx < 0.0 {
        my = -my;
    }
    // Near kappa = -1 (wheel turning backwards / locked) My fades through sin() (empirical).
    let high = p.model.vxlow / vx.abs() - 1.0;
    let low = -1.0 - p.model.vxlow - high;
    if kappa >= low && kappa <= high {
        let (x0, y0, x1, y1) = (-1.0, 0.0, high, std::f64::consts::FRAC_PI_2);
        let reduction = (y0 * (x1 - kappa) + y1 * (kappa - x0)) / (x1 - x0);
        my *= reduction.sin();
    }
    if kappa < low {
        my = -my;
    }
    if vx == 0.0 {
        my = 0.0;
    }
    my
}

/// x^e; the exponents 0 and 1 (files without the load or pressure dependence) exactly,
/// without `powf`.
#[inline]
fn power(x: f64, e: f64) -> f64 {
    if e == 0.0 {
        1.0
    } else if e == 1.0 {
        x
    } else {
        x.powf(e)
    }
}
