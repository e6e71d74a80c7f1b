/* Aligning moment Mz = -t·Fy' + Mzr + s·Fx (vdyn-runtime/src/tyre/aligning.rs: book
 * 4.E31-4.E49, 4.E71-4.E78 with the TNO forms of Besselink et al. 2010 A54-A60; MF 5.2:
 * Mz = -t(Fy - SVyk) + Mzr + s·Fx). */

#include "vdyn_mf_internal.h"

vdyn_mf_aligning vdyn_mf_aligning_moment(const vdyn_mf *p, vdyn_use_mode mode,
                                         const vdyn_mf_conditioned *c, const vdyn_mf_basic *b,
                                         const vdyn_mf_spin *spin,
                                         const vdyn_mf_forces_for_mz *f)
{
    vdyn_mf_aligning out;
    const vdyn_mf_pure_lateral *pl = f->pure_lateral;
    double r0 = p->unloaded_radius;
    double dfz = b->dfz, dpi = b->dpi, gamma = c->gamma, gs = b->gamma_star;
    double fz;
    double sht, kya_prime, shf, alpha_r, alpha_t, zeta5, dt, bt, ct, et;
    double zeta0 = 1.0, zeta2 = 1.0, zeta6 = 1.0, zeta7 = 1.0, zeta8 = 1.0;
    double dr, br, cr, k_ratio, kk, tan_r, tan_t, alpha_r_eq, alpha_t_eq, arm, mzr, t;
    if (mode.limit_checks) {
        fz = c->fz <= 0.0 ? 0.0 : c->fz_low_limit;
    } else {
        fz = c->fz;
    }
    /* Trail (4.E33-4.E44) */
    sht = p->qhz1 + p->qhz2 * dfz + (p->qhz3 + p->qhz4 * dfz) * gs; /* (4.E35) */
    kya_prime = pl->kya + VDYN_MF_EPSILON * vdyn_sign_nonzero(pl->kya); /* (4.E39) */
    shf = pl->shy + pl->svy / kya_prime;                             /* (4.E38) */
    alpha_r = b->alpha_star + shf;                                   /* (4.E37) */
    alpha_t = b->alpha_star + sht;                                   /* (4.E34) */
    zeta5 = spin ? vdyn_mf_zeta5(p, spin->phi) : 1.0;
    dt = (p->qdz1 + p->qdz2 * dfz) * (1.0 - p->ppz1 * dpi) *
         (1.0 + p->qdz3 * gamma + p->qdz4 * gamma * gamma) * fz * (r0 / b->fz0_prime) * p->ltr *
         zeta5; /* (A60) */
    bt = (p->qbz1 + p->qbz2 * dfz + p->qbz3 * dfz * dfz) *
         (1.0 + p->qbz4 * gamma + p->qbz5 * fabs(gamma)) * p->lky / b->lmuy_star; /* (A58) */
    ct = p->qcz1;                                                               /* (4.E41) */
    et = (p->qez1 + p->qez2 * dfz + p->qez3 * dfz * dfz) *
         (1.0 + (p->qez4 + p->qez5 * gs) * (2.0 / VDYN_PI) * atan(bt * ct * alpha_t)); /* (4.E44) */
    et = vdyn_limit_curvature(et, mode);
    /* Residual moment (4.E45-4.E47) with the turn-slip factors */
    if (spin) {
        vdyn_mf_spin_moment(p, fz, b->fz0_prime, dfz, gamma, c->phit, pl->muy, f->gyk,
                            spin->epsilon_gamma, &zeta7, &zeta8);
        zeta0 = 0.0;
        zeta2 = pl->zeta2;
        zeta6 = vdyn_mf_zeta6(p, spin->phi);
    }
    dr = fz * r0 *
             ((p->qdz6 + p->qdz7 * dfz) * p->lres * zeta2 +
              ((p->qdz8 + p->qdz9 * dfz) * (1.0 + p->ppz2 * dpi) +
               (p->qdz10 + p->qdz11 * dfz) * fabs(gs)) *
                  gs * p->lkzc * zeta0) *
             b->lmuy_star * vdyn_sign_or_zero(c->vx) * cos(b->alpha_star) +
         zeta8 - 1.0; /* (4.E47) */
    br = (p->qbz9 * p->lky / b->lmuy_star + p->qbz10 * pl->by * pl->cy) * zeta6; /* (4.E45) */
    cr = zeta7;                                                                /* (4.E46) */
    /* Combined slip (4.E71-4.E78, A54-A56) */
    k_ratio = f->kxk / kya_prime;
    kk = k_ratio * k_ratio * c->kappa * c->kappa;
    tan_r = tan(alpha_r);
    tan_t = tan(alpha_t);
    alpha_r_eq = atan(sqrt(tan_r * tan_r + kk)) * vdyn_sign_or_zero(alpha_r); /* (A54) */
    alpha_t_eq = atan(sqrt(tan_t * tan_t + kk)) * vdyn_sign_or_zero(alpha_t); /* (A55) */
    arm = r0 * (p->ssz1 + p->ssz2 * (f->fy / p->fnomin) + (p->ssz3 + p->ssz4 * dfz) * gamma) *
          p->ls;                                     /* (A56) */
    mzr = dr * cos(cr * atan(br * alpha_r_eq)); /* (4.E75) */
    t = dt * vdyn_magic_cosine(bt, ct, et, alpha_t_eq) * b->cos_alpha_prime * p->lfzo; /* (4.E73) */
    if (c->low_speed) {
        t *= c->reduction_smooth;
        mzr *= c->reduction_smooth;
    }
    if (vdyn_mf_is_mf52(p)) {
        out.mz = -t * (f->fy - f->svyk) + mzr + arm * f->fx;
    } else {
        /* Fy' = Gyk·Fy0 with Fy0 at gamma = 0 (4.E74); Gyk at the actual gamma* (TNO) */
        double fy0_sub0 = vdyn_mf_pure_lateral_force(p, mode, c, b, 0.0, spin).fy0;
        out.mz = -t * f->gyk * fy0_sub0 + mzr + arm * f->fx; /* (4.E72), (4.E71) */
    }
    out.t = t;
    out.mzr = mzr;
    return out;
}
