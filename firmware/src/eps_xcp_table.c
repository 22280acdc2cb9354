/*
 * eps_xcp_table.c - the table load area of the XCP slave (eps_xcp_table.h, docs/xcp.md).
 *
 * The area holds what the master wrote, byte for byte. A load decodes it into the bank that
 * no slot evaluates (the other one may be the loaded slot's current table), then
 * eps_params_attach() checks it (sat_measured_init: sat_lut_check's rules for a slip/torque
 * table) and makes it the slot's model 3 table at the end of the tick. One slot holds the
 * loaded table at a time.
 */
#include "eps_xcp_table.h"

#include <stddef.h>
#include <string.h>

/* the header's fields are its only writable bytes */
static bool is_header_field(uint32_t i)
{
    return (i == EPS_XCP_TL_KIND) || (i == EPS_XCP_TL_SLOPE_SHIFT) ||
           (i == EPS_XCP_TL_BUCKET_SHIFT) ||
           ((i >= EPS_XCP_TL_N) && (i < (EPS_XCP_TL_N_BUCKETS + 2u))) ||
           ((i >= EPS_XCP_TL_X_STEP) && (i < (EPS_XCP_TL_X_END + 4u)));
}

static uint32_t area_u16(const uint8_t *a, uint32_t off)
{
    return (uint32_t)a[off] | ((uint32_t)a[off + 1u] << 8);
}

static uint32_t area_u32(const uint8_t *a, uint32_t off)
{
    return (uint32_t)a[off] | ((uint32_t)a[off + 1u] << 8) | ((uint32_t)a[off + 2u] << 16) |
           ((uint32_t)a[off + 3u] << 24);
}

void eps_xcp_table_read(const eps_xcp_tables_t *t, uint32_t off, uint32_t n, uint8_t *dst)
{
    (void)memcpy(dst, &t->area[off], n);
}

bool eps_xcp_table_write(eps_xcp_tables_t *t, uint32_t off, uint32_t n, const uint8_t *data)
{
    for (uint32_t i = off; (i < (off + n)) && (i < EPS_XCP_TL_HEADER_BYTES); i++) {
        if (!is_header_field(i)) {
            return false;
        }
    }
    (void)memcpy(&t->area[off], data, n);
    return true;
}

uint8_t eps_xcp_table_load(eps_xcp_tables_t *t, eps_params_t *ps, uint32_t slot)
{
    const uint8_t *a = t->area;
    const uint32_t n = area_u16(a, EPS_XCP_TL_N);
    const uint32_t n_buckets = area_u16(a, EPS_XCP_TL_N_BUCKETS);
    if ((t->slot != EPS_XCP_NO_SLOT) && (t->slot != slot)) {
        return (uint8_t)EPS_PARAM_ACK_RESULT_OUT_OF_RANGE;
    }
    if ((t->slot != EPS_XCP_NO_SLOT) && eps_params_waiting(ps, t->slot)) {
        /* the last load waits for its activation, so the slot's models still read the other
         * bank, the one this load would write: not now */
        return (uint8_t)EPS_PARAM_ACK_RESULT_OUT_OF_RANGE;
    }
    if ((n < SAT_LUT_N_MIN) || (n > EPS_XCP_TABLE_LOAD_POINTS) ||
        (n_buckets > EPS_XCP_TABLE_LOAD_BUCKETS)) {
        return (uint8_t)EPS_PARAM_ACK_RESULT_SET_INCONSISTENT;
    }
    const uint8_t b = (uint8_t)(1u - t->bank_used); /* the bank no slot evaluates */
    eps_xcp_table_bank_t *k = &t->bank[b];
    for (uint32_t i = 0u; i < n; i++) {
        k->x[i] = area_u32(a, EPS_XCP_TL_X + (4u * i));
        k->y[i] = (int32_t)area_u32(a, EPS_XCP_TL_Y + (4u * i));
        k->slope[i] = (int32_t)area_u32(a, EPS_XCP_TL_SLOPE + (4u * i));
    }
    (void)memcpy(k->bucket, &a[EPS_XCP_TL_BUCKET], n_buckets);
    const bool uniform = (a[EPS_XCP_TL_KIND] == SAT_LUT_UNIFORM);
    k->lut.kind = a[EPS_XCP_TL_KIND];
    k->lut.quantity = SAT_LUT_QTY_SLIP_TORQUE;
    k->lut.x_frac_bits = 0u;
    k->lut.slope_shift = a[EPS_XCP_TL_SLOPE_SHIFT];
    k->lut.n = (uint16_t)n;
    k->lut.x_step = area_u32(a, EPS_XCP_TL_X_STEP);
    k->lut.x_end = area_u32(a, EPS_XCP_TL_X_END);
    k->lut.y = k->y;
    k->lut.x = uniform ? NULL : k->x;
    k->lut.slope = uniform ? NULL : k->slope;
    k->lut.bucket = (n_buckets == 0u) ? NULL : k->bucket;
    k->lut.n_buckets = (uint16_t)n_buckets;
    k->lut.bucket_shift = a[EPS_XCP_TL_BUCKET_SHIFT];
    const sat_lut_t *own = eps_params_table(ps, slot);
    if (eps_params_attach(ps, slot, &k->lut) != EPS_OK) {
        return (uint8_t)EPS_PARAM_ACK_RESULT_SET_INCONSISTENT;
    }
    if (t->slot == EPS_XCP_NO_SLOT) {
        t->own = own; /* the slot's own table, for the unload */
    }
    t->slot = (uint8_t)slot;
    t->bank_used = b;
    return (uint8_t)EPS_PARAM_ACK_RESULT_OK;
}

uint8_t eps_xcp_table_unload(eps_xcp_tables_t *t, eps_params_t *ps, uint32_t slot)
{
    if (t->slot == slot) {
        /* own was the slot's table before: accepted then, so accepted again */
        (void)eps_params_attach(ps, slot, t->own);
        t->slot = EPS_XCP_NO_SLOT;
        t->own = NULL;
    }
    return (uint8_t)EPS_PARAM_ACK_RESULT_OK;
}

bool eps_xcp_table_holds(const eps_xcp_tables_t *t, uint32_t slot)
{
    return (t != NULL) && (t->slot == slot);
}
