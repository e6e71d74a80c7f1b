/* Static equilibrium (DESIGN §3 "settle") and the dense LU it factors with: the algorithms of
 * vdyn_formulation::settle and vdyn_runtime::linear_solve, same operations in the same order
 * (vdyn_model.h). */
#include "vdyn_model.h"

#include <float.h>
#include <math.h>
#include <string.h>

int vdyn_lu_factor(int n, double *a, int *pivots)
{
    double scale = 0.0, threshold;
    int i, j, k;
    for (i = 0; i < n * n; ++i) {
        scale = fabs(a[i]) > scale ? fabs(a[i]) : scale;
    }
    threshold = scale * (double)n * DBL_EPSILON;
    for (k = 0; k < n; ++k) {
        int best_row = k;
        double best = fabs(a[k * n + k]);
        for (i = k + 1; i < n; ++i) {
            if (fabs(a[i * n + k]) > best) {
                best = fabs(a[i * n + k]);
                best_row = i;
            }
        }
        if (isnan(best) || best <= threshold) {
            return 1;
        }
        pivots[k] = best_row;
        if (best_row != k) {
            for (j = 0; j < n; ++j) {
                const double swap = a[k * n + j];
                a[k * n + j] = a[best_row * n + j];
                a[best_row * n + j] = swap;
            }
        }
        for (i = k + 1; i < n; ++i) {
            const double l = a[i * n + k] / a[k * n + k];
            a[i * n + k] = l;
            if (l != 0.0) {
                for (j = k + 1; j < n; ++j) {
                    a[i * n + j] -= l * a[k * n + j];
                }
            }
        }
    }
    return 0;
}

void vdyn_lu_solve(int n, const double *a, const int *pivots, double *b)
{
    int r, c;
    for (r = 0; r < n; ++r) {
        const double swap = b[r];
        b[r] = b[pivots[r]];
        b[pivots[r]] = swap;
    }
    for (r = 0; r < n; ++r) {
        double s = b[r];
        for (c = 0; c < r; ++c) {
            s -= a[r * n + c] * b[c];
        }
        b[r] = s;
    }
    for (r = n - 1; r >= 0; --r) {
        double s = b[r];
        for (c = r + 1; c < n; ++c) {
            s -= a[r * n + c] * b[c];
        }
        b[r] = s / a[r * n + r];
    }
}

static const double *member(const void *matrices, size_t offset)
{
    return (const double *)(const void *)((const char *)matrices + offset);
}

/* Q over the settled coordinates. */
static void reduced_forces(const vdyn_model_desc *model, const vdyn_settle_desc *settle,
                           const void *matrices, double *r)
{
    const double *forces = member(matrices, model->forces_offset);
    int a;
    for (a = 0; a < settle->nf; ++a) {
        r[a] = forces[settle->settled[a]];
    }
}

static double two_norm(const double *r, int n)
{
    double s = 0.0;
    int a;
    for (a = 0; a < n; ++a) {
        s += r[a] * r[a];
    }
    return sqrt(s);
}

/* -dQ/dq over the settled coordinates by central differences (the fallback Jacobian), into
 * jac (nf x nf row-major); `trial` nq and `plus`, `minus` nf doubles of workspace. */
static void finite_difference_stiffness(const vdyn_model_desc *model,
                                        const vdyn_settle_desc *settle, const void *params,
                                        const double *q, const double *qd, const void *inputs,
                                        unsigned long *clamps, void *matrices, double *jac,
                                        double *trial, double *plus, double *minus)
{
    const int nf = settle->nf;
    int a, b;
    memcpy(trial, q, (size_t)model->nq * sizeof *trial);
    for (b = 0; b < nf; ++b) {
        const int k = settle->settled[b];
        const double h = 1e-6 * (1.0 + fabs(q[k]));
        trial[k] = q[k] + h;
        model->evaluate(params, trial, qd, inputs, matrices, clamps);
        reduced_forces(model, settle, matrices, plus);
        trial[k] = q[k] - h;
        model->evaluate(params, trial, qd, inputs, matrices, clamps);
        reduced_forces(model, settle, matrices, minus);
        for (a = 0; a < nf; ++a) {
            jac[a * nf + b] = -(plus[a] - minus[a]) / (2.0 * h);
        }
        trial[k] = q[k];
    }
}

int vdyn_settle(const vdyn_model_desc *model, const vdyn_settle_desc *settle, const void *params,
                double *q, const double *qd, const void *inputs, unsigned long *table_exits,
                void *matrices, double *work, int *iwork)
{
    const int nq = model->nq;
    const int nf = settle->nf;
    double *trial = work, *r = work + nq, *trial_r = r + nf, *delta = trial_r + nf;
    double *plus = delta + nf, *minus = plus + nf, *jac = minus + nf, *stiffness = jac + nf * nf;
    const double *forces = member(matrices, model->forces_offset);
    const double *k_matrix = member(matrices, model->stiffness_offset);
    int *pivots = iwork;
    int iteration, a, b;
    model->evaluate(params, q, qd, inputs, matrices, table_exits);
    reduced_forces(model, settle, matrices, r);
    for (iteration = 0; iteration < settle->max_iterations; ++iteration) {
        const double merit = two_norm(r, nf);
        int use_fd, accepted = 0;
        if (vdyn_inf_norm(r, nf) <= settle->tolerance) {
            return VDYN_CONVERGED;
        }
        for (a = 0; a < nf; ++a) {
            for (b = 0; b < nf; ++b) {
                stiffness[a * nf + b] = k_matrix[settle->settled[a] * nq + settle->settled[b]];
            }
        }
        for (use_fd = 0; use_fd < 2 && !accepted; ++use_fd) {
            double alpha = 1.0;
            int search;
            if (use_fd) {
                finite_difference_stiffness(model, settle, params, q, qd, inputs, table_exits,
                                            matrices, jac, trial, plus, minus);
            } else {
                memcpy(jac, stiffness, (size_t)(nf * nf) * sizeof *jac);
            }
            if (vdyn_lu_factor(nf, jac, pivots) != 0) {
                continue;
            }
            /* K delta = Q (Newton on Q = 0 with dQ/dq = -K) */
            memcpy(delta, r, (size_t)nf * sizeof *delta);
            vdyn_lu_solve(nf, jac, pivots, delta);
            if (!vdyn_all_finite(delta, nf)) {
                continue;
            }
            for (search = 0; search < 30; ++search) {
                memcpy(trial, q, (size_t)nq * sizeof *trial);
                for (a = 0; a < nf; ++a) {
                    trial[settle->settled[a]] += alpha * delta[a];
                }
                model->evaluate(params, trial, qd, inputs, matrices, table_exits);
                if (vdyn_all_finite(forces, nq)) {
                    reduced_forces(model, settle, matrices, trial_r);
                    if (two_norm(trial_r, nf) < (1.0 - 1e-4 * alpha) * merit) {
                        memcpy(q, trial, (size_t)nq * sizeof *q);
                        memcpy(r, trial_r, (size_t)nf * sizeof *r);
                        accepted = 1;
                        break;
                    }
                }
                alpha *= 0.5;
            }
        }
        if (!accepted) {
            model->evaluate(params, q, qd, inputs, matrices, table_exits);
            return VDYN_SETTLE_FAILED;
        }
    }
    return vdyn_inf_norm(r, nf) <= settle->tolerance ? VDYN_CONVERGED : VDYN_SETTLE_FAILED;
}
