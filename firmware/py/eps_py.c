/*
 * eps_py.c - flat entry points of the firmware core for Python (ctypes), host only:
 * E2E Profile 1, the codec of the frames with the signals in DBC order, a loop on the fake
 * port that a test, or sat-ecu-sim, drives frame by frame, with the grip estimator of eps-sim's
 * --tire and --vehicle files (read by its reader, port/linux/eps_sim_toml.c). Built as
 * build/<preset>/firmware/libeps_py.so (and into the host package by host_tools/setup.py); the
 * binding is host_tools/sat_tools/sim/eps_py.py.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "eps/eps_codec.h"
#include "eps/eps_e2e.h"
#include "eps/eps_loop.h"
#include "eps/eps_xcp.h"
#include "eps_port_fake.h"
#include "eps_sim_toml.h"
#include "sat/sat_grip.h"
#include "sat/sat_lut.h"

void eps_py_protect(uint8_t *data, uint32_t data_id);
int32_t eps_py_crc_check(const uint8_t *data, uint32_t data_id);
int32_t eps_py_pack(uint32_t id, const int64_t *sig, uint8_t *data);
int32_t eps_py_unpack(uint32_t id, const uint8_t *data, int64_t *sig);
int32_t eps_py_trunc_mNm_to_dNm(int32_t trunc_mNm);
/* the key check of XCP's UNLOCK, in the caller (Python through ctypes): 1 = the key is right */
typedef int32_t (*eps_py_key_check_t)(uint32_t resource, const uint8_t *seed, const uint8_t *key,
                                      uint32_t key_len);
uint32_t eps_py_sim_size(void);
/* the loop's configuration as eps-sim's options set it, flat for ctypes (all uint32_t) */
typedef struct {
    uint32_t period_us;        /* --period-us */
    uint32_t timeout_us;       /* --timeout-ms, in us */
    uint32_t max_per_tick;     /* --max-per-tick (max_rx_per_tick follows as eps-sim sets it) */
    uint32_t ramp_Nm_per_s;    /* --ramp-nm-per-s */
    uint32_t track_Nm_per_s;   /* --track-nm-per-s */
    uint32_t torque_limit_mNm; /* --torque-limit-mnm */
    uint32_t measured_slots;   /* --attach-measured: bit s gives slot s sat_lut_measured_example */
    uint32_t xcp;              /* 0: no XCP slave (--no-xcp), else one on xcp_cmd_id/xcp_res_id */
    uint32_t xcp_cmd_id;       /* --xcp-ids CMD,RES */
    uint32_t xcp_res_id;
    uint32_t background_activation; /* --background-activation: eps_loop_background() after
                                       every tick, as eps-sim's main loop runs it */
} eps_py_sim_config_t;
uint32_t eps_py_sim_config_size(void);
void eps_py_sim_config_default(eps_py_sim_config_t *c);
int32_t eps_py_sim_start(void *mem, const eps_py_sim_config_t *c, eps_py_key_check_t key_check);
int32_t eps_py_sim_init(void *mem, uint32_t period_us, uint32_t timeout_us, uint32_t max_per_tick,
                        uint32_t ramp_Nm_per_s, eps_py_key_check_t key_check);
void eps_py_sim_set_calibration_allowed(void *mem, int32_t allowed);
int32_t eps_py_sim_push(void *mem, uint32_t id, uint32_t flags, uint32_t dlc, const uint8_t *data);
void eps_py_sim_set_time(void *mem, uint32_t now_us);
void eps_py_sim_tick(void *mem);
uint32_t eps_py_sim_tx_count(const void *mem);
int32_t eps_py_sim_tx_get(const void *mem, uint32_t i, uint32_t *id, uint8_t *data);
void eps_py_sim_clear_tx(void *mem);
int32_t eps_py_sim_state(const void *mem);
void eps_py_sim_torque(const void *mem, int32_t *fl_mNm, int32_t *fr_mNm);
uint32_t eps_py_sim_stats(const void *mem, uint32_t *out, uint32_t n);
uint32_t eps_py_params_size(void);
uint32_t eps_py_grip_config_size(void);
int32_t eps_py_read_tire(const char *path, sat_params_t *tire, char *msg, uint32_t msg_len);
int32_t eps_py_read_vehicle(const char *path, sat_grip_config_t *cfg, char *msg, uint32_t msg_len);
int32_t eps_py_sim_set_grip(void *mem, const sat_params_t *tire, const sat_grip_config_t *cfg);

void eps_py_protect(uint8_t *data, uint32_t data_id)
{
    eps_e2e_p01_protect(data, (uint16_t)data_id);
}

/* eps_e2e_p01_crc_check: 0 (EPS_OK) when byte 0 is the CRC of the rest, else EPS_ERR_CRC */
int32_t eps_py_crc_check(const uint8_t *data, uint32_t data_id)
{
    return (int32_t)eps_e2e_p01_crc_check((uint16_t)data_id, data);
}

/* Signals in the order of the DBC (generated codec): -1 for an identifier outside the
 * protocol, else 0 (pack) or the number of signals (unpack). */
int32_t eps_py_pack(uint32_t id, const int64_t *s, uint8_t *data)
{
    return (eps_pack_by_id(id, s, data) == 0u) ? -1 : 0;
}

int32_t eps_py_unpack(uint32_t id, const uint8_t *data, int64_t *s)
{
    const uint32_t n = eps_unpack_by_id(id, data, s);
    return (n == 0u) ? -1 : (int32_t)n;
}

int32_t eps_py_trunc_mNm_to_dNm(int32_t trunc_mNm)
{
    return eps_torque_trunc_mNm_to_dNm(trunc_mNm);
}

/* ---- a loop on the fake port, in memory the caller allocates (eps_py_sim_size bytes) ---- */

typedef struct {
    eps_loop_t loop;
    eps_fake_port_t fake;
    eps_port_t port;
    eps_xcp_t xcp;                /* the XCP slave on the default identifiers, as eps-sim has it */
    eps_xcp_tables_t xcp_tables;  /* and its table load area */
    sat_grip_t grip;              /* the grip estimator of eps_py_sim_set_grip */
    eps_py_key_check_t key_check; /* the caller's, NULL = none (nothing unlocks) */
    int32_t calibration_allowed;  /* the calibration gate's answer, 1 after init */
} sim_t;

/* cfg.xcp_key_check: the caller's check (the seed is EPS_XCP_SEED_BYTES long) */
static bool sim_key_check(void *ctx, uint8_t resource, const uint8_t *seed, const uint8_t *key,
                          uint32_t key_len)
{
    const sim_t *s = ctx;
    return s->key_check((uint32_t)resource, seed, key, key_len) == 1;
}

/* cfg.calibration_allowed: what eps_py_sim_set_calibration_allowed set */
static bool sim_calibration_allowed(void *ctx)
{
    return ((const sim_t *)ctx)->calibration_allowed != 0;
}

uint32_t eps_py_sim_size(void)
{
    return (uint32_t)sizeof(sim_t);
}

uint32_t eps_py_sim_config_size(void)
{
    return (uint32_t)sizeof(eps_py_sim_config_t);
}

/* eps_loop_config_default's values, with an XCP slave on its default identifiers */
void eps_py_sim_config_default(eps_py_sim_config_t *c)
{
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    c->period_us = cfg.period_us;
    c->timeout_us = cfg.timeout_us;
    c->max_per_tick = cfg.max_per_tick;
    c->ramp_Nm_per_s = cfg.ramp_Nm_per_s;
    c->track_Nm_per_s = cfg.track_Nm_per_s;
    c->torque_limit_mNm = cfg.torque_limit_mNm;
    c->measured_slots = 0u;
    c->xcp = 1u;
    c->xcp_cmd_id = cfg.xcp_cmd_id;
    c->xcp_res_id = cfg.xcp_res_id;
    c->background_activation = cfg.background_activation ? 1u : 0u;
}

/* the loop on the fake port (its deterministic random source, eps_port_fake.h) with the
 * configuration c, as eps-sim's main() builds it from its options; key_check NULL: no key
 * check, nothing unlocks. The calibration gate allows. eps_loop_init's result (0 = EPS_OK). */
int32_t eps_py_sim_start(void *mem, const eps_py_sim_config_t *c, eps_py_key_check_t key_check)
{
    sim_t *s = mem;
    memset(s, 0, sizeof *s);
    eps_fake_init(&s->fake, &s->port);
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    cfg.period_us = c->period_us;
    cfg.timeout_us = c->timeout_us;
    cfg.max_per_tick = (uint16_t)c->max_per_tick;
    if (cfg.max_rx_per_tick < (2u * c->max_per_tick)) { /* as eps_sim_args.c */
        cfg.max_rx_per_tick = (uint16_t)(2u * c->max_per_tick);
    }
    cfg.ramp_Nm_per_s = c->ramp_Nm_per_s;
    cfg.track_Nm_per_s = c->track_Nm_per_s;
    cfg.torque_limit_mNm = c->torque_limit_mNm;
    cfg.background_activation = c->background_activation != 0u;
    for (uint32_t slot = 0u; (slot < EPS_PARAM_SLOTS) && (slot < 32u); slot++) {
        if (((c->measured_slots >> slot) & 1u) != 0u) {
            cfg.measured[slot] = &sat_lut_measured_example;
        }
    }
    if (c->xcp != 0u) {
        cfg.xcp = &s->xcp;
        cfg.xcp_tables = &s->xcp_tables;
        cfg.xcp_cmd_id = (uint16_t)c->xcp_cmd_id;
        cfg.xcp_res_id = (uint16_t)c->xcp_res_id;
    }
    s->key_check = key_check;
    if (key_check != NULL) {
        cfg.xcp_key_check = sim_key_check;
        cfg.xcp_key_ctx = s;
    }
    s->calibration_allowed = 1;
    cfg.calibration_allowed = sim_calibration_allowed;
    cfg.calibration_ctx = s;
    return (int32_t)eps_loop_init(&s->loop, &cfg, &s->port);
}

/* eps_py_sim_start with the defaults but for the four values given */
int32_t eps_py_sim_init(void *mem, uint32_t period_us, uint32_t timeout_us, uint32_t max_per_tick,
                        uint32_t ramp_Nm_per_s, eps_py_key_check_t key_check)
{
    eps_py_sim_config_t c;
    eps_py_sim_config_default(&c);
    c.period_us = period_us;
    c.timeout_us = timeout_us;
    c.max_per_tick = max_per_tick;
    c.ramp_Nm_per_s = ramp_Nm_per_s;
    return eps_py_sim_start(mem, &c, key_check);
}

/* the calibration gate from now on: 0 refuses (SAT_PARAM_WRITE result 6, XCP CONNECT and
 * DOWNLOAD refused), else allows */
void eps_py_sim_set_calibration_allowed(void *mem, int32_t allowed)
{
    ((sim_t *)mem)->calibration_allowed = allowed;
}

int32_t eps_py_sim_push(void *mem, uint32_t id, uint32_t flags, uint32_t dlc, const uint8_t *data)
{
    sim_t *s = mem;
    eps_can_frame_t f;
    f.id = id;
    f.flags = (uint8_t)flags;
    f.dlc = (uint8_t)dlc;
    memcpy(f.data, data, sizeof f.data);
    return (int32_t)eps_fake_push(&s->fake, &f); /* 0 (EPS_FAKE_OK) or EPS_FAKE_FULL */
}

void eps_py_sim_set_time(void *mem, uint32_t now_us)
{
    ((sim_t *)mem)->fake.now_us = now_us;
}

void eps_py_sim_tick(void *mem)
{
    eps_loop_tick(&((sim_t *)mem)->loop);
    /* the background loop between two ticks, as eps-sim's (nothing without
     * --background-activation) */
    (void)eps_loop_background(&((sim_t *)mem)->loop);
}

uint32_t eps_py_sim_tx_count(const void *mem)
{
    return ((const sim_t *)mem)->fake.tx_count;
}

int32_t eps_py_sim_tx_get(const void *mem, uint32_t i, uint32_t *id, uint8_t *data)
{
    const sim_t *s = mem;
    if (i >= s->fake.tx_count) {
        return -1;
    }
    *id = s->fake.tx[i].id;
    memcpy(data, s->fake.tx[i].data, 8u);
    return 0;
}

void eps_py_sim_clear_tx(void *mem)
{
    eps_fake_clear_tx(&((sim_t *)mem)->fake);
}

int32_t eps_py_sim_state(const void *mem)
{
    return (int32_t)eps_loop_state(&((const sim_t *)mem)->loop);
}

void eps_py_sim_torque(const void *mem, int32_t *fl_mNm, int32_t *fr_mNm)
{
    eps_steer_torque_t t = eps_loop_steering_torque(&((const sim_t *)mem)->loop);
    *fl_mNm = t.fl_mNm;
    *fr_mNm = t.fr_mNm;
}

/* The loop's counters (eps_loop_stats) in this order: ticks, cmds_answered, acks_answered,
 * status_sent, e2e_errors, overload_drops, lost_frames, overruns, max_exec_us, rx_errors,
 * tx_full, tx_errors, clock_faults, activations, grips_answered, grip_restarts; the first n of
 * them into out. Returns how many there are (16). */
uint32_t eps_py_sim_stats(const void *mem, uint32_t *out, uint32_t n)
{
    const eps_stats_t *st = eps_loop_stats(&((const sim_t *)mem)->loop);
    const uint32_t v[] = {
        st->ticks,        st->cmds_answered,  st->acks_answered,  st->status_sent,
        st->e2e_errors,   st->overload_drops, st->lost_frames,    st->overruns,
        st->max_exec_us,  st->rx_errors,      st->tx_full,        st->tx_errors,
        st->clock_faults, st->activations,    st->grips_answered, st->grip_restarts};
    const uint32_t count = (uint32_t)(sizeof v / sizeof v[0]);
    for (uint32_t i = 0u; (i < n) && (i < count); i++) {
        out[i] = v[i];
    }
    return count;
}

/* sizeof(sat_params_t) and sizeof(sat_grip_config_t), for the binding's check of its copies */
uint32_t eps_py_params_size(void)
{
    return (uint32_t)sizeof(sat_params_t);
}

uint32_t eps_py_grip_config_size(void)
{
    return (uint32_t)sizeof(sat_grip_config_t);
}

/* eps-sim's --tire FILE and --vehicle FILE (eps_sim_toml.h): 0, or -1 with its one line in
 * msg (msg_len bytes, at least 1) */
int32_t eps_py_read_tire(const char *path, sat_params_t *tire, char *msg, uint32_t msg_len)
{
    return (int32_t)eps_sim_read_tire(path, tire, msg, (size_t)msg_len);
}

int32_t eps_py_read_vehicle(const char *path, sat_grip_config_t *cfg, char *msg, uint32_t msg_len)
{
    return (int32_t)eps_sim_read_vehicle(path, cfg, msg, (size_t)msg_len);
}

/* eps_loop_set_grip() on the simulation's own estimator (tire NULL: none from now on); its
 * result (0 = EPS_OK) */
int32_t eps_py_sim_set_grip(void *mem, const sat_params_t *tire, const sat_grip_config_t *cfg)
{
    sim_t *s = mem;
    return (int32_t)eps_loop_set_grip(&s->loop, (tire != NULL) ? &s->grip : NULL, tire, cfg);
}
