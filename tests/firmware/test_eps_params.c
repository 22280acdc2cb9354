/* Unit tests of eps_params.c: the 16 slots, stage / read / commit / discard, every ack result
 * and its precedence, the switch between ticks. Expected values from docs/protocol.md. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_params.h"
#include "sat/sat_lut.h"

static eps_params_t ps;
/* the calibration gate's answer op() hands to eps_params_write(); true but in the gate's test */
static bool write_allowed = true;

static int setup(void **state)
{
    (void)state;
    assert_int_equal(eps_params_init(&ps, NULL), EPS_OK);
    write_allowed = true;
    return 0;
}

static eps_param_ack_t op(uint8_t set, uint8_t id, uint8_t o, int32_t value)
{
    eps_param_write_t w = {0, 0, set, id, o, value};
    eps_param_ack_t a;
    memset(&a, 0xEE, sizeof a);
    eps_params_write(&ps, &w, write_allowed, &a);
    assert_int_equal(a.param_set, set);
    assert_int_equal(a.param_id, id);
    return a;
}

static void expect(eps_param_ack_t a, uint8_t result, int32_t value)
{
    assert_int_equal(a.result, result);
    assert_int_equal(a.value, value);
}

/* the parameter ids 1..NP, and a set by id (index 0 unused) */
#define NP ((uint8_t)SAT_PARAM_ID_MAX)
typedef int32_t set_by_id_t[SAT_PARAM_ID_MAX + 1];

/* the built-in sets of the spec's table, in protocol units (neither has the scaling of
 * docs/grip.md: ids 8..10 are 0) */
static const set_by_id_t vi3 = {0, 267000, 5000, 13000, 11000, 2250, 7000, 27000, 0, 0, 0};
static const set_by_id_t rhs = {0, 534000, 5000, 13000, 11000, 0, 7000, 53400, 0, 0, 0};

static void test_builtin_sets_and_empty_slots(void **state)
{
    (void)state;
    for (uint8_t id = 1; id <= NP; id++) {
        expect(op(0, id, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, vi3[id]);
        expect(op(1, id, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, rhs[id]);
    }
    assert_non_null(eps_params_tire(&ps, 0));
    assert_non_null(eps_params_tire(&ps, 1));
    for (uint8_t s = 2; s < 16; s++) {
        assert_null(eps_params_tire(&ps, s));
        assert_null(eps_params_active(&ps, s));
        for (uint8_t id = 1; id <= NP; id++) {
            expect(op(s, id, EPS_PARAM_WRITE_OP_READ, 1234), EPS_PARAM_ACK_RESULT_SET_EMPTY, 0);
        }
    }
    assert_null(eps_params_tire(&ps, 16));
    assert_null(eps_params_tire(&ps, 255));
}

static void test_unknown_op_first(void **state)
{
    (void)state;
    const uint8_t ops[] = {4, 5, 15, 128, 255};
    for (size_t i = 0; i < sizeof ops; i++) {
        /* 5 before 1 (unknown param_id) and before 4 (empty set); value echoed */
        expect(op(9, 0, ops[i], -77), EPS_PARAM_ACK_RESULT_UNKNOWN_OP, -77);
        expect(op(0, 3, ops[i], 5), EPS_PARAM_ACK_RESULT_UNKNOWN_OP, 5);
    }
}

static void test_unknown_param_id(void **state)
{
    (void)state;
    const uint8_t ids[] = {0, 11, 12, 100, 255};
    for (size_t i = 0; i < sizeof ids; i++) {
        expect(op(0, ids[i], EPS_PARAM_WRITE_OP_STAGE, 1000), EPS_PARAM_ACK_RESULT_UNKNOWN_PARAM_ID,
               1000);
        expect(op(0, ids[i], EPS_PARAM_WRITE_OP_READ, 1000), EPS_PARAM_ACK_RESULT_UNKNOWN_PARAM_ID,
               0);
        /* before "set empty" of a read */
        expect(op(7, ids[i], EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_UNKNOWN_PARAM_ID, 0);
        /* commit and discard ignore param_id */
        expect(op(0, ids[i], EPS_PARAM_WRITE_OP_DISCARD, 5), EPS_PARAM_ACK_RESULT_OK, 5);
        expect(op(0, ids[i], EPS_PARAM_WRITE_OP_COMMIT, 6), EPS_PARAM_ACK_RESULT_OK, 6);
    }
}

static void test_stage_ranges(void **state)
{
    (void)state;
    /* the param_id table: {id, first bad below, lowest good, highest good, first bad above} */
    const struct {
        uint8_t id;
        int32_t bad_lo, lo, hi, bad_hi;
    } r[] = {
        {1, 0, 1, 100000000, 100000001}, {2, 0, 1, 45000, 45001},  {3, 0, 1, 45000, 45001},
        {4, 4999, 5000, 20000, 20001},   {5, -1, 0, 20000, 20001}, {6, 0, 1, 15000, 15001},
        {7, -1, 0, 1000000, 1000001},    {8, -1, 0, 15000, 15001}, {9, -1, 0, 25000, 25001},
        {10, -1, 0, 5000, 5001},
    };
    for (size_t i = 0; i < sizeof r / sizeof r[0]; i++) {
        expect(op(4, r[i].id, EPS_PARAM_WRITE_OP_STAGE, r[i].bad_lo),
               EPS_PARAM_ACK_RESULT_OUT_OF_RANGE, r[i].bad_lo);
        expect(op(4, r[i].id, EPS_PARAM_WRITE_OP_STAGE, r[i].bad_hi),
               EPS_PARAM_ACK_RESULT_OUT_OF_RANGE, r[i].bad_hi);
        expect(op(4, r[i].id, EPS_PARAM_WRITE_OP_STAGE, INT32_MIN),
               EPS_PARAM_ACK_RESULT_OUT_OF_RANGE, INT32_MIN);
        expect(op(4, r[i].id, EPS_PARAM_WRITE_OP_STAGE, r[i].lo), EPS_PARAM_ACK_RESULT_OK, r[i].lo);
        expect(op(4, r[i].id, EPS_PARAM_WRITE_OP_STAGE, r[i].hi), EPS_PARAM_ACK_RESULT_OK, r[i].hi);
    }
}

static void stage_vi3(uint8_t set)
{
    for (uint8_t id = 1; id <= NP; id++) {
        expect(op(set, id, EPS_PARAM_WRITE_OP_STAGE, vi3[id]), EPS_PARAM_ACK_RESULT_OK, vi3[id]);
    }
}

static void test_commit_into_empty_slot_switches_between_ticks(void **state)
{
    (void)state;
    stage_vi3(5);
    expect(op(5, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    /* acknowledged, not yet active */
    expect(op(5, 1, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_SET_EMPTY, 0);
    assert_null(eps_params_tire(&ps, 5));
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_non_null(eps_params_tire(&ps, 5));
    for (uint8_t id = 1; id <= NP; id++) {
        expect(op(5, id, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, vi3[id]);
    }
    /* the other empty slots are untouched */
    assert_null(eps_params_tire(&ps, 4));
    assert_null(eps_params_tire(&ps, 6));
}

static void test_commit_refused_incomplete_and_reset(void **state)
{
    (void)state;
    /* empty slot, only C_theta staged: phi etc. missing -> 3 */
    expect(op(3, 1, EPS_PARAM_WRITE_OP_STAGE, 267000), EPS_PARAM_ACK_RESULT_OK, 267000);
    expect(op(3, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_SET_INCONSISTENT, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_null(eps_params_tire(&ps, 3));
    /* staging was reset to the (empty) active set: staging the rest without C_theta fails */
    for (uint8_t id = 2; id <= NP; id++) {
        expect(op(3, id, EPS_PARAM_WRITE_OP_STAGE, vi3[id]), EPS_PARAM_ACK_RESULT_OK, vi3[id]);
    }
    expect(op(3, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_SET_INCONSISTENT, 0);
    eps_params_switch(&ps, NULL); /* the end of that tick */
    /* a complete set passes */
    stage_vi3(3);
    expect(op(3, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    eps_params_switch(&ps, NULL);
    assert_non_null(eps_params_tire(&ps, 3));
}

static void test_commit_refused_theta_order_keeps_set(void **state)
{
    (void)state;
    expect(op(0, 2, EPS_PARAM_WRITE_OP_STAGE, 13000), EPS_PARAM_ACK_RESULT_OK,
           13000); /* theta_A = theta_B */
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_SET_INCONSISTENT, 0);
    eps_params_switch(&ps, NULL);
    expect(op(0, 2, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 5000);
    /* staging was reset: committing now commits the unchanged set */
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    eps_params_switch(&ps, NULL);
    expect(op(0, 2, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 5000);
    expect(op(0, 3, EPS_PARAM_WRITE_OP_STAGE, 4000), EPS_PARAM_ACK_RESULT_OK,
           4000); /* theta_B < theta_A */
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_SET_INCONSISTENT, 0);
}

static void test_discard(void **state)
{
    (void)state;
    expect(op(1, 1, EPS_PARAM_WRITE_OP_STAGE, 1000), EPS_PARAM_ACK_RESULT_OK, 1000);
    expect(op(1, 0, EPS_PARAM_WRITE_OP_DISCARD, 42), EPS_PARAM_ACK_RESULT_OK, 42);
    expect(op(1, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    eps_params_switch(&ps, NULL);
    expect(op(1, 1, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 534000);
    /* discard on an empty slot is fine too */
    expect(op(12, 0, EPS_PARAM_WRITE_OP_DISCARD, 0), EPS_PARAM_ACK_RESULT_OK, 0);
}

static void test_overwrite_builtin_and_stage_after_commit(void **state)
{
    (void)state;
    expect(op(0, 1, EPS_PARAM_WRITE_OP_STAGE, 300000), EPS_PARAM_ACK_RESULT_OK, 300000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    /* staged after the commit, before the switch: on top of the committed values */
    expect(op(0, 6, EPS_PARAM_WRITE_OP_STAGE, 8000), EPS_PARAM_ACK_RESULT_OK, 8000);
    expect(op(0, 1, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK,
           267000); /* old until the switch */
    eps_params_switch(&ps, NULL);
    expect(op(0, 1, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 300000);
    expect(op(0, 6, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 7000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    eps_params_switch(&ps, NULL);
    expect(op(0, 1, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 300000);
    expect(op(0, 6, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 8000);
    /* a restart (init) restores the built-in values */
    assert_int_equal(eps_params_init(&ps, NULL), EPS_OK);
    expect(op(0, 1, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 267000);
}

static void test_param_set_nibble(void **state)
{
    (void)state;
    /* param_set is 4 bits on the bus; a wider value from a caller is masked */
    eps_param_write_t w = {0, 0, 0x10, 1, EPS_PARAM_WRITE_OP_READ, 0};
    eps_param_ack_t a;
    eps_params_write(&ps, &w, true, &a);
    assert_int_equal(a.param_set, 0);
    assert_int_equal(a.result, EPS_PARAM_ACK_RESULT_OK);
    assert_int_equal(a.value, 267000);
}

static void expect_set(const sat_params_t *p, const set_by_id_t want)
{
    assert_non_null(p);
    for (int32_t id = 1; id <= NP; id++) {
        int32_t v = 0;
        assert_int_equal(sat_params_get(p, id, &v), SAT_OK);
        assert_int_equal(v, want[id]);
    }
}

static void test_active_set_read_back(void **state)
{
    (void)state;
    expect_set(eps_params_active(&ps, 0), vi3);
    expect_set(eps_params_active(&ps, 1), rhs);
    /* one past the built-in sets is the first empty slot; 16 and beyond are no slot */
    assert_null(eps_params_active(&ps, SAT_BUILTIN_COUNT));
    assert_null(eps_params_active(&ps, 16));
    assert_null(eps_params_active(&ps, UINT32_MAX));
    assert_null(eps_params_tire(&ps, UINT32_MAX));
    /* a set committed into an empty slot is its active set from the switch on */
    stage_vi3(9);
    expect(op(9, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_null(eps_params_active(&ps, 9));
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect_set(eps_params_active(&ps, 9), vi3);
    expect_set(eps_params_active(&ps, 0), vi3); /* the built-in slots are untouched */
}

static sat_status_t model3(uint32_t slot)
{
    sat_torque_t out;
    const sat_tire_t *t = eps_params_tire(&ps, slot);
    assert_non_null(t);
    return sat_tire_eval(t, SAT_MODEL_MEASURED, 1000, &out);
}

static void test_refused_measured_table_leaves_slot_without_one(void **state)
{
    (void)state;
    static sat_lut_t malformed; /* n = 1: fails sat_lut_check() */
    malformed = sat_lut_measured_example;
    malformed.n = 1u;
    const sat_lut_t *measured[EPS_PARAM_SLOTS] = {NULL};
    measured[0] = &malformed;
    measured[1] = &sat_lut_measured_example;
    measured[2] = &malformed;
    measured[3] = &sat_lut_measured_example;
    assert_int_equal(eps_params_init(&ps, measured), EPS_ERR_CONFIG);
    /* slot 0 keeps its built-in set, without model 3; slot 1 has its table */
    expect_set(eps_params_active(&ps, 0), vi3);
    assert_int_equal(model3(0), SAT_ERR_NOT_AVAILABLE);
    assert_int_equal(model3(1), SAT_OK);
    /* slots 2 and 3 are empty; a set committed later has model 3 only where the table was
     * accepted */
    assert_null(eps_params_tire(&ps, 2));
    stage_vi3(2);
    expect(op(2, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    stage_vi3(3);
    expect(op(3, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    /* after two commits that switch activates nothing; then one per switch, in commit order */
    uint32_t rebuilt = 99u;
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
    assert_null(eps_params_tire(&ps, 2));
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_int_equal(model3(2), SAT_ERR_NOT_AVAILABLE);
    assert_null(eps_params_tire(&ps, 3));
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_int_equal(model3(3), SAT_OK);
    /* with every table well formed, init reports success */
    measured[0] = NULL;
    measured[2] = NULL;
    assert_int_equal(eps_params_init(&ps, measured), EPS_OK);
}

/* Every field of the packed slots holds its whole range, odd values included: a set of odd
 * values (each field's lowest bit set, next to the neighbouring field) reads back as staged. */
static void test_odd_values_round_trip(void **state)
{
    (void)state;
    const set_by_id_t odd = {0, 267001, 5001, 13001, 11001, 2251, 7001, 27001, 3001, 13001, 451};
    for (uint8_t id = 1; id <= NP; id++) {
        expect(op(4, id, EPS_PARAM_WRITE_OP_STAGE, odd[id]), EPS_PARAM_ACK_RESULT_OK, odd[id]);
    }
    expect(op(4, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    for (uint8_t id = 1; id <= NP; id++) {
        expect(op(4, id, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, odd[id]);
    }
    expect_set(eps_params_active(&ps, 4), odd);
    assert_int_equal(ps.pending, 0); /* the switch is done: nothing waits */
    /* staged in the other order (each field after the one above it): the same set */
    for (uint8_t id = NP; id >= 1; id--) {
        expect(op(5, id, EPS_PARAM_WRITE_OP_STAGE, odd[id]), EPS_PARAM_ACK_RESULT_OK, odd[id]);
    }
    expect(op(5, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_int_equal(ps.pending, 0);
    expect_set(eps_params_active(&ps, 5), odd);
    /* the largest values of every range too */
    const set_by_id_t top = {0,     100000000, 44999, 45000, 20000, 20000,
                             15000, 1000000,   15000, 25000, 5000};
    for (uint8_t id = 1; id <= NP; id++) {
        expect(op(4, id, EPS_PARAM_WRITE_OP_STAGE, top[id]), EPS_PARAM_ACK_RESULT_OK, top[id]);
    }
    expect(op(4, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect_set(eps_params_active(&ps, 4), top);
    for (uint8_t id = NP; id >= 1; id--) {
        expect(op(5, id, EPS_PARAM_WRITE_OP_STAGE, top[id]), EPS_PARAM_ACK_RESULT_OK, top[id]);
    }
    expect(op(5, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect_set(eps_params_active(&ps, 5), top);
}

/* every parameter's range, both ends included (the parameter table of docs/protocol.md) */
static const set_by_id_t range_min = {0, 1, 1, 1, 5000, 0, 1, 0, 0, 0, 0};
static const set_by_id_t range_max = {0,     100000000, 45000, 45000, 20000, 20000,
                                      15000, 1000000,   15000, 25000, 5000};

static void expect_staged(uint8_t slot, const set_by_id_t want)
{
    sat_params_t staged;
    eps_params_staged(&ps, slot, &staged);
    expect_set(&staged, want);
}

/* Each field alone at each end of its range, the others VI-3's: it survives the packed
 * staging copy, and where the set is consistent the commit, the switch and the read-back; the
 * other fields keep their values (no field spills into its neighbours). The two ends that
 * break theta_A < theta_B with VI-3's other angle (theta_A 45000 > 13000, theta_B 1 < 5000) are
 * refused at the commit, and are the only ones. */
static void test_every_field_at_its_ends_round_trips(void **state)
{
    (void)state;
    uint32_t refused = 0u;
    for (uint8_t id = 1; id <= NP; id++) {
        for (int end = 0; end < 2; end++) {
            set_by_id_t want;
            memcpy(want, vi3, sizeof want);
            want[id] = (end == 0) ? range_min[id] : range_max[id];
            expect(op(0, id, EPS_PARAM_WRITE_OP_STAGE, want[id]), EPS_PARAM_ACK_RESULT_OK,
                   want[id]);
            expect_staged(0, want);
            const bool order_broken = ((id == 2u) && (end == 1)) || ((id == 3u) && (end == 0));
            if (order_broken) {
                refused++;
                expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0),
                       EPS_PARAM_ACK_RESULT_SET_INCONSISTENT, 0);
                expect_staged(0, vi3); /* reset to the active set */
                assert_int_equal(eps_params_switch(&ps, NULL), 0);
                expect_set(eps_params_active(&ps, 0), vi3);
                continue;
            }
            expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
            uint32_t rebuilt = 99u;
            assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
            /* a value equal to VI-3's is the active set again: nothing to rebuild */
            assert_int_equal(rebuilt, (want[id] == vi3[id]) ? EPS_PARAM_SLOTS : 0u);
            expect_set(eps_params_active(&ps, 0), want);
            for (uint8_t k = 1; k <= NP; k++) {
                expect(op(0, k, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, want[k]);
            }
            /* back to VI-3 for the next case */
            expect(op(0, id, EPS_PARAM_WRITE_OP_STAGE, vi3[id]), EPS_PARAM_ACK_RESULT_OK, vi3[id]);
            expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
            assert_int_equal(eps_params_switch(&ps, NULL), 0);
            expect_set(eps_params_active(&ps, 0), vi3);
        }
    }
    assert_int_equal(refused, 2u);
}

/* A value just outside the range of parameters 8..10 is refused (result 2, the value echoed):
 * sat_param_check() answers the parameter's own status, and neither the staging copy nor the
 * active set changes. */
static void test_new_params_out_of_range_change_nothing(void **state)
{
    (void)state;
    const struct {
        uint8_t id;
        sat_status_t status;
    } c[] = {
        {SAT_PARAM_LOAD_EXP_THETA, SAT_ERR_LOAD_EXP_THETA_RANGE},
        {SAT_PARAM_LOAD_EXP_C_THETA, SAT_ERR_LOAD_EXP_C_THETA_RANGE},
        {SAT_PARAM_RELAX_LEN, SAT_ERR_RELAX_LEN_RANGE},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        const uint8_t id = c[i].id;
        const int32_t bad[] = {range_min[id] - 1, range_max[id] + 1, INT32_MIN, INT32_MAX};
        for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            assert_int_equal(sat_param_check(id, bad[k]), c[i].status);
            expect(op(0, id, EPS_PARAM_WRITE_OP_STAGE, bad[k]), EPS_PARAM_ACK_RESULT_OUT_OF_RANGE,
                   bad[k]);
            expect_staged(0, vi3);
        }
        expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
        assert_int_equal(eps_params_switch(&ps, NULL), 0);
        expect_set(eps_params_active(&ps, 0), vi3);
    }
}

/* A commit that changes only parameters of the third packed word (8..10) is a new set: the
 * switch activates it and rebuilds the slot's models. */
static void test_a_change_of_params_8_to_10_alone_is_activated(void **state)
{
    (void)state;
    const set_by_id_t value = {0, 0, 0, 0, 0, 0, 0, 0, 3000, 11000, 450};
    for (uint8_t id = 8; id <= NP; id++) {
        set_by_id_t want;
        memcpy(want, vi3, sizeof want);
        want[id] = value[id];
        expect(op(0, id, EPS_PARAM_WRITE_OP_STAGE, value[id]), EPS_PARAM_ACK_RESULT_OK, value[id]);
        expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
        uint32_t rebuilt = 99u;
        assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
        assert_int_equal(rebuilt, 0u);
        expect_set(eps_params_active(&ps, 0), want);
        expect(op(0, id, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, value[id]);
        /* and back */
        expect(op(0, id, EPS_PARAM_WRITE_OP_STAGE, 0), EPS_PARAM_ACK_RESULT_OK, 0);
        expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
        assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
        assert_int_equal(rebuilt, 0u);
        expect_set(eps_params_active(&ps, 0), vi3);
    }
}

/* A discard resets staging to the latest committed values: after a commit that waits for the
 * switch, those of the commit, not the active ones nor what was staged after it. */
static void test_discard_after_a_pending_commit_keeps_the_commit(void **state)
{
    (void)state;
    expect(op(0, 3, EPS_PARAM_WRITE_OP_STAGE, 14000), EPS_PARAM_ACK_RESULT_OK, 14000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    expect(op(0, 3, EPS_PARAM_WRITE_OP_STAGE, 15000), EPS_PARAM_ACK_RESULT_OK, 15000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_DISCARD, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0); /* after two commits: the next one */
    expect(op(0, 3, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 13000);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect(op(0, 3, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 14000);
}

/* The calibration gate (docs/protocol.md, result 6): while it says no, stage and commit answer
 * LOCKED and change nothing (not the staging copy, no pending commit); read and discard work;
 * unknown op (5) and, for a stage, unknown param_id (1) come first. */
static void test_gate_locks_stage_and_commit(void **state)
{
    (void)state;
    expect(op(0, 3, EPS_PARAM_WRITE_OP_STAGE, 14000), EPS_PARAM_ACK_RESULT_OK, 14000);
    write_allowed = false;
    expect(op(0, 3, EPS_PARAM_WRITE_OP_STAGE, 15000), EPS_PARAM_ACK_RESULT_LOCKED, 15000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 9), EPS_PARAM_ACK_RESULT_LOCKED, 9);
    expect(op(9, 0, 4, 1), EPS_PARAM_ACK_RESULT_UNKNOWN_OP, 1);
    expect(op(0, 11, EPS_PARAM_WRITE_OP_STAGE, 1), EPS_PARAM_ACK_RESULT_UNKNOWN_PARAM_ID, 1);
    expect(op(0, 11, EPS_PARAM_WRITE_OP_READ, 1), EPS_PARAM_ACK_RESULT_UNKNOWN_PARAM_ID, 0);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_LOCKED, 0);
    assert_int_equal(ps.pending, 0u); /* nothing committed */
    sat_params_t staged;
    eps_params_staged(&ps, 0, &staged);
    assert_int_equal(staged.theta_b_mdeg, 14000); /* the stage before the gate, not 15000 */
    expect(op(0, 3, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 13000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_DISCARD, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    eps_params_staged(&ps, 0, &staged);
    assert_int_equal(staged.theta_b_mdeg, 13000); /* discarded */
    write_allowed = true;
    expect(op(0, 3, EPS_PARAM_WRITE_OP_STAGE, 15000), EPS_PARAM_ACK_RESULT_OK, 15000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect(op(0, 3, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 15000);
}

/* A read answers the active value and changes nothing: what was staged stays staged, and
 * nothing becomes pending. */
static void test_read_does_not_commit(void **state)
{
    (void)state;
    expect(op(0, 3, EPS_PARAM_WRITE_OP_STAGE, 14000), EPS_PARAM_ACK_RESULT_OK, 14000);
    expect(op(0, 3, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 13000);
    assert_int_equal(ps.pending, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect(op(0, 3, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 13000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect(op(0, 3, EPS_PARAM_WRITE_OP_READ, 0), EPS_PARAM_ACK_RESULT_OK, 14000);
}

/* eps_params_init starts from nothing: slots 0 and 1 with the built-in sets, 2..15 empty with
 * every value 0, whatever *ps held before (a used one, or any bytes). */
static void expect_fresh(void)
{
    expect_set(eps_params_active(&ps, 0), vi3);
    expect_set(eps_params_active(&ps, 1), rhs);
    assert_int_equal(ps.pending, 0);
    assert_int_equal(ps.valid, 0x3u); /* bit i: slot i (eps/eps_params.h) */
    static const sat_params_t zero;
    for (uint32_t s = SAT_BUILTIN_COUNT; s < EPS_PARAM_SLOTS; s++) {
        assert_null(eps_params_tire(&ps, s));
        assert_null(eps_params_active(&ps, s));
        assert_memory_equal(&ps.slot[s].active, &zero, sizeof zero);
        assert_null(ps.slot[s].measured);
        expect(op((uint8_t)s, 2, EPS_PARAM_WRITE_OP_READ, 9), EPS_PARAM_ACK_RESULT_SET_EMPTY, 0);
    }
}

static void test_init_starts_from_nothing(void **state)
{
    (void)state;
    stage_vi3(5);
    expect(op(5, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_non_null(eps_params_tire(&ps, 5));
    assert_int_equal(ps.valid, 0x23u);
    stage_vi3(6);
    expect(op(6, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0); /* pending */
    assert_int_equal(ps.pending, 0x40u);
    assert_int_equal(eps_params_init(&ps, NULL), EPS_OK);
    expect_fresh();
    /* an empty slot's staging holds 0 too: staging the five required values only (a and R_N,
     * 0 = unknown, and ids 8..10, 0 = no load scaling or lag, not) gives a complete set with
     * those 0 */
    const set_by_id_t no_a_rn = {0, 267000, 5000, 13000, 11000, 0, 7000, 0, 0, 0, 0};
    for (uint8_t id = 1; id <= NP; id++) {
        if (no_a_rn[id] != 0) {
            expect(op(2, id, EPS_PARAM_WRITE_OP_STAGE, no_a_rn[id]), EPS_PARAM_ACK_RESULT_OK,
                   no_a_rn[id]);
        }
    }
    expect(op(2, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect_set(eps_params_active(&ps, 2), no_a_rn);
    memset(&ps, 0xA5, sizeof ps);
    assert_int_equal(eps_params_init(&ps, NULL), EPS_OK);
    expect_fresh();
}

/* eps_params_staged: the staging copy in sat_params_t units (the committed set with what was
 * staged since), all 0 for an index beyond the 16 slots (eps/eps_params.h). */
static void test_staged_copy_and_beyond_the_slots(void **state)
{
    (void)state;
    static const sat_params_t zero;
    sat_params_t out;
    const uint32_t beyond[] = {EPS_PARAM_SLOTS, EPS_PARAM_SLOTS + 1u, UINT32_MAX};
    for (size_t i = 0; i < sizeof beyond / sizeof beyond[0]; i++) {
        memset(&out, 0x5A, sizeof out);
        eps_params_staged(&ps, beyond[i], &out);
        assert_memory_equal(&out, &zero, sizeof out);
    }
    /* nothing is read past the slots: with non-zero bytes after them, still all 0 */
    static struct {
        eps_params_t ps;
        uint8_t after[512];
    } w;
    assert_int_equal(eps_params_init(&w.ps, NULL), EPS_OK);
    memset(w.after, 0xA5, sizeof w.after);
    memset(&out, 0x5A, sizeof out);
    eps_params_staged(&w.ps, EPS_PARAM_SLOTS, &out);
    assert_memory_equal(&out, &zero, sizeof out);
    eps_params_staged(&ps, 0u, &out);
    expect_set(&out, vi3);
    eps_params_staged(&ps, 15u, &out);
    assert_memory_equal(&out, &zero, sizeof out);
    expect(op(15, 4, EPS_PARAM_WRITE_OP_STAGE, 12345), EPS_PARAM_ACK_RESULT_OK, 12345);
    eps_params_staged(&ps, 15u, &out);
    assert_int_equal(out.k_t_e4, 12345);
    assert_int_equal(out.c_theta_mNm_per_deg, 0);
}

/* eps_params_attach: checked at once, active from the switch, in an empty slot at once */
static void test_attach_becomes_active_at_the_switch(void **state)
{
    (void)state;
    assert_int_equal(model3(0), SAT_ERR_NOT_AVAILABLE);
    assert_int_equal(eps_params_attach(&ps, 0u, &sat_lut_measured_example), EPS_OK);
    /* until the switch the slot evaluates as before; the table is what it will have */
    assert_int_equal(model3(0), SAT_ERR_NOT_AVAILABLE);
    assert_ptr_equal(eps_params_table(&ps, 0u), &sat_lut_measured_example);
    assert_int_not_equal(ps.pending, 0u);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_int_equal(model3(0), SAT_OK);
    expect_set(eps_params_active(&ps, 0), vi3); /* the set unchanged */
    assert_int_equal(ps.pending, 0u);
    /* and off again */
    assert_int_equal(eps_params_attach(&ps, 0u, NULL), EPS_OK);
    assert_int_equal(model3(0), SAT_OK);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_int_equal(model3(0), SAT_ERR_NOT_AVAILABLE);
    assert_null(eps_params_table(&ps, 0u));
    /* an empty slot takes it at once (no model reads it), without a pending switch */
    assert_int_equal(eps_params_attach(&ps, 9u, &sat_lut_measured_example), EPS_OK);
    assert_int_equal(ps.pending, 0u);
    assert_ptr_equal(ps.slot[9].measured, &sat_lut_measured_example);
    stage_vi3(9);
    expect(op(9, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_int_equal(model3(9), SAT_OK);
}

static void test_attach_with_a_pending_commit(void **state)
{
    (void)state;
    /* a commit and an attach of the same slot before one switch: both at the switch */
    expect(op(0, 2, EPS_PARAM_WRITE_OP_STAGE, 4000), EPS_PARAM_ACK_RESULT_OK, 4000);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_attach(&ps, 0u, &sat_lut_measured_example), EPS_OK);
    assert_int_equal(eps_params_active(&ps, 0)->theta_a_mdeg, 5000);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_int_equal(eps_params_active(&ps, 0)->theta_a_mdeg, 4000);
    assert_int_equal(model3(0), SAT_OK);
    /* an empty slot with a pending commit takes the table at the switch too */
    stage_vi3(4);
    expect(op(4, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_attach(&ps, 4u, &sat_lut_measured_example), EPS_OK);
    assert_null(eps_params_tire(&ps, 4));
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    assert_int_equal(model3(4), SAT_OK);
    /* staging after an attach alone: the active set, and what was staged stays staged */
    expect(op(1, 7, EPS_PARAM_WRITE_OP_STAGE, 40000), EPS_PARAM_ACK_RESULT_OK, 40000);
    assert_int_equal(eps_params_attach(&ps, 1u, &sat_lut_measured_example), EPS_OK);
    sat_params_t staged;
    eps_params_staged(&ps, 1u, &staged);
    assert_int_equal(staged.r_n_N, 40000);
    assert_int_equal(eps_params_switch(&ps, NULL), 0);
    expect_set(eps_params_active(&ps, 1), rhs);
    eps_params_staged(&ps, 1u, &staged);
    assert_int_equal(staged.r_n_N, 40000);
}

static void test_two_attaches_before_one_switch(void **state)
{
    (void)state;
    assert_int_equal(eps_params_attach(&ps, 0u, &sat_lut_measured_example), EPS_OK);
    assert_int_equal(eps_params_attach(&ps, 1u, &sat_lut_measured_example), EPS_OK);
    assert_int_equal(eps_params_attach(&ps, 1u, NULL), EPS_OK); /* the last one counts */
    assert_int_equal(eps_params_attach(&ps, 1u, &sat_lut_measured_example), EPS_OK);
    assert_int_equal(model3(0), SAT_ERR_NOT_AVAILABLE);
    /* slot 0 first (its attach came first), then slot 1 with the last table given */
    uint32_t rebuilt = 99u;
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, 0u);
    assert_int_equal(model3(0), SAT_OK);
    assert_int_equal(model3(1), SAT_ERR_NOT_AVAILABLE);
    assert_true(eps_params_waiting(&ps, 1u));
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, 1u);
    assert_int_equal(model3(1), SAT_OK);
    assert_int_equal(ps.pending, 0u);
}

/* One activation per switch, oldest commit first; a slot committed again while it waits keeps
 * its place with the latest set; nothing waiting: nothing rebuilt */
static void test_one_activation_per_switch_in_commit_order(void **state)
{
    (void)state;
    const uint8_t order[3] = {5u, 3u, 9u};
    for (uint32_t k = 0u; k < 3u; k++) {
        stage_vi3(order[k]);
        expect(op(order[k], 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    }
    expect(op(5, 2, EPS_PARAM_WRITE_OP_STAGE, 4000), EPS_PARAM_ACK_RESULT_OK, 4000);
    expect(op(5, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    /* the switch after these four commits activates nothing: they were its tick's work */
    uint32_t none = 99u;
    assert_int_equal(eps_params_switch(&ps, &none), 0);
    assert_int_equal(none, EPS_PARAM_SLOTS);
    for (uint32_t k = 0u; k < 3u; k++) {
        for (uint32_t j = k; j < 3u; j++) {
            assert_true(eps_params_waiting(&ps, order[j]));
            assert_null(eps_params_active(&ps, order[j]));
        }
        uint32_t rebuilt = 99u;
        assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
        assert_int_equal(rebuilt, order[k]);
        assert_false(eps_params_waiting(&ps, order[k]));
        assert_non_null(eps_params_active(&ps, order[k]));
    }
    assert_int_equal(eps_params_active(&ps, 5)->theta_a_mdeg, 4000); /* the latest commit */
    assert_int_equal(eps_params_active(&ps, 3)->theta_a_mdeg, 5000);
    uint32_t rebuilt = 99u;
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
    assert_false(eps_params_waiting(&ps, 16u));
}

/* A refused commit is validation work too: with a passed one in the same tick, that tick's
 * switch activates nothing, the next one does (docs/protocol.md note 12) */
static void test_a_refused_commit_counts_toward_the_switch_rule(void **state)
{
    (void)state;
    expect(op(6, 2, EPS_PARAM_WRITE_OP_STAGE, 4000), EPS_PARAM_ACK_RESULT_OK, 4000);
    expect(op(6, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_SET_INCONSISTENT, 0);
    stage_vi3(9);
    expect(op(9, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    uint32_t rebuilt = 99u;
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
    assert_true(eps_params_waiting(&ps, 9u));
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, 9u);
    /* one commit alone: active at the switch of its own tick */
    expect(op(9, 2, EPS_PARAM_WRITE_OP_STAGE, 4000), EPS_PARAM_ACK_RESULT_OK, 4000);
    expect(op(9, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, 9u);
    assert_int_equal(eps_params_active(&ps, 9)->theta_a_mdeg, 4000);
}

/* A commit of the active set itself (the table unchanged) rebuilds nothing; the same commit
 * after an attach rebuilds the models */
static void test_commit_of_the_active_set_rebuilds_nothing(void **state)
{
    (void)state;
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_true(eps_params_waiting(&ps, 0u));
    static sat_tire_t before;
    before = ps.slot[0].tire;
    memset(&ps.slot[0].tire, 0x5A, sizeof ps.slot[0].tire); /* a rebuild would overwrite it */
    uint32_t rebuilt = 99u;
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
    assert_false(eps_params_waiting(&ps, 0u));
    const uint8_t *b = (const uint8_t *)&ps.slot[0].tire;
    for (size_t i = 0u; i < sizeof ps.slot[0].tire; i++) {
        assert_int_equal(b[i], 0x5Au);
    }
    ps.slot[0].tire = before;
    /* the table it has already: nothing waits */
    assert_int_equal(eps_params_attach(&ps, 1u, NULL), EPS_OK);
    assert_false(eps_params_waiting(&ps, 1u));
    /* a table and then the same set: rebuilt, with the table */
    assert_int_equal(eps_params_attach(&ps, 0u, &sat_lut_measured_example), EPS_OK);
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, 0u);
    assert_int_equal(model3(0), SAT_OK);
    expect_set(eps_params_active(&ps, 0), vi3);
    /* that activation used the table up: the same set once more rebuilds nothing */
    expect(op(0, 0, EPS_PARAM_WRITE_OP_COMMIT, 0), EPS_PARAM_ACK_RESULT_OK, 0);
    assert_int_equal(eps_params_switch(&ps, &rebuilt), 0);
    assert_int_equal(rebuilt, EPS_PARAM_SLOTS);
}

/* eps_params_table() beyond the slots: NULL, without reading past them (the bytes after the
 * slots are set to 0xA5 here, so a read of a 17th slot would not give NULL) */
static void test_table_beyond_the_slots(void **state)
{
    (void)state;
    static struct {
        eps_params_t ps;
        uint8_t after[2u * sizeof(eps_param_slot_t)];
    } guarded;
    assert_int_equal(eps_params_init(&guarded.ps, NULL), EPS_OK);
    memset(guarded.after, 0xA5, sizeof guarded.after);
    memset(&guarded.ps.valid, 0xA5, sizeof guarded.ps.valid);
    memset(&guarded.ps.pending, 0xA5, sizeof guarded.ps.pending);
    assert_null(eps_params_table(&guarded.ps, 16u));
    assert_null(eps_params_table(&guarded.ps, 17u));
    assert_null(eps_params_table(&guarded.ps, 0xFFFFFFFFu));
    assert_null(eps_params_table(&guarded.ps, 15u)); /* the last slot: none attached */
}

static void test_attach_refusals_change_nothing(void **state)
{
    (void)state;
    static sat_lut_t malformed;
    malformed = sat_lut_measured_example;
    malformed.n = 1u;
    static sat_lut_t normalized; /* well formed, but not a slip/torque table */
    normalized = sat_lut_measured_example;
    normalized.quantity = SAT_LUT_QTY_NORMALIZED;
    static eps_params_t before;
    memcpy(&before, &ps, sizeof before);
    assert_int_equal(eps_params_attach(&ps, 0u, &malformed), EPS_ERR_CONFIG);
    assert_int_equal(eps_params_attach(&ps, 0u, &normalized), EPS_ERR_CONFIG);
    assert_int_equal(eps_params_attach(&ps, 5u, &malformed), EPS_ERR_CONFIG); /* empty slot */
    assert_int_equal(eps_params_attach(&ps, 16u, &sat_lut_measured_example), EPS_ERR_CONFIG);
    assert_int_equal(eps_params_attach(&ps, 0xFFFFFFFFu, NULL), EPS_ERR_CONFIG);
    assert_memory_equal(&before, &ps, sizeof before);
    assert_null(eps_params_table(&ps, 16u));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_builtin_sets_and_empty_slots, setup),
        cmocka_unit_test_setup(test_unknown_op_first, setup),
        cmocka_unit_test_setup(test_unknown_param_id, setup),
        cmocka_unit_test_setup(test_stage_ranges, setup),
        cmocka_unit_test_setup(test_commit_into_empty_slot_switches_between_ticks, setup),
        cmocka_unit_test_setup(test_commit_refused_incomplete_and_reset, setup),
        cmocka_unit_test_setup(test_commit_refused_theta_order_keeps_set, setup),
        cmocka_unit_test_setup(test_discard, setup),
        cmocka_unit_test_setup(test_overwrite_builtin_and_stage_after_commit, setup),
        cmocka_unit_test_setup(test_param_set_nibble, setup),
        cmocka_unit_test_setup(test_active_set_read_back, setup),
        cmocka_unit_test_setup(test_refused_measured_table_leaves_slot_without_one, setup),
        cmocka_unit_test_setup(test_odd_values_round_trip, setup),
        cmocka_unit_test_setup(test_every_field_at_its_ends_round_trips, setup),
        cmocka_unit_test_setup(test_new_params_out_of_range_change_nothing, setup),
        cmocka_unit_test_setup(test_a_change_of_params_8_to_10_alone_is_activated, setup),
        cmocka_unit_test_setup(test_discard_after_a_pending_commit_keeps_the_commit, setup),
        cmocka_unit_test_setup(test_read_does_not_commit, setup),
        cmocka_unit_test_setup(test_gate_locks_stage_and_commit, setup),
        cmocka_unit_test_setup(test_init_starts_from_nothing, setup),
        cmocka_unit_test_setup(test_staged_copy_and_beyond_the_slots, setup),
        cmocka_unit_test_setup(test_attach_becomes_active_at_the_switch, setup),
        cmocka_unit_test_setup(test_attach_with_a_pending_commit, setup),
        cmocka_unit_test_setup(test_two_attaches_before_one_switch, setup),
        cmocka_unit_test_setup(test_one_activation_per_switch_in_commit_order, setup),
        cmocka_unit_test_setup(test_commit_of_the_active_set_rebuilds_nothing, setup),
        cmocka_unit_test_setup(test_a_refused_commit_counts_toward_the_switch_rule, setup),
        cmocka_unit_test_setup(test_attach_refusals_change_nothing, setup),
        cmocka_unit_test_setup(test_table_beyond_the_slots, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
