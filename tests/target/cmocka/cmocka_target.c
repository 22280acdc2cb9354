/*
 * cmocka_target.c - the runner and the assertions of cmocka.h on the mps2 port's console.
 */
#include "cmocka.h"

#include <string.h>

#include "eps_port_mps2.h"

static jmp_buf test_exit;

static void check_failed(void)
{
    longjmp(test_exit, 1);
}

void sat_target_fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    eps_mps2_printf("[  ERROR   ] %s:%d: failure: ", file, line);
    eps_mps2_vprintf(fmt, ap);
    eps_mps2_puts("\n");
    va_end(ap);
    longjmp(test_exit, 1);
}

void sat_target_check_true(int ok, const char *text, const char *file, int line)
{
    if (!ok) {
        eps_mps2_printf("[  ERROR   ] %s:%d: failure: %s\n", file, line, text);
        check_failed();
    }
}

void sat_target_check_int(uintmax_t a, uintmax_t b, int want_equal, const char *file, int line)
{
    if ((a == b) != (want_equal != 0)) {
        eps_mps2_printf("[  ERROR   ] %s:%d: failure: %jd (%#jx) %s %jd (%#jx)\n", file, line,
                        (intmax_t)a, a, want_equal ? "!=" : "==", (intmax_t)b, b);
        check_failed();
    }
}

void sat_target_check_range(uintmax_t v, uintmax_t lo, uintmax_t hi, const char *file, int line)
{
    if ((v < lo) || (v > hi)) {
        eps_mps2_printf("[  ERROR   ] %s:%d: failure: %jd is not within the range [%jd, %jd]\n",
                        file, line, (intmax_t)v, (intmax_t)lo, (intmax_t)hi);
        check_failed();
    }
}

void sat_target_check_memory(const void *a, const void *b, size_t n, const char *file, int line)
{
    const unsigned char *x = a;
    const unsigned char *y = b;
    for (size_t i = 0; i < n; i++) {
        if (x[i] != y[i]) {
            eps_mps2_printf("[  ERROR   ] %s:%d: failure: byte %zu of %zu differs: 0x%02x != "
                            "0x%02x\n",
                            file, line, i, n, x[i], y[i]);
            check_failed();
        }
    }
}

void sat_target_check_string(const char *a, const char *b, const char *file, int line)
{
    if (strcmp(a, b) != 0) {
        eps_mps2_printf("[  ERROR   ] %s:%d: failure: \"%s\" != \"%s\"\n", file, line, a, b);
        check_failed();
    }
}

void sat_target_check_ptr(const void *a, const void *b, int want_equal, const char *file, int line)
{
    if ((a == b) != (want_equal != 0)) {
        eps_mps2_printf("[  ERROR   ] %s:%d: failure: %p %s %p\n", file, line, a,
                        want_equal ? "!=" : "==", b);
        check_failed();
    }
}

/* runs fn(state) with a failed assertion ending it: 0 = passed */
static int run_one(CMUnitTestFunction fn, void **state)
{
    if (setjmp(test_exit) != 0) {
        return 1;
    }
    fn(state);
    return 0;
}

static int run_fixture(CMFixtureFunction fn, void **state)
{
    if (fn == NULL) {
        return 0;
    }
    if (setjmp(test_exit) != 0) {
        return 1;
    }
    return fn(state);
}

int sat_target_run_group(const char *group, const struct CMUnitTest *tests, size_t count,
                         CMFixtureFunction group_setup, CMFixtureFunction group_teardown)
{
    void *group_state = NULL;
    int failed = 0;
    eps_mps2_printf("[==========] %s: Running %zu test(s).\n", group, count);
    if (run_fixture(group_setup, &group_state) != 0) {
        eps_mps2_printf("[  ERROR   ] %s: the group setup failed\n", group);
        return (int)count;
    }
    for (size_t i = 0; i < count; i++) {
        const struct CMUnitTest *t = &tests[i];
        void *state = (t->initial_state != NULL) ? t->initial_state : group_state;
        eps_mps2_printf("[ RUN      ] %s\n", t->name);
        int bad = run_fixture(t->setup_func, &state);
        if (bad != 0) {
            eps_mps2_printf("[  ERROR   ] %s: the setup failed\n", t->name);
        } else {
            bad = run_one(t->test_func, &state);
            if (run_fixture(t->teardown_func, &state) != 0) {
                eps_mps2_printf("[  ERROR   ] %s: the teardown failed\n", t->name);
                bad = 1;
            }
        }
        eps_mps2_printf("%s %s\n", (bad != 0) ? "[  FAILED  ]" : "[       OK ]", t->name);
        failed += bad;
    }
    (void)run_fixture(group_teardown, &group_state);
    eps_mps2_printf("[==========] %s: %zu test(s) run.\n", group, count);
    if (failed == 0) {
        eps_mps2_printf("[  PASSED  ] %zu test(s).\n", count);
    } else {
        eps_mps2_printf("[  FAILED  ] %d test(s).\n", failed);
    }
    return failed;
}
