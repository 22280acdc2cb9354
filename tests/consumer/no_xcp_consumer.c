/*
 * no_xcp_consumer.c - a consumer of a loop core built without the XCP slave
 * (-DSAT_WITH_XCP=OFF): eps_loop_init() must refuse a configuration that asks for an XCP slave
 * (EPS_ERR_CONFIG) and accept the same one without it; the loop then ticks. Exit status 0 when
 * it does.
 */
#include <stdint.h>
#include <stdio.h>

#include "eps/eps_xcp.h"

static unsigned frames_sent;

static eps_port_rx_t port_rx(void *ctx, eps_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    return EPS_PORT_RX_EMPTY;
}

static eps_port_tx_t port_tx(void *ctx, const eps_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    frames_sent++;
    return EPS_PORT_TX_OK;
}

static uint32_t port_now_us(void *ctx)
{
    (void)ctx;
    return 0u;
}

int main(void)
{
    static eps_loop_t loop;
    static eps_xcp_t xcp; /* the type is there; the slave is not */
    eps_config_t cfg;
    const eps_port_t port = {port_rx, port_tx, port_now_us, NULL, NULL};
    eps_loop_config_default(&cfg);
    cfg.xcp = &xcp;
    const eps_result_t with_xcp = eps_loop_init(&loop, &cfg, &port);
    cfg.xcp = NULL;
    const eps_result_t without = eps_loop_init(&loop, &cfg, &port);
    eps_loop_tick(&loop);
    (void)printf("no_xcp_consumer: eps_loop_init with cfg.xcp %d, without %d; %u tick(s), %u "
                 "frame(s) sent\n",
                 (int)with_xcp, (int)without, (unsigned)eps_loop_stats(&loop)->ticks, frames_sent);
    return ((with_xcp == EPS_ERR_CONFIG) && (without == EPS_OK) &&
            (eps_loop_stats(&loop)->ticks == 1u) && (frames_sent == 1u))
               ? 0
               : 1;
}
