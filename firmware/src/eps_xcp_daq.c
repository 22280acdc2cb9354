/*
 * eps_xcp_daq.c - DAQ of the XCP slave (docs/xcp.md, "DAQ"): the lists, ODTs and entries of
 * the static DAQ memory and their allocation sequence, the DAQ commands, and event channel 0,
 * which samples the measurement area and sends the DAQ frames of the running lists.
 */
#include "eps_xcp_int.h"

#include "eps_int.h"

#include <stddef.h>
#include <string.h>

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

/* GET_DAQ_PROCESSOR_INFO: DAQ_PROPERTIES = dynamic configuration | prescaler; DAQ_KEY_BYTE =
 * absolute ODT number as identification, one address extension for all entries of a list */
#define XCP_DAQ_PROPERTIES 0x03u
#define XCP_DAQ_KEY_BYTE 0x30u
/* GET_DAQ_EVENT_INFO: DAQ_EVENT_PROPERTIES = DAQ | consistency on the event channel; time unit
 * 1 ms (EVENT_CHANNEL_TIME_UNIT 6) */
#define XCP_EVENT_PROPERTIES 0x84u
#define XCP_EVENT_TIME_UNIT_1MS 6u
#define XCP_EVENT_PERIOD_US (EPS_XCP_EVENT_PERIOD_MS * 1000u)
/* WRITE_DAQ: bit offset "not used" */
#define XCP_BIT_OFFSET_NONE 0xFFu
/* A DAQ frame: its packet identifier (the ODT's absolute number), then the ODT's bytes */
#define XCP_DTO_PID 0u
#define XCP_DTO_DATA 1u
/* The most data bytes of one DAQ frame (after its packet id) */
#define XCP_DTO_DATA_BYTES (EPS_XCP_MAX_DTO - 1u)

#if EPS_XCP_MEAS_SIZE > 255u
#error "the measurement area must fit the 8-bit offsets of eps_xcp_odt_entry_t"
#endif

/* true while a DAQ list runs */
bool eps_xcp_daq_is_running(const eps_xcp_t *x)
{
    for (uint32_t i = 0u; i < x->daq_count; i++) {
        if ((x->list[i].flags & XCP_LIST_RUNNING) != 0u) {
            return true;
        }
    }
    return false;
}

/* FREE_DAQ: every list stopped and freed, the allocation sequence from its start. */
void eps_xcp_daq_free(eps_xcp_t *x)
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
    f.data[XCP_DTO_PID] = (uint8_t)odt;
    const eps_xcp_odt_t *o = &x->odt[odt];
    for (uint32_t i = 0u; i < o->bytes; i++) { /* bytes <= 7 (WRITE_DAQ) */
        f.data[XCP_DTO_DATA + i] = x->meas[o->src[i]];
    }
    eps_xcp_transmit(x, l, &f);
    eps_count_add(&x->stats.daq_frames, 1u);
}

/* --- the DAQ commands ------------------------------------------------------------------- */

/* ALLOC_DAQ: the number of lists (WORD) */
#define XCP_CMD_ALLOC_DAQ_COUNT 2u

uint8_t eps_xcp_cmd_alloc_daq(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    if (x->daq_state != XCP_DAQ_FREE) {
        return EPS_XCP_ERR_SEQUENCE;
    }
    const uint16_t count = eps_xcp_get_u16(&c[XCP_CMD_ALLOC_DAQ_COUNT]);
    if (count > EPS_XCP_MAX_DAQ) {
        return EPS_XCP_ERR_MEMORY_OVERFLOW;
    }
    x->daq_count = (uint8_t)count;
    x->daq_state = XCP_DAQ_LISTS;
    return XCP_NO_ERROR;
}

/* ALLOC_ODT: the list (WORD) and its number of ODTs */
#define XCP_CMD_ALLOC_ODT_DAQ 2u
#define XCP_CMD_ALLOC_ODT_COUNT 4u

uint8_t eps_xcp_cmd_alloc_odt(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    if ((x->daq_state != XCP_DAQ_LISTS) && (x->daq_state != XCP_DAQ_ODTS)) {
        return EPS_XCP_ERR_SEQUENCE;
    }
    const uint16_t daq = eps_xcp_get_u16(&c[XCP_CMD_ALLOC_ODT_DAQ]);
    const uint32_t count = c[XCP_CMD_ALLOC_ODT_COUNT];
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

/* ALLOC_ODT_ENTRY: the list (WORD), the ODT of it and its number of entries */
#define XCP_CMD_ALLOC_ODT_ENTRY_DAQ 2u
#define XCP_CMD_ALLOC_ODT_ENTRY_ODT 4u
#define XCP_CMD_ALLOC_ODT_ENTRY_COUNT 5u

uint8_t eps_xcp_cmd_alloc_odt_entry(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                    eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    if ((x->daq_state != XCP_DAQ_ODTS) && (x->daq_state != XCP_DAQ_ENTRIES)) {
        return EPS_XCP_ERR_SEQUENCE;
    }
    const uint16_t daq = eps_xcp_get_u16(&c[XCP_CMD_ALLOC_ODT_ENTRY_DAQ]);
    const uint32_t count = c[XCP_CMD_ALLOC_ODT_ENTRY_COUNT];
    if ((daq >= x->daq_count) || (c[XCP_CMD_ALLOC_ODT_ENTRY_ODT] >= x->list[daq].odt_count) ||
        (count == 0u) || (count > XCP_DTO_DATA_BYTES)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    eps_xcp_odt_t *o = &x->odt[(uint32_t)x->list[daq].first_odt + c[XCP_CMD_ALLOC_ODT_ENTRY_ODT]];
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

/* SET_DAQ_PTR: the list (WORD), the ODT of it and the entry of that */
#define XCP_CMD_SET_DAQ_PTR_DAQ 2u
#define XCP_CMD_SET_DAQ_PTR_ODT 4u
#define XCP_CMD_SET_DAQ_PTR_ENTRY 5u

uint8_t eps_xcp_cmd_set_daq_ptr(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    const uint16_t daq = eps_xcp_get_u16(&c[XCP_CMD_SET_DAQ_PTR_DAQ]);
    if ((daq >= x->daq_count) || (c[XCP_CMD_SET_DAQ_PTR_ODT] >= x->list[daq].odt_count) ||
        (c[XCP_CMD_SET_DAQ_PTR_ENTRY] >=
         x->odt[(uint32_t)x->list[daq].first_odt + c[XCP_CMD_SET_DAQ_PTR_ODT]].entry_count)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    if ((x->list[daq].flags & XCP_LIST_RUNNING) != 0u) {
        return EPS_XCP_ERR_DAQ_ACTIVE;
    }
    x->ptr_daq = (uint8_t)daq;
    x->ptr_odt = c[XCP_CMD_SET_DAQ_PTR_ODT];
    x->ptr_entry = c[XCP_CMD_SET_DAQ_PTR_ENTRY];
    x->ptr_valid = 1u;
    return XCP_NO_ERROR;
}

/* WRITE_DAQ: the bit offset, the size, the address extension and the address (DWORD) */
#define XCP_CMD_WRITE_DAQ_BIT_OFFSET 1u
#define XCP_CMD_WRITE_DAQ_SIZE 2u
#define XCP_CMD_WRITE_DAQ_ADDR_EXT 3u
#define XCP_CMD_WRITE_DAQ_ADDR 4u

uint8_t eps_xcp_cmd_write_daq(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    if (x->ptr_valid == 0u) {
        return EPS_XCP_ERR_SEQUENCE; /* no SET_DAQ_PTR, or past the ODT's last entry */
    }
    const eps_xcp_daq_list_t *d = &x->list[x->ptr_daq];
    if ((d->flags & XCP_LIST_RUNNING) != 0u) {
        return EPS_XCP_ERR_DAQ_ACTIVE;
    }
    const uint32_t size = c[XCP_CMD_WRITE_DAQ_SIZE];
    if ((c[XCP_CMD_WRITE_DAQ_BIT_OFFSET] != XCP_BIT_OFFSET_NONE) || (size == 0u) ||
        (size > XCP_DTO_DATA_BYTES) || (c[XCP_CMD_WRITE_DAQ_ADDR_EXT] != 0u)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    uint32_t off = 0u;
    if (eps_xcp_find_region(x, eps_xcp_get_u32(&c[XCP_CMD_WRITE_DAQ_ADDR]), size, &off) !=
        EPS_XCP_REGION_MEAS) {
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

/* SET_DAQ_LIST_MODE: the mode, the list (WORD), the event channel (WORD), the prescaler and
 * the priority */
#define XCP_CMD_SET_DAQ_LIST_MODE_MODE 1u
#define XCP_CMD_SET_DAQ_LIST_MODE_DAQ 2u
#define XCP_CMD_SET_DAQ_LIST_MODE_EVENT 4u
#define XCP_CMD_SET_DAQ_LIST_MODE_PRESCALER 6u
#define XCP_CMD_SET_DAQ_LIST_MODE_PRIORITY 7u

uint8_t eps_xcp_cmd_set_daq_list_mode(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                      eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    const uint16_t daq = eps_xcp_get_u16(&c[XCP_CMD_SET_DAQ_LIST_MODE_DAQ]);
    if (daq >= x->daq_count) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    eps_xcp_daq_list_t *d = &x->list[daq];
    if ((d->flags & XCP_LIST_RUNNING) != 0u) {
        return EPS_XCP_ERR_DAQ_ACTIVE;
    }
    if (c[XCP_CMD_SET_DAQ_LIST_MODE_MODE] != 0u) {
        return EPS_XCP_ERR_MODE_NOT_VALID; /* no alternating, STIM, timestamp or PID_OFF */
    }
    if ((eps_xcp_get_u16(&c[XCP_CMD_SET_DAQ_LIST_MODE_EVENT]) != 0u) ||
        (c[XCP_CMD_SET_DAQ_LIST_MODE_PRESCALER] == 0u)) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* event channel 0 only; prescaler >= 1 */
    }
    d->prescaler = c[XCP_CMD_SET_DAQ_LIST_MODE_PRESCALER];
    d->priority = c[XCP_CMD_SET_DAQ_LIST_MODE_PRIORITY];
    d->flags |= XCP_LIST_MODE_SET;
    return XCP_NO_ERROR;
}

/* START_STOP_DAQ_LIST: the mode and the list (WORD); the answer's FIRST_PID */
#define XCP_CMD_START_STOP_DAQ_LIST_MODE 1u
#define XCP_CMD_START_STOP_DAQ_LIST_DAQ 2u
#define XCP_RES_START_STOP_DAQ_LIST_FIRST_PID 1u

uint8_t eps_xcp_cmd_start_stop_daq_list(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                        eps_can_frame_t *ans)
{
    (void)l;
    uint8_t *res = ans->data;
    const uint8_t mode = c[XCP_CMD_START_STOP_DAQ_LIST_MODE];
    const uint16_t daq = eps_xcp_get_u16(&c[XCP_CMD_START_STOP_DAQ_LIST_DAQ]);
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
    res[XCP_RES_START_STOP_DAQ_LIST_FIRST_PID] = d->first_odt; /* FIRST_PID */
    return XCP_NO_ERROR;
}

/* START_STOP_SYNCH: the mode */
#define XCP_CMD_START_STOP_SYNCH_MODE 1u

uint8_t eps_xcp_cmd_start_stop_synch(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                     eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    const uint8_t mode = c[XCP_CMD_START_STOP_SYNCH_MODE];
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

/* GET_DAQ_EVENT_INFO: the event channel (WORD); the answer's DAQ_EVENT_PROPERTIES,
 * MAX_DAQ_LIST, EVENT_CHANNEL_NAME_LENGTH, EVENT_CHANNEL_TIME_CYCLE, EVENT_CHANNEL_TIME_UNIT and
 * EVENT_CHANNEL_PRIORITY */
#define XCP_CMD_GET_DAQ_EVENT_INFO_EVENT 2u
#define XCP_RES_GET_DAQ_EVENT_INFO_PROPERTIES 1u
#define XCP_RES_GET_DAQ_EVENT_INFO_MAX_DAQ_LIST 2u
#define XCP_RES_GET_DAQ_EVENT_INFO_NAME_LENGTH 3u
#define XCP_RES_GET_DAQ_EVENT_INFO_TIME_CYCLE 4u
#define XCP_RES_GET_DAQ_EVENT_INFO_TIME_UNIT 5u
#define XCP_RES_GET_DAQ_EVENT_INFO_PRIORITY 6u

uint8_t eps_xcp_cmd_get_daq_event_info(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                       eps_can_frame_t *ans)
{
    (void)l;
    uint8_t *res = ans->data;
    if (eps_xcp_get_u16(&c[XCP_CMD_GET_DAQ_EVENT_INFO_EVENT]) != 0u) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* event channel 0 only */
    }
    res[XCP_RES_GET_DAQ_EVENT_INFO_PROPERTIES] = XCP_EVENT_PROPERTIES;
    res[XCP_RES_GET_DAQ_EVENT_INFO_MAX_DAQ_LIST] = EPS_XCP_MAX_DAQ;
    res[XCP_RES_GET_DAQ_EVENT_INFO_NAME_LENGTH] =
        (uint8_t)eps_xcp_map.region[EPS_XCP_REGION_EVENT_NAME].size;
    res[XCP_RES_GET_DAQ_EVENT_INFO_TIME_CYCLE] = EPS_XCP_EVENT_PERIOD_MS;
    res[XCP_RES_GET_DAQ_EVENT_INFO_TIME_UNIT] = XCP_EVENT_TIME_UNIT_1MS;
    res[XCP_RES_GET_DAQ_EVENT_INFO_PRIORITY] = 0u;
    x->mta = eps_xcp_map.region[EPS_XCP_REGION_EVENT_NAME].base; /* the master uploads the name */
    return XCP_NO_ERROR;
}

uint8_t eps_xcp_cmd_free_daq(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    (void)c;
    (void)ans;
    eps_xcp_daq_free(x);
    return XCP_NO_ERROR;
}

/* GET_DAQ_PROCESSOR_INFO: the answer's DAQ_PROPERTIES, MAX_DAQ (WORD), MAX_EVENT_CHANNEL
 * (WORD), MIN_DAQ and DAQ_KEY_BYTE */
#define XCP_RES_GET_DAQ_PROCESSOR_INFO_PROPERTIES 1u
#define XCP_RES_GET_DAQ_PROCESSOR_INFO_MAX_DAQ 2u
#define XCP_RES_GET_DAQ_PROCESSOR_INFO_MAX_EVENT_CHANNEL 4u
#define XCP_RES_GET_DAQ_PROCESSOR_INFO_MIN_DAQ 6u
#define XCP_RES_GET_DAQ_PROCESSOR_INFO_DAQ_KEY_BYTE 7u

uint8_t eps_xcp_cmd_get_daq_processor_info(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                           eps_can_frame_t *ans)
{
    (void)l;
    (void)c;
    uint8_t *res = ans->data;
    res[XCP_RES_GET_DAQ_PROCESSOR_INFO_PROPERTIES] = XCP_DAQ_PROPERTIES;
    /* MAX_DAQ = MIN_DAQ + DAQ_COUNT: the lists allocated */
    eps_xcp_put_u16(&res[XCP_RES_GET_DAQ_PROCESSOR_INFO_MAX_DAQ], x->daq_count);
    eps_xcp_put_u16(&res[XCP_RES_GET_DAQ_PROCESSOR_INFO_MAX_EVENT_CHANNEL], 1u);
    res[XCP_RES_GET_DAQ_PROCESSOR_INFO_MIN_DAQ] = 0u; /* no predefined list */
    res[XCP_RES_GET_DAQ_PROCESSOR_INFO_DAQ_KEY_BYTE] = XCP_DAQ_KEY_BYTE;
    return XCP_NO_ERROR;
}

/* GET_DAQ_RESOLUTION_INFO: the answer's GRANULARITY_ODT_ENTRY_SIZE_DAQ,
 * MAX_ODT_ENTRY_SIZE_DAQ and GRANULARITY_ODT_ENTRY_SIZE_STIM */
#define XCP_RES_GET_DAQ_RESOLUTION_INFO_GRANULARITY_DAQ 1u
#define XCP_RES_GET_DAQ_RESOLUTION_INFO_MAX_ENTRY_DAQ 2u
#define XCP_RES_GET_DAQ_RESOLUTION_INFO_GRANULARITY_STIM 3u

/* byte granularity, entries up to 7 bytes, no STIM, no timestamp */
uint8_t eps_xcp_cmd_get_daq_resolution_info(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                            eps_can_frame_t *ans)
{
    (void)x;
    (void)l;
    (void)c;
    uint8_t *res = ans->data;
    res[XCP_RES_GET_DAQ_RESOLUTION_INFO_GRANULARITY_DAQ] = 1u;
    res[XCP_RES_GET_DAQ_RESOLUTION_INFO_MAX_ENTRY_DAQ] = (uint8_t)XCP_DTO_DATA_BYTES;
    res[XCP_RES_GET_DAQ_RESOLUTION_INFO_GRANULARITY_STIM] = 1u;
    return XCP_NO_ERROR;
}

/* --- event channel 0 --------------------------------------------------------------------- */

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
