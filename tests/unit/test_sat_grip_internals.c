/* White-box tests of the private helpers of lib/src/sat_grip.c, lib/src/sat_scaled.c and
 * lib/src/sat_fixed.h at the ends of their domains, which the public functions reach only with
 * inputs a valid set or vehicle never gives (a gain above 2^32, a shift beyond 64 bits, a load
 * above 2^56, a divisor above 2^32): each source is compiled into this test (the statics are
 * visible), and each expected value is the exact rational the helper's comment defines,
 * evaluated here in unsigned __int128 or long double. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

/* the sources under test, their public functions included (this test links no copy of them) */
#include "sat_grip.c"
#include "sat_scaled.c"

#include "sat_grip_fixtures.h"

__extension__ typedef unsigned __int128 u128;

/* mant 2^-shift against num / den: mant in [2^31, 2^32) and num / den rounded to it, to the
 * nearest (ties up): |mant den - num 2^shift| <= den / 2 (shift >= 0), |mant 2^k den - num| <=
 * 2^k den / 2 (shift = -k), exactly in 128 bits */
/* xorshift64: one step of the tests' seeded streams (the state is the value) */
static uint64_t next_random(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}

static void check_gain(uint64_t num, uint64_t den)
{
    const sat_grip_gain_t g = sat_grip_gain_ratio(num, den);
    assert_true(g.mant >= 0x80000000u);
    const long double exact = (long double)num / (long double)den;
    const long double got = ldexpl((long double)g.mant, -g.shift);
    assert_true(fabsl(got - exact) <= ldexpl(exact, -31));
    u128 a;
    u128 b;
    u128 half;
    if (g.shift >= 0) {
        assert_true(g.shift <= 94);
        a = (u128)g.mant * den;
        b = (u128)num << (uint32_t)g.shift;
        half = (u128)den; /* 2 |a - b| <= den */
    } else {
        const uint32_t k = (uint32_t)(-g.shift);
        a = ((u128)g.mant * den) << k;
        b = num;
        half = (u128)den << k;
    }
    const u128 diff = (a > b) ? (a - b) : (b - a);
    assert_true(2u * diff <= half);
    /* a tie rounds up: 2 |a - b| = den only with a above */
    if ((2u * diff) == half) {
        assert_true(a > b);
    }
    /* the shift is the finest whose rounding fits 32 bits: one more, and num / den 2^(shift + 1)
     * rounds to 2^32 or above (2 num 2^(shift + 1) >= (2^33 - 1) den) */
    const int32_t finer = g.shift + 1;
    const u128 lhs = (finer >= 0) ? (((u128)num << (uint32_t)finer) << 1) : ((u128)num << 1);
    const u128 rhs = (finer >= 0) ? ((((u128)1u << 33) - 1u) * den)
                                  : (((((u128)1u << 33) - 1u) * den) << (uint32_t)(-finer));
    assert_true(lhs >= rhs);
}

static void test_gain_ratio_at_its_ends(void **state)
{
    (void)state;
    const sat_grip_gain_t zero = sat_grip_gain_ratio(0u, 7u);
    assert_int_equal(zero.mant, 0u);
    assert_int_equal(zero.shift, 0);
    check_gain(1u, 3u);                            /* the long division */
    check_gain((uint64_t)1u << 40, 1u);            /* a quotient above 2^32: shifted down */
    check_gain(((uint64_t)1u << 62) + 12345u, 3u); /* the same, rounded */
    check_gain(((uint64_t)1u << 33) - 1u, 1u);     /* rounds up to 2^32: mantissa 2^31, k + 1 */
    check_gain(((uint64_t)1u << 33) - 1u, 2u);     /* 2^32 - 1/2 rounds up to 2^32 */
    check_gain(1u, ((uint64_t)1u << 62) - 1u);     /* the smallest ratio */
    check_gain(0x7FFFFFFFu, 1u);                   /* 2^31 - 1: one more normalisation step */
    check_gain(0xFFFFFFFFu, 1u);                   /* 2^32 - 1: already normal, not rounded */
    check_gain(0x1FFFFFFFFu, 2u);                  /* 2^32 - 1/2: a tie above 2^32 - 1 */
    check_gain(((uint64_t)1u << 32) + 1u, 1u);     /* a quotient above 2^32: rounded down */
    check_gain(((uint64_t)1u << 32) + 1u, 2u);     /* 2^31 + 1/2: a tie in the long division */
    uint64_t x = 0x9E3779B97F4A7C15u;
    for (int i = 0; i < 20000; i++) {
        (void)next_random(&x);
        const uint64_t num = x >> (1u + (uint32_t)(i % 63));
        const uint64_t den = (((x * 0x2545F4914F6CDD1Du) >> 2) >> (uint32_t)(i % 61)) | 1u;
        check_gain(num | 1u, den);
    }
    /* 2^32 - 1/2 is exactly 2^31 2^1 after its rounding (half up) */
    const sat_grip_gain_t g = sat_grip_gain_ratio(((uint64_t)1u << 33) - 1u, 2u);
    assert_int_equal(g.mant, 0x80000000u);
    assert_int_equal(g.shift, -1);
}

/* min(cap, round(p / 2^t)), half up, exactly, for any t */
static uint64_t exact_round_shift(uint64_t p, int32_t t, uint64_t cap)
{
    u128 r;
    if (t <= 0) {
        r = (t < -64) ? (p != 0u ? ~(u128)0 : 0u) : ((u128)p << (uint32_t)(-t));
        if ((t < -64) || ((r >> (uint32_t)(-t)) != p)) {
            r = ~(u128)0;
        }
    } else if (t > 100) {
        r = 0u;
    } else {
        r = (((u128)p << 1) >> (uint32_t)t) + 1u;
        r >>= 1;
    }
    if (p == 0u) {
        r = 0u;
    }
    return (r < cap) ? (uint64_t)r : cap;
}

static void test_round_shift_for_every_shift(void **state)
{
    (void)state;
    const uint64_t ps[] = {0u,
                           1u,
                           3u,
                           0x7FFFFFFFFFFFFFFFu,
                           0x8000000000000000u,
                           0xFFFFFFFFFFFFFFFEu,
                           0x123456789ABCDEFu};
    const uint64_t caps[] = {(uint64_t)1u << 63, (uint64_t)1u << 40, 0xFFFFFFFFu}; /* <= 2^63 */
    for (size_t i = 0u; i < sizeof ps / sizeof ps[0]; i++) {
        for (size_t c = 0u; c < 2u; c++) {
            for (int32_t t = -70; t <= 70; t++) {
                assert_true(sat_grip_round_shift(ps[i], t, caps[c]) ==
                            exact_round_shift(ps[i], t, caps[c]));
            }
        }
    }
}

static void test_clamp_and_wide_log(void **state)
{
    (void)state;
    assert_true(sat_clamp_i64(-5, -3, 3) == -3);
    assert_true(sat_clamp_i64(5, -3, 3) == 3);
    assert_true(sat_clamp_i64(2, -3, 3) == 2);
    /* log2 of x up to 2^63 - 1: within 2^-24 / ln 2 + 1.08 2^-32 of log2(x), in Q32; the top
     * 24 bits rounded, 2^24 itself (all ones below the top) renormalised */
    const uint64_t xs[] = {1u,
                           0xFFFFFFu,
                           0x1FFFFFFu,
                           (uint64_t)1u << 56,
                           ((uint64_t)1u << 57) - 1u,
                           0x7FFFFFFFFFFFFFFFu,
                           0x00FFFFFF80000000u};
    for (size_t i = 0u; i < sizeof xs / sizeof xs[0]; i++) {
        uint32_t top = 0u;
        uint32_t shift = 0u;
        const int64_t l = sat_grip_log2_wide(xs[i], &top, &shift);
        assert_true(top <= SAT_LOG2_ARG_MAX);
        assert_true(top >= 1u);
        const long double want = log2l((long double)xs[i]) * 4294967296.0L;
        const long double bound =
            (ldexpl(1.0L, -24) / logl(2.0L) + 1.08L * ldexpl(1.0L, -32)) * 4294967296.0L;
        assert_true(fabsl((long double)l - want) <= bound);
        /* top 2^shift is x rounded to 24 bits */
        const long double back = ldexpl((long double)top, (int)shift);
        assert_true(fabsl(back - (long double)xs[i]) <= ldexpl(1.0L, (int)shift));
    }
    /* every bit length of x, at both ends of its octave and between: the top keeps 24
     * significant bits (2^23 <= top <= 2^24 once x >= 2^23, x itself below), the shift is
     * the fewest that bring x within 2^24 after rounding, and the log within its bound */
    for (uint32_t bits = 1u; bits <= 63u; bits++) {
        const uint64_t low = (uint64_t)1u << (bits - 1u);
        const uint64_t cases[3] = {low, low + (low >> 1) + 1u, low + (low - 1u)};
        for (size_t j = 0u; j < 3u; j++) {
            const uint64_t x = cases[j];
            uint32_t top = 0u;
            uint32_t shift = 0u;
            const int64_t l = sat_grip_log2_wide(x, &top, &shift);
            if (bits <= 24u) {
                assert_int_equal(shift, 0u);
                assert_true(top == x);
            } else {
                assert_true((top >= (1u << 23)) && (top <= (1u << 24)));
                assert_true((shift == bits - 24u) ||
                            ((shift == bits - 23u) && (top == (1u << 23))));
            }
            const long double want = log2l((long double)x) * 4294967296.0L;
            const long double bound =
                (ldexpl(1.0L, -24) / logl(2.0L) + 1.08L * ldexpl(1.0L, -32)) * 4294967296.0L;
            assert_true(fabsl((long double)l - want) <= bound);
        }
    }
}

/* round(theta 10 mu p.mant / (phi 2^(31 - p.exp))) half up, saturated at INT32_MAX */
static void test_scaled_values_beyond_their_shifts(void **state)
{
    (void)state;
    const sat_pow2_t huge = {0x80000000u, 40};  /* 2^40: t = 31 - 40 < 1 */
    const sat_pow2_t tiny = {0x80000000u, -40}; /* 2^-40: t = 71 > 64 */
    assert_int_equal(sat_scaled_theta(45000, 1500, 10000, huge), INT32_MAX);
    assert_int_equal(sat_scaled_theta(45000, 1500, 10000, tiny), 0);
    assert_int_equal(sat_scaled_c_theta(100000000, huge), INT32_MAX);
    /* within the shifts: the exact rounding */
    const sat_pow2_t one = {0x80000000u, 0}; /* 1.0 */
    assert_int_equal(sat_scaled_theta(4500, 1000, 10000, one), 4500);
    assert_int_equal(sat_scaled_c_theta(300000, one), 300000);
}

/* floor(2^16 n / d) for n <= d: the quotient in Q16, every normalisation step of d */
static void test_udiv_frac16_every_normalisation(void **state)
{
    (void)state;
    for (uint32_t bits = 1u; bits <= 62u; bits++) {
        const uint64_t d = ((uint64_t)1u << bits) - 1u;
        const uint64_t ns[] = {0u, d / 3u, d / 2u, d - 1u, d};
        for (size_t i = 0u; i < sizeof ns / sizeof ns[0]; i++) {
            const uint32_t got = sat_udiv_frac16(ns[i], d);
            const u128 want = ((u128)ns[i] << 16) / d;
            /* exact where d fits 32 bits; above, d and n are cut to 32 bits first, so the
             * quotient is within one of the exact one */
            const u128 diff = (got > want) ? (got - want) : (want - got);
            assert_true(diff <= ((bits > 32u) ? 1u : 0u));
        }
    }
}

/* a x >= b y against the 128-bit products, at random and at equality and one apart */
static void test_mul_ge_is_the_exact_comparison(void **state)
{
    (void)state;
    uint64_t r = 0x0123456789ABCDEFu;
    for (int i = 0; i < 50000; i++) {
        (void)next_random(&r);
        const uint64_t a = r >> (1u + (uint32_t)(i % 40));
        const uint32_t x = (uint32_t)(r >> 17) >> (uint32_t)(i % 31);
        const uint32_t y = (uint32_t)(r * 0x9E3779B97F4A7C15u >> 32) | 1u;
        /* b near a x / y: equal, one below and one above the products' tie */
        const uint64_t b0 = (uint64_t)(((u128)a * x) / y);
        for (uint64_t b = (b0 > 0u) ? (b0 - 1u) : 0u; b <= b0 + 1u; b++) {
            if (b >= ((uint64_t)1u << 63)) {
                continue;
            }
            const bool want = ((u128)a * x) >= ((u128)b * y);
            assert_int_equal(sat_mul_ge(a, x, b, y), want);
        }
    }
    /* the low words decide: a x = b y + 1 and a x = b y - 1 with equal high words */
    assert_true(sat_mul_ge(((uint64_t)1u << 40) + 1u, 3u, ((uint64_t)3u << 40) + 2u, 1u));
    assert_false(sat_mul_ge(((uint64_t)1u << 40) + 1u, 3u, ((uint64_t)3u << 40) + 4u, 1u));
    assert_true(
        sat_mul_ge(((uint64_t)1u << 62) + 5u, 0xFFFFFFFFu, ((uint64_t)1u << 62) + 5u, 0xFFFFFFFFu));
}

/* every field of the configuration at each end of its range is accepted (sat_grip_config_t),
 * one beyond refused; the confidence's d_0 = 999 only with d_1 = 1000 */
static void test_config_ranges_at_their_ends(void **state)
{
    (void)state;
    const sat_grip_config_t base = passenger_car;
    assert_true(sat_grip_config_ok(&base));
    for (size_t i = 0u; i < SAT_GRIP_CONFIG_RANGES; i++) {
        const sat_grip_config_range_t *f = &sat_grip_config_ranges[i];
        const int32_t values[4] = {f->lo, f->hi, f->lo - 1, f->hi + 1};
        for (size_t k = 0u; k < 4u; k++) {
            sat_grip_config_t c = base;
            (void)memcpy((unsigned char *)&c + f->offset, &values[k], sizeof values[k]);
            assert_int_equal(sat_grip_config_ok(&c), k < 2u);
        }
    }
    sat_grip_config_t c = base;
    c.conf_deficit_lo_e3 = 999;
    c.conf_deficit_hi_e3 = 1000;
    assert_true(sat_grip_config_ok(&c));
    c.conf_deficit_hi_e3 = 999;
    assert_false(sat_grip_config_ok(&c));
}

/* the wide log's top is x rounded (half up) at its shift, exactly: (x + 2^(s - 1)) >> s, or
 * 2^23 at s when that rounding gave 2^24 one shift below; every bit length, at random */
static void test_wide_log_top_rounds_exactly(void **state)
{
    (void)state;
    uint64_t r = 0xD1B54A32D192ED03u;
    for (uint32_t bits = 1u; bits <= 63u; bits++) {
        for (int i = 0; i < 400; i++) {
            (void)next_random(&r);
            const uint64_t low = (uint64_t)1u << (bits - 1u);
            const uint64_t x = low | (r & (low - 1u));
            uint32_t top = 0u;
            uint32_t shift = 0u;
            (void)sat_grip_log2_wide(x, &top, &shift);
            const uint64_t want =
                (shift == 0u) ? x : ((x + ((uint64_t)1u << (shift - 1u))) >> shift);
            if (want != top) {
                /* renormalised: one shift below gave 2^24 */
                assert_true(shift >= 2u);
                assert_int_equal(top, 1u << 23);
                assert_true(((x + ((uint64_t)1u << (shift - 2u))) >> (shift - 1u)) == (1u << 24));
            }
            assert_true(top <= (1u << 24));
            /* the fewest shifts: one less would leave more than 24 bits after the rounding */
            if (shift > 0u) {
                const uint32_t less = shift - 1u;
                const uint64_t wider =
                    (less == 0u) ? x : ((x + ((uint64_t)1u << (less - 1u))) >> less);
                assert_true((wider > (1u << 24)) || (top == (1u << 23)));
            }
        }
    }
}

/* round(l / 64), half up, for -2^37 < l < 2^37 - 32: the ties, their neighbours, the ends */
static void test_q26_rounds_half_up(void **state)
{
    (void)state;
    const int64_t ls[] = {0,
                          31,
                          32,
                          33,
                          -31,
                          -32,
                          -33,
                          95,
                          96,
                          -96,
                          -97,
                          ((int64_t)1 << 37) - 33,
                          -((int64_t)1 << 37) + 1,
                          123456789,
                          -123456789};
    for (size_t i = 0u; i < sizeof ls / sizeof ls[0]; i++) {
        const int64_t l = ls[i];
        /* floor((l + 32) / 64) in exact integer arithmetic */
        const int64_t t = l + 32;
        const int64_t want = (t >= 0) ? (t / 64) : -((-t + 63) / 64);
        assert_true(sat_grip_q26(l) == want);
    }
}

/* mu_hat + c (mu_raw - mu_hat) / 10, the step rounded half away from zero: exactly, ties too */
static void test_mu_step_rounds_exactly(void **state)
{
    (void)state;
    /* d = 5 at c = 1: a step of exactly 1/2, rounded to 1 */
    assert_int_equal(sat_grip_mu_step(1000, 1005u, 0x10000u), 1001);
    assert_int_equal(sat_grip_mu_step(1005, 1000u, 0x10000u), 1004);
    assert_int_equal(sat_grip_mu_step(1000, 1004u, 0x10000u), 1000);
    uint64_t r = 0xA0761D6478BD642Fu;
    for (int i = 0; i < 100000; i++) {
        (void)next_random(&r);
        const int32_t mu_hat = (int32_t)(SAT_MU_LO + (uint32_t)(r % (SAT_MU_HI - SAT_MU_LO)));
        const uint32_t mu_raw = SAT_MU_LO + (uint32_t)((r >> 31) % (SAT_MU_HI - SAT_MU_LO));
        const uint32_t c = (uint32_t)(r >> 47) % 0x10001u;
        const int64_t d = (int64_t)mu_raw - mu_hat;
        const u128 t = (u128)(uint64_t)((d < 0) ? -d : d) * c;
        const int64_t inc = (int64_t)((t * 2u + 655360u) / 1310720u); /* round(t / (10 2^16)) */
        assert_true(sat_grip_mu_step(mu_hat, mu_raw, c) ==
                    ((d < 0) ? (mu_hat - inc) : (mu_hat + inc)));
    }
}

/* v alpha_r: round(|alpha_r| v 125 / 2048) half up, exactly, with the residues 1023 and 1024
 * of |alpha_r| v 125 mod 2048 among the cases */
static void test_slip_times_speed_rounds_exactly(void **state)
{
    (void)state;
    uint64_t near[2] = {0u, 0u};
    for (uint64_t vs = 0u; vs < 2048u; vs++) {
        const uint64_t res = (vs * 125u) % 2048u;
        if (res == 1023u) {
            near[0] = vs;
        }
        if (res == 1024u) {
            near[1] = vs;
        }
    }
    for (size_t k = 0u; k < 2u; k++) {
        const int64_t got = sat_grip_slip_times_speed(near[k], 1);
        assert_true(got == (int64_t)(((near[k] * 125u) * 2u + 2048u) / 4096u));
    }
    uint64_t r = 0x94D049BB133111EBu;
    for (int i = 0; i < 20000; i++) {
        (void)next_random(&r);
        const uint64_t slip = (r >> 33) & 0x7FFFFFFFu;
        const int32_t v = (int32_t)((r >> 7) % 10001u);
        const u128 vs125 = (u128)slip * (uint32_t)v * 125u;
        assert_true(sat_grip_slip_times_speed(slip, v) == (int64_t)((vs125 * 2u + 2048u) / 4096u));
    }
}

/* a share brought to the larger exponent: floor(share / 2^gap), 0 from a gap of 32 on */
static void test_share_down_at_every_gap(void **state)
{
    (void)state;
    for (int32_t gap = 0; gap <= 40; gap++) {
        const uint64_t want = (gap < 64) ? ((uint64_t)0xFFFFFFFFu >> (uint32_t)gap) : 0u;
        assert_true(sat_grip_share_down(0xFFFFFFFFu, gap) == want);
        assert_true(sat_grip_share_down(0x80000000u, gap) ==
                    (((uint64_t)0x80000000u >> (uint32_t)gap)));
    }
}

/* the observer's pull (v_y,r - v_y) / 50: rounded half up below 2^32 - 256 U_v, to 2^10 U_v
 * above; with a_y and r 0 the step is the pull alone */
static void test_observer_pull(void **state)
{
    (void)state;
    sat_grip_t g;
    (void)memset(&g, 0, sizeof g);
    const sat_grip_input_t in = {2000, 0, 0, 0, 0, 0};
    const int64_t diffs[] = {24, 25, 26, 74, 75, -24, -25, -75, 0xFFFFFEFFu, -(int64_t)0xFFFFFEFFu};
    for (size_t i = 0u; i < sizeof diffs / sizeof diffs[0]; i++) {
        g.vy_uv = 0;
        sat_grip_observe(&g, &in, diffs[i]);
        const int64_t m = (diffs[i] < 0) ? -diffs[i] : diffs[i];
        const int64_t pull = (m + 25) / 50;
        assert_true(g.vy_uv == ((diffs[i] < 0) ? -pull : pull));
    }
    const int64_t far[] = {0xFFFFFF00u, (int64_t)1 << 40, -((int64_t)1 << 40) - 12345};
    for (size_t i = 0u; i < sizeof far / sizeof far[0]; i++) {
        g.vy_uv = 0;
        sat_grip_observe(&g, &in, far[i]);
        const int64_t m = (far[i] < 0) ? -far[i] : far[i];
        const int64_t pull = ((m >> 10) / 50) << 10;
        assert_true(g.vy_uv == ((far[i] < 0) ? -pull : pull));
    }
}

/* step 11's warning: eta >= eta_warn exactly, |F_yf| SAT_MU_SCALE / 16 1000 >= mu_hat F_zf
 * eta_warn, on both sides of the threshold (within 1/1000 of it too) */
static void test_grip_used_warns_at_its_threshold(void **state)
{
    (void)state;
    sat_grip_t g;
    (void)memset(&g, 0, sizeof g);
    g.cfg.warn_grip_used_e3 = 800;
    g.mu_hat_mu = 671088640; /* 1.0 */
    sat_grip_axle_t a = {0, 16 * 4000, 16 * 4000, 16 * 4000};
    /* eta = |F_yf| / (8000 N): 0.8 at 6400 N = 1638400 (1/256 N); 0.7992 at 6393.6 N */
    for (int32_t f = 1636000; f <= 1639000; f += 7) {
        for (int sign = -1; sign <= 1; sign += 2) {
            a.fyf_q8 = sign * f;
            const u128 num = (u128)(uint32_t)f * (671088640u >> 4) * 1000u;
            const u128 den = (u128)671088640u * (2u * 16u * 4000u) * 800u;
            assert_int_equal(sat_grip_used(&g, &a), num >= den);
        }
    }
}

/* lin_per_slip is 2 K_t C_theta / 3 in 2^-16 0.1 N·m per udeg (sat/sat_grip.h): K_t C_theta
 * = k_t_e4 c / 10^7 N·m/deg = k_t_e4 c / 10^12 0.1 N·m per udeg, so the gain of
 * 2^17 k_t_e4 c / (3 10^12), rounded as sat_grip_gain_ratio() rounds every ratio (its own
 * test above), over a seeded stream of K_t and C_theta */
static void test_lin_per_slip_from_its_units(void **state)
{
    (void)state;
    sat_grip_t g;
    assert_int_equal(sat_grip_init(&g, &passenger_tire, &passenger_car), SAT_OK);
    uint64_t r = 0x9FB21C651E98DF25u;
    for (int i = 0; i < 50000; i++) {
        g.tire.nominal.k_t_e4 = (int32_t)(SAT_PARAM_K_T_MIN + (int32_t)(next_random(&r) % 15001u));
        g.tire.nominal.c_theta_mNm_per_deg =
            (int32_t)(1u + (uint32_t)(next_random(&r) % 100000000u));
        sat_grip_tire_gains(&g);
        const uint64_t kc = (uint64_t)(uint32_t)g.tire.nominal.k_t_e4 *
                            (uint64_t)(uint32_t)g.tire.nominal.c_theta_mNm_per_deg;
        const sat_grip_gain_t want = sat_grip_gain_ratio(kc << 17, 3000000000000u);
        assert_int_equal(g.lin_per_slip.mant, want.mant);
        assert_int_equal(g.lin_per_slip.shift, want.shift);
    }
}

/* sat_scaled_c_theta() at the smallest shift that still computes: c = 1 at the scale 2^30
 * (mant 2^31, exp 30) is 2^30, not saturated; from exp 31 on it saturates */
static void test_scaled_c_theta_at_its_last_shift(void **state)
{
    (void)state;
    const sat_pow2_t p30 = {0x80000000u, 30};
    const sat_pow2_t p31 = {0x80000000u, 31};
    assert_int_equal(sat_scaled_c_theta(1, p30), 1 << 30);
    assert_int_equal(sat_scaled_c_theta(1, p31), INT32_MAX);
    assert_int_equal(sat_scaled_c_theta(2, p30), INT32_MAX); /* 2^31: saturated */
}

/* Step 2: r_dot_f moves by (target - r_dot_f) / 6 rounded half away from zero, floor((2 |d|
 * + 6) / 12) with the sign of d, exactly, ties (|d| = 6 k + 3) included */
static void test_yaw_acc_step_rounds_half_away(void **state)
{
    (void)state;
    sat_grip_t g;
    memset(&g, 0, sizeof g);
    uint64_t r = 0x2545F4914F6CDD1Du;
    uint32_t ties = 0u;
    for (int i = 0; i < 100000; i++) {
        /* the ranges of its comment: |r - r_prev| <= 36000 (3.6e6 after the 100), |r_dot_f| <=
         * 9.2e8 */
        const int32_t prev = (int32_t)(next_random(&r) % 72001u) - 36000;
        const int32_t now = prev + ((int32_t)(next_random(&r) % 72001u) - 36000);
        int32_t acc = (int32_t)(next_random(&r) % 1840000001u) - 920000000;
        if ((i & 3) == 0) {
            /* a tie: target - acc = 6 k + 3 */
            const int64_t target = (int64_t)(now - prev) * 25600;
            const int64_t d = target - acc;
            acc = (int32_t)(acc + ((d % 6) + 6) % 6 - 3);
        }
        g.yaw_rate_prev_cdegps = prev;
        g.yaw_acc_q8 = acc;
        sat_grip_yaw_acc(&g, now);
        const int64_t d = ((int64_t)(now - prev) * 25600) - acc;
        const int64_t mag = (d < 0) ? -d : d;
        const int64_t step = ((2 * mag) + 6) / 12;
        ties += ((mag % 6) == 3) ? 1u : 0u;
        assert_true((int64_t)g.yaw_acc_q8 == (int64_t)acc + ((d < 0) ? -step : step));
        assert_int_equal(g.yaw_rate_prev_cdegps, now);
    }
    assert_true(ties > 20000u);
}

/* A rear axle of a seeded stream: mu_hat in g, the load F_zr (1/16 N) in *fzr_q4; returns the
 * grip mu_hat F_zr in the units of sat_grip_rear_slip() */
static uint64_t draw_rear_axle(sat_grip_t *g, uint64_t *r, int32_t *fzr_q4)
{
    g->mu_hat_mu = (int32_t)(SAT_MU_LO + (uint32_t)(next_random(r) % (SAT_MU_HI - SAT_MU_LO)));
    *fzr_q4 = (int32_t)(16u * (500u + (uint32_t)(next_random(r) % 20000u)));
    return (uint64_t)(uint32_t)g->mu_hat_mu * (uint32_t)*fzr_q4;
}

/* round(G' (1 - c) m / 2^(32 + t)) half up with the sign of F_yr, in 128-bit arithmetic: G' the
 * grip's top bits (sat_grip_log2_wide), m the set's gain mantissa, 1 - c in Q31 */
static int64_t rear_slip_want(const sat_grip_t *g, uint64_t grip, uint64_t one_minus_c,
                              int32_t fyr_q8)
{
    uint32_t top;
    uint32_t shift;
    (void)sat_grip_log2_wide(grip, &top, &shift);
    const u128 prod = (u128)((uint64_t)top * one_minus_c) * g->rear_slip_per_grip.mant;
    const uint64_t hi = (uint64_t)(prod >> 32);
    const int32_t t = (g->rear_slip_per_grip.shift + 31) - 32 - (int32_t)shift;
    assert_true((t > 0) && (t < 64)); /* the passenger car's: within round_shift's range */
    uint64_t mag = ((hi >> (uint32_t)(t - 1)) + 1u) >> 1;
    mag = (mag < INT32_MAX) ? mag : INT32_MAX;
    return (fyr_q8 < 0) ? -(int64_t)mag : (int64_t)mag;
}

/* Step 5 on a sliding rear axle (|F_yr| >= 0.99 mu_hat F_zr: 1 - c = SAT_REAR_SLIDE_Q31, no
 * logarithm of the rest): sat_grip_rear_slip() is rear_slip_want(), exactly, at every load and
 * mu_hat of a seeded stream */
static void test_rear_slip_on_a_sliding_axle_is_exact(void **state)
{
    (void)state;
    sat_grip_t g;
    assert_int_equal(sat_grip_init(&g, &passenger_tire, &passenger_car), SAT_OK);
    uint64_t r = 0x5851F42D4C957F2Du;
    uint32_t checked = 0u;
    for (int i = 0; i < 20000; i++) {
        int32_t fzr_q4;
        const uint64_t grip = draw_rear_axle(&g, &r, &fzr_q4);
        /* the smallest |F_yr| (1/256 N) with 100 force >= 99 grip, and up to 2x that */
        const uint64_t unit = SAT_MU_SCALE >> 4;
        const uint64_t fmin = ((99u * grip) + (100u * unit) - 1u) / (100u * unit);
        const uint64_t f = fmin + (next_random(&r) % (fmin + 1u));
        if (f > (uint64_t)INT32_MAX) {
            continue;
        }
        const int32_t fyr_q8 = ((i & 1) != 0) ? -(int32_t)f : (int32_t)f;
        assert_true(sat_grip_rear_slip(&g, fyr_q8, fzr_q4) ==
                    rear_slip_want(&g, grip, SAT_REAR_SLIDE_Q31, fyr_q8));
        checked++;
    }
    assert_true(checked > 19000u);
}

/* Step 5 below sliding (|F_yr| < 0.99 mu_hat F_zr): 1 - c = 1 - ((G - F) / G)^(1/3) in Q31,
 * taken from c = mant 2^-31 2^exp exactly as 2^31 - (mant >> -exp) (0 where c rounds to 1),
 * then rear_slip_want(); c's logarithms and power are those of the estimator (their own tests
 * check them) */
static void test_rear_slip_below_sliding_is_exact(void **state)
{
    (void)state;
    sat_grip_t g;
    assert_int_equal(sat_grip_init(&g, &passenger_tire, &passenger_car), SAT_OK);
    uint64_t r = 0x2545F4914F6CDD1Du;
    uint32_t checked = 0u;
    uint32_t partial = 0u;
    for (int i = 0; i < 20000; i++) {
        int32_t fzr_q4;
        const uint64_t grip = draw_rear_axle(&g, &r, &fzr_q4);
        const uint64_t unit = SAT_MU_SCALE >> 4;
        /* below the smallest |F_yr| with 100 force >= 99 grip */
        const uint64_t fmin = ((99u * grip) + (100u * unit) - 1u) / (100u * unit);
        const uint64_t f = next_random(&r) % fmin;
        if ((f > (uint64_t)INT32_MAX) || ((100u * f * unit) >= (99u * grip))) {
            continue;
        }
        const int32_t fyr_q8 = ((i & 1) != 0) ? -(int32_t)f : (int32_t)f;
        uint32_t top;
        uint32_t shift;
        const int64_t log_grip = sat_grip_log2_wide(grip, &top, &shift);
        const int64_t log_rest = sat_grip_log2_wide(grip - (f * unit), &top, &shift);
        const sat_pow2_t c = sat_pow2_of(
            sat_pow_exponent_fast_q28(SAT_THIRD_Q28, sat_grip_q26(log_rest - log_grip), false));
        uint64_t one_minus_c = 0u;
        if ((c.exp < 0) && (c.exp > -32)) {
            one_minus_c = (1ULL << 31) - ((uint64_t)c.mant >> (uint32_t)-c.exp);
            partial++;
        }
        assert_true(sat_grip_rear_slip(&g, fyr_q8, fzr_q4) ==
                    rear_slip_want(&g, grip, one_minus_c, fyr_q8));
        checked++;
    }
    assert_true(checked > 19000u);
    assert_true(partial > 18000u); /* 0 < 1 - c: the branch of the subtraction */
}

/* steps 9-10: where the measured torque is at or above (1 - d_0) of the linear one the
 * confidence is 0, mu_hat holds exactly and no past-the-peak is reported, even beyond theta_A */
static void test_no_confidence_holds_mu_and_reports_no_peak(void **state)
{
    (void)state;
    sat_grip_t g;
    assert_int_equal(sat_grip_init(&g, &passenger_tire, &passenger_car), SAT_OK);
    const sat_grip_axle_t a = {100000, g.load_static_q4, g.load_static_q4, g.load_static_q4};
    const uint32_t d = 6000000u; /* 6 deg: beyond theta_A = 4 deg at mu 1 */
    uint32_t conf = 1u;
    const int32_t mu = g.mu_hat_mu;
    /* the torque of the linear model, 2 K_t C_theta d / 3 per wheel, is 2 1.1 55 6 / 3 N·m =
     * 242 N·m: 2420 0.1 N·m per wheel, 4840 for both; 32767 is far above it */
    assert_false(sat_grip_estimate(&g, &a, d, 32767u, &conf));
    assert_int_equal(conf, 0u);
    assert_int_equal(g.mu_hat_mu, mu);
    assert_int_equal(sat_grip_confidence(&g, (uint64_t)1000u << 16, 1000u), 0u); /* M_m = M_lin */
    /* at the same slip a torque well below the linear one is informative and past the peak */
    assert_true(sat_grip_estimate(&g, &a, d, 1000u, &conf));
    assert_true(conf > 0u);
}

/* the answer's conversions: mu in _mu to 0.001, a Q16 fraction to 0.001, Q8 / Q4 newtons to
 * 1 N, each round half up (the newtons half away from zero), exactly, ties included */
static void test_answer_conversions_round_exactly(void **state)
{
    (void)state;
    /* mu: round(mu 1000 / SAT_MU_SCALE), SAT_MU_SCALE = 671088640; 0.0005 is a tie */
    const int32_t mus[] = {0, 335544, 335545, 671088640, 1006632960, 33554432, 671088640 + 335544};
    for (size_t i = 0u; i < sizeof mus / sizeof mus[0]; i++) {
        const uint64_t want = (((uint64_t)(uint32_t)mus[i] * 2000u) + 671088640u) / 1342177280u;
        assert_true(sat_mu_to_e3(mus[i]) == (int32_t)want);
    }
    for (uint32_t x = 0u; x <= 0x10000u; x++) {
        assert_true(sat_q16_to_e3(x) == (int32_t)(((x * 2000u) + 65536u) / 131072u));
    }
    const int32_t qs[] = {0,    127, 128, 129,  -127,       -128,
                          -129, 383, 384, -384, 2147483647, -2147483647};
    for (size_t i = 0u; i < sizeof qs / sizeof qs[0]; i++) {
        const int64_t a = (qs[i] < 0) ? -(int64_t)qs[i] : qs[i];
        const int64_t n8 = (a + 128) / 256;
        const int64_t n4 = (a + 8) / 16;
        assert_true(sat_fixed_to_N(qs[i], 8u) == ((qs[i] < 0) ? -n8 : n8));
        if (a < ((int64_t)1 << 30)) {
            assert_true(sat_fixed_to_N(qs[i], 4u) == ((qs[i] < 0) ? -n4 : n4));
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gain_ratio_at_its_ends),
        cmocka_unit_test(test_round_shift_for_every_shift),
        cmocka_unit_test(test_clamp_and_wide_log),
        cmocka_unit_test(test_scaled_values_beyond_their_shifts),
        cmocka_unit_test(test_udiv_frac16_every_normalisation),
        cmocka_unit_test(test_mul_ge_is_the_exact_comparison),
        cmocka_unit_test(test_config_ranges_at_their_ends),
        cmocka_unit_test(test_wide_log_top_rounds_exactly),
        cmocka_unit_test(test_q26_rounds_half_up),
        cmocka_unit_test(test_mu_step_rounds_exactly),
        cmocka_unit_test(test_slip_times_speed_rounds_exactly),
        cmocka_unit_test(test_share_down_at_every_gap),
        cmocka_unit_test(test_observer_pull),
        cmocka_unit_test(test_grip_used_warns_at_its_threshold),
        cmocka_unit_test(test_lin_per_slip_from_its_units),
        cmocka_unit_test(test_scaled_c_theta_at_its_last_shift),
        cmocka_unit_test(test_yaw_acc_step_rounds_half_away),
        cmocka_unit_test(test_rear_slip_on_a_sliding_axle_is_exact),
        cmocka_unit_test(test_rear_slip_below_sliding_is_exact),
        cmocka_unit_test(test_no_confidence_holds_mu_and_reports_no_peak),
        cmocka_unit_test(test_answer_conversions_round_exactly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
