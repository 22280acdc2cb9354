/* The steering torque envelope and the clock monitor of the loop, rule by rule, through the
 * fake port (docs/protocol.md: "The steering torque envelope", "States", notes 12, 17, 18,
 * 18b): the absolute limit whatever a model returns, the tracking slew, the end of tracking
 * when the function behind the output changes (a commit or table of the tracked slot, another
 * model, another set), one slot activation per tick, a stopped, backward, jumping or slow
 * clock. Every expected value is the rule's arithmetic at the configured rates, or a torque
 * of the paper's models from the library (sat_tire_eval on the built-in sets), which is what
 * the loop hands on. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_loop.h"
#include "eps_port_fake.h"
#include "eps_test_util.h"

#include "eps_loop_harness.h"

#define RAMP_STEP_MNM 1000   /* the default ramp, 1000 N·m/s, per 1 ms tick */
#define TRACK_STEP_MNM 10000 /* the default tracking slew, 10 000 N·m/s, per 1 ms tick */
#define LIMIT_MNM 3276700    /* the default limit */
#define N_MONITOR 40u        /* ceil(2 x 20 ms / 1 ms) */

static uint32_t now_t;

static eps_steer_torque_t out(void)
{
    return eps_loop_steering_torque(&loop);
}

/* one tick 1 ms after the previous one */
static void next_tick(void)
{
    now_t += 1000u;
    tick_at(now_t);
}

static int32_t absdiff(int32_t a, int32_t b)
{
    return (a > b) ? (a - b) : (b - a);
}

/* the library's torque of a built-in set (the loop's target for a valid answer) */
static int32_t lib_torque(uint32_t set, uint8_t model, int16_t slip_mdeg)
{
    sat_tire_t t;
    assert_int_equal(sat_tire_init(&t, &sat_builtin_params[set], NULL), SAT_OK);
    sat_torque_t m;
    assert_int_equal(sat_tire_eval(&t, model, slip_mdeg, &m), SAT_OK);
    return m.torque_mNm;
}

/* commands (model, slip, -slip, set) until the output has reached and tracks their torque:
 * at most `ticks` ticks, each moving by at most one ramp step */
static void reach(uint8_t model, int16_t slip, uint8_t set, uint32_t ticks)
{
    const int32_t want = lib_torque(set, model, slip);
    for (uint32_t k = 0u; k < ticks; k++) {
        const eps_steer_torque_t before = out();
        push_cmd(model, slip, (int16_t)-slip, set, 0);
        next_tick();
        assert_true(absdiff(out().fl_mNm, before.fl_mNm) <= RAMP_STEP_MNM);
        if ((out().fl_mNm == want) && (out().fr_mNm == -want)) {
            return;
        }
    }
    fail_msg("the output did not reach %d mN·m in %u ticks", (int)want, (unsigned)ticks);
}

/* commands (model, slip, -slip, set) until the output, ramping from where it is, has reached
 * `to` on the front left (-to on the front right): each tick exactly one ramp step toward it,
 * or what is left; returns the ticks it took (at most `most`) */
static uint32_t ramp_to(int32_t to, uint8_t model, int16_t slip, uint8_t set, uint32_t most)
{
    int32_t prev = out().fl_mNm;
    uint32_t ticks = 0u;
    while (prev != to) {
        push_cmd(model, slip, (int16_t)-slip, set, 5);
        next_tick();
        const int32_t want = (to > prev)
                                 ? ((prev + RAMP_STEP_MNM < to) ? prev + RAMP_STEP_MNM : to)
                                 : ((prev - RAMP_STEP_MNM > to) ? prev - RAMP_STEP_MNM : to);
        assert_int_equal(out().fl_mNm, want);
        assert_int_equal(out().fr_mNm, -want);
        prev = want;
        assert_true(++ticks <= most);
    }
    return ticks;
}

static int setup_limits(void **state)
{
    now_t = 0u;
    return setup(state);
}

/* ------------------------------------------------------------------------------------ */

/* The limit: the target is the answer clamped to it, the bus carries the answer as it is */
static void test_the_output_never_exceeds_the_limit(void **state)
{
    (void)state;
    cfg.torque_limit_mNm = 100000u; /* 100 N·m, below set 0's 489.5 N·m at 5° */
    start();
    for (uint32_t k = 0u; k < 300u; k++) {
        push_cmd(0, 5000, -5000, 0, (uint8_t)k);
        fake.tx_count = 0;
        next_tick();
        const int32_t want = ((int32_t)(k + 1u) * RAMP_STEP_MNM < 100000)
                                 ? (int32_t)(k + 1u) * RAMP_STEP_MNM
                                 : 100000;
        assert_int_equal(out().fl_mNm, want);
        assert_int_equal(out().fr_mNm, -want);
        assert_int_equal(le16(&sent(0x111, 0)[2]), 4895); /* the answer: 489.5 N·m */
    }
}

/* While tracking, each tick moves at most one period of the slew toward the answer */
static void test_tracking_follows_at_the_slew(void **state)
{
    (void)state;
    reach(0, 5000, 0, 600u);
    const int32_t m = lib_torque(0, 0, 5000); /* M_tmax 489.5 N·m */
    int32_t prev = out().fl_mNm;
    uint32_t k = 0u;
    while (prev != -m) {
        push_cmd(0, -5000, 5000, 0, 1);
        next_tick();
        const int32_t now = out().fl_mNm;
        const int32_t want = (prev - TRACK_STEP_MNM > -m) ? prev - TRACK_STEP_MNM : -m;
        assert_int_equal(now, want);
        assert_int_equal(out().fr_mNm, -now);
        prev = now;
        assert_true(++k <= 98u); /* 979 N·m at 10 N·m per tick */
    }
    assert_int_equal(k, 98u);
}

/* A slower slew: 1 N·m/s at 1 ms is 1 mN·m per tick while tracking */
static void test_a_slow_slew(void **state)
{
    (void)state;
    cfg.track_Nm_per_s = 1u;
    start();
    reach(0, 5000, 0, 600u);
    const int32_t at = out().fl_mNm;
    for (int32_t k = 1; k <= 50; k++) {
        push_cmd(0, 2500, -2500, 0, 1);
        next_tick();
        assert_int_equal(out().fl_mNm, at - k);
    }
}

/* A commit into the tracked slot of a set whose torque is beyond the limit: the output ramps
 * (one ramp step per tick) to the limit, then tracks again at the slew */
static void test_a_commit_into_the_tracked_slot_ramps(void **state)
{
    (void)state;
    reach(0, 5000, 0, 600u);
    /* C_theta 100 000 N·m/deg, K_t 2.0: M_tmax = 2 x 100 000 x 5 / 3 = 333 333 N·m */
    push_pw(0, 1, EPS_PARAM_WRITE_OP_STAGE, 100000000);
    push_pw(0, 4, EPS_PARAM_WRITE_OP_STAGE, 20000);
    push_pw(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    push_cmd(0, 5000, -5000, 0, 2);
    next_tick(); /* answered with the old set; the activation at the end of the tick */
    assert_int_equal(out().fl_mNm, 489500);
    assert_int_equal(loop.stats.activations, 1u);
    /* (3276.7 - 489.5) N·m at 1 N·m per tick */
    assert_int_equal(ramp_to(LIMIT_MNM, 0, 5000, 0, 2788u), 2788u);
    /* tracking again: at the slew, not the ramp */
    push_cmd(0, 0, 0, 0, 4);
    next_tick();
    assert_int_equal(out().fl_mNm, LIMIT_MNM - TRACK_STEP_MNM);
}

/* A commit of the tracked slot's own active set changes nothing: it keeps tracking */
static void test_a_commit_of_the_same_set_keeps_tracking(void **state)
{
    (void)state;
    reach(0, 5000, 0, 600u);
    push_pw(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    push_cmd(0, 5000, -5000, 0, 2);
    next_tick();
    assert_int_equal(loop.stats.activations, 0u);
    push_cmd(0, 0, 0, 0, 3);
    next_tick();
    assert_int_equal(out().fl_mNm, 489500 - TRACK_STEP_MNM);
}

/* A commit into another slot than the tracked one does not end tracking */
static void test_a_commit_into_another_slot_keeps_tracking(void **state)
{
    (void)state;
    reach(0, 5000, 0, 600u);
    push_pw(1, 1, EPS_PARAM_WRITE_OP_STAGE, 300000);
    push_pw(1, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    push_cmd(0, 5000, -5000, 0, 2);
    next_tick();
    assert_int_equal(loop.stats.activations, 1u);
    push_cmd(0, 0, 0, 0, 3);
    next_tick();
    assert_int_equal(out().fl_mNm, 489500 - TRACK_STEP_MNM);
}

/* Another model, or another set, at a constant slip: the output ramps to the new torque */
static void switch_ramps(uint8_t model0, uint8_t set0, uint8_t model1, uint8_t set1, int16_t slip)
{
    reach(model0, slip, set0, 3000u);
    const int32_t from = lib_torque(set0, model0, slip);
    const int32_t to = lib_torque(set1, model1, slip);
    assert_true(absdiff(from, to) > 100 * RAMP_STEP_MNM); /* a step the slew would allow */
    (void)ramp_to(to, model1, slip, set1, 5000u);
    /* and tracks again */
    push_cmd(model1, 0, 0, set1, 6);
    next_tick();
    assert_int_equal(absdiff(out().fl_mNm, to),
                     (absdiff(to, 0) < TRACK_STEP_MNM) ? absdiff(to, 0) : TRACK_STEP_MNM);
}

static void test_a_model_switch_at_12_degrees_ramps(void **state)
{
    (void)state;
    switch_ramps(0, 0, 2, 0, 12000);
}

static void test_a_set_switch_at_5_degrees_ramps(void **state)
{
    (void)state;
    switch_ramps(0, 0, 0, 1, 5000); /* 489.5 -> 979.0 N·m */
}

/* 16 commits of 16 slots in one tick: none activated at its end (it validated 16 sets), then
 * one per tick, in commit order; each slot answers result 2 (empty) until its activation */
static void test_one_activation_per_tick(void **state)
{
    (void)state;
    const int32_t v[8] = {0, 267000, 5000, 13000, 11000, 2250, 7000, 27000};
    for (uint8_t s = 2u; s < 16u; s++) {
        for (uint8_t id = 1u; id <= 7u; id++) {
            push_pw(s, id, EPS_PARAM_WRITE_OP_STAGE, v[id]);
        }
        next_tick();
    }
    push_pw(0, 1, EPS_PARAM_WRITE_OP_STAGE, 300000);
    push_pw(1, 1, EPS_PARAM_WRITE_OP_STAGE, 300000);
    next_tick();
    /* the commits of 15, 14, .., 2, then 0 and 1: 16 in one tick, each acknowledged at once */
    fake.tx_count = 0;
    for (uint8_t s = 15u; s >= 2u; s--) {
        push_pw(s, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    }
    push_pw(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    push_pw(1, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    next_tick();
    assert_int_equal(count_id(0x121), 16u);
    for (uint32_t i = 0u; i < 16u; i++) {
        assert_int_equal(sent(0x121, i)[3], EPS_PARAM_ACK_RESULT_OK);
    }
    assert_int_equal(loop.stats.activations, 0u); /* that tick's work was 16 validations */
    for (uint32_t k = 1u; k <= 16u; k++) {
        fake.tx_count = 0;
        for (uint8_t s = 2u; s < 16u; s++) {
            push_cmd(0, 1000, 1000, s, s);
        }
        next_tick();
        /* before this tick k - 1 slots were active: 15, 14, .., 17 - k */
        for (uint32_t i = 0u; i < 14u; i++) {
            const uint8_t *d = sent(0x111, i);
            const uint32_t s = d[6];
            assert_int_equal(d[7], ((15u - s) + 1u < k) ? 0 : 2);
        }
        assert_int_equal(loop.stats.activations, k);
    }
    assert_int_equal(eps_params_active(&loop.params, 0)->c_theta_mNm_per_deg, 300000);
    assert_int_equal(eps_params_active(&loop.params, 1)->c_theta_mNm_per_deg, 300000);
    next_tick();
    assert_int_equal(loop.stats.activations, 16u);
}

/* ------------------------------------------------------------------------------------ */
/* the clock monitor                                                                     */

static uint8_t status_state(uint32_t k)
{
    return (uint8_t)(sent(0x112, k)[1] >> 4);
}

/* A clock that stops while commands still arrive: NORMAL for N - 1 ticks, CLOCK_FAULT at the
 * N-th, then a ramp to 0 by tick count and SAT_STATUS every 100 ticks */
static void stopped_clock(int with_commands)
{
    reach(0, 5000, 0, 600u);
    const uint32_t frozen = now_t;
    int32_t prev = out().fl_mNm;
    uint32_t ticks = 0u;
    uint32_t status_ticks[8];
    uint32_t n_status = 0u;
    while (out().fl_mNm != 0) {
        if (with_commands) {
            push_cmd(0, 5000, -5000, 0, 7);
        }
        fake.tx_count = 0;
        tick_at(frozen);
        ticks++;
        if (ticks < N_MONITOR) {
            assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_NORMAL);
            assert_int_equal(out().fl_mNm, prev); /* no grid period: no travel */
        } else {
            assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_CLOCK_FAULT);
            assert_int_equal(out().fl_mNm, (prev > RAMP_STEP_MNM) ? prev - RAMP_STEP_MNM : 0);
        }
        if ((count_id(0x112) != 0u) && (n_status < 8u)) {
            assert_int_equal(status_state(0), EPS_STATUS_STATE_CLOCK_FAULT);
            status_ticks[n_status++] = ticks;
        }
        prev = out().fl_mNm;
        assert_true(ticks <= 5000u);
    }
    assert_int_equal(ticks, N_MONITOR + 489u); /* 489.5 N·m at 1 N·m per tick, from tick N */
    assert_int_equal(loop.stats.clock_faults, 1u);
    /* by tick count: 100 ticks apart (the first when 100 ticks had passed since the last) */
    assert_true(n_status >= 4u);
    for (uint32_t i = 1u; i < n_status; i++) {
        assert_int_equal(status_ticks[i] - status_ticks[i - 1u], 100u);
    }
}

static void test_a_stopped_clock_with_commands(void **state)
{
    (void)state;
    stopped_clock(1);
}

static void test_a_stopped_clock_without_commands(void **state)
{
    (void)state;
    stopped_clock(0);
}

/* A clock that runs backwards, or jumps forwards by 2^31 µs: CLOCK_FAULT at once, the ramp by
 * tick count; the clock usable again after N advancing ticks, and then a command returns the
 * state to NORMAL */
static void clock_jump(uint32_t jump)
{
    reach(0, 5000, 0, 600u);
    now_t += jump;
    uint32_t ticks = 0u;
    int32_t prev = out().fl_mNm;
    while (out().fl_mNm != 0) {
        next_tick();
        ticks++;
        assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_CLOCK_FAULT);
        assert_int_equal(out().fl_mNm, (prev > RAMP_STEP_MNM) ? prev - RAMP_STEP_MNM : 0);
        prev = out().fl_mNm;
        assert_true(ticks <= 1000u);
    }
    assert_int_equal(ticks, 490u);
    assert_int_equal(loop.stats.clock_faults, 1u);
    /* the clock has advanced for more than N ticks: the next command ends the fault */
    push_cmd(0, 5000, -5000, 0, 8);
    next_tick();
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_NORMAL);
    assert_int_equal(out().fl_mNm, RAMP_STEP_MNM);
}

static void test_a_clock_that_runs_10_s_backwards(void **state)
{
    (void)state;
    clock_jump(0u - 10000000u - 1000u);
}

static void test_a_clock_that_jumps_2_pow_31_forwards(void **state)
{
    (void)state;
    clock_jump(0x80000000u - 1000u);
}

/* While the clock is unusable commands are answered but the state stays CLOCK_FAULT; the
 * N-th advancing tick makes it usable, and a command in that tick returns it to NORMAL */
static void test_recovery_after_n_advancing_ticks(void **state)
{
    (void)state;
    push_cmd(0, 5000, -5000, 0, 1);
    next_tick();
    now_t -= 5000u; /* backwards: the fault tick, then N - 1 advancing ticks */
    for (uint32_t k = 1u; k <= N_MONITOR; k++) {
        push_cmd(0, 5000, -5000, 0, 2);
        fake.tx_count = 0;
        next_tick();
        assert_int_equal(count_id(0x111), 1u); /* answered */
        assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_CLOCK_FAULT);
        assert_int_equal(out().fl_mNm, 0);
    }
    push_cmd(0, 5000, -5000, 0, 3);
    next_tick(); /* the N-th advancing tick */
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_NORMAL);
    assert_int_equal(loop.stats.clock_faults, 1u);
}

/* A clock that advances but at a fraction of the tick rate: the backstop finds more than N
 * ticks without a command while the clock says the timeout has not passed: CLOCK_FAULT, and
 * the output ramps to 0 by tick count */
static void test_a_slow_clock_trips_the_backstop(void **state)
{
    (void)state;
    reach(0, 5000, 0, 600u);
    uint32_t ticks = 0u;
    while (eps_loop_state(&loop) == EPS_STATUS_STATE_NORMAL) {
        now_t += 10u; /* 10 µs per 1 ms tick */
        tick_at(now_t);
        ticks++;
        assert_true(ticks <= N_MONITOR + 1u);
    }
    assert_int_equal(ticks, N_MONITOR + 1u);
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_CLOCK_FAULT);
    int32_t prev = out().fl_mNm;
    for (uint32_t k = 0u; k < 10u; k++) {
        now_t += 10u;
        tick_at(now_t);
        assert_int_equal(out().fl_mNm, prev - RAMP_STEP_MNM);
        prev = out().fl_mNm;
    }
}

/* On time, the timeout is the clock's: TIMEOUT 21 ms after the last command, no clock fault */
static void test_the_timeout_on_time_is_no_clock_fault(void **state)
{
    (void)state;
    push_cmd(0, 5000, -5000, 0, 1);
    next_tick();
    for (uint32_t k = 0u; k < 21u; k++) {
        next_tick();
    }
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_TIMEOUT);
    for (uint32_t k = 0u; k < 100u; k++) {
        next_tick();
    }
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_TIMEOUT);
    assert_int_equal(loop.stats.clock_faults, 0u);
}

/* TIMEOUT from the limit reaches 0 within 3 277 ticks at the defaults */
static void test_timeout_from_the_limit(void **state)
{
    (void)state;
    /* set 2 with C_theta 100 000 N·m/deg: 183 333 N·m at 5°, beyond the limit */
    const int32_t v[8] = {0, 100000000, 5000, 13000, 11000, 0, 7000, 0};
    for (uint8_t id = 1u; id <= 7u; id++) {
        push_pw(2, id, EPS_PARAM_WRITE_OP_STAGE, v[id]);
    }
    push_pw(2, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    next_tick();
    uint32_t k = 0u;
    while (out().fl_mNm != LIMIT_MNM) {
        push_cmd(0, 5000, 5000, 2, 1);
        next_tick();
        assert_true(++k <= 3277u);
    }
    uint32_t ticks = 0u;
    while (out().fl_mNm != 0) {
        next_tick();
        assert_true(++ticks <= 3500u);
    }
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_TIMEOUT);
    assert_int_equal(ticks, 21u + 3277u - 1u); /* NORMAL for 20 ticks, then 3277 steps */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_the_output_never_exceeds_the_limit, setup_limits),
        cmocka_unit_test_setup(test_tracking_follows_at_the_slew, setup_limits),
        cmocka_unit_test_setup(test_a_slow_slew, setup_limits),
        cmocka_unit_test_setup(test_a_commit_into_the_tracked_slot_ramps, setup_limits),
        cmocka_unit_test_setup(test_a_commit_of_the_same_set_keeps_tracking, setup_limits),
        cmocka_unit_test_setup(test_a_commit_into_another_slot_keeps_tracking, setup_limits),
        cmocka_unit_test_setup(test_a_model_switch_at_12_degrees_ramps, setup_limits),
        cmocka_unit_test_setup(test_a_set_switch_at_5_degrees_ramps, setup_limits),
        cmocka_unit_test_setup(test_one_activation_per_tick, setup_limits),
        cmocka_unit_test_setup(test_a_stopped_clock_with_commands, setup_limits),
        cmocka_unit_test_setup(test_a_stopped_clock_without_commands, setup_limits),
        cmocka_unit_test_setup(test_a_clock_that_runs_10_s_backwards, setup_limits),
        cmocka_unit_test_setup(test_a_clock_that_jumps_2_pow_31_forwards, setup_limits),
        cmocka_unit_test_setup(test_recovery_after_n_advancing_ticks, setup_limits),
        cmocka_unit_test_setup(test_a_slow_clock_trips_the_backstop, setup_limits),
        cmocka_unit_test_setup(test_the_timeout_on_time_is_no_clock_fault, setup_limits),
        cmocka_unit_test_setup(test_timeout_from_the_limit, setup_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
