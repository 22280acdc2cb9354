/* sat_one_segment.h - a non-uniform table of one segment for the unit tests: x = {0, x_end},
 * y = {y0, y1} and slope[0] as given (2^-slope_shift y per x unit, taken as it is: a test may
 * make it inconsistent), with a bucket index of one entry (indexed, bucket_shift) or none. */
#ifndef SAT_ONE_SEGMENT_H
#define SAT_ONE_SEGMENT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sat/sat_lut.h"

typedef struct {
    uint8_t quantity; /* SAT_LUT_QTY_* */
    uint8_t x_frac_bits;
    uint8_t slope_shift;
    uint32_t x_end;
    int32_t y0;
    int32_t y1;
    int32_t slope;
    bool indexed; /* a bucket index of one entry, bucket[0] = 0 */
    uint8_t bucket_shift;
} sat_one_segment_spec_t;

/* the table and the arrays it points to: keep it alive as long as the table is used */
typedef struct {
    int32_t y[2];
    uint32_t x[2];
    int32_t slope[1];
    uint8_t bucket[1];
    sat_lut_t lut;
} sat_one_segment_t;

static inline const sat_lut_t *sat_one_segment(sat_one_segment_t *s, sat_one_segment_spec_t spec)
{
    s->y[0] = spec.y0;
    s->y[1] = spec.y1;
    s->x[0] = 0u;
    s->x[1] = spec.x_end;
    s->slope[0] = spec.slope;
    s->bucket[0] = 0u;
    const sat_lut_t lut = {.kind = SAT_LUT_NONUNIFORM,
                           .quantity = spec.quantity,
                           .x_frac_bits = spec.x_frac_bits,
                           .slope_shift = spec.slope_shift,
                           .n = 2u,
                           .x_end = spec.x_end,
                           .y = s->y,
                           .x = s->x,
                           .slope = s->slope,
                           .bucket = spec.indexed ? s->bucket : NULL,
                           .n_buckets = spec.indexed ? 1u : 0u,
                           .bucket_shift = spec.indexed ? spec.bucket_shift : 0u};
    s->lut = lut;
    return &s->lut;
}

#endif
