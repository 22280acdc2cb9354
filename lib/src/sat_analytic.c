/*
 * sat_analytic.c - the analytical self-aligning torque model of the paper, (13)-(14), with
 * M_tmax from (12). Init does every division; eval is multiply, add and shift.
 */
#include "sat/sat.h"

#include <stddef.h>
#include <string.h>

#include "sat_fixed.h"
#include "sat_model.h"

/* M_tmax / L^2 as gain * 2^-shift mN·m per mdeg^2, rounded up (see sat_analytic_eval). */
static void sat_zone_gain(const sat_params_t *p, uint32_t len_mdeg, uint64_t *gain, uint8_t *shift)
{
    uint64_t num = sat_mtmax_num(p->k_t_e4, p->c_theta_mNm_per_deg, p->theta_a_mdeg);
    uint64_t den = (uint64_t)SAT_MTMAX_DEN * len_mdeg * len_mdeg; /* <= 6.1e16 < 2^56 */
    /* num / den <= 3e9 < 2^32 - 1 for every valid set (see sat_analytic_t), as required */
    sat_ratio_to_gain64_ceil(num, den, gain, shift);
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
    m->theta_b_mdeg = p->theta_b_mdeg;
    sat_zone_gain(p, (uint32_t)p->theta_a_mdeg, &m->gain_a, &m->shift_a);
    /* theta_A < theta_B (validated): the difference of the two as uint32_t is exact */
    sat_zone_gain(p, (uint32_t)p->theta_b_mdeg - (uint32_t)p->theta_a_mdeg, &m->gain_b,
                  &m->shift_b);
    m->valid = 1u;
    return SAT_OK;
}

sat_torque_t sat_analytic_eval(const sat_analytic_t *m, int32_t slip_mdeg)
{
    sat_torque_t out = {0, 0u, 0u};
    if ((m == NULL) || (m->valid == 0u)) {
        out.flags = SAT_FLAG_INVALID;
        return out;
    }
    /* |slip| without overflow, INT32_MIN included */
    uint32_t d = (slip_mdeg < 0) ? 0u - (uint32_t)slip_mdeg : (uint32_t)slip_mdeg;
    const uint32_t ta = (uint32_t)m->theta_a_mdeg;
    const uint32_t tb = (uint32_t)m->theta_b_mdeg;
    if (d > tb) {
        /* beyond the validity range: the value at theta_B, which (14) makes exactly 0 */
        out.flags = SAT_FLAG_OUT_OF_RANGE;
        return out;
    }
    uint32_t len;
    uint32_t e;
    uint64_t gain;
    uint8_t shift;
    if (d <= ta) { /* (13): M_tmax * (1 - ((d - theta_A) / theta_A)^2) */
        len = ta;
        e = ta - d;
        gain = m->gain_a;
        shift = m->shift_a;
    } else { /* (14): M_tmax * (1 - ((d - theta_A) / (theta_B - theta_A))^2) */
        len = tb - ta;
        e = d - ta;
        gain = m->gain_b;
        shift = m->shift_b;
    }
    /* u = L^2 - e^2 = (L - e)(L + e) <= 45000^2 < 2^31 */
    const uint32_t len_minus_e = len - e;
    const uint32_t len_plus_e = len + e;
    const uint64_t u = (uint64_t)len_minus_e * (uint64_t)len_plus_e;
    /* P = u * gain (< 2^95) in two 32 x 32 -> 64 products; p31 = floor(P / 2^31) < 2^64
     * because u <= 2.03e9 < 0.95 * 2^31 */
    const uint64_t hi = u * (gain >> 32);         /* < 2^63 */
    const uint64_t lo = u * (gain & 0xFFFFFFFFu); /* < 2^63 */
    const uint64_t p31 = (hi << 1) + (lo >> 31);
    /* floor(P / 2^(shift - 1)): 32 <= shift <= 94, so the shift is 0..62 */
    const uint32_t halves_shift = (uint32_t)shift - 32u;
    const uint64_t halves = p31 >> halves_shift;
    uint64_t mag = (halves + 1u) >> 1; /* floor(P / 2^shift + 1/2) */
    /* the half bit: mag is floor(P / 2^shift) + 1 */
    out.rounded_away = (uint8_t)(halves & 1u);
    if (mag > (uint64_t)INT32_MAX) {
        mag = (uint64_t)INT32_MAX; /* and floor(P / 2^shift) >= INT32_MAX: the same value */
        out.flags |= SAT_FLAG_SATURATED;
        out.rounded_away = 0u;
    }
    out.torque_mNm = (slip_mdeg < 0) ? -(int32_t)mag : (int32_t)mag;
    return out;
}
