/* The trapezoidal Newton step of every generated model (DESIGN §3, seed eqs. 9-16) and the
 * initial acceleration: the algorithm of vdyn_runtime::step_driver::trapezoidal_step, with the
 * same floating-point operations in the same order (vdyn_model.h). */
#include "vdyn_model.h"

#include <math.h>
#include <string.h>

/* Divergence rules of the Rust driver (vdyn_runtime::step_driver): a correction above
 * divergence_absolute that grew by divergence_growth, or any above divergence_huge. */
static const double divergence_absolute = 1.0e3;
static const double divergence_growth = 10.0;
static const double divergence_huge = 1.0e8;

double vdyn_inf_norm(const double *v, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        m = fabs(v[i]) > m ? fabs(v[i]) : m;
    }
    return m;
}

int vdyn_all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

static const double *member(const void *matrices, size_t offset)
{
    return (const double *)(const void *)((const char *)matrices + offset);
}

int vdyn_initial_acceleration(const vdyn_model_desc *model, vdyn_state_ref state,
                              const void *params, const void *inputs, void *matrices)
{
    model->evaluate(params, state.q, state.qd, inputs, matrices, state.table_clamps);
    model->tangent_solve(matrices, 0.0, member(matrices, model->forces_offset), state.qdd);
    return vdyn_all_finite(state.qdd, model->nq) ? VDYN_CONVERGED : VDYN_NON_FINITE;
}

int vdyn_init_at_rest(const vdyn_model_desc *model, vdyn_state_ref state, const void *params,
                      const void *inputs, void *matrices)
{
    int i;
    memset(matrices, 0, model->matrices_size);
    *state.t = 0.0;
    *state.table_clamps = 0;
    for (i = 0; i < model->nq; ++i) {
        state.q[i] = 0.0;
        state.qd[i] = 0.0;
    }
    return vdyn_initial_acceleration(model, state, params, inputs, matrices);
}

/* f = dt^2/4 (M qdd - Q) (seed eq. 15), summed over the structural pattern of M. */
static void residual(const vdyn_model_desc *model, const void *matrices, double dt,
                     const double *qdd, double *f)
{
    const int nq = model->nq;
    const double *mass = member(matrices, model->mass_offset);
    const double *forces = member(matrices, model->forces_offset);
    const double h = dt * dt / 4.0;
    int k, r;
    for (r = 0; r < nq; ++r) {
        f[r] = 0.0;
    }
    for (k = 0; k < model->npattern; ++k) {
        const int row = model->mass_pattern[k][0];
        const int column = model->mass_pattern[k][1];
        f[row] += h * qdd[column] * mass[row * nq + column];
    }
    for (r = 0; r < nq; ++r) {
        f[r] += -h * forces[r];
    }
}

/* q̇ = 2/dt q + q̇*, q̈ = 4/dt² q + q̈* (seed eqs. 9, 11). */
static void trapezoidal_rates(int nq, double dt, const double *q, const double *qd_star,
                              const double *qdd_star, double *qd, double *qdd)
{
    int i;
    for (i = 0; i < nq; ++i) {
        qd[i] = 2.0 / dt * q[i] + qd_star[i];
        qdd[i] = 4.0 / (dt * dt) * q[i] + qdd_star[i];
    }
}

vdyn_status vdyn_step(const vdyn_model_desc *model, const vdyn_step_settings *settings,
                      vdyn_state_ref state, const void *params, const void *inputs,
                      void *matrices, double *work, double *y)
{
    const int nq = model->nq;
    const double dt = settings->dt;
    const double t1 = *state.t + dt;
    double *qd_star = work, *qdd_star = work + nq, *q = work + 2 * nq, *qd = work + 3 * nq;
    double *qdd = work + 4 * nq, *f = work + 5 * nq, *rhs = work + 6 * nq;
    double *delta = work + 7 * nq, *qdd_exact = work + 8 * nq;
    double previous_delta = HUGE_VAL;
    unsigned long clamps = *state.table_clamps;
    vdyn_status status;
    int i, converged = 0;
    memset(matrices, 0, model->matrices_size);
    status.code = VDYN_CONVERGED;
    status.iterations = 0;
    status.delta_norm = HUGE_VAL;
    for (i = 0; i < nq; ++i) {
        /* q̇* = −(2/dt q_n + q̇_n), q̈* = −(4/dt² q_n + 4/dt q̇_n + q̈_n) (seed eqs. 10, 12);
         * the predictor is a constant-acceleration extrapolation */
        qd_star[i] = -(2.0 / dt * state.q[i] + state.qd[i]);
        qdd_star[i] = -(4.0 / (dt * dt) * state.q[i] + 4.0 / dt * state.qd[i] + state.qdd[i]);
        q[i] = state.q[i] + dt * state.qd[i] + 0.5 * dt * dt * state.qdd[i];
    }
    while (status.iterations < settings->max_iterations) {
        trapezoidal_rates(nq, dt, q, qd_star, qdd_star, qd, qdd);
        if (!vdyn_all_finite(q, nq)) {
            status.code = VDYN_NON_FINITE;
            return status;
        }
        model->evaluate(params, q, qd, inputs, matrices, &clamps);
        if (!vdyn_all_finite(member(matrices, model->forces_offset), nq)) {
            status.code = VDYN_NON_FINITE;
            return status;
        }
        residual(model, matrices, dt, qdd, f);
        for (i = 0; i < nq; ++i) {
            rhs[i] = -f[i];
        }
        /* T Δq = −f, T = M + dt/2 C + dt²/4 K (seed eq. 16) */
        model->tangent_solve(matrices, dt, rhs, delta);
        status.iterations += 1;
        if (!vdyn_all_finite(delta, nq)) {
            status.code = VDYN_NON_FINITE;
            return status;
        }
        status.delta_norm = vdyn_inf_norm(delta, nq);
        {
            const int grew =
                status.iterations > 1 && status.delta_norm > divergence_growth * previous_delta;
            if ((status.delta_norm > divergence_absolute && grew) ||
                status.delta_norm > divergence_huge) {
                status.code = VDYN_DIVERGED;
                return status;
            }
        }
        for (i = 0; i < nq; ++i) {
            q[i] += delta[i];
        }
        previous_delta = status.delta_norm;
        if (status.delta_norm < settings->tolerance) {
            converged = 1;
            break;
        }
    }
    /* No evaluation at the accepted q: its q̇, q̈ are the trapezoidal ones. */
    trapezoidal_rates(nq, dt, q, qd_star, qdd_star, qd, qdd);
    if (!(vdyn_all_finite(q, nq) && vdyn_all_finite(qd, nq) && vdyn_all_finite(qdd, nq))) {
        status.code = VDYN_NON_FINITE;
        return status;
    }
    *state.t = t1;
    memcpy(state.q, q, (size_t)nq * sizeof *q);
    memcpy(state.qd, qd, (size_t)nq * sizeof *qd);
    memcpy(state.qdd, qdd, (size_t)nq * sizeof *qdd);
    *state.table_clamps = clamps;
    if (y != NULL && model->outputs != NULL) {
        /* the channels at the accepted state, q̈ from M q̈ = Q there (as the maneuver
         * outputs); their table lookups are not the step's clamps */
        unsigned long output_clamps = 0;
        model->evaluate(params, state.q, state.qd, inputs, matrices, &output_clamps);
        model->tangent_solve(matrices, 0.0, member(matrices, model->forces_offset), qdd_exact);
        model->outputs(params, state.q, state.qd, qdd_exact, inputs, y, &output_clamps);
    }
    status.code = converged ? VDYN_CONVERGED : VDYN_NOT_CONVERGED;
    return status;
}
