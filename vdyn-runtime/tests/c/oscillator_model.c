/* A hand-written model over the C runtime's fixed algorithms (vdyn_model.h), for
 * tests/c_driver.rs: one coordinate q, a mass m on a spring of stiffness k + k3 q^2 (cubic
 * hardening) with a damper c and a constant force F,
 *   M = m, Q = F - k q - k3 q^3 - c qd, K = k + 3 k3 q^2, C = c,
 * with its exact tangent solve x = rhs / (m + dt/2 C + dt^2/4 K). Broken on purpose for the
 * error paths: a NaN force beyond a position, a stiffness the settle cannot use (a parameter),
 * a tangent solve off by 1e12 (the `runaway` descriptor). */
#include "vdyn_model.h"

#include <math.h>
#include <stddef.h>

typedef struct {
    double mass, damping, stiffness, cubic, force;
    double nan_beyond;      /* Q is NaN where q > nan_beyond */
    double stiffness_scale; /* K reported as stiffness_scale K (0: singular for the settle) */
} oscillator_params;

typedef struct {
    double mass[1][1];
    double forces[1];
    double stiffness[1][1];
    double damping[1][1];
} oscillator_matrices;

static void evaluate(const void *params, const double *q, const double *qd, const void *inputs,
                     void *matrices, unsigned long *table_clamps)
{
    const oscillator_params *p = (const oscillator_params *)params;
    oscillator_matrices *m = (oscillator_matrices *)matrices;
    (void)inputs;
    (void)table_clamps;
    m->mass[0][0] = p->mass;
    m->forces[0] = q[0] > p->nan_beyond
                       ? NAN
                       : p->force - p->stiffness * q[0] - p->cubic * q[0] * q[0] * q[0] -
                             p->damping * qd[0];
    m->stiffness[0][0] = p->stiffness_scale * (p->stiffness + 3.0 * p->cubic * q[0] * q[0]);
    m->damping[0][0] = p->damping;
}

static void tangent_solve(const void *matrices, double dt, const double *rhs, double *x)
{
    const oscillator_matrices *m = (const oscillator_matrices *)matrices;
    x[0] = rhs[0] / (m->mass[0][0] + dt / 2.0 * m->damping[0][0] +
                     dt * dt / 4.0 * m->stiffness[0][0]);
}

/* The channels: q, qd, qdd. */
static void outputs(const void *params, const double *q, const double *qd, const double *qdd,
                    const void *inputs, double *y, unsigned long *table_clamps)
{
    (void)params;
    (void)inputs;
    (void)table_clamps;
    y[0] = q[0];
    y[1] = qd[0];
    y[2] = qdd[0];
}

static const int mass_pattern[1][2] = {{0, 0}};

static const vdyn_model_desc oscillator = {
    .nq = 1,
    .npattern = 1,
    .mass_pattern = mass_pattern,
    .matrices_size = sizeof(oscillator_matrices),
    .mass_offset = offsetof(oscillator_matrices, mass),
    .forces_offset = offsetof(oscillator_matrices, forces),
    .stiffness_offset = offsetof(oscillator_matrices, stiffness),
    .tyre_wheel_offset = 0,
    .tyre_out_offset = 0,
    .evaluate = evaluate,
    .tangent_solve = tangent_solve,
    .outputs = outputs,
};

/* A tangent solve off by a factor 1e12 (the Newton correction runs away). */
static void runaway_tangent_solve(const void *matrices, double dt, const double *rhs, double *x)
{
    tangent_solve(matrices, dt, rhs, x);
    x[0] *= 1.0e12;
}

static const vdyn_model_desc runaway = {
    .nq = 1,
    .npattern = 1,
    .mass_pattern = mass_pattern,
    .matrices_size = sizeof(oscillator_matrices),
    .mass_offset = offsetof(oscillator_matrices, mass),
    .forces_offset = offsetof(oscillator_matrices, forces),
    .stiffness_offset = offsetof(oscillator_matrices, stiffness),
    .tyre_wheel_offset = 0,
    .tyre_out_offset = 0,
    .evaluate = evaluate,
    .tangent_solve = runaway_tangent_solve,
    .outputs = NULL,
};

/* state = {t, q, qd, qdd}; y (3 doubles: q, qd, qdd at the accepted state) may be NULL. */
vdyn_status oscillator_step(const oscillator_params *p, double dt, int max_iterations,
                            double tolerance, int use_runaway, double state[4],
                            unsigned long *clamps, double *y);
vdyn_status oscillator_step(const oscillator_params *p, double dt, int max_iterations,
                            double tolerance, int use_runaway, double state[4],
                            unsigned long *clamps, double *y)
{
    /* no step recovery: the one-step solve (oscillator_step_recovering has it) */
    const vdyn_step_settings settings = {dt, max_iterations, tolerance, 0};
    vdyn_state_ref s;
    oscillator_matrices m;
    double work[VDYN_STEP_WORK(1)];
    s.t = &state[0];
    s.q = &state[1];
    s.qd = &state[2];
    s.qdd = &state[3];
    s.table_clamps = clamps;
    s.recovered_steps = NULL;
    s.table_exits = NULL; /* no tables */
    return vdyn_step(use_runaway ? &runaway : &oscillator, &settings, s, p, NULL, &m, work, y);
}

/* oscillator_step with step recovery: up to max_halvings halvings, *recovered counts the
 * recovered steps. */
vdyn_status oscillator_step_recovering(const oscillator_params *p, double dt, int max_iterations,
                                       double tolerance, int max_halvings, int use_runaway,
                                       double state[4], unsigned long *recovered);
vdyn_status oscillator_step_recovering(const oscillator_params *p, double dt, int max_iterations,
                                       double tolerance, int max_halvings, int use_runaway,
                                       double state[4], unsigned long *recovered)
{
    vdyn_step_settings settings;
    vdyn_state_ref s;
    oscillator_matrices m;
    double work[VDYN_STEP_WORK(1)];
    unsigned long clamps = 0;
    settings.dt = dt;
    settings.max_iterations = max_iterations;
    settings.tolerance = tolerance;
    settings.max_halvings = max_halvings;
    s.t = &state[0];
    s.q = &state[1];
    s.qd = &state[2];
    s.qdd = &state[3];
    s.table_clamps = &clamps;
    s.recovered_steps = recovered;
    s.table_exits = NULL; /* no tables */
    return vdyn_step(use_runaway ? &runaway : &oscillator, &settings, s, p, NULL, &m, work, NULL);
}

int oscillator_init_at_rest(const oscillator_params *p, double state[4], unsigned long *clamps);
int oscillator_init_at_rest(const oscillator_params *p, double state[4], unsigned long *clamps)
{
    vdyn_state_ref s;
    oscillator_matrices m;
    s.t = &state[0];
    s.q = &state[1];
    s.qd = &state[2];
    s.qdd = &state[3];
    s.table_clamps = clamps;
    s.recovered_steps = NULL;
    s.table_exits = NULL; /* no tables */
    return vdyn_init_at_rest(&oscillator, s, p, NULL, &m);
}

/* Settles q[0] at the held rate qd; returns the code, *force the Q at the result. */
int oscillator_settle(const oscillator_params *p, double *q, double qd, double tolerance,
                      int max_iterations, double *force);
int oscillator_settle(const oscillator_params *p, double *q, double qd, double tolerance,
                      int max_iterations, double *force)
{
    static const int settled[1] = {0};
    vdyn_settle_desc settle;
    oscillator_matrices m;
    double work[VDYN_SETTLE_WORK(1, 1)];
    int iwork[VDYN_SETTLE_IWORK(1)];
    unsigned long clamps = 0;
    int code;
    settle.nf = 1;
    settle.settled = settled;
    settle.tolerance = tolerance;
    settle.max_iterations = max_iterations;
    code = vdyn_settle(&oscillator, &settle, p, q, &qd, NULL, &clamps, &m, work, iwork);
    *force = m.forces[0];
    return code;
}
