/*
 * eps_params.c - parameter slots: staging, whole-set commit, switch between ticks, read-back.
 */
#include "eps/eps_params.h"

#include <stdbool.h>
#include <stddef.h>
#include <string.h>

/* the values the staging copy starts from / is reset to: the latest committed set */
static const sat_params_t *committed(const eps_param_slot_t *s)
{
    return (s->pending != 0u) ? &s->next : &s->active;
}

eps_result_t eps_params_init(eps_params_t *ps, const sat_lut_t *const measured[EPS_PARAM_SLOTS])
{
    eps_result_t result = EPS_OK;
    (void)memset(ps, 0, sizeof *ps);
    for (uint32_t i = 0u; i < EPS_PARAM_SLOTS; i++) {
        eps_param_slot_t *s = &ps->slot[i];
        s->measured = (measured != NULL) ? measured[i] : NULL;
        if (s->measured != NULL) {
            /* sat_tire_init refuses a malformed table; try it once with a valid set so that a
             * bad table is a configuration error now, not a failed commit later */
            sat_tire_t probe;
            if (sat_tire_init(&probe, &sat_builtin_params[0], s->measured) != SAT_OK) {
                s->measured = NULL;
                result = EPS_ERR_CONFIG;
            }
        }
        if (i < (uint32_t)SAT_BUILTIN_COUNT) {
            s->active = sat_builtin_params[i];
            s->active_valid =
                (sat_tire_init(&s->tire, &s->active, s->measured) == SAT_OK) ? 1u : 0u;
        }
        s->staging = s->active;
    }
    return result;
}

static bool param_id_is_known(uint8_t id)
{
    return (id >= (uint8_t)SAT_PARAM_ID_MIN) && (id <= (uint8_t)SAT_PARAM_ID_MAX);
}

void eps_params_write(eps_params_t *ps, const eps_param_write_t *w, eps_param_ack_t *ack)
{
    eps_param_slot_t *s = &ps->slot[w->param_set & 0x0Fu];
    ack->param_set = (uint8_t)(w->param_set & 0x0Fu);
    ack->param_id = w->param_id;
    ack->value = w->value;
    if (w->op > (uint8_t)EPS_PARAM_WRITE_OP_DISCARD) {
        ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_UNKNOWN_OP;
        return;
    }
    if (((w->op == (uint8_t)EPS_PARAM_WRITE_OP_STAGE) ||
         (w->op == (uint8_t)EPS_PARAM_WRITE_OP_READ)) &&
        !param_id_is_known(w->param_id)) {
        if (w->op == (uint8_t)EPS_PARAM_WRITE_OP_READ) {
            ack->value = 0;
        }
        ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_UNKNOWN_PARAM_ID;
        return;
    }
    switch (w->op) {
    case EPS_PARAM_WRITE_OP_STAGE:
        ack->result = (sat_params_set(&s->staging, w->param_id, w->value) == SAT_OK)
                          ? (uint8_t)EPS_PARAM_ACK_RESULT_OK
                          : (uint8_t)EPS_PARAM_ACK_RESULT_OUT_OF_RANGE;
        break;
    case EPS_PARAM_WRITE_OP_READ:
        ack->value = 0;
        if (s->active_valid == 0u) {
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_SET_EMPTY;
        } else {
            (void)sat_params_get(&s->active, w->param_id, &ack->value);
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_OK;
        }
        break;
    case EPS_PARAM_WRITE_OP_COMMIT:
        if (sat_params_validate(&s->staging) == SAT_OK) {
            s->next = s->staging;
            s->pending = 1u;
            ps->any_pending = 1u;
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_OK;
        } else {
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_SET_INCONSISTENT;
        }
        s->staging = *committed(s);
        break;
    default: /* EPS_PARAM_WRITE_OP_DISCARD */
        s->staging = *committed(s);
        ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_OK;
        break;
    }
}

uint32_t eps_params_switch(eps_params_t *ps)
{
    uint32_t failed = 0u;
    if (ps->any_pending == 0u) {
        return 0u;
    }
    ps->any_pending = 0u;
    for (uint32_t i = 0u; i < EPS_PARAM_SLOTS; i++) {
        eps_param_slot_t *s = &ps->slot[i];
        if (s->pending == 0u) {
            continue;
        }
        s->pending = 0u;
        sat_tire_t t;
        if (sat_tire_init(&t, &s->next, s->measured) == SAT_OK) {
            s->active = s->next;
            s->tire = t;
            s->active_valid = 1u;
        } else {
            failed++;
            s->staging = s->active; /* it was based on the set that did not become active */
        }
        /* else staging already holds next plus whatever was staged after the commit */
    }
    return failed;
}

const sat_tire_t *eps_params_tire(const eps_params_t *ps, uint32_t index)
{
    if ((index >= EPS_PARAM_SLOTS) || (ps->slot[index].active_valid == 0u)) {
        return NULL;
    }
    return &ps->slot[index].tire;
}

const sat_params_t *eps_params_active(const eps_params_t *ps, uint32_t index)
{
    if ((index >= EPS_PARAM_SLOTS) || (ps->slot[index].active_valid == 0u)) {
        return NULL;
    }
    return &ps->slot[index].active;
}
