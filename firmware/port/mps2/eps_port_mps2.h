/*
 * eps_port_mps2.h - the port of the Arm MPS2 boards as QEMU models them (mps2-an385 Cortex-M3,
 * mps2-an386 Cortex-M4F, mps2-an500 Cortex-M7): the on-target tests run the core on it.
 *
 *  - clock and tick: SysTick on the processor clock (EPS_MPS2_CPU_HZ, 25 MHz on these boards)
 *    interrupts once per loop period; its handler counts periods, now_us is that count
 *    times the period plus the microseconds of the running period read from the counter.
 *    eps_mps2_wait_tick() sleeps (WFI) until the next period starts: the loop's tick source.
 *  - CAN: no controller; an in-memory receive queue that the tests (or a receive interrupt)
 *    fill with eps_mps2_push(), and a transmit log the tests read, as the fake port.
 *  - console and exit status by semihosting (QEMU: -semihosting-config enable=on):
 *    eps_mps2_puts(), eps_mps2_printf(), eps_mps2_exit().
 * Startup (vector table, .data/.bss, FPU) is startup_mps2.S, the memory map mps2.ld.
 */
#ifndef EPS_PORT_MPS2_H
#define EPS_PORT_MPS2_H

#include <stdarg.h>
#include <stdint.h>

#include "eps/eps_port.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Processor clock of the board in Hz (QEMU's mps2 machines and the AN385 image: 25 MHz). */
#ifndef EPS_MPS2_CPU_HZ
#define EPS_MPS2_CPU_HZ 25000000u
#endif

#define EPS_MPS2_RX_QUEUE 64u /**< receive ring entries (a power of two) */
#define EPS_MPS2_TX_LOG 256u  /**< transmit log entries */
#define EPS_MPS2_EXIT_FAULT 3 /**< exit status after an unexpected exception */

/**
 * The port's state: the receive ring (one producer: eps_mps2_push, from a test or an
 * interrupt; one consumer: the core's rx) and the transmit log. Fields are read by the
 * tests; only the functions below write them.
 */
typedef struct {
    eps_can_frame_t rx[EPS_MPS2_RX_QUEUE];
    volatile uint32_t rx_in;             /**< frames pushed so far (producer index, wraps) */
    volatile uint32_t rx_out;            /**< frames taken so far (consumer index, wraps) */
    uint32_t rx_refused;                 /**< pushes refused: the ring was full */
    eps_can_frame_t tx[EPS_MPS2_TX_LOG]; /**< frames sent, in order, since eps_mps2_clear_tx */
    uint32_t tx_count;
    uint32_t tx_refused; /**< tx calls refused: the log was full (EPS_PORT_TX_FULL) */
} eps_mps2_port_t;

/** Results of eps_mps2_init and eps_mps2_push: 0 = done. */
typedef enum {
    EPS_MPS2_OK = 0,        /**< done */
    EPS_MPS2_FULL = 1,      /**< the receive ring holds EPS_MPS2_RX_QUEUE frames: not added */
    EPS_MPS2_BAD_PERIOD = 2 /**< period_us is 0 or does not fit SysTick's 24-bit reload */
} eps_mps2_result_t;

/**
 * Empties *p, points *port at it and starts SysTick with one interrupt every period_us
 * (1..671088 µs at 25 MHz; the loop's cfg.period_us): the clock restarts at 0.
 * @retval EPS_MPS2_OK, EPS_MPS2_BAD_PERIOD (nothing changed)
 */
eps_mps2_result_t eps_mps2_init(eps_mps2_port_t *p, eps_port_t *port, uint32_t period_us);

/** Appends one received frame to the ring: EPS_MPS2_OK, or EPS_MPS2_FULL (counted). */
eps_mps2_result_t eps_mps2_push(eps_mps2_port_t *p, const eps_can_frame_t *frame);

/** Forgets the frames sent so far. */
void eps_mps2_clear_tx(eps_mps2_port_t *p);

/** The clock of the port (what port.now_us returns): µs since eps_mps2_init, wrapping at
 *  2^32. Call it from thread mode or a handler of lower priority than SysTick. */
uint32_t eps_mps2_now_us(void);

/** SysTick periods since eps_mps2_init. */
uint32_t eps_mps2_ticks(void);

/** Sleeps until the next SysTick period starts (WFI between interrupts). */
void eps_mps2_wait_tick(void);

/** The SysTick handler (vector table of startup_mps2.S). */
void eps_mps2_systick_isr(void);

/** Writes a NUL-terminated string to the host console (SYS_WRITE0). */
void eps_mps2_puts(const char *s);

/**
 * printf-like output to the host console: %d %i %u %x %X %c %s %p %%, the flags '-', '0' and
 * '#', a width, the length modifiers hh h l ll z j t. Output goes out in pieces of up to 127
 * characters through SYS_WRITE0 (a NUL from a %c ends its piece there).
 */
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
void eps_mps2_printf(const char *fmt, ...);

/** eps_mps2_printf with the arguments as a va_list. */
#if defined(__GNUC__)
__attribute__((format(printf, 1, 0)))
#endif
void eps_mps2_vprintf(const char *fmt, va_list ap);

/** Ends the program with this exit status (SYS_EXIT_EXTENDED: QEMU exits with it). */
#if defined(__GNUC__)
__attribute__((noreturn))
#endif
void eps_mps2_exit(int32_t status);

/** Reports an unexpected exception (its number from IPSR) and exits with
 *  EPS_MPS2_EXIT_FAULT (the default handler of startup_mps2.S). */
#if defined(__GNUC__)
__attribute__((noreturn))
#endif
void eps_mps2_fault(uint32_t exception);

#ifdef __cplusplus
}
#endif

#endif /* EPS_PORT_MPS2_H */
