/* Regular-grid spline tables of 1 or 2 variables with analytic first and second partial
 * derivatives: the C twin of vdyn-runtime/src/table.rs (`Table::eval`), evaluated from the
 * per-cell power-basis coefficients of `Table::coefficients()` (natural cubic spline in 1-D,
 * bicubic tensor-product spline in 2-D). Same rule outside the range: a point beyond an end of
 * an axis by more than 1e-9 of a step is outside; by default (VDYN_TABLE_LINEAR, and
 * VDYN_TABLE_ERROR) the cubic basis u^p of that variable is replaced by its tangent line at the
 * edge (C¹ linear extrapolation, zero second derivative), with VDYN_TABLE_CLAMP the point is
 * clamped to the end, its value taken there and the derivatives with respect to that variable
 * set to zero. Same operation order as the Rust code, so results agree bit for bit. */

#include "vdyn_runtime.h"

#include <math.h>

/* A point beyond an end of an axis by less than this fraction of a step is not outside
 * (table.rs CLAMP_TOLERANCE). */
#define VDYN_TABLE_CLAMP_TOLERANCE 1e-9

/* Where a coordinate falls on an axis: the cell, the local coordinate in it (beyond [0, 1]
 * outside the range unless clamped), and the edge it is beyond (0 none, -1 low, +1 high). */
typedef struct {
    long cell;
    double u;
    int outside;
} vdyn_table_location;

static vdyn_table_location vdyn_table_locate(double start, double step, int len, double x,
                                             int clamp)
{
    vdyn_table_location at;
    long last_cell = (long)len - 2;
    double s = (x - start) / step;
    /* An infinite point has no tangent-line value: unless clamped it is treated as NaN. */
    if (isinf(s) && !clamp) s = NAN;
    if (s < -VDYN_TABLE_CLAMP_TOLERANCE) {
        at.cell = 0;
        at.u = clamp ? 0.0 : s;
        at.outside = -1;
    } else if (s > (double)(len - 1) + VDYN_TABLE_CLAMP_TOLERANCE) {
        at.cell = last_cell;
        at.u = clamp ? 1.0 : s - (double)last_cell;
        at.outside = 1;
    } else {
        /* A NaN `s` gives cell 0 (fmax drops the NaN) and a NaN `u`, so NaN values follow. */
        double f = fmax(floor(s), 0.0);
        at.cell = f < (double)last_cell ? (long)f : last_cell;
        at.u = s - (double)at.cell;
        at.outside = 0;
    }
    return at;
}

/* [u^p], [d/du u^p], [d²/du² u^p] for p = 0..3; beyond an edge e and not clamped, the tangent
 * lines e^p + p e^(p-1) (u - e), their slopes and zero (table.rs `powers`). */
static void vdyn_table_powers(const vdyn_table_location *at, int clamp, double p[4], double dp[4],
                              double ddp[4])
{
    double u = at->u;
    if (at->outside != 0 && !clamp) {
        int high = at->outside > 0;
        p[0] = 1.0;
        p[1] = u;
        p[2] = high ? 2.0 * u - 1.0 : 0.0;
        p[3] = high ? 3.0 * u - 2.0 : 0.0;
        dp[0] = 0.0;
        dp[1] = 1.0;
        dp[2] = high ? 2.0 : 0.0;
        dp[3] = high ? 3.0 : 0.0;
        ddp[0] = ddp[1] = ddp[2] = ddp[3] = 0.0;
        return;
    }
    p[0] = 1.0;
    p[1] = u;
    p[2] = u * u;
    p[3] = u * u * u;
    dp[0] = 0.0;
    dp[1] = 1.0;
    dp[2] = 2.0 * u;
    dp[3] = 3.0 * u * u;
    ddp[0] = 0.0;
    ddp[1] = 0.0;
    ddp[2] = 2.0;
    ddp[3] = 6.0 * u;
}

/* The derivative scale 1/h of an axis: zero across a clamped edge. */
static double vdyn_table_scale(double step, const vdyn_table_location *at, int clamp)
{
    return clamp && at->outside != 0 ? 0.0 : 1.0 / step;
}

static double vdyn_dot4(const double w[4], const double *c)
{
    return w[0] * c[0] + w[1] * c[1] + w[2] * c[2] + w[3] * c[3];
}

static void vdyn_table_nan(vdyn_table_value *o)
{
    o->value = NAN;
    o->d[0] = o->d[1] = NAN;
    o->dd[0][0] = o->dd[0][1] = o->dd[1][0] = o->dd[1][1] = NAN;
}

int vdyn_table_eval(const vdyn_table *t, const double *x, vdyn_table_value *out)
{
    int k;
    double p1[4], dp1[4], ddp1[4];
    int clamp = t->extrapolate == VDYN_TABLE_CLAMP;
    if (t->nvars == 1) {
        vdyn_table_location at =
            vdyn_table_locate(t->start[0], t->step[0], t->len[0], x[0], clamp);
        double scale = vdyn_table_scale(t->step[0], &at, clamp);
        const double *block = t->coefficients + at.cell * (long)t->noutputs * 4;
        vdyn_table_powers(&at, clamp, p1, dp1, ddp1);
        for (k = 0; k < t->noutputs; ++k) {
            const double *c = block + 4 * k;
            vdyn_table_value *o = out + k;
            o->value = vdyn_dot4(p1, c);
            o->d[0] = vdyn_dot4(dp1, c) * scale;
            o->d[1] = 0.0;
            o->dd[0][0] = vdyn_dot4(ddp1, c) * scale * scale;
            o->dd[0][1] = 0.0;
            o->dd[1][0] = 0.0;
            o->dd[1][1] = 0.0;
        }
        return at.outside != 0;
    }
    if (t->nvars == 2) {
        double p2[4], dp2[4], ddp2[4];
        vdyn_table_location at1 =
            vdyn_table_locate(t->start[0], t->step[0], t->len[0], x[0], clamp);
        vdyn_table_location at2 =
            vdyn_table_locate(t->start[1], t->step[1], t->len[1], x[1], clamp);
        double scale1 = vdyn_table_scale(t->step[0], &at1, clamp);
        double scale2 = vdyn_table_scale(t->step[1], &at2, clamp);
        long cell = at1.cell * ((long)t->len[1] - 1) + at2.cell;
        const double *block = t->coefficients + cell * (long)t->noutputs * 16;
        vdyn_table_powers(&at1, clamp, p1, dp1, ddp1);
        vdyn_table_powers(&at2, clamp, p2, dp2, ddp2);
        for (k = 0; k < t->noutputs; ++k) {
            const double *c = block + 16 * k;
            vdyn_table_value *o = out + k;
            /* c · [u₂^q], c · [d/du₂ u₂^q], c · [d²/du₂² u₂^q]: 4-vectors over p */
            double row[3][4];
            double d12;
            int p, q;
            for (p = 0; p < 4; ++p) {
                row[0][p] = 0.0;
                row[1][p] = 0.0;
                row[2][p] = 0.0;
                for (q = 0; q < 4; ++q) {
                    double cpq = c[4 * p + q];
                    row[0][p] += cpq * p2[q];
                    row[1][p] += cpq * dp2[q];
                    row[2][p] += cpq * ddp2[q];
                }
            }
            d12 = vdyn_dot4(dp1, row[1]) * scale1 * scale2;
            o->value = vdyn_dot4(p1, row[0]);
            o->d[0] = vdyn_dot4(dp1, row[0]) * scale1;
            o->d[1] = vdyn_dot4(p1, row[1]) * scale2;
            o->dd[0][0] = vdyn_dot4(ddp1, row[0]) * scale1 * scale1;
            o->dd[0][1] = d12;
            o->dd[1][0] = d12;
            o->dd[1][1] = vdyn_dot4(p1, row[2]) * scale2 * scale2;
        }
        return at1.outside != 0 || at2.outside != 0;
    }
    /* not a table of 1 or 2 variables (vdyn-gen never writes one): NaN, not outside */
    for (k = 0; k < t->noutputs; ++k) {
        vdyn_table_nan(out + k);
    }
    return 0;
}

/* Part bits of vdyn_table_eval_parts (Rust table/parts.rs). */
#define VDYN_PART_VALUE 0x01
#define VDYN_PART_D0 0x02
#define VDYN_PART_D1 0x04
#define VDYN_PART_DD00 0x08
#define VDYN_PART_DD01 0x10
#define VDYN_PART_DD10 0x20
#define VDYN_PART_DD11 0x40

/* vdyn_table_eval restricted to the parts asked for: the same operations in the same order for
 * every number it writes (bit-identical results); the dot products of unread parts are skipped
 * and, in 2-D, the row over d²/du2² unless dd[1][1] is read. */
int vdyn_table_eval_parts(const vdyn_table *t, const double *x, const unsigned char *parts,
                          vdyn_table_value *out)
{
    int k;
    double p1[4], dp1[4], ddp1[4];
    int clamp = t->extrapolate == VDYN_TABLE_CLAMP;
    if (t->nvars == 1) {
        vdyn_table_location at =
            vdyn_table_locate(t->start[0], t->step[0], t->len[0], x[0], clamp);
        double scale = vdyn_table_scale(t->step[0], &at, clamp);
        const double *block = t->coefficients + at.cell * (long)t->noutputs * 4;
        vdyn_table_powers(&at, clamp, p1, dp1, ddp1);
        for (k = 0; k < t->noutputs; ++k) {
            const double *c = block + 4 * k;
            vdyn_table_value *o = out + k;
            unsigned mask = parts[k];
            if (mask & VDYN_PART_VALUE) o->value = vdyn_dot4(p1, c);
            if (mask & VDYN_PART_D0) o->d[0] = vdyn_dot4(dp1, c) * scale;
            if (mask & VDYN_PART_D1) o->d[1] = 0.0;
            if (mask & VDYN_PART_DD00) o->dd[0][0] = vdyn_dot4(ddp1, c) * scale * scale;
            if (mask & VDYN_PART_DD01) o->dd[0][1] = 0.0;
            if (mask & VDYN_PART_DD10) o->dd[1][0] = 0.0;
            if (mask & VDYN_PART_DD11) o->dd[1][1] = 0.0;
        }
        return at.outside != 0;
    }
    if (t->nvars == 2) {
        double p2[4], dp2[4], ddp2[4];
        vdyn_table_location at1 =
            vdyn_table_locate(t->start[0], t->step[0], t->len[0], x[0], clamp);
        vdyn_table_location at2 =
            vdyn_table_locate(t->start[1], t->step[1], t->len[1], x[1], clamp);
        double scale1 = vdyn_table_scale(t->step[0], &at1, clamp);
        double scale2 = vdyn_table_scale(t->step[1], &at2, clamp);
        long cell = at1.cell * ((long)t->len[1] - 1) + at2.cell;
        const double *block = t->coefficients + cell * (long)t->noutputs * 16;
        vdyn_table_powers(&at1, clamp, p1, dp1, ddp1);
        vdyn_table_powers(&at2, clamp, p2, dp2, ddp2);
        for (k = 0; k < t->noutputs; ++k) {
            const double *c = block + 16 * k;
            vdyn_table_value *o = out + k;
            unsigned mask = parts[k];
            /* the rows of vdyn_table_eval over [u2^q] and [d/du2 u2^q], in one pass over c as
             * there (cheaper than skipping either: the loop stays branch-free and unrolled);
             * the row over [d²/du2² u2^q] only for dd[1][1] */
            double row[3][4];
            int p, q;
            for (p = 0; p < 4; ++p) {
                row[0][p] = 0.0;
                row[1][p] = 0.0;
                for (q = 0; q < 4; ++q) {
                    double cpq = c[4 * p + q];
                    row[0][p] += cpq * p2[q];
                    row[1][p] += cpq * dp2[q];
                }
            }
            if (mask & VDYN_PART_DD11) {
                for (p = 0; p < 4; ++p) {
                    row[2][p] = 0.0;
                    for (q = 0; q < 4; ++q) {
                        row[2][p] += c[4 * p + q] * ddp2[q];
                    }
                }
            }
            if (mask & VDYN_PART_VALUE) o->value = vdyn_dot4(p1, row[0]);
            if (mask & VDYN_PART_D0) o->d[0] = vdyn_dot4(dp1, row[0]) * scale1;
            if (mask & VDYN_PART_DD00) o->dd[0][0] = vdyn_dot4(ddp1, row[0]) * scale1 * scale1;
            if (mask & VDYN_PART_D1) o->d[1] = vdyn_dot4(p1, row[1]) * scale2;
            if (mask & (VDYN_PART_DD01 | VDYN_PART_DD10)) {
                double d12 = vdyn_dot4(dp1, row[1]) * scale1 * scale2;
                if (mask & VDYN_PART_DD01) o->dd[0][1] = d12;
                if (mask & VDYN_PART_DD10) o->dd[1][0] = d12;
            }
            if (mask & VDYN_PART_DD11) o->dd[1][1] = vdyn_dot4(p1, row[2]) * scale2 * scale2;
        }
        return at1.outside != 0 || at2.outside != 0;
    }
    /* not a table of 1 or 2 variables: NaN in the parts asked for, not outside */
    for (k = 0; k < t->noutputs; ++k) {
        vdyn_table_value nan;
        vdyn_table_value *o = out + k;
        unsigned mask = parts[k];
        vdyn_table_nan(&nan);
        if (mask & VDYN_PART_VALUE) o->value = nan.value;
        if (mask & VDYN_PART_D0) o->d[0] = nan.d[0];
        if (mask & VDYN_PART_D1) o->d[1] = nan.d[1];
        if (mask & VDYN_PART_DD00) o->dd[0][0] = nan.dd[0][0];
        if (mask & VDYN_PART_DD01) o->dd[0][1] = nan.dd[0][1];
        if (mask & VDYN_PART_DD10) o->dd[1][0] = nan.dd[1][0];
        if (mask & VDYN_PART_DD11) o->dd[1][1] = nan.dd[1][1];
    }
    return 0;
}
