/*
 * cmocka.h - the part of cmocka's API that the suites of tests/unit and tests/firmware use,
 * for targets without cmocka (arm-none-eabi): test groups with setup and teardown, and the
 * assertions, with cmocka's semantics (integers compared as uintmax_t, assert_in_range too).
 * A failed assertion prints its place and values to the console of the mps2 port and ends
 * the test by longjmp; cmocka_run_group_tests returns the number of failed tests, which main
 * returns as the exit status. No mocks, no allocation checks, no signal handling: a crash is
 * the port's unexpected-exception exit instead.
 */
#ifndef SAT_TARGET_CMOCKA_H
#define SAT_TARGET_CMOCKA_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

typedef void (*CMUnitTestFunction)(void **state);
typedef int (*CMFixtureFunction)(void **state);

struct CMUnitTest {
    const char *name;
    CMUnitTestFunction test_func;
    CMFixtureFunction setup_func;
    CMFixtureFunction teardown_func;
    void *initial_state;
};

#define cmocka_unit_test(f)                                                                        \
    {                                                                                              \
#f, f, NULL, NULL, NULL                                                                    \
    }
#define cmocka_unit_test_setup(f, setup)                                                           \
    {                                                                                              \
#f, f, setup, NULL, NULL                                                                   \
    }
#define cmocka_unit_test_teardown(f, teardown)                                                     \
    {                                                                                              \
#f, f, NULL, teardown, NULL                                                                \
    }
#define cmocka_unit_test_setup_teardown(f, setup, teardown)                                        \
    {                                                                                              \
#f, f, setup, teardown, NULL                                                               \
    }

#define cmocka_run_group_tests(tests, group_setup, group_teardown)                                 \
    sat_target_run_group(#tests, tests, sizeof(tests) / sizeof((tests)[0]), group_setup,           \
                         group_teardown)

int sat_target_run_group(const char *group, const struct CMUnitTest *tests, size_t count,
                         CMFixtureFunction group_setup, CMFixtureFunction group_teardown);

/* the checks behind the assertions: each returns only when the assertion holds */
void sat_target_check_true(int ok, const char *text, const char *file, int line);
void sat_target_check_int(uintmax_t a, uintmax_t b, int want_equal, const char *file, int line);
void sat_target_check_range(uintmax_t v, uintmax_t lo, uintmax_t hi, const char *file, int line);
void sat_target_check_memory(const void *a, const void *b, size_t n, const char *file, int line);
void sat_target_check_string(const char *a, const char *b, const char *file, int line);
void sat_target_check_ptr(const void *a, const void *b, int want_equal, const char *file, int line);
#if defined(__GNUC__)
__attribute__((noreturn, format(printf, 3, 4)))
#endif
void sat_target_fail(const char *file, int line, const char *fmt, ...);

#define assert_true(c) sat_target_check_true((c) ? 1 : 0, #c, __FILE__, __LINE__)
#define assert_false(c) sat_target_check_true((c) ? 0 : 1, "!(" #c ")", __FILE__, __LINE__)
#define assert_int_equal(a, b)                                                                     \
    sat_target_check_int((uintmax_t)(a), (uintmax_t)(b), 1, __FILE__, __LINE__)
#define assert_int_not_equal(a, b)                                                                 \
    sat_target_check_int((uintmax_t)(a), (uintmax_t)(b), 0, __FILE__, __LINE__)
#define assert_in_range(v, lo, hi)                                                                 \
    sat_target_check_range((uintmax_t)(v), (uintmax_t)(lo), (uintmax_t)(hi), __FILE__, __LINE__)
#define assert_memory_equal(a, b, n)                                                               \
    sat_target_check_memory((a), (b), (size_t)(n), __FILE__, __LINE__)
#define assert_string_equal(a, b) sat_target_check_string((a), (b), __FILE__, __LINE__)
#define assert_ptr_equal(a, b) sat_target_check_ptr((a), (b), 1, __FILE__, __LINE__)
#define assert_ptr_not_equal(a, b) sat_target_check_ptr((a), (b), 0, __FILE__, __LINE__)
#define assert_null(p) sat_target_check_ptr((p), NULL, 1, __FILE__, __LINE__)
#define assert_non_null(p) sat_target_check_ptr((p), NULL, 0, __FILE__, __LINE__)
#define fail() sat_target_fail(__FILE__, __LINE__, "fail()")
#define fail_msg(...) sat_target_fail(__FILE__, __LINE__, __VA_ARGS__)

#endif /* SAT_TARGET_CMOCKA_H */
