/*
 * eps_test_util.h - helpers of the firmware tests, written from docs/protocol.md and not from
 * the code under test: a bit-by-bit CRC-8 of E2E Profile 1, frames built byte by byte.
 */
#ifndef EPS_TEST_UTIL_H
#define EPS_TEST_UTIL_H

#include <stdint.h>
#include <string.h>

/* CRC-8 SAE J1850, polynomial 0x1D, chained start 0x00, no final XOR, over
 * (id low, id high, data[1..7]) - the definition of the spec, bit by bit. */
static inline uint8_t ref_crc(uint16_t id, const uint8_t d[8])
{
    uint8_t buf[9];
    buf[0] = (uint8_t)(id & 0xFFu);
    buf[1] = (uint8_t)(id >> 8);
    memcpy(&buf[2], &d[1], 7);
    uint8_t c = 0;
    for (int i = 0; i < 9; i++) {
        c ^= buf[i];
        for (int b = 0; b < 8; b++) {
            c = (c & 0x80u) ? (uint8_t)(((unsigned)c << 1) ^ 0x1Du) : (uint8_t)((unsigned)c << 1);
        }
    }
    return c;
}

static inline void ref_protect(uint16_t id, uint8_t d[8])
{
    d[0] = ref_crc(id, d);
}

/* SAT_SLIP_CMD, byte by byte from the spec's table */
static inline void make_cmd(uint8_t d[8], uint8_t counter, uint8_t model, int16_t fl, int16_t fr,
                            uint8_t set, uint8_t seq)
{
    d[1] = (uint8_t)((counter & 0x0Fu) | (uint8_t)(model << 4));
    d[2] = (uint8_t)((uint16_t)fl & 0xFFu);
    d[3] = (uint8_t)((uint16_t)fl >> 8);
    d[4] = (uint8_t)((uint16_t)fr & 0xFFu);
    d[5] = (uint8_t)((uint16_t)fr >> 8);
    d[6] = set;
    d[7] = seq;
    ref_protect(0x110, d);
}

/* SAT_PARAM_WRITE */
static inline void make_pw(uint8_t d[8], uint8_t counter, uint8_t set, uint8_t param_id, uint8_t op,
                           int32_t value)
{
    uint32_t v = (uint32_t)value;
    d[1] = (uint8_t)((counter & 0x0Fu) | (uint8_t)(set << 4));
    d[2] = param_id;
    d[3] = op;
    d[4] = (uint8_t)(v & 0xFFu);
    d[5] = (uint8_t)((v >> 8) & 0xFFu);
    d[6] = (uint8_t)((v >> 16) & 0xFFu);
    d[7] = (uint8_t)(v >> 24);
    ref_protect(0x120, d);
}

static inline int16_t le16(const uint8_t *p)
{
    return (int16_t)(uint16_t)(p[0] | (p[1] << 8));
}

static inline int32_t le32(const uint8_t *p)
{
    return (int32_t)((uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
                     ((uint32_t)p[3] << 24));
}

#endif
