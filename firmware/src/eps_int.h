/*
 * eps_int.h - the integer helpers that the loop (eps_loop.c) and the XCP slave (eps_xcp.c,
 * eps_xcp_daq.c) share, private to firmware/src: counters that saturate, and the comparison of
 * times of the modular µs clock.
 */
#ifndef EPS_INT_H
#define EPS_INT_H

#include <stdbool.h>
#include <stdint.h>

/* A modular clock difference at or above this is a clock that ran backwards (or a distance
 * too long to tell ahead from behind: docs/protocol.md, note 18b). */
#define EPS_CLOCK_BACKWARDS 0x80000000u

/* *counter += n, stopping at UINT32_MAX: the counters are "since start, saturating" (protocol
 * v1), they never wrap to 0. */
static inline void eps_count_add(uint32_t *counter, uint32_t n)
{
    if (n > (UINT32_MAX - *counter)) {
        *counter = UINT32_MAX;
    } else {
        *counter += n;
    }
}

/* true when the modular time now is at or after t (their distance below 2^31 µs). */
static inline bool eps_time_is_reached(uint32_t now, uint32_t t)
{
    return (uint32_t)(now - t) < EPS_CLOCK_BACKWARDS;
}

#endif /* EPS_INT_H */
