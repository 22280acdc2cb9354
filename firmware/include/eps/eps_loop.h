/*
 * eps_loop.h - the periodic loop of the SAT ECU (CAN protocol v2, "Timing").
 *
 * The integrator calls eps_loop_tick() once per period (timer interrupt, RTOS task, or the
 * absolute-deadline loop of port/linux). A tick: reads the clock; drains the receive queue
 * through the port (at most cfg.max_rx_per_tick rx calls; receive events such as bus errors
 * are counted per kind and the drain goes on), checking every frame and keeping
 * the first cfg.max_per_tick accepted SAT_SLIP_CMD / SAT_PARAM_WRITE / SAT_VEHICLE_DYN /
 * SAT_VEHICLE_STEER of each kind (the rest are dropped and counted in overload_drops), the
 * vehicle frames paired by their sample tag and each complete pair run through the grip
 * estimator (eps_loop_set_grip); then, the drain over, answers the kept commands and writes
 * in arrival order and then each pair with one SAT_GRIP, in the order the pairs completed;
 * updates the state
 * (INIT / NORMAL / TIMEOUT / CLOCK_FAULT) and the torque handed to the steering controller
 * (the envelope of eps_loop_steering_torque); sends SAT_STATUS when due (first tick, then every
 * 100 ms); makes at most one committed parameter set (or attached table) active, the oldest
 * waiting; measures its own execution time and deadline overruns. With an XCP slave (cfg.xcp,
 * eps/eps_xcp.h) the drain also keeps its first command frame of the tick, which is executed
 * and answered after the loop's own answers, and event channel 0 sends its DAQ frames after
 * SAT_STATUS, before the switch of the committed sets.
 *
 * Time: µs from eps_port_t.now_us, wrapping modulo 2^32; all differences are modular, so
 * any interval below 2^31 µs (35 minutes) is handled across the wrap. The clock monitor
 * (docs/protocol.md, note 18b) checks every tick's start against the previous one: a clock that
 * has not advanced over N = max(2, ceil(2 * timeout_us / period_us)) consecutive ticks, or that
 * ran backwards (a step of 2^31 µs or more), is unusable: state CLOCK_FAULT, the output ramps
 * to 0 and SAT_STATUS goes out by tick count, until N consecutive ticks have seen it advance;
 * the next accepted SAT_SLIP_CMD then returns the state to NORMAL. The timeout has a backstop
 * by tick count: more than N ticks without an accepted SAT_SLIP_CMD while the clock says the
 * timeout has not passed is a clock too slow for the ticks: CLOCK_FAULT as well.
 *
 * Deadlines: the tick's nominal releases form a grid of cfg.period_us from the first tick;
 * a tick belongs to the grid point nearest to its start. A release without a tick (the loop
 * stalled and skipped it) and a tick that ends after its release + period are overruns.
 *
 * Answering only after the drain means no answer of a tick is on the bus while that tick
 * still reads: a frame a host sends in reaction to an answer is the next tick's. So a host
 * with at most cfg.max_per_tick requests of a kind outstanding never meets the per-tick
 * limit, however late or slowly the tick runs (sat-host's sweep window: 16 = the default).
 *
 * Storage is the caller's eps_loop_t; no malloc, no OS, one instance per CAN bus. Its size
 * grows by 20 bytes per unit of EPS_MAX_PER_TICK_LIMIT (the frames kept for answering and the
 * grip answers). The grip estimator's state (sat_grip_t, sat/sat_grip.h) is the caller's
 * storage as well, given to eps_loop_set_grip(); the loop holds a pointer to it.
 */
#ifndef EPS_LOOP_H
#define EPS_LOOP_H

#include <stdbool.h>
#include <stdint.h>

#include "eps/eps_codec.h"
#include "eps/eps_e2e.h"
#include "eps/eps_params.h"
#include "eps/eps_result.h"
#include "eps/eps_port.h"
#include "sat/sat.h"
#include "sat/sat_grip.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EPS_STATUS_PERIOD_US (EPS_CYCLE_MS_STATUS * 1000u) /**< the DBC's SAT_STATUS cycle */
/** The grip estimator restarts at a complete pair more than this after the previous one (no
 *  complete pair for 3 periods of SAT_VEHICLE_DYN, 30 ms), and a waiting frame pairs only
 *  with a partner that came at most this after it (docs/protocol.md, note 21). */
#define EPS_GRIP_STALE_US (3u * EPS_CYCLE_MS_VEHICLE_DYN * 1000u)

/* defaults of eps_loop_config_default() */
#define EPS_DEFAULT_PERIOD_US 1000u
#define EPS_DEFAULT_TIMEOUT_US 20000u
#define EPS_DEFAULT_MAX_PER_TICK 16u
#define EPS_DEFAULT_MAX_RX_PER_TICK 256u
#define EPS_DEFAULT_RAMP_NM_PER_S 1000u
#define EPS_DEFAULT_TRACK_NM_PER_S 10000u     /**< 10 N·m per 1 ms tick */
#define EPS_DEFAULT_TORQUE_LIMIT_MNM 3276700u /**< the range of the bus code, ±3276.7 N·m */
#define EPS_DEFAULT_XCP_CMD_ID 0x7F0u         /**< XCP host -> ECU (docs/xcp.md) */
#define EPS_DEFAULT_XCP_RES_ID 0x7F1u         /**< XCP ECU -> host */
#define EPS_XCP_ID_MAX 0x7FFu                 /**< the XCP identifiers are 11-bit */
#define EPS_XCP_SEED_BYTES 16u    /**< the length of every seed of GET_SEED (docs/xcp.md) */
#define EPS_XCP_KEY_MAX_BYTES 32u /**< the longest key UNLOCK takes */

/**
 * The integrator's key check of XCP's seed & key (docs/xcp.md, "Protection"): true when key
 * (key_len bytes, 1..EPS_XCP_KEY_MAX_BYTES) is the key of seed (EPS_XCP_SEED_BYTES bytes, the
 * slave's last GET_SEED) for resource (one XCP resource bit: 0x01 CAL/PAG or 0x04 DAQ). ctx is
 * eps_config_t.xcp_key_ctx. Called from eps_loop_tick() (the tick of the last UNLOCK), at most
 * once per tick: it must return within the tick's budget. Compare in constant time.
 */
typedef bool (*eps_xcp_key_check_t)(void *ctx, uint8_t resource, const uint8_t *seed,
                                    const uint8_t *key, uint32_t key_len);

/**
 * The integrator's calibration gate (docs/protocol.md, result 6; docs/xcp.md, "Protection"):
 * true while calibration is allowed (e.g. the vehicle stands still), false to refuse it: then
 * SAT_PARAM_WRITE's stage and commit answer result 6 (locked), XCP's CONNECT and every
 * DOWNLOAD are refused. ctx is eps_config_t.calibration_ctx. Called from eps_loop_tick()
 * (once per SAT_PARAM_WRITE and per XCP CONNECT or DOWNLOAD): it must return at once.
 */
typedef bool (*eps_calibration_allowed_t)(void *ctx);

/* The XCP slave's state and its table load RAM (eps/eps_xcp.h); the loop holds a pointer to
 * the state only. */
struct eps_xcp;
struct eps_xcp_tables;

/*
 * The ABI settings: the compile-time settings that change the layout of a public struct, so
 * the library and every file that includes this header must see the same values. Override
 * with -D; the CMake option of the same name (empty = the default here) makes it a compile
 * definition of sat::eps that its consumers get as well (the installed package included).
 * eps_loop_init() refuses a caller compiled with other values (EPS_ERR_ABI).
 *  - EPS_MAX_PER_TICK_LIMIT, 1..32767, default 32: the largest cfg.max_per_tick; sizes the
 *    frames a tick keeps for answering (2 * EPS_MAX_PER_TICK_LIMIT * 7 bytes in eps_loop_t);
 *    a 1 Mbit/s bus delivers at most ~8 frames per ms.
 *  - EPS_XCP_MAX_DAQ (1..255, default 4), EPS_XCP_MAX_ODT (1..252, default 16) and
 *    EPS_XCP_MAX_ODT_ENTRIES (1..255, default 64): the XCP slave's static DAQ memory in
 *    eps_xcp_t (eps/eps_xcp.h), the DAQ lists, ODTs (one DAQ frame each, so also the most DAQ
 *    frames per tick) and ODT entries that ALLOC_DAQ / ALLOC_ODT / ALLOC_ODT_ENTRY allocate.
 */
#ifndef EPS_MAX_PER_TICK_LIMIT
#define EPS_MAX_PER_TICK_LIMIT 32u
#endif
#if (EPS_MAX_PER_TICK_LIMIT < 1) || (EPS_MAX_PER_TICK_LIMIT > 32767)
#error "EPS_MAX_PER_TICK_LIMIT must be 1..32767"
#endif
#ifndef EPS_XCP_MAX_DAQ
#define EPS_XCP_MAX_DAQ 4u
#endif
#ifndef EPS_XCP_MAX_ODT
#define EPS_XCP_MAX_ODT 16u
#endif
#ifndef EPS_XCP_MAX_ODT_ENTRIES
#define EPS_XCP_MAX_ODT_ENTRIES 64u
#endif
#if (EPS_XCP_MAX_DAQ < 1) || (EPS_XCP_MAX_DAQ > 255)
#error "EPS_XCP_MAX_DAQ must be 1..255"
#endif
#if (EPS_XCP_MAX_ODT < 1) || (EPS_XCP_MAX_ODT > 252)
#error "EPS_XCP_MAX_ODT must be 1..252 (the DAQ packet ids 0x00..0xFB)"
#endif
#if (EPS_XCP_MAX_ODT_ENTRIES < 1) || (EPS_XCP_MAX_ODT_ENTRIES > 255)
#error "EPS_XCP_MAX_ODT_ENTRIES must be 1..255"
#endif
/** The three XCP limits in one word, as eps_loop_init() hands them to the library: DAQ lists
 *  in bits 0..7, ODTs in bits 8..15, ODT entries in bits 16..23. */
#define EPS_ABI_XCP_LIMITS                                                                         \
    ((uint32_t)(EPS_XCP_MAX_DAQ) | ((uint32_t)(EPS_XCP_MAX_ODT) << 8) |                            \
     ((uint32_t)(EPS_XCP_MAX_ODT_ENTRIES) << 16))

/* limits checked by eps_loop_init(); a period above the SAT_STATUS period could not send
 * SAT_STATUS every 100 ms, so it is refused */
#define EPS_PERIOD_US_MIN 50u
#define EPS_PERIOD_US_MAX EPS_STATUS_PERIOD_US
#define EPS_TIMEOUT_US_MAX 60000000u
#define EPS_RAMP_NM_PER_S_MAX 10000000u /**< also the largest track_Nm_per_s */
#define EPS_TORQUE_LIMIT_MNM_MAX 3276700u

/** Loop configuration; start from eps_loop_config_default(). */
typedef struct {
    uint32_t period_us;        /**< tick period, EPS_PERIOD_US_MIN..MAX, default 1000 */
    uint32_t timeout_us;       /**< TIMEOUT after no accepted SAT_SLIP_CMD for longer than
                                    this, 1..EPS_TIMEOUT_US_MAX, default 20000 */
    uint16_t max_per_tick;     /**< accepted frames kept per tick and kind (SAT_SLIP_CMD,
                                    SAT_PARAM_WRITE, SAT_VEHICLE_DYN, SAT_VEHICLE_STEER),
                                    1..EPS_MAX_PER_TICK_LIMIT, default 16 */
    uint16_t max_rx_per_tick;  /**< port rx calls per tick (frames and events), >= 1, default
                                    256; what is beyond stays in the port's queue */
    uint32_t ramp_Nm_per_s;    /**< the most the steering torque may move while it ramps
                                    (= mN·m per ms), 1..EPS_RAMP_NM_PER_S_MAX, default 1000;
                                    an upper bound for every period (see
                                    eps_loop_steering_torque) */
    uint32_t track_Nm_per_s;   /**< the most the steering torque may move per period while it
                                    tracks valid answers, 1..EPS_RAMP_NM_PER_S_MAX, default
                                    10000 (10 N·m per 1 ms tick) */
    uint32_t torque_limit_mNm; /**< the steering torque's magnitude never exceeds this, mN·m,
                                    1..EPS_TORQUE_LIMIT_MNM_MAX, default 3276700 */
    const sat_lut_t *measured[EPS_PARAM_SLOTS]; /**< model 3 table of each slot, NULL = none */
    struct eps_xcp *xcp; /**< the XCP slave's storage (eps/eps_xcp.h), NULL (default) = no
                              XCP slave: the XCP identifiers are then ignored like any other */
    uint16_t xcp_cmd_id; /**< with xcp: its identifier host -> ECU, 0..EPS_XCP_ID_MAX, none of
                              the protocol's, default EPS_DEFAULT_XCP_CMD_ID (0x7F0) */
    uint16_t xcp_res_id; /**< with xcp: ECU -> host, as xcp_cmd_id and different from it,
                              default EPS_DEFAULT_XCP_RES_ID (0x7F1) */
    struct eps_xcp_tables *xcp_tables; /**< with xcp: the RAM of table loading (eps/eps_xcp.h),
                                            NULL (default) = no table load area */
    eps_xcp_key_check_t xcp_key_check; /**< with xcp: the key check of UNLOCK, NULL (default)
                                            = none: no XCP resource is ever unlocked */
    void *xcp_key_ctx;                 /**< handed to xcp_key_check, default NULL */
    eps_calibration_allowed_t calibration_allowed; /**< the calibration gate, NULL (default)
                                                        = calibration always allowed */
    void *calibration_ctx;      /**< handed to calibration_allowed, default NULL */
    bool background_activation; /**< false (default): a tick builds the models of an
                                     activation at its end (sat_tire_init in the tick); true:
                                     eps_loop_background() builds them outside the ticks
                                     (docs/integration.md, "Background activation") */
} eps_config_t;

/**
 * Statistics since eps_loop_init. Every field but the last two is a counter that saturates:
 * each increment is added with a check and a sum beyond UINT32_MAX leaves it at UINT32_MAX,
 * where it stays (it never wraps to 0; test_eps_loop's test_counters_never_wrap). The three
 * that SAT_STATUS carries go on the bus as uint8 copies saturated at 255. max_exec_us is a
 * maximum and bus_off a flag, not counters.
 */
typedef struct {
    uint32_t ticks;          /**< eps_loop_tick calls on an initialised loop */
    uint32_t overruns;       /**< SAT_STATUS.overruns (there saturated at 255): releases
                                  without a tick, and ticks that ended after release + period */
    uint32_t e2e_errors;     /**< SAT_STATUS.e2e_errors (there saturated at 255): E2E and
                                  DLC/RTR/FD drops */
    uint32_t overload_drops; /**< SAT_STATUS.overload_drops (there saturated at 255) */
    uint32_t lost_frames;    /**< sum of delta - 1 over accepted frames (not on the bus) */
    uint32_t rx_errors;      /**< port rx: EPS_PORT_RX_ERROR (read failed), or a value
                                  outside eps_port_rx_t */
    uint32_t bus_errors;     /**< port rx: EPS_PORT_RX_BUS_ERROR (CAN error frames) */
    uint32_t rx_overflows;   /**< port rx: EPS_PORT_RX_OVERFLOW (frames lost before us) */
    uint32_t bus_off_events; /**< port rx: EPS_PORT_RX_BUS_OFF */
    uint32_t bus_restarts;   /**< port rx: EPS_PORT_RX_BUS_RESTARTED */
    uint32_t tx_full;        /**< port tx refused: queue full */
    uint32_t tx_errors;      /**< port tx refused: other error */
    uint32_t cmds_answered;  /**< SAT_TORQUE frames handed to port.tx, refused ones included
                                  (those are also in tx_full / tx_errors) */
    uint32_t acks_answered;  /**< SAT_PARAM_ACK frames handed to port.tx, as cmds_answered */
    uint32_t status_sent;    /**< SAT_STATUS frames handed to port.tx, as cmds_answered */
    uint32_t grips_answered; /**< SAT_GRIP frames handed to port.tx, as cmds_answered */
    uint32_t grip_restarts;  /**< the grip estimator restarted (sat_grip_restart) by the loop:
                                  a pair after no complete pair for 3 periods, after an E2E
                                  drop of SAT_VEHICLE_DYN / _STEER, while the clock is
                                  unusable, or with an input out of range (note 21) */
    uint32_t switch_errors;  /**< committed sets that failed sat_tire_init at the switch */
    uint32_t activations;    /**< slots whose models a commit or a table attach rebuilt */
    uint32_t clock_faults;   /**< the clock became unusable (entries into CLOCK_FAULT) */
    uint32_t max_exec_us;    /**< not a counter: the longest tick since start, µs (the
                                  largest end - start, modulo 2^32) */
    uint32_t bus_off;        /**< not a counter: 1 from a reported bus-off to its restart */
} eps_stats_t;

/** The torque handed to the steering controller, both front wheels, mN·m. */
typedef struct {
    int32_t fl_mNm;
    int32_t fr_mNm;
} eps_steer_torque_t;

/** The values of eps_config_t a tick reads, and what init derives from them (private; the
 *  slots hold the measured tables). */
typedef struct {
    uint32_t period_us;
    uint32_t timeout_us;
    uint16_t max_per_tick;
    uint16_t max_rx_per_tick;
    int32_t torque_limit_mNm;
    uint32_t monitor_ticks;  /**< N of the clock monitor and the timeout backstop, >= 2 */
    uint32_t status_ticks;   /**< SAT_STATUS period by tick count, floor(100 ms / period) */
    uint64_t ramp_step_q16;  /**< ramp per period, 2^-16 mN·m, rounded down (>= 3276) */
    uint64_t track_step_q16; /**< tracking slew per period, 2^-16 mN·m, rounded down */
} eps_loop_cfg_t;

/* The bytes of one accepted frame a tick keeps for answering after its drain: data[1..7] of
 * the frame, the alive counter of data[1] (bits 0..3, used up by the E2E check) replaced by
 * 1 for SAT_SLIP_CMD, 0 for SAT_PARAM_WRITE. Frame i is at kept[1 + 7 i] (private). */
#define EPS_KEPT_FRAME_BYTES 7u
/* The bytes of one SAT_GRIP a tick keeps for sending after its drain: the sample tag (bits
 * 0..3) and the flags of byte 1 (bits 4..6), mu_hat (2 bytes, little-endian), grip_used (2),
 * confidence (1). Answer i is at grip_kept[6 i] (private). */
#define EPS_GRIP_KEPT_BYTES 6u

/** The loop. Treat every field as private. */
typedef struct {
    eps_loop_cfg_t cfg;
    eps_port_t port;
    struct eps_xcp *xcp; /**< cfg.xcp (NULL = none) */
    eps_params_t params;
    eps_e2e_rx_t rx_cmd;
    eps_e2e_rx_t rx_param;
    uint8_t tx_counter_torque;
    uint8_t tx_counter_status;
    uint8_t tx_counter_ack;
    uint8_t state;        /**< eps_status_state_t */
    uint8_t started;      /**< 0 before the first tick */
    uint8_t tracking;     /**< 1 = the steering torque follows the target at the slew */
    uint8_t target_valid; /**< 1 = target is a valid answer's torque since tracking last ended */
    uint8_t have_valid;   /**< 1 = a valid answer since start: valid_model, valid_set hold it */
    uint8_t valid_model;  /**< model and param_set of the last valid answer */
    uint8_t valid_set;
    uint8_t clock_bad;        /**< 1 = the clock is unusable (note 18b) */
    uint16_t n_cmd;           /**< SAT_SLIP_CMD kept in this tick */
    uint16_t n_param;         /**< SAT_PARAM_WRITE kept in this tick */
    uint32_t clock_run;       /**< consecutive ticks whose clock did not advance (clock usable) or
                                   advanced (unusable) */
    uint32_t ticks_since_cmd; /**< ticks since the one that accepted the last SAT_SLIP_CMD */
    uint32_t ticks_since_status; /**< ticks since the one that sent the last SAT_STATUS */
    uint32_t tick_start_us;
    uint32_t release_us;  /**< nominal release of the current tick */
    uint32_t last_cmd_us; /**< tick start of the last accepted SAT_SLIP_CMD */
    uint32_t next_status_us;
    uint32_t window_exec_us;  /**< longest tick since the previous SAT_STATUS */
    uint32_t ramp_rem_q16[2]; /**< per wheel (FL, FR): allowance below 1 mN·m kept for the next
                                   tick, 0..65535 */
    eps_steer_torque_t target;
    eps_steer_torque_t out;
    eps_stats_t stats;
    /** n_cmd + n_param frames, arrival order (see EPS_KEPT_FRAME_BYTES); kept[0] pads, so
     *  that frame i read as 8 bytes from kept[7 i] stays inside the array */
    uint8_t kept[1u + (2u * EPS_MAX_PER_TICK_LIMIT * EPS_KEPT_FRAME_BYTES)];
    eps_calibration_allowed_t calibration_allowed; /**< cfg.calibration_allowed (NULL: allowed) */
    void *calibration_ctx;                         /**< cfg.calibration_ctx */
    sat_grip_t *grip; /**< the estimator of eps_loop_set_grip(), NULL (at init) = none */
    eps_e2e_rx_t rx_dyn;
    eps_e2e_rx_t rx_steer;
    uint8_t tx_counter_grip;
    uint8_t grip_restart;    /**< 1 = an E2E drop of a vehicle frame since the last pair */
    uint8_t grip_paired;     /**< 1 = a complete pair since start (last_pair_us is its tick's) */
    uint8_t waiting;         /**< bit 0: half[0] holds a SAT_VEHICLE_DYN waiting for its partner,
                                  bit 1: half[1] a SAT_VEHICLE_STEER */
    uint16_t n_dyn;          /**< SAT_VEHICLE_DYN kept in this tick */
    uint16_t n_steer;        /**< SAT_VEHICLE_STEER kept in this tick */
    uint16_t n_grip;         /**< SAT_GRIP answers kept in this tick */
    uint16_t grip_mu_hat_e3; /**< the last SAT_GRIP's mu_hat, 0.001 (0 at start) */
    uint16_t grip_used_e3;   /**< its grip_used, 0.001 */
    uint8_t grip_confidence_half_pct; /**< its confidence, 0.5 % */
    uint8_t grip_flags;               /**< its byte 1 bits 4..7 shifted down: SAT_GRIP_* */
    uint8_t half[2][8];               /**< the waiting frames' data (counter bits as received) */
    uint32_t half_us[2];              /**< tick start of the tick that read each waiting frame */
    uint32_t last_pair_us;            /**< tick start of the tick of the last complete pair */
    /** n_grip answers in the order their pairs completed (see EPS_GRIP_KEPT_BYTES) */
    uint8_t grip_kept[EPS_MAX_PER_TICK_LIMIT * EPS_GRIP_KEPT_BYTES];
} eps_loop_t;

/** Fills *cfg with the defaults (1 ms, 20 ms, 16, 256, ramp 1000 N·m/s, tracking 10000 N·m/s,
 *  limit 3276700 mN·m, no measured tables, no XCP slave, XCP identifiers 0x7F0 and 0x7F1, no
 *  XCP key check, no calibration gate). */
void eps_loop_config_default(eps_config_t *cfg);

/**
 * eps_result_t eps_loop_init(eps_loop_t *l, const eps_config_t *cfg, const eps_port_t *port):
 * prepares the loop: parameter slots (0, 1 built in, measured tables attached per cfg),
 * state INIT, counters 0, and with cfg->xcp the XCP slave (eps_xcp_init: disconnected, with
 * cfg->xcp_key_check). cfg->calibration_allowed and its context are kept: the ticks ask it.
 * The port's functions (and these callbacks) are first called by the first eps_loop_tick().
 * A macro: it calls eps_loop_init_checked() with the caller's view of the ABI settings, its
 * sizeof(eps_loop_t), EPS_MAX_PER_TICK_LIMIT and EPS_ABI_XCP_LIMITS, which the library
 * compares with its own before anything else.
 * @retval EPS_OK, EPS_ERR_NULL (l, cfg, port or one of rx, tx, now_us NULL),
 *         EPS_ERR_ABI (the caller was compiled with other ABI settings than the library: its
 *         eps_loop_t is not the library's; only the bytes both agree on are zero-filled),
 *         EPS_ERR_CONFIG (a value out of range, an XCP identifier above EPS_XCP_ID_MAX, equal
 *         to the other or to one of the protocol's, cfg->xcp set in a build without the XCP
 *         slave (CMake SAT_WITH_XCP=OFF, EPS_WITH_XCP 0), or a measured table that
 *         sat_tire_init() refuses); on an error l is zero-filled and eps_loop_tick() does
 *         nothing
 */
#define eps_loop_init(l, cfg, port)                                                                \
    eps_loop_init_checked((l), (cfg), (port), (uint32_t)sizeof(eps_loop_t),                        \
                          (uint32_t)(EPS_MAX_PER_TICK_LIMIT), EPS_ABI_XCP_LIMITS)

/**
 * eps_loop_init() with the caller's ABI settings given: loop_bytes its sizeof(eps_loop_t),
 * per_tick_limit its EPS_MAX_PER_TICK_LIMIT, xcp_limits its EPS_ABI_XCP_LIMITS. Call it
 * through the macro eps_loop_init(), which passes them. When one differs from the library's:
 * EPS_ERR_ABI, with the first min(loop_bytes, the library's sizeof(eps_loop_t)) bytes of *l
 * zero-filled (l NULL: EPS_ERR_NULL). Otherwise as eps_loop_init().
 */
eps_result_t eps_loop_init_checked(eps_loop_t *l, const eps_config_t *cfg, const eps_port_t *port,
                                   uint32_t loop_bytes, uint32_t per_tick_limit,
                                   uint32_t xcp_limits);

/** One period of the loop (see the file comment). Does nothing on a loop eps_loop_init refused. */
void eps_loop_tick(eps_loop_t *l);

/**
 * With cfg.background_activation: builds the models of the set a tick has handed over for its
 * activation (sat_tire_init of a committed set or of a set with a newly attached table), so
 * that no tick runs sat_tire_init. Call it from the background loop, outside eps_loop_tick(),
 * which may preempt it (docs/integration.md, "Background activation": the two stacks, what
 * the two share). A tick hands over the slot it would have activated at its end (note 12's
 * choice and rules, one slot at a time); the first tick that starts after this call has built
 * it makes the set active before it reads a frame, so with a call between two ticks a commit
 * is active at the same tick as without background activation. Until then every answer uses the
 * old set, and further slots wait in their order.
 * @return 1 if it built a set, 0 if none was waiting (l NULL, background activation off or
 *         nothing handed over)
 */
uint32_t eps_loop_background(eps_loop_t *l);

/** Current state (EPS_STATUS_STATE_INIT / NORMAL / TIMEOUT / CLOCK_FAULT). */
eps_status_state_t eps_loop_state(const eps_loop_t *l);

/**
 * The torque handed to the steering controller after the last tick, mN·m per wheel (the
 * library's torque_mNm; the bus carries the same torque in 0.1 N·m).
 *
 * The envelope (docs/protocol.md, "The steering torque envelope" and note 18), in every state:
 *  - |output| <= cfg.torque_limit_mNm: the target is a valid answer's torque clamped to it
 *    (0 after a degraded answer and in INIT, TIMEOUT, CLOCK_FAULT);
 *  - tracking (it has reached the torque of a valid answer): each tick moves it toward the
 *    target by at most one period's tracking travel, track_Nm_per_s * period_us / 1000 mN·m
 *    (nothing in a tick that earns no grid period);
 *  - tracking ends with a degraded answer, outside NORMAL, with a valid answer whose model or
 *    param_set differs from the previous valid answer's, and when the slot of the last valid
 *    answer is activated (a commit or table attach rebuilt its models): the output then ramps
 *    to the next valid answer and tracks again once it has reached it;
 *  - outside tracking it ramps: each tick earns k * ramp_Nm_per_s * period_us / 1000 mN·m per
 *    wheel, k = min(periods, 2) (periods = grid periods elapsed since the previous tick) or 1
 *    while the clock is unusable (by tick count).
 * Travel is counted in 2^-16 mN·m, the per-period steps rounded down once at init, so no
 * configured rate is ever exceeded: the output moves in whole mN·m and keeps the unspent
 * fraction for the next tick (dropped when the target is reached and when tracking begins or
 * ends). Per tick the ramp moves it at most ceil(2 * ramp * period_us / 1000) mN·m (with one
 * period elapsed ceil(ramp * period_us / 1000)), tracking at most
 * ceil(track * period_us / 1000).
 */
eps_steer_torque_t eps_loop_steering_torque(const eps_loop_t *l);

/** Counters since start. */
const eps_stats_t *eps_loop_stats(const eps_loop_t *l);

/**
 * Gives the loop its grip estimator (docs/grip.md; SAT_GRIP, docs/protocol.md note 21): *grip,
 * the caller's storage, which must outlive its use by the loop, is started by
 * sat_grip_init(grip, tire, cfg) and estimates from the next complete pair of SAT_VEHICLE_DYN
 * and SAT_VEHICLE_STEER on (that pair only seeds it: its SAT_GRIP says no_estimate). Without
 * an estimator (after eps_loop_init(), after grip NULL or a refused call) the loop still pairs
 * the frames and answers every pair with one SAT_GRIP, no_estimate 1, confidence 0 and the
 * mu_hat and grip_used of the last SAT_GRIP (0 before the first). Call it between two ticks,
 * never while eps_loop_tick() runs; the loop does not copy tire or cfg (sat_grip_init does).
 * @param tire  the tire's parameter set in the units of sat_params_t; R_N must not be 0
 * @param cfg   the vehicle and the estimator's settings (sat_grip_config_t's ranges)
 * @retval EPS_OK          grip attached (or grip NULL: none from now on; tire, cfg ignored)
 * @retval EPS_ERR_NULL    l NULL, or grip given with tire or cfg NULL: no estimator
 * @retval EPS_ERR_CONFIG  sat_grip_init() refused tire or cfg (R_N 0: SAT_ERR_NOT_AVAILABLE,
 *                         a set that fails sat_params_validate(), a field of cfg out of its
 *                         range): no estimator (*grip zero-filled by sat_grip_init)
 */
eps_result_t eps_loop_set_grip(eps_loop_t *l, sat_grip_t *grip, const sat_params_t *tire,
                               const sat_grip_config_t *cfg);

#ifdef __cplusplus
}
#endif

#endif /* EPS_LOOP_H */
