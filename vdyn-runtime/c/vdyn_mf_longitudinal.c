/* Longitudinal force (vdyn-runtime/src/tyre/longitudinal.rs): pure slip Fx0 (book
 * 4.E9-4.E18) and the combined-slip weighting Gxa (4.E51-4.E57), Fx = Gxa·Fx0 (4.E50). */

#include "vdyn_mf_internal.h"

vdyn_mf_pure_longitudinal vdyn_mf_pure_longitudinal_force(const vdyn_mf *p, vdyn_use_mode mode,
                                                          const vdyn_mf_conditioned *c,
                                                          const vdyn_mf_basic *b, double zeta1)
{
    vdyn_mf_pure_longitudinal out;
    double fz = c->fz, dfz = b->dfz, dpi = b->dpi;
    double cx = p->pcx1 * p->lcx; /* (4.E11) */
    double mux = (p->pdx1 + p->pdx2 * dfz) * (1.0 + p->ppx3 * dpi + p->ppx4 * dpi * dpi) *
                 (1.0 - p->pdx3 * c->gamma * c->gamma) * b->lmux_star; /* (4.E13) */
    double dx, kxk, bx, shx, svx, kappa_x, ex, sine, slope, fx0, dfx0_dkappa;
    if (fz == 0.0) {
        mux = 0.0;
    }
    dx = mux * fz * zeta1; /* (4.E12) */
    kxk = fz * (p->pkx1 + p->pkx2 * dfz) * exp(p->pkx3 * dfz) *
          (1.0 + p->ppx1 * dpi + p->ppx2 * dpi * dpi) * p->lkx;           /* (4.E15) */
    bx = kxk / (cx * dx + VDYN_MF_EPSILON * vdyn_sign_nonzero(dx));    /* (4.E16) */
    shx = (p->phx1 + p->phx2 * dfz) * p->lhx;                         /* (4.E17) */
    svx = fz * (p->pvx1 + p->pvx2 * dfz) * p->lvx * b->lmux_prime * zeta1; /* (4.E18) */
    if (c->low_speed) {
        svx *= c->reduction_smooth;
        shx *= c->reduction_smooth;
    }
    kappa_x = c->kappa + shx; /* (4.E10) */
    ex = (p->pex1 + p->pex2 * dfz + p->pex3 * dfz * dfz) *
         (1.0 - p->pex4 * vdyn_sign_or_zero(kappa_x)) * p->lex; /* (4.E14) */
    ex = vdyn_limit_curvature(ex, mode);
    vdyn_magic_sine_with_slope(bx, cx, ex, kappa_x, &sine, &slope);
    fx0 = dx * sine + svx; /* (4.E9) */
    dfx0_dkappa = dx * slope;
    if (c->vx < 0.0) {
        fx0 = -fx0; /* driving backwards */
        dfx0_dkappa = -dfx0_dkappa;
    }
    out.fx0 = fx0;
    out.mux = mux;
    out.kxk = kxk;
    out.dfx0_dkappa = dfx0_dkappa;
    return out;
}

void vdyn_mf_gxa_with_slope(const vdyn_mf *p, vdyn_use_mode mode, double kappa,
                            double alpha_star, double gamma_star, double dfz, double *gxa,
                            double *dgxa)
{
    double cxa = p->rcx1;                                           /* (4.E55) */
    double exa = vdyn_limit_curvature(p->rex1 + p->rex2 * dfz, mode); /* (4.E56) */
    double shxa = p->rhx1;                                          /* (4.E57) */
    double b1 = (p->rbx1 + p->rbx3 * gamma_star * gamma_star) * p->lxal;
    double alpha_s = alpha_star + shxa; /* (4.E53) */
    double cos_atan, dcos_atan, bxa, dbxa, n, dn_db, g0, dg0_db, dn, dg0;
    vdyn_cos_atan_with_slope(p->rbx2, kappa, &cos_atan, &dcos_atan);
    bxa = b1 * cos_atan; /* (4.E54) */
    dbxa = b1 * dcos_atan;
    vdyn_magic_cosine_with_slope(bxa, cxa, exa, alpha_s, &n, &dn_db); /* (4.E51) numerator */
    vdyn_magic_cosine_with_slope(bxa, cxa, exa, shxa, &g0, &dg0_db);  /* (4.E52) */
    dn = dn_db * dbxa;
    dg0 = dg0_db * dbxa;
    *gxa = n / g0;
    *dgxa = (dn * g0 - n * dg0) / (g0 * g0);
}
