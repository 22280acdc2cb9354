/*
 * sat_tire.c - every model of one parameter set behind one init and one eval call, the
 * interface an EPS loop uses (protocol v1 model ids and result precedence).
 */
#include "sat/sat.h"

#include <stddef.h>
#include <string.h>

sat_status_t sat_tire_init(sat_tire_t *t, const sat_params_t *p, const sat_lut_t *measured)
{
    if (t == NULL) {
        return SAT_ERR_NULL;
    }
    memset(t, 0, sizeof *t);
    sat_status_t st = sat_analytic_init(&t->analytic, p);
    if (st != SAT_OK) {
        memset(t, 0, sizeof *t);
        return st;
    }
    (void)measured; /* models 1..3: the lookup-table models (issue 3) */
    t->available = (uint8_t)(1u << SAT_MODEL_ANALYTIC);
    return SAT_OK;
}

sat_status_t sat_tire_eval(const sat_tire_t *t, int32_t model, int32_t slip_mdeg,
                           sat_torque_t *out)
{
    if (out == NULL) {
        return SAT_ERR_NULL;
    }
    out->torque_mNm = 0;
    out->flags = 0u;
    if ((t == NULL) || (t->available == 0u)) {
        return SAT_ERR_NULL;
    }
    if ((model < 0) || (model >= SAT_MODEL_COUNT)) {
        return SAT_ERR_UNKNOWN_MODEL;
    }
    if ((t->available & (1u << (uint32_t)model)) == 0u) {
        return SAT_ERR_NOT_AVAILABLE;
    }
    switch (model) {
    case SAT_MODEL_ANALYTIC:
        *out = sat_analytic_eval(&t->analytic, slip_mdeg);
        return SAT_OK;
    default:
        return SAT_ERR_NOT_AVAILABLE;
    }
}
