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
#include <unistd.h>

#include <cmocka.h>

#include "eps/eps_xcp.h"
#include "eps_sim_args.h"
#include "sat/sat.h"
#include "sat/sat_lut.h"
#include "../unit/sat_grip_car.h"

static eps_config_t cfg;
static eps_xcp_t slave; /* cfg.xcp before each parse, as main() has it */
static const char *ifname;
static eps_sim_secret_t secret;
static eps_sim_grip_t grip;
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
    cfg.xcp = &slave;
    ifname = NULL;
    FILE *out = tmpfile();
    FILE *err = tmpfile();
    assert_non_null(out);
    assert_non_null(err);
    memset(&secret, 0xA5, sizeof secret);
    memset(&grip, 0xA5, sizeof grip);
    const eps_sim_args_result_t r =
        eps_sim_parse_args(argc, argv, &cfg, &ifname, &secret, &grip, out, err);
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
    d.xcp = &slave; /* untouched without --no-xcp */
    assert_memory_equal(&cfg, &d, sizeof cfg);
    assert_string_equal(err_text, "");

    assert_int_equal(PARSE("--period-us", "50", "--timeout-ms=60000", "--max-per-tick", "32",
                           "--ramp-nm-per-s=10000000", "--attach-measured", "15", "--can=can1",
                           "--track-nm-per-s", "1", "--torque-limit-mnm=3276700"),
                     EPS_SIM_ARGS_RUN);
    assert_string_equal(ifname, "can1");
    assert_int_equal(cfg.period_us, 50);
    assert_int_equal(cfg.timeout_us, 60000000u);
    assert_int_equal(cfg.max_per_tick, 32);
    assert_int_equal(cfg.max_rx_per_tick, EPS_DEFAULT_MAX_RX_PER_TICK); /* 256 >= 2 * 32 */
    assert_int_equal(cfg.ramp_Nm_per_s, 10000000u);
    assert_int_equal(cfg.track_Nm_per_s, 1u);
    assert_int_equal(cfg.torque_limit_mNm, 3276700u);
    assert_ptr_equal(cfg.measured[15], &sat_lut_measured_example);
    assert_null(cfg.measured[0]);
    assert_false(cfg.background_activation);
    assert_string_equal(err_text, "");

    /* --background-activation: on; it takes no value */
    assert_int_equal(PARSE("--background-activation", "--can", "vcan0"), EPS_SIM_ARGS_RUN);
    assert_true(cfg.background_activation);
    d.background_activation = true;
    assert_memory_equal(&cfg, &d, sizeof cfg); /* and nothing else */
    expect_bad_line(PARSE("--can", "vcan0", "--background-activation=1"),
                    "--background-activation takes no value", NULL);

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
    expect_bad_line(PARSE("--can", "vcan0", "--track-nm-per-s", "0"), "--track-nm-per-s",
                    "1..10000000");
    expect_bad_line(PARSE("--can", "vcan0", "--track-nm-per-s=10000001"), "--track-nm-per-s", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--torque-limit-mnm", "0"), "--torque-limit-mnm",
                    "1..3276700");
    expect_bad_line(PARSE("--can", "vcan0", "--torque-limit-mnm", "3276701"), "--torque-limit-mnm",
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

/* n occurrences of word in text */
static int count_of(const char *text, const char *word)
{
    int n = 0;
    for (const char *p = strstr(text, word); p != NULL; p = strstr(p + 1, word)) {
        n++;
    }
    return n;
}

static void test_xcp_ids(void **state)
{
    (void)state;
    /* hex with 0x or 0X (either case of digit), decimal, both spellings of the value */
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-ids", "0x7E0,0x7E1"), EPS_SIM_ARGS_RUN);
    assert_int_equal(cfg.xcp_cmd_id, 0x7E0);
    assert_int_equal(cfg.xcp_res_id, 0x7E1);
    assert_ptr_equal(cfg.xcp, &slave); /* still the slave */
    assert_string_equal(err_text, "");
    eps_config_t d;
    eps_loop_config_default(&d);
    d.xcp = &slave;
    d.xcp_cmd_id = 0x7E0;
    d.xcp_res_id = 0x7E1;
    assert_memory_equal(&cfg, &d, sizeof cfg); /* nothing else changed */
    assert_int_equal(PARSE("--xcp-ids=2000,2001", "--can", "vcan0"), EPS_SIM_ARGS_RUN);
    assert_int_equal(cfg.xcp_cmd_id, 2000);
    assert_int_equal(cfg.xcp_res_id, 2001);
    /* the edges 0 and 0x7FF, mixed spellings, leading zeros (decimal, not octal) */
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-ids", "0X7ff,0"), EPS_SIM_ARGS_RUN);
    assert_int_equal(cfg.xcp_cmd_id, 0x7FF);
    assert_int_equal(cfg.xcp_res_id, 0);
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-ids", "0100,0x0000100"), EPS_SIM_ARGS_RUN);
    assert_int_equal(cfg.xcp_cmd_id, 100);
    assert_int_equal(cfg.xcp_res_id, 0x100);
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-ids", "2047,0x7Fe"), EPS_SIM_ARGS_RUN);
    assert_int_equal(cfg.xcp_cmd_id, 0x7FF);
    assert_int_equal(cfg.xcp_res_id, 0x7FE);
    /* next to the protocol's identifiers, and the default swapped */
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-ids", "0x113,0x11F"), EPS_SIM_ARGS_RUN);
    assert_int_equal(cfg.xcp_cmd_id, 0x113);
    assert_int_equal(cfg.xcp_res_id, 0x11F);
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-ids", "0x7F1,0x7F0"), EPS_SIM_ARGS_RUN);
    assert_int_equal(cfg.xcp_cmd_id, 0x7F1);
    assert_int_equal(cfg.xcp_res_id, 0x7F0);
    /* the last one wins, as for --can */
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-ids", "1,2", "--xcp-ids", "3,4"),
                     EPS_SIM_ARGS_RUN);
    assert_int_equal(cfg.xcp_cmd_id, 3);
    assert_int_equal(cfg.xcp_res_id, 4);
}

static void test_no_xcp(void **state)
{
    (void)state;
    assert_int_equal(PARSE("--can", "vcan0", "--no-xcp"), EPS_SIM_ARGS_RUN);
    assert_null(cfg.xcp);
    assert_int_equal(cfg.xcp_cmd_id, EPS_DEFAULT_XCP_CMD_ID);
    assert_int_equal(cfg.xcp_res_id, EPS_DEFAULT_XCP_RES_ID);
    assert_string_equal(err_text, "");
    eps_config_t d;
    eps_loop_config_default(&d); /* xcp NULL: the defaults but for nothing */
    assert_memory_equal(&cfg, &d, sizeof cfg);
    assert_int_equal(PARSE("--no-xcp", "--no-xcp", "--can=vcan0"), EPS_SIM_ARGS_RUN);
    assert_null(cfg.xcp);
    /* the same getopt_long rules as every option */
    expect_bad_line(PARSE("--can", "vcan0", "--no-xcp=1"), "--no-xcp takes no value", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--no-x"), "unknown option '--no-x'", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--xcp", "1,2"), "unknown option '--xcp'", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids"), "option --xcp-ids needs a value", NULL);
    /* --no-xcp and --xcp-ids together, in either order, also with valid identifiers */
    expect_bad_line(PARSE("--can", "vcan0", "--no-xcp", "--xcp-ids", "0x7E0,0x7E1"),
                    "--no-xcp and --xcp-ids exclude each other", NULL);
    expect_bad_line(PARSE("--xcp-ids=0x7E0,0x7E1", "--no-xcp", "--can", "vcan0"),
                    "--no-xcp and --xcp-ids exclude each other", NULL);
    /* in order: the error stops the parse before a later --help */
    expect_bad_line(PARSE("--no-xcp", "--xcp-ids", "1,2", "--help"), "exclude each other", NULL);
}

static void test_bad_xcp_ids(void **state)
{
    (void)state;
    /* not two numbers: each a one-line message naming the option, the value and the form */
    static const char *const not_ids[] = {
        "abc,0x7F1",
        "0x7F0",
        "0x7F0,",
        ",0x7F1",
        ",",
        "",
        "0x7F0,0x7F1,0x7F2",
        "0x,1",
        "1,0x",
        "0x7G0,1",
        "12a,1",
        "-1,2",
        "+1,2",
        " 1,2",
        "1, 2",
        "1,2 ",
        "0x-1,2",
        "0b101,2",
        "1.0,2",
        "0x7F0;0x7F1",
    };
    for (size_t i = 0u; i < sizeof not_ids / sizeof not_ids[0]; i++) {
        char want[64];
        (void)snprintf(want, sizeof want, "'%s' for --xcp-ids", not_ids[i]);
        expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids", not_ids[i]), want, "CMD,RES");
    }
    /* above 11 bits, either one, either spelling, also beyond 64 bits */
    static const char *const too_big[] = {
        "0x800,0x7F1",           "0x7F0,2048", "0xFFFFFFFF,1", "99999999999999999999,1",
        "1,0x10000000000000001",
    };
    for (size_t i = 0u; i < sizeof too_big / sizeof too_big[0]; i++) {
        char want[64];
        (void)snprintf(want, sizeof want, "'%s' for --xcp-ids", too_big[i]);
        expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids", too_big[i]), want, "above 0x7FF");
    }
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids=0x800,2048"), "for --xcp-ids", "11-bit");
    /* equal, also in two spellings */
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids", "0x7F0,0x7F0"),
                    "'0x7F0,0x7F0' for --xcp-ids", "must be different");
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids", "2032,0x7f0"), "for --xcp-ids",
                    "must be different");
    /* each identifier of the protocol, as CMD and as RES */
    static const char *const protocol_ids[] = {"0x110", "0x111", "0x112", "0x120",
                                               "0x121", "0x140", "0x141", "0x142"};
    for (size_t i = 0u; i < sizeof protocol_ids / sizeof protocol_ids[0]; i++) {
        char val[32];
        char want[64];
        (void)snprintf(val, sizeof val, "%s,0x7F1", protocol_ids[i]);
        (void)snprintf(want, sizeof want, "%s is an identifier of the protocol", protocol_ids[i]);
        expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids", val), "for --xcp-ids", want);
        (void)snprintf(val, sizeof val, "0x7F0,%s", protocol_ids[i]);
        expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids", val), "for --xcp-ids", want);
    }
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-ids", "272,0x7F1"), "for --xcp-ids",
                    "0x110 is an identifier of the protocol"); /* 272 = 0x110 */
    /* a bad value changes nothing it was not meant to: the parse stops there */
    assert_ptr_equal(cfg.xcp, &slave);
    assert_int_equal(cfg.xcp_cmd_id, EPS_DEFAULT_XCP_CMD_ID);
    assert_int_equal(cfg.xcp_res_id, EPS_DEFAULT_XCP_RES_ID);
}

static void test_help_shows_xcp_options(void **state)
{
    (void)state;
    assert_int_equal(PARSE("--help"), EPS_SIM_ARGS_HELP);
    assert_non_null(strstr(out_text, "[--xcp-ids CMD,RES] [--xcp-secret FILE] | [--no-xcp]\n"));
    assert_non_null(strstr(out_text, "  --xcp-secret FILE "));
    assert_non_null(strstr(out_text, "HMAC-SHA-256(secret, resource\n"));
    assert_non_null(strstr(out_text, "  --xcp-ids CMD,RES "));
    assert_non_null(strstr(out_text, "  --no-xcp "));
    /* the identifiers are configurable: printed once, as the default */
    assert_non_null(strstr(out_text, "(default 0x7F0/0x7F1)"));
    assert_int_equal(count_of(out_text, "0x7F0"), 1);
    assert_int_equal(count_of(out_text, "0x7F1"), 1);
}

/* a file in the temporary directory holding n bytes of text; its path */
static const char *secret_file(const char *name, const char *text, size_t n)
{
    static char path[8][256];
    static unsigned k;
    char *p = path[k++ % 8u];
    const char *dir = getenv("TMPDIR");
    (void)snprintf(p, 256, "%s/eps_sim_args_%ld_%s", (dir != NULL) ? dir : "/tmp", (long)getpid(),
                   name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1u, n, f), n);
    assert_int_equal(fclose(f), 0);
    return p;
}

static void test_xcp_secret(void **state)
{
    (void)state;
    /* without it: no secret (main() leaves the key check NULL: XCP stays locked) */
    assert_int_equal(PARSE("--can", "vcan0"), EPS_SIM_ARGS_RUN);
    assert_int_equal(secret.len, 0u);
    /* the bytes of the file, one trailing newline dropped (only one), any bytes */
    const char *nl = secret_file("nl", "s3cret\n", 7u);
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-secret", nl), EPS_SIM_ARGS_RUN);
    assert_int_equal(secret.len, 6u);
    assert_memory_equal(secret.bytes, "s3cret", 6u);
    assert_string_equal(err_text, "");
    assert_non_null(cfg.xcp); /* the slave stays; the config is main()'s to complete */
    const char *two = secret_file("two", "a\n\n", 3u);
    assert_int_equal(PARSE("--xcp-secret="
                           "x",
                           "--can", "vcan0", "--xcp-secret", two),
                     EPS_SIM_ARGS_BAD); /* the first, x, does not exist: stops there */
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-secret", two), EPS_SIM_ARGS_RUN);
    assert_int_equal(secret.len, 2u);
    assert_memory_equal(secret.bytes, "a\n", 2u);
    const char *bin = secret_file("bin", "\0\xff\n\0", 4u);
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-secret", bin, "--xcp-ids", "0x7E0,0x7E1"),
                     EPS_SIM_ARGS_RUN);
    assert_int_equal(secret.len, 4u);
    assert_memory_equal(secret.bytes, "\0\xff\n\0", 4u);
    assert_int_equal(cfg.xcp_cmd_id, 0x7E0);
    /* the largest, and one byte more */
    static char big[EPS_SIM_SECRET_MAX + 2u];
    memset(big, 'k', sizeof big);
    big[EPS_SIM_SECRET_MAX] = '\n';
    const char *max = secret_file("max", big, EPS_SIM_SECRET_MAX + 1u);
    assert_int_equal(PARSE("--can", "vcan0", "--xcp-secret", max), EPS_SIM_ARGS_RUN);
    assert_int_equal(secret.len, EPS_SIM_SECRET_MAX);
    memset(big, 'k', sizeof big);
    const char *over = secret_file("over", big, EPS_SIM_SECRET_MAX + 1u);
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-secret", over), "--xcp-secret", "1..4096 bytes");
    /* missing, empty (a newline alone too), a directory: one line, BAD (exit 2) */
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-secret", "/nonexistent/secret"),
                    "cannot read --xcp-secret file '/nonexistent/secret'", "No such file");
    const char *empty = secret_file("empty", "", 0u);
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-secret", empty), "bad --xcp-secret file",
                    "1..4096 bytes");
    const char *only_nl = secret_file("only_nl", "\n", 1u);
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-secret", only_nl), "bad --xcp-secret file",
                    NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-secret", "/"), "cannot read --xcp-secret", NULL);
    expect_bad_line(PARSE("--can", "vcan0", "--xcp-secret"), "option --xcp-secret needs a value",
                    NULL);
    /* not with --no-xcp, in either order */
    expect_bad_line(PARSE("--can", "vcan0", "--no-xcp", "--xcp-secret", nl),
                    "--no-xcp and --xcp-secret exclude each other", NULL);
    expect_bad_line(PARSE("--xcp-secret", nl, "--no-xcp", "--can", "vcan0"),
                    "--no-xcp and --xcp-secret exclude each other", NULL);
    const char *files[] = {nl, two, bin, max, over, empty, only_nl};
    for (size_t i = 0u; i < sizeof files / sizeof files[0]; i++) {
        (void)remove(files[i]);
    }
}

/* --tire and --vehicle: the files' values in lib/'s units, exactly (the SI values of the
 * catalogue's VI-3, host_tools/sat_tools/catalogue/vi3.toml, over the LSBs of the parameter
 * table: 267.0 N·m/deg = 267000 of 0.001 N·m/deg, ...), the reader's subset (exponents,
 * underscores, CRLF, tabs, comments, a '#' in a string, a table ending what is read) and the
 * vehicle's rounding to nearest, half away from zero. */
static const char vi3_text[] =
    "# VI-3\nname = \"1300x530-533 mod. VI-3\"\nslot = 0\nc_theta_N_m_per_deg = 267.0\n"
    "theta_a_deg = 5.0\ntheta_b_deg = 13.0\nk_t = 1.1\ncontact_len_m = 0.225\nphi = 0.7\n"
    "r_n_N = 27000\nload_exp_theta = 0.0\nload_exp_c_theta = 0.0\nrelax_len_m = 0.0\n";

static const char car_text[] = "mass_kg = 1500.0\ncog_to_front_m = 1.2\ncog_to_rear_m = 1.5\n"
                               "yaw_inertia_kg_m2 = 2500.0\ntrack_m = 1.55\ncog_height_m = 0.55\n"
                               "rear_cornering_stiffness_N_per_rad = 160000.0\n";

static void test_tire_and_vehicle_files(void **state)
{
    (void)state;
    /* without them: no estimator */
    assert_int_equal(PARSE("--can", "vcan0"), EPS_SIM_ARGS_RUN);
    assert_null(grip.tire_path);
    assert_null(grip.vehicle_path);
    const char *tire = secret_file("tire", vi3_text, sizeof vi3_text - 1u);
    const char *car = secret_file("car", car_text, sizeof car_text - 1u);
    assert_int_equal(PARSE("--can", "vcan0", "--tire", tire, "--vehicle", car), EPS_SIM_ARGS_RUN);
    assert_string_equal(err_text, "");
    assert_ptr_equal(grip.tire_path, tire);
    assert_ptr_equal(grip.vehicle_path, car);
    const sat_params_t want = {267000, 5000, 13000, 11000, 2250, 7000, 27000, 0, 0, 0};
    assert_memory_equal(&grip.tire, &want, sizeof want);
    assert_memory_equal(&grip.tire, &sat_builtin_params[0], sizeof want); /* the built-in set 0 */
    const sat_grip_config_t car_want = SAT_GRIP_PASSENGER_CAR;            /* passenger.toml */
    assert_memory_equal(&grip.vehicle, &car_want, sizeof car_want);
    /* the same values spelled otherwise; a table and what follows it are not read */
    static const char other[] =
        "c_theta_N_m_per_deg = 2.67e2\r\ntheta_a_deg\t=\t5 # deg\r\n  theta_b_deg = +13_000e-3\n"
        "k_t = 11000E-4\ncontact_len_m = 225e-3\nphi = 0.700\nr_n_N = 27_000\n"
        "load_exp_theta = 0\nload_exp_c_theta = -0.0\nrelax_len_m = 0e5\n"
        "name = 'VI-3 # not a comment'\n\n[fit]\nthis = is [not read\n";
    const char *tire2 = secret_file("tire2", other, sizeof other - 1u);
    assert_int_equal(PARSE("--can", "vcan0", "--vehicle", car, "--tire", tire2), EPS_SIM_ARGS_RUN);
    assert_memory_equal(&grip.tire, &want, sizeof want);
    /* the vehicle to the nearest unit: 0.0005 m is 1 mm, 0.00049 m 0 mm, 1499.5 kg 1500 kg */
    static const char round_text[] = "mass_kg = 1499.5\ncog_to_front_m = 1.2004999\n"
                                     "cog_to_rear_m = 1.5005\nyaw_inertia_kg_m2 = 2499.49\n"
                                     "track_m = 1.55\ncog_height_m = 0.00049\n"
                                     "rear_cornering_stiffness_N_per_rad = 1.6e5\nname = \"car\"\n";
    const char *rounded = secret_file("round", round_text, sizeof round_text - 1u);
    assert_int_equal(PARSE("--can", "vcan0", "--tire", tire, "--vehicle", rounded),
                     EPS_SIM_ARGS_RUN);
    assert_int_equal(grip.vehicle.mass_kg, 1500);
    assert_int_equal(grip.vehicle.cog_to_front_mm, 1200);
    assert_int_equal(grip.vehicle.cog_to_rear_mm, 1501);
    assert_int_equal(grip.vehicle.yaw_inertia_kg_m2, 2499);
    assert_int_equal(grip.vehicle.cog_height_mm, 0);
    assert_int_equal(grip.vehicle.rear_stiffness_N_per_rad, 160000);
    /* one without the other, either one: BAD */
    expect_bad_line(PARSE("--can", "vcan0", "--tire", tire), "--tire needs --vehicle", NULL);
    expect_bad_line(PARSE("--vehicle", car, "--can", "vcan0"), "--vehicle needs --tire", NULL);
    /* a refused file: its line, naming the option, the file, the line and the key */
    static const char bad[] = "# a tire\ntheta_a_deg = 50\n";
    const char *bad_tire = secret_file("bad", bad, sizeof bad - 1u);
    expect_bad_line(PARSE("--can", "vcan0", "--tire", bad_tire, "--vehicle", car), "--tire ",
                    ":2: theta_a_deg: 50 is outside 0.001..45 deg");
    expect_bad_line(PARSE("--can", "vcan0", "--tire", car, "--vehicle", car), "mass_kg",
                    "unknown key");
    expect_bad_line(PARSE("--can", "vcan0", "--tire", tire, "--vehicle", tire), "--vehicle ",
                    "unknown key");
    const char *files[] = {tire, car, tire2, rounded, bad_tire};
    for (size_t i = 0u; i < sizeof files / sizeof files[0]; i++) {
        (void)remove(files[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_every_option),
        cmocka_unit_test(test_help),
        cmocka_unit_test(test_version),
        cmocka_unit_test(test_bad_values_name_option_and_reason),
        cmocka_unit_test(test_unknown_incomplete_and_operands),
        cmocka_unit_test(test_xcp_ids),
        cmocka_unit_test(test_no_xcp),
        cmocka_unit_test(test_bad_xcp_ids),
        cmocka_unit_test(test_help_shows_xcp_options),
        cmocka_unit_test(test_xcp_secret),
        cmocka_unit_test(test_tire_and_vehicle_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
