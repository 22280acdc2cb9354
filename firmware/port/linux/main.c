/*
 * eps-sim - the SAT ECU firmware core on a Linux SocketCAN interface (real CAN or vcan).
 * Runs eps_tick() on an absolute-deadline periodic loop (clock_nanosleep, CLOCK_MONOTONIC)
 * until SIGINT or SIGTERM. See usage() for the options.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "eps/eps_loop.h"
#include "eps_port_linux.h"
#include "sat/sat_lut.h"

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static void usage(FILE *out)
{
    (void)fprintf(
        out,
        "usage: eps-sim --can IFNAME [--period-us N] [--timeout-ms N] [--max-per-tick N]\n"
        "               [--ramp-nm-per-s N]"
        " [--attach-measured SLOT]"
        "\n\n"
        "The SAT ECU (CAN protocol v1, firmware/can/sat_ecu.dbc) on a SocketCAN interface:\n"
        "answers SAT_SLIP_CMD (0x110) with SAT_TORQUE (0x111), SAT_PARAM_WRITE (0x120) with\n"
        "SAT_PARAM_ACK (0x121), sends SAT_STATUS (0x112) every 100 ms.\n\n"
        "options:\n"
        "  --can IFNAME         CAN interface, e.g. vcan0 (required)\n"
        "  --period-us N        loop period in us, %u..%u (default %u); at most the\n"
        "                       100 ms of SAT_STATUS, longer periods are refused\n"
        "  --timeout-ms N       state TIMEOUT after no accepted SAT_SLIP_CMD for longer\n"
        "                       than N ms, 1..%u (default %u)\n"
        "  --max-per-tick N     answers per tick of each kind (SAT_SLIP_CMD,\n"
        "                       SAT_PARAM_WRITE), 1..%u; more are dropped and counted\n"
        "                       in overload_drops (default %u)\n"
        "  --ramp-nm-per-s N    the most the internal steering torque moves while it\n"
        "                       ramps (to 0 in TIMEOUT or after a degraded answer, and\n"
        "                       back), N*m/s, 1..%u (default %u); an upper bound for every\n"
        "                       period: sub-mN*m steps are accumulated, never rounded up\n"
        "  --attach-measured SLOT  attach the example measured-data table\n"
        "                       (sat_lut_measured_example) to parameter slot SLOT, 0..15,\n"
        "                       as its model 3 (slots 2..15 still need a committed set)\n"
        "  -h, --help           this text\n\n"
        "Stops cleanly on SIGINT/SIGTERM (exit 0) and prints its counters to stderr.\n"
        "exit status: 0 stopped by a signal; 2 bad option, no such interface, or no\n"
        "SocketCAN in the kernel (one-line message on stderr); 1 other failure.\n",
        EPS_PERIOD_US_MIN, EPS_PERIOD_US_MAX, EPS_DEFAULT_PERIOD_US,
        EPS_TIMEOUT_US_MAX / 1000u, EPS_DEFAULT_TIMEOUT_US / 1000u,
        (unsigned)EPS_MAX_PER_TICK_LIMIT, EPS_DEFAULT_MAX_PER_TICK, EPS_RAMP_NM_PER_S_MAX,
        EPS_DEFAULT_RAMP_NM_PER_S);
}

static int fail(const char *fmt, const char *a, const char *b)
{
    (void)fprintf(stderr, "eps-sim: ");
    (void)fprintf(stderr, fmt, a, b);
    (void)fputc('\n', stderr);
    return 2;
}

/* parses a decimal integer in lo..hi; 0 on success */
static int parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *out)
{
    if ((s == NULL) || (*s < '0') || (*s > '9')) {
        return -1;
    }
    char *end = NULL;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if ((errno != 0) || (end == s) || (*end != '\0') || (v < lo) || (v > hi)) {
        return -1;
    }
    *out = (uint32_t)v;
    return 0;
}

static void ts_add_ns(struct timespec *t, uint64_t ns)
{
    const uint64_t total = (uint64_t)t->tv_nsec + ns;
    const uint64_t sec = total / 1000000000u;
    const uint64_t nsec = total % 1000000000u;
    t->tv_sec += (time_t)sec;
    t->tv_nsec = (long)nsec;
}

static int64_t ts_diff_ns(const struct timespec *a, const struct timespec *b)
{
    return (((int64_t)a->tv_sec - (int64_t)b->tv_sec) * 1000000000) +
           ((int64_t)a->tv_nsec - (int64_t)b->tv_nsec);
}

/* The size of an option's name buffer: the longest name (--attach-measured) and room. */
#define OPT_NAME_SIZE 32u

/* parse_args' result when eps-sim is to run (any other is the exit status) */
#define PARSE_RUN (-1)

/* Splits opt into its name and, for "--opt=VALUE", its value (*val; NULL otherwise).
 * 0 on success, else the exit status (a name too long to be an option's). */
static int split_option(const char *opt, char name[OPT_NAME_SIZE], const char **val)
{
    const size_t len = strlen(opt);
    const size_t eq = strcspn(opt, "="); /* the first '=', or len without one */
    *val = NULL;
    if ((strncmp(opt, "--", 2) == 0) && (eq < len) && (eq < OPT_NAME_SIZE)) {
        (void)memcpy(name, opt, eq);
        name[eq] = '\0';
        *val = &opt[eq + 1u];
    } else if (len < OPT_NAME_SIZE) {
        (void)memcpy(name, opt, len + 1u); /* with its '\0' */
    } else {
        return fail("unknown option '%s'%s (see --help)", opt, "");
    }
    return 0;
}

/* true for the name of an option that takes a value */
static bool option_known(const char *name)
{
    return (strcmp(name, "--can") == 0) || (strcmp(name, "--period-us") == 0) ||
           (strcmp(name, "--timeout-ms") == 0) || (strcmp(name, "--max-per-tick") == 0) ||
           (strcmp(name, "--ramp-nm-per-s") == 0)
           || (strcmp(name, "--attach-measured") == 0)
        ;
}

/* Applies the value val of the option name (option_known) to cfg or *ifname. 0 on success,
 * else the exit status (a bad value, with its message on stderr). */
static int apply_option(const char *name, const char *val, eps_config_t *cfg,
                        const char **ifname)
{
    uint32_t v = 0u;
    if (strcmp(name, "--can") == 0) {
        if ((*val == '\0') || (strlen(val) >= 16u)) {
            return fail("bad interface name '%s'%s (1..15 characters)", val, "");
        }
        *ifname = val;
    } else if (strcmp(name, "--period-us") == 0) {
        if (parse_u32(val, EPS_PERIOD_US_MIN, EPS_PERIOD_US_MAX, &v) != 0) {
            (void)fprintf(stderr,
                          "eps-sim: bad value '%s' for %s (an integer %u..%u: SAT_STATUS "
                          "goes out every 100 ms, so no period may be longer)\n",
                          val, name, (unsigned)EPS_PERIOD_US_MIN, (unsigned)EPS_PERIOD_US_MAX);
            return 2;
        }
        cfg->period_us = v;
    } else if (strcmp(name, "--timeout-ms") == 0) {
        if (parse_u32(val, 1u, EPS_TIMEOUT_US_MAX / 1000u, &v) != 0) {
            return fail("bad value '%s' for %s (an integer 1..60000)", val, name);
        }
        cfg->timeout_us = v * 1000u;
    } else if (strcmp(name, "--max-per-tick") == 0) {
        if (parse_u32(val, 1u, EPS_MAX_PER_TICK_LIMIT, &v) != 0) {
            (void)fprintf(stderr, "eps-sim: bad value '%s' for %s (an integer 1..%u)\n", val,
                          name, (unsigned)EPS_MAX_PER_TICK_LIMIT);
            return 2;
        }
        cfg->max_per_tick = (uint16_t)v;
        if (cfg->max_rx_per_tick < (2u * v)) {
            cfg->max_rx_per_tick = (uint16_t)(2u * v);
        }
    } else if (strcmp(name, "--ramp-nm-per-s") == 0) {
        if (parse_u32(val, 1u, EPS_RAMP_NM_PER_S_MAX, &v) != 0) {
            return fail("bad value '%s' for %s (an integer 1..10000000)", val, name);
        }
        cfg->ramp_Nm_per_s = v;
    }
    else if (strcmp(name, "--attach-measured") == 0) {
        if (parse_u32(val, 0u, EPS_PARAM_SLOTS - 1u, &v) != 0) {
            return fail("bad value '%s' for %s (a parameter slot 0..15)", val, name);
        }
        cfg->measured[v] = &sat_lut_measured_example;
    }
    else {
        /* not reached: option_known() admits only the names above */
        return fail("unknown option '%s'%s (see --help)", name, "");
    }
    return 0;
}

/* Reads the options into cfg and *ifname: PARSE_RUN, or the exit status (0 after --help,
 * 2 for a bad option with its message on stderr). */
static int parse_args(int argc, char **argv, eps_config_t *cfg, const char **ifname)
{
    int i = 1;
    while (i < argc) {
        const char *opt = argv[i];
        if ((strcmp(opt, "--help") == 0) || (strcmp(opt, "-h") == 0)) {
            usage(stdout);
            return 0;
        }
        /* every other option takes a value: "--opt VALUE" or "--opt=VALUE" */
        char name[OPT_NAME_SIZE];
        const char *val = NULL;
        int rc = split_option(opt, name, &val);
        if (rc != 0) {
            return rc;
        }
        if (!option_known(name)) {
            return fail("unknown option '%s'%s (see --help)", opt, "");
        }
        if (val == NULL) {
            if ((i + 1) >= argc) {
                return fail("option %s needs a value%s (see --help)", name, "");
            }
            i++;
            val = argv[i];
        }
        rc = apply_option(name, val, cfg, ifname);
        if (rc != 0) {
            return rc;
        }
        i++;
    }
    if (*ifname == NULL) {
        return fail("--can IFNAME is required%s%s (see --help)", "", "");
    }
    return PARSE_RUN;
}

int main(int argc, char **argv)
{
    eps_config_t cfg;
    eps_config_default(&cfg);
    const char *ifname = NULL;
    const int parsed = parse_args(argc, argv, &cfg, &ifname);
    if (parsed != PARSE_RUN) {
        return parsed;
    }

    eps_linux_can_t can;
    eps_port_t port;
    char err[256];
    if (eps_linux_can_open(&can, ifname, &port, err, sizeof err) != EPS_LINUX_OK) {
        return fail("%s%s", err, "");
    }
    static eps_loop_t loop; /* large: not on the stack */
    if (eps_init(&loop, &cfg, &port) != EPS_OK) {
        eps_linux_can_close(&can);
        return fail("invalid configuration%s%s", "", "");
    }

    struct sigaction sa;
    (void)memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    (void)sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* no SA_RESTART: clock_nanosleep returns EINTR */
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);

    (void)fprintf(stderr,
                  "eps-sim: running on %s, period %u us, timeout %u ms, max %u per tick\n",
                  ifname, (unsigned)cfg.period_us, (unsigned)(cfg.timeout_us / 1000u),
                  (unsigned)cfg.max_per_tick);

    const uint64_t period_ns = (uint64_t)cfg.period_us * 1000u;
    struct timespec next;
    (void)clock_gettime(CLOCK_MONOTONIC, &next);
    while (!stop_requested) {
        eps_tick(&loop);
        ts_add_ns(&next, period_ns);
        struct timespec now;
        (void)clock_gettime(CLOCK_MONOTONIC, &now);
        int64_t late = ts_diff_ns(&now, &next);
        if (late >= 0) {
            /* missed releases: skip to the next grid point (the core counts the overruns) */
            ts_add_ns(&next, (((uint64_t)late / period_ns) + 1u) * period_ns);
        }
        int r;
        do {
            r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
        } while ((r == EINTR) && !stop_requested);
    }

    const eps_stats_t *s = eps_loop_stats(&loop);
    (void)fprintf(
        stderr,
        "eps-sim: stopped after %u ticks: %u SAT_TORQUE, %u SAT_PARAM_ACK, %u SAT_STATUS sent; "
        "e2e_errors %u, overload_drops %u, lost %u, overruns %u, max_exec_us %u, "
        "rx_errors %u, bus_errors %u, rx_overflows %u, bus_off_events %u, bus_restarts %u, "
        "bus_off %u, tx_full %u, tx_errors %u\n",
        (unsigned)s->ticks, (unsigned)s->cmds_answered, (unsigned)s->acks_answered,
        (unsigned)s->status_sent, (unsigned)s->e2e_errors, (unsigned)s->overload_drops,
        (unsigned)s->lost_frames, (unsigned)s->overruns, (unsigned)s->max_exec_us,
        (unsigned)s->rx_errors, (unsigned)s->bus_errors, (unsigned)s->rx_overflows,
        (unsigned)s->bus_off_events, (unsigned)s->bus_restarts, (unsigned)s->bus_off,
        (unsigned)s->tx_full, (unsigned)s->tx_errors);
    eps_linux_can_close(&can);
    return 0;
}
