/*
 * eps_test_tables.h - measured tables for the tests and benchmarks of table loading over XCP:
 * a non-uniform slip/torque table with a bucket index built from its points, and a table's
 * bytes in the layout of the XCP slave's table load area (docs/xcp.md, "Address map"), whose
 * offsets are written out here by hand from the document.
 */
#ifndef EPS_TEST_TABLES_H
#define EPS_TEST_TABLES_H

#include <stdint.h>
#include <string.h>

#include "sat/sat_lut.h"

/* the table load area: header (kind +0, slope_shift +1, bucket_shift +2, n +4, n_buckets +6,
 * x_step +8, x_end +12), x[64] at +32, y[64] at +288, slope[64] at +544, bucket[64] at +800 */
#define TL_POINTS 64u
#define TL_BUCKETS 64u
#define TL_X 32u
#define TL_Y 288u
#define TL_SLOPE 544u
#define TL_BUCKET 800u
#define TL_SIZE 864u

static void tl_put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

/*
 * t := the non-uniform slip/torque table of the n points (x[i] mdeg, y[i] mN·m; x[0] = 0,
 * increasing, y[0] = 0), slopes in 2^-16 mN·m per mdeg (truncated: the table's own values),
 * and a bucket index of 2^bucket_shift mdeg wide buckets (each narrower than every segment):
 * bucket[b] = the segment holding b << bucket_shift, (x[n-2] >> bucket_shift) + 1 of them.
 */
static void tl_nonuniform(sat_lut_t *t, const uint32_t *x, const int32_t *y, int32_t *slope,
                          uint8_t *bucket, uint32_t n, uint8_t bucket_shift)
{
    for (uint32_t i = 0u; (i + 1u) < n; i++) {
        slope[i] = (int32_t)(((int64_t)(y[i + 1u] - y[i]) * 65536) / (int64_t)(x[i + 1u] - x[i]));
    }
    const uint32_t n_buckets = (x[n - 2u] >> bucket_shift) + 1u;
    for (uint32_t b = 0u; b < n_buckets; b++) {
        uint8_t seg = 0u;
        while (((seg + 2u) < n) && (x[seg + 1u] <= (b << bucket_shift))) {
            seg++;
        }
        bucket[b] = seg;
    }
    (void)memset(t, 0, sizeof *t);
    t->kind = SAT_LUT_NONUNIFORM;
    t->quantity = SAT_LUT_QTY_SLIP_TORQUE;
    t->slope_shift = 16u;
    t->n = (uint16_t)n;
    t->x_end = x[n - 1u];
    t->y = y;
    t->x = x;
    t->slope = slope;
    t->bucket = bucket;
    t->n_buckets = (uint16_t)n_buckets;
    t->bucket_shift = bucket_shift;
}

/* img := t in the layout of the table load area (n <= TL_POINTS, n_buckets <= TL_BUCKETS) */
static void tl_area_image(const sat_lut_t *t, uint8_t img[TL_SIZE])
{
    (void)memset(img, 0, TL_SIZE);
    img[0] = t->kind;
    img[1] = t->slope_shift;
    img[2] = t->bucket_shift;
    img[4] = (uint8_t)t->n;
    img[5] = (uint8_t)(t->n >> 8);
    img[6] = (uint8_t)t->n_buckets;
    img[7] = (uint8_t)(t->n_buckets >> 8);
    tl_put32(&img[8], t->x_step);
    tl_put32(&img[12], t->x_end);
    for (uint32_t i = 0u; i < t->n; i++) {
        tl_put32(&img[TL_Y + (4u * i)], (uint32_t)t->y[i]);
        if (t->kind == SAT_LUT_NONUNIFORM) {
            tl_put32(&img[TL_X + (4u * i)], t->x[i]);
            if ((i + 1u) < t->n) {
                tl_put32(&img[TL_SLOPE + (4u * i)], (uint32_t)t->slope[i]);
            }
        }
    }
    for (uint32_t b = 0u; b < t->n_buckets; b++) {
        img[TL_BUCKET + b] = t->bucket[b];
    }
}

#endif /* EPS_TEST_TABLES_H */
