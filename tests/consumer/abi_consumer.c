/*
 * abi_consumer.c - a consumer of the loop core built with the ABI settings it is compiled with
 * (eps/eps_loop.h: EPS_MAX_PER_TICK_LIMIT, EPS_XCP_MAX_*), linked against the library as it was
 * built, on the fake port (its clock advances at every read). ABI_EXPECT_REFUSED 1: those
 * settings differ from the library's, so eps_loop_init() must answer EPS_ERR_ABI and the refused
 * loop's tick must neither read the clock nor send; 0: the same settings, so it must answer
 * EPS_OK and the tick read the clock and send SAT_STATUS. Exit status 0 when it does.
 */
#include <stdint.h>
#include <stdio.h>

#include "eps/eps_loop.h"
#include "eps_port_fake.h"

#ifndef ABI_EXPECT_REFUSED
#error "compile with -DABI_EXPECT_REFUSED=0 or 1"
#endif

int main(void)
{
    static eps_fake_port_t fake;
    static eps_loop_t loop;
    eps_port_t port;
    eps_config_t cfg;
    eps_fake_init(&fake, &port);
    fake.advance_per_read_us = 1u;
    eps_loop_config_default(&cfg);
    const eps_result_t r = eps_loop_init(&loop, &cfg, &port);
    eps_loop_tick(&loop);
    (void)printf("abi_consumer: sizeof(eps_loop_t) %u, EPS_MAX_PER_TICK_LIMIT %u, "
                 "EPS_ABI_XCP_LIMITS 0x%06x: eps_loop_init %d; the tick read the clock %u "
                 "times and sent %u frame(s)\n",
                 (unsigned)sizeof(eps_loop_t), (unsigned)EPS_MAX_PER_TICK_LIMIT,
                 (unsigned)EPS_ABI_XCP_LIMITS, (int)r, (unsigned)fake.now_us,
                 (unsigned)fake.tx_count);
#if ABI_EXPECT_REFUSED
    return ((r == EPS_ERR_ABI) && (fake.now_us == 0u) && (fake.tx_count == 0u)) ? 0 : 1;
#else
    return ((r == EPS_OK) && (fake.now_us > 0u) && (fake.tx_count == 1u)) ? 0 : 1;
#endif
}
