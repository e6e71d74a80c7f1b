/* Drives an FMU binary built from fmi2_wrapper.c and the tiny fixture through dlopen, as an
 * importer does, and checks it against the fixture called directly. Exit 0: every check held. */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "tiny.h"

static int failures = 0;
static size_t live_allocations = 0;
/* The last message the FMU logged (bad numbers are reported through the logger). */
static char last_message[1024];

#define CHECK(cond, ...)                                                                     \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);                             \
            fprintf(stderr, __VA_ARGS__);                                                    \
            fprintf(stderr, "\n");                                                           \
            ++failures;                                                                      \
        }                                                                                    \
    } while (0)

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env;
    printf("log [%s] %d %s: %s\n", name, (int)status, category, message);
    snprintf(last_message, sizeof last_message, "%s", message);
}

static void *allocate(size_t n, size_t size)
{
    ++live_allocations;
    return calloc(n, size);
}

static void release(void *p)
{
    if (p != NULL) {
        --live_allocations;
    }
    free(p);
}

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(so, #name); \
    CHECK(name != NULL, "missing export %s", #name)

int main(int argc, char **argv)
{
    void *so;
    const fmi2CallbackFunctions callbacks = {logger, allocate, release, NULL, NULL};
    fmi2ValueReference vr_x[3] = {1000, 1001, 1002}, vr_u = 0, vr_k = 2002, vr_speed = 2000;
    fmi2Integer order = 1;
    double y[3], rate = 2.0, value = 1.0, k_value;
    fmi2Component c;
    fmi2FMUstate saved = NULL, restored = NULL;
    tiny_params p;
    tiny_state s;
    tiny_inputs u;
    tiny_outputs out;
    int i, step;
    if (argc != 2) {
        fprintf(stderr, "usage: harness FMU.so\n");
        return 2;
    }
    so = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (so == NULL) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    {
        LOAD(fmi2GetTypesPlatform); LOAD(fmi2GetVersion); LOAD(fmi2SetDebugLogging);
        LOAD(fmi2Instantiate); LOAD(fmi2FreeInstance); LOAD(fmi2SetupExperiment);
        LOAD(fmi2EnterInitializationMode); LOAD(fmi2ExitInitializationMode);
        LOAD(fmi2Terminate); LOAD(fmi2Reset); LOAD(fmi2GetReal); LOAD(fmi2GetInteger);
        LOAD(fmi2GetBoolean); LOAD(fmi2GetString); LOAD(fmi2SetReal); LOAD(fmi2SetInteger);
        LOAD(fmi2SetBoolean); LOAD(fmi2SetString); LOAD(fmi2GetFMUstate);
        LOAD(fmi2SetFMUstate); LOAD(fmi2FreeFMUstate); LOAD(fmi2SerializedFMUstateSize);
        LOAD(fmi2SerializeFMUstate); LOAD(fmi2DeSerializeFMUstate);
        LOAD(fmi2GetDirectionalDerivative); LOAD(fmi2SetRealInputDerivatives);
        LOAD(fmi2GetRealOutputDerivatives); LOAD(fmi2DoStep); LOAD(fmi2CancelStep);
        LOAD(fmi2GetStatus); LOAD(fmi2GetRealStatus); LOAD(fmi2GetIntegerStatus);
        LOAD(fmi2GetBooleanStatus); LOAD(fmi2GetStringStatus);
        if (failures) {
            return 1;
        }
        CHECK(strcmp(fmi2GetVersion(), "2.0") == 0, "version %s", fmi2GetVersion());
        CHECK(strcmp(fmi2GetTypesPlatform(), "default") == 0, "types platform");
        CHECK(fmi2Instantiate("bad", fmi2CoSimulation, "{wrong}", "", &callbacks, fmi2False,
                              fmi2False) == NULL, "a wrong GUID is refused");
        CHECK(fmi2Instantiate("me", fmi2ModelExchange, "{00000000-0000-0000-0000-000000000001}",
                              "", &callbacks, fmi2False, fmi2False) == NULL,
              "model exchange is refused");
        c = fmi2Instantiate("tiny", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000001}",
                            "", &callbacks, fmi2False, fmi2False);
        CHECK(c != NULL, "instantiate");
        if (c == NULL) {
            return 1;
        }
        CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "setup");
        CHECK(fmi2EnterInitializationMode(c) == fmi2OK, "enter init");
        CHECK(fmi2SetReal(c, &vr_u, 1, &value) == fmi2OK, "set input");
        k_value = 80.0;
        CHECK(fmi2SetReal(c, &vr_k, 1, &k_value) == fmi2OK, "set stiffness");
        CHECK(fmi2ExitInitializationMode(c) == fmi2OK, "exit init");
        CHECK(fmi2SetReal(c, &vr_speed, 1, &value) == fmi2Error, "initial speed fixed");

        /* the reference: the fixture called directly, the same inputs */
        tiny_default_params(&p);
        p.stiffness = 80.0;
        memset(&u, 0, sizeof u);
        u.value[0] = value;
        tiny_init(&s, &p, &u, 0.25);
        CHECK(fmi2GetReal(c, vr_x, 3, y) == fmi2OK && y[0] == 0.25, "initial output %g", y[0]);

        for (step = 0; step < 20; ++step) {
            double t = 0.01 * step, t_fmu;
            value = sin(3.0 * t);
            rate = 3.0 * cos(3.0 * t);
            CHECK(fmi2SetReal(c, &vr_u, 1, &value) == fmi2OK, "set input");
            CHECK(fmi2SetRealInputDerivatives(c, &vr_u, 1, &order, &rate) == fmi2OK, "der");
            CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t_fmu) == fmi2OK &&
                      fabs(t_fmu - s.t) == 0.0, "time %g vs %g", t_fmu, s.t);
            CHECK(fmi2DoStep(c, s.t, 0.01, fmi2True) == fmi2OK, "doStep at %g", t);
            for (i = 0; i < 10; ++i) {
                u.value[0] = value + rate * (s.t + 0.001 - t_fmu);
                u.rate[0] = rate;
                tiny_step(&s, &p, &u, &out);
            }
            CHECK(fmi2GetReal(c, vr_x, 3, y) == fmi2OK, "get");
            CHECK(y[0] == out.y[0] && y[1] == out.y[1] && y[2] == out.y[2],
                  "step %d: FMU %.17g %.17g %.17g vs model %.17g %.17g %.17g", step, y[0], y[1],
                  y[2], out.y[0], out.y[1], out.y[2]);
        }
        CHECK(fmi2DoStep(c, s.t, 0.0015, fmi2True) == fmi2Error, "1.5 dt is refused");
        CHECK(fmi2DoStep(c, s.t + 0.5, 0.001, fmi2True) == fmi2Error, "wrong time refused");
        CHECK(fmi2DoStep(c, s.t, 0.001, fmi2True) == fmi2OK, "one dt");

        /* FMU state: save, run on, restore, run again: the same numbers */
        {
            double first[3], second[3], third[3];
            size_t size = 0;
            fmi2Byte *bytes;
            double t0;
            CHECK(fmi2GetFMUstate(c, &saved) == fmi2OK && saved != NULL, "get state");
            CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t0) == fmi2OK, "time");
            CHECK(fmi2SerializedFMUstateSize(c, saved, &size) == fmi2OK && size > 0, "size");
            bytes = (fmi2Byte *)malloc(size);
            CHECK(fmi2SerializeFMUstate(c, saved, bytes, size) == fmi2OK, "serialize");
            CHECK(fmi2DoStep(c, t0, 0.05, fmi2True) == fmi2OK, "run on");
            fmi2GetReal(c, vr_x, 3, first);
            CHECK(fmi2SetFMUstate(c, saved) == fmi2OK, "set state");
            CHECK(fmi2DoStep(c, t0, 0.05, fmi2True) == fmi2OK, "run again");
            fmi2GetReal(c, vr_x, 3, second);
            CHECK(memcmp(first, second, sizeof first) == 0, "restored run differs");
            CHECK(fmi2DeSerializeFMUstate(c, bytes, size - 1, &restored) == fmi2Error,
                  "a truncated state is refused");
            CHECK(fmi2DeSerializeFMUstate(c, bytes, size, &restored) == fmi2OK, "deserialize");
            CHECK(fmi2SetFMUstate(c, restored) == fmi2OK, "set deserialized");
            CHECK(fmi2GetReal(c, &vr_k, 1, &k_value) == fmi2OK && k_value == 80.0,
                  "parameters travel with the state: %g", k_value);
            CHECK(fmi2DoStep(c, t0, 0.05, fmi2True) == fmi2OK, "run from deserialized");
            fmi2GetReal(c, vr_x, 3, third);
            CHECK(memcmp(first, third, sizeof first) == 0, "deserialized run differs");
            free(bytes);
            CHECK(fmi2FreeFMUstate(c, &saved) == fmi2OK && saved == NULL, "free state");
            CHECK(fmi2FreeFMUstate(c, &restored) == fmi2OK, "free state");
        }
        /* bad numbers at run time (DESIGN §5): refused with fmi2Error and a message naming the
         * variable, nothing applied, the instance usable; a step that blows up: fmi2Error
         * naming the coordinate, the state and outputs at the last good step */
        {
            fmi2ValueReference vr_m = 2001, vr_c = 2003, vr_kc[2] = {2002, 2003};
            double t_good, t_after, before[3], after[3], mass, bad, pair[2];
            fmi2FMUstate good = NULL;
            CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t_good) == fmi2OK, "time");
            bad = NAN;
            CHECK(fmi2SetReal(c, &vr_u, 1, &bad) == fmi2Error, "a NaN input is refused");
            CHECK(strstr(last_message, "`force`") != NULL, "the input is named: %s",
                  last_message);
            bad = -1.0;
            CHECK(fmi2SetReal(c, &vr_m, 1, &bad) == fmi2Error, "a negative mass is refused");
            CHECK(strstr(last_message, "body `block`") != NULL &&
                      strstr(last_message, "not positive") != NULL,
                  "the body is named: %s", last_message);
            bad = 0.0;
            CHECK(fmi2SetReal(c, &vr_m, 1, &bad) == fmi2Error, "a zero mass is refused");
            /* a call with a good and a bad value applies neither */
            pair[0] = 99.0;
            pair[1] = INFINITY;
            CHECK(fmi2SetReal(c, vr_kc, 2, pair) == fmi2Error, "an infinite damping");
            CHECK(strstr(last_message, "`damping`") != NULL, "named: %s", last_message);
            CHECK(fmi2GetReal(c, &vr_m, 1, &mass) == fmi2OK && mass == 2.0, "mass kept %g",
                  mass);
            CHECK(fmi2GetReal(c, &vr_k, 1, &k_value) == fmi2OK && k_value == 80.0,
                  "stiffness kept %g", k_value);
            CHECK(fmi2GetReal(c, &vr_c, 1, &bad) == fmi2OK && bad == 0.5, "damping kept");
            CHECK(fmi2DoStep(c, t_good, 0.01, fmi2True) == fmi2OK, "usable after refusals");
            CHECK(fmi2GetFMUstate(c, &good) == fmi2OK, "save the good state");
            /* a stiffness and a force that overflow the step: the state turns non-finite */
            CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t_good) == fmi2OK, "time");
            CHECK(fmi2GetReal(c, vr_x, 3, before) == fmi2OK, "outputs before");
            k_value = before[0] >= 0.0 ? 1.0e308 : -1.0e308;
            bad = -1.79e308;
            CHECK(fmi2SetReal(c, &vr_k, 1, &k_value) == fmi2OK, "a huge stiffness is finite");
            CHECK(fmi2SetReal(c, &vr_u, 1, &bad) == fmi2OK, "a huge force is finite");
            CHECK(fmi2DoStep(c, t_good, 0.01, fmi2True) == fmi2Error, "the blow-up is an error");
            CHECK(strstr(last_message, "coordinate `x`") != NULL, "coordinate named: %s",
                  last_message);
            CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t_after) == fmi2OK &&
                      t_after == t_good,
                  "the last good step: %g vs %g", t_after, t_good);
            CHECK(fmi2GetReal(c, vr_x, 3, after) == fmi2OK &&
                      memcmp(before, after, sizeof before) == 0 && isfinite(after[0]) &&
                      isfinite(after[1]),
                  "the outputs stay at the last good step");
            CHECK(fmi2DoStep(c, t_good, 0.01, fmi2True) == fmi2Error, "no step after fmi2Error");
            CHECK(fmi2SetFMUstate(c, good) == fmi2OK, "restore the good state");
            CHECK(fmi2DoStep(c, t_good, 0.01, fmi2True) == fmi2OK, "usable after restoring");
            CHECK(fmi2GetReal(c, vr_x, 3, after) == fmi2OK && isfinite(after[0]), "finite");
            CHECK(fmi2FreeFMUstate(c, &good) == fmi2OK, "free state");
        }
        CHECK(fmi2Terminate(c) == fmi2OK, "terminate");
        CHECK(fmi2DoStep(c, 0.0, 0.001, fmi2True) == fmi2Error, "no step after terminate");
        CHECK(fmi2Reset(c) == fmi2OK, "reset");
        fmi2FreeInstance(c);
        CHECK(live_allocations == 0, "%zu allocations not freed", live_allocations);
    }
    dlclose(so);
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("fmi2 wrapper harness: all checks passed\n");
    return 0;
}
