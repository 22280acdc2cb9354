/*
 * eps_port.h - the only thing a target implements to run the firmware core: non-blocking
 * receive and send of one classic CAN frame, a monotonic microsecond clock, and optionally a
 * random source (the seeds of the XCP slave's seed & key, docs/xcp.md "Protection").
 *
 * The core calls these from eps_loop_tick() only, so in the tick's context, whichever that is
 * (a periodic task or a timer interrupt), and never concurrently; what may run in an interrupt
 * is one rule, the table "What may run in an interrupt" of docs/integration.md.
 * A port fills an eps_port_t with its three functions (and the optional random source, NULL
 * without one) and a context pointer that is handed back to them unchanged. Nothing else crosses
 * the boundary: no allocation, no OS calls.
 *
 * Ports in the tree: port/linux/ (SocketCAN, eps-sim), port/fake/ (queues in RAM for the
 * tests, the fuzzer, the benchmark and the Python bindings), port/blank/ (the template a new
 * port starts from), port/mps2/ (QEMU's Arm MPS2 boards, for the target tests).
 */
#ifndef EPS_PORT_H
#define EPS_PORT_H

#include <stddef.h> /* NULL: eps_port_t.random's "none" */
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* eps_can_frame_t.flags */
#define EPS_CAN_FLAG_EXT 0x01u /**< 29-bit (extended) identifier */
#define EPS_CAN_FLAG_RTR 0x02u /**< remote transmission request */
/** CAN FD frame (the core drops it; data holds its first 8 bytes) */
#define EPS_CAN_FLAG_FD 0x04u

/** One CAN frame as the core sees it. */
typedef struct {
    uint32_t id;     /**< identifier: 11 bits, or 29 bits with EPS_CAN_FLAG_EXT */
    uint8_t flags;   /**< EPS_CAN_FLAG_* */
    uint8_t dlc;     /**< data length code as on the wire, 0..15 (9..15 carry 8 bytes) */
    uint8_t data[8]; /**< payload; bytes beyond min(dlc, 8) are unspecified */
} eps_can_frame_t;

/**
 * Result of eps_port_t.rx: a frame, nothing, or one event instead of a frame. The core counts
 * every event in its stats (eps_stats_t, one counter per kind) and goes on draining, so that
 * no error burst can starve the frames queued behind it; each call counts toward the tick's
 * cfg.max_rx_per_tick, which bounds the drain whatever the port reports. A value outside this
 * enum is counted as EPS_PORT_RX_ERROR.
 */
typedef enum {
    EPS_PORT_RX_FRAME = 0,        /**< *frame holds the oldest received frame, now removed */
    EPS_PORT_RX_EMPTY = 1,        /**< nothing pending: the drain ends for this tick */
    EPS_PORT_RX_ERROR = 2,        /**< the driver could not read (interface down, short read):
                                       rx_errors */
    EPS_PORT_RX_BUS_ERROR = 3,    /**< the controller signalled a bus error (bit, stuff, form,
                                       ACK or CRC error, error warning/passive): bus_errors */
    EPS_PORT_RX_OVERFLOW = 4,     /**< the controller or driver lost received frames (receive
                                       overrun): rx_overflows */
    EPS_PORT_RX_BUS_OFF = 5,      /**< the controller went bus-off: bus_off_events, bus_off 1 */
    EPS_PORT_RX_BUS_RESTARTED = 6 /**< the controller is back on the bus after a bus-off:
                                       bus_restarts, bus_off 0 */
} eps_port_rx_t;

/** Result of eps_port_t.tx. */
typedef enum {
    EPS_PORT_TX_OK = 0,   /**< the frame is queued for transmission */
    EPS_PORT_TX_FULL = 1, /**< transmit queue full: the frame is dropped (counted) */
    EPS_PORT_TX_ERROR = 2 /**< bus off / interface down / other: dropped (counted) */
} eps_port_tx_t;

/** The port: three functions, their context and an optional fourth. Zero-fill it first
 *  (memset, or an initializer), so that random is NULL unless the port sets it. */
typedef struct {
    /** Non-blocking: takes the oldest received frame, if any. Must not block. */
    eps_port_rx_t (*rx)(void *ctx, eps_can_frame_t *frame);
    /** Non-blocking: queues one classic CAN frame (11-bit id, dlc 8 for this protocol). */
    eps_port_tx_t (*tx)(void *ctx, const eps_can_frame_t *frame);
    /** Monotonic time in µs, free-running, wrapping modulo 2^32 (every 71.6 minutes). */
    uint32_t (*now_us)(void *ctx);
    void *ctx;
    /** Optional, NULL = none: fills buf[0..n-1] with n unpredictable bytes (a hardware TRNG,
     *  or a CSPRNG seeded from one; n is 1..16 here) and returns 0; any other return = no
     *  bytes (the caller uses none of buf). Non-blocking like rx. Called only by the XCP
     *  slave's GET_SEED, at most once per tick; without it (or when it fails) GET_SEED is
     *  refused and no XCP resource can be unlocked (docs/xcp.md, "Protection"). */
    int (*random)(void *ctx, uint8_t *buf, uint32_t n);
} eps_port_t;

#ifdef __cplusplus
}
#endif

#endif /* EPS_PORT_H */
