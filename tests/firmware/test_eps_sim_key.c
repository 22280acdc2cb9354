/* Unit tests of eps-sim's key check (firmware/port/linux/eps_sim_key.c, OpenSSL's libcrypto):
 * the first 16 bytes of HMAC-SHA-256(secret, resource byte || seed). The expected keys were
 * computed with Python's hmac and hashlib (the same function sat-host's --xcp-secret uses):
 *   hmac.new(b"s3cret", bytes([r]) + bytes(range(1, 17)), hashlib.sha256).digest()[:16] */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps_sim_key.h"

static const uint8_t seed[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
static const uint8_t key_cal[16] = {0xB1, 0xF7, 0x23, 0x60, 0x31, 0x28, 0x0A, 0xCF,
                                    0xF1, 0xF2, 0xD6, 0x93, 0x64, 0xAC, 0x7D, 0xD4};
static const uint8_t key_daq[16] = {0xB6, 0x89, 0xB9, 0x33, 0xC7, 0x93, 0xA2, 0x3F,
                                    0x8A, 0x31, 0x62, 0xD1, 0x81, 0xBC, 0x6D, 0x3B};

static eps_sim_secret_t secret;

static void test_the_hmac_key(void **state)
{
    (void)state;
    memset(&secret, 0, sizeof secret);
    memcpy(secret.bytes, "s3cret", 6u);
    secret.len = 6u;
    assert_true(eps_sim_key_check(&secret, 0x01u, seed, key_cal, 16u));
    assert_true(eps_sim_key_check(&secret, 0x04u, seed, key_daq, 16u));
    /* the resource byte is part of the message */
    assert_false(eps_sim_key_check(&secret, 0x04u, seed, key_cal, 16u));
    /* every bit of the key counts */
    for (uint32_t i = 0u; i < 128u; i++) {
        uint8_t k[16];
        memcpy(k, key_cal, sizeof k);
        k[i / 8u] ^= (uint8_t)(1u << (i % 8u));
        assert_false(eps_sim_key_check(&secret, 0x01u, seed, k, 16u));
    }
    /* another seed, another secret, another length: not the key */
    uint8_t other[16];
    memcpy(other, seed, sizeof other);
    other[15] = 0u;
    assert_false(eps_sim_key_check(&secret, 0x01u, other, key_cal, 16u));
    assert_false(eps_sim_key_check(&secret, 0x01u, seed, key_cal, 15u));
    uint8_t longer[17];
    memcpy(longer, key_cal, 16u);
    longer[16] = 0u;
    assert_false(eps_sim_key_check(&secret, 0x01u, seed, longer, 17u));
    secret.len = 5u; /* "s3cre" */
    assert_false(eps_sim_key_check(&secret, 0x01u, seed, key_cal, 16u));
    secret.len = 0u; /* no secret: nothing unlocks */
    assert_false(eps_sim_key_check(&secret, 0x01u, seed, key_cal, 16u));
    assert_false(eps_sim_key_check(NULL, 0x01u, seed, key_cal, 16u));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_hmac_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
