/*
 * test_mps2_port.c - the mps2 port itself, on the board (run with qemu-run --icount, so that
 * SysTick counts guest instructions, not host time): its start-up (.data, FPU), its SysTick
 * clock and tick, its CAN
 * queues, and the loop core on them in real time: answers, status, timeout and recovery.
 * Expected values from eps_port_mps2.h and docs/protocol.md; the console's line from C's
 * printf.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "eps/eps_loop.h"
#include "eps_port_mps2.h"
#include "eps_test_util.h"

static eps_mps2_port_t can;
static eps_port_t port;
static eps_loop_t loop;

/* M_tmax of set 0 by (12): 1.1 * 267 * 5 / 3 = 489.5 N·m, at slip theta_A = 5 deg */
#define VI3_MTMAX_DNM 4895

/* initialised data: only the reset handler's copy from the image puts this value in RAM */
static uint32_t copied_at_reset = 0x5a7e2026u;

static void test_startup_copied_data_and_enabled_the_fpu(void **state)
{
    (void)state;
    assert_int_equal(copied_at_reset, 0x5a7e2026u);
    assert_true((uintptr_t)&copied_at_reset >= 0x20000000u); /* in RAM, not in the image */
#if defined(__ARM_FP)
    /* CPACR: CP10 and CP11 full access; a floating-point instruction would fault without */
    assert_int_equal((*(volatile uint32_t *)0xE000ED88u >> 20) & 0xFu, 0xFu);
    volatile float x = 1.5f;
    x = x * 3.0f;
    assert_true(x == 4.5f);
#endif
}

static void test_init_refuses_bad_periods(void **state)
{
    (void)state;
    assert_int_equal(eps_mps2_init(&can, &port, 0u), EPS_MPS2_BAD_PERIOD);
    /* 2^24 cycles at 25 MHz: 671088.64 µs */
    assert_int_equal(eps_mps2_init(&can, &port, 671089u), EPS_MPS2_BAD_PERIOD);
    assert_int_equal(eps_mps2_init(&can, &port, 671088u), EPS_MPS2_OK);
    assert_int_equal(eps_mps2_init(&can, &port, 1000u), EPS_MPS2_OK);
    assert_ptr_equal(port.ctx, &can);
}

static void test_clock_follows_systick(void **state)
{
    (void)state;
    assert_int_equal(eps_mps2_init(&can, &port, 1000u), EPS_MPS2_OK);
    assert_int_equal(eps_mps2_ticks(), 0);
    assert_true(eps_mps2_now_us() < 1000u);
    eps_mps2_wait_tick();
    const uint32_t t0 = eps_mps2_now_us();
    const uint32_t k0 = eps_mps2_ticks();
    assert_int_equal(k0, 1);
    for (int i = 0; i < 10; i++) {
        eps_mps2_wait_tick();
    }
    const uint32_t t1 = port.now_us(port.ctx);
    assert_int_equal(eps_mps2_ticks(), k0 + 10u);
    /* each wait ends just after its period's interrupt */
    assert_in_range(t0, 1000, 1050);
    assert_in_range(t1 - t0, 10000, 10050);
}

static void test_clock_monotonic_with_microseconds(void **state)
{
    (void)state;
    assert_int_equal(eps_mps2_init(&can, &port, 1000u), EPS_MPS2_OK);
    uint32_t prev = eps_mps2_now_us();
    uint32_t not_on_period = 0;
    const uint32_t start = prev;
    while ((prev - start) < 20000u) { /* 20 periods, read back to back across every wrap */
        const uint32_t now = eps_mps2_now_us();
        assert_true((now - prev) < 100u); /* never back (that would be ~2^32), no jump */
        not_on_period += ((now % 1000u) != 0u) ? 1u : 0u;
        prev = now;
    }
    assert_true(not_on_period > 1000u); /* the counter gives the µs inside a period */
}

static void test_period_other_than_1ms(void **state)
{
    (void)state;
    assert_int_equal(eps_mps2_init(&can, &port, 250u), EPS_MPS2_OK);
    eps_mps2_wait_tick();
    const uint32_t t0 = eps_mps2_now_us();
    for (int i = 0; i < 8; i++) {
        eps_mps2_wait_tick();
    }
    assert_in_range(eps_mps2_now_us() - t0, 2000, 2050);
}

static void test_rx_ring_order_and_full(void **state)
{
    (void)state;
    assert_int_equal(eps_mps2_init(&can, &port, 1000u), EPS_MPS2_OK);
    eps_can_frame_t f;
    memset(&f, 0, sizeof f);
    assert_int_equal(port.rx(port.ctx, &f), EPS_PORT_RX_EMPTY);
    for (int round = 0; round < 3; round++) { /* the indices wrap the ring */
        for (uint32_t i = 0; i < EPS_MPS2_RX_QUEUE; i++) {
            f.id = 0x100u + i;
            f.dlc = 8;
            f.data[0] = (uint8_t)i;
            assert_int_equal(eps_mps2_push(&can, &f), EPS_MPS2_OK);
        }
        assert_int_equal(eps_mps2_push(&can, &f), EPS_MPS2_FULL);
        for (uint32_t i = 0; i < EPS_MPS2_RX_QUEUE; i++) {
            eps_can_frame_t got;
            assert_int_equal(port.rx(port.ctx, &got), EPS_PORT_RX_FRAME);
            assert_int_equal(got.id, 0x100u + i);
            assert_int_equal(got.data[0], (uint8_t)i);
        }
        assert_int_equal(port.rx(port.ctx, &f), EPS_PORT_RX_EMPTY);
    }
    assert_int_equal(can.rx_refused, 3);
}

static void test_tx_log_and_full(void **state)
{
    (void)state;
    assert_int_equal(eps_mps2_init(&can, &port, 1000u), EPS_MPS2_OK);
    eps_can_frame_t f;
    memset(&f, 0, sizeof f);
    for (uint32_t i = 0; i < EPS_MPS2_TX_LOG; i++) {
        f.id = i;
        assert_int_equal(port.tx(port.ctx, &f), EPS_PORT_TX_OK);
    }
    assert_int_equal(port.tx(port.ctx, &f), EPS_PORT_TX_FULL);
    assert_int_equal(can.tx_count, EPS_MPS2_TX_LOG);
    assert_int_equal(can.tx_refused, 1);
    assert_int_equal(can.tx[7].id, 7);
    eps_mps2_clear_tx(&can);
    assert_int_equal(port.tx(port.ctx, &f), EPS_PORT_TX_OK);
    assert_int_equal(can.tx_count, 1);
}

static uint32_t sent(uint32_t id)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < can.tx_count; i++) {
        if (can.tx[i].id == id) {
            assert_int_equal(can.tx[i].data[0], ref_crc((uint16_t)id, can.tx[i].data));
            n++;
        }
    }
    return n;
}

static const uint8_t *last_sent(uint32_t id)
{
    for (uint32_t i = can.tx_count; i > 0u; i--) {
        if (can.tx[i - 1u].id == id) {
            return can.tx[i - 1u].data;
        }
    }
    fail_msg("no frame 0x%x sent", (unsigned)id);
}

static void push_cmd(uint8_t counter, int16_t slip, uint8_t seq)
{
    uint8_t d[8];
    make_cmd(d, counter, 0, slip, (int16_t)-slip, 0, seq);
    eps_can_frame_t f = {0x110u, 0u, 8u, {0}};
    memcpy(f.data, d, 8);
    assert_int_equal(eps_mps2_push(&can, &f), EPS_MPS2_OK);
}

/* The core on the port, one tick per SysTick period: a command is answered in the tick that
 * reads it, the status goes out at start and every 100 ms, 20 ms without a command is a
 * timeout, the next command recovers. */
static void test_loop_on_the_port(void **state)
{
    (void)state;
    eps_config_t cfg;
    eps_loop_config_default(&cfg);
    assert_int_equal(eps_mps2_init(&can, &port, cfg.period_us), EPS_MPS2_OK);
    assert_int_equal(eps_loop_init(&loop, &cfg, &port), EPS_OK);
    uint8_t counter = 0;
    for (uint8_t k = 0; k < 50; k++) { /* 50 ms of commands */
        push_cmd(counter, 5000, k);
        counter = (uint8_t)((counter + 1u) % 15u);
        eps_mps2_wait_tick();
        eps_loop_tick(&loop);
        assert_int_equal(sent(0x111), k + 1u);
        const uint8_t *t = last_sent(0x111);
        assert_int_equal(le16(&t[2]), VI3_MTMAX_DNM);
        assert_int_equal(le16(&t[4]), -VI3_MTMAX_DNM);
        assert_int_equal(t[6], k);
        assert_int_equal(t[7], 0); /* result: ok */
    }
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_NORMAL);
    assert_int_equal(sent(0x112), 1); /* at the first tick; the next is due at 100 ms */
    /* from INIT the output ramps toward the answer at 1000 N·m/s: 1 N·m per period */
    const int32_t ramped = eps_loop_steering_torque(&loop).fl_mNm;
    assert_in_range(ramped, 48000, 50000);
    int timeout_at = -1;
    int32_t peak = 0;
    for (int k = 1; k <= 60; k++) { /* 60 ms without commands */
        eps_mps2_wait_tick();
        eps_loop_tick(&loop);
        if ((timeout_at < 0) && (eps_loop_state(&loop) == EPS_STATUS_STATE_TIMEOUT)) {
            timeout_at = k;
            peak = eps_loop_steering_torque(&loop).fl_mNm;
        }
    }
    assert_int_equal(timeout_at, 21); /* 20 ms without a command is not yet a timeout */
    assert_in_range(peak, ramped + 19000, ramped + 21000);
    /* then toward 0, 1 N·m per period, for the remaining 39 */
    assert_in_range(eps_loop_steering_torque(&loop).fl_mNm, peak - 40000, peak - 38000);
    assert_int_equal(sent(0x112), 2); /* the one at 100 ms */
    push_cmd(counter, 5000, 99);
    eps_mps2_wait_tick();
    eps_loop_tick(&loop);
    assert_int_equal(eps_loop_state(&loop), EPS_STATUS_STATE_NORMAL);
    assert_int_equal(last_sent(0x111)[6], 99);
    const eps_stats_t *st = eps_loop_stats(&loop);
    assert_int_equal(st->ticks, 111);
    assert_int_equal(st->overruns, 0); /* a tick per period, each well inside it */
}

int main(void)
{
    /* the console's conversions; the ctest compares the line with C's printf (qemu-run
     * --expect-output) */
    eps_mps2_printf("printf: [%d] [%5d] [%-5d|] [%05d] [%u] [%x] [%#X] [%#x] [%lld] [%llu] [%s] "
                    "[%c] [%3s] [%%] [%zu] [%ld] [%hhu] [%jd]\n",
                    -42, 42, 42, -42, 4000000000u, 0xbeefu, 0xbeefu, 0u, (long long)INT64_MIN,
                    (unsigned long long)UINT64_MAX, "str", 'c', "ab", (size_t)7, -7L, 255,
                    (intmax_t)-1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_startup_copied_data_and_enabled_the_fpu),
        cmocka_unit_test(test_init_refuses_bad_periods),
        cmocka_unit_test(test_clock_follows_systick),
        cmocka_unit_test(test_clock_monotonic_with_microseconds),
        cmocka_unit_test(test_period_other_than_1ms),
        cmocka_unit_test(test_rx_ring_order_and_full),
        cmocka_unit_test(test_tx_log_and_full),
        cmocka_unit_test(test_loop_on_the_port),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
