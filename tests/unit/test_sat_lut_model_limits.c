/* Unit tests of the limits of sat_lut_model_init(): every ratio limit that sat/sat_lut.h
 * states, refused at the limit and accepted just inside it; the two 32-bit gains of the slip
 * mapping (coordinate per mdeg, coordinate per x unit) at the point where they no longer
 * fit; the smallest mappings (every int32 slip below coordinate 1); the end of the range one
 * x unit past the table's end. Expected values come from the formulas of sat/sat_lut.h:
 * c = floor(|slip| * coordinate per mdeg) (within 2 units), the interpolation of the table
 * at c, the scaling by mN·m per y, and the rules of the validity range. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "sat/sat_lut.h"
#include "sat_one_segment.h"

#define Q30 (1 << 30) /* y = 1.0 of a normalized table */

static void expect(const sat_lut_model_t *m, int32_t slip, int32_t torque, uint8_t flags)
{
    const sat_torque_t t = sat_lut_model_eval(m, slip);
    assert_int_equal(t.torque_mNm, torque);
    assert_int_equal(t.flags, flags);
}

/* A refused init leaves m zero-filled: it evaluates to 0 with SAT_FLAG_INVALID. */
static void expect_refused(const sat_lut_t *lut, sat_ratio_t x_per_mdeg, sat_ratio_t end,
                           sat_ratio_t mNm_per_y)
{
    sat_lut_model_t m;
    memset(&m, 0x5A, sizeof m);
    assert_int_equal(sat_lut_model_init(&m, lut, x_per_mdeg, end, mNm_per_y), SAT_ERR_ARG_RANGE);
    static const sat_lut_model_t zero;
    assert_memory_equal(&m, &zero, sizeof m); /* zero-filled (sat/sat_lut.h) */
    expect(&m, 0, 0, SAT_FLAG_INVALID);
    expect(&m, 1, 0, SAT_FLAG_INVALID);
    assert_int_equal(sat_lut_model_eval(&m, -7).rounded_away, 0);
}

static void expect_accepted(sat_lut_model_t *m, const sat_lut_t *lut, sat_ratio_t x_per_mdeg,
                            sat_ratio_t end, sat_ratio_t mNm_per_y)
{
    assert_int_equal(sat_lut_model_init(m, lut, x_per_mdeg, end, mNm_per_y), SAT_OK);
}

/* measured layout, uniform, x in mdeg: y = 0, 100, -101 at 0, 1000, 2000 */
static const int32_t u_y[3] = {0, 100, -101};
static const sat_lut_t uni = {.kind = SAT_LUT_UNIFORM,
                              .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                              .n = 3u,
                              .x_step = 1000u,
                              .x_end = 2000u,
                              .y = u_y};

static const sat_ratio_t one = {1u, 1u};

static void test_denominator_and_numerator_limits(void **state)
{
    (void)state;
    sat_lut_model_t m;
    const sat_ratio_t end1 = {1u, 1u};
    /* x_per_mdeg.den < 2^62; end 1 x unit keeps the product end.num * den below 2^64 */
    const sat_ratio_t den_max = {1u, (1ull << 62) - 1u};
    const sat_ratio_t den_over = {1u, 1ull << 62};
    expect_accepted(&m, &uni, den_max, end1, one);
    /* (2^62 - 1) mdeg per x unit: no int32 slip reaches the end, none is out of range, and
     * every one maps to coordinate 0, y[0] = 0 */
    expect(&m, INT32_MAX, 0, 0u);
    expect(&m, INT32_MIN, 0, 0u);
    expect_refused(&uni, den_over, end1, one);

    /* end.num < 2^31: a table whose end is 2^31 mdeg (one step of 2^31) */
    static const int32_t w_y[2] = {0, 1000};
    const sat_lut_t wide = {.kind = SAT_LUT_UNIFORM,
                            .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                            .n = 2u,
                            .x_step = 0x80000000u,
                            .x_end = 0x80000000u,
                            .y = w_y};
    const sat_ratio_t end_max = {0x7FFFFFFFu, 1u};
    const sat_ratio_t end_over = {0x80000000u, 1u};
    expect_accepted(&m, &wide, one, end_max, one);
    /* slip 2^30 mdeg is half a step: 500 mN·m; INT32_MAX = end_max is inside the range */
    expect(&m, 1 << 30, 500, 0u);
    expect(&m, INT32_MAX, 1000, 0u);
    expect(&m, INT32_MIN, -1000, SAT_FLAG_OUT_OF_RANGE);
    expect_refused(&wide, one, end_over, one);

    /* end.den < 2^31: end = 1 / (2^31 - 1) mdeg, so only slip 0 is inside */
    const sat_ratio_t tiny_end = {1u, 0x7FFFFFFFu};
    const sat_ratio_t tiny_end_over = {1u, 0x80000000u};
    expect_accepted(&m, &uni, one, tiny_end, one);
    expect(&m, 0, 0, 0u);
    expect(&m, 1, 0, SAT_FLAG_OUT_OF_RANGE); /* the value at the end, coordinate 0 */
    expect_refused(&uni, one, tiny_end_over, one);

    /* mNm_per_y.den < 2^32: y = 100 at slip 1000 gives 100 / (2^32 - 1) mN·m, rounds to 0 */
    const sat_ratio_t small_y = {1u, 0xFFFFFFFFu};
    const sat_ratio_t small_y_over = {1u, 1ull << 32};
    const sat_ratio_t end2000 = {2000u, 1u};
    expect_accepted(&m, &uni, one, end2000, small_y);
    expect(&m, 1000, 0, 0u);
    expect_refused(&uni, one, end2000, small_y_over);
}

/* The end in coordinates, end.num * 2^(x_frac_bits + 16), must stay below 2^63: with
 * x_frac_bits 31 an end of 2^17 is 2^64, which would wrap to coordinate 0 in 64 bits and so
 * look like an end inside the table. Refused, not wrapped. */
static void test_end_coordinate_overflow(void **state)
{
    (void)state;
    static const int32_t y[2] = {0, Q30};
    const sat_lut_t fine = {.kind = SAT_LUT_UNIFORM,
                            .quantity = SAT_LUT_QTY_NORMALIZED,
                            .x_frac_bits = 31u,
                            .n = 2u,
                            .x_step = 1u,
                            .x_end = 1u,
                            .y = y};
    const sat_ratio_t end_wraps = {1u << 17, 1u};
    expect_refused(&fine, one, end_wraps, one);
    const sat_ratio_t end_far = {1u << 15, 1u}; /* 2^62: in 64 bits, but past the table's end */
    expect_refused(&fine, one, end_far, one);
}

/* end.num * x_per_mdeg.den and end.den * x_per_mdeg.num must be < 2^64: at 2^64 the first
 * would wrap (an end of 0 mdeg instead of 2^64 mdeg), the second would divide by 0. Below
 * the limit: products of 2^62. */
static void test_end_mdeg_products(void **state)
{
    (void)state;
    sat_lut_model_t m;
    static const int32_t y[2] = {0, 1000};
    const sat_lut_t big = {.kind = SAT_LUT_UNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .n = 2u,
                           .x_step = 1u << 30,
                           .x_end = 1u << 30,
                           .y = y};
    const sat_ratio_t end_big = {1u << 30, 1u};
    const sat_ratio_t x_over = {1u, 1ull << 34};
    expect_refused(&big, x_over, end_big, one);
    /* 2^32 mdeg per x unit: the end (2^62 mdeg) saturates at 2^31, so INT32_MIN is inside;
     * 2^31 / 2^32 x units is below coordinate 1: y[0] */
    const sat_ratio_t x_ok = {1u, 1ull << 32};
    expect_accepted(&m, &big, x_ok, end_big, one);
    expect(&m, INT32_MIN, 0, 0u);

    const sat_ratio_t end_small = {1u, 1u << 30};
    const sat_ratio_t x_steep_over = {1ull << 34, 1u};
    expect_refused(&uni, x_steep_over, end_small, one);
    const sat_ratio_t x_steep = {1ull << 32, 1u}; /* the end is 2^-62 mdeg: only slip 0 */
    expect_accepted(&m, &uni, x_steep, end_small, one);
    expect(&m, 0, 0, 0u);
    expect(&m, -1, 0, SAT_FLAG_OUT_OF_RANGE);
}

/* The three bit-length limits of sat_lut_model_init at their edges: end.num * 2^(x_frac_bits
 * + 16) of a uniform table below 2^63 (bit lengths adding up to 63 accepted, 64 refused even
 * where the end would lie inside the table), and the products end.num * x_per_mdeg.den and
 * end.den * x_per_mdeg.num below 2^64 (bit lengths adding up to 64 accepted, 65 refused even
 * where the product, 2^63, would fit). */
static void test_bit_length_limits_at_their_edges(void **state)
{
    (void)state;
    sat_lut_model_t m;
    static const int32_t y[2] = {0, Q30};
    /* x_frac_bits 31 and a step of 2^16: the end 2^15 / 2^30 is coordinate 2^16, the table's
     * end; its bit length 16 + 47 = 63 */
    const sat_lut_t fine = {.kind = SAT_LUT_UNIFORM,
                            .quantity = SAT_LUT_QTY_NORMALIZED,
                            .x_frac_bits = 31u,
                            .n = 2u,
                            .x_step = 1u << 16,
                            .x_end = 1u << 16,
                            .y = y};
    const sat_ratio_t end63 = {1u << 15, 1u << 30};
    const sat_ratio_t kNm = {1000u, 1u};
    expect_accepted(&m, &fine, one, end63, kNm);
    expect(&m, 0, 0, 0u);
    expect(&m, 1, 1000, SAT_FLAG_OUT_OF_RANGE); /* the end is 2^-15 mdeg: its value, 1.0 */
    /* the largest step: the end 2^16 / (2^31 - 1) is about coordinate 1, inside the table,
     * but 2^16 * 2^47 needs 64 bits */
    const sat_lut_t widest = {.kind = SAT_LUT_UNIFORM,
                              .quantity = SAT_LUT_QTY_NORMALIZED,
                              .x_frac_bits = 31u,
                              .n = 2u,
                              .x_step = 0xFFFFFFFFu,
                              .x_end = 0xFFFFFFFFu,
                              .y = y};
    const sat_ratio_t end64 = {1u << 16, 0x7FFFFFFFu};
    const sat_ratio_t end63_wide = {(1u << 16) - 1u, 0x7FFFFFFFu};
    expect_accepted(&m, &widest, one, end63_wide, kNm);
    expect_refused(&widest, one, end64, kNm);

    static const int32_t yb[2] = {0, 1000};
    const sat_lut_t big = {.kind = SAT_LUT_UNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .n = 2u,
                           .x_step = 1u << 30,
                           .x_end = 1u << 30,
                           .y = yb};
    const sat_ratio_t end_big = {1u << 30, 1u};   /* 31 bits */
    const sat_ratio_t x_den33 = {1u, 1ull << 32}; /* 33 bits: 64 */
    const sat_ratio_t x_den34 = {1u, 1ull << 33}; /* 34 bits: 65 */
    expect_accepted(&m, &big, x_den33, end_big, one);
    expect_refused(&big, x_den34, end_big, one);
    const sat_ratio_t end_small = {1u, 1u << 30}; /* den 31 bits */
    const sat_ratio_t x_num33 = {1ull << 32, 1u};
    const sat_ratio_t x_num34 = {1ull << 33, 1u};
    expect_accepted(&m, &uni, x_num33, end_small, one);
    expect_refused(&uni, x_num34, end_small, one);

    /* mN·m per y below 2^31 (a slip/torque table: y in mN·m units): 2^31 - 1 accepted */
    const sat_ratio_t y_max = {0x7FFFFFFFu, 1u};
    const sat_ratio_t y_over = {0x80000000u, 1u};
    const sat_ratio_t end2000 = {2000u, 1u};
    expect_accepted(&m, &uni, one, end2000, y_max);
    expect(&m, 0, 0, 0u);
    expect_refused(&uni, one, end2000, y_over);
}

/* The slip mapping's gain (sat_lut_model_t.in_gain, sat/sat.h) is 32 bits with a shift >= 0:
 * it holds at most 2^32 - 1 table coordinates per mdeg. A non-uniform normalized table with
 * x_frac_bits 31 ending at x_end = 2^32 - 1 (input 2 - 2^-31), end 2 (one x unit past it, the
 * tolerance), and 2 input units per mdeg (end_mdeg = 1) asks for 2 * 2^31 = 2^32 coordinates
 * per mdeg: refused. At 1 input unit per mdeg (2^31 per mdeg) it is accepted. */
static void test_coordinate_per_mdeg_gain_limit(void **state)
{
    (void)state;
    sat_one_segment_t seg;
    const sat_lut_t *steep = sat_one_segment(
        &seg,
        (sat_one_segment_spec_t){
            .quantity = SAT_LUT_QTY_NORMALIZED,
            .x_frac_bits = 31u,
            .slope_shift = 32u,
            .x_end = 0xFFFFFFFFu,
            .y1 = Q30,
            /* (Q30 - 0) / (2^32 - 1) y per x unit, in 2^-32: round(2^62 / (2^32 - 1)) = 2^30 */
            .slope = Q30});
    assert_int_equal(sat_lut_check(steep), SAT_OK);
    const sat_ratio_t end = {2u, 1u};
    const sat_ratio_t kNm = {1000u, 1u}; /* y = 1.0 is 1000 mN·m */
    const sat_ratio_t two = {2u, 1u};
    expect_refused(steep, two, end, kNm);

    sat_lut_model_t m;
    expect_accepted(&m, steep, one, end, kNm);
    /* slip 1: c = 2^31 (within 2 units), y = 2^31 * 2^30 / 2^32 = 2^29 = 0.5: 500 mN·m */
    expect(&m, 1, 500, 0u);
    expect(&m, -1, -500, 0u);
    /* slip 2 = end_mdeg: c = 2^32 clamps to the table's end, y = 1.0 */
    expect(&m, 2, 1000, 0u);
    expect(&m, 3, 1000, SAT_FLAG_OUT_OF_RANGE);
    expect(&m, INT32_MIN, -1000, SAT_FLAG_OUT_OF_RANGE);
}

/* The mapping of a uniform table is formed from two factors, x per mdeg and coordinates per
 * x unit (2^(x_frac_bits + 16) / x_step), each a 32-bit gain at init: the second must be
 * below 2^32 - 1 or the init refuses, even when the product would fit (sat/sat_lut.h does not
 * list this limit; this test records where it lies). x_frac_bits 16 and x_step 1 give 2^32
 * coordinates per x unit: refused; x_step 2 gives 2^31: accepted. */
static void test_coordinate_per_x_unit_gain_limit(void **state)
{
    (void)state;
    static const int32_t y[2] = {0, Q30};
    const sat_lut_t step1 = {.kind = SAT_LUT_UNIFORM,
                             .quantity = SAT_LUT_QTY_NORMALIZED,
                             .x_frac_bits = 16u,
                             .n = 2u,
                             .x_step = 1u,
                             .x_end = 1u,
                             .y = y};
    const sat_lut_t step2 = {.kind = SAT_LUT_UNIFORM,
                             .quantity = SAT_LUT_QTY_NORMALIZED,
                             .x_frac_bits = 16u,
                             .n = 2u,
                             .x_step = 2u,
                             .x_end = 2u,
                             .y = y};
    const sat_ratio_t x_per_mdeg = {1u, 1u << 16}; /* one x unit per mdeg */
    const sat_ratio_t kNm = {1000u, 1u};
    const sat_ratio_t end1 = {1u, 1u << 16}; /* the end of step1: 1 mdeg */
    expect_refused(&step1, x_per_mdeg, end1, kNm);

    sat_lut_model_t m;
    const sat_ratio_t end2 = {2u, 1u << 16}; /* the end of step2: 2 mdeg */
    expect_accepted(&m, &step2, x_per_mdeg, end2, kNm);
    /* 2^32 / 2 / 2^16 = 2^15 coordinates per mdeg: slip 1 is half the step, y = 0.5 */
    expect(&m, 1, 500, 0u);
    expect(&m, 2, 1000, 0u);
    expect(&m, -3, -1000, SAT_FLAG_OUT_OF_RANGE);
}

/* A mapping finer than 2^-32 coordinates per mdeg (here 2^-50 x units per mdeg, 2^16
 * coordinates per x unit: 2^-34) takes every int32 slip below coordinate 1 (|slip| <= 2^31
 * gives at most 2^-3): accepted, every slip has the value at coordinate 0, y[0] = 0.5, and
 * no slip is out of range (the end, 2^50 mdeg, saturates at 2^31). */
static void test_mapping_below_one_coordinate(void **state)
{
    (void)state;
    static const int32_t y[2] = {Q30 / 2, Q30};
    const sat_lut_t t = {.kind = SAT_LUT_UNIFORM,
                         .quantity = SAT_LUT_QTY_NORMALIZED,
                         .n = 2u,
                         .x_step = 1u,
                         .x_end = 1u,
                         .y = y};
    const sat_ratio_t x_per_mdeg = {1u, 1ull << 50};
    const sat_ratio_t kNm = {1000u, 1u};
    sat_lut_model_t m;
    expect_accepted(&m, &t, x_per_mdeg, one, kNm);
    expect(&m, 1, 500, 0u);
    expect(&m, 1000000, 500, 0u);
    expect(&m, INT32_MAX, 500, 0u);
    expect(&m, -1, -500, 0u);
    expect(&m, INT32_MIN, -500, 0u);
}

/* The mapping's gain of a uniform table of step x_step (y 0, 1000 over one step, end at the
 * step) with x_per_mdeg: in_gain and in_shift. */
static void mapping_gain(uint32_t x_step, sat_ratio_t x_per_mdeg, uint32_t *gain, uint8_t *shift)
{
    static const int32_t y[2] = {0, 1000};
    const sat_lut_t t = {.kind = SAT_LUT_UNIFORM,
                         .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                         .n = 2u,
                         .x_step = x_step,
                         .x_end = x_step,
                         .y = y};
    const sat_ratio_t end = {x_step, 1u};
    sat_lut_model_t m;
    expect_accepted(&m, &t, x_per_mdeg, end, one);
    *gain = m.in_gain;
    *shift = m.in_shift;
}

/* The mapping's gain is the product of two 32-bit gains, x per mdeg (g1 2^-s1) and
 * coordinates per x unit (g2 2^-s2), rounded once to nearest, ties up, to 32 significant
 * bits (sat/sat_lut.h). Each factor is read alone from a model whose other factor is 1 (x per
 * mdeg 1; a step of 2^16, one coordinate per x unit), where the product is exact; the model
 * of both must then hold P = g1 g2 2^-(s1 + s2) rounded: with k = s1 + s2 - in_shift bits
 * dropped, in_gain = floor(g1 g2 / 2^k) + (1 when the bits dropped are at least 2^(k-1)),
 * in_gain >= 2^31. */
static void expect_nearest_product(uint32_t x_step, sat_ratio_t x_per_mdeg, uint32_t *gain)
{
    uint32_t g1;
    uint32_t g2;
    uint8_t s1;
    uint8_t s2;
    uint8_t s;
    mapping_gain(1u << 16, x_per_mdeg, &g1, &s1);
    mapping_gain(x_step, one, &g2, &s2);
    mapping_gain(x_step, x_per_mdeg, gain, &s);
    assert_true(*gain >= 0x80000000u);
    assert_true((s1 + s2) >= s);
    const unsigned k = (unsigned)(s1 + s2 - s);
    assert_true((k >= 1u) && (k <= 63u));
    const uint64_t p = (uint64_t)g1 * g2; /* exact: both below 2^32 */
    const uint64_t dropped = p & ((1ull << k) - 1u);
    const uint64_t up = (dropped >> (k - 1u)) != 0u ? 1u : 0u;
    assert_int_equal(*gain, (p >> k) + up);
}

/* Five products: a plain one (0.7 x units per mdeg times 2^16 / 3 coordinates per x unit),
 * a tie (3/4 x unit per mdeg is 0xC0000000 2^-32, 2^35 / 15 rounds to 0x88888889 2^-19: the
 * product 0x19999999B 2^30 drops 31 bits, exactly 2^30, so 0xCCCCCCCD.8 rounds up), one whose
 * rounding carries into bit 32 (0xCFFFFFFF 2^-40 x units per mdeg times 2^35 / 13, rounded to
 * 0x9D89D89E 2^-19, is 0x3D89D89E below 2^63 in units of 2^-59, less than half of the 2^31
 * dropped: 2^32 2^-28, held as 2^31 2^-27), an exact one (0xFFFFFFFD 2^-40 times one
 * coordinate per x unit) and one that rounds to 2^32 - 1. Rounding up at every dropped bit
 * (a ceiling) fails the first. */
static void test_mapping_gain_is_the_nearest_product(void **state)
{
    (void)state;
    uint32_t gain;
    const sat_ratio_t plain = {7u, 10u};
    expect_nearest_product(3u, plain, &gain);
    const sat_ratio_t three_quarters = {3u, 4u};
    expect_nearest_product(15u, three_quarters, &gain);
    assert_int_equal(gain, 0xCCCCCCCEu);
    const sat_ratio_t carry = {0xCFFFFFFFu, 1ull << 40};
    expect_nearest_product(13u, carry, &gain);
    assert_int_equal(gain, 0x80000000u);
    const sat_ratio_t exact = {0xFFFFFFFDu, 1ull << 40};
    expect_nearest_product(1u << 16, exact, &gain);
    assert_int_equal(gain, 0xFFFFFFFDu);
    /* 0xBFFFFFFF 2^-40 times 0xAAAAAAAB 2^-17 (2^16 / 3) is 0x6AAAAAAB below 2^63 in units of
     * 2^-57: 0.83 of the 2^31 dropped, so it rounds to the largest gain, 2^32 - 1, no carry */
    const sat_ratio_t largest = {0xBFFFFFFFu, 1ull << 40};
    expect_nearest_product(3u, largest, &gain);
    assert_int_equal(gain, 0xFFFFFFFFu);
}

/* Products of the smallest mantissas, where few or no bits are dropped: x per mdeg
 * 1 / (2^62 - 1) and 3 / (2^62 - 1) are the gains 1 and 3 at the largest shift, 62; a
 * non-uniform table with x_frac_bits 31 has 2^31 coordinates per unit of input (gain 2^31,
 * shift 0). Their products, 2^31 2^-62 (32 bits: nothing dropped) and 3 2^31 2^-62 (33 bits:
 * one 0 dropped, 3 2^30 2^-61), are exact: at 3 2^-31 coordinates per mdeg |slip| 715827883
 * is the first to reach coordinate 1; the end (coordinate 2) is 1431655765.33 mdeg. And x per mdeg
 * 2^-49 into a uniform step of 1 (2^16 coordinates per x unit), 2^-33 coordinates per mdeg: the
 * product 2^13 2^-62 times 2^31 2^-15 would keep its 32 significant bits only at shift 64, so the
 * shift is held at 63 (2^30 2^-63): every int32 slip maps to coordinate 0. */
static void test_mapping_gain_of_the_smallest_mantissas(void **state)
{
    (void)state;
    sat_one_segment_t seg;
    const sat_lut_t *fine = sat_one_segment(
        &seg, (sat_one_segment_spec_t){.quantity = SAT_LUT_QTY_SLIP_TORQUE,
                                       .x_frac_bits = 31u,
                                       .slope_shift = 1u,
                                       .x_end = 2u,
                                       .y1 = 2000,
                                       .slope = 2000, /* 1000 y per x unit, in 2^-1 */
                                       .indexed = true});
    assert_int_equal(sat_lut_check(fine), SAT_OK);
    const sat_ratio_t end = {1u, 1u << 30}; /* 2^31 / 2^30 = x unit 2, the table's end */
    const uint64_t den = (1ull << 62) - 1u;
    sat_lut_model_t m;
    const sat_ratio_t one_unit = {1u, den};
    expect_accepted(&m, fine, one_unit, end, one);
    assert_int_equal(m.in_gain, 0x80000000u);
    assert_int_equal(m.in_shift, 62u);
    expect(&m, INT32_MAX, 0, 0u);     /* coordinate 0.99999... */
    expect(&m, INT32_MIN, -1000, 0u); /* |slip| 2^31: exactly coordinate 1 */
    const sat_ratio_t three_units = {3u, den};
    expect_accepted(&m, fine, three_units, end, one);
    assert_int_equal(m.in_gain, 0xC0000000u);
    assert_int_equal(m.in_shift, 61u);
    expect(&m, 715827882, 0, 0u);                       /* coordinate 0.99999... */
    expect(&m, 715827883, 1000, 0u);                    /* 1.00000000047 */
    expect(&m, -1431655765, -1000, 0u);                 /* 1.99999... */
    expect(&m, INT32_MAX, 2000, SAT_FLAG_OUT_OF_RANGE); /* beyond end_mdeg = 1431655765 */

    /* 1 / (2^62 - 1) into a uniform step of 65535 units of 2^-31 (2^47 / 65535 coordinates
     * per unit of input: the odd gain 2147516417 at shift 0): the product, 32 bits at shift
     * 62, is exact; |slip| 2147450880 = ceil(2^62 / 2147516417) is the first at coordinate 1,
     * 1/65536 of the step: y = 2^14, times 65536000 / 2^30 mN·m per y = 1000 mN·m */
    static const int32_t y_odd[2] = {0, Q30};
    const sat_lut_t odd = {.kind = SAT_LUT_UNIFORM,
                           .quantity = SAT_LUT_QTY_NORMALIZED,
                           .x_frac_bits = 31u,
                           .n = 2u,
                           .x_step = 65535u,
                           .x_end = 65535u,
                           .y = y_odd};
    const sat_ratio_t end_odd = {1u, 1u << 16};
    const sat_ratio_t per_y = {65536000u, 1u};
    expect_accepted(&m, &odd, one_unit, end_odd, per_y);
    assert_int_equal(m.in_gain, 2147516417u);
    assert_int_equal(m.in_shift, 62u);
    expect(&m, 2147450879, 0, 0u);
    expect(&m, 2147450880, 1000, 0u);
    expect(&m, -2147450880, -1000, 0u);

    static const int32_t yu[2] = {Q30 / 2, Q30};
    const sat_lut_t step1 = {.kind = SAT_LUT_UNIFORM,
                             .quantity = SAT_LUT_QTY_NORMALIZED,
                             .n = 2u,
                             .x_step = 1u,
                             .x_end = 1u,
                             .y = yu};
    const sat_ratio_t x_per_mdeg = {1u, 1ull << 49};
    const sat_ratio_t kNm = {1000u, 1u};
    expect_accepted(&m, &step1, x_per_mdeg, one, kNm);
    assert_int_equal(m.in_gain, 0x40000000u);
    assert_int_equal(m.in_shift, 63u);
    expect(&m, INT32_MAX, 500, 0u);
    expect(&m, INT32_MIN, -500, 0u);
}

/* An end one x unit past a non-uniform table's end is inside the tolerance: accepted, the
 * coordinate of the end is the table's end; two units past it is refused. */
static void test_end_one_unit_past_the_table(void **state)
{
    (void)state;
    static const int32_t y[3] = {0, 100, -100};
    static const uint32_t x[3] = {0u, 10u, 30u};
    static const int32_t slope[2] = {20, -20}; /* 10 and -10 y per x, shift 1 */
    const sat_lut_t non = {.kind = SAT_LUT_NONUNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .slope_shift = 1u,
                           .n = 3u,
                           .x_end = 30u,
                           .y = y,
                           .x = x,
                           .slope = slope};
    sat_lut_model_t m;
    const sat_ratio_t end31 = {31u, 1u};
    const sat_ratio_t end32 = {32u, 1u};
    expect_accepted(&m, &non, one, end31, one);
    expect(&m, 20, 0, 0u);
    expect(&m, 30, -100, 0u);
    expect(&m, 31, -100, 0u); /* inside the range (end_mdeg 31), the table's last value */
    expect(&m, -31, 100, 0u);
    expect(&m, 32, -100, SAT_FLAG_OUT_OF_RANGE);
    expect_refused(&non, one, end32, one);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_denominator_and_numerator_limits),
        cmocka_unit_test(test_end_coordinate_overflow),
        cmocka_unit_test(test_end_mdeg_products),
        cmocka_unit_test(test_bit_length_limits_at_their_edges),
        cmocka_unit_test(test_coordinate_per_mdeg_gain_limit),
        cmocka_unit_test(test_coordinate_per_x_unit_gain_limit),
        cmocka_unit_test(test_mapping_below_one_coordinate),
        cmocka_unit_test(test_mapping_gain_is_the_nearest_product),
        cmocka_unit_test(test_mapping_gain_of_the_smallest_mantissas),
        cmocka_unit_test(test_end_one_unit_past_the_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
