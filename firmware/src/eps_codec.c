/*
 * eps_codec.c - pack/unpack of the five frames of CAN protocol v1, little-endian.
 */
#include "eps/eps_codec.h"

static void put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static uint16_t get_u16(const uint8_t *p)
{
    return (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

/* two's complement without implementation-defined conversions */
static int16_t s16(uint16_t u)
{
    return (int16_t)((u < 0x8000u) ? (int32_t)u : ((int32_t)u - 65536));
}

static int32_t s32(uint32_t u)
{
    return (u < 0x80000000u) ? (int32_t)u : (int32_t)((int64_t)u - 4294967296LL);
}

static uint8_t nibbles(uint8_t lo, uint8_t hi)
{
    return (uint8_t)((lo & 0x0Fu) | (uint8_t)((hi & 0x0Fu) << 4));
}

void eps_pack_slip_cmd(const eps_slip_cmd_t *m, uint8_t data[8])
{
    data[0] = m->crc;
    data[1] = nibbles(m->counter, m->model);
    put_u16(&data[2], (uint16_t)m->slip_fl_mdeg);
    put_u16(&data[4], (uint16_t)m->slip_fr_mdeg);
    data[6] = m->param_set;
    data[7] = m->seq;
}

void eps_unpack_slip_cmd(const uint8_t data[8], eps_slip_cmd_t *m)
{
    m->crc = data[0];
    m->counter = (uint8_t)(data[1] & 0x0Fu);
    m->model = (uint8_t)(data[1] >> 4);
    m->slip_fl_mdeg = s16(get_u16(&data[2]));
    m->slip_fr_mdeg = s16(get_u16(&data[4]));
    m->param_set = data[6];
    m->seq = data[7];
}

void eps_pack_torque(const eps_torque_t *m, uint8_t data[8])
{
    data[0] = m->crc;
    data[1] = (uint8_t)((m->counter & 0x0Fu) | (uint8_t)((m->range_fl & 1u) << 4) |
                        (uint8_t)((m->range_fr & 1u) << 5) | (uint8_t)((m->degraded & 1u) << 6) |
                        (uint8_t)((m->reserved & 1u) << 7));
    put_u16(&data[2], (uint16_t)m->torque_fl_dNm);
    put_u16(&data[4], (uint16_t)m->torque_fr_dNm);
    data[6] = m->seq;
    data[7] = m->result;
}

void eps_unpack_torque(const uint8_t data[8], eps_torque_t *m)
{
    m->crc = data[0];
    m->counter = (uint8_t)(data[1] & 0x0Fu);
    m->range_fl = (uint8_t)((data[1] >> 4) & 1u);
    m->range_fr = (uint8_t)((data[1] >> 5) & 1u);
    m->degraded = (uint8_t)((data[1] >> 6) & 1u);
    m->reserved = (uint8_t)((data[1] >> 7) & 1u);
    m->torque_fl_dNm = s16(get_u16(&data[2]));
    m->torque_fr_dNm = s16(get_u16(&data[4]));
    m->seq = data[6];
    m->result = data[7];
}

void eps_pack_status(const eps_status_t *m, uint8_t data[8])
{
    data[0] = m->crc;
    data[1] = nibbles(m->counter, m->state);
    put_u16(&data[2], m->max_exec_us);
    data[4] = m->overruns;
    data[5] = m->e2e_errors;
    data[6] = m->overload_drops;
    data[7] = m->protocol_version;
}

void eps_unpack_status(const uint8_t data[8], eps_status_t *m)
{
    m->crc = data[0];
    m->counter = (uint8_t)(data[1] & 0x0Fu);
    m->state = (uint8_t)(data[1] >> 4);
    m->max_exec_us = get_u16(&data[2]);
    m->overruns = data[4];
    m->e2e_errors = data[5];
    m->overload_drops = data[6];
    m->protocol_version = data[7];
}

void eps_pack_param_write(const eps_param_write_t *m, uint8_t data[8])
{
    data[0] = m->crc;
    data[1] = nibbles(m->counter, m->param_set);
    data[2] = m->param_id;
    data[3] = m->op;
    put_u32(&data[4], (uint32_t)m->value);
}

void eps_unpack_param_write(const uint8_t data[8], eps_param_write_t *m)
{
    m->crc = data[0];
    m->counter = (uint8_t)(data[1] & 0x0Fu);
    m->param_set = (uint8_t)(data[1] >> 4);
    m->param_id = data[2];
    m->op = data[3];
    m->value = s32(get_u32(&data[4]));
}

void eps_pack_param_ack(const eps_param_ack_t *m, uint8_t data[8])
{
    data[0] = m->crc;
    data[1] = nibbles(m->counter, m->param_set);
    data[2] = m->param_id;
    data[3] = m->result;
    put_u32(&data[4], (uint32_t)m->value);
}

void eps_unpack_param_ack(const uint8_t data[8], eps_param_ack_t *m)
{
    m->crc = data[0];
    m->counter = (uint8_t)(data[1] & 0x0Fu);
    m->param_set = (uint8_t)(data[1] >> 4);
    m->param_id = data[2];
    m->result = data[3];
    m->value = s32(get_u32(&data[4]));
}

int16_t eps_torque_trunc_mNm_to_dNm(int32_t trunc_mNm)
{
    /* magnitude in uint32 (|INT32_MIN| = 2^31 fits); mag + 50 cannot overflow */
    const uint32_t mag = (trunc_mNm < 0) ? (0u - (uint32_t)trunc_mNm) : (uint32_t)trunc_mNm;
    uint32_t q = (mag + 50u) / 100u;
    q = (q > (uint32_t)INT16_MAX) ? (uint32_t)INT16_MAX : q; /* symmetric: never -32768 */
    return (int16_t)((trunc_mNm < 0) ? -(int32_t)q : (int32_t)q);
}
