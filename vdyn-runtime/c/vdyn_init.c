/* The initial state of a vehicle (maneuver::settle_at_speed): free-rolling spin rates by a
 * fixed point between static settles, then qdd from M qdd = Q (vdyn_model.h). */
#include "vdyn_model.h"

#include <math.h>
#include <string.h>

/* Layout of a tyre call's arguments and results (vdyn_tyre_call; vdyn_runtime.h): arguments
 * 0-8 the wheel rotation (rows), 9-11 the wheel origin, 12-14 its velocity, 15-17 the angular
 * velocity; results 6-8 the contact point, 9-11 the road normal (zero out of contact), 12-14
 * the longitudinal direction. */
#define TYRE_ARGUMENTS 19
#define TYRE_RESULTS 22

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The velocity of the wheel's material point at r (global): sdot + w x r. */
static void velocity_at(const double *wheel, const double *r, double v[3])
{
    const double *sdot = wheel + 12;
    const double *w = wheel + 15;
    v[0] = sdot[0] + (w[1] * r[2] - w[2] * r[1]);
    v[1] = sdot[1] + (w[2] * r[0] - w[0] * r[2]);
    v[2] = sdot[2] + (w[0] * r[1] - w[1] * r[0]);
}

int vdyn_init_vehicle(const vdyn_model_desc *model, const vdyn_vehicle_desc *vehicle,
                      vdyn_tyre_view tyres, vdyn_state_ref state, const void *params,
                      const void *inputs, double speed, void *matrices, double *work,
                      int *iwork)
{
    const int nq = model->nq;
    const int nf = vehicle->settle.nf;
    double *radius = work + VDYN_SETTLE_WORK(nq, nf);
    const double *tyre_wheel = (const double *)(const void *)((const char *)matrices +
                                                              model->tyre_wheel_offset);
    const double *tyre_out =
        (const double *)(const void *)((const char *)matrices + model->tyre_out_offset);
    int i, w, pass;
    const int passes = speed == 0.0 ? 1 : vehicle->rolling_passes;
    memset(matrices, 0, model->matrices_size);
    *state.t = 0.0;
    for (i = 0; i < model->ntables; ++i) {
        state.table_exits[i] = 0;
    }
    *state.table_clamps = 0;
    if (state.recovered_steps != NULL) {
        *state.recovered_steps = 0;
    }
    for (i = 0; i < nq; ++i) {
        state.q[i] = 0.0;
        state.qd[i] = 0.0;
    }
    state.qd[vehicle->forward] = speed;
    for (w = 0; w < vehicle->nw; ++w) {
        radius[w] = vehicle->wheel_design_height[w];
    }
    for (pass = 0; pass < passes; ++pass) {
        for (w = 0; w < vehicle->nw; ++w) {
            state.qd[vehicle->wheel_spin[w]] = speed / radius[w];
        }
        if (vdyn_settle(model, &vehicle->settle, params, state.q, state.qd, inputs,
                        state.table_exits, matrices, work, iwork) != VDYN_CONVERGED) {
            *state.table_clamps = vdyn_table_exits_total(model, state.table_exits);
            return VDYN_SETTLE_FAILED;
        }
        if (speed == 0.0) {
            break;
        }
        for (w = 0; w < vehicle->nw; ++w) {
            /* omega_new = V_x / R with R = (V_x - V_sx) / omega, means over the wheel's tyres
             * in contact (the contact point's slip velocity V_sx = (sdot + w x P) . x) */
            double vx = 0.0, rolling = 0.0, n = 0.0;
            const double omega = state.qd[vehicle->wheel_spin[w]];
            int j;
            for (j = vehicle->wheel_first_tyre[w]; j < vehicle->wheel_first_tyre[w + 1]; ++j) {
                const int k = vehicle->wheel_tyres[j];
                const double *wheel = tyre_wheel + TYRE_ARGUMENTS * k;
                const double *out = tyre_out + TYRE_RESULTS * k;
                const double *rotation = wheel;
                const double *offset = tyres.offset[k];
                const double v_low = tyres.low_speed[k] > 1e-3 ? tyres.low_speed[k] : 1e-3;
                double centre[3], v_centre[3], v_contact[3], vx_centre, speed_k;
                int c;
                if (dot3(out + 9, out + 9) == 0.0) {
                    continue; /* not in contact: the call returned zeros */
                }
                for (c = 0; c < 3; ++c) {
                    centre[c] = wheel[9 + c] + dot3(rotation + 3 * c, offset);
                }
                velocity_at(wheel, centre, v_centre);
                velocity_at(wheel, out + 6, v_contact);
                vx_centre = dot3(v_centre, out + 12);
                /* vdyn_runtime::tyre_force::smooth_speed */
                speed_k = fabs(vx_centre) >= 2.0 * v_low
                              ? fabs(vx_centre)
                              : v_low + vx_centre * vx_centre / (4.0 * v_low);
                vx += speed_k;
                rolling += speed_k - dot3(v_contact, out + 12);
                n += 1.0;
            }
            if (n == 0.0) {
                continue;
            }
            vx /= n;
            rolling /= n;
            if (fabs(rolling) > 0.0 && omega != 0.0) {
                radius[w] = speed / (omega * vx / rolling);
            }
        }
    }
    return vdyn_initial_acceleration(model, state, params, inputs, matrices);
}
