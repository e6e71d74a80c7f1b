/* Turn slip (vdyn-runtime/src/tyre/turn_slip.rs; book 2012 §4.3.3, eqs. 4.75-4.106): the spin
 * phi of the contact and the zeta reduction factors. */

#include "vdyn_mf_internal.h"

vdyn_mf_spin vdyn_mf_spin_of(const vdyn_mf *p, const vdyn_mf_conditioned *c, double dfz,
                             double omega)
{
    vdyn_mf_spin spin;
    double vsy = -tan(c->alpha) * fabs(c->vx);
    double vc_prime = hypot(c->vx, vsy); /* speed of the contact centre (TNO equation manual) */
    double psi_dot;
    spin.epsilon_gamma = p->pecp1 * (1.0 + p->pecp2 * dfz); /* (4.90) */
    if (fabs(c->vx) < p->vxlow) {
        vc_prime = p->vxlow * vdyn_sign_nonzero(c->vx); /* singularity guard (p. 184) */
    }
    psi_dot = -c->phit * vc_prime; /* (4.75) */
    spin.phi = (psi_dot - (1.0 - spin.epsilon_gamma) * omega * sin(c->gamma)) / vc_prime; /* (4.76) */
    return spin;
}

double vdyn_mf_zeta1(const vdyn_mf *p, double dfz, double kappa, double phi)
{
    double bxp = p->pdxp1 * (1.0 + p->pdxp2 * dfz) * cos(atan(p->pdxp3 * kappa)); /* (4.106) */
    return cos(atan(bxp * p->unloaded_radius * phi));                          /* (4.105) */
}

void vdyn_mf_lateral_zetas(const vdyn_mf *p, double dfz, double alpha, double phi,
                           double *zeta2, double *zeta3)
{
    double r0 = p->unloaded_radius;
    double byp, rphi;
    *zeta3 = cos(atan(p->pkyp1 * r0 * r0 * phi * phi)); /* (4.79) */
    byp = p->pdyp1 * (1.0 + p->pdyp2 * dfz) * cos(atan(p->pdyp3 * tan(alpha))); /* (4.78) */
    rphi = r0 * fabs(phi);
    *zeta2 = cos(atan(byp * (rphi + p->pdyp4 * sqrt(rphi)))); /* (4.77) */
}

double vdyn_mf_zeta4(const vdyn_mf *p, vdyn_use_mode mode, double dfz, double vx,
                     const vdyn_mf_spin *spin, double kya, double kya0, double kyg0,
                     double svyg)
{
    double r0 = p->unloaded_radius;
    double kya_prime = kya + VDYN_MF_EPSILON * vdyn_sign_nonzero(kya); /* (4.E39) */
    double kya0_prime = kya0 + VDYN_MF_EPSILON * vdyn_sign_nonzero(kya0);
    double chyp = p->phyp1;                                       /* (4.85) */
    double dhyp = (p->phyp2 + p->phyp3 * dfz) * vdyn_sign_or_zero(vx); /* (4.86) */
    double ehyp = p->phyp4;                                       /* (4.87) */
    double kyrp0, bhyp, shyp;
    if (mode.limit_checks && ehyp > 1.0) {
        ehyp = 1.0;
    }
    kyrp0 = kyg0 / (1.0 - spin->epsilon_gamma);   /* (4.89) */
    bhyp = kyrp0 / (chyp * dhyp * kya0_prime);    /* (4.88) */
    /* (4.80); at Vx = 0 DHyp = 0 and BHyp is infinite: the shift's limit is 0 (|sin| <= 1) */
    if (dhyp == 0.0) {
        shyp = 0.0;
    } else {
        shyp = dhyp * vdyn_magic_sine(bhyp, chyp, ehyp, r0 * spin->phi) * vdyn_sign_or_zero(vx);
    }
    return 1.0 + shyp - svyg / kya_prime; /* (4.84) */
}

double vdyn_mf_zeta5(const vdyn_mf *p, double phi)
{
    return cos(atan(p->qdtp1 * p->unloaded_radius * phi)); /* (4.91) */
}

double vdyn_mf_zeta6(const vdyn_mf *p, double phi)
{
    return cos(atan(p->qbrp1 * p->unloaded_radius * phi)); /* (4.102) */
}

void vdyn_mf_spin_moment(const vdyn_mf *p, double fz, double fz0_prime, double dfz, double gamma,
                         double phit, double muy, double gyk, double epsilon_gamma,
                         double *zeta7, double *zeta8)
{
    double r0 = p->unloaded_radius;
    double mzp_inf = p->qcrp1 * fabs(muy) * r0 * fz * sqrt(fz / fz0_prime) * p->lmp; /* (4.95) */
    double cdrp, ddrp, kzgr0, bdrp, drp, mzp90, ratio;
    if (mzp_inf < 0.0) {
        mzp_inf = 1e-6; /* must stay > 0 */
    }
    cdrp = p->qdrp1;                            /* (4.96) */
    ddrp = mzp_inf / sin(0.5 * VDYN_PI * cdrp); /* (4.94) */
    /* (4.99) as in the reference (QDZ8·QDZ9·dfz) */
    kzgr0 = fz * r0 * (p->qdz8 * p->qdz9 * dfz + (p->qdz10 + p->qdz11 * dfz * fabs(gamma))) *
            p->lkzc;
    bdrp = kzgr0 / (cdrp * ddrp * (1.0 - epsilon_gamma));
    drp = ddrp * sin(cdrp * atan(bdrp * r0 * phit));
    mzp90 = mzp_inf * (2.0 / VDYN_PI) * atan(p->qcrp2 * r0 * fabs(phit)) * gyk; /* (4.103) */
    /* Mzp90/|Drp| is 0/0 at phit = 0 in the reference (NaN); its limit is used there and
     * acos's argument kept in [-1, 1] (as the Rust). */
    if (drp != 0.0) {
        ratio = mzp90 / fabs(drp);
    } else {
        ratio = mzp_inf * (2.0 / VDYN_PI) * p->qcrp2 * gyk * (1.0 - epsilon_gamma) / fabs(kzgr0);
    }
    ratio = isnan(ratio) ? 1.0 : vdyn_clamp(ratio, -1.0, 1.0);
    *zeta7 = (2.0 / VDYN_PI) * acos(ratio);
    *zeta8 = 1.0 + drp;
}
