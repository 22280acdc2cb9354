/*
 * eps_params.h - the 16 tire parameter slots of CAN protocol v1 and the SAT_PARAM_WRITE
 * operations on them (stage, read, commit, discard).
 *
 * Each slot has an active set (what SAT_SLIP_CMD uses, with its models derived by
 * sat_tire_init()), a staging copy, and a committed-but-not-yet-active copy: a commit that
 * passes sat_params_validate() is acknowledged at once and waits for its activation by
 * eps_params_switch(), which the loop calls at the end of a tick, so every answer of one tick
 * uses the sets as they were when the tick started. A switch activates one waiting slot, the
 * one whose commit or table attach came first, and none after two or more commits (their
 * validation was that tick's work; docs/protocol.md, note 12), so that a tick builds the
 * models of one slot at most and never in a tick that validated several sets. Slots 0 and 1 start
 * as sat_builtin_params[], 2..15 empty (all 0).
 *
 * Background activation (eps_params_set_background): the switch then only hands the oldest
 * waiting slot's set to eps_params_background(), which builds its models into a spare
 * sat_tire_t outside the ticks, and eps_params_collect(), at the start of the next tick after
 * that build, puts them in the slot (a copy) and makes the set active. No tick then runs
 * sat_tire_init(). The tick side (switch, collect, write, attach) and the background side
 * hand over through build_posted (the tick's), build_done and build_ok (the background's),
 * each written by one side only (volatile): the tick
 * writes build_set, build_table and build_slot before it posts, and touches neither them nor
 * spare until eps_params_background() has written build_done; eps_params_background() writes
 * only spare, build_ok and (last) build_done. On one core whose tick preempts the background
 * loop (an interrupt, a higher-priority task) that is all the synchronisation needed; with the
 * two on different cores the integrator adds the memory barriers of that machine.
 */
#ifndef EPS_PARAMS_H
#define EPS_PARAMS_H

#include <stdbool.h>
#include <stdint.h>

#include "eps/eps_codec.h"
#include "eps/eps_result.h"
#include "sat/sat.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EPS_PARAM_SLOTS 16u

/**
 * A parameter set in 24 bytes, for the two copies of a slot that no model reads (staging and
 * next): every field of sat_params_t at its own bits of three 64-bit words, as wide as its
 * range needs (eps_params.c). Private.
 */
typedef struct {
    uint64_t w[3];
} eps_params_packed_t;

/** One slot. Treat as private; read through the functions below. */
typedef struct {
    sat_tire_t tire;             /**< models of active; zero-filled while empty */
    eps_params_packed_t staging; /**< starts as, and is reset to, the latest committed values */
    eps_params_packed_t next;    /**< committed, active from the next eps_params_switch() */
    sat_params_t active;         /**< all 0 while empty */
    const sat_lut_t *measured;   /**< model 3's table for this slot (NULL = none), for every
                                      set ever committed here */
} eps_param_slot_t;

typedef struct {
    eps_param_slot_t slot[EPS_PARAM_SLOTS];
    sat_tire_t spare;               /**< background activation: the models being built */
    sat_params_t build_set;         /**< background activation: the set being built */
    const sat_lut_t *build_table;   /**< background activation: its model 3 table */
    volatile uint32_t build_posted; /**< tick side: sets handed to the background, modulo 2^32 */
    volatile uint32_t build_done;   /**< background side: sets built (build_posted when idle) */
    volatile uint8_t build_ok;      /**< background side: 1 = spare holds build_set's models */
    void (*volatile barrier)(void); /**< a compiler barrier of the hand-over: a call the
                                         compiler cannot see through (eps_params_init) */
    uint8_t build_slot;             /**< the slot being built, EPS_PARAM_SLOTS = none */
    uint8_t background;             /**< 1 = background activation */
    uint32_t valid;                 /**< bit i set: slot i has an active set (clear = empty slot) */
    uint32_t pending; /**< bit i set: slot i's next waits for its activation (0: none) */
    uint32_t rebuild; /**< bit i set: slot i's table changed since its models were built */
    uint8_t queue[EPS_PARAM_SLOTS]; /**< the waiting slots, oldest first from queue[head] */
    uint8_t head;                   /**< 0..15 */
    uint8_t n_waiting;              /**< the bits set in pending, 0..16 */
    uint8_t commits; /**< commits answered since the last eps_params_switch(), saturating */
} eps_params_t;

/**
 * Slots 0 and 1 from sat_builtin_params[], 2..15 empty; measured[i] (may be NULL as a whole
 * or per slot) is attached to slot i as its model 3 table, for the built-in set and for every
 * set committed there later.
 * @retval EPS_OK          every table given was accepted
 * @retval EPS_ERR_CONFIG  sat_tire_init() refused one of the tables (that slot then has none;
 *                         the other slots are set up all the same)
 */
eps_result_t eps_params_init(eps_params_t *ps, const sat_lut_t *const measured[EPS_PARAM_SLOTS]);

/**
 * Executes one SAT_PARAM_WRITE and fills the answer (every field but crc and counter).
 * write_allowed is the calibration gate's answer (eps_config_t.calibration_allowed; true
 * without a gate): false refuses stage and commit. Results, in the protocol's precedence:
 * op > 3: EPS_PARAM_ACK_RESULT_UNKNOWN_OP; stage/read with param_id outside 1..10:
 * EPS_PARAM_ACK_RESULT_UNKNOWN_PARAM_ID; stage/commit while !write_allowed:
 * EPS_PARAM_ACK_RESULT_LOCKED (nothing staged or committed, staging unchanged); stage:
 * EPS_PARAM_ACK_RESULT_OUT_OF_RANGE (sat_param_check fails; staging unchanged) else
 * EPS_PARAM_ACK_RESULT_OK; read: EPS_PARAM_ACK_RESULT_SET_EMPTY (value 0) else
 * EPS_PARAM_ACK_RESULT_OK with the active value; commit: EPS_PARAM_ACK_RESULT_SET_INCONSISTENT
 * (sat_params_validate fails) else EPS_PARAM_ACK_RESULT_OK, staging reset either way; discard:
 * EPS_PARAM_ACK_RESULT_OK, staging reset (read and discard whatever write_allowed says). The
 * value is echoed as received except for a read (the active value, 0 when the result is not
 * OK).
 */
void eps_params_write(eps_params_t *ps, const eps_param_write_t *w, bool write_allowed,
                      eps_param_ack_t *ack);

/**
 * Activates the waiting slot whose commit or attach came first, if any (between two ticks),
 * unless eps_params_write() answered two or more commits (op 2, passed or refused) since the
 * previous switch: then every slot waits for the next switch. The activated slot's latest
 * committed set becomes active; its models are rebuilt (sat_tire_init) unless that set equals
 * the active one and its table is unchanged, and then nothing changes. Call it once per tick,
 * at its end, whether or not a slot waits (it resets the count of commits).
 * @param rebuilt  may be NULL; else set to the index of the slot whose models were rebuilt,
 *                 or EPS_PARAM_SLOTS when none was (nothing waiting, an equal set, a failure)
 * @return 1 if sat_tire_init() failed (the slot keeps its previous active set and table;
 *         cannot happen for a set that passed sat_params_validate() and a table that passed
 *         sat_measured_init(), counted all the same), else 0
 */
uint32_t eps_params_switch(eps_params_t *ps, uint32_t *rebuilt);

/**
 * Turns background activation on (true) or off. Call it between eps_params_init() and the
 * first switch (eps_loop_init does, from eps_config_t.background_activation). With it on,
 * eps_params_switch() builds no models: it hands the slot it would activate (the same choice,
 * the same rules) to eps_params_background() and returns 0 with *rebuilt = EPS_PARAM_SLOTS
 * (an equal set still activates nothing), and only one slot is handed over at a time: the
 * others wait in their order until eps_params_collect() has taken that one.
 */
void eps_params_set_background(eps_params_t *ps, bool on);

/**
 * The background side of background activation: builds the models of the set the last switch
 * handed over (sat_tire_init into ps->spare), if one waits for that. Call it from the
 * integrator's background loop (never from inside a tick; it may be preempted by one), as
 * often as convenient: a commit is active from the start of the first tick after the call that
 * built it. Its stack is sat_tire_init's (docs/integration.md).
 * @return 1 if it built a set (or found it refused), 0 if none was waiting (background
 *         activation off included)
 */
uint32_t eps_params_background(eps_params_t *ps);

/**
 * The tick side's end of background activation, at the start of a tick: when the background has
 * built the handed-over set, copies its models into the slot and makes the set active (the
 * slot's waiting ends unless it was committed or given a table again meanwhile: then it waits
 * once more, in the queue's order). Does nothing with background activation off, or while the
 * build has not finished.
 * @param rebuilt  may be NULL; else the index of the slot whose models changed, or
 *                 EPS_PARAM_SLOTS when none did
 * @return 1 if sat_tire_init() refused the set (as eps_params_switch(): the slot keeps its
 *         previous set; cannot happen for a validated set), else 0
 */
uint32_t eps_params_collect(eps_params_t *ps, uint32_t *rebuilt);

/** true while slot index (0..15) has a commit or attach waiting for its activation. */
bool eps_params_waiting(const eps_params_t *ps, uint32_t index);

/**
 * Makes table (NULL: none) slot index's model 3 table, for its active set and every set
 * committed there later, from the slot's activation by eps_params_switch() on (an occupied
 * slot waits for it like a commit; the table it already has: nothing to do): the slot's
 * models keep the old table until then, so every answer until the activation uses it (and the
 * old table must stay unchanged until then: eps_params_waiting() says when it is over). table
 * is not copied: it must stay unchanged while a slot holds it.
 * @retval EPS_OK          attached (its models from the switch)
 * @retval EPS_ERR_CONFIG  index >= 16, or sat_measured_init() refuses table (nothing changed)
 */
eps_result_t eps_params_attach(eps_params_t *ps, uint32_t index, const sat_lut_t *table);

/**
 * Slot index's model 3 table as of the next switch (an attach waiting for it included), NULL
 * if it has none or index >= 16.
 */
const sat_lut_t *eps_params_table(const eps_params_t *ps, uint32_t index);

/** The models of the active set of slot index, or NULL if index >= 16 or the slot is empty. */
const sat_tire_t *eps_params_tire(const eps_params_t *ps, uint32_t index);

/** The active set of slot index, or NULL if index >= 16 or the slot is empty. */
const sat_params_t *eps_params_active(const eps_params_t *ps, uint32_t index);

/**
 * Writes the staging copy of slot index into *out, in the units of sat_params_t: the latest
 * committed set with every value staged since (what a commit now would validate); all 0 if
 * index >= 16. Every value is within its parameter's range (0 in an empty slot).
 */
void eps_params_staged(const eps_params_t *ps, uint32_t index, sat_params_t *out);

#ifdef __cplusplus
}
#endif

#endif /* EPS_PARAMS_H */
