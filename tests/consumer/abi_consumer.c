/*
 * abi_consumer.c - a consumer of the loop core built with the ABI settings it is compiled with
 * (eps/eps_loop.h: EPS_MAX_PER_TICK_LIMIT, EPS_XCP_MAX_*), linked against the library as it was
 * built. ABI_EXPECT_REFUSED 1: those settings differ from the library's, so eps_loop_init()
 * must answer EPS_ERR_ABI and the refused loop's tick must call no port function; 0: the same
 * settings, so it must answer EPS_OK and the tick read the clock. Exit status 0 when it does.
 */
#include <stdint.h>
#include <stdio.h>

#include "eps/eps_loop.h"

#ifndef ABI_EXPECT_REFUSED
#error "compile with -DABI_EXPECT_REFUSED=0 or 1"
#endif

static unsigned port_calls;

static eps_port_rx_t port_rx(void *ctx, eps_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    port_calls++;
    return EPS_PORT_RX_EMPTY;
}

static eps_port_tx_t port_tx(void *ctx, const eps_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    port_calls++;
    return EPS_PORT_TX_OK;
}

static uint32_t port_now_us(void *ctx)
{
    (void)ctx;
    port_calls++;
    return 0u;
}

int main(void)
{
    static eps_loop_t loop;
    eps_config_t cfg;
    const eps_port_t port = {port_rx, port_tx, port_now_us, NULL, NULL};
    eps_loop_config_default(&cfg);
    const eps_result_t r = eps_loop_init(&loop, &cfg, &port);
    eps_loop_tick(&loop);
    (void)printf("abi_consumer: sizeof(eps_loop_t) %u, EPS_MAX_PER_TICK_LIMIT %u, "
                 "EPS_ABI_XCP_LIMITS 0x%06x: eps_loop_init %d, the tick called the port %u times\n",
                 (unsigned)sizeof(eps_loop_t), (unsigned)EPS_MAX_PER_TICK_LIMIT,
                 (unsigned)EPS_ABI_XCP_LIMITS, (int)r, port_calls);
#if ABI_EXPECT_REFUSED
    return ((r == EPS_ERR_ABI) && (port_calls == 0u)) ? 0 : 1;
#else
    return ((r == EPS_OK) && (port_calls > 0u)) ? 0 : 1;
#endif
}
