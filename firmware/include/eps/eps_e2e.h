/*
 * eps_e2e.h - AUTOSAR E2E Profile 1 as CAN protocol v1 uses it (docs/protocol.md, "End-to-end
 * protection"): Data ID mode BOTH with Data ID = the 11-bit identifier, CRC in byte 0,
 * alive counter in bits 0..3 of byte 1, frames of exactly 8 bytes.
 *
 * CRC: CRC-8 SAE J1850 (polynomial 0x1D) chained over Data ID low byte, Data ID high byte,
 * bytes 1..7; with Profile 1's chaining the effective start value and final XOR are 0x00.
 * Test vector: eight zero bytes, Data ID 0x123: 0xCC at counter 0, 0x91 at counter 1.
 * Agrees with autosar-e2e's e2e_p01_protect / e2e_p01_check (tests/python/spec/test_e2e.py).
 */
#ifndef EPS_E2E_H
#define EPS_E2E_H

#include <stdint.h>

#include "eps/eps_result.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EPS_E2E_COUNTER_MAX 14u /**< counters run 0..14; 15 is never sent */
#define EPS_E2E_MAX_DELTA 3u    /**< largest accepted counter step */

/** CRC-8 SAE J1850 of Profile 1 over (data_id low, data_id high, data[1..7]). */
uint8_t eps_e2e_p01_crc(uint16_t data_id, const uint8_t data[8]);

/** Writes byte 0 of data with the CRC of bytes 1..7 (the counter is not changed). */
void eps_e2e_p01_protect(uint8_t data[8], uint16_t data_id);

/**
 * Checks the CRC only (the counter is not looked at; eps_e2e_rx_check applies the whole rule).
 * @retval EPS_OK       byte 0 is the CRC of the rest
 * @retval EPS_ERR_CRC  it is not
 */
eps_result_t eps_e2e_p01_crc_check(uint16_t data_id, const uint8_t data[8]);

/** The counter following c: c + 1, wrapping from 14 to 0 (any c >= 14 gives 0). */
uint8_t eps_e2e_next_counter(uint8_t c);

/** Receiver state of one identifier; zero-filled = nothing received since start. */
typedef struct {
    uint8_t last_counter; /**< last accepted (or resynchronised) counter */
    uint8_t synced;       /**< 0 until the first frame with a good CRC and counter */
} eps_e2e_rx_t;

/** Outcome of eps_e2e_rx_check(), one per receiver rule of the protocol. */
typedef enum {
    EPS_E2E_OK_FIRST = 0,   /**< first good frame after start: accepted */
    EPS_E2E_OK = 1,         /**< delta 1: accepted */
    EPS_E2E_OK_LOST = 2,    /**< delta 2..3: accepted, delta - 1 frames were lost */
    EPS_E2E_REPEATED = 3,   /**< delta 0: dropped */
    EPS_E2E_WRONG_SEQ = 4,  /**< delta > 3: dropped, receiver resynchronised on this counter */
    EPS_E2E_BAD_CRC = 5,    /**< CRC wrong: dropped, state unchanged */
    EPS_E2E_BAD_COUNTER = 6 /**< counter 15: dropped, state unchanged */
} eps_e2e_result_t;

/** 1 for the accepted outcomes (EPS_E2E_OK_FIRST, EPS_E2E_OK, EPS_E2E_OK_LOST). */
#define EPS_E2E_ACCEPTED(r) ((r) <= EPS_E2E_OK_LOST)

/**
 * Applies the receiver rule of the protocol to one 8-byte frame of identifier data_id:
 * CRC, then counter 15, then delta = (counter - last) mod 15. Accepted frames and sequence
 * errors update st (the counter becomes the last one); the other outcomes leave it as it was.
 * @param[out] lost  if not NULL: frames lost before this one (delta - 1 for EPS_E2E_OK_LOST,
 *                   else 0)
 */
eps_e2e_result_t eps_e2e_rx_check(eps_e2e_rx_t *st, uint16_t data_id, const uint8_t data[8],
                                  uint8_t *lost);

#ifdef __cplusplus
}
#endif

#endif /* EPS_E2E_H */
