/* The steady-state Magic Formula evaluation (vdyn-runtime/src/tyre/steady_state.rs,
 * `MagicFormula::steady_state`): forces and moments from (Fz, kappa, alpha, gamma, phit, Vx,
 * p), as MFeval fullSteadyState, plus radii, stiffnesses and relaxation lengths. */

#include "vdyn_mf_internal.h"

#include <float.h>

void vdyn_mf_steady_state(const vdyn_mf *p, vdyn_use_mode mode, const vdyn_tyre_input *input,
                          vdyn_tyre_output *out)
{
    vdyn_mf_conditioned c;
    vdyn_mf_basic b;
    vdyn_mf_spin spin_state;
    const vdyn_mf_spin *spin = 0;
    vdyn_mf_pure_longitudinal pure_x;
    vdyn_mf_pure_lateral pure_y;
    vdyn_mf_combined_lateral lat;
    vdyn_mf_forces_for_mz forces;
    vdyn_mf_aligning mz;
    double re, omega, zeta1 = 1.0, gxa, dgxa, fx, dfx_dkappa, mx, my, r_omega;
    double fz_for_deflection, rho, rl, cz, a, bw, cx, cy, sigma_kappa, sigma_alpha;
    vdyn_mf_condition(p, mode, input, &c);
    vdyn_mf_basic_quantities(p, mode, &c, p->mu_road, &b);
    /* Wheel speed: given (MFeval adds eps: keeps R_omega > 0 at omega = 0), or from Vx and
     * kappa (the reference's iteration on Re) */
    if (input->omega_given) {
        omega = input->omega + DBL_EPSILON;
        re = vdyn_mf_effective_rolling_radius(p, c.u_fz, omega, b.dpi);
    } else {
        vdyn_mf_rolling_radius_and_speed(p, c.u_fz, c.u_kappa, c.vx, b.dpi, &re, &omega);
    }
    if (mode.turn_slip) {
        spin_state = vdyn_mf_spin_of(p, &c, b.dfz, omega);
        spin = &spin_state;
        zeta1 = vdyn_mf_zeta1(p, b.dfz, c.kappa, spin->phi);
    }
    pure_x = vdyn_mf_pure_longitudinal_force(p, mode, &c, &b, zeta1);
    pure_y = vdyn_mf_pure_lateral_force(p, mode, &c, &b, b.gamma_star, spin);
    vdyn_mf_gxa_with_slope(p, mode, c.kappa, b.alpha_star, b.gamma_star, b.dfz, &gxa, &dgxa);
    fx = gxa * pure_x.fx0; /* (4.E50) */
    dfx_dkappa = (dgxa * pure_x.fx0 + gxa * pure_x.dfx0_dkappa) * c.dkappa_dinput;
    lat = vdyn_mf_combined_lateral_force(p, mode, &c, &b, &pure_y);
    mx = vdyn_mf_overturning_moment(p, c.fz, c.gamma, lat.fy, b.dpi);
    my = vdyn_mf_rolling_resistance_moment(p, c.u_fz, c.u_kappa, c.gamma, c.vx, c.p, fx);
    forces.pure_lateral = &pure_y;
    forces.kxk = pure_x.kxk;
    forces.fx = fx;
    forces.fy = lat.fy;
    forces.svyk = lat.svyk;
    forces.gyk = lat.gyk;
    mz = vdyn_mf_aligning_moment(p, mode, &c, &b, spin, &forces);

    r_omega = vdyn_mf_free_radius(p, omega);
    /* MF 6.1/5.2 use Fz raised to FZMIN, MF 6.2 the unclipped load (as the reference) */
    fz_for_deflection = vdyn_mf_is_mf62(p) ? c.u_fz : c.fz_low_limit;
    vdyn_mf_deflection_from_load(p, fz_for_deflection, omega, c.gamma, fx, lat.fy, b.dpi, r_omega,
                                 &rho, &rl, &cz);
    vdyn_mf_contact_patch(p, c.u_fz, b.dpi, &a, &bw);
    vdyn_mf_relaxation(p, c.fz, c.gamma, c.p, pure_x.kxk, pure_y.kya, &cx, &cy, &sigma_kappa,
                       &sigma_alpha);
    out->fx = fx;
    out->fy = lat.fy;
    out->mz = mz.mz;
    out->mx = mx;
    out->my = my;
    out->t = mz.t;
    out->mzr = mz.mzr;
    out->mux = pure_x.mux;
    out->muy = mode.limit_checks ? fabs(pure_y.muy) : pure_y.muy;
    out->kxk = pure_x.kxk;
    out->kya = pure_y.kya;
    out->sigma_kappa = sigma_kappa;
    out->sigma_alpha = sigma_alpha;
    out->cx = cx;
    out->cy = cy;
    out->re = re;
    out->omega = omega;
    out->rho = rho;
    out->rl = rl;
    out->contact_length_2a = 2.0 * a;
    out->contact_width_2b = 2.0 * bw;
    out->cz = cz;
    out->dfx_dkappa = dfx_dkappa;
    out->dfy_dalpha = lat.dfy_dalpha_star * b.dalpha_star * c.dalpha_dinput;
}
