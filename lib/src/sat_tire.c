/*
 * sat_tire.c - every model of one parameter set behind one init and one eval call, the
 * interface an EPS loop uses (protocol v1 model ids and result precedence).
 */
#include "sat/sat.h"

#include <stddef.h>
#include <string.h>

#include "sat/sat_lut.h"

sat_status_t sat_tire_init(sat_tire_t *t, const sat_params_t *p, const sat_lut_t *measured)
{
    if (t == NULL) {
        return SAT_ERR_NULL;
    }
    (void)memset(t, 0, sizeof *t);
    sat_status_t st = sat_analytic_init(&t->analytic, p);
    if (st == SAT_OK) {
        st = sat_parabola_init(&t->parabola, p);
    }
    if (st != SAT_OK) {
        (void)memset(t, 0, sizeof *t);
        return st;
    }
    uint32_t available =
        (1u << (uint32_t)SAT_MODEL_ANALYTIC) | (1u << (uint32_t)SAT_MODEL_PARABOLA);
    st = sat_smiley_horne_init(&t->smiley_horne, p);
    if (st == SAT_OK) {
        available |= 1u << (uint32_t)SAT_MODEL_SMILEY_HORNE;
    } else if (st != SAT_ERR_NOT_AVAILABLE) {
        (void)memset(t, 0, sizeof *t); /* unreachable for a valid set; no half-made t */
        return st;
    } else {
        /* SAT_ERR_NOT_AVAILABLE: the set has no Smiley-Horne model; the others stand */
    }
    if (measured != NULL) {
        st = sat_measured_init(&t->measured, measured);
        if (st != SAT_OK) {
            (void)memset(t, 0, sizeof *t);
            return SAT_ERR_ARG_RANGE;
        }
        available |= 1u << (uint32_t)SAT_MODEL_MEASURED;
    }
    t->available = (uint8_t)available;
    return SAT_OK;
}

sat_status_t sat_tire_eval(const sat_tire_t *t, int32_t model, int32_t slip_mdeg, sat_torque_t *out)
{
    if (out == NULL) {
        return SAT_ERR_NULL;
    }
    out->torque_mNm = 0;
    out->rounded_away = 0u;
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
        break;
    case SAT_MODEL_PARABOLA:
        *out = sat_lut_model_eval(&t->parabola, slip_mdeg);
        break;
    case SAT_MODEL_SMILEY_HORNE:
        *out = sat_lut_model_eval(&t->smiley_horne, slip_mdeg);
        break;
    default: /* SAT_MODEL_MEASURED: the only id left */
        *out = sat_lut_model_eval(&t->measured, slip_mdeg);
        break;
    }
    return SAT_OK;
}
