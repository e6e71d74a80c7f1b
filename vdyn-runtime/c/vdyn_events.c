/* Vehicle events (vdyn-runtime/src/events.rs `EventDetector::update`, issue 11 item 4): the
 * threshold detector over the values a step's outputs hold (roll, sideslip, speed, tyre loads)
 * and the chassis' Cardan beta. The same tests in the same order as the Rust, the same flag
 * bits; the event log (start and end times by tyre name) is the Rust side's. */

#include "vdyn_runtime.h"

#include <math.h>

/* Slack on the lift's persistence comparison (Rust `TIME_SLACK`), s. */
#define VDYN_EVENTS_TIME_SLACK 1e-9

void vdyn_event_limits_default(vdyn_event_limits *l)
{
    const double deg = 3.14159265358979323846 / 180.0;
    l->rollover_angle = 45.0 * deg;
    l->spin_out_angle = 30.0 * deg;
    l->spin_out_min_speed = 2.0;
    l->wheel_lift_time = 0.05;
    l->cardan_limit = 85.0 * deg;
}

void vdyn_events_init(vdyn_events *e)
{
    int k;
    for (k = 0; k < VDYN_EVENTS_MAX_TYRES; ++k) {
        e->unloaded_since[k] = 0.0;
    }
    e->unloaded = 0;
    e->lifted = 0;
    e->off_road = 0;
    e->flags = 0;
}

unsigned vdyn_events_update(vdyn_events *e, const vdyn_event_limits *l, int ntyres,
                            const int *left, double t, double roll, double sideslip, double speed,
                            double beta, const double *fz, const unsigned char *off_road)
{
    unsigned long lifted = 0, off = 0, left_mask = 0, right_mask = 0;
    unsigned flags = 0;
    int rollover, spin_out, singular;
    int k, n = ntyres < VDYN_EVENTS_MAX_TYRES ? ntyres : VDYN_EVENTS_MAX_TYRES;
    for (k = 0; k < n; ++k) {
        const unsigned long bit = 1ul << k;
        const int is_off = off_road != 0 && off_road[k] != 0;
        if (left[k]) {
            left_mask |= bit;
        } else {
            right_mask |= bit;
        }
        if (is_off) {
            /* off the road the load is 0 because there is no road: not a lift */
            off |= bit;
            e->unloaded &= ~bit;
        } else if (fz[k] > 0.0) {
            e->unloaded &= ~bit;
        } else {
            if (!(e->unloaded & bit)) {
                e->unloaded |= bit;
                e->unloaded_since[k] = t;
            }
            if ((e->lifted & bit)
                || t - e->unloaded_since[k] > l->wheel_lift_time + VDYN_EVENTS_TIME_SLACK) {
                lifted |= bit;
            }
        }
    }
    rollover = fabs(roll) > l->rollover_angle
               || (left_mask != 0 && (lifted & left_mask) == left_mask)
               || (right_mask != 0 && (lifted & right_mask) == right_mask);
    spin_out = speed > l->spin_out_min_speed && fabs(sideslip) > l->spin_out_angle;
    singular = fabs(beta) > l->cardan_limit;
    if (lifted != 0) {
        flags |= VDYN_EVENT_WHEEL_LIFT;
    }
    if (rollover) {
        flags |= VDYN_EVENT_ROLLOVER;
    }
    if (spin_out) {
        flags |= VDYN_EVENT_SPIN_OUT;
    }
    if (off != 0) {
        flags |= VDYN_EVENT_OFF_ROAD;
    }
    if (singular) {
        flags |= VDYN_EVENT_CARDAN_SINGULARITY;
    }
    e->lifted = lifted;
    e->off_road = off;
    e->flags = flags;
    return flags;
}
