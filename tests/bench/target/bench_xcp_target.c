/*
 * bench_xcp_target.c - the harness of tests/bench/target/bench_xcp_target.py: the ticks of the XCP
 * benchmark (tests/bench/bench_xcp_cases.h) on the emulated Cortex-M cores. The script calls
 * bench_xcp_setup() once per case and then bench_xcp_tick(case) repeatedly, and counts the
 * instructions of eps_loop_tick() inside it. Nothing here runs on the host.
 */
#include <stdint.h>

#include "../bench_xcp_cases.h"

int32_t bench_xcp_setup(int32_t c);
void bench_xcp_tick(int32_t c);
void Reset_Handler(void);

volatile uint32_t bench_xcp_frames;
volatile uint32_t bench_xcp_errors;

/* the loop for case c (with the slave unless c is BX_IDLE_NO_XCP, DAQ running for the DAQ
 * cases); 0 when it is ready */
int32_t bench_xcp_setup(int32_t c)
{
    const int r = bx_setup(c != BX_IDLE_NO_XCP);
    if ((r == 0) && (c != BX_IDLE_NO_XCP)) {
        bx_set_daq(((c == BX_DAQ) || (c == BX_WORST)) ? 1 : 0);
    }
    return r;
}

/* one tick of case c */
void bench_xcp_tick(int32_t c)
{
    bx_prepare(c);
    eps_loop_tick(&bx_loop);
    bench_xcp_frames = bx_fake.tx_count;
    bench_xcp_errors = bx_xcp.stats.errors;
    eps_fake_clear_tx(&bx_fake);
}

/* the entry of the image (the emulator calls the functions above directly) */
void Reset_Handler(void)
{
    (void)bench_xcp_setup(BX_IDLE);
    for (;;) {
    }
}
