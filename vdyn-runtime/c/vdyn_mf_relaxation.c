/* Carcass stiffnesses and relaxation lengths (vdyn-runtime/src/tyre/relaxation.rs): MF 6.1
 * sigma = |K/C| with Cx, Cy from Besselink et al. 2010 eqs. 17-19; MF 5.2 PTX1-3 / PTY1-2. */

#include "vdyn_mf_internal.h"

void vdyn_mf_relaxation(const vdyn_mf *p, double fz, double gamma, double pressure, double kxk,
                        double kya, double *cx, double *cy, double *sigma_kappa,
                        double *sigma_alpha)
{
    double fz0 = p->fnomin;
    double fz0_prime = p->lfzo * fz0;
    double dfz = (fz - fz0_prime) / fz0_prime;
    double dpi = (pressure - p->nompres) / p->nompres;
    *cx = p->longitudinal_stiffness * (1.0 + p->pcfx1 * dfz + p->pcfx2 * dfz * dfz) *
          (1.0 + p->pcfx3 * dpi); /* (17) */
    *cy = p->lateral_stiffness * (1.0 + p->pcfy1 * dfz + p->pcfy2 * dfz * dfz) *
          (1.0 + p->pcfy3 * dpi); /* (18) */
    if (vdyn_mf_is_mf52(p)) {
        double r0 = p->unloaded_radius;
        *sigma_kappa = (p->ptx1 + p->ptx2 * dfz) * exp(-p->ptx3 * dfz) * p->lsgkp * r0 * fz / fz0;
        *sigma_alpha = p->pty1 * sin(2.0 * atan(fz / (p->pty2 * fz0_prime))) *
                       (1.0 - p->pky3 * fabs(gamma)) * r0 * p->lfzo * p->lsgal;
    } else {
        *sigma_kappa = fabs(kxk / *cx); /* (19) */
        *sigma_alpha = fabs(kya / *cy);
    }
}
