/*
 * eps_port_fake.c - the RAM port of eps_port_fake.h.
 */
#include "eps_port_fake.h"

#include <stddef.h>
#include <string.h>

static eps_port_rx_t fake_rx(void *ctx, eps_can_frame_t *frame)
{
    eps_fake_port_t *f = ctx;
    if (f->rx_errors_pending > 0u) {
        f->rx_errors_pending--;
        return EPS_PORT_RX_ERROR;
    }
    if (f->rx_count == 0u) {
        return EPS_PORT_RX_EMPTY;
    }
    const uint8_t kind = f->rx_kind[f->rx_head];
    if (kind == (uint8_t)EPS_PORT_RX_FRAME) {
        *frame = f->rx[f->rx_head];
    }
    f->rx_head = (f->rx_head + 1u) % EPS_FAKE_QUEUE;
    f->rx_count--;
    return (eps_port_rx_t)kind;
}

static eps_port_tx_t fake_tx(void *ctx, const eps_can_frame_t *frame)
{
    eps_fake_port_t *f = ctx;
    if (f->tx_refuse_next > 0u) {
        f->tx_refuse_next--;
        f->tx_refused++;
        return (f->tx_refuse_next_result == EPS_PORT_TX_OK) ? EPS_PORT_TX_FULL
                                                            : f->tx_refuse_next_result;
    }
    if (f->tx_result != EPS_PORT_TX_OK) {
        f->tx_refused++;
        return f->tx_result;
    }
    if (f->tx_count >= EPS_FAKE_QUEUE) {
        f->tx_refused++;
        return EPS_PORT_TX_FULL;
    }
    f->tx[f->tx_count] = *frame;
    f->tx_count++;
    if (f->on_tx != NULL) {
        f->on_tx(f->on_tx_user, frame);
    }
    return EPS_PORT_TX_OK;
}

/* The test sequence: a 32-bit LCG (Numerical Recipes' constants) from random_state, the top
 * byte of each step; random_fail_next calls fail first. */
static int fake_random(void *ctx, uint8_t *buf, uint32_t n)
{
    eps_fake_port_t *f = ctx;
    f->random_calls++;
    if (f->random_fail_next > 0u) {
        f->random_fail_next--;
        (void)memset(buf, 0xEE, n); /* a failing source may have written part of buf */
        return -1;
    }
    for (uint32_t i = 0u; i < n; i++) {
        f->random_state = (f->random_state * 1664525u) + 1013904223u;
        buf[i] = (uint8_t)(f->random_state >> 24);
    }
    return 0;
}

static uint32_t fake_now_us(void *ctx)
{
    eps_fake_port_t *f = ctx;
    uint32_t t = f->now_us;
    f->now_us += f->advance_per_read_us;
    return t;
}

void eps_fake_init(eps_fake_port_t *f, eps_port_t *port)
{
    (void)memset(f, 0, sizeof *f);
    f->tx_result = EPS_PORT_TX_OK;
    port->rx = fake_rx;
    port->tx = fake_tx;
    port->now_us = fake_now_us;
    port->ctx = f;
    port->random = fake_random;
    f->random_state = EPS_FAKE_RANDOM_START;
}

eps_fake_result_t eps_fake_push(eps_fake_port_t *f, const eps_can_frame_t *frame)
{
    if (f->rx_count >= EPS_FAKE_QUEUE) {
        return EPS_FAKE_FULL;
    }
    const uint32_t i = (f->rx_head + f->rx_count) % EPS_FAKE_QUEUE;
    f->rx[i] = *frame;
    f->rx_kind[i] = (uint8_t)EPS_PORT_RX_FRAME;
    f->rx_count++;
    return EPS_FAKE_OK;
}

eps_fake_result_t eps_fake_push_event(eps_fake_port_t *f, uint8_t kind)
{
    if ((kind == (uint8_t)EPS_PORT_RX_FRAME) || (kind == (uint8_t)EPS_PORT_RX_EMPTY)) {
        return EPS_FAKE_BAD_KIND;
    }
    if (f->rx_count >= EPS_FAKE_QUEUE) {
        return EPS_FAKE_FULL;
    }
    const uint32_t i = (f->rx_head + f->rx_count) % EPS_FAKE_QUEUE;
    (void)memset(&f->rx[i], 0, sizeof f->rx[i]);
    f->rx_kind[i] = kind;
    f->rx_count++;
    return EPS_FAKE_OK;
}

eps_fake_result_t eps_fake_push8(eps_fake_port_t *f, uint32_t id, const uint8_t data[8])
{
    eps_can_frame_t fr;
    fr.id = id;
    fr.flags = 0u;
    fr.dlc = 8u;
    (void)memcpy(fr.data, data, sizeof fr.data);
    return eps_fake_push(f, &fr);
}

void eps_fake_clear_tx(eps_fake_port_t *f)
{
    f->tx_count = 0u;
}
