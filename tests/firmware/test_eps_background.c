/* Unit tests of background activation (eps_params_set_background, eps_params_background,
 * eps_params_collect, eps_loop_background; docs/integration.md "Background activation"):
 *  - with the background called between every two ticks it is the activation at the tick's
 *    end, operation for operation: a seeded random stream of stages, commits, discards,
 *    reads and table attaches through two sets of slots, one activated by the switch and one
 *    in the background, gives the same acks, active sets, models, staged copies and waiting
 *    slots at every tick;
 *  - with the background late: no tick builds, the old set answers until the start of the
 *    first tick after the build, the others wait in order, a commit or attach of the slot
 *    being built waits once more, a refused build keeps the old set;
 *  - the loop: SAT_TORQUE answers from the old set until eps_loop_background() has run, the
 *    activation counted and ending tracking as at a tick's end. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_params.h"
#include "eps_loop_harness.h"
#include "sat/sat_lut.h"

/* xorshift64: the test's seeded stream */
static uint64_t next_random(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}

static eps_params_t direct;   /* activated by eps_params_switch() at the tick's end */
static eps_params_t deferred; /* background activation */

static eps_param_ack_t write_to(eps_params_t *p, uint8_t set, uint8_t id, uint8_t o, int32_t v)
{
    eps_param_write_t w = {0, 0, set, id, o, v};
    eps_param_ack_t a;
    memset(&a, 0xEE, sizeof a);
    eps_params_write(p, &w, true, &a);
    return a;
}

/* both get the same write; their acks must agree */
static void write_both(uint8_t set, uint8_t id, uint8_t o, int32_t v)
{
    const eps_param_ack_t a = write_to(&direct, set, id, o, v);
    const eps_param_ack_t b = write_to(&deferred, set, id, o, v);
    assert_int_equal(a.param_set, b.param_set);
    assert_int_equal(a.param_id, b.param_id);
    assert_int_equal(a.value, b.value);
    assert_int_equal(a.result, b.result);
}

/* the values of ids 1..7 of a valid set near VI-3 (k picks theta_A, C_theta and R_N) */
static int32_t set_value(uint8_t id, uint32_t k)
{
    static const int32_t vi3[8] = {0, 267000, 5000, 13000, 11000, 2250, 7000, 27000};
    switch (id) {
    case 1:
        return vi3[1] + (int32_t)(1000u * (k % 5u));
    case 2:
        return vi3[2] + (int32_t)(250u * (k % 3u));
    case 7:
        return vi3[7] + (int32_t)(100u * (k % 4u));
    default:
        return vi3[id];
    }
}

/* Every model of both at a few slips, the active sets, staged copies and waiting slots. */
static void expect_alike(void)
{
    static const int32_t slips[5] = {-14000, -3000, 0, 2500, 9000};
    for (uint32_t i = 0u; i < EPS_PARAM_SLOTS; i++) {
        assert_int_equal(eps_params_waiting(&direct, i), eps_params_waiting(&deferred, i));
        const sat_params_t *pa = eps_params_active(&direct, i);
        const sat_params_t *pb = eps_params_active(&deferred, i);
        assert_int_equal(pa == NULL, pb == NULL);
        sat_params_t sa;
        sat_params_t sb;
        eps_params_staged(&direct, i, &sa);
        eps_params_staged(&deferred, i, &sb);
        assert_memory_equal(&sa, &sb, sizeof sa);
        assert_ptr_equal(eps_params_table(&direct, i), eps_params_table(&deferred, i));
        if (pa == NULL) {
            continue;
        }
        assert_memory_equal(pa, pb, sizeof *pa);
        const sat_tire_t *ta = eps_params_tire(&direct, i);
        const sat_tire_t *tb = eps_params_tire(&deferred, i);
        for (int32_t model = 0; model <= 3; model++) {
            for (uint32_t k = 0u; k < 5u; k++) {
                sat_torque_t oa;
                sat_torque_t ob;
                memset(&oa, 0, sizeof oa);
                memset(&ob, 0, sizeof ob);
                assert_int_equal(sat_tire_eval(ta, model, slips[k], &oa),
                                 sat_tire_eval(tb, model, slips[k], &ob));
                assert_int_equal(oa.torque_mNm, ob.torque_mNm);
                assert_int_equal(oa.flags, ob.flags);
                assert_int_equal(oa.rounded_away, ob.rounded_away);
            }
        }
    }
}

/* With the background between every two ticks, background activation is the switch at the
 * tick's end: 4,000 ticks of random operations on slots 0..4 */
static void test_background_between_ticks_is_the_switch(void **state)
{
    (void)state;
    assert_int_equal(eps_params_init(&direct, NULL), EPS_OK);
    assert_int_equal(eps_params_init(&deferred, NULL), EPS_OK);
    eps_params_set_background(&deferred, true);
    uint64_t x = 0x9E3779B97F4A7C15ull;
    uint32_t built = 0u;
    uint32_t activations = 0u;
    for (uint32_t t = 0u; t < 4000u; t++) {
        /* the start of the tick */
        uint32_t rebuilt = 99u;
        assert_int_equal(eps_params_collect(&deferred, &rebuilt), 0u);
        expect_alike();
        const uint32_t n_ops = (uint32_t)(next_random(&x) % 4u);
        for (uint32_t k = 0u; k < n_ops; k++) {
            const uint64_t r = next_random(&x);
            const uint8_t slot = (uint8_t)((r >> 8) % 5u);
            const uint32_t what = (uint32_t)(r % 16u);
            if (what < 6u) {
                /* stage a whole valid set, then commit it */
                for (uint8_t id = 1u; id <= 7u; id++) {
                    write_both(slot, id, EPS_PARAM_WRITE_OP_STAGE,
                               set_value(id, (uint32_t)(r >> 20)));
                }
                write_both(slot, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0);
            } else if (what < 8u) {
                write_both(slot, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0); /* staging as it is */
            } else if (what < 10u) {
                /* one value, in range or not (theta_B below theta_A makes a commit fail) */
                write_both(slot, 3u, EPS_PARAM_WRITE_OP_STAGE, (int32_t)((r >> 24) % 20000u));
            } else if (what < 11u) {
                write_both(slot, 0u, EPS_PARAM_WRITE_OP_DISCARD, 0);
            } else if (what < 12u) {
                write_both(slot, (uint8_t)(1u + ((r >> 30) % 7u)), EPS_PARAM_WRITE_OP_READ, 0);
            } else if (what < 14u) {
                const sat_lut_t *table =
                    (((r >> 40) & 1u) != 0u) ? &sat_lut_measured_example : NULL;
                assert_int_equal(eps_params_attach(&direct, slot, table),
                                 eps_params_attach(&deferred, slot, table));
            } else {
                /* nothing this time */
            }
        }
        /* the end of the tick, and the background before the next one */
        uint32_t a = 99u;
        uint32_t b = 99u;
        assert_int_equal(eps_params_switch(&direct, &a), 0u);
        assert_int_equal(eps_params_switch(&deferred, &b), 0u);
        assert_int_equal(b, EPS_PARAM_SLOTS); /* nothing built in the tick */
        activations += (a < EPS_PARAM_SLOTS) ? 1u : 0u;
        built += eps_params_background(&deferred);
        assert_int_equal(eps_params_background(&deferred), 0u); /* one hand-over at a time */
    }
    uint32_t rebuilt = 99u;
    assert_int_equal(eps_params_collect(&deferred, &rebuilt), 0u);
    expect_alike();
    /* the stream did exercise it: builds, and every one of them an activation */
    assert_true(activations > 500u);
    assert_int_equal(built, activations);
}

static eps_params_t ps;

static eps_param_ack_t op(uint8_t set, uint8_t id, uint8_t o, int32_t value)
{
    return write_to(&ps, set, id, o, value);
}

static void commit_theta_a(uint8_t slot, int32_t theta_a_mdeg)
{
    assert_int_equal(op(slot, 2u, EPS_PARAM_WRITE_OP_STAGE, theta_a_mdeg).result,
                     EPS_PARAM_ACK_RESULT_OK);
    assert_int_equal(op(slot, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0).result, EPS_PARAM_ACK_RESULT_OK);
}

static int32_t theta_a_of(uint32_t slot)
{
    const sat_params_t *p = eps_params_active(&ps, slot);
    assert_non_null(p);
    return p->theta_a_mdeg;
}

static int setup_ps(void **state)
{
    (void)state;
    assert_int_equal(eps_params_init(&ps, NULL), EPS_OK);
    eps_params_set_background(&ps, true);
    return 0;
}

/* A late background: no switch builds, the old set stays until the collect after the build,
 * the other slots wait in their order, one hand-over at a time */
static void test_late_background_keeps_the_old_set(void **state)
{
    (void)state;
    uint32_t rebuilt = 99u;
    commit_theta_a(0u, 4000);
    commit_theta_a(1u, 4500);
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0u); /* two commits: nothing yet */
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0u); /* slot 0 handed over */
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
    assert_true(eps_params_waiting(&ps, 0u));
    assert_false(eps_params_waiting(&ps, 16u)); /* beyond the slots: never (16 & 15 = 0) */
    for (uint32_t t = 0u; t < 50u; t++) {
        assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
        assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
        /* one commit per tick (slot 1 again, the same set): each tick's count starts at 0 */
        assert_int_equal(op(1u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0).result, EPS_PARAM_ACK_RESULT_OK);
        assert_int_equal(eps_params_switch(&ps, &rebuilt), 0u);
        assert_int_equal(theta_a_of(0u), 5000);
        assert_int_equal(theta_a_of(1u), 5000);
        assert_true(eps_params_waiting(&ps, 0u));
        assert_true(eps_params_waiting(&ps, 1u));
    }
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_background(&ps), 0u);
    assert_int_equal(theta_a_of(0u), 5000); /* built, not yet collected */
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
    assert_int_equal(rebuilt, 0u);
    assert_int_equal(theta_a_of(0u), 4000);
    assert_false(eps_params_waiting(&ps, 0u));
    assert_true(eps_params_waiting(&ps, 1u));
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u); /* nothing more to collect */
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
    assert_int_equal(eps_params_collect(&ps, NULL), 0u);
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0u); /* slot 1 handed over */
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, NULL), 0u); /* rebuilt may be NULL */
    assert_int_equal(theta_a_of(1u), 4500);
    assert_false(eps_params_waiting(&ps, 1u));
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0u);
    assert_int_equal(eps_params_background(&ps), 0u); /* nothing waits */
}

/* A commit of the slot being built: the built set first, then the later one; staging and a
 * discard in the meantime build on the latest committed set */
static void test_commit_while_building(void **state)
{
    (void)state;
    uint32_t rebuilt = 99u;
    /* slot 3 is empty: its staging is all 0, the commit is refused */
    assert_int_equal(op(3u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0).result,
                     EPS_PARAM_ACK_RESULT_SET_INCONSISTENT);
    for (uint8_t id = 1u; id <= 7u; id++) {
        assert_int_equal(op(3u, id, EPS_PARAM_WRITE_OP_STAGE, set_value(id, 0u)).result,
                         EPS_PARAM_ACK_RESULT_OK);
    }
    assert_int_equal(op(3u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0).result, EPS_PARAM_ACK_RESULT_OK);
    (void)eps_params_switch(&ps, &rebuilt); /* the refused commit and this one: nothing */
    (void)eps_params_switch(&ps, &rebuilt); /* handed over */
    assert_true(eps_params_waiting(&ps, 3u));
    assert_null(eps_params_active(&ps, 3u));
    /* the latest committed set is what staging starts from, before and after a discard */
    sat_params_t staged;
    eps_params_staged(&ps, 3u, &staged);
    assert_int_equal(staged.theta_a_mdeg, 5000);
    assert_int_equal(op(3u, 0u, EPS_PARAM_WRITE_OP_DISCARD, 0).result, EPS_PARAM_ACK_RESULT_OK);
    eps_params_staged(&ps, 3u, &staged);
    assert_int_equal(staged.theta_a_mdeg, 5000);
    assert_int_equal(staged.c_theta_mNm_per_deg, 267000);
    commit_theta_a(3u, 4000);
    (void)eps_params_switch(&ps, &rebuilt);
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
    assert_int_equal(rebuilt, 3u);
    assert_int_equal(theta_a_of(3u), 5000);   /* the set that was built */
    assert_true(eps_params_waiting(&ps, 3u)); /* and the later one waits */
    (void)eps_params_switch(&ps, &rebuilt);
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
    assert_int_equal(rebuilt, 3u);
    assert_int_equal(theta_a_of(3u), 4000);
    assert_false(eps_params_waiting(&ps, 3u));
}

/* A table attached to the slot being built: the built models (old table) first, then the
 * slot waits again and its latest committed set is rebuilt with the table */
static void test_attach_while_building(void **state)
{
    (void)state;
    uint32_t rebuilt = 99u;
    sat_torque_t out;
    commit_theta_a(0u, 4000);
    (void)eps_params_switch(&ps, &rebuilt);
    assert_int_equal(eps_params_attach(&ps, 0u, &sat_lut_measured_example), EPS_OK);
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
    assert_int_equal(theta_a_of(0u), 4000);
    assert_int_equal(sat_tire_eval(eps_params_tire(&ps, 0u), SAT_MODEL_MEASURED, 1000, &out),
                     SAT_ERR_NOT_AVAILABLE);
    assert_true(eps_params_waiting(&ps, 0u));
    (void)eps_params_switch(&ps, &rebuilt);
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
    assert_int_equal(rebuilt, 0u);
    assert_int_equal(theta_a_of(0u), 4000); /* the latest committed set, now with the table */
    assert_int_equal(sat_tire_eval(eps_params_tire(&ps, 0u), SAT_MODEL_MEASURED, 1000, &out),
                     SAT_OK);
    assert_false(eps_params_waiting(&ps, 0u));
    /* the same on an empty slot being built: it serves the first set, then once more */
    for (uint8_t id = 1u; id <= 7u; id++) {
        assert_int_equal(op(6u, id, EPS_PARAM_WRITE_OP_STAGE, set_value(id, 1u)).result,
                         EPS_PARAM_ACK_RESULT_OK);
    }
    assert_int_equal(op(6u, 0u, EPS_PARAM_WRITE_OP_COMMIT, 0).result, EPS_PARAM_ACK_RESULT_OK);
    (void)eps_params_switch(&ps, &rebuilt);
    assert_int_equal(eps_params_attach(&ps, 6u, &sat_lut_measured_example), EPS_OK);
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
    assert_true(eps_params_waiting(&ps, 6u));
    (void)eps_params_switch(&ps, &rebuilt);
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
    assert_int_equal(sat_tire_eval(eps_params_tire(&ps, 6u), SAT_MODEL_MEASURED, 1000, &out),
                     SAT_OK);
}

/* A build that sat_tire_init refuses (a set altered behind the switch's back, which a
 * validated commit cannot be): counted by collect, the slot keeps its set and models, its
 * staging is reset to the active set */
static void test_refused_build_keeps_the_old_set(void **state)
{
    (void)state;
    uint32_t rebuilt = 99u;
    sat_torque_t before;
    sat_torque_t after;
    assert_int_equal(sat_tire_eval(eps_params_tire(&ps, 0u), 0, 3000, &before), SAT_OK);
    commit_theta_a(0u, 4000);
    (void)eps_params_switch(&ps, &rebuilt);
    ps.build_set.theta_b_mdeg = 1000; /* below theta_A: sat_params_validate refuses it */
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 1u);
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
    assert_int_equal(theta_a_of(0u), 5000);
    assert_int_equal(sat_tire_eval(eps_params_tire(&ps, 0u), 0, 3000, &after), SAT_OK);
    assert_int_equal(after.torque_mNm, before.torque_mNm);
    sat_params_t staged;
    eps_params_staged(&ps, 0u, &staged);
    assert_int_equal(staged.theta_a_mdeg, 5000);
    assert_false(eps_params_waiting(&ps, 0u));
    /* refused while a later commit of the slot waits: staging keeps that later set */
    commit_theta_a(0u, 4000);
    (void)eps_params_switch(&ps, &rebuilt);
    commit_theta_a(0u, 4500);
    ps.build_set.theta_b_mdeg = 1000;
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, NULL), 1u);
    assert_int_equal(theta_a_of(0u), 5000);
    eps_params_staged(&ps, 0u, &staged);
    assert_int_equal(staged.theta_a_mdeg, 4500);
    assert_true(eps_params_waiting(&ps, 0u));
    /* which then activates */
    (void)eps_params_switch(&ps, NULL);
    assert_int_equal(eps_params_background(&ps), 1u);
    assert_int_equal(eps_params_collect(&ps, NULL), 0u);
    assert_int_equal(theta_a_of(0u), 4500);
}

/* Background activation off: the background has nothing to do, collect nothing */
static void test_background_off_does_nothing(void **state)
{
    (void)state;
    uint32_t rebuilt = 99u;
    eps_params_set_background(&ps, false);
    commit_theta_a(0u, 4000);
    assert_int_equal(eps_params_background(&ps), 0u);
    assert_int_equal(eps_params_collect(&ps, &rebuilt), 0u);
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
    assert_int_equal(theta_a_of(0u), 5000);
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0u);
    assert_int_equal(rebuilt, 0u);
    assert_int_equal(theta_a_of(0u), 4000);
}

/* ---- the loop ------------------------------------------------------------------------ */

static int setup_loop(void **state)
{
    (void)state;
    eps_loop_config_default(&cfg);
    cfg.background_activation = true;
    start();
    return 0;
}

/* M_tmax = K_t C_theta theta_A / 3 (12) of set 0, 1.1 x 267 x 5 / 3 = 489.5 N·m, in 0.1 N·m:
 * the torque at slip theta_A; with C_theta doubled, twice that */
#define VI3_MTMAX_DNM 4895

/* the FL torque of the last SAT_TORQUE sent, 0.1 N·m; the sent frames cleared */
static int16_t last_torque_fl(void)
{
    const uint32_t n = count_id(0x111);
    assert_true(n > 0u);
    const int16_t fl = le16(&sent(0x111, n - 1u)[2]);
    eps_fake_clear_tx(&fake);
    return fl;
}

/* SAT_TORQUE from the old set until eps_loop_background() has built the new one, then from
 * the new one from the next tick's first answer; no tick builds; NULL: nothing */
static void test_loop_answers_from_the_old_set_until_the_background_ran(void **state)
{
    (void)state;
    uint32_t t = 1000u;
    uint8_t seq = 0u;
    push_cmd(0, 5000, -5000, 0, seq++);
    tick_at(t);
    assert_int_equal(last_torque_fl(), VI3_MTMAX_DNM);
    /* C_theta doubled: twice the torque at every slip */
    push_pw(0, 1, EPS_PARAM_WRITE_OP_STAGE, 534000);
    push_pw(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    t += 1000u;
    tick_at(t);
    for (uint32_t k = 1u; k <= 30u; k++) {
        push_cmd(0, 5000, -5000, 0, seq++);
        t += 1000u;
        tick_at(t);
        assert_int_equal(last_torque_fl(), VI3_MTMAX_DNM);
    }
    assert_int_equal(loop.stats.activations, 0u);
    assert_true(eps_params_waiting(&loop.params, 0u));
    assert_int_equal(eps_loop_background(&loop), 1u);
    assert_int_equal(eps_loop_background(&loop), 0u);
    assert_int_equal(eps_loop_background(NULL), 0u);
    push_cmd(0, 5000, -5000, 0, seq++);
    t += 1000u;
    tick_at(t);
    assert_int_equal(loop.stats.activations, 1u);
    assert_int_equal(loop.stats.switch_errors, 0u);
    assert_int_equal(last_torque_fl(), 2 * VI3_MTMAX_DNM);
    assert_false(eps_params_waiting(&loop.params, 0u));
}

/* The activation of the tracked slot ends tracking, as at a tick's end: the output ramps */
static void test_loop_activation_of_the_tracked_slot_ramps(void **state)
{
    (void)state;
    uint32_t t = 1000u;
    uint8_t seq = 0u;
    for (uint32_t k = 0u; (k < 700u) && (loop.tracking == 0u); k++) {
        push_cmd(0, 5000, -5000, 0, seq++);
        t += 1000u;
        tick_at(t);
        eps_fake_clear_tx(&fake);
        (void)eps_loop_background(&loop);
    }
    assert_int_equal(loop.tracking, 1u);
    push_pw(0, 1, EPS_PARAM_WRITE_OP_STAGE, 534000);
    push_pw(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0);
    push_cmd(0, 5000, -5000, 0, seq++);
    t += 1000u;
    tick_at(t);
    assert_int_equal(loop.tracking, 1u); /* handed over, not active */
    assert_int_equal(eps_loop_background(&loop), 1u);
    const int32_t before = eps_loop_steering_torque(&loop).fl_mNm;
    push_cmd(0, 5000, -5000, 0, seq++);
    t += 1000u;
    tick_at(t);
    assert_int_equal(loop.stats.activations, 1u);
    assert_int_equal(loop.tracking, 0u);
    /* one ramp step (1 N·m per 1 ms tick at the defaults) toward twice the torque */
    assert_int_equal(eps_loop_steering_torque(&loop).fl_mNm, before + 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_background_between_ticks_is_the_switch),
        cmocka_unit_test_setup(test_late_background_keeps_the_old_set, setup_ps),
        cmocka_unit_test_setup(test_commit_while_building, setup_ps),
        cmocka_unit_test_setup(test_attach_while_building, setup_ps),
        cmocka_unit_test_setup(test_refused_build_keeps_the_old_set, setup_ps),
        cmocka_unit_test_setup(test_background_off_does_nothing, setup_ps),
        cmocka_unit_test_setup(test_loop_answers_from_the_old_set_until_the_background_ran,
                               setup_loop),
        cmocka_unit_test_setup(test_loop_activation_of_the_tracked_slot_ramps, setup_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
