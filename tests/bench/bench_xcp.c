/*
 * bench_xcp - cost of the loop ticks of the XCP slave (tests/bench/bench_xcp_cases.h): one tick
 * per iteration, each with the command (or DAQ event) of its case.
 *
 *   bench_xcp --case NAME [--harness] [--iters N]
 * --harness runs the same iterations without eps_loop_tick() (the frame pushed and dropped,
 * the clock stepped), which run_bench_xcp.sh subtracts; it runs both under callgrind.
 * Cases: idle_no_xcp idle short_upload upload_meas download commit checksum daq worst
 * checksum_table, load_table.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_xcp_cases.h"

static const char *const names[BX_CASES] = {
    "idle_no_xcp", "idle", "short_upload", "upload_meas",    "download",  "commit",
    "checksum",    "daq",  "worst",        "checksum_table", "load_table"};
static volatile uint32_t sink;

int main(int argc, char **argv)
{
    int c = -1;
    int harness = 0;
    uint64_t iters = 10000u;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--case") == 0 && i + 1 < argc) {
            i++;
            for (int k = 0; k < BX_CASES; k++) {
                c = (strcmp(argv[i], names[k]) == 0) ? k : c;
            }
        } else if (strcmp(argv[i], "--harness") == 0) {
            harness = 1;
        } else if (strcmp(argv[i], "--iters") == 0 && i + 1 < argc) {
            iters = strtoull(argv[++i], NULL, 10);
        } else {
            c = -1;
            break;
        }
    }
    if (c < 0) {
        fprintf(stderr, "usage: bench_xcp --case NAME [--harness] [--iters N]\n");
        return 2;
    }
    if (bx_setup(c != BX_IDLE_NO_XCP) != 0) {
        fprintf(stderr, "bench_xcp: set-up failed\n");
        return 1;
    }
    if (c != BX_IDLE_NO_XCP) {
        bx_set_daq((c == BX_DAQ) || (c == BX_WORST));
    }
    const uint32_t errors = bx_xcp.stats.errors;
    for (uint64_t i = 0; i < iters; i++) {
        bx_prepare(c);
        if (harness == 0) {
            eps_loop_tick(&bx_loop);
        } else {
            bx_fake.rx_count = 0u; /* what the tick's drain would do */
            bx_fake.rx_head = 0u;
        }
        sink += bx_fake.tx_count;
        eps_fake_clear_tx(&bx_fake);
    }
    if ((harness == 0) && (bx_xcp.stats.errors != errors)) {
        fprintf(stderr, "bench_xcp: %s: negative responses\n", names[c]);
        return 1;
    }
    return 0;
}
