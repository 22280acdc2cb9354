/*
 * eps_xcp.h - the XCP slave of the firmware core: ASAM MCD-1 XCP 1.x on CAN (docs/xcp.md).
 *
 * Calibration of the 16 parameter slots through the validation and commit of SAT_PARAM_WRITE
 * (eps_params.c), and measurement by DAQ on one event channel every 10 ms. The command set is
 * the one of docs/xcp.md; every other command is answered ERR_CMD_UNKNOWN, and nothing but
 * CONNECT is answered before CONNECT.
 *
 * Addresses are virtual (eps/eps_xcp_layout.h, generated from the parameter table
 * host_tools/sat_tools/data/sat_params.toml): an address names a datum of the map, never a
 * memory location of the ECU, so nothing outside the map can be read or written. Extension 0,
 * byte granularity, Intel byte order, MAX_CTO = MAX_DTO = 8, no block modes.
 *
 * Protection (docs/xcp.md, "Protection"): after CONNECT the resources CAL/PAG and DAQ are
 * locked; GET_SEED (16 bytes from the port's random source, new for every request) and UNLOCK
 * (the key checked by eps_config_t.xcp_key_check) unlock one at a time, and a wrong key ends
 * the session. The calibration gate (eps_config_t.calibration_allowed) refuses CONNECT and
 * every DOWNLOAD while it says no.
 * The map's descriptor eps_xcp_map (generated, const) holds the regions the slave checks every
 * access against, so every image that links the slave carries it: `sat-gen a2l` reads the A2L
 * file's addresses and DAQ limits from the ELF image (docs/xcp.md, "The A2L").
 *
 * Use: the caller owns one eps_xcp_t per loop (static storage, 572 B on Cortex-M) and hands it to
 * eps_loop_init() in eps_config_t.xcp with the two identifiers (default 0x7F0 host -> ECU,
 * 0x7F1 ECU -> host, 11 bits). With cfg.xcp NULL the loop has no XCP slave and ignores those
 * identifiers like any other. eps_loop_t does not hold the XCP state, only a pointer to it.
 *
 * The loop calls the four functions marked "loop:" from eps_loop_tick(), and the tick's bounds
 * hold for them: per tick at most one command is executed (the first command frame read;
 * further ones of the same tick are dropped and counted, a master waits for each answer), it
 * is answered with one frame after the loop's own answers, and at most EPS_XCP_MAX_ODT DAQ
 * frames go out, in the ticks of event channel 0 only. A calibration write stages, a commit
 * validates at once and its set becomes active at the end of the tick, as SAT_PARAM_WRITE's.
 * With the optional table RAM (eps_config_t.xcp_tables) a master writes a measured table into
 * the table load area and a slot's command byte loads it as the slot's model 3 table: checked
 * at once, active at the end of the tick, one slot at a time (docs/xcp.md, "Loading a table").
 */
#ifndef EPS_XCP_H
#define EPS_XCP_H

#include <stdbool.h>
#include <stdint.h>

#include "eps/eps_loop.h"
#include "eps/eps_port.h"
#include "eps/eps_xcp_layout.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The static DAQ memory's limits EPS_XCP_MAX_DAQ, EPS_XCP_MAX_ODT and EPS_XCP_MAX_ODT_ENTRIES
 * (the sizes of eps_xcp_t's lists) are ABI settings: eps/eps_loop.h. */

/** The largest block of BUILD_CHECKSUM, bytes (a larger one: ERR_OUT_OF_RANGE with this
 *  value in bytes 4..7 of the answer). Override with -D, a multiple of 4, 4..512. */
#ifndef EPS_XCP_CHECKSUM_MAX_BYTES
#define EPS_XCP_CHECKSUM_MAX_BYTES 256u
#endif
#if (EPS_XCP_CHECKSUM_MAX_BYTES < 4) || (EPS_XCP_CHECKSUM_MAX_BYTES > 512) ||                      \
    ((EPS_XCP_CHECKSUM_MAX_BYTES % 4) != 0)
#error "EPS_XCP_CHECKSUM_MAX_BYTES must be a multiple of 4, 4..512"
#endif

#define EPS_XCP_MAX_CTO 8u /**< bytes of a command or answer: one classic CAN frame */
#define EPS_XCP_MAX_DTO 8u /**< bytes of a DAQ frame */

/* Packet identifiers of the answers (byte 0) */
#define EPS_XCP_PID_RES 0xFFu /**< positive response */
#define EPS_XCP_PID_ERR 0xFEu /**< negative response: byte 1 is the error code */

/* The commands the slave executes (byte 0 of a command frame) */
#define EPS_XCP_CMD_CONNECT 0xFFu
#define EPS_XCP_CMD_DISCONNECT 0xFEu
#define EPS_XCP_CMD_GET_STATUS 0xFDu
#define EPS_XCP_CMD_SYNCH 0xFCu
#define EPS_XCP_CMD_GET_COMM_MODE_INFO 0xFBu
#define EPS_XCP_CMD_GET_ID 0xFAu
#define EPS_XCP_CMD_GET_SEED 0xF8u
#define EPS_XCP_CMD_UNLOCK 0xF7u
#define EPS_XCP_CMD_SET_MTA 0xF6u
#define EPS_XCP_CMD_UPLOAD 0xF5u
#define EPS_XCP_CMD_SHORT_UPLOAD 0xF4u
#define EPS_XCP_CMD_BUILD_CHECKSUM 0xF3u
#define EPS_XCP_CMD_DOWNLOAD 0xF0u
#define EPS_XCP_CMD_SET_CAL_PAGE 0xEBu
#define EPS_XCP_CMD_GET_CAL_PAGE 0xEAu
#define EPS_XCP_CMD_SET_DAQ_PTR 0xE2u
#define EPS_XCP_CMD_WRITE_DAQ 0xE1u
#define EPS_XCP_CMD_SET_DAQ_LIST_MODE 0xE0u
#define EPS_XCP_CMD_START_STOP_DAQ_LIST 0xDEu
#define EPS_XCP_CMD_START_STOP_SYNCH 0xDDu
#define EPS_XCP_CMD_GET_DAQ_PROCESSOR_INFO 0xDAu
#define EPS_XCP_CMD_GET_DAQ_RESOLUTION_INFO 0xD9u
#define EPS_XCP_CMD_GET_DAQ_EVENT_INFO 0xD7u
#define EPS_XCP_CMD_FREE_DAQ 0xD6u
#define EPS_XCP_CMD_ALLOC_DAQ 0xD5u
#define EPS_XCP_CMD_ALLOC_ODT 0xD4u
#define EPS_XCP_CMD_ALLOC_ODT_ENTRY 0xD3u

/* The error codes the slave sends (byte 1 of a negative response), as the standard defines
 * them; docs/xcp.md says which command sends which and when */
#define EPS_XCP_ERR_CMD_SYNCH 0x00u       /**< the answer to SYNCH */
#define EPS_XCP_ERR_DAQ_ACTIVE 0x11u      /**< a DAQ list's configuration while it runs */
#define EPS_XCP_ERR_CMD_UNKNOWN 0x20u     /**< a command this slave does not implement */
#define EPS_XCP_ERR_CMD_SYNTAX 0x21u      /**< the frame is shorter than its command */
#define EPS_XCP_ERR_OUT_OF_RANGE 0x22u    /**< a parameter out of range; refused by the rules */
#define EPS_XCP_ERR_WRITE_PROTECTED 0x23u /**< a write to a read-only byte of the map */
#define EPS_XCP_ERR_ACCESS_DENIED 0x24u   /**< a range that is not inside one region */
#define EPS_XCP_ERR_ACCESS_LOCKED                                                                  \
    0x25u                                   /**< a protected resource before its UNLOCK; a         \
                                                 wrong key */
#define EPS_XCP_ERR_PAGE_NOT_VALID 0x26u    /**< a page other than 0 and 1 */
#define EPS_XCP_ERR_MODE_NOT_VALID 0x27u    /**< a mode this slave does not support */
#define EPS_XCP_ERR_SEGMENT_NOT_VALID 0x28u /**< a segment other than 0 */
#define EPS_XCP_ERR_SEQUENCE 0x29u          /**< a DAQ command out of its order */
#define EPS_XCP_ERR_DAQ_CONFIG 0x2Au        /**< a DAQ list or ODT that is not complete */
#define EPS_XCP_ERR_MEMORY_OVERFLOW 0x30u   /**< more lists, ODTs or entries than there are */
#define EPS_XCP_ERR_GENERIC                                                                        \
    0x31u /**< GET_SEED without a random source or key                                             \
               check, or the source failed */
#define EPS_XCP_ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE 0x33u /**< the calibration gate says no */

/* The resources (CONNECT's RESOURCE, GET_SEED's and GET_STATUS's protection bits) */
#define EPS_XCP_RESOURCE_CAL_PAG 0x01u /**< calibration and paging */
#define EPS_XCP_RESOURCE_DAQ 0x04u     /**< data acquisition */

/** BUILD_CHECKSUM's type: XCP_ADD_44, the sum of the block's 32-bit words (Intel) mod 2^32 */
#define EPS_XCP_CHECKSUM_ADD_44 0x06u

/** Counters since eps_loop_init; each saturates at UINT32_MAX as eps_stats_t's do. */
typedef struct {
    uint32_t cmds;       /**< commands executed, each answered with one frame */
    uint32_t ignored;    /**< commands read while not connected, other than CONNECT: no answer */
    uint32_t errors;     /**< negative responses handed to the port (SYNCH's included) */
    uint32_t rx_dropped; /**< frames on the command identifier dropped unread: remote, CAN FD,
                              DLC 0 or 9..15, or one more command in a tick that has one */
    uint32_t daq_frames; /**< DAQ frames handed to the port, refused ones included */
    uint32_t tx_refused; /**< frames (answers, DAQ) the port refused; never retried */
} eps_xcp_stats_t;

/** One DAQ list (private). */
typedef struct {
    uint8_t first_odt; /**< index of its first ODT in eps_xcp_t.odt: its first packet id */
    uint8_t odt_count; /**< 0 until ALLOC_ODT */
    uint8_t flags;     /**< EPS_XCP_LIST_* of eps_xcp_daq.c */
    uint8_t prescaler; /**< 1..255: sent every prescaler-th event */
    uint8_t priority;  /**< as set, not used (one event channel) */
    uint8_t events;    /**< events since its last transmission, < prescaler */
} eps_xcp_daq_list_t;

/** One ODT: one DAQ frame (private). */
typedef struct {
    uint8_t first_entry;               /**< index of its first entry in eps_xcp_t.entry */
    uint8_t entry_count;               /**< 0 until ALLOC_ODT_ENTRY */
    uint8_t bytes;                     /**< the data bytes of its written entries, 0..7 */
    uint8_t src[EPS_XCP_MAX_DTO - 1u]; /**< per data byte its offset in the measurement area:
                                            the entries laid end to end (WRITE_DAQ) */
} eps_xcp_odt_t;

/** One ODT entry: bytes of the measurement area (private). */
typedef struct {
    uint8_t offset; /**< from EPS_XCP_MEAS_BASE */
    uint8_t size;   /**< 1..7 bytes; 0 until WRITE_DAQ */
} eps_xcp_odt_entry_t;

/** One decoded table of the table load area (private): a measured sat_lut_t on its arrays. */
typedef struct {
    sat_lut_t lut;
    uint32_t x[EPS_XCP_TABLE_LOAD_POINTS];
    int32_t y[EPS_XCP_TABLE_LOAD_POINTS];
    int32_t slope[EPS_XCP_TABLE_LOAD_POINTS];
    uint8_t bucket[EPS_XCP_TABLE_LOAD_BUCKETS];
} eps_xcp_table_bank_t;

/** eps_xcp_tables_t.slot when no slot holds a loaded table */
#define EPS_XCP_NO_SLOT 0xFFu

/**
 * The RAM of table loading (docs/xcp.md, "Loading a table"), the caller's like eps_xcp_t and
 * optional (eps_config_t.xcp_tables, NULL = no table load area): the area as the master
 * writes it, and two decoded tables, so that a slot keeps evaluating the one it holds while
 * the next is decoded and checked. Treat every field as private.
 */
typedef struct eps_xcp_tables {
    uint8_t area[EPS_XCP_TABLE_LOAD_SIZE]; /**< the table load area (header, arrays) */
    eps_xcp_table_bank_t bank[2];
    const sat_lut_t *own; /**< the slot's table before the load (what an unload restores) */
    uint8_t slot;         /**< the slot whose model 3 is bank[bank_used], or EPS_XCP_NO_SLOT */
    uint8_t bank_used;    /**< 0 or 1 */
} eps_xcp_tables_t;

/** The slave. Treat every field as private; zero-filled = not initialised. */
typedef struct eps_xcp {
    uint16_t cmd_id;   /**< host -> ECU (CMD), 11 bits */
    uint16_t res_id;   /**< ECU -> host (RES, ERR, DAQ), 11 bits */
    uint8_t connected; /**< 1 between CONNECT and DISCONNECT */
    uint8_t xcp_page;  /**< the page of segment 0 XCP reads: 0 working (RAM), 1 reference */
    uint8_t have_cmd;  /**< 1: cmd holds this tick's command */
    uint8_t cmd_len;   /**< its DLC, 1..8 */
    uint8_t cmd[EPS_XCP_MAX_CTO];
    uint32_t mta;       /**< memory transfer address: checked at each access, not when set */
    uint8_t daq_state;  /**< the allocation sequence (eps_xcp_daq.c) */
    uint8_t daq_count;  /**< DAQ lists allocated */
    uint8_t odt_used;   /**< ODTs allocated */
    uint8_t entry_used; /**< ODT entries allocated */
    uint8_t ptr_valid;  /**< 1 after SET_DAQ_PTR, until the ODT's last entry is written */
    uint8_t ptr_daq;
    uint8_t ptr_odt;
    uint8_t ptr_entry;
    uint8_t event_started;               /**< 0 before the first tick */
    uint32_t next_event_us;              /**< due time of event channel 0 */
    uint8_t cal_result[EPS_PARAM_SLOTS]; /**< per slot: the SAT_PARAM_ACK result of its last
                                              XCP stage, commit or discard */
    eps_xcp_daq_list_t list[EPS_XCP_MAX_DAQ];
    eps_xcp_odt_t odt[EPS_XCP_MAX_ODT];
    eps_xcp_odt_entry_t entry[EPS_XCP_MAX_ODT_ENTRIES];
    eps_xcp_stats_t stats;
    uint8_t meas[EPS_XCP_MEAS_SIZE]; /**< the measurement area's image (an event, a read) */
    eps_xcp_tables_t *tables;        /**< the table load RAM, NULL = none */
    eps_xcp_key_check_t key_check;   /**< eps_config_t.xcp_key_check, NULL = none */
    void *key_ctx;                   /**< eps_config_t.xcp_key_ctx */
    uint8_t locked;                  /**< EPS_XCP_RESOURCE_* still protected in the session */
    uint8_t seed_state;              /**< the GET_SEED / UNLOCK sequence (eps_xcp.c) */
    uint8_t seed_resource;           /**< the resource of the seed */
    uint8_t seed_sent;               /**< the seed's bytes answered so far */
    uint8_t key_len;                 /**< the key's length, from the first UNLOCK */
    uint8_t key_got;                 /**< the key's bytes received so far */
    uint8_t seed[EPS_XCP_SEED_BYTES];
    uint8_t key[EPS_XCP_KEY_MAX_BYTES];
} eps_xcp_t;

/** The slave's counters (x as eps_loop_init() set it up). */
const eps_xcp_stats_t *eps_xcp_stats(const eps_xcp_t *x);

/** true while a master is connected (between CONNECT and DISCONNECT). */
bool eps_xcp_is_connected(const eps_xcp_t *x);

/**
 * loop: zero-fills *x and sets its identifiers (eps_loop_init() has checked them: 11 bits,
 * distinct, none of the protocol's). Disconnected, no DAQ list, page 0 for XCP. tables (may
 * be NULL: no table load area) is zero-filled too: the area reads 0, no slot holds a loaded
 * table. key_check (NULL: none, nothing is ever unlocked) and key_ctx: UNLOCK's key check.
 */
void eps_xcp_init(eps_xcp_t *x, uint16_t cmd_id, uint16_t res_id, eps_xcp_tables_t *tables,
                  eps_xcp_key_check_t key_check, void *key_ctx);

/**
 * loop: one frame with the command identifier (standard, 11-bit) from the tick's drain. Keeps
 * the first well-formed one of the tick (DLC 1..8, not remote, not CAN FD) for
 * eps_xcp_answer(); drops and counts the others (stats.rx_dropped).
 */
void eps_xcp_receive(eps_xcp_t *x, const eps_can_frame_t *f);

/**
 * loop: executes the command kept in this tick, if any, and sends its one answer (positive or
 * negative response, DLC 8, padded with 0x00) through l's port; a write to the calibration
 * area goes through eps_params_write() on l's slots (a passed commit becomes active at the
 * end of this tick). Without a connection only CONNECT is executed; the rest is ignored.
 * GET_SEED calls l's port.random, the last UNLOCK of a key the key check, CONNECT and
 * DOWNLOAD the calibration gate (l's cfg.calibration_allowed).
 */
void eps_xcp_answer(eps_xcp_t *x, eps_loop_t *l);

/**
 * loop: event channel 0, on a grid of EPS_XCP_EVENT_PERIOD_MS from the first tick (the first
 * tick at or after each due time; after a stall of more than one period the grid restarts at
 * that tick), start_us being the tick's start. In an event tick every running DAQ list whose
 * prescaler is due sends one DAQ frame per ODT (byte 0 its absolute ODT number, then its
 * entries' bytes, padded with 0x00 to DLC 8), all sampled from one image of the measurement
 * area taken after the tick's answers, timeout and steering update: at most EPS_XCP_MAX_ODT
 * frames per tick.
 */
void eps_xcp_event(eps_xcp_t *x, const eps_loop_t *l, uint32_t start_us);

/**
 * The image of the measurement area (eps/eps_xcp_layout.h): every field little-endian at its
 * offset, from l and x. Generated (firmware/src/generated/eps_xcp_layout.c, `sat-gen xcp`).
 */
void eps_xcp_layout_meas(const eps_loop_t *l, const eps_xcp_t *x, uint8_t img[EPS_XCP_MEAS_SIZE]);

/**
 * Writes every parameter of p, little-endian int32 at its offset EPS_XCP_CAL_<name>, into the
 * slot image img (the other bytes are left as they are). Generated as eps_xcp_layout_meas.
 */
void eps_xcp_layout_slot(const sat_params_t *p, uint8_t img[EPS_XCP_SLOT_STRIDE]);

#ifdef __cplusplus
}
#endif

#endif /* EPS_XCP_H */
