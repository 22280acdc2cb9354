/* Unit tests of the lookup-table engine (sat_lut.c): table checks, interpolation of both
 * layouts at every edge, rounding, clamping, and the slip mapping of sat_lut_model_t.
 * Expected values are worked out by hand from the formulas in sat/sat_lut.h. */
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "sat/sat.h" /* sat_tire_init, the built-in sets */
#include "sat/sat_lut.h"

/* uniform, 3 breakpoints: y = 0, 100, -101 */
static const int32_t u_y[3] = {0, 100, -101};
static const sat_lut_t uni = {.kind = SAT_LUT_UNIFORM,
                              .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                              .n = 3u,
                              .x_step = 1000u,
                              .x_end = 2000u,
                              .y = u_y};

/* non-uniform: x = 0, 10, 30; y = 0, 100, -100; slopes 10 and -10 y per x in 2^-1 units */
static const int32_t n_y[3] = {0, 100, -100};
static const uint32_t n_x[3] = {0u, 10u, 30u};
static const int32_t n_slope[2] = {20, -20};
static const sat_lut_t non = {.kind = SAT_LUT_NONUNIFORM,
                              .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                              .slope_shift = 1u,
                              .n = 3u,
                              .x_end = 30u,
                              .y = n_y,
                              .x = n_x,
                              .slope = n_slope};

static void test_uniform_interpolation(void **state)
{
    (void)state;
    assert_int_equal(sat_lut_check(&uni), SAT_OK);
    assert_int_equal(sat_lut_at(&uni, 0u), 0);
    assert_int_equal(sat_lut_at(&uni, 0x8000u), 50);    /* half a step */
    assert_int_equal(sat_lut_at(&uni, 0xFFFFu), 100);   /* 99.998 -> 100 */
    assert_int_equal(sat_lut_at(&uni, 0x10000u), 100);  /* breakpoint 1 */
    assert_int_equal(sat_lut_at(&uni, 0x18000u), -1);   /* 100 - 100.5 = -0.5 -> -1 (away) */
    assert_int_equal(sat_lut_at(&uni, 0x14000u), 50);   /* 100 - 201/4 = 49.75 -> 50 */
    assert_int_equal(sat_lut_at(&uni, 0x1C000u), -51);  /* 100 - 150.75 = -50.75 -> -51 */
    assert_int_equal(sat_lut_at(&uni, 0x1FFFFu), -101); /* -100.997 -> -101 */
    assert_int_equal(sat_lut_at(&uni, 0x20000u), -101); /* the last breakpoint */
    assert_int_equal(sat_lut_at(&uni, 0x20001u), -101); /* beyond: clamped */
    assert_int_equal(sat_lut_at(&uni, UINT32_MAX), -101);
    assert_int_equal(sat_lut_at(NULL, 5u), 0);
}

static void test_nonuniform_search(void **state)
{
    (void)state;
    assert_int_equal(sat_lut_check(&non), SAT_OK);
    const uint32_t c[] = {0u, 1u, 5u, 9u, 10u, 11u, 20u, 29u, 30u, 31u, UINT32_MAX};
    const int32_t want[] = {0, 10, 50, 90, 100, 90, 0, -90, -100, -100, -100};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        assert_int_equal(sat_lut_at(&non, c[i]), want[i]);
    }
    /* rounding of the slope term, half away from zero: slope 3 (1.5 per x) */
    static const int32_t y2[2] = {0, -3};
    static const uint32_t x2[2] = {0u, 2u};
    static const int32_t s2[1] = {-3};
    const sat_lut_t half = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 1u,
                            .n = 2u,
                            .x_end = 2u,
                            .y = y2,
                            .x = x2,
                            .slope = s2};
    assert_int_equal(sat_lut_at(&half, 1u), -2); /* -1.5 -> -2 */
}

/* The evaluation saturates its int32 result; sat_lut_check() refuses these tables, whose
 * slopes leave their points by far (sat_lut_at() is still defined for every c). */
static void test_nonuniform_saturates(void **state)
{
    (void)state;
    /* a slope that overshoots: y[0] = 2^30, slope 2^31 - 1 per x (shift 1), dx up to 2^31 */
    static const int32_t y[2] = {1 << 30, 1 << 30};
    static const uint32_t x[2] = {0u, 0x80000000u};
    static const int32_t s[1] = {INT32_MAX};
    const sat_lut_t over = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 1u,
                            .n = 2u,
                            .x_end = 0x80000000u,
                            .y = y,
                            .x = x,
                            .slope = s};
    assert_int_equal(sat_lut_check(&over), SAT_ERR_ARG_RANGE);
    assert_int_equal(sat_lut_at(&over, 0x7FFFFFFFu), INT32_MAX);
    static const int32_t sn[1] = {INT32_MIN};
    const sat_lut_t under = {.kind = SAT_LUT_NONUNIFORM,
                             .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                             .slope_shift = 1u,
                             .n = 2u,
                             .x_end = 0x80000000u,
                             .y = y,
                             .x = x,
                             .slope = sn};
    assert_int_equal(sat_lut_check(&under), SAT_ERR_ARG_RANGE);
    assert_int_equal(sat_lut_at(&under, 0x7FFFFFFFu), INT32_MIN);
    /* further below INT32_MIN (2^31 - 2^61 + 2^31): saturated as well, not wrapped */
    assert_int_equal(sat_lut_at(&under, 0x7FFFFFFEu), INT32_MIN);
    assert_int_equal(sat_lut_at(&over, 0x7FFFFFFEu), INT32_MAX);
}

/* non-uniform with a bucket index: x = 0, 10, 30, 33, 60; buckets of 2^4 x units (the widest
 * with at most one interior breakpoint past each bucket's segment start): lo = 0, 16, 32 lie in
 * segments 0, 1, 2; n_buckets = (33 >> 4) + 1 = 3 */
static const int32_t b_y[5] = {0, 100, -100, -70, 200};
static const uint32_t b_x[5] = {0u, 10u, 30u, 33u, 60u};
static const int32_t b_slope[4] = {20, -20, 20, 20}; /* 10, -10, 10, 10 y per x, shift 1 */
static const uint8_t b_bucket[3] = {0u, 1u, 2u};
static const sat_lut_t bkt = {.kind = SAT_LUT_NONUNIFORM,
                              .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                              .slope_shift = 1u,
                              .n = 5u,
                              .x_end = 60u,
                              .y = b_y,
                              .x = b_x,
                              .slope = b_slope,
                              .bucket = b_bucket,
                              .n_buckets = 3u,
                              .bucket_shift = 4u};

static void test_nonuniform_bucket_index(void **state)
{
    (void)state;
    assert_int_equal(sat_lut_check(&bkt), SAT_OK);
    sat_lut_t bin = bkt; /* the same table searched by bisection */
    bin.bucket = NULL;
    bin.n_buckets = 0u;
    bin.bucket_shift = 0u;
    assert_int_equal(sat_lut_check(&bin), SAT_OK);
    for (uint32_t c = 0u; c <= 70u; c++) { /* every coordinate, the end and beyond */
        assert_int_equal(sat_lut_at(&bkt, c), sat_lut_at(&bin, c));
    }
    assert_int_equal(sat_lut_at(&bkt, 15u), 50);  /* bucket 0, one step to segment 1 */
    assert_int_equal(sat_lut_at(&bkt, 31u), -90); /* bucket 1, one step to segment 2 */
    assert_int_equal(sat_lut_at(&bkt, 32u), -80); /* bucket 2 = the last: segment 2 */
    assert_int_equal(sat_lut_at(&bkt, 59u), 190); /* past the last bucket: clamped to it */
    assert_int_equal(sat_lut_at(&bkt, 60u), 200);
    assert_int_equal(sat_lut_at(&bkt, UINT32_MAX), 200);
    /* narrower buckets are valid too: 2^2, lo = 0, 4, .., 32 -> segments 0 0 0 1 1 1 1 1 2 */
    static const uint8_t b4[9] = {0u, 0u, 0u, 1u, 1u, 1u, 1u, 1u, 2u};
    sat_lut_t narrow = bkt;
    narrow.bucket = b4;
    narrow.n_buckets = 9u;
    narrow.bucket_shift = 2u;
    assert_int_equal(sat_lut_check(&narrow), SAT_OK);
    for (uint32_t c = 0u; c <= 70u; c++) {
        assert_int_equal(sat_lut_at(&narrow, c), sat_lut_at(&bin, c));
    }
    /* the smallest table: one segment, one bucket */
    static const uint8_t b1[1] = {0u};
    static const int32_t s2[1] = {-3};
    static const int32_t y2[2] = {0, -3};
    static const uint32_t x2[2] = {0u, 2u};
    const sat_lut_t one = {.kind = SAT_LUT_NONUNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .slope_shift = 1u,
                           .n = 2u,
                           .x_end = 2u,
                           .y = y2,
                           .x = x2,
                           .slope = s2,
                           .bucket = b1,
                           .n_buckets = 1u,
                           .bucket_shift = 31u};
    assert_int_equal(sat_lut_check(&one), SAT_OK);
    assert_int_equal(sat_lut_at(&one, 1u), -2);
    assert_int_equal(sat_lut_at(&one, 2u), -3);
}

/* At a breakpoint the value is the table's y there, also where the slope of the segment that
 * ends at it is rounded: x = 0, 3, 9, y = 0, 100, 0, slopes round(2 * 100 / 3) = 67 and
 * round(-2 * 100 / 6) = -33 (shift 1). The segment that ends at x = 3 would give
 * round(67 * 3 / 2) = 101 there; the breakpoint belongs to the segment that starts at it. */
static void test_breakpoint_of_a_rounded_slope(void **state)
{
    (void)state;
    static const int32_t y[3] = {0, 100, 0};
    static const uint32_t x[3] = {0u, 3u, 9u};
    static const int32_t slope[2] = {67, -33};
    static const uint8_t bucket[1] = {0u};
    sat_lut_t t = {.kind = SAT_LUT_NONUNIFORM,
                   .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                   .slope_shift = 1u,
                   .n = 3u,
                   .x_end = 9u,
                   .y = y,
                   .x = x,
                   .slope = slope};
    for (int k = 0; k < 2; k++) { /* by bisection, then with a bucket index of one bucket */
        assert_int_equal(sat_lut_check(&t), SAT_OK);
        assert_int_equal(sat_lut_at(&t, 2u), 67); /* 134 / 2 */
        assert_int_equal(sat_lut_at(&t, 3u), 100);
        assert_int_equal(sat_lut_at(&t, 4u), 83); /* 100 + round(-16.5): the term away from 0 */
        assert_int_equal(sat_lut_at(&t, 9u), 0);
        t.bucket = bucket;
        t.n_buckets = 1u;
        t.bucket_shift = 2u;
    }
    /* the same through a model (slip = x in mdeg, 1 mN·m per y) */
    sat_lut_model_t m;
    const sat_ratio_t one = {1u, 1u};
    const sat_ratio_t end = {9u, 1u};
    assert_int_equal(sat_lut_model_init(&m, &t, one, end, one), SAT_OK);
    assert_int_equal(sat_lut_model_eval(&m, 3).torque_mNm, 100);
    assert_int_equal(sat_lut_model_eval(&m, -3).torque_mNm, -100);
    assert_int_equal(sat_lut_model_eval(&m, 2).torque_mNm, 67);
}

/* The limits of sat_lut_check, each accepted at its edge and refused past it (sat/sat_lut.h). */
static int32_t big_y[SAT_LUT_N_MAX + 1u];
static uint32_t big_x[SAT_LUT_BUCKET_N_MAX + 1u];
static int32_t big_slope[SAT_LUT_BUCKET_N_MAX];
static uint8_t big_bucket[SAT_LUT_BUCKET_N_MAX];

static void test_check_limits_at_their_edges(void **state)
{
    (void)state;
    /* n = SAT_LUT_N_MAX points, uniform */
    sat_lut_t u = {.kind = SAT_LUT_UNIFORM,
                   .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                   .n = (uint16_t)SAT_LUT_N_MAX,
                   .x_step = 1u,
                   .x_end = SAT_LUT_N_MAX - 1u,
                   .y = big_y};
    assert_int_equal(sat_lut_check(&u), SAT_OK);
    /* every y is range-checked, the first one too, and none past the n-th */
    static const int32_t y_first_over[3] = {SAT_LUT_Y_ABS_MAX + 1, 0, 0};
    static const int32_t y_past_n[3] = {0, SAT_LUT_Y_ABS_MAX, INT32_MAX};
    u.n = 2u;
    u.x_end = 1u;
    u.y = y_first_over;
    assert_int_equal(sat_lut_check(&u), SAT_ERR_ARG_RANGE);
    u.y = y_past_n;
    assert_int_equal(sat_lut_check(&u), SAT_OK);
    assert_int_equal(sat_lut_at(&u, 0x10000u), SAT_LUT_Y_ABS_MAX);
    /* beyond a uniform table's last breakpoint: its value, nothing read past it */
    static const int32_t y4[4] = {0, 100, -101, 5000};
    const sat_lut_t u3 = {.kind = SAT_LUT_UNIFORM,
                          .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                          .n = 3u,
                          .x_step = 1000u,
                          .x_end = 2000u,
                          .y = y4};
    assert_int_equal(sat_lut_at(&u3, 0x2FFFFu), -101);
    assert_int_equal(sat_lut_at(&u3, 0x28000u), -101);

    /* non-uniform with a bucket index: n = SAT_LUT_BUCKET_N_MAX (x = i, one bucket per unit) */
    for (uint32_t i = 0; i <= SAT_LUT_BUCKET_N_MAX; i++) {
        big_x[i] = i;
    }
    for (uint32_t b = 0; b + 1u < SAT_LUT_BUCKET_N_MAX; b++) {
        big_bucket[b] = (uint8_t)b;
    }
    sat_lut_t nb = {.kind = SAT_LUT_NONUNIFORM,
                    .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                    .slope_shift = 1u,
                    .n = (uint16_t)SAT_LUT_BUCKET_N_MAX,
                    .x_end = SAT_LUT_BUCKET_N_MAX - 1u,
                    .y = big_y,
                    .x = big_x,
                    .slope = big_slope,
                    .bucket = big_bucket,
                    .n_buckets = (uint16_t)(SAT_LUT_BUCKET_N_MAX - 1u),
                    .bucket_shift = 0u};
    assert_int_equal(sat_lut_check(&nb), SAT_OK);
    nb.n = (uint16_t)(SAT_LUT_BUCKET_N_MAX + 1u); /* one more point: no bucket index allowed */
    nb.x_end = SAT_LUT_BUCKET_N_MAX;
    nb.n_buckets = (uint16_t)SAT_LUT_BUCKET_N_MAX;
    big_bucket[SAT_LUT_BUCKET_N_MAX - 1u] = (uint8_t)(SAT_LUT_BUCKET_N_MAX - 1u);
    assert_int_equal(sat_lut_check(&nb), SAT_ERR_ARG_RANGE);

    /* slope_shift 1..62 */
    static const int32_t y2[2] = {0, 10};
    static const uint32_t x2[2] = {0u, 2u};
    static const int32_t s2[1] = {5};
    sat_lut_t t = {.kind = SAT_LUT_NONUNIFORM,
                   .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                   .slope_shift = 62u,
                   .n = 2u,
                   .x_end = 2u,
                   .y = y2,
                   .x = x2,
                   .slope = s2};
    assert_int_equal(sat_lut_check(&t), SAT_OK);
    t.slope_shift = 63u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    /* a bucket shift of 32 is refused (a shift of a 32-bit x by 32) */
    static const uint8_t one_bucket[1] = {0u};
    t.slope_shift = 1u;
    t.bucket = one_bucket;
    t.n_buckets = 1u;
    t.bucket_shift = 31u;
    assert_int_equal(sat_lut_check(&t), SAT_OK);
    t.bucket_shift = 32u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    /* a kind that is neither layout */
    t.bucket = NULL;
    t.n_buckets = 0u;
    t.bucket_shift = 0u;
    t.kind = 2u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    /* x strictly increasing from x[0] = 0: the first pair too */
    static const int32_t y3[3] = {0, 10, 20};
    static const uint32_t x3[3] = {0u, 0u, 5u};
    static const int32_t s3[2] = {0, 4};
    const sat_lut_t flat = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 1u,
                            .n = 3u,
                            .x_end = 5u,
                            .y = y3,
                            .x = x3,
                            .slope = s3};
    assert_int_equal(sat_lut_check(&flat), SAT_ERR_ARG_RANGE);
}

/* Bucket indexes whose buckets start at a breakpoint (x = 0, 10, 20, buckets of 2: the bucket
 * of lo = 10 is segment 1, the last segment) and whose last bucket ends at x_end before its
 * nominal end (x = 0, 10, 12, buckets of 8: the last one is [8, 12)): valid. */
static void test_bucket_index_edges(void **state)
{
    (void)state;
    static const int32_t y[3] = {0, 100, 0};
    static const uint32_t x[3] = {0u, 10u, 20u};
    static const int32_t slope[2] = {20, -20};
    static const uint8_t bucket[6] = {0u, 0u, 0u, 0u, 0u, 1u};
    const sat_lut_t t = {.kind = SAT_LUT_NONUNIFORM,
                         .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                         .slope_shift = 1u,
                         .n = 3u,
                         .x_end = 20u,
                         .y = y,
                         .x = x,
                         .slope = slope,
                         .bucket = bucket,
                         .n_buckets = 6u,
                         .bucket_shift = 1u};
    assert_int_equal(sat_lut_check(&t), SAT_OK);
    assert_int_equal(sat_lut_at(&t, 10u), 100);
    assert_int_equal(sat_lut_at(&t, 11u), 90);
    static const uint32_t x12[3] = {0u, 10u, 12u};
    static const int32_t slope12[2] = {20, -100};
    static const uint8_t bucket12[2] = {0u, 0u};
    const sat_lut_t t12 = {.kind = SAT_LUT_NONUNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .slope_shift = 1u,
                           .n = 3u,
                           .x_end = 12u,
                           .y = y,
                           .x = x12,
                           .slope = slope12,
                           .bucket = bucket12,
                           .n_buckets = 2u,
                           .bucket_shift = 3u};
    assert_int_equal(sat_lut_check(&t12), SAT_OK);
    assert_int_equal(sat_lut_at(&t12, 11u), 50);
}

/* The evaluation of a model whose table has no short path (a non-uniform table without a
 * bucket index), by the rules of sat/sat_lut.h: torque = round(|y| * mN·m per y), half away
 * from zero, rounded_away when that is above the exact value, saturated beyond INT32_MAX with
 * rounded_away 0, the sign of y times the sign of the slip. */
static void test_long_path_rounding_and_saturation(void **state)
{
    (void)state;
    sat_lut_model_t m;
    const sat_ratio_t one = {1u, 1u};
    const sat_ratio_t end30 = {30u, 1u};
    /* non: y = 10 per x to 100 at 10; 0.05 mN·m per y */
    const sat_ratio_t twentieth = {1u, 20u};
    assert_int_equal(sat_lut_model_init(&m, &non, one, end30, twentieth), SAT_OK);
    sat_torque_t t = sat_lut_model_eval(&m, 1); /* y = 10: 0.5 mN·m -> 1 */
    assert_int_equal(t.torque_mNm, 1);
    assert_int_equal(t.rounded_away, 1);
    t = sat_lut_model_eval(&m, -9); /* y = 90: -4.5 -> -5 */
    assert_int_equal(t.torque_mNm, -5);
    assert_int_equal(t.rounded_away, 1);
    t = sat_lut_model_eval(&m, 10); /* y = 100: 5 exactly */
    assert_int_equal(t.torque_mNm, 5);
    assert_int_equal(t.rounded_away, 0);
    t = sat_lut_model_eval(&m, 13); /* y = 70: 3.5 -> 4 */
    assert_int_equal(t.torque_mNm, 4);
    assert_int_equal(t.rounded_away, 1);

    /* y = 1 everywhere, mN·m per y at the limits of its range */
    static const int32_t y1[2] = {1, 3};
    static const uint32_t x1[2] = {0u, 2u};
    static const int32_t s1[1] = {2}; /* 1 per x, shift 1 */
    const sat_lut_t ones = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 1u,
                            .n = 2u,
                            .x_end = 2u,
                            .y = y1,
                            .x = x1,
                            .slope = s1};
    const sat_ratio_t end2 = {2u, 1u};
    const sat_ratio_t max_y = {0x7FFFFFFFu, 1u}; /* 2^31 - 1 mN·m per y */
    assert_int_equal(sat_lut_model_init(&m, &ones, one, end2, max_y), SAT_OK);
    t = sat_lut_model_eval(&m, 0); /* y(0) = 1: INT32_MAX exactly, not saturated */
    assert_int_equal(t.torque_mNm, INT32_MAX);
    assert_int_equal(t.flags, 0u);
    assert_int_equal(t.rounded_away, 0);
    t = sat_lut_model_eval(&m, -1); /* y = 2: saturated, with the sign of the slip */
    assert_int_equal(t.torque_mNm, -INT32_MAX);
    assert_int_equal(t.flags, SAT_FLAG_SATURATED);
    const sat_ratio_t big_half = {0x7FFFFFFFu, 2u}; /* 2^30 - 1/2 mN·m per y */
    assert_int_equal(sat_lut_model_init(&m, &ones, one, end2, big_half), SAT_OK);
    t = sat_lut_model_eval(&m, 0); /* 2^30 - 0.5 -> 2^30, rounded away */
    assert_int_equal(t.torque_mNm, 1 << 30);
    assert_int_equal(t.rounded_away, 1);
    t = sat_lut_model_eval(&m, 2); /* y = 3: 3 * 2^30 - 1.5, saturated: rounded_away 0 */
    assert_int_equal(t.torque_mNm, INT32_MAX);
    assert_int_equal(t.flags, SAT_FLAG_SATURATED);
    assert_int_equal(t.rounded_away, 0);
    /* 2^31 - 1/2 mN·m per y: the gain 2^31 with shift 0, every y >= 1 saturates */
    const sat_ratio_t near_max = {0xFFFFFFFFu, 2u};
    assert_int_equal(sat_lut_model_init(&m, &ones, one, end2, near_max), SAT_OK);
    t = sat_lut_model_eval(&m, 0);
    assert_int_equal(t.torque_mNm, INT32_MAX);
    assert_int_equal(t.flags, SAT_FLAG_SATURATED);
    assert_int_equal(t.rounded_away, 0);
    t = sat_lut_model_eval(&m, -2);
    assert_int_equal(t.torque_mNm, -INT32_MAX);
    assert_int_equal(t.flags, SAT_FLAG_SATURATED);
    const sat_ratio_t two30 = {1u << 30, 1u};
    assert_int_equal(sat_lut_model_init(&m, &ones, one, end2, two30), SAT_OK);
    t = sat_lut_model_eval(&m, 0); /* slip 0 takes the sign of y */
    assert_int_equal(t.torque_mNm, 1 << 30);
    assert_int_equal(t.rounded_away, 0);
    t = sat_lut_model_eval(&m, 1);
    assert_int_equal(t.torque_mNm, INT32_MAX); /* 2^31: saturated */
    assert_int_equal(t.flags, SAT_FLAG_SATURATED);
}

static void test_bucket_index_rejects(void **state)
{
    (void)state;
    sat_lut_t t = bkt;
    static const uint8_t wide[2] = {0u, 2u}; /* 2^5: bucket 0 holds 10 and 30 -> two steps */
    t.bucket = wide;
    t.n_buckets = 2u;
    t.bucket_shift = 5u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = bkt;
    t.n_buckets = 2u; /* not (x[n-2] >> shift) + 1 */
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = bkt;
    t.n_buckets = 4u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    static const uint8_t off[3] = {0u, 0u, 2u}; /* bucket 1 starts in segment 1, not 0 */
    t = bkt;
    t.bucket = off;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    static const uint8_t past[3] = {0u, 1u, 3u}; /* beyond the segment of its start */
    t.bucket = past;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = bkt;
    t.bucket_shift = 32u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = bkt;
    t.bucket = NULL; /* n_buckets and bucket_shift without an index */
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t.n_buckets = 0u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t.bucket_shift = 0u;
    assert_int_equal(sat_lut_check(&t), SAT_OK);
    sat_lut_t u = uni; /* uniform tables have no index */
    u.bucket = b_bucket;
    assert_int_equal(sat_lut_check(&u), SAT_ERR_ARG_RANGE);
    u = uni;
    u.n_buckets = 1u;
    assert_int_equal(sat_lut_check(&u), SAT_ERR_ARG_RANGE);
    u = uni;
    u.bucket_shift = 1u;
    assert_int_equal(sat_lut_check(&u), SAT_ERR_ARG_RANGE);
    /* more than SAT_LUT_BUCKET_N_MAX entries: a uint8_t segment cannot address them */
    enum { N = SAT_LUT_BUCKET_N_MAX + 1u };
    static int32_t ly[N];
    static uint32_t lx[N];
    static int32_t ls[N - 1u];
    static uint8_t lb[N - 1u];
    for (uint32_t i = 0; i < N; i++) {
        lx[i] = i;
    }
    for (uint32_t i = 0; i + 1u < N; i++) {
        lb[i] = (uint8_t)i; /* wraps at 256: never a valid index of this table */
    }
    sat_lut_t l = {.kind = SAT_LUT_NONUNIFORM,
                   .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                   .slope_shift = 1u,
                   .n = (uint16_t)N,
                   .x_end = N - 1u,
                   .y = ly,
                   .x = lx,
                   .slope = ls,
                   .bucket = lb,
                   .n_buckets = (uint16_t)(N - 1u),
                   .bucket_shift = 0u};
    assert_int_equal(sat_lut_check(&l), SAT_ERR_ARG_RANGE);
    l.bucket = NULL;
    l.n_buckets = 0u;
    assert_int_equal(sat_lut_check(&l), SAT_OK);
}

static void test_check_rejects(void **state)
{
    (void)state;
    sat_lut_t t = uni;
    assert_int_equal(sat_lut_check(NULL), SAT_ERR_NULL);
    t.y = NULL;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_NULL);
    t = uni;
    t.n = 1u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = uni;
    t.n = (uint16_t)(SAT_LUT_N_MAX + 1u);
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = uni;
    t.x_end = 1999u; /* not (n-1) * step */
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = uni;
    t.x_step = 0u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = uni;
    t.x = n_x; /* uniform tables have no breakpoint array */
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = uni;
    t.kind = 2u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = uni;
    t.quantity = 2u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    t = uni;
    t.x_frac_bits = 32u;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    static const int32_t big[3] = {0, (1 << 30) + 1, 0};
    t = uni;
    t.y = big;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);
    static const int32_t small[3] = {0, -(1 << 30) - 1, 0};
    t.y = small;
    assert_int_equal(sat_lut_check(&t), SAT_ERR_ARG_RANGE);

    sat_lut_t n = non;
    n.slope_shift = 0u;
    assert_int_equal(sat_lut_check(&n), SAT_ERR_ARG_RANGE);
    n = non;
    n.slope_shift = 63u;
    assert_int_equal(sat_lut_check(&n), SAT_ERR_ARG_RANGE);
    n = non;
    n.x = NULL;
    assert_int_equal(sat_lut_check(&n), SAT_ERR_ARG_RANGE);
    n = non;
    n.slope = NULL;
    assert_int_equal(sat_lut_check(&n), SAT_ERR_ARG_RANGE);
    n = non;
    n.x_end = 31u;
    assert_int_equal(sat_lut_check(&n), SAT_ERR_ARG_RANGE);
    static const uint32_t not_zero[3] = {1u, 10u, 30u};
    static const uint32_t not_incr[3] = {0u, 30u, 30u};
    n = non;
    n.x = not_zero;
    assert_int_equal(sat_lut_check(&n), SAT_ERR_ARG_RANGE);
    n.x = not_incr;
    assert_int_equal(sat_lut_check(&n), SAT_ERR_ARG_RANGE);
}

static void expect(const sat_lut_model_t *m, int32_t slip, int32_t torque, uint8_t flags)
{
    sat_torque_t t = sat_lut_model_eval(m, slip);
    assert_int_equal(t.torque_mNm, torque);
    assert_int_equal(t.flags, flags);
}

static void test_model_mapping_and_clamp(void **state)
{
    (void)state;
    /* the uniform table as a measured one: slip 0..2000 mdeg, y in mN·m, end = 2000 */
    sat_lut_model_t m;
    const sat_ratio_t one = {1u, 1u};
    const sat_ratio_t end = {2000u, 1u};
    assert_int_equal(sat_lut_model_init(&m, &uni, one, end, one), SAT_OK);
    expect(&m, 0, 0, 0u);
    expect(&m, 500, 50, 0u);
    expect(&m, -500, -50, 0u);
    expect(&m, 1000, 100, 0u);
    expect(&m, 1500, -1, 0u);   /* -0.5 -> -1 */
    expect(&m, -1500, 1, 0u);   /* odd */
    expect(&m, 2000, -101, 0u); /* the end is inside */
    expect(&m, 2001, -101, SAT_FLAG_OUT_OF_RANGE);
    expect(&m, -2001, 101, SAT_FLAG_OUT_OF_RANGE);
    expect(&m, INT32_MAX, -101, SAT_FLAG_OUT_OF_RANGE);
    expect(&m, INT32_MIN, 101, SAT_FLAG_OUT_OF_RANGE);
    /* an end before the table's end: 1500, clamped there */
    const sat_ratio_t mid = {1500u, 1u};
    assert_int_equal(sat_lut_model_init(&m, &uni, one, mid, one), SAT_OK);
    expect(&m, 1500, -1, 0u);
    expect(&m, 1501, -1, SAT_FLAG_OUT_OF_RANGE);
    /* x = slip / 2 (ratio 1/2), y scaled by 3 mN·m */
    const sat_ratio_t halfx = {1u, 2u};
    const sat_ratio_t three = {3u, 1u};
    assert_int_equal(sat_lut_model_init(&m, &uni, halfx, end, three), SAT_OK);
    expect(&m, 2000, 300, 0u);
    expect(&m, 4000, -303, 0u);
    expect(&m, 4001, -303, SAT_FLAG_OUT_OF_RANGE);
    /* saturation: 2^30 * 4 mN·m */
    static const int32_t yb[2] = {0, 1 << 30};
    const sat_lut_t big = {.kind = SAT_LUT_UNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .n = 2u,
                           .x_step = 10u,
                           .x_end = 10u,
                           .y = yb};
    const sat_ratio_t four = {4u, 1u};
    const sat_ratio_t ten = {10u, 1u};
    assert_int_equal(sat_lut_model_init(&m, &big, one, ten, four), SAT_OK);
    expect(&m, 10, INT32_MAX, SAT_FLAG_SATURATED);
    expect(&m, -11, -INT32_MAX, SAT_FLAG_SATURATED | SAT_FLAG_OUT_OF_RANGE);
    /* c = floor(65536 / 10) = 6553 (Q16 steps): 2^30 * 6553 / 65536 * 4 mN·m */
    expect(&m, 1, 429457408, 0u);
}

static void test_model_init_failures(void **state)
{
    (void)state;
    sat_lut_model_t m;
    const sat_ratio_t one = {1u, 1u};
    const sat_ratio_t zero = {0u, 1u};
    const sat_ratio_t no_den = {1u, 0u};
    const sat_ratio_t end = {2000u, 1u};
    const sat_ratio_t too_far = {2002u, 1u}; /* beyond the table's end (1 unit of slack) */
    assert_int_equal(sat_lut_model_init(NULL, &uni, one, end, one), SAT_ERR_NULL);
    memset(&m, 0x5A, sizeof m);
    assert_int_equal(sat_lut_model_init(&m, NULL, one, end, one), SAT_ERR_NULL);
    expect(&m, 0, 0, SAT_FLAG_INVALID);
    sat_lut_t bad = uni;
    bad.n = 0u;
    assert_int_equal(sat_lut_model_init(&m, &bad, one, end, one), SAT_ERR_ARG_RANGE);
    expect(&m, 0, 0, SAT_FLAG_INVALID);
    assert_int_equal(sat_lut_model_init(&m, &uni, zero, end, one), SAT_ERR_ARG_RANGE);
    assert_int_equal(sat_lut_model_init(&m, &uni, no_den, end, one), SAT_ERR_ARG_RANGE);
    assert_int_equal(sat_lut_model_init(&m, &uni, one, zero, one), SAT_ERR_ARG_RANGE);
    assert_int_equal(sat_lut_model_init(&m, &uni, one, no_den, one), SAT_ERR_ARG_RANGE);
    assert_int_equal(sat_lut_model_init(&m, &uni, one, end, zero), SAT_ERR_ARG_RANGE);
    assert_int_equal(sat_lut_model_init(&m, &uni, one, end, no_den), SAT_ERR_ARG_RANGE);
    assert_int_equal(sat_lut_model_init(&m, &uni, one, too_far, one), SAT_ERR_ARG_RANGE);
    const sat_ratio_t huge_y = {1ull << 31, 1u};
    assert_int_equal(sat_lut_model_init(&m, &uni, one, end, huge_y), SAT_ERR_ARG_RANGE);
    expect(&m, 0, 0, SAT_FLAG_INVALID);
    expect(NULL, 0, 0, SAT_FLAG_INVALID);
    /* a slope so steep that only slip 0 is inside: 2001 x per mdeg, end 2000 */
    const sat_ratio_t steep = {2001u, 1u};
    assert_int_equal(sat_lut_model_init(&m, &uni, steep, end, one), SAT_OK);
    expect(&m, 0, 0, 0u);
    expect(&m, 1, -101, SAT_FLAG_OUT_OF_RANGE);
    expect(&m, -1, 101, SAT_FLAG_OUT_OF_RANGE);
}

/* ---------------------------------------------------------------------------------------- */
/* The slopes against the points (sat_lut_check, sat/sat_lut.h): on every segment the value
 * stays within [min(y[i], y[i+1]) - 1, max(y[i], y[i+1]) + 1]. */

/* A measured non-uniform table of up to 9 breakpoints, no bucket index, over arrays owned by
 * the caller. */
typedef struct {
    int32_t y[9];
    uint32_t x[9];
    int32_t slope[8];
    uint8_t bucket[1];
    sat_lut_t lut;
} seg_table_t;

static const sat_lut_t *seg_table(seg_table_t *t, uint16_t n, uint8_t slope_shift)
{
    const sat_lut_t lut = {.kind = SAT_LUT_NONUNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .slope_shift = slope_shift,
                           .n = n,
                           .x_end = t->x[n - 1u],
                           .y = t->y,
                           .x = t->x,
                           .slope = t->slope};
    t->lut = lut;
    return &t->lut;
}

/* The example of a table whose slope contradicts its points: every y = 0, slope[0] =
 * INT32_MAX (2^30 per x unit): the value at x = 99 would be INT32_MAX. Refused by the check,
 * by the model inits and by sat_tire_init. */
static void test_contradicting_slope_is_refused(void **state)
{
    (void)state;
    seg_table_t t = {.y = {0, 0, 0}, .x = {0u, 100u, 200u}, .slope = {INT32_MAX, 0}};
    const sat_lut_t *lut = seg_table(&t, 3u, 1u);
    assert_int_equal(sat_lut_at(lut, 99u), INT32_MAX); /* what an accepted table would give */
    assert_int_equal(sat_lut_check(lut), SAT_ERR_ARG_RANGE);
    sat_lut_model_t m;
    memset(&m, 0x5A, sizeof m);
    assert_int_equal(sat_measured_init(&m, lut), SAT_ERR_ARG_RANGE);
    expect(&m, 50, 0, SAT_FLAG_INVALID);
    const sat_ratio_t one = {1u, 1u};
    const sat_ratio_t end = {200u, 1u};
    assert_int_equal(sat_lut_model_init(&m, lut, one, end, one), SAT_ERR_ARG_RANGE);
    sat_tire_t tire;
    assert_int_equal(sat_tire_init(&tire, &sat_builtin_params[SAT_BUILTIN_VI3], lut),
                     SAT_ERR_ARG_RANGE);
    /* the same table with its slopes of 0 (the ones the points give) */
    t.slope[0] = 0;
    assert_int_equal(sat_measured_init(&m, lut), SAT_OK);
    expect(&m, 99, 0, 0u);
}

/* One segment x = {0, 4}, the value at x = 3 (the last before the breakpoint) y0 +
 * round(slope * 3 / 2^2): accepted at each edge of the band, refused one slope unit past it,
 * rising and falling, and in either segment of a two-segment table. */
static void expect_segment(int32_t y1, int32_t slope, sat_status_t want)
{
    seg_table_t t = {.y = {0, y1}, .x = {0u, 4u}, .slope = {slope}};
    assert_int_equal(sat_lut_check(seg_table(&t, 2u, 2u)), want);
    /* the same segment second, after a flat one: x = {0, 4, 8}, y = {0, 0, y1} */
    seg_table_t u = {.y = {0, 0, y1}, .x = {0u, 4u, 8u}, .slope = {0, slope}};
    assert_int_equal(sat_lut_check(seg_table(&u, 3u, 2u)), want);
    /* and first, before a flat one: x = {0, 4, 8}, y = {0, y1, y1} */
    seg_table_t w = {.y = {0, y1, y1}, .x = {0u, 4u, 8u}, .slope = {slope, 0}};
    assert_int_equal(sat_lut_check(seg_table(&w, 3u, 2u)), want);
}

static void test_slope_band_edges(void **state)
{
    (void)state;
    /* rising 0 -> 10, band [-1, 11] at x = 3: 15 * 3 / 4 = 11.25 -> 11, 16 -> 12;
     * -1 * 3 / 4 = -0.75 -> -1, -2 -> -1.5 -> -2 (half away from zero) */
    expect_segment(10, 15, SAT_OK);
    expect_segment(10, 16, SAT_ERR_ARG_RANGE);
    expect_segment(10, -1, SAT_OK);
    expect_segment(10, -2, SAT_ERR_ARG_RANGE);
    expect_segment(10, 13, SAT_OK); /* 13 * 3 / 4 = 9.75 -> 10: the consistent slope */
    /* falling 0 -> -10, band [-11, 1]: the mirror images */
    expect_segment(-10, -15, SAT_OK);
    expect_segment(-10, -16, SAT_ERR_ARG_RANGE);
    expect_segment(-10, 1, SAT_OK);
    expect_segment(-10, 2, SAT_ERR_ARG_RANGE);
    /* flat 0 -> 0, band [-1, 1]: |slope| * 3 / 4 < 1.5 */
    expect_segment(0, 1, SAT_OK);
    expect_segment(0, -1, SAT_OK);
    expect_segment(0, 2, SAT_ERR_ARG_RANGE);
    expect_segment(0, -2, SAT_ERR_ARG_RANGE);
    /* a segment of one x unit has only its breakpoint: any slope is within its points */
    seg_table_t t = {.y = {0, 0}, .x = {0u, 1u}, .slope = {INT32_MIN}};
    assert_int_equal(sat_lut_check(seg_table(&t, 2u, 1u)), SAT_OK);
    /* the built-in tables pass */
    assert_int_equal(sat_lut_check(&sat_lut_parabola_norm), SAT_OK);
    assert_int_equal(sat_lut_check(&sat_lut_smiley_horne_norm), SAT_OK);
    assert_int_equal(sat_lut_check(&sat_lut_measured_example), SAT_OK);
}

/* The property test's generator: splitmix64, a fixed seed (printed on a failure). */
#define BAND_SEED 0x5A7C0DE5EEDULL
#define BAND_TABLES 1500u

static uint64_t band_state;

static uint64_t band_next(void)
{
    band_state += 0x9E3779B97F4A7C15ULL;
    uint64_t z = band_state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

/* uniform in [0, n) (n >= 1; the small bias of the modulo does not matter here) */
static uint32_t band_below(uint32_t n)
{
    return (uint32_t)(band_next() % n);
}

/* a y value: mostly small, sometimes near +-2^30 */
static int32_t band_y(void)
{
    const uint32_t kind = band_below(4u);
    if (kind == 0u) {
        return (int32_t)band_below(2u * (uint32_t)SAT_LUT_Y_ABS_MAX + 1u) - SAT_LUT_Y_ABS_MAX;
    }
    if (kind == 1u) {
        const int32_t near = SAT_LUT_Y_ABS_MAX - (int32_t)band_below(4u);
        return (band_below(2u) == 0u) ? near : -near;
    }
    return (int32_t)band_below(20001u) - 10000;
}

/* a segment width: mostly a few units, sometimes up to 2^24 */
static uint32_t band_width(void)
{
    const uint32_t kind = band_below(3u);
    if (kind == 0u) {
        return 1u + band_below(8u);
    }
    if (kind == 1u) {
        return 1u + band_below(1000u);
    }
    return 1u + band_below(1u << 24);
}

/* A slope for the segment (y0 -> y1, width dx) at slope_shift ss: one in three near the edge
 * of the band, putting the value at dx - 1 within 2 of min - 1, min, max, max + 1 or the
 * middle and jittered by a few slope units, else the points' own slope (truncated). */
static int32_t band_slope(int32_t y0, int32_t y1, uint32_t dx, uint8_t ss)
{
    const int64_t lo = ((y0 < y1) ? y0 : y1);
    const int64_t hi = ((y0 < y1) ? y1 : y0);
    const int64_t targets[5] = {lo - 1, lo, hi, hi + 1, (lo + hi) / 2};
    const bool edge = (band_below(3u) == 0u);
    int64_t target = y1; /* the points' own slope: y1 at dx */
    int64_t steps = dx;
    if (edge) {
        target = targets[band_below(5u)] + (int64_t)band_below(5u) - 2;
        steps = (dx > 1u) ? (int64_t)dx - 1 : 1;
    }
    /* (target - y0) 2^ss / steps, with |target - y0| < 2^32 and the shift kept below 2^63 */
    const int64_t diff = target - y0;
    const uint64_t mag = (diff < 0) ? (uint64_t)(-diff) : (uint64_t)diff;
    int64_t slope = 0;
    if ((mag << ss) >> ss == mag) {
        slope = (int64_t)((mag << ss) / (uint64_t)steps);
        slope = (diff < 0) ? -slope : slope;
    }
    if (edge) {
        slope += (int64_t)band_below(7u) - 3;
    }
    if (slope > INT32_MAX) {
        slope = INT32_MAX;
    }
    if (slope < INT32_MIN) {
        slope = INT32_MIN;
    }
    return (int32_t)slope;
}

/* the largest slope_shift (<= 62) that keeps (y1 - y0) 2^ss / (dx - 1) below 2^31 */
static uint8_t band_shift_for(int32_t y0, int32_t y1, uint32_t dx)
{
    const int64_t diff = (int64_t)y1 - (int64_t)y0;
    const uint64_t mag = ((diff < 0) ? (uint64_t)(-diff) : (uint64_t)diff) + 2u;
    const uint64_t steps = (dx > 1u) ? (uint64_t)dx - 1u : 1u;
    uint8_t ss = 62u;
    while ((ss > 1u) && ((mag > ((steps << 31) >> ss)) || (((steps << 31) >> ss) == 0u))) {
        ss--;
    }
    return ss;
}

/* The torque of model m at slip d must lie in [lo - 1, hi + 1] with no flag; a failure names
 * the seed and the table. */
static void expect_in_band(const sat_lut_model_t *m, uint32_t table, uint32_t d, int64_t lo,
                           int64_t hi)
{
    const sat_torque_t t = sat_lut_model_eval(m, (int32_t)d);
    const int64_t v = t.torque_mNm;
    if ((v < (lo - 1)) || (v > (hi + 1)) || (t.flags != 0u)) {
        fail_msg("seed 0x%llx table %u: slip %u mdeg gives %d mN·m (flags %u), outside "
                 "[%lld, %lld]",
                 (unsigned long long)BAND_SEED, (unsigned)table, (unsigned)d, (int)t.torque_mNm,
                 (unsigned)t.flags, (long long)(lo - 1), (long long)(hi + 1));
    }
    /* odd symmetry */
    const sat_torque_t neg = sat_lut_model_eval(m, -(int32_t)d);
    assert_int_equal(neg.torque_mNm, -t.torque_mNm);
}

/* Every slip of segment [x0, x1) checked: its ends, a few near each, and random ones. */
static void expect_segment_in_band(const sat_lut_model_t *m, uint32_t table, uint32_t x0,
                                   uint32_t x1, int32_t y0, int32_t y1)
{
    const int64_t lo = (y0 < y1) ? y0 : y1;
    const int64_t hi = (y0 < y1) ? y1 : y0;
    const uint32_t w = x1 - x0;
    for (uint32_t k = 0u; (k < 4u) && (k < w); k++) {
        expect_in_band(m, table, x0 + k, lo, hi);
        expect_in_band(m, table, x1 - 1u - k, lo, hi); /* x1 - 1: the last before x1 */
    }
    for (uint32_t k = 0u; k < 24u; k++) {
        expect_in_band(m, table, x0 + band_below(w), lo, hi);
    }
    expect_in_band(m, table, x0 + (w / 2u), lo, hi);
}

/* The value sat_lut_at gives anywhere on a segment of a non-uniform table is outside its
 * band: at the last coordinate before x[i + 1] or at any of a few others. */
static bool segment_leaves_band(const sat_lut_t *lut, uint32_t i)
{
    const int64_t lo = (lut->y[i] < lut->y[i + 1u]) ? lut->y[i] : lut->y[i + 1u];
    const int64_t hi = (lut->y[i] < lut->y[i + 1u]) ? lut->y[i + 1u] : lut->y[i];
    const uint32_t w = lut->x[i + 1u] - lut->x[i];
    const uint32_t at[4] = {w - 1u, w / 2u, (w > 1u) ? (w - 2u) : 0u, band_below(w)};
    for (uint32_t k = 0u; k < 4u; k++) {
        const int64_t v = sat_lut_at(lut, lut->x[i] + at[k]);
        if ((v < (lo - 1)) || (v > (hi + 1))) {
            return true;
        }
    }
    return false;
}

/* Seeded random tables, uniform (power-of-two steps: an exact slip mapping) and non-uniform
 * (with a bucket index where it has one segment), with slopes near the edge of the band:
 * every table sat_measured_init accepts gives torques within [min - 1, max + 1] of the two
 * breakpoints around every slip checked, and every non-uniform table it refuses has a value
 * outside that band (so both kinds are counted: dropping the check accepts tables whose
 * torques leave the band, and fails the first half). */
static void test_random_tables_stay_within_their_points(void **state)
{
    (void)state;
    band_state = BAND_SEED;
    uint32_t accepted_nonuniform = 0u;
    uint32_t refused = 0u;
    for (uint32_t table = 0u; table < BAND_TABLES; table++) {
        seg_table_t t;
        memset(&t, 0, sizeof t);
        const uint16_t n = (uint16_t)(2u + band_below(8u));
        const bool uniform = (band_below(4u) == 0u);
        const uint32_t step = 1u << band_below(15u);
        t.y[0] = 0;
        t.x[0] = 0u;
        for (uint32_t i = 1u; i < n; i++) {
            t.y[i] = band_y();
            t.x[i] = t.x[i - 1u] + (uniform ? step : band_width());
        }
        const sat_lut_t *lut;
        sat_lut_t u;
        if (uniform) {
            const sat_lut_t ul = {.kind = SAT_LUT_UNIFORM,
                                  .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                                  .n = n,
                                  .x_step = step,
                                  .x_end = t.x[n - 1u],
                                  .y = t.y};
            u = ul;
            lut = &u;
        } else {
            /* one slope_shift for the table: the smallest any segment needs, less 0..3 */
            uint8_t ss = 62u;
            for (uint32_t i = 0u; (i + 1u) < n; i++) {
                const uint8_t s = band_shift_for(t.y[i], t.y[i + 1u], t.x[i + 1u] - t.x[i]);
                ss = (s < ss) ? s : ss;
            }
            const uint32_t less = band_below(4u);
            ss = (ss > (uint8_t)(less + 1u)) ? (uint8_t)(ss - less) : 1u;
            for (uint32_t i = 0u; (i + 1u) < n; i++) {
                t.slope[i] = band_slope(t.y[i], t.y[i + 1u], t.x[i + 1u] - t.x[i], ss);
            }
            lut = seg_table(&t, n, ss);
            if ((n == 2u) && (band_below(2u) == 0u)) {
                t.lut.bucket = t.bucket; /* bucket[0] = 0: the short path where it applies */
                t.lut.n_buckets = 1u;
                t.lut.bucket_shift = (uint8_t)band_below(32u);
            }
        }
        sat_lut_model_t m;
        const sat_status_t st = sat_measured_init(&m, lut);
        if (st == SAT_OK) {
            accepted_nonuniform += uniform ? 0u : 1u;
            for (uint32_t i = 0u; (i + 1u) < n; i++) {
                expect_segment_in_band(&m, table, t.x[i], t.x[i + 1u], t.y[i], t.y[i + 1u]);
            }
            expect_in_band(&m, table, t.x[n - 1u], t.y[n - 1u], t.y[n - 1u]);
        } else {
            if (uniform) {
                fail_msg("seed 0x%llx table %u: a uniform table refused",
                         (unsigned long long)BAND_SEED, (unsigned)table);
            }
            assert_int_equal(st, SAT_ERR_ARG_RANGE);
            refused++;
            bool leaves = false;
            for (uint32_t i = 0u; (i + 1u) < n; i++) {
                leaves = leaves || segment_leaves_band(lut, i);
            }
            if (!leaves) {
                fail_msg("seed 0x%llx table %u: refused, but within its points",
                         (unsigned long long)BAND_SEED, (unsigned)table);
            }
        }
    }
    /* both sides of the edge are exercised */
    assert_true(accepted_nonuniform >= (BAND_TABLES / 8u));
    assert_true(refused >= (BAND_TABLES / 8u));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_uniform_interpolation),
        cmocka_unit_test(test_nonuniform_search),
        cmocka_unit_test(test_nonuniform_saturates),
        cmocka_unit_test(test_nonuniform_bucket_index),
        cmocka_unit_test(test_breakpoint_of_a_rounded_slope),
        cmocka_unit_test(test_check_limits_at_their_edges),
        cmocka_unit_test(test_bucket_index_edges),
        cmocka_unit_test(test_long_path_rounding_and_saturation),
        cmocka_unit_test(test_bucket_index_rejects),
        cmocka_unit_test(test_check_rejects),
        cmocka_unit_test(test_model_mapping_and_clamp),
        cmocka_unit_test(test_model_init_failures),
        cmocka_unit_test(test_contradicting_slope_is_refused),
        cmocka_unit_test(test_slope_band_edges),
        cmocka_unit_test(test_random_tables_stay_within_their_points),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
