/*
 * no_xcp_consumer.c - a consumer of a loop core built without the XCP slave
 * (-DSAT_WITH_XCP=OFF), on the fake port: eps_loop_init() must refuse a configuration that asks
 * for an XCP slave (EPS_ERR_CONFIG) and accept the same one without it; the loop then ticks and
 * sends SAT_STATUS. Exit status 0 when it does.
 */
#include <stdint.h>
#include <stdio.h>

#include "eps/eps_xcp.h"
#include "eps_port_fake.h"

int main(void)
{
    static eps_fake_port_t fake;
    static eps_loop_t loop;
    static eps_xcp_t xcp; /* the type is there; the slave is not */
    eps_port_t port;
    eps_config_t cfg;
    eps_fake_init(&fake, &port);
    eps_loop_config_default(&cfg);
    cfg.xcp = &xcp;
    const eps_result_t with_xcp = eps_loop_init(&loop, &cfg, &port);
    cfg.xcp = NULL;
    const eps_result_t without = eps_loop_init(&loop, &cfg, &port);
    eps_loop_tick(&loop);
    const uint32_t ticks = eps_loop_stats(&loop)->ticks;
    (void)printf("no_xcp_consumer: eps_loop_init with cfg.xcp %d, without %d; %u tick(s), %u "
                 "frame(s) sent\n",
                 (int)with_xcp, (int)without, (unsigned)ticks, (unsigned)fake.tx_count);
    return ((with_xcp == EPS_ERR_CONFIG) && (without == EPS_OK) && (ticks == 1u) &&
            (fake.tx_count == 1u))
               ? 0
               : 1;
}
