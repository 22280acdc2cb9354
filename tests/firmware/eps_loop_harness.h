/* The harness of the loop's cmocka suites (test_eps_loop.c, test_eps_loop_rules.c): one loop
 * on the fake port per test executable, frames pushed with the spec's E2E protection and
 * counters, the frames sent read back with their format and CRC checked. Included by one
 * translation unit each (its state is that unit's). */
#ifndef EPS_LOOP_HARNESS_H
#define EPS_LOOP_HARNESS_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "eps/eps_loop.h"
#include "eps_port_fake.h"
#include "eps_test_util.h"

static eps_fake_port_t fake;
static eps_port_t port;
static eps_loop_t loop;
static eps_config_t cfg;
static uint8_t cmd_counter;
static uint8_t pw_counter;

/* M_tmax = K_t C_theta theta_A / 3 of set 0 (12): 1.1 * 267 * 5 / 3 = 489.5 N·m */
#define VI3_MTMAX_MNM 489500

static inline void start(void)
{
    eps_fake_init(&fake, &port);
    assert_int_equal(eps_loop_init(&loop, &cfg, &port), EPS_OK);
    cmd_counter = 0;
    pw_counter = 0;
}

static inline int setup(void **state)
{
    (void)state;
    eps_loop_config_default(&cfg);
    start();
    return 0;
}

static inline void tick_at(uint32_t t_us)
{
    fake.now_us = t_us;
    eps_loop_tick(&loop);
}

static inline void push_cmd(uint8_t model, int16_t fl, int16_t fr, uint8_t set, uint8_t seq)
{
    uint8_t d[8];
    make_cmd(d, cmd_counter, model, fl, fr, set, seq);
    cmd_counter = (uint8_t)((cmd_counter + 1) % 15);
    assert_int_equal(eps_fake_push8(&fake, 0x110, d), EPS_FAKE_OK);
}

static inline void push_pw(uint8_t set, uint8_t id, uint8_t op, int32_t value)
{
    uint8_t d[8];
    make_pw(d, pw_counter, set, id, op, value);
    pw_counter = (uint8_t)((pw_counter + 1) % 15);
    assert_int_equal(eps_fake_push8(&fake, 0x120, d), EPS_FAKE_OK);
}

static inline uint32_t count_id(uint32_t id)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < fake.tx_count; i++) {
        n += (fake.tx[i].id == id) ? 1u : 0u;
    }
    return n;
}

/* the k-th sent frame of identifier id; checks the frame format and CRC of the spec */
static inline const uint8_t *sent(uint32_t id, uint32_t k)
{
    for (uint32_t i = 0; i < fake.tx_count; i++) {
        if (fake.tx[i].id == id) {
            if (k-- == 0) {
                assert_int_equal(fake.tx[i].flags, 0);
                assert_int_equal(fake.tx[i].dlc, 8);
                assert_int_equal(fake.tx[i].data[0], ref_crc((uint16_t)id, fake.tx[i].data));
                assert_true((fake.tx[i].data[1] & 0x0F) <= 14);
                return fake.tx[i].data;
            }
        }
    }
    fail_msg("frame 0x%x #%u not sent", (unsigned)id, (unsigned)k);
    return NULL;
}

#endif
