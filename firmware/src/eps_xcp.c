/*
 * eps_xcp.c - the XCP-on-CAN slave (eps/eps_xcp.h, docs/xcp.md): the commands, the virtual
 * address map, calibration through eps_params_write(), DAQ on event channel 0, the protection
 * of CAL/PAG and DAQ by seed and key, the calibration gate.
 *
 * Every handler checks everything before it changes anything: a command answered with an
 * error has changed nothing but, for a value or set the parameter rules refuse, the slot's
 * result byte (and, for a refused commit, the staging copy, reset as by SAT_PARAM_WRITE); a
 * refused GET_SEED forgets the seed, and a wrong key ends the session.
 */
#include "eps/eps_xcp.h"

#include "eps_int.h"
#include "eps_xcp_table.h"

#include <stddef.h>
#include <string.h>

/* A handler's result when it succeeded (0x00 is ERR_CMD_SYNCH, so not 0) */
#define XCP_NO_ERROR 0xFFu

/* The regions of the address map are eps_xcp_map.region[EPS_XCP_REGION_*] (the descriptor of
 * the generated layout, which the linked image carries); find_region()'s "none" */
#define XCP_REGION_NONE 0xFFu

/* eps_xcp_daq_list_t.flags */
#define XCP_LIST_MODE_SET 0x01u /* SET_DAQ_LIST_MODE done: the list is on event channel 0 */
#define XCP_LIST_SELECTED 0x02u /* START_STOP_DAQ_LIST select, for START_STOP_SYNCH */
#define XCP_LIST_RUNNING 0x04u

/* eps_xcp_t.daq_state, the allocation sequence: FREE_DAQ, ALLOC_DAQ, ALLOC_ODT..., then
 * ALLOC_ODT_ENTRY...; a command out of this order is ERR_SEQUENCE */
#define XCP_DAQ_FREE 0u
#define XCP_DAQ_LISTS 1u
#define XCP_DAQ_ODTS 2u
#define XCP_DAQ_ENTRIES 3u

/* The answer of CONNECT: RESOURCE = CAL/PAG | DAQ, COMM_MODE_BASIC = Intel, byte granularity,
 * no slave block mode, OPTIONAL (GET_COMM_MODE_INFO), MAX_CTO, MAX_DTO (WORD), protocol layer
 * and transport layer versions 1 */
#define XCP_RESOURCE (EPS_XCP_RESOURCE_CAL_PAG | EPS_XCP_RESOURCE_DAQ)
#define XCP_COMM_MODE_BASIC 0x80u
#define XCP_LAYER_VERSION 0x01u

/* GET_DAQ_PROCESSOR_INFO: DAQ_PROPERTIES = dynamic configuration | prescaler; DAQ_KEY_BYTE =
 * absolute ODT number as identification, one address extension for all entries of a list */
#define XCP_DAQ_PROPERTIES 0x03u
#define XCP_DAQ_KEY_BYTE 0x30u
/* GET_DAQ_EVENT_INFO: DAQ_EVENT_PROPERTIES = DAQ | consistency on the event channel; time unit
 * 1 ms (EVENT_CHANNEL_TIME_UNIT 6) */
#define XCP_EVENT_PROPERTIES 0x84u
#define XCP_EVENT_TIME_UNIT_1MS 6u
#define XCP_EVENT_PERIOD_US (EPS_XCP_EVENT_PERIOD_MS * 1000u)
/* GET_STATUS: CURRENT_SESSION_STATUS bit DAQ_RUNNING */
#define XCP_SESSION_DAQ_RUNNING 0x40u
/* SET_CAL_PAGE mode bits: ECU access, XCP access, all segments */
#define XCP_PAGE_MODE_ECU 0x01u
#define XCP_PAGE_MODE_XCP 0x02u
#define XCP_PAGE_MODE_ALL 0x80u
/* eps_xcp_t.seed_state: GET_SEED mode 0 starts a seed, mode 1 answers its remaining bytes;
 * once all are sent UNLOCK takes the key in parts; the last part ends the sequence */
#define XCP_SEED_NONE 0u
#define XCP_SEED_SENDING 1u /* bytes of the seed still to answer */
#define XCP_SEED_SENT 2u    /* the whole seed answered: UNLOCK */
/* the data bytes of one GET_SEED answer and of one UNLOCK command (after the length byte) */
#define XCP_SEED_PART_BYTES (EPS_XCP_MAX_CTO - 2u)
/* WRITE_DAQ: bit offset "not used" */
#define XCP_BIT_OFFSET_NONE 0xFFu
/* The most data bytes of one DAQ frame (after its packet id) and of one UPLOAD, and of one
 * DOWNLOAD (after its length byte) */
#define XCP_DTO_DATA_BYTES (EPS_XCP_MAX_DTO - 1u)
#define XCP_UPLOAD_BYTES (EPS_XCP_MAX_CTO - 1u)
#define XCP_DOWNLOAD_BYTES (EPS_XCP_MAX_CTO - 2u)

#if (EPS_XCP_SEED_BYTES > 255u) || (EPS_XCP_KEY_MAX_BYTES > 255u)
#error "the seed and key lengths must fit the length byte of GET_SEED and UNLOCK"
#endif
#if EPS_XCP_MEAS_SIZE > 255u
#error "the measurement area must fit the 8-bit offsets of eps_xcp_odt_entry_t"
#endif
#if (EPS_XCP_SLOT_STRIDE < EPS_XCP_SLOT_PARAM_BYTES) || (EPS_XCP_CTRL_STRIDE < 4u)
#error "the layout's strides do not hold a slot"
#endif
#if (EPS_XCP_REGIONS != 9u) || (EPS_XCP_REGION_EVENT_NAME != 6u) ||                                \
    (EPS_XCP_REGION_TABLES != 7u) || (EPS_XCP_REGION_TABLE_LOAD != 8u)
#error "read_region() serves the nine regions of this layout: regenerate, or extend it"
#endif
#if ((EPS_XCP_TABLE_STRIDE & (EPS_XCP_TABLE_STRIDE - 1u)) != 0u) || (EPS_XCP_TABLE_STRIDE < 32u)
#error "the table stride must be a power of two of at least 32 (its division a shift)"
#endif

static uint16_t xcp_get_u16(const uint8_t *p)
{
    return (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
}

static uint32_t xcp_get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void xcp_put_u16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
}

static void xcp_put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

/* One frame on the answer identifier, DLC 8; a refusal is counted, never retried. */
static void xcp_transmit(eps_xcp_t *x, const eps_loop_t *l, eps_can_frame_t *f)
{
    f->id = x->res_id;
    f->flags = 0u;
    f->dlc = EPS_XCP_MAX_CTO;
    if (l->port.tx(l->port.ctx, f) != EPS_PORT_TX_OK) {
        eps_count_add(&x->stats.tx_refused, 1u);
    }
}

/* The calibration gate of l (eps_config_t.calibration_allowed): true without one. */
static bool xcp_calibration_allowed(const eps_loop_t *l)
{
    return (l->calibration_allowed == NULL) || l->calibration_allowed(l->calibration_ctx);
}

/* Forgets the seed and the key received so far (the sequence starts again at GET_SEED). */
static void seed_reset(eps_xcp_t *x)
{
    (void)memset(x->seed, 0, sizeof x->seed);
    (void)memset(x->key, 0, sizeof x->key);
    x->seed_state = XCP_SEED_NONE;
    x->seed_resource = 0u;
    x->seed_sent = 0u;
    x->key_len = 0u;
    x->key_got = 0u;
}

/* --- the address map -------------------------------------------------------------------- */

/* The region holding all of [addr, addr + n), n >= 1, and the offset of addr in it; else
 * XCP_REGION_NONE. */
static uint8_t find_region(const eps_xcp_t *x, uint32_t addr, uint32_t n, uint32_t *off)
{
    for (uint8_t r = 0u; r < EPS_XCP_REGIONS; r++) {
        if ((r == EPS_XCP_REGION_TABLE_LOAD) && (x->tables == NULL)) {
            continue; /* no table load RAM: not mapped */
        }
        const eps_xcp_map_region_t *g = &eps_xcp_map.region[r];
        const uint32_t o = addr - g->base; /* modular: above size when addr < base */
        if ((o < g->size) && (n <= (g->size - o))) {
            *off = o;
            return r;
        }
    }
    return XCP_REGION_NONE;
}

/* The bytes of one slot of the calibration segment (the page XCP accesses) or of the active
 * sets: every parameter as an int32 at 4 (param_id - 1), the rest 0. */
static void slot_image(const eps_xcp_t *x, const eps_loop_t *l, uint8_t region, uint32_t slot,
                       uint8_t img[EPS_XCP_SLOT_STRIDE])
{
    sat_params_t staged;
    const sat_params_t *p = NULL;
    if (region == EPS_XCP_REGION_ACTIVE) {
        p = eps_params_active(&l->params, slot); /* NULL while empty */
    } else if (x->xcp_page == 0u) {
        eps_params_staged(&l->params, slot, &staged);
        p = &staged;
    } else if (slot < (uint32_t)SAT_BUILTIN_COUNT) {
        p = &sat_builtin_params[slot]; /* the reference page: the sets at start */
    } else {
        /* the reference page of slots 2..15: empty */
    }
    (void)memset(img, 0, EPS_XCP_SLOT_STRIDE);
    if (p != NULL) {
        eps_xcp_layout_slot(p, img);
    }
}

/* A byte of the control region: command (reads 0), result, flags, reserved. */
static uint8_t ctrl_byte(const eps_xcp_t *x, const eps_loop_t *l, uint32_t off)
{
    const uint32_t slot = off / EPS_XCP_CTRL_STRIDE;
    const uint32_t k = off % EPS_XCP_CTRL_STRIDE;
    if (k == EPS_XCP_CTRL_RESULT) {
        return x->cal_result[slot];
    }
    if (k == EPS_XCP_CTRL_FLAGS) {
        const uint8_t active =
            (eps_params_active(&l->params, slot) != NULL) ? EPS_XCP_FLAG_ACTIVE : 0u;
        const uint8_t table = eps_xcp_table_holds(x->tables, slot) ? EPS_XCP_FLAG_TABLE : 0u;
        return (uint8_t)(active | table);
    }
    return 0u;
}

/* Word i of a table's window: its breakpoints (a uniform table's computed), then its values,
 * then 0. */
static uint32_t table_word(const sat_lut_t *t, uint32_t i)
{
    const uint32_t n = t->n;
    if (i < n) {
        return (t->kind == SAT_LUT_UNIFORM) ? (i * t->x_step) : t->x[i];
    }
    if (i < (2u * n)) {
        return (uint32_t)t->y[i - n];
    }
    return 0u;
}

/* n bytes from offset off of the tables region, little-endian words, one lookup per word. */
static void read_tables(uint32_t off, uint32_t n, uint8_t *dst)
{
    uint32_t done = 0u;
    while (done < n) {
        const uint32_t pos = off + done;
        const uint32_t w = table_word(eps_xcp_tables[pos / EPS_XCP_TABLE_STRIDE],
                                      (pos % EPS_XCP_TABLE_STRIDE) / 4u);
        uint32_t shift = (pos % 4u) * 8u;
        if ((shift == 0u) && ((n - done) >= 4u)) {
            xcp_put_u32(&dst[done], w); /* a whole word */
            done += 4u;
        } else {
            while ((shift < 32u) && (done < n)) { /* the word's bytes from pos on */
                dst[done] = (uint8_t)((w >> shift) & 0xFFu);
                shift += 8u;
                done++;
            }
        }
    }
}

/* n bytes from offset off of region (the caller checked that they lie inside it) to dst. */
static void read_region(eps_xcp_t *x, const eps_loop_t *l, uint8_t region, uint32_t off, uint32_t n,
                        uint8_t *dst)
{
    switch (region) {
    case EPS_XCP_REGION_CAL:
    case EPS_XCP_REGION_ACTIVE: {
        uint32_t done = 0u;
        while (done < n) {
            const uint32_t pos = off + done;
            const uint32_t in = pos % EPS_XCP_SLOT_STRIDE;
            const uint32_t left = n - done;
            const uint32_t room = EPS_XCP_SLOT_STRIDE - in;
            const uint32_t k = (room < left) ? room : left;
            uint8_t img[EPS_XCP_SLOT_STRIDE];
            slot_image(x, l, region, pos / EPS_XCP_SLOT_STRIDE, img);
            (void)memcpy(&dst[done], &img[in], k);
            done += k;
        }
        break;
    }
    case EPS_XCP_REGION_CTRL:
        for (uint32_t i = 0u; i < n; i++) {
            dst[i] = ctrl_byte(x, l, off + i);
        }
        break;
    case EPS_XCP_REGION_MEAS:
        eps_xcp_layout_meas(l, x, x->meas);
        (void)memcpy(dst, &x->meas[off], n);
        break;
    case EPS_XCP_REGION_ID_TEXT:
        (void)memcpy(dst, &eps_xcp_map.id_text[off], n);
        break;
    case EPS_XCP_REGION_A2L_NAME:
        (void)memcpy(dst, &eps_xcp_map.a2l_name[off], n);
        break;
    case EPS_XCP_REGION_EVENT_NAME:
        (void)memcpy(dst, &eps_xcp_map.event_name[off], n);
        break;
    case EPS_XCP_REGION_TABLES:
        read_tables(off, n, dst);
        break;
    default: /* EPS_XCP_REGION_TABLE_LOAD, mapped only with its RAM */
        eps_xcp_table_read(x->tables, off, n, dst);
        break;
    }
}

/* true for a region whose reads need CAL/PAG: all but the identification strings (GET_ID's
 * texts and the event channel's name, which a master reads before it unlocks) */
static bool region_is_protected(uint8_t region)
{
    return (region != EPS_XCP_REGION_ID_TEXT) && (region != EPS_XCP_REGION_A2L_NAME) &&
           (region != EPS_XCP_REGION_EVENT_NAME);
}

/* The region holding [addr, addr + n) as find_region() finds it, for a read: XCP_NO_ERROR,
 * ERR_ACCESS_DENIED (not inside one region) or ERR_ACCESS_LOCKED (CAL/PAG still locked). */
static uint8_t read_region_of(const eps_xcp_t *x, uint32_t addr, uint32_t n, uint8_t *region,
                              uint32_t *off)
{
    *region = find_region(x, addr, n, off);
    if (*region == XCP_REGION_NONE) {
        return EPS_XCP_ERR_ACCESS_DENIED;
    }
    if (region_is_protected(*region) && ((x->locked & EPS_XCP_RESOURCE_CAL_PAG) != 0u)) {
        return EPS_XCP_ERR_ACCESS_LOCKED;
    }
    return XCP_NO_ERROR;
}

/* Reads n (1..7) bytes at addr into dst: XCP_NO_ERROR, or read_region_of()'s error (nothing
 * read). */
static uint8_t read_mem(eps_xcp_t *x, const eps_loop_t *l, uint32_t addr, uint32_t n, uint8_t *dst)
{
    uint32_t off = 0u;
    uint8_t region = XCP_REGION_NONE;
    const uint8_t err = read_region_of(x, addr, n, &region, &off);
    if (err != XCP_NO_ERROR) {
        return err;
    }
    read_region(x, l, region, off, n, dst);
    return XCP_NO_ERROR;
}

/* One SAT_PARAM_WRITE operation on slot, as the protocol's own frame would run it; the result
 * goes to the slot's result byte. XCP_NO_ERROR, or ERR_OUT_OF_RANGE for any result but OK. */
static uint8_t param_op(eps_xcp_t *x, eps_loop_t *l, uint32_t slot, uint8_t op, uint8_t param_id,
                        int32_t value)
{
    eps_param_write_t w;
    eps_param_ack_t a;
    (void)memset(&w, 0, sizeof w);
    (void)memset(&a, 0, sizeof a);
    w.param_set = (uint8_t)slot;
    w.param_id = param_id;
    w.op = op;
    w.value = value;
    eps_params_write(&l->params, &w, true, &a); /* cmd_download has asked the gate */
    x->cal_result[slot] = a.result;
    return (a.result == (uint8_t)EPS_PARAM_ACK_RESULT_OK) ? XCP_NO_ERROR : EPS_XCP_ERR_OUT_OF_RANGE;
}

/* A load or unload of the table load area for slot; the result goes to the slot's result
 * byte. XCP_NO_ERROR, or ERR_OUT_OF_RANGE for any result but OK (and without table RAM). */
static uint8_t table_op(eps_xcp_t *x, eps_loop_t *l, uint32_t slot, uint8_t command)
{
    uint8_t result = (uint8_t)EPS_PARAM_ACK_RESULT_OUT_OF_RANGE;
    if (x->tables != NULL) {
        result = (command == EPS_XCP_CTRL_LOAD_TABLE)
                     ? eps_xcp_table_load(x->tables, &l->params, slot)
                     : eps_xcp_table_unload(x->tables, &l->params, slot);
    }
    x->cal_result[slot] = result;
    return (result == (uint8_t)EPS_PARAM_ACK_RESULT_OK) ? XCP_NO_ERROR : EPS_XCP_ERR_OUT_OF_RANGE;
}

/* DOWNLOAD's write of n (1..6) bytes at addr: a stage of one whole parameter of the working
 * page, a command to a slot's command byte, or bytes of the table load area; everything else
 * is refused untouched. */
static uint8_t write_mem(eps_xcp_t *x, eps_loop_t *l, uint32_t addr, uint32_t n,
                         const uint8_t *data)
{
    uint32_t off = 0u;
    const uint8_t region = find_region(x, addr, n, &off);
    if (region == XCP_REGION_NONE) {
        return EPS_XCP_ERR_ACCESS_DENIED;
    }
    if ((region == EPS_XCP_REGION_CAL) && (x->xcp_page == 0u)) {
        const uint32_t in = off % EPS_XCP_SLOT_STRIDE;
        if ((in + n) > EPS_XCP_SLOT_PARAM_BYTES) {
            return EPS_XCP_ERR_WRITE_PROTECTED; /* a reserved byte of the slot */
        }
        if (((in % 4u) != 0u) || (n != 4u)) {
            return EPS_XCP_ERR_OUT_OF_RANGE; /* a parameter is written whole */
        }
        return param_op(x, l, off / EPS_XCP_SLOT_STRIDE, (uint8_t)EPS_PARAM_WRITE_OP_STAGE,
                        (uint8_t)((in / 4u) + 1u), (int32_t)xcp_get_u32(data));
    }
    if (region == EPS_XCP_REGION_CTRL) {
        if (((off % EPS_XCP_CTRL_STRIDE) != EPS_XCP_CTRL_COMMAND) || (n != 1u)) {
            return EPS_XCP_ERR_WRITE_PROTECTED; /* result, flags, reserved */
        }
        const uint32_t slot = off / EPS_XCP_CTRL_STRIDE;
        if (data[0] == EPS_XCP_CTRL_COMMIT) {
            return param_op(x, l, slot, (uint8_t)EPS_PARAM_WRITE_OP_COMMIT, 0u, 0);
        }
        if (data[0] == EPS_XCP_CTRL_DISCARD) {
            return param_op(x, l, slot, (uint8_t)EPS_PARAM_WRITE_OP_DISCARD, 0u, 0);
        }
        if ((data[0] == EPS_XCP_CTRL_LOAD_TABLE) || (data[0] == EPS_XCP_CTRL_UNLOAD_TABLE)) {
            return table_op(x, l, slot, data[0]);
        }
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    if (region == EPS_XCP_REGION_TABLE_LOAD) {
        return eps_xcp_table_write(x->tables, off, n, data) ? XCP_NO_ERROR
                                                            : EPS_XCP_ERR_WRITE_PROTECTED;
    }
    /* the reference page, the active sets, the measurement area, the strings, the tables */
    return EPS_XCP_ERR_WRITE_PROTECTED;
}

/* --- DAQ --------------------------------------------------------------------------------- */

static bool daq_is_running(const eps_xcp_t *x)
{
    for (uint32_t i = 0u; i < x->daq_count; i++) {
        if ((x->list[i].flags & XCP_LIST_RUNNING) != 0u) {
            return true;
        }
    }
    return false;
}

/* FREE_DAQ: every list stopped and freed, the allocation sequence from its start. */
static void daq_free(eps_xcp_t *x)
{
    (void)memset(x->list, 0, sizeof x->list);
    (void)memset(x->odt, 0, sizeof x->odt);
    (void)memset(x->entry, 0, sizeof x->entry);
    x->daq_state = XCP_DAQ_FREE;
    x->daq_count = 0u;
    x->odt_used = 0u;
    x->entry_used = 0u;
    x->ptr_valid = 0u;
}

/* A list that can start: on the event channel, with ODTs whose every entry is written. */
static bool list_is_complete(const eps_xcp_t *x, const eps_xcp_daq_list_t *d)
{
    if (((d->flags & XCP_LIST_MODE_SET) == 0u) || (d->odt_count == 0u)) {
        return false;
    }
    for (uint32_t j = 0u; j < d->odt_count; j++) {
        const eps_xcp_odt_t *o = &x->odt[(uint32_t)d->first_odt + j];
        if (o->entry_count == 0u) {
            return false;
        }
        for (uint32_t k = 0u; k < o->entry_count; k++) {
            if (x->entry[(uint32_t)o->first_entry + k].size == 0u) {
                return false;
            }
        }
    }
    return true;
}

static void list_start(eps_xcp_daq_list_t *d)
{
    d->flags = (uint8_t)((d->flags | XCP_LIST_RUNNING) & (uint8_t)~XCP_LIST_SELECTED);
    d->events = 0u;
}

/* The byte map of an ODT: the offsets of its entries' bytes, the entries end to end. */
static void odt_map(const eps_xcp_t *x, eps_xcp_odt_t *o)
{
    uint32_t n = 0u;
    for (uint32_t k = 0u; k < o->entry_count; k++) {
        const eps_xcp_odt_entry_t *e = &x->entry[(uint32_t)o->first_entry + k];
        for (uint32_t i = 0u; i < e->size; i++) { /* at most 7 in all (WRITE_DAQ) */
            o->src[n] = (uint8_t)((uint32_t)e->offset + i);
            n++;
        }
    }
    o->bytes = (uint8_t)n;
}

/* One DAQ frame: the ODT's absolute number, its entries' bytes from the image, 0x00 after. */
static void send_dto(eps_xcp_t *x, const eps_loop_t *l, uint32_t odt)
{
    eps_can_frame_t f;
    (void)memset(&f, 0, sizeof f);
    f.data[0] = (uint8_t)odt;
    const eps_xcp_odt_t *o = &x->odt[odt];
    for (uint32_t i = 0u; i < o->bytes; i++) { /* bytes <= 7 (WRITE_DAQ) */
        f.data[1u + i] = x->meas[o->src[i]];
    }
    xcp_transmit(x, l, &f);
    eps_count_add(&x->stats.daq_frames, 1u);
}

/* --- the commands: each gets a frame of at least its length (min_len) --------------------- */

/* The end of a session (DISCONNECT, a wrong key): no DAQ list runs without a master, no
 * seed or key stays (the next session starts locked: cmd_connect). */
static void session_end(eps_xcp_t *x)
{
    daq_free(x);
    seed_reset(x);
    x->connected = 0u;
}

static uint8_t cmd_connect(eps_xcp_t *x, const eps_loop_t *l, const uint8_t *c, uint8_t *res)
{
    if (c[1] != 0u) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* normal mode only */
    }
    if (!xcp_calibration_allowed(l)) {
        return EPS_XCP_ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE; /* the gate: no session now */
    }
    if (x->connected == 0u) {
        /* a new session: nothing of an earlier one remains (no seed either: session_end),
         * CAL/PAG and DAQ are locked */
        daq_free(x);
        x->mta = 0u;
        x->xcp_page = 0u;
        (void)memset(x->cal_result, 0, sizeof x->cal_result);
        x->locked = XCP_RESOURCE;
        x->connected = 1u;
    }
    res[1] = XCP_RESOURCE;
    res[2] = XCP_COMM_MODE_BASIC;
    res[3] = EPS_XCP_MAX_CTO;
    xcp_put_u16(&res[4], EPS_XCP_MAX_DTO);
    res[6] = XCP_LAYER_VERSION;
    res[7] = XCP_LAYER_VERSION;
    return XCP_NO_ERROR;
}

static uint8_t cmd_get_id(eps_xcp_t *x, const uint8_t *c, uint8_t *res)
{
    uint32_t addr = 0u;
    uint32_t len = 0u;
    if (c[1] == 0u) {
        addr = eps_xcp_map.region[EPS_XCP_REGION_ID_TEXT].base;
        len = eps_xcp_map.region[EPS_XCP_REGION_ID_TEXT].size;
    } else if (c[1] == 1u) {
        addr = eps_xcp_map.region[EPS_XCP_REGION_A2L_NAME].base;
        len = eps_xcp_map.region[EPS_XCP_REGION_A2L_NAME].size;
    } else {
        /* no identification of this type: length 0, the MTA unchanged */
    }
    if (len != 0u) {
        x->mta = addr; /* mode 0: the master uploads it from the MTA */
    }
    xcp_put_u32(&res[4], len);
    return XCP_NO_ERROR;
}

/* GET_SEED: mode 0 a new seed for one locked resource (its first part), mode 1 its next part;
 * each answer: the seed bytes not yet answered (this part included), then up to 6 of them. */
static uint8_t cmd_get_seed(eps_xcp_t *x, const eps_loop_t *l, const uint8_t *c, uint8_t *res)
{
    const uint8_t mode = c[1];
    if (mode > 1u) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    if (mode == 0u) {
        const uint8_t resource = c[2];
        if ((resource != EPS_XCP_RESOURCE_CAL_PAG) && (resource != EPS_XCP_RESOURCE_DAQ)) {
            return EPS_XCP_ERR_OUT_OF_RANGE; /* one resource, and one this slave has */
        }
        seed_reset(x); /* every GET_SEED of mode 0 ends the sequence before it */
        if ((x->locked & resource) == 0u) {
            return XCP_NO_ERROR; /* unlocked: length 0, no seed needed */
        }
        if ((x->key_check == NULL) || (l->port.random == NULL) ||
            (l->port.random(l->port.ctx, x->seed, EPS_XCP_SEED_BYTES) != 0)) {
            seed_reset(x); /* none of what a failed source wrote is used */
            return EPS_XCP_ERR_GENERIC;
        }
        x->seed_resource = resource;
        x->seed_state = XCP_SEED_SENDING;
    } else if (x->seed_state != XCP_SEED_SENDING) {
        return EPS_XCP_ERR_SEQUENCE; /* no seed, or all of it answered */
    } else {
        /* the next part of the seed */
    }
    const uint32_t left = EPS_XCP_SEED_BYTES - (uint32_t)x->seed_sent;
    const uint32_t k = (left < XCP_SEED_PART_BYTES) ? left : XCP_SEED_PART_BYTES;
    res[1] = (uint8_t)left;
    (void)memcpy(&res[2], &x->seed[x->seed_sent], k);
    x->seed_sent = (uint8_t)((uint32_t)x->seed_sent + k);
    if (x->seed_sent == EPS_XCP_SEED_BYTES) {
        x->seed_state = XCP_SEED_SENT;
    }
    return XCP_NO_ERROR;
}

/* UNLOCK: the key in parts, each with the number of its bytes not yet sent (the first: the
 * whole length), after the whole seed; the last part has the integrator's check decide. */
static uint8_t cmd_unlock(eps_xcp_t *x, const uint8_t *c, uint8_t len, uint8_t *res)
{
    if (x->seed_state != XCP_SEED_SENT) {
        return EPS_XCP_ERR_SEQUENCE; /* no GET_SEED, or not all of its seed answered */
    }
    const uint32_t n = c[1];
    if (x->key_got == 0u) {
        if ((n == 0u) || (n > EPS_XCP_KEY_MAX_BYTES)) {
            return EPS_XCP_ERR_OUT_OF_RANGE;
        }
    } else if (n != ((uint32_t)x->key_len - (uint32_t)x->key_got)) {
        return EPS_XCP_ERR_SEQUENCE; /* not the bytes that remain */
    } else {
        /* the next part of the key */
    }
    const uint32_t k = (n < XCP_SEED_PART_BYTES) ? n : XCP_SEED_PART_BYTES;
    if ((uint32_t)len < (2u + k)) {
        return EPS_XCP_ERR_CMD_SYNTAX; /* fewer key bytes than the part has */
    }
    if (x->key_got == 0u) {
        x->key_len = (uint8_t)n;
    }
    (void)memcpy(&x->key[x->key_got], &c[2], k);
    x->key_got = (uint8_t)((uint32_t)x->key_got + k);
    if (x->key_got < x->key_len) {
        res[1] = x->locked; /* more parts to come */
        return XCP_NO_ERROR;
    }
    /* key_check is not NULL: without it GET_SEED gives no seed */
    const uint8_t resource = x->seed_resource;
    const bool ok = x->key_check(x->key_ctx, resource, x->seed, x->key, x->key_len);
    seed_reset(x); /* a seed unlocks once */
    if (!ok) {
        session_end(x); /* the answer goes out, then the slave is disconnected */
        return EPS_XCP_ERR_ACCESS_LOCKED;
    }
    x->locked = (uint8_t)(x->locked & (uint8_t)~resource);
    res[1] = x->locked;
    return XCP_NO_ERROR;
}

static uint8_t cmd_set_mta(eps_xcp_t *x, const uint8_t *c)
{
    if (c[3] != 0u) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* address extension 0 only */
    }
    x->mta = xcp_get_u32(&c[4]);
    return XCP_NO_ERROR;
}

static uint8_t cmd_upload(eps_xcp_t *x, const eps_loop_t *l, const uint8_t *c, uint8_t *res)
{
    const uint32_t n = c[1];
    if ((n == 0u) || (n > XCP_UPLOAD_BYTES)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    const uint8_t err = read_mem(x, l, x->mta, n, &res[1]);
    if (err == XCP_NO_ERROR) {
        x->mta += n;
    }
    return err;
}

static uint8_t cmd_short_upload(eps_xcp_t *x, const eps_loop_t *l, const uint8_t *c, uint8_t *res)
{
    const uint32_t n = c[1];
    if ((n == 0u) || (n > XCP_UPLOAD_BYTES) || (c[3] != 0u)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    const uint32_t addr = xcp_get_u32(&c[4]);
    const uint8_t err = read_mem(x, l, addr, n, &res[1]);
    if (err == XCP_NO_ERROR) {
        x->mta = addr + n;
    }
    return err;
}

/* XCP_ADD_44 over the block at the MTA: the sum of its 32-bit words, Intel order. */
static uint8_t cmd_build_checksum(eps_xcp_t *x, const eps_loop_t *l, const uint8_t *c, uint8_t *res)
{
    const uint32_t size = xcp_get_u32(&c[4]);
    if (size > EPS_XCP_CHECKSUM_MAX_BYTES) {
        xcp_put_u32(&res[4],
                    EPS_XCP_CHECKSUM_MAX_BYTES); /* the largest block, as the standard has */
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    if ((size == 0u) || ((size % 4u) != 0u)) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* ADD_44 takes whole words */
    }
    uint32_t off = 0u;
    uint8_t region = XCP_REGION_NONE;
    const uint8_t err = read_region_of(x, x->mta, size, &region, &off);
    if (err != XCP_NO_ERROR) {
        return err;
    }
    uint32_t sum = 0u;
    uint32_t shift = 0u; /* of the next byte in its word: the words start at the MTA */
    uint32_t done = 0u;
    while (done < size) {
        /* in pieces that end on a slot's end, so each slot is read once */
        const uint32_t in = (off + done) % EPS_XCP_SLOT_STRIDE;
        const uint32_t left = size - done;
        const uint32_t room = EPS_XCP_SLOT_STRIDE - in;
        const uint32_t k = (room < left) ? room : left;
        uint8_t buf[EPS_XCP_SLOT_STRIDE];
        read_region(x, l, region, off + done, k, buf);
        uint32_t i = 0u;
        while (i < k) {
            if ((shift == 0u) && ((k - i) >= 4u)) {
                sum += xcp_get_u32(&buf[i]); /* a whole word */
                i += 4u;
            } else {
                sum += (uint32_t)buf[i] << shift;
                shift = (shift + 8u) & 31u;
                i++;
            }
        }
        done += k;
    }
    res[1] = EPS_XCP_CHECKSUM_ADD_44;
    xcp_put_u32(&res[4], sum);
    x->mta += size;
    return XCP_NO_ERROR;
}

static uint8_t cmd_download(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, uint8_t len)
{
    const uint32_t n = c[1];
    if ((n == 0u) || (n > XCP_DOWNLOAD_BYTES)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    if ((uint32_t)len < (2u + n)) {
        return EPS_XCP_ERR_CMD_SYNTAX; /* fewer data bytes than announced */
    }
    if (!xcp_calibration_allowed(l)) {
        return EPS_XCP_ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE; /* no write while the gate says no */
    }
    const uint8_t err = write_mem(x, l, x->mta, n, &c[2]);
    if (err == XCP_NO_ERROR) {
        x->mta += n;
    }
    return err;
}

static uint8_t cmd_set_cal_page(eps_xcp_t *x, const uint8_t *c)
{
    const uint8_t mode = c[1];
    const uint8_t page = c[3];
    if (((mode & (uint8_t) ~(XCP_PAGE_MODE_ECU | XCP_PAGE_MODE_XCP | XCP_PAGE_MODE_ALL)) != 0u) ||
        ((mode & (XCP_PAGE_MODE_ECU | XCP_PAGE_MODE_XCP)) == 0u)) {
        return EPS_XCP_ERR_MODE_NOT_VALID;
    }
    if (((mode & XCP_PAGE_MODE_ALL) == 0u) && (c[2] != 0u)) {
        return EPS_XCP_ERR_SEGMENT_NOT_VALID;
    }
    if (page > 1u) {
        return EPS_XCP_ERR_PAGE_NOT_VALID;
    }
    if (((mode & XCP_PAGE_MODE_ECU) != 0u) && (page != 0u)) {
        return EPS_XCP_ERR_MODE_NOT_VALID; /* the ECU runs on the committed working page only */
    }
    if ((mode & XCP_PAGE_MODE_XCP) != 0u) {
        x->xcp_page = page;
    }
    return XCP_NO_ERROR;
}

static uint8_t cmd_get_cal_page(const eps_xcp_t *x, const uint8_t *c, uint8_t *res)
{
    if ((c[1] != XCP_PAGE_MODE_ECU) && (c[1] != XCP_PAGE_MODE_XCP)) {
        return EPS_XCP_ERR_MODE_NOT_VALID;
    }
    if (c[2] != 0u) {
        return EPS_XCP_ERR_SEGMENT_NOT_VALID;
    }
    res[3] = (c[1] == XCP_PAGE_MODE_XCP) ? x->xcp_page : 0u;
    return XCP_NO_ERROR;
}

static uint8_t cmd_alloc_daq(eps_xcp_t *x, const uint8_t *c)
{
    if (x->daq_state != XCP_DAQ_FREE) {
        return EPS_XCP_ERR_SEQUENCE;
    }
    const uint16_t count = xcp_get_u16(&c[2]);
    if (count > EPS_XCP_MAX_DAQ) {
        return EPS_XCP_ERR_MEMORY_OVERFLOW;
    }
    x->daq_count = (uint8_t)count;
    x->daq_state = XCP_DAQ_LISTS;
    return XCP_NO_ERROR;
}

static uint8_t cmd_alloc_odt(eps_xcp_t *x, const uint8_t *c)
{
    if ((x->daq_state != XCP_DAQ_LISTS) && (x->daq_state != XCP_DAQ_ODTS)) {
        return EPS_XCP_ERR_SEQUENCE;
    }
    const uint16_t daq = xcp_get_u16(&c[2]);
    const uint32_t count = c[4];
    if ((daq >= x->daq_count) || (count == 0u)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    eps_xcp_daq_list_t *d = &x->list[daq];
    if (d->odt_count != 0u) {
        return EPS_XCP_ERR_SEQUENCE; /* a list gets its ODTs once */
    }
    if (count > (EPS_XCP_MAX_ODT - (uint32_t)x->odt_used)) {
        return EPS_XCP_ERR_MEMORY_OVERFLOW;
    }
    d->first_odt = x->odt_used;
    d->odt_count = (uint8_t)count;
    x->odt_used = (uint8_t)((uint32_t)x->odt_used + count);
    x->daq_state = XCP_DAQ_ODTS;
    return XCP_NO_ERROR;
}

static uint8_t cmd_alloc_odt_entry(eps_xcp_t *x, const uint8_t *c)
{
    if ((x->daq_state != XCP_DAQ_ODTS) && (x->daq_state != XCP_DAQ_ENTRIES)) {
        return EPS_XCP_ERR_SEQUENCE;
    }
    const uint16_t daq = xcp_get_u16(&c[2]);
    const uint32_t count = c[5];
    if ((daq >= x->daq_count) || (c[4] >= x->list[daq].odt_count) || (count == 0u) ||
        (count > XCP_DTO_DATA_BYTES)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    eps_xcp_odt_t *o = &x->odt[(uint32_t)x->list[daq].first_odt + c[4]];
    if (o->entry_count != 0u) {
        return EPS_XCP_ERR_SEQUENCE; /* an ODT gets its entries once */
    }
    if (count > (EPS_XCP_MAX_ODT_ENTRIES - (uint32_t)x->entry_used)) {
        return EPS_XCP_ERR_MEMORY_OVERFLOW;
    }
    o->first_entry = x->entry_used;
    o->entry_count = (uint8_t)count;
    x->entry_used = (uint8_t)((uint32_t)x->entry_used + count);
    x->daq_state = XCP_DAQ_ENTRIES;
    return XCP_NO_ERROR;
}

static uint8_t cmd_set_daq_ptr(eps_xcp_t *x, const uint8_t *c)
{
    const uint16_t daq = xcp_get_u16(&c[2]);
    if ((daq >= x->daq_count) || (c[4] >= x->list[daq].odt_count) ||
        (c[5] >= x->odt[(uint32_t)x->list[daq].first_odt + c[4]].entry_count)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    if ((x->list[daq].flags & XCP_LIST_RUNNING) != 0u) {
        return EPS_XCP_ERR_DAQ_ACTIVE;
    }
    x->ptr_daq = (uint8_t)daq;
    x->ptr_odt = c[4];
    x->ptr_entry = c[5];
    x->ptr_valid = 1u;
    return XCP_NO_ERROR;
}

static uint8_t cmd_write_daq(eps_xcp_t *x, const uint8_t *c)
{
    if (x->ptr_valid == 0u) {
        return EPS_XCP_ERR_SEQUENCE; /* no SET_DAQ_PTR, or past the ODT's last entry */
    }
    const eps_xcp_daq_list_t *d = &x->list[x->ptr_daq];
    if ((d->flags & XCP_LIST_RUNNING) != 0u) {
        return EPS_XCP_ERR_DAQ_ACTIVE;
    }
    const uint32_t size = c[2];
    if ((c[1] != XCP_BIT_OFFSET_NONE) || (size == 0u) || (size > XCP_DTO_DATA_BYTES) ||
        (c[3] != 0u)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    uint32_t off = 0u;
    if (find_region(x, xcp_get_u32(&c[4]), size, &off) != EPS_XCP_REGION_MEAS) {
        return EPS_XCP_ERR_ACCESS_DENIED; /* DAQ samples the measurement area only */
    }
    eps_xcp_odt_t *o = &x->odt[(uint32_t)d->first_odt + x->ptr_odt];
    uint32_t bytes = size;
    for (uint32_t k = 0u; k < o->entry_count; k++) {
        if (k != x->ptr_entry) {
            bytes += x->entry[(uint32_t)o->first_entry + k].size;
        }
    }
    if (bytes > XCP_DTO_DATA_BYTES) {
        return EPS_XCP_ERR_DAQ_CONFIG; /* the ODT would not fit one DAQ frame */
    }
    eps_xcp_odt_entry_t *e = &x->entry[(uint32_t)o->first_entry + x->ptr_entry];
    e->offset = (uint8_t)off;
    e->size = (uint8_t)size;
    odt_map(x, o);
    x->ptr_entry++;
    if (x->ptr_entry >= o->entry_count) {
        x->ptr_valid = 0u;
    }
    return XCP_NO_ERROR;
}

static uint8_t cmd_set_daq_list_mode(eps_xcp_t *x, const uint8_t *c)
{
    const uint16_t daq = xcp_get_u16(&c[2]);
    if (daq >= x->daq_count) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    eps_xcp_daq_list_t *d = &x->list[daq];
    if ((d->flags & XCP_LIST_RUNNING) != 0u) {
        return EPS_XCP_ERR_DAQ_ACTIVE;
    }
    if (c[1] != 0u) {
        return EPS_XCP_ERR_MODE_NOT_VALID; /* no alternating, STIM, timestamp or PID_OFF */
    }
    if ((xcp_get_u16(&c[4]) != 0u) || (c[6] == 0u)) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* event channel 0 only; prescaler >= 1 */
    }
    d->prescaler = c[6];
    d->priority = c[7];
    d->flags |= XCP_LIST_MODE_SET;
    return XCP_NO_ERROR;
}

static uint8_t cmd_start_stop_daq_list(eps_xcp_t *x, const uint8_t *c, uint8_t *res)
{
    const uint8_t mode = c[1];
    const uint16_t daq = xcp_get_u16(&c[2]);
    if (mode > 2u) {
        return EPS_XCP_ERR_MODE_NOT_VALID;
    }
    if (daq >= x->daq_count) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    eps_xcp_daq_list_t *d = &x->list[daq];
    if ((mode != 0u) && !list_is_complete(x, d)) {
        return EPS_XCP_ERR_DAQ_CONFIG;
    }
    if (mode == 0u) {
        d->flags &= (uint8_t)~XCP_LIST_RUNNING;
    } else if (mode == 1u) {
        list_start(d);
    } else {
        d->flags |= XCP_LIST_SELECTED;
    }
    res[1] = d->first_odt; /* FIRST_PID */
    return XCP_NO_ERROR;
}

static uint8_t cmd_start_stop_synch(eps_xcp_t *x, const uint8_t *c)
{
    const uint8_t mode = c[1];
    if (mode > 2u) {
        return EPS_XCP_ERR_MODE_NOT_VALID;
    }
    for (uint32_t i = 0u; i < x->daq_count; i++) {
        eps_xcp_daq_list_t *d = &x->list[i];
        const bool selected = (d->flags & XCP_LIST_SELECTED) != 0u;
        if ((mode == 1u) && selected) {
            list_start(d); /* start selected */
        } else if ((mode == 0u) || ((mode == 2u) && selected)) {
            d->flags &= (uint8_t) ~(XCP_LIST_RUNNING | XCP_LIST_SELECTED); /* stop all, selected */
        } else {
            /* not selected: unchanged */
        }
    }
    return XCP_NO_ERROR;
}

static uint8_t cmd_get_daq_event_info(eps_xcp_t *x, const uint8_t *c, uint8_t *res)
{
    if (xcp_get_u16(&c[2]) != 0u) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* event channel 0 only */
    }
    res[1] = XCP_EVENT_PROPERTIES;
    res[2] = EPS_XCP_MAX_DAQ; /* MAX_DAQ_LIST */
    res[3] = (uint8_t)eps_xcp_map.region[EPS_XCP_REGION_EVENT_NAME].size;
    res[4] = EPS_XCP_EVENT_PERIOD_MS; /* EVENT_CHANNEL_TIME_CYCLE */
    res[5] = XCP_EVENT_TIME_UNIT_1MS;
    res[6] = 0u;                                                 /* EVENT_CHANNEL_PRIORITY */
    x->mta = eps_xcp_map.region[EPS_XCP_REGION_EVENT_NAME].base; /* the master uploads the name */
    return XCP_NO_ERROR;
}

/* The shortest frame of each command of this slave, by its code; 0: not one of them. */
static uint8_t min_len(uint8_t code)
{
    switch (code) {
    case EPS_XCP_CMD_DISCONNECT:
    case EPS_XCP_CMD_GET_STATUS:
    case EPS_XCP_CMD_SYNCH:
    case EPS_XCP_CMD_GET_COMM_MODE_INFO:
    case EPS_XCP_CMD_FREE_DAQ:
    case EPS_XCP_CMD_GET_DAQ_PROCESSOR_INFO:
    case EPS_XCP_CMD_GET_DAQ_RESOLUTION_INFO:
        return 1u;
    case EPS_XCP_CMD_CONNECT:
    case EPS_XCP_CMD_GET_ID:
    case EPS_XCP_CMD_UNLOCK: /* then 2 + the part's bytes, checked by cmd_unlock */
    case EPS_XCP_CMD_UPLOAD:
    case EPS_XCP_CMD_DOWNLOAD: /* then 2 + n, checked by cmd_download */
    case EPS_XCP_CMD_START_STOP_SYNCH:
        return 2u;
    case EPS_XCP_CMD_GET_CAL_PAGE:
    case EPS_XCP_CMD_GET_SEED:
        return 3u;
    case EPS_XCP_CMD_SET_CAL_PAGE:
    case EPS_XCP_CMD_ALLOC_DAQ:
    case EPS_XCP_CMD_START_STOP_DAQ_LIST:
    case EPS_XCP_CMD_GET_DAQ_EVENT_INFO:
        return 4u;
    case EPS_XCP_CMD_ALLOC_ODT:
        return 5u;
    case EPS_XCP_CMD_ALLOC_ODT_ENTRY:
    case EPS_XCP_CMD_SET_DAQ_PTR:
        return 6u;
    case EPS_XCP_CMD_SET_MTA:
    case EPS_XCP_CMD_SHORT_UPLOAD:
    case EPS_XCP_CMD_BUILD_CHECKSUM:
    case EPS_XCP_CMD_WRITE_DAQ:
    case EPS_XCP_CMD_SET_DAQ_LIST_MODE:
        return 8u;
    default:
        return 0u;
    }
}

/* The resource a command needs unlocked (docs/xcp.md, "Protection"), 0 for none; the reads
 * (UPLOAD, SHORT_UPLOAD, BUILD_CHECKSUM) need CAL/PAG by their region (read_region_of). */
static uint8_t resource_of(uint8_t code)
{
    switch (code) {
    case EPS_XCP_CMD_DOWNLOAD:
    case EPS_XCP_CMD_SET_CAL_PAGE:
    case EPS_XCP_CMD_GET_CAL_PAGE:
        return EPS_XCP_RESOURCE_CAL_PAG;
    case EPS_XCP_CMD_FREE_DAQ:
    case EPS_XCP_CMD_ALLOC_DAQ:
    case EPS_XCP_CMD_ALLOC_ODT:
    case EPS_XCP_CMD_ALLOC_ODT_ENTRY:
    case EPS_XCP_CMD_SET_DAQ_PTR:
    case EPS_XCP_CMD_WRITE_DAQ:
    case EPS_XCP_CMD_SET_DAQ_LIST_MODE:
    case EPS_XCP_CMD_START_STOP_DAQ_LIST:
    case EPS_XCP_CMD_START_STOP_SYNCH:
        return EPS_XCP_RESOURCE_DAQ;
    default:
        return 0u;
    }
}

/* The commands that answer with fixed bytes, or only change the session. */
static uint8_t cmd_simple(eps_xcp_t *x, uint8_t code, uint8_t *res)
{
    switch (code) {
    case EPS_XCP_CMD_DISCONNECT:
        session_end(x);
        return XCP_NO_ERROR;
    case EPS_XCP_CMD_GET_STATUS:
        res[1] = daq_is_running(x) ? XCP_SESSION_DAQ_RUNNING : 0u;
        res[2] = x->locked;  /* the resources still protected */
        return XCP_NO_ERROR; /* state 0, session configuration id 0 */
    case EPS_XCP_CMD_SYNCH:
        return EPS_XCP_ERR_CMD_SYNCH;
    case EPS_XCP_CMD_GET_COMM_MODE_INFO:
        /* no master block mode, no interleaved mode; the driver version: sat.h's */
        res[7] = (uint8_t)(((uint32_t)SAT_VERSION_MAJOR * 16u) + (uint32_t)SAT_VERSION_MINOR);
        return XCP_NO_ERROR;
    case EPS_XCP_CMD_FREE_DAQ:
        daq_free(x);
        return XCP_NO_ERROR;
    case EPS_XCP_CMD_GET_DAQ_PROCESSOR_INFO:
        res[1] = XCP_DAQ_PROPERTIES;
        xcp_put_u16(&res[2], x->daq_count); /* MAX_DAQ = MIN_DAQ + DAQ_COUNT */
        xcp_put_u16(&res[4], 1u);           /* MAX_EVENT_CHANNEL */
        res[6] = 0u;                        /* MIN_DAQ: no predefined list */
        res[7] = XCP_DAQ_KEY_BYTE;
        return XCP_NO_ERROR;
    default: /* EPS_XCP_CMD_GET_DAQ_RESOLUTION_INFO: byte granularity, entries up to 7 bytes,
                no STIM, no timestamp */
        res[1] = 1u;
        res[2] = (uint8_t)XCP_DTO_DATA_BYTES;
        res[3] = 1u;
        return XCP_NO_ERROR;
    }
}

/* The command kept in this tick (connected, or CONNECT): XCP_NO_ERROR with the positive
 * response in res[1..7], or the error code (res[2..7] 0 but BUILD_CHECKSUM's largest block). */
static uint8_t execute(eps_xcp_t *x, eps_loop_t *l, uint8_t *res)
{
    const uint8_t *c = x->cmd;
    const uint8_t need = min_len(c[0]);
    if (need == 0u) {
        return EPS_XCP_ERR_CMD_UNKNOWN;
    }
    if (x->cmd_len < need) {
        return EPS_XCP_ERR_CMD_SYNTAX;
    }
    if ((x->locked & resource_of(c[0])) != 0u) {
        return EPS_XCP_ERR_ACCESS_LOCKED; /* GET_SEED and UNLOCK first */
    }
    switch (c[0]) {
    case EPS_XCP_CMD_CONNECT:
        return cmd_connect(x, l, c, res);
    case EPS_XCP_CMD_GET_ID:
        return cmd_get_id(x, c, res);
    case EPS_XCP_CMD_GET_SEED:
        return cmd_get_seed(x, l, c, res);
    case EPS_XCP_CMD_UNLOCK:
        return cmd_unlock(x, c, x->cmd_len, res);
    case EPS_XCP_CMD_SET_MTA:
        return cmd_set_mta(x, c);
    case EPS_XCP_CMD_UPLOAD:
        return cmd_upload(x, l, c, res);
    case EPS_XCP_CMD_SHORT_UPLOAD:
        return cmd_short_upload(x, l, c, res);
    case EPS_XCP_CMD_BUILD_CHECKSUM:
        return cmd_build_checksum(x, l, c, res);
    case EPS_XCP_CMD_DOWNLOAD:
        return cmd_download(x, l, c, x->cmd_len);
    case EPS_XCP_CMD_SET_CAL_PAGE:
        return cmd_set_cal_page(x, c);
    case EPS_XCP_CMD_GET_CAL_PAGE:
        return cmd_get_cal_page(x, c, res);
    case EPS_XCP_CMD_ALLOC_DAQ:
        return cmd_alloc_daq(x, c);
    case EPS_XCP_CMD_ALLOC_ODT:
        return cmd_alloc_odt(x, c);
    case EPS_XCP_CMD_ALLOC_ODT_ENTRY:
        return cmd_alloc_odt_entry(x, c);
    case EPS_XCP_CMD_SET_DAQ_PTR:
        return cmd_set_daq_ptr(x, c);
    case EPS_XCP_CMD_WRITE_DAQ:
        return cmd_write_daq(x, c);
    case EPS_XCP_CMD_SET_DAQ_LIST_MODE:
        return cmd_set_daq_list_mode(x, c);
    case EPS_XCP_CMD_START_STOP_DAQ_LIST:
        return cmd_start_stop_daq_list(x, c, res);
    case EPS_XCP_CMD_START_STOP_SYNCH:
        return cmd_start_stop_synch(x, c);
    case EPS_XCP_CMD_GET_DAQ_EVENT_INFO:
        return cmd_get_daq_event_info(x, c, res);
    default:
        return cmd_simple(x, c[0], res);
    }
}

/* --- the interface of eps_xcp.h ---------------------------------------------------------- */

const eps_xcp_stats_t *eps_xcp_stats(const eps_xcp_t *x)
{
    return &x->stats;
}

bool eps_xcp_is_connected(const eps_xcp_t *x)
{
    return x->connected != 0u;
}

void eps_xcp_init(eps_xcp_t *x, uint16_t cmd_id, uint16_t res_id, eps_xcp_tables_t *tables,
                  eps_xcp_key_check_t key_check, void *key_ctx)
{
    (void)memset(x, 0, sizeof *x);
    x->cmd_id = cmd_id;
    x->res_id = res_id;
    x->key_check = key_check;
    x->key_ctx = key_ctx; /* locked is set by CONNECT: nothing else is answered before it */
    if (tables != NULL) {
        (void)memset(tables, 0, sizeof *tables);
        tables->slot = EPS_XCP_NO_SLOT;
        x->tables = tables;
    }
}

void eps_xcp_receive(eps_xcp_t *x, const eps_can_frame_t *f)
{
    if (((f->flags & (EPS_CAN_FLAG_RTR | EPS_CAN_FLAG_FD)) != 0u) || (f->dlc == 0u) ||
        (f->dlc > EPS_XCP_MAX_CTO) || (x->have_cmd != 0u)) {
        eps_count_add(&x->stats.rx_dropped, 1u);
        return;
    }
    (void)memset(x->cmd, 0, sizeof x->cmd);
    (void)memcpy(x->cmd, f->data, f->dlc);
    x->cmd_len = f->dlc;
    x->have_cmd = 1u;
}

void eps_xcp_answer(eps_xcp_t *x, eps_loop_t *l)
{
    if (x->have_cmd == 0u) {
        return;
    }
    x->have_cmd = 0u;
    if ((x->connected == 0u) && (x->cmd[0] != EPS_XCP_CMD_CONNECT)) {
        eps_count_add(&x->stats.ignored, 1u); /* the standard: nothing but CONNECT before CONNECT */
        return;
    }
    eps_can_frame_t f;
    (void)memset(&f, 0, sizeof f);
    f.data[0] = EPS_XCP_PID_RES;
    const uint8_t err = execute(x, l, f.data);
    if (err != XCP_NO_ERROR) {
        f.data[0] = EPS_XCP_PID_ERR;
        f.data[1] = err;
        eps_count_add(&x->stats.errors, 1u);
    }
    eps_count_add(&x->stats.cmds, 1u);
    xcp_transmit(x, l, &f);
}

void eps_xcp_event(eps_xcp_t *x, const eps_loop_t *l, uint32_t start_us)
{
    if (x->event_started == 0u) {
        x->event_started = 1u;
        x->next_event_us = start_us;
    }
    if (!eps_time_is_reached(start_us, x->next_event_us)) {
        return;
    }
    x->next_event_us += XCP_EVENT_PERIOD_US;
    if (eps_time_is_reached(start_us, x->next_event_us)) {
        x->next_event_us = start_us + XCP_EVENT_PERIOD_US; /* after a stall: a new grid */
    }
    bool sampled = false;
    for (uint32_t i = 0u; i < x->daq_count; i++) {
        eps_xcp_daq_list_t *d = &x->list[i];
        if ((d->flags & XCP_LIST_RUNNING) == 0u) {
            continue;
        }
        d->events++;
        if (d->events < d->prescaler) {
            continue;
        }
        d->events = 0u;
        if (!sampled) {
            eps_xcp_layout_meas(l, x, x->meas); /* one image for every list of the event */
            sampled = true;
        }
        for (uint32_t j = 0u; j < d->odt_count; j++) {
            send_dto(x, l, (uint32_t)d->first_odt + j);
        }
    }
}
