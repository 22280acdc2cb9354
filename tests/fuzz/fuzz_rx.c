/*
 * fuzz_rx - libFuzzer target of the receive path: arbitrary frames (any id, flags, DLC,
 * bytes, with or without a correct CRC) in arbitrary tick patterns through eps_tick().
 *
 * Beyond "no crash, no hang" (ASan/UBSan, libFuzzer's -timeout), the harness carries its own
 * model of the protocol's receiver rule (written from can-protocol.md, with the bit-by-bit CRC
 * of tests/firmware/eps_test_util.h) and aborts when the loop
 *  - answers a frame the model drops (E2E/DLC/RTR/FD), or fails to answer an accepted one
 *    within the per-tick limit, or answers out of arrival order (seq / param echo);
 *  - sends a frame with a bad CRC, a DLC other than 8, an unexpected id, or a counter that
 *    is not the previous one + 1 (mod 15);
 *  - reports e2e_errors / overload_drops / protocol_version / state in SAT_STATUS other
 *    than the model's.
 *
 * Input: byte 0 configures max_per_tick (1..16); then records of 12 bytes:
 *   [0] control: bits 0..2 EXT/RTR/FD flags, bit 3 write a correct CRC, bit 4 tick after this
 *       frame, bits 5..7 clock step before that tick (0, 1, 499, 1000, 1000, 2500, 21000,
 *       150000 µs)
 *   [1] id select: bits 0..1 = 0 -> 0x110, 1 -> 0x120, 2 -> 11-bit id from bits 2..4 and [2],
 *       3 -> 29-bit id from bits 2..7 and [2]
 *   [2] id low byte (selects 2, 3)
 *   [3] DLC (low 4 bits)
 *   [4..11] data
 * A final tick runs after the last record.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "eps/eps_loop.h"
#include "eps_port_fake.h"
#include "eps_test_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CHECK(c) \
    do { \
        if (!(c)) { \
            abort(); \
        } \
    } while (0)

typedef struct {
    uint8_t synced, last;
} model_rx_t;

/* the receiver rule of the spec: 1 = accepted */
static int model_accept(model_rx_t *m, uint16_t id, const uint8_t d[8])
{
    if (d[0] != ref_crc(id, d)) {
        return 0;
    }
    uint8_t c = (uint8_t)(d[1] & 0x0F);
    if (c == 15) {
        return 0;
    }
    if (!m->synced) {
        m->synced = 1;
        m->last = c;
        return 1;
    }
    int delta = ((int)c - (int)m->last + 15) % 15;
    if (delta == 0) {
        return 0;
    }
    m->last = c;
    return delta <= 3;
}

typedef struct {
    uint32_t id;
    uint8_t d[8];
} pending_t;

static eps_fake_port_t fake;
static eps_port_t port;
static eps_loop_t loop;
static pending_t expected[EPS_FAKE_QUEUE];

typedef struct {
    model_rx_t rx_cmd, rx_pw;
    uint32_t n_expected;
    uint32_t e2e_errors, overload;
    int any_cmd;
    uint8_t next_counter[3]; /* 0x111, 0x112, 0x121 */
    uint16_t max_per_tick;
    uint32_t now;
} model_t;

static model_t M;

static int tx_index(uint32_t id)
{
    return (id == 0x111) ? 0 : (id == 0x112) ? 1 : (id == 0x121) ? 2 : -1;
}

static void run_tick(uint32_t step)
{
    M.now += step;
    fake.now_us = M.now;
    eps_tick(&loop);
    CHECK(fake.rx_count == 0); /* max_rx_per_tick = the queue: everything was drained */

    /* the answers the model expects: the first max_per_tick of each kind, in order */
    uint32_t want_cmd = 0, want_pw = 0, got_cmd = 0, got_pw = 0, status = 0;
    pending_t want[EPS_FAKE_QUEUE];
    uint32_t n_want = 0;
    for (uint32_t i = 0; i < M.n_expected; i++) {
        int is_cmd = expected[i].id == 0x110;
        uint32_t *n = is_cmd ? &want_cmd : &want_pw;
        if (*n < M.max_per_tick) {
            (*n)++;
            want[n_want++] = expected[i];
        } else {
            M.overload++;
        }
    }
    uint32_t k = 0;
    for (uint32_t i = 0; i < fake.tx_count; i++) {
        const eps_can_frame_t *f = &fake.tx[i];
        int ti = tx_index(f->id);
        CHECK(ti >= 0);
        CHECK(f->flags == 0 && f->dlc == 8);
        CHECK(f->data[0] == ref_crc((uint16_t)f->id, f->data));
        CHECK((f->data[1] & 0x0F) == M.next_counter[ti]);
        M.next_counter[ti] = (uint8_t)((M.next_counter[ti] + 1) % 15);
        if (f->id == 0x112) {
            status++;
            CHECK(f->data[7] == 1);
            CHECK(f->data[5] == (M.e2e_errors > 255 ? 255 : M.e2e_errors));
            CHECK(f->data[6] == (M.overload > 255 ? 255 : M.overload));
            uint8_t st = (uint8_t)(f->data[1] >> 4);
            CHECK(M.any_cmd ? (st == EPS_STATE_NORMAL || st == EPS_STATE_TIMEOUT)
                            : (st == EPS_STATE_INIT));
            continue;
        }
        CHECK(k < n_want);
        const pending_t *w = &want[k++];
        if (f->id == 0x111) {
            got_cmd++;
            CHECK(w->id == 0x110);
            CHECK(f->data[6] == w->d[7]); /* seq echo */
            uint8_t result = f->data[7];
            CHECK(result <= 3);
            if (result != 0) {
                CHECK((f->data[1] & 0xF0) == 0x40); /* degraded, no range flags */
                CHECK(le16(&f->data[2]) == 0 && le16(&f->data[4]) == 0);
            }
            /* result precedence: unknown model, then unknown set; model 0 on set 0 or 1
             * (always valid sets, commits included) is OK */
            uint8_t model = (uint8_t)(w->d[1] >> 4);
            uint8_t set = w->d[6];
            if (model > 3) {
                CHECK(result == 1);
            } else if (set > 15) {
                CHECK(result == 2);
            } else if (set <= 1 && model == 0) {
                CHECK(result == 0);
            }
        } else {
            got_pw++;
            CHECK(w->id == 0x120);
            CHECK((f->data[1] >> 4) == (w->d[1] >> 4)); /* param_set echo */
            CHECK(f->data[2] == w->d[2]);               /* param_id echo */
            CHECK(f->data[3] <= 5);
            uint8_t op = w->d[3], pid = w->d[2];
            if (op > 3) {
                CHECK(f->data[3] == 5);
            } else if (op <= 1 && (pid < 1 || pid > 7)) {
                CHECK(f->data[3] == 1);
            }
            if (op != 1) {
                CHECK(memcmp(&f->data[4], &w->d[4], 4) == 0); /* value echo */
            }
        }
    }
    CHECK(k == n_want);
    CHECK(got_cmd == want_cmd && got_pw == want_pw);
    CHECK(status <= 1);
    eps_fake_clear_tx(&fake);
    M.n_expected = 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const uint32_t steps[8] = {0, 1, 499, 1000, 1000, 2500, 21000, 150000};
    memset(&M, 0, sizeof M);
    eps_fake_init(&fake, &port);
    eps_config_t cfg;
    eps_config_default(&cfg);
    cfg.max_rx_per_tick = EPS_FAKE_QUEUE;
    if (size > 0) {
        cfg.max_per_tick = (uint16_t)((data[0] & 0x0F) + 1);
        data++;
        size--;
    }
    M.max_per_tick = cfg.max_per_tick;
    CHECK(eps_init(&loop, &cfg, &port) == EPS_OK);

    for (; size >= 12; data += 12, size -= 12) {
        uint8_t ctrl = data[0];
        eps_can_frame_t f;
        uint8_t sel = (uint8_t)(data[1] & 3u);
        f.flags = (uint8_t)(ctrl & 7u);
        if (sel == 0) {
            f.id = 0x110;
        } else if (sel == 1) {
            f.id = 0x120;
        } else if (sel == 2) {
            f.id = ((uint32_t)((data[1] >> 2) & 7u) << 8) | data[2];
        } else {
            f.id = ((uint32_t)(data[1] >> 2) << 23) | ((uint32_t)data[2] << 3) | 0x0u;
            f.flags |= EPS_CAN_FLAG_EXT;
        }
        f.dlc = (uint8_t)(data[3] & 0x0Fu);
        memcpy(f.data, &data[4], 8);
        if ((ctrl & 0x08u) != 0u) {
            f.data[0] = ref_crc((uint16_t)(f.id & 0xFFFFu), f.data);
        }
        CHECK(eps_fake_push(&fake, &f) == 1);

        /* the model */
        int ours = ((f.flags & EPS_CAN_FLAG_EXT) == 0u) && (f.id == 0x110 || f.id == 0x120);
        if (ours) {
            if ((f.flags & (EPS_CAN_FLAG_RTR | EPS_CAN_FLAG_FD)) != 0u || f.dlc != 8u) {
                M.e2e_errors++;
            } else if (model_accept(f.id == 0x110 ? &M.rx_cmd : &M.rx_pw, (uint16_t)f.id,
                                    f.data)) {
                expected[M.n_expected].id = f.id;
                memcpy(expected[M.n_expected].d, f.data, 8);
                M.n_expected++;
                if (f.id == 0x110) {
                    M.any_cmd = 1;
                }
            } else {
                M.e2e_errors++;
            }
        }
        if ((ctrl & 0x10u) != 0u || fake.rx_count == EPS_FAKE_QUEUE) {
            run_tick(steps[ctrl >> 5]);
        }
    }
    run_tick(1000);
    return 0;
}
