/*
 * eps_port_fake.h - a port in RAM for host tests, the fuzzer, the benchmark and the Python
 * bindings: a receive queue the test fills, a transmit log the test reads, a clock the test
 * sets, and knobs to inject receive errors and transmit refusals. Not for targets.
 */
#ifndef EPS_PORT_FAKE_H
#define EPS_PORT_FAKE_H

#include <stdint.h>

#include "eps/eps_port.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EPS_FAKE_QUEUE 512u
#define EPS_FAKE_RANDOM_START 1u /**< random_state after eps_fake_init */

typedef struct {
    eps_can_frame_t rx[EPS_FAKE_QUEUE]; /**< ring: rx_head is the oldest */
    uint8_t rx_kind[EPS_FAKE_QUEUE];    /**< per entry: EPS_PORT_RX_FRAME, or the event rx
                                             returns in its place (eps_fake_push_event) */
    uint32_t rx_head;
    uint32_t rx_count;
    eps_can_frame_t tx[EPS_FAKE_QUEUE]; /**< frames sent, in order, since eps_fake_clear_tx */
    uint32_t tx_count;
    uint32_t now_us;              /**< the clock */
    uint32_t advance_per_read_us; /**< added to now_us after every now_us() call */
    uint32_t rx_errors_pending;   /**< so many rx calls return EPS_PORT_RX_ERROR first */
    eps_port_tx_t tx_result;      /**< EPS_PORT_TX_OK, or the refusal every tx returns */
    uint32_t tx_refused;          /**< tx calls refused by tx_result or a full log */
    /** if not NULL, called with every frame tx logs (e.g. a host that answers at once by
     *  pushing a frame into the receive queue) */
    void (*on_tx)(void *user, const eps_can_frame_t *frame);
    void *on_tx_user;
    /** so many tx calls are refused next (before tx_result is looked at), each with
     *  tx_refuse_next_result and counted in tx_refused: a transmit queue that is full, or a
     *  controller that is bus-off, for a few frames only */
    uint32_t tx_refuse_next;
    eps_port_tx_t tx_refuse_next_result; /**< EPS_PORT_TX_FULL or _ERROR; the zero default
                                              (EPS_PORT_TX_OK) refuses with EPS_PORT_TX_FULL */
    /** port.random, deterministic (never for a target): each byte the top byte of the next
     *  step of the LCG state = state * 1664525 + 1013904223 (mod 2^32); a test sets the
     *  state to get the sequence it wants */
    uint32_t random_state;
    uint32_t random_fail_next; /**< so many random calls fail next (return -1, buf filled
                                    with 0xEE: what a failed source wrote is not a seed) */
    uint32_t random_calls;     /**< random calls, failed ones included */
} eps_fake_port_t;

/** Results of the eps_fake_push* functions: 0 = the entry was queued. */
typedef enum {
    EPS_FAKE_OK = 0,      /**< appended to the receive queue */
    EPS_FAKE_FULL = 1,    /**< the queue holds EPS_FAKE_QUEUE entries: nothing added */
    EPS_FAKE_BAD_KIND = 2 /**< eps_fake_push_event with EPS_PORT_RX_FRAME or _EMPTY: nothing
                               added */
} eps_fake_result_t;

/** Empties *f and points *port at it (with the test random source: random_state
 *  EPS_FAKE_RANDOM_START; set port->random NULL for a port without one). */
void eps_fake_init(eps_fake_port_t *f, eps_port_t *port);

/** Appends one frame to the receive queue: EPS_FAKE_OK, or EPS_FAKE_FULL (frame not added). */
eps_fake_result_t eps_fake_push(eps_fake_port_t *f, const eps_can_frame_t *frame);

/** Appends an event (any eps_port_rx_t but FRAME and EMPTY, or an out-of-enum value to test
 *  the core's defence) that rx returns in its turn, between the frames: EPS_FAKE_OK,
 *  EPS_FAKE_FULL, or EPS_FAKE_BAD_KIND (kind FRAME or EMPTY; nothing added). */
eps_fake_result_t eps_fake_push_event(eps_fake_port_t *f, uint8_t kind);

/** Appends a standard data frame with DLC 8 (the common case in tests); as eps_fake_push. */
eps_fake_result_t eps_fake_push8(eps_fake_port_t *f, uint32_t id, const uint8_t data[8]);

/** Forgets the frames sent so far. */
void eps_fake_clear_tx(eps_fake_port_t *f);

#ifdef __cplusplus
}
#endif

#endif /* EPS_PORT_FAKE_H */
