/* Internal to the C runtime's Magic Formula (not for generated code): the intermediate
 * quantities of vdyn-runtime/src/tyre/ as C structs, and the functions of the files
 * vdyn_mf_*.c, one per Rust file. Names and equation numbers follow the Rust code. */

#ifndef VDYN_MF_INTERNAL_H
#define VDYN_MF_INTERNAL_H

#include "vdyn_runtime.h"

#include <math.h>

/* std::f64::consts::PI, FRAC_PI_2 */
#define VDYN_PI 3.14159265358979323846264338327950288
#define VDYN_FRAC_PI_2 1.57079632679489661923132169163975144

/* Numerical guard of the book (4.E6a), added with the sign of the quantity beside it. */
#define VDYN_MF_EPSILON 1e-6

/* FITTYP 6 or 21: MF 5.2 */
static inline int vdyn_mf_is_mf52(const vdyn_mf *p)
{
    return p->fittyp == 6.0 || p->fittyp == 21.0;
}

/* FITTYP 62: the MF 6.2 vertical law */
static inline int vdyn_mf_is_mf62(const vdyn_mf *p)
{
    return p->fittyp == 62.0;
}

/* sign() with sign(0) = +1 (the book's guards against division by zero) */
static inline double vdyn_sign_nonzero(double x)
{
    return x < 0.0 ? -1.0 : 1.0;
}

/* sign() with sign(0) = 0 (MATLAB's) */
static inline double vdyn_sign_or_zero(double x)
{
    if (x > 0.0) {
        return 1.0;
    }
    if (x < 0.0) {
        return -1.0;
    }
    return 0.0;
}

/* Rust f64::clamp (NaN stays NaN) */
static inline double vdyn_clamp(double x, double lo, double hi)
{
    if (x < lo) {
        x = lo;
    }
    if (x > hi) {
        x = hi;
    }
    return x;
}

/* ---- inputs.rs ---- */

/* The inputs after the use mode's checks, plus the unclipped ones some outputs use. */
typedef struct {
    double fz, fz_low_limit, kappa, alpha, gamma, phit, vx, p;
    double u_fz, u_kappa;
    double reduction_smooth;
    int low_speed;
    double dkappa_dinput, dalpha_dinput;
} vdyn_mf_conditioned;

/* Book 4.E1-4.E8 at one operating point. */
typedef struct {
    double fz0_prime, dfz, dpi, alpha_star, dalpha_star, gamma_star, cos_alpha_prime;
    double lmux_star, lmuy_star, lmux_prime, lmuy_prime;
} vdyn_mf_basic;

void vdyn_mf_condition(const vdyn_mf *p, vdyn_use_mode mode, const vdyn_tyre_input *input,
                       vdyn_mf_conditioned *c);
void vdyn_mf_basic_quantities(const vdyn_mf *p, vdyn_use_mode mode,
                              const vdyn_mf_conditioned *c, double mu_road, vdyn_mf_basic *b);

/* y = sin(C atan(Bx - E(Bx - atan Bx))) without D */
static inline double vdyn_magic_sine(double b, double c, double e, double x)
{
    double bx = b * x;
    return sin(c * atan(bx - e * (bx - atan(bx))));
}

/* cos(C atan(Bx - E(Bx - atan Bx))) */
static inline double vdyn_magic_cosine(double b, double c, double e, double x)
{
    double bx = b * x;
    return cos(c * atan(bx - e * (bx - atan(bx))));
}

/* d/dx of vdyn_magic_sine (E held constant) */
static inline double vdyn_magic_sine_dx(double b, double c, double e, double x)
{
    double bx = b * x;
    double phi = bx - e * (bx - atan(bx));
    return cos(c * atan(phi)) * c / (1.0 + phi * phi) * (b - e * (b - b / (1.0 + bx * bx)));
}

/* d/dB of vdyn_magic_cosine (E held constant) */
static inline double vdyn_magic_cosine_db(double b, double c, double e, double x)
{
    double bx = b * x;
    double psi = bx - e * (bx - atan(bx));
    return -sin(c * atan(psi)) * c / (1.0 + psi * psi) * (x - e * (x - x / (1.0 + bx * bx)));
}

/* d/dx cos(atan(a x)) = -a² x / (1 + (a x)²)^(3/2) */
static inline double vdyn_cos_atan_dx(double a, double x)
{
    double ax = a * x;
    return -a * ax / pow(1.0 + ax * ax, 1.5);
}

/* Clip a curvature factor to <= 1 when the limit checks are on */
static inline double vdyn_limit_curvature(double e, vdyn_use_mode mode)
{
    return mode.limit_checks && e > 1.0 ? 1.0 : e;
}

/* ---- turn_slip.rs ---- */

/* The spin of the contact (4.76) and the camber reduction factor eps_gamma (4.90). */
typedef struct {
    double phi, epsilon_gamma;
} vdyn_mf_spin;

vdyn_mf_spin vdyn_mf_spin_of(const vdyn_mf *p, const vdyn_mf_conditioned *c, double dfz,
                             double omega);
double vdyn_mf_zeta1(const vdyn_mf *p, double dfz, double kappa, double phi);
void vdyn_mf_lateral_zetas(const vdyn_mf *p, double dfz, double alpha, double phi,
                           double *zeta2, double *zeta3);
double vdyn_mf_zeta4(const vdyn_mf *p, vdyn_use_mode mode, double dfz, double vx,
                     const vdyn_mf_spin *spin, double kya, double kya0, double kyg0,
                     double svyg);
double vdyn_mf_zeta5(const vdyn_mf *p, double phi);
double vdyn_mf_zeta6(const vdyn_mf *p, double phi);
void vdyn_mf_spin_moment(const vdyn_mf *p, double fz, double fz0_prime, double dfz, double gamma,
                         double phit, double muy, double gyk, double epsilon_gamma,
                         double *zeta7, double *zeta8);

/* ---- longitudinal.rs ---- */

typedef struct {
    double fx0, mux, kxk, dfx0_dkappa;
} vdyn_mf_pure_longitudinal;

vdyn_mf_pure_longitudinal vdyn_mf_pure_longitudinal_force(const vdyn_mf *p, vdyn_use_mode mode,
                                                          const vdyn_mf_conditioned *c,
                                                          const vdyn_mf_basic *b, double zeta1);
void vdyn_mf_gxa_with_slope(const vdyn_mf *p, vdyn_use_mode mode, double kappa,
                            double alpha_star, double gamma_star, double dfz, double *gxa,
                            double *dgxa);

/* ---- lateral.rs ---- */

typedef struct {
    double fy0, muy, kya, kyg0, shy, svy, by, cy, zeta2, dfy0_dalpha_star;
} vdyn_mf_pure_lateral;

typedef struct {
    double fy, gyk, svyk, dfy_dalpha_star;
} vdyn_mf_combined_lateral;

/* `spin` NULL without turn slip */
vdyn_mf_pure_lateral vdyn_mf_pure_lateral_force(const vdyn_mf *p, vdyn_use_mode mode,
                                                const vdyn_mf_conditioned *c,
                                                const vdyn_mf_basic *b, double gamma_star,
                                                const vdyn_mf_spin *spin);
vdyn_mf_combined_lateral vdyn_mf_combined_lateral_force(const vdyn_mf *p, vdyn_use_mode mode,
                                                        const vdyn_mf_conditioned *c,
                                                        const vdyn_mf_basic *b,
                                                        const vdyn_mf_pure_lateral *pure);
void vdyn_mf_gyk_with_slope(const vdyn_mf *p, vdyn_use_mode mode, double kappa,
                            double alpha_star, double gamma_star, double dfz, double *gyk,
                            double *dgyk);

/* ---- aligning.rs ---- */

typedef struct {
    double mz, t, mzr;
} vdyn_mf_aligning;

typedef struct {
    const vdyn_mf_pure_lateral *pure_lateral;
    double kxk, fx, fy, svyk, gyk;
} vdyn_mf_forces_for_mz;

vdyn_mf_aligning vdyn_mf_aligning_moment(const vdyn_mf *p, vdyn_use_mode mode,
                                         const vdyn_mf_conditioned *c, const vdyn_mf_basic *b,
                                         const vdyn_mf_spin *spin,
                                         const vdyn_mf_forces_for_mz *f);

/* ---- overturning.rs, rolling_resistance.rs, relaxation.rs ---- */

double vdyn_mf_overturning_moment(const vdyn_mf *p, double fz, double gamma, double fy,
                                  double dpi);
double vdyn_mf_rolling_resistance_moment(const vdyn_mf *p, double fz, double kappa, double gamma,
                                         double vx, double pressure, double fx);
void vdyn_mf_relaxation(const vdyn_mf *p, double fz, double gamma, double pressure, double kxk,
                        double kya, double *cx, double *cy, double *sigma_kappa,
                        double *sigma_alpha);

/* ---- vertical.rs, vertical_mf62.rs ---- */

double vdyn_mf_free_radius(const vdyn_mf *p, double omega);
double vdyn_mf_pressure_stiffness(const vdyn_mf *p, double dpi);
double vdyn_mf_effective_rolling_radius(const vdyn_mf *p, double fz, double omega, double dpi);
void vdyn_mf_rolling_radius_and_speed(const vdyn_mf *p, double fz, double kappa, double vx,
                                      double dpi, double *re, double *omega);
double vdyn_mf_q_fz1(const vdyn_mf *p);
void vdyn_mf_deflection_from_load(const vdyn_mf *p, double fz, double omega, double gamma,
                                  double fx, double fy, double dpi, double r_omega, double *rho,
                                  double *rl, double *cz);
void vdyn_mf_contact_patch(const vdyn_mf *p, double fz, double dpi, double *a, double *b);
double vdyn_mf62_load_from_loaded_radius(const vdyn_mf *p, double rl, double r_omega,
                                         double omega, double gamma, double fx, double fy,
                                         double dpi, double *rho_z);
void vdyn_mf62_deflection_from_load(const vdyn_mf *p, double fz, double r_omega, double omega,
                                    double gamma, double fx, double fy, double dpi, double *rho_z,
                                    double *rl, double *cz);

#endif /* VDYN_MF_INTERNAL_H */
