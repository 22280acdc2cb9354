/*
 * sat_analytic.c - the analytical self-aligning torque model of the paper, (13)-(14), with
 * M_tmax from (12). Init does every division; eval is multiply, add and shift (its short
 * path is sat_analytic_short() in sat_model.h, shared with sat_tire_eval()).
 */
#include "sat/sat.h"

#include <stddef.h>
#include <string.h>

#include "sat_fixed.h"
#include "sat_model.h"

/* bit 31 of sat_analytic_zone_t.len2: the zone has the long form */
#define SAT_ZONE_LONG 0x80000000u

/*
 * The zone of length len_mdeg: M_tmax / L^2 = num / den mN·m per mdeg^2, gain =
 * ceil(num / den * 2^s) (see sat_analytic_t). Returns 1 for the short form.
 */
static uint32_t sat_zone_init(sat_analytic_zone_t *z, const sat_params_t *p, uint32_t len_mdeg)
{
    const uint64_t num = sat_mtmax_num(p->k_t_e4, p->c_theta_mNm_per_deg, p->theta_a_mdeg);
    const uint64_t den = (uint64_t)SAT_MTMAX_DEN * len_mdeg * len_mdeg; /* <= 6.1e16 < 2^56 */
    /* num / den <= 3e9 < 2^32 - 1 for every valid set (see sat_analytic_t), as required */
    uint64_t gain;
    uint8_t shift;
    sat_ratio_to_gain64_ceil(num, den, &gain, &shift);
    z->len2 = len_mdeg * len_mdeg; /* <= 45000^2 < 2^31 */
    if (shift > 64u) {
        /* the short form: the same gain and shift, s = 65 + shift */
        z->gain_lo = (uint32_t)gain;
        z->gain_hi = (uint32_t)(gain >> 32);
        z->shift = (uint32_t)shift - 65u;
        return 1u;
    }
    /* M_tmax / L^2 >= 1/2: ceil(num / den * 2^65) = q * 2^64 + ceil(r * 2^64 / den) with
     * 2 num = q den + r (2 num < 2^58); its bits 64.. saturate at 2^32 - 1, where every
     * u >= 1 saturates the torque anyway (M >= q / 2 >= 2^31 - 1/2) */
    const uint64_t q = (2u * num) / den;
    const uint64_t frac = sat_frac64_ceil((2u * num) % den, den);
    z->len2 |= SAT_ZONE_LONG;
    z->gain_lo = (uint32_t)frac;
    z->gain_hi = (uint32_t)(frac >> 32);
    z->shift = (q > 0xFFFFFFFFu) ? 0xFFFFFFFFu : (uint32_t)q;
    return 0u;
}

sat_status_t sat_analytic_init(sat_analytic_t *m, const sat_params_t *p)
{
    sat_status_t st = sat_model_init_begin(m, sizeof *m, p);
    if (st != SAT_OK) {
        return st;
    }
    st = sat_mtmax_eq12_mNm(p->c_theta_mNm_per_deg, p->theta_a_mdeg, p->k_t_e4, &m->mtmax_mNm);
    if (st != SAT_OK) {
        return st; /* unreachable after validation; kept so no path returns a half-made m */
    }
    m->theta_a_mdeg = p->theta_a_mdeg;
    /* theta_A < theta_B (validated): the difference of the two as uint32_t is exact */
    const uint32_t short_a = sat_zone_init(&m->zone[0], p, (uint32_t)p->theta_a_mdeg);
    const uint32_t short_b =
        sat_zone_init(&m->zone[1], p, (uint32_t)p->theta_b_mdeg - (uint32_t)p->theta_a_mdeg);
    m->fast_end = ((short_a & short_b) != 0u) ? ((uint32_t)p->theta_b_mdeg + 1u) : 0u;
    return SAT_OK;
}

/* The whole evaluation, every case (the short path's values where it applies). */
static sat_torque_t sat_analytic_eval_any(const sat_analytic_t *m, int32_t slip_mdeg)
{
    sat_torque_t out = {0, 0u, 0u};
    if ((m == NULL) || (m->theta_a_mdeg == 0)) {
        out.flags = SAT_FLAG_INVALID;
        return out;
    }
    const uint32_t d = sat_slip_abs(slip_mdeg);
    const uint32_t ta = (uint32_t)m->theta_a_mdeg;
    const uint32_t in_b = (d > ta) ? (uint32_t)1u : (uint32_t)0u;
    const sat_analytic_zone_t *z = &m->zone[in_b];
    const uint32_t e_b = d - ta;
    const uint32_t e_a = ta - d;
    const uint32_t e = (in_b != 0u) ? e_b : e_a;
    const uint32_t len2 = z->len2 & ~SAT_ZONE_LONG;
    /* beyond theta_B: e > theta_B - theta_A <= 45000, i.e. e > 65535 or e^2 > L^2 */
    if ((in_b != 0u) && ((e > 0xFFFFu) || ((e * e) > len2))) {
        out.flags = SAT_FLAG_OUT_OF_RANGE; /* the value at theta_B, which (14) makes 0 */
        return out;
    }
    const uint32_t u = len2 - (e * e);
    const uint64_t lo = (uint64_t)u * z->gain_lo;
    uint32_t h;
    if ((z->len2 & SAT_ZONE_LONG) == 0u) {
        /* the short form, as sat_analytic_short(): h = halves + 1 */
        const uint64_t hi = (lo >> 32) + ((uint64_t)u * z->gain_hi);
        h = ((uint32_t)(hi >> 32) >> z->shift) + 1u;
    } else {
        /* s = 65: floor((P + 2^64) / 2^64) = floor((u * gain_lo..hi + 2^64) / 2^64)
         * + u * bits 64..; the first term is below u + 1 <= 2^31 */
        const uint64_t acc = (((uint64_t)1u << 32) | (lo >> 32)) + ((uint64_t)u * z->gain_hi);
        const uint64_t h64 = (acc >> 32) + ((uint64_t)u * z->shift);
        if (h64 > 0xFFFFFFFFu) {
            /* the torque floor(h64 / 2) > INT32_MAX, and so is the truncated one */
            out.torque_mNm = (slip_mdeg < 0) ? -INT32_MAX : INT32_MAX;
            out.flags = SAT_FLAG_SATURATED;
            return out;
        }
        h = (uint32_t)h64;
    }
    const int32_t mag = (int32_t)(h >> 1); /* h < 2^32: mag <= INT32_MAX */
    out.torque_mNm = (slip_mdeg < 0) ? -mag : mag;
    out.rounded_away = (uint8_t)((h & 1u) ^ 1u);
    return out;
}

sat_torque_t sat_analytic_eval(const sat_analytic_t *m, int32_t slip_mdeg)
{
    const uint32_t d = sat_slip_abs(slip_mdeg);
    if ((m != NULL) && (d < m->fast_end)) {
        return sat_analytic_short(m, d, slip_mdeg);
    }
    if ((m != NULL) && (m->fast_end != 0u)) {
        const sat_torque_t out = {0, SAT_FLAG_OUT_OF_RANGE, 0u}; /* beyond theta_B: 0 */
        return out;
    }
    return sat_analytic_eval_any(m, slip_mdeg);
}

sat_status_t sat_analytic_eval_long(const sat_analytic_t *m, int32_t slip_mdeg, sat_torque_t *out)
{
    *out = sat_analytic_eval_any(m, slip_mdeg);
    return SAT_OK;
}
