/* Unit tests of sat_tire.c: model dispatch, result precedence and failures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "sat/sat.h"

static void test_model0_is_the_analytic_model(void **state)
{
    (void)state;
    sat_tire_t t;
    sat_analytic_t a;
    assert_int_equal(sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_VI3], NULL), SAT_OK);
    assert_int_equal(sat_analytic_init(&a, &sat_builtin_params[SAT_BUILTIN_VI3]), SAT_OK);
    const int32_t slips[] = {0,     1,     -1,    4999,      5000,      5001,
                             12999, 13000, 13001, INT32_MIN, INT32_MAX, -6000};
    for (size_t i = 0; i < sizeof slips / sizeof slips[0]; i++) {
        sat_torque_t got;
        sat_torque_t want = sat_analytic_eval(&a, slips[i]);
        assert_int_equal(sat_tire_eval(&t, SAT_MODEL_ANALYTIC, slips[i], &got), SAT_OK);
        assert_int_equal(got.torque_mNm, want.torque_mNm);
        assert_int_equal(got.rounded_away, want.rounded_away);
        assert_int_equal(got.flags, want.flags);
    }
}

static void test_unknown_model(void **state)
{
    (void)state;
    sat_tire_t t;
    assert_int_equal(sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_RHS], NULL), SAT_OK);
    const int32_t bad[] = {-1, SAT_MODEL_COUNT, 15, INT32_MIN, INT32_MAX};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sat_torque_t out = {123, 0xFFu, 1u};
        assert_int_equal(sat_tire_eval(&t, bad[i], 1000, &out), SAT_ERR_UNKNOWN_MODEL);
        assert_int_equal(out.torque_mNm, 0);
        assert_int_equal(out.rounded_away, 0);
        assert_int_equal(out.flags, 0u);
    }
}

static void test_not_available(void **state)
{
    (void)state;
    sat_tire_t t;
    sat_torque_t out = {123, 0xFFu, 1u};
    /* RHS has no contact length: Smiley-Horne needs it; no measured table attached */
    assert_int_equal(sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_RHS], NULL), SAT_OK);
    assert_int_equal(sat_tire_eval(&t, SAT_MODEL_SMILEY_HORNE, 1000, &out), SAT_ERR_NOT_AVAILABLE);
    assert_int_equal(out.torque_mNm, 0);
    assert_int_equal(out.rounded_away, 0);
    assert_int_equal(out.flags, 0u);
    assert_int_equal(sat_tire_eval(&t, SAT_MODEL_MEASURED, 1000, &out), SAT_ERR_NOT_AVAILABLE);
}

static void test_null_and_failed_init(void **state)
{
    (void)state;
    sat_tire_t t;
    sat_torque_t out = {123, 0xFFu, 1u};
    assert_int_equal(sat_tire_init(NULL, &sat_builtin_params[0], NULL), SAT_ERR_NULL);
    memset(&t, 0x5A, sizeof t);
    assert_int_equal(sat_tire_init(&t, NULL, NULL), SAT_ERR_NULL);
    assert_int_equal(sat_tire_eval(&t, SAT_MODEL_ANALYTIC, 1000, &out), SAT_ERR_NULL);
    assert_int_equal(out.torque_mNm, 0);
    assert_int_equal(out.rounded_away, 0);
    sat_params_t bad = sat_builtin_params[SAT_BUILTIN_VI3];
    bad.k_t_e4 = 0;
    memset(&t, 0x5A, sizeof t);
    assert_int_equal(sat_tire_init(&t, &bad, NULL), SAT_ERR_K_T_RANGE);
    assert_int_equal(sat_tire_eval(&t, SAT_MODEL_ANALYTIC, 1000, &out), SAT_ERR_NULL);
    assert_int_equal(sat_tire_eval(NULL, SAT_MODEL_ANALYTIC, 1000, &out), SAT_ERR_NULL);
    assert_int_equal(sat_tire_eval(NULL, SAT_MODEL_ANALYTIC, 1000, NULL), SAT_ERR_NULL);
}

/* sat_tire_t.available has bit (1 << model) of each model the set supports (sat/sat.h): models
 * 0 and 1 always, 2 with a and R_N known, 3 with a measured table. */
static void test_available_models(void **state)
{
    (void)state;
    sat_tire_t t;
    assert_int_equal(sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_VI3], NULL), SAT_OK);
    assert_int_equal(t.available, 0x7u);
    assert_int_equal(
        sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_VI3], &sat_lut_measured_example), SAT_OK);
    assert_int_equal(t.available, 0xFu);
    assert_int_equal(sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_RHS], NULL), SAT_OK);
    assert_int_equal(t.available, 0x3u);
    assert_int_equal(
        sat_tire_init(&t, &sat_builtin_params[SAT_BUILTIN_RHS], &sat_lut_measured_example), SAT_OK);
    assert_int_equal(t.available, 0xBu);
    sat_torque_t out;
    assert_int_equal(sat_tire_eval(&t, SAT_MODEL_MEASURED, 1000, &out), SAT_OK);
    assert_int_equal(sat_tire_eval(&t, SAT_MODEL_SMILEY_HORNE, 1000, &out), SAT_ERR_NOT_AVAILABLE);
    /* beyond theta_B: 0, out of range, not rounded, whatever *out held */
    out.torque_mNm = 123;
    out.rounded_away = 1u;
    out.flags = 0xFFu;
    assert_int_equal(sat_tire_eval(&t, SAT_MODEL_ANALYTIC, -13001, &out), SAT_OK);
    assert_int_equal(out.torque_mNm, 0);
    assert_int_equal(out.rounded_away, 0);
    assert_int_equal(out.flags, SAT_FLAG_OUT_OF_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model0_is_the_analytic_model),
        cmocka_unit_test(test_unknown_model),
        cmocka_unit_test(test_not_available),
        cmocka_unit_test(test_null_and_failed_init),
        cmocka_unit_test(test_available_models),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
