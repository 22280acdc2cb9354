/*
 * eps-sim - the SAT ECU firmware core on a Linux SocketCAN interface (real CAN or vcan).
 * Runs eps_loop_tick() on an absolute-deadline periodic loop (clock_nanosleep, CLOCK_MONOTONIC)
 * until SIGINT or SIGTERM. The options: eps_sim_args.c (getopt_long; usage() there).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "eps/eps_loop.h"
#include "eps/eps_xcp.h"
#include "eps_port_linux.h"
#include "eps_sim_args.h"
#include "eps_sim_key.h"

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

/* One line on stderr; the exit status of a failed start (2). */
static int fail(const char *what)
{
    (void)fprintf(stderr, "eps-sim: %s\n", what);
    return 2;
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

int main(int argc, char **argv)
{
    static eps_xcp_t xcp; /* the XCP slave (docs/xcp.md); --no-xcp sets cfg.xcp NULL */
    static eps_xcp_tables_t xcp_tables; /* its table load area (docs/xcp.md, "Loading a table") */
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    cfg.xcp = &xcp;
    cfg.xcp_tables = &xcp_tables;
    const char *ifname = NULL;
    static eps_sim_secret_t secret; /* --xcp-secret: the key check's; len 0 = none */
    static eps_sim_grip_t grip;     /* --tire and --vehicle: the grip estimator's files */
    switch (eps_sim_parse_args(argc, argv, &cfg, &ifname, &secret, &grip, stdout, stderr)) {
    case EPS_SIM_ARGS_RUN:
        break;
    case EPS_SIM_ARGS_HELP:
    case EPS_SIM_ARGS_VERSION:
        return 0;
    default: /* EPS_SIM_ARGS_BAD: its line is on stderr */
        return 2;
    }
    if (secret.len != 0u) {
        cfg.xcp_key_check = eps_sim_key_check; /* seed & key (docs/xcp.md, "Protection") */
        cfg.xcp_key_ctx = &secret;
    }

    eps_linux_can_t can;
    eps_port_t port;
    char err[256];
    const uint32_t filter_xcp_id = (cfg.xcp != NULL) ? cfg.xcp_cmd_id : EPS_LINUX_NO_XCP;
    if (eps_linux_can_open(&can, ifname, filter_xcp_id, &port, err, sizeof err) != EPS_LINUX_OK) {
        return fail(err);
    }
    static eps_loop_t loop; /* large: not on the stack */
    if (eps_loop_init(&loop, &cfg, &port) != EPS_OK) {
        eps_linux_can_close(&can);
        return fail("invalid configuration");
    }
    static sat_grip_t estimator; /* the grip estimator of --tire and --vehicle */
    if ((grip.tire_path != NULL) &&
        (eps_loop_set_grip(&loop, &estimator, &grip.tire, &grip.vehicle) != EPS_OK)) {
        /* the reader has checked every range: sat_grip_init() accepts what it passes */
        eps_linux_can_close(&can);
        return fail("--tire and --vehicle: the grip estimator refused them");
    }

    struct sigaction sa;
    (void)memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    (void)sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* no SA_RESTART: clock_nanosleep returns EINTR */
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);

    const char *xcp_text = "no XCP slave";
    char xcp_ids[96];
    if (cfg.xcp != NULL) {
        (void)snprintf(xcp_ids, sizeof xcp_ids, "XCP on 0x%03X/0x%03X (%s)",
                       (unsigned)cfg.xcp_cmd_id, (unsigned)cfg.xcp_res_id,
                       (secret.len != 0u) ? "seed & key: HMAC-SHA-256 of --xcp-secret"
                                          : "locked: no --xcp-secret");
        xcp_text = xcp_ids;
    }
    (void)fprintf(stderr,
                  "eps-sim: running on %s, period %u us, timeout %u ms, max %u per tick, "
                  "torque limit %u mN*m, ramp %u N*m/s, tracking %u N*m/s, %s, %s, %s\n",
                  ifname, (unsigned)cfg.period_us, (unsigned)(cfg.timeout_us / 1000u),
                  (unsigned)cfg.max_per_tick, (unsigned)cfg.torque_limit_mNm,
                  (unsigned)cfg.ramp_Nm_per_s, (unsigned)cfg.track_Nm_per_s,
                  cfg.background_activation ? "activation in the background"
                                            : "activation at the tick's end",
                  (grip.tire_path != NULL) ? "grip estimator on (--tire, --vehicle)"
                                           : "no grip estimator (SAT_GRIP: no_estimate)",
                  xcp_text);

    const uint64_t period_ns = (uint64_t)cfg.period_us * 1000u;
    struct timespec next;
    (void)clock_gettime(CLOCK_MONOTONIC, &next);
    while (!stop_requested) {
        eps_loop_tick(&loop);
        /* the background loop's work (--background-activation; nothing without it) */
        (void)eps_loop_background(&loop);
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

    /* the slave's counters end the line when there is one (--no-xcp: none to print) */
    char xcp_counters[160];
    xcp_counters[0] = '\0';
    if (cfg.xcp != NULL) {
        const eps_xcp_stats_t *x = eps_xcp_stats(cfg.xcp);
        (void)snprintf(xcp_counters, sizeof xcp_counters,
                       ", xcp_cmds %u, xcp_errors %u, xcp_rx_dropped %u, xcp_daq_frames %u, "
                       "xcp_tx_refused %u",
                       (unsigned)x->cmds, (unsigned)x->errors, (unsigned)x->rx_dropped,
                       (unsigned)x->daq_frames, (unsigned)x->tx_refused);
    }
    const eps_stats_t *s = eps_loop_stats(&loop);
    (void)fprintf(
        stderr,
        "eps-sim: stopped after %u ticks: %u SAT_TORQUE, %u SAT_PARAM_ACK, %u SAT_STATUS, "
        "%u SAT_GRIP sent; e2e_errors %u, overload_drops %u, lost %u, overruns %u, "
        "max_exec_us %u, rx_errors %u, bus_errors %u, rx_overflows %u, bus_off_events %u, "
        "bus_restarts %u, bus_off %u, tx_full %u, tx_errors %u, clock_faults %u, "
        "grip_restarts %u, activations %u%s\n",
        (unsigned)s->ticks, (unsigned)s->cmds_answered, (unsigned)s->acks_answered,
        (unsigned)s->status_sent, (unsigned)s->grips_answered, (unsigned)s->e2e_errors,
        (unsigned)s->overload_drops, (unsigned)s->lost_frames, (unsigned)s->overruns,
        (unsigned)s->max_exec_us, (unsigned)s->rx_errors, (unsigned)s->bus_errors,
        (unsigned)s->rx_overflows, (unsigned)s->bus_off_events, (unsigned)s->bus_restarts,
        (unsigned)s->bus_off, (unsigned)s->tx_full, (unsigned)s->tx_errors,
        (unsigned)s->clock_faults, (unsigned)s->grip_restarts, (unsigned)s->activations,
        xcp_counters);
    eps_linux_can_close(&can);
    return 0;
}
