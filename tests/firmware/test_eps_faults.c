/* Fault injection into the loop through the fake port: transmit queue full for N ticks,
 * transmit errors (whole ticks and single frames), receive error bursts beyond
 * max_rx_per_tick, bus-off and recovery, the clock jumping forward (stall beyond the
 * timeout), backward (CLOCK_FAULT), by 2^31 us, stopping with and without commands, wrapping
 * at 2^32 us, jumps that saturate the overrun counter, one tick delayed beyond the timeout, a
 * commit racing commands in the same tick, commits into the tracked slot, model and set
 * switches, the absolute limit, commits of 16 slots in one tick, bursts at exactly the
 * per-tick limit.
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
        /* after a clock fault: NORMAL with the first command once the clock is usable */
        assert_int_equal(loop_state(),
                         H.last.clock_bad ? EPS_STATUS_STATE_CLOCK_FAULT : EPS_STATUS_STATE_NORMAL);
        if (H.q_count == 0u && H.rx_err_pending == 0u) {
            assert_int_equal(S()->cmds_answered, before + 1u);
            assert_int_equal(on_bus(EPS_ID_TORQUE), 1u);
        }
    }
    assert_true(H.last.follow);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM);
    assert_int_equal(le16(&H.tx[0].d[2]), VI3_MTMAX_DNM);
}

/* the output did not move more than the ramp earns in the tick (outside tracking): k ramp
 * periods, k = min(periods, 2), or 1 while the clock is unusable */
static void no_step(int32_t before)
{
    const uint64_t bound = em_ceil_bound(&H, H.last.k);
    assert_true(H.last.k <= 2u);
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
    /* 30 ms without a tick and without a command: TIMEOUT, of the stall's 30 periods two
     * count (note 18): 200 N·m of ramp, 29 releases without a tick */
    uint32_t ov = S()->overruns;
    tick_at(T + 30000u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
    assert_int_equal(H.last.periods, 30u);
    assert_int_equal(H.last.k, 2u);
    no_step(VI3_MTMAX_MNM);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM - 200000);
    assert_int_equal(S()->overruns - ov, 29u);
    recovers();
    /* the same stall at 1000 N·m/s: 2 N·m of travel */
    cfg.ramp_Nm_per_s = 1000u;
    start(7000u);
    track();
    ov = S()->overruns;
    tick_at(T + 30000u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM - 2000);
    assert_int_equal(S()->overruns - ov, 29u);
    /* a stall of 10 s: one SAT_STATUS, the status grid restarts from that tick; 2 N·m more */
    const uint32_t st = S()->status_sent;
    tick_at(T + 10000000u);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM - 4000);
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
    /* 5 ms back, commands still flowing: the clock ran backwards (note 18b), CLOCK_FAULT at
     * once and counted; every command answered, the state stays; the output ramps to 0 by
     * tick count (one period, 100 N·m, per tick), no overrun while the clock is unusable */
    const uint32_t ov = S()->overruns;
    const uint32_t t_back = T - 5000u;
    int32_t prev = out_fl();
    for (uint32_t k = 0; k < 8u; k++) {
        cmd5();
        tick_at(t_back + k * 1000u);
        assert_int_equal(loop_state(), EPS_STATUS_STATE_CLOCK_FAULT);
        assert_int_equal(H.last.answered_cmd, 1u);
        assert_int_equal(le16(&H.tx[0].d[2]), VI3_MTMAX_DNM);
        no_step(prev);
        const int32_t want = VI3_MTMAX_MNM - (int32_t)(k + 1u) * 100000;
        assert_int_equal(out_fl(), (want > 0) ? want : 0);
        prev = out_fl();
    }
    assert_int_equal(S()->clock_faults, 1u);
    assert_int_equal(S()->overruns, ov);
    recovers();
    assert_int_equal(S()->clock_faults, 1u);
}

/* At the defaults (N = 40): recovery from CLOCK_FAULT needs 40 consecutive advancing ticks,
 * then a command; a command before that leaves the state as it is. */
static void test_recovery_after_n_good_ticks_and_a_command(void **state)
{
    (void)state;
    cfg.ramp_Nm_per_s = EPS_DEFAULT_RAMP_NM_PER_S;
    start(1000000u);
    track();
    tick_at(T - 10000000u); /* 10 s back */
    assert_int_equal(loop_state(), EPS_STATUS_STATE_CLOCK_FAULT);
    for (uint32_t k = 1; k <= 39u; k++) {
        cmd5(); /* answered, but the clock is not usable yet */
        tick();
        assert_int_equal(loop_state(), EPS_STATUS_STATE_CLOCK_FAULT);
    }
    tick_at(T); /* not advanced: the count of advancing ticks starts again */
    for (uint32_t k = 1; k <= 39u; k++) {
        tick();
        assert_int_equal(loop_state(), EPS_STATUS_STATE_CLOCK_FAULT);
    }
    tick(); /* the 40th advancing tick: usable, but no command yet */
    assert_int_equal(loop_state(), EPS_STATUS_STATE_CLOCK_FAULT);
    assert_true(H.last.clock_good);
    cmd5();
    tick();
    assert_int_equal(loop_state(), EPS_STATUS_STATE_NORMAL);
    assert_int_equal(S()->clock_faults, 1u);
    recovers();
}

/* Holding 489.5 N·m (set 0 at 5 deg: M_tmax = 1.1 * 267 * 5 / 3 N·m, (12)), the clock jumps
 * forward by exactly 2^31 us, by 2^31 + 7 us, or 10 s backward: each is a clock run backwards
 * (note 18b), CLOCK_FAULT, and without commands the output ramps to 0 within 1000 ticks, at
 * most two ramp steps (2 N·m at the defaults) per tick. */
static void test_clock_jumps_while_holding_mtmax(void **state)
{
    (void)state;
    static const uint32_t jumps[] = {0x80000000u, 0x80000007u, 0u - 10000000u};
    cfg.ramp_Nm_per_s = EPS_DEFAULT_RAMP_NM_PER_S;
    for (size_t j = 0; j < sizeof jumps / sizeof jumps[0]; j++) {
        start(123456u);
        track();
        const int32_t held = out_fl();
        tick_at(T + jumps[j]);
        assert_int_equal(loop_state(), EPS_STATUS_STATE_CLOCK_FAULT);
        assert_int_equal(S()->clock_faults, 1u);
        int32_t prev = held;
        uint32_t n = 1u;
        for (; n < 1000u && out_fl() != 0; n++) {
            assert_true(em_absdiff(out_fl(), prev) <= 2000u);
            prev = out_fl();
            tick();
        }
        assert_int_equal(out_fl(), 0);
        assert_true(n <= 1000u);
        assert_int_equal(loop_state(), EPS_STATUS_STATE_CLOCK_FAULT);
        recovers();
    }
}

/* From the limit (a set of M_tmax far beyond it: C_theta 100000 N·m/deg, theta_A 30 deg,
 * K_t 2: 2e6 N·m by (12)) at the defaults; commands until the output tracks the limit */
static void to_the_limit(void)
{
    static const int32_t big[8] = {0, 100000000, 30000, 45000, 20000, 0, 7000, 0};
    for (uint8_t id = 1; id <= 7; id++) {
        assert_true(em_pw(&H, 2u, id, EPS_PARAM_WRITE_OP_STAGE, big[id]));
    }
    assert_true(em_pw(&H, 2u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0));
    tick();
    for (int k = 0; k < 4000 && !(H.last.follow && out_fl() == (int32_t)cfg.torque_limit_mNm);
         k++) {
        assert_true(em_cmd(&H, 0u, 30000, -30000, 2u, seq++));
        tick();
    }
    assert_true(H.last.follow);
    assert_int_equal(out_fl(), (int32_t)cfg.torque_limit_mNm);
    assert_int_equal(eps_loop_steering_torque(&H.loop).fr_mNm, -(int32_t)cfg.torque_limit_mNm);
}

static void test_timeout_from_the_limit(void **state)
{
    (void)state;
    cfg.ramp_Nm_per_s = EPS_DEFAULT_RAMP_NM_PER_S;
    start(1000u);
    to_the_limit();
    uint32_t n = 0u;
    while (out_fl() != 0 && n < 3500u) {
        const int32_t prev = out_fl();
        tick();
        n++;
        if (!H.last.follow) {
            no_step(prev);
        }
    }
    assert_int_equal(out_fl(), 0);
    assert_true(n <= 3500u);
    assert_int_equal(loop_state(), EPS_STATUS_STATE_TIMEOUT);
    recovers();
}

/* the clock stops at the limit: NORMAL ends within 40 ticks (CLOCK_FAULT), the output
 * reaches 0 within 5000 ticks, SAT_STATUS goes out every 100 ticks while it is stopped */
static void stopped_clock(int with_commands)
{
    cfg.ramp_Nm_per_s = EPS_DEFAULT_RAMP_NM_PER_S;
    start(777u);
    to_the_limit();
    const uint32_t stopped = T;
    uint32_t n = 0u, last_status = 0u, statuses = 0u;
    int fault_at = 0;
    while (n < 5000u && (out_fl() != 0 || statuses < 3u)) {
        const int32_t prev = out_fl();
        if (with_commands) {
            assert_true(em_cmd(&H, 0u, 30000, -30000, 2u, seq++));
        }
        tick_at(stopped);
        n++;
        if (!H.last.follow) {
            no_step(prev);
        }
        if (fault_at == 0 && loop_state() == EPS_STATUS_STATE_CLOCK_FAULT) {
            fault_at = (int)n;
        }
        if (H.last.status && fault_at != 0) {
            if (statuses > 0u) {
                assert_int_equal(n - last_status, 100u);
            }
            statuses++;
            last_status = n;
            assert_int_equal(on_bus(EPS_ID_STATUS), 1u);
        }
    }
    assert_true(fault_at > 0 && fault_at <= 40);
    assert_int_equal(out_fl(), 0);
    assert_true(n <= 5000u);
    assert_true(statuses >= 3u);
    assert_int_equal(S()->clock_faults, 1u);
    recovers();
}

static void test_stopped_clock_with_commands(void **state)
{
    (void)state;
    stopped_clock(1);
}

static void test_stopped_clock_without_commands(void **state)
{
    (void)state;
    stopped_clock(0);
}

/* the limit holds with a set whose torque exceeds it: 300 N·m below set 0's 489.5 N·m; the
 * bus still carries the model's torque */
static void test_limit_below_the_set(void **state)
{
    (void)state;
    cfg.torque_limit_mNm = 300000u;
    start(0u);
    for (int k = 0; k < 10; k++) {
        cmd5();
        tick();
        assert_true(out_fl() <= 300000);
        assert_int_equal(le16(&H.tx[0].d[2]), VI3_MTMAX_DNM);
    }
    assert_true(H.last.follow);
    assert_int_equal(out_fl(), 300000);
    assert_int_equal(eps_loop_steering_torque(&H.loop).fr_mNm, -300000);
}

/* a commit into the tracked slot of a set with 10 x M_tmax (C_theta 2670 N·m/deg: 4895 N·m at
 * 5 deg, beyond the default limit): tracking ends with the activation, the output moves by at
 * most one ramp step (1 N·m at the defaults) per tick */
static void test_commit_of_10x_mtmax_into_the_tracked_slot(void **state)
{
    (void)state;
    cfg.ramp_Nm_per_s = EPS_DEFAULT_RAMP_NM_PER_S;
    start(0u);
    track();
    assert_true(em_pw(&H, 0u, 1u, EPS_PARAM_WRITE_OP_STAGE, 2670000));
    assert_true(em_pw(&H, 0u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0));
    cmd5();
    tick();
    assert_int_equal(S()->activations, 1u);
    for (int k = 1; k <= 300; k++) {
        const int32_t prev = out_fl();
        cmd5();
        tick();
        assert_int_equal(le16(&H.tx[0].d[2]), 32767); /* 4895 N·m: the bus code saturates */
        assert_false(H.last.follow);
        assert_int_equal(out_fl() - prev, 1000);
        assert_int_equal(out_fl(), VI3_MTMAX_MNM + k * 1000);
    }
}

/* model 0 -> 2 at 12 deg on set 0 (114.7 N·m by (14) -> 301.5 N·m by (5)) and set 0 -> 1 at
 * 5 deg (489.5 -> 979 N·m by (12)-(13)) at the defaults: each change ramps at 1 N·m per tick,
 * then the output tracks again */
static void switch_ramps_then_tracks(uint8_t m0, uint8_t s0, uint8_t m1, uint8_t s1, int16_t slip,
                                     int32_t from_lo, int32_t from_hi, int32_t to_lo, int32_t to_hi)
{
    for (int k = 0; k < 2000; k++) {
        assert_true(em_cmd(&H, m0, slip, slip, s0, seq++));
        tick();
        if (H.last.follow) {
            break;
        }
    }
    for (int k = 0; k < 3; k++) {
        assert_true(em_cmd(&H, m0, slip, slip, s0, seq++));
        tick();
    }
    assert_true(H.last.follow);
    assert_in_range(out_fl(), from_lo, from_hi);
    int ramped = 0;
    for (int k = 0; k < 2000; k++) {
        const int32_t prev = out_fl();
        assert_true(em_cmd(&H, m1, slip, slip, s1, seq++));
        tick();
        if (H.last.follow) {
            break;
        }
        ramped++;
        assert_true(em_absdiff(out_fl(), prev) <= 1000u);
    }
    assert_true(H.last.follow);
    assert_true(ramped > 100);
    assert_in_range(out_fl(), to_lo, to_hi);
}

static void test_model_and_set_switches_ramp_then_track(void **state)
{
    (void)state;
    cfg.ramp_Nm_per_s = EPS_DEFAULT_RAMP_NM_PER_S;
    start(0u);
    /* (14): 489.5 * (1 - (7/8)^2) = 114.727 N·m; (5): 0.1125 * (0.2925 * 0.7 * 27000 - 0.1 *
     * 2373.33 * 12) = 301.53 N·m (k_s = 2 * 267 / 0.225 N/deg, (10)), within model 2's table
     * error 10^-4 * 510.3 N·m */
    switch_ramps_then_tracks(0u, 0u, 2u, 0u, 12000, 114726, 114728, 301450, 301610);
    switch_ramps_then_tracks(0u, 0u, 0u, 1u, 5000, 489499, 489500, 978999, 979000);
}

/* 16 commits of 16 slots in one tick become active one per tick in commit order, from the
 * tick after it (note 12: none at the end of a tick that answered two or more commits): read
 * back with op 1 after each tick */
static void test_16_commits_in_one_tick(void **state)
{
    (void)state;
    start(0u);
    static const uint8_t order[16] = {9, 3, 15, 0, 7, 12, 1, 5, 14, 2, 11, 6, 8, 13, 4, 10};
    for (uint32_t i = 0; i < 16u; i++) {
        const int32_t v[8] = {0, 100000 + (int32_t)order[i] * 1000, 5000, 13000, 11000, 0, 7000, 0};
        for (uint8_t id = 1; id <= 7; id++) {
            assert_true(em_pw(&H, order[i], id, EPS_PARAM_WRITE_OP_STAGE, v[id]));
        }
        if ((i % 2u) == 1u) {
            tick(); /* 14 writes per tick */
        }
    }
    for (uint32_t i = 0; i < 16u; i++) {
        assert_true(em_pw(&H, order[i], 0u, EPS_PARAM_WRITE_OP_COMMIT, 0));
    }
    tick();
    assert_int_equal(H.last.commits_ok, 16u);
    assert_int_equal(S()->activations, 0u);
    for (uint32_t j = 1; j <= 17u; j++) {
        for (uint8_t s = 0; s < 16u; s++) {
            assert_true(em_pw(&H, s, 1u, EPS_PARAM_WRITE_OP_READ, 0));
        }
        tick();
        assert_int_equal(S()->activations, (j < 16u) ? j : 16u);
        for (uint32_t i = 0; i < 16u; i++) {
            const em_tx_t *a = &H.tx[order[i]];
            assert_int_equal(a->id, EPS_ID_PARAM_ACK);
            const int32_t want_new = 100000 + (int32_t)order[i] * 1000;
            if ((i + 1u) < j) { /* read in tick j: the j - 1 activated before it */
                assert_int_equal(a->d[3], EPS_PARAM_ACK_RESULT_OK);
                assert_int_equal(le32(&a->d[4]), want_new);
            } else if (order[i] < 2u) {
                assert_int_equal(le32(&a->d[4]), sat_builtin_params[order[i]].c_theta_mNm_per_deg);
            } else {
                assert_int_equal(a->d[3], EPS_PARAM_ACK_RESULT_SET_EMPTY);
            }
        }
    }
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
    /* next tick: the new set (979 N·m); its activation ended tracking (note 18): the output
     * ramps (100 N·m per tick here) and tracks again once it has reached it */
    cmd5();
    tick();
    assert_false(H.last.follow);
    assert_int_equal(out_fl(), VI3_MTMAX_MNM + 100000);
    assert_int_equal(le16(&H.tx[0].d[2]), 2 * VI3_MTMAX_DNM);
    for (int k = 2; k <= 5; k++) {
        cmd5();
        tick();
        assert_int_equal(out_fl(), (k < 5) ? VI3_MTMAX_MNM + k * 100000 : 2 * VI3_MTMAX_MNM);
    }
    assert_true(H.last.reached);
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
    /* VI-3 back on set 0, racing a command once more: 979 N·m this tick, from the old set,
     * while the output still ramps after the switch from set 7 back to set 0 */
    assert_true(em_pw(&H, 0u, 1u, EPS_PARAM_WRITE_OP_STAGE, 267000));
    assert_true(em_pw(&H, 0u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0));
    cmd5();
    prev = out_fl();
    tick();
    assert_int_equal(H.tx[2].id, EPS_ID_TORQUE); /* after the two acks */
    assert_int_equal(le16(&H.tx[2].d[2]), 2 * VI3_MTMAX_DNM);
    no_step(prev);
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
        cmocka_unit_test_setup(test_recovery_after_n_good_ticks_and_a_command, setup),
        cmocka_unit_test_setup(test_clock_jumps_while_holding_mtmax, setup),
        cmocka_unit_test_setup(test_timeout_from_the_limit, setup),
        cmocka_unit_test_setup(test_stopped_clock_with_commands, setup),
        cmocka_unit_test_setup(test_stopped_clock_without_commands, setup),
        cmocka_unit_test_setup(test_limit_below_the_set, setup),
        cmocka_unit_test_setup(test_commit_of_10x_mtmax_into_the_tracked_slot, setup),
        cmocka_unit_test_setup(test_model_and_set_switches_ramp_then_track, setup),
        cmocka_unit_test_setup(test_16_commits_in_one_tick, setup),
        cmocka_unit_test_setup(test_clock_wraps_at_2_pow_32, setup),
        cmocka_unit_test_setup(test_clock_jumps_saturate_overruns, setup),
        cmocka_unit_test_setup(test_tick_delayed_beyond_the_timeout, setup),
        cmocka_unit_test_setup(test_commit_racing_commands, setup),
        cmocka_unit_test_setup(test_bursts_at_exactly_the_limit, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
