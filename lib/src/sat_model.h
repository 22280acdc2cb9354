/*
 * sat_model.h - what the model sources of lib/ share (private): the common start of a model
 * init from a parameter set, and the short path of each model's evaluation, inline in the
 * model's own eval function and in sat_tire_eval() (no call, no copy of the result), with the
 * rest of each evaluation (the long path) in the model's source.
 *
 * Layering: sits on top of the public API (sat/sat.h, for sat_params_validate()); included by
 * the model sources sat_analytic.c, sat_empirical.c, sat_lut.c and sat_tire.c only, never by
 * sat_params.c, whose validation it calls, nor by any header. See sat/sat.h's overview for
 * the whole graph.
 */
#ifndef SAT_MODEL_H
#define SAT_MODEL_H

#include <stddef.h>
#include <string.h>

#include "sat/sat.h"

/*
 * The common start of every model init from a parameter set: NULL check, zero-fill of the
 * model (so that a failed init leaves a model that evaluates to 0 / invalid), whole-set
 * validation. Returns SAT_ERR_NULL (m NULL), or sat_params_validate()'s result.
 */
static inline sat_status_t sat_model_init_begin(void *m, size_t size, const sat_params_t *p)
{
    if (m == NULL) {
        return SAT_ERR_NULL;
    }
    (void)memset(m, 0, size);
    return sat_params_validate(p);
}

/*
 * sat_lut_model_init() without its sat_lut_check(), for a table that has passed it already and
 * a zero-filled m: the library's own normalized tables (const, checked by the unit tests:
 * test_sat_lut's check of sat_lut_parabola_norm and sat_lut_smiley_horne_norm) and a measured
 * table that sat_measured_init() has just checked, so that an init checks no table twice.
 * Returns as sat_lut_model_init() does for a checked table (sat_lut.c).
 */
sat_status_t sat_lut_model_setup(sat_lut_model_t *m, const sat_lut_t *lut, sat_ratio_t x_per_mdeg,
                                 sat_ratio_t end, sat_ratio_t mNm_per_y);

/*
 * The high words of products, the one multiplication of the evaluations: one UMULL (and one
 * UMLAL) where the core has them; on ARMv6-M and ARMv8-M Baseline (Cortex-M0, M0+, M23: no
 * 32 x 32 -> 64-bit multiply) 16 x 16 -> 32-bit products instead of calls of libgcc's
 * 64 x 64-bit __aeabi_lmul, the same values.
 */
#if defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_8M_BASE__)
#define SAT_MUL_16X16 1
#endif

/* floor(a * b / 2^32) */
static inline uint32_t sat_mulhi_u32(uint32_t a, uint32_t b)
{
#ifdef SAT_MUL_16X16
    const uint32_t a0 = a & 0xFFFFu;
    const uint32_t a1 = a >> 16;
    const uint32_t b0 = b & 0xFFFFu;
    const uint32_t b1 = b >> 16;
    const uint32_t s1 = (a0 * b1) + ((a0 * b0) >> 16); /* < 2^32 - 2^16 */
    const uint32_t s2 = (s1 & 0xFFFFu) + (a1 * b0);    /* < 2^32 - 2^16 */
    return (a1 * b1) + (s1 >> 16) + (s2 >> 16);
#else
    return (uint32_t)(((uint64_t)a * b) >> 32);
#endif
}

/* floor(u * g / 2^64) for u < 2^31 and g = g_hi * 2^32 + g_lo < 2^64 */
static inline uint32_t sat_mulhi_u32_u64(uint32_t u, uint32_t g_lo, uint32_t g_hi)
{
    const uint32_t c = sat_mulhi_u32(u, g_lo); /* < 2^31 */
#ifdef SAT_MUL_16X16
    /* floor((u * g_hi + c) / 2^32): c enters with the low product */
    const uint32_t u0 = u & 0xFFFFu;
    const uint32_t u1 = u >> 16; /* < 2^15 */
    const uint32_t b0 = g_hi & 0xFFFFu;
    const uint32_t b1 = g_hi >> 16;
    const uint32_t t = u0 * b0;
    const uint32_t carry = ((t & 0xFFFFu) + (c & 0xFFFFu)) >> 16;
    const uint32_t s1 = (u0 * b1) + (t >> 16) + (c >> 16) + carry; /* < 2^32 */
    const uint32_t s2 = (s1 & 0xFFFFu) + (u1 * b0);                /* < 2^32 */
    return (u1 * b1) + (s1 >> 16) + (s2 >> 16);
#else
    return (uint32_t)((((uint64_t)u * g_hi) + c) >> 32);
#endif
}

/* floor((a * b + 2^31) / 2^32) for a < 2^31 */
static inline uint32_t sat_mulhi_round_u32(uint32_t a, uint32_t b)
{
#ifdef SAT_MUL_16X16
    const uint32_t a0 = a & 0xFFFFu;
    const uint32_t a1 = a >> 16; /* < 2^15 */
    const uint32_t b0 = b & 0xFFFFu;
    const uint32_t b1 = b >> 16;
    /* the half, 2^31 = 2^15 * 2^16, enters at bit 16 */
    const uint32_t s1 = (a0 * b1) + ((a0 * b0) >> 16) + 0x8000u; /* < 2^32 - 2^15 */
    const uint32_t s2 = (s1 & 0xFFFFu) + (a1 * b0);              /* < 2^32 */
    return (a1 * b1) + (s1 >> 16) + (s2 >> 16);
#else
    return (uint32_t)((((uint64_t)a * b) + 0x80000000u) >> 32);
#endif
}

/* floor((a * f + 2^15) / 2^16) for a < 2^31 and f = c mod 2^16 (the low half of c: a table
 * coordinate's fraction) */
static inline uint32_t sat_mul_round16(uint32_t a, uint32_t c)
{
#ifdef SAT_MUL_16X16
    /* a * f = (a >> 16) * f * 2^16 + (a & 0xFFFF) * f: the first term is whole */
    const uint32_t f = c & 0xFFFFu;
    return ((a >> 16) * f) + ((((a & 0xFFFFu) * f) + 0x8000u) >> 16);
#else
    return sat_mulhi_round_u32(a, c << 16); /* f 2^16, the high half dropped */
#endif
}

/*
 * The analytical model (13)-(14) beyond its short path (sat_analytic.c), for sat_tire_eval():
 * *out = sat_analytic_eval(m, slip_mdeg) for any m, slip; returns SAT_OK.
 */
sat_status_t sat_analytic_eval_long(const sat_analytic_t *m, int32_t slip_mdeg, sat_torque_t *out);

/* |slip| without overflow, INT32_MIN included */
static inline uint32_t sat_slip_abs(int32_t slip_mdeg)
{
    return (slip_mdeg < 0) ? (0u - (uint32_t)slip_mdeg) : (uint32_t)slip_mdeg;
}

/*
 * The short path of sat_analytic_eval(), for m != NULL and d = |slip| < m->fast_end (the
 * rest: a |slip| beyond theta_B of a model with fast_end set has the value at theta_B, 0,
 * everything else is the long path of sat_analytic.c). With e = d - theta_A (mod 2^32, so that
 * e * e is its square in either zone), u = L^2 - e^2, P = u * gain and s = 65 + shift:
 * floor(P / 2^64) is the high word of one multiply-accumulate (u * gain_hi onto the high word
 * of u * gain_lo), and halves = floor(P / 2^64) >> shift = floor(P / 2^(s - 1)), so the
 * torque floor(P / 2^s + 1/2) is (halves + 1) >> 1 and the rounding went away from zero when
 * halves is odd.
 */
static inline sat_torque_t sat_analytic_short(const sat_analytic_t *m, uint32_t d,
                                              int32_t slip_mdeg)
{
    const uint32_t ta = (uint32_t)m->theta_a_mdeg;
    const sat_analytic_zone_t *z = (d > ta) ? &m->zone[1] : &m->zone[0];
    const uint32_t e = d - ta;
    const uint32_t u = z->len2 - (e * e); /* <= L^2 < 2^31 */
    /* floor(P / 2^(s - 1)) < 2^31 */
    const uint32_t halves = sat_mulhi_u32_u64(u, z->gain_lo, z->gain_hi) >> z->shift;
    const uint32_t away = halves & 1u;
    const uint32_t half_up = (halves >> 1) + away; /* (halves + 1) >> 1 */
    const int32_t mag = (int32_t)half_up;
    sat_torque_t out;
    out.torque_mNm = (slip_mdeg < 0) ? -mag : mag;
    out.flags = 0u;
    out.rounded_away = (uint8_t)away;
    return out;
}

/*
 * A lookup-table model beyond its short path (sat_lut.c), for sat_tire_eval():
 * *out = sat_lut_model_eval(m, slip_mdeg) for any m, slip; returns SAT_OK.
 */
sat_status_t sat_lut_model_eval_long(const sat_lut_model_t *m, int32_t slip_mdeg,
                                     sat_torque_t *out);

/*
 * The scaling of the short path: the torque of the table value y (|y| within the bound
 * sat_lut_model_init checked), h = floor(|y| * out_gain / 2^(out_shift - 1)), so the torque
 * floor(|y| * out_gain / 2^out_shift + 1/2) is (h + 1) >> 1, rounded away when h is odd.
 */
static inline sat_torque_t sat_lut_model_scale(const sat_lut_model_t *m, int32_t y,
                                               int32_t slip_mdeg, uint8_t flags)
{
    const uint32_t ay = (y < 0) ? (0u - (uint32_t)y) : (uint32_t)y;
    const uint32_t h = sat_mulhi_u32(ay << m->out_pre, m->out_gain) >> m->out_post;
    const uint32_t away = h & 1u;
    const uint32_t half_up = (h >> 1) + away; /* (h + 1) >> 1 */
    const int32_t mag = (int32_t)half_up;
    sat_torque_t out;
    out.torque_mNm = ((y < 0) != (slip_mdeg < 0)) ? -mag : mag;
    out.flags = flags;
    out.rounded_away = (uint8_t)away;
    return out;
}

/*
 * The short path of sat_lut_model_eval(), for m != NULL and d = |slip| < m->fast_end (and
 * sat_lut_model_end() beyond the range where end_last is set; the rest is the long path of
 * sat_lut.c). sat_lut_model_init() set fast_end only where it
 * gives the long path's values with 32-bit arithmetic: |slip| inside the range, below the
 * clamp at c_end and (in_shift < 32) below 2^in_shift; the table's steps and the largest
 * |y| within the limits it checked (so no 64-bit product, no saturation). The coordinate
 * c = floor(|slip| * in_gain / 2^in_shift) and the interpolation, rounded half away from
 * zero, are sat_lut_at()'s; h = floor(|y| * out_gain / 2^(out_shift - 1)), so the torque
 * floor(|y| * out_gain / 2^out_shift + 1/2) is (h + 1) >> 1, rounded away when h is odd.
 */
static inline sat_torque_t sat_lut_model_short(const sat_lut_model_t *m, uint32_t d,
                                               int32_t slip_mdeg)
{
    const sat_lut_t *lut = m->lut;
    const uint32_t c = sat_mulhi_u32(d << m->in_pre, m->in_gain) >> m->in_post; /* < c_end */
    int32_t y;
    if (lut->kind == SAT_LUT_UNIFORM) {
        /* c < c_end <= (n - 1) << 16: y[i + 1] exists */
        const uint32_t i = c >> 16;
        const int32_t y0 = lut->y[i];
        const int32_t y1 = lut->y[i + 1u];
        /* y1 - y0 mod 2^32, |y1 - y0| < 2^31: checked at init; the branch on y1 < y0, not
         * on the sign of a difference, lets GCC multiply the magnitude as unsigned (one
         * UMLAL) */
        const uint32_t up = (uint32_t)y1 - (uint32_t)y0;
        if (y1 < y0) {
            y = y0 - (int32_t)sat_mul_round16(0u - up, c); /* <= |y1 - y0| */
        } else {
            y = y0 + (int32_t)sat_mul_round16(up, c);
        }
    } else {
        /* c < c_end <= x_end: the bucket's segment, then at most one breakpoint further */
        uint32_t b = c >> lut->bucket_shift;
        const uint32_t nb = lut->n_buckets;
        b = (b < nb) ? b : (nb - 1u);
        uint32_t lo = lut->bucket[b];
        lo += (lut->x[lo + 1u] <= c) ? 1u : 0u;
        const int32_t sl = lut->slope[lo];
        const uint32_t asl = (sl < 0) ? (0u - (uint32_t)sl) : (uint32_t)sl;
        /* (c - x[lo]) < 2^slope_shift, slope_shift <= 32: checked at init; dx_pre is
         * 32 - slope_shift */
        const uint32_t dx = (c - lut->x[lo]) << m->dx_pre;
        const int32_t r = (int32_t)sat_mulhi_round_u32(asl, dx);
        /* no overflow: checked at init */
        if (sl < 0) {
            y = lut->y[lo] - r;
        } else {
            y = lut->y[lo] + r;
        }
    }
    return sat_lut_model_scale(m, y, slip_mdeg, 0u);
}

/*
 * sat_lut_model_eval() beyond the range, for m != NULL with end_last set: the value at the
 * end is the table's last one, and it scales without saturation (see sat_lut_model_init).
 */
static inline sat_torque_t sat_lut_model_end(const sat_lut_model_t *m, int32_t slip_mdeg)
{
    const sat_lut_t *lut = m->lut;
    return sat_lut_model_scale(m, lut->y[lut->n - 1u], slip_mdeg, SAT_FLAG_OUT_OF_RANGE);
}

#endif /* SAT_MODEL_H */
