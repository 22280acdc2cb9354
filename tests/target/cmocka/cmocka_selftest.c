/*
 * cmocka_selftest.c - the negative control of the target's cmocka.h: two of four tests fail
 * (an integer assertion, fail_msg), so the image must print both failures and exit with 2,
 * the number of failed tests; a setup's state must reach its test.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

static int value = 41;

static int setup(void **state)
{
    value = 42;
    *state = &value;
    return 0;
}

static void test_passes(void **state)
{
    assert_ptr_equal(*state, &value);
    assert_int_equal(*(int *)*state, 42);
    assert_in_range(5, 1, 9);
    assert_memory_equal("abc", "abc", 3);
    assert_string_equal("abc", "abc");
}

static void test_int_fails(void **state)
{
    (void)state;
    assert_int_equal(1, 2);
    value = 0; /* not reached */
}

static void test_fail_msg_fails(void **state)
{
    (void)state;
    fail_msg("frame 0x%x #%u not sent", 0x111u, 3u);
}

static void test_after_the_failures(void **state)
{
    (void)state;
    assert_int_equal(value, 42); /* the failed tests stopped at their assertion */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_passes, setup),
        cmocka_unit_test(test_int_fails),
        cmocka_unit_test(test_fail_msg_fails),
        cmocka_unit_test(test_after_the_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
