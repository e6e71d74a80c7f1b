/* A HiL-style real-time loop on the generated truck (generated/c/truck.c + vdyn-runtime/c):
 * the truck settled straight at 80 km/h by truck_init, then a steering-wheel step (ramp to
 * --steer rad in 0.2 s at t = 1 s), one truck_step per fixed 1 ms period. Each period waits
 * for its absolute deadline (clock_nanosleep on CLOCK_MONOTONIC, or a busy loop with --busy),
 * then steps; the step's own time is measured. At the end it prints the mean, 99th
 * percentile and maximum step time and writes a CSV of the state (--csv FILE).
 *
 *   truck_hil [--seconds S] [--steer RAD] [--busy] [--csv FILE]
 */
#define _POSIX_C_SOURCE 200112L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fixed_period.h"

#include "truck.h"

/* Steering-wheel angle, rate and acceleration at t: a 0.2 s ramp to `amplitude` at 1 s. */
static void step_steer(double t, double amplitude, truck_inputs *in)
{
    const int k = TRUCK_INPUT_STEERING_WHEEL_ANGLE;
    if (t < 1.0) {
        in->value[k] = 0.0;
        in->rate[k] = 0.0;
    } else if (t < 1.2) {
        in->value[k] = amplitude * (t - 1.0) / 0.2;
        in->rate[k] = amplitude / 0.2;
    } else {
        in->value[k] = amplitude;
        in->rate[k] = 0.0;
    }
    in->accel[k] = 0.0;
}

int main(int argc, char **argv)
{
    double duration = 10.0, steer = 0.4;
    const char *csv = NULL;
    int busy = 0, a, k;
    long n, steps, missed = 0;
    const long period_ns = 1000000L; /* 1 ms: the model's dt */
    truck_params params;
    truck_state state;
    truck_inputs inputs;
    truck_outputs outputs;
    double *step_us, *wake_us, *rows;
    const int columns = 2 + 2 * TRUCK_NQ + 1;
    struct timespec deadline, before, after;
    double sum = 0.0, wake_sum = 0.0;

    for (a = 1; a < argc; ++a) {
        if (strcmp(argv[a], "--seconds") == 0 && a + 1 < argc) {
            duration = atof(argv[++a]);
        } else if (strcmp(argv[a], "--steer") == 0 && a + 1 < argc) {
            steer = atof(argv[++a]);
        } else if (strcmp(argv[a], "--csv") == 0 && a + 1 < argc) {
            csv = argv[++a];
        } else if (strcmp(argv[a], "--busy") == 0) {
            busy = 1;
        } else {
            fprintf(stderr, "usage: %s [--seconds S] [--steer RAD] [--busy] [--csv FILE]\n",
                    argv[0]);
            return 2;
        }
    }
    memset(&inputs, 0, sizeof inputs);
    truck_default_params(&params);
    if (truck_init(&state, &params, &inputs, 80.0 / 3.6) != 0) {
        fprintf(stderr, "truck_init failed\n");
        return 1;
    }
    steps = (long)(duration / params.dt + 0.5);
    step_us = malloc(sizeof(double) * (size_t)(steps > 0 ? steps : 1));
    wake_us = malloc(sizeof(double) * (size_t)(steps > 0 ? steps : 1));
    rows = malloc(sizeof(double) * (size_t)columns * (size_t)(steps > 0 ? steps : 1));
    if (step_us == NULL || wake_us == NULL || rows == NULL) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }

    clock_gettime(CLOCK_MONOTONIC, &deadline);
    for (n = 0; n < steps; ++n) {
        truck_status status;
        double *row = rows + n * columns;
        add_nanoseconds(&deadline, period_ns);
        wait_for_deadline(&deadline, busy);
        /* inputs at the end of the step (t + dt), as the integrator samples them */
        step_steer(state.t + params.dt, steer, &inputs);
        clock_gettime(CLOCK_MONOTONIC, &before);
        status = truck_step(&state, &params, &inputs, &outputs);
        clock_gettime(CLOCK_MONOTONIC, &after);
        /* RECOVERED (substeps) and NOT_CONVERGED advanced the state: the loop goes on */
        if (status.code == TRUCK_NON_FINITE || status.code == TRUCK_DIVERGED ||
            status.code == TRUCK_BAD_INPUT || status.code == TRUCK_BAD_PARAMETER) {
            /* the state stays at the last good step; index: the coordinate, input or body */
            fprintf(stderr, "step %ld at t = %.3f s failed: code %d (index %d)\n", n, state.t,
                    status.code, status.index);
            return 1;
        }
        step_us[n] = 1e6 * seconds_between(&before, &after);
        wake_us[n] = 1e6 * seconds_between(&deadline, &before); /* includes the input update */
        if (seconds_between(&deadline, &after) > 1e-9 * (double)period_ns) {
            ++missed; /* the step ended after the next period's deadline */
        }
        row[0] = state.t;
        row[1] = inputs.value[TRUCK_INPUT_STEERING_WHEEL_ANGLE];
        for (k = 0; k < TRUCK_NQ; ++k) {
            row[2 + k] = state.q[k];
            row[2 + TRUCK_NQ + k] = state.qd[k];
        }
        row[columns - 1] = step_us[n];
    }

    if (csv != NULL) {
        FILE *f = fopen(csv, "w");
        if (f == NULL) {
            fprintf(stderr, "%s: cannot write\n", csv);
            return 1;
        }
        fprintf(f, "t,steering_wheel_angle");
        for (k = 0; k < TRUCK_NQ; ++k) {
            fprintf(f, ",%s", truck_coordinate_name(k));
        }
        for (k = 0; k < TRUCK_NQ; ++k) {
            fprintf(f, ",%s_rate", truck_coordinate_name(k));
        }
        fprintf(f, ",step_us\n");
        for (n = 0; n < steps; ++n) {
            for (k = 0; k < columns; ++k) {
                fprintf(f, k ? ",%.17g" : "%.17g", rows[n * columns + k]);
            }
            fputc('\n', f);
        }
        fclose(f);
    }

    for (n = 0; n < steps; ++n) {
        sum += step_us[n];
        wake_sum += wake_us[n];
    }
    qsort(step_us, (size_t)steps, sizeof(double), compare_doubles);
    qsort(wake_us, (size_t)steps, sizeof(double), compare_doubles);
    if (steps > 0) {
        const long p99 = (long)(0.99 * (double)(steps - 1) + 0.5);
        printf("truck_hil: %ld steps of 1 ms (%s): step time mean %.2f us, 99th percentile %.2f us, "
               "max %.2f us; wake-up latency mean %.2f us, 99th percentile %.2f us, max %.2f us; "
               "missed deadlines %ld; final yaw rate %.6f rad/s\n",
               steps, busy ? "busy wait" : "clock_nanosleep", sum / (double)steps, step_us[p99],
               step_us[steps - 1], wake_sum / (double)steps, wake_us[p99], wake_us[steps - 1],
               missed, state.qd[TRUCK_Q_GAMMA]);
    }
    free(step_us);
    free(wake_us);
    free(rows);
    return 0;
}
