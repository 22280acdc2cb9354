/*
 * eps_port_mps2.c - the mps2 port of eps_port_mps2.h: SysTick clock and tick, CAN queues.
 */
#include "eps_port_mps2.h"

#include <stdbool.h>
#include <stddef.h>
#include <string.h>

#include "eps_mps2_cpu.h"

/* System control space of ARMv7-M (the same on Cortex-M3, M4 and M7) */
#define MPS2_SYST_CSR (*(volatile uint32_t *)0xE000E010u) /* SysTick control and status */
#define MPS2_SYST_RVR (*(volatile uint32_t *)0xE000E014u) /* reload value */
#define MPS2_SYST_CVR (*(volatile uint32_t *)0xE000E018u) /* current value (counts down) */
#define MPS2_SCB_ICSR (*(volatile uint32_t *)0xE000ED04u) /* interrupt control and state */

#define MPS2_SYST_ENABLE 0x1u
#define MPS2_SYST_TICKINT 0x2u
#define MPS2_SYST_CLKSOURCE 0x4u        /* 1: the processor clock */
#define MPS2_ICSR_PENDSTSET 0x04000000u /* bit 26: SysTick pending */
#define MPS2_SYST_RELOAD_MAX 0xFFFFFFu
#define MPS2_CYCLES_PER_US (EPS_MPS2_CPU_HZ / 1000000u)

/* the clock: written by eps_mps2_init and the SysTick handler only */
static volatile uint32_t mps2_ticks;
static uint32_t mps2_period_us;
static uint32_t mps2_reload;

static eps_port_rx_t mps2_rx(void *ctx, eps_can_frame_t *frame)
{
    eps_mps2_port_t *p = ctx;
    const uint32_t out = p->rx_out;
    if (p->rx_in == out) {
        return EPS_PORT_RX_EMPTY;
    }
    *frame = p->rx[out % EPS_MPS2_RX_QUEUE];
    p->rx_out = out + 1u; /* after the copy: the producer may then reuse the entry */
    return EPS_PORT_RX_FRAME;
}

static eps_port_tx_t mps2_tx(void *ctx, const eps_can_frame_t *frame)
{
    eps_mps2_port_t *p = ctx;
    if (p->tx_count >= EPS_MPS2_TX_LOG) {
        p->tx_refused++;
        return EPS_PORT_TX_FULL;
    }
    p->tx[p->tx_count] = *frame;
    p->tx_count++;
    return EPS_PORT_TX_OK;
}

static uint32_t mps2_now_us(void *ctx)
{
    (void)ctx;
    return eps_mps2_now_us();
}

eps_mps2_result_t eps_mps2_init(eps_mps2_port_t *p, eps_port_t *port, uint32_t period_us)
{
    if ((period_us == 0u) || (period_us > ((MPS2_SYST_RELOAD_MAX + 1u) / MPS2_CYCLES_PER_US))) {
        return EPS_MPS2_BAD_PERIOD;
    }
    (void)memset(p, 0, sizeof *p);
    port->rx = mps2_rx;
    port->tx = mps2_tx;
    port->now_us = mps2_now_us;
    port->ctx = p;
    port->random = NULL; /* QEMU's MPS2 boards have no TRNG: XCP stays locked */

    MPS2_SYST_CSR = 0u;
    mps2_period_us = period_us;
    mps2_reload = (period_us * MPS2_CYCLES_PER_US) - 1u;
    mps2_ticks = 0u;
    MPS2_SYST_RVR = mps2_reload;
    MPS2_SYST_CVR = 0u; /* any write clears the counter: it reloads on the next cycle */
    MPS2_SYST_CSR = MPS2_SYST_ENABLE | MPS2_SYST_TICKINT | MPS2_SYST_CLKSOURCE;
    while (MPS2_SYST_CVR == 0u) {
        /* the first reload (one clock): until then the counter would read as a full period */
    }
    return EPS_MPS2_OK;
}

eps_mps2_result_t eps_mps2_push(eps_mps2_port_t *p, const eps_can_frame_t *frame)
{
    const uint32_t in = p->rx_in;
    if ((in - p->rx_out) >= EPS_MPS2_RX_QUEUE) {
        p->rx_refused++;
        return EPS_MPS2_FULL;
    }
    p->rx[in % EPS_MPS2_RX_QUEUE] = *frame;
    p->rx_in = in + 1u; /* after the copy: the consumer sees a complete frame */
    return EPS_MPS2_OK;
}

void eps_mps2_clear_tx(eps_mps2_port_t *p)
{
    p->tx_count = 0u;
}

void eps_mps2_systick_isr(void)
{
    mps2_ticks = mps2_ticks + 1u;
}

uint32_t eps_mps2_ticks(void)
{
    return mps2_ticks;
}

uint32_t eps_mps2_now_us(void)
{
    uint32_t ticks;
    uint32_t count;
    bool wrapped;
    /* The counter and the tick count must belong to the same period: read again if the
     * handler ran in between. A wrap whose interrupt is still pending (the handler has not
     * run yet, or cannot run now) is one period more, with the counter read after it. */
    do {
        ticks = mps2_ticks;
        count = MPS2_SYST_CVR;
        wrapped = (MPS2_SCB_ICSR & MPS2_ICSR_PENDSTSET) != 0u;
        if (wrapped) {
            count = MPS2_SYST_CVR;
        }
    } while (ticks != mps2_ticks);
    if (wrapped) {
        ticks++;
    }
    const uint32_t elapsed_us = (mps2_reload - count) / MPS2_CYCLES_PER_US;
    return (ticks * mps2_period_us) + elapsed_us;
}

void eps_mps2_wait_tick(void)
{
    const uint32_t start = mps2_ticks;
    while (mps2_ticks == start) {
        eps_mps2_wfi();
    }
}
