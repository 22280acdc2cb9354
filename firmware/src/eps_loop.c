/*
 * eps_loop.c - the periodic loop: receive, E2E check, answer, state, ramp, status, timing,
 * and the grip estimator's pairs (note 21 of docs/protocol.md).
 */
#include "eps/eps_loop.h"

#include <stdbool.h>
#include <stddef.h>
#include <string.h>

#include "eps/eps_xcp.h"
#include "eps_int.h"

/* EPS_WITH_XCP 0 compiles the loop's calls into the XCP slave out, so that a build without
 * the slave's sources links (CMake SAT_WITH_XCP=OFF); cfg->xcp must then be NULL. */
#ifndef EPS_WITH_XCP
#define EPS_WITH_XCP 1
#endif

static uint8_t saturate_u8(uint32_t v)
{
    return (v > 255u) ? 255u : (uint8_t)v;
}

void eps_loop_config_default(eps_config_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    cfg->period_us = EPS_DEFAULT_PERIOD_US;
    cfg->timeout_us = EPS_DEFAULT_TIMEOUT_US;
    cfg->max_per_tick = EPS_DEFAULT_MAX_PER_TICK;
    cfg->max_rx_per_tick = EPS_DEFAULT_MAX_RX_PER_TICK;
    cfg->ramp_Nm_per_s = EPS_DEFAULT_RAMP_NM_PER_S;
    cfg->track_Nm_per_s = EPS_DEFAULT_TRACK_NM_PER_S;
    cfg->torque_limit_mNm = EPS_DEFAULT_TORQUE_LIMIT_MNM;
    cfg->xcp = NULL;
    cfg->xcp_cmd_id = (uint16_t)EPS_DEFAULT_XCP_CMD_ID;
    cfg->xcp_res_id = (uint16_t)EPS_DEFAULT_XCP_RES_ID;
    cfg->xcp_tables = NULL;
    cfg->xcp_key_check = NULL;
    cfg->xcp_key_ctx = NULL;
    cfg->calibration_allowed = NULL;
    cfg->calibration_ctx = NULL;
    cfg->background_activation = false;
}

#if EPS_WITH_XCP
/* true for an 11-bit identifier that no frame of the protocol uses */
static bool xcp_id_is_free(uint16_t id)
{
    return (id <= EPS_XCP_ID_MAX) && (id != EPS_ID_SLIP_CMD) && (id != EPS_ID_TORQUE) &&
           (id != EPS_ID_STATUS) && (id != EPS_ID_PARAM_WRITE) && (id != EPS_ID_PARAM_ACK) &&
           (id != EPS_ID_VEHICLE_DYN) && (id != EPS_ID_GRIP) && (id != EPS_ID_VEHICLE_STEER);
}
#endif

eps_result_t eps_loop_init_checked(eps_loop_t *l, const eps_config_t *cfg, const eps_port_t *port,
                                   uint32_t loop_bytes, uint32_t per_tick_limit,
                                   uint32_t xcp_limits)
{
    if (l == NULL) {
        return EPS_ERR_NULL;
    }
    if ((loop_bytes != (uint32_t)sizeof *l) ||
        (per_tick_limit != (uint32_t)(EPS_MAX_PER_TICK_LIMIT)) ||
        (xcp_limits != EPS_ABI_XCP_LIMITS)) {
        /* the caller's eps_loop_t is another one: only the bytes both have are its */
        (void)memset(l, 0, (loop_bytes < (uint32_t)sizeof *l) ? loop_bytes : sizeof *l);
        return EPS_ERR_ABI;
    }
    (void)memset(l, 0, sizeof *l);
    if ((cfg == NULL) || (port == NULL) || (port->rx == NULL) || (port->tx == NULL) ||
        (port->now_us == NULL)) {
        return EPS_ERR_NULL;
    }
    if ((cfg->period_us < EPS_PERIOD_US_MIN) || (cfg->period_us > EPS_PERIOD_US_MAX) ||
        (cfg->timeout_us == 0u) || (cfg->timeout_us > EPS_TIMEOUT_US_MAX) ||
        (cfg->max_per_tick == 0u) || (cfg->max_per_tick > EPS_MAX_PER_TICK_LIMIT) ||
        (cfg->max_rx_per_tick == 0u) || (cfg->ramp_Nm_per_s == 0u) ||
        (cfg->ramp_Nm_per_s > EPS_RAMP_NM_PER_S_MAX) || (cfg->track_Nm_per_s == 0u) ||
        (cfg->track_Nm_per_s > EPS_RAMP_NM_PER_S_MAX) || (cfg->torque_limit_mNm == 0u) ||
        (cfg->torque_limit_mNm > EPS_TORQUE_LIMIT_MNM_MAX)) {
        return EPS_ERR_CONFIG;
    }
#if EPS_WITH_XCP
    if ((cfg->xcp != NULL) &&
        (!xcp_id_is_free(cfg->xcp_cmd_id) || !xcp_id_is_free(cfg->xcp_res_id) ||
         (cfg->xcp_cmd_id == cfg->xcp_res_id))) {
        return EPS_ERR_CONFIG;
    }
#else
    if (cfg->xcp != NULL) {
        return EPS_ERR_CONFIG; /* a build without the XCP slave */
    }
#endif
    l->cfg.period_us = cfg->period_us;
    l->cfg.timeout_us = cfg->timeout_us;
    l->cfg.max_per_tick = cfg->max_per_tick;
    l->cfg.max_rx_per_tick = cfg->max_rx_per_tick;
    l->cfg.torque_limit_mNm = (int32_t)cfg->torque_limit_mNm;
    /* N = max(2, ceil(2 timeout / period)): 2 timeout <= 1.2e8 */
    const uint32_t n = ((2u * cfg->timeout_us) + cfg->period_us - 1u) / cfg->period_us;
    l->cfg.monitor_ticks = (n < 2u) ? 2u : n;
    l->cfg.status_ticks = EPS_STATUS_PERIOD_US / cfg->period_us; /* >= 1 */
    l->port = *port;
    if (eps_params_init(&l->params, cfg->measured) != EPS_OK) {
        (void)memset(l, 0, sizeof *l);
        return EPS_ERR_CONFIG;
    }
    eps_params_set_background(&l->params, cfg->background_activation);
    /* N·m/s = mN·m/ms; per period rate * period_us / 1000 mN·m, in 2^-16 mN·m rounded down
     * so the configured rate is an upper bound: >= 1 * 50 * 65536 / 1000 = 3276 (never 0, so
     * a ramp always reaches its target), <= 1e7 * 1e5 * 65536 / 1000 < 2^46 */
    l->cfg.ramp_step_q16 = (((uint64_t)cfg->ramp_Nm_per_s * cfg->period_us) << 16) / 1000u;
    l->cfg.track_step_q16 = (((uint64_t)cfg->track_Nm_per_s * cfg->period_us) << 16) / 1000u;
    l->state = (uint8_t)EPS_STATUS_STATE_INIT;
    l->started = 0u;
#if EPS_WITH_XCP
    eps_xcp_t *const x = cfg->xcp;
    eps_xcp_tables_t *const tables = cfg->xcp_tables;
    eps_xcp_key_check_t key_check = cfg->xcp_key_check;
    void *const key_ctx = cfg->xcp_key_ctx;
    if (x != NULL) {
        eps_xcp_init(x, cfg->xcp_cmd_id, cfg->xcp_res_id, tables, key_check, key_ctx);
        l->xcp = x;
    }
#endif
    l->calibration_allowed = cfg->calibration_allowed;
    l->calibration_ctx = cfg->calibration_ctx;
    return EPS_OK;
}

/* Sends f, whose data the caller packed: identifier, DLC 8, the E2E CRC into data[0]. */
static void transmit(eps_loop_t *l, eps_can_frame_t *f, uint32_t id)
{
    f->id = id;
    f->flags = 0u;
    f->dlc = EPS_FRAME_DLC;
    eps_e2e_p01_protect(f->data, (uint16_t)id);
    eps_port_tx_t r = l->port.tx(l->port.ctx, f);
    if (r == EPS_PORT_TX_FULL) {
        eps_count_add(&l->stats.tx_full, 1u);
    } else if (r != EPS_PORT_TX_OK) {
        eps_count_add(&l->stats.tx_errors, 1u);
    } else {
        /* handed to the port: the caller counts it (cmds_answered, ...) */
    }
}

/* Tracking ends (docs/protocol.md, note 18): the target held now no longer starts it, and
 * the fraction carried by tracking is dropped. */
static void end_tracking(eps_loop_t *l)
{
    if (l->tracking != 0u) {
        l->tracking = 0u;
        l->ramp_rem_q16[0] = 0u;
        l->ramp_rem_q16[1] = 0u;
    }
    l->target_valid = 0u;
}

/* v within +-limit (limit 1..EPS_TORQUE_LIMIT_MNM_MAX) */
static int32_t clamp_torque(int32_t v, int32_t limit)
{
    if (v > limit) {
        return limit;
    }
    return (v < -limit) ? -limit : v;
}

/* data: a kept frame read as 8 bytes (see EPS_KEPT_FRAME_BYTES): crc and counter are not
 * looked at. */
static void answer_slip_cmd(eps_loop_t *l, const uint8_t data[8])
{
    eps_slip_cmd_t c;
    eps_unpack_slip_cmd(data, &c);
    sat_torque_t fl = {0, 0u, 0u};
    sat_torque_t fr = {0, 0u, 0u};
    uint8_t result;
    const sat_tire_t *t = eps_params_tire(&l->params, c.param_set);
    if (c.model >= (uint8_t)SAT_MODEL_COUNT) {
        result = (uint8_t)EPS_TORQUE_RESULT_UNKNOWN_MODEL;
    } else if (t == NULL) {
        result = (uint8_t)EPS_TORQUE_RESULT_UNKNOWN_PARAM_SET;
    } else if ((sat_tire_eval(t, c.model, c.slip_fl_mdeg, &fl) != SAT_OK) ||
               (sat_tire_eval(t, c.model, c.slip_fr_mdeg, &fr) != SAT_OK)) {
        /* SAT_ERR_NOT_AVAILABLE; the model id was checked above */
        result = (uint8_t)EPS_TORQUE_RESULT_MODEL_NOT_AVAILABLE;
    } else {
        result = (uint8_t)EPS_TORQUE_RESULT_OK;
    }
    eps_torque_t a;
    a.crc = 0u;
    a.counter = l->tx_counter_torque;
    a.reserved = 0u;
    a.seq = c.seq;
    a.result = result;
    if (result == (uint8_t)EPS_TORQUE_RESULT_OK) {
        /* rounded once, from the truncated torque (see sat_torque_t) */
        a.torque_fl_dNm = eps_torque_trunc_mNm_to_dNm(sat_torque_trunc_mNm(&fl));
        a.torque_fr_dNm = eps_torque_trunc_mNm_to_dNm(sat_torque_trunc_mNm(&fr));
        a.range_fl = ((fl.flags & SAT_FLAG_OUT_OF_RANGE) != 0u) ? 1u : 0u;
        a.range_fr = ((fr.flags & SAT_FLAG_OUT_OF_RANGE) != 0u) ? 1u : 0u;
        a.degraded = 0u;
        if ((l->have_valid != 0u) &&
            ((c.model != l->valid_model) || (c.param_set != l->valid_set))) {
            end_tracking(l); /* another function: ramp to it (note 18) */
        }
        l->have_valid = 1u;
        l->valid_model = c.model;
        l->valid_set = c.param_set;
        l->target.fl_mNm = clamp_torque(fl.torque_mNm, l->cfg.torque_limit_mNm);
        l->target.fr_mNm = clamp_torque(fr.torque_mNm, l->cfg.torque_limit_mNm);
        l->target_valid = 1u;
    } else {
        /* no torque to hand on: like a timeout, ramp to 0 rather than step */
        a.torque_fl_dNm = 0;
        a.torque_fr_dNm = 0;
        a.range_fl = 0u;
        a.range_fr = 0u;
        a.degraded = 1u;
        end_tracking(l);
        l->target.fl_mNm = 0;
        l->target.fr_mNm = 0;
    }
    l->tx_counter_torque = eps_e2e_next_counter(l->tx_counter_torque);
    eps_can_frame_t f;
    eps_pack_torque(&a, f.data);
    transmit(l, &f, EPS_ID_TORQUE);
    eps_count_add(&l->stats.cmds_answered, 1u);
}

/* data: as answer_slip_cmd's */
static void answer_param_write(eps_loop_t *l, const uint8_t data[8])
{
    eps_param_write_t w;
    eps_unpack_param_write(data, &w);
    eps_param_ack_t a;
    (void)memset(&a, 0, sizeof a);
    const bool allowed =
        (l->calibration_allowed == NULL) || l->calibration_allowed(l->calibration_ctx);
    eps_params_write(&l->params, &w, allowed, &a);
    a.counter = l->tx_counter_ack;
    l->tx_counter_ack = eps_e2e_next_counter(l->tx_counter_ack);
    eps_can_frame_t f;
    eps_pack_param_ack(&a, f.data);
    transmit(l, &f, EPS_ID_PARAM_ACK);
    eps_count_add(&l->stats.acks_answered, 1u);
}

static void rx_event(eps_loop_t *l, eps_port_rx_t r)
{
    switch (r) {
    case EPS_PORT_RX_BUS_ERROR:
        eps_count_add(&l->stats.bus_errors, 1u);
        break;
    case EPS_PORT_RX_OVERFLOW:
        eps_count_add(&l->stats.rx_overflows, 1u);
        break;
    case EPS_PORT_RX_BUS_OFF:
        eps_count_add(&l->stats.bus_off_events, 1u);
        l->stats.bus_off = 1u;
        break;
    case EPS_PORT_RX_BUS_RESTARTED:
        eps_count_add(&l->stats.bus_restarts, 1u);
        l->stats.bus_off = 0u;
        break;
    default: /* EPS_PORT_RX_ERROR, or a value a faulty port made up */
        eps_count_add(&l->stats.rx_errors, 1u);
        break;
    }
}

/* The received kinds: index of the receiver state and of the per-tick count. */
#define RX_CMD 0u
#define RX_PARAM 1u
#define RX_DYN 2u
#define RX_STEER 3u
#define RX_NONE 4u

static uint32_t rx_kind(uint32_t id)
{
    uint32_t k;
    switch (id) {
    case EPS_ID_SLIP_CMD:
        k = RX_CMD;
        break;
    case EPS_ID_PARAM_WRITE:
        k = RX_PARAM;
        break;
    case EPS_ID_VEHICLE_DYN:
        k = RX_DYN;
        break;
    case EPS_ID_VEHICLE_STEER:
        k = RX_STEER;
        break;
    default:
        k = RX_NONE;
        break;
    }
    return k;
}

/* The E2E receiver state of a received kind (RX_NONE excluded). */
static eps_e2e_rx_t *rx_state(eps_loop_t *l, uint32_t kind)
{
    eps_e2e_rx_t *rx;
    switch (kind) {
    case RX_CMD:
        rx = &l->rx_cmd;
        break;
    case RX_PARAM:
        rx = &l->rx_param;
        break;
    case RX_DYN:
        rx = &l->rx_dyn;
        break;
    default: /* RX_STEER */
        rx = &l->rx_steer;
        break;
    }
    return rx;
}

/* The bytes of one SAT_GRIP into grip_kept[] (see EPS_GRIP_KEPT_BYTES). */
static void keep_grip(eps_loop_t *l, uint8_t tag)
{
    if (l->n_grip >= l->cfg.max_per_tick) {
        /* not reached: every pair takes a kept frame of each kind, and of the waiting frames
         * of earlier ticks at most one pairs in a tick, so a tick has at most max_per_tick
         * pairs (note 21); a pair beyond would be dropped as overload */
        eps_count_add(&l->stats.overload_drops, 1u);
        return;
    }
    uint8_t *k = &l->grip_kept[EPS_GRIP_KEPT_BYTES * (size_t)l->n_grip];
    l->n_grip++;
    k[0] = (uint8_t)((uint32_t)tag | (((uint32_t)l->grip_flags & 0x7u) << 4));
    k[1] = (uint8_t)(l->grip_mu_hat_e3 & 0xFFu);
    k[2] = (uint8_t)(l->grip_mu_hat_e3 >> 8);
    k[3] = (uint8_t)(l->grip_used_e3 & 0xFFu);
    k[4] = (uint8_t)(l->grip_used_e3 >> 8);
    k[5] = l->grip_confidence_half_pct;
}

/* v within 0..hi */
static uint32_t clamp_u(int32_t v, uint32_t hi)
{
    if (v < 0) {
        return 0u;
    }
    return ((uint32_t)v > hi) ? hi : (uint32_t)v;
}

/* One complete pair (note 21): the estimator restarted when the stream was broken, one
 * sat_grip_update(), the answer's values kept as the last SAT_GRIP's. dyn and steer: the
 * frames' 8 data bytes. */
static void grip_pair(eps_loop_t *l, const uint8_t dyn[8], const uint8_t steer[8], uint8_t tag)
{
    const uint32_t t = l->tick_start_us;
    const bool stale =
        (l->grip_paired != 0u) && ((uint32_t)(t - l->last_pair_us) > EPS_GRIP_STALE_US);
    const bool restart = stale || (l->grip_restart != 0u) || (l->clock_bad != 0u);
    l->grip_restart = 0u;
    l->grip_paired = 1u;
    l->last_pair_us = t;
    uint32_t flags = SAT_GRIP_NO_ESTIMATE;
    uint32_t confidence = 0u;
    if (l->grip != NULL) {
        if (restart) {
            sat_grip_restart(l->grip);
            eps_count_add(&l->stats.grip_restarts, 1u);
        }
        eps_vehicle_dyn_t d;
        eps_vehicle_steer_t s;
        eps_unpack_vehicle_dyn(dyn, &d);
        eps_unpack_vehicle_steer(steer, &s);
        sat_grip_input_t in;
        in.speed_cmps = (int32_t)d.speed_cmps;
        in.yaw_rate_cdegps = (int32_t)d.yaw_rate_cdegps;
        in.ay_mmps2 = (int32_t)d.ay_mmps2;
        in.ax_mmps2 = (int32_t)s.ax_mmps2;
        in.road_wheel_angle_mdeg = (int32_t)s.road_wheel_angle_mdeg;
        in.aligning_torque_dNm = (int32_t)s.aligning_torque_dNm;
        sat_grip_output_t out;
        if (sat_grip_update(l->grip, &in, &out) != SAT_OK) {
            /* an input out of range: no estimate, and the next pair starts afresh */
            sat_grip_restart(l->grip);
            eps_count_add(&l->stats.grip_restarts, 1u);
            out.flags |= SAT_GRIP_NO_ESTIMATE;
        }
        if ((out.flags & SAT_GRIP_NO_ESTIMATE) == 0u) {
            flags = out.flags & (SAT_GRIP_WARNING | SAT_GRIP_PAST_PEAK);
            /* 0..1000 in 0.5 % steps (5 of 0.001), to nearest */
            confidence = eps_confidence_e3_to_half_pct(out.confidence_e3);
        }
        /* else no_estimate alone: confidence 0, neither warning nor past_peak */
        l->grip_mu_hat_e3 = (uint16_t)clamp_u(out.mu_hat_e3, UINT16_MAX);
        l->grip_used_e3 = (uint16_t)clamp_u(out.grip_used_e3, UINT16_MAX);
    }
    /* else: no estimator: mu_hat and grip_used held, no_estimate */
    l->grip_flags = (uint8_t)flags;
    l->grip_confidence_half_pct = (uint8_t)confidence;
    keep_grip(l, tag);
}

/* An accepted and kept SAT_VEHICLE_DYN (half 0) or SAT_VEHICLE_STEER (half 1): it completes
 * a pair with the other kind's waiting frame of the same sample tag read at most
 * EPS_GRIP_STALE_US before it, else it waits (in place of the one of its kind). */
static void grip_receive(eps_loop_t *l, uint32_t half, const uint8_t data[8])
{
    const uint32_t other = 1u - half;
    const uint8_t tag = (uint8_t)(data[1] >> 4);
    const uint32_t t = l->tick_start_us;
    if (((((uint32_t)l->waiting >> other) & 1u) != 0u) &&
        ((uint8_t)(l->half[other][1] >> 4) == tag) &&
        ((uint32_t)(t - l->half_us[other]) <= EPS_GRIP_STALE_US)) {
        l->waiting = 0u; /* both used: the waiting one and this one */
        grip_pair(l, (half == 0u) ? data : l->half[0], (half == 0u) ? l->half[1] : data, tag);
    } else {
        /* byte by byte, as kept[] */
        for (size_t i = 0u; i < 8u; i++) {
            l->half[half][i] = data[i];
        }
        l->half_us[half] = t;
        l->waiting = (uint8_t)((uint32_t)l->waiting | (1u << half));
    }
}

static void receive(eps_loop_t *l, const eps_can_frame_t *f)
{
    if ((f->flags & EPS_CAN_FLAG_EXT) != 0u) {
        return; /* 29-bit: not ours, not counted */
    }
#if EPS_WITH_XCP
    if ((l->xcp != NULL) && (f->id == l->xcp->cmd_id)) {
        eps_xcp_receive(l->xcp, f); /* kept (one per tick) or dropped and counted there */
        return;
    }
#endif
    const uint32_t kind = rx_kind(f->id);
    if (kind == RX_NONE) {
        return; /* other identifiers, our own included: not counted */
    }
    const bool vehicle = (kind == RX_DYN) || (kind == RX_STEER);
    if (((f->flags & (EPS_CAN_FLAG_RTR | EPS_CAN_FLAG_FD)) != 0u) || (f->dlc != EPS_FRAME_DLC)) {
        eps_count_add(&l->stats.e2e_errors, 1u);
        if (vehicle) {
            l->grip_restart = 1u; /* the sample stream is broken (note 21) */
        }
        return;
    }
    uint8_t lost = 0u;
    eps_e2e_result_t r = eps_e2e_rx_check(rx_state(l, kind), (uint16_t)f->id, f->data, &lost);
    if (!EPS_E2E_ACCEPTED(r)) {
        eps_count_add(&l->stats.e2e_errors, 1u);
        if (vehicle) {
            l->grip_restart = 1u;
        }
        return;
    }
    eps_count_add(&l->stats.lost_frames, lost);
    if (vehicle) {
        uint16_t *const n = (kind == RX_DYN) ? &l->n_dyn : &l->n_steer;
        if (*n >= l->cfg.max_per_tick) {
            eps_count_add(&l->stats.overload_drops, 1u);
            return;
        }
        (*n)++;
        grip_receive(l, (kind == RX_DYN) ? 0u : 1u, f->data);
        return;
    }
    const uint8_t is_cmd = (kind == RX_CMD) ? 1u : 0u;
    if (is_cmd != 0u) {
        l->last_cmd_us = l->tick_start_us;
        l->ticks_since_cmd = 0u;
        if (l->clock_bad == 0u) {
            l->state = (uint8_t)EPS_STATUS_STATE_NORMAL; /* CLOCK_FAULT stays while unusable */
        }
    }
    uint16_t *n = (is_cmd != 0u) ? &l->n_cmd : &l->n_param;
    if (*n >= l->cfg.max_per_tick) {
        eps_count_add(&l->stats.overload_drops, 1u);
        return;
    }
    (*n)++;
    /* n_cmd, n_param <= max_per_tick <= EPS_MAX_PER_TICK_LIMIT: the frame is in kept[] */
    const size_t n_kept = (size_t)l->n_cmd + l->n_param - 1u;
    uint8_t *k = &l->kept[1u + (EPS_KEPT_FRAME_BYTES * n_kept)];
    /* byte by byte: a call of memcpy on the cores without unaligned word access */
    k[0] = (uint8_t)((f->data[1] & 0xF0u) | is_cmd);
    k[1] = f->data[2];
    k[2] = f->data[3];
    k[3] = f->data[4];
    k[4] = f->data[5];
    k[5] = f->data[6];
    k[6] = f->data[7];
}

/* Moves v toward target by the whole mN·m of allowance (2^-16 mN·m) = this tick's earned
 * allowance + *rem_q16, and keeps the fraction left in *rem_q16; reaching the target drops
 * it (no travel is banked while the output rests). allowance < 2^48 + 2^16. */
static int32_t approach(int32_t v, int32_t target, uint64_t earned_q16, uint32_t *rem_q16)
{
    const int64_t d = (int64_t)target - (int64_t)v;
    const uint64_t dist = (d < 0) ? (uint64_t)(-d) : (uint64_t)d; /* < 2^32 */
    const uint64_t allowance = earned_q16 + *rem_q16;
    const uint64_t move = allowance >> 16;
    if (move >= dist) {
        *rem_q16 = 0u;
        return target;
    }
    *rem_q16 = (uint32_t)(allowance & 0xFFFFu);
    return (int32_t)((d < 0) ? (int64_t)v - (int64_t)move : (int64_t)v + (int64_t)move);
}

/* The envelope of eps_loop_steering_torque() for one tick (docs/protocol.md, note 18), after
 * the tick's answers and its timeout check; periods: the grid periods of the tick (not used
 * while the clock is unusable: one period per tick then). */
static void steer(eps_loop_t *l, uint32_t periods)
{
    if (l->state != (uint8_t)EPS_STATUS_STATE_NORMAL) {
        end_tracking(l);
        l->target.fl_mNm = 0;
        l->target.fr_mNm = 0;
    }
    uint64_t earned;
    if (l->tracking != 0u) {
        earned = (periods != 0u) ? l->cfg.track_step_q16 : 0u; /* one period per tick */
    } else if (l->clock_bad != 0u) {
        earned = l->cfg.ramp_step_q16; /* by tick count */
    } else {
        /* periods 0, 1 or more; no 64-bit multiply (a libgcc call on ARMv6-M) */
        earned = (periods > 1u) ? (2u * l->cfg.ramp_step_q16)
                                : ((periods != 0u) ? l->cfg.ramp_step_q16 : 0u);
    }
    l->out.fl_mNm = approach(l->out.fl_mNm, l->target.fl_mNm, earned, &l->ramp_rem_q16[0]);
    l->out.fr_mNm = approach(l->out.fr_mNm, l->target.fr_mNm, earned, &l->ramp_rem_q16[1]);
    /* only a valid answer's torque, reached, may be followed */
    if ((l->target_valid != 0u) && (l->out.fl_mNm == l->target.fl_mNm) &&
        (l->out.fr_mNm == l->target.fr_mNm)) {
        l->tracking = 1u;
    }
}

static void send_status(eps_loop_t *l)
{
    eps_status_t s;
    s.crc = 0u;
    s.counter = l->tx_counter_status;
    l->tx_counter_status = eps_e2e_next_counter(l->tx_counter_status);
    s.state = l->state;
    s.max_exec_us = (l->window_exec_us > 65535u) ? 65535u : (uint16_t)l->window_exec_us;
    s.overruns = saturate_u8(l->stats.overruns);
    s.e2e_errors = saturate_u8(l->stats.e2e_errors);
    s.overload_drops = saturate_u8(l->stats.overload_drops);
    s.protocol_version = EPS_PROTOCOL_VERSION;
    eps_can_frame_t f;
    eps_pack_status(&s, f.data);
    transmit(l, &f, EPS_ID_STATUS);
    eps_count_add(&l->stats.status_sent, 1u);
    l->window_exec_us = 0u;
    l->ticks_since_status = 0u;
}

static void clock_fault(eps_loop_t *l)
{
    l->clock_bad = 1u;
    l->clock_run = 0u;
    l->state = (uint8_t)EPS_STATUS_STATE_CLOCK_FAULT;
    eps_count_add(&l->stats.clock_faults, 1u);
}

/* The clock monitor (docs/protocol.md, note 18b) on this tick's start. Returns the tick's
 * grid periods while the clock is unusable (1: by tick count) or at the tick it is usable
 * again (1: the grid and the status schedule restart here), else 0xFFFFFFFF: the grid's. */
static uint32_t clock_check(eps_loop_t *l, uint32_t start)
{
    const uint32_t d = start - l->tick_start_us;
    if (l->clock_bad == 0u) {
        if (d >= EPS_CLOCK_BACKWARDS) {
            clock_fault(l);
        } else if (d == 0u) {
            l->clock_run++; /* < monitor_ticks: reset at the fault */
            if (l->clock_run >= l->cfg.monitor_ticks) {
                clock_fault(l);
            }
        } else {
            l->clock_run = 0u;
        }
        return (l->clock_bad != 0u) ? 1u : UINT32_MAX;
    }
    if ((d == 0u) || (d >= EPS_CLOCK_BACKWARDS)) {
        l->clock_run = 0u;
        return 1u;
    }
    l->clock_run++;
    if (l->clock_run >= l->cfg.monitor_ticks) {
        /* usable again: this tick is a grid point, and SAT_STATUS is due when the tick count
         * would have sent it (note 14) */
        l->clock_bad = 0u;
        l->clock_run = 0u;
        l->release_us = start;
        const uint32_t n = l->ticks_since_status;
        const uint32_t left = (n >= l->cfg.status_ticks) ? 0u : (l->cfg.status_ticks - n);
        l->next_status_us = start + (left * l->cfg.period_us);
    }
    return 1u;
}

/* The grid periods from the previous tick's release to this tick's (see eps_loop.h,
 * "Deadlines"): 0 for a tick before its grid point, > 1 after a stall (releases without a
 * tick, counted as overruns). Advances the release to this tick's grid point. */
static uint32_t grid_periods(eps_loop_t *l, uint32_t start)
{
    const uint32_t period = l->cfg.period_us;
    uint32_t periods = 0u;
    if (eps_time_is_reached(start, l->release_us)) {
        /* the nearest grid point, floor((elapsed + period / 2) / period): 1 when
         * period - half <= elapsed < 2 period - half (every tick on time, no division) */
        const uint32_t elapsed = start - l->release_us;
        const uint32_t half = period / 2u;
        if ((elapsed >= (period - half)) && (elapsed < ((2u * period) - half))) {
            periods = 1u;
        } else {
            periods = (elapsed + half) / period;
        }
    }
    if (periods > 1u) {
        eps_count_add(&l->stats.overruns, periods - 1u); /* releases that got no tick */
    }
    l->release_us += periods * period;
    return periods;
}

/* Reads at most max_rx_per_tick frames and events, keeping the accepted frames to answer. */
static void drain(eps_loop_t *l)
{
    l->n_cmd = 0u;
    l->n_param = 0u;
    l->n_dyn = 0u;
    l->n_steer = 0u;
    l->n_grip = 0u;
    for (uint32_t i = 0u; i < l->cfg.max_rx_per_tick; i++) {
        eps_can_frame_t f;
        const eps_port_rx_t r = l->port.rx(l->port.ctx, &f);
        if (r == EPS_PORT_RX_EMPTY) {
            break;
        }
        if (r == EPS_PORT_RX_FRAME) {
            receive(l, &f);
        } else {
            rx_event(l, r); /* counted; the frames behind it are still read */
        }
    }
}

/* Answers the kept frames in arrival order, after the drain (see eps_loop.h: a host's
 * reaction to an answer is then the next tick's). */
static void answer_kept(eps_loop_t *l)
{
    const uint32_t n = (uint32_t)l->n_cmd + (uint32_t)l->n_param;
    for (uint32_t i = 0u; i < n; i++) {
        /* frame i as 8 bytes: data[1..7] are the kept ones (see EPS_KEPT_FRAME_BYTES) */
        const uint8_t *data = &l->kept[EPS_KEPT_FRAME_BYTES * (size_t)i];
        if ((data[1] & 0x0Fu) != 0u) {
            answer_slip_cmd(l, data);
        } else {
            answer_param_write(l, data);
        }
    }
}

/* One SAT_GRIP per pair of the tick, in the order the pairs completed (note 21). */
static void answer_grips(eps_loop_t *l)
{
    for (uint32_t i = 0u; i < (uint32_t)l->n_grip; i++) {
        const uint8_t *k = &l->grip_kept[EPS_GRIP_KEPT_BYTES * (size_t)i];
        eps_grip_t g;
        g.crc = 0u;
        g.counter = l->tx_counter_grip;
        g.warning = (uint8_t)((k[0] >> 4) & 1u);
        g.past_peak = (uint8_t)((k[0] >> 5) & 1u);
        g.no_estimate = (uint8_t)((k[0] >> 6) & 1u);
        g.reserved = 0u;
        g.mu_hat_e3 = (uint16_t)((uint32_t)k[1] | ((uint32_t)k[2] << 8));
        g.grip_used_e3 = (uint16_t)((uint32_t)k[3] | ((uint32_t)k[4] << 8));
        g.confidence_half_pct = k[5];
        g.sample = (uint8_t)(k[0] & 0x0Fu); /* bits 4..7: 0 */
        l->tx_counter_grip = eps_e2e_next_counter(l->tx_counter_grip);
        eps_can_frame_t f;
        eps_pack_grip(&g, f.data);
        transmit(l, &f, EPS_ID_GRIP);
        eps_count_add(&l->stats.grips_answered, 1u);
    }
}

/* SAT_STATUS on its 100 ms grid; after a stall one frame, then the grid restarts. By tick
 * count while the clock is unusable (note 14). */
static void status_if_due(eps_loop_t *l, uint32_t start)
{
    if (l->clock_bad != 0u) {
        if (l->ticks_since_status >= l->cfg.status_ticks) {
            send_status(l);
        }
    } else if (eps_time_is_reached(start, l->next_status_us)) {
        send_status(l);
        l->next_status_us += EPS_STATUS_PERIOD_US;
        if (eps_time_is_reached(start, l->next_status_us)) {
            l->next_status_us = start + EPS_STATUS_PERIOD_US;
        }
    } else {
        /* not due */
    }
}

/* Execution time of this tick, and its deadline: release + period. */
static void measure(eps_loop_t *l, uint32_t start)
{
    const uint32_t end = l->port.now_us(l->port.ctx);
    const uint32_t exec = end - start;
    if (exec >= EPS_CLOCK_BACKWARDS) {
        return; /* the clock ran backwards inside the tick: no time to record (note 16) */
    }
    if (exec > l->window_exec_us) {
        l->window_exec_us = exec;
    }
    if (exec > l->stats.max_exec_us) {
        l->stats.max_exec_us = exec;
    }
    const uint32_t late = end - l->release_us;
    if ((l->clock_bad == 0u) && (late < EPS_CLOCK_BACKWARDS) && (late > l->cfg.period_us)) {
        eps_count_add(&l->stats.overruns, 1u);
    }
}

/* The tick's grid periods, after the clock monitor (the first tick: 1, the grid starts). */
static uint32_t tick_periods(eps_loop_t *l, uint32_t start)
{
    if (l->started == 0u) {
        l->started = 1u;
        l->release_us = start;
        l->next_status_us = start;
        return 1u;
    }
    eps_count_add(&l->ticks_since_cmd, 1u); /* saturating, as the counters */
    eps_count_add(&l->ticks_since_status, 1u);
    const uint32_t periods = clock_check(l, start);
    return (periods != UINT32_MAX) ? periods : grid_periods(l, start);
}

/* An activation of slot rebuilt (EPS_PARAM_SLOTS: none): counted; an activation of the slot
 * the output follows ends tracking (note 18). */
static void activated(eps_loop_t *l, uint32_t rebuilt)
{
    if (rebuilt < EPS_PARAM_SLOTS) {
        eps_count_add(&l->stats.activations, 1u);
        if ((l->have_valid != 0u) && (rebuilt == l->valid_set)) {
            end_tracking(l);
        }
    }
}

/* The end of a tick: the oldest waiting activation (one slot at most per tick, note 12), or
 * with background activation its hand-over to eps_loop_background(). */
static void activate(eps_loop_t *l)
{
    uint32_t rebuilt = EPS_PARAM_SLOTS;
    eps_count_add(&l->stats.switch_errors, eps_params_switch(&l->params, &rebuilt));
    activated(l, rebuilt);
}

/* The start of a tick with background activation: the models eps_loop_background() has built
 * since the previous tick become the slot's (between two ticks, as an activation at a tick's
 * end would be). */
static void collect(eps_loop_t *l)
{
    uint32_t rebuilt = EPS_PARAM_SLOTS;
    eps_count_add(&l->stats.switch_errors, eps_params_collect(&l->params, &rebuilt));
    activated(l, rebuilt);
}

uint32_t eps_loop_background(eps_loop_t *l)
{
    return (l != NULL) ? eps_params_background(&l->params) : 0u;
}

void eps_loop_tick(eps_loop_t *l)
{
    if ((l == NULL) || (l->port.now_us == NULL)) {
        return;
    }
    const uint32_t start = l->port.now_us(l->port.ctx);
    const uint32_t periods = tick_periods(l, start);
    l->tick_start_us = start;
    if (l->params.build_slot < EPS_PARAM_SLOTS) {
        collect(l); /* a set handed over to eps_loop_background(), built or not */
    }
    drain(l);
    answer_kept(l);
    answer_grips(l);
#if EPS_WITH_XCP
    if (l->xcp != NULL) {
        eps_xcp_answer(l->xcp, l); /* the tick's one XCP command, after the loop's answers */
    }
#endif
    if (l->state == (uint8_t)EPS_STATUS_STATE_NORMAL) {
        if ((uint32_t)(start - l->last_cmd_us) > l->cfg.timeout_us) {
            l->state = (uint8_t)EPS_STATUS_STATE_TIMEOUT;
        } else if (l->ticks_since_cmd > l->cfg.monitor_ticks) {
            /* the backstop: more than N ticks, less than the timeout by the clock: it runs at
             * under half the rate of the ticks (note 18b) */
            clock_fault(l);
        } else {
            /* NORMAL */
        }
    }
    steer(l, periods);
    status_if_due(l, start);
#if EPS_WITH_XCP
    if (l->xcp != NULL) {
        eps_xcp_event(l->xcp, l, start); /* DAQ of event channel 0, when due */
    }
#endif
    activate(l); /* the oldest waiting commit or attach, if any (note 12) */
    eps_count_add(&l->stats.ticks, 1u);
    measure(l, start);
}

eps_status_state_t eps_loop_state(const eps_loop_t *l)
{
    return (eps_status_state_t)l->state;
}

eps_steer_torque_t eps_loop_steering_torque(const eps_loop_t *l)
{
    return l->out;
}

const eps_stats_t *eps_loop_stats(const eps_loop_t *l)
{
    return &l->stats;
}

eps_result_t eps_loop_set_grip(eps_loop_t *l, sat_grip_t *grip, const sat_params_t *tire,
                               const sat_grip_config_t *cfg)
{
    if (l == NULL) {
        return EPS_ERR_NULL;
    }
    l->grip = NULL;
    if (grip == NULL) {
        return EPS_OK;
    }
    const sat_status_t st = sat_grip_init(grip, tire, cfg);
    if (st == SAT_ERR_NULL) {
        return EPS_ERR_NULL;
    }
    if (st != SAT_OK) {
        return EPS_ERR_CONFIG;
    }
    l->grip = grip;
    l->grip_restart = 0u; /* a new start: its first pair seeds it */
    return EPS_OK;
}
