/* Model 3 through the loop: a measured-data table attached per slot by eps_config_t.measured
 * (as eps-sim --attach-measured does), and a malformed table, or one whose slopes contradict
 * its points, refused by eps_loop_init and eps_params_attach. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_loop.h"
#include "eps/eps_params.h"
#include "eps_port_fake.h"
#include "eps_test_util.h"
#include "sat/sat_lut.h"

static eps_fake_port_t fake;
static eps_port_t port;
static eps_loop_t loop;
static uint8_t cc, pc;

static void cmd(uint8_t model, int16_t slip, uint8_t set)
{
    uint8_t d[8];
    make_cmd(d, cc, model, slip, (int16_t)-slip, set, cc);
    cc = (uint8_t)((cc + 1) % 15);
    eps_fake_push8(&fake, 0x110, d);
}

static void pw(uint8_t set, uint8_t id, uint8_t op, int32_t v)
{
    uint8_t d[8];
    make_pw(d, pc, set, id, op, v);
    pc = (uint8_t)((pc + 1) % 15);
    eps_fake_push8(&fake, 0x120, d);
}

static const uint8_t *torque(uint32_t k)
{
    for (uint32_t i = 0; i < fake.tx_count; i++) {
        if (fake.tx[i].id == 0x111 && k-- == 0) {
            return fake.tx[i].data;
        }
    }
    fail();
    return NULL;
}

static void test_attached_table_gives_model3(void **state)
{
    (void)state;
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    cfg.measured[0] = &sat_lut_measured_example;
    cfg.measured[5] = &sat_lut_measured_example;
    eps_fake_init(&fake, &port);
    assert_int_equal(eps_loop_init(&loop, &cfg, &port), EPS_OK);
    cmd(3, 5000, 0); /* attached: OK, odd */
    cmd(3, 5000, 1); /* not attached: 3 */
    cmd(3, 5000, 5); /* attached but the slot is empty: 2 */
    fake.now_us = 0;
    eps_loop_tick(&loop);
    const uint8_t *t = torque(0);
    assert_int_equal(t[7], 0);
    assert_int_equal(t[1] & 0x40, 0);
    assert_true(le16(&t[2]) > 0);
    assert_int_equal(le16(&t[4]), -le16(&t[2]));
    assert_int_equal(torque(1)[7], 3);
    assert_int_equal(torque(2)[7], 2);
    /* commit a set into slot 5: the table stays attached to the slot */
    const int32_t vi3[8] = {0, 267000, 5000, 13000, 11000, 2250, 7000, 27000};
    for (uint8_t id = 1; id <= 7; id++) {
        pw(5, id, 0, vi3[id]);
    }
    pw(5, 0, 2, 0);
    fake.tx_count = 0;
    fake.now_us = 1000;
    eps_loop_tick(&loop);
    cmd(3, 5000, 5);
    fake.tx_count = 0;
    fake.now_us = 2000;
    eps_loop_tick(&loop);
    assert_int_equal(torque(0)[7], 0);
}

static void test_malformed_table_is_a_config_error(void **state)
{
    (void)state;
    static const struct sat_lut bad; /* zero-filled: no values, n = 0 */
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    cfg.measured[3] = &bad;
    eps_fake_init(&fake, &port);
    assert_int_equal(eps_loop_init(&loop, &cfg, &port), EPS_ERR_CONFIG);
}

/* A table whose stored slope contradicts its points (every y = 0, slope[0] = INT32_MAX: the
 * value at x = 99 would be INT32_MAX mN·m) is refused by eps_loop_init in cfg.measured, and
 * by eps_params_attach, which keeps the slot's table; the same table with its slopes of 0 is
 * accepted by both. */
static void test_contradicting_slope_is_a_config_error(void **state)
{
    (void)state;
    static const int32_t y[3] = {0, 0, 0};
    static const uint32_t x[3] = {0u, 100u, 200u};
    static const int32_t bad_slope[2] = {INT32_MAX, 0};
    static const int32_t flat_slope[2] = {0, 0};
    const sat_lut_t bad = {.kind = SAT_LUT_NONUNIFORM,
                           .quantity = SAT_LUT_QTY_SLIP_TORQUE,
                           .slope_shift = 1u,
                           .n = 3u,
                           .x_end = 200u,
                           .y = y,
                           .x = x,
                           .slope = bad_slope};
    sat_lut_t flat = bad;
    flat.slope = flat_slope;
    assert_int_equal(sat_lut_at(&bad, 99u), INT32_MAX);
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    cfg.measured[3] = &bad;
    eps_fake_init(&fake, &port);
    assert_int_equal(eps_loop_init(&loop, &cfg, &port), EPS_ERR_CONFIG);
    cfg.measured[3] = &flat;
    assert_int_equal(eps_loop_init(&loop, &cfg, &port), EPS_OK);

    static eps_params_t ps; /* large: not on the stack of a target */
    assert_int_equal(eps_params_init(&ps, NULL), EPS_OK);
    assert_int_equal(eps_params_attach(&ps, 0u, &bad), EPS_ERR_CONFIG);
    assert_null(eps_params_table(&ps, 0u));
    assert_int_equal(eps_params_attach(&ps, 0u, &flat), EPS_OK);
    assert_ptr_equal(eps_params_table(&ps, 0u), &flat);
    assert_int_equal(eps_params_attach(&ps, 0u, &bad), EPS_ERR_CONFIG);
    assert_ptr_equal(eps_params_table(&ps, 0u), &flat); /* nothing changed */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_attached_table_gives_model3),
        cmocka_unit_test(test_malformed_table_is_a_config_error),
        cmocka_unit_test(test_contradicting_slope_is_a_config_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
