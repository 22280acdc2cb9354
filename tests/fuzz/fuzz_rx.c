/*
 * fuzz_rx - libFuzzer target of both receive paths (SAT_SLIP_CMD and SAT_PARAM_WRITE) and of
 * the envelope of the steering torque: arbitrary frames (any id, flags, DLC, bytes, with or
 * without a correct CRC), valid commands and parameter writes with the host's next counter
 * (whole stage + commit sequences included), rx events, read errors, tx refusals, clock
 * jumps (backward, far forward, across the 2^32 wrap) and slow ticks, in arbitrary tick
 * patterns through eps_loop_tick().
 *
 * Beyond "no crash, no hang" (ASan/UBSan, libFuzzer's -timeout), every tick is checked by
 * the independent model of tests/firmware/eps_envelope_model.h (written from eps_loop.h,
 * eps_port.h, docs/protocol.md (implementation notes) and the DBC, with the bit-by-bit CRC of
 * eps_test_util.h); the harness aborts when the loop
 *  - answers a frame the model drops (E2E/DLC/RTR/FD), fails to answer an accepted one
 *    within the per-tick limit, or answers out of arrival order; or an answer differs from
 *    the model's in any byte (result code and its precedence, torque rounded once from the
 *    library's value, range flags, seq / param echo, ack result and value; commits become
 *    active at the end of their tick);
 *  - sends a frame with a bad CRC, a DLC other than 8, an unexpected id, or a counter that
 *    is not the previous one + 1 (mod 15) - refused frames included;
 *  - sends SAT_STATUS other than the model's (due time, state, e2e_errors, overload_drops,
 *    overruns, max_exec_us, protocol_version);
 *  - reads more or fewer rx entries than the drain rule allows (max_rx_per_tick);
 *  - reports a state or any eps_stats_t counter other than the model's (tx_full / tx_errors
 *    against what the port returned; cmds_answered / acks_answered / status_sent against
 *    the frames handed to tx);
 *  - breaks the envelope of eps_loop_steering_torque(): outside tracking a tick moves a
 *    wheel by more than ceil(ramp * period_us * periods / 1000) mN·m or away from its
 *    target, a run of non-tracking ticks travels more than the ramp earns over it, or the
 *    output steps (follows directly) without a valid answer reached by the ramp, or to
 *    anything but the last valid answer's torque; or the output differs from the model's.
 *
 * Input: byte 0 configures: bits 0..3 max_per_tick - 1 (1..16); bits 4..5 ramp (1000,
 * 100000, 1, 10000000 N·m/s; 1 N·m/s at 1 ms is 1 mN·m per period, the edge where eps_loop_init
 * once truncated its ramp bound, see test_DEFECT_ramp_max_periods_truncated); bits 6..7
 * profile: 0 = period 1000 us, timeout 20 ms, drain
 * bound = the fake's queue (512); 1 = as 0 with max_rx_per_tick 4; 2 = period 50 us, timeout
 * 1 ms; 3 = period 100000 us, timeout 250 ms, max_rx_per_tick 16. Then records of 12 bytes:
 *   [0] control: bits 0..2 EXT/RTR/FD flags, bit 3 write a correct CRC, bit 4 tick after this
 *       record, bits 5..7 clock step before that tick (0, 1, 499, 1000, 1000, 2500, 21000,
 *       150000 us)
 *   [1] id select: bits 0..1 = 0 -> 0x110, 1 -> 0x120, 2 -> 11-bit id from bits 2..4 and [2]
 *       (bits 2..4 = 7: an action, below), 3 -> 29-bit id from bits 2..7 and [2]
 *   [2] id low byte (selects 2, 3); the action for [1] & 0x1F == 0x1E: [2] & 7 =
 *       0 a valid SAT_SLIP_CMD with the host's next counter: model [4] & 15, slips FL [5..6],
 *         FR [7..8] (little-endian), param_set [9], seq [10]
 *       1 a whole parameter set staged (7 SAT_PARAM_WRITE op 0) and committed (op 2) on slot
 *         [4] & 15, values mapped into their ranges from [5..11] ([5] bit 7: theta_B <=
 *         theta_A, the commit is refused; [11] bit 7: K_t out of range, that stage refused)
 *       2 one SAT_PARAM_WRITE with the host's next counter: slot [4] & 15, param_id [5] % 9,
 *         op [6] (any: 4..255 unknown), value [7..10]
 *       3 [4] % 48 + 1 rx events, kinds from [5..11] in turn: the byte (2..6 the events of
 *         eps_port_rx_t, 7..255 values outside it), 0 and 1 read as EPS_PORT_RX_ERROR
 *       4 [4] read errors before the queue (the fake's rx_errors_pending)
 *       5 tx refusals: the next [4] % 40 tx calls refused ([5] bit 0: ERROR, else FULL);
 *         [6] & 3 = 1 / 2 / 3: from now on every tx OK / FULL / ERROR (0: unchanged)
 *       6 a tick after a clock jump of the signed 32-bit [4..7] us (backward, far ahead,
 *         across the wrap); the tick-after bit is then ignored
 *       7 every clock read advances by [4..5] us (execution time, overruns)
 *   [3] DLC (low 4 bits)
 *   [4..11] data
 * When the queue has no room for a record, ticks (step 1000 us) make room first. A final tick
 * runs after the last record. The clock starts at 0xFFFF0000 + [0] * 256 (the wrap is 65 ms
 * ahead at most).
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eps_envelope_model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static em_t H;

static void run_tick(uint32_t step)
{
    const char *why = em_tick(&H, H.now + step);
    if (why != NULL) {
        fprintf(stderr, "fuzz_rx: %s\n", why);
        abort();
    }
}

/* ticks until n more entries fit into the queue (the drain reads >= 1 per tick) */
static void make_room(uint32_t n)
{
    while (em_queue_room(&H) < (int)n) {
        run_tick(1000u);
    }
}

static int32_t span(uint8_t b, int32_t lo, int32_t hi)
{
    return lo + (int32_t)(((int64_t)(hi - lo) * b) / 255);
}

/* action 1: a plausible set on one slot, every value inside its range, then the commit */
static void stage_and_commit(const uint8_t *r)
{
    const uint8_t slot = (uint8_t)(r[4] & 0x0Fu);
    int32_t v[8];
    v[1] = 1000 * (1 + (int32_t)r[5] % 128) * (1 + (int32_t)(r[6] >> 4)); /* 1..2048 N·m/deg */
    v[2] = span(r[6], 100, 20000);
    v[3] = ((r[5] & 0x80u) != 0u) ? v[2] - (int32_t)(r[7] & 0x0Fu)
                                  : v[2] + 1 + span(r[7], 0, 45000 - v[2] - 1);
    v[4] = ((r[11] & 0x80u) != 0u) ? 4999 : span(r[8], 5000, 20000);
    v[5] = ((r[9] & 0x03u) == 0u) ? 0 : span(r[9], 1, 20000);
    v[6] = span(r[10], 1, 15000);
    v[7] = ((r[11] & 0x03u) == 0u) ? 0 : span(r[11], 1, 1000000);
    make_room(8u);
    for (uint8_t id = 1; id <= 7; id++) {
        (void)em_pw(&H, slot, id, (uint8_t)EPS_PARAM_WRITE_OP_STAGE, v[id]);
    }
    (void)em_pw(&H, slot, 0u, (uint8_t)EPS_PARAM_WRITE_OP_COMMIT, 0);
}

static void action(const uint8_t *r)
{
    switch (r[2] & 7u) {
    case 0:
        make_room(1u);
        (void)em_cmd(&H, (uint8_t)(r[4] & 0x0Fu), le16(&r[5]), le16(&r[7]), r[9], r[10]);
        break;
    case 1:
        stage_and_commit(r);
        break;
    case 2:
        make_room(1u);
        (void)em_pw(&H, (uint8_t)(r[4] & 0x0Fu), (uint8_t)(r[5] % 9u), r[6], le32(&r[7]));
        break;
    case 3: {
        const uint32_t n = r[4] % 48u + 1u;
        make_room(n);
        for (uint32_t i = 0; i < n; i++) {
            const uint8_t b = r[5u + i % 7u];
            (void)em_push_event(&H, (b < 2u) ? (uint8_t)EPS_PORT_RX_ERROR : b);
        }
        break;
    }
    case 4:
        em_rx_errors(&H, r[4]);
        break;
    case 5:
        H.fake.tx_refuse_next = r[4] % 40u;
        H.fake.tx_refuse_next_result = ((r[5] & 1u) != 0u) ? EPS_PORT_TX_ERROR : EPS_PORT_TX_FULL;
        if ((r[6] & 3u) != 0u) {
            static const eps_port_tx_t all[4] = {EPS_PORT_TX_OK, EPS_PORT_TX_OK, EPS_PORT_TX_FULL,
                                                 EPS_PORT_TX_ERROR};
            H.fake.tx_result = all[r[6] & 3u];
        }
        break;
    case 6:
        run_tick((uint32_t)le32(&r[4]));
        break;
    default:
        H.fake.advance_per_read_us = (uint32_t)r[4] | ((uint32_t)r[5] << 8);
        break;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const uint32_t steps[8] = {0, 1, 499, 1000, 1000, 2500, 21000, 150000};
    static const uint32_t ramps[4] = {1000u, 100000u, 1u, 10000000u};
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    cfg.max_rx_per_tick = EPS_FAKE_QUEUE;
    uint8_t c0 = 0u;
    if (size > 0) {
        c0 = data[0];
        data++;
        size--;
    }
    cfg.max_per_tick = (uint16_t)((c0 & 0x0Fu) + 1u);
    cfg.ramp_Nm_per_s = ramps[(c0 >> 4) & 3u];
    switch (c0 >> 6) {
    case 1:
        cfg.max_rx_per_tick = 4u;
        break;
    case 2:
        cfg.period_us = 50u;
        cfg.timeout_us = 1000u;
        break;
    case 3:
        cfg.period_us = 100000u;
        cfg.timeout_us = 250000u;
        cfg.max_rx_per_tick = 16u;
        break;
    default:
        break;
    }
    if (!em_start(&H, &cfg, 0xFFFF0000u + (uint32_t)c0 * 256u)) {
        abort();
    }

    for (; size >= 12; data += 12, size -= 12) {
        const uint8_t ctrl = data[0];
        const uint8_t sel = (uint8_t)(data[1] & 3u);
        if ((data[1] & 0x1Fu) == 0x1Eu) {
            action(data);
            if ((data[2] & 7u) == 6u) {
                continue;
            }
        } else {
            eps_can_frame_t f;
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
            make_room(1u);
            if (em_push(&H, &f) != 1) {
                abort();
            }
        }
        if ((ctrl & 0x10u) != 0u) {
            run_tick(steps[ctrl >> 5]);
        }
    }
    run_tick(1000u);
    return 0;
}
