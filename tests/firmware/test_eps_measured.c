/* Model 3 through the loop: a measured-data table attached per slot by eps_config_t.measured
 * (as eps-sim --attach-measured does), and a malformed table refused by eps_loop_init. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_loop.h"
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_attached_table_gives_model3),
        cmocka_unit_test(test_malformed_table_is_a_config_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
