/*
 * eps_xcp_table.h - the table load area of the XCP slave (private to eps_xcp_mem.c): the bytes
 * a master writes, their decoding into a measured table and its attachment to a parameter slot
 * as the slot's model 3 table (docs/xcp.md, "Loading a table").
 */
#ifndef EPS_XCP_TABLE_H
#define EPS_XCP_TABLE_H

#include <stdbool.h>
#include <stdint.h>

#include "eps/eps_params.h"
#include "eps/eps_xcp.h"

/** n bytes from offset off of the table load area (off + n <= EPS_XCP_TABLE_LOAD_SIZE). */
void eps_xcp_table_read(const eps_xcp_tables_t *t, uint32_t off, uint32_t n, uint8_t *dst);

/**
 * Writes n bytes at offset off of the table load area (off + n <= EPS_XCP_TABLE_LOAD_SIZE);
 * false, nothing written, when one of them is a reserved byte of the header.
 */
bool eps_xcp_table_write(eps_xcp_tables_t *t, uint32_t off, uint32_t n, const uint8_t *data);

/**
 * Decodes the area into the bank no slot evaluates and attaches it to slot (0..15) as its
 * model 3 table from the next eps_params_switch() (eps_params_attach). Returns a
 * SAT_PARAM_ACK result: EPS_PARAM_ACK_RESULT_OK; _OUT_OF_RANGE when another slot holds the
 * loaded table (unload it first) or the slot holding it still waits for the activation of its
 * previous load (eps_params_waiting: try again after a tick); _SET_INCONSISTENT when n is
 * outside 2..the area's points, n_buckets above its bucket entries, or sat_measured_init() refuses
 * the table. A refusal changes nothing.
 */
uint8_t eps_xcp_table_load(eps_xcp_tables_t *t, eps_params_t *ps, uint32_t slot);

/**
 * Gives slot back the table it had before the load (from the next switch), if it holds the
 * loaded one; else nothing to do. Returns EPS_PARAM_ACK_RESULT_OK.
 */
uint8_t eps_xcp_table_unload(eps_xcp_tables_t *t, eps_params_t *ps, uint32_t slot);

/** true when slot holds the loaded table (t may be NULL: false). */
bool eps_xcp_table_holds(const eps_xcp_tables_t *t, uint32_t slot);

#endif /* EPS_XCP_TABLE_H */
