/*
 * eps_xcp_int.h - what the three files of the XCP slave share, private to firmware/src: the
 * session and the command dispatch (eps_xcp.c), the access to the virtual address map
 * (eps_xcp_mem.c) and DAQ (eps_xcp_daq.c). docs/xcp.md describes the slave; eps/eps_xcp.h
 * is its interface.
 */
#ifndef EPS_XCP_INT_H
#define EPS_XCP_INT_H

#include <stdbool.h>
#include <stdint.h>

#include "eps/eps_loop.h"
#include "eps/eps_port.h"
#include "eps/eps_xcp.h"
/* the command table (generated from the [[xcp.command]] rows of the parameter table): the
 * commands' codes, shortest frames, resources and handlers, eps_xcp_cmd_<command> of the
 * three files */
#include "generated/eps_xcp_commands.h"

/* A handler's result when it succeeded (0x00 is ERR_CMD_SYNCH, so not 0) */
#define XCP_NO_ERROR 0xFFu

/* --- eps_xcp.c: Intel byte order, the answer frame, the calibration gate ------------------ */

/* The WORD and DWORD at p, Intel byte order (the get: read; the put: the low bytes of v) */
uint16_t eps_xcp_get_u16(const uint8_t *p);
uint32_t eps_xcp_get_u32(const uint8_t *p);
void eps_xcp_put_u16(uint8_t *p, uint32_t v);
void eps_xcp_put_u32(uint8_t *p, uint32_t v);

/* One frame f (its data bytes filled in, the rest zero) on the answer identifier, DLC 8; a
 * refusal is counted, never retried. */
void eps_xcp_transmit(eps_xcp_t *x, const eps_loop_t *l, eps_can_frame_t *f);

/* The calibration gate of l (eps_config_t.calibration_allowed): true without one. */
bool eps_xcp_calibration_allowed(const eps_loop_t *l);

/* --- eps_xcp_mem.c: the address map ------------------------------------------------------ */

/* The region (EPS_XCP_REGION_*) holding all of [addr, addr + n), n >= 1, and the offset of
 * addr in it (written only then); else a value that is no region. */
uint8_t eps_xcp_find_region(const eps_xcp_t *x, uint32_t addr, uint32_t n, uint32_t *off);

/* --- eps_xcp_daq.c: DAQ ------------------------------------------------------------------ */

/* true while a DAQ list runs */
bool eps_xcp_daq_is_running(const eps_xcp_t *x);

/* FREE_DAQ: every list stopped and freed, the allocation sequence from its start. */
void eps_xcp_daq_free(eps_xcp_t *x);

#endif /* EPS_XCP_INT_H */
