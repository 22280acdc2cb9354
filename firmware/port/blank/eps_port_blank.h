/*
 * eps_port_blank.h - the template of a port: copy firmware/port/blank/ to
 * firmware/port/<target>/, rename eps_blank_* to eps_<target>_*, and fill in each function of
 * eps_port_blank.c where it says "Integrator:". As it stands it compiles on any C99 compiler
 * and runs the core on a bus that never receives, refuses every frame and a clock at 0.
 *
 * What a port provides (firmware/include/eps/eps_port.h): rx, tx and now_us, called by the
 * core from eps_loop_tick() only, in the tick's context (a task or a timer interrupt: the rule
 * is docs/integration.md's table "What may run in an interrupt"), never concurrently; none
 * may block.
 * The usual shape on an MCU:
 *  - a CAN receive interrupt copies each frame into a ring buffer (this struct); rx takes the
 *    oldest; a hardware filter may pass 0x110 and 0x120 only;
 *  - tx writes a free transmit mailbox (or a software queue that the transmit interrupt
 *    empties) and answers at once;
 *  - now_us reads a free-running 1 MHz timer (32 bits, wrapping), or extends a narrower one;
 *  - a timer interrupt or an RTOS task calls eps_loop_tick() every cfg.period_us:
 *
 *      static eps_blank_port_t can;          // the port's state
 *      static eps_port_t port;
 *      static eps_loop_t loop;               // all of the core's state
 *      eps_config_t cfg;
 *      eps_loop_config_default(&cfg);        // 1 ms period, 20 ms timeout, ...
 *      eps_blank_init(&can, &port);          // (start the CAN controller and the timer)
 *      if (eps_loop_init(&loop, &cfg, &port) != EPS_OK) { ... }
 *      every cfg.period_us: eps_loop_tick(&loop);
 *                           eps_steer_torque_t torque = eps_loop_steering_torque(&loop);
 */
#ifndef EPS_PORT_BLANK_H
#define EPS_PORT_BLANK_H

#include <stdint.h>

#include "eps/eps_port.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EPS_BLANK_RX_QUEUE 32u /**< receive ring entries (a power of two) */

/**
 * The port's state, handed to rx, tx and now_us as their ctx. Integrator: keep here what the
 * driver needs (controller registers or handle, the receive ring, error state); the ring
 * below is the shape most ports need (written by the receive interrupt, read by rx).
 */
typedef struct {
    eps_can_frame_t rx[EPS_BLANK_RX_QUEUE];
    volatile uint32_t rx_in;  /**< frames the receive interrupt has written (wraps) */
    volatile uint32_t rx_out; /**< frames rx has taken (wraps) */
    volatile uint8_t rx_lost; /**< set by the receive interrupt when the ring was full */
} eps_blank_port_t;

/**
 * Empties *b and points *port at it. Integrator: also start what the port reads (the CAN
 * controller at the bus's bit rate, its receive interrupt, the µs timer), or do that before.
 */
void eps_blank_init(eps_blank_port_t *b, eps_port_t *port);

#ifdef __cplusplus
}
#endif

#endif /* EPS_PORT_BLANK_H */
