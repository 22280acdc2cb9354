/* Unit tests of eps_e2e.c: the CRC of Profile 1, protect/check, counters, receiver rule. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_e2e.h"
#include "eps_test_util.h"

static uint32_t rng = 12345u;
static uint8_t rnd8(void)
{
    rng = rng * 1103515245u + 12345u;
    return (uint8_t)(rng >> 16);
}

static void test_spec_vector(void **state)
{
    (void)state;
    uint8_t d[8] = {0};
    assert_int_equal(eps_e2e_p01_crc(0x123, d), 0xCC);
    d[1] = 1;
    assert_int_equal(eps_e2e_p01_crc(0x123, d), 0x91);
    /* and the reference agrees with the spec vector too (the reference is what we trust) */
    memset(d, 0, sizeof d);
    assert_int_equal(ref_crc(0x123, d), 0xCC);
    d[1] = 1;
    assert_int_equal(ref_crc(0x123, d), 0x91);
}

static void test_crc_matches_bitwise_definition(void **state)
{
    (void)state;
    /* every byte value at every position and in both Data ID bytes, and random frames */
    for (int pos = 1; pos < 8; pos++) {
        for (int v = 0; v < 256; v++) {
            uint8_t d[8] = {0};
            d[pos] = (uint8_t)v;
            assert_int_equal(eps_e2e_p01_crc(0x110, d), ref_crc(0x110, d));
        }
    }
    for (uint32_t id = 0; id <= 0xFFFFu; id += 0x101u) {
        uint8_t d[8] = {0, 0x5A, 1, 2, 3, 4, 5, 6};
        assert_int_equal(eps_e2e_p01_crc((uint16_t)id, d), ref_crc((uint16_t)id, d));
    }
    for (int i = 0; i < 20000; i++) {
        uint8_t d[8];
        for (int k = 0; k < 8; k++) {
            d[k] = rnd8();
        }
        uint16_t id = (uint16_t)((rnd8() << 8 | rnd8()) & 0x7FF);
        assert_int_equal(eps_e2e_p01_crc(id, d), ref_crc(id, d));
    }
}

static void test_protect_and_check(void **state)
{
    (void)state;
    uint8_t d[8] = {0x00, 0x37, 0x10, 0x20, 0x30, 0x40, 0x50, 0x60};
    eps_e2e_p01_protect(d, 0x111);
    assert_int_equal(d[0], ref_crc(0x111, d));
    assert_int_equal(d[1], 0x37); /* protect does not touch the counter */
    assert_int_equal(eps_e2e_p01_crc_check(0x111, d), EPS_OK);
    assert_int_equal(EPS_OK, 0); /* the results' convention: 0 = success */
    assert_int_equal(eps_e2e_p01_crc_check(0x112, d), EPS_ERR_CRC); /* another Data ID */
    for (int byte = 0; byte < 8; byte++) { /* every single-bit error is caught */
        for (int bit = 0; bit < 8; bit++) {
            uint8_t e[8];
            memcpy(e, d, 8);
            e[byte] ^= (uint8_t)(1u << bit);
            assert_int_equal(eps_e2e_p01_crc_check(0x111, e), EPS_ERR_CRC);
        }
    }
}

static void test_next_counter(void **state)
{
    (void)state;
    for (uint8_t c = 0; c < 14; c++) {
        assert_int_equal(eps_e2e_next_counter(c), c + 1);
    }
    assert_int_equal(eps_e2e_next_counter(14), 0);
    assert_int_equal(eps_e2e_next_counter(15), 0);
}

static uint8_t frame_with_counter(uint8_t d[8], uint8_t c)
{
    memset(d, 0, 8);
    d[1] = (uint8_t)(c | 0x30u); /* upper nibble is payload */
    d[5] = 0x99;
    ref_protect(0x110, d);
    return c;
}

static eps_e2e_result_t rx(eps_e2e_rx_t *st, uint8_t c, uint8_t *lost)
{
    uint8_t d[8];
    frame_with_counter(d, c);
    return eps_e2e_rx_check(st, 0x110, d, lost);
}

static void test_first_frame_any_counter(void **state)
{
    (void)state;
    for (uint8_t c = 0; c <= 14; c++) {
        eps_e2e_rx_t st = {0, 0};
        assert_int_equal(rx(&st, c, NULL), EPS_E2E_OK_FIRST);
        assert_int_equal(st.last_counter, c);
    }
}

static void test_first_frame_counter15_or_bad_crc_does_not_sync(void **state)
{
    (void)state;
    eps_e2e_rx_t st = {0, 0};
    assert_int_equal(rx(&st, 15, NULL), EPS_E2E_BAD_COUNTER);
    assert_int_equal(st.synced, 0);
    uint8_t d[8];
    frame_with_counter(d, 3);
    d[0] ^= 1;
    assert_int_equal(eps_e2e_rx_check(&st, 0x110, d, NULL), EPS_E2E_BAD_CRC);
    assert_int_equal(st.synced, 0);
    assert_int_equal(rx(&st, 9, NULL), EPS_E2E_OK_FIRST);
}

/* every (last, counter) pair against the rule written in the spec */
static void test_receiver_rule_exhaustive(void **state)
{
    (void)state;
    for (int last = 0; last <= 14; last++) {
        for (int c = 0; c <= 15; c++) {
            eps_e2e_rx_t st = {0, 0};
            assert_int_equal(rx(&st, (uint8_t)last, NULL), EPS_E2E_OK_FIRST);
            uint8_t lost = 99;
            eps_e2e_result_t r = rx(&st, (uint8_t)c, &lost);
            if (c == 15) {
                assert_int_equal(r, EPS_E2E_BAD_COUNTER);
                assert_int_equal(st.last_counter, last);
                continue;
            }
            int delta = ((c - last) % 15 + 15) % 15;
            if (delta == 0) {
                assert_int_equal(r, EPS_E2E_REPEATED);
                assert_int_equal(st.last_counter, last);
            } else if (delta == 1) {
                assert_int_equal(r, EPS_E2E_OK);
                assert_int_equal(lost, 0);
                assert_int_equal(st.last_counter, c);
            } else if (delta <= 3) {
                assert_int_equal(r, EPS_E2E_OK_LOST);
                assert_int_equal(lost, delta - 1);
                assert_int_equal(st.last_counter, c);
            } else {
                assert_int_equal(r, EPS_E2E_WRONG_SEQ);
                assert_int_equal(st.last_counter, c); /* resynchronised on it */
            }
            assert_true(EPS_E2E_ACCEPTED(r) == (delta >= 1 && delta <= 3));
        }
    }
}

static void test_resync_then_accept(void **state)
{
    (void)state;
    eps_e2e_rx_t st = {0, 0};
    assert_int_equal(rx(&st, 0, NULL), EPS_E2E_OK_FIRST);
    assert_int_equal(rx(&st, 7, NULL), EPS_E2E_WRONG_SEQ);
    assert_int_equal(rx(&st, 7, NULL), EPS_E2E_REPEATED); /* repeat of the resync frame */
    assert_int_equal(rx(&st, 8, NULL), EPS_E2E_OK);
}

static void test_wrap_14_to_0(void **state)
{
    (void)state;
    eps_e2e_rx_t st = {0, 0};
    assert_int_equal(rx(&st, 13, NULL), EPS_E2E_OK_FIRST);
    assert_int_equal(rx(&st, 14, NULL), EPS_E2E_OK);
    assert_int_equal(rx(&st, 0, NULL), EPS_E2E_OK); /* (0 - 14) mod 15 = 1 */
    uint8_t lost = 0;
    assert_int_equal(rx(&st, 3, &lost), EPS_E2E_OK_LOST);
    assert_int_equal(lost, 2);
    /* a full cycle of sends is all delta 1 */
    uint8_t c = 3;
    for (int i = 0; i < 40; i++) {
        c = eps_e2e_next_counter(c);
        assert_int_equal(rx(&st, c, NULL), EPS_E2E_OK);
    }
}

static void test_bad_crc_leaves_state(void **state)
{
    (void)state;
    eps_e2e_rx_t st = {0, 0};
    assert_int_equal(rx(&st, 4, NULL), EPS_E2E_OK_FIRST);
    uint8_t d[8];
    frame_with_counter(d, 5);
    d[7] ^= 0x80;
    assert_int_equal(eps_e2e_rx_check(&st, 0x110, d, NULL), EPS_E2E_BAD_CRC);
    /* right CRC, wrong Data ID */
    frame_with_counter(d, 5);
    assert_int_equal(eps_e2e_rx_check(&st, 0x120, d, NULL), EPS_E2E_BAD_CRC);
    assert_int_equal(st.last_counter, 4);
    assert_int_equal(rx(&st, 5, NULL), EPS_E2E_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spec_vector),
        cmocka_unit_test(test_crc_matches_bitwise_definition),
        cmocka_unit_test(test_protect_and_check),
        cmocka_unit_test(test_next_counter),
        cmocka_unit_test(test_first_frame_any_counter),
        cmocka_unit_test(test_first_frame_counter15_or_bad_crc_does_not_sync),
        cmocka_unit_test(test_receiver_rule_exhaustive),
        cmocka_unit_test(test_resync_then_accept),
        cmocka_unit_test(test_wrap_14_to_0),
        cmocka_unit_test(test_bad_crc_leaves_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
