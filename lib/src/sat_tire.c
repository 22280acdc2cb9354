/*
 * sat_tire.c - every model of one parameter set behind one init and one eval call, the
 * interface an EPS loop uses (protocol v1 model ids and result precedence). The short path
 * of each model's evaluation is inline here (lib/src/sat_model.h): no call, no copy.
 */
#include "sat/sat.h"

#include <stddef.h>
#include <string.h>

#include "sat/sat_lut.h"
#include "sat_model.h"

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
        /* SAT_ERR_NOT_AVAILABLE: the set has no Smiley-Horne model (smiley_horne.lut stays
         * NULL); the others stand */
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

/* The result code of sat_tire_eval() for a call it cannot evaluate, in the documented
 * order, with *out zero-filled (out != NULL). */
static sat_status_t sat_tire_eval_refused(const sat_tire_t *t, int32_t model, sat_torque_t *out)
{
    out->torque_mNm = 0;
    out->rounded_away = 0u;
    out->flags = 0u;
    if ((t == NULL) || (t->available == 0u)) {
        return SAT_ERR_NULL;
    }
    if ((model < 0) || (model >= SAT_MODEL_COUNT)) {
        return SAT_ERR_UNKNOWN_MODEL;
    }
    return SAT_ERR_NOT_AVAILABLE; /* a table model whose init was not run or refused */
}

/* Model 0 of an initialised t or a refusal (the short path inline, no copy of the result). */
static sat_status_t sat_tire_eval_analytic(const sat_tire_t *t, uint32_t d, int32_t slip_mdeg,
                                           sat_torque_t *out)
{
    const sat_analytic_t *m = &t->analytic;
    if (d < m->fast_end) {
        *out = sat_analytic_short(m, d, slip_mdeg);
        return SAT_OK;
    }
    if (m->fast_end != 0u) {
        /* beyond theta_B: the value at theta_B, 0 */
        out->torque_mNm = 0;
        out->flags = SAT_FLAG_OUT_OF_RANGE;
        out->rounded_away = 0u;
        return SAT_OK;
    }
    if (m->theta_a_mdeg != 0) {
        return sat_analytic_eval_long(m, slip_mdeg, out);
    }
    return sat_tire_eval_refused(t, (int32_t)SAT_MODEL_ANALYTIC, out);
}

/* Table model lm (one of t's) or a refusal: the short path and the end inline. */
static sat_status_t sat_tire_eval_table(const sat_tire_t *t, const sat_lut_model_t *lm,
                                        int32_t model, uint32_t d, int32_t slip_mdeg,
                                        sat_torque_t *out)
{
    if (d < lm->fast_end) {
        *out = sat_lut_model_short(lm, d, slip_mdeg);
        return SAT_OK;
    }
    if ((lm->end_last != 0u) && (d > lm->end_mdeg)) {
        *out = sat_lut_model_end(lm, slip_mdeg);
        return SAT_OK;
    }
    if (lm->lut != NULL) {
        return sat_lut_model_eval_long(lm, slip_mdeg, out);
    }
    return sat_tire_eval_refused(t, model, out);
}

sat_status_t sat_tire_eval(const sat_tire_t *t, int32_t model, int32_t slip_mdeg, sat_torque_t *out)
{
    if ((t == NULL) || (out == NULL)) {
        return (out == NULL) ? SAT_ERR_NULL : sat_tire_eval_refused(t, model, out);
    }
    /* a model is there when its constants are: the analytic model's theta_A, a table model's
     * lut (sat_tire_init() sets every model or none) */
    const uint32_t d = sat_slip_abs(slip_mdeg);
    if (model == (int32_t)SAT_MODEL_ANALYTIC) {
        return sat_tire_eval_analytic(t, d, slip_mdeg, out);
    }
    const sat_lut_model_t *lm;
    switch (model) {
    case SAT_MODEL_PARABOLA:
        lm = &t->parabola;
        break;
    case SAT_MODEL_SMILEY_HORNE:
        lm = &t->smiley_horne;
        break;
    case SAT_MODEL_MEASURED:
        lm = &t->measured;
        break;
    default: /* not a model */
        return sat_tire_eval_refused(t, model, out);
    }
    return sat_tire_eval_table(t, lm, model, d, slip_mdeg, out);
}
