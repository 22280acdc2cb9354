/*
 * eps_params.c - parameter slots: staging, whole-set commit, switch between ticks, read-back.
 */
#include "eps/eps_params.h"

#include <stdbool.h>
#include <stddef.h>
#include <string.h>

/*
 * eps_params_packed_t: word 0 holds C_theta (bits 0..26), theta_A (27..42), theta_B (43..58);
 * word 1 K_t (0..14), a (15..29), phi (30..43), R_N (44..63); word 2 e_theta (0..13), e_C
 * (14..28), sigma (29..41), its bits 42..63 always 0. Every value a slot holds is in its
 * parameter's range (sat_param_check() before a stage, sat_params_validate() before a
 * commit, the built-in sets, 0 in an empty slot), so it fits its field; the checks below
 * hold the table to the ranges of sat/sat_types.h.
 */
#if (SAT_PARAM_C_THETA_MIN < 0) || (SAT_PARAM_C_THETA_MAX >= (1L << 27)) ||                        \
    (SAT_PARAM_THETA_A_MIN < 0) || (SAT_PARAM_THETA_A_MAX >= (1L << 16)) ||                        \
    (SAT_PARAM_THETA_B_MIN < 0) || (SAT_PARAM_THETA_B_MAX >= (1L << 16)) ||                        \
    (SAT_PARAM_K_T_MIN < 0) || (SAT_PARAM_K_T_MAX >= (1L << 15)) ||                                \
    (SAT_PARAM_CONTACT_LEN_MIN < 0) || (SAT_PARAM_CONTACT_LEN_MAX >= (1L << 15)) ||                \
    (SAT_PARAM_PHI_MIN < 0) || (SAT_PARAM_PHI_MAX >= (1L << 14)) || (SAT_PARAM_R_N_MIN < 0) ||     \
    (SAT_PARAM_R_N_MAX >= (1L << 20)) || (SAT_PARAM_LOAD_EXP_THETA_MIN < 0) ||                     \
    (SAT_PARAM_LOAD_EXP_THETA_MAX >= (1L << 14)) || (SAT_PARAM_LOAD_EXP_C_THETA_MIN < 0) ||        \
    (SAT_PARAM_LOAD_EXP_C_THETA_MAX >= (1L << 15)) || (SAT_PARAM_RELAX_LEN_MIN < 0) ||             \
    (SAT_PARAM_RELAX_LEN_MAX >= (1L << 13))
#error "a parameter range no longer fits its field of eps_params_packed_t"
#endif

/* per parameter id (1..10): word, first bit and width of its field */
static const uint8_t field_word[SAT_PARAM_ID_MAX + 1] = {0u, 0u, 0u, 0u, 1u, 1u,
                                                         1u, 1u, 2u, 2u, 2u};
static const uint8_t field_shift[SAT_PARAM_ID_MAX + 1] = {0u,  0u,  27u, 43u, 0u, 15u,
                                                          30u, 44u, 0u,  14u, 29u};
static const uint8_t field_bits[SAT_PARAM_ID_MAX + 1] = {0u,  27u, 16u, 16u, 15u, 15u,
                                                         14u, 20u, 14u, 15u, 13u};

/* the value of a known parameter id */
static int32_t packed_get(const eps_params_packed_t *q, uint8_t id)
{
    const uint64_t mask = (1ULL << field_bits[id]) - 1u;
    const uint64_t v = (q->w[field_word[id]] >> field_shift[id]) & mask; /* < 2^27 */
    return (int32_t)v;
}

/* a value of a known parameter id, within its range (so 0..2^bits - 1) */
static void packed_set(eps_params_packed_t *q, uint8_t id, int32_t value)
{
    const uint64_t mask = ((1ULL << field_bits[id]) - 1u) << field_shift[id];
    const uint64_t v = (uint64_t)(uint32_t)value << field_shift[id];
    q->w[field_word[id]] = (q->w[field_word[id]] & ~mask) | (v & mask);
}

/* true if a and b hold the same set: every word alike (pack() and packed_set() leave the bits
 * outside the fields 0) */
static bool packed_equal(const eps_params_packed_t *a, const eps_params_packed_t *b)
{
    return (a->w[0] == b->w[0]) && (a->w[1] == b->w[1]) && (a->w[2] == b->w[2]);
}

static void pack(const sat_params_t *p, eps_params_packed_t *q)
{
    q->w[0] = 0u;
    q->w[1] = 0u;
    q->w[2] = 0u;
    packed_set(q, (uint8_t)SAT_PARAM_C_THETA, p->c_theta_mNm_per_deg);
    packed_set(q, (uint8_t)SAT_PARAM_THETA_A, p->theta_a_mdeg);
    packed_set(q, (uint8_t)SAT_PARAM_THETA_B, p->theta_b_mdeg);
    packed_set(q, (uint8_t)SAT_PARAM_K_T, p->k_t_e4);
    packed_set(q, (uint8_t)SAT_PARAM_CONTACT_LEN, p->contact_len_e4_m);
    packed_set(q, (uint8_t)SAT_PARAM_PHI, p->phi_e4);
    packed_set(q, (uint8_t)SAT_PARAM_R_N, p->r_n_N);
    packed_set(q, (uint8_t)SAT_PARAM_LOAD_EXP_THETA, p->load_exp_theta_e4);
    packed_set(q, (uint8_t)SAT_PARAM_LOAD_EXP_C_THETA, p->load_exp_c_theta_e4);
    packed_set(q, (uint8_t)SAT_PARAM_RELAX_LEN, p->relax_len_mm);
}

static void unpack(const eps_params_packed_t *q, sat_params_t *p)
{
    p->c_theta_mNm_per_deg = packed_get(q, (uint8_t)SAT_PARAM_C_THETA);
    p->theta_a_mdeg = packed_get(q, (uint8_t)SAT_PARAM_THETA_A);
    p->theta_b_mdeg = packed_get(q, (uint8_t)SAT_PARAM_THETA_B);
    p->k_t_e4 = packed_get(q, (uint8_t)SAT_PARAM_K_T);
    p->contact_len_e4_m = packed_get(q, (uint8_t)SAT_PARAM_CONTACT_LEN);
    p->phi_e4 = packed_get(q, (uint8_t)SAT_PARAM_PHI);
    p->r_n_N = packed_get(q, (uint8_t)SAT_PARAM_R_N);
    p->load_exp_theta_e4 = packed_get(q, (uint8_t)SAT_PARAM_LOAD_EXP_THETA);
    p->load_exp_c_theta_e4 = packed_get(q, (uint8_t)SAT_PARAM_LOAD_EXP_C_THETA);
    p->relax_len_mm = packed_get(q, (uint8_t)SAT_PARAM_RELAX_LEN);
}

/* the bit of slot i (0..15) in valid and pending */
static uint32_t slot_bit(uint32_t i)
{
    return (uint32_t)1u << (i & 0x0Fu);
}

/* the target of compiler_barrier(): nothing */
static void barrier_target(void)
{
}

/*
 * A compiler barrier in C99, for the hand-over of background activation: a call through a
 * volatile function pointer (ps->barrier, set by eps_params_init), whose target the compiler
 * cannot know, so that no access to an object the caller can reach (the slots, spare, the
 * build set) moves across it. The core orders its own accesses as the program does, so
 * nothing more is needed on one core.
 */
static void compiler_barrier(const eps_params_t *ps)
{
    void (*const call)(void) = ps->barrier;
    if (call != NULL) { /* NULL only in a ps that eps_params_init has not set up */
        call();
    }
}

/* the bit of the slot a background build holds (0: none) */
static uint32_t building_bit(const eps_params_t *ps)
{
    return (ps->build_slot < EPS_PARAM_SLOTS) ? slot_bit(ps->build_slot) : 0u;
}

/* staging := the latest committed values (next while pending or being built, else active) */
static void reset_staging(const eps_params_t *ps, eps_param_slot_t *s, uint32_t i)
{
    if (((ps->pending | building_bit(ps)) & slot_bit(i)) != 0u) {
        s->staging = s->next;
    } else {
        pack(&s->active, &s->staging);
    }
}

/* puts slot i at the end of the queue of waiting slots (it is not waiting yet) */
static void enqueue(eps_params_t *ps, uint32_t i)
{
    ps->queue[(ps->head + ps->n_waiting) & 0x0Fu] = (uint8_t)i;
    ps->n_waiting++;
    ps->pending |= slot_bit(i);
}

eps_result_t eps_params_init(eps_params_t *ps, const sat_lut_t *const measured[EPS_PARAM_SLOTS])
{
    eps_result_t result = EPS_OK;
    (void)memset(ps, 0, sizeof *ps);
    ps->build_slot = (uint8_t)EPS_PARAM_SLOTS;
    ps->barrier = barrier_target;
    for (uint32_t i = 0u; i < EPS_PARAM_SLOTS; i++) {
        eps_param_slot_t *s = &ps->slot[i];
        s->measured = (measured != NULL) ? measured[i] : NULL;
        if (s->measured != NULL) {
            /* sat_tire_init refuses a malformed table; try it once with a valid set so that a
             * bad table is a configuration error now, not a failed commit later */
            if (sat_tire_init(&s->tire, &sat_builtin_params[0], s->measured) != SAT_OK) {
                s->measured = NULL;
                result = EPS_ERR_CONFIG;
            }
            (void)memset(&s->tire, 0, sizeof s->tire);
        }
        if (i < (uint32_t)SAT_BUILTIN_COUNT) {
            s->active = sat_builtin_params[i];
            if (sat_tire_init(&s->tire, &s->active, s->measured) == SAT_OK) {
                ps->valid |= slot_bit(i);
            }
        }
        pack(&s->active, &s->staging);
    }
    return result;
}

static bool param_id_is_known(uint8_t id)
{
    return (id >= (uint8_t)SAT_PARAM_ID_MIN) && (id <= (uint8_t)SAT_PARAM_ID_MAX);
}

void eps_params_write(eps_params_t *ps, const eps_param_write_t *w, bool write_allowed,
                      eps_param_ack_t *ack)
{
    const uint32_t i = (uint32_t)w->param_set & 0x0Fu;
    eps_param_slot_t *s = &ps->slot[i];
    ack->param_set = (uint8_t)i;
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
    if (!write_allowed && ((w->op == (uint8_t)EPS_PARAM_WRITE_OP_STAGE) ||
                           (w->op == (uint8_t)EPS_PARAM_WRITE_OP_COMMIT))) {
        ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_LOCKED; /* the calibration gate says no */
        return;
    }
    switch (w->op) {
    case EPS_PARAM_WRITE_OP_STAGE:
        /* sat_params_set()'s rule: the value's range, then the field */
        if (sat_param_check(w->param_id, w->value) == SAT_OK) {
            packed_set(&s->staging, w->param_id, w->value);
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_OK;
        } else {
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_OUT_OF_RANGE;
        }
        break;
    case EPS_PARAM_WRITE_OP_READ:
        ack->value = 0;
        if ((ps->valid & slot_bit(i)) == 0u) {
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_SET_EMPTY;
        } else {
            (void)sat_params_get(&s->active, w->param_id, &ack->value);
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_OK;
        }
        break;
    case EPS_PARAM_WRITE_OP_COMMIT: {
        if (ps->commits < UINT8_MAX) {
            ps->commits++;
        }
        sat_params_t staged;
        unpack(&s->staging, &staged);
        if (sat_params_validate(&staged) == SAT_OK) {
            s->next = s->staging;
            if ((ps->pending & slot_bit(i)) == 0u) {
                enqueue(ps, i); /* a slot that waits already keeps its place */
            }
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_OK;
        } else {
            ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_SET_INCONSISTENT;
        }
        reset_staging(ps, s, i);
        break;
    }
    default: /* EPS_PARAM_WRITE_OP_DISCARD */
        reset_staging(ps, s, i);
        ack->result = (uint8_t)EPS_PARAM_ACK_RESULT_OK;
        break;
    }
}

/*
 * The oldest waiting slot, taken off the queue, when a switch may activate one (something
 * waits, fewer than two commits since the previous switch, no set handed over to the
 * background and not yet collected): its index, or EPS_PARAM_SLOTS when there is none or its
 * latest committed set equals its active one with its table unchanged (nothing to rebuild).
 * Resets the count of commits.
 */
static uint32_t take_waiting(eps_params_t *ps)
{
    const uint8_t commits = ps->commits;
    ps->commits = 0u;
    if ((ps->n_waiting == 0u) || (commits >= 2u) || (ps->build_slot < EPS_PARAM_SLOTS)) {
        return EPS_PARAM_SLOTS;
    }
    const uint32_t i = (uint32_t)ps->queue[ps->head] & 0x0Fu;
    const uint32_t bit = slot_bit(i);
    const eps_param_slot_t *s = &ps->slot[i];
    ps->head = (uint8_t)((ps->head + 1u) & 0x0Fu);
    ps->n_waiting--;
    ps->pending &= ~bit;
    eps_params_packed_t now;
    pack(&s->active, &now);
    const bool same =
        ((ps->valid & bit) != 0u) && ((ps->rebuild & bit) == 0u) && packed_equal(&now, &s->next);
    if (same) {
        return EPS_PARAM_SLOTS; /* staging already holds next plus whatever was staged since */
    }
    ps->rebuild &= ~bit;
    return i;
}

/* a failed activation of slot i: staging was based on the set that did not become active */
static void activation_failed(eps_params_t *ps, uint32_t i)
{
    eps_param_slot_t *s = &ps->slot[i];
    pack(&s->active, &s->staging);
}

uint32_t eps_params_switch(eps_params_t *ps, uint32_t *rebuilt)
{
    uint32_t failed = 0u;
    uint32_t built = EPS_PARAM_SLOTS;
    if (rebuilt != NULL) {
        *rebuilt = EPS_PARAM_SLOTS;
    }
    const uint32_t i = take_waiting(ps);
    if (i >= EPS_PARAM_SLOTS) {
        return 0u;
    }
    eps_param_slot_t *s = &ps->slot[i];
    sat_params_t next;
    unpack(&s->next, &next);
    if (ps->background != 0u) {
        /* hand it over: everything the build reads first, then the post */
        ps->build_set = next;
        ps->build_table = s->measured;
        ps->build_slot = (uint8_t)i;
        compiler_barrier(ps);
        ps->build_posted = ps->build_posted + 1u;
        return 0u;
    }
    /* the models in place, no second tire: a committed set passed sat_params_validate() and
     * the table sat_tire_init() at eps_params_init or sat_measured_init() at
     * eps_params_attach, so this cannot fail */
    if (sat_tire_init(&s->tire, &next, s->measured) == SAT_OK) {
        s->active = next;
        ps->valid |= slot_bit(i);
        built = i;
    } else {
        failed = 1u;
        /* the previous models again, as they were (a function of the same set and table) */
        if ((ps->valid & slot_bit(i)) != 0u) {
            (void)sat_tire_init(&s->tire, &s->active, s->measured);
        }
        activation_failed(ps, i);
    }
    if (rebuilt != NULL) {
        *rebuilt = built;
    }
    return failed;
}

void eps_params_set_background(eps_params_t *ps, bool on)
{
    ps->background = on ? 1u : 0u;
}

uint32_t eps_params_background(eps_params_t *ps)
{
    const uint32_t posted = ps->build_posted;
    if (posted == ps->build_done) {
        return 0u;
    }
    /* the tick side leaves build_set, build_table and spare alone until build_done says so */
    compiler_barrier(ps);
    const sat_status_t st = sat_tire_init(&ps->spare, &ps->build_set, ps->build_table);
    ps->build_ok = (st == SAT_OK) ? 1u : 0u;
    compiler_barrier(ps);
    ps->build_done = posted;
    return 1u;
}

uint32_t eps_params_collect(eps_params_t *ps, uint32_t *rebuilt)
{
    if (rebuilt != NULL) {
        *rebuilt = EPS_PARAM_SLOTS;
    }
    if ((ps->build_slot >= EPS_PARAM_SLOTS) || (ps->build_done != ps->build_posted)) {
        return 0u;
    }
    compiler_barrier(ps); /* the build is over: spare and the build set are the tick's again */
    const uint32_t i = (uint32_t)ps->build_slot;
    eps_param_slot_t *s = &ps->slot[i];
    uint32_t failed = 0u;
    ps->build_slot = (uint8_t)EPS_PARAM_SLOTS;
    if (ps->build_ok != 0u) {
        s->tire = ps->spare;
        s->active = ps->build_set;
        ps->valid |= slot_bit(i);
        if (rebuilt != NULL) {
            *rebuilt = i;
        }
    } else {
        failed = 1u; /* the slot's models were never touched */
        if ((ps->pending & slot_bit(i)) == 0u) {
            activation_failed(ps, i);
        }
    }
    return failed;
}

bool eps_params_waiting(const eps_params_t *ps, uint32_t index)
{
    return (index < EPS_PARAM_SLOTS) &&
           (((ps->pending | building_bit(ps)) & slot_bit(index)) != 0u);
}

eps_result_t eps_params_attach(eps_params_t *ps, uint32_t index, const sat_lut_t *table)
{
    if (index >= EPS_PARAM_SLOTS) {
        return EPS_ERR_CONFIG;
    }
    if (table != NULL) {
        sat_lut_model_t m;
        if (sat_measured_init(&m, table) != SAT_OK) {
            return EPS_ERR_CONFIG;
        }
    }
    eps_param_slot_t *s = &ps->slot[index];
    const uint32_t bit = slot_bit(index);
    if (table == s->measured) {
        return EPS_OK; /* the table it has (or is waiting to get) */
    }
    s->measured = table; /* read by the next sat_tire_init(); the models keep the old one */
    ps->rebuild |= bit;
    if ((ps->pending & bit) != 0u) {
        return EPS_OK; /* its activation builds the latest committed set with the table */
    }
    if ((building_bit(ps) & bit) != 0u) {
        enqueue(ps, index); /* next is the set being built (with the old table): once more */
    } else if ((ps->valid & bit) != 0u) {
        pack(&s->active, &s->next); /* the activation re-inits the active set with the table */
        enqueue(ps, index);
    } else {
        /* an empty slot: the table serves its first commit */
    }
    return EPS_OK;
}

const sat_lut_t *eps_params_table(const eps_params_t *ps, uint32_t index)
{
    return (index < EPS_PARAM_SLOTS) ? ps->slot[index].measured : NULL;
}

const sat_tire_t *eps_params_tire(const eps_params_t *ps, uint32_t index)
{
    if ((index >= EPS_PARAM_SLOTS) || ((ps->valid & slot_bit(index)) == 0u)) {
        return NULL;
    }
    return &ps->slot[index].tire;
}

const sat_params_t *eps_params_active(const eps_params_t *ps, uint32_t index)
{
    if ((index >= EPS_PARAM_SLOTS) || ((ps->valid & slot_bit(index)) == 0u)) {
        return NULL;
    }
    return &ps->slot[index].active;
}

void eps_params_staged(const eps_params_t *ps, uint32_t index, sat_params_t *out)
{
    if (index >= EPS_PARAM_SLOTS) {
        (void)memset(out, 0, sizeof *out);
        return;
    }
    unpack(&ps->slot[index].staging, out);
}
