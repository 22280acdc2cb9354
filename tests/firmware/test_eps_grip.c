/* Unit tests of the grip estimator's frames in eps_loop.c through the fake port (docs/protocol.md,
 * note 21, and SAT_VEHICLE_DYN / SAT_GRIP / SAT_VEHICLE_STEER): pairing by the sample tag, one
 * SAT_GRIP per pair, the receive rules of 0x140 and 0x142, the restarts (a stream broken for 3
 * periods, an E2E drop of either input, an input out of range, an unusable clock), the per-tick
 * limits, eps_loop_set_grip()'s results, and the steering torque untouched by all of it. Frames
 * are built and SAT_GRIP decoded byte by byte from the DBC's layout (firmware/can/sat_ecu.dbc);
 * the estimates expected are those of a second sat_grip_t fed the same samples (the library
 * called directly: what the loop must hand on), in the frame's scaling. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_loop.h"
#include "eps/eps_xcp.h"
#include "eps_port_fake.h"
#include "eps_test_util.h"
#include "sat/sat.h"
#include "sat/sat_grip.h"

#include "eps_loop_harness.h"
#include "../unit/sat_grip_car.h"

#define ID_DYN 0x140u
#define ID_GRIP 0x141u
#define ID_STEER 0x142u
#define PERIOD_US 10000u /* the vehicle frames' cycle (the DBC's GenMsgCycleTime) */

static uint8_t dyn_counter;
static uint8_t steer_counter;
static sat_grip_t estimator; /* the loop's (eps_loop_set_grip) */
static sat_grip_t reference; /* fed the same samples directly */
static uint8_t ref_started;  /* 0 until the reference's first sample */

/* the catalogue's passenger car, the estimator's default settings */
static const sat_grip_config_t vehicle = SAT_GRIP_PASSENGER_CAR;

/* one sample of both frames, in their raw units */
typedef struct {
    uint16_t speed_cmps;
    int16_t yaw_rate_cdegps, ay_mmps2, road_wheel_angle_mdeg, aligning_torque_dNm, ax_mmps2;
} sample_t;

/* A steady left turn at 20 m/s: a_y = 4 m/s^2, r = a_y / v = 0.2 rad/s = 11.46 deg/s, a road
 * wheel angle of 2 deg and 300 N·m on the front axle: inside every range of the estimator. */
static const sample_t turn = {2000, 1146, 4000, 2000, 3000, 0};

static int setup_grip(void **state)
{
    (void)state;
    eps_loop_config_default(&cfg);
    start();
    dyn_counter = 0;
    steer_counter = 0;
    ref_started = 0;
    return 0;
}

/* SAT_VEHICLE_DYN, byte by byte from the DBC: counter bits 8..11, sample 12..15, speed 16..31,
 * yaw_rate 32..47, ay 48..63 */
static void make_dyn(uint8_t d[8], uint8_t counter, uint8_t tag, const sample_t *s)
{
    d[1] = (uint8_t)((counter & 0x0Fu) | (uint8_t)(tag << 4));
    d[2] = (uint8_t)(s->speed_cmps & 0xFFu);
    d[3] = (uint8_t)(s->speed_cmps >> 8);
    d[4] = (uint8_t)((uint16_t)s->yaw_rate_cdegps & 0xFFu);
    d[5] = (uint8_t)((uint16_t)s->yaw_rate_cdegps >> 8);
    d[6] = (uint8_t)((uint16_t)s->ay_mmps2 & 0xFFu);
    d[7] = (uint8_t)((uint16_t)s->ay_mmps2 >> 8);
    ref_protect(ID_DYN, d);
}

/* SAT_VEHICLE_STEER: sample 12..15, road_wheel_angle 16..31, aligning_torque 32..47, ax 48..63 */
static void make_steer(uint8_t d[8], uint8_t counter, uint8_t tag, const sample_t *s)
{
    d[1] = (uint8_t)((counter & 0x0Fu) | (uint8_t)(tag << 4));
    d[2] = (uint8_t)((uint16_t)s->road_wheel_angle_mdeg & 0xFFu);
    d[3] = (uint8_t)((uint16_t)s->road_wheel_angle_mdeg >> 8);
    d[4] = (uint8_t)((uint16_t)s->aligning_torque_dNm & 0xFFu);
    d[5] = (uint8_t)((uint16_t)s->aligning_torque_dNm >> 8);
    d[6] = (uint8_t)((uint16_t)s->ax_mmps2 & 0xFFu);
    d[7] = (uint8_t)((uint16_t)s->ax_mmps2 >> 8);
    ref_protect(ID_STEER, d);
}

static void push_dyn(uint8_t tag, const sample_t *s)
{
    uint8_t d[8];
    make_dyn(d, dyn_counter, tag, s);
    dyn_counter = (uint8_t)((dyn_counter + 1u) % 15u);
    assert_int_equal(eps_fake_push8(&fake, ID_DYN, d), EPS_FAKE_OK);
}

static void push_steer(uint8_t tag, const sample_t *s)
{
    uint8_t d[8];
    make_steer(d, steer_counter, tag, s);
    steer_counter = (uint8_t)((steer_counter + 1u) % 15u);
    assert_int_equal(eps_fake_push8(&fake, ID_STEER, d), EPS_FAKE_OK);
}

static void push_pair(uint8_t tag, const sample_t *s)
{
    push_dyn(tag, s);
    push_steer(tag, s);
}

/* SAT_GRIP decoded from the DBC: counter 8..11, warning 12, past_peak 13, no_estimate 14,
 * reserved 15, mu_hat 16..31, grip_used 32..47, confidence 48..55, sample 56..63 */
typedef struct {
    uint8_t counter, warning, past_peak, no_estimate, reserved, confidence, sample;
    uint16_t mu_hat, grip_used;
} grip_t;

static grip_t grip(uint32_t k)
{
    const uint8_t *d = sent(ID_GRIP, k); /* DLC 8, no flags, the CRC of Data ID 0x141 */
    grip_t g;
    g.counter = (uint8_t)(d[1] & 0x0Fu);
    g.warning = (uint8_t)((d[1] >> 4) & 1u);
    g.past_peak = (uint8_t)((d[1] >> 5) & 1u);
    g.no_estimate = (uint8_t)((d[1] >> 6) & 1u);
    g.reserved = (uint8_t)(d[1] >> 7);
    g.mu_hat = (uint16_t)(d[2] | (d[3] << 8));
    g.grip_used = (uint16_t)(d[4] | (d[5] << 8));
    g.confidence = d[6];
    g.sample = d[7];
    return g;
}

/* What the loop must answer for the sample s (a sat_grip_t fed every sample the loop's got,
 * restarted where the loop restarts it): the frame's fields in its scaling. */
static grip_t expected(const sample_t *s, uint8_t tag, int restart)
{
    if (ref_started == 0u) {
        assert_int_equal(sat_grip_init(&reference, &sat_builtin_params[0], &vehicle), SAT_OK);
        ref_started = 1u;
    }
    if (restart) {
        sat_grip_restart(&reference);
    }
    const sat_grip_input_t in = {s->speed_cmps, s->yaw_rate_cdegps,       s->ay_mmps2,
                                 s->ax_mmps2,   s->road_wheel_angle_mdeg, s->aligning_torque_dNm};
    sat_grip_output_t out;
    const sat_status_t st = sat_grip_update(&reference, &in, &out);
    if (st != SAT_OK) {
        sat_grip_restart(&reference); /* the loop's rule for an input out of range */
    }
    grip_t g;
    memset(&g, 0, sizeof g);
    g.no_estimate = ((st != SAT_OK) || ((out.flags & SAT_GRIP_NO_ESTIMATE) != 0u)) ? 1u : 0u;
    if (g.no_estimate == 0u) {
        g.warning = ((out.flags & SAT_GRIP_WARNING) != 0u) ? 1u : 0u;
        g.past_peak = ((out.flags & SAT_GRIP_PAST_PEAK) != 0u) ? 1u : 0u;
        /* 0.001 -> 0.5 % (5 of 0.001), to nearest: the DBC's 0.5 %/bit */
        g.confidence = (uint8_t)((out.confidence_e3 + 2) / 5);
    }
    g.mu_hat = (uint16_t)out.mu_hat_e3;
    g.grip_used = (uint16_t)out.grip_used_e3;
    g.sample = tag;
    return g;
}

static void expect_grip(uint32_t k, const grip_t *want, uint8_t counter)
{
    const grip_t g = grip(k);
    assert_int_equal(g.counter, counter);
    assert_int_equal(g.reserved, 0);
    assert_int_equal(g.sample, want->sample); /* bits 4..7 of byte 7: 0 */
    assert_int_equal(g.no_estimate, want->no_estimate);
    assert_int_equal(g.warning, want->warning);
    assert_int_equal(g.past_peak, want->past_peak);
    assert_int_equal(g.mu_hat, want->mu_hat);
    assert_int_equal(g.grip_used, want->grip_used);
    assert_int_equal(g.confidence, want->confidence);
    if (g.no_estimate != 0u) {
        assert_int_equal(g.confidence, 0); /* never a made-up estimate */
    }
}

static void attach(void)
{
    assert_int_equal(eps_loop_set_grip(&loop, &estimator, &sat_builtin_params[0], &vehicle),
                     EPS_OK);
}

/* -------------------------------------------------------------------------------------- */

/* Without an estimator every pair is answered once, no_estimate, confidence 0, mu_hat and
 * grip_used 0 (nothing held yet), its tag echoed; the frame of the next tick is the next pair's. */
static void test_pair_answered_once_with_its_tag(void **state)
{
    (void)state;
    push_pair(5, &turn);
    tick_at(0);
    assert_int_equal(count_id(ID_GRIP), 1);
    const grip_t g = grip(0);
    assert_int_equal(g.counter, 0);
    assert_int_equal(g.sample, 5);
    assert_int_equal(g.no_estimate, 1);
    assert_int_equal(g.warning, 0);
    assert_int_equal(g.past_peak, 0);
    assert_int_equal(g.reserved, 0);
    assert_int_equal(g.mu_hat, 0);
    assert_int_equal(g.grip_used, 0);
    assert_int_equal(g.confidence, 0);
    assert_int_equal(eps_loop_stats(&loop)->grips_answered, 1);
    eps_fake_clear_tx(&fake);
    tick_at(1000);
    tick_at(2000);
    assert_int_equal(count_id(ID_GRIP), 0); /* answered once */
    /* every tag 0..15, the counter running 1..14, 0, 1 */
    for (uint8_t tag = 0; tag < 16u; tag++) {
        push_pair((uint8_t)(15u - tag), &turn);
        tick_at(PERIOD_US * (1u + tag));
        assert_int_equal(count_id(ID_GRIP), 1);
        assert_int_equal(grip(0).sample, 15u - tag);
        assert_int_equal(grip(0).counter, (1u + tag) % 15u);
        eps_fake_clear_tx(&fake);
    }
    /* a pair split over two ticks is answered in the tick of its second frame */
    push_steer(9, &turn);
    tick_at(200000);
    assert_int_equal(count_id(ID_GRIP), 0);
    push_dyn(9, &turn);
    tick_at(201000);
    assert_int_equal(count_id(ID_GRIP), 1);
    assert_int_equal(grip(0).sample, 9);
}

/* SAT_GRIP goes out after the tick's SAT_TORQUE and SAT_PARAM_ACK answers, in the order the
 * pairs completed. */
static void test_grip_after_the_answers_in_pair_order(void **state)
{
    (void)state;
    push_dyn(1, &turn);
    push_cmd(0, 5000, 5000, 0, 7);
    push_dyn(2, &turn);
    push_steer(2, &turn); /* completes 2 (dyn 1 was replaced by dyn 2) */
    push_pw(0, 1, EPS_PARAM_WRITE_OP_READ, 0);
    push_dyn(3, &turn);
    push_steer(3, &turn);
    tick_at(0);
    assert_int_equal(fake.tx_count, 5); /* SAT_STATUS, SAT_TORQUE, SAT_PARAM_ACK, 2 SAT_GRIP */
    assert_int_equal(fake.tx[0].id, 0x111);
    assert_int_equal(fake.tx[1].id, 0x121);
    assert_int_equal(fake.tx[2].id, ID_GRIP);
    assert_int_equal(fake.tx[3].id, ID_GRIP);
    assert_int_equal(fake.tx[4].id, 0x112);
    assert_int_equal(grip(0).sample, 2);
    assert_int_equal(grip(1).sample, 3);
}

/* A lone frame of either kind, or many of one kind, is not answered. */
static void test_lone_frame_not_answered(void **state)
{
    (void)state;
    push_dyn(4, &turn);
    tick_at(0);
    push_dyn(5, &turn);
    push_dyn(6, &turn);
    tick_at(PERIOD_US);
    assert_int_equal(count_id(ID_GRIP), 0);
    eps_fake_clear_tx(&fake);
    /* the other kind alone, with tags the waiting dyn (6) does not have */
    for (uint8_t tag = 7; tag < 12u; tag++) {
        push_steer(tag, &turn);
        tick_at(PERIOD_US * tag);
    }
    assert_int_equal(count_id(ID_GRIP), 0);
    assert_int_equal(eps_loop_stats(&loop)->grips_answered, 0);
    assert_int_equal(eps_loop_stats(&loop)->e2e_errors, 0);
}

/* Different tags do not pair; a frame replaces the waiting one of its kind, so the later of
 * two dyn pairs with the steer of its own tag. */
static void test_tag_mismatch(void **state)
{
    (void)state;
    push_dyn(3, &turn);
    push_steer(4, &turn);
    tick_at(0);
    assert_int_equal(count_id(ID_GRIP), 0);
    push_dyn(4, &turn); /* pairs with the waiting steer 4 */
    tick_at(1000);
    assert_int_equal(count_id(ID_GRIP), 1);
    assert_int_equal(grip(0).sample, 4);
    eps_fake_clear_tx(&fake);
    push_steer(3, &turn); /* dyn 3 was replaced by dyn 4, itself used up: nothing waits */
    tick_at(2000);
    assert_int_equal(count_id(ID_GRIP), 0);
    /* a pair uses both frames: a second steer of the same tag does not pair again */
    push_dyn(3, &turn);
    tick_at(3000);
    assert_int_equal(count_id(ID_GRIP), 1);
    push_steer(3, &turn);
    tick_at(4000);
    assert_int_equal(count_id(ID_GRIP), 1);
}

/* A waiting frame pairs with a partner read up to EPS_GRIP_STALE_US = 30 ms (3 periods) after
 * it, not later. */
static void test_waiting_frame_expires_after_3_periods(void **state)
{
    (void)state;
    assert_int_equal(EPS_GRIP_STALE_US, 3u * PERIOD_US);
    push_dyn(1, &turn);
    tick_at(0);
    push_steer(1, &turn);
    tick_at(30000); /* 30 ms later: still pairs */
    assert_int_equal(count_id(ID_GRIP), 1);
    eps_fake_clear_tx(&fake);
    push_dyn(2, &turn);
    tick_at(40000);
    push_steer(2, &turn);
    tick_at(70001); /* 30.001 ms later: too old */
    assert_int_equal(count_id(ID_GRIP), 0);
    push_dyn(2, &turn); /* the steer now waits and pairs with this one */
    tick_at(71000);
    assert_int_equal(count_id(ID_GRIP), 1);
}

/* With an estimator: the first pair seeds it (no_estimate), the following ones are estimates
 * equal to the library's on the same samples; a pair more than 30 ms after the previous one
 * restarts it (no_estimate, the restart counted), 30 ms after it does not. */
static void test_stale_stream_restarts(void **state)
{
    (void)state;
    attach();
    uint32_t t = 0u;
    uint8_t counter = 0u;
    for (uint8_t k = 0; k < 5u; k++) {
        push_pair(k, &turn);
        tick_at(t);
        const grip_t want = expected(&turn, k, 0);
        assert_int_equal(want.no_estimate, (k == 0u) ? 1 : 0); /* seeded by the first */
        expect_grip(0, &want, counter++);
        eps_fake_clear_tx(&fake);
        t += PERIOD_US;
    }
    t += 2u * PERIOD_US; /* two pairs missing: 30 ms after the last, no restart */
    push_pair(5, &turn);
    tick_at(t - PERIOD_US);
    const grip_t after_30 = expected(&turn, 5, 0);
    assert_int_equal(after_30.no_estimate, 0);
    expect_grip(0, &after_30, counter++);
    eps_fake_clear_tx(&fake);
    assert_int_equal(eps_loop_stats(&loop)->grip_restarts, 0);
    /* three missing: 40 ms, more than 3 periods without a complete pair */
    t += 3u * PERIOD_US;
    push_pair(6, &turn);
    tick_at(t);
    const grip_t after_40 = expected(&turn, 6, 1);
    assert_int_equal(after_40.no_estimate, 1);
    expect_grip(0, &after_40, counter++);
    assert_int_equal(eps_loop_stats(&loop)->grip_restarts, 1);
    eps_fake_clear_tx(&fake);
    /* and the next pair estimates again */
    t += PERIOD_US;
    push_pair(7, &turn);
    tick_at(t);
    const grip_t again = expected(&turn, 7, 0);
    assert_int_equal(again.no_estimate, 0);
    expect_grip(0, &again, counter);
}

/* The kinds of E2E drop of either input (bad CRC, counter 15, a repeat, a counter jump, DLC 7
 * and 9, RTR, FD): counted in e2e_errors, never paired, and the next complete pair restarts the
 * estimator (no_estimate); the pair after it estimates. */
static void test_e2e_error_on_either_input_restarts(void **state)
{
    (void)state;
    attach();
    uint32_t t = 0u;
    uint8_t tag = 0u;
    uint8_t counter = 0u;
    uint32_t errors = 0u;
    uint32_t restarts = 0u;
    for (int k = 0; k < 3; k++) { /* seeded and estimating */
        push_pair(tag, &turn);
        tick_at(t);
        const grip_t want = expected(&turn, tag, 0);
        expect_grip(0, &want, counter++);
        eps_fake_clear_tx(&fake);
        tag = (uint8_t)((tag + 1u) & 0x0Fu);
        t += PERIOD_US;
    }
    for (uint32_t kind = 0; kind < 16u; kind++) {
        const uint32_t id = ((kind & 1u) == 0u) ? ID_DYN : ID_STEER;
        uint8_t *const ctr = (id == ID_DYN) ? &dyn_counter : &steer_counter;
        /* the bad frame, of tag `tag`, its partner good */
        eps_can_frame_t f;
        memset(&f, 0, sizeof f);
        f.id = id;
        f.dlc = 8u;
        uint8_t c = *ctr;
        switch (kind >> 1) {
        case 0u: /* CRC wrong */
            break;
        case 1u: /* counter 15 */
            c = 15u;
            break;
        case 2u: /* a repeat of the last accepted counter */
            c = (uint8_t)((*ctr + 14u) % 15u);
            break;
        case 3u: /* a jump: delta 5 (the receiver resynchronises on it) */
            c = (uint8_t)((*ctr + 4u) % 15u);
            *ctr = (uint8_t)((c + 1u) % 15u);
            break;
        case 4u:
            f.dlc = 7u;
            break;
        case 5u:
            f.dlc = 9u;
            break;
        case 6u:
            f.flags = EPS_CAN_FLAG_RTR;
            break;
        default:
            f.flags = EPS_CAN_FLAG_FD;
            break;
        }
        if (id == ID_DYN) {
            make_dyn(f.data, c, tag, &turn);
        } else {
            make_steer(f.data, c, tag, &turn);
        }
        if ((kind >> 1) == 0u) {
            f.data[0] ^= 0x01u;
        }
        if (id == ID_DYN) {
            assert_int_equal(eps_fake_push(&fake, &f), EPS_FAKE_OK);
            push_steer(tag, &turn);
        } else {
            push_dyn(tag, &turn);
            assert_int_equal(eps_fake_push(&fake, &f), EPS_FAKE_OK);
        }
        tick_at(t);
        errors++;
        assert_int_equal(eps_loop_stats(&loop)->e2e_errors, errors);
        assert_int_equal(count_id(ID_GRIP), 0); /* the dropped frame completes nothing */
        t += PERIOD_US;
        tag = (uint8_t)((tag + 1u) & 0x0Fu);
        /* the next pair: restarted */
        push_pair(tag, &turn);
        tick_at(t);
        restarts++;
        const grip_t restarted = expected(&turn, tag, 1);
        assert_int_equal(restarted.no_estimate, 1);
        expect_grip(0, &restarted, counter);
        counter = (uint8_t)((counter + 1u) % 15u);
        assert_int_equal(eps_loop_stats(&loop)->grip_restarts, restarts);
        eps_fake_clear_tx(&fake);
        t += PERIOD_US;
        tag = (uint8_t)((tag + 1u) & 0x0Fu);
        /* and the one after it estimates */
        push_pair(tag, &turn);
        tick_at(t);
        const grip_t next = expected(&turn, tag, 0);
        assert_int_equal(next.no_estimate, 0);
        expect_grip(0, &next, counter);
        counter = (uint8_t)((counter + 1u) % 15u);
        eps_fake_clear_tx(&fake);
        t += PERIOD_US;
        tag = (uint8_t)((tag + 1u) & 0x0Fu);
    }
    /* a lost frame (counter step 2) is accepted, no restart */
    dyn_counter = (uint8_t)((dyn_counter + 1u) % 15u);
    push_pair(tag, &turn);
    tick_at(t);
    const grip_t lost = expected(&turn, tag, 0);
    assert_int_equal(lost.no_estimate, 0);
    expect_grip(0, &lost, counter);
    assert_int_equal(eps_loop_stats(&loop)->lost_frames, 1);
    assert_int_equal(eps_loop_stats(&loop)->grip_restarts, restarts);
}

/* An input outside the estimator's range (docs/grip.md step 1): no_estimate with the held
 * mu_hat and grip_used, confidence 0, the estimator restarted (the next pair seeds it); the
 * ends of the ranges are inside. */
static void test_out_of_range_inputs(void **state)
{
    (void)state;
    attach();
    sample_t bad[6];
    sample_t edge[6];
    for (size_t i = 0; i < 6u; i++) {
        bad[i] = turn;
        edge[i] = turn;
    }
    bad[0].speed_cmps = 10001; /* 100.01 m/s */
    edge[0].speed_cmps = 10000;
    bad[1].yaw_rate_cdegps = -18001; /* 180.01 deg/s */
    edge[1].yaw_rate_cdegps = -18000;
    bad[2].ay_mmps2 = 20001; /* 20.001 m/s^2 */
    edge[2].ay_mmps2 = 20000;
    bad[3].ax_mmps2 = -20001;
    edge[3].ax_mmps2 = -20000;
    bad[4].aligning_torque_dNm = INT16_MIN; /* -3276.8 N·m: beyond |M| <= 3276.7 */
    edge[4].aligning_torque_dNm = -32767;
    bad[5].yaw_rate_cdegps = 18001;
    edge[5].yaw_rate_cdegps = 18000;
    uint32_t t = 0u;
    uint8_t counter = 0u;
    uint8_t tag = 0u;
    uint32_t restarts = 0u;
    grip_t last;
    memset(&last, 0, sizeof last);
    for (size_t i = 0; i < 6u; i++) {
        for (int k = 0; k < 3; k++) { /* (re)seeded and estimating on the range's end */
            const sample_t *s = (k == 0) ? &turn : &edge[i];
            push_pair(tag, s);
            tick_at(t);
            const grip_t want = expected(s, tag, 0);
            if (k == 2) {
                assert_int_equal(want.no_estimate, 0); /* the end is inside */
            }
            expect_grip(0, &want, counter);
            last = grip(0);
            counter = (uint8_t)((counter + 1u) % 15u);
            eps_fake_clear_tx(&fake);
            t += PERIOD_US;
            tag = (uint8_t)((tag + 1u) & 0x0Fu);
        }
        const grip_t before = last;
        push_pair(tag, &bad[i]);
        tick_at(t);
        restarts++;
        const grip_t want = expected(&bad[i], tag, 0);
        assert_int_equal(want.no_estimate, 1);
        expect_grip(0, &want, counter);
        assert_int_equal(grip(0).mu_hat, before.mu_hat); /* held */
        assert_int_equal(grip(0).grip_used, before.grip_used);
        assert_int_equal(eps_loop_stats(&loop)->grip_restarts, restarts);
        counter = (uint8_t)((counter + 1u) % 15u);
        eps_fake_clear_tx(&fake);
        t += PERIOD_US;
        tag = (uint8_t)((tag + 1u) & 0x0Fu);
        /* restarted: the next (good) pair seeds */
        push_pair(tag, &turn);
        tick_at(t);
        const grip_t seed = expected(&turn, tag, 0);
        assert_int_equal(seed.no_estimate, 1);
        expect_grip(0, &seed, counter);
        counter = (uint8_t)((counter + 1u) % 15u);
        eps_fake_clear_tx(&fake);
        t += PERIOD_US;
        tag = (uint8_t)((tag + 1u) & 0x0Fu);
    }
}

/* A stream of varied samples (speeds, turns left and right, torques below and beyond the
 * linear torque): every SAT_GRIP's bytes as the DBC lays them out, the library's estimate in
 * the frame's scaling, the counter wrapping 14 -> 0. */
static void test_grip_bytes_per_the_dbc(void **state)
{
    (void)state;
    attach();
    uint32_t t = 0u;
    for (uint32_t k = 0; k < 200u; k++) {
        const int32_t side = ((k / 50u) % 2u == 0u) ? 1 : -1;
        const int32_t ay = (int32_t)(500u + (k % 50u) * 100u);  /* 0.5 .. 5.4 m/s^2 */
        const uint16_t v = (uint16_t)(2000u + (k % 7u) * 400u); /* 20 .. 44 m/s */
        sample_t s;
        s.speed_cmps = v;
        /* r = a_y / v in 0.01 deg/s: a_y [mm/s^2] / v [cm/s] * 0.1 rad/s = 5729.6 * a_y / v */
        s.yaw_rate_cdegps = (int16_t)(side * ((ay * 5730) / (int32_t)v));
        s.ay_mmps2 = (int16_t)(side * ay);
        s.road_wheel_angle_mdeg = (int16_t)(side * (500 + ay / 2));
        s.aligning_torque_dNm = (int16_t)(side * (200 + (int32_t)(k % 13u) * 300));
        s.ax_mmps2 = (int16_t)((int32_t)(k % 5u) * 400 - 800);
        const uint8_t tag = (uint8_t)(k & 0x0Fu);
        push_pair(tag, &s);
        tick_at(t);
        const grip_t want = expected(&s, tag, 0);
        expect_grip(0, &want, (uint8_t)(k % 15u));
        const uint8_t *d = sent(ID_GRIP, 0);
        assert_int_equal(d[0], ref_crc(ID_GRIP, d)); /* E2E Profile 1, Data ID 0x141 */
        assert_int_equal(d[7] >> 4, 0);
        assert_true(d[6] <= 200u); /* confidence 0..100 % */
        eps_fake_clear_tx(&fake);
        t += PERIOD_US;
    }
    assert_int_equal(eps_loop_stats(&loop)->grips_answered, 200);
    assert_int_equal(eps_loop_stats(&loop)->grip_restarts, 0);
}

/* The steering torque output (and every SAT_TORQUE) is the same with and without a stream of
 * grip frames (good pairs, lone and bad frames, bursts), in every state the commands drive. */
static void test_steering_torque_untouched(void **state)
{
    (void)state;
    static eps_fake_port_t fake_b;
    static eps_port_t port_b;
    static eps_loop_t loop_b;
    eps_fake_init(&fake_b, &port_b);
    assert_int_equal(eps_loop_init(&loop_b, &cfg, &port_b), EPS_OK);
    attach(); /* on loop: it also estimates */
    uint8_t ctr = 0u;
    uint32_t torques = 0u;
    for (uint32_t k = 0; k < 3000u; k++) {
        const uint32_t t = k * 1000u;
        /* commands in bursts and gaps (ramps, tracking, TIMEOUT and back), two models */
        if (((k / 200u) % 3u) != 2u) {
            uint8_t d[8];
            const int16_t slip = (int16_t)(((int32_t)(k % 400u) - 200) * 60);
            make_cmd(d, ctr, (uint8_t)((k / 700u) % 2u), slip, (int16_t)-slip, 0, (uint8_t)k);
            ctr = (uint8_t)((ctr + 1u) % 15u);
            assert_int_equal(eps_fake_push8(&fake, 0x110, d), EPS_FAKE_OK);
            assert_int_equal(eps_fake_push8(&fake_b, 0x110, d), EPS_FAKE_OK);
        }
        if ((k % 10u) == 0u) { /* the 10 ms stream to loop only */
            push_pair((uint8_t)((k / 10u) & 0x0Fu), &turn);
        }
        if ((k % 97u) == 0u) {
            push_dyn(3, &turn); /* a lone frame */
            uint8_t d[8];
            make_steer(d, 0, 3, &turn);
            d[0] ^= 0xFFu; /* and a bad one */
            assert_int_equal(eps_fake_push8(&fake, ID_STEER, d), EPS_FAKE_OK);
        }
        if ((k % 499u) == 0u) { /* a burst beyond the per-tick limit */
            for (uint8_t i = 0; i < 20u; i++) {
                push_pair(i, &turn);
            }
        }
        fake.now_us = t;
        fake_b.now_us = t;
        eps_loop_tick(&loop);
        eps_loop_tick(&loop_b);
        const eps_steer_torque_t a = eps_loop_steering_torque(&loop);
        const eps_steer_torque_t b = eps_loop_steering_torque(&loop_b);
        assert_int_equal(a.fl_mNm, b.fl_mNm);
        assert_int_equal(a.fr_mNm, b.fr_mNm);
        assert_int_equal(eps_loop_state(&loop), eps_loop_state(&loop_b));
        /* the SAT_TORQUE frames byte for byte, in the same order */
        uint32_t ib = 0u;
        for (uint32_t i = 0; i < fake.tx_count; i++) {
            if (fake.tx[i].id != 0x111u) {
                continue;
            }
            while ((ib < fake_b.tx_count) && (fake_b.tx[ib].id != 0x111u)) {
                ib++;
            }
            assert_true(ib < fake_b.tx_count);
            assert_memory_equal(fake.tx[i].data, fake_b.tx[ib].data, 8);
            ib++;
            torques++;
        }
        eps_fake_clear_tx(&fake);
        eps_fake_clear_tx(&fake_b);
    }
    assert_true(torques > 1000u);
    assert_true(eps_loop_stats(&loop)->grips_answered > 300u);
    assert_int_equal(eps_loop_stats(&loop)->cmds_answered, eps_loop_stats(&loop_b)->cmds_answered);
    assert_int_equal(eps_loop_stats(&loop_b)->grips_answered, 0);
}

/* The per-tick limit of each kind (max_per_tick, 16 by default): the 17th SAT_VEHICLE_DYN and
 * SAT_VEHICLE_STEER of a tick are dropped and counted in overload_drops, so 17 pairs in one
 * tick get 16 SAT_GRIP; the limits of 0x110/0x120 are their own. */
static void test_per_tick_limits(void **state)
{
    (void)state;
    for (uint8_t k = 0; k < 17u; k++) {
        push_pair((uint8_t)(k & 0x0Fu), &turn);
    }
    for (uint8_t k = 0; k < 16u; k++) {
        push_cmd(0, 1000, 1000, 0, k);
    }
    tick_at(0);
    assert_int_equal(count_id(ID_GRIP), 16);
    assert_int_equal(count_id(0x111), 16);
    for (uint32_t k = 0; k < 16u; k++) {
        assert_int_equal(grip(k).sample, k);
    }
    assert_int_equal(eps_loop_stats(&loop)->overload_drops, 2);
    /* SAT_STATUS of this tick carries it */
    const uint8_t *st = sent(0x112, 0);
    assert_int_equal(st[6], 2);
    eps_fake_clear_tx(&fake);
    /* one kind alone beyond the limit */
    for (uint8_t k = 0; k < 18u; k++) {
        push_dyn(1, &turn);
    }
    tick_at(1000);
    assert_int_equal(eps_loop_stats(&loop)->overload_drops, 4);
    /* a configured limit of 2 */
    cfg.max_per_tick = 2;
    start();
    dyn_counter = 0;
    steer_counter = 0;
    for (uint8_t k = 0; k < 3u; k++) {
        push_pair(k, &turn);
    }
    tick_at(0);
    assert_int_equal(count_id(ID_GRIP), 2);
    assert_int_equal(eps_loop_stats(&loop)->overload_drops, 2);
    /* a dropped frame is still accepted for E2E: the next ones follow on without an error */
    eps_fake_clear_tx(&fake);
    push_pair(9, &turn);
    tick_at(PERIOD_US);
    assert_int_equal(count_id(ID_GRIP), 1);
    assert_int_equal(eps_loop_stats(&loop)->e2e_errors, 0);
}

/* eps_loop_set_grip()'s results; a refused or NULL estimator means no_estimate answers with
 * the last mu_hat and grip_used held. */
static void test_set_grip_results(void **state)
{
    (void)state;
    assert_int_equal(eps_loop_set_grip(NULL, &estimator, &sat_builtin_params[0], &vehicle),
                     EPS_ERR_NULL);
    assert_int_equal(eps_loop_set_grip(&loop, &estimator, NULL, &vehicle), EPS_ERR_NULL);
    assert_int_equal(eps_loop_set_grip(&loop, &estimator, &sat_builtin_params[0], NULL),
                     EPS_ERR_NULL);
    sat_params_t no_load = sat_builtin_params[0];
    no_load.r_n_N = 0; /* no nominal load: the set cannot be scaled */
    assert_int_equal(eps_loop_set_grip(&loop, &estimator, &no_load, &vehicle), EPS_ERR_CONFIG);
    sat_params_t order = sat_builtin_params[0];
    order.theta_a_mdeg = order.theta_b_mdeg; /* theta_A < theta_B violated */
    assert_int_equal(eps_loop_set_grip(&loop, &estimator, &order, &vehicle), EPS_ERR_CONFIG);
    sat_grip_config_t light = vehicle;
    light.mass_kg = 99; /* below 100 kg */
    assert_int_equal(eps_loop_set_grip(&loop, &estimator, &sat_builtin_params[0], &light),
                     EPS_ERR_CONFIG);
    /* refused: no estimator */
    push_pair(0, &turn);
    push_pair(1, &turn);
    tick_at(0);
    assert_int_equal(grip(1).no_estimate, 1);
    eps_fake_clear_tx(&fake);
    /* attached: estimates from its second pair */
    attach();
    grip_t want;
    uint8_t counter = 2u;
    for (uint8_t k = 2; k < 6u; k++) {
        push_pair(k, &turn);
        tick_at(PERIOD_US * k);
        want = expected(&turn, k, 0);
        expect_grip(0, &want, counter++);
        eps_fake_clear_tx(&fake);
    }
    assert_int_equal(want.no_estimate, 0);
    /* detached: no_estimate, the last values held */
    assert_int_equal(eps_loop_set_grip(&loop, NULL, NULL, NULL), EPS_OK);
    push_pair(6, &turn);
    tick_at(PERIOD_US * 6u);
    const grip_t g = grip(0);
    assert_int_equal(g.no_estimate, 1);
    assert_int_equal(g.confidence, 0);
    assert_int_equal(g.warning, 0);
    assert_int_equal(g.past_peak, 0);
    assert_int_equal(g.mu_hat, want.mu_hat);
    assert_int_equal(g.grip_used, want.grip_used);
    /* a refusal after an estimator detaches it as well */
    attach();
    assert_int_equal(eps_loop_set_grip(&loop, &estimator, &no_load, &vehicle), EPS_ERR_CONFIG);
    eps_fake_clear_tx(&fake);
    for (uint8_t k = 7; k < 10u; k++) {
        push_pair(k, &turn);
        tick_at(PERIOD_US * k);
        assert_int_equal(grip(k - 7u).no_estimate, 1);
    }
}

/* While the clock is unusable (note 18b) the age of a stream cannot be told: every pair
 * restarts the estimator (no_estimate). */
static void test_unusable_clock_restarts(void **state)
{
    (void)state;
    attach();
    for (uint8_t k = 0; k < 3u; k++) {
        push_pair(k, &turn);
        tick_at(PERIOD_US * k);
    }
    assert_int_equal(grip(2).no_estimate, 0);
    eps_fake_clear_tx(&fake);
    /* the clock stops: unusable at the N-th tick without advance (N = 40 at the defaults),
     * the first of these ticks still advancing it */
    for (uint32_t k = 0; k < 41u; k++) {
        tick_at(30000u);
    }
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_CLOCK_FAULT);
    const uint32_t restarts = eps_loop_stats(&loop)->grip_restarts;
    for (uint8_t k = 0; k < 3u; k++) {
        push_pair((uint8_t)(3u + k), &turn);
        tick_at(30000u);
        assert_int_equal(count_id(ID_GRIP), 1);
        assert_int_equal(grip(0).no_estimate, 1);
        assert_int_equal(grip(0).confidence, 0);
        eps_fake_clear_tx(&fake);
    }
    assert_int_equal(eps_loop_stats(&loop)->grip_restarts, restarts + 3u);
}

/* The vehicle frames neither leave INIT nor refresh the timeout; SAT_GRIP answers in every
 * state. */
static void test_state_untouched(void **state)
{
    (void)state;
    for (uint8_t k = 0; k < 30u; k++) {
        push_pair((uint8_t)(k & 0x0Fu), &turn);
        tick_at(PERIOD_US * k);
        assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_INIT);
    }
    assert_int_equal(eps_loop_stats(&loop)->grips_answered, 30);
    push_cmd(0, 0, 0, 0, 1);
    tick_at(300000);
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_NORMAL);
    push_pair(1, &turn);
    tick_at(310000);
    push_pair(2, &turn);
    tick_at(320001); /* 20.001 ms after the command: TIMEOUT, pairs or not */
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_TIMEOUT);
    assert_int_equal(eps_loop_stats(&loop)->grips_answered, 32);
}

/* Each identifier has its own receiver state (note 6): a dyn counter sequence does not touch
 * the steer's or the command's, and 0x141 (the ECU's own) is ignored. */
static void test_receivers_are_per_identifier(void **state)
{
    (void)state;
    uint8_t d[8];
    /* the same counter 0 on all three: each the first of its identifier, all accepted */
    push_dyn(1, &turn);
    push_steer(1, &turn);
    push_cmd(0, 0, 0, 0, 1);
    make_dyn(d, 0, 2, &turn);
    assert_int_equal(eps_fake_push8(&fake, ID_GRIP, d), EPS_FAKE_OK); /* not received */
    tick_at(0);
    assert_int_equal(eps_loop_stats(&loop)->e2e_errors, 0);
    assert_int_equal(count_id(ID_GRIP), 1);
    assert_int_equal(count_id(0x111), 1);
    /* a repeat on 0x142 only */
    make_steer(d, 0, 2, &turn);
    assert_int_equal(eps_fake_push8(&fake, ID_STEER, d), EPS_FAKE_OK);
    push_dyn(2, &turn);
    tick_at(1000);
    assert_int_equal(eps_loop_stats(&loop)->e2e_errors, 1);
    /* 29-bit frames of the identifiers are not ours: not counted */
    eps_can_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = ID_DYN;
    f.flags = EPS_CAN_FLAG_EXT;
    f.dlc = 8u;
    make_dyn(f.data, dyn_counter, 3, &turn);
    assert_int_equal(eps_fake_push(&fake, &f), EPS_FAKE_OK);
    tick_at(2000);
    assert_int_equal(eps_loop_stats(&loop)->e2e_errors, 1);
}

/* The XCP slave may not use the protocol's new identifiers. */
static void test_xcp_ids_not_the_grip_frames(void **state)
{
    (void)state;
    static eps_xcp_t x;
    const uint16_t ids[3] = {ID_DYN, ID_GRIP, ID_STEER};
    for (size_t i = 0; i < 3u; i++) {
        eps_config_t c = cfg;
        c.xcp = &x;
        c.xcp_cmd_id = ids[i];
        assert_int_equal(eps_loop_init(&loop, &c, &port), EPS_ERR_CONFIG);
        c.xcp_cmd_id = EPS_DEFAULT_XCP_CMD_ID;
        c.xcp_res_id = ids[i];
        assert_int_equal(eps_loop_init(&loop, &c, &port), EPS_ERR_CONFIG);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_pair_answered_once_with_its_tag, setup_grip),
        cmocka_unit_test_setup(test_grip_after_the_answers_in_pair_order, setup_grip),
        cmocka_unit_test_setup(test_lone_frame_not_answered, setup_grip),
        cmocka_unit_test_setup(test_tag_mismatch, setup_grip),
        cmocka_unit_test_setup(test_waiting_frame_expires_after_3_periods, setup_grip),
        cmocka_unit_test_setup(test_stale_stream_restarts, setup_grip),
        cmocka_unit_test_setup(test_e2e_error_on_either_input_restarts, setup_grip),
        cmocka_unit_test_setup(test_out_of_range_inputs, setup_grip),
        cmocka_unit_test_setup(test_grip_bytes_per_the_dbc, setup_grip),
        cmocka_unit_test_setup(test_steering_torque_untouched, setup_grip),
        cmocka_unit_test_setup(test_per_tick_limits, setup_grip),
        cmocka_unit_test_setup(test_set_grip_results, setup_grip),
        cmocka_unit_test_setup(test_unusable_clock_restarts, setup_grip),
        cmocka_unit_test_setup(test_state_untouched, setup_grip),
        cmocka_unit_test_setup(test_receivers_are_per_identifier, setup_grip),
        cmocka_unit_test_setup(test_xcp_ids_not_the_grip_frames, setup_grip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
