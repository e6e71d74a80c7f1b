/* Use mode, input conditioning and the basic quantities shared by every force and moment
 * (vdyn-runtime/src/tyre/inputs.rs, use_mode.rs): the limit checks and low-speed reductions
 * of the use mode (MFeval parseInputs), then book 4.E1-4.E8. */

#include "vdyn_mf_internal.h"

int vdyn_use_mode_from_code(int code, vdyn_use_mode *mode)
{
    int hundreds, tens, units;
    if (code < 100 || code > 999) {
        return -1;
    }
    hundreds = code / 100;
    tens = (code / 10) % 10;
    units = code % 10;
    if (hundreds < 1 || hundreds > 2 || tens < 1 || tens > 2 || units < 1 || units > 2) {
        return -1;
    }
    mode->limit_checks = hundreds == 1;
    mode->alpha_star = tens == 2;
    mode->turn_slip = units == 2;
    return 0;
}

void vdyn_mf_condition(const vdyn_mf *p, vdyn_use_mode mode, const vdyn_tyre_input *input,
                       vdyn_mf_conditioned *c)
{
    double fz = fmax(input->fz, 0.0);
    double pressure = input->p > 0.0 ? input->p : p->inflpres;
    double alpha = input->alpha, vx = input->vx;
    double vxlow, reduction_linear, vsy, speed_sum;
    c->fz = fz;
    c->fz_low_limit = fz;
    c->kappa = input->kappa;
    c->alpha = alpha;
    c->gamma = input->gamma;
    c->phit = input->phit;
    c->vx = vx;
    c->p = pressure;
    c->u_fz = fz;
    c->u_kappa = input->kappa;
    c->reduction_smooth = 1.0;
    c->low_speed = 0;
    c->dkappa_dinput = 1.0;
    c->dalpha_dinput = 1.0;
    if (!mode.limit_checks) {
        return;
    }
    vxlow = p->vxlow;
    /* Empirical in MFeval (matches TNO): turn slip seen by the contact is phit·cos(alpha). */
    c->phit = input->phit * cos(alpha);
    c->low_speed = fabs(vx) <= vxlow;
    reduction_linear = c->low_speed ? fabs(vx / vxlow) : 1.0;
    if (c->low_speed) {
        c->reduction_smooth = 1.0 - 0.5 * (1.0 + cos(VDYN_PI * vx / vxlow));
        c->phit *= reduction_linear;
        c->kappa *= reduction_linear;
        c->dkappa_dinput = reduction_linear;
    }
    if (vx < 0.0) {
        c->phit = -c->phit;
    }
    vsy = tan(alpha) * vx;
    speed_sum = fabs(vx) + fabs(vsy);
    if (speed_sum < vxlow) {
        double tan_alpha = tan(alpha);
        double dvsy = vx * (1.0 + tan_alpha * tan_alpha); /* d(vsy)/d(alpha) */
        c->alpha *= speed_sum / vxlow;
        c->dalpha_dinput = speed_sum / vxlow + alpha * vdyn_sign_or_zero(vsy) * dvsy / vxlow;
    }
    if (c->alpha < p->alpmin || c->alpha > p->alpmax) {
        c->dalpha_dinput = 0.0;
    }
    if (c->kappa < p->kpumin || c->kappa > p->kpumax) {
        c->dkappa_dinput = 0.0;
    }
    c->alpha = vdyn_clamp(c->alpha, p->alpmin, p->alpmax);
    c->gamma = vdyn_clamp(c->gamma, p->cammin, p->cammax);
    c->fz = fmin(c->fz, p->fzmax);
    c->fz_low_limit = fmax(c->fz, p->fzmin);
    c->p = vdyn_clamp(c->p, p->presmin, p->presmax);
    c->kappa = vdyn_clamp(c->kappa, p->kpumin, p->kpumax);
}

void vdyn_mf_basic_quantities(const vdyn_mf *p, vdyn_use_mode mode,
                              const vdyn_mf_conditioned *c, double mu_road, vdyn_mf_basic *b)
{
    const double a_mu = 1.0; /* TNO; the book suggests 10 */
    double vcy, vc, vc_prime;
    b->fz0_prime = p->lfzo * p->fnomin;               /* (4.E1) */
    b->dfz = (c->fz - b->fz0_prime) / b->fz0_prime;   /* (4.E2a) */
    b->dpi = (c->p - p->nompres) / p->nompres;        /* (4.E2b) */
    if (mode.alpha_star) {
        double sv = vdyn_sign_or_zero(c->vx);
        double tan_alpha = tan(c->alpha);
        b->alpha_star = tan_alpha * sv;                 /* (4.E3) */
        b->dalpha_star = (1.0 + tan_alpha * tan_alpha) * sv;
        b->gamma_star = sin(c->gamma);                  /* (4.E4) */
    } else {
        b->alpha_star = c->alpha;
        b->dalpha_star = 1.0;
        b->gamma_star = c->gamma;
    }
    vcy = tan(c->alpha) * fabs(c->vx); /* (2.12), ISO sign */
    vc = hypot(c->vx, vcy);
    vc_prime = vc + VDYN_MF_EPSILON * vdyn_sign_nonzero(vc); /* (4.E6a) */
    b->cos_alpha_prime = cos(acos(c->vx / vc_prime));     /* (4.E6) as the reference */
    b->lmux_star = p->lmux * mu_road; /* (4.E7), LMUV = 0 */
    b->lmuy_star = p->lmuy * mu_road;
    b->lmux_prime = a_mu * b->lmux_star / (1.0 + (a_mu - 1.0) * b->lmux_star); /* (4.E8) */
    b->lmuy_prime = a_mu * b->lmuy_star / (1.0 + (a_mu - 1.0) * b->lmuy_star);
}
