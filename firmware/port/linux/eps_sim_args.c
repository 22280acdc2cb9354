/*
 * eps_sim_args.c - eps-sim's options by getopt_long (see eps_sim_args.h and usage()).
 */
#define _POSIX_C_SOURCE 200809L

#include "eps_sim_args.h"

#include <errno.h>
#include <getopt.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "eps/eps_protocol.h"
#include "eps_sim_toml.h"
#include "sat/sat.h"
#include "sat/sat_lut.h"

/* getopt_long's codes of the options that take a value (outside the range of characters) */
#define OPT_CAN 256
#define OPT_PERIOD_US 257
#define OPT_TIMEOUT_MS 258
#define OPT_MAX_PER_TICK 259
#define OPT_RAMP_NM_PER_S 260
#define OPT_ATTACH_MEASURED 261
#define OPT_VERSION 262 /* no value */
#define OPT_XCP_IDS 263
#define OPT_NO_XCP 264 /* no value */
#define OPT_TRACK_NM_PER_S 270
#define OPT_TORQUE_LIMIT_MNM 271
#define OPT_XCP_SECRET 265
#define OPT_TIRE 272
#define OPT_VEHICLE 273
#define OPT_BACKGROUND_ACTIVATION 274 /* no value */

static const struct option long_options[] = {
    {"can", required_argument, NULL, OPT_CAN},
    {"period-us", required_argument, NULL, OPT_PERIOD_US},
    {"timeout-ms", required_argument, NULL, OPT_TIMEOUT_MS},
    {"max-per-tick", required_argument, NULL, OPT_MAX_PER_TICK},
    {"ramp-nm-per-s", required_argument, NULL, OPT_RAMP_NM_PER_S},
    {"track-nm-per-s", required_argument, NULL, OPT_TRACK_NM_PER_S},
    {"torque-limit-mnm", required_argument, NULL, OPT_TORQUE_LIMIT_MNM},
    {"attach-measured", required_argument, NULL, OPT_ATTACH_MEASURED},
    {"xcp-ids", required_argument, NULL, OPT_XCP_IDS},
    {"no-xcp", no_argument, NULL, OPT_NO_XCP},
    {"xcp-secret", required_argument, NULL, OPT_XCP_SECRET},
    {"tire", required_argument, NULL, OPT_TIRE},
    {"vehicle", required_argument, NULL, OPT_VEHICLE},
    {"background-activation", no_argument, NULL, OPT_BACKGROUND_ACTIVATION},
    {"help", no_argument, NULL, 'h'},
    {"version", no_argument, NULL, OPT_VERSION},
    {NULL, 0, NULL, 0},
};

static void usage(FILE *out)
{
    (void)fprintf(
        out,
        "usage: eps-sim --can IFNAME [--period-us N] [--timeout-ms N] [--max-per-tick N]\n"
        "               [--ramp-nm-per-s N] [--track-nm-per-s N] [--torque-limit-mnm N]\n"
        "               [--attach-measured SLOT] [--tire FILE --vehicle FILE]\n"
        "               [--background-activation]\n"
        "               [--xcp-ids CMD,RES] [--xcp-secret FILE] | [--no-xcp]\n\n"
        "The SAT ECU (CAN protocol v2, firmware/can/sat_ecu.dbc) on a SocketCAN interface:\n"
        "answers SAT_SLIP_CMD (0x110) with SAT_TORQUE (0x111), SAT_PARAM_WRITE (0x120) with\n"
        "SAT_PARAM_ACK (0x121), each pair of SAT_VEHICLE_DYN (0x140) and SAT_VEHICLE_STEER\n"
        "(0x142) with SAT_GRIP (0x141), sends SAT_STATUS (0x112) every 100 ms; an XCP-on-CAN\n"
        "slave (calibration and DAQ, docs/xcp.md; see --xcp-ids, --xcp-secret and --no-xcp).\n\n"
        "options (each value as --opt VALUE or --opt=VALUE; names in full):\n"
        "  --can IFNAME         CAN interface, e.g. vcan0, 1..15 characters (required)\n"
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
        "  --track-nm-per-s N   the most it moves while it tracks valid answers, N*m/s,\n"
        "                       1..%u (default %u)\n"
        "  --torque-limit-mnm N its largest magnitude, whatever a model answers, mN*m,\n"
        "                       1..%u (default %u)\n"
        "  --attach-measured SLOT  attach the example measured-data table\n"
        "                       (sat_lut_measured_example) to parameter slot SLOT, 0..15,\n"
        "                       as its model 3 (slots 2..15 still need a committed set)\n"
        "  --tire FILE          the grip estimator's tire: a catalogue file in SI units\n"
        "                       (as sat-fit -o writes it; its [fit] table is not read),\n"
        "                       every parameter key, r_n_N not 0\n"
        "  --vehicle FILE       its vehicle: mass_kg, cog_to_front_m, cog_to_rear_m,\n"
        "                       yaw_inertia_kg_m2, track_m, cog_height_m,\n"
        "                       rear_cornering_stiffness_N_per_rad (SI units). The\n"
        "                       estimator needs both files; without them every\n"
        "                       SAT_GRIP says no_estimate (confidence 0)\n"
        "  --background-activation  build the models of a committed set between two\n"
        "                       ticks, in the main loop (eps_loop_background), not at the\n"
        "                       end of the tick that activates it\n"
        "  --xcp-ids CMD,RES    the XCP slave's identifiers, CMD host -> ECU and RES\n"
        "                       ECU -> host: 11-bit, 0x000..0x7FF (hex with 0x, or\n"
        "                       decimal), different, none of the protocol's 0x110\n"
        "                       0x111 0x112 0x120 0x121 0x140 0x141 0x142\n"
        "                       (default 0x%03X/0x%03X)\n"
        "  --xcp-secret FILE    the secret of XCP's seed & key: the bytes of FILE (one\n"
        "                       trailing newline dropped, 1..%u bytes); the key of a seed\n"
        "                       is the first 16 bytes of HMAC-SHA-256(secret, resource\n"
        "                       byte || seed). Without it CAL/PAG and DAQ stay locked\n"
        "  --no-xcp             no XCP slave: its identifiers are ignored like any other\n"
        "                       (the kernel filter passes 0x110 0x120 0x140 0x142 only)\n"
        "  -h, --help           this text\n"
        "  --version            the version: one line, eps-sim MAJOR.MINOR.PATCH\n\n"
        "Stops cleanly on SIGINT/SIGTERM (exit 0) and prints its counters to stderr.\n"
        "exit status: 0 stopped by a signal, or --help or --version; 2 bad or unknown\n"
        "option, an operand, no such interface, or no SocketCAN in the kernel (one-line\n"
        "message on stderr); 1 other failure.\n",
        EPS_PERIOD_US_MIN, EPS_PERIOD_US_MAX, EPS_DEFAULT_PERIOD_US, EPS_TIMEOUT_US_MAX / 1000u,
        EPS_DEFAULT_TIMEOUT_US / 1000u, (unsigned)EPS_MAX_PER_TICK_LIMIT, EPS_DEFAULT_MAX_PER_TICK,
        EPS_RAMP_NM_PER_S_MAX, EPS_DEFAULT_RAMP_NM_PER_S, EPS_RAMP_NM_PER_S_MAX,
        EPS_DEFAULT_TRACK_NM_PER_S, EPS_TORQUE_LIMIT_MNM_MAX, EPS_DEFAULT_TORQUE_LIMIT_MNM,
        EPS_DEFAULT_XCP_CMD_ID, EPS_DEFAULT_XCP_RES_ID, (unsigned)EPS_SIM_SECRET_MAX);
}

/* parses a decimal integer in lo..hi (digits only: no sign, no space); 0 on success */
static int parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *out)
{
    if ((*s < '0') || (*s > '9')) {
        return -1;
    }
    char *end = NULL;
    errno = 0;
    const unsigned long long v = strtoull(s, &end, 10);
    if ((errno != 0) || (end == s) || (*end != '\0') || (v < lo) || (v > hi)) {
        return -1;
    }
    *out = (uint32_t)v;
    return 0;
}

/* parses one CAN identifier of --xcp-ids, s[from..to-1]: "0x" or "0X" and hex digits, or
 * decimal digits (no sign, no space); 0 on success, -1 not a number, -2 above EPS_XCP_ID_MAX */
static int parse_can_id(const char *s, size_t from, size_t to, uint16_t *out)
{
    static const char lower[] = "0123456789abcdef";
    static const char upper[] = "0123456789ABCDEF";
    size_t i = from;
    uint32_t base = 10u;
    if (((to - from) > 2u) && (s[from] == '0') &&
        ((s[from + 1u] == 'x') || (s[from + 1u] == 'X'))) {
        i = from + 2u;
        base = 16u;
    }
    if (i == to) {
        return -1; /* no digits */
    }
    uint32_t v = 0u;
    bool too_big = false;
    for (; i < to; i++) {
        uint32_t d = base; /* not a digit of base */
        for (uint32_t k = 0u; k < base; k++) {
            if ((s[i] == lower[k]) || (s[i] == upper[k])) {
                d = k;
            }
        }
        if (d == base) {
            return -1;
        }
        v = (v * base) + d;
        if (v > EPS_XCP_ID_MAX) {
            too_big = true; /* the digits still count; v stops growing, so no overflow */
            v = EPS_XCP_ID_MAX + 1u;
        }
    }
    if (too_big) {
        return -2;
    }
    *out = (uint16_t)v;
    return 0;
}

/* true for an identifier of the protocol (eps_protocol.h), which XCP may not use */
static bool is_protocol_id(uint16_t id)
{
    return (id == EPS_ID_SLIP_CMD) || (id == EPS_ID_TORQUE) || (id == EPS_ID_STATUS) ||
           (id == EPS_ID_PARAM_WRITE) || (id == EPS_ID_PARAM_ACK) || (id == EPS_ID_VEHICLE_DYN) ||
           (id == EPS_ID_GRIP) || (id == EPS_ID_VEHICLE_STEER);
}

/* The one line of a bad value: the option, the value and why. */
static eps_sim_args_result_t bad_value(FILE *err, const char *name, const char *val,
                                       const char *why)
{
    (void)fprintf(err, "eps-sim: bad value '%s' for --%s (%s)\n", val, name, why);
    return EPS_SIM_ARGS_BAD;
}

/* --xcp-ids CMD,RES: two identifiers, different, neither of them one of the protocol's. */
static eps_sim_args_result_t apply_xcp_ids(const char *name, const char *val, eps_config_t *cfg,
                                           FILE *err)
{
    const size_t len = strlen(val);
    size_t comma = 0u;
    while ((comma < len) && (val[comma] != ',')) {
        comma++;
    }
    uint16_t ids[2] = {0u, 0u};
    int r0 = -1;
    int r1 = -1;
    if (comma < len) {
        r0 = parse_can_id(val, 0u, comma, &ids[0]);
        r1 = parse_can_id(val, comma + 1u, len, &ids[1]);
    }
    if ((r0 == -1) || (r1 == -1)) {
        return bad_value(err, name, val,
                         "CMD,RES: two 11-bit identifiers 0x000..0x7FF, hex with 0x or decimal");
    }
    if ((r0 != 0) || (r1 != 0)) {
        return bad_value(err, name, val,
                         "an identifier above 0x7FF: XCP's are 11-bit, 0x000..0x7FF");
    }
    if (ids[0] == ids[1]) {
        return bad_value(err, name, val, "CMD and RES must be different identifiers");
    }
    for (size_t i = 0u; i < 2u; i++) {
        if (is_protocol_id(ids[i])) {
            (void)fprintf(err,
                          "eps-sim: bad value '%s' for --%s (0x%03X is an identifier of the "
                          "protocol: 0x110 0x111 0x112 0x120 0x121 0x140 0x141 0x142 are "
                          "refused)\n",
                          val, name, (unsigned)ids[i]);
            return EPS_SIM_ARGS_BAD;
        }
    }
    cfg->xcp_cmd_id = ids[0];
    cfg->xcp_res_id = ids[1];
    return EPS_SIM_ARGS_RUN;
}

/* --xcp-secret FILE: its bytes into *secret, one trailing newline dropped; 1..max bytes. */
static eps_sim_args_result_t apply_xcp_secret(const char *name, const char *val,
                                              eps_sim_secret_t *secret, FILE *err)
{
    FILE *f = fopen(val, "rb");
    if (f == NULL) {
        (void)fprintf(err, "eps-sim: cannot read --%s file '%s': %s\n", name, val, strerror(errno));
        return EPS_SIM_ARGS_BAD;
    }
    /* one byte more than the largest secret and its newline: a larger file is seen */
    static uint8_t buf[EPS_SIM_SECRET_MAX + 2u];
    const size_t n = fread(buf, 1u, sizeof buf, f);
    const int failed = ferror(f);
    (void)fclose(f);
    if (failed != 0) {
        (void)fprintf(err, "eps-sim: cannot read --%s file '%s' (a read error; a directory?)\n",
                      name, val);
        return EPS_SIM_ARGS_BAD;
    }
    size_t len = n;
    if ((n > 0u) && (buf[n - 1u] == (uint8_t)'\n')) {
        len = n - 1u; /* one trailing newline dropped */
    }
    if ((len == 0u) || (len > EPS_SIM_SECRET_MAX) || (n > (EPS_SIM_SECRET_MAX + 1u))) {
        (void)fprintf(err,
                      "eps-sim: bad --%s file '%s' (the secret must be 1..%u bytes, one "
                      "trailing newline not counted)\n",
                      name, val, (unsigned)EPS_SIM_SECRET_MAX);
        return EPS_SIM_ARGS_BAD;
    }
    (void)memcpy(secret->bytes, buf, len);
    secret->len = len;
    return EPS_SIM_ARGS_RUN;
}

/* --tire FILE or --vehicle FILE (c): the file read into *grip at once. */
static eps_sim_args_result_t apply_grip_file(int c, const char *name, const char *val,
                                             eps_sim_grip_t *grip, FILE *err)
{
    char msg[EPS_SIM_TOML_MSG_BYTES];
    const int r = (c == OPT_TIRE) ? eps_sim_read_tire(val, &grip->tire, msg, sizeof msg)
                                  : eps_sim_read_vehicle(val, &grip->vehicle, msg, sizeof msg);
    if (r != 0) {
        (void)fprintf(err, "eps-sim: --%s %s\n", name, msg);
        return EPS_SIM_ARGS_BAD;
    }
    if (c == OPT_TIRE) {
        grip->tire_path = val;
    } else {
        grip->vehicle_path = val;
    }
    return EPS_SIM_ARGS_RUN;
}

/* The options read, what they need together: --tire and --vehicle both or neither, --can. */
static eps_sim_args_result_t complete(const char *ifname, const eps_sim_grip_t *grip, FILE *err)
{
    if ((grip->tire_path == NULL) != (grip->vehicle_path == NULL)) {
        (void)fprintf(err,
                      "eps-sim: --%s needs --%s as well: the grip estimator needs the tire and "
                      "the vehicle (without both every SAT_GRIP says no_estimate)\n",
                      (grip->tire_path != NULL) ? "tire" : "vehicle",
                      (grip->tire_path != NULL) ? "vehicle" : "tire");
        return EPS_SIM_ARGS_BAD;
    }
    if (ifname == NULL) {
        (void)fprintf(err, "eps-sim: --can IFNAME is required (see --help)\n");
        return EPS_SIM_ARGS_BAD;
    }
    return EPS_SIM_ARGS_RUN;
}

/* apply_xcp_option()'s record of the XCP options given so far */
#define XCP_SEEN_NO_XCP 1u
#define XCP_SEEN_IDS 2u
#define XCP_SEEN_SECRET 4u

/* --no-xcp (cfg->xcp NULL), --xcp-ids or --xcp-secret (c); --no-xcp is refused with either
 * of the others. */
static eps_sim_args_result_t apply_xcp_option(int c, const char *name, const char *val,
                                              unsigned *seen, eps_config_t *cfg,
                                              eps_sim_secret_t *secret, FILE *err)
{
    *seen |=
        (c == OPT_NO_XCP) ? XCP_SEEN_NO_XCP : ((c == OPT_XCP_IDS) ? XCP_SEEN_IDS : XCP_SEEN_SECRET);
    if ((*seen & (XCP_SEEN_NO_XCP | XCP_SEEN_IDS)) == (XCP_SEEN_NO_XCP | XCP_SEEN_IDS)) {
        (void)fprintf(err, "eps-sim: --no-xcp and --xcp-ids exclude each other: no XCP "
                           "slave, or one on these identifiers (see --help)\n");
        return EPS_SIM_ARGS_BAD;
    }
    if ((*seen & (XCP_SEEN_NO_XCP | XCP_SEEN_SECRET)) == (XCP_SEEN_NO_XCP | XCP_SEEN_SECRET)) {
        (void)fprintf(err, "eps-sim: --no-xcp and --xcp-secret exclude each other: no XCP "
                           "slave, or one unlocked with this secret (see --help)\n");
        return EPS_SIM_ARGS_BAD;
    }
    if (c == OPT_NO_XCP) {
        cfg->xcp = NULL;
        return EPS_SIM_ARGS_RUN;
    }
    if (c == OPT_XCP_SECRET) {
        return apply_xcp_secret(name, val, secret, err);
    }
    return apply_xcp_ids(name, val, cfg, err);
}

/* Applies the value val (NULL for --no-xcp and --background-activation) of the option with
 * getopt_long code c (one of long_options); *xcp_seen: apply_xcp_option()'s. */
static eps_sim_args_result_t apply_option(int c, const char *name, const char *val,
                                          eps_config_t *cfg, const char **ifname,
                                          unsigned *xcp_seen, eps_sim_secret_t *secret,
                                          eps_sim_grip_t *grip, FILE *err)
{
    uint32_t v = 0u;
    switch (c) {
    case OPT_NO_XCP:
    case OPT_XCP_IDS:
    case OPT_XCP_SECRET:
        return apply_xcp_option(c, name, val, xcp_seen, cfg, secret, err);
    case OPT_TIRE:
    case OPT_VEHICLE:
        return apply_grip_file(c, name, val, grip, err);
    case OPT_BACKGROUND_ACTIVATION:
        cfg->background_activation = true;
        break;
    case OPT_CAN:
        if ((*val == '\0') || (strlen(val) >= 16u)) {
            return bad_value(err, name, val, "an interface name of 1..15 characters");
        }
        *ifname = val;
        break;
    case OPT_PERIOD_US:
        if (parse_u32(val, EPS_PERIOD_US_MIN, EPS_PERIOD_US_MAX, &v) != 0) {
            (void)fprintf(err,
                          "eps-sim: bad value '%s' for --%s (an integer %u..%u: SAT_STATUS "
                          "goes out every 100 ms, so no period may be longer)\n",
                          val, name, (unsigned)EPS_PERIOD_US_MIN, (unsigned)EPS_PERIOD_US_MAX);
            return EPS_SIM_ARGS_BAD;
        }
        cfg->period_us = v;
        break;
    case OPT_TIMEOUT_MS:
        if (parse_u32(val, 1u, EPS_TIMEOUT_US_MAX / 1000u, &v) != 0) {
            return bad_value(err, name, val, "an integer 1..60000");
        }
        cfg->timeout_us = v * 1000u;
        break;
    case OPT_MAX_PER_TICK:
        if (parse_u32(val, 1u, EPS_MAX_PER_TICK_LIMIT, &v) != 0) {
            (void)fprintf(err, "eps-sim: bad value '%s' for --%s (an integer 1..%u)\n", val, name,
                          (unsigned)EPS_MAX_PER_TICK_LIMIT);
            return EPS_SIM_ARGS_BAD;
        }
        cfg->max_per_tick = (uint16_t)v;
        if (cfg->max_rx_per_tick < (2u * v)) {
            cfg->max_rx_per_tick = (uint16_t)(2u * v);
        }
        break;
    case OPT_RAMP_NM_PER_S:
        if (parse_u32(val, 1u, EPS_RAMP_NM_PER_S_MAX, &v) != 0) {
            return bad_value(err, name, val, "an integer 1..10000000");
        }
        cfg->ramp_Nm_per_s = v;
        break;
    case OPT_TRACK_NM_PER_S:
        if (parse_u32(val, 1u, EPS_RAMP_NM_PER_S_MAX, &v) != 0) {
            return bad_value(err, name, val, "an integer 1..10000000");
        }
        cfg->track_Nm_per_s = v;
        break;
    case OPT_TORQUE_LIMIT_MNM:
        if (parse_u32(val, 1u, EPS_TORQUE_LIMIT_MNM_MAX, &v) != 0) {
            return bad_value(err, name, val, "an integer 1..3276700");
        }
        cfg->torque_limit_mNm = v;
        break;
    default: /* OPT_ATTACH_MEASURED: the only other code with a value */
        if (parse_u32(val, 0u, EPS_PARAM_SLOTS - 1u, &v) != 0) {
            return bad_value(err, name, val, "a parameter slot 0..15");
        }
        cfg->measured[v] = &sat_lut_measured_example;
        break;
    }
    return EPS_SIM_ARGS_RUN;
}

/* The long option whose getopt_long code is c, or NULL. */
static const struct option *option_of(int c)
{
    for (size_t i = 0u; long_options[i].name != NULL; i++) {
        if (long_options[i].val == c) {
            return &long_options[i];
        }
    }
    return NULL;
}

/* true if word ("--name" or "--name=value") spells the long option o in full: getopt_long
 * also accepts an unambiguous abbreviation, which eps-sim does not */
static bool option_is_spelled_in_full(const char *word, const struct option *o)
{
    const size_t len = strlen(o->name);
    return (strncmp(word, "--", 2u) == 0) && (strncmp(&word[2], o->name, len) == 0) &&
           ((word[2u + len] == '\0') || (word[2u + len] == '='));
}

/* One line for what getopt_long refused: '?' (unknown option, or a value given to --help)
 * or ':' (a value missing), word being the argument it was looking at. */
static eps_sim_args_result_t refused(int c, const char *word, FILE *err)
{
    const struct option *o = option_of(optopt);
    if ((o != NULL) && (strncmp(word, "--", 2u) == 0) && !option_is_spelled_in_full(word, o)) {
        o = NULL; /* an abbreviation of o: unknown, as any other name not spelled in full */
    }
    if ((c == (int)':') && (o != NULL)) {
        (void)fprintf(err, "eps-sim: option --%s needs a value (see --help)\n", o->name);
    } else if ((o != NULL) && (o->has_arg == no_argument) && (strncmp(word, "--", 2u) == 0)) {
        (void)fprintf(err, "eps-sim: option --%s takes no value (see --help)\n", o->name);
    } else if ((optopt != 0) && (strncmp(word, "--", 2u) != 0)) {
        (void)fprintf(err, "eps-sim: unknown option '-%c' (see --help)\n", optopt);
    } else {
        (void)fprintf(err, "eps-sim: unknown option '%s' (see --help)\n", word);
    }
    return EPS_SIM_ARGS_BAD;
}

eps_sim_args_result_t eps_sim_parse_args(int argc, char *argv[], eps_config_t *cfg,
                                         const char **ifname, eps_sim_secret_t *secret,
                                         eps_sim_grip_t *grip, FILE *out, FILE *err)
{
    secret->len = 0u;
    grip->tire_path = NULL;
    grip->vehicle_path = NULL;
    optind = 0;             /* glibc and musl: start over (a second call, the tests) */
    opterr = 0;             /* its messages are ours, one line each */
    unsigned xcp_seen = 0u; /* XCP_SEEN_*: which of --no-xcp and --xcp-ids came so far */
    for (;;) {
        /* the argument getopt_long looks at next (optind 0 becomes 1 on the first call) */
        const int at = (optind == 0) ? 1 : optind;
        int li = -1;
        /* "-": operands come back in order (code 1), not moved to the end; ":": a missing
         * value is reported as ':', not '?'; "h": -h */
        const int c = getopt_long(argc, argv, "-:h", long_options, &li);
        if (c == -1) {
            break;
        }
        const char *word = (at < argc) ? argv[at] : "";
        if (c == 1) {
            (void)fprintf(err,
                          "eps-sim: unexpected argument '%s' (eps-sim takes options only, "
                          "see --help)\n",
                          optarg);
            return EPS_SIM_ARGS_BAD;
        }
        if ((c == (int)'?') || (c == (int)':')) {
            return refused(c, word, err);
        }
        if ((li >= 0) && !option_is_spelled_in_full(word, &long_options[li])) {
            (void)fprintf(err, "eps-sim: unknown option '%s' (see --help)\n", word);
            return EPS_SIM_ARGS_BAD;
        }
        if (c == (int)'h') {
            usage(out);
            return EPS_SIM_ARGS_HELP;
        }
        if (c == OPT_VERSION) {
            (void)fprintf(out, "eps-sim %s\n", SAT_VERSION_STRING);
            return EPS_SIM_ARGS_VERSION;
        }
        if (li < 0) { /* not reached: -h is the only short option */
            (void)fprintf(err, "eps-sim: unknown option '%s' (see --help)\n", word);
            return EPS_SIM_ARGS_BAD;
        }
        const eps_sim_args_result_t r = apply_option(c, long_options[li].name, optarg, cfg, ifname,
                                                     &xcp_seen, secret, grip, err);
        if (r != EPS_SIM_ARGS_RUN) {
            return r;
        }
    }
    if (optind < argc) { /* operands after "--" */
        (void)fprintf(err,
                      "eps-sim: unexpected argument '%s' (eps-sim takes options only, "
                      "see --help)\n",
                      argv[optind]);
        return EPS_SIM_ARGS_BAD;
    }
    return complete(*ifname, grip, err);
}
