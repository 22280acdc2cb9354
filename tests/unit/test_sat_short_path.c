/* Unit tests of the short path of sat_lut_model_eval() (lib/src/sat_model.h) and of the
 * rules in sat_lut_model_init() that decide where it applies (fast_end): tables it must not
 * take (a step of 2^31, a segment as wide as 2^slope_shift) and a mapping whose pre-shift
 * would overflow. Every torque is checked against the documented computation of sat/sat_lut.h
 * from the model's public constants (c = min(floor(|slip| in_gain / 2^in_shift), c_end),
 * y = sat_lut_at(c), round(|y| out_gain / 2^out_shift)), whichever path the eval took. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "sat/sat.h"
#include "sat_one_segment.h"

#define Q30 (1 << 30)

/* sat_lut_model_eval() as sat/sat_lut.h documents it */
static sat_torque_t documented(const sat_lut_model_t *m, int32_t slip)
{
    const uint32_t d = (slip < 0) ? (0u - (uint32_t)slip) : (uint32_t)slip;
    sat_torque_t t = {0, 0u, 0u};
    uint32_t c = m->c_end;
    if (d > m->end_mdeg) {
        t.flags = SAT_FLAG_OUT_OF_RANGE;
    } else {
        const uint64_t pos = ((uint64_t)d * m->in_gain) >> m->in_shift;
        c = (pos < c) ? (uint32_t)pos : c;
    }
    const int32_t y = sat_lut_at(m->lut, c);
    const uint64_t v = ((y < 0) ? (uint64_t)(-(int64_t)y) : (uint64_t)y) * m->out_gain;
    const uint64_t half = (m->out_shift == 0u) ? 0u : (1ULL << (m->out_shift - 1u));
    uint64_t mag = (v + half) >> m->out_shift;
    t.rounded_away = (uint8_t)(mag - (v >> m->out_shift));
    if (mag > (uint64_t)INT32_MAX) {
        mag = (uint64_t)INT32_MAX;
        t.flags |= SAT_FLAG_SATURATED;
        t.rounded_away = 0u;
    }
    t.torque_mNm = ((y < 0) != (slip < 0)) ? -(int32_t)mag : (int32_t)mag;
    return t;
}

static void expect_documented(const sat_lut_model_t *m, int32_t from, int32_t to)
{
    const int32_t extremes[] = {INT32_MIN, INT32_MIN + 1, -65536, 65536, INT32_MAX};
    for (int32_t slip = from; slip <= to; slip++) {
        const sat_torque_t want = documented(m, slip);
        const sat_torque_t got = sat_lut_model_eval(m, slip);
        assert_int_equal(got.torque_mNm, want.torque_mNm);
        assert_int_equal(got.flags, want.flags);
        assert_int_equal(got.rounded_away, want.rounded_away);
    }
    for (size_t i = 0; i < sizeof extremes / sizeof extremes[0]; i++) {
        const sat_torque_t want = documented(m, extremes[i]);
        const sat_torque_t got = sat_lut_model_eval(m, extremes[i]);
        assert_int_equal(got.torque_mNm, want.torque_mNm);
        assert_int_equal(got.flags, want.flags);
        assert_int_equal(got.rounded_away, want.rounded_away);
    }
}

static const sat_ratio_t one = {1u, 1u};

/* fast_end as sat_lut_model_init() documents it for a model that has the short path: the
 * first |slip| that is beyond the range (end_mdeg + 1), maps to c_end or beyond
 * (ceil(c_end 2^in_shift / in_gain)), or, for in_shift < 32, reaches 2^in_shift. */
static uint32_t documented_fast_end(const sat_lut_model_t *m)
{
    __extension__ typedef unsigned __int128 u128_t;
    u128_t end = (u128_t)m->end_mdeg + 1u;
    if ((m->in_shift < 32u) && (end > ((u128_t)1u << m->in_shift))) {
        end = (u128_t)1u << m->in_shift;
    }
    if (m->in_gain != 0u) {
        const u128_t at_c_end =
            (((u128_t)m->c_end << m->in_shift) + m->in_gain - 1u) / (u128_t)m->in_gain;
        end = (at_c_end < end) ? at_c_end : end;
    } else if (m->c_end == 0u) {
        end = 0u; /* every |slip| maps to coordinate 0 = c_end */
    }
    return (uint32_t)end;
}

/* m has the short path, and it ends where the document says */
static void expect_fast_end(const sat_lut_model_t *m)
{
    assert_true(m->fast_end > 0u);
    assert_int_equal(m->fast_end, documented_fast_end(m));
}

/* The built-in models take the short path inside their range and agree with the document. */
static void test_builtin_models(void **state)
{
    (void)state;
    sat_tire_t t;
    assert_int_equal(
        sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_VI3], &sat_lut_measured_example), SAT_OK);
    const sat_lut_model_t *models[] = {&t.parabola, &t.smiley_horne, &t.measured};
    for (size_t k = 0; k < 3u; k++) {
        expect_fast_end(models[k]);
        expect_documented(models[k], -30000, 30000);
    }
}

/* A uniform table with a step of 2^31 (y from -2^30 to 2^30): no short path. */
static void test_uniform_step_too_large(void **state)
{
    (void)state;
    static const int32_t y[3] = {0, -(1 << 30), 1 << 30};
    const sat_lut_t big = {.kind = SAT_LUT_UNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .n = 3u,
                           .x_step = 1000u,
                           .x_end = 2000u,
                           .y = y};
    sat_lut_model_t m;
    const sat_ratio_t end = {2000u, 1u};
    const sat_ratio_t small = {1u, 1024u}; /* mN·m per y: keeps the torque below 2^31 */
    assert_int_equal(sat_lut_model_init(&m, &big, one, end, small), SAT_OK);
    assert_int_equal(m.fast_end, 0u);
    expect_documented(&m, -2500, 2500);
}

/* A non-uniform table whose one segment (4 x units) is wider than 2^slope_shift (2): no short
 * path. */
static void test_segment_too_wide(void **state)
{
    (void)state;
    sat_one_segment_t seg;
    const sat_lut_t *wide =
        sat_one_segment(&seg, (sat_one_segment_spec_t){.quantity = SAT_LUT_QTY_SLIP_TORQUE,
                                                       .slope_shift = 1u,
                                                       .x_end = 4u,
                                                       .y1 = 100,
                                                       .slope = 50, /* 25 y per x unit, in 2^-1 */
                                                       .indexed = true});
    assert_int_equal(sat_lut_check(wide), SAT_OK);
    sat_lut_model_t m;
    const sat_ratio_t end = {4u, 1u};
    assert_int_equal(sat_lut_model_init(&m, wide, one, end, one), SAT_OK);
    assert_int_equal(m.fast_end, 0u);
    expect_documented(&m, -10, 10);
}

/* 2^30 table coordinates per mdeg (in_shift 1): |slip| << 31 would overflow from |slip| 2 on,
 * so the short path ends there although the range reaches 4 mdeg. */
static void test_mapping_pre_shift_limit(void **state)
{
    (void)state;
    sat_one_segment_t seg;
    const sat_lut_t *steep = sat_one_segment(
        &seg,
        (sat_one_segment_spec_t){.quantity = SAT_LUT_QTY_NORMALIZED,
                                 .x_frac_bits = 31u,
                                 .slope_shift = 32u,
                                 .x_end = 0xFFFFFFFFu,
                                 .y1 = Q30,
                                 .slope = Q30, /* (2^30 - 0) / (2^32 - 1) y per x unit, in 2^-32 */
                                 .indexed = true,
                                 .bucket_shift = 31u});
    assert_int_equal(sat_lut_check(steep), SAT_OK);
    sat_lut_model_t m;
    const sat_ratio_t half = {1u, 2u}; /* input 1/2 per mdeg: 2^30 coordinates per mdeg */
    const sat_ratio_t end = {2u, 1u};
    const sat_ratio_t kNm = {1000u, 1u};
    assert_int_equal(sat_lut_model_init(&m, steep, half, end, kNm), SAT_OK);
    assert_int_equal(m.in_shift, 1u);
    assert_int_equal(m.end_mdeg, 4u);
    assert_int_equal(m.fast_end, 2u);
    expect_fast_end(&m);
    expect_documented(&m, -10, 10);
}

/* A model of lut with x_per_mdeg 1 (slip = x), its end and mN·m per y, checked against the
 * document over [from, to] whichever path each slip takes. */
static void expect_model(const sat_lut_t *lut, sat_ratio_t end, sat_ratio_t mNm_per_y, int32_t from,
                         int32_t to)
{
    sat_lut_model_t m;
    assert_int_equal(sat_lut_check(lut), SAT_OK);
    assert_int_equal(sat_lut_model_init(&m, lut, one, end, mNm_per_y), SAT_OK);
    expect_documented(&m, from, to);
}

/* Tables at each limit of the short path's rules, where taking it would overflow: a uniform
 * step of 2^31 in the first segment; a non-uniform table without a bucket index, or with a
 * slope_shift of 33; a segment one unit wider than 2^slope_shift; a segment whose largest
 * |y[0]| plus its step is one above INT32_MAX only when the step's rounding is counted; the
 * largest |y| inside the table or at its last breakpoint; |y| << the output
 * pre-shift at 2^32 and above; an end below 1 mdeg; an end one unit past the table. */
static void test_tables_at_the_short_path_limits(void **state)
{
    (void)state;
    const sat_ratio_t small = {1u, 1024u};
    const sat_ratio_t two = {2u, 1u};
    static const uint8_t bucket0[1] = {0u};
    static const uint8_t bucket01[2] = {0u, 1u};

    static const int32_t y_first_step[3] = {-(1 << 30), 1 << 30, 0};
    const sat_lut_t first_step = {.kind = SAT_LUT_UNIFORM,
                                  .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                                  .n = 3u,
                                  .x_step = 1000u,
                                  .x_end = 2000u,
                                  .y = y_first_step};
    const sat_ratio_t end2000 = {2000u, 1u};
    expect_model(&first_step, end2000, small, -2100, 2100);

    static const int32_t y3[3] = {0, 100, -100};
    static const uint32_t x3[3] = {0u, 10u, 30u};
    static const int32_t s3[2] = {20, -20};
    const sat_lut_t no_index = {.kind = SAT_LUT_NONUNIFORM,
                                .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                                .slope_shift = 1u,
                                .n = 3u,
                                .x_end = 30u,
                                .y = y3,
                                .x = x3,
                                .slope = s3};
    const sat_ratio_t end30 = {30u, 1u};
    const sat_ratio_t end31 = {31u, 1u};
    expect_model(&no_index, end30, one, -40, 40);
    /* with a bucket index and segments narrower than 2^slope_shift, an end one unit past it */
    static const int32_t s3_5[2] = {320, -320}; /* 10 and -10 per x, in 2^-5 */
    sat_lut_t indexed = no_index;
    indexed.slope_shift = 5u;
    indexed.slope = s3_5;
    indexed.bucket = bucket0;
    indexed.n_buckets = 1u;
    indexed.bucket_shift = 4u;
    expect_model(&indexed, end31, one, -40, 40);
    expect_model(&indexed, end30, one, -40, 40);

    static const int32_t y_ss33[2] = {0, 1};
    static const uint32_t x_ss33[2] = {0u, 4u};
    static const int32_t s_ss33[1] = {INT32_MAX};
    const sat_lut_t ss33 = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 33u,
                            .n = 2u,
                            .x_end = 4u,
                            .y = y_ss33,
                            .x = x_ss33,
                            .slope = s_ss33,
                            .bucket = bucket0,
                            .n_buckets = 1u,
                            .bucket_shift = 31u};
    const sat_ratio_t end4 = {4u, 1u};
    expect_model(&ss33, end4, one, -8, 8);

    static const int32_t y_w3[2] = {0, 90};
    static const uint32_t x_w3[2] = {0u, 3u};
    static const int32_t s_w3[1] = {60}; /* 30 per x, in 2^-1: a segment of 3 > 2^1 */
    const sat_lut_t wide3 = {.kind = SAT_LUT_NONUNIFORM,
                             .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                             .slope_shift = 1u,
                             .n = 2u,
                             .x_end = 3u,
                             .y = y_w3,
                             .x = x_w3,
                             .slope = s_w3,
                             .bucket = bucket0,
                             .n_buckets = 1u,
                             .bucket_shift = 31u};
    const sat_ratio_t end3 = {3u, 1u};
    expect_model(&wide3, end3, one, -6, 6);

    /* y[0] = -(2^30 - 1), slope (2^32 + 2) / 3 in 2^-2: at dx = 3 the step is 2^30 + 1/2,
     * rounded 2^30 + 1, so |y[0]| + the step reaches 2^31 only with its rounding counted (the
     * value there, 2, is within the points: sat_lut_check accepts the slope) */
    static const int32_t y_edge[2] = {-((1 << 30) - 1), 1 << 30};
    static const uint32_t x_edge[2] = {0u, 4u};
    static const int32_t s_edge[1] = {1431655766};
    const sat_lut_t edge = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 2u,
                            .n = 2u,
                            .x_end = 4u,
                            .y = y_edge,
                            .x = x_edge,
                            .slope = s_edge,
                            .bucket = bucket0,
                            .n_buckets = 1u,
                            .bucket_shift = 31u};
    expect_model(&edge, end4, small, -6, 6);

    static const int32_t y_peak[3] = {0, 1 << 30, 0};
    static const uint32_t x_peak[3] = {0u, 2u, 4u};
    static const int32_t s_peak[2] = {1 << 30, -(1 << 30)};
    const sat_lut_t peak = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 1u,
                            .n = 3u,
                            .x_end = 4u,
                            .y = y_peak,
                            .x = x_peak,
                            .slope = s_peak,
                            .bucket = bucket01,
                            .n_buckets = 2u,
                            .bucket_shift = 1u};
    expect_model(&peak, end4, two, -6, 6);
    /* the largest |y| only at the last breakpoint (slopes of 0: not the interpolation's), in
     * an array with zeros past it */
    static const int32_t y_last[5] = {0, 0, 1 << 30, 0, 0};
    static const int32_t s_last[2] = {0, 0};
    sat_lut_t last = peak;
    last.y = y_last;
    last.slope = s_last;
    const sat_ratio_t end5 = {5u, 1u};
    expect_model(&last, end5, two, -8, 8);
    expect_model(&last, end4, two, -8, 8);

    /* |y| 2^30 with 1 mN·m per y: out_shift 31, |y| << 2 = 2^32 */
    static const int32_t y_top[2] = {0, 1 << 30};
    const sat_lut_t top = {.kind = SAT_LUT_UNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .n = 2u,
                           .x_step = 1000u,
                           .x_end = 1000u,
                           .y = y_top};
    const sat_ratio_t end1000 = {1000u, 1u};
    expect_model(&top, end1000, one, -1003, 1003);
    /* a step of 2^31 with 1 mN·m per y: beyond the range the value at the end, 2^30 */
    static const int32_t y_span[2] = {-(1 << 30), 1 << 30};
    const sat_lut_t span = {.kind = SAT_LUT_UNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .n = 2u,
                            .x_step = 1000u,
                            .x_end = 1000u,
                            .y = y_span};
    expect_model(&span, end1000, one, -1010, 1010);
    /* an interpolated |y| of 2^30, one above both points (the most sat_lut_check accepts) and
     * only by the rounding of 1/2 away from zero (slope 1/2 per x, in 2^-2: the rounding's
     * half is 2^1), with 1 mN·m per y: << 2 is beyond 32 bits, the points' 2^30 - 1 << 2 is
     * not */
    static const int32_t y_high[2] = {(1 << 30) - 1, (1 << 30) - 1};
    static const uint32_t x_high[2] = {0u, 2u};
    static const int32_t s_high[1] = {2};
    const sat_lut_t high = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 2u,
                            .n = 2u,
                            .x_end = 2u,
                            .y = y_high,
                            .x = x_high,
                            .slope = s_high,
                            .bucket = bucket0,
                            .n_buckets = 1u,
                            .bucket_shift = 31u};
    const sat_ratio_t end2 = {2u, 1u};
    expect_model(&high, end2, one, -4, 4);

    /* an end of 1/2 mdeg: only slip 0 inside, the end at coordinate 2^15 */
    static const int32_t y_half[2] = {1000, 2000};
    const sat_lut_t unit = {.kind = SAT_LUT_UNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .n = 2u,
                            .x_step = 1u,
                            .x_end = 1u,
                            .y = y_half};
    const sat_ratio_t end_half = {1u, 2u};
    expect_model(&unit, end_half, one, -3, 3);
}

/* A range that reaches |slip| 2^31 at one coordinate per mdeg (in_shift 31): 2^31 << 1 needs
 * 33 bits, so the short path ends at 2^31 and INT32_MIN takes the long one. A non-uniform
 * table with x_frac_bits 1 over x = 0 .. 2^31 - 1 (coordinates 0 .. 2^32 - 2), 1/2 x unit per
 * mdeg. */
static void test_range_to_2_pow_31(void **state)
{
    (void)state;
    sat_one_segment_t seg;
    const sat_lut_t *t = sat_one_segment(
        &seg,
        (sat_one_segment_spec_t){.quantity = SAT_LUT_QTY_SLIP_TORQUE,
                                 .x_frac_bits = 1u,
                                 .slope_shift = 32u,
                                 .x_end = 0xFFFFFFFEu,
                                 .y1 = 1 << 30,
                                 .slope = (1 << 30) + 1, /* 2^30 / (2^32 - 2) per unit, in 2^-32 */
                                 .indexed = true,
                                 .bucket_shift = 31u});
    assert_int_equal(sat_lut_check(t), SAT_OK);
    sat_lut_model_t m;
    const sat_ratio_t half = {1u, 2u};
    const sat_ratio_t end = {0x7FFFFFFFu, 1u};
    const sat_ratio_t small = {1u, 1024u};
    assert_int_equal(sat_lut_model_init(&m, t, half, end, small), SAT_OK);
    assert_int_equal(m.in_shift, 31u);
    assert_int_equal(m.end_mdeg, 0x80000000u);
    expect_fast_end(&m);
    assert_int_equal(m.fast_end, 0x80000000u);
    expect_documented(&m, -100, 100);
    expect_documented(&m, INT32_MAX - 100, INT32_MAX - 1); /* and INT32_MAX: the extremes */
    expect_documented(&m, INT32_MIN, INT32_MIN + 100);
}

/* The pre- and post-shifts of the short path on both sides of 32 (mapping) and 33 (output):
 * steps of 2^16 and 2^18 mdeg give in_shift 31 and 33, 1/2 and 1/8 mN·m per y give out_shift
 * 32 and 34. */
static void test_shift_splits(void **state)
{
    (void)state;
    static const int32_t y[3] = {0, 1000, -3000};
    const uint32_t steps[2] = {1u << 16, 1u << 18};
    const uint8_t in_shifts[2] = {31u, 33u};
    const sat_ratio_t per_y[2] = {{1u, 2u}, {1u, 8u}};
    const uint8_t out_shifts[2] = {32u, 34u};
    for (size_t i = 0; i < 2u; i++) {
        const sat_lut_t t = {.kind = SAT_LUT_UNIFORM,
                             .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                             .n = 3u,
                             .x_step = steps[i],
                             .x_end = 2u * steps[i],
                             .y = y};
        const sat_ratio_t end = {2u * steps[i], 1u};
        for (size_t k = 0; k < 2u; k++) {
            sat_lut_model_t m;
            assert_int_equal(sat_lut_model_init(&m, &t, one, end, per_y[k]), SAT_OK);
            assert_int_equal(m.in_shift, in_shifts[i]);
            assert_int_equal(m.out_shift, out_shifts[k]);
            expect_fast_end(&m);
            const int32_t s = (int32_t)steps[i];
            expect_documented(&m, -300, 300);
            expect_documented(&m, s / 2 - 200, s / 2 + 200);
            expect_documented(&m, s - 200, s + 200);
            expect_documented(&m, 2 * s - 200, 2 * s + 200);
        }
    }
    /* a step of 2^24 mdeg: in_shift 39, 2^-8 coordinates per mdeg; the range ends at 2^25 */
    const sat_lut_t coarse = {.kind = SAT_LUT_UNIFORM,
                              .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                              .n = 3u,
                              .x_step = 1u << 24,
                              .x_end = 1u << 25,
                              .y = y};
    const sat_ratio_t end25 = {1u << 25, 1u};
    sat_lut_model_t m;
    assert_int_equal(sat_lut_model_init(&m, &coarse, one, end25, one), SAT_OK);
    assert_int_equal(m.in_shift, 39u);
    expect_fast_end(&m);
    expect_documented(&m, -300, 300);
    expect_documented(&m, (1 << 25) - 300, (1 << 25) + 300);
    expect_documented(&m, -(1 << 25) - 300, -(1 << 25) + 300);
}

/* An end between two coordinates: a uniform step of 40000 mdeg is 65536 / 40000 = 1.6384
 * coordinates per mdeg. The end, 20/7 = 2.857 mdeg, is coordinate 4.681, rounded to c_end = 5,
 * and end_mdeg = 2: |slip| 3 is beyond the range although it maps to 4.915, below c_end, so
 * the short path must end at 3, not where the mapping reaches c_end. */
static void test_end_between_two_coordinates(void **state)
{
    (void)state;
    static const int32_t y[2] = {0, 65536000};
    const sat_lut_t t = {.kind = SAT_LUT_UNIFORM,
                         .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                         .n = 2u,
                         .x_step = 40000u,
                         .x_end = 40000u,
                         .y = y};
    const sat_ratio_t end = {20u, 7u};
    sat_lut_model_t m;
    assert_int_equal(sat_lut_model_init(&m, &t, one, end, one), SAT_OK);
    assert_int_equal(m.end_mdeg, 2u);
    assert_int_equal(m.c_end, 5u);
    assert_true(m.in_shift < 32u);
    assert_int_equal(((uint64_t)3u * m.in_gain) >> m.in_shift, 4u);
    expect_fast_end(&m);
    assert_int_equal(m.fast_end, 3u);
    expect_documented(&m, -30, 30);
    const sat_torque_t beyond = sat_lut_model_eval(&m, 3);
    assert_int_equal(beyond.flags, SAT_FLAG_OUT_OF_RANGE);
    assert_int_equal(beyond.torque_mNm, sat_lut_at(&t, 5u));
}

/* A segment whose bound |y[0]| + round(|slope| dx_max / 2^slope_shift) is exactly the largest
 * |y| the output pre-shift allows: y from 715827882 to 0 over 2 x units, slope_shift 1,
 * 715827882 + round(715827882 / 2) = 2^30 - 1, and 1 mN·m per y (out_shift 31, out_pre 2):
 * (2^30 - 1) << 2 < 2^32, so the short path applies. */
static void test_segment_bound_at_the_pre_shift_limit(void **state)
{
    (void)state;
    sat_one_segment_t seg;
    const sat_lut_t *t = sat_one_segment(
        &seg, (sat_one_segment_spec_t){.quantity = SAT_LUT_QTY_SLIP_TORQUE,
                                       .slope_shift = 1u,
                                       .x_end = 2u,
                                       .y0 = 715827882,
                                       .slope = -715827882, /* -357913941 y per x unit, in 2^-1 */
                                       .indexed = true});
    assert_int_equal(sat_lut_check(t), SAT_OK);
    assert_int_equal(715827882 + (715827882 + 1) / 2, (1 << 30) - 1);
    sat_lut_model_t m;
    const sat_ratio_t end = {2u, 1u};
    assert_int_equal(sat_lut_model_init(&m, t, one, end, one), SAT_OK);
    assert_int_equal(m.out_shift, 31u);
    assert_int_equal(m.out_pre, 2u);
    expect_fast_end(&m);
    expect_documented(&m, -5, 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtin_models),
        cmocka_unit_test(test_uniform_step_too_large),
        cmocka_unit_test(test_segment_too_wide),
        cmocka_unit_test(test_mapping_pre_shift_limit),
        cmocka_unit_test(test_tables_at_the_short_path_limits),
        cmocka_unit_test(test_shift_splits),
        cmocka_unit_test(test_range_to_2_pow_31),
        cmocka_unit_test(test_end_between_two_coordinates),
        cmocka_unit_test(test_segment_bound_at_the_pre_shift_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
