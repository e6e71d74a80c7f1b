/* The wrapper's model binding for the tiny fixture (vdyn-gen writes this file per model). */
#include <math.h>
#include <stddef.h>
#include "tiny.h"

#define VDYN_FMU_GUID "{00000000-0000-0000-0000-000000000001}"
#define VDYN_FMU_NI TINY_NI
#define VDYN_FMU_NO TINY_NO
#define VDYN_FMU_DT 0.001
#define VDYN_FMU_NPARAMETERS 3
#define VDYN_FMU_INITIAL_SPEED 0.25

typedef tiny_params vdyn_fmu_params;
typedef tiny_state vdyn_fmu_state;
typedef tiny_inputs vdyn_fmu_inputs;
typedef tiny_outputs vdyn_fmu_outputs;
typedef tiny_status vdyn_fmu_status;

static void vdyn_fmu_default_params(vdyn_fmu_params *p) { tiny_default_params(p); }

/* The fixture precomputes nothing. */
static void vdyn_fmu_parameters_changed(vdyn_fmu_params *p) { (void)p; }

static int vdyn_fmu_start(vdyn_fmu_state *s, const vdyn_fmu_params *p, const vdyn_fmu_inputs *u,
                          double speed)
{
    return tiny_init(s, p, u, speed);
}

static vdyn_fmu_status vdyn_fmu_step(vdyn_fmu_state *s, const vdyn_fmu_params *p,
                                     const vdyn_fmu_inputs *u, vdyn_fmu_outputs *y)
{
    return tiny_step(s, p, u, y);
}

static void vdyn_fmu_outputs_at(const vdyn_fmu_state *s, const vdyn_fmu_params *p,
                                const vdyn_fmu_inputs *u, vdyn_fmu_outputs *y)
{
    tiny_outputs_at(s, p, u, y);
}

/* The fixture's one body is a point mass: only its mass is checked. */
static int vdyn_fmu_invalid_body(const vdyn_fmu_params *p, int *defect)
{
    *defect = isfinite(p->mass[0]) ? 2 : 1;
    return isfinite(p->mass[0]) && p->mass[0] > 0.0 ? -1 : 0;
}

static const char *vdyn_fmu_parameter_name(int k)
{
    static const char *const names[3] = {"mass_block", "stiffness", "damping"};
    return k >= 0 && k < 3 ? names[k] : NULL;
}

static const char *vdyn_fmu_input_name(int k) { return k == 0 ? "force" : NULL; }
static const char *vdyn_fmu_body_name(int k) { return k == 0 ? "block" : NULL; }
static const char *vdyn_fmu_coordinate_name(int k) { return k == 0 ? "x" : NULL; }
static const char *vdyn_fmu_table_name(int k) { (void)k; return NULL; }
static int vdyn_fmu_status_index(const vdyn_fmu_status *s) { return s->index; }

static double *vdyn_fmu_parameter(vdyn_fmu_params *p, unsigned int k)
{
    switch (k) {
    case 0: return &p->mass[0];
    case 1: return &p->stiffness;
    case 2: return &p->damping;
    default: return NULL;
    }
}
