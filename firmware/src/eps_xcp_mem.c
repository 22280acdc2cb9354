/*
 * eps_xcp_mem.c - the virtual address map of the XCP slave (eps/eps_xcp_layout.h, docs/xcp.md,
 * "Address map"): the regions every access is checked against, the reads of UPLOAD,
 * SHORT_UPLOAD and BUILD_CHECKSUM, DOWNLOAD's writes (a stage, a slot's command, the table
 * load area), the MTA and the calibration page. Calibration goes through eps_params_write(),
 * as SAT_PARAM_WRITE's; the table load area is eps_xcp_table.c's.
 */
#include "eps_xcp_int.h"

#include "eps_xcp_table.h"

#include <stddef.h>
#include <string.h>

/* The regions of the address map are eps_xcp_map.region[EPS_XCP_REGION_*] (the descriptor of
 * the generated layout, which the linked image carries); eps_xcp_find_region()'s "none" */
#define XCP_REGION_NONE 0xFFu

/* SET_CAL_PAGE mode bits: ECU access, XCP access, all segments */
#define XCP_PAGE_MODE_ECU 0x01u
#define XCP_PAGE_MODE_XCP 0x02u
#define XCP_PAGE_MODE_ALL 0x80u
/* The most data bytes of one UPLOAD, and of one DOWNLOAD (after its length byte) */
#define XCP_UPLOAD_BYTES (EPS_XCP_MAX_CTO - 1u)
#define XCP_DOWNLOAD_BYTES (EPS_XCP_MAX_CTO - 2u)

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

/* The region holding all of [addr, addr + n), n >= 1, and the offset of addr in it; else
 * XCP_REGION_NONE. */
uint8_t eps_xcp_find_region(const eps_xcp_t *x, uint32_t addr, uint32_t n, uint32_t *off)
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
            eps_xcp_put_u32(&dst[done], w); /* a whole word */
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

/* The region holding [addr, addr + n) as eps_xcp_find_region() finds it, for a read: XCP_NO_ERROR,
 * ERR_ACCESS_DENIED (not inside one region) or ERR_ACCESS_LOCKED (CAL/PAG still locked). */
static uint8_t read_region_of(const eps_xcp_t *x, uint32_t addr, uint32_t n, uint8_t *region,
                              uint32_t *off)
{
    *region = eps_xcp_find_region(x, addr, n, off);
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
    const uint8_t region = eps_xcp_find_region(x, addr, n, &off);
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
                        (uint8_t)((in / 4u) + 1u), (int32_t)eps_xcp_get_u32(data));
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

/* --- the commands of the address map ------------------------------------------------------ */

/* SET_MTA: the address extension and the address (DWORD) */
#define XCP_CMD_SET_MTA_ADDR_EXT 3u
#define XCP_CMD_SET_MTA_ADDR 4u

uint8_t eps_xcp_cmd_set_mta(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    if (c[XCP_CMD_SET_MTA_ADDR_EXT] != 0u) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* address extension 0 only */
    }
    x->mta = eps_xcp_get_u32(&c[XCP_CMD_SET_MTA_ADDR]);
    return XCP_NO_ERROR;
}

/* UPLOAD: the number of bytes; the answer's data */
#define XCP_CMD_UPLOAD_SIZE 1u
#define XCP_RES_UPLOAD_DATA 1u

uint8_t eps_xcp_cmd_upload(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    uint8_t *res = ans->data;
    const uint32_t n = c[XCP_CMD_UPLOAD_SIZE];
    if ((n == 0u) || (n > XCP_UPLOAD_BYTES)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    const uint8_t err = read_mem(x, l, x->mta, n, &res[XCP_RES_UPLOAD_DATA]);
    if (err == XCP_NO_ERROR) {
        x->mta += n;
    }
    return err;
}

/* SHORT_UPLOAD: the number of bytes, the address extension and the address (DWORD); the
 * answer's data */
#define XCP_CMD_SHORT_UPLOAD_SIZE 1u
#define XCP_CMD_SHORT_UPLOAD_ADDR_EXT 3u
#define XCP_CMD_SHORT_UPLOAD_ADDR 4u
#define XCP_RES_SHORT_UPLOAD_DATA 1u

uint8_t eps_xcp_cmd_short_upload(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                 eps_can_frame_t *ans)
{
    uint8_t *res = ans->data;
    const uint32_t n = c[XCP_CMD_SHORT_UPLOAD_SIZE];
    if ((n == 0u) || (n > XCP_UPLOAD_BYTES) || (c[XCP_CMD_SHORT_UPLOAD_ADDR_EXT] != 0u)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    const uint32_t addr = eps_xcp_get_u32(&c[XCP_CMD_SHORT_UPLOAD_ADDR]);
    const uint8_t err = read_mem(x, l, addr, n, &res[XCP_RES_SHORT_UPLOAD_DATA]);
    if (err == XCP_NO_ERROR) {
        x->mta = addr + n;
    }
    return err;
}

/* BUILD_CHECKSUM: the block size (DWORD); the answer's checksum type and checksum (DWORD),
 * and the largest block in the same bytes of the negative answer */
#define XCP_CMD_BUILD_CHECKSUM_SIZE 4u
#define XCP_RES_BUILD_CHECKSUM_TYPE 1u
#define XCP_RES_BUILD_CHECKSUM_SUM 4u
#define XCP_ERR_BUILD_CHECKSUM_MAX_SIZE 4u

/* XCP_ADD_44 over the block at the MTA: the sum of its 32-bit words, Intel order. */
uint8_t eps_xcp_cmd_build_checksum(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                   eps_can_frame_t *ans)
{
    uint8_t *res = ans->data;
    const uint32_t size = eps_xcp_get_u32(&c[XCP_CMD_BUILD_CHECKSUM_SIZE]);
    if (size > EPS_XCP_CHECKSUM_MAX_BYTES) {
        eps_xcp_put_u32(&res[XCP_ERR_BUILD_CHECKSUM_MAX_SIZE],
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
                sum += eps_xcp_get_u32(&buf[i]); /* a whole word */
                i += 4u;
            } else {
                sum += (uint32_t)buf[i] << shift;
                shift = (shift + 8u) & 31u;
                i++;
            }
        }
        done += k;
    }
    res[XCP_RES_BUILD_CHECKSUM_TYPE] = EPS_XCP_CHECKSUM_ADD_44;
    eps_xcp_put_u32(&res[XCP_RES_BUILD_CHECKSUM_SUM], sum);
    x->mta += size;
    return XCP_NO_ERROR;
}

/* DOWNLOAD: the number of bytes and the data */
#define XCP_CMD_DOWNLOAD_SIZE 1u
#define XCP_CMD_DOWNLOAD_DATA 2u

uint8_t eps_xcp_cmd_download(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)ans;
    const uint32_t n = c[XCP_CMD_DOWNLOAD_SIZE];
    if ((n == 0u) || (n > XCP_DOWNLOAD_BYTES)) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    if ((uint32_t)x->cmd_len < (XCP_CMD_DOWNLOAD_DATA + n)) {
        return EPS_XCP_ERR_CMD_SYNTAX; /* fewer data bytes than announced */
    }
    if (!eps_xcp_calibration_allowed(l)) {
        return EPS_XCP_ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE; /* no write while the gate says no */
    }
    const uint8_t err = write_mem(x, l, x->mta, n, &c[XCP_CMD_DOWNLOAD_DATA]);
    if (err == XCP_NO_ERROR) {
        x->mta += n;
    }
    return err;
}

/* SET_CAL_PAGE: the mode, the logical data segment and the logical data page */
#define XCP_CMD_SET_CAL_PAGE_MODE 1u
#define XCP_CMD_SET_CAL_PAGE_SEGMENT 2u
#define XCP_CMD_SET_CAL_PAGE_PAGE 3u

uint8_t eps_xcp_cmd_set_cal_page(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                 eps_can_frame_t *ans)
{
    (void)l;
    (void)ans;
    const uint8_t mode = c[XCP_CMD_SET_CAL_PAGE_MODE];
    const uint8_t page = c[XCP_CMD_SET_CAL_PAGE_PAGE];
    if (((mode & (uint8_t) ~(XCP_PAGE_MODE_ECU | XCP_PAGE_MODE_XCP | XCP_PAGE_MODE_ALL)) != 0u) ||
        ((mode & (XCP_PAGE_MODE_ECU | XCP_PAGE_MODE_XCP)) == 0u)) {
        return EPS_XCP_ERR_MODE_NOT_VALID;
    }
    if (((mode & XCP_PAGE_MODE_ALL) == 0u) && (c[XCP_CMD_SET_CAL_PAGE_SEGMENT] != 0u)) {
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

/* GET_CAL_PAGE: the access mode and the logical data segment; the answer's logical data page */
#define XCP_CMD_GET_CAL_PAGE_MODE 1u
#define XCP_CMD_GET_CAL_PAGE_SEGMENT 2u
#define XCP_RES_GET_CAL_PAGE_PAGE 3u

uint8_t eps_xcp_cmd_get_cal_page(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                 eps_can_frame_t *ans)
{
    (void)l;
    uint8_t *res = ans->data;
    if ((c[XCP_CMD_GET_CAL_PAGE_MODE] != XCP_PAGE_MODE_ECU) &&
        (c[XCP_CMD_GET_CAL_PAGE_MODE] != XCP_PAGE_MODE_XCP)) {
        return EPS_XCP_ERR_MODE_NOT_VALID;
    }
    if (c[XCP_CMD_GET_CAL_PAGE_SEGMENT] != 0u) {
        return EPS_XCP_ERR_SEGMENT_NOT_VALID;
    }
    res[XCP_RES_GET_CAL_PAGE_PAGE] =
        (c[XCP_CMD_GET_CAL_PAGE_MODE] == XCP_PAGE_MODE_XCP) ? x->xcp_page : 0u;
    return XCP_NO_ERROR;
}
