/* The trapezoidal Newton step of every generated model (DESIGN §3, seed eqs. 9-16) and the
 * initial acceleration: the algorithm of vdyn_runtime::step_driver::trapezoidal_step, with the
 * same floating-point operations in the same order (vdyn_model.h). */
#include "vdyn_model.h"
#include "vdyn_runtime.h"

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

unsigned long vdyn_table_exits_total(const vdyn_model_desc *model, const unsigned long *exits)
{
    unsigned long total = 0;
    int k;
    for (k = 0; k < model->ntables; ++k) {
        total += exits[k];
    }
    return total;
}

/* The first table (plan order) whose model option is `extrapolate: error` and that has been
 * evaluated outside its range (Rust `table_range_error` over `for_each_table`), or -1. The
 * mode is read from the parameters, as the tables' evaluation reads it. */
static int stopping_table(const vdyn_model_desc *model, const void *params,
                          const unsigned long *exits)
{
    int k;
    for (k = 0; k < model->ntables; ++k) {
        const vdyn_table *table =
            (const vdyn_table *)(const void *)((const char *)params + model->table_offsets[k]);
        if (table->extrapolate == VDYN_TABLE_ERROR && exits[k] > 0) {
            return k;
        }
    }
    return -1;
}

int vdyn_initial_acceleration(const vdyn_model_desc *model, vdyn_state_ref state,
                              const void *params, const void *inputs, void *matrices)
{
    model->evaluate(params, state.q, state.qd, inputs, matrices, state.table_exits);
    *state.table_clamps = vdyn_table_exits_total(model, state.table_exits);
    model->tangent_solve(matrices, 0.0, member(matrices, model->forces_offset), state.qdd);
    return vdyn_all_finite(state.qdd, model->nq) ? VDYN_CONVERGED : VDYN_NON_FINITE;
}

int vdyn_init_at_rest(const vdyn_model_desc *model, vdyn_state_ref state, const void *params,
                      const void *inputs, void *matrices)
{
    int i;
    memset(matrices, 0, model->matrices_size);
    *state.t = 0.0;
    for (i = 0; i < model->ntables; ++i) {
        state.table_exits[i] = 0;
    }
    *state.table_clamps = 0;
    if (state.recovered_steps != NULL) {
        *state.recovered_steps = 0;
    }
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

/* The coordinate of the first non-finite entry of any of the vectors (n each; b, c may be
 * NULL), -1 when none. */
static int non_finite_coordinate(const double *a, const double *b, const double *c, int n)
{
    int k = vdyn_first_non_finite(a, n);
    if (k < 0 && b != NULL) {
        k = vdyn_first_non_finite(b, n);
    }
    if (k < 0 && c != NULL) {
        k = vdyn_first_non_finite(c, n);
    }
    return k;
}

/* One trapezoidal solve of dt from (t, q_n, qd_n, qdd_n) (vdyn_runtime::step_driver::
 * trapezoidal_step): the accepted state in q, qd, qdd of `work`; the step's range exits added
 * to the per-table counters `exits`. Returns CONVERGED, NOT_CONVERGED (q, qd, qdd hold the
 * last iterate's state), NON_FINITE (*culprit: the coordinate) or DIVERGED; *iterations and
 * *delta_norm as the status reports them. */
static int newton_solve(const vdyn_model_desc *model, double dt, int max_iterations,
                        double tolerance, double t, const double *q_n, const double *qd_n,
                        const double *qdd_n, const void *params, const void *inputs,
                        void *matrices, double *work, unsigned long *exits, int *iterations,
                        double *delta_norm, int *culprit)
{
    const int nq = model->nq;
    double *qd_star = work, *qdd_star = work + nq, *q = work + 2 * nq, *qd = work + 3 * nq;
    double *qdd = work + 4 * nq, *f = work + 5 * nq, *rhs = work + 6 * nq;
    double *delta = work + 7 * nq;
    double previous_delta = HUGE_VAL;
    int i, converged = 0;
    (void)t; /* the kernels do not read the time: the inputs carry it */
    *iterations = 0;
    *delta_norm = HUGE_VAL;
    for (i = 0; i < nq; ++i) {
        /* q̇* = −(2/dt q_n + q̇_n), q̈* = −(4/dt² q_n + 4/dt q̇_n + q̈_n) (seed eqs. 10, 12);
         * the predictor is a constant-acceleration extrapolation */
        qd_star[i] = -(2.0 / dt * q_n[i] + qd_n[i]);
        qdd_star[i] = -(4.0 / (dt * dt) * q_n[i] + 4.0 / dt * qd_n[i] + qdd_n[i]);
        q[i] = q_n[i] + dt * qd_n[i] + 0.5 * dt * dt * qdd_n[i];
    }
    while (*iterations < max_iterations) {
        trapezoidal_rates(nq, dt, q, qd_star, qdd_star, qd, qdd);
        if ((*culprit = vdyn_first_non_finite(q, nq)) >= 0) {
            return VDYN_NON_FINITE;
        }
        model->evaluate(params, q, qd, inputs, matrices, exits);
        if ((*culprit = vdyn_first_non_finite(member(matrices, model->forces_offset), nq)) >=
            0) {
            return VDYN_NON_FINITE;
        }
        residual(model, matrices, dt, qdd, f);
        for (i = 0; i < nq; ++i) {
            rhs[i] = -f[i];
        }
        /* T Δq = −f, T = M + dt/2 C + dt²/4 K (seed eq. 16) */
        model->tangent_solve(matrices, dt, rhs, delta);
        *iterations += 1;
        if ((*culprit = vdyn_first_non_finite(delta, nq)) >= 0) {
            return VDYN_NON_FINITE;
        }
        *delta_norm = vdyn_inf_norm(delta, nq);
        {
            const int grew = *iterations > 1 && *delta_norm > divergence_growth * previous_delta;
            if ((*delta_norm > divergence_absolute && grew) || *delta_norm > divergence_huge) {
                return VDYN_DIVERGED;
            }
        }
        for (i = 0; i < nq; ++i) {
            q[i] += delta[i];
        }
        previous_delta = *delta_norm;
        if (*delta_norm < tolerance) {
            converged = 1;
            break;
        }
    }
    /* No evaluation at the accepted q: its q̇, q̈ are the trapezoidal ones. */
    trapezoidal_rates(nq, dt, q, qd_star, qdd_star, qd, qdd);
    if ((*culprit = non_finite_coordinate(q, qd, qdd, nq)) >= 0) {
        return VDYN_NON_FINITE;
    }
    return converged ? VDYN_CONVERGED : VDYN_NOT_CONVERGED;
}

/* The step as 2^halvings substeps of dt / 2^halvings from the state (step recovery,
 * vdyn_runtime::step_driver::recovering_step): 1 when every substep converged (the accepted
 * state in q, qd, qdd of `work`, the summed iterations in *iterations), 0 when one failed. */
static int substeps(const vdyn_model_desc *model, const vdyn_step_settings *settings,
                    int halvings, vdyn_state_ref state, const void *params, const void *inputs,
                    void *matrices, double *work, unsigned long *exits, int *iterations,
                    double *delta_norm)
{
    const int nq = model->nq;
    const int count = 1 << halvings;
    /* dt / 2^h is exact in binary floating point */
    const double h = settings->dt / (double)count;
    double *q = work + 2 * nq, *qd = work + 3 * nq, *qdd = work + 4 * nq;
    double *substep_q = work + 9 * nq, *substep_qd = work + 10 * nq;
    double *substep_qdd = work + 11 * nq;
    int k, used, culprit;
    memcpy(substep_q, state.q, (size_t)nq * sizeof *q);
    memcpy(substep_qd, state.qd, (size_t)nq * sizeof *q);
    memcpy(substep_qdd, state.qdd, (size_t)nq * sizeof *q);
    *iterations = 0;
    for (k = 0; k < count; ++k) {
        const double t_k = *state.t + (double)k * h;
        if (newton_solve(model, h, settings->max_iterations, settings->tolerance, t_k, substep_q,
                         substep_qd, substep_qdd, params, inputs, matrices, work, exits, &used,
                         delta_norm, &culprit) != VDYN_CONVERGED) {
            return 0;
        }
        *iterations += used;
        memcpy(substep_q, q, (size_t)nq * sizeof *q);
        memcpy(substep_qd, qd, (size_t)nq * sizeof *q);
        memcpy(substep_qdd, qdd, (size_t)nq * sizeof *q);
    }
    return 1;
}

vdyn_status vdyn_step(const vdyn_model_desc *model, const vdyn_step_settings *settings,
                      vdyn_state_ref state, const void *params, const void *inputs,
                      void *matrices, double *work, double *y)
{
    const int nq = model->nq;
    const double *q = work + 2 * nq, *qd = work + 3 * nq, *qdd = work + 4 * nq;
    double *qdd_exact = work + 8 * nq;
    /* every solve's range exits, accepted or not (the Rust tables count every evaluation) */
    unsigned long *exits = state.table_exits;
    const int max_halvings = settings->max_halvings < VDYN_MAX_HALVINGS_LIMIT
                                 ? settings->max_halvings
                                 : VDYN_MAX_HALVINGS_LIMIT;
    vdyn_status status;
    int full, halvings, full_iterations, culprit = -1, full_culprit;
    double full_delta_norm;
    memset(matrices, 0, model->matrices_size);
    status.substeps = 1;
    status.index = -1;
    /* a state made non-finite by its owner: refused (NON_FINITE naming the coordinate), as
     * the Rust Simulation::step refuses it */
    if ((status.index = non_finite_coordinate(state.q, state.qd, state.qdd, nq)) >= 0) {
        status.code = VDYN_NON_FINITE;
        status.iterations = 0;
        status.delta_norm = 0.0;
        status.substeps = 0;
        return status;
    }
    full = newton_solve(model, settings->dt, settings->max_iterations, settings->tolerance,
                        *state.t, state.q, state.qd, state.qdd, params, inputs, matrices, work,
                        exits, &status.iterations, &status.delta_norm, &culprit);
    full_culprit = culprit;
    status.code = full;
    full_iterations = status.iterations;
    full_delta_norm = status.delta_norm;
    if (full != VDYN_CONVERGED && max_halvings > 0) {
        /* Step recovery (DESIGN §5): 2, 4, ... 2^max_halvings substeps, the inputs held */
        for (halvings = 1; halvings <= max_halvings; ++halvings) {
            if (substeps(model, settings, halvings, state, params, inputs, matrices, work,
                         exits, &status.iterations, &status.delta_norm)) {
                status.code = VDYN_RECOVERED;
                status.substeps = 1 << halvings;
                break;
            }
        }
        if (status.code != VDYN_RECOVERED && full == VDYN_NOT_CONVERGED) {
            /* not recovered: the full step's unconverged state, solved again (bit for bit) */
            status.code =
                newton_solve(model, settings->dt, settings->max_iterations, settings->tolerance,
                             *state.t, state.q, state.qd, state.qdd, params, inputs, matrices,
                             work, exits, &status.iterations, &status.delta_norm, &culprit);
        } else if (status.code != VDYN_RECOVERED) {
            /* not recovered: the full step's error (the state unchanged) */
            status.code = full;
            status.iterations = full_iterations;
            status.delta_norm = full_delta_norm;
        }
    }
    *state.table_clamps = vdyn_table_exits_total(model, exits);
    /* A table asked to stop outside its range stops the step, whatever Newton did (DESIGN §3) */
    status.index = stopping_table(model, params, exits);
    if (status.index >= 0) {
        status.code = VDYN_TABLE_RANGE;
        return status;
    }
    if (status.code == VDYN_NON_FINITE || status.code == VDYN_DIVERGED) {
        status.index = status.code == VDYN_NON_FINITE ? full_culprit : -1;
        return status;
    }
    *state.t = *state.t + settings->dt;
    memcpy(state.q, q, (size_t)nq * sizeof *q);
    memcpy(state.qd, qd, (size_t)nq * sizeof *qd);
    memcpy(state.qdd, qdd, (size_t)nq * sizeof *qdd);
    if (status.code == VDYN_RECOVERED && state.recovered_steps != NULL) {
        *state.recovered_steps += 1;
    }
    if (y != NULL && model->outputs != NULL) {
        /* the channels at the accepted state, q̈ from M q̈ = Q there (as the maneuver
         * outputs); their range exits count, as the Rust outputs' evaluations of the same
         * tables do */
        model->evaluate(params, state.q, state.qd, inputs, matrices, exits);
        model->tangent_solve(matrices, 0.0, member(matrices, model->forces_offset), qdd_exact);
        model->outputs(params, state.q, state.qd, qdd_exact, inputs, y, exits);
        *state.table_clamps = vdyn_table_exits_total(model, exits);
    }
    return status;
}
