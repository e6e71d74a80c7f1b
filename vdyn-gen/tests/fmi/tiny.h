/* A hand-written model with the generated C API (COMMON interface 3) for the FMI wrapper's
 * tests: a mass on a linear spring and damper driven by a force input, `m q̈ = u − k q − c q̇`,
 * integrated by the trapezoidal rule (exact for this linear model in one Newton iteration).
 * Outputs: the position, the velocity and the input's rate as the model saw it. */
#ifndef TINY_H
#define TINY_H

#define TINY_NQ 1
#define TINY_NI 1
#define TINY_NO 3
#define TINY_Q_X 0
#define TINY_INPUT_FORCE 0
#define TINY_OUTPUT_X 0
#define TINY_OUTPUT_VX 1
#define TINY_OUTPUT_FORCE_RATE 2

typedef struct { double mass[1]; double stiffness; double damping; } tiny_params;
typedef struct { double t, q[TINY_NQ], qd[TINY_NQ], qdd[TINY_NQ]; unsigned long table_clamps; } tiny_state;
typedef struct { double value[TINY_NI], rate[TINY_NI], accel[TINY_NI]; } tiny_inputs;
typedef struct { double y[TINY_NO]; } tiny_outputs;
typedef struct { int code; int iterations; double delta_norm; int index; } tiny_status;

void tiny_default_params(tiny_params *p);
int tiny_init(tiny_state *s, const tiny_params *p, const tiny_inputs *u, double speed);
tiny_status tiny_step(tiny_state *s, const tiny_params *p, const tiny_inputs *u, tiny_outputs *y);
void tiny_outputs_at(const tiny_state *s, const tiny_params *p, const tiny_inputs *u, tiny_outputs *y);

#endif
