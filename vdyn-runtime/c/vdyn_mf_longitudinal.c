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
    double dx, kxk, bx, shx, svx, kappa_x, ex, fx0, dfx0_dkappa;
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
    fx0 = dx * vdyn_magic_sine(bx, cx, ex, kappa_x) + svx; /* (4.E9) */
    dfx0_dkappa = dx * vdyn_magic_sine_dx(bx, cx, ex, kappa_x);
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
    double bxa = b1 * cos(atan(p->rbx2 * kappa)); /* (4.E54) */
    double dbxa = b1 * vdyn_cos_atan_dx(p->rbx2, kappa);
    double alpha_s = alpha_star + shxa; /* (4.E53) */
    double n = vdyn_magic_cosine(bxa, cxa, exa, alpha_s); /* (4.E51) numerator */
    double g0 = vdyn_magic_cosine(bxa, cxa, exa, shxa);   /* (4.E52) */
    double dn = vdyn_magic_cosine_db(bxa, cxa, exa, alpha_s) * dbxa;
    double dg0 = vdyn_magic_cosine_db(bxa, cxa, exa, shxa) * dbxa;
    *gxa = n / g0;
    *dgxa = (dn * g0 - n * dg0) / (g0 * g0);
}
