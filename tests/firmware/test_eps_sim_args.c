/* Unit tests of eps-sim's option parser (firmware/port/linux/eps_sim_args.c, getopt_long):
 * every option and its range, both value spellings, the one-line messages and the results
 * that main() turns into the exit status (RUN: run, HELP: 0, BAD: 2). tests/python/
 * test_eps_sim.py checks the same through the binary. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "eps_sim_args.h"
#include "sat/sat.h"
#include "sat/sat_lut.h"

static eps_config_t cfg;
static const char *ifname;
static char out_text[8192];
static char err_text[1024];

/* Parses the NULL-terminated words (argv[0] = "eps-sim"), keeping what went to out and err. */
static eps_sim_args_result_t parse_words(const char *const *words)
{
    char *argv[32];
    int argc = 0;
    argv[argc++] = (char *)"eps-sim";
    for (; words[argc - 1] != NULL; argc++) {
        assert_true(argc < 31);
        argv[argc] = (char *)words[argc - 1];
    }
    argv[argc] = NULL;
    eps_loop_config_default(&cfg);
    ifname = NULL;
    FILE *out = tmpfile();
    FILE *err = tmpfile();
    assert_non_null(out);
    assert_non_null(err);
    const eps_sim_args_result_t r = eps_sim_parse_args(argc, argv, &cfg, &ifname, out, err);
    rewind(out);
    rewind(err);
    const size_t no = fread(out_text, 1, sizeof out_text - 1u, out);
    const size_t ne = fread(err_text, 1, sizeof err_text - 1u, err);
    out_text[no] = '\0';
    err_text[ne] = '\0';
    fclose(out);
    fclose(err);
    return r;
}

#define PARSE(...) parse_words((const char *const[]){__VA_ARGS__, NULL})

/* BAD, nothing on out, exactly one line "eps-sim: ..." on err that contains each of words */
static void expect_bad_line(eps_sim_args_result_t r, const char *w1, const char *w2)
{
    assert_int_equal(r, EPS_SIM_ARGS_BAD);
    assert_string_equal(out_text, "");
    assert_true(strncmp(err_text, "eps-sim: ", 9) == 0);
    const char *nl = strchr(err_text, '\n');
    assert_non_null(nl);
    assert_int_equal(nl[1], '\0'); /* one line */
    if (w1 != NULL) {
        assert_non_null(strstr(err_text, w1));
    }
    if (w2 != NULL) {
        assert_non_null(strstr(err_text, w2));
    }
}

static void test_defaults_and_every_option(void **state)
{
    (void)state;
    assert_int_equal(PARSE("--can", "vcan0"), EPS_SIM_ARGS_RUN);
    assert_int_equal(EPS_SIM_ARGS_RUN, 0);
    assert_string_equal(ifname, "vcan0");
    eps_config_t d;
    eps_loop_config_default(&d);
    assert_memory_equal(&cfg, &d, sizeof cfg);
    assert_string_equal(err_text, "");

    assert_int_equal(PARSE("--period-us", "50", "--timeout-ms=60000", "--max-per-tick", "32",
                           "--ramp-nm-per-s=10000000", "--attach-measured", "15", "--can=can1"),
                     EPS_SIM_ARGS_RUN);
    assert_string_equal(ifname, "can1");
    assert_int_equal(cfg.period_us, 50);
    assert_int_equal(cfg.timeout_us, 60000000u);
    assert_int_equal(cfg.max_per_tick, 32);
    assert_int_equal(cfg.max_rx_per_tick, EPS_DEFAULT_MAX_RX_PER_TICK); /* 256 >= 2 * 32 */
    assert_int_equal(cfg.ramp_Nm_per_s, 10000000u);
    assert_ptr_equal(cfg.measured[15], &sat_lut_measured_example);
    assert_null(cfg.measured[0]);
    assert_string_equal(err_text, "");

    /* the last --can wins; "--" ends the options */
    assert_int_equal(PARSE("--can", "a", "--can", "b", "--"), EPS_SIM_ARGS_RUN);
    assert_string_equal(ifname, "b");
    /* a value may start with '-': it is the value, as getopt_long takes it */
    assert_int_equal(PARSE("--can", "--period-us"), EPS_SIM_ARGS_RUN);
    assert_string_equal(ifname, "--period-us");
}

static void test_help(void **state)
{
    (void)state;
    assert_int_equal(PARSE("--help"), EPS_SIM_ARGS_HELP);
    assert_non_null(strstr(out_text, "usage: eps-sim --can IFNAME"));
    assert_non_null(strstr(out_text, "exit status"));
    assert_string_equal(err_text, "");
    assert_int_equal(PARSE("-h"), EPS_SIM_ARGS_HELP);
    /* in order: --help before a bad option is help, after it the error */
    assert_int_equal(PARSE("-h", "--bogus"), EPS_SIM_ARGS_HELP);
    expect_bad_line(PARSE("--bogus", "-h"), "unknown option '--bogus'", NULL);
    expect_bad_line(PARSE("--help=1"), "--help takes no value", NULL);
}

static void test_version(void **state)
{
    (void)state;
    /* one line "eps-sim MAJOR.MINOR.PATCH" from sat.h's three numbers, nothing on err */
    char want[64];
    (void)snprintf(want, sizeof want, "eps-sim %d.%d.%d\n", SAT_VERSION_MAJOR, SAT_VERSION_MINOR,
                   SAT_VERSION_PATCH);
    assert_int_equal(PARSE("--version"), EPS_SIM_ARGS_VERSION);
    assert_string_equal(out_text, want);
    assert_string_equal(err_text, "");
    assert_null(ifname);
    /* in order, as --help: first wins; it is listed in the usage and takes no value */
    assert_int_equal(PARSE("--can", "vcan0", "--version", "--bogus"), EPS_SIM_ARGS_VERSION);
    assert_string_equal(out_text, want);
    expect_bad_line(PARSE("--bogus", "--version"), "unknown option '--bogus'", NULL);
    expect_bad_line(PARSE("--version=1"), "--version takes no value", NULL);
    expect_bad_line(PARSE("--vers"), "unknown option '--vers'", NULL);
    assert_int_equal(PARSE("--help"), EPS_SIM_ARGS_HELP);
    assert_non_null(strstr(out_text, "  --version "));
}

static void test_bad_values_name_option_and_reason(void **state)
{
    (void)state;
    expect_bad_line(PARSE("--can", "vcan0", "--period-us", "abc"), "'abc' for --period-us",
                    "50..100000");
    expect_bad_line(PARSE("--can", "vcan0", "--period-us", "49"), "--period-us", "'49'");
    expect_bad_line(PARSE("--can", "vcan0", "--period-us", "100001"), "--period-us", "100 ms");
    expect_bad_line(PARSE("--can", "vcan0", "--period-us", "+100"), "--period-us", "'+100'");
    expect_bad_line(PARSE("--can", "vcan0", "--period-us", " 100"), "--period-us", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--period-us=0x10"), "--period-us", "'0x10'");
    expect_bad_line(PARSE("--can", "vcan0", "--timeout-ms", "0"), "--timeout-ms", "1..60000");
    expect_bad_line(PARSE("--can", "vcan0", "--timeout-ms", "-5"), "--timeout-ms", "'-5'");
    expect_bad_line(PARSE("--can", "vcan0", "--timeout-ms", "60001"), "--timeout-ms", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--max-per-tick", "0"), "--max-per-tick", "1..32");
    expect_bad_line(PARSE("--can", "vcan0", "--max-per-tick", "33"), "--max-per-tick", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--max-per-tick", "16x"), "--max-per-tick", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--max-per-tick", "99999999999999999999"),
                    "--max-per-tick", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--ramp-nm-per-s", ""), "--ramp-nm-per-s",
                    "1..10000000");
    expect_bad_line(PARSE("--can", "vcan0", "--ramp-nm-per-s", "10000001"), "--ramp-nm-per-s",
                    NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--attach-measured", "16"), "--attach-measured",
                    "0..15");
    expect_bad_line(PARSE("--can", "vcan0", "--attach-measured", "x"), "--attach-measured", NULL);
    /* --can's value is named too (before: "bad interface name", without the option) */
    expect_bad_line(PARSE("--can", "a_name_longer_than_15"), "for --can", "interface name");
    expect_bad_line(PARSE("--can="), "for --can", "1..15 characters");
}

static void test_unknown_incomplete_and_operands(void **state)
{
    (void)state;
    expect_bad_line(PARSE("--can", "vcan0", "--bogus"), "unknown option '--bogus'", NULL);
    expect_bad_line(PARSE("--bogus=3"), "unknown option '--bogus=3'", NULL);
    expect_bad_line(PARSE("-x"), "unknown option '-x'", NULL);
    /* names in full: getopt_long's abbreviations are refused */
    expect_bad_line(PARSE("--ca", "vcan0"), "unknown option '--ca'", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--period=100"), "unknown option '--period=100'", NULL);
    expect_bad_line(PARSE("--hel"), "unknown option '--hel'", NULL);
    expect_bad_line(PARSE("--ca"), "unknown option '--ca'", NULL);
    /* a missing value */
    expect_bad_line(PARSE("--can"), "option --can needs a value", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--timeout-ms"), "option --timeout-ms needs a value",
                    NULL);
    /* operands, before or after "--" */
    expect_bad_line(PARSE("--can", "vcan0", "foo"), "unexpected argument 'foo'", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--", "foo"), "unexpected argument 'foo'", NULL);
    expect_bad_line(PARSE("-"), "unexpected argument '-'", NULL);
    /* no --can */
    expect_bad_line(PARSE("--period-us", "1000"), "--can IFNAME is required", NULL);
    expect_bad_line(parse_words((const char *const[]){NULL}), "--can IFNAME is required", NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_every_option),
        cmocka_unit_test(test_help),
        cmocka_unit_test(test_version),
        cmocka_unit_test(test_bad_values_name_option_and_reason),
        cmocka_unit_test(test_unknown_incomplete_and_operands),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
