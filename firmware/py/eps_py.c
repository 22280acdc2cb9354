/*
 * eps_py.c - flat entry points of the firmware core for Python (ctypes), host only:
 * E2E Profile 1, the codec of the five frames with the signals in DBC order, and a loop on
 * the fake port that a test drives frame by frame. Built as build/<preset>/firmware/
 * libeps_py.so; the binding is tests/python/eps_ctypes.py.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "eps/eps_codec.h"
#include "eps/eps_e2e.h"
#include "eps/eps_loop.h"
#include "eps_port_fake.h"

void eps_py_protect(uint8_t *data, uint32_t data_id);
int32_t eps_py_crc_ok(const uint8_t *data, uint32_t data_id);
int32_t eps_py_pack(uint32_t id, const int64_t *sig, uint8_t *data);
int32_t eps_py_unpack(uint32_t id, const uint8_t *data, int64_t *sig);
int32_t eps_py_trunc_mNm_to_dNm(int32_t trunc_mNm);
uint32_t eps_py_sim_size(void);
int32_t eps_py_sim_init(void *mem, uint32_t period_us, uint32_t timeout_us, uint32_t max_per_tick,
                        uint32_t ramp_Nm_per_s);
int32_t eps_py_sim_push(void *mem, uint32_t id, uint32_t flags, uint32_t dlc, const uint8_t *data);
void eps_py_sim_set_time(void *mem, uint32_t now_us);
void eps_py_sim_tick(void *mem);
uint32_t eps_py_sim_tx_count(const void *mem);
int32_t eps_py_sim_tx_get(const void *mem, uint32_t i, uint32_t *id, uint8_t *data);
void eps_py_sim_clear_tx(void *mem);
int32_t eps_py_sim_state(const void *mem);
void eps_py_sim_torque(const void *mem, int32_t *fl_mNm, int32_t *fr_mNm);

void eps_py_protect(uint8_t *data, uint32_t data_id)
{
    eps_e2e_p01_protect(data, (uint16_t)data_id);
}

int32_t eps_py_crc_ok(const uint8_t *data, uint32_t data_id)
{
    return eps_e2e_p01_crc_ok((uint16_t)data_id, data);
}

/* Signals in the order of the DBC: values as the C fields hold them. */
int32_t eps_py_pack(uint32_t id, const int64_t *s, uint8_t *data)
{
    switch (id) {
    case EPS_ID_SLIP_CMD: {
        eps_slip_cmd_t m = {(uint8_t)s[0], (uint8_t)s[1], (uint8_t)s[2], (int16_t)s[3],
                            (int16_t)s[4], (uint8_t)s[5], (uint8_t)s[6]};
        eps_pack_slip_cmd(&m, data);
        return 0;
    }
    case EPS_ID_TORQUE: {
        eps_torque_t m = {(uint8_t)s[0], (uint8_t)s[1], (uint8_t)s[2], (uint8_t)s[3],
                          (uint8_t)s[4], (uint8_t)s[5], (int16_t)s[6], (int16_t)s[7],
                          (uint8_t)s[8], (uint8_t)s[9]};
        eps_pack_torque(&m, data);
        return 0;
    }
    case EPS_ID_STATUS: {
        eps_status_t m = {(uint8_t)s[0], (uint8_t)s[1], (uint8_t)s[2], (uint16_t)s[3],
                          (uint8_t)s[4], (uint8_t)s[5], (uint8_t)s[6], (uint8_t)s[7]};
        eps_pack_status(&m, data);
        return 0;
    }
    case EPS_ID_PARAM_WRITE: {
        eps_param_write_t m = {(uint8_t)s[0], (uint8_t)s[1], (uint8_t)s[2], (uint8_t)s[3],
                               (uint8_t)s[4], (int32_t)s[5]};
        eps_pack_param_write(&m, data);
        return 0;
    }
    case EPS_ID_PARAM_ACK: {
        eps_param_ack_t m = {(uint8_t)s[0], (uint8_t)s[1], (uint8_t)s[2], (uint8_t)s[3],
                             (uint8_t)s[4], (int32_t)s[5]};
        eps_pack_param_ack(&m, data);
        return 0;
    }
    default:
        return -1;
    }
}

int32_t eps_py_unpack(uint32_t id, const uint8_t *data, int64_t *s)
{
    switch (id) {
    case EPS_ID_SLIP_CMD: {
        eps_slip_cmd_t m;
        eps_unpack_slip_cmd(data, &m);
        s[0] = m.crc; s[1] = m.counter; s[2] = m.model; s[3] = m.slip_fl_mdeg;
        s[4] = m.slip_fr_mdeg; s[5] = m.param_set; s[6] = m.seq;
        return 7;
    }
    case EPS_ID_TORQUE: {
        eps_torque_t m;
        eps_unpack_torque(data, &m);
        s[0] = m.crc; s[1] = m.counter; s[2] = m.range_fl; s[3] = m.range_fr;
        s[4] = m.degraded; s[5] = m.reserved; s[6] = m.torque_fl_dNm; s[7] = m.torque_fr_dNm;
        s[8] = m.seq; s[9] = m.result;
        return 10;
    }
    case EPS_ID_STATUS: {
        eps_status_t m;
        eps_unpack_status(data, &m);
        s[0] = m.crc; s[1] = m.counter; s[2] = m.state; s[3] = m.max_exec_us;
        s[4] = m.overruns; s[5] = m.e2e_errors; s[6] = m.overload_drops;
        s[7] = m.protocol_version;
        return 8;
    }
    case EPS_ID_PARAM_WRITE: {
        eps_param_write_t m;
        eps_unpack_param_write(data, &m);
        s[0] = m.crc; s[1] = m.counter; s[2] = m.param_set; s[3] = m.param_id; s[4] = m.op;
        s[5] = m.value;
        return 6;
    }
    case EPS_ID_PARAM_ACK: {
        eps_param_ack_t m;
        eps_unpack_param_ack(data, &m);
        s[0] = m.crc; s[1] = m.counter; s[2] = m.param_set; s[3] = m.param_id;
        s[4] = m.result; s[5] = m.value;
        return 6;
    }
    default:
        return -1;
    }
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
} sim_t;

uint32_t eps_py_sim_size(void)
{
    return (uint32_t)sizeof(sim_t);
}

int32_t eps_py_sim_init(void *mem, uint32_t period_us, uint32_t timeout_us, uint32_t max_per_tick,
                        uint32_t ramp_Nm_per_s)
{
    sim_t *s = mem;
    memset(s, 0, sizeof *s);
    eps_fake_init(&s->fake, &s->port);
    eps_config_t cfg;
    eps_config_default(&cfg);
    cfg.period_us = period_us;
    cfg.timeout_us = timeout_us;
    cfg.max_per_tick = (uint16_t)max_per_tick;
    cfg.ramp_Nm_per_s = ramp_Nm_per_s;
    return (int32_t)eps_init(&s->loop, &cfg, &s->port);
}

int32_t eps_py_sim_push(void *mem, uint32_t id, uint32_t flags, uint32_t dlc, const uint8_t *data)
{
    sim_t *s = mem;
    eps_can_frame_t f;
    f.id = id;
    f.flags = (uint8_t)flags;
    f.dlc = (uint8_t)dlc;
    memcpy(f.data, data, sizeof f.data);
    return eps_fake_push(&s->fake, &f);
}

void eps_py_sim_set_time(void *mem, uint32_t now_us)
{
    ((sim_t *)mem)->fake.now_us = now_us;
}

void eps_py_sim_tick(void *mem)
{
    eps_tick(&((sim_t *)mem)->loop);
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
