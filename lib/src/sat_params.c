/*
 * sat_params.c - parameter ranges, whole-set validation, access by parameter id, and the
 * paper's estimators (1), (6), (10), (11), (12). Every division of lib/ outside the model
 * init functions happens here.
 */
#include "sat/sat.h"

#include <stdbool.h>
#include <stddef.h>

#include "sat_fixed.h"

/* sat_param_rules[]: one row per parameter id (generated from the parameter table) */
#include "generated/sat_param_rules.h"

static bool sat_param_id_is_known(int32_t id)
{
    return (id >= SAT_PARAM_ID_MIN) && (id <= SAT_PARAM_ID_MAX);
}

sat_status_t sat_param_check(int32_t id, int32_t value)
{
    if (!sat_param_id_is_known(id)) {
        return SAT_ERR_UNKNOWN_PARAM;
    }
    const sat_param_rule_t *rule = &sat_param_rules[id];
    if ((value < rule->min) || (value > rule->max)) {
        return rule->range_error;
    }
    return SAT_OK;
}

/* The field of p that a known parameter id names. */
static const int32_t *sat_param_field(const sat_params_t *p, int32_t id)
{
    const unsigned char *bytes = (const unsigned char *)p;
    return (const int32_t *)(const void *)&bytes[sat_param_rules[id].offset];
}

sat_status_t sat_params_validate(const sat_params_t *p)
{
    if (p == NULL) {
        return SAT_ERR_NULL;
    }
    for (int32_t id = SAT_PARAM_ID_MIN; id <= SAT_PARAM_ID_MAX; id++) {
        sat_status_t st = sat_param_check(id, *sat_param_field(p, id));
        if (st != SAT_OK) {
            return st;
        }
    }
    if (p->theta_a_mdeg >= p->theta_b_mdeg) {
        return SAT_ERR_THETA_ORDER;
    }
    return SAT_OK;
}

sat_status_t sat_params_get(const sat_params_t *p, int32_t id, int32_t *value)
{
    if ((p == NULL) || (value == NULL)) {
        return SAT_ERR_NULL;
    }
    if (!sat_param_id_is_known(id)) {
        return SAT_ERR_UNKNOWN_PARAM;
    }
    *value = *sat_param_field(p, id);
    return SAT_OK;
}

sat_status_t sat_params_set(sat_params_t *p, int32_t id, int32_t value)
{
    if (p == NULL) {
        return SAT_ERR_NULL;
    }
    sat_status_t st = sat_param_check(id, value);
    if (st != SAT_OK) {
        return st;
    }
    unsigned char *bytes = (unsigned char *)p;
    *(int32_t *)(void *)&bytes[sat_param_rules[id].offset] = value;
    return SAT_OK;
}

/* ---------------------------------------------------------------------------------------- */

sat_status_t sat_mtmax_eq1_mNm(int32_t g_w_N, int32_t coef_e5, int64_t *mtmax_mNm)
{
    if (mtmax_mNm == NULL) {
        return SAT_ERR_NULL;
    }
    if ((g_w_N < 1) || (g_w_N > SAT_PARAM_R_N_MAX) || (coef_e5 < SAT_LITVINOV_COEF_MIN_E5) ||
        (coef_e5 > SAT_LITVINOV_COEF_MAX_E5)) {
        return SAT_ERR_ARG_RANGE;
    }
    /* N * 1e-5 -> N·m; * 1000 -> mN·m: g * coef / 100 */
    *mtmax_mNm = (int64_t)sat_udiv_round((uint64_t)g_w_N * (uint64_t)coef_e5, 100u);
    return SAT_OK;
}

sat_status_t sat_mtmax_eq6_mNm(int32_t contact_len_e4_m, int32_t phi_e4, int32_t r_n_N,
                               int64_t *mtmax_mNm)
{
    if (mtmax_mNm == NULL) {
        return SAT_ERR_NULL;
    }
    sat_status_t st = sat_param_check(SAT_PARAM_CONTACT_LEN, contact_len_e4_m);
    if (st == SAT_OK) {
        st = sat_param_check(SAT_PARAM_PHI, phi_e4);
    }
    if (st == SAT_OK) {
        st = sat_param_check(SAT_PARAM_R_N, r_n_N);
    }
    if (st != SAT_OK) {
        return st;
    }
    if ((contact_len_e4_m == 0) || (r_n_N == 0)) {
        return SAT_ERR_NOT_AVAILABLE;
    }
    /* 0.12 * (a/1e4) * (phi/1e4) * R * 1000 = 12 * a * phi * R / 1e7; < 3.6e15, fits */
    uint64_t num = 12u * (uint64_t)contact_len_e4_m * (uint64_t)phi_e4 * (uint64_t)r_n_N;
    *mtmax_mNm = (int64_t)sat_udiv_round(num, 10000000u);
    return SAT_OK;
}

sat_status_t sat_mtmax_eq11_mNm(int32_t c_theta_mNm_per_deg, int32_t theta_a_mdeg,
                                int64_t *mtmax_mNm)
{
    if (mtmax_mNm == NULL) {
        return SAT_ERR_NULL;
    }
    sat_status_t st = sat_param_check(SAT_PARAM_C_THETA, c_theta_mNm_per_deg);
    if (st == SAT_OK) {
        st = sat_param_check(SAT_PARAM_THETA_A, theta_a_mdeg);
    }
    if (st != SAT_OK) {
        return st;
    }
    /* (c/1000 N·m/deg) * (theta/1000 deg) / 3 * 1000 = c * theta / 3000 */
    uint64_t num = (uint64_t)c_theta_mNm_per_deg * (uint64_t)theta_a_mdeg;
    *mtmax_mNm = (int64_t)sat_udiv_round(num, 3000u);
    return SAT_OK;
}

sat_status_t sat_mtmax_eq12_mNm(int32_t c_theta_mNm_per_deg, int32_t theta_a_mdeg, int32_t k_t_e4,
                                int64_t *mtmax_mNm)
{
    if (mtmax_mNm == NULL) {
        return SAT_ERR_NULL;
    }
    sat_status_t st = sat_param_check(SAT_PARAM_C_THETA, c_theta_mNm_per_deg);
    if (st == SAT_OK) {
        st = sat_param_check(SAT_PARAM_THETA_A, theta_a_mdeg);
    }
    if (st == SAT_OK) {
        st = sat_param_check(SAT_PARAM_K_T, k_t_e4);
    }
    if (st != SAT_OK) {
        return st;
    }
    *mtmax_mNm = (int64_t)sat_udiv_round(sat_mtmax_num(k_t_e4, c_theta_mNm_per_deg, theta_a_mdeg),
                                         SAT_MTMAX_DEN);
    return SAT_OK;
}

sat_status_t sat_ks_eq10_mN_per_deg(int32_t c_theta_mNm_per_deg, int32_t contact_len_e4_m,
                                    int64_t *ks_mN_per_deg)
{
    if (ks_mN_per_deg == NULL) {
        return SAT_ERR_NULL;
    }
    sat_status_t st = sat_param_check(SAT_PARAM_C_THETA, c_theta_mNm_per_deg);
    if (st == SAT_OK) {
        st = sat_param_check(SAT_PARAM_CONTACT_LEN, contact_len_e4_m);
    }
    if (st != SAT_OK) {
        return st;
    }
    if (contact_len_e4_m == 0) {
        return SAT_ERR_NOT_AVAILABLE;
    }
    /* 2 * (c/1000 N·m/deg) / (a/1e4 m) N/deg * 1000 = 20000 * c / a mN/deg */
    uint64_t num = 20000u * (uint64_t)c_theta_mNm_per_deg;
    *ks_mN_per_deg = (int64_t)sat_udiv_round(num, (uint64_t)contact_len_e4_m);
    return SAT_OK;
}
