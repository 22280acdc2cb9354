/*
 * bench_xcp_cases.h - the ticks of the XCP benchmark (tests/bench/bench_xcp.c on the host,
 * tests/bench/target/bench_xcp_target.c on the emulated Cortex-M cores): one loop tick with one
 * XCP command of each kind, the tick of a DAQ event with every ODT of the slave's memory in
 * use, and both at once. Included by one file of each benchmark (static state).
 *
 * The loop runs at a 10 ms period, so every tick is one of event channel 0; DAQ runs only in
 * the cases that measure it. Each case is the tick after bx_prepare(case): the frame it puts
 * into the fake port's receive queue, and the MTA the command starts from.
 */
#ifndef BENCH_XCP_CASES_H
#define BENCH_XCP_CASES_H

#include <stdint.h>
#include <string.h>

#include "eps/eps_loop.h"
#include "eps/eps_xcp.h"
#include "eps_port_fake.h"

#include "../firmware/eps_test_tables.h"

enum {
    BX_IDLE_NO_XCP = 0,    /* the loop without an XCP slave, nothing received */
    BX_IDLE = 1,           /* with the slave connected, no command, no DAQ running */
    BX_SHORT_UPLOAD = 2,   /* 7 bytes across two slots of the calibration segment */
    BX_UPLOAD_MEAS = 3,    /* UPLOAD of 7 bytes of the measurement area (its whole image) */
    BX_DOWNLOAD = 4,       /* a stage of one parameter */
    BX_COMMIT = 5,         /* a commit of slot 0 (its switch at the end of the tick included) */
    BX_CHECKSUM = 6,       /* BUILD_CHECKSUM of the largest block of the calibration segment */
    BX_DAQ = 7,            /* the event: every ODT (16 DAQ frames of 4 entries, 7 bytes each) */
    BX_WORST = 8,          /* the event and the checksum of a table in one tick */
    BX_CHECKSUM_TABLE = 9, /* BUILD_CHECKSUM of the largest block of a table (tables region) */
    BX_LOAD_TABLE = 10,    /* a load of a full table load area into slot 0 (64 breakpoints,
                              non-uniform, 63 buckets), its switch at the end of the tick included */
    BX_CASES = 11
};

static eps_fake_port_t bx_fake;
static eps_port_t bx_port;
static eps_loop_t bx_loop;
static eps_xcp_t bx_xcp;
static eps_xcp_tables_t bx_tables;
static int bx_daq;

/* the largest table the area holds: 64 points 1030 mdeg apart (so one per 1024 mdeg bucket) */
static uint32_t bx_lut_x[TL_POINTS];
static int32_t bx_lut_y[TL_POINTS];
static int32_t bx_lut_slope[TL_POINTS];
static uint8_t bx_lut_bucket[TL_BUCKETS];
static sat_lut_t bx_lut;

static void bx_push(const uint8_t *c, uint8_t dlc)
{
    eps_can_frame_t f;
    (void)memset(&f, 0, sizeof f);
    f.id = EPS_DEFAULT_XCP_CMD_ID;
    f.dlc = dlc;
    (void)memcpy(f.data, c, dlc);
    (void)eps_fake_push(&bx_fake, &f);
}

/* one command, one tick (set-up only: not measured) */
static void bx_command(const uint8_t *c, uint8_t dlc)
{
    bx_push(c, dlc);
    bx_fake.now_us += 10000u;
    eps_loop_tick(&bx_loop);
    eps_fake_clear_tx(&bx_fake);
}

/* the loop (with_xcp: and the slave, connected, with DAQ configured); 0 when it is ready */
static int bx_setup(int with_xcp)
{
    eps_fake_init(&bx_fake, &bx_port);
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    cfg.period_us = 10000u;
    cfg.xcp = (with_xcp != 0) ? &bx_xcp : NULL;
    cfg.xcp_tables = &bx_tables;
    if (eps_loop_init(&bx_loop, &cfg, &bx_port) != EPS_OK) {
        return 1;
    }
    for (uint32_t i = 0u; i < TL_POINTS; i++) {
        bx_lut_x[i] = 1030u * i;
        bx_lut_y[i] = (int32_t)(i * (130u - i)) * 50; /* rises, then falls a little */
    }
    tl_nonuniform(&bx_lut, bx_lut_x, bx_lut_y, bx_lut_slope, bx_lut_bucket, TL_POINTS, 10u);
    tl_area_image(&bx_lut, bx_tables.area); /* what a master's DOWNLOADs would have written */
    bx_daq = 0;
    if (with_xcp == 0) {
        return 0;
    }
    const uint8_t connect[2] = {0xFF, 0x00};
    bx_command(connect, 2u);
    /* 4 lists x 4 ODTs x 4 entries (2 + 2 + 2 + 1 bytes of the measurement area) */
    const uint8_t alloc_daq[4] = {0xD5, 0, 4, 0};
    bx_command(alloc_daq, 4u);
    for (uint8_t d = 0u; d < 4u; d++) {
        const uint8_t alloc_odt[5] = {0xD4, 0, d, 0, 4};
        bx_command(alloc_odt, 5u);
    }
    for (uint8_t d = 0u; d < 4u; d++) {
        for (uint8_t o = 0u; o < 4u; o++) {
            const uint8_t alloc_entry[6] = {0xD3, 0, d, 0, o, 4};
            bx_command(alloc_entry, 6u);
        }
    }
    for (uint8_t d = 0u; d < 4u; d++) {
        for (uint8_t o = 0u; o < 4u; o++) {
            const uint8_t ptr[6] = {0xE2, 0, d, 0, o, 0};
            bx_command(ptr, 6u);
            for (uint8_t e = 0u; e < 4u; e++) {
                const uint8_t size = (e < 3u) ? 2u : 1u;
                const uint8_t write[8] = {0xE1, 0xFF, size, 0, (uint8_t)(24u + (4u * e)), 0, 4, 0};
                bx_command(write, 8u);
            }
        }
        const uint8_t mode[8] = {0xE0, 0, d, 0, 0, 0, 1, 0};
        bx_command(mode, 8u);
        const uint8_t select[4] = {0xDE, 0x02, d, 0};
        bx_command(select, 4u);
    }
    return (bx_xcp.stats.errors == 0u) ? 0 : 2;
}

/* DAQ on or off (START_STOP_SYNCH start selected / stop all, then select them again) */
static void bx_set_daq(int on)
{
    if (on == bx_daq) {
        return;
    }
    if (on != 0) {
        const uint8_t start[2] = {0xDD, 0x01};
        bx_command(start, 2u);
    } else {
        const uint8_t stop[2] = {0xDD, 0x00};
        bx_command(stop, 2u);
        for (uint8_t d = 0u; d < 4u; d++) {
            const uint8_t select[4] = {0xDE, 0x02, d, 0};
            bx_command(select, 4u);
        }
    }
    bx_daq = on;
}

/* The frame of one case into the receive queue; the clock one period on. */
static void bx_prepare(int c)
{
    static const uint8_t short_upload[8] = {0xF4, 7, 0, 0, 0x1C, 0x00, 0x01, 0x00};
    static const uint8_t upload[2] = {0xF5, 7};
    static const uint8_t download[6] = {0xF0, 4, 0x88, 0x13, 0x00, 0x00}; /* theta_A 5000 */
    static const uint8_t commit[3] = {0xF0, 1, 1};
    static const uint8_t load[3] = {0xF0, 1, 3};
    static const uint8_t checksum[8] = {0xF3,
                                        0,
                                        0,
                                        0,
                                        (uint8_t)(EPS_XCP_CHECKSUM_MAX_BYTES & 0xFFu),
                                        (uint8_t)(EPS_XCP_CHECKSUM_MAX_BYTES >> 8),
                                        0,
                                        0};
    switch (c) {
    case BX_SHORT_UPLOAD:
        bx_push(short_upload, 8u);
        break;
    case BX_UPLOAD_MEAS:
        bx_xcp.mta = EPS_XCP_MEAS_BASE + EPS_XCP_MEAS_SIZE - 7u;
        bx_push(upload, 2u);
        break;
    case BX_DOWNLOAD:
        bx_xcp.mta = EPS_XCP_CAL_BASE + 4u;
        bx_push(download, 6u);
        break;
    case BX_COMMIT:
        bx_xcp.mta = EPS_XCP_CTRL_BASE;
        bx_push(commit, 3u);
        break;
    case BX_LOAD_TABLE:
        bx_xcp.mta = EPS_XCP_CTRL_BASE;
        bx_push(load, 3u);
        break;
    case BX_CHECKSUM:
        bx_xcp.mta = EPS_XCP_CAL_BASE;
        bx_push(checksum, 8u);
        break;
    case BX_CHECKSUM_TABLE:
    case BX_WORST:
        bx_xcp.mta = EPS_XCP_TABLES_BASE + EPS_XCP_TABLE_STRIDE; /* the non-uniform table */
        bx_push(checksum, 8u);
        break;
    default: /* BX_IDLE_NO_XCP, BX_IDLE, BX_DAQ: nothing */
        break;
    }
    bx_fake.now_us += 10000u;
}

#endif /* BENCH_XCP_CASES_H */
