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

/* The built-in models take the short path inside their range and agree with the document. */
static void test_builtin_models(void **state)
{
    (void)state;
    sat_tire_t t;
    assert_int_equal(
        sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_VI3], &sat_lut_measured_example), SAT_OK);
    const sat_lut_model_t *models[] = {&t.parabola, &t.smiley_horne, &t.measured};
    for (size_t k = 0; k < 3u; k++) {
        assert_true(models[k]->fast_end > 0u);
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
    static const int32_t y[2] = {0, 100};
    static const uint32_t x[2] = {0u, 4u};
    static const int32_t slope[1] = {50}; /* 25 y per x unit, in 2^-1 */
    static const uint8_t bucket[1] = {0u};
    const sat_lut_t wide = {.kind = SAT_LUT_NONUNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .slope_shift = 1u,
                            .n = 2u,
                            .x_end = 4u,
                            .y = y,
                            .x = x,
                            .slope = slope,
                            .bucket = bucket,
                            .n_buckets = 1u,
                            .bucket_shift = 0u};
    assert_int_equal(sat_lut_check(&wide), SAT_OK);
    sat_lut_model_t m;
    const sat_ratio_t end = {4u, 1u};
    assert_int_equal(sat_lut_model_init(&m, &wide, one, end, one), SAT_OK);
    assert_int_equal(m.fast_end, 0u);
    expect_documented(&m, -10, 10);
}

/* 2^30 table coordinates per mdeg (in_shift 1): |slip| << 31 would overflow from |slip| 2 on,
 * so the short path ends there although the range reaches 4 mdeg. */
static void test_mapping_pre_shift_limit(void **state)
{
    (void)state;
    static const int32_t y[2] = {0, Q30};
    static const uint32_t x[2] = {0u, 0xFFFFFFFFu};
    static const int32_t slope[1] = {Q30}; /* (2^30 - 0) / (2^32 - 1) y per x unit, in 2^-32 */
    static const uint8_t bucket[1] = {0u};
    const sat_lut_t steep = {.kind = SAT_LUT_NONUNIFORM,
                             .quantity = SAT_LUT_QTY_NORMALIZED,
                             .x_frac_bits = 31u,
                             .slope_shift = 32u,
                             .n = 2u,
                             .x_end = 0xFFFFFFFFu,
                             .y = y,
                             .x = x,
                             .slope = slope,
                             .bucket = bucket,
                             .n_buckets = 1u,
                             .bucket_shift = 31u};
    assert_int_equal(sat_lut_check(&steep), SAT_OK);
    sat_lut_model_t m;
    const sat_ratio_t half = {1u, 2u}; /* input 1/2 per mdeg: 2^30 coordinates per mdeg */
    const sat_ratio_t end = {2u, 1u};
    const sat_ratio_t kNm = {1000u, 1u};
    assert_int_equal(sat_lut_model_init(&m, &steep, half, end, kNm), SAT_OK);
    assert_int_equal(m.in_shift, 1u);
    assert_int_equal(m.end_mdeg, 4u);
    assert_int_equal(m.fast_end, 2u);
    expect_documented(&m, -10, 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtin_models),
        cmocka_unit_test(test_uniform_step_too_large),
        cmocka_unit_test(test_segment_too_wide),
        cmocka_unit_test(test_mapping_pre_shift_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
