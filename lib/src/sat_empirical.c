/*
 * sat_empirical.c - the empirical models on lookup tables: (2) and (3)-(5) on the normalized
 * tables that serve every tire, scaled to one parameter set here (every division at init),
 * and measured bench data (model 3). Evaluation is sat_lut_model_eval().
 */
#include "sat/sat_lut.h"

#include <stddef.h>
#include <string.h>

#include "sat_fixed.h"
#include "sat_model.h"

sat_status_t sat_parabola_init(sat_lut_model_t *m, const sat_params_t *p)
{
    sat_status_t st = sat_model_init_begin(m, sizeof *m, p);
    if (st != SAT_OK) {
        return st;
    }
    /* x = delta / theta_A on [0, 1.2]; M = y * M_tmax, M_tmax by (12) */
    const sat_ratio_t x_per_mdeg = {1u, (uint64_t)p->theta_a_mdeg};
    const sat_ratio_t end = {6u, 5u};
    const sat_ratio_t mNm_per_y = {
        sat_mtmax_num(p->k_t_e4, p->c_theta_mNm_per_deg, p->theta_a_mdeg), SAT_MTMAX_DEN};
    return sat_lut_model_setup(m, &sat_lut_parabola_norm, x_per_mdeg, end, mNm_per_y);
}

sat_status_t sat_smiley_horne_init(sat_lut_model_t *m, const sat_params_t *p)
{
    sat_status_t st = sat_model_init_begin(m, sizeof *m, p);
    if (st != SAT_OK) {
        return st;
    }
    if ((p->contact_len_e4_m == 0) || (p->r_n_N == 0)) {
        return SAT_ERR_NOT_AVAILABLE;
    }
    /* u = k_bo delta / (phi R_N), k_bo = 2 C_theta / a (10):
     *   u = 200 c d / (a phi R)  (c mN·m/deg, d mdeg, a 1e-4 m, phi 1e-4, R N); zero of (5) at
     *   u = 2.925; M = y * a phi R_N N·m = y * a * phi * R / 1e5 mN·m (a phi R <= 3e14) */
    const uint64_t aphir = (uint64_t)p->contact_len_e4_m * (uint64_t)p->phi_e4 * (uint64_t)p->r_n_N;
    const sat_ratio_t x_per_mdeg = {200u * (uint64_t)p->c_theta_mNm_per_deg, aphir};
    const sat_ratio_t end = {2925u, 1000u};
    const sat_ratio_t mNm_per_y = {aphir, 100000u};
    return sat_lut_model_setup(m, &sat_lut_smiley_horne_norm, x_per_mdeg, end, mNm_per_y);
}

sat_status_t sat_measured_init(sat_lut_model_t *m, const sat_lut_t *table)
{
    if (m == NULL) {
        return SAT_ERR_NULL;
    }
    (void)memset(m, 0, sizeof *m);
    sat_status_t st = sat_lut_check(table);
    if (st != SAT_OK) {
        return st;
    }
    /* slip in mdeg, torque in mN·m, M(0) = 0 so that M(-d) = -M(d) is continuous */
    if ((table->quantity != SAT_LUT_QTY_SLIP_TORQUE) || (table->x_frac_bits != 0u) ||
        (table->y[0] != 0) || (table->x_end > (uint32_t)INT32_MAX)) {
        return SAT_ERR_ARG_RANGE;
    }
    const sat_ratio_t one = {1u, 1u};
    const sat_ratio_t end = {table->x_end, 1u};
    return sat_lut_model_setup(m, table, one, end, one);
}
