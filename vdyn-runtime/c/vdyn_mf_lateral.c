/* Lateral force (vdyn-runtime/src/tyre/lateral.rs): pure slip Fy0 (book 4.E19-4.E30, MF 5.2
 * shifts from the MF-Tyre 5.2 manual) and combined slip Fy = Gyk·Fy0 + SVyk (4.E58-4.E67). */

#include "vdyn_mf_internal.h"

/* Cornering stiffness at inclination g (4.E25) */
static double vdyn_mf_cornering_stiffness(const vdyn_mf *p, double fz, double dpi, double fz0p,
                                          double zeta3, double g)
{
    return p->pky1 * fz0p * (1.0 + p->ppy1 * dpi) * (1.0 - p->pky3 * fabs(g)) *
           sin(p->pky4 *
               atan((fz / fz0p) / ((p->pky2 + p->pky5 * g * g) * (1.0 + p->ppy2 * dpi)))) *
           zeta3 * p->lky;
}

vdyn_mf_pure_lateral vdyn_mf_pure_lateral_force(const vdyn_mf *p, vdyn_use_mode mode,
                                                const vdyn_mf_conditioned *c,
                                                const vdyn_mf_basic *b, double gamma_star,
                                                const vdyn_mf_spin *spin)
{
    vdyn_mf_pure_lateral out;
    double fz = c->fz, dfz = b->dfz, dpi = b->dpi, fz0p = b->fz0_prime;
    double zeta2 = 1.0, zeta3 = 1.0, zeta0 = 1.0, zeta4 = 1.0;
    double kya, svyg, kyg0, shy, svy, alpha_y, cy, muy_raw, dy, ey, by, fy0, dfy0_dalpha_star;
    if (spin) {
        vdyn_mf_lateral_zetas(p, dfz, c->alpha, spin->phi, &zeta2, &zeta3);
    }
    kya = vdyn_mf_cornering_stiffness(p, fz, dpi, fz0p, zeta3, gamma_star);
    svyg = fz * (p->pvy3 + p->pvy4 * dfz) * gamma_star * p->lkyc * b->lmuy_prime * zeta2; /* (4.E28) */
    if (vdyn_mf_is_mf52(p)) {
        /* MF-Tyre 5.2 manual (as MFeval) */
        double kya0 = p->pky1 * fz0p * sin(p->pky4 * atan(fz / (p->pky2 * fz0p))) * p->lkyc;
        kyg0 = (p->phy3 * kya0 + fz * (p->pvy3 + p->pvy4 * dfz)) * p->lkyc;
    } else {
        kyg0 = fz * (p->pky6 + p->pky7 * dfz) * (1.0 + p->ppy5 * dpi) * p->lkyc; /* (4.E30) */
    }
    if (spin) {
        double kya0 = vdyn_mf_cornering_stiffness(p, fz, dpi, fz0p, zeta3, 0.0);
        zeta0 = 0.0;
        zeta4 = vdyn_mf_zeta4(p, mode, dfz, c->vx, spin, kya, kya0, kyg0, svyg);
    }
    if (vdyn_mf_is_mf52(p)) {
        shy = (p->phy1 + p->phy2 * dfz) * p->lhy + p->phy3 * gamma_star * p->lkyc;
    } else {
        shy = (p->phy1 + p->phy2 * dfz) * p->lhy +
              ((kyg0 * gamma_star - svyg) / (kya + VDYN_MF_EPSILON * vdyn_sign_nonzero(kya))) *
                  zeta0 +
              zeta4 - 1.0; /* (4.E27) */
    }
    svy = fz * (p->pvy1 + p->pvy2 * dfz) * p->lvy * b->lmuy_prime * zeta2 + svyg; /* (4.E29) */
    if (c->low_speed) {
        svy *= c->reduction_smooth;
        shy *= c->reduction_smooth;
    }
    alpha_y = b->alpha_star + shy; /* (4.E20) */
    cy = p->pcy1 * p->lcy;          /* (4.E21) */
    muy_raw = (p->pdy1 + p->pdy2 * dfz) * (1.0 + p->ppy3 * dpi + p->ppy4 * dpi * dpi) *
              (1.0 - p->pdy3 * gamma_star * gamma_star) * b->lmuy_star; /* (4.E23) */
    dy = muy_raw * fz * zeta2;                                          /* (4.E22) */
    ey = (p->pey1 + p->pey2 * dfz) *
         (1.0 + p->pey5 * gamma_star * gamma_star -
          (p->pey3 + p->pey4 * gamma_star) * vdyn_sign_nonzero(alpha_y)) *
         p->ley; /* (4.E24) */
    ey = vdyn_limit_curvature(ey, mode);
    by = kya / (cy * dy + VDYN_MF_EPSILON * vdyn_sign_nonzero(dy)); /* (4.E26) */
    fy0 = dy * vdyn_magic_sine(by, cy, ey, alpha_y) + svy;           /* (4.E19) */
    dfy0_dalpha_star = dy * vdyn_magic_sine_dx(by, cy, ey, alpha_y);
    if (mode.alpha_star && c->vx < 0.0) {
        fy0 = -fy0;
        dfy0_dalpha_star = -dfy0_dalpha_star;
    }
    out.fy0 = fy0;
    out.muy = fz == 0.0 ? 0.0 : muy_raw;
    out.kya = kya;
    out.kyg0 = kyg0;
    out.shy = shy;
    out.svy = svy;
    out.by = by;
    out.cy = cy;
    out.zeta2 = zeta2;
    out.dfy0_dalpha_star = dfy0_dalpha_star;
    return out;
}

vdyn_mf_combined_lateral vdyn_mf_combined_lateral_force(const vdyn_mf *p, vdyn_use_mode mode,
                                                        const vdyn_mf_conditioned *c,
                                                        const vdyn_mf_basic *b,
                                                        const vdyn_mf_pure_lateral *pure)
{
    vdyn_mf_combined_lateral out;
    double dvyk = pure->muy * c->fz * (p->rvy1 + p->rvy2 * b->dfz + p->rvy3 * b->gamma_star) *
                  cos(atan(p->rvy4 * b->alpha_star)) * pure->zeta2; /* (4.E67) */
    double kappa_term = sin(p->rvy5 * atan(p->rvy6 * c->kappa)) * p->lvyka;
    double svyk = dvyk * kappa_term; /* (4.E66) */
    double dsvyk = pure->muy * c->fz * (p->rvy1 + p->rvy2 * b->dfz + p->rvy3 * b->gamma_star) *
                   vdyn_cos_atan_dx(p->rvy4, b->alpha_star) * pure->zeta2 * kappa_term;
    double g, dg;
    if (c->low_speed) {
        svyk *= c->reduction_smooth;
        dsvyk *= c->reduction_smooth;
    }
    vdyn_mf_gyk_with_slope(p, mode, c->kappa, b->alpha_star, b->gamma_star, b->dfz, &g, &dg);
    out.fy = g * pure->fy0 + svyk;
    out.gyk = g;
    out.svyk = svyk;
    out.dfy_dalpha_star = dg * pure->fy0 + g * pure->dfy0_dalpha_star + dsvyk;
    return out;
}

void vdyn_mf_gyk_with_slope(const vdyn_mf *p, vdyn_use_mode mode, double kappa,
                            double alpha_star, double gamma_star, double dfz, double *gyk,
                            double *dgyk)
{
    double shyk = p->rhy1 + p->rhy2 * dfz;                           /* (4.E65) */
    double eyk = vdyn_limit_curvature(p->rey1 + p->rey2 * dfz, mode); /* (4.E64) */
    double cyk = p->rcy1;                                            /* (4.E63) */
    double b1 = (p->rby1 + p->rby4 * gamma_star * gamma_star) * p->lyka;
    double byk = b1 * cos(atan(p->rby2 * (alpha_star - p->rby3))); /* (4.E62) */
    double dbyk = b1 * vdyn_cos_atan_dx(p->rby2, alpha_star - p->rby3);
    double kappa_s = kappa + shyk;                          /* (4.E61) */
    double n = vdyn_magic_cosine(byk, cyk, eyk, kappa_s);   /* (4.E59) numerator */
    double g0 = vdyn_magic_cosine(byk, cyk, eyk, shyk);     /* (4.E60) */
    double dn = vdyn_magic_cosine_db(byk, cyk, eyk, kappa_s) * dbyk;
    double dg0 = vdyn_magic_cosine_db(byk, cyk, eyk, shyk) * dbyk;
    *gyk = n / g0;
    *dgyk = (dn * g0 - n * dg0) / (g0 * g0);
}
