/* Run-time checks of the numbers a user sets while a model runs (DESIGN §5, "Bad numbers at
 * run time"): the step's inputs and the bodies' masses and inertias. The twin of
 * vdyn_runtime::physical (the same rules, the same defect numbers). */
#include "vdyn_model.h"

#include <math.h>

int vdyn_first_non_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return i;
        }
    }
    return -1;
}

int vdyn_first_non_finite_input(int ni, const double *value, const double *rate,
                                const double *accel)
{
    int i;
    for (i = 0; i < ni; ++i) {
        if (!(isfinite(value[i]) && isfinite(rate[i]) && isfinite(accel[i]))) {
            return i;
        }
    }
    return -1;
}

/* The principal minor of rows and columns a, b of the 3 x 3 row-major m. */
static double minor2(const double m[9], int a, int b)
{
    return m[3 * a + a] * m[3 * b + b] - m[3 * a + b] * m[3 * b + a];
}

static double det3(const double m[9])
{
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
           m[2] * (m[3] * m[7] - m[4] * m[6]);
}

int vdyn_body_defect(double mass, const double inertia[9])
{
    const double trace = inertia[0] + inertia[4] + inertia[8];
    const double scale = fabs(trace) + 1.0e-300;
    double s[9];
    int k;
    if (!isfinite(mass) || vdyn_first_non_finite(inertia, 9) >= 0) {
        return VDYN_BODY_NON_FINITE;
    }
    if (mass <= 0.0) {
        return VDYN_BODY_MASS_NOT_POSITIVE;
    }
    if (fabs(inertia[1] - inertia[3]) > 1.0e-12 * scale ||
        fabs(inertia[2] - inertia[6]) > 1.0e-12 * scale ||
        fabs(inertia[5] - inertia[7]) > 1.0e-12 * scale) {
        return VDYN_BODY_INERTIA_NOT_SYMMETRIC;
    }
    /* positive definite: the leading principal minors are positive (Sylvester) */
    if (!(inertia[0] > 0.0 && minor2(inertia, 0, 1) > 0.0 && det3(inertia) > 0.0)) {
        return VDYN_BODY_INERTIA_NOT_POSITIVE_DEFINITE;
    }
    /* the triangle inequality of the principal moments: S = tr(I)/2 1 - I (the second moment
     * of the mass about the COM) is positive semidefinite, 1e-9 tr(I) of rounding allowed as
     * the model reader does; every principal minor of S >= 0 against its rounding */
    for (k = 0; k < 9; ++k) {
        s[k] = -inertia[k];
    }
    for (k = 0; k < 3; ++k) {
        s[4 * k] += 0.5 * trace + 1.0e-9 * trace;
    }
    if (s[0] < -1.0e-12 * scale || s[4] < -1.0e-12 * scale || s[8] < -1.0e-12 * scale ||
        minor2(s, 0, 1) < -1.0e-12 * scale * scale ||
        minor2(s, 0, 2) < -1.0e-12 * scale * scale ||
        minor2(s, 1, 2) < -1.0e-12 * scale * scale ||
        det3(s) < -1.0e-12 * scale * scale * scale) {
        return VDYN_BODY_TRIANGLE_INEQUALITY;
    }
    return VDYN_BODY_OK;
}

int vdyn_first_body_defect(int nb, const double *mass, const double *inertia, int *defect)
{
    int b;
    for (b = 0; b < nb; ++b) {
        const int d = vdyn_body_defect(mass[b], inertia + 9 * b);
        if (d != VDYN_BODY_OK) {
            if (defect != NULL) {
                *defect = d;
            }
            return b;
        }
    }
    if (defect != NULL) {
        *defect = VDYN_BODY_OK;
    }
    return -1;
}

int vdyn_refuse_step(int invalid_body, int ni, const double *value, const double *rate,
                     const double *accel, vdyn_status *status)
{
    int k;
    if (invalid_body >= 0) {
        k = invalid_body;
        status->code = VDYN_BAD_PARAMETER;
    } else if ((k = vdyn_first_non_finite_input(ni, value, rate, accel)) >= 0) {
        status->code = VDYN_BAD_INPUT;
    } else {
        return 0;
    }
    status->iterations = 0;
    status->delta_norm = 0.0;
    status->substeps = 0;
    status->index = k;
    return 1;
}
