/* vdyn C runtime: the fixed algorithms of every generated model, written once (DESIGN §3, §5):
 * the trapezoidal Newton step (seed eqs. 9-16), the static settle and the initial state of a
 * vehicle, over a model descriptor the C printer fills with the model's sizes, structural
 * data and kernels. A generated `<model>.c` holds kernels, data, its descriptor and thin named
 * wrappers (`truck_step` calls `vdyn_step(&truck_model, ...)`).
 *
 * The algorithms are those of the Rust runtime (`vdyn_runtime::step_driver::trapezoidal_step`,
 * `vdyn_formulation::settle`, `maneuver::settle_at_speed`) with the same floating-point
 * operations in the same order, so a generated C model and its generated Rust module step
 * bit for bit alike (compile with -ffp-contract=off, as Rust never contracts a * b + c).
 *
 * C99, reentrant, no malloc (the caller passes the model's matrices struct and a workspace of
 * the sizes below: every array lives on the caller's stack), no mutable globals, no VLAs. */

#ifndef VDYN_MODEL_H
#define VDYN_MODEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Step and init status codes (a generated header's <M>_CONVERGED ... are these numbers). */
#define VDYN_CONVERGED 0
#define VDYN_NOT_CONVERGED 1 /* max iterations reached; the state advanced */
#define VDYN_NON_FINITE 2    /* the state is unchanged */
#define VDYN_DIVERGED 3      /* the state is unchanged */
#define VDYN_SETTLE_FAILED 4 /* init: the static settle of a vehicle did not converge */
#define VDYN_RECOVERED 5     /* the full step failed, `substeps` substeps converged; the state
                              * advanced (step recovery, DESIGN §5) */
#define VDYN_BAD_INPUT 6     /* an input's value, rate or acceleration is NaN or infinite
                              * (status.index: which input); the step did not start, the
                              * state is unchanged */
#define VDYN_BAD_PARAMETER 7 /* a body's mass or inertia is not a rigid body's (status.index:
                              * which body, as <m>_precompute found it: the params' invalid_body
                              * and body_defect); the step did not start, the state is
                              * unchanged */

/* What is wrong with a body's mass properties (vdyn_body_defect; the numbers of
 * vdyn_runtime::physical::BodyDefect::code). */
#define VDYN_BODY_OK 0
#define VDYN_BODY_NON_FINITE 1
#define VDYN_BODY_MASS_NOT_POSITIVE 2
#define VDYN_BODY_INERTIA_NOT_SYMMETRIC 3
#define VDYN_BODY_INERTIA_NOT_POSITIVE_DEFINITE 4
#define VDYN_BODY_TRIANGLE_INEQUALITY 5
#define VDYN_TABLE_RANGE 8   /* a table whose model option is `extrapolate: error` has been
                              * evaluated outside its range (status.index: which table);
                              * the state is unchanged (Rust SolverError::TableRange) */

/* Step recovery halvings beyond this are not tried (vdyn_runtime::step_driver::
 * MAX_HALVINGS_LIMIT; the model reader refuses more). */
#define VDYN_MAX_HALVINGS_LIMIT 16

/* What a step did: code (above), Newton iterations used (of the accepted solve(s), summed over
 * the substeps), the last correction's max norm, the substeps the step was solved in (1, or
 * 2^h when h halvings recovered it; 0 when the step was refused), and what the code names:
 * the input (BAD_INPUT), the body (BAD_PARAMETER), the coordinate that turned non-finite
 * (NON_FINITE) or the table that stopped the step (TABLE_RANGE; the generated
 * `<m>_table_name(k)` names its element), -1 otherwise. */
typedef struct {
    int code;
    int iterations;
    double delta_norm;
    int substeps;
    int index;
} vdyn_status;

/* The model's kernels behind the model-independent pointer types (the generated wrappers cast
 * to the model's structs): `params` a `<m>_params`, `inputs` a `<m>_inputs`, `matrices` a
 * `<m>_matrices`. `table_exits`: one counter per table of the model (ntables of the
 * descriptor, plan order), each incremented by the evaluations of its table outside its range
 * (DESIGN §3; the twin of Rust `Table::range_exits`). */
typedef void (*vdyn_evaluate_kernel)(const void *params, const double *q, const double *qd,
                                     const void *inputs, void *matrices,
                                     unsigned long *table_exits);
typedef void (*vdyn_tangent_solve_kernel)(const void *matrices, double dt, const double *rhs,
                                          double *x);
typedef void (*vdyn_outputs_kernel)(const void *params, const double *q, const double *qd,
                                    const double *qdd, const void *inputs, double *y,
                                    unsigned long *table_exits);

/* One generated model: what the fixed algorithms need of it (static const in `<m>.c`). */
typedef struct {
    int nq; /* generalised coordinates */
    /* Structural non-zeros of M as (row, column) pairs, both triangles: the residual sums
     * over them (the generated Rust's MASS_PATTERN, same order). */
    int npattern;
    const int (*mass_pattern)[2];
    /* The `<m>_matrices` struct: its size and where M (nq x nq, row-major), Q (nq), K and the
     * tyre-call records are (offsetof). */
    size_t matrices_size;
    size_t mass_offset, forces_offset, stiffness_offset;
    size_t tyre_wheel_offset, tyre_out_offset; /* 0 without tyres */
    /* M, Q, K, C at (q, qd): the entries of the structural pattern. */
    vdyn_evaluate_kernel evaluate;
    /* x = (M + dt/2 C + dt^2/4 K)^-1 rhs (seed eq. 16) by the static-pattern LDL^T; dt = 0
     * solves M x = rhs. */
    vdyn_tangent_solve_kernel tangent_solve;
    /* The output channels (NULL: the model has none). */
    vdyn_outputs_kernel outputs;
    /* The model's tables (plan order, as `<m>_table_name`): how many, and where each
     * vdyn_table is in a `<m>_params` (offsetof), so the step reads its `extrapolate` mode
     * from the parameters it runs with. 0 and NULL without tables. */
    int ntables;
    const size_t *table_offsets;
} vdyn_model_desc;

/* A generated model as a loaded shared library sees it (`<m>_model_api()`, DESIGN §5): what a
 * loader needs to run the model without its header: its structs as sizes and member offsets
 * (offsetof), its functions behind model-independent pointer types. `vdyn sim MODEL --solver
 * generated` compiles a model vdyn has no generated module for, loads it and steps it through
 * this (vdyn-cache). VDYN_MODEL_API_VERSION changes whenever this struct does. */
#define VDYN_MODEL_API_VERSION 2
typedef struct {
    int version;                    /* VDYN_MODEL_API_VERSION */
    const char *name;               /* the model's prefix (`truck`) */
    unsigned long long fingerprint; /* <M>_FINGERPRINT */
    /* <M>_STRUCTURE_FINGERPRINT: what the code is specialised on; a model file of this
     * structure runs on this library through params_from_values (DESIGN §5) */
    unsigned long long structure_fingerprint;
    size_t n_values; /* <M>_N_VALUES */
    int nq, ni, no, ntables, nb; /* coordinates, inputs, outputs, tables, bodies */
    size_t params_size, state_size, inputs_size, matrices_size;
    /* <m>_state: t, q, qd, qdd (nq each), table_clamps, recovered_steps, table_exits */
    size_t state_t, state_q, state_qd, state_qdd;
    size_t state_table_clamps, state_recovered_steps, state_table_exits;
    /* <m>_inputs: value, rate, accel (max(ni, 1) doubles each) */
    size_t inputs_value, inputs_rate, inputs_accel;
    /* <m>_matrices: M, Q, K, C (M, K, C row-major nq x nq) */
    size_t mass_offset, forces_offset, stiffness_offset, damping_offset;
    /* <m>_params: invalid_body, body_defect (ints <m>_precompute sets) */
    size_t params_invalid_body, params_body_defect;
    /* <m>_params: the integrator settings dt, max_iterations, tolerance, max_halvings */
    size_t params_dt, params_max_iterations, params_tolerance, params_max_halvings;
    /* <m>_params: the flat road (a vdyn_flat_road; (size_t)-1 when the model has no tyres) */
    size_t params_road;
    /* <m>_default_params: the numbers of the model file */
    void (*default_params)(void *params);
    /* <m>_params_from_values: a model file's numbers (n_values of them, the layout of
     * vdyn-gen's Plan::parameter_layout; values must outlive params). 0, or 1 on a wrong n. */
    int (*params_from_values)(void *params, const double *values, size_t n);
    /* <m>_precompute: after changing any member of the params */
    void (*precompute)(void *params);
    /* qdd from M qdd = Q at the state's q, qd (the table counters count this evaluation):
     * the start of a run from a given state. VDYN_CONVERGED, or VDYN_NON_FINITE.
     * `matrices`: a <m>_matrices (zeroed here), left at the evaluation. */
    int (*initial_acceleration)(void *state, const void *params, const void *inputs,
                                void *matrices);
    /* <m>_step into the caller's <m>_matrices (left at the last Newton iterate), the output
     * channels into y (NULL: none) */
    vdyn_status (*step)(void *state, const void *params, const void *inputs, void *matrices,
                        double *y);
    /* <m>_evaluate behind the descriptor's pointer type */
    vdyn_evaluate_kernel evaluate;
    /* <m>_coordinate_name, <m>_input_name, <m>_body_name, <m>_table_name */
    const char *(*coordinate_name)(int k);
    const char *(*input_name)(int k);
    const char *(*body_name)(int k);
    const char *(*table_name)(int k);
} vdyn_model_api;

/* The integrator settings (a `<m>_params`' dt, max_iterations, tolerance, max_halvings). */
typedef struct {
    double dt;
    int max_iterations;
    double tolerance; /* on the max norm of the Newton correction */
    int max_halvings; /* step recovery: halvings of a failed step (0: none) */
} vdyn_step_settings;

/* The caller's integrator state (a `<m>_state`'s members). */
typedef struct {
    double *t;
    double *q, *qd, *qdd; /* nq each */
    unsigned long *table_clamps; /* the sum of table_exits, kept up to date by every call */
    unsigned long *recovered_steps; /* steps recovered by substeps (NULL: not counted) */
    unsigned long *table_exits; /* ntables: per table, its evaluations outside its range */
} vdyn_state_ref;

/* The sum of the model's per-table range exits (what state.table_clamps holds). */
unsigned long vdyn_table_exits_total(const vdyn_model_desc *model, const unsigned long *exits);

/* Doubles of workspace vdyn_step needs. */
#define VDYN_STEP_WORK(nq) (12 * (nq))

/* One trapezoidal step of settings->dt with the inputs at t + dt (seed eqs. 9-16): predictor
 * q = q_n + dt qd_n + dt^2/2 qdd_n, then per iteration evaluate at q, f = dt^2/4 (M qdd - Q),
 * tangent solve T delta = -f, q += delta, stop when max|delta| < tolerance; no evaluation at
 * the accepted q. Divergence: |delta| > 1e3 having grown tenfold, or > 1e8.
 * Step recovery (vdyn_runtime::step_driver::recovering_step): when the step does not converge
 * (NOT_CONVERGED, NON_FINITE, DIVERGED) it is solved again as 2, 4, ... 2^max_halvings equal
 * substeps, the inputs held at the step's; the first level whose substeps all converge is
 * accepted (RECOVERED, *recovered_steps incremented). Not recovered: the full step's code, as
 * without recovery (NOT_CONVERGED keeps its unconverged state). On NON_FINITE and DIVERGED
 * the state is unchanged.
 * Tables (DESIGN §3): every evaluation of a table outside its range in any solve of the step
 * (and of the output channels) increments its counter in state.table_exits, accepted or not,
 * as Rust's tables count theirs. Then, whatever Newton did, when a table whose `extrapolate`
 * is VDYN_TABLE_ERROR has a non-zero counter (an exit in this step or an earlier call not
 * yet reset by an init) the step stops: VDYN_TABLE_RANGE, status.table the first such table
 * (plan order), the state unchanged (Rust `Simulation::step`'s SolverError::TableRange).
 * With `y` non-NULL (and outputs in the model) the channels at the accepted state, qdd from
 * M qdd = Q there, go to y.
 * `matrices`: a `<m>_matrices` (zeroed here); `work`: VDYN_STEP_WORK(nq) doubles. */
vdyn_status vdyn_step(const vdyn_model_desc *model, const vdyn_step_settings *settings,
                      vdyn_state_ref state, const void *params, const void *inputs,
                      void *matrices, double *work, double *y);

/* qdd from M qdd = Q at the state's q, qd (DESIGN §3), evaluating into `matrices` (not zeroed
 * here); VDYN_CONVERGED, or VDYN_NON_FINITE. */
int vdyn_initial_acceleration(const vdyn_model_desc *model, vdyn_state_ref state,
                              const void *params, const void *inputs, void *matrices);

/* t = 0, q = qd = 0, qdd from M qdd = Q, the range counters reset (then counting this
 * evaluation): the initial state of a model that is not a vehicle. `matrices`: a
 * `<m>_matrices` (zeroed here). */
int vdyn_init_at_rest(const vdyn_model_desc *model, vdyn_state_ref state, const void *params,
                      const void *inputs, void *matrices);

/* The coordinates a static settle brings to equilibrium Q_k = 0, k = settled[0 .. nf-1]. */
typedef struct {
    int nf;
    const int *settled;
    double tolerance; /* on max |Q_k| (N or N m): 1e-10 of the model's weight */
    int max_iterations;
} vdyn_settle_desc;

/* Doubles and ints of workspace vdyn_settle needs. */
#define VDYN_SETTLE_WORK(nq, nf) ((nq) + 5 * (nf) + 2 * (nf) * (nf))
#define VDYN_SETTLE_IWORK(nf) (nf)

/* Static equilibrium Q = 0 of the settled coordinates at held velocities qd and inputs
 * (vdyn_formulation::settle): Newton with K as Jacobian (K delta = Q), a backtracking line search
 * on |Q|_2 (Armijo 1e-4, 30 halvings), and a central-difference Jacobian where K is singular
 * or gives no descent. q is updated in place; on return `matrices` holds the evaluation at q.
 * VDYN_CONVERGED, or VDYN_SETTLE_FAILED. */
int vdyn_settle(const vdyn_model_desc *model, const vdyn_settle_desc *settle, const void *params,
                double *q, const double *qd, const void *inputs, unsigned long *table_exits,
                void *matrices, double *work, int *iwork);

/* The roles of a vehicle's coordinates and wheels, found at generation time
 * (maneuver::Vehicle::from_model). */
typedef struct {
    int forward;          /* the chassis' forward coordinate: qd = speed */
    vdyn_settle_desc settle;
    int nw;               /* wheels */
    const int *wheel_spin;        /* nw: each wheel's spin coordinate */
    const int *wheel_first_tyre;  /* nw + 1: wheel w's tyres are wheel_tyres[first[w] .. first[w+1]-1] */
    const int *wheel_tyres;       /* tyre element indices (the matrices' tyre-call records) */
    const double *wheel_design_height; /* nw: frame origin heights at q = 0, first radii (m) */
    int rolling_passes; /* fixed-point passes of the spin rates (ROLLING_PASSES) */
} vdyn_vehicle_desc;

/* What the initialiser reads of the parameters' tyres, per tyre element (in the model's tyre
 * order): the wheel-frame offset of the wheel centre (vdyn_tyre_setup.offset) and the
 * low-speed bound VXLOW (vdyn_mf.vxlow). */
typedef struct {
    const double *const *offset; /* 3 doubles each */
    const double *low_speed;
} vdyn_tyre_view;

/* Doubles and ints of workspace vdyn_init_vehicle needs. */
#define VDYN_INIT_WORK(nq, nf, nw) (VDYN_SETTLE_WORK(nq, nf) + (nw))
#define VDYN_INIT_IWORK(nf) VDYN_SETTLE_IWORK(nf)

/* A vehicle settled at `speed` (m/s), as vdyn's maneuvers start (maneuver::settle_at_speed):
 * t = 0, q = 0, the forward rate `speed`, every wheel free rolling (spin rates by the fixed
 * point omega <- V_x / R, R = (V_x - V_sx) / omega, between static settles of the settled
 * coordinates), qdd from M qdd = Q; the range counters reset first. VDYN_CONVERGED,
 * VDYN_NON_FINITE or VDYN_SETTLE_FAILED.
 * `matrices`: a `<m>_matrices` (zeroed here); work / iwork: VDYN_INIT_WORK / VDYN_INIT_IWORK. */
int vdyn_init_vehicle(const vdyn_model_desc *model, const vdyn_vehicle_desc *vehicle,
                      vdyn_tyre_view tyres, vdyn_state_ref state, const void *params,
                      const void *inputs, double speed, void *matrices, double *work,
                      int *iwork);

/* ---- Small dense linear algebra (vdyn_runtime::linear_solve) ----------------------------- */

/* P a = L U in place, partial pivoting, a n x n row-major; pivots[k] the row swapped with row k
 * at step k. 0 when regular, 1 when a pivot is below n eps max|a| (lu_factor's Err). */
int vdyn_lu_factor(int n, double *a, int *pivots);

/* Solves a x = b in place (b becomes x) with the factors of vdyn_lu_factor. */
void vdyn_lu_solve(int n, const double *a, const int *pivots, double *b);

/* max |v_i|, and 1 when every v_i is finite. */
double vdyn_inf_norm(const double *v, int n);
int vdyn_all_finite(const double *v, int n);

/* ---- Run-time checks of user numbers (vdyn_check.c; vdyn_runtime::physical) -------------- */

/* The first i with v_i NaN or infinite, -1 when none. */
int vdyn_first_non_finite(const double *v, int n);

/* The first input whose value, rate or acceleration is not finite, -1 when none. */
int vdyn_first_non_finite_input(int ni, const double *value, const double *rate,
                                const double *accel);

/* VDYN_BODY_OK, or what is wrong with a body of mass `mass` (kg) and inertia about its COM
 * `inertia` (row-major 3 x 3, kg m^2): not finite, mass not positive, inertia not symmetric,
 * not positive definite (leading minors), or breaking the triangle inequality of the principal
 * moments (S = tr(I)/2 1 - I not positive semidefinite). */
int vdyn_body_defect(double mass, const double inertia[9]);

/* The first of nb bodies with a defect (its VDYN_BODY_* in *defect), -1 when none; inertia
 * holds nb row-major 3 x 3 tensors one after the other. */
int vdyn_first_body_defect(int nb, const double *mass, const double *inertia, int *defect);

/* The entry check of a generated <m>_step / <m>_init: 1 and *status filled (code BAD_PARAMETER
 * when invalid_body >= 0, else BAD_INPUT for the first non-finite input; index, no iterations,
 * substeps 0) when the step must not start; 0 when it may. No evaluation, no allocation. */
int vdyn_refuse_step(int invalid_body, int ni, const double *value, const double *rate,
                     const double *accel, vdyn_status *status);

#ifdef __cplusplus
}
#endif

#endif /* VDYN_MODEL_H */
