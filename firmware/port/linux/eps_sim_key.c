/*
 * eps_sim_key.c - eps-sim's HMAC-SHA-256 key check (eps_sim_key.h), on OpenSSL's libcrypto.
 */
#include "eps_sim_key.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include "eps/eps_loop.h"

/* HMAC() writes the digest of SHA-256, 32 bytes; the room of libcrypto's EVP_MAX_MD_SIZE (64,
 * the largest digest it has) */
#define EPS_SIM_MAC_MAX 64u

bool eps_sim_key_check(void *ctx, uint8_t resource, const uint8_t *seed, const uint8_t *key,
                       uint32_t key_len)
{
    const eps_sim_secret_t *s = ctx;
    if ((s == NULL) || (s->len == 0u) || (key_len != EPS_SIM_KEY_BYTES)) {
        return false;
    }
    uint8_t msg[1u + EPS_XCP_SEED_BYTES];
    msg[0] = resource;
    for (uint32_t i = 0u; i < EPS_XCP_SEED_BYTES; i++) {
        msg[1u + i] = seed[i];
    }
    uint8_t mac[EPS_SIM_MAC_MAX];
    unsigned int mac_len = 0u;
    if ((HMAC(EVP_sha256(), s->bytes, (int)s->len, msg, sizeof msg, mac, &mac_len) == NULL) ||
        (mac_len < EPS_SIM_KEY_BYTES)) {
        return false;
    }
    return CRYPTO_memcmp(mac, key, EPS_SIM_KEY_BYTES) == 0;
}
