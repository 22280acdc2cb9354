/*
 * bench_util.h - what the host benchmarks share: a monotonic clock in ns. Host only; the
 * includer defines _POSIX_C_SOURCE >= 199309L before any system header.
 */
#ifndef BENCH_UTIL_H
#define BENCH_UTIL_H

#include <time.h>

/** CLOCK_MONOTONIC in ns, as a double (fine for differences of runs shorter than days). */
static inline double bench_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

#endif /* BENCH_UTIL_H */
