/*
 * eps_sim_key.h - eps-sim's key check of XCP's seed & key (docs/xcp.md, "Protection"): the key
 * of a seed is the first 16 bytes of HMAC-SHA-256(secret, resource byte || seed), computed
 * with OpenSSL's libcrypto (a dependency of eps-sim only, never of lib/ or the core).
 */
#ifndef EPS_SIM_KEY_H
#define EPS_SIM_KEY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define EPS_SIM_SECRET_MAX 4096u /**< the longest secret --xcp-secret reads, bytes */
#define EPS_SIM_KEY_BYTES 16u    /**< the key's length: HMAC-SHA-256 truncated */

/** The secret of --xcp-secret: the bytes of its file, one trailing newline dropped. */
typedef struct {
    uint8_t bytes[EPS_SIM_SECRET_MAX];
    size_t len; /**< 0: no secret (XCP stays locked) */
} eps_sim_secret_t;

/**
 * eps_config_t.xcp_key_check of eps-sim, ctx an eps_sim_secret_t with len >= 1: true when
 * key_len is EPS_SIM_KEY_BYTES and key equals the first 16 bytes of
 * HMAC-SHA-256(secret, resource || seed[0..EPS_XCP_SEED_BYTES-1]) (compared in constant
 * time); false otherwise, and when libcrypto fails.
 */
bool eps_sim_key_check(void *ctx, uint8_t resource, const uint8_t *seed, const uint8_t *key,
                       uint32_t key_len);

#endif /* EPS_SIM_KEY_H */
