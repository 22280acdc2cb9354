/*
 * sat_lut.c - the lookup-table engine: table check, interpolation at a table coordinate, and
 * a table bound to one tire (slip mdeg -> coordinate -> mN·m). See sat/sat_lut.h for the
 * formats. Init does every division; eval is compare, multiply, add and shift (its short
 * path is sat_lut_model_short() in sat_model.h, shared with sat_tire_eval()). A
 * non-uniform table with a bucket index (emitted by the generator) finds its segment with one
 * load and one compare instead of a binary search.
 */
#include "sat/sat_lut.h"

#include <stdbool.h>
#include <stddef.h>
#include <string.h>

#include "sat_fixed.h"
#include "sat_model.h"

/* round(v / 2^shift), half away from zero, for |v| < 2^63 and 1 <= shift <= 62; written on
 * magnitudes because >> of a negative signed value is implementation-defined in C99. */
static inline int64_t sat_round_shift(int64_t v, uint8_t shift)
{
    const uint64_t mag = (v < 0) ? 0u - (uint64_t)v : (uint64_t)v;
    const uint32_t half_shift = (uint32_t)shift - 1u;
    const uint64_t rmag = (mag + (1ULL << half_shift)) >> shift;
    const int64_t r = (int64_t)rmag;
    return (v < 0) ? -r : r; /* selects, no branch */
}

static int32_t sat_saturate_i32(int64_t v)
{
    if (v > INT32_MAX) {
        return INT32_MAX;
    }
    if (v < INT32_MIN) {
        return INT32_MIN;
    }
    return (int32_t)v;
}

/* The value of a non-uniform table dx x units into segment i (dx < x[i + 1] - x[i]): the
 * interpolation of sat_lut_at(), shared by the evaluation and by the check of the slopes. */
static inline int32_t sat_lut_segment_value(const sat_lut_t *lut, uint32_t i, uint32_t dx)
{
    /* |slope| <= 2^31, dx < 2^32: |product| < 2^63 */
    const int64_t delta = sat_round_shift((int64_t)lut->slope[i] * (int64_t)dx, lut->slope_shift);
    return sat_saturate_i32((int64_t)lut->y[i] + delta);
}

/* The slopes of a non-uniform table whose x[] passed the checks (see sat_lut_check): on
 * every segment the interpolation stays within [min(y[i], y[i+1]) - 1, max(y[i], y[i+1]) + 1].
 * The value y[i] + round(slope[i] dx / 2^slope_shift), saturated, is monotonic in dx (the
 * product is, and so are the rounding and the saturation), so its extremes on the segment
 * are at dx = 0, y[i] itself, and at the last coordinate before x[i + 1]: only that one is
 * computed, by the evaluation's own arithmetic. |y| <= 2^30: the bounds fit an int32. */
static sat_status_t sat_lut_check_slopes(const sat_lut_t *lut)
{
    const uint32_t n = lut->n;
    for (uint32_t i = 0u; (i + 1u) < n; i++) {
        const int32_t y0 = lut->y[i];
        const int32_t y1 = lut->y[i + 1u];
        const bool rising = (y0 < y1);
        const int32_t lo = (rising ? y0 : y1) - 1;
        const int32_t hi = (rising ? y1 : y0) + 1;
        const int32_t v = sat_lut_segment_value(lut, i, lut->x[i + 1u] - lut->x[i] - 1u);
        if ((v < lo) || (v > hi)) {
            return SAT_ERR_ARG_RANGE;
        }
    }
    return SAT_OK;
}

/* The bucket index of a non-uniform table whose x[] passed the checks (see sat_lut_check):
 * for every bucket b, bucket[b] is the segment holding lo = b << shift, and the bucket
 * [lo, hi) (hi = x_end for the last one) holds no interior breakpoint past x[bucket[b] + 1],
 * so that one compare finds the segment of any c < x_end in it. */
static sat_status_t sat_lut_check_buckets(const sat_lut_t *lut)
{
    const uint32_t n = lut->n;
    if (lut->bucket == NULL) {
        return ((lut->n_buckets == 0u) && (lut->bucket_shift == 0u)) ? SAT_OK : SAT_ERR_ARG_RANGE;
    }
    const uint32_t shift = lut->bucket_shift;
    if ((n > SAT_LUT_BUCKET_N_MAX) || (shift > 31u) ||
        ((uint32_t)lut->n_buckets != (lut->x[n - 2u] >> shift) + 1u)) {
        return SAT_ERR_ARG_RANGE;
    }
    uint32_t seg = 0u; /* the segment holding lo: x[seg] <= lo < x[seg + 1] */
    for (uint32_t b = 0; b < lut->n_buckets; b++) {
        const uint64_t lo = (uint64_t)b << shift;
        while (((seg + 2u) < n) && (lut->x[seg + 1u] <= lo)) {
            seg++;
        }
        const uint64_t hi =
            ((b + 1u) == lut->n_buckets) ? lut->x_end : (((uint64_t)b + 1u) << shift);
        if ((lut->bucket[b] != seg) || (((seg + 2u) < n) && (lut->x[seg + 2u] < hi))) {
            return SAT_ERR_ARG_RANGE;
        }
    }
    return SAT_OK;
}

sat_status_t sat_lut_check(const sat_lut_t *lut)
{
    if ((lut == NULL) || (lut->y == NULL)) {
        return SAT_ERR_NULL;
    }
    if ((lut->n < SAT_LUT_N_MIN) || (lut->n > SAT_LUT_N_MAX) || (lut->x_frac_bits > 31u) ||
        (lut->quantity > SAT_LUT_QTY_SLIP_TORQUE)) {
        return SAT_ERR_ARG_RANGE;
    }
    const uint32_t n = lut->n;
    for (uint32_t i = 0; i < n; i++) {
        if ((lut->y[i] > SAT_LUT_Y_ABS_MAX) || (lut->y[i] < -SAT_LUT_Y_ABS_MAX)) {
            return SAT_ERR_ARG_RANGE;
        }
    }
    if (lut->kind == SAT_LUT_UNIFORM) {
        if ((lut->x != NULL) || (lut->slope != NULL) || (lut->x_step == 0u) ||
            ((((uint64_t)n - 1u) * lut->x_step) != lut->x_end) || (lut->bucket != NULL) ||
            (lut->n_buckets != 0u) || (lut->bucket_shift != 0u)) {
            return SAT_ERR_ARG_RANGE;
        }
        return SAT_OK;
    }
    if (lut->kind != SAT_LUT_NONUNIFORM) {
        return SAT_ERR_ARG_RANGE;
    }
    if ((lut->x == NULL) || (lut->slope == NULL) || (lut->slope_shift < 1u) ||
        (lut->slope_shift > 62u) || (lut->x[0] != 0u) || (lut->x[n - 1u] != lut->x_end)) {
        return SAT_ERR_ARG_RANGE;
    }
    for (uint32_t i = 1; i < n; i++) {
        if (lut->x[i] <= lut->x[i - 1u]) {
            return SAT_ERR_ARG_RANGE;
        }
    }
    const sat_status_t st = sat_lut_check_buckets(lut);
    if (st != SAT_OK) {
        return st;
    }
    return sat_lut_check_slopes(lut);
}

/* The table's value at c, for a table that passed sat_lut_check() (see sat_lut_at). */
static int32_t sat_lut_value(const sat_lut_t *lut, uint32_t c)
{
    if (lut->kind == SAT_LUT_UNIFORM) {
        const uint32_t last = (uint32_t)lut->n - 1u;
        if (c >= (last << 16)) {
            return lut->y[last];
        }
        const uint32_t i = c >> 16;
        const uint32_t f = c & 0xFFFFu;
        const int64_t dy = (int64_t)lut->y[i + 1u] - (int64_t)lut->y[i];
        /* |dy| <= 2^31, f < 2^16: the product fits; the result lies between y[i], y[i+1] */
        return (int32_t)((int64_t)lut->y[i] + sat_round_shift(dy * (int64_t)f, 16u));
    }
    const uint32_t last = (uint32_t)lut->n - 1u;
    if (c >= lut->x_end) {
        return lut->y[last];
    }
    const uint32_t *x = lut->x;
    uint32_t lo;
    if (lut->bucket != NULL) {
        /* x[lo] <= c < x[lo + 1] among x[0] = 0 <= c < x_end: the bucket's segment, then
         * at most one breakpoint further (sat_lut_check verified the index) */
        uint32_t b = c >> lut->bucket_shift;
        const uint32_t nb = lut->n_buckets;
        b = (b < nb) ? b : (nb - 1u);
        lo = lut->bucket[b];
        lo += (x[lo + 1u] <= c) ? 1u : 0u;
    } else {
        /* a branch-free binary search (the select compiles to a conditional move), the same
         * ceil(log2(last)) steps for every c; the index is a size_t, of the address width */
        size_t base = 0u;
        uint32_t len = last;
        while (len > 1u) {
            const uint32_t half = len >> 1;
            const size_t mid = base + half;
            base = (x[mid] <= c) ? mid : base;
            len -= half;
        }
        lo = (uint32_t)base;
    }
    return sat_lut_segment_value(lut, lo, c - x[lo]);
}

int32_t sat_lut_at(const sat_lut_t *lut, uint32_t c)
{
    if (lut == NULL) {
        return 0;
    }
    return sat_lut_value(lut, c);
}

/* ---------------------------------------------------------------------------------------- */

static unsigned sat_bit_length(uint64_t v)
{
    uint64_t rest = v;
    unsigned b = 0u;
    while (rest != 0u) {
        rest >>= 1;
        b++;
    }
    return b;
}

/* g1 2^-s1 * g2 2^-s2 rounded once to nearest (ties up) to a 32-bit gain and a shift <= 63:
 * SAT_OK, or SAT_ERR_ARG_RANGE (the product needs a negative shift: ratio >= 2^32; *gain and
 * *shift untouched). The exact product has 64 bits; the bits dropped are those beyond 32
 * significant ones, or more where the shift would pass 63 (a tiny ratio: fewer significant
 * bits, still < 1 LSB per int32 slip). */
static sat_status_t sat_gain_mul(uint32_t g1, uint8_t s1, uint32_t g2, uint8_t s2, uint32_t *gain,
                                 uint8_t *shift)
{
    const uint64_t p = (uint64_t)g1 * g2;
    const uint32_t s = (uint32_t)s1 + (uint32_t)s2; /* 0..124 */
    const uint32_t len = sat_bit_length(p);
    const uint32_t wide = (len > 32u) ? len : 32u;
    uint32_t drop = wide - 32u;
    if (s > (drop + 63u)) {
        drop = s - 63u; /* <= 61 */
    }
    uint64_t g = p;
    if (drop > 0u) {
        const uint32_t below_half = drop - 1u;
        g = ((p >> below_half) + 1u) >> 1; /* <= 2^32 */
        if (g > 0xFFFFFFFFULL) {
            g >>= 1; /* rounded up to 2^32: exactly 2^31 one shift lower */
            drop++;
        }
    }
    if (drop > s) {
        return SAT_ERR_ARG_RANGE;
    }
    const uint32_t out_shift = s - drop;
    *gain = (uint32_t)g;
    *shift = (uint8_t)out_shift;
    return SAT_OK;
}

/* |v| of an int32 as uint32, INT32_MIN included */
static uint32_t sat_abs_u32(int32_t v)
{
    return (v < 0) ? (0u - (uint32_t)v) : (uint32_t)v;
}

/*
 * Whether the short path of sat_lut_model_short() applies to the table (see
 * sat_lut_model_init in sat/sat_lut.h), and the largest |y| its interpolation can give.
 */
static bool sat_lut_fast_table(const sat_lut_t *lut, uint32_t *y_bound)
{
    const uint32_t n = lut->n;
    uint32_t y_max = 0u;
    if (lut->kind == SAT_LUT_UNIFORM) {
        /* the interpolation lies between y[i] and y[i + 1] */
        for (uint32_t i = 0u; i < n; i++) {
            const uint32_t ay = sat_abs_u32(lut->y[i]);
            y_max = (ay > y_max) ? ay : y_max;
            const int64_t dy =
                ((i + 1u) < n) ? ((int64_t)lut->y[i + 1u] - (int64_t)lut->y[i]) : (int64_t)0;
            if ((dy >= (int64_t)INT32_MAX) || (dy <= -(int64_t)INT32_MAX)) {
                return false; /* |y[i + 1] - y[i]| must be below 2^31 - 1 */
            }
        }
        *y_bound = y_max;
        return true;
    }
    const uint32_t ss = lut->slope_shift;
    if ((lut->bucket == NULL) || (ss > 32u)) {
        return false;
    }
    for (uint32_t i = 0u; (i + 1u) < n; i++) {
        /* dx <= x[i + 1] - x[i] - 1 < 2^ss; the step y[i] + round(slope * dx / 2^ss) */
        const uint64_t dx_max = (uint64_t)lut->x[i + 1u] - lut->x[i] - 1u;
        const uint32_t half_bit = ss - 1u;
        const uint64_t half = (uint64_t)1u << half_bit;
        const uint64_t prod = (uint64_t)sat_abs_u32(lut->slope[i]) * dx_max;
        const uint64_t step = (prod + half) >> ss;
        const uint64_t bound = (uint64_t)sat_abs_u32(lut->y[i]) + step;
        if (((dx_max >> ss) != 0u) || (bound > (uint64_t)INT32_MAX)) {
            return false;
        }
        y_max = ((uint32_t)bound > y_max) ? (uint32_t)bound : y_max;
    }
    const uint32_t y_last = sat_abs_u32(lut->y[n - 1u]); /* the value at and beyond the end */
    *y_bound = (y_last > y_max) ? y_last : y_max;
    return true;
}

/* The short path's shifts and its end, fast_end (0: none), of an initialised m. */
static void sat_lut_fast_init(sat_lut_model_t *m)
{
    m->in_pre = (m->in_shift < 32u) ? (uint8_t)(32u - m->in_shift) : 0u;
    m->in_post = (m->in_shift > 32u) ? (uint8_t)(m->in_shift - 32u) : 0u;
    m->out_pre = (m->out_shift < 33u) ? (uint8_t)(33u - m->out_shift) : 0u;
    m->out_post = (m->out_shift > 33u) ? (uint8_t)(m->out_shift - 33u) : 0u;
    uint32_t y_max = 0u;
    if ((m->in_shift == 0u) || (m->out_shift < 2u) || !sat_lut_fast_table(m->lut, &y_max) ||
        (((uint64_t)y_max << m->out_pre) > 0xFFFFFFFFu) ||
        (((((uint64_t)y_max * m->out_gain) + (1ULL << (m->out_shift - 1u))) >> m->out_shift) >
         (uint64_t)INT32_MAX)) {
        return;
    }
    /* the first |slip| beyond the range or (in_shift < 32) at 2^in_shift, then the first
     * that maps to c_end or beyond (the coordinate does not decrease with |slip|) */
    uint64_t end = (uint64_t)m->end_mdeg + 1u;
    if ((m->in_shift < 32u) && (end > (1ULL << m->in_shift))) {
        end = 1ULL << m->in_shift;
    }
    uint64_t lo = 0u;
    uint64_t hi = end;
    while (lo < hi) {
        const uint64_t mid = (lo + hi) >> 1; /* < 2^32: mid * in_gain < 2^64 */
        if (((mid * m->in_gain) >> m->in_shift) >= m->c_end) {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    m->fast_end = (uint32_t)lo;
    /* a non-uniform table of the short path has slope_shift 1..32 */
    m->dx_pre = (m->lut->kind == SAT_LUT_UNIFORM) ? 0u : (uint8_t)(32u - m->lut->slope_shift);
    /* the table's end: the last breakpoint, as a coordinate */
    const uint32_t last =
        (m->lut->kind == SAT_LUT_UNIFORM) ? (((uint32_t)m->lut->n - 1u) << 16) : m->lut->x_end;
    m->end_last = ((m->fast_end > 0u) && (m->c_end >= last)) ? 1u : 0u;
}

sat_status_t sat_lut_model_init(sat_lut_model_t *m, const sat_lut_t *lut, sat_ratio_t x_per_mdeg,
                                sat_ratio_t end, sat_ratio_t mNm_per_y)
{
    if (m == NULL) {
        return SAT_ERR_NULL;
    }
    (void)memset(m, 0, sizeof *m);
    if (lut == NULL) {
        return SAT_ERR_NULL;
    }
    if (sat_lut_check(lut) != SAT_OK) {
        return SAT_ERR_ARG_RANGE;
    }
    return sat_lut_model_setup(m, lut, x_per_mdeg, end, mNm_per_y);
}

sat_status_t sat_lut_model_setup(sat_lut_model_t *m, const sat_lut_t *lut, sat_ratio_t x_per_mdeg,
                                 sat_ratio_t end, sat_ratio_t mNm_per_y)
{
    const bool uniform = (lut->kind == SAT_LUT_UNIFORM);
    const unsigned q = lut->x_frac_bits;
    /* coordinate = x * 2^cq / (uniform ? step : 1) */
    const unsigned cq = q + (uniform ? 16u : 0u);
    const uint64_t step = uniform ? lut->x_step : 1u;
    const unsigned yq =
        (lut->quantity == SAT_LUT_QTY_NORMALIZED) ? (unsigned)SAT_LUT_NORM_Y_FRAC_BITS : 0u;
    if ((x_per_mdeg.num == 0u) || (x_per_mdeg.den == 0u) || (x_per_mdeg.den >= (1ULL << 62)) ||
        (end.num == 0u) || (end.den == 0u) || (end.num >= (1ULL << 31)) ||
        (end.den >= (1ULL << 31)) || ((sat_bit_length(end.num) + cq) > 63u) ||
        (mNm_per_y.num == 0u) || (mNm_per_y.den == 0u) || (mNm_per_y.den >= (1ULL << 32)) ||
        ((mNm_per_y.num / (mNm_per_y.den << yq)) >= (1ULL << 31)) ||
        ((sat_bit_length(end.num) + sat_bit_length(x_per_mdeg.den)) > 64u) ||
        ((sat_bit_length(end.den) + sat_bit_length(x_per_mdeg.num)) > 64u)) {
        return SAT_ERR_ARG_RANGE;
    }
    /* the end in table coordinates, rounded; it must lie within the table (1 LSB slack) */
    uint64_t last = lut->x_end;
    if (uniform) {
        last = ((uint64_t)lut->n - 1u) << 16;
    }
    uint64_t c_end = sat_udiv_round(end.num << cq, end.den * step);
    if (c_end > (last + 1u)) {
        return SAT_ERR_ARG_RANGE;
    }
    m->c_end = (uint32_t)((c_end > last) ? last : c_end);
    /* the end in mdeg: floor(end / x_per_mdeg), saturated (|slip| <= 2^31) */
    const uint64_t end_mdeg = (end.num * x_per_mdeg.den) / (end.den * x_per_mdeg.num);
    m->end_mdeg = (end_mdeg > 0x80000000ULL) ? 0x80000000u : (uint32_t)end_mdeg;
    if (m->end_mdeg > 0u) {
        /* x per mdeg <= end < 2^31 here, so both ratios meet sat_ratio_to_gain's limits */
        uint32_t g1;
        uint32_t g2;
        uint8_t s1;
        uint8_t s2;
        sat_ratio_to_gain(x_per_mdeg.num, x_per_mdeg.den, &g1, &s1);
        if (((1ULL << cq) / step) >= 0xFFFFFFFFULL) {
            (void)memset(m, 0, sizeof *m);
            return SAT_ERR_ARG_RANGE;
        }
        sat_ratio_to_gain(1ULL << cq, step, &g2, &s2);
        if (sat_gain_mul(g1, s1, g2, s2, &m->in_gain, &m->in_shift) != SAT_OK) {
            (void)memset(m, 0, sizeof *m);
            return SAT_ERR_ARG_RANGE;
        }
    } /* else only slip 0 is inside: in_gain 0 maps it to coordinate 0 */
    sat_ratio_to_gain(mNm_per_y.num, mNm_per_y.den << yq, &m->out_gain, &m->out_shift);
    m->lut = lut;
    sat_lut_fast_init(m);
    return SAT_OK;
}

/* The whole evaluation, every case (the short path's values where it applies). */
static sat_torque_t sat_lut_model_eval_any(const sat_lut_model_t *m, int32_t slip_mdeg)
{
    sat_torque_t out = {0, 0u, 0u};
    /* init sets lut only on success, and zero-fills m on every failure */
    if ((m == NULL) || (m->lut == NULL)) {
        out.flags = SAT_FLAG_INVALID;
        return out;
    }
    const uint32_t d = sat_slip_abs(slip_mdeg);
    uint32_t c = m->c_end;
    if (d > m->end_mdeg) {
        out.flags = SAT_FLAG_OUT_OF_RANGE; /* the value at the end of the range */
    } else {
        /* d <= 2^31, gain < 2^32: the product fits; the gain's rounding can pass the end */
        uint64_t pos = ((uint64_t)d * m->in_gain) >> m->in_shift;
        if (pos < c) {
            c = (uint32_t)pos;
        }
    }
    const int32_t y = sat_lut_value(m->lut, c);
    /* |y| <= 2^31, gain < 2^32: |y| * gain < 2^63 */
    const uint64_t ay = (y < 0) ? 0u - (uint64_t)(int64_t)y : (uint64_t)y;
    const uint64_t prod = ay * m->out_gain;
    /* floor(prod / 2^(out_shift - 1)); out_shift 0: 2 prod. The value rounded to nearest,
     * floor((prod + 2^(out_shift - 1)) / 2^out_shift), is (halves + 1) / 2, and the rounding
     * went away from zero when halves is odd. */
    uint64_t halves = prod << 1;
    if (m->out_shift != 0u) {
        halves = prod >> (m->out_shift - 1u);
    }
    uint64_t mag = (halves + 1u) >> 1;
    out.rounded_away = (uint8_t)(halves & 1u);
    if (mag > (uint64_t)INT32_MAX) {
        mag = (uint64_t)INT32_MAX; /* and the truncated value >= INT32_MAX: the same value */
        out.flags |= SAT_FLAG_SATURATED;
        out.rounded_away = 0u;
    }
    const bool negative = (y < 0) != (slip_mdeg < 0);
    out.torque_mNm = negative ? -(int32_t)mag : (int32_t)mag;
    return out;
}

sat_torque_t sat_lut_model_eval(const sat_lut_model_t *m, int32_t slip_mdeg)
{
    const uint32_t d = sat_slip_abs(slip_mdeg);
    if (m != NULL) {
        if (d < m->fast_end) {
            return sat_lut_model_short(m, d, slip_mdeg);
        }
        if ((m->end_last != 0u) && (d > m->end_mdeg)) {
            return sat_lut_model_end(m, slip_mdeg);
        }
    }
    return sat_lut_model_eval_any(m, slip_mdeg);
}

sat_status_t sat_lut_model_eval_long(const sat_lut_model_t *m, int32_t slip_mdeg, sat_torque_t *out)
{
    *out = sat_lut_model_eval_any(m, slip_mdeg);
    return SAT_OK;
}
