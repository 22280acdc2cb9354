/*
 * eps_port_blank.c - the template of a port (eps_port_blank.h): each function says what the
 * integrator writes in its place, in the comment that starts with "Integrator:". Until then it
 * answers as a bus with nothing on it: rx is always empty, tx refuses (the core counts the
 * refusals), the clock stands at 0.
 */
#include "eps_port_blank.h"

#include <stddef.h>
#include <string.h>

/**
 * Takes the oldest received frame, without waiting.
 * Integrator: if the ring holds a frame, copy it to *frame, advance rx_out after the copy and
 * return EPS_PORT_RX_FRAME; if it is empty, return EPS_PORT_RX_EMPTY. Report a controller
 * event in place of a frame, once per event, as the driver learns of it (the core counts each
 * kind and goes on draining): EPS_PORT_RX_OVERFLOW for lost frames (rx_lost, or the
 * controller's overrun flag), EPS_PORT_RX_BUS_ERROR for an error frame or error-passive,
 * EPS_PORT_RX_BUS_OFF when the controller goes bus-off, EPS_PORT_RX_BUS_RESTARTED when it is
 * back, EPS_PORT_RX_ERROR when the driver cannot read at all. Fill frame->flags
 * (EPS_CAN_FLAG_EXT, _RTR, _FD) and frame->dlc (the wire DLC, 0..15) as received: the core
 * drops and counts what it must not answer.
 */
static eps_port_rx_t blank_rx(void *ctx, eps_can_frame_t *frame)
{
    eps_blank_port_t *b = ctx;
    if (b->rx_lost != 0u) {
        b->rx_lost = 0u;
        return EPS_PORT_RX_OVERFLOW;
    }
    if (b->rx_in == b->rx_out) {
        return EPS_PORT_RX_EMPTY;
    }
    /* the ring is never filled in the template: no receive interrupt writes it yet */
    *frame = b->rx[b->rx_out % EPS_BLANK_RX_QUEUE];
    b->rx_out = b->rx_out + 1u;
    return EPS_PORT_RX_FRAME;
}

/**
 * Queues one classic frame for transmission, without waiting.
 * Integrator: copy frame->id (11 bits: the core sends standard identifiers only),
 * frame->dlc (8) and frame->data into a free transmit mailbox or a software queue and return
 * EPS_PORT_TX_OK; return EPS_PORT_TX_FULL when none is free and EPS_PORT_TX_ERROR when the
 * controller cannot send (bus-off, stopped). The core counts a refusal and never retries,
 * so do not wait for a mailbox here.
 */
static eps_port_tx_t blank_tx(void *ctx, const eps_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    return EPS_PORT_TX_ERROR; /* no controller: nothing is sent */
}

/**
 * The monotonic clock in µs, wrapping modulo 2^32.
 * Integrator: return a free-running counter at 1 MHz (a 32-bit timer with a prescaler), or
 * extend a narrower timer by its overflow count, so that consecutive calls never go back
 * except by the wrap at 2^32. The core measures its period, timeout, ramp and execution time
 * with it.
 */
static uint32_t blank_now_us(void *ctx)
{
    (void)ctx;
    return 0u; /* no timer: time stands still */
}

void eps_blank_init(eps_blank_port_t *b, eps_port_t *port)
{
    (void)memset(b, 0, sizeof *b);
    port->rx = blank_rx;
    port->tx = blank_tx;
    port->now_us = blank_now_us;
    port->ctx = b;
    /* Integrator: point port->random at the target's TRNG (or a CSPRNG seeded from it) for
     * the seeds of XCP's seed & key (eps_port.h); NULL, as here, refuses GET_SEED: no XCP
     * resource can be unlocked. Never a counter or a rand(): a predictable seed is none. */
    port->random = NULL;
    /* Integrator: start the CAN controller (bit rate, filter on 0x110 and 0x120, receive
     * interrupt writing b->rx[b->rx_in % EPS_BLANK_RX_QUEUE], then b->rx_in + 1, or setting
     * b->rx_lost when rx_in - rx_out reaches EPS_BLANK_RX_QUEUE) and the µs timer here. */
}
