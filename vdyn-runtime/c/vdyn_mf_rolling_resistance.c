/* Rolling resistance moment My (vdyn-runtime/src/tyre/rolling_resistance.rs): Besselink et al.
 * 2010 eq. A48; MF 5.2: -R0·Fz·LMY·(QSY1 + QSY2 Fx/Fz0 + QSY3|Vx/V0| + QSY4 (Vx/V0)^4); plus
 * the reference's low-speed / reversing treatment around kappa = -1. */

#include "vdyn_mf_internal.h"

double vdyn_mf_rolling_resistance_moment(const vdyn_mf *p, double fz, double kappa, double gamma,
                                         double vx, double pressure, double fx)
{
    double r0 = p->unloaded_radius, fz0 = p->fnomin, v0 = p->longvl, fzmin = p->fzmin;
    double vr, vr2, vr4, my, high, low;
    /* Below FZMIN the moment fades as Fz·Fz/FZMIN (empirical, TNO/MFeval). */
    if (fz < fzmin) {
        fz = fz * (fz / fzmin);
    }
    vr = vx / v0;
    vr2 = vr * vr;
    vr4 = vr2 * vr2;
    if (vdyn_mf_is_mf52(p)) {
        my = -r0 * fz * p->lmy *
             (p->qsy1 + p->qsy2 * fx / fz0 + p->qsy3 * fabs(vr) + p->qsy4 * vr4);
    } else {
        my = -r0 * fz0 * p->lmy *
             (p->qsy1 + p->qsy2 * fx / fz0 + p->qsy3 * fabs(vr) + p->qsy4 * vr4 +
              (p->qsy5 + p->qsy6 * fz / fz0) * gamma * gamma) *
             (pow(fz / fz0, p->qsy7) * pow(pressure / p->nompres, p->qsy8)); /* (A48) */
    }
    if (vx < 0.0) {
        my = -my;
    }
    /* Near kappa = -1 (wheel turning backwards / locked) My fades through sin() (empirical). */
    high = p->vxlow / fabs(vx) - 1.0;
    low = -1.0 - p->vxlow - high;
    if (kappa >= low && kappa <= high) {
        double x0 = -1.0, y0 = 0.0, x1 = high, y1 = VDYN_FRAC_PI_2;
        double reduction = (y0 * (x1 - kappa) + y1 * (kappa - x0)) / (x1 - x0);
        my *= sin(reduction);
    }
    if (kappa < low) {
        my = -my;
    }
    if (vx == 0.0) {
        my = 0.0;
    }
    return my;
}
