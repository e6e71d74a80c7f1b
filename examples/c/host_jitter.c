/* How real-time is this host? The loop of truck_hil without the model: the same fixed 1 ms
 * period on CLOCK_MONOTONIC deadlines (clock_nanosleep, or a busy loop with --busy), and in
 * each period a spin of --spin-us microseconds that does nothing but read the clock. It
 * prints
 *   - the wake-up latency: how late after its deadline each period starts (what cyclictest
 *     measures), mean, 99th percentile and maximum;
 *   - the largest gap between two consecutive clock reads inside the spins, and how many gaps
 *     exceeded 50 us and 1 ms: time the CPU was taken from this thread (interrupts, other
 *     threads, on a virtual machine the hypervisor running other guests on the same core).
 * Any step time truck_hil reports includes such gaps, so its maximum cannot be smaller than
 * this program's maximum gap on the same host. Run both the same way (e.g. chrt -f 90
 * taskset -c 1) to compare.
 *
 *   host_jitter [--seconds S] [--spin-us US] [--busy]
 */
#define _POSIX_C_SOURCE 200112L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fixed_period.h"

int main(int argc, char **argv)
{
    double duration = 10.0, spin_us = 20.0, sum = 0.0, max_gap = 0.0;
    long n, periods, gaps_over_50us = 0, gaps_over_1ms = 0;
    const long period_ns = 1000000L; /* 1 ms, as truck_hil */
    int busy = 0, a;
    double *latency_us;
    struct timespec deadline;

    for (a = 1; a < argc; ++a) {
        if (strcmp(argv[a], "--seconds") == 0 && a + 1 < argc) {
            duration = atof(argv[++a]);
        } else if (strcmp(argv[a], "--spin-us") == 0 && a + 1 < argc) {
            spin_us = atof(argv[++a]);
        } else if (strcmp(argv[a], "--busy") == 0) {
            busy = 1;
        } else {
            fprintf(stderr, "usage: %s [--seconds S] [--spin-us US] [--busy]\n", argv[0]);
            return 2;
        }
    }
    periods = (long)(duration * 1e9 / (double)period_ns + 0.5);
    latency_us = malloc(sizeof(double) * (size_t)(periods > 0 ? periods : 1));
    if (latency_us == NULL) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }

    clock_gettime(CLOCK_MONOTONIC, &deadline);
    for (n = 0; n < periods; ++n) {
        struct timespec start, previous, now;
        add_nanoseconds(&deadline, period_ns);
        wait_for_deadline(&deadline, busy);
        clock_gettime(CLOCK_MONOTONIC, &start);
        latency_us[n] = 1e6 * seconds_between(&deadline, &start);
        /* the "step": a spin that only reads the clock; every long gap is stolen time */
        previous = start;
        do {
            double gap;
            clock_gettime(CLOCK_MONOTONIC, &now);
            gap = seconds_between(&previous, &now);
            if (gap > max_gap) {
                max_gap = gap;
            }
            gaps_over_50us += gap > 50e-6;
            gaps_over_1ms += gap > 1e-3;
            previous = now;
        } while (1e6 * seconds_between(&start, &now) < spin_us);
    }

    for (n = 0; n < periods; ++n) {
        sum += latency_us[n];
    }
    qsort(latency_us, (size_t)periods, sizeof(double), compare_doubles);
    if (periods > 0) {
        const long p99 = (long)(0.99 * (double)(periods - 1) + 0.5);
        printf("host_jitter: %ld periods of 1 ms (%s), %.0f us spin each: wake-up latency mean "
               "%.2f us, 99th percentile %.2f us, max %.2f us; largest gap in the spins %.2f us; "
               "gaps over 50 us %ld, over 1 ms %ld\n",
               periods, busy ? "busy wait" : "clock_nanosleep", spin_us, sum / (double)periods,
               latency_us[p99], latency_us[periods - 1], 1e6 * max_gap, gaps_over_50us,
               gaps_over_1ms);
    }
    free(latency_us);
    return 0;
}
