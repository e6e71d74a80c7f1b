#include <math.h>
#include "tiny.h"

#define DT 0.001

void tiny_default_params(tiny_params *p)
{
    p->mass[0] = 2.0;
    p->stiffness = 50.0;
    p->damping = 0.5;
}

void tiny_outputs_at(const tiny_state *s, const tiny_params *p, const tiny_inputs *u, tiny_outputs *y)
{
    (void)p;
    y->y[TINY_OUTPUT_X] = s->q[0];
    y->y[TINY_OUTPUT_VX] = s->qd[0];
    y->y[TINY_OUTPUT_FORCE_RATE] = u->rate[0];
}

/* The state at rest at q = speed (a stand-in for the vehicle's speed argument). */
int tiny_init(tiny_state *s, const tiny_params *p, const tiny_inputs *u, double speed)
{
    s->t = 0.0;
    s->q[0] = speed;
    s->qd[0] = 0.0;
    s->qdd[0] = (u->value[0] - p->stiffness * s->q[0]) / p->mass[0];
    s->table_clamps = 0;
    return isfinite(s->qdd[0]) ? 0 : 1;
}

tiny_status tiny_step(tiny_state *s, const tiny_params *p, const tiny_inputs *u, tiny_outputs *y)
{
    tiny_status st = {0, 1, 0.0, -1};
    const double h = DT, m = p->mass[0], k = p->stiffness, c = p->damping;
    /* q1 = q + h qd + h²/4 (qdd + qdd1), qd1 = qd + h/2 (qdd + qdd1), m qdd1 = u − k q1 − c qd1 */
    double a = m + c * h / 2.0 + k * h * h / 4.0;
    double b = u->value[0] - k * (s->q[0] + h * s->qd[0] + h * h / 4.0 * s->qdd[0])
             - c * (s->qd[0] + h / 2.0 * s->qdd[0]);
    double qdd1 = b / a;
    double q1 = s->q[0] + h * s->qd[0] + h * h / 4.0 * (s->qdd[0] + qdd1);
    double qd1 = s->qd[0] + h / 2.0 * (s->qdd[0] + qdd1);
    if (!(isfinite(q1) && isfinite(qd1))) {
        st.code = 2;
        st.index = 0;
        return st;
    }
    s->t += h;
    s->q[0] = q1;
    s->qd[0] = qd1;
    s->qdd[0] = qdd1;
    if (y != 0) {
        tiny_outputs_at(s, p, u, y);
    }
    return st;
}
