/* Fault injection into the loop through the fake port: transmit queue full for N ticks,
 * transmit errors (whole ticks and single frames), receive error bursts beyond
 * max_rx_per_tick, bus-off and recovery, the clock jumping forward (stall beyond the
 * timeout), backward, wrapping at 2^32 us, jumps that saturate the overrun counter, one tick
 * delayed beyond the timeout, a commit racing commands in the same tick, bursts at exactly
 * the per-tick limit.
 *
 * Every tick runs through eps_envelope_model.h (frames handed to tx, state, every counter,
 * the envelope of eps_loop_steering_torque). On top, each case asserts in its own terms:
 * no accepted command within the limit is lost (answered; a refused answer is counted in
 * tx_full / tx_errors and in cmds_answered), the output does not step outside tracking, the
 * fault is counted in the stats, and the loop is back to NORMAL and answering on the bus
 * when the fault ends. Expected values from the protocol and the paper: set 0 (VI-3) at
 * slip 5 deg is M_tmax = 1.1 * 267 * 5 / 3 = 489.5 N·m, (12)-(13). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps_envelope_model.h"

#define VI3_MTMAX_MNM 489500
#define VI3_MTMAX_DNM 4895

static em_t H;
static eps_config_t cfg;
static uint32_t T;  /* clock of the last tick */
static uint8_t seq; /* host's seq */

static int setup(void **state)
{
    (void)state;
    eps_loop_config_default(&cfg);
    cfg.ramp_Nm_per_s = 100000u; /* 100 N·m per 1 ms period: M_tmax in 5 ticks */
    seq = 0u;
    return 0;
}

static void start(uint32_t t0)
{
    assert_true(em_start(&H, &cfg, t0));
    T = t0 - cfg.period_us;
}

static void tick_at(uint32_t t)
{
    T = t;
    const char *why = em_tick(&H, t);
    if (why != NULL) {
        fail_msg("%s", why);
    }
}

static void tick(void)
{
    tick_at(T + cfg.period_us);
}

static const eps_stats_t *S(void)
{
    return eps_loop_stats(&H.loop);
}

static int32_t out_fl(void)
{
    return eps_loop_steering_torque(&H.loop).fl_mNm;
}

static eps_status_state_t loop_state(void)
{
    return eps_loop_state(&H.loop);
}

static void cmd5(void) /* set 0, model 0, +5 deg / -5 deg: +-M_tmax */
{
    assert_true(em_cmd(&H, 0u, 5000, -5000, 0u, seq++));
}

/* SAT_TORQUE frames the fake actually queued for the bus in the last tick */
static uint32_t on_bus(uint32_t id)
{
    uint32_t n = 0u;
    for (uint32_t i = 0; i < H.fake.tx_count; i++) {
        n += (H.fake.tx[i].id == id) ? 1u : 0u;
    }
    return n;
}

/* from anywhere: commands until the output follows M_tmax on set 0 */
static void track(void)
{
    for (int k = 0; k < 10000 && !(H.last.follow && out_fl() == VI3_MTMAX_MNM); k++) {
        cmd5();
        tick();
    }
    assert_true(H.last.follow);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
}

/* the fault has ended: one command per tick is answered on the bus, NORMAL, and the
 * output is back to following the answers */
static void recovers(void)
{
    H.fake.tx_result = EPS_PORT_TX_OK;
    H.fake.tx_refuse_next = 0u;
    for (int k = 0; k < 10000 && !(H.last.follow && out_fl() == VI3_MTMAX_MNM); k++) {
        const uint32_t before = S()->cmds_answered;
        cmd5();
        tick();
        assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
        if (H.q_count == 0u && H.rx_err_pending == 0u) {
            assert_int_equal(S()->cmds_answered, before + 1u);
            assert_int_equal(on_bus(EPS_ID_TORQUE), 1u);
        }
    }
    assert_true(H.last.follow);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM);
    assert_int_equal(le16(&H.tx[0].d[2]), VI3_MTMAX_DNM);
}

/* the output did not move more than the ramp earns in the tick's periods (outside tracking) */
static void no_step(int32_t before)
{
    const uint64_t bound = em_ceil_bound(&H, H.last.periods);
    assert_false(H.last.follow);
    assert_true((uint64_t)em_absdiff(out_fl(), before) <= bound);
}

/* -------------------------------------------------------------------------------------- */

static void test_tx_full_for_n_ticks(void **state)
{
    (void)state;
    start(1000u);
    track();
    const eps_stats_t s0 = *S();
    H.fake.tx_result = EPS_PORT_TX_FULL;
    uint32_t status = 0u;
    for (int k = 0; k < 150; k++) { /* 150 ms: SAT_STATUS due at least once */
        for (int i = 0; i < 3; i++) {
            assert_true(em_cmd(&H, 0u, (int16_t)(5000 - 10 * k), -5000, 0u, seq++));
        }
        tick();
        status += H.last.status ? 1u : 0u;
        assert_int_equal(H.last.answered_cmd, 3u); /* answered, though the port refused */
        assert_int_equal(on_bus(EPS_ID_TORQUE), 0u);
        assert_true(H.last.follow); /* valid answers: the output still follows them */
        assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
    }
    assert_true(status >= 1u);
    assert_int_equal(S()->cmds_answered - s0.cmds_answered, 450u);
    assert_int_equal(S()->tx_full - s0.tx_full, 450u + status);
    assert_int_equal(S()->status_sent - s0.status_sent, status);
    assert_int_equal(S()->tx_errors, s0.tx_errors);
    /* the queue has room again: answered on the bus; the counter shows the gap */
    recovers();
    const uint8_t ctr = (uint8_t)(H.tx[0].d[1] & 0x0Fu);
    assert_int_equal(ctr, (S()->cmds_answered - 1u) % 15u);
}

static void test_tx_errors_whole_ticks_and_single_frames(void **state)
{
    (void)state;
    start(5000u);
    track();
    const eps_stats_t s0 = *S();
    /* single frames: 16 answers in a tick, the first 5 refused */
    for (uint8_t i = 0; i < 16; i++) {
        cmd5();
    }
    H.fake.tx_refuse_next = 5u;
    H.fake.tx_refuse_next_result = EPS_PORT_TX_ERROR;
    tick();
    assert_int_equal(H.last.answered_cmd, 16u);
    assert_int_equal(on_bus(EPS_ID_TORQUE), 11u);
    assert_int_equal(S()->tx_errors - s0.tx_errors, 5u);
    assert_int_equal(S()->cmds_answered - s0.cmds_answered, 16u);
    /* whole ticks: every frame refused while degraded answers ramp the output down */
    const eps_stats_t s1 = *S();
    H.fake.tx_result = EPS_PORT_TX_ERROR;
    int32_t prev = out_fl();
    for (int k = 0; k < 8; k++) {
        assert_true(em_cmd(&H, 0u, 5000, -5000, 9u, seq++)); /* empty set: degraded */
        tick();
        no_step(prev);
        assert_int_equal(
            out_fl(), VI3_MTMAX_MNM - (k + 1) * 100000 > 0 ? VI3_MTMAX_MNM - (k + 1) * 100000 : 0);
        prev = out_fl();
    }
    assert_int_equal(out_fl(), 0);
    assert_int_equal(S()->tx_errors - s1.tx_errors, 8u + (S()->status_sent - s1.status_sent));
    assert_int_equal(S()->tx_full, s0.tx_full);
    recovers();
}

static void test_rx_error_burst_beyond_the_drain_bound(void **state)
{
    (void)state;
    cfg.max_rx_per_tick = 8u;
    start(0u);
    track();
    const eps_stats_t s0 = *S();
    /* 20 read errors (before the queue), then 30 events of every kind, with the host's
     * command of every millisecond queued behind them */
    em_rx_errors(&H, 20u);
    static const uint8_t kinds[] = {EPS_PORT_RX_BUS_ERROR, EPS_PORT_RX_OVERFLOW, EPS_PORT_RX_ERROR,
                                    0x99u, EPS_PORT_RX_BUS_ERROR};
    for (int i = 0; i < 30; i++) {
        assert_true(em_push_event(&H, kinds[i % 5]));
    }
    uint32_t sent = 0u;
    const int32_t held = out_fl();
    for (int k = 0; k < 12; k++) {
        cmd5();
        sent++;
        tick();
        /* the drain reads 8 per tick: 50 error reads take 6.25 ticks, commands wait */
        assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
        assert_int_equal(out_fl(), held);
    }
    assert_int_equal(H.q_count, 0u);
    assert_int_equal(S()->rx_errors - s0.rx_errors, 20u + 6u + 6u); /* pending, ERROR, 0x99 */
    assert_int_equal(S()->bus_errors - s0.bus_errors, 12u);
    assert_int_equal(S()->rx_overflows - s0.rx_overflows, 6u);
    assert_int_equal(S()->cmds_answered - s0.cmds_answered, sent); /* none lost */
    /* a storm long enough to hold the commands back beyond the timeout: TIMEOUT, the output
     * ramps to 0 (no step), and every command is answered once it is read */
    const eps_stats_t s1 = *S();
    for (int i = 0; i < 400; i++) {
        assert_true(em_push_event(&H, EPS_PORT_RX_BUS_ERROR));
    }
    sent = 0u;
    int32_t prev = out_fl();
    int timeout_seen = 0;
    for (int k = 0; k < 60; k++) {
        cmd5();
        sent++;
        tick();
        if (!H.last.follow) {
            no_step(prev);
        }
        prev = out_fl();
        timeout_seen |= (loop_state() == EPS_STATUS_STATE_TIMEOUT);
    }
    assert_true(timeout_seen);
    assert_int_equal(H.q_count, 0u);
    assert_int_equal(S()->bus_errors - s1.bus_errors, 400u);
    assert_int_equal(S()->cmds_answered - s1.cmds_answered, sent);
    recovers();
}

static void test_bus_off_and_recovery(void **state)
{
    (void)state;
    start(100u);
    track();
    const eps_stats_t s0 = *S();
    /* error warnings, then bus-off: nothing received, every transmission fails */
    assert_true(em_push_event(&H, EPS_PORT_RX_BUS_ERROR));
    assert_true(em_push_event(&H, EPS_PORT_RX_BUS_ERROR));
    assert_true(em_push_event(&H, EPS_PORT_RX_BUS_OFF));
    H.fake.tx_result = EPS_PORT_TX_ERROR;
    int32_t prev = out_fl();
    for (int k = 1; k <= 150; k++) {
        tick();
        assert_int_equal(S()->bus_off, 1u);
        if (k <= 20) {
            assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL); /* holds within the timeout */
            assert_int_equal(out_fl(), VI3_MTMAX_MNM);
        } else {
            assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
            no_step(prev);
        }
        prev = out_fl();
    }
    assert_int_equal(out_fl(), 0);
    assert_int_equal(S()->bus_errors - s0.bus_errors, 2u);
    assert_int_equal(S()->bus_off_events - s0.bus_off_events, 1u);
    assert_true(S()->status_sent > s0.status_sent);
    assert_int_equal(S()->tx_errors - s0.tx_errors, S()->status_sent - s0.status_sent);
    /* the controller is back: restarted, commands flow again */
    assert_true(em_push_event(&H, EPS_PORT_RX_BUS_RESTARTED));
    H.fake.tx_result = EPS_PORT_TX_OK;
    cmd5();
    tick();
    assert_int_equal(S()->bus_off, 0u);
    assert_int_equal(S()->bus_restarts - s0.bus_restarts, 1u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
    no_step(0); /* ramps back up from 0 */
    recovers();
}

static void test_clock_stall_beyond_the_timeout(void **state)
{
    (void)state;
    start(7000u);
    track();
    /* 30 ms without a tick and without a command: TIMEOUT, the stall's periods earn 30
     * periods of ramp (3000 N·m: the whole way to 0), 29 releases without a tick */
    uint32_t ov = S()->overruns;
    tick_at(T + 30000u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
    assert_int_equal(H.last.periods, 30u);
    no_step(VI3_MTMAX_MNM);
    assert_int_equal(S()->overruns - ov, 29u);
    recovers();
    /* the same stall at 1000 N·m/s: only 30 N·m of travel */
    cfg.ramp_Nm_per_s = 1000u;
    start(7000u);
    track();
    ov = S()->overruns;
    tick_at(T + 30000u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM - 30000);
    assert_int_equal(S()->overruns - ov, 29u);
    /* a stall of 10 s: one SAT_STATUS, the status grid restarts from that tick */
    const uint32_t st = S()->status_sent;
    tick_at(T + 10000000u);
    assert_int_equal(out_fl(), 0);
    assert_int_equal(S()->status_sent - st, 1u);
    tick_at(T + 99000u);
    assert_int_equal(S()->status_sent - st, 1u);
    tick_at(T + 1000u);
    assert_int_equal(S()->status_sent - st, 2u);
    recovers();
}

static void test_clock_backward(void **state)
{
    (void)state;
    start(50000u);
    track();
    /* 5 ms back, commands still flowing: NORMAL, the output follows the answers, no
     * period elapses until the clock is back on the grid, no overrun */
    const uint32_t ov = S()->overruns;
    const uint32_t base = T; /* the grid point of the last tick */
    const uint32_t t_back = base - 5000u;
    for (uint32_t k = 0; k < 5u; k++) {
        cmd5();
        tick_at(t_back + k * 1000u);
        assert_int_equal(H.last.periods, 0u);
        assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
        assert_true(H.last.follow);
        assert_int_equal(H.last.answered_cmd, 1u);
    }
    assert_int_equal(S()->overruns, ov);
    /* while ramping, a clock behind the grid earns no travel: the output waits */
    assert_true(em_cmd(&H, 0u, 5000, -5000, 9u, seq++)); /* degraded: ramp to 0 begins */
    tick_at(base + 1000u);
    assert_int_equal(H.last.periods, 1u);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM - 100000);
    const uint32_t t2 = T - 3000u;
    for (uint32_t k = 0; k < 3u; k++) {
        assert_true(em_cmd(&H, 0u, 5000, -5000, 0u, seq++)); /* valid again: ramps back */
        tick_at(t2 + k * 1000u);
        assert_int_equal(H.last.periods, 0u);
        assert_int_equal(out_fl(), VI3_MTMAX_MNM - 100000);
        assert_false(H.last.follow);
    }
    /* back without a command: modular time makes the gap to the last command huge, so
     * TIMEOUT at once (the safe state); the output does not move (0 periods) */
    tick_at(T - 1u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM - 100000);
    recovers();
}

static void test_clock_wraps_at_2_pow_32(void **state)
{
    (void)state;
    /* 3.5 ms before the wrap: commands across it, every one answered, no overrun */
    start(0xFFFFFFFFu - 3500u);
    track();
    const uint32_t st = S()->status_sent;
    for (int k = 0; k < 250; k++) {
        cmd5();
        tick();
        assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
        assert_int_equal(H.last.answered_cmd, 1u);
        assert_true(H.last.follow);
        assert_int_equal(H.last.periods, 1u);
    }
    assert_true(T < 1000000u); /* wrapped */
    assert_int_equal(S()->overruns, 0u);
    assert_int_equal(S()->status_sent - st, 2u); /* at start + 100 ms and + 200 ms */
    /* the timeout across the wrap: 20 ms after the last command still NORMAL, 21 ms TIMEOUT */
    start(0xFFFFFFFFu - 15500u);
    track();
    const uint32_t last = T;
    for (uint32_t k = 1; k <= 21u; k++) {
        tick();
        assert_int_equal(loop_state(),
                         (k <= 20u) ? EPS_STATUS_STATE_NORMAL : EPS_STATUS_STATE_TIMEOUT);
    }
    assert_true(T - last == 21000u && T < last);
    recovers();
    /* a stall across the wrap */
    start(0xFFFFFFFFu - 20000u);
    track();
    const uint32_t before = T;
    tick_at(T + 50000u);
    assert_true(T < before);
    assert_int_equal(H.last.periods, 50u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
    recovers();
}

static void test_clock_jumps_saturate_overruns(void **state)
{
    (void)state;
    /* at 50 us a jump of 2^31 - 1000 us skips 42949652 releases (from a grid point the
     * interval stays below 2^31 us, the documented limit): after 105 of them overruns
     * (since start, saturating) stops at UINT32_MAX, SAT_STATUS shows 255, and the loop
     * answers on; a command in every jump tick keeps it NORMAL and tracking */
    cfg.period_us = 50u;
    start(0u);
    track();
    for (int k = 0; k < 105; k++) {
        cmd5();
        tick_at(T + 0x7FFFFFFFu - 999u);
        assert_in_range(H.last.periods, 42949652u, 42949653u); /* the grid point nearest */
        assert_int_equal(H.last.answered_cmd, 1u);
        assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
        assert_true(H.last.follow);
    }
    assert_int_equal(S()->overruns, UINT32_MAX);
    uint32_t k = 0u;
    while (!H.last.status && k++ < 3000u) {
        cmd5();
        tick();
    }
    assert_true(H.last.status);
    assert_int_equal(H.tx[H.n_tx - 1u].d[4], 255u);
    recovers();
}

static void test_tick_delayed_beyond_the_timeout(void **state)
{
    (void)state;
    start(1000u);
    track();
    /* the host went on sending one command per ms while the tick was 25 ms late; it keeps
     * at most max_per_tick = 16 outstanding: all 16 are answered in the late tick, which
     * is NORMAL (they are accepted at its start) and follows the last answer */
    for (uint8_t i = 0; i < 16; i++) {
        assert_true(em_cmd(&H, 0u, (int16_t)(5000 - 100 * i), -5000, 0u, seq++));
    }
    const uint32_t ov = S()->overruns;
    tick_at(T + 25000u);
    assert_int_equal(H.last.answered_cmd, 16u);
    assert_int_equal(on_bus(EPS_ID_TORQUE), 16u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
    assert_true(H.last.follow);
    assert_int_equal(S()->overruns - ov, 24u);
    assert_int_equal(S()->overload_drops, 0u);
    /* 25 commands (beyond the limit): the first 16 answered in order, 9 counted */
    for (uint8_t i = 0; i < 25; i++) {
        assert_true(em_cmd(&H, 0u, 5000, -5000, 0u, (uint8_t)(100u + i)));
    }
    tick_at(T + 25000u);
    assert_int_equal(H.last.answered_cmd, 16u);
    for (uint32_t i = 0; i < 16u; i++) {
        assert_int_equal(H.tx[i].d[6], 100u + i);
    }
    assert_int_equal(S()->overload_drops, 9u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
    /* late without a command: TIMEOUT, at most 25 periods of ramp */
    tick_at(T + 25000u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
    no_step(VI3_MTMAX_MNM);
    recovers();
}

static void test_commit_racing_commands(void **state)
{
    (void)state;
    start(0u);
    track();
    const eps_stats_t s0 = *S();
    /* set 0 gets C_theta 534 N·m/deg (twice VI-3's) in the same tick as commands on it:
     * every answer of this tick uses the old set, the next tick's the new one */
    const int32_t vi3x2[8] = {0, 534000, 5000, 13000, 11000, 2250, 7000, 27000};
    cmd5();
    for (uint8_t id = 1; id <= 7; id++) {
        assert_true(em_pw(&H, 0u, id, EPS_PARAM_WRITE_OP_STAGE, vi3x2[id]));
        if (id == 4) {
            cmd5();
        }
    }
    assert_true(em_pw(&H, 0u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0));
    cmd5();
    tick();
    assert_int_equal(H.last.answered_cmd, 3u);
    assert_int_equal(H.last.answered_pw, 8u);
    assert_int_equal(H.last.commits_ok, 1u);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM);
    for (uint32_t i = 0; i < H.n_tx; i++) {
        if (H.tx[i].id == EPS_ID_TORQUE) {
            assert_int_equal(le16(&H.tx[i].d[2]), VI3_MTMAX_DNM);
        } else if (H.tx[i].id == EPS_ID_PARAM_ACK) {
            assert_int_equal(H.tx[i].d[3], EPS_PARAM_ACK_RESULT_OK);
        }
    }
    /* next tick: the new set; tracking, so the output follows the valid answer: 979 N·m */
    cmd5();
    tick();
    assert_true(H.last.follow);
    assert_int_equal(out_fl(), 2 * VI3_MTMAX_MNM);
    assert_int_equal(le16(&H.tx[0].d[2]), 2 * VI3_MTMAX_DNM);
    /* a free set (7) committed in the same tick as a command on it: that command is
     * degraded (set still empty), tracking ends, the output ramps (no step) */
    for (uint8_t id = 1; id <= 7; id++) {
        assert_true(em_pw(&H, 7u, id, EPS_PARAM_WRITE_OP_STAGE, vi3x2[id] / ((id == 1) ? 2 : 1)));
    }
    assert_true(em_pw(&H, 7u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0));
    assert_true(em_cmd(&H, 0u, 5000, -5000, 7u, seq++));
    int32_t prev = out_fl();
    tick();
    assert_int_equal(H.tx[8].d[7], EPS_TORQUE_RESULT_UNKNOWN_PARAM_SET);
    no_step(prev);
    assert_int_equal(out_fl(), 2 * VI3_MTMAX_MNM - 100000);
    /* next tick set 7 answers (VI-3 again): ramps from where it is, then follows */
    for (int k = 0; k < 6; k++) {
        prev = out_fl();
        assert_true(em_cmd(&H, 0u, 5000, -5000, 7u, seq++));
        tick();
        assert_int_equal(H.tx[0].d[7], EPS_TORQUE_RESULT_OK);
        if (!H.last.follow) {
            no_step(prev);
        }
    }
    assert_true(H.last.follow);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM);
    /* a refused commit (theta_B <= theta_A) racing a command: set 0 stays as it was */
    assert_true(em_pw(&H, 0u, 3u, EPS_PARAM_WRITE_OP_STAGE, 4000));
    assert_true(em_pw(&H, 0u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0));
    cmd5();
    tick();
    assert_int_equal(H.tx[1].d[3], EPS_PARAM_ACK_RESULT_SET_INCONSISTENT);
    cmd5();
    tick();
    assert_int_equal(le16(&H.tx[0].d[2]), 2 * VI3_MTMAX_DNM);
    assert_int_equal(S()->acks_answered - s0.acks_answered, 8u + 8u + 2u);
    /* VI-3 back on set 0, racing a command once more: the output follows the valid answers
     * (979 N·m this tick, from the old set; 489.5 N·m from the next) */
    assert_true(em_pw(&H, 0u, 1u, EPS_PARAM_WRITE_OP_STAGE, 267000));
    assert_true(em_pw(&H, 0u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0));
    cmd5();
    tick();
    assert_int_equal(out_fl(), 2 * VI3_MTMAX_MNM);
    recovers();
}

static void run_bursts(uint16_t limit)
{
    cfg.max_per_tick = limit;
    cfg.max_rx_per_tick = (uint16_t)(2u * limit); /* the drain bound exactly too */
    start(3000u);
    track();
    const eps_stats_t s0 = *S();
    /* exactly the limit of both kinds, every tick: nothing dropped */
    for (int k = 0; k < 40; k++) {
        for (uint16_t i = 0; i < limit; i++) {
            assert_true(em_cmd(&H, 0u, (int16_t)(5000 - i), -5000, 0u, seq++));
            assert_true(
                em_pw(&H, (uint8_t)(i % 2u), (uint8_t)(1u + i % 7u), EPS_PARAM_WRITE_OP_READ, 0));
        }
        tick();
        assert_int_equal(H.last.answered_cmd, limit);
        assert_int_equal(H.last.answered_pw, limit);
        assert_int_equal(on_bus(EPS_ID_TORQUE), limit);
        assert_int_equal(H.q_count, 0u);
        assert_true(H.last.follow);
    }
    assert_int_equal(S()->overload_drops, s0.overload_drops);
    assert_int_equal(S()->cmds_answered - s0.cmds_answered, 40u * limit);
    assert_int_equal(S()->acks_answered - s0.acks_answered, 40u * limit);
    /* one event ahead of them: the last frame waits for the next tick and is answered there */
    assert_true(em_push_event(&H, EPS_PORT_RX_BUS_ERROR));
    for (uint16_t i = 0; i < limit; i++) {
        cmd5();
    }
    for (uint16_t i = 0; i < limit; i++) {
        assert_true(em_pw(&H, 0u, 1u, EPS_PARAM_WRITE_OP_READ, 0));
    }
    tick();
    assert_int_equal(H.last.answered_cmd, limit);
    assert_int_equal(H.last.answered_pw, limit - 1u);
    tick();
    assert_int_equal(H.last.answered_pw, 1u);
    /* one beyond the limit: exactly one drop per kind, the first `limit` answered in order */
    const uint32_t od = S()->overload_drops;
    for (uint16_t i = 0; i <= limit; i++) {
        assert_true(em_cmd(&H, 0u, 5000, -5000, 0u, (uint8_t)(200u + i)));
    }
    tick();
    assert_int_equal(H.last.answered_cmd, limit);
    assert_int_equal(H.tx[limit - 1u].d[6], 200u + limit - 1u);
    assert_int_equal(S()->overload_drops - od, 1u);
    recovers();
}

static void test_bursts_at_exactly_the_limit(void **state)
{
    (void)state;
    run_bursts(16u);
    setup(NULL);
    run_bursts(1u);
    setup(NULL);
    run_bursts(5u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_tx_full_for_n_ticks, setup),
        cmocka_unit_test_setup(test_tx_errors_whole_ticks_and_single_frames, setup),
        cmocka_unit_test_setup(test_rx_error_burst_beyond_the_drain_bound, setup),
        cmocka_unit_test_setup(test_bus_off_and_recovery, setup),
        cmocka_unit_test_setup(test_clock_stall_beyond_the_timeout, setup),
        cmocka_unit_test_setup(test_clock_backward, setup),
        cmocka_unit_test_setup(test_clock_wraps_at_2_pow_32, setup),
        cmocka_unit_test_setup(test_clock_jumps_saturate_overruns, setup),
        cmocka_unit_test_setup(test_tick_delayed_beyond_the_timeout, setup),
        cmocka_unit_test_setup(test_commit_racing_commands, setup),
        cmocka_unit_test_setup(test_bursts_at_exactly_the_limit, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
