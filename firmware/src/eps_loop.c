/*
 * eps_loop.c - the periodic loop: receive, E2E check, answer, state, ramp, status, timing.
 */
#include "eps/eps_loop.h"

#include <stddef.h>
#include <string.h>

/* Counters "since start, saturating" (protocol v1): they stop at UINT32_MAX, never wrap. */
static void stat_add(uint32_t *counter, uint32_t n)
{
    *counter = (n > UINT32_MAX - *counter) ? UINT32_MAX : *counter + n;
}

static uint8_t sat8(uint32_t v)
{
    return (v > 255u) ? 255u : (uint8_t)v;
}

void eps_config_default(eps_config_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    memset(cfg, 0, sizeof *cfg);
    cfg->period_us = EPS_DEFAULT_PERIOD_US;
    cfg->timeout_us = EPS_DEFAULT_TIMEOUT_US;
    cfg->max_per_tick = EPS_DEFAULT_MAX_PER_TICK;
    cfg->max_rx_per_tick = EPS_DEFAULT_MAX_RX_PER_TICK;
    cfg->ramp_Nm_per_s = EPS_DEFAULT_RAMP_NM_PER_S;
}

eps_result_t eps_init(eps_loop_t *l, const eps_config_t *cfg, const eps_port_t *port)
{
    if (l == NULL) {
        return EPS_ERR_NULL;
    }
    memset(l, 0, sizeof *l);
    if ((cfg == NULL) || (port == NULL) || (port->rx == NULL) || (port->tx == NULL) ||
        (port->now_us == NULL)) {
        return EPS_ERR_NULL;
    }
    if ((cfg->period_us < EPS_PERIOD_US_MIN) || (cfg->period_us > EPS_PERIOD_US_MAX) ||
        (cfg->timeout_us == 0u) || (cfg->timeout_us > EPS_TIMEOUT_US_MAX) ||
        (cfg->max_per_tick == 0u) || (cfg->max_per_tick > EPS_MAX_PER_TICK_LIMIT) ||
        (cfg->max_rx_per_tick == 0u) ||
        (cfg->ramp_Nm_per_s == 0u) || (cfg->ramp_Nm_per_s > EPS_RAMP_NM_PER_S_MAX)) {
        return EPS_ERR_CONFIG;
    }
    l->cfg = *cfg;
    l->port = *port;
    if (eps_params_init(&l->params, cfg->measured) == 0) {
        memset(l, 0, sizeof *l);
        return EPS_ERR_CONFIG;
    }
    /* N·m/s = mN·m/ms; per tick: * period_us / 1000; at most 1e7 * 1e6 / 1e3 = 1e10 */
    uint64_t step = ((uint64_t)cfg->ramp_Nm_per_s * cfg->period_us + 500u) / 1000u;
    l->ramp_step_mNm = (step == 0u) ? 1 : (step > (uint64_t)INT32_MAX) ? INT32_MAX
                                                                       : (int32_t)step;
    l->state = (uint8_t)EPS_STATE_INIT;
    l->started = 0u;
    return EPS_OK;
}

static void transmit(eps_loop_t *l, uint32_t id, const uint8_t data[8])
{
    eps_can_frame_t f;
    f.id = id;
    f.flags = 0u;
    f.dlc = EPS_FRAME_DLC;
    memcpy(f.data, data, sizeof f.data);
    eps_e2e_p01_protect(f.data, (uint16_t)id);
    eps_port_tx_t r = l->port.tx(l->port.ctx, &f);
    if (r == EPS_PORT_TX_FULL) {
        stat_add(&l->stats.tx_full, 1u);
    } else if (r != EPS_PORT_TX_OK) {
        stat_add(&l->stats.tx_errors, 1u);
    }
}

static void answer_slip_cmd(eps_loop_t *l, const uint8_t data[8])
{
    eps_slip_cmd_t c;
    eps_unpack_slip_cmd(data, &c);
    eps_torque_t a;
    memset(&a, 0, sizeof a);
    a.seq = c.seq;
    sat_torque_t fl = {0, 0u};
    sat_torque_t fr = {0, 0u};
    const sat_tire_t *t = NULL;
    if (c.model >= (uint8_t)SAT_MODEL_COUNT) {
        a.result = (uint8_t)EPS_TORQUE_UNKNOWN_MODEL;
    } else if ((t = eps_params_tire(&l->params, c.param_set)) == NULL) {
        a.result = (uint8_t)EPS_TORQUE_UNKNOWN_SET;
    } else if ((sat_tire_eval(t, c.model, c.slip_fl_mdeg, &fl) != SAT_OK) ||
               (sat_tire_eval(t, c.model, c.slip_fr_mdeg, &fr) != SAT_OK)) {
        /* SAT_ERR_NOT_AVAILABLE; the model id was checked above */
        a.result = (uint8_t)EPS_TORQUE_NOT_AVAILABLE;
    } else {
        a.result = (uint8_t)EPS_TORQUE_OK;
    }
    if (a.result == (uint8_t)EPS_TORQUE_OK) {
        a.torque_fl_dNm = eps_torque_mNm_to_dNm(fl.torque_mNm);
        a.torque_fr_dNm = eps_torque_mNm_to_dNm(fr.torque_mNm);
        a.range_fl = ((fl.flags & SAT_FLAG_OUT_OF_RANGE) != 0u) ? 1u : 0u;
        a.range_fr = ((fr.flags & SAT_FLAG_OUT_OF_RANGE) != 0u) ? 1u : 0u;
        l->target.fl_mNm = fl.torque_mNm;
        l->target.fr_mNm = fr.torque_mNm;
    } else {
        /* no torque to hand on: like a timeout, ramp to 0 rather than step */
        a.degraded = 1u;
        l->target.fl_mNm = 0;
        l->target.fr_mNm = 0;
        l->tracking = 0u;
    }
    a.counter = l->tx_counter_torque;
    l->tx_counter_torque = eps_e2e_next_counter(l->tx_counter_torque);
    uint8_t out[8];
    eps_pack_torque(&a, out);
    transmit(l, EPS_ID_TORQUE, out);
    stat_add(&l->stats.cmds_answered, 1u);
}

static void answer_param_write(eps_loop_t *l, const uint8_t data[8])
{
    eps_param_write_t w;
    eps_unpack_param_write(data, &w);
    eps_param_ack_t a;
    memset(&a, 0, sizeof a);
    eps_params_write(&l->params, &w, &a);
    a.counter = l->tx_counter_ack;
    l->tx_counter_ack = eps_e2e_next_counter(l->tx_counter_ack);
    uint8_t out[8];
    eps_pack_param_ack(&a, out);
    transmit(l, EPS_ID_PARAM_ACK, out);
    stat_add(&l->stats.acks_answered, 1u);
}

static void receive(eps_loop_t *l, const eps_can_frame_t *f)
{
    if ((f->flags & EPS_CAN_FLAG_EXT) != 0u) {
        return; /* 29-bit: not ours, not counted */
    }
    int is_cmd = (f->id == EPS_ID_SLIP_CMD);
    if ((is_cmd == 0) && (f->id != EPS_ID_PARAM_WRITE)) {
        return; /* other identifiers, our own included: not counted */
    }
    if (((f->flags & (EPS_CAN_FLAG_RTR | EPS_CAN_FLAG_FD)) != 0u) || (f->dlc != EPS_FRAME_DLC)) {
        stat_add(&l->stats.e2e_errors, 1u);
        return;
    }
    uint8_t lost = 0u;
    eps_e2e_result_t r = eps_e2e_rx_check(is_cmd ? &l->rx_cmd : &l->rx_param,
                                          (uint16_t)f->id, f->data, &lost);
    if (!EPS_E2E_ACCEPTED(r)) {
        stat_add(&l->stats.e2e_errors, 1u);
        return;
    }
    stat_add(&l->stats.lost_frames, lost);
    if (is_cmd) {
        l->last_cmd_us = l->tick_start_us;
        l->state = (uint8_t)EPS_STATE_NORMAL;
    }
    uint16_t *n = is_cmd ? &l->n_cmd : &l->n_param;
    if (*n >= l->cfg.max_per_tick) {
        stat_add(&l->stats.overload_drops, 1u);
        return;
    }
    (*n)++;
    /* n_cmd, n_param <= max_per_tick <= EPS_MAX_PER_TICK_LIMIT: the index is in kept[] */
    eps_kept_frame_t *k = &l->kept[l->n_cmd + l->n_param - 1u];
    k->is_cmd = (uint8_t)is_cmd;
    memcpy(k->data, f->data, sizeof k->data);
}

/* moves v toward target by at most step; step >= 1 */
static int32_t approach(int32_t v, int32_t target, int64_t step)
{
    int64_t d = (int64_t)target - (int64_t)v;
    if (d > step) {
        return (int32_t)((int64_t)v + step);
    }
    if (d < -step) {
        return (int32_t)((int64_t)v - step);
    }
    return target;
}

static void steer(eps_loop_t *l, uint32_t periods)
{
    if (l->state != (uint8_t)EPS_STATE_NORMAL) {
        l->tracking = 0u;
        l->target.fl_mNm = 0;
        l->target.fr_mNm = 0;
    }
    if (l->tracking != 0u) {
        l->out = l->target;
        return;
    }
    int64_t step = (int64_t)l->ramp_step_mNm * (int64_t)periods;
    l->out.fl_mNm = approach(l->out.fl_mNm, l->target.fl_mNm, step);
    l->out.fr_mNm = approach(l->out.fr_mNm, l->target.fr_mNm, step);
    if ((l->state == (uint8_t)EPS_STATE_NORMAL) && (l->out.fl_mNm == l->target.fl_mNm) &&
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
    s.overruns = sat8(l->stats.overruns);
    s.e2e_errors = sat8(l->stats.e2e_errors);
    s.overload_drops = sat8(l->stats.overload_drops);
    s.protocol_version = EPS_PROTOCOL_VERSION;
    uint8_t out[8];
    eps_pack_status(&s, out);
    transmit(l, EPS_ID_STATUS, out);
    stat_add(&l->stats.status_sent, 1u);
    l->window_exec_us = 0u;
}

void eps_tick(eps_loop_t *l)
{
    if ((l == NULL) || (l->port.now_us == NULL)) {
        return;
    }
    const uint32_t period = l->cfg.period_us;
    uint32_t start = l->port.now_us(l->port.ctx);
    uint32_t periods; /* grid points since the previous tick's */
    if (l->started == 0u) {
        l->started = 1u;
        l->release_us = start;
        l->next_status_us = start;
        periods = 1u;
    } else {
        int32_t since = (int32_t)(start - l->release_us);
        periods = (since < 0) ? 0u : ((uint32_t)since + period / 2u) / period;
        if (periods > 1u) {
            stat_add(&l->stats.overruns, periods - 1u); /* releases that got no tick */
        }
        l->release_us += periods * period;
    }
    l->tick_start_us = start;
    l->n_cmd = 0u;
    l->n_param = 0u;

    for (uint32_t i = 0u; i < l->cfg.max_rx_per_tick; i++) {
        eps_can_frame_t f;
        eps_port_rx_t r = l->port.rx(l->port.ctx, &f);
        if (r == EPS_PORT_RX_EMPTY) {
            break;
        }
        if (r != EPS_PORT_RX_FRAME) {
            stat_add(&l->stats.rx_errors, 1u);
            break;
        }
        receive(l, &f);
    }
    /* answers only now (see eps_loop.h: a host's reaction to them is the next tick's) */
    for (uint32_t i = 0u; i < (uint32_t)l->n_cmd + l->n_param; i++) {
        if (l->kept[i].is_cmd != 0u) {
            answer_slip_cmd(l, l->kept[i].data);
        } else {
            answer_param_write(l, l->kept[i].data);
        }
    }

    if ((l->state == (uint8_t)EPS_STATE_NORMAL) &&
        ((uint32_t)(start - l->last_cmd_us) > l->cfg.timeout_us)) {
        l->state = (uint8_t)EPS_STATE_TIMEOUT;
    }
    steer(l, periods);

    if ((int32_t)(start - l->next_status_us) >= 0) {
        send_status(l);
        l->next_status_us += EPS_STATUS_PERIOD_US;
        if ((int32_t)(start - l->next_status_us) >= 0) {
            l->next_status_us = start + EPS_STATUS_PERIOD_US; /* after a stall: resynchronise */
        }
    }

    stat_add(&l->stats.switch_errors, eps_params_switch(&l->params));

    stat_add(&l->stats.ticks, 1u);
    uint32_t end = l->port.now_us(l->port.ctx);
    uint32_t exec = end - start;
    if (exec > l->window_exec_us) {
        l->window_exec_us = exec;
    }
    if (exec > l->stats.max_exec_us) {
        l->stats.max_exec_us = exec;
    }
    if ((int32_t)(end - l->release_us) > (int32_t)period) {
        stat_add(&l->stats.overruns, 1u);
    }
}

eps_state_t eps_loop_state(const eps_loop_t *l)
{
    return (eps_state_t)l->state;
}

eps_steer_torque_t eps_loop_steering_torque(const eps_loop_t *l)
{
    return l->out;
}

const eps_stats_t *eps_loop_stats(const eps_loop_t *l)
{
    return &l->stats;
}
