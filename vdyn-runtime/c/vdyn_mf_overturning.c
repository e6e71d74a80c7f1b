/* Overturning moment Mx (vdyn-runtime/src/tyre/overturning.rs): TNO equation manual form
 * (book 4.E69 plus QSX12-14); when both QSX1-11 and QSX12-14 are non-zero, Besselink's
 * draft-paper eq. 49 (as MF-Tyre). */

#include "vdyn_mf_internal.h"

double vdyn_mf_overturning_moment(const vdyn_mf *p, double fz, double gamma, double fy,
                                  double dpi)
{
    double r0 = p->unloaded_radius, fz0 = p->fnomin, fzmin = p->fzmin;
    double fz_ratio, core;
    int set_a, set_b;
    /* Below FZMIN the moment fades as Fz·(Fz/FZMIN)² (empirical, TNO/MFeval). */
    if (fz < fzmin) {
        double ratio = fz / fzmin;
        fz = fz * (ratio * ratio);
    }
    set_a = p->qsx1 != 0.0 || p->qsx2 != 0.0 || p->qsx3 != 0.0 || p->qsx4 != 0.0 ||
            p->qsx5 != 0.0 || p->qsx6 != 0.0 || p->qsx7 != 0.0 || p->qsx8 != 0.0 ||
            p->qsx9 != 0.0 || p->qsx10 != 0.0 || p->qsx11 != 0.0;
    set_b = p->qsx12 != 0.0 || p->qsx13 != 0.0 || p->qsx14 != 0.0;
    fz_ratio = p->qsx6 * fz / fz0;
    core = p->qsx1 * p->lvmx - p->qsx2 * gamma * (1.0 + p->ppmx1 * dpi) + p->qsx3 * fy / fz0 +
           p->qsx4 * cos(p->qsx5 * atan(fz_ratio * fz_ratio)) *
               sin(p->qsx7 * gamma + p->qsx8 * atan(p->qsx9 * fy / fz0)) +
           p->qsx10 * atan(p->qsx11 * fz / fz0) * gamma;
    if (set_a && set_b) {
        /* draft paper eq. 49 */
        return r0 * fz * p->lmx * (core - p->qsx12 * gamma * fabs(gamma)) +
               r0 * fy * p->lmx * (p->qsx13 + p->qsx14 * fabs(gamma));
    }
    return r0 * fz * p->lmx * core +
           r0 * p->lmx *
               (fy * (p->qsx13 + p->qsx14 * fabs(gamma)) - fz * p->qsx12 * gamma * fabs(gamma));
}
