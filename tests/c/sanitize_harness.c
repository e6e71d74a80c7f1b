/* A C-only harness over the generated models (tests/c_sanitize.rs builds it with gcc
 * -fsanitize=address,undefined -fno-sanitize-recover=all and runs it once): the truck settled
 * at 80 km/h with a steering-wheel step, the steered knuckle (tables) under a steering sine and
 * two tyre-less models from rest, a few thousand steps each, every state struct on the stack.
 * Exits non-zero on a failed init or a non-finite or diverged step. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "double_pendulum.h"
#include "floating_tree.h"
#include "steered_knuckle.h"
#include "truck.h"

static int run_truck(int steps)
{
    truck_params p;
    truck_state s;
    truck_inputs in;
    truck_outputs out;
    int n, code;
    memset(&in, 0, sizeof in);
    truck_default_params(&p);
    code = truck_init(&s, &p, &in, 80.0 / 3.6);
    if (code != 0) {
        fprintf(stderr, "truck_init: %d\n", code);
        return 1;
    }
    for (n = 0; n < steps; ++n) {
        truck_status status;
        const double t = s.t + p.dt;
        in.value[TRUCK_INPUT_STEERING_WHEEL_ANGLE] = t < 0.5 ? 0.0 : 0.4;
        status = truck_step(&s, &p, &in, n % 2 ? &out : NULL);
        if (status.code == TRUCK_NON_FINITE || status.code == TRUCK_DIVERGED) {
            fprintf(stderr, "truck step %d: code %d\n", n, status.code);
            return 1;
        }
    }
    printf("truck: t %.3f s, x %.6f m, yaw rate %.6f rad/s, clamps %lu\n", s.t,
           s.q[TRUCK_Q_X], s.qd[TRUCK_Q_GAMMA], s.table_clamps);
    return 0;
}

static int run_knuckle(int steps)
{
    steered_knuckle_params p;
    steered_knuckle_state s;
    steered_knuckle_inputs in;
    int n;
    memset(&in, 0, sizeof in);
    steered_knuckle_default_params(&p);
    if (steered_knuckle_init(&s, &p, &in, 0.0) != 0) {
        return 1;
    }
    for (n = 0; n < steps; ++n) {
        const double t = s.t + p.dt;
        in.value[0] = 1.5 * sin(2.0 * t);
        in.rate[0] = 3.0 * cos(2.0 * t);
        in.accel[0] = -6.0 * sin(2.0 * t);
        const int code = steered_knuckle_step(&s, &p, &in, NULL).code;
        if (code == STEERED_KNUCKLE_NON_FINITE || code == STEERED_KNUCKLE_DIVERGED) {
            fprintf(stderr, "steered_knuckle step %d failed\n", n);
            return 1;
        }
    }
    printf("steered_knuckle: t %.3f s, q0 %.9f\n", s.t, s.q[0]);
    return 0;
}

#define RUN_AT_REST(m, M, steps)                                                                \
    static int run_##m(void)                                                                    \
    {                                                                                           \
        m##_params p;                                                                           \
        m##_state s;                                                                            \
        m##_inputs in;                                                                          \
        int n;                                                                                  \
        memset(&in, 0, sizeof in);                                                              \
        m##_default_params(&p);                                                                 \
        if (m##_init(&s, &p, &in, 0.0) != 0) {                                                  \
            return 1;                                                                           \
        }                                                                                       \
        for (n = 0; n < (steps); ++n) {                                                         \
            const int code = m##_step(&s, &p, &in, NULL).code;                                  \
            if (code == M##_NON_FINITE || code == M##_DIVERGED) {                               \
                fprintf(stderr, #m " step %d failed\n", n);                                     \
                return 1;                                                                       \
            }                                                                                   \
        }                                                                                       \
        printf(#m ": t %.3f s, q0 %.9f\n", s.t, s.q[0]);                                        \
        return 0;                                                                               \
    }

RUN_AT_REST(double_pendulum, DOUBLE_PENDULUM, 3000)
RUN_AT_REST(floating_tree, FLOATING_TREE, 3000)

int main(void)
{
    int failed = 0;
    failed |= run_double_pendulum();
    failed |= run_floating_tree();
    failed |= run_knuckle(3000);
    failed |= run_truck(3000);
    return failed;
}
