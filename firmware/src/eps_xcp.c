/*
 * eps_xcp.c - the XCP-on-CAN slave (eps/eps_xcp.h, docs/xcp.md): the session (CONNECT,
 * DISCONNECT, GET_STATUS, identification), the protection of CAL/PAG and DAQ by seed and key,
 * the calibration gate, the dispatch of every command (its length, its resource, its handler)
 * and the frames of the interface of eps/eps_xcp.h. The address map is eps_xcp_mem.c's, DAQ
 * eps_xcp_daq.c's (eps_xcp_int.h).
 *
 * Every handler checks everything before it changes anything: a command answered with an
 * error has changed nothing but, for a value or set the parameter rules refuse, the slot's
 * result byte (and, for a refused commit, the staging copy, reset as by SAT_PARAM_WRITE); a
 * refused GET_SEED forgets the seed, and a wrong key ends the session.
 */
#include "eps_xcp_int.h"

#include "eps_int.h"

#include <stddef.h>
#include <string.h>

/* The answer of CONNECT: RESOURCE = CAL/PAG | DAQ, COMM_MODE_BASIC = Intel, byte granularity,
 * no slave block mode, OPTIONAL (GET_COMM_MODE_INFO), MAX_CTO, MAX_DTO (WORD), protocol layer
 * and transport layer versions 1 */
#define XCP_RESOURCE (EPS_XCP_RESOURCE_CAL_PAG | EPS_XCP_RESOURCE_DAQ)
#define XCP_COMM_MODE_BASIC 0x80u
#define XCP_LAYER_VERSION 0x01u
/* GET_STATUS: CURRENT_SESSION_STATUS bit DAQ_RUNNING */
#define XCP_SESSION_DAQ_RUNNING 0x40u
/* eps_xcp_t.seed_state: GET_SEED mode 0 starts a seed, mode 1 answers its remaining bytes;
 * once all are sent UNLOCK takes the key in parts; the last part ends the sequence */
#define XCP_SEED_NONE 0u
#define XCP_SEED_SENDING 1u /* bytes of the seed still to answer */
#define XCP_SEED_SENT 2u    /* the whole seed answered: UNLOCK */
/* the data bytes of one GET_SEED answer and of one UNLOCK command (after the length byte) */
#define XCP_SEED_PART_BYTES (EPS_XCP_MAX_CTO - 2u)

/* The bytes every frame has: a command's code, an answer's packet identifier (EPS_XCP_PID_*),
 * and a negative answer's error code. Each command's own bytes are named above its handler,
 * with the standard's field names: XCP_CMD_<command>_<field> of the command frame,
 * XCP_RES_<command>_<field> of the positive answer. */
#define XCP_CMD_CODE 0u
#define XCP_RES_PID 0u
#define XCP_ERR_CODE 1u

#if (EPS_XCP_SEED_BYTES > 255u) || (EPS_XCP_KEY_MAX_BYTES > 255u)
#error "the seed and key lengths must fit the length byte of GET_SEED and UNLOCK"
#endif

/* --- Intel byte order, the answer frame, the calibration gate ---------------------------- */

uint16_t eps_xcp_get_u16(const uint8_t *p)
{
    return (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
}

uint32_t eps_xcp_get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

void eps_xcp_put_u16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
}

void eps_xcp_put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

void eps_xcp_transmit(eps_xcp_t *x, const eps_loop_t *l, eps_can_frame_t *f)
{
    f->id = x->res_id;
    f->flags = 0u;
    f->dlc = EPS_XCP_MAX_CTO;
    if (l->port.tx(l->port.ctx, f) != EPS_PORT_TX_OK) {
        eps_count_add(&x->stats.tx_refused, 1u);
    }
}

bool eps_xcp_calibration_allowed(const eps_loop_t *l)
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

/* --- the session ------------------------------------------------------------------------ */

/* The end of a session (DISCONNECT, a wrong key): no DAQ list runs without a master, no
 * seed or key stays (the next session starts locked: eps_xcp_cmd_connect). */
static void session_end(eps_xcp_t *x)
{
    eps_xcp_daq_free(x);
    seed_reset(x);
    x->connected = 0u;
}

/* CONNECT: the mode; the answer's RESOURCE, COMM_MODE_BASIC, MAX_CTO, MAX_DTO (WORD) and the
 * protocol layer and transport layer versions */
#define XCP_CMD_CONNECT_MODE 1u
#define XCP_RES_CONNECT_RESOURCE 1u
#define XCP_RES_CONNECT_COMM_MODE 2u
#define XCP_RES_CONNECT_MAX_CTO 3u
#define XCP_RES_CONNECT_MAX_DTO 4u
#define XCP_RES_CONNECT_PROTOCOL_VERSION 6u
#define XCP_RES_CONNECT_TRANSPORT_VERSION 7u

uint8_t eps_xcp_cmd_connect(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    uint8_t *res = ans->data;
    if (c[XCP_CMD_CONNECT_MODE] != 0u) {
        return EPS_XCP_ERR_OUT_OF_RANGE; /* normal mode only */
    }
    if (!eps_xcp_calibration_allowed(l)) {
        return EPS_XCP_ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE; /* the gate: no session now */
    }
    if (x->connected == 0u) {
        /* a new session: nothing of an earlier one remains (no seed either: session_end),
         * CAL/PAG and DAQ are locked */
        eps_xcp_daq_free(x);
        x->mta = 0u;
        x->xcp_page = 0u;
        (void)memset(x->cal_result, 0, sizeof x->cal_result);
        x->locked = XCP_RESOURCE;
        x->connected = 1u;
    }
    res[XCP_RES_CONNECT_RESOURCE] = XCP_RESOURCE;
    res[XCP_RES_CONNECT_COMM_MODE] = XCP_COMM_MODE_BASIC;
    res[XCP_RES_CONNECT_MAX_CTO] = EPS_XCP_MAX_CTO;
    eps_xcp_put_u16(&res[XCP_RES_CONNECT_MAX_DTO], EPS_XCP_MAX_DTO);
    res[XCP_RES_CONNECT_PROTOCOL_VERSION] = XCP_LAYER_VERSION;
    res[XCP_RES_CONNECT_TRANSPORT_VERSION] = XCP_LAYER_VERSION;
    return XCP_NO_ERROR;
}

/* GET_ID: the requested identification type; the answer's LENGTH (DWORD) */
#define XCP_CMD_GET_ID_TYPE 1u
#define XCP_RES_GET_ID_LENGTH 4u

uint8_t eps_xcp_cmd_get_id(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    uint8_t *res = ans->data;
    uint32_t addr = 0u;
    uint32_t len = 0u;
    if (c[XCP_CMD_GET_ID_TYPE] == 0u) {
        addr = eps_xcp_map.region[EPS_XCP_REGION_ID_TEXT].base;
        len = eps_xcp_map.region[EPS_XCP_REGION_ID_TEXT].size;
    } else if (c[XCP_CMD_GET_ID_TYPE] == 1u) {
        addr = eps_xcp_map.region[EPS_XCP_REGION_A2L_NAME].base;
        len = eps_xcp_map.region[EPS_XCP_REGION_A2L_NAME].size;
    } else {
        /* no identification of this type: length 0, the MTA unchanged */
    }
    if (len != 0u) {
        x->mta = addr; /* mode 0: the master uploads it from the MTA */
    }
    eps_xcp_put_u32(&res[XCP_RES_GET_ID_LENGTH], len);
    return XCP_NO_ERROR;
}

/* GET_SEED: the mode and the resource; the answer's length (the seed bytes not yet answered)
 * and its part of the seed */
#define XCP_CMD_GET_SEED_MODE 1u
#define XCP_CMD_GET_SEED_RESOURCE 2u
#define XCP_RES_GET_SEED_LENGTH 1u
#define XCP_RES_GET_SEED_SEED 2u

/* GET_SEED: mode 0 a new seed for one locked resource (its first part), mode 1 its next part;
 * each answer: the seed bytes not yet answered (this part included), then up to 6 of them. */
uint8_t eps_xcp_cmd_get_seed(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    uint8_t *res = ans->data;
    const uint8_t mode = c[XCP_CMD_GET_SEED_MODE];
    if (mode > 1u) {
        return EPS_XCP_ERR_OUT_OF_RANGE;
    }
    if (mode == 0u) {
        const uint8_t resource = c[XCP_CMD_GET_SEED_RESOURCE];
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
    res[XCP_RES_GET_SEED_LENGTH] = (uint8_t)left;
    (void)memcpy(&res[XCP_RES_GET_SEED_SEED], &x->seed[x->seed_sent], k);
    x->seed_sent = (uint8_t)((uint32_t)x->seed_sent + k);
    if (x->seed_sent == EPS_XCP_SEED_BYTES) {
        x->seed_state = XCP_SEED_SENT;
    }
    return XCP_NO_ERROR;
}

/* UNLOCK: the length (the key bytes not yet sent) and its part of the key; the answer's
 * CURRENT_RESOURCE_PROTECTION */
#define XCP_CMD_UNLOCK_LENGTH 1u
#define XCP_CMD_UNLOCK_KEY 2u
#define XCP_RES_UNLOCK_PROTECTION 1u

/* UNLOCK: the key in parts, each with the number of its bytes not yet sent (the first: the
 * whole length), after the whole seed; the last part has the integrator's check decide. */
uint8_t eps_xcp_cmd_unlock(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    uint8_t *res = ans->data;
    if (x->seed_state != XCP_SEED_SENT) {
        return EPS_XCP_ERR_SEQUENCE; /* no GET_SEED, or not all of its seed answered */
    }
    const uint32_t n = c[XCP_CMD_UNLOCK_LENGTH];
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
    if ((uint32_t)x->cmd_len < (XCP_CMD_UNLOCK_KEY + k)) {
        return EPS_XCP_ERR_CMD_SYNTAX; /* fewer key bytes than the part has */
    }
    if (x->key_got == 0u) {
        x->key_len = (uint8_t)n;
    }
    (void)memcpy(&x->key[x->key_got], &c[XCP_CMD_UNLOCK_KEY], k);
    x->key_got = (uint8_t)((uint32_t)x->key_got + k);
    if (x->key_got < x->key_len) {
        res[XCP_RES_UNLOCK_PROTECTION] = x->locked; /* more parts to come */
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
    res[XCP_RES_UNLOCK_PROTECTION] = x->locked;
    return XCP_NO_ERROR;
}

uint8_t eps_xcp_cmd_disconnect(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    (void)c;
    (void)ans;
    session_end(x);
    return XCP_NO_ERROR;
}

/* GET_STATUS: the answer's CURRENT_SESSION_STATUS and CURRENT_RESOURCE_PROTECTION */
#define XCP_RES_GET_STATUS_SESSION 1u
#define XCP_RES_GET_STATUS_PROTECTION 2u

uint8_t eps_xcp_cmd_get_status(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)l;
    (void)c;
    uint8_t *res = ans->data;
    res[XCP_RES_GET_STATUS_SESSION] = eps_xcp_daq_is_running(x) ? XCP_SESSION_DAQ_RUNNING : 0u;
    res[XCP_RES_GET_STATUS_PROTECTION] = x->locked; /* the resources still protected */
    return XCP_NO_ERROR;                            /* state 0, session configuration id 0 */
}

uint8_t eps_xcp_cmd_synch(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c, eps_can_frame_t *ans)
{
    (void)x;
    (void)l;
    (void)c;
    (void)ans;
    return EPS_XCP_ERR_CMD_SYNCH;
}

/* GET_COMM_MODE_INFO: the answer's XCP_DRIVER_VERSION_NUMBER */
#define XCP_RES_GET_COMM_MODE_INFO_DRIVER_VERSION 7u

/* no master block mode, no interleaved mode; the driver version: sat.h's */
uint8_t eps_xcp_cmd_get_comm_mode_info(eps_xcp_t *x, eps_loop_t *l, const uint8_t *c,
                                       eps_can_frame_t *ans)
{
    (void)x;
    (void)l;
    (void)c;
    uint8_t *res = ans->data;
    res[XCP_RES_GET_COMM_MODE_INFO_DRIVER_VERSION] =
        (uint8_t)(((uint32_t)SAT_VERSION_MAJOR * 16u) + (uint32_t)SAT_VERSION_MINOR);
    return XCP_NO_ERROR;
}

/* --- the dispatch ------------------------------------------------------------------------ */

/* The entry of the command table for code; NULL: not a command of this slave. */
static const eps_xcp_command_t *command_of(uint8_t code)
{
    for (uint32_t i = 0u; i < EPS_XCP_COMMAND_COUNT; i++) {
        if (eps_xcp_commands[i].code == code) {
            return &eps_xcp_commands[i];
        }
    }
    return NULL;
}

/* The command kept in this tick (connected, or CONNECT), into the zero-filled answer ans:
 * XCP_NO_ERROR with the positive response in its data[1..7], or the error code (data[2..7] 0
 * but BUILD_CHECKSUM's largest block). */
static uint8_t execute(eps_xcp_t *x, eps_loop_t *l, eps_can_frame_t *ans)
{
    const uint8_t *c = x->cmd;
    const eps_xcp_command_t *cmd = command_of(c[XCP_CMD_CODE]);
    if (cmd == NULL) {
        return EPS_XCP_ERR_CMD_UNKNOWN;
    }
    if (x->cmd_len < cmd->min_len) {
        return EPS_XCP_ERR_CMD_SYNTAX;
    }
    if ((x->locked & cmd->resource) != 0u) {
        return EPS_XCP_ERR_ACCESS_LOCKED; /* GET_SEED and UNLOCK first */
    }
    return cmd->handler(x, l, c, ans);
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
    if ((x->connected == 0u) && (x->cmd[XCP_CMD_CODE] != EPS_XCP_CMD_CONNECT)) {
        eps_count_add(&x->stats.ignored, 1u); /* the standard: nothing but CONNECT before CONNECT */
        return;
    }
    eps_can_frame_t f;
    (void)memset(&f, 0, sizeof f);
    f.data[XCP_RES_PID] = EPS_XCP_PID_RES;
    const uint8_t err = execute(x, l, &f);
    if (err != XCP_NO_ERROR) {
        f.data[XCP_RES_PID] = EPS_XCP_PID_ERR;
        f.data[XCP_ERR_CODE] = err;
        eps_count_add(&x->stats.errors, 1u);
    }
    eps_count_add(&x->stats.cmds, 1u);
    eps_xcp_transmit(x, l, &f);
}
