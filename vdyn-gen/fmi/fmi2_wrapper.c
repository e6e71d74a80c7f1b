/* FMI 2.0 co-simulation wrapper of a vdyn generated C model (DESIGN §5, issue 5 item 6).
 *
 * The model comes in through "vdyn_fmu_model.h", which vdyn-gen writes per model: it includes
 * the generated `<model>.h` (COMMON interface 3) and defines the names this file uses:
 *   vdyn_fmu_params, vdyn_fmu_state, vdyn_fmu_inputs, vdyn_fmu_outputs, vdyn_fmu_status;
 *   VDYN_FMU_NI, VDYN_FMU_NO, VDYN_FMU_NPARAMETERS, VDYN_FMU_DT, VDYN_FMU_GUID;
 *   vdyn_fmu_default_params(p), vdyn_fmu_start(s, p, u, speed) (the state at t = 0),
 *   vdyn_fmu_step(s, p, u, y), vdyn_fmu_outputs_at(s, p, u, y),
 *   vdyn_fmu_parameter(p, k) (address of tunable parameter k, NULL when none),
 *   vdyn_fmu_parameters_changed(p) (re-derives what the model precomputes from them),
 *   vdyn_fmu_invalid_body(p, &defect) (after parameters_changed: -1, or the first body whose
 *   mass or inertia is not a rigid body's, its VDYN_BODY_* defect in `defect`),
 *   vdyn_fmu_parameter_name(k), vdyn_fmu_input_name(k), vdyn_fmu_body_name(k),
 *   vdyn_fmu_coordinate_name(k), vdyn_fmu_table_name(k) (names for log messages, NULL out of
 *   range),
 *   vdyn_fmu_status_index(&status) (the input, body or coordinate a step status names),
 *   VDYN_FMU_INITIAL_SPEED (start value of the initial-speed parameter).
 *
 * Bad numbers at run time (DESIGN §5): fmi2SetReal refuses a non-finite value and a parameter
 * set that makes a body's mass or inertia unphysical, as a whole (nothing of the call is
 * applied), with fmi2Error and a message naming the variable through the logger; the instance
 * stays usable. A step that fails (non-finite, diverged, refused) returns fmi2Error with a
 * message naming the coordinate or input; the state and the outputs stay at the last good
 * internal step (fmi2GetReal, fmi2GetRealStatus(fmi2LastSuccessfulTime) read them), and as
 * FMI 2.0 asks after fmi2Error, the instance steps again after fmi2SetFMUstate or fmi2Reset.
 *
 * Value references: inputs 0 .. NI-1, outputs 1000 + k, the initial speed 2000, tunable
 * parameters 2001 + k (the order of modelDescription.xml, which vdyn-gen writes alongside).
 *
 * Inputs are values at the communication point `t`; with fmi2SetRealInputDerivatives (first
 * order) they are extrapolated linearly over the step, `u(τ) = u(t) + u̇ (τ − t)`, and the model
 * sees the rate `u̇` (its signals need it); without, they are held. fmi2DoStep takes any
 * positive multiple of the internal step VDYN_FMU_DT. The model never allocates: this file
 * allocates the instance and FMU states with the environment's allocateMemory.
 */

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "vdyn_fmu_model.h"

#define VR_OUTPUT 1000u
#define VR_INITIAL_SPEED 2000u
#define VR_PARAMETER 2001u

typedef enum {
    MODE_INSTANTIATED,
    MODE_INITIALIZATION,
    MODE_STEP,
    MODE_TERMINATED,
    MODE_ERROR
} vdyn_fmu_mode;

/* Everything an FMU state holds: a plain struct, copied whole by fmi2GetFMUstate. */
typedef struct {
    vdyn_fmu_params params;
    vdyn_fmu_state state;
    /* Input values at the last communication point and their first derivatives. */
    double input[VDYN_FMU_NI > 0 ? VDYN_FMU_NI : 1];
    double input_rate[VDYN_FMU_NI > 0 ? VDYN_FMU_NI : 1];
    vdyn_fmu_outputs outputs;
    double initial_speed;
    double start_time;
    /* Steps whose Newton iteration did not converge (reported as warnings). */
    double unconverged_steps;
    int mode;
} vdyn_fmu_snapshot;

typedef struct {
    vdyn_fmu_snapshot s;
    fmi2CallbackFunctions functions;
    char *name;
    int logging;
} vdyn_fmu_instance;

static void log_message(vdyn_fmu_instance *c, fmi2Status status, const char *category,
                  const char *message)
{
    if (c->functions.logger != NULL && (c->logging || status >= fmi2Warning)) {
        /* The message is the format: importers such as FMPy do not expand arguments. */
        c->functions.logger(c->functions.componentEnvironment, c->name, status, category,
                            message);
    }
}

static fmi2Status fail(vdyn_fmu_instance *c, const char *message)
{
    log_message(c, fmi2Error, "logStatusError", message);
    return fmi2Error;
}

/* A name for a log message: never NULL, never a '%' (the message is the format). */
static const char *printable(const char *name)
{
    return name != NULL && strchr(name, '%') == NULL ? name : "?";
}

/* The VDYN_BODY_* defect (vdyn_model.h) in words. */
static const char *body_defect_text(int defect)
{
    switch (defect) {
    case 1: return "its mass or an inertia entry is not finite";
    case 2: return "its mass is not positive";
    case 3: return "its inertia tensor is not symmetric";
    case 4: return "its inertia tensor is not positive definite";
    case 5: return "its inertia tensor breaks the triangle inequality";
    default: return "its mass properties are not a rigid body's";
    }
}

/* The name of the Real with value reference `vr` (an input or a tunable parameter). */
static const char *real_name(fmi2ValueReference vr)
{
    if (vr < (fmi2ValueReference)VDYN_FMU_NI) {
        return printable(vdyn_fmu_input_name((int)vr));
    }
    if (vr == VR_INITIAL_SPEED) {
        return "initial_speed";
    }
    if (vr >= VR_PARAMETER && vr < VR_PARAMETER + (fmi2ValueReference)VDYN_FMU_NPARAMETERS) {
        return printable(vdyn_fmu_parameter_name((int)(vr - VR_PARAMETER)));
    }
    return "?";
}

/* The model inputs at `tau` within the step from the communication point `t`. */
static void inputs_at(const vdyn_fmu_snapshot *s, double t, double tau, vdyn_fmu_inputs *u)
{
    int i;
    memset(u, 0, sizeof *u);
    for (i = 0; i < VDYN_FMU_NI; ++i) {
        u->value[i] = s->input[i] + s->input_rate[i] * (tau - t);
        u->rate[i] = s->input_rate[i];
        u->accel[i] = 0.0;
    }
}

/* ---- inquiry ---------------------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component component, fmi2Boolean loggingOn,
                               size_t nCategories, const fmi2String categories[])
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    (void)nCategories;
    (void)categories;
    if (c == NULL) {
        return fmi2Error;
    }
    c->logging = loggingOn != fmi2False;
    return fmi2OK;
}

/* ---- life cycle ------------------------------------------------------------------------- */

static void reset_snapshot(vdyn_fmu_snapshot *s)
{
    memset(s, 0, sizeof *s);
    vdyn_fmu_default_params(&s->params);
    s->initial_speed = VDYN_FMU_INITIAL_SPEED;
    s->mode = MODE_INSTANTIATED;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    vdyn_fmu_instance *c;
    size_t n;
    (void)fmuResourceLocation;
    (void)visible;
    if (functions == NULL || functions->allocateMemory == NULL ||
        functions->freeMemory == NULL) {
        return NULL;
    }
    if (instanceName == NULL) {
        instanceName = "";
    }
    if (fmuType != fmi2CoSimulation || fmuGUID == NULL || strcmp(fmuGUID, VDYN_FMU_GUID) != 0) {
        if (functions->logger != NULL) {
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error,
                              "logStatusError",
                              "fmi2Instantiate: this FMU is co-simulation only, and the GUID "
                              "must be the one of its modelDescription.xml");
        }
        return NULL;
    }
    c = (vdyn_fmu_instance *)functions->allocateMemory(1, sizeof *c);
    if (c == NULL) {
        return NULL;
    }
    memset(c, 0, sizeof *c);
    c->functions = *functions;
    n = strlen(instanceName) + 1;
    c->name = (char *)functions->allocateMemory(n, 1);
    if (c->name == NULL) {
        functions->freeMemory(c);
        return NULL;
    }
    memcpy(c->name, instanceName, n);
    c->logging = loggingOn != fmi2False;
    reset_snapshot(&c->s);
    return c;
}

void fmi2FreeInstance(fmi2Component component)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL) {
        return;
    }
    c->functions.freeMemory(c->name);
    c->functions.freeMemory(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component component, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (c == NULL) {
        return fmi2Error;
    }
    if (c->s.mode != MODE_INSTANTIATED) {
        return fail(c, "fmi2SetupExperiment: only after fmi2Instantiate or fmi2Reset");
    }
    c->s.start_time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component component)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL) {
        return fmi2Error;
    }
    if (c->s.mode != MODE_INSTANTIATED) {
        return fail(c, "fmi2EnterInitializationMode: not in the instantiated state");
    }
    c->s.mode = MODE_INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component component)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    vdyn_fmu_inputs u;
    if (c == NULL) {
        return fmi2Error;
    }
    if (c->s.mode != MODE_INITIALIZATION) {
        return fail(c, "fmi2ExitInitializationMode: not in initialization mode");
    }
    /* The initial state: the inputs' values at the start (rates zero). */
    memset(c->s.input_rate, 0, sizeof c->s.input_rate);
    inputs_at(&c->s, 0.0, 0.0, &u);
    if (vdyn_fmu_start(&c->s.state, &c->s.params, &u, c->s.initial_speed) != 0) {
        c->s.mode = MODE_ERROR;
        return fail(c, "fmi2ExitInitializationMode: the initial state is not finite");
    }
    c->s.state.t = c->s.start_time;
    vdyn_fmu_outputs_at(&c->s.state, &c->s.params, &u, &c->s.outputs);
    c->s.mode = MODE_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component component)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL) {
        return fmi2Error;
    }
    c->s.mode = MODE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component component)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL) {
        return fmi2Error;
    }
    reset_snapshot(&c->s);
    return fmi2OK;
}

/* ---- variables -------------------------------------------------------------------------- */

/* Address of the Real with value reference `vr`, NULL when there is none. */
static double *real_address(vdyn_fmu_snapshot *s, fmi2ValueReference vr)
{
    if (vr < (fmi2ValueReference)VDYN_FMU_NI) {
        return &s->input[vr];
    }
    if (vr >= VR_OUTPUT && vr < VR_OUTPUT + (fmi2ValueReference)VDYN_FMU_NO) {
        return &s->outputs.y[vr - VR_OUTPUT];
    }
    if (vr == VR_INITIAL_SPEED) {
        return &s->initial_speed;
    }
    if (vr >= VR_PARAMETER && vr < VR_PARAMETER + (fmi2ValueReference)VDYN_FMU_NPARAMETERS) {
        return vdyn_fmu_parameter(&s->params, vr - VR_PARAMETER);
    }
    return NULL;
}

fmi2Status fmi2GetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    size_t k;
    if (c == NULL || (nvr > 0 && (vr == NULL || value == NULL))) {
        return fmi2Error;
    }
    for (k = 0; k < nvr; ++k) {
        double *a = real_address(&c->s, vr[k]);
        if (a == NULL) {
            return fail(c, "fmi2GetReal: unknown value reference");
        }
        value[k] = *a;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    size_t k;
    int parameters = 0, body, defect = 0;
    char message[256];
    if (c == NULL || (nvr > 0 && (vr == NULL || value == NULL))) {
        return fmi2Error;
    }
    if (c->s.mode == MODE_ERROR || c->s.mode == MODE_TERMINATED) {
        return fail(c, "fmi2SetReal: the instance is terminated or in error");
    }
    /* every value checked before any is applied: a refused call changes nothing */
    for (k = 0; k < nvr; ++k) {
        if (vr[k] >= VR_OUTPUT && vr[k] < VR_INITIAL_SPEED) {
            return fail(c, "fmi2SetReal: outputs cannot be set");
        }
        if (vr[k] == VR_INITIAL_SPEED && c->s.mode == MODE_STEP) {
            return fail(c, "fmi2SetReal: the initial speed is fixed after initialization");
        }
        if (real_address(&c->s, vr[k]) == NULL) {
            return fail(c, "fmi2SetReal: unknown value reference");
        }
        if (!isfinite(value[k])) {
            snprintf(message, sizeof message,
                     "fmi2SetReal: `%s` (value reference %u) is not finite; nothing of the call "
                     "is applied",
                     real_name(vr[k]), (unsigned int)vr[k]);
            return fail(c, message);
        }
        parameters |= vr[k] >= VR_PARAMETER;
    }
    if (!parameters) {
        for (k = 0; k < nvr; ++k) {
            *real_address(&c->s, vr[k]) = value[k];
        }
        return fmi2OK;
    }
    {
        /* parameters: applied to a copy, checked (masses and inertias), then kept */
        vdyn_fmu_params trial = c->s.params;
        vdyn_fmu_snapshot *s = &c->s;
        for (k = 0; k < nvr; ++k) {
            if (vr[k] >= VR_PARAMETER) {
                *vdyn_fmu_parameter(&trial, vr[k] - VR_PARAMETER) = value[k];
            }
        }
        vdyn_fmu_parameters_changed(&trial);
        body = vdyn_fmu_invalid_body(&trial, &defect);
        if (body >= 0) {
            snprintf(message, sizeof message,
                     "fmi2SetReal: body `%s` (body %d): %s; nothing of the call is applied, the "
                     "parameters in use are kept",
                     printable(vdyn_fmu_body_name(body)), body, body_defect_text(defect));
            return fail(c, message);
        }
        s->params = trial;
        for (k = 0; k < nvr; ++k) {
            if (vr[k] < VR_PARAMETER) {
                *real_address(s, vr[k]) = value[k];
            }
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    (void)vr;
    (void)value;
    return nvr == 0 ? fmi2OK : fail((vdyn_fmu_instance *)component, "no Integer variables");
}

fmi2Status fmi2GetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    (void)vr;
    (void)value;
    return nvr == 0 ? fmi2OK : fail((vdyn_fmu_instance *)component, "no Boolean variables");
}

fmi2Status fmi2GetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    (void)vr;
    (void)value;
    return nvr == 0 ? fmi2OK : fail((vdyn_fmu_instance *)component, "no String variables");
}

fmi2Status fmi2SetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    (void)vr;
    (void)value;
    return nvr == 0 ? fmi2OK : fail((vdyn_fmu_instance *)component, "no Integer variables");
}

fmi2Status fmi2SetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    (void)vr;
    (void)value;
    return nvr == 0 ? fmi2OK : fail((vdyn_fmu_instance *)component, "no Boolean variables");
}

fmi2Status fmi2SetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    (void)vr;
    (void)value;
    return nvr == 0 ? fmi2OK : fail((vdyn_fmu_instance *)component, "no String variables");
}

/* ---- FMU state -------------------------------------------------------------------------- */

fmi2Status fmi2GetFMUstate(fmi2Component component, fmi2FMUstate *state)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL || state == NULL) {
        return fmi2Error;
    }
    if (*state == NULL) {
        *state = c->functions.allocateMemory(1, sizeof(vdyn_fmu_snapshot));
        if (*state == NULL) {
            return fail(c, "fmi2GetFMUstate: out of memory");
        }
    }
    memcpy(*state, &c->s, sizeof c->s);
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component component, fmi2FMUstate state)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL || state == NULL) {
        return fmi2Error;
    }
    memcpy(&c->s, state, sizeof c->s);
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component component, fmi2FMUstate *state)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL || state == NULL) {
        return fmi2Error;
    }
    if (*state != NULL) {
        c->functions.freeMemory(*state);
        *state = NULL;
    }
    return fmi2OK;
}

/* Serialised: a magic number and the byte size, then the snapshot without its parameter
 * struct (it may hold pointers to the model's embedded tables, which differ between
 * processes) and the tunable parameters' values by their index. */
#define SERIAL_MAGIC 0x76647966u /* "vdyf" */

typedef struct {
    unsigned int magic;
    unsigned int size;
    vdyn_fmu_state state;
    double input[VDYN_FMU_NI > 0 ? VDYN_FMU_NI : 1];
    double input_rate[VDYN_FMU_NI > 0 ? VDYN_FMU_NI : 1];
    vdyn_fmu_outputs outputs;
    double initial_speed;
    double start_time;
    double unconverged_steps;
    int mode;
    double parameters[VDYN_FMU_NPARAMETERS > 0 ? VDYN_FMU_NPARAMETERS : 1];
} vdyn_fmu_serial;

fmi2Status fmi2SerializedFMUstateSize(fmi2Component component, fmi2FMUstate state,
                                      size_t *size)
{
    (void)state;
    if (component == NULL || size == NULL) {
        return fmi2Error;
    }
    *size = sizeof(vdyn_fmu_serial);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component component, fmi2FMUstate state, fmi2Byte data[],
                                 size_t size)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    vdyn_fmu_snapshot *s = (vdyn_fmu_snapshot *)state;
    vdyn_fmu_serial out;
    int k;
    if (c == NULL || s == NULL || data == NULL) {
        return fmi2Error;
    }
    if (size < sizeof out) {
        return fail(c, "fmi2SerializeFMUstate: buffer too small");
    }
    memset(&out, 0, sizeof out);
    out.magic = SERIAL_MAGIC;
    out.size = (unsigned int)sizeof out;
    out.state = s->state;
    memcpy(out.input, s->input, sizeof out.input);
    memcpy(out.input_rate, s->input_rate, sizeof out.input_rate);
    out.outputs = s->outputs;
    out.initial_speed = s->initial_speed;
    out.start_time = s->start_time;
    out.unconverged_steps = s->unconverged_steps;
    out.mode = s->mode;
    for (k = 0; k < VDYN_FMU_NPARAMETERS; ++k) {
        const double *a = vdyn_fmu_parameter(&s->params, (unsigned int)k);
        out.parameters[k] = a != NULL ? *a : 0.0;
    }
    memcpy(data, &out, sizeof out);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component component, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *state)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    vdyn_fmu_serial in;
    vdyn_fmu_snapshot *s;
    int k;
    if (c == NULL || serializedState == NULL || state == NULL) {
        return fmi2Error;
    }
    if (size != sizeof in) {
        return fail(c, "fmi2DeSerializeFMUstate: not a state of this FMU (size)");
    }
    memcpy(&in, serializedState, sizeof in);
    if (in.magic != SERIAL_MAGIC || in.size != (unsigned int)sizeof in) {
        return fail(c, "fmi2DeSerializeFMUstate: not a state of this FMU");
    }
    if (*state == NULL) {
        *state = c->functions.allocateMemory(1, sizeof(vdyn_fmu_snapshot));
        if (*state == NULL) {
            return fail(c, "fmi2DeSerializeFMUstate: out of memory");
        }
    }
    s = (vdyn_fmu_snapshot *)*state;
    memset(s, 0, sizeof *s);
    vdyn_fmu_default_params(&s->params);
    for (k = 0; k < VDYN_FMU_NPARAMETERS; ++k) {
        double *a = vdyn_fmu_parameter(&s->params, (unsigned int)k);
        if (a != NULL) {
            *a = in.parameters[k];
        }
    }
    vdyn_fmu_parameters_changed(&s->params);
    s->state = in.state;
    memcpy(s->input, in.input, sizeof s->input);
    memcpy(s->input_rate, in.input_rate, sizeof s->input_rate);
    s->outputs = in.outputs;
    s->initial_speed = in.initial_speed;
    s->start_time = in.start_time;
    s->unconverged_steps = in.unconverged_steps;
    s->mode = in.mode;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component component,
                                        const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    return fail((vdyn_fmu_instance *)component,
                "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative is false)");
}

/* ---- co-simulation ---------------------------------------------------------------------- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component component, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[])
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    size_t k;
    if (c == NULL || (nvr > 0 && (vr == NULL || order == NULL || value == NULL))) {
        return fmi2Error;
    }
    for (k = 0; k < nvr; ++k) {
        if (vr[k] >= (fmi2ValueReference)VDYN_FMU_NI) {
            return fail(c, "fmi2SetRealInputDerivatives: not an input");
        }
        if (order[k] != 1) {
            return fail(c, "fmi2SetRealInputDerivatives: only first derivatives (maxOutputDerivativeOrder 1)");
        }
        if (!isfinite(value[k])) {
            return fail(c, "fmi2SetRealInputDerivatives: the value is not finite");
        }
        c->s.input_rate[vr[k]] = value[k];
    }
    return fmi2OK;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component component, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    (void)vr;
    (void)order;
    (void)value;
    return nvr == 0 ? fmi2OK
                    : fail((vdyn_fmu_instance *)component,
                           "fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder 0)");
}

fmi2Status fmi2DoStep(fmi2Component component, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    vdyn_fmu_snapshot *s;
    double steps, t;
    long n, k;
    int warned = 0;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (c == NULL) {
        return fmi2Error;
    }
    s = &c->s;
    if (s->mode != MODE_STEP) {
        return fail(c, "fmi2DoStep: not initialised, terminated or in error");
    }
    steps = communicationStepSize / VDYN_FMU_DT;
    n = (long)floor(steps + 0.5);
    if (!(communicationStepSize > 0.0) || n < 1 || fabs(steps - (double)n) > 1e-6) {
        return fail(c, "fmi2DoStep: the communication step must be a positive multiple of the "
                       "model's internal step (modelDescription DefaultExperiment stepSize)");
    }
    t = currentCommunicationPoint;
    if (fabs(t - s->state.t) > 1e-9 * (1.0 + fabs(t))) {
        return fail(c, "fmi2DoStep: currentCommunicationPoint is not the FMU's time");
    }
    for (k = 1; k <= n; ++k) {
        vdyn_fmu_inputs u;
        vdyn_fmu_status status;
        /* The step's end time as the model accumulates it. */
        inputs_at(s, t, s->state.t + VDYN_FMU_DT, &u);
        status = vdyn_fmu_step(&s->state, &s->params, &u, &s->outputs);
        if (status.code == 1) {
            s->unconverged_steps += 1.0;
            if (!warned) {
                log_message(c, fmi2Warning, "logStatusWarning",
                      "fmi2DoStep: the Newton iteration did not converge in its maximum "
                      "number of iterations (the step is kept, as the Rust drivers do)");
                warned = 1;
            }
        } else if (status.code != 0 && status.code != 5) {
            /* 5: recovered by substeps, the step advanced (DESIGN §5). Otherwise the state and
             * the outputs stay at the last good internal step (the model's step does not
             * touch them on error); FMI 2.0: after fmi2Error only fmi2SetFMUstate or
             * fmi2Reset make the instance step again. */
            char message[320];
            const int index = vdyn_fmu_status_index(&status);
            const char *what =
                status.code == 2   ? "a non-finite value of coordinate"
                : status.code == 6 ? "a non-finite extrapolated input"
                : status.code == 7 ? "an unphysical mass or inertia of body"
                : status.code == 8 ? "a table with `extrapolate: error` was evaluated outside "
                                     "its range: table of element"
                                   : "the Newton iteration diverged";
            const char *name = status.code == 2   ? vdyn_fmu_coordinate_name(index)
                               : status.code == 6 ? vdyn_fmu_input_name(index)
                               : status.code == 7 ? vdyn_fmu_body_name(index)
                               : status.code == 8 ? vdyn_fmu_table_name(index)
                                                  : NULL;
            snprintf(message, sizeof message,
                     "fmi2DoStep: the step to t = %.9g failed (status %d): %s%s%s%s; the state "
                     "and the outputs stay at the last good step, t = %.9g (fmi2SetFMUstate or "
                     "fmi2Reset to go on)",
                     s->state.t + VDYN_FMU_DT, status.code, what, name != NULL ? " `" : "",
                     name != NULL ? printable(name) : "", name != NULL ? "`" : "", s->state.t);
            s->mode = MODE_ERROR;
            return fail(c, message);
        }
    }
    /* Derivatives hold for one step; the next communication point sets them anew. */
    memset(s->input_rate, 0, sizeof s->input_rate);
    return warned ? fmi2Warning : fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component component)
{
    return fail((vdyn_fmu_instance *)component,
                "fmi2CancelStep: fmi2DoStep is synchronous (canRunAsynchronuously is false)");
}

fmi2Status fmi2GetStatus(fmi2Component component, const fmi2StatusKind kind, fmi2Status *value)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL || value == NULL || kind != fmi2DoStepStatus) {
        return fmi2Discard;
    }
    *value = c->s.mode == MODE_ERROR ? fmi2Error : fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component component, const fmi2StatusKind kind, fmi2Real *value)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL || value == NULL || kind != fmi2LastSuccessfulTime) {
        return fmi2Discard;
    }
    *value = c->s.state.t;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component component, const fmi2StatusKind kind,
                                fmi2Integer *value)
{
    (void)component;
    (void)kind;
    (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component component, const fmi2StatusKind kind,
                                fmi2Boolean *value)
{
    vdyn_fmu_instance *c = (vdyn_fmu_instance *)component;
    if (c == NULL || value == NULL || kind != fmi2Terminated) {
        return fmi2Discard;
    }
    *value = c->s.mode == MODE_TERMINATED ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component component, const fmi2StatusKind kind,
                               fmi2String *value)
{
    (void)component;
    (void)kind;
    (void)value;
    return fmi2Discard;
}
