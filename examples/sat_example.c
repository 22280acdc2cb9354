/*
 * sat_example.c - the program of the three consumers in examples/ (find_package,
 * add_subdirectory, FetchContent): the same source, the same targets sat::sat and sat::eps.
 *  - sat::sat: the built-in tire VI-3 and its torque (model 0) at theta_A = 5 deg, where the
 *    analytical model peaks at M_tmax = K_t C_theta theta_A / 3 = 1.1 * 267 * 5 / 3 N*m (12);
 *  - sat::eps: one tick of the loop core on a port of its own (nothing received, every frame
 *    sent counted, a clock standing at 0).
 * Prints one line for each; exit status 0 when both worked.
 */
#include <stdint.h>
#include <stdio.h>

#include <eps/eps_loop.h>
#include <eps/eps_port.h>
#include <sat/sat.h>

static unsigned frames_sent;
static uint32_t clock_us;

static eps_port_rx_t port_rx(void *ctx, eps_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    return EPS_PORT_RX_EMPTY;
}

static eps_port_tx_t port_tx(void *ctx, const eps_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    frames_sent++;
    return EPS_PORT_TX_OK;
}

static uint32_t port_now_us(void *ctx)
{
    (void)ctx;
    return clock_us;
}

int main(void)
{
    static sat_tire_t tire;
    sat_torque_t t;
    if ((sat_tire_init(&tire, &sat_builtin_params[SAT_BUILTIN_VI3], NULL) != SAT_OK) ||
        (sat_tire_eval(&tire, SAT_MODEL_ANALYTIC, 5000, &t) != SAT_OK)) {
        (void)fprintf(stderr, "sat_example: the built-in tire VI-3 failed\n");
        return 1;
    }
    (void)printf("sat %s: VI-3, model 0, 5.000 deg: %ld mN*m\n", SAT_VERSION_STRING,
                 (long)t.torque_mNm);

    static eps_loop_t loop;
    eps_config_t cfg;
    const eps_port_t port = {port_rx, port_tx, port_now_us, NULL, NULL}; /* no random source */
    eps_loop_config_default(&cfg);
    if (eps_loop_init(&loop, &cfg, &port) != EPS_OK) {
        (void)fprintf(stderr, "sat_example: eps_loop_init failed\n");
        return 1;
    }
    eps_loop_tick(&loop);
    const eps_stats_t *stats = eps_loop_stats(&loop);
    (void)printf("eps: %lu tick, state %s, %u frame(s) sent\n", (unsigned long)stats->ticks,
                 (eps_loop_state(&loop) == EPS_STATUS_STATE_INIT) ? "INIT" : "not INIT",
                 frames_sent);
    return (stats->ticks == 1u) ? 0 : 1;
}
