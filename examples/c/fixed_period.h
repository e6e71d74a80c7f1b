/* The fixed-period loop shared by truck_hil (main.c) and host_jitter.c: absolute deadlines on
 * CLOCK_MONOTONIC, waited for by clock_nanosleep or by a busy loop, and the sorting used for
 * the percentiles. Needs _POSIX_C_SOURCE >= 200112L before the first #include. */
#ifndef VDYN_EXAMPLE_FIXED_PERIOD_H
#define VDYN_EXAMPLE_FIXED_PERIOD_H

#include <time.h>

static double seconds_between(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + 1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}

static void add_nanoseconds(struct timespec *t, long ns)
{
    t->tv_nsec += ns;
    while (t->tv_nsec >= 1000000000L) {
        t->tv_nsec -= 1000000000L;
        t->tv_sec += 1;
    }
}

/* Returns at `deadline` (not before): sleeping, or spinning on the clock when `busy`. */
static void wait_for_deadline(const struct timespec *deadline, int busy)
{
    if (busy) {
        struct timespec now;
        do {
            clock_gettime(CLOCK_MONOTONIC, &now);
        } while (seconds_between(&now, deadline) > 0.0);
    } else {
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, deadline, NULL) != 0) {
            /* interrupted by a signal: wait again for the same deadline */
        }
    }
}

/* qsort order of doubles, ascending. */
static int compare_doubles(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif
