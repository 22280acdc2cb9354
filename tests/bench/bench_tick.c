/*
 * bench_tick - cost of one loop tick of the firmware core that receives one SAT_SLIP_CMD,
 * checks E2E, evaluates model 0 for both wheels, encodes and sends SAT_TORQUE (fake port;
 * SAT_STATUS every 100 ticks is included, amortised).
 *
 *   bench_tick [--variant tick|harness] [--iters N]
 * `harness` is the same loop without eps_loop_tick() (push the frame, step the clock, clear the
 * transmit log), subtracted by run_bench_tick.sh, which also runs it under callgrind.
 * Without --variant: ns per tick on this host (best of 5), net of the harness.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"

#include "eps/eps_codec.h"
#include "eps/eps_e2e.h"
#include "eps/eps_loop.h"
#include "eps_port_fake.h"

#define N_FRAMES 15u /* one per counter value */

static eps_fake_port_t fake;
static eps_port_t port;
static eps_loop_t loop;
static uint8_t frames[N_FRAMES][8];
static volatile uint32_t sink;

static void setup(void)
{
    eps_fake_init(&fake, &port);
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    if (eps_loop_init(&loop, &cfg, &port) != EPS_OK) {
        exit(1);
    }
    /* slips over zone A, zone B and beyond theta_B, both signs */
    for (uint32_t i = 0; i < N_FRAMES; i++) {
        eps_slip_cmd_t c;
        memset(&c, 0, sizeof c);
        c.counter = (uint8_t)i;
        c.model = 0;
        c.slip_fl_mdeg = (int16_t)((int32_t)(i * 1000u) - 7000);
        c.slip_fr_mdeg = (int16_t)(14000 - (int32_t)(i * 900u));
        c.param_set = (uint8_t)(i & 1u);
        c.seq = (uint8_t)i;
        eps_pack_slip_cmd(&c, frames[i]);
        eps_e2e_p01_protect(frames[i], EPS_ID_SLIP_CMD);
    }
}

static void run(int with_tick, uint64_t iters)
{
    for (uint64_t i = 0; i < iters; i++) {
        (void)eps_fake_push8(&fake, EPS_ID_SLIP_CMD, frames[i % N_FRAMES]);
        fake.now_us += 1000u;
        if (with_tick) {
            eps_loop_tick(&loop);
        } else {
            fake.rx_count = 0u; /* what the tick's drain would do */
            fake.rx_head = (fake.rx_head + 1u) % EPS_FAKE_QUEUE;
        }
        sink += fake.tx_count;
        eps_fake_clear_tx(&fake);
    }
}

int main(int argc, char **argv)
{
    const char *variant = NULL;
    uint64_t iters = 2000000u;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--variant") == 0 && i + 1 < argc) {
            variant = argv[++i];
        } else if (strcmp(argv[i], "--iters") == 0 && i + 1 < argc) {
            iters = strtoull(argv[++i], NULL, 10);
        } else {
            fprintf(stderr, "usage: bench_tick [--variant tick|harness] [--iters N]\n");
            return 2;
        }
    }
    setup();
    if (variant != NULL) {
        run(strcmp(variant, "tick") == 0, iters);
        if (strcmp(variant, "tick") == 0 && loop.stats.cmds_answered != iters) {
            fprintf(stderr, "bench_tick: %u of %llu commands answered\n",
                    (unsigned)loop.stats.cmds_answered, (unsigned long long)iters);
            return 1;
        }
        return 0;
    }
    double best[2] = {1e300, 1e300};
    for (int v = 0; v < 2; v++) {
        run(v, iters / 10u);
        for (int rep = 0; rep < 5; rep++) {
            double t0 = bench_now_ns();
            run(v, iters);
            double t = (bench_now_ns() - t0) / (double)iters;
            best[v] = t < best[v] ? t : best[v];
        }
    }
    printf("ns_per_tick %.2f harness %.2f net %.2f\n", best[1], best[0], best[1] - best[0]);
    return 0;
}
