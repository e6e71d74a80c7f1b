/* Vertical behaviour (vdyn-runtime/src/tyre/vertical.rs, vertical_mf62.rs; MF 6.1 equation
 * manual / Besselink et al. 2010 eqs. 1-10, MF 6.2 as MFeval calculateFz62): the
 * load-deflection law both ways, effective rolling radius, loaded radius, contact patch. */

#include "vdyn_mf_internal.h"

/* Free-spinning radius R_omega = R0(Q_RE0 + Q_V1 (omega R0/V0)²) (paper eq. 1) */
double vdyn_mf_free_radius(const vdyn_mf *p, double omega)
{
    double r0 = p->unloaded_radius;
    double v = omega * r0 / p->longvl;
    return r0 * (p->q_re0 + p->q_v1 * (v * v));
}

/* Cz = Cz0(1 + PFZ1 dpi) (paper eq. 5) */
double vdyn_mf_pressure_stiffness(const vdyn_mf *p, double dpi)
{
    return p->vertical_stiffness * (1.0 + p->pfz1 * dpi);
}

/* Effective rolling radius (paper eq. 7) */
double vdyn_mf_effective_rolling_radius(const vdyn_mf *p, double fz, double omega, double dpi)
{
    double fz0 = p->fnomin;
    double cz = vdyn_mf_pressure_stiffness(p, dpi);
    return vdyn_mf_free_radius(p, omega) -
           (fz0 / cz) * (p->dreff * atan(p->breff * fz / fz0) + p->freff * fz / fz0);
}

/* The fixed point omega = (1 + kappa)Vx/Re, iterated as the reference (start 0.965 R0, stop
 * at 1e-9 m, at most 100 iterations). */
void vdyn_mf_rolling_radius_and_speed(const vdyn_mf *p, double fz, double kappa, double vx,
                                      double dpi, double *re_out, double *omega_out)
{
    double r0 = p->unloaded_radius;
    double re = 0.965 * r0, re_old = r0, omega = 0.0;
    int iterations = 0;
    while (fabs(re_old - re) > 1e-9 && iterations < 100) {
        re_old = re;
        omega = (kappa * vx + vx) / re; /* book (2.5) */
        re = vdyn_mf_effective_rolling_radius(p, fz, omega, dpi);
        ++iterations;
    }
    *re_out = re;
    *omega_out = omega;
}

/* Q_FZ1 from the vertical stiffness at nominal load (paper eq. 4) */
double vdyn_mf_q_fz1(const vdyn_mf *p)
{
    double k = p->vertical_stiffness * p->unloaded_radius / p->fnomin;
    return sqrt(k * k - 4.0 * p->q_fz2);
}

/* (1 + Q_V2 |omega| R0/V0 - (Q_FCX Fx/Fz0)² - (Q_FCY Fy/Fz0)²)(1 + PFZ1 dpi) Fz0 */
static double vdyn_mf_external_effects(const vdyn_mf *p, double omega, double fx, double fy,
                                       double dpi)
{
    double fz0 = p->fnomin;
    double ex = p->q_fcx * fx / fz0, ey = p->q_fcy * fy / fz0;
    return (1.0 + p->q_v2 * (p->unloaded_radius / p->longvl) * fabs(omega) - ex * ex - ey * ey) *
           (1.0 + p->pfz1 * dpi) * fz0;
}

/* MF 6.2 load at deflection rho: rho is the free-rolling deflection R_omega - Rl */
static double vdyn_mf62_load(const vdyn_mf *p, double rho, double r_omega, double omega,
                             double gamma, double fx, double fy, double dpi)
{
    double rho_z;
    return vdyn_mf62_load_from_loaded_radius(p, r_omega - rho, r_omega, omega, gamma, fx, fy,
                                             dpi, &rho_z);
}

vdyn_vertical_force vdyn_mf_vertical_force(const vdyn_mf *p, double rho, double rho_dot,
                                           double omega, double gamma, double fx, double fy,
                                           double pressure)
{
    vdyn_vertical_force out;
    double r0 = p->unloaded_radius;
    double dpi, fz, k, bottoming, damped;
    out.fz = 0.0;
    out.dfz_drho = 0.0;
    out.dfz_drho_dot = 0.0;
    if (!(pressure > 0.0)) {
        pressure = p->inflpres;
    }
    if (rho <= 0.0) {
        return out;
    }
    dpi = (pressure - p->nompres) / p->nompres;
    if (vdyn_mf_is_mf62(p)) {
        /* stiffness by a central difference (as the Rust) */
        double r_omega = vdyn_mf_free_radius(p, omega);
        double h = 1e-7 * r0;
        fz = vdyn_mf62_load(p, rho, r_omega, omega, gamma, fx, fy, dpi);
        k = (vdyn_mf62_load(p, rho + h, r_omega, omega, gamma, fx, fy, dpi) -
             vdyn_mf62_load(p, rho - h, r_omega, omega, gamma, fx, fy, dpi)) /
            (2.0 * h);
    } else {
        double ext = vdyn_mf_external_effects(p, omega, fx, fy, dpi);
        double q1 = vdyn_mf_q_fz1(p) + p->q_fz3 * gamma * gamma;
        double x = rho / r0;
        fz = ext * (q1 * x + p->q_fz2 * x * x);
        k = ext * (q1 + 2.0 * p->q_fz2 * x) / r0;
    }
    bottoming = r0 - p->rim_radius - p->bottom_offst;
    if (rho > bottoming) {
        fz += p->bottom_stiff * (rho - bottoming);
        k += p->bottom_stiff;
    }
    damped = fz + p->vertical_damping * rho_dot;
    if (damped <= 0.0) {
        return out;
    }
    out.fz = damped;
    out.dfz_drho = k;
    out.dfz_drho_dot = p->vertical_damping;
    return out;
}

void vdyn_mf_deflection_from_load(const vdyn_mf *p, double fz, double omega, double gamma,
                                  double fx, double fy, double dpi, double r_omega, double *rho,
                                  double *rl, double *cz)
{
    double r0 = p->unloaded_radius;
    double ext, qa, qb, qc, x, rho_for_cz;
    if (vdyn_mf_is_mf62(p)) {
        vdyn_mf62_deflection_from_load(p, fz, r_omega, omega, gamma, fx, fy, dpi, rho, rl, cz);
        return;
    }
    ext = vdyn_mf_external_effects(p, omega, fx, fy, dpi);
    qa = p->q_fz2;
    qb = vdyn_mf_q_fz1(p) + p->q_fz3 * gamma * gamma;
    qc = -fz / ext;
    if (qa != 0.0) {
        x = (-qb + sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
    } else {
        x = -qc / qb;
    }
    *rho = fmax(x * r0, 0.0);
    *rl = fmax(r_omega - *rho, 0.0);
    rho_for_cz = fz == 0.0 ? 1e-6 : *rho;
    *cz = fz / rho_for_cz;
}

void vdyn_mf_contact_patch(const vdyn_mf *p, double fz, double dpi, double *a, double *b)
{
    double r0 = p->unloaded_radius, w = p->width;
    double ncz = vdyn_mf_pressure_stiffness(p, dpi);
    double rl = r0 - fz / ncz;
    double bottoming = p->rim_radius + p->bottom_offst;
    if (rl - bottoming < 0.0) {
        fz = (r0 - bottoming) * ncz;
    }
    if (vdyn_mf_is_mf52(p)) {
        double q_a1 = p->q_a1, q_a2 = p->q_a2, f;
        if (q_a1 == 0.0 && q_a2 == 0.0) {
            /* Defaults of the reference (empirical fit to the stiffness ratio) */
            double y = log10(r0 * p->vertical_stiffness / p->fnomin);
            q_a1 = -0.0388 * (y * y * y) + 0.2509 * y * y - 0.6283 * y + 0.6279;
            q_a2 = 1.693 * q_a1 * q_a1;
        }
        f = fz / p->fnomin;
        *a = r0 * (q_a2 * f + q_a1 * sqrt(f));
        *b = w / 2.0;
    } else {
        double f = fz / (ncz * r0);
        *a = r0 * (p->q_ra2 * f + p->q_ra1 * sqrt(f));
        *b = w * (p->q_rb2 * f + p->q_rb1 * cbrt(f));
    }
}

double vdyn_mf62_load_from_loaded_radius(const vdyn_mf *p, double rl, double r_omega,
                                         double omega, double gamma, double fx, double fy,
                                         double dpi, double *rho_z_out)
{
    double r0 = p->unloaded_radius, fz0 = p->fnomin;
    double ratio = rl / r_omega;
    /* asymmetric effect of camber and lateral force */
    double sfyg = (p->q_fys1 + p->q_fys2 * ratio + p->q_fys3 * ratio * ratio) * gamma;
    double rho_zfr = fmax(r_omega - rl, 0.0);                        /* free-rolling deflection */
    double rtw = (1.075 - 0.5 * p->aspect_ratio) * p->width;          /* reference tread width */
    double cam_rl = (p->q_cam1 * rl + p->q_cam2 * rl * rl) * gamma;
    double cam_ro = (p->q_cam1 * r_omega + p->q_cam2 * r_omega * r_omega) * gamma;
    double rho_zg = cam_rl * cam_rl * (rtw / 8.0) * fabs(tan(gamma)) / (cam_ro * cam_ro) -
                    p->q_cam3 * rho_zfr * fabs(gamma); /* deflection due to camber */
    double rho_z, lateral, ex, fcorr, x;
    if (isnan(rho_zg)) {
        rho_zg = 0.0; /* 0/0 without camber */
    }
    rho_z = fmax(rho_zfr + rho_zg, 1e-12);
    lateral = pow(rho_z / r0, p->q_fcy2) * p->q_fcy * (fy - sfyg) / fz0;
    ex = p->q_fcx * fx / fz0;
    fcorr = (1.0 + p->q_v2 * (r0 / p->longvl) * fabs(omega) - ex * ex - lateral * lateral) *
            (1.0 + p->pfz1 * dpi);
    x = rho_z / r0;
    *rho_z_out = rho_z;
    return fcorr * (vdyn_mf_q_fz1(p) * x + p->q_fz2 * x * x) * fz0;
}

/* The secant iteration of MFeval on Rl (start 0.95 R0 and R0, tolerance 1e-6·FNOMIN, at most
 * 20 evaluations). */
void vdyn_mf62_deflection_from_load(const vdyn_mf *p, double fz, double r_omega, double omega,
                                    double gamma, double fx, double fy, double dpi, double *rho_z,
                                    double *rl, double *cz)
{
    double r0 = p->unloaded_radius;
    double tol = p->fnomin * 1e-6;
    double x0 = 0.95 * r0, x1 = r0, y0, y1, x, rho_unused, rho_for_cz;
    int k;
    y0 = vdyn_mf62_load_from_loaded_radius(p, x0, r_omega, omega, gamma, fx, fy, dpi,
                                           &rho_unused) - fz;
    y1 = vdyn_mf62_load_from_loaded_radius(p, x1, r_omega, omega, gamma, fx, fy, dpi,
                                           &rho_unused) - fz;
    x = x1;
    for (k = 3; k <= 20; ++k) {
        double y;
        x = x1 - (x1 - x0) / (y1 - y0) * y1;
        y = vdyn_mf62_load_from_loaded_radius(p, x, r_omega, omega, gamma, fx, fy, dpi,
                                              &rho_unused) - fz;
        if (fabs(y) <= tol) {
            break;
        }
        if (fabs(y1) < fabs(y0)) {
            x0 = x1;
            y0 = y1;
        }
        x1 = x;
        y1 = y;
    }
    vdyn_mf62_load_from_loaded_radius(p, x, r_omega, omega, gamma, fx, fy, dpi, rho_z);
    *rl = x;
    rho_for_cz = fz == 0.0 ? 1e-6 : *rho_z;
    *cz = fz / rho_for_cz;
}
